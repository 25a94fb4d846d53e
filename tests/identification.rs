//! Identification end to end: the lab arm and the seed paper's arms simulated along the motion
//! `eomgen excite` designs, their torques from the runtime's reference RNEA (not from the
//! regressor), noise of a stated level added, and the base parameters identified. With no noise
//! they come back to 1e-9; with noise, the 95 % intervals the tool reports must hold the true
//! values about 95 % of the time (coverage, not a tuned tolerance). And every kind of bad log is
//! an error that says what is wrong.

use std::num::NonZeroUsize;
use std::path::Path;

use eomgen_codegen::ReadOptions;
use eomgen_codegen::internal::{
    DataProblem, ExciteError, ExciteOptions, Fit, Identification, JointLimits, Log, Model, excite, identify,
    identify_payload, identify_with, margin, pseudo_inertia,
};
use eomgen_runtime::chain::{Chain, Dh, JointKind, Row};
use eomgen_runtime::geometry::MassProperties;
use eomgen_runtime::reference;
use rand::rngs::SmallRng;
use rand::{Rng, SeedableRng};

/// The seed documents' arms: the lab report's 2-DOF arm, the paper's 2-DOF, 3-DOF planar and
/// 3-DOF spatial arms.
const ROBOTS: [&str; 4] = ["lab_2dof", "paper_2dof", "paper_3dof_planar", "paper_3dof_spatial"];

/// The noise on each joint's torques: this fraction of that joint's RMS torque, Gaussian.
const NOISE: f64 = 0.02;

/// Noisy identifications per robot for the coverage.
const REALISATIONS: usize = 25;

fn chain(name: &str) -> Chain {
    eomgen_codegen::load(Path::new(&format!("robots/{name}.toml"))).unwrap_or_else(|e| panic!("{e}"))
}

fn limits(chain: &Chain) -> Vec<JointLimits> {
    chain
        .rows
        .iter()
        .filter(|row| row.kind.variable().is_some())
        .map(|row| JointLimits { position: row.limits, ..JointLimits::default() })
        .collect()
}

/// One period of the designed motion with its reference torques.
fn simulated(chain: &Chain, model: &Model, options: ExciteOptions) -> Log {
    let motion = excite(model, &limits(chain), None, options).unwrap_or_else(|e| panic!("{e}"));
    let tau = (0..motion.time.len())
        .map(|k| reference::inverse_dynamics(chain, &motion.q[k], &motion.qd[k], &motion.qdd[k]).as_slice().to_vec())
        .collect();
    Log { time: motion.time, q: motion.q, qd: Some(motion.qd), qdd: Some(motion.qdd), tau }
}

