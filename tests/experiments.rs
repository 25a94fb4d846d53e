//! The seed experiments end to end, on the bundled robots' generated code: energy conservation
//! of unactuated simulations, computed-torque tracking of the paper's trajectory, the paper arm
//! rebuilt from its tube geometry, and the five examples run on a short horizon.
//!
//! Each example's work is a `run(out_dir, short)` function in `examples/support/`, which the
//! example's `main` calls and which is included here as a module: this test runs exactly what
//! `cargo run --example … -- --short` runs, without a second cargo build.

#[path = "../examples/support/arm_pose.rs"]
mod arm_pose;
#[path = "../examples/support/balance.rs"]
mod balance;
#[path = "../examples/support/figures.rs"]
mod figures;
#[path = "../examples/support/lab_fk.rs"]
mod lab_fk;
#[path = "../examples/support/paper_3dof.rs"]
mod paper_3dof;
#[path = "../examples/support/paper_torques.rs"]
mod paper_torques;

use std::f64::consts::FRAC_PI_2;
use std::fs;
use std::path::{Path, PathBuf};

use eomgen::robots::{chain_6r, gantry_prr, lab_2dof, paper_2dof, planar_3r, polar_rp};
use eomgen_runtime::Dynamics;
use eomgen_runtime::control::ComputedTorque;
use eomgen_runtime::geometry::Shape;
use eomgen_runtime::integrate::{State, rk4, rk4_with};
use eomgen_runtime::trajectory::{Segment, Trajectory};

/// The friction torques of `R` at `state`: what `inverse_dynamics` adds to `C q̇ + g` at rest
/// acceleration (the generated code has no separate friction function).
fn friction<R: Dynamics<N>, const N: usize>(state: &State<N>) -> [f64; N] {
    let total = R::inverse_dynamics(&state.q, &state.qd, &[0.0; N]);
    let (coriolis, gravity) = (R::coriolis(&state.q, &state.qd), R::gravity(&state.q));
    std::array::from_fn(|j| total[j] - coriolis[j] - gravity[j])
}

/// Simulates `robot` unactuated and frictionless (its friction is given back as a torque at every
/// RK4 stage) for 10 s at step `h` from rest at `q0`; returns the largest change of `T + V`
/// relative to the energy the motion exchanges, the largest kinetic energy reached, and the
/// fastest joint speed.
fn energy_drift<R: Dynamics<N> + Copy, const N: usize>(robot: R, q0: [f64; N], h: f64) -> Drift {
    let mut state = State::at_rest(q0);
    let start = state.energy(robot);
    let (mut worst, mut largest_kinetic, mut fastest): (f64, f64, f64) = (0.0, 0.0, 0.0);
    for _ in 0..(10.0 / h).round() as usize {
        state = rk4_with(robot, &state, h, |_, x| friction::<R, N>(x));
        worst = worst.max((state.energy(robot) - start).abs());
        largest_kinetic = largest_kinetic.max(R::kinetic_energy(&state.q, &state.qd));
        fastest = state.qd.iter().fold(fastest, |m, v| m.max(v.abs()));
    }
    Drift { relative: worst / largest_kinetic, absolute: worst, largest_kinetic, fastest }
}

struct Drift {
    relative: f64,
    absolute: f64,
    largest_kinetic: f64,
    fastest: f64,
}

/// The configuration of `chain_6r` with every link's x axis at `directions` (rad from base x),
/// from its generated `link_poses`: each link's direction is ± the sum of the joint angles up to
/// it plus offsets, so one correction per joint, base first, sets it exactly.
fn chain_6r_pointing(directions: [f64; 6]) -> [f64; 6] {
    let mut q = [0.0; 6];
    for k in 0..6 {
        let direction = |q: &[f64; 6]| chain_6r::link_poses(q)[k].phi;
        let mut turned = q;
        turned[k] += 1.0;
        let sign = direction(&turned) - direction(&q);
        q[k] += (directions[k] - direction(&q)) / sign;
    }
    q
}

