//! The PUMA 560 against published numbers and an independent toolbox, and the same robot in
//! both DH conventions.
//!
//! Sources (each file in `tests/data/` says where its numbers come from):
//! - `puma560_published.json`: `gravload` and `inertia` at the nominal pose `qn` as printed by
//!   RTSX, the Scilab port of Corke's toolbox (online help pages `gravload` and `inertia`, whose
//!   figures cite Corke, *Robotics, Vision and Control*, pp. 194–195), to 7 digits.
//! - `puma560_rtb.json`: Corke's Robotics Toolbox for Python 1.5.0 (`roboticstoolbox-python`,
//!   `DHRobot` built from `robots/puma560.toml`, its C extension) at five states: `fkine`,
//!   `jacob0`, `inertia`, `coriolis` (C q̇), `gravload`, `rne` (τ with friction and armature).
//!   The description's kinematics and inertias are Corke's `models.DH.Puma560` (Corke and
//!   Armstrong-Helouvry 1994; Armstrong, Khatib and Burdick 1986), its Coulomb friction the mean
//!   of the toolbox's asymmetric pair (see the file's comments).

mod common;

use common::{Worst, random_state};
use eomgen::robots::{puma560, puma560_modified};
use eomgen_runtime::{Dynamics, Kinematics};
use rand::SeedableRng;
use rand::rngs::SmallRng;
use serde_json::Value;

fn data(file: &str) -> Value {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data").join(file);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).expect("the data is JSON")
}

fn joints(value: &Value) -> [f64; puma560::DOF] {
    let values = common::json_numbers(value);
    std::array::from_fn(|i| values[i])
}

/// Each printed digit reproduced: the difference is at most half a unit of the last digit
/// printed (5e-8 for M's 7 decimals, and for g's 7 significant digits at most 5e-6).
#[test]
fn gravity_and_mass_matrix_at_the_nominal_pose_match_the_printed_values() {
    let published = data("puma560_published.json");
    let sources = published["sources"].as_array().expect("a list of sources");
    let source = |key: &str| sources.iter().find(|s| s["key"] == key).unwrap_or_else(|| panic!("no {key}"));
    let (gravload, inertia) = (source("gravload"), source("inertia"));
    let qn = joints(&gravload["q"]);
    assert_eq!(joints(&inertia["q"]), qn);

    let mut worst_fraction: f64 = 0.0;
    for (j, (got, printed)) in puma560::gravity(&qn).iter().zip(common::json_numbers(&gravload["printed"])).enumerate()
    {
        // Seven significant digits (or 7 decimals for a printed 0): half a unit of the last.
        let half_unit = if printed == 0.0 { 5e-8 } else { 0.5 * 10f64.powi(printed.abs().log10().floor() as i32 - 6) };
        let fraction = (got - printed).abs() / half_unit;
        assert!(fraction <= 1.0, "g{}(qn) = {got}, printed {printed}: off by {fraction} half-units", j + 1);
        worst_fraction = worst_fraction.max(fraction);
    }
    println!("g(qn) vs RTSX gravload: worst difference {worst_fraction:.3} of half a unit of the last printed digit");

    let mut mass = Worst::new("M(qn) vs RTSX inertia (7 decimals)", 5e-8);
    let m = puma560::mass_matrix(&qn);
    mass.record(&m.iter().flatten().copied().collect::<Vec<_>>(), &common::json_numbers(&inertia["printed"]), || {
        "M(qn)".into()
    });
    mass.finish();
}

#[test]
fn generated_code_matches_corkes_toolbox_at_five_states() {
    let toolbox = data("puma560_rtb.json");
    assert_eq!(toolbox["versions"]["roboticstoolbox_python"], "1.5.0");
    let mut worst = [
        Worst::new("tool_transform vs fkine", 1e-12),
        Worst::new("jacobian vs jacob0", 1e-12),
        Worst::new("mass_matrix vs inertia", 1e-12),
        Worst::new("coriolis vs coriolis(q, qd) qd", 1e-12),
        Worst::new("gravity vs gravload", 1e-11),
        Worst::new("inverse_dynamics vs rne", 1e-11),
    ];
    for state in toolbox["states"].as_array().expect("a list of states") {
        let (q, qd, qdd) = (joints(&state["q"]), joints(&state["qd"]), joints(&state["qdd"]));
        let case = || format!("{} at q = {q:?}", state["label"]);
        let flat = |rows: &[[f64; puma560::DOF]]| rows.iter().flatten().copied().collect::<Vec<_>>();
        worst[0].record(&puma560::tool_transform(&q).concat(), &common::json_numbers(&state["fkine"]), case);
        worst[1].record(&flat(&puma560::jacobian(&q)), &common::json_numbers(&state["jacob0"]), case);
        worst[2].record(&flat(&puma560::mass_matrix(&q)), &common::json_numbers(&state["inertia"]), case);
        worst[3].record(&puma560::coriolis(&q, &qd), &common::json_numbers(&state["coriolis"]), case);
        worst[4].record(&puma560::gravity(&q), &common::json_numbers(&state["gravload"]), case);
        worst[5].record(&puma560::inverse_dynamics(&q, &qd, &qdd), &common::json_numbers(&state["rne"]), case);
    }
    for w in worst {
        w.finish();
    }
}

/// Craig's modified frames are other frames on the same bodies: the joint-space dynamics are
/// the same functions of (q, q̇, q̈), and so is the tool's motion.
#[test]
fn standard_and_modified_dh_give_the_same_robot() {
    const N: usize = puma560::DOF;
    let arr = |v: &[f64]| -> [f64; N] { std::array::from_fn(|i| v[i]) };
    let mut rng = SmallRng::seed_from_u64(0x9a5a_0560);
    let mut worst: Vec<Worst> = [
        "mass_matrix",
        "coriolis",
        "gravity",
        "inverse_dynamics",
        "forward_dynamics",
        "tool position",
        "kinetic_energy",
    ]
    .into_iter()
    .map(|name| Worst::new(name, 1e-9))
    .collect();
    for _ in 0..200 {
        let (q, qd, qdd) = random_state(&mut rng, N);
        let (q, qd, qdd) = (arr(&q), arr(&qd), arr(&qdd));
        let case = || format!("q = {q:?}, qd = {qd:?}, qdd = {qdd:?}");
        let flat = |m: [[f64; N]; N]| m.concat();
        worst[0].record(&flat(puma560_modified::mass_matrix(&q)), &flat(puma560::mass_matrix(&q)), case);
        worst[1].record(&puma560_modified::coriolis(&q, &qd), &puma560::coriolis(&q, &qd), case);
        worst[2].record(&puma560_modified::gravity(&q), &puma560::gravity(&q), case);
        let tau = puma560::inverse_dynamics(&q, &qd, &qdd);
        worst[3].record(&puma560_modified::inverse_dynamics(&q, &qd, &qdd), &tau, case);
        worst[4].record(&puma560_modified::forward_dynamics(&q, &qd, &tau), &qdd, case);
        let (a, b) = (puma560::Puma560::tool_pose(&q), puma560_modified::Puma560Modified::tool_pose(&q));
        worst[5].record(&b.position, &a.position, case);
        let energy = |t: f64| [t];
        worst[6].record(
            &energy(puma560_modified::kinetic_energy(&q, &qd)),
            &energy(puma560::Puma560::kinetic_energy(&q, &qd)),
            case,
        );
    }
    for w in worst {
        w.finish();
    }
}
