//! A fourth engine: Pinocchio's C++ RNEA, CRBA and ABA (the `pin` wheel's headers, through this
//! crate) against the reference on every bundled robot and on random planar and spatial chains.
//! Pinocchio builds its model from joint placements and bodies, not from a DH table, so this also
//! checks the reference's reading of both conventions. Its algorithms have no friction: the
//! reference's friction is added to its torques and taken from the forward dynamics' torques.
//!
//! A test of this crate rather than of the root package, so that only the tests build the C++
//! harness (and need the venv of `EOMGEN_PYTHON`): the root's examples need nothing but cargo.

// The root tests' helpers (random chains and states, the worst-error bookkeeping), shared as is.
#[path = "../../../tests/common/mod.rs"]
mod common;

use std::path::{Path, PathBuf};

use common::{Case, EXACT, Worst, random_cases, random_chain, random_spatial_chain, random_state, row_major};
use eomgen_pinocchio::Model;
use eomgen_runtime::chain::Chain;
use eomgen_runtime::reference;

const SEED: u64 = 0x916_0c10;
const STATES_PER_ROBOT: usize = 50;
const CHAINS: usize = 100;
const STATES_PER_CHAIN: usize = 4;

/// The three checks, each with its worst error.
struct Checks {
    rnea: Worst,
    crba: Worst,
    aba: Worst,
}

impl Checks {
    fn new() -> Checks {
        Checks {
            rnea: Worst::new("Pinocchio's RNEA + friction = reference inverse dynamics", EXACT),
            crba: Worst::new("Pinocchio's CRBA = reference mass matrix", EXACT),
            aba: Worst::new("Pinocchio's ABA (τ − friction) = reference forward dynamics", EXACT),
        }
    }

    fn record(&mut self, model: &mut Model, case: &Case) {
        let Case { chain, q, qd, qdd } = case;
        let n = chain.dof();
        let friction = reference::friction(chain, qd);

        let mut tau = vec![0.0; n];
        model.rnea(q, qd, qdd, &mut tau);
        let tau: Vec<f64> = tau.iter().zip(friction.iter()).map(|(t, f)| t + f).collect();
        let expected = reference::inverse_dynamics(chain, q, qd, qdd);
        self.rnea.record(&tau, expected.as_slice(), || case.describe());

        let mut m = vec![0.0; n * n];
        model.crba(q, &mut m);
        self.crba.record(&m, &row_major(&reference::mass_matrix(chain, q)), || case.describe());

        // The torques that give q̈ = qdd, so that the accelerations compared are of order 1.
        let rigid: Vec<f64> = expected.iter().zip(friction.iter()).map(|(t, f)| t - f).collect();
        let mut acceleration = vec![0.0; n];
        model.aba(q, qd, &rigid, &mut acceleration);
        let expected = reference::forward_dynamics(chain, q, qd, expected.as_slice()).expect("M is invertible");
        self.aba.record(&acceleration, expected.as_slice(), || case.describe());
    }

    fn finish(self) {
        self.rnea.finish();
        self.crba.finish();
        self.aba.finish();
    }
}

/// Every bundled description, `robots/*.toml` at the workspace root, sorted (`common`'s
/// `bundled_robots` looks in the including crate's folder, which is this one).
fn bundled_robots() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../robots");
    let mut robots: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|entry| entry.expect("readable entry").path())
        .filter(|path| path.extension().is_some_and(|ext| ext == "toml"))
        .collect();
    robots.sort();
    assert!(!robots.is_empty(), "no descriptions in {}", dir.display());
    robots
}

#[test]
fn pinocchio_agrees_with_the_reference_on_every_bundled_robot() {
    let mut rng = <rand::rngs::StdRng as rand::SeedableRng>::seed_from_u64(SEED);
    let mut checks = Checks::new();
    for path in bundled_robots() {
        let chain = eomgen_codegen::load(&path).unwrap_or_else(|e| panic!("{e}"));
        let mut model = Model::new(&chain);
        for _ in 0..STATES_PER_ROBOT {
            let (q, qd, qdd) = random_state(&mut rng, chain.dof());
            checks.record(&mut model, &Case { chain: chain.clone(), q, qd, qdd });
        }
    }
    checks.finish();
}

#[test]
fn pinocchio_agrees_with_the_reference_on_random_chains() {
    let mut checks = Checks::new();
    let randoms: [fn(&mut rand::rngs::StdRng) -> Chain; 2] = [random_chain, random_spatial_chain];
    for random in randoms {
        for case in random_cases(SEED, CHAINS, STATES_PER_CHAIN, random) {
            let mut model = Model::new(&case.chain);
            checks.record(&mut model, &case);
        }
    }
    checks.finish();
}
