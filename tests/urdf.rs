//! Robots read from their URDF files, checked against Pinocchio's own URDF reader
//! (`pinocchio.buildModelFromUrdf`, through `tests/pinocchio_urdf/reference.py`), which shares
//! nothing with eomgen but the file: the derived functions (`Symbolic`, the graphs the emitter
//! renders: the tool transform, the Jacobian and `J̇ q̇`, M, g, `C q̇`, τ, forward dynamics, the
//! kinetic energy, and the derivatives of τ and of q̈) of the UR5, the UR10, the Panda, the Kinova Jaco 2 (j2s6s200), the double pendulum
//! and TALOS's left arm (chosen by base and tip in the humanoid), at 100 states each. The URDFs
//! are example-robot-data 6.0.0's (`tests/data/urdf/README.md`).
//!
//! Also: the bundled `robots/panda.toml` (Franka's DH table) against the Panda URDF (the same
//! flange pose, and the same DH table derived from the URDF's axes), `eomgen import`'s TOML
//! reading back to the same chain and the same bytes, `eomgen import --dh`'s tables describing
//! the same robots, and what a module from a URDF costs against one from its DH table.
//!
//! Needs a Python with Pinocchio in `EOMGEN_PYTHON` (the CasADi venv has it); without it the
//! Pinocchio check prints one loud line and passes, except under `CI=true`, where it fails.

#[macro_use]
mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use common::Worst;
use eomgen_codegen::internal::{Generated, Model, Symbolic, dh_table, functions};
use eomgen_codegen::{ReadOptions, Scalar, Selection};
use eomgen_runtime::chain::{Chain, SNAP_TOLERANCE};
use eomgen_runtime::reference;
use serde_json::Value;

const STATES: usize = 100;
/// Relative to the larger of 1 and the values' magnitudes.
const TOLERANCE: f64 = 1e-12;

/// A robot of `tests/data/urdf/`: its file, and the chain's base and tip links.
struct Case {
    file: &'static str,
    base: &'static str,
    tip: &'static str,
}

const CASES: [Case; 6] = [
    Case { file: "ur5.urdf", base: "base_link", tip: "tool0" },
    Case { file: "ur10.urdf", base: "base_link", tip: "tool0" },
    Case { file: "panda.urdf", base: "panda_link0", tip: "panda_link8" },
    Case { file: "kinova.urdf", base: "base", tip: "j2s6s200_end_effector" },
    Case { file: "double_pendulum.urdf", base: "base_link", tip: "link2" },
    Case { file: "talos.urdf", base: "torso_2_link", tip: "arm_left_7_link" },
];

fn workspace() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn urdf(file: &str) -> PathBuf {
    workspace().join("tests/data/urdf").join(file)
}

fn options(case: &Case) -> ReadOptions {
    ReadOptions { base: Some(case.base.into()), tip: Some(case.tip.into()), ..ReadOptions::default() }
}

/// Pinocchio's reference for `case`: the script's JSON. With `right_angles`, Pinocchio reads the
/// file's rounded right angles as eomgen does, as right angles ([`SNAP_TOLERANCE`]).
fn pinocchio(python: &str, case: &Case, right_angles: bool) -> Value {
    let script = workspace().join("tests/pinocchio_urdf/reference.py");
    let mut command = Command::new(python);
    command.arg(&script).arg(urdf(case.file)).args([
        "--base",
        case.base,
        "--tip",
        case.tip,
        "--states",
        &STATES.to_string(),
        "--seed",
        "7",
    ]);
    if right_angles {
        command.args(["--right-angles", &SNAP_TOLERANCE.to_string()]);
    }
    let output = command.output().expect("the reference script runs");
    assert!(output.status.success(), "{}: {}", case.file, String::from_utf8_lossy(&output.stderr));
    serde_json::from_slice(&output.stdout).expect("the script writes JSON")
}

