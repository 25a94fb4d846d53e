//! The bundled robots (`robots/*.toml` at the workspace root) load, pass `eomgen check`, and
//! reproduce the published numbers they were built from.

use std::f64::consts::PI;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

use eomgen_codegen::Loaded;
use eomgen_runtime::chain::Chain;
use eomgen_runtime::reference;

fn workspace() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("codegen sits in the workspace")
}

fn robots() -> Vec<PathBuf> {
    let mut robots: Vec<PathBuf> = fs::read_dir(workspace().join("robots"))
        .unwrap()
        .map(|entry| entry.unwrap().path())
        .filter(|path| path.extension().is_some_and(|e| e == "toml"))
        .collect();
    robots.sort();
    robots
}

fn robot(name: &str) -> Chain {
    let path = workspace().join("robots").join(format!("{name}.toml"));
    eomgen_codegen::load(&path).unwrap_or_else(|error| panic!("{error}"))
}

#[test]
fn every_robot_loads_and_is_named_after_its_file() {
    let robots = robots();
    for name in ["lab_2dof", "paper_2dof", "planar_3r", "polar_rp", "gantry_prr", "chain_6r"] {
        assert!(robots.iter().any(|path| path.ends_with(format!("{name}.toml"))), "robots/{name}.toml is missing");
    }
    for path in &robots {
        let chain = eomgen_codegen::load(path).unwrap_or_else(|error| panic!("{error}"));
        assert_eq!(Some(chain.name.as_str()), path.file_stem().and_then(|s| s.to_str()));
        assert!(chain.dof() > 0);
    }
}

#[test]
fn every_robot_passes_check_on_the_command_line() {
    for path in robots() {
        let relative = path.strip_prefix(workspace()).unwrap();
        let output = Command::new(env!("CARGO_BIN_EXE_eomgen"))
            .arg("check")
            .arg(relative)
            .current_dir(workspace())
            .output()
            .unwrap();
        let stdout = String::from_utf8_lossy(&output.stdout);
        assert_eq!(output.status.code(), Some(0), "{}: {output:?}", relative.display());
        // Standard error holds the description's warnings (of the inconsistent bodies it
        // accepts), and nothing else.
        let Loaded { chain, warnings, .. } = eomgen_codegen::read(&path, &Default::default()).unwrap();
        let warnings: String = warnings.iter().map(|warning| format!("{warning}\n\n")).collect();
        let warnings = warnings.replace(&format!("{}/", workspace().display()), "");
        assert_eq!(String::from_utf8_lossy(&output.stderr), warnings, "{}", relative.display());
        let name = path.file_stem().unwrap().to_string_lossy();
        assert!(stdout.starts_with(&format!("robot       {name}\n")), "{stdout}");
        assert!(stdout.contains(&format!("\napi         {}\n", chain.api.name())), "{stdout}");
    }
}

/// What `eomgen check {robot}` prints, run in the workspace root; it must succeed.
fn check(robot: &str) -> String {
    let output =
        Command::new(env!("CARGO_BIN_EXE_eomgen")).args(["check", robot]).current_dir(workspace()).output().unwrap();
    assert_eq!(output.status.code(), Some(0), "{output:?}");
    String::from_utf8_lossy(&output.stdout).into_owned()
}

#[test]
fn check_summarises_the_robot() {
    assert_eq!(
        check("robots/gantry_prr.toml"),
        "robot       gantry_prr\n\
         convention  standard (distal): Rz(theta) Tz(d) Tx(a) Rx(alpha)\n\
         dof         3 (P R R)\n\
         joints      joint1, joint2, joint3\n\
         rows        4 (F P R R)\n\
         total mass  4.8 kg\n\
         gravity     [0, -9.81, 0] m/s²\n\
         planar      yes\n\
         api         planar\n"
    );
}

#[test]
fn check_says_which_row_makes_a_chain_spatial() {
    let stdout = check("codegen/tests/warnings/puma560_arm.toml");
    let tail = stdout.split_once("\nplanar      ").map(|(_, tail)| tail).unwrap_or_default();
    assert_eq!(
        tail,
        "no (row 2 (revolute) makes the chain spatial: its axis tilts out of the base z direction, to which a \
         planar chain's revolute axes stay parallel (its axis is [0.000, -1.000, 0.000] in the base frame))\n\
         api         spatial\n",
        "{stdout}"
    );
}

fn deg(degrees: f64) -> f64 {
    degrees * (PI / 180.0)
}

/// The lab report's forward kinematics (tests/data/lab_2dof_fk.json): θ1, θ2 in degrees,
/// then x, y in m and φ in degrees.
const LAB_FK: [[f64; 5]; 8] = [
    [0.0, 0.0, 0.6000000000000001, 0.0, 0.0],
    [30.0, 45.0, 0.3981739705342797, 0.39318516525781366, 75.0],
    [90.0, 0.0, 3.67394039744206e-17, 0.6000000000000001, 90.0],
    [45.0, 90.0, 0.14142135623730956, 0.42426406871192857, 135.0],
    [120.0, 60.0, -0.3999999999999999, 0.3464101615137755, 180.0],
    [180.0, 180.0, -0.2, 0.0, 360.0],
    [10.0, 170.0, 0.1939231012048832, 0.06945927106677216, 180.0],
    [60.0, 120.0, 5.551115123125783e-17, 0.34641016151377546, 180.0],
];

