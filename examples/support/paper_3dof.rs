//! The `paper_3dof` experiment (see `examples/paper_3dof.rs`): `run` writes its files and returns
//! what it found, for the example's `main` and for `tests/experiments.rs`.

use std::f64::consts::FRAC_PI_2;
use std::fmt;
use std::path::{Path, PathBuf};

use crate::figures::{BLUE, Chart, GREEN, Legend, Mark, ORANGE, PURPLE, RED, Result, SKY, Series};
use eomgen::robots::{paper_3dof_planar as planar, paper_3dof_spatial as spatial};
use eomgen_runtime::chain::{Chain, Dh, JointKind, Row};
use eomgen_runtime::geometry::MassProperties;
use eomgen_runtime::reference;
use eomgen_runtime::stress::RootSection;
use eomgen_runtime::trajectory::{Segment, Trajectory};

/// The paper's tool load: 1 N straight down, acting on the robot at its tool (base axes).
const PLANAR_LOAD: [f64; 6] = [0.0, -1.0, 0.0, 0.0, 0.0, 0.0];
const SPATIAL_LOAD: [f64; 6] = [0.0, 0.0, -1.0, 0.0, 0.0, 0.0];
/// Both arms' gravity, m/s² (their descriptions').
const GRAVITY: f64 = 9.81;
/// The motion's duration, s.
const DURATION: f64 = 5.0;

/// What the experiment found; `Display` reports it.
#[derive(Debug)]
pub struct Summary {
    /// Per second from 0 to 5 s, the planar arm's state and torques without and with the load.
    pub planar_table: Vec<Row3>,
    /// The spatial arm's, and its torques with the load as a point mass.
    pub spatial_table: Vec<(Row3, [f64; 3])>,
    /// The largest von Mises stress at each link's root along the motion, Pa, and when (s):
    /// `[arm][load case][joint]`, arms planar then spatial, without then with the load; `None`
    /// for a joint without a shaped link (the spatial arm's turret).
    pub peak_stress: [[[Option<Peak>; 3]; 2]; 2],
    /// The share of the samples at which each link's root is the most stressed, `[arm][load
    /// case][joint]` as `peak_stress`.
    pub most_stressed: [[[f64; 3]; 2]; 2],
    /// The largest |loaded − free − (−Jᵀ f)| over the samples of both arms, N·m.
    pub worst_load_identity: f64,
    /// The largest |point mass − wrench| torque (the load's inertia), N·m.
    pub largest_load_inertia: f64,
    /// The planar arm stretched out at rest with the load: the root bending stress of link 1
    /// by the generated wrenches and by hand (`M c / I` with `M` the weights' moment), Pa.
    pub static_check: (f64, f64),
    pub samples: usize,
    pub period: f64,
    pub files: Vec<PathBuf>,
}

/// A stress's largest value along a motion, Pa, and when, s.
pub type Peak = (f64, f64);

/// One row of a torque table: `t` (s), the state `(q, q̇, q̈)` and the torques without and with
/// the load (N·m).
#[derive(Clone, Copy, Debug)]
pub struct Row3 {
    pub t: f64,
    pub state: ([f64; 3], [f64; 3], [f64; 3]),
    pub free: [f64; 3],
    pub loaded: [f64; 3],
}

/// Joint angles in degrees, `[  9.4,  -9.4,   6.2]`.
fn degrees(q: &[f64; 3]) -> String {
    let [a, b, c] = q.map(f64::to_degrees);
    format!("[{a:5.1}, {b:5.1}, {c:5.1}]")
}

/// "link 2 at joint 3": the link a joint's wrench enters, named as the paper does.
fn link_name(arm: usize, joint: usize) -> String {
    // The spatial arm's joint 1 turns a massless turret: its links start at joint 2.
    let link = if arm == 0 { joint + 1 } else { joint };
    format!("link {link} (root at joint {})", joint + 1)
}