/// `τ_f = viscous q̇ + coulomb sign(q̇)`: Pinocchio's RNEA and ABA leave joint friction out.
fn friction(chain: &Chain, qd: &[f64]) -> Vec<f64> {
    chain.joints().map(|joint| joint.row.friction.torque(qd[joint.index])).collect()
}

/// Against Pinocchio reading the right angles as eomgen does: to 1e-12.
#[test]
fn urdf_robots_agree_with_pinocchio() {
    compare_with_pinocchio(true, TOLERANCE);
}

/// Against Pinocchio reading the file as written: `1.57079632679` is 4.9e-12 rad short of the
/// π/2 eomgen takes it for (UR5, UR10, Kinova), and the functions differ by what that rounding
/// moves: up to 2e-10 in the UR5's gravity torques, 1.3e-8 in the Kinova's forward dynamics,
/// where the mass matrix's conditioning amplifies it.
#[test]
fn urdf_robots_agree_with_pinocchio_reading_the_file_as_written() {
    compare_with_pinocchio(false, ROUNDED_TOLERANCE);
}

/// The forward dynamics' derivatives against Pinocchio's, whose size M⁻¹'s conditioning sets.
const FORWARD_DERIVATIVES_TOLERANCE: f64 = 1e-10;

/// What a right angle rounded to 12 digits moves a function by, at most, over these robots.
const ROUNDED_TOLERANCE: f64 = 1e-7;