#[test]
fn rk4_keeps_the_energy_of_every_bundled_robot_over_10_s() {
    // Released from rest 0.4 and 0.3 rad away from hanging straight down: each arm swings
    // through its whole range of configurations' dynamics at moderate speeds. (The polar arm's
    // rod slides outward under gravity as it swings; the gantry's carriage rocks under the arm.)
    let down = -FRAC_PI_2;
    let chain_6r_down = [0.4, 0.3, 0.2, 0.1, 0.0, -0.1].map(|d| down + d);
    let pointing = chain_6r::link_poses(&chain_6r_pointing(chain_6r_down));
    for (pose, direction) in pointing.iter().zip(chain_6r_down) {
        assert!((pose.phi - direction).abs() < 1e-12, "{} vs {direction}", pose.phi);
    }
    let swings = [
        ("lab_2dof", energy_drift(lab_2dof::Lab2dof, [down + 0.4, 0.3], 1e-3)),
        ("paper_2dof", energy_drift(paper_2dof::Paper2dof, [down + 0.4, 0.3], 1e-3)),
        ("planar_3r", energy_drift(planar_3r::Planar3r, [down + 0.4, 0.3, -0.3], 1e-3)),
        ("polar_rp", energy_drift(polar_rp::PolarRp, [down + 0.4, 0.4], 1e-3)),
        ("gantry_prr", energy_drift(gantry_prr::GantryPrr, [0.0, down + 0.4, 0.3], 1e-3)),
        ("chain_6r", energy_drift(chain_6r::Chain6r, chain_6r_pointing(chain_6r_down), 1e-3)),
    ];
    println!("unactuated, frictionless, RK4 at 1 ms for 10 s, released near hanging:");
    println!("  robot        max |Δ(T + V)| (J)   max T (J)     fastest (rad/s, m/s)   drift / max T");
    for (name, drift) in &swings {
        println!(
            "  {name:<12} {:<20.3e} {:<13.4e} {:<22.2} {:.2e}",
            drift.absolute, drift.largest_kinetic, drift.fastest, drift.relative
        );
    }
    for (name, drift) in &swings {
        assert!(drift.relative < 1e-6, "{name}: energy drift {:.2e} of the largest kinetic energy", drift.relative);
    }
}

#[test]
fn energy_drift_from_a_generic_release_is_rk4_truncation() {
    // Released from rest at 0.3 + 0.4 j rad the light and the long chains tumble chaotically
    // (joint speeds up to hundreds of rad/s): 1 ms is then coarse, but the drift falls at RK4's
    // order as the step halves, so it is the integrator's, not a mismatch between the generated
    // mass matrix, Coriolis, gravity and energies (which would not fall with the step).
    fn check<R: Dynamics<N> + Copy, const N: usize>(name: &str, robot: R) {
        let q0 = std::array::from_fn(|j| 0.3 + 0.4 * j as f64);
        let (coarse, fine) = (energy_drift(robot, q0, 1e-3), energy_drift(robot, q0, 5e-4));
        let order = (coarse.absolute / fine.absolute).log2();
        println!("  {name:<12} {:<12.2e} {:<12.2e} {order:<6.1} {:.0}", coarse.relative, fine.relative, coarse.fastest);
        if coarse.relative > 1e-10 {
            assert!(order > 3.0, "{name}: the drift falls from {:.2e} to {:.2e} only", coarse.absolute, fine.absolute);
        }
        assert!(fine.relative < 1e-4, "{name}: {:.2e}", fine.relative);
    }
    println!("released from rest at 0.3 + 0.4 j, 10 s: drift / max T at 1 ms and 0.5 ms");
    println!("  robot        1 ms         0.5 ms       order  fastest (rad/s)");
    check("lab_2dof", lab_2dof::Lab2dof);
    check("paper_2dof", paper_2dof::Paper2dof);
    check("planar_3r", planar_3r::Planar3r);
    check("polar_rp", polar_rp::PolarRp);
    check("gantry_prr", gantry_prr::GantryPrr);
    check("chain_6r", chain_6r::Chain6r);
}