impl fmt::Display for Summary {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "The planar arm (all three joints 0 → 90° by a cubic over 5 s; gravity −y), torques N·m:")?;
        writeln!(f, "   t (s)  q (°)              τ1        τ2        τ3   |  with 1 N:  τ1        τ2        τ3")?;
        for Row3 { t, state, free, loaded } in &self.planar_table {
            writeln!(
                f,
                "  {t:5.1}  {}  {:9.5} {:9.5} {:9.5} |        {:9.5} {:9.5} {:9.5}",
                degrees(&state.0),
                free[0],
                free[1],
                free[2],
                loaded[0],
                loaded[1],
                loaded[2]
            )?;
        }
        writeln!(
            f,
            "\nThe spatial arm (q1: 0 → −90° (CW), q2: 0 → +90° (CCW), q3: 0 → −60° (CW), cubic over 5 s; \
             gravity −z), torques N·m:"
        )?;
        writeln!(f, "  (τ1 carries no part of a vertical load: it turns about the vertical axis)")?;
        writeln!(
            f,
            "   t (s)  q (°)              τ1        τ2        τ3   |  1 N wrench: τ2     τ3    |  0.102 kg mass: τ2   τ3"
        )?;
        for (Row3 { t, state, free, loaded: wrench }, mass) in &self.spatial_table {
            writeln!(
                f,
                "  {t:5.1}  {}  {:9.5} {:9.5} {:9.5} |  {:9.5} {:9.5} |  {:9.5} {:9.5}",
                degrees(&state.0),
                free[0],
                free[1],
                free[2],
                wrench[1],
                wrench[2],
                mass[1],
                mass[2]
            )?;
        }
        writeln!(
            f,
            "  the load as a point mass differs from the pure force by its inertia, at most {:.2e} N·m",
            self.largest_load_inertia
        )?;
        writeln!(
            f,
            "\nThe largest von Mises stress at each link's root along the motion ({} samples, {} ms apart):",
            self.samples,
            self.period * 1e3
        )?;
        for (arm, name) in ["planar", "spatial"].into_iter().enumerate() {
            for (case, load) in ["no load", "1 N load"].into_iter().enumerate() {
                for (joint, peak) in self.peak_stress[arm][case].iter().enumerate() {
                    if let Some((stress, t)) = peak {
                        writeln!(
                            f,
                            "  {name:7} {load:8}  {}: {:6.3} MPa at t = {t:.2} s, the most stressed {:3.0} % of the time",
                            link_name(arm, joint),
                            stress / 1e6,
                            100.0 * self.most_stressed[arm][case][joint]
                        )?;
                    }
                }
            }
        }
        writeln!(
            f,
            "  loaded − free torques against −Jᵀ f: worst {:.1e} N·m; planar arm stretched out with 1 N: \
             link 1's root bending {:.1} Pa by the generated wrenches, {:.1} Pa by hand (M c / I)",
            self.worst_load_identity, self.static_check.0, self.static_check.1
        )?;
        crate::figures::list_files(f, &self.files)
    }
}

/// One instant: the state, and per load case (none, the load) the torques, the joint wrenches
/// and the root stresses (von Mises, Pa; `NaN` where a joint has no section).
struct Instant {
    t: f64,
    q: [f64; 3],
    qd: [f64; 3],
    qdd: [f64; 3],
    torques: [[f64; 3]; 2],
    wrenches: [[[f64; 6]; 3]; 2],
    stresses: [[f64; 3]; 2],
}

/// The von Mises stress at each root section for the joint wrenches `wrenches`.
fn stresses(sections: &[Option<RootSection>; 3], wrenches: &[[f64; 6]; 3]) -> [f64; 3] {
    std::array::from_fn(|j| sections[j].map_or(f64::NAN, |section| section.stress(&wrenches[j]).von_mises))
}