fn compare_with_pinocchio(right_angles: bool, tolerance: f64) {
    let Some(python) = common::python_importing("pinocchio", "PINOCCHIO URDF CHECK") else { return };
    let entries = [
        Generated::ToolTransform,
        Generated::Jacobian,
        Generated::JacobianDotQd,
        Generated::MassMatrix,
        Generated::Gravity,
        Generated::Coriolis,
        Generated::InverseDynamics,
        Generated::ForwardDynamics,
        Generated::KineticEnergy,
        Generated::InverseDynamicsDerivatives,
        Generated::ForwardDynamicsDerivatives,
        Generated::JointWrenches,
    ];
    let mut table = Vec::new();
    for case in &CASES {
        let reference = pinocchio(&python, case, right_angles);
        let gravity: Vec<f64> = common::json_numbers(&reference["gravity_in_base"]);
        let options = ReadOptions { gravity: Some([gravity[0], gravity[1], gravity[2]]), ..options(case) };
        let chain = eomgen_codegen::read(&urdf(case.file), &options).unwrap().chain;
        assert_eq!(chain.dof(), reference["dof"].as_u64().unwrap() as usize, "{}", case.file);
        let symbolic = Symbolic::of(&chain, entries);
        // ∂q̈/∂(q, q̇) and M⁻¹ carry M's conditioning (the UR10's M⁻¹ reaches 2e3): both engines'
        // rounding, amplified, reaches 1.4e-11 there.
        let bound = |generated: &Generated| match generated {
            Generated::ForwardDynamicsDerivatives => tolerance.max(FORWARD_DERIVATIVES_TOLERANCE),
            _ => tolerance,
        };
        let mut worst: Vec<Worst> =
            entries.iter().map(|generated| Worst::new(generated.name(), bound(generated))).collect();
        for (k, state) in reference["states"].as_array().unwrap().iter().enumerate() {
            let [q, qd, qdd, tau_in] = ["q", "qd", "qdd", "tau_in"].map(|key| common::json_numbers(&state[key]));
            let with_friction = |tau: Vec<f64>| -> Vec<f64> {
                tau.iter().zip(friction(&chain, &qd)).map(|(tau, friction)| tau + friction).collect()
            };
            let pose = &state["tip_pose"];
            let (rotation, translation) =
                (common::json_numbers(&pose["rotation"]), common::json_numbers(&pose["translation"]));
            let transform: Vec<f64> = (0..4)
                .flat_map(|i| (0..4).map(move |j| (i, j)))
                .map(|(i, j)| match (i, j) {
                    (3, 3) => 1.0,
                    (3, _) => 0.0,
                    (_, 3) => translation[i],
                    _ => rotation[3 * i + j],
                })
                .collect();
            // Friction's part of the derivatives: viscous on ∂τ/∂q̇'s diagonal, and −M⁻¹ diag(viscous)
            // in ∂q̈/∂q̇ (Coulomb friction's sign has no derivative off q̇ = 0).
            let viscous: Vec<f64> = chain.joints().map(|joint| joint.row.friction.viscous).collect();
            let n = viscous.len();
            let mut dtau_dqd = common::json_numbers(&state["dtau_dqd"]);
            (0..n).for_each(|i| dtau_dqd[i * n + i] += viscous[i]);
            let minv = common::json_numbers(&state["minv"]);
            let mut dqdd_dqd = common::json_numbers(&state["dqdd_dqd"]);
            (0..n * n).for_each(|k| dqdd_dqd[k] -= minv[k] * viscous[k % n]);
            let expected = [
                (transform, qdd.clone()),
                (common::json_numbers(&state["jacobian"]), qdd.clone()),
                (common::json_numbers(&state["tip_bias_acceleration"]), qdd.clone()),
                (common::json_numbers(&state["mass_matrix"]), qdd.clone()),
                (common::json_numbers(&state["gravity"]), qdd.clone()),
                (common::json_numbers(&state["coriolis"]), qdd.clone()),
                (with_friction(common::json_numbers(&state["tau"])), qdd.clone()),
                (common::json_numbers(&state["forward_dynamics"]), with_friction(tau_in.clone())),
                (common::json_numbers(&state["kinetic_energy"]), qdd.clone()),
                ([common::json_numbers(&state["dtau_dq"]), dtau_dqd].concat(), qdd.clone()),
                ([common::json_numbers(&state["dqdd_dq"]), dqdd_dqd, minv].concat(), with_friction(tau_in.clone())),
                // Component by component, in each joint's frame: the URDF child link's.
                (common::json_numbers(&state["joint_wrenches"]), qdd.clone()),
            ];
            for ((generated, (expected, third)), worst) in entries.iter().zip(expected).zip(&mut worst) {
                let actual = symbolic.call(*generated, &q, &qd, &third);
                worst.record(&actual, &expected, || format!("{} state {k}: q = {q:?}", case.file));
            }
        }
        let errors: Vec<String> = worst.iter().map(|worst| format!("{:.1e}", worst.error())).collect();
        table.push(format!("{:<22} {}", case.file, errors.join("  ")));
        worst.into_iter().for_each(Worst::finish);
    }
    let names: Vec<&str> = entries.iter().map(|generated| generated.name()).collect();
    let reading = if right_angles { "right angles exact" } else { "the file as written" };
    println!(
        "worst relative error against Pinocchio ({reading}), {STATES} states each:\n{:<22} {}",
        "",
        names.join("  ")
    );
    println!("{}", table.join("\n"));
}

/// Franka's DH table (`robots/panda.toml`) and Franka's URDF put the flange (`panda_link8`) in
/// the same place at the same joint angles. Their bodies differ: the TOML has Gaz et al.'s
/// identified parameters, the URDF its own.
#[test]
fn the_panda_dh_table_and_urdf_agree_on_the_flange() {
    let dh = eomgen_codegen::load(&workspace().join("robots/panda.toml")).unwrap();
    let case = &CASES[2];
    let from_urdf = eomgen_codegen::read(&urdf(case.file), &options(case)).unwrap().chain;
    let mut worst = Worst::new("flange pose, DH against URDF", TOLERANCE);
    let mut rng = <rand::rngs::SmallRng as rand::SeedableRng>::seed_from_u64(11);
    for _ in 0..STATES {
        let (q, _, _) = common::random_state(&mut rng, 7);
        let [a, b] = [&dh, &from_urdf].map(|chain| eomgen_runtime::reference::tool_transform(chain, &q));
        worst.record(a.as_slice(), b.as_slice(), || format!("q = {q:?}"));
    }
    worst.finish();
}

