//! Arbitrary bytes as `eomgen identify`'s CSV log of a three-joint arm (`robots/planar_3r.toml`,
//! read once): the log's reader (header, columns, numbers, sample times), then, for a log it
//! takes, the identification itself (velocity and acceleration estimates at `identify`'s default
//! cutoff, the weighted least squares on the base regressor). Every rejected log must render its error; any panic (or a
//! crash, or a libFuzzer timeout) is a finding.

#![no_main]

use std::path::Path;
use std::sync::OnceLock;

use eomgen_codegen::internal::{Log, Model, identify};
use libfuzzer_sys::fuzz_target;

/// The arm every log is of.
fn model() -> &'static Model {
    static MODEL: OnceLock<Model> = OnceLock::new();
    MODEL.get_or_init(|| {
        let description = include_str!("../../robots/planar_3r.toml");
        let chain = eomgen_codegen::parse(description, Path::new("planar_3r.toml")).expect("a bundled robot");
        Model::derive(&chain)
    })
}

/// Logs longer than this are read, not identified: the identification's cost grows with the
/// samples, and a long one would be reported as a timeout rather than as a finding.
const MAX_IDENTIFIED_SAMPLES: usize = 2_000;

/// `eomgen identify`'s default `--cutoff`, Hz.
const CUTOFF: f64 = 20.0;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let file = Path::new("fuzz.csv");
    let model = model();
    match Log::parse(&text, file, model.dof()) {
        Err(error) => {
            let message = error.to_string();
            assert!(message.starts_with("error: "), "an error renders as {message:?}");
        }
        Ok(log) if log.time.len() > MAX_IDENTIFIED_SAMPLES => {}
        Ok(log) => {
            if let Err(error) = log.with_motion(file, CUTOFF).and_then(|log| identify(model, &log, file)) {
                let message = error.to_string();
                assert!(message.starts_with("error: "), "an error renders as {message:?}");
            }
        }
    }
});
