//! Arbitrary bytes as a robot description, through everything a build script runs:
//! parse and validate → derive → emit, then `syn` must parse the emitted module. Rejected inputs
//! must render their error. Any panic (or a crash, or a libFuzzer timeout) is a finding.

#![no_main]

use std::path::Path;

use eomgen_codegen::Scalar;
use libfuzzer_sys::fuzz_target;

/// Accepted chains with more joint variables than this are not derived. Derivation time grows
/// about as the fourth power of the joint count (milliseconds at 4 joints, seconds at the
/// library's limit of 24), so deriving every long chain the fuzzer finds would drop its rate to
/// a few inputs a second and report slow inputs as timeouts; parsing and validation, where
/// arbitrary input bites, are still fuzzed for those. The proptest twin in
/// `tests/robustness.rs` uses the same bound.
const MAX_DERIVED_DOF: usize = 8;

fuzz_target!(|data: &[u8]| {
    // `load` rejects non-UTF-8 files before parsing; read lossily so that every input reaches
    // the parser.
    let text = String::from_utf8_lossy(data);
    let file = Path::new("fuzz.toml");
    match eomgen_codegen::parse(&text, file) {
        Err(error) => {
            let message = error.to_string();
            assert!(message.starts_with("error: "), "an error renders as {message:?}");
        }
        Ok(chain) if chain.dof() > MAX_DERIVED_DOF => {}
        Ok(chain) => {
            // Both scalar types, chosen by the input so that a crash reproduces.
            let scalar = if data.len().is_multiple_of(2) { Scalar::F64 } else { Scalar::F32 };
            let code = eomgen_codegen::generate(&chain, file, scalar, eomgen_codegen::Selection::ALL);
            if let Err(error) = syn::parse_file(&code) {
                panic!("the generated module is not Rust: {error}\n{code}");
            }
        }
    }
});