/// The bundled `robots/ur5.toml` and `robots/panda_urdf.toml` are what `eomgen import` writes of
/// their URDFs: the same chains.
#[test]
fn the_bundled_urdf_robots_are_their_imports() {
    for (bundled, case, name) in [("ur5.toml", &CASES[0], None), ("panda_urdf.toml", &CASES[2], Some("panda_urdf"))] {
        let options = ReadOptions { name: name.map(str::to_owned), ..options(case) };
        let imported = eomgen_codegen::read(&urdf(case.file), &options).unwrap().chain;
        let file = eomgen_codegen::load(&workspace().join("robots").join(bundled)).unwrap();
        assert_eq!(file, imported, "robots/{bundled} is not the import of {}", case.file);
    }
}

/// `eomgen import`'s TOML (`to_toml`) reads back to the chain the URDF gave, and so generates
/// the same module, byte for byte.
#[test]
fn imported_toml_generates_the_same_module() {
    for case in &CASES {
        let chain = eomgen_codegen::read(&urdf(case.file), &options(case)).unwrap().chain;
        let toml = eomgen_codegen::to_toml(&chain);
        let label = Path::new("robot");
        let read_back = eomgen_codegen::parse(&toml, label).unwrap();
        assert_eq!(read_back, chain, "{}", case.file);
        if case.file == "ur5.urdf" || case.file == "double_pendulum.urdf" {
            let [a, b] =
                [&chain, &read_back].map(|chain| eomgen_codegen::generate(chain, label, Scalar::F64, Selection::ALL));
            assert!(a == b, "{}: the imported TOML generates other bytes", case.file);
        }
    }
}

/// `eomgen import --dh` (`dh_table`): the same robot in the frames the modified convention puts
/// on its axes, so the same tool transform, mass matrix, torques and potential energy.
#[test]
fn dh_tables_describe_the_same_robot() {
    let mut rng = <rand::rngs::SmallRng as rand::SeedableRng>::seed_from_u64(13);
    for case in &CASES {
        let chain = eomgen_codegen::read(&urdf(case.file), &options(case)).unwrap().chain;
        let table = dh_table(&chain);
        println!("{}: {} rows, no DH row: {:?}", case.file, table.chain.rows.len(), table.not_dh);
        let mut worst = Worst::new("DH table against the URDF", TOLERANCE);
        for _ in 0..20 {
            let (q, qd, qdd) = common::random_state(&mut rng, chain.dof());
            let values = |chain: &Chain| -> Vec<f64> {
                let transform = reference::tool_transform(chain, &q);
                let mass = reference::mass_matrix(chain, &q);
                let tau = reference::inverse_dynamics(chain, &q, &qd, &qdd);
                let energy = reference::potential_energy(chain, &q);
                [transform.as_slice(), mass.as_slice(), tau.as_slice(), &[energy]].concat()
            };
            worst.record(&values(&table.chain), &values(&chain), || format!("{} at q = {q:?}", case.file));
        }
        worst.finish();
    }
}

/// Franka's URDF, its joint frames being Craig's, gives Franka's published DH table back
/// (`robots/panda.toml`'s rows: a, α, d, θ), the flange's `d = 0.107` included.
#[test]
fn the_panda_urdf_gives_frankas_dh_table() {
    let case = &CASES[2];
    let chain = eomgen_codegen::read(&urdf(case.file), &options(case)).unwrap().chain;
    let table = dh_table(&chain);
    assert!(table.not_dh.is_empty(), "rows without a DH form: {:?}", table.not_dh);
    let franka = eomgen_codegen::load(&workspace().join("robots/panda.toml")).unwrap();
    let parameters = |chain: &Chain| -> Vec<f64> {
        chain.rows.iter().flat_map(|row| row.dh().map(|dh| [dh.a, dh.alpha, dh.d, dh.theta])).flatten().collect()
    };
    let mut worst = Worst::new("the Panda URDF's DH table against Franka's", TOLERANCE);
    worst.record(&parameters(&table.chain), &parameters(&franka), || "a, alpha, d, theta per joint".to_owned());
    worst.finish();
}