#[test]
fn computed_torque_tracks_the_papers_cubic() {
    let motion: Segment<2> = Segment::cubic([0.0, 0.0], [FRAC_PI_2, -FRAC_PI_2], 5.0);
    let controller = ComputedTorque::critically_damped(20.0);
    let robot = paper_2dof::Paper2dof;
    // The law evaluated continuously (at every RK4 stage, 1 ms steps): on the exact model the
    // error obeys ë + 40 ė + 400 e = 0 from e = 0, so only RK4's error is left.
    let mut state = State::at_rest([0.0, 0.0]);
    let mut continuous: f64 = 0.0;
    for (t, setpoint) in motion.samples(1e-3) {
        continuous = continuous.max((state.q[0] - setpoint.q[0]).abs().max((state.q[1] - setpoint.q[1]).abs()));
        state = rk4_with(robot, &state, 1e-3, |s, x| controller.torque(robot, x, &motion.sample(t + s)));
    }
    // A digital controller computes the torque at each sample and holds it for the period; in
    // between, gravity changes with q. The paper's arm is light (M₂₂ ≈ 1e-4 kg·m²) next to its
    // gravity torques (0.01–0.04 N·m), so holding them is what the tracking error measures; it
    // shrinks with the period.
    let held = |period: f64| {
        let mut state = State::at_rest([0.0, 0.0]);
        let mut worst: f64 = 0.0;
        for (_, setpoint) in motion.samples(period) {
            worst = worst.max((state.q[0] - setpoint.q[0]).abs().max((state.q[1] - setpoint.q[1]).abs()));
            let tau = controller.torque(robot, &state, &setpoint);
            state = rk4(robot, &state, &tau, period);
        }
        worst
    };
    let (held_1k, held_10k) = (held(1e-3), held(1e-4));
    println!("computed torque (ω = 20 rad/s, critically damped) on the paper's cubic, RK4:");
    println!("  evaluated continuously, 1 ms steps:      worst tracking error {continuous:.2e} rad");
    println!("  sampled at 1 kHz, torque held for 1 ms:  worst tracking error {held_1k:.2e} rad");
    println!("  sampled at 10 kHz:                       worst tracking error {held_10k:.2e} rad");
    assert!(continuous < 1e-6, "{continuous}");
    assert!(held_1k < 2e-4 && held_10k < held_1k / 5.0, "{held_1k} {held_10k}");
}

#[test]
fn the_paper_arm_from_its_tube_geometry() {
    // The paper's links: hollow boxes 15 × 15 × 1 mm (0.130 m) and 13 × 13 × 1 mm (0.132 m).
    let tubes = [
        Shape::Tube { length: 0.130, width: 0.015, height: 0.015, wall: 0.001 },
        Shape::Tube { length: 0.132, width: 0.013, height: 0.013, wall: 0.001 },
    ];
    let stated = [0.01808, 0.01693];
    let volumes = tubes.map(|tube| tube.volume());
    let per_link = [stated[0] / volumes[0], stated[1] / volumes[1]];
    let common = (stated[0] + stated[1]) / (volumes[0] + volumes[1]);
    let aluminium = 2700.0;
    let masses = tubes.map(|tube| tube.mass_for_density(aluminium));
    println!("the paper's hollow-box links:");
    println!("  volumes {:.4e} and {:.4e} m³ (56 and 48 mm² sections)", volumes[0], volumes[1]);
    println!(
        "  the densities that give its masses: {:.0} and {:.0} kg/m³; one density for both: {common:.0} kg/m³",
        per_link[0], per_link[1]
    );
    println!(
        "  at aluminium's {aluminium} kg/m³: {:.5} kg (+{:.1} %) and {:.5} kg (+{:.1} %)",
        masses[0],
        100.0 * (masses[0] / stated[0] - 1.0),
        masses[1],
        100.0 * (masses[1] / stated[1] - 1.0)
    );
    // Aluminium-like: every fitted density within 10 % of aluminium's, its masses within 10 %.
    for density in per_link.into_iter().chain([common]) {
        assert!((density / aluminium - 1.0).abs() < 0.1, "{density} kg/m³ is not aluminium-like");
    }
    for j in 0..2 {
        assert!((masses[j] / stated[j] - 1.0).abs() < 0.1);
    }
    assert!((volumes[0] - 0.130 * 56e-6).abs() < 1e-18 && (volumes[1] - 0.132 * 48e-6).abs() < 1e-18);

    // The same links written in a description, at the common density: the chain's masses, and
    // an inertia about z that only adds the cross-section's share to the thin rod's m l²/12.
    let source = format!(
        "name = \"paper_tubes\"\nconvention = \"standard\"\n\
         [[joints]]\ntype = \"revolute\"\na = 0.13\nlink = {{ shape = {{ tube = [0.130, 0.015, 0.015, 0.001] }}, density = {common} }}\n\
         [[joints]]\ntype = \"revolute\"\na = 0.132\nlink = {{ shape = {{ tube = [0.132, 0.013, 0.013, 0.001] }}, density = {common} }}\n"
    );
    let chain = eomgen_codegen::parse(&source, Path::new("paper_tubes.toml")).unwrap();
    let total: f64 = chain.rows.iter().filter_map(|row| row.link).map(|link| link.mass).sum();
    assert!((total - (stated[0] + stated[1])).abs() < 1e-15, "{total}");
    for (row, length) in chain.rows.iter().zip([0.130, 0.132]) {
        let link = row.link.unwrap();
        assert_eq!(link.com, [-length / 2.0, 0.0, 0.0]);
        let rod = link.mass * length * length / 12.0;
        assert!(link.inertia[2] > rod && link.inertia[2] < 1.03 * rod, "{:?}", link.inertia);
    }
}

