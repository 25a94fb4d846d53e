//! Arbitrary bytes as a TOML robot description, through everything a build script runs:
//! parse and validate → derive → emit, then `syn` must parse the emitted module. Rejected inputs
//! must render their error. Any panic (or a crash, or a libFuzzer timeout) is a finding.

#![no_main]

use std::path::Path;

use eomgen_codegen::Scalar;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    // Both scalar types, chosen by the input so that a crash reproduces.
    let scalar = if data.len().is_multiple_of(2) { Scalar::F64 } else { Scalar::F32 };
    eomgen_fuzz::description(data, Path::new("fuzz.toml"), scalar);
});
