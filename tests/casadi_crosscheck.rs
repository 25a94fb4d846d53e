//! An independent cross-check against CasADi (`tests/casadi/eomgen_casadi.py`) that shares only
//! the description file with eomgen: the script reads the TOML itself, builds the frames and the
//! Lagrangian in CasADi and differentiates it, and takes the joint wrenches from a Newton–Euler
//! force pass of its own. Compared: every bundled robot's generated code,
//! and the derived equations (`Symbolic`) of random chains and of URDF robots and MJCF models (as
//! origin rows) written out as description files.
//!
//! Needs a Python with CasADi in `EOMGEN_PYTHON`:
//!
//! ```text
//! export EOMGEN_PYTHON=$(scripts/casadi-env.sh | tail -n1)
//! cargo test --test casadi_crosscheck -- --nocapture
//! ```
//!
//! Without it the test prints one loud line and passes, except under `CI=true`, where it fails.

#[macro_use]
mod common;

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use common::{Worst, angle_difference, random_chain, random_spatial_chain, random_state, to_toml, tool_wrench};
use eomgen_codegen::internal::Generated;
use eomgen_codegen::internal::Symbolic;
use eomgen_runtime::chain::{Api, Chain};
use rand::SeedableRng;
use rand::rngs::SmallRng;
use serde_json::{Value, json};

const RANDOM_CHAINS: usize = 60;
/// Random spatial chains (1–7 rows, every row kind, both conventions), against the derived graphs.
const RANDOM_SPATIAL_CHAINS: usize = 40;
const STATES: usize = 25;
const TOLERANCE: f64 = 1e-9;
/// The forward dynamics' derivatives are `M⁻¹` times those of the torques, so the two sides'
/// rounding grows with `M`'s conditioning: on a random chain of three prismatic joints with
/// light bodies (`random_54`) they differ by 1.8e-9.
const FORWARD_DERIVATIVES_TOLERANCE: f64 = 1e-8;

/// The functions compared and the script's key for each, in the order of [`Quantities`]'s
/// fields (the joint wrenches from the script's Newton–Euler force pass, the rest from its
/// Lagrangian; the `_loaded` entries at the tests' load, `common::TOOL_WRENCH`; the
/// derivatives by its automatic differentiation, forward dynamics' with the third input as `τ`).
const COMPARED: [(Generated, Key); 14] = [
    (Generated::ToolPose, Key::Planar("tool_pose")),
    (Generated::ToolTransform, Key::Both("tool_transform")),
    (Generated::Jacobian, Key::Each { planar: "jacobian", spatial: "jacobian6" }),
    (Generated::JacobianDotQd, Key::Each { planar: "jacobian_dot_qd", spatial: "jacobian6_dot_qd" }),
    (Generated::MassMatrix, Key::Both("mass_matrix")),
    (Generated::Coriolis, Key::Both("coriolis")),
    (Generated::Gravity, Key::Both("gravity")),
    (Generated::InverseDynamics, Key::Both("tau")),
    (Generated::InverseDynamicsLoaded, Key::Both("tau_loaded")),
    (Generated::JointWrenches, Key::Both("joint_wrenches")),
    (Generated::JointWrenchesLoaded, Key::Both("joint_wrenches_loaded")),
    (Generated::InverseDynamicsDerivatives, Key::Both("inverse_dynamics_derivatives")),
    (Generated::ForwardDynamicsDerivatives, Key::Both("forward_dynamics_derivatives")),
    (Generated::Regressor, Key::Both("regressor")),
];