/// A fresh directory for one example's files under cargo's temporary directory for tests.
fn out_dir(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("experiments").join(name);
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).unwrap();
    dir
}

/// Every file was written: the SVGs are SVG documents with text, the CSVs have a header and
/// rows of as many numbers.
fn check_files(files: &[PathBuf]) {
    for file in files {
        let text = fs::read_to_string(file).unwrap_or_else(|e| panic!("{}: {e}", file.display()));
        match file.extension().and_then(|e| e.to_str()) {
            Some("svg") => {
                assert!(text.starts_with("<svg") && text.trim_end().ends_with("</svg>"), "{}", file.display());
                assert!(text.contains("<text") && text.contains("<polyline"), "{} has no plot", file.display());
            }
            Some("csv") => {
                let mut lines = text.lines();
                let columns = lines.next().unwrap().split(',').count();
                let mut rows = 0;
                for line in lines {
                    let cells: Vec<&str> = line.split(',').collect();
                    assert_eq!(cells.len(), columns, "{}: {line}", file.display());
                    assert!(cells.iter().all(|c| c.parse::<f64>().is_ok()), "{}: {line}", file.display());
                    rows += 1;
                }
                assert!(rows > 0, "{} has no rows", file.display());
            }
            _ => panic!("unexpected file {}", file.display()),
        }
    }
}

#[test]
fn the_paper_torques_example_runs() {
    let summary = paper_torques::run(&out_dir("paper_torques"), true).unwrap();
    print!("{summary}");
    check_files(&summary.files);
    assert_eq!(summary.files.len(), 4);
    assert_eq!(summary.samples, 501);
    // Three printed decimals, and the known misprint of τ1 at 1 s (0.04376 printed 0.043).
    assert!(summary.worst_table_difference < 1e-3, "{}", summary.worst_table_difference);
    // The cross-section barely matters at the paper's masses; aluminium adds a few per cent.
    assert!(summary.tube_deviation.iter().all(|d| *d < 1e-4), "{:?}", summary.tube_deviation);
    assert!(summary.aluminium_deviation.iter().all(|d| *d > 0.005 && *d < 0.05), "{:?}", summary.aluminium_deviation);
    assert!(summary.aluminium_masses[0] > 0.0196 && summary.aluminium_masses[0] < 0.0197);
    // 1 N at a lever of at most l1 + l2 = 0.262 m.
    assert!(summary.worst_load_torque <= 0.262 + 1e-12 && summary.worst_load_torque > 0.26);
    // The thin-rod model identified from the hollow boxes reproduces their torques (the same
    // kinematics), and what changes is what the boxes change: the groups of inertia and first
    // moments, not the joints' friction and armature (zero in both).
    assert!(summary.identified_fit < 1e-9, "{}", summary.identified_fit);
    for (name, rods, boxes) in &summary.identified {
        let moved = (boxes - rods).abs() > 1e-3 * rods.abs().max(1e-9);
        let inertial = name.starts_with("ZZ") || name.starts_with("MX");
        assert_eq!(moved, inertial, "{name}: thin rods {rods}, hollow boxes {boxes}");
    }
}

