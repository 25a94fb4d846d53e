//! Arbitrary bytes as a URDF, through what a build script runs on one: the URDF reader (XML, the
//! tree, the chain from base to tip, lumping, the checks every reader shares) → derive → emit,
//! then `syn` must parse the emitted module. Rejected inputs must render their error. Any panic
//! (or a crash, or a libFuzzer timeout) is a finding.

#![no_main]

use std::path::Path;

use eomgen_codegen::Scalar;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    // The `.urdf` name makes the reader a URDF one whatever the text starts with.
    eomgen_fuzz::description(data, Path::new("fuzz.urdf"), Scalar::F64);
});