/// The planar arm along its motion, every `period` s.
fn planar_motion(period: f64) -> Vec<Instant> {
    let motion: Segment<3> = Segment::cubic([0.0; 3], [FRAC_PI_2; 3], DURATION);
    motion
        .samples(period)
        .map(|(t, s)| {
            let (q, qd, qdd) = (s.q, s.qd, s.qdd);
            let wrenches =
                [planar::joint_wrenches(&q, &qd, &qdd), planar::joint_wrenches_loaded(&q, &qd, &qdd, &PLANAR_LOAD)];
            let torques =
                [planar::inverse_dynamics(&q, &qd, &qdd), planar::inverse_dynamics_loaded(&q, &qd, &qdd, &PLANAR_LOAD)];
            let stresses = wrenches.map(|w| stresses(&planar::SECTIONS, &w));
            Instant { t, q, qd, qdd, torques, wrenches, stresses }
        })
        .collect()
}

/// The spatial arm along its motion, every `period` s, with the torques of the load as a point
/// mass (`1 N / g` at the tool, through the reference) beside.
fn spatial_motion(period: f64, with_mass: &Chain) -> (Vec<Instant>, Vec<[f64; 3]>) {
    let motion: Segment<3> = Segment::cubic([0.0; 3], [-FRAC_PI_2, FRAC_PI_2, -FRAC_PI_2 * 2.0 / 3.0], DURATION);
    motion
        .samples(period)
        .map(|(t, s)| {
            let (q, qd, qdd) = (s.q, s.qd, s.qdd);
            let wrenches =
                [spatial::joint_wrenches(&q, &qd, &qdd), spatial::joint_wrenches_loaded(&q, &qd, &qdd, &SPATIAL_LOAD)];
            let torques = [
                spatial::inverse_dynamics(&q, &qd, &qdd),
                spatial::inverse_dynamics_loaded(&q, &qd, &qdd, &SPATIAL_LOAD),
            ];
            let stresses = wrenches.map(|w| stresses(&spatial::SECTIONS, &w));
            let mass = reference::inverse_dynamics(with_mass, &q, &qd, &qdd);
            (Instant { t, q, qd, qdd, torques, wrenches, stresses }, [mass[0], mass[1], mass[2]])
        })
        .unzip()
}