#[test]
fn the_paper_3dof_example_runs() {
    use approx::assert_relative_eq;
    use eomgen_runtime::reference;
    let summary = paper_3dof::run(&out_dir("paper_3dof"), true).unwrap();
    print!("{summary}");
    check_files(&summary.files);
    assert_eq!(summary.files.len(), 4);
    assert_eq!(summary.samples, 101);
    // The printed tables, each second of both motions, against the reference RNEA (another
    // engine, the same descriptions, the load through its own Plücker transform).
    let load = |chain: &eomgen_runtime::chain::Chain| {
        let down = chain.gravity.map(|g| g / 9.81);
        [down[0], down[1], down[2], 0.0, 0.0, 0.0]
    };
    let spatial_rows = summary.spatial_table.iter().map(|(row, _)| *row);
    let mut worst: f64 = 0.0;
    for (robot, rows) in
        [("paper_3dof_planar", summary.planar_table.clone()), ("paper_3dof_spatial", spatial_rows.collect())]
    {
        let chain =
            eomgen_codegen::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("robots/{robot}.toml"))).unwrap();
        assert_eq!(rows.len(), 6, "{robot}: a row per second from 0 to 5 s");
        for row in rows {
            let (q, qd, qdd) = row.state;
            let free = reference::inverse_dynamics(&chain, &q, &qd, &qdd);
            let loaded = reference::inverse_dynamics_loaded(&chain, &q, &qd, &qdd, &load(&chain));
            for j in 0..3 {
                assert_relative_eq!(row.free[j], free[j], epsilon = 1e-14, max_relative = 1e-12);
                assert_relative_eq!(row.loaded[j], loaded[j], epsilon = 1e-14, max_relative = 1e-12);
                worst = worst.max((row.free[j] - free[j]).abs()).max((row.loaded[j] - loaded[j]).abs());
            }
        }
    }
    println!("the tables against the reference: worst {worst:.1e} N·m");
    // At t = 0 both arms are stretched along base x: 1 N down adds its lever arm to each joint
    // that lifts, 0.392, 0.262, 0.130 m (planar) and 0.262, 0.132 m (spatial: joints 2, 3).
    let (planar_start, spatial_start) = (summary.planar_table[0], summary.spatial_table[0].0);
    for (row, levers) in [(planar_start, [0.392, 0.262, 0.130]), (spatial_start, [0.0, 0.262, 0.132])] {
        for (j, lever) in levers.into_iter().enumerate() {
            assert_relative_eq!(row.loaded[j] - row.free[j], lever, epsilon = 1e-12);
        }
    }
    assert!(summary.worst_load_identity < 1e-13, "{}", summary.worst_load_identity);
    // A 0.102 kg mass at ≤ 0.262 m, its joints accelerating at ≤ 0.38 rad/s² (6 · π/2 / 5²):
    // its inertia is of the order of m r² α = 2.6e-3 N·m.
    let inertia = summary.largest_load_inertia;
    assert!(inertia > 1e-3 && inertia < 5e-3, "{inertia}");
    // The stretched planar arm at rest: the generated wrenches and SECTIONS give M c / I.
    let (by_code, by_hand) = summary.static_check;
    assert_relative_eq!(by_code, by_hand, max_relative = 1e-12);
    // The motion is slow: the loaded planar arm's peak (at the stretched start) is within 1 % of
    // the static stress, link 1's root the most stressed section, and link 2, the thinner
    // tube, the most stressed for about half the motion.
    let [[planar_free, planar_loaded], [_, spatial_loaded]] = summary.peak_stress;
    let peak = |link: Option<(f64, f64)>| link.expect("a shaped link").0;
    assert_relative_eq!(peak(planar_loaded[0]), by_hand, max_relative = 0.01);
    assert!(peak(planar_loaded[0]) > peak(planar_loaded[1]) && peak(planar_loaded[1]) > peak(planar_loaded[2]));
    assert!(peak(planar_free[0]) > peak(planar_free[1]));
    assert!(peak(spatial_loaded[1]) > peak(spatial_loaded[2]) && spatial_loaded[0].is_none());
    let link_2_share = summary.most_stressed[0][1][1];
    assert!(link_2_share > 0.4 && link_2_share < 0.6, "{link_2_share}");
}

#[test]
fn the_lab_fk_example_runs() {
    let summary = lab_fk::run(&out_dir("lab_fk"), true).unwrap();
    print!("{summary}");
    check_files(&summary.files);
    assert_eq!(summary.horizon, 2.0);
    for [low, high] in summary.commanded_range {
        assert!((0.0..=180.0).contains(&low) && (0.0..=180.0).contains(&high), "{low}..{high}");
    }
    assert!(summary.worst_fk_vs_reference < 1e-9 && summary.worst_fk_vs_formula < 1e-9, "{summary:?}");
    assert!(summary.worst_joint_error < 0.5 && summary.worst_tool_error < 5.0, "{summary:?}");
}

#[test]
fn the_arm_pose_example_runs() {
    let summary = arm_pose::run(&out_dir("arm_pose"), true).unwrap();
    print!("{summary}");
    check_files(&summary.files);
    assert_eq!(summary.configurations, [8, 3]);
    assert!(summary.worst_table_difference < 1e-15, "{}", summary.worst_table_difference);
}