/// A standard normal draw (Box–Muller).
fn normal(rng: &mut SmallRng) -> f64 {
    let (u, v): (f64, f64) = (rng.gen_range(f64::EPSILON..1.0), rng.gen_range(0.0..1.0));
    (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
}

const OPTIONS: ExciteOptions = ExciteOptions { period: 5.0, harmonics: 4, rate: 50.0 };

#[test]
fn exact_torques_give_the_base_parameters_to_1e_9() {
    for name in ROBOTS {
        let chain = chain(name);
        let model = Model::derive(&chain);
        let log = simulated(&chain, &model, OPTIONS);
        let identified = identify(&model, &log, Path::new(name)).unwrap_or_else(|e| panic!("{e}"));
        let largest = identified.parameters.iter().fold(0f64, |m, p| m.max(p.described.abs()));
        let mut worst = 0f64;
        for p in &identified.parameters {
            let error = (p.value - p.described).abs() / p.described.abs().max(largest * 1e-3);
            worst = worst.max(error);
            assert!(
                error <= 1e-9,
                "{name}: {} ({}) identified {} where the description gives {}",
                p.name,
                p.formula,
                p.value,
                p.described
            );
        }
        println!(
            "{name}: {} base parameters from {} samples, condition number {:.2}, worst relative error {worst:.2e}",
            identified.parameters.len(),
            identified.samples,
            identified.condition_number
        );
    }
}

#[test]
fn the_reported_intervals_cover_the_true_parameters() {
    let mut rng = SmallRng::seed_from_u64(0x5eed_001d);
    let (mut inside, mut total) = (0usize, 0usize);
    // The mean of the squared standardised errors: 1 when the deviations are right.
    let mut squares = 0.0;
    for name in ROBOTS {
        let chain = chain(name);
        let model = Model::derive(&chain);
        let exact = simulated(&chain, &model, OPTIONS);
        let dof = chain.dof();
        let rms: Vec<f64> = (0..dof)
            .map(|j| (exact.tau.iter().map(|t| t[j] * t[j]).sum::<f64>() / exact.tau.len() as f64).sqrt())
            .collect();
        let (mut robot_inside, mut robot_total) = (0, 0);
        for _ in 0..REALISATIONS {
            let mut noisy = exact.clone();
            for row in &mut noisy.tau {
                for (j, tau) in row.iter_mut().enumerate() {
                    *tau += NOISE * rms[j] * normal(&mut rng);
                }
            }
            let identified = identify(&model, &noisy, Path::new(name)).unwrap_or_else(|e| panic!("{e}"));
            for p in &identified.parameters {
                let z = (p.value - p.described) / p.std_dev;
                robot_inside += usize::from(z.abs() <= 1.96);
                squares += z * z;
                robot_total += 1;
            }
        }
        println!("{name}: {robot_inside} of {robot_total} 95 % intervals hold the true base parameter");
        inside += robot_inside;
        total += robot_total;
    }
    let coverage = inside as f64 / total as f64;
    println!(
        "coverage {coverage:.3} over {total} intervals (noise {NOISE} of each joint's RMS torque); mean squared standardised error {:.3}",
        squares / total as f64
    );
    assert!((0.92..=0.98).contains(&coverage), "95 % intervals cover {coverage:.3} of the true values");
}

/// Positions and torques alone, sampled at 500 Hz: the velocities and accelerations estimated
/// by the zero-phase filter (20 Hz) and differences predict the torques to within 0.1 % of
/// their RMS (5e-5 on the lab arm, 1e-5 on the spatial arm).
#[test]
fn positions_alone_are_enough() {
    for name in ["lab_2dof", "paper_3dof_spatial"] {
        let chain = chain(name);
        let model = Model::derive(&chain);
        let exact = simulated(&chain, &model, FAST);
        let file = Path::new("positions.csv");
        let log = Log::parse(&positions_csv(&exact), file, chain.dof())
            .and_then(|log| log.with_motion(file, 20.0))
            .unwrap_or_else(|e| panic!("{e}"));
        let identified = identify(&model, &log, file).unwrap_or_else(|e| panic!("{e}"));
        assert_predicts(name, &identified, &exact);
    }
}

/// The motion of [`positions_alone_are_enough`]: five seconds at 500 Hz.
const FAST: ExciteOptions = ExciteOptions { period: 5.0, harmonics: 4, rate: 500.0 };

/// Each joint's RMS torque over `log`.
fn rms(log: &Log) -> Vec<f64> {
    (0..log.tau[0].len())
        .map(|j| (log.tau.iter().map(|t| t[j] * t[j]).sum::<f64>() / log.tau.len() as f64).sqrt())
        .collect()
}

/// The fit predicts each joint's torques to within 0.1 % of its RMS torque over `exact`.
fn assert_predicts(name: &str, identified: &Identification, exact: &Log) {
    for (j, (residual, scale)) in identified.residual_rms.iter().zip(rms(exact)).enumerate() {
        println!("{name} joint {}: residual RMS {residual:.3e} of RMS torque {scale:.3e}", j + 1);
        assert!(*residual <= 1e-3 * scale, "{name} joint {}: residual {residual} against {scale}", j + 1);
    }
}

/// `log` as a CSV log of positions and torques alone.
fn positions_csv(log: &Log) -> String {
    let dof = log.q[0].len();
    let header: Vec<String> = std::iter::once("t".to_owned())
        .chain(["q", "tau"].iter().flat_map(|p| (1..=dof).map(move |j| format!("{p}{j}"))))
        .collect();
    let mut text = header.join(",") + "\n";
    for k in 0..log.time.len() {
        let fields = std::iter::once(log.time[k]).chain(log.q[k].iter().copied()).chain(log.tau[k].iter().copied());
        text += &(fields.map(|x| format!("{x:e}")).collect::<Vec<_>>().join(",") + "\n");
    }
    text
}

/// One period of a motion, `log`, run `times` over, one period of `period` s after another.
fn repeated(log: &Log, period: f64, times: usize) -> Log {
    let again = |series: &[Vec<f64>]| -> Vec<Vec<f64>> { (0..times).flat_map(|_| series.iter().cloned()).collect() };
    Log {
        time: (0..times).flat_map(|p| log.time.iter().map(move |t| t + p as f64 * period)).collect(),
        q: again(&log.q),
        qd: log.qd.as_deref().map(again),
        qdd: log.qdd.as_deref().map(again),
        tau: again(&log.tau),
    }
}

/// The worst error of the identified base parameters relative to the described ones (to a
/// thousandth of the largest, where one is near zero).
fn worst_error(identified: &Identification) -> f64 {
    let largest = identified.parameters.iter().fold(0f64, |m, p| m.max(p.described.abs()));
    identified
        .parameters
        .iter()
        .map(|p| (p.value - p.described).abs() / p.described.abs().max(largest * 1e-3))
        .fold(0.0, f64::max)
}

/// Decimation by parallel filtering. Exact torques logged at 500 Hz, one sample in ten kept:
/// the base parameters to 1e-9, which holds only if the regressor and the torques went through
/// the same filter. Then a 100 Hz ripple of 5 % of each joint's RMS torque, which plain
/// down-sampling to 50 Hz would alias onto 0 Hz, a constant offset on every torque: after the
/// anti-alias filter (20 Hz, 9e-4 of the ripple's power left) the fit predicts the exact torques
/// at the kept samples to 0.1 % of their RMS.
#[test]
fn decimation_filters_the_regressor_and_the_torques_alike() {
    let fit = Fit { decimate: NonZeroUsize::new(10).expect("not zero"), ..Fit::default() };
    for name in ["lab_2dof", "paper_3dof_spatial"] {
        let chain = chain(name);
        let model = Model::derive(&chain);
        let exact = simulated(&chain, &model, FAST);
        let identified = identify_with(&model, &exact, Path::new(name), fit).unwrap_or_else(|e| panic!("{e}"));
        // One in ten of the samples past the filter's first and last 32 (8 / (2π · 20 Hz) s).
        assert_eq!(identified.samples, (exact.time.len() - 2 * 32).div_ceil(10));
        let worst = worst_error(&identified);
        println!(
            "{name}: exact torques decimated by 10, {} samples, worst relative error {worst:.2e}",
            identified.samples
        );
        assert!(worst <= 1e-9, "{name}: decimated exact torques give {worst:e}");
        let mut ripple = exact.clone();
        let scale = rms(&exact);
        for (t, row) in ripple.time.iter().zip(&mut ripple.tau) {
            for (j, tau) in row.iter_mut().enumerate() {
                let phase = std::f64::consts::TAU * 100.0 * t + j as f64;
                *tau += 0.05 * std::f64::consts::SQRT_2 * scale[j] * phase.sin();
            }
        }
        let identified = identify_with(&model, &ripple, Path::new(name), fit).unwrap_or_else(|e| panic!("{e}"));
        for j in 0..chain.dof() {
            let errors: Vec<f64> = identified
                .time
                .iter()
                .zip(&identified.predicted)
                .map(|(t, predicted)| predicted[j] - exact.tau[(t * FAST.rate).round() as usize][j])
                .collect();
            let error = (errors.iter().map(|e| e * e).sum::<f64>() / errors.len() as f64).sqrt();
            println!(
                "{name} joint {}: a 100 Hz ripple of 5 % RMS, decimated: the exact torques predicted to {:.2e} of their RMS",
                j + 1,
                error / scale[j]
            );
            assert!(error <= 1e-3 * scale[j], "{name} joint {}: {error} against {}", j + 1, scale[j]);
        }
    }
}

/// Averaging over periods. Positions alone over three periods: every sample of the mean period
/// is kept (the filter and the differences wrap round it) and the fit predicts the torques to
/// 0.1 %. Torques with noise of 2 % of their RMS over four periods: the fit's residual RMS is
/// half the noise's deviation (1/√4), to 10 % (the first step's `σ` is not: where one joint's
/// torques are small, the others' noise leaks into its ordinary least-squares residual).
#[test]
fn averaging_over_periods_keeps_every_sample_and_halves_the_noise_of_four() {
    let mut rng = SmallRng::seed_from_u64(0xa7e_4a6e);
    for name in ["lab_2dof", "paper_3dof_spatial"] {
        let chain = chain(name);
        let model = Model::derive(&chain);
        let exact = simulated(&chain, &model, FAST);
        let file = Path::new("periods.csv");
        let three = repeated(&exact, FAST.period, 3);
        let log = Log::parse(&positions_csv(&three), file, chain.dof())
            .and_then(|log| log.period_mean(file, FAST.period, 20.0))
            .unwrap_or_else(|e| panic!("{e}"));
        let identified = identify(&model, &log, file).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(identified.samples, exact.time.len(), "{name}: every sample of the period");
        assert_predicts(name, &identified, &exact);

        let scale = rms(&exact);
        let mut noisy = repeated(&exact, FAST.period, 4);
        for row in &mut noisy.tau {
            for (j, tau) in row.iter_mut().enumerate() {
                *tau += NOISE * scale[j] * normal(&mut rng);
            }
        }
        let log = noisy.period_mean(file, FAST.period, 20.0).unwrap_or_else(|e| panic!("{e}"));
        let identified = identify(&model, &log, file).unwrap_or_else(|e| panic!("{e}"));
        for (j, residual) in identified.residual_rms.iter().enumerate() {
            let ratio = residual / (NOISE * scale[j]);
            println!("{name} joint {}: residual RMS of the mean of four periods {ratio:.3} of the noise's", j + 1);
            assert!((0.45..=0.55).contains(&ratio), "{name} joint {}: the residual is {ratio} of the noise's", j + 1);
        }
    }
    // A period that is no whole number of steps (2500.25 of 2 ms), and a log of one period.
    let chain = chain("lab_2dof");
    let exact = simulated(&chain, &Model::derive(&chain), FAST);
    let file = Path::new("log.csv");
    let error = repeated(&exact, FAST.period, 3).period_mean(file, 5.0005, 20.0).expect_err("not whole");
    assert!(matches!(error.problem, DataProblem::PeriodNotWhole { .. }), "{error}");
    let error = exact.period_mean(file, FAST.period, 20.0).expect_err("one period");
    assert!(matches!(error.problem, DataProblem::TooFewPeriods { .. }), "{error}");
    assert!(error.to_string().contains("less than two periods of 5 s"), "{error}");
}

/// Each kind of bad log, and the error it gets.
#[test]
fn bad_logs_are_errors_that_say_what_is_wrong() {
    let file = Path::new("log.csv");
    let parse = |text: &str| Log::parse(text, file, 2).map(|_| ()).map_err(|e| (e.problem.clone(), e.to_string()));
    let cases: [(&str, &str); 7] = [
        ("", "`log.csv` is empty"),
        ("t,q1,tau1,tau2\n0,0,0,0\n", "`log.csv` has no column q2"),
        ("t,q1,q2,tau1,tau2,q1\n", "`log.csv` has two columns `q1`"),
        ("t,q1,q2,tau1,tau2\n0,0,0,0\n", "`log.csv`, line 2: 4 fields where the header has 5"),
        ("t,q1,q2,tau1,tau2\n0,0,zero,0,0\n", "`log.csv`, line 2, column `q2`: `zero` is not a number"),
        ("t,q1,q2,tau1,tau2\n0,0,0,NaN,0\n", "`log.csv`, line 2, column `tau1`: not a finite number"),
        ("t,q1,q2,tau1,tau2\n0,0,0,0,0\n0,0,0,0,0\n", "`log.csv`, line 3: time 0 s does not come after 0 s"),
    ];
    for (text, expected) in cases {
        let (_, message) = parse(text).expect_err(text);
        assert!(message.starts_with(&format!("error: {expected}")), "{text:?} gave\n{message}");
    }
    // Velocities without accelerations.
    let (problem, _) = parse("t,q1,q2,qd1,qd2,tau1,tau2\n").expect_err("no qdd");
    assert_eq!(
        problem,
        DataProblem::MissingColumns {
            missing: vec!["qdd1".into(), "qdd2".into()],
            found: ["t", "q1", "q2", "qd1", "qd2", "tau1", "tau2"].map(String::from).to_vec()
        }
    );
    // An uneven rate where velocities are to be estimated, a cut-off past Nyquist.
    let uneven = Log::parse("t,q1,q2,tau1,tau2\n0,0,0,0,0\n0.01,0,0,0,0\n0.03,0,0,0,0\n", file, 2).expect("parses");
    assert!(
        matches!(uneven.with_motion(file, 5.0).map(|_| ()), Err(e) if matches!(e.problem, DataProblem::NotUniform { line: 3, .. }))
    );
    let even = Log::parse("t,q1,q2,tau1,tau2\n0,0,0,0,0\n0.01,0,0,0,0\n0.02,0,0,0,0\n", file, 2).expect("parses");
    assert!(
        matches!(even.with_motion(file, 60.0).map(|_| ()), Err(e) if matches!(e.problem, DataProblem::CutoffTooHigh { .. }))
    );
    // Too few samples, and a motion that leaves a parameter unseen (joint 2 held still).
    let chain = chain("lab_2dof");
    let model = Model::derive(&chain);
    // A log of velocities and accelerations with no sample: an error, not a panic.
    let empty = Log::parse("t,q1,q2,qd1,qd2,qdd1,qdd2,tau1,tau2\n", file, 2).expect("parses");
    let error = identify(&model, &empty, file).map(|_| ()).expect_err("no sample");
    assert!(matches!(error.problem, DataProblem::TooFewSamples { samples: 0, .. }), "{error}");
    let short = Log {
        time: vec![0.0, 1.0],
        q: vec![vec![0.0; 2]; 2],
        qd: Some(vec![vec![0.0; 2]; 2]),
        qdd: Some(vec![vec![0.0; 2]; 2]),
        tau: vec![vec![0.0; 2]; 2],
    };
    assert!(
        matches!(identify(&model, &short, file).map(|_| ()), Err(e) if matches!(e.problem, DataProblem::TooFewSamples { samples: 2, needed: 12 }))
    );
    let mut still = simulated(&chain, &model, OPTIONS);
    for k in 0..still.time.len() {
        still.q[k][1] = 0.3;
        still.qd.as_mut().expect("given")[k][1] = 0.0;
        still.qdd.as_mut().expect("given")[k][1] = 0.0;
    }
    let error = identify(&model, &still, file).map(|_| ()).expect_err("joint 2 never moves");
    assert!(matches!(error.problem, DataProblem::RankDeficient { .. }), "{error}");
    println!("{error}");
}

/// The load of the payload tests, in the tool frame: 0.6 kg, its centre of mass off every axis,
/// an inertia of a small box turned off its axes.
const LOAD: MassProperties =
    MassProperties { mass: 0.6, com: [0.03, -0.02, 0.04], inertia: [2.0e-3, 3.0e-3, 1.5e-3, 2.0e-4, -1.0e-4, 5.0e-5] };

/// `chain` with `load` fixed at its tool frame: a fixed row of no offset carrying it.
fn carrying(chain: &Chain, load: MassProperties) -> Chain {
    let mut loaded = chain.clone();
    loaded.rows.push(Row { link: Some(load), ..Row::new(JointKind::Fixed, Dh::default()) });
    loaded
}

/// Payload identification, the arm known: a planar arm (the paper's two links) and a spatial
/// one (its three), the load's torques from the reference RNEA of the arm carrying it. Exact
/// torques give each combination the chain moves to 1e-9 of the load's (the planar arm sees
/// four, `ZZ`, `MX`, `MY`, `M`; the spatial one all ten); with noise of 2 % of each joint's RMS torque, the 95 %
/// intervals hold the true combinations 92–98 % of the time.
#[test]
fn a_payload_at_the_tool_is_identified_the_arm_known() {
    let mut rng = SmallRng::seed_from_u64(0x10ad_0a7e);
    let (mut inside, mut total) = (0usize, 0usize);
    for (name, seen) in [("paper_2dof", 4), ("paper_3dof_spatial", 10)] {
        let arm = chain(name);
        let model = Model::derive(&arm);
        let loaded = carrying(&arm, LOAD);
        let motion = simulated(&arm, &model, OPTIONS);
        let tau: Vec<Vec<f64>> = (0..motion.time.len())
            .map(|k| {
                let (q, qd, qdd) =
                    (&motion.q[k], &motion.qd.as_ref().expect("given")[k], &motion.qdd.as_ref().expect("given")[k]);
                reference::inverse_dynamics(&loaded, q, qd, qdd).as_slice().to_vec()
            })
            .collect();
        let exact = Log { tau, ..motion };
        let identified =
            identify_payload(&model, &exact, Path::new(name), Fit::default(), &LOAD).unwrap_or_else(|e| panic!("{e}"));
        let kept: Vec<&str> = identified.parameters.iter().map(|p| p.name.as_str()).collect();
        let worst = worst_error(&identified);
        println!(
            "{name}: the load's {} combinations the chain moves ({}), worst relative error {worst:.2e}",
            kept.len(),
            kept.join(", ")
        );
        assert_eq!(kept.len(), seen, "{name}: {kept:?}");
        assert!(worst <= 1e-9, "{name}: exact torques give the load to {worst:e}");
        let scale = rms(&exact);
        let (mut robot_inside, mut robot_total) = (0, 0);
        for _ in 0..REALISATIONS {
            let mut noisy = exact.clone();
            for row in &mut noisy.tau {
                for (j, tau) in row.iter_mut().enumerate() {
                    *tau += NOISE * scale[j] * normal(&mut rng);
                }
            }
            let identified = identify_payload(&model, &noisy, Path::new(name), Fit::default(), &LOAD)
                .unwrap_or_else(|e| panic!("{e}"));
            for p in &identified.parameters {
                robot_inside += usize::from(((p.value - p.described) / p.std_dev).abs() <= 1.96);
                robot_total += 1;
            }
        }
        println!("{name}: {robot_inside} of {robot_total} 95 % intervals hold the load's combination");
        inside += robot_inside;
        total += robot_total;
    }
    let coverage = inside as f64 / total as f64;
    println!("payload coverage {coverage:.3} over {total} intervals");
    assert!((0.92..=0.98).contains(&coverage), "95 % intervals cover {coverage:.3} of the load's values");
}

/// The consistent fit of the arm itself, from exact torques: every body's pseudo-inertia
/// positive definite (the seed arms' thin rods and point masses lie on the set's edge, which the
/// barrier keeps off), and the torques predicted as the least-squares fit predicts them, to
/// 1e-5 of their RMS (the barrier's last weight bounds the loss to 4 · bodies · 10⁻¹² of the
/// mean squared torque, a few 1e-6 in RMS).
#[test]
fn consistent_standard_parameters_reproduce_an_exact_fit() {
    let fit = Fit { consistent: true, ..Fit::default() };
    for name in ROBOTS {
        let chain = chain(name);
        let model = Model::derive(&chain);
        let exact = simulated(&chain, &model, OPTIONS);
        let identified = identify_with(&model, &exact, Path::new(name), fit).unwrap_or_else(|e| panic!("{e}"));
        let consistent = identified.consistent.as_ref().expect("asked for");
        let margins = consistent.margin.iter().map(|m| format!("{m:.1e}")).collect::<Vec<_>>().join(", ");
        let scale = rms(&exact);
        let worst = consistent.residual_rms.iter().zip(&scale).map(|(r, s)| r / s).fold(0.0, f64::max);
        println!("{name}: consistent bodies (margins {margins}), torques predicted to {worst:.2e} of their RMS");
        assert!(consistent.margin.iter().all(|&m| m > 0.0), "{name}: {margins}");
        assert!(worst <= 1e-5, "{name}: the consistent fit predicts the torques to {worst:e}");
    }
}

/// A light load (50 g) on the paper's spatial arm, whose motion shows all ten of its
/// parameters, with torque noise of 2 %: the first realisation whose least-squares load is no
/// body at all (its pseudo-inertia not positive semidefinite) gets a consistent one, which
/// predicts the torques within 1 % of the least-squares residual.
#[test]
fn a_load_least_squares_makes_unphysical_comes_back_physical() {
    const LIGHT: MassProperties =
        MassProperties { mass: 0.05, com: [0.01, 0.0, 0.02], inertia: [2.0e-5, 2.5e-5, 1.5e-5, 0.0, 0.0, 0.0] };
    let mut rng = SmallRng::seed_from_u64(0xc0_5157);
    let arm = chain("paper_3dof_spatial");
    let model = Model::derive(&arm);
    let loaded = carrying(&arm, LIGHT);
    let motion = simulated(&arm, &model, OPTIONS);
    let tau: Vec<Vec<f64>> = (0..motion.time.len())
        .map(|k| {
            let (qd, qdd) = (motion.qd.as_ref().expect("given"), motion.qdd.as_ref().expect("given"));
            reference::inverse_dynamics(&loaded, &motion.q[k], &qd[k], &qdd[k]).as_slice().to_vec()
        })
        .collect();
    let exact = Log { tau, ..motion };
    let scale = rms(&exact);
    let fit = Fit { consistent: true, ..Fit::default() };
    for attempt in 0..50 {
        let mut noisy = exact.clone();
        for row in &mut noisy.tau {
            for (j, tau) in row.iter_mut().enumerate() {
                *tau += NOISE * scale[j] * normal(&mut rng);
            }
        }
        let identified =
            identify_payload(&model, &noisy, Path::new("light"), fit, &LIGHT).unwrap_or_else(|e| panic!("{e}"));
        let least_squares: Vec<f64> = identified.parameters.iter().map(|p| p.value).collect();
        let plain = margin(&pseudo_inertia(&least_squares));
        if plain >= 0.0 {
            continue;
        }
        let consistent = identified.consistent.as_ref().expect("asked for");
        let values: Vec<f64> = consistent.standard.iter().map(|p| p.value).collect();
        let fixed = margin(&pseudo_inertia(&values));
        println!(
            "realisation {attempt}: least squares gives mass {:.4} kg and a pseudo-inertia margin {plain:.2e}; the consistent load mass {:.4} kg, margin {fixed:.2e}",
            least_squares[9], values[9]
        );
        for (j, (consistent, plain)) in consistent.residual_rms.iter().zip(&identified.residual_rms).enumerate() {
            println!("joint {}: residual RMS {consistent:.4e} consistent, {plain:.4e} least squares", j + 1);
            assert!(*consistent <= 1.01 * plain, "joint {}: {consistent} against {plain}", j + 1);
        }
        assert!(fixed > 0.0, "the consistent load's margin is {fixed}");
        return;
    }
    panic!("no realisation of 50 gave an unphysical least-squares load");
}

/// `excite` on vendors' URDFs (the UR5's and the Panda's, `tests/data/urdf`), each joint held to
/// the file's `<limit lower upper velocity effort>` and, the files giving none, to 8 rad/s² of
/// acceleration: every written sample within every limit, the torques by the reference RNEA
/// along the motion (not the generator's inverse dynamics, which `excite` used); the motion at
/// rest at its start, at the middle of each range, and at its end.
#[test]
fn excitation_keeps_to_a_vendors_limits_and_starts_and_ends_at_rest() {
    let robots = [("ur5.urdf", Some("base_link"), "tool0"), ("panda.urdf", None, "panda_link8")];
    for (file, base, tip) in robots {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/urdf").join(file);
        let options = ReadOptions { base: base.map(Into::into), tip: Some(tip.into()), ..ReadOptions::default() };
        let chain = eomgen_codegen::read(&path, &options).unwrap_or_else(|e| panic!("{e}")).chain;
        let model = Model::derive(&chain);
        let limits: Vec<JointLimits> = chain
            .rows
            .iter()
            .filter(|row| row.kind.variable().is_some())
            .map(|row| JointLimits {
                position: row.limits,
                velocity: row.max_velocity,
                acceleration: Some(8.0),
                effort: row.max_effort,
            })
            .collect();
        assert!(limits.iter().all(|l| l.velocity.is_some() && l.effort.is_some()), "{file}: {limits:?}");
        let motion = excite(&model, &limits, None, ExciteOptions { period: 8.0, harmonics: 4, rate: 100.0 })
            .unwrap_or_else(|e| panic!("{e}"));
        let mut worst = [0f64; 4];
        for k in 0..motion.time.len() {
            let (q, qd, qdd) = (&motion.q[k], &motion.qd[k], &motion.qdd[k]);
            let tau = reference::inverse_dynamics(&chain, q, qd, qdd);
            for (j, limit) in limits.iter().enumerate() {
                let [low, high] = limit.position.unwrap_or([f64::NEG_INFINITY, f64::INFINITY]);
                let ratios = [
                    if q[j] > 0.5 * (low + high) {
                        (q[j] - 0.5 * (low + high)) / (0.5 * (high - low))
                    } else {
                        (0.5 * (low + high) - q[j]) / (0.5 * (high - low))
                    },
                    qd[j].abs() / limit.velocity.unwrap_or(f64::INFINITY),
                    qdd[j].abs() / limit.acceleration.unwrap_or(f64::INFINITY),
                    tau[j].abs() / limit.effort.unwrap_or(f64::INFINITY),
                ];
                for (w, r) in worst.iter_mut().zip(ratios) {
                    *w = w.max(if r.is_nan() { 0.0 } else { r });
                }
            }
        }
        println!(
            "{file}: {} samples, condition number {:.2}; the largest share of a limit used: range {:.3}, speed {:.3}, acceleration {:.3}, torque {:.3}",
            motion.time.len(),
            motion.condition_number,
            worst[0],
            worst[1],
            worst[2],
            worst[3]
        );
        // The reference's torques and the generator's agree to rounding; 1e-9 of slack for it.
        assert!(worst.iter().all(|&w| w <= 1.0 + 1e-9), "{file}: a limit exceeded: {worst:?}");
        for k in [0, motion.time.len() - 1] {
            let (qd, qdd) = (&motion.qd[k], &motion.qdd[k]);
            // The last sample is one step before the period's end, where it is at rest again.
            let step = if k == 0 { 0.0 } else { 1.0 / 100.0 };
            for j in 0..chain.dof() {
                let bound = step * limits[j].acceleration.unwrap_or(0.0) * 1.01;
                assert!(qd[j].abs() <= 1e-12 + bound, "{file}: joint {} moves at {} at sample {k}", j + 1, qd[j]);
                if k == 0 {
                    assert!(qdd[j].abs() <= 1e-12, "{file}: joint {} accelerates at {} at t = 0", j + 1, qdd[j]);
                    let [low, high] = limits[j].position.unwrap_or([-1.0, 1.0]);
                    assert!(
                        (motion.q[0][j] - 0.5 * (low + high)).abs() <= 1e-9,
                        "{file}: joint {} starts at {}",
                        j + 1,
                        motion.q[0][j]
                    );
                }
            }
        }
    }
}

/// Torque limits below what the designed motion takes: the motion is shrunk until the largest
/// torque, by the reference RNEA at every sample, is within them, and no further (the binding
/// joint at over 99 % of its limit); limits below what holding the start pose takes are an error
/// naming the joint.
#[test]
fn torque_limits_shrink_the_motion_to_them() {
    let chain = chain("paper_3dof_spatial");
    let model = Model::derive(&chain);
    let free = excite(&model, &limits(&chain), None, OPTIONS).unwrap_or_else(|e| panic!("{e}"));
    let held: Vec<f64> = reference::inverse_dynamics(&chain, &free.q[0], &[0.0; 3], &[0.0; 3]).as_slice().to_vec();
    // Halfway between what holding the start takes and what the free motion's peak takes.
    let capped: Vec<JointLimits> = limits(&chain)
        .into_iter()
        .zip(free.peaks.iter().zip(&held))
        .map(|(limit, (peak, held))| JointLimits { effort: Some(0.5 * (peak.effort + held.abs())), ..limit })
        .collect();
    let motion = excite(&model, &capped, None, OPTIONS).unwrap_or_else(|e| panic!("{e}"));
    let mut share = vec![0f64; 3];
    for k in 0..motion.time.len() {
        let tau = reference::inverse_dynamics(&chain, &motion.q[k], &motion.qd[k], &motion.qdd[k]);
        for (j, s) in share.iter_mut().enumerate() {
            *s = s.max(tau[j].abs() / capped[j].effort.expect("given"));
        }
    }
    println!("paper_3dof_spatial: each joint's largest share of its torque limit {share:.4?}");
    assert!(share.iter().all(|&s| s <= 1.0 + 1e-9), "{share:?}");
    assert!(share.iter().any(|&s| s >= 0.99), "the motion was shrunk further than the limits ask: {share:?}");
    let mut below = capped.clone();
    below[1].effort = Some(0.5 * held[1].abs());
    let error = excite(&model, &below, None, OPTIONS).expect_err("joint 2 cannot hold the pose");
    assert!(error.to_string().starts_with("at rest at the start pose joint 2 already takes"), "{error}");
    // A start on the edge of a range (0.05 of [0, 1], less its 5 % margins) leaves no room; a
    // period of 255.5 samples is none a log could be averaged over.
    let mut edge = limits(&chain);
    edge[0].position = Some([0.0, 1.0]);
    let error = excite(&model, &edge, Some(&[0.05, 0.0, 0.0]), OPTIONS).expect_err("no room");
    assert!(matches!(error, ExciteError::NoRoom { joint: 0 }), "{error}");
    let odd = ExciteOptions { period: 2.555, ..OPTIONS };
    let error = excite(&model, &limits(&chain), None, odd).expect_err("not whole");
    assert!(matches!(error, ExciteError::PeriodNotWhole { .. }), "{error}");
}
