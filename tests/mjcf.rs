//! Robots read from their MJCF models, checked against MuJoCo itself (the `mujoco` wheel, through
//! `tests/mujoco/reference.py`), which shares nothing with eomgen but the file: the tool pose
//! (`xpos`, `xmat`), the tip Jacobian (`mj_jacBody`, `mj_jacSite`), M (`mj_fullM`), g and C q̇
//! (`qfrc_bias`), τ (`mj_inverse`, its damping and armature included, the Coulomb friction of
//! MuJoCo's `frictionloss` added to it here) and q̈ under a random torque (`mj_forward`; eomgen's
//! `forward_dynamics` is given that torque plus the same friction), at 50 random states each.
//!
//! The models (`tests/data/mjcf/README.md`): dm_control's acrobot (`<default>` classes, capsules
//! by `fromto`, `<include>`s, its tip a site) and cart-pole (a slide and a hinge, `childclass`),
//! Gymnasium's seven-joint pusher arm (`inertiafromgeom="true"`, armature, branches off the chain
//! that move), and eomgen's own `every_frame.xml` (every orientation MJCF has, joints at a point
//! and with a `ref`, two joints in one body, each primitive and both `<inertial>` forms, angles
//! in degrees).
//!
//! Needs a Python with `mujoco` in `EOMGEN_PYTHON` (the CasADi venv has it); without it the
//! check prints one loud line and passes, except under `CI=true`, where it fails.

#[macro_use]
mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use common::Worst;
use eomgen_codegen::internal::{Generated, Symbolic};
use eomgen_codegen::{ReadOptions, Scalar, Selection};
use serde_json::Value;

const STATES: usize = 50;
/// Relative to the larger of 1 and the values' magnitudes.
const TOLERANCE: f64 = 1e-9;

/// A model of `tests/data/mjcf/`: its file, the chain's tip (a body or a site) and, for a model
/// without gravity, the gravity both engines are given.
struct Case {
    file: &'static str,
    tip: &'static str,
    gravity: Option<[f64; 3]>,
}

const CASES: [Case; 4] = [
    Case { file: "dm_control/acrobot.xml", tip: "tip", gravity: None },
    Case { file: "dm_control/cartpole.xml", tip: "pole_1", gravity: None },
    Case { file: "gymnasium/pusher.xml", tip: "tips_arm", gravity: Some([0.0, 0.0, -9.81]) },
    Case { file: "eomgen/every_frame.xml", tip: "tool", gravity: None },
];

fn model(file: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/mjcf").join(file)
}