#[test]
fn lab_2dof_reproduces_the_reports_forward_kinematics() {
    let chain = robot("lab_2dof");
    assert_eq!(chain.rows[0].limits, Some([0.0, PI]));
    let mut worst: f64 = 0.0;
    for [t1, t2, x, y, phi] in LAB_FK {
        let pose = reference::tool_pose(&chain, &[deg(t1), deg(t2)]);
        // φ is an angle: compare it modulo a turn.
        let dphi = (pose.phi - deg(phi)).sin().abs();
        worst = worst.max((pose.x - x).abs()).max((pose.y - y).abs()).max(dphi);
    }
    println!("lab_2dof: worst FK error {worst:e}");
    assert!(worst < 1e-12, "worst FK error {worst:e}");
}

/// The paper's samples (tests/data/paper_2dof_torques.json), in degrees, and the torques
/// of the same model computed independently to full precision, N·m.
const PAPER_THETA1: [f64; 5] = [9.36, 31.68, 58.32, 80.64, 90.0];
const PAPER_OMEGA1: [f64; 5] = [17.28, 25.9151, 25.9265, 17.3284, 0.107];
const PAPER_ALPHA1: [f64; 5] =
    [12.95999999967, 4.33954069600863, -4.29372185015424, -12.8952639685857, -21.5136000001924];
const PAPER_TAU1: [f64; 5] =
    [0.04375811019487343, 0.03916918471885295, 0.02829493822630976, 0.01624222136562336, 0.01081582197028376];
const PAPER_TAU2: [f64; 5] =
    [0.01099176839281649, 0.01095525369919325, 0.01093046967247887, 0.01094307097562824, 0.01096149729339843];

#[test]
fn paper_2dof_reproduces_the_independent_torques() {
    let chain = robot("paper_2dof");
    let mut worst: f64 = 0.0;
    for k in 0..5 {
        // θ2 = −θ1 throughout the trajectory.
        let q = [deg(PAPER_THETA1[k]), -deg(PAPER_THETA1[k])];
        let qd = [deg(PAPER_OMEGA1[k]), -deg(PAPER_OMEGA1[k])];
        let qdd = [deg(PAPER_ALPHA1[k]), -deg(PAPER_ALPHA1[k])];
        let tau = reference::inverse_dynamics(&chain, &q, &qd, &qdd);
        worst = worst.max((tau[0] - PAPER_TAU1[k]).abs()).max((tau[1] - PAPER_TAU2[k]).abs());
    }
    println!("paper_2dof: worst torque error {worst:e} N·m");
    assert!(worst < 1e-12, "worst torque error {worst:e} N·m");
}

#[test]
fn the_polar_and_gantry_arms_move_as_their_comments_say() {
    let polar = robot("polar_rp");
    for (q1, q2) in [(0.0, 0.5), (0.7, 0.3), (-2.0, 0.65)] {
        let pose = reference::tool_pose(&polar, &[q1, q2]);
        let expected = [q2 * f64::cos(q1), q2 * f64::sin(q1), q1];
        for (got, want) in [pose.x, pose.y, pose.phi].into_iter().zip(expected) {
            assert!((got - want).abs() < 1e-12, "polar_rp at ({q1}, {q2}): {pose:?}");
        }
    }
    let gantry = robot("gantry_prr");
    for (s, q2, q3) in [(0.0, 0.0, 0.0), (0.3, 0.5, -1.0), (-0.4, 2.0, 1.0)] {
        let pose = reference::tool_pose(&gantry, &[s, q2, q3]);
        let expected = [
            s + 0.35 * f64::cos(q2) + 0.25 * f64::cos(q2 + q3),
            0.35 * f64::sin(q2) + 0.25 * f64::sin(q2 + q3),
            q2 + q3,
        ];
        for (got, want) in [pose.x, pose.y, pose.phi].into_iter().zip(expected) {
            assert!((got - want).abs() < 1e-12, "gantry_prr at ({s}, {q2}, {q3}): {pose:?}");
        }
    }
}

/// The seed paper's 3-DOF planar arm (`robots/paper_3dof_planar.toml`): its links are the paper's
/// hollow boxes (links 1 and 3 15 × 15 × 1 mm, link 2 13 × 13 × 1 mm; shared/seeds/001, its
/// "3DOF Planar Manipulator") at 2571 kg/m³, so each mass is the box's wall area times its
/// length times the density, and a stretched arm's gravity torque at joint 1 is the links'
/// weights at their mid-lengths.
#[test]
fn paper_3dof_planar_is_the_papers_boxes() {
    let chain = robot("paper_3dof_planar");
    let density = 2571.0;
    let wall_area = |side: f64| side * side - (side - 0.002) * (side - 0.002);
    let expected = [(0.130, 0.015), (0.132, 0.013), (0.130, 0.015)].map(|(l, side)| (l, wall_area(side) * l * density));
    let mut arm_moment = 0.0;
    let mut reach = 0.0;
    for (row, &(length, mass)) in chain.rows.iter().zip(&expected) {
        let link = row.link.as_ref().expect("every link has a body");
        approx::assert_relative_eq!(link.mass, mass, max_relative = 1e-12);
        approx::assert_relative_eq!(row.dh().unwrap().a, length, max_relative = 1e-15);
        arm_moment += mass * (reach + length / 2.0);
        reach += length;
    }
    let g = reference::gravity(&chain, &[0.0; 3]);
    approx::assert_relative_eq!(g[0], 9.81 * arm_moment, max_relative = 1e-12);
    println!("paper_3dof_planar: masses {:?} kg, g1 at q = 0 {:.6e} N·m", expected.map(|(_, m)| m), g[0]);
}