#[test]
fn the_readme_control_loop_runs() {
    // The loop of docs/experiments.md, as written there.
    use eomgen::robots::lab_2dof::Lab2dof;
    use eomgen_runtime::control::PdGravity;
    use eomgen_runtime::integrate::{self, State};
    use eomgen_runtime::trajectory::{Trajectory, ViaPath};

    let path: ViaPath<2, 3> = ViaPath::spline([0.0, 1.0, 2.0], [[0.2, 0.3], [0.8, 0.6], [1.2, 1.5]]).unwrap();
    let pd = PdGravity { kp: [80.0, 8.0], kd: [4.0, 0.4] };
    let mut state = State::at_rest(path.sample(0.0).q);
    for (_t, setpoint) in path.samples(1e-3) {
        let tau = pd.torque(Lab2dof, &state, &setpoint); // g(q) + Kp e + Kd ė
        state = integrate::rk4(Lab2dof, &state, &tau, 1e-3);
    }
    let end = path.sample(2.0).q;
    assert!((state.q[0] - end[0]).abs() < 1e-2 && (state.q[1] - end[1]).abs() < 1e-2, "{state:?}");
}

/// The `balance` example: the cart-pole's linearisation is the textbook's, its LQR solves the
/// Riccati equation and brings the pole upright and holds it; the PUMA 560 settles at its pose.
#[test]
fn the_balance_example_runs() {
    use eomgen_runtime::chain::JointKind;
    let summary = balance::run(&out_dir("balance"), true).unwrap();
    print!("{summary}");
    check_files(&summary.files);
    assert_eq!(summary.files.len(), 3);
    // The textbook's A and B from the description's own numbers (read here, not the example's
    // constants): the cart's mass, the pole's mass and length, gravity.
    let chain = eomgen_codegen::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("robots/cart_pole.toml")).unwrap();
    let moving: Vec<_> = chain.rows.iter().filter(|row| row.kind != JointKind::Fixed).collect();
    let mass = |k: usize| moving[k].link.as_ref().unwrap().mass;
    let (cart, pole, length, g) = (mass(0), mass(1), moving[1].dh().unwrap().a, -chain.gravity[1]);
    let (a, b) = balance::textbook_cart_pole(cart, pole, length, g);
    let mut worst: f64 = 0.0;
    for i in 0..4 {
        for j in 0..4 {
            approx::assert_relative_eq!(
                summary.cart_pole_linear.a[i][j],
                a[(i, j)],
                max_relative = 1e-12,
                epsilon = 1e-12
            );
            worst = worst.max((summary.cart_pole_linear.a[i][j] - a[(i, j)]).abs());
        }
        approx::assert_relative_eq!(summary.cart_pole_linear.b[i][0], b[i], max_relative = 1e-12, epsilon = 1e-12);
        worst = worst.max((summary.cart_pole_linear.b[i][0] - b[i]).abs());
        // The pole's torque column: the unactuated joint's, M⁻¹'s second column.
        assert!(summary.cart_pole_linear.b[i][1].is_finite());
    }
    println!("cart-pole linearisation against the textbook's: worst difference {worst:.1e}");
    for lqr in [&summary.cart_pole_lqr, &summary.puma_lqr] {
        assert!(lqr.residual < 1e-12, "Riccati residual {:e}", lqr.residual);
        assert!(lqr.spectral_radius < 1.0, "closed loop unstable: {}", lqr.spectral_radius);
    }
    // Reached: from 0.25 rad off, within 1 mm and 1 mrad by 4 s, and held to the end (6 s).
    let (x, angle) = summary.cart_pole_after(4.0);
    assert!(x < 1e-3 && angle < 1e-3, "cart-pole after 4 s: |x| {x:e} m, |angle| {angle:e} rad");
    let last = summary.cart_pole.last().unwrap();
    assert!(last.t > 5.99, "the run lasts 6 s, not {}", last.t);
    // The PUMA, from 0.05 rad off at every joint: within 0.2 mrad after 1.5 s.
    let settled = balance::Summary::puma_after(&summary.puma, 1.5);
    assert!(settled < 2e-4, "PUMA after 1.5 s: {settled:e} rad");
    // With its Coulomb friction left in, the linear law stalls where |K e| is below it.
    let stalled = balance::Summary::puma_after(&summary.puma_with_coulomb, 1.5);
    assert!(stalled > 1e-2, "PUMA with Coulomb friction after 1.5 s: {stalled:e} rad");
}