/// The script's key for an entry, by the module's API (a spatial module's tool pose is compared
/// through its transform).
#[derive(Clone, Copy)]
enum Key {
    Planar(&'static str),
    Both(&'static str),
    Each { planar: &'static str, spatial: &'static str },
}

impl Key {
    fn of(self, api: Api) -> Option<&'static str> {
        match (self, api) {
            (Key::Planar(key), Api::Planar) | (Key::Both(key), _) | (Key::Each { planar: key, .. }, Api::Planar) => {
                Some(key)
            }
            (Key::Each { spatial: key, .. }, Api::Spatial) => Some(key),
            (Key::Planar(_), Api::Spatial) => None,
        }
    }
}

/// Every quantity at one state, matrices flattened row-major; the planar tool pose is
/// `[x, y, φ]`; an entry the API does not compare is empty.
struct Quantities([Vec<f64>; COMPARED.len()]);

type Evaluate = Box<dyn Fn(&[f64], &[f64], &[f64]) -> Quantities>;

/// One description file, its states, and eomgen's side of the comparison.
struct Case {
    /// The generated module's interface, which says what is compared.
    api: Api,
    /// What the failure messages call it: the robot and the description file.
    label: String,
    path: PathBuf,
    states: Vec<(Vec<f64>, Vec<f64>, Vec<f64>)>,
    eomgen: Evaluate,
}

/// A bundled robot's case: its description in `robots/` and its generated module.
macro_rules! bundled {
    ($name:ident, $api:expr, $rng:expr) => {{
        const N: usize = eomgen::robots::$name::DOF;
        const API: Api = $api;
        let call = call_generated!($name);
        let arr = |v: &[f64]| -> [f64; N] { std::array::from_fn(|i| v[i]) };
        let eomgen: Evaluate = Box::new(move |q, qd, qdd| {
            Quantities(COMPARED.map(|(entry, key)| {
                let mut out = Vec::new();
                if key.of(API).is_some() {
                    call(entry, &arr(q), &arr(qd), &arr(qdd), &mut out);
                }
                out
            }))
        });
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("robots").join(concat!(stringify!($name), ".toml"));
        Case {
            api: API,
            label: format!("{} (generated code, {})", stringify!($name), path.display()),
            path,
            states: (0..STATES).map(|_| random_state($rng, N)).collect(),
            eomgen,
        }
    }};
}

/// Random chains written as description files, checked against the derived equations.
fn random_cases(rng: &mut SmallRng) -> Vec<Case> {
    let planar = (0..RANDOM_CHAINS).map(|k| (format!("random_{k:02}"), random_chain(rng)));
    let planar: Vec<(String, Chain)> = planar.collect();
    let spatial = (0..RANDOM_SPATIAL_CHAINS).map(|k| (format!("random_spatial_{k:02}"), random_spatial_chain(rng)));
    let spatial: Vec<(String, Chain)> = spatial.collect();
    described_cases(planar.into_iter().chain(spatial).collect(), rng)
}

/// Robots read from URDF files (`tests/data/urdf/`) and MJCF models (`tests/data/mjcf/`), written
/// as description files of origin rows (what `eomgen import` writes), checked against the derived
/// equations.
fn tree_cases(rng: &mut SmallRng) -> Vec<Case> {
    let robots = [
        ("urdf/ur5.urdf", Some("base_link"), "tool0"),
        ("urdf/kinova.urdf", Some("base"), "j2s6s200_end_effector"),
        ("urdf/double_pendulum.urdf", Some("base_link"), "link2"),
        ("urdf/talos.urdf", Some("torso_2_link"), "arm_left_7_link"),
        ("mjcf/dm_control/acrobot.xml", None, "tip"),
        ("mjcf/dm_control/cartpole.xml", None, "pole_1"),
        ("mjcf/eomgen/every_frame.xml", None, "tool"),
    ];
    let chains = robots.map(|(file, base, tip)| {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data").join(file);
        let options =
            eomgen_codegen::ReadOptions { base: base.map(str::to_owned), tip: Some(tip.into()), ..Default::default() };
        let chain = eomgen_codegen::read(&path, &options).unwrap().chain;
        let format = file.split('/').next().unwrap_or_default();
        (format!("{format}_{}", chain.name), chain)
    });
    described_cases(chains.into(), rng)
}

/// Chains written as description files, checked against the derived equations.
fn described_cases(chains: Vec<(String, Chain)>, rng: &mut SmallRng) -> Vec<Case> {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("casadi_crosscheck");
    std::fs::create_dir_all(&dir).unwrap();
    chains
        .into_iter()
        .map(|(name, mut chain)| {
            chain.name = name;
            let path = dir.join(format!("{}.toml", chain.name));
            std::fs::write(&path, to_toml(&chain)).unwrap();
            let dof = chain.dof();
            let symbolic = Symbolic::new(&chain);
            let api = chain.api;
            let eomgen: Evaluate = Box::new(move |q, qd, qdd| {
                Quantities(COMPARED.map(|(entry, key)| match key.of(api) {
                    Some(_) => symbolic.call_loaded(entry, q, qd, qdd, &tool_wrench()),
                    None => Vec::new(),
                }))
            });
            Case {
                api,
                label: format!("{} (symbolic, {})", chain.name, path.display()),
                path,
                states: (0..STATES).map(|_| random_state(rng, dof)).collect(),
                eomgen,
            }
        })
        .collect()
}

/// Runs the script once on every case; its results, per case, per state.
fn run_casadi(python: &str, cases: &[Case]) -> Vec<Vec<Value>> {
    let request = json!({
        "cases": cases.iter().map(|case| json!({
            "description": case.path,
            "states": case.states.iter().map(|(q, qd, qdd)| {
                json!({"q": q, "qd": qd, "qdd": qdd, "tool_wrench": tool_wrench()})
            }).collect::<Vec<_>>(),
        })).collect::<Vec<_>>(),
    });
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/casadi/eomgen_casadi.py");
    let mut child = Command::new(python)
        .arg(&script)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap_or_else(|e| panic!("cannot run {python} {}: {e}", script.display()));
    // The script reads all of its input before it writes anything.
    child.stdin.take().unwrap().write_all(request.to_string().as_bytes()).unwrap();
    let output = child.wait_with_output().unwrap();
    assert!(
        output.status.success(),
        "{} failed ({}):\n{}",
        script.display(),
        output.status,
        String::from_utf8_lossy(&output.stderr)
    );
    let response: Value = serde_json::from_slice(&output.stdout).expect("the script writes JSON");
    let results: Vec<Vec<Value>> = serde_json::from_value(response["results"].clone()).expect("results per case");
    assert_eq!(results.len(), cases.len(), "one result list per case");
    results
}

#[test]
fn casadi_agrees() {
    let Some(python) = common::python_importing("casadi", "CASADI CROSS-CHECK") else {
        return;
    };
    let started = std::time::Instant::now();
    let mut rng = SmallRng::seed_from_u64(0xca5a_d104);
    let mut cases = vec![
        bundled!(lab_2dof, Api::Planar, &mut rng),
        bundled!(paper_2dof, Api::Planar, &mut rng),
        bundled!(planar_3r, Api::Planar, &mut rng),
        bundled!(polar_rp, Api::Planar, &mut rng),
        bundled!(gantry_prr, Api::Planar, &mut rng),
        bundled!(cart_pole, Api::Planar, &mut rng),
        bundled!(chain_6r, Api::Planar, &mut rng),
        bundled!(paper_3dof_planar, Api::Planar, &mut rng),
        bundled!(paper_3dof_spatial, Api::Spatial, &mut rng),
        bundled!(scara, Api::Spatial, &mut rng),
        bundled!(scara_screw, Api::Spatial, &mut rng),
        bundled!(panda, Api::Spatial, &mut rng),
        bundled!(panda_urdf, Api::Spatial, &mut rng),
        bundled!(ur5, Api::Spatial, &mut rng),
        bundled!(acrobot, Api::Spatial, &mut rng),
        bundled!(pusher, Api::Spatial, &mut rng),
        bundled!(puma560, Api::Spatial, &mut rng),
        bundled!(puma560_modified, Api::Spatial, &mut rng),
        bundled!(stanford, Api::Spatial, &mut rng),
    ];
    cases.extend(random_cases(&mut rng));
    cases.extend(tree_cases(&mut rng));

    let results = run_casadi(&python, &cases);
    let mut worst = COMPARED.map(|(entry, _)| {
        let tolerance =
            if entry == Generated::ForwardDynamicsDerivatives { FORWARD_DERIVATIVES_TOLERANCE } else { TOLERANCE };
        Worst::new(entry.name(), tolerance)
    });
    for (case, results) in cases.iter().zip(&results) {
        assert_eq!(results.len(), case.states.len(), "{}: one result per state", case.label);
        for ((q, qd, qdd), result) in case.states.iter().zip(results) {
            let Quantities(mut ours) = (case.eomgen)(q, qd, qdd);
            let mut theirs = COMPARED
                .map(|(_, key)| key.of(case.api).map_or_else(Vec::new, |key| common::json_numbers(&result[key])));
            if case.api == Api::Planar {
                // φ modulo 2π.
                ours[0][2] = angle_difference(ours[0][2], theirs[0][2]);
                theirs[0][2] = 0.0;
            }
            for (k, w) in worst.iter_mut().enumerate() {
                let case = || {
                    format!(
                        "{}: {} (eomgen = actual, CasADi = expected) at q = {q:?}, qd = {qd:?}, qdd = {qdd:?}",
                        case.label,
                        COMPARED[k].0.name()
                    )
                };
                w.record(&ours[k], &theirs[k], case);
            }
        }
    }
    let states: usize = cases.iter().map(|case| case.states.len()).sum();
    println!("CasADi cross-check: {} descriptions, {states} states, {:.2?}", cases.len(), started.elapsed());
    for w in worst {
        w.finish();
    }
}