/// A module from a URDF costs about what the same robot's module from its DH table costs
/// (`eomgen ops`): the constant placements fold as DH rows' do. The joint frames differ, though:
/// a URDF's sit where its links' frames are, a DH table's at the feet of the common normals, and
/// the composite inertias about those points are not equally sparse. Asserted for the Panda:
/// the torques, forward dynamics, kinematics and joint wrenches within 5 %, everything within 10 %.
#[test]
fn urdf_modules_cost_what_their_dh_tables_cost() {
    let costs = |chain: &Chain| -> Vec<(&'static str, usize)> {
        let model = Model::derive(chain);
        functions(&model, Selection::ALL).iter().map(|function| (function.name(), function.op_count().cost())).collect()
    };
    let within_five =
        ["tool_transform", "jacobian", "gravity", "inverse_dynamics", "forward_dynamics", "joint_wrenches"];
    for case in &CASES {
        let chain = eomgen_codegen::read(&urdf(case.file), &options(case)).unwrap().chain;
        let (from_urdf, from_dh) = (costs(&chain), costs(&dh_table(&chain).chain));
        let ratios: Vec<(&str, f64)> =
            from_urdf.iter().zip(&from_dh).map(|(u, d)| (u.0, u.1 as f64 / d.1.max(1) as f64)).collect();
        let listed: Vec<String> = ratios.iter().map(|(name, ratio)| format!("{name} {ratio:.3}")).collect();
        println!("{}: URDF / DH table operations: {}", case.file, listed.join(", "));
        if case.file == "panda.urdf" {
            for (name, ratio) in ratios {
                let bound = if within_five.contains(&name) { 1.05 } else { 1.10 };
                assert!(ratio <= bound, "the Panda's {name} from its URDF costs {ratio:.3}× its DH table's");
            }
        }
    }
}

/// A DH chain with every other row written as origin rows, each joint about a random axis (its
/// origin turned by a random `Q`, its axis `Qᵀ z`, and `Q` undone by a fixed origin row after
/// it, which also carries what the DH row put after its joint): the same robot. The derived
/// functions of the mixed chain against the reference on the DH chain, on random spatial chains
/// of both conventions.
#[test]
fn origin_rows_mix_with_dh_rows() {
    let mut rng = <rand::rngs::SmallRng as rand::SeedableRng>::seed_from_u64(17);
    let entries =
        [Generated::ToolTransform, Generated::MassMatrix, Generated::InverseDynamics, Generated::ForwardDynamics];
    let mut worst = entries.map(|generated| Worst::new(generated.name(), TOLERANCE));
    for k in 0..30 {
        let mut chain = common::random_spatial_chain(&mut rng);
        chain.api = eomgen_runtime::chain::Api::Spatial;
        let mixed = common::with_origin_rows(&chain, &mut rng);
        let symbolic = Symbolic::of(&mixed, entries);
        for _ in 0..5 {
            let (q, qd, qdd) = common::random_state(&mut rng, chain.dof());
            let tau = reference::inverse_dynamics(&chain, &q, &qd, &qdd);
            let expected = [
                reference::tool_transform(&chain, &q).transpose().as_slice().to_vec(),
                reference::mass_matrix(&chain, &q).as_slice().to_vec(),
                tau.as_slice().to_vec(),
                qdd.clone(),
            ];
            let thirds = [&qdd, &qdd, &qdd, &tau.as_slice().to_vec()];
            for ((generated, (expected, third)), worst) in
                entries.iter().zip(expected.iter().zip(thirds)).zip(&mut worst)
            {
                let actual = symbolic.call(*generated, &q, &qd, third);
                worst.record(&actual, expected, || format!("chain {k} ({:?}) at q = {q:?}", chain.convention));
            }
        }
    }
    worst.into_iter().for_each(Worst::finish);
}
