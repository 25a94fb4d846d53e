//! The `paper_torques` experiment (see `examples/paper_torques.rs`): `run` writes its files and returns what it
//! found, for the example's `main` and for `tests/experiments.rs`.

use std::f64::consts::{FRAC_PI_2, PI};
use std::fmt;
use std::path::{Path, PathBuf};

use crate::figures::{BLUE, Chart, GREEN, GREY, Legend, Mark, ORANGE, RED, Result, Series};
use eomgen::robots::paper_2dof::{self, Paper2dof};
use eomgen_runtime::chain::Chain;
use eomgen_runtime::control::tool_force_torques;
use eomgen_runtime::reference;
use eomgen_runtime::trajectory::{Segment, Trajectory};

/// The paper's five samples: θ1, ω1, α1 (deg, deg/s, deg/s²; joint 2 is their negative) and the
/// torques it printed (N·m), at t = 1, 2, 3, 4 s and just before 5 s.
const PAPER_TABLE: [(f64, [f64; 3], [f64; 2]); 5] = [
    (1.0, [9.36, 17.28, 12.95999999967], [0.043, 0.011]),
    (2.0, [31.68, 25.9151, 4.33954069600863], [0.039, 0.011]),
    (3.0, [58.32, 25.9265, -4.29372185015424], [0.028, 0.011]),
    (4.0, [80.64, 17.3284, -12.8952639685857], [0.016, 0.011]),
    (4.995, [90.0, 0.107, -21.5136000001924], [0.011, 0.011]),
];

/// The arm with the paper's hollow-box links: `amount` is `mass = …` or `density = …` per link.
fn tube_arm(amounts: [&str; 2]) -> Result<Chain> {
    let source = format!(
        r#"
        name = "paper_2dof_tubes"
        convention = "standard"
        gravity = [0.0, -9.81, 0.0]

        [[joints]]
        type = "revolute"
        a = 0.13
        link = {{ shape = {{ tube = [0.130, 0.015, 0.015, 0.001] }}, {} }}

        [[joints]]
        type = "revolute"
        a = 0.132
        link = {{ shape = {{ tube = [0.132, 0.013, 0.013, 0.001] }}, {} }}
        "#,
        amounts[0], amounts[1]
    );
    Ok(eomgen_codegen::parse(&source, Path::new("paper_2dof_tubes.toml"))?)
}

/// Aluminium's density, kg/m³.
const ALUMINIUM: f64 = 2700.0;

/// What the experiment found; `Display` reports it.
#[derive(Debug)]
pub struct Summary {
    /// The largest difference between our torques at the paper's states and its printed table.
    pub worst_table_difference: f64,
    /// The average relative deviation of τ1 and τ2 of the hollow-box arm (paper's masses, then
    /// aluminium) from the thin-rod arm's, along the motion.
    pub tube_deviation: [f64; 2],
    pub aluminium_deviation: [f64; 2],
    /// The masses of the aluminium hollow boxes, kg.
    pub aluminium_masses: [f64; 2],
    /// The largest torque of the 1 N load, N·m.
    pub worst_load_torque: f64,
    /// How many samples along the motion, and how far apart, s.
    pub samples: usize,
    pub period: f64,
    pub files: Vec<PathBuf>,
}

impl fmt::Display for Summary {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let Summary { worst_table_difference, tube_deviation, aluminium_deviation, aluminium_masses, .. } = self;
        writeln!(
            f,
            "  largest difference {worst_table_difference:.4} N·m: the printed table has 3 decimals, and its τ1 \
             at t = 1 s, 0.04376, rounds to 0.044, not 0.043"
        )?;
        writeln!(f, "\nAlong the motion ({} samples, {} ms apart):", self.samples, self.period * 1e3)?;
        writeln!(
            f,
            "  hollow boxes with the paper's masses: average relative deviation from thin rods τ1 {:.1e}, \
             τ2 {:.1e} (the motion is slow: gravity, which sees only the masses and centres, dominates)",
            tube_deviation[0], tube_deviation[1]
        )?;
        writeln!(
            f,
            "  hollow boxes of aluminium ({ALUMINIUM} kg/m³: {:.5} kg and {:.5} kg, the paper states 0.01808 \
             and 0.01693): τ1 {:.2} %, τ2 {:.2} %",
            aluminium_masses[0],
            aluminium_masses[1],
            100.0 * aluminium_deviation[0],
            100.0 * aluminium_deviation[1]
        )?;
        writeln!(
            f,
            "  the paper reports 15 % between its analytical and simulated models; the links' geometry \
             accounts for {:.1} % of it at most",
            100.0 * aluminium_deviation[0].max(aluminium_deviation[1])
        )?;
        writeln!(
            f,
            "  a 1 N load at the tool adds up to {:.4} N·m (Jᵀ f through the generated Jacobian)",
            self.worst_load_torque
        )?;
        crate::figures::list_files(f, &self.files)
    }
}

