//! A fourth engine: Pinocchio's C++ RNEA, CRBA and ABA, and its tool frame's pose and Jacobian
//! (the `pin` wheel's headers, through this crate), against the reference on every bundled robot
//! and on random planar and spatial chains, these with helical joints (Pinocchio's
//! `JointModelHelical`).
//! Pinocchio builds its model from joint placements and bodies, not from a DH table, so this also
//! checks the reference's reading of both conventions. Its algorithms have no friction: the
//! reference's friction is added to its torques and taken from the forward dynamics' torques.
//!
//! And Pinocchio's analytical derivatives (`computeRNEADerivatives`, `computeABADerivatives`)
//! against the generated `inverse_dynamics_derivatives` and `forward_dynamics_derivatives` of
//! every bundled robot, friction added by hand the same way (see
//! [`generated_derivatives_agree_with_pinocchios_on_every_bundled_robot`]).
//!
//! A test of this crate rather than of the root package, so that only the tests build the C++
//! harness (and need the venv of `EOMGEN_PYTHON`): the root's examples need nothing but cargo.

// The root tests' helpers (random chains and states, the worst-error bookkeeping), shared as is.
#[path = "../../../tests/common/mod.rs"]
mod common;

use std::path::{Path, PathBuf};

use common::{Case, EXACT, Worst, random_cases, random_chain, random_spatial_chain, random_state, row_major};
use eomgen::robots;
use eomgen_pinocchio::Model;
use eomgen_runtime::chain::Chain;
use eomgen_runtime::reference;

const SEED: u64 = 0x916_0c10;
const STATES_PER_ROBOT: usize = 50;
const CHAINS: usize = 100;
const STATES_PER_CHAIN: usize = 4;
const DERIVATIVE_STATES_PER_ROBOT: usize = 20;

/// The six checks, each with its worst error.
struct Checks {
    rnea: Worst,
    crba: Worst,
    aba: Worst,
    tool: Worst,
    jacobian: Worst,
    wrenches: Worst,
}