#[test]
fn mjcf_models_agree_with_mujoco() {
    let Some(python) = common::python_importing("mujoco", "MUJOCO MJCF CHECK") else { return };
    let entries = [
        Generated::ToolTransform,
        Generated::Jacobian,
        Generated::MassMatrix,
        Generated::Gravity,
        Generated::Coriolis,
        Generated::InverseDynamics,
        Generated::ForwardDynamics,
    ];
    let mut table = Vec::new();
    for case in &CASES {
        let options = ReadOptions { tip: Some(case.tip.into()), gravity: case.gravity, ..ReadOptions::default() };
        let chain = eomgen_codegen::read(&model(case.file), &options).unwrap().chain;
        let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/mujoco/reference.py");
        let mut command = Command::new(&python);
        command.arg(&script).arg(model(case.file)).arg("--joints").args(chain.joint_names());
        command.args(["--tip", case.tip, "--states", &STATES.to_string(), "--seed", "7"]);
        if let Some(gravity) = case.gravity {
            command.arg("--gravity").args(gravity.map(|g| g.to_string()));
        }
        let output = command.output().expect("the reference script runs");
        assert!(output.status.success(), "{}: {}", case.file, String::from_utf8_lossy(&output.stderr));
        let reference: Value = serde_json::from_slice(&output.stdout).expect("the script writes JSON");
        assert_eq!(chain.dof(), reference["dof"].as_u64().unwrap() as usize, "{}", case.file);
        assert_eq!(chain.gravity.to_vec(), common::json_numbers(&reference["gravity"]), "{}: gravity", case.file);
        // MuJoCo's `frictionloss`, which the script turns off, is the Coulomb friction eomgen read.
        let frictionloss = common::json_numbers(&reference["frictionloss"]);
        let coulomb: Vec<f64> = chain.joints().map(|joint| joint.row.friction.coulomb).collect();
        assert_eq!(coulomb, frictionloss, "{}: Coulomb friction against MuJoCo's frictionloss", case.file);
        let symbolic = Symbolic::of(&chain, entries);
        let mut worst: Vec<Worst> = entries.iter().map(|generated| Worst::new(generated.name(), TOLERANCE)).collect();
        for (k, state) in reference["states"].as_array().unwrap().iter().enumerate() {
            let [q, qd, qdd] = ["q", "qd", "qdd"].map(|key| common::json_numbers(&state[key]));
            let pose = &state["tip_pose"];
            let (rotation, translation) =
                (common::json_numbers(&pose["rotation"]), common::json_numbers(&pose["translation"]));
            let transform: Vec<f64> = (0..16)
                .map(|at| match (at / 4, at % 4) {
                    (3, 3) => 1.0,
                    (3, _) => 0.0,
                    (i, 3) => translation[i],
                    (i, j) => rotation[3 * i + j],
                })
                .collect();
            // MuJoCo's frictionloss is a constraint, disabled in the script: its Coulomb torque here.
            let coulomb: Vec<f64> = frictionloss.iter().zip(&qd).map(|(loss, qd)| loss * qd.signum()).collect();
            let tau: Vec<f64> =
                common::json_numbers(&state["tau"]).iter().zip(&coulomb).map(|(tau, c)| tau + c).collect();
            // MuJoCo's q̈ under `torque` is eomgen's under `torque` plus the Coulomb friction.
            let torque: Vec<f64> =
                common::json_numbers(&state["torque"]).iter().zip(&coulomb).map(|(tau, c)| tau + c).collect();
            let expected = [
                transform,
                common::json_numbers(&state["jacobian"]),
                common::json_numbers(&state["mass_matrix"]),
                common::json_numbers(&state["gravity"]),
                common::json_numbers(&state["coriolis"]),
                tau,
                common::json_numbers(&state["qacc"]),
            ];
            for ((generated, expected), worst) in entries.iter().zip(expected).zip(&mut worst) {
                let input = if *generated == Generated::ForwardDynamics { &torque } else { &qdd };
                let actual = symbolic.call(*generated, &q, &qd, input);
                worst.record(&actual, &expected, || format!("{} state {k}: q = {q:?}", case.file));
            }
        }
        let errors: Vec<String> = worst.iter().map(|worst| format!("{:.1e}", worst.error())).collect();
        table.push(format!("{:<26} {}", case.file, errors.join("  ")));
        worst.into_iter().for_each(Worst::finish);
    }
    let names: Vec<&str> = entries.iter().map(|generated| generated.name()).collect();
    println!("worst relative error against MuJoCo, {STATES} states each:\n{:<26} {}", "", names.join("  "));
    println!("{}", table.join("\n"));
}

/// The bundled `robots/acrobot.toml` and `robots/pusher.toml` are what `eomgen import` writes of
/// their MJCF models (the commands in their headers): the same chains, so the cross-checks and
/// the benchmarks of the bundled robots take two robots read from MJCF.
#[test]
fn the_bundled_mjcf_robots_are_their_imports() {
    for (bundled, case, name) in [("acrobot.toml", &CASES[0], None), ("pusher.toml", &CASES[2], Some("pusher"))] {
        let options = ReadOptions {
            tip: Some(case.tip.into()),
            gravity: case.gravity,
            name: name.map(str::to_owned),
            ..ReadOptions::default()
        };
        let imported = eomgen_codegen::read(&model(case.file), &options).unwrap().chain;
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let file = eomgen_codegen::load(&root.join("robots").join(bundled)).unwrap();
        assert_eq!(file, imported, "robots/{bundled} is not the import of {}", case.file);
    }
}

/// `eomgen import`'s TOML (`to_toml`) of an MJCF model reads back to the chain the model gave,
/// and so generates the same module, byte for byte.
#[test]
fn imported_toml_generates_the_same_module() {
    for case in &CASES {
        let options = ReadOptions { tip: Some(case.tip.into()), ..ReadOptions::default() };
        let chain = eomgen_codegen::read(&model(case.file), &options).unwrap().chain;
        let label = Path::new("robot");
        let read_back = eomgen_codegen::parse(&eomgen_codegen::to_toml(&chain), label).unwrap();
        assert_eq!(read_back, chain, "{}", case.file);
        if case.file != "gymnasium/pusher.xml" {
            let [a, b] =
                [&chain, &read_back].map(|chain| eomgen_codegen::generate(chain, label, Scalar::F64, Selection::ALL));
            assert!(a == b, "{}: the imported TOML generates other bytes", case.file);
        }
    }
}