/// The spatial arm with the load as a point mass of its weight at the tool: a fixed row with a
/// massive `link` and no extent (the seed paper's 0.102 kg is 1 N / 9.81 m/s², rounded; the
/// unrounded mass leaves only the inertia between the two models).
fn with_point_mass() -> Result<Chain> {
    let mut chain =
        eomgen_codegen::load(Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/robots/paper_3dof_spatial.toml")))?;
    let point = MassProperties { mass: 1.0 / GRAVITY, ..MassProperties::default() };
    chain.rows.push(Row { link: Some(point), ..Row::new(JointKind::Fixed, Dh::default()) });
    Ok(chain)
}

/// The largest |loaded − free + Jᵀ f| of the planar (3-row Jacobian: `fx`, `fy`, `mz`) and the
/// spatial (6-row) arm over their samples.
fn load_identity(planar_samples: &[Instant], spatial_samples: &[Instant]) -> f64 {
    // Per sample, Jᵀ f through the generated Jacobian.
    let planar_jt_f = |s: &Instant| -> [f64; 3] {
        let [vx, vy, wz] = planar::jacobian(&s.q);
        std::array::from_fn(|i| vx[i] * PLANAR_LOAD[0] + vy[i] * PLANAR_LOAD[1] + wz[i] * PLANAR_LOAD[5])
    };
    let spatial_jt_f = |s: &Instant| -> [f64; 3] {
        let rows = spatial::jacobian(&s.q);
        std::array::from_fn(|i| rows.iter().zip(SPATIAL_LOAD).map(|(row, f)| row[i] * f).sum())
    };
    let planar = planar_samples.iter().map(|s| (s, planar_jt_f(s)));
    let spatial = spatial_samples.iter().map(|s| (s, spatial_jt_f(s)));
    planar
        .chain(spatial)
        .flat_map(|(s, jt_f)| (0..3).map(move |i| (s.torques[1][i] - s.torques[0][i] + jt_f[i]).abs()))
        .fold(0.0, f64::max)
}

/// Link 1's root bending stress with the planar arm stretched out along x at rest, carrying
/// the load: by the generated wrenches, and by hand, `M c / I` with `M = g Σ mᵢ xᵢ + 1 N · L`
/// the moment of the links' weights (each at its middle) and of the load about joint 1.
fn static_check() -> (f64, f64) {
    let zero = [0.0; 3];
    let wrenches = planar::joint_wrenches_loaded(&zero, &zero, &zero, &PLANAR_LOAD);
    let section = planar::SECTIONS[0].expect("link 1 is a tube");
    let by_code = section.stress(&wrenches[0]).bending;
    // The description's links: 0.130, 0.132, 0.130 m; 15, 13, 15 mm tubes of 1 mm wall at
    // 2571 kg/m³ (robots/paper_3dof_planar.toml).
    let lengths = [0.130, 0.132, 0.130];
    let area = |side: f64| side * side - (side - 0.002) * (side - 0.002);
    let per_length = [0.015, 0.013, 0.015].map(|side| 2571.0 * area(side));
    let mut moment = 0.0;
    let mut start = 0.0;
    for j in 0..3 {
        moment += GRAVITY * per_length[j] * lengths[j] * (start + lengths[j] / 2.0);
        start += lengths[j];
    }
    moment += 1.0 * start;
    let second_moment = (0.015_f64.powi(4) - 0.013_f64.powi(4)) / 12.0;
    (by_code, moment * 0.0075 / second_moment)
}

/// The experiment: both arms along their motions every 10 ms (50 ms if `short`), the files it
/// writes into `out_dir`.
pub fn run(out_dir: &Path, short: bool) -> Result<Summary> {
    let period = if short { 0.05 } else { 0.01 };
    let planar_samples = planar_motion(period);
    let with_mass = with_point_mass()?;
    let (spatial_samples, mass_torques) = spatial_motion(period, &with_mass);
    let at_seconds = |samples: &[Instant]| -> Vec<usize> {
        (0..=DURATION as usize)
            .filter_map(|second| samples.iter().position(|s| (s.t - second as f64).abs() < 1e-9))
            .collect()
    };
    let row = |s: &Instant| Row3 { t: s.t, state: (s.q, s.qd, s.qdd), free: s.torques[0], loaded: s.torques[1] };
    let planar_table = at_seconds(&planar_samples).into_iter().map(|k| row(&planar_samples[k])).collect();
    let spatial_table =
        at_seconds(&spatial_samples).into_iter().map(|k| (row(&spatial_samples[k]), mass_torques[k])).collect();
    let peak = |samples: &[Instant]| -> [[Option<Peak>; 3]; 2] {
        std::array::from_fn(|case| {
            std::array::from_fn(|joint| {
                samples.iter().map(|s| (s.stresses[case][joint], s.t)).filter(|(stress, _)| stress.is_finite()).fold(
                    None,
                    |best: Option<Peak>, (stress, t)| match best {
                        Some((top, _)) if top >= stress => best,
                        _ => Some((stress, t)),
                    },
                )
            })
        })
    };
    let most_stressed = |samples: &[Instant]| -> [[f64; 3]; 2] {
        std::array::from_fn(|case| {
            let mut share = [0.0; 3];
            for s in samples {
                let stresses = s.stresses[case].map(|x| if x.is_finite() { x } else { -1.0 });
                let top = (0..3).max_by(|&a, &b| stresses[a].total_cmp(&stresses[b])).unwrap_or(0);
                share[top] += 1.0 / samples.len() as f64;
            }
            share
        })
    };
    let largest_load_inertia = spatial_samples
        .iter()
        .zip(&mass_torques)
        .flat_map(|(s, mass)| (0..3).map(move |i| (mass[i] - s.torques[1][i]).abs()))
        .fold(0.0, f64::max);

    let torques_svg = out_dir.join("paper_3dof_torques.svg");
    crate::figures::save_svg(&torques_svg, &torque_charts(&planar_samples, &spatial_samples, &mass_torques), 2)?;
    let stress_svg = out_dir.join("paper_3dof_stresses.svg");
    crate::figures::save_svg(&stress_svg, &stress_charts(&planar_samples, &spatial_samples), 2)?;
    let reactions_svg = out_dir.join("paper_3dof_reactions.svg");
    crate::figures::save_svg(&reactions_svg, &reaction_charts(&planar_samples, &spatial_samples), 2)?;
    let csv = out_dir.join("paper_3dof.csv");
    save_table(&csv, &planar_samples, &spatial_samples, &mass_torques)?;
    Ok(Summary {
        planar_table,
        spatial_table,
        peak_stress: [peak(&planar_samples), peak(&spatial_samples)],
        most_stressed: [most_stressed(&planar_samples), most_stressed(&spatial_samples)],
        worst_load_identity: load_identity(&planar_samples, &spatial_samples),
        largest_load_inertia,
        static_check: static_check(),
        samples: planar_samples.len(),
        period,
        files: vec![torques_svg, stress_svg, reactions_svg, csv],
    })
}

/// `(t, value)` along the motion.
fn series(samples: &[Instant], value: impl Fn(&Instant) -> f64) -> Vec<(f64, f64)> {
    samples.iter().map(|s| (s.t, value(s))).collect()
}

const COLORS: [crate::figures::RGBColor; 3] = [BLUE, ORANGE, GREEN];

/// The torques of both arms, with and without the load, and the load's inertia.
fn torque_charts(planar_samples: &[Instant], spatial_samples: &[Instant], mass_torques: &[[f64; 3]]) -> [Chart; 4] {
    let arm =
        |title: &str, samples: &[Instant], note: &str| {
            let mut chart = Chart::new(title, "t (s)", "τ (N·m)").note(note).legend(Legend::UpperRight);
            for (j, &color) in COLORS.iter().enumerate() {
                let label = format!("τ{}", j + 1);
                chart = chart
                    .with(Series::line(&label, series(samples, |s| s.torques[0][j]), color))
                    .with(Series::new("", series(samples, |s| s.torques[1][j]), color, Mark::Dashed { width: 2 }));
            }
            chart
        };
    let inertia: Vec<[(f64, f64); 3]> = spatial_samples
        .iter()
        .zip(mass_torques)
        .map(|(s, mass)| std::array::from_fn(|j| (s.t, mass[j] - s.torques[1][j])))
        .collect();
    let mut difference = Chart::new("The load's inertia: point mass − force", "t (s)", "Δτ (N·m)")
        .note("0.102 kg at the tool against 1 N down; the same weight")
        .legend(Legend::UpperRight);
    for j in 0..3 {
        difference =
            difference.with(Series::line(&format!("Δτ{}", j + 1), inertia.iter().map(|p| p[j]).collect(), COLORS[j]));
    }
    let load = |samples: &[Instant]| {
        let mut chart = Chart::new("What the 1 N load adds (−Jᵀ f)", "t (s)", "τ (N·m)").legend(Legend::UpperRight);
        for (j, &color) in COLORS.iter().enumerate() {
            let added = series(samples, |s| s.torques[1][j] - s.torques[0][j]);
            chart = chart.with(Series::line(&format!("τ{}", j + 1), added, color));
        }
        chart
    };
    [
        arm("Planar 3-DOF arm", planar_samples, "solid: no load, dashed: 1 N down at the tool"),
        arm("Spatial 3-DOF arm", spatial_samples, "solid: no load, dashed: 1 N down at the tool"),
        load(spatial_samples).note("spatial arm"),
        difference,
    ]
}

/// The von Mises stress at each link's root, both arms, both load cases.
fn stress_charts(planar_samples: &[Instant], spatial_samples: &[Instant]) -> [Chart; 2] {
    let chart = |title: &str, arm: usize, samples: &[Instant]| {
        let mut chart = Chart::new(title, "t (s)", "von Mises (MPa)")
            .note("solid: no load, dashed: 1 N at the tool")
            .legend(Legend::UpperRight);
        for j in (0..3).filter(|&j| samples[0].stresses[0][j].is_finite()) {
            // One colour per link: the spatial arm's links start at joint 2.
            let color = COLORS[j - arm];
            chart = chart
                .with(Series::line(&link_name(arm, j), series(samples, |s| s.stresses[0][j] / 1e6), color))
                .with(Series::new("", series(samples, |s| s.stresses[1][j] / 1e6), color, Mark::Dashed { width: 2 }));
        }
        chart
    };
    [chart("Root stresses, planar arm", 0, planar_samples), chart("Root stresses, spatial arm", 1, spatial_samples)]
}

/// The size of each joint's reaction force and moment, both arms, with the load.
fn reaction_charts(planar_samples: &[Instant], spatial_samples: &[Instant]) -> [Chart; 4] {
    let norm = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
    let chart = |title: &str, samples: &[Instant], moment: bool| {
        let (unit, part) = if moment { ("|m| (N·m)", 3..6) } else { ("|f| (N)", 0..3) };
        let legend = if moment { Legend::UpperRight } else { Legend::MiddleRight };
        let mut chart = Chart::new(title, "t (s)", unit).note("solid: no load, dashed: 1 N at the tool").legend(legend);
        for j in 0..3 {
            let label = format!("joint {}", j + 1);
            let part = part.clone();
            let free = series(samples, |s| norm(&s.wrenches[0][j][part.clone()]));
            let loaded = series(samples, |s| norm(&s.wrenches[1][j][part.clone()]));
            chart = chart.with(Series::line(&label, free, [SKY, PURPLE, RED][j])).with(Series::new(
                "",
                loaded,
                [SKY, PURPLE, RED][j],
                Mark::Dashed { width: 2 },
            ));
        }
        chart
    };
    [
        chart("Joint reaction forces, planar arm", planar_samples, false),
        chart("Joint reaction moments, planar arm", planar_samples, true),
        chart("Joint reaction forces, spatial arm", spatial_samples, false),
        chart("Joint reaction moments, spatial arm", spatial_samples, true),
    ]
}

/// Writes both motions, their torques, joint wrenches and root stresses as CSV.
fn save_table(path: &Path, planar_samples: &[Instant], spatial_samples: &[Instant], mass: &[[f64; 3]]) -> Result<()> {
    let mut header: Vec<String> = vec!["t_s".to_owned()];
    for arm in ["planar", "spatial"] {
        header.extend((1..=3).map(|j| format!("{arm}_q{j}_rad")));
        for case in ["free", "loaded"] {
            header.extend((1..=3).map(|j| format!("{arm}_{case}_tau{j}_Nm")));
            for j in 1..=3 {
                header.extend(["fx", "fy", "fz", "mx", "my", "mz"].map(|c| format!("{arm}_{case}_joint{j}_{c}")));
            }
            header.extend((1..=3).map(|j| format!("{arm}_{case}_root{j}_von_mises_Pa")));
        }
    }
    header.extend((1..=3).map(|j| format!("spatial_point_mass_tau{j}_Nm")));
    let rows: Vec<Vec<f64>> = planar_samples
        .iter()
        .zip(spatial_samples)
        .zip(mass)
        .map(|((p, s), m)| {
            let mut row = vec![p.t];
            for arm in [p, s] {
                row.extend(arm.q);
                for case in 0..2 {
                    row.extend(arm.torques[case]);
                    row.extend(arm.wrenches[case].iter().flatten());
                    row.extend(arm.stresses[case]);
                }
            }
            row.extend(m);
            row
        })
        .collect();
    let header: Vec<&str> = header.iter().map(String::as_str).collect();
    crate::figures::save_csv(path, &header, &rows)
}