pub fn run(out_dir: &Path, short: bool) -> Result<Summary> {
    let degrees = PI / 180.0;

    println!("The paper's table (thin-rod links; torques N·m):");
    println!("   t (s)  θ1 (°)  θ2 (°)   τ1 eomgen  τ1 paper   τ2 eomgen  τ2 paper");
    let mut worst_table_difference: f64 = 0.0;
    let mut table_points = [Vec::new(), Vec::new()];
    for (t, [theta, omega, alpha], printed) in PAPER_TABLE {
        let (q, qd, qdd) = (
            [theta * degrees, -theta * degrees],
            [omega * degrees, -omega * degrees],
            [alpha * degrees, -alpha * degrees],
        );
        let tau = paper_2dof::inverse_dynamics(&q, &qd, &qdd);
        println!(
            "  {t:6.3}  {theta:6.2}  {:6.2}   {:9.6}  {:8.3}   {:9.6}  {:8.3}",
            -theta, tau[0], printed[0], tau[1], printed[1]
        );
        for j in 0..2 {
            worst_table_difference = worst_table_difference.max((tau[j] - printed[j]).abs());
            table_points[j].push((t, printed[j]));
        }
    }
    let motion: Segment<2> = Segment::cubic([0.0, 0.0], [FRAC_PI_2, -FRAC_PI_2], 5.0);
    let period = if short { 0.01 } else { 0.001 };
    let tubes = tube_arm(["mass = 0.01808", "mass = 0.01693"])?;
    let density = format!("density = {ALUMINIUM:.1}");
    let aluminium = tube_arm([density.as_str(), density.as_str()])?;
    let aluminium_masses = [0, 1].map(|row| aluminium.rows[row].link.map_or(0.0, |body| body.mass));
    // The paper's 3DOF load, here at the tool of the 2DOF arm: 1 N straight down.
    let load = [0.0, -1.0, 0.0];

    let mut rows = Vec::new();
    let mut rod = [Vec::new(), Vec::new()];
    let mut tube = [Vec::new(), Vec::new()];
    let mut alu = [Vec::new(), Vec::new()];
    let mut loaded = [Vec::new(), Vec::new()];
    let mut angles = [Vec::new(), Vec::new()];
    let mut rates = [Vec::new(), Vec::new()];
    let (mut tube_deviation, mut aluminium_deviation) = ([0.0; 2], [0.0; 2]);
    let mut worst_load_torque: f64 = 0.0;
    for (t, setpoint) in motion.samples(period) {
        let (q, qd, qdd) = (setpoint.q, setpoint.qd, setpoint.qdd);
        let tau_rod = paper_2dof::inverse_dynamics(&q, &qd, &qdd);
        let tau_tube = reference::inverse_dynamics(&tubes, &q, &qd, &qdd);
        let tau_alu = reference::inverse_dynamics(&aluminium, &q, &qd, &qdd);
        // Carrying the load: the motors supply what the motion needs and hold the load up.
        let from_load = tool_force_torques(Paper2dof, &q, &load);
        let tau_loaded = [tau_rod[0] - from_load[0], tau_rod[1] - from_load[1]];
        for j in 0..2 {
            rod[j].push((t, tau_rod[j]));
            tube[j].push((t, tau_tube[j]));
            alu[j].push((t, tau_alu[j]));
            loaded[j].push((t, tau_loaded[j]));
            angles[j].push((t, q[j] / degrees));
            rates[j].push((t, qd[j] / degrees));
            tube_deviation[j] += ((tau_tube[j] - tau_rod[j]) / tau_rod[j]).abs();
            aluminium_deviation[j] += ((tau_alu[j] - tau_rod[j]) / tau_rod[j]).abs();
            worst_load_torque = worst_load_torque.max(from_load[j].abs());
        }
        rows.push(vec![
            t,
            q[0],
            q[1],
            qd[0],
            qd[1],
            qdd[0],
            qdd[1],
            tau_rod[0],
            tau_rod[1],
            tau_tube[0],
            tau_tube[1],
            tau_alu[0],
            tau_alu[1],
            tau_loaded[0],
            tau_loaded[1],
        ]);
    }
    let samples = rows.len();
    for j in 0..2 {
        tube_deviation[j] /= samples as f64;
        aluminium_deviation[j] /= samples as f64;
    }

    let torque_chart = |j: usize| {
        Chart::new(&format!("Joint {} torque along the paper's cubic", j + 1), "t (s)", &format!("τ{} (N·m)", j + 1))
            .note("θ1: 0 → 90°, θ2 = −θ1, cubic over 5 s; gravity −y")
            .with(Series::new(
                "thin rods (paper's model, generated code)",
                rod[j].clone(),
                BLUE,
                Mark::Line { width: 3 },
            ))
            .with(Series::new("hollow boxes, paper's masses", tube[j].clone(), ORANGE, Mark::Dashed { width: 2 }))
            .with(Series::new("hollow boxes, aluminium 2700 kg/m³", alu[j].clone(), GREEN, Mark::Dashed { width: 2 }))
            .with(Series::new("paper's printed table", table_points[j].clone(), RED, Mark::Dots { radius: 4 }))
    };
    let torques_svg = out_dir.join("paper_torques.svg");
    let tau2 = torque_chart(1).without_legend().note("the same models as above; the printed table rounds τ2 to 0.011");
    crate::figures::save_svg(&torques_svg, &[torque_chart(0), tau2], 1)?;

    let motion_svg = out_dir.join("paper_joint_motion.svg");
    crate::figures::save_svg(
        &motion_svg,
        &[
            Chart::new("Joint angles (the paper's figure 4)", "t (s)", "angle (°)")
                .with(Series::line("θ1", angles[0].clone(), BLUE))
                .with(Series::line("θ2", angles[1].clone(), ORANGE))
                .legend(Legend::UpperLeft),
            Chart::new("Joint velocities", "t (s)", "velocity (°/s)")
                .with(Series::line("ω1", rates[0].clone(), BLUE))
                .with(Series::line("ω2", rates[1].clone(), ORANGE))
                .legend(Legend::UpperRight),
        ],
        1,
    )?;

    let load_svg = out_dir.join("paper_tool_load.svg");
    let load_chart = |j: usize| {
        Chart::new(&format!("Joint {} torque carrying 1 N at the tool", j + 1), "t (s)", &format!("τ{} (N·m)", j + 1))
            .note("τ = ID(q, q̇, q̈) − Jᵀ f with f = [0, −1 N, 0] at the tool frame")
            .with(Series::line("with the load", loaded[j].clone(), RED))
            .with(Series::new("without", rod[j].clone(), GREY, Mark::Dashed { width: 2 }))
            .legend(Legend::MiddleRight)
    };
    crate::figures::save_svg(&load_svg, &[load_chart(0), load_chart(1)], 1)?;

    let csv = out_dir.join("paper_torques.csv");
    crate::figures::save_csv(
        &csv,
        &[
            "t_s",
            "q1_rad",
            "q2_rad",
            "qd1_rad_s",
            "qd2_rad_s",
            "qdd1_rad_s2",
            "qdd2_rad_s2",
            "tau1_rods_Nm",
            "tau2_rods_Nm",
            "tau1_tubes_Nm",
            "tau2_tubes_Nm",
            "tau1_aluminium_Nm",
            "tau2_aluminium_Nm",
            "tau1_1N_load_Nm",
            "tau2_1N_load_Nm",
        ],
        &rows,
    )?;
    Ok(Summary {
        worst_table_difference,
        tube_deviation,
        aluminium_deviation,
        aluminium_masses,
        worst_load_torque,
        samples,
        period,
        files: vec![torques_svg, motion_svg, load_svg, csv],
    })
}