impl Checks {
    fn new() -> Checks {
        Checks {
            rnea: Worst::new("Pinocchio's RNEA + friction = reference inverse dynamics", EXACT),
            crba: Worst::new("Pinocchio's CRBA = reference mass matrix", EXACT),
            aba: Worst::new("Pinocchio's ABA (τ − friction) = reference forward dynamics", EXACT),
            tool: Worst::new("Pinocchio's tool frame = reference tool frame", EXACT),
            jacobian: Worst::new("Pinocchio's tool frame Jacobian = reference spatial Jacobian", EXACT),
            wrenches: Worst::new("Pinocchio's data.f = reference joint wrenches, component by component", EXACT),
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

        let mut jacobian = vec![0.0; 6 * n];
        let (rotation, translation) = model.tool(q, &mut jacobian);
        let frame = reference::tool_frame(chain, q);
        let expected: Vec<f64> = frame.rotation.iter().flatten().chain(&frame.position).copied().collect();
        let got: Vec<f64> = rotation.iter().chain(&translation).copied().collect();
        self.tool.record(&got, &expected, || case.describe());
        self.jacobian.record(&jacobian, &row_major(&reference::spatial_jacobian(chain, q)), || case.describe());

        // In the frame of the body after each joint, at the joint, built into Pinocchio's model
        // by `Model::new` as the reference documents it.
        let mut wrenches = vec![0.0; 6 * n];
        model.joint_wrenches(q, qd, qdd, &mut wrenches);
        let expected = reference::joint_wrenches(chain, q, qd, qdd).concat();
        self.wrenches.record(&wrenches, &expected, || case.describe());
    }

    fn finish(self) {
        self.rnea.finish();
        self.crba.finish();
        self.aba.finish();
        self.tool.finish();
        self.jacobian.finish();
        self.wrenches.finish();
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
    // And spatial chains with every other joint placed as a URDF joint, about ±x, ±y or any axis.
    let with_origin_rows = |rng: &mut rand::rngs::StdRng| common::with_origin_rows(&random_spatial_chain(rng), rng);
    let randoms: [fn(&mut rand::rngs::StdRng) -> Chain; 3] = [random_chain, random_spatial_chain, with_origin_rows];
    for random in randoms {
        for case in random_cases(SEED, CHAINS, STATES_PER_CHAIN, random) {
            let mut model = Model::new(&case.chain);
            checks.record(&mut model, &case);
        }
    }
    checks.finish();
}

/// Derivative matrices of a function of three joint vectors, each flattened row-major.
type Derivatives<const K: usize> = fn(&[f64], &[f64], &[f64]) -> [Vec<f64>; K];

/// A bundled robot's generated derivatives, called with slices.
struct GeneratedDerivatives {
    /// The module's name, the description's `name`.
    name: &'static str,
    /// `inverse_dynamics_derivatives(q, q̇, q̈)`: `[∂τ/∂q, ∂τ/∂q̇]`.
    inverse: Derivatives<2>,
    /// `forward_dynamics_derivatives(q, q̇, τ)`: `[∂q̈/∂q, ∂q̈/∂q̇, M⁻¹]`.
    forward: Derivatives<3>,
}

/// The [`GeneratedDerivatives`] of the bundled robot modules named.
macro_rules! generated_derivatives {
    ($($robot:ident),* $(,)?) => {
        [$({
            use robots::$robot as robot;
            fn joints(values: &[f64]) -> [f64; robot::DOF] {
                values.try_into().expect("one value per joint")
            }
            GeneratedDerivatives {
                name: stringify!($robot),
                inverse: |q, qd, qdd| {
                    let (dq, dqd) = robot::inverse_dynamics_derivatives(&joints(q), &joints(qd), &joints(qdd));
                    [dq, dqd].map(|m| m.as_flattened().to_vec())
                },
                forward: |q, qd, tau| {
                    let (dq, dqd, minv) = robot::forward_dynamics_derivatives(&joints(q), &joints(qd), &joints(tau));
                    [dq, dqd, minv].map(|m| m.as_flattened().to_vec())
                },
            }
        }),*]
    };
}

/// Tolerance of the derivative checks: both sides are exact algorithms, so only rounding
/// separates them, as for [`EXACT`].
const DERIVATIVE_TOLERANCE: f64 = EXACT;

/// The worst disagreement of one derivative matrix over every robot and state. Entry by entry,
/// `approx::relative_eq!` with `epsilon = max_relative = DERIVATIVE_TOLERANCE`: absolute below 1,
/// relative above; the error printed is `|a − e| / max(1, |a|, |e|)`, the same measure.
struct Agreement {
    check: &'static str,
    error: f64,
    values: usize,
    failures: usize,
    worst_case: String,
}

impl Agreement {
    fn new(check: &'static str) -> Agreement {
        Agreement { check, error: 0.0, values: 0, failures: 0, worst_case: String::new() }
    }

    /// Compares row-major `actual` with `expected`; `case` describes the inputs.
    fn record(&mut self, actual: &[f64], expected: &[f64], case: impl Fn() -> String) {
        assert_eq!(actual.len(), expected.len(), "{}: sizes differ", self.check);
        self.values += actual.len();
        for (index, (&a, &e)) in actual.iter().zip(expected).enumerate() {
            let agrees =
                approx::relative_eq!(a, e, epsilon = DERIVATIVE_TOLERANCE, max_relative = DERIVATIVE_TOLERANCE);
            self.failures += usize::from(!agrees);
            let error = if a.is_finite() && e.is_finite() {
                (a - e).abs() / 1f64.max(a.abs()).max(e.abs())
            } else {
                f64::INFINITY
            };
            if error > self.error || (!agrees && self.worst_case.is_empty()) {
                self.error = error;
                let dof = (actual.len() as f64).sqrt() as usize;
                let (row, column) = (index / dof, index % dof);
                self.worst_case = format!(
                    "{}\nentry ({row}, {column}): generated {a:e}, Pinocchio {e:e}\ngenerated {actual:?}\nPinocchio {expected:?}",
                    case()
                );
            }
        }
    }

    fn print(&self) {
        println!(
            "{}: worst error {:.2e} over {} values (tolerance {:.0e})",
            self.check, self.error, self.values, DERIVATIVE_TOLERANCE
        );
    }

    fn assert_agrees(&self) {
        assert!(
            self.failures == 0,
            "{}: {} of {} values differ by more than {:.0e}; the worst, {:.3e}, at\n{}",
            self.check,
            self.failures,
            self.values,
            DERIVATIVE_TOLERANCE,
            self.error,
            self.worst_case
        );
    }
}

/// Pinocchio's derivatives are the rigid-body dynamics with armature and no friction; the
/// generated ones include friction `τ_f = viscous q̇ + coulomb sign(q̇)`. So, at a state with no
/// joint at rest (where Coulomb's derivative is 0 on both sides):
///
/// - `∂τ/∂q` = Pinocchio's; `∂τ/∂q̇` = Pinocchio's + `diag(viscous)`;
/// - forward dynamics at `τ` is Pinocchio's ABA at `τ − τ_f(q̇)`, so `∂q̈/∂q` and `M⁻¹` are
///   its derivatives there, and `∂q̈/∂q̇` = its `∂q̈/∂q̇ − M⁻¹ diag(viscous)`.
///
/// `τ` is the reference's inverse dynamics at a random `q̈`, so the accelerations are of order 1.
#[test]
fn generated_derivatives_agree_with_pinocchios_on_every_bundled_robot() {
    let modules = generated_derivatives!(
        chain_6r,
        gantry_prr,
        cart_pole,
        lab_2dof,
        panda,
        panda_urdf,
        paper_2dof,
        paper_3dof_planar,
        paper_3dof_spatial,
        planar_3r,
        polar_rp,
        puma560,
        puma560_modified,
        scara,
        scara_screw,
        stanford,
        ur5,
        acrobot,
        pusher,
    );
    let mut checks = [
        "∂τ/∂q: generated = Pinocchio's computeRNEADerivatives",
        "∂τ/∂q̇: generated = Pinocchio's computeRNEADerivatives + viscous",
        "∂q̈/∂q: generated = Pinocchio's computeABADerivatives at τ − friction",
        "∂q̈/∂q̇: generated = Pinocchio's computeABADerivatives at τ − friction − M⁻¹ viscous",
        "M⁻¹: generated = Pinocchio's computeABADerivatives (upper triangle mirrored)",
    ]
    .map(Agreement::new);
    let mut rng = <rand::rngs::StdRng as rand::SeedableRng>::seed_from_u64(SEED ^ 0xde71);
    let paths = bundled_robots();
    for path in &paths {
        let chain = eomgen_codegen::load(path).unwrap_or_else(|e| panic!("{e}"));
        let generated = modules
            .iter()
            .find(|module| module.name == chain.name)
            .unwrap_or_else(|| panic!("{}: add its module to this test's list", chain.name));
        let n = chain.dof();
        let viscous: Vec<f64> = chain.joints().map(|joint| joint.row.friction.viscous).collect();
        let mut model = Model::new(&chain);
        let (mut dtau_dq, mut dtau_dqd) = (vec![0.0; n * n], vec![0.0; n * n]);
        let (mut dqdd_dq, mut dqdd_dqd, mut minv) = (vec![0.0; n * n], vec![0.0; n * n], vec![0.0; n * n]);
        for _ in 0..DERIVATIVE_STATES_PER_ROBOT {
            let (q, qd, qdd) = random_state(&mut rng, n);
            assert!(qd.iter().all(|&v| v != 0.0), "a joint at rest: Coulomb friction has no derivative there");
            let tau = reference::inverse_dynamics(&chain, &q, &qd, &qdd);
            let rigid: Vec<f64> = tau.iter().zip(reference::friction(&chain, &qd).iter()).map(|(t, f)| t - f).collect();
            let case = || format!("{} ({})\nq = {q:?}\nqd = {qd:?}\nqdd = {qdd:?}", chain.name, path.display());

            model.rnea_derivatives(&q, &qd, &qdd, &mut dtau_dq, &mut dtau_dqd);
            for (j, v) in viscous.iter().enumerate() {
                dtau_dqd[j * n + j] += v;
            }
            let [generated_dq, generated_dqd] = (generated.inverse)(&q, &qd, &qdd);
            checks[0].record(&generated_dq, &dtau_dq, case);
            checks[1].record(&generated_dqd, &dtau_dqd, case);

            model.aba_derivatives(&q, &qd, &rigid, &mut dqdd_dq, &mut dqdd_dqd, &mut minv);
            for (i, j) in (0..n).flat_map(|i| (0..n).map(move |j| (i, j))) {
                dqdd_dqd[i * n + j] -= minv[i * n + j] * viscous[j];
            }
            let [generated_dq, generated_dqd, generated_minv] = (generated.forward)(&q, &qd, tau.as_slice());
            checks[2].record(&generated_dq, &dqdd_dq, case);
            checks[3].record(&generated_dqd, &dqdd_dqd, case);
            checks[4].record(&generated_minv, &minv, case);
        }
    }
    assert_eq!(modules.len(), paths.len(), "this test lists a module with no description in robots/");
    // Every worst error first, so that a failure shows the others too.
    checks.iter().for_each(Agreement::print);
    checks.iter().for_each(Agreement::assert_agrees);
}
