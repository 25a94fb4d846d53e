//! Arbitrary bytes as an MJCF model, through what a build script runs on one: the MJCF reader
//! (XML, defaults, includes, bodies and geoms, the tree, the chain from base to tip, lumping, the
//! checks every reader shares) → derive → emit, then `syn` must parse the emitted module. Rejected
//! inputs must render their error. Any panic (or a crash, or a libFuzzer timeout) is a finding.

#![no_main]

use std::path::Path;

use eomgen_codegen::Scalar;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    // The `.xml` name makes the reader the MJCF one whatever the text starts with; includes are
    // looked up beside it, in the seeds' folder, so that the dm_control models' `common/` is there.
    eomgen_fuzz::description(data, Path::new("seeds/mjcf/fuzz.xml"), Scalar::F64);
});
