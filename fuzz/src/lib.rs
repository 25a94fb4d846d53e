//! What the description targets share: arbitrary bytes as a robot description of one format,
//! through everything a build script runs.

use std::path::Path;

use eomgen_codegen::{Scalar, Selection};

/// Accepted chains with more joint variables than this are not derived; reading and validation,
/// where arbitrary input bites, are still fuzzed for those. Generation grows steeply with the
/// joint count, and a whole module of a spatial six-joint arm (the UR5 of `robots/ur5.toml`,
/// 0.2 s in an optimised build) takes more than libFuzzer's 10 s under the address sanitizer and
/// the coverage instrumentation, where it would be reported as a timeout and end the run. The
/// proptest twin in `tests/robustness.rs`, not instrumented, derives chains of up to 8.
pub const MAX_DERIVED_DOF: usize = 4;

/// `data` as the description `file` (its extension chooses the reader): read and validated →
/// derived → emitted in `scalar`, then `syn` must parse the emitted module; a rejected input
/// must render its error. Panics on a finding.
pub fn description(data: &[u8], file: &Path, scalar: Scalar) {
    // `load` rejects non-UTF-8 files before reading; read lossily so that every input reaches
    // the reader.
    let text = String::from_utf8_lossy(data);
    match eomgen_codegen::parse(&text, file) {
        Err(error) => {
            let message = error.to_string();
            assert!(message.starts_with("error: "), "an error renders as {message:?}");
        }
        Ok(chain) if chain.dof() > MAX_DERIVED_DOF => {}
        Ok(chain) => {
            let code = eomgen_codegen::generate(&chain, file, scalar, Selection::ALL);
            if let Err(error) = syn::parse_file(&code) {
                panic!("the generated module is not Rust: {error}\n{code}");
            }
        }
    }
}
