//! `eomgen identify`: the base parameters from logged motion and torques, by weighted least
//! squares on the base regressor (the generated `base_regressor`, evaluated from the very graph
//! the module's function is rendered from).
//!
//! The log is a CSV file with a header: `t` (or `time`, s), `q1 … qn`, `tau1 … taun`, and
//! optionally `qd1 … qdn` and `qdd1 … qddn`; other columns are ignored. Where velocities and
//! accelerations are not given they are estimated from the positions: a zero-phase low-pass
//! filter (a second-order Butterworth run forwards and backwards, so fourth order in amplitude
//! and no delay), then central differences. The torques are left as they are: least squares
//! averages their noise, and a filter would smooth the step Coulomb friction makes where a joint
//! turns back, which `sign(q̇)` in the regressor keeps. Each position series is extended at its ends by its
//! odd reflection over eight time constants of the filter first, so that the filter has started
//! when the samples begin; the reflection carries value and slope but not curvature, so the
//! samples of the first and last eight time constants (`8 / (2π f_c)` s each) are left out.
//!
//! Two steps a log usually needs come before the fit, each on request. A log of a periodic
//! motion over several periods is averaged over them, sample by sample ([`Log::period_mean`]),
//! and its velocities estimated round the one mean period, so that none is left out. A log
//! sampled faster than the motion needs is decimated by Gautier's parallel filtering
//! ([`Fit::decimate`]): the regressor's columns and the torques go through one zero-phase
//! low-pass, so the step of Coulomb friction is smoothed on both sides alike and `Y β = τ`
//! still holds, and then one sample in so many is kept.
//!
//! The weights are those of the usual two-step method: ordinary least squares first, each
//! joint's residual variance `σⱼ² = ‖ρⱼ‖² / (S − B)` from it (S samples, B base parameters),
//! then each joint's rows divided by `σⱼ` and solved again. The standard deviations are the
//! square roots of the diagonal of `(Wᵀ W)⁻¹` of the weighted regressor `W`, the torques'
//! errors taken as independent and of those variances, scaled by the weighted residuals'
//! variance `‖ρ_w‖² / (S n − B)` (about 1).

use std::fmt;
use std::num::NonZeroUsize;
use std::path::{Path, PathBuf};

use nalgebra::{DMatrix, DVector};

use crate::algebra::graph::Arg;
use crate::catalogue::model::Model;
use crate::catalogue::{Function, Generated, Inputs};
use crate::error::write_plain;
use crate::model::parameters;

mod consistent;
mod payload;

pub use consistent::{Consistent, Named, margin, pseudo_inertia};
pub use payload::identify_payload;

/// A stacked regressor whose smallest singular value is below this fraction of its largest has
/// no full rank: the motion leaves some base parameter unseen.
pub const RANK_TOLERANCE: f64 = 1e-10;

/// Motion and torques, one entry per sample, each `DOF` long.
#[derive(Clone, Debug, PartialEq)]
pub struct Log {
    /// s, increasing.
    pub time: Vec<f64>,
    /// Joint positions: rad, m for prismatic joints.
    pub q: Vec<Vec<f64>>,
    /// Joint velocities, given or estimated ([`Log::with_motion`]).
    pub qd: Option<Vec<Vec<f64>>>,
    /// Joint accelerations, given or estimated.
    pub qdd: Option<Vec<Vec<f64>>>,
    /// Joint torques: N·m, N for prismatic joints.
    pub tau: Vec<Vec<f64>>,
}

/// What is wrong with a log, or with identifying from it; lines count from 1, the header's.
#[derive(Clone, Debug, PartialEq)]
#[allow(missing_docs, reason = "each variant says what its fields are")]
pub enum DataProblem {
    /// The file has no header line.
    Empty,
    /// Columns the robot needs are not in the header.
    MissingColumns { missing: Vec<String>, found: Vec<String> },
    /// A column named twice.
    DuplicateColumn(String),
    /// A line with another number of fields than the header.
    RowLength { line: usize, expected: usize, found: usize },
    /// A field that is not a number.
    NotANumber { line: usize, column: String, text: String },
    /// NaN or infinite.
    NotFinite { line: usize, column: String },
    /// A time not after the one before it.
    TimeNotIncreasing { line: usize, previous: f64, time: f64 },
    /// Fewer samples than the parameters need.
    TooFewSamples { samples: usize, needed: usize },
    /// A log not sampled at a steady rate, where `needed_by` needs one.
    NotUniform { line: usize, step: f64, mean: f64, needed_by: SteadyFor },
    /// A period of the motion that is not a whole number of the log's sample steps.
    PeriodNotWhole { period: f64, step: f64 },
    /// A log shorter than the two periods averaging needs.
    TooFewPeriods { period: f64, span: f64 },
    /// A payload asked of a chain whose tool sits on the base, where no joint carries it.
    PayloadOnBase,
    /// The consistent fit's Newton iteration found no step.
    ConsistencyFailed,
    /// A cut-off at or above the Nyquist frequency.
    CutoffTooHigh { cutoff: f64, nyquist: f64 },
    /// The stacked base regressor has no full rank.
    RankDeficient { condition: f64, weakest: String },
}

/// What needs a log sampled at a steady rate.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SteadyFor {
    /// Velocities and accelerations estimated from the positions ([`Log::with_motion`]).
    Differences,
    /// The anti-alias filter of decimation ([`Fit::decimate`]).
    Decimation,
    /// Averaging over periods ([`Log::period_mean`]), which matches samples by their place in
    /// the period.
    Periods,
}

/// A [`DataProblem`] of a file.
#[derive(Clone, Debug, PartialEq)]
pub struct DataError {
    /// The log.
    pub file: PathBuf,
    /// What is wrong.
    pub problem: DataProblem,
}

impl fmt::Display for DataError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let file = self.file.display();
        let (message, help): (String, Option<String>) = match &self.problem {
            DataProblem::Empty => {
                (format!("`{file}` is empty"), Some("the first line is the header: t, q1, …, tau1, …".into()))
            }
            DataProblem::MissingColumns { missing, found } => (
                format!("`{file}` has no column {}", missing.join(", ")),
                Some(format!(
                    "its header has {}; the log needs t, q1 … qn and tau1 … taun, and qd1 … qdn and qdd1 … qddn \
                     together or neither (without them, both are estimated from the positions)",
                    found.join(", ")
                )),
            ),
            DataProblem::DuplicateColumn(name) => (format!("`{file}` has two columns `{name}`"), None),
            DataProblem::RowLength { line, expected, found } => {
                (format!("`{file}`, line {line}: {found} fields where the header has {expected}"), None)
            }
            DataProblem::NotANumber { line, column, text } => {
                (format!("`{file}`, line {line}, column `{column}`: `{text}` is not a number"), None)
            }
            DataProblem::NotFinite { line, column } => {
                (format!("`{file}`, line {line}, column `{column}`: not a finite number"), None)
            }
            DataProblem::TimeNotIncreasing { line, previous, time } => (
                format!("`{file}`, line {line}: time {time} s does not come after {previous} s"),
                Some("the samples must be in time order, each at its own time".into()),
            ),
            DataProblem::TooFewSamples { samples, needed } => (
                format!("`{file}` has {samples} samples; identifying the base parameters needs at least {needed}"),
                Some("log a longer motion (`eomgen excite` writes one)".into()),
            ),
            DataProblem::NotUniform { line, step, mean, needed_by } => (
                format!("`{file}`, line {line}: a time step of {step} s where the mean is {mean} s"),
                Some(
                    match needed_by {
                        SteadyFor::Differences => {
                            "estimating velocities from positions needs a steady rate; give qd1 … and qdd1 … columns instead"
                        }
                        SteadyFor::Decimation => {
                            "decimating filters the log at its sampling rate, which must be steady; resample it first, or leave out --decimate"
                        }
                        SteadyFor::Periods => {
                            "averaging over periods matches samples by their place in the period, which needs a steady rate; resample it first, or leave out --period"
                        }
                    }
                    .into(),
                ),
            ),
            DataProblem::PeriodNotWhole { period, step } => (
                format!(
                    "a period of {period} s is {:.4} of `{file}`'s sample steps of {step} s: averaging over periods needs a whole number of them, at least 3, the last period's samples within a tenth of a step of the first's",
                    period / step
                ),
                Some("give the period the motion was designed with (`eomgen excite --period`), logged at a rate that divides it".into()),
            ),
            DataProblem::ConsistencyFailed => (
                format!("no physically consistent parameters were found for the fit of `{file}`: its Newton iteration met a singular system"),
                Some("leave out --consistent for the least-squares fit alone, and check that the motion excites every base parameter".into()),
            ),
            DataProblem::PayloadOnBase => (
                "the tool sits on the base: no joint moves a payload there, and its torques show nothing of it".into(),
                Some("describe the chain out to the tool the payload is fixed to".into()),
            ),
            DataProblem::TooFewPeriods { period, span } => (
                format!("`{file}` spans {span} s, less than two periods of {period} s"),
                Some("averaging over periods needs at least two whole ones: log the motion repeated".into()),
            ),
            DataProblem::CutoffTooHigh { cutoff, nyquist } => (
                format!("a cut-off of {cutoff} Hz is not below the log's Nyquist frequency, {nyquist} Hz"),
                Some("give a lower --cutoff".into()),
            ),
            DataProblem::RankDeficient { condition, weakest } => (
                format!(
                    "the motion of `{file}` does not excite every base parameter: the stacked regressor's condition number is {condition:.3e}"
                ),
                Some(format!(
                    "`{weakest}` is the least seen; move that joint more (`eomgen excite` writes a motion that excites them all)"
                )),
            ),
        };
        write_plain(f, &message, help.as_deref())
    }
}

impl std::error::Error for DataError {}

impl Log {
    /// Reads a log for a chain of `dof` joints from the CSV text `text` of `file`.
    pub fn parse(text: &str, file: &Path, dof: usize) -> Result<Log, DataError> {
        let error = |problem| DataError { file: file.to_owned(), problem };
        let mut lines = text.lines().enumerate().filter(|(_, line)| !line.trim().is_empty());
        let (_, header) = lines.next().ok_or_else(|| error(DataProblem::Empty))?;
        let names: Vec<String> = header.split(',').map(|name| name.trim().to_owned()).collect();
        for (k, name) in names.iter().enumerate() {
            if names[..k].contains(name) {
                return Err(error(DataProblem::DuplicateColumn(name.clone())));
            }
        }
        let find = |name: &str| names.iter().position(|n| n == name);
        let time = find("t").or_else(|| find("time"));
        let group = |prefix: &str| (1..=dof).map(|j| find(&format!("{prefix}{j}"))).collect::<Vec<_>>();
        let (q, qd, qdd, tau) = (group("q"), group("qd"), group("qdd"), group("tau"));
        let mut missing: Vec<String> = Vec::new();
        if time.is_none() {
            missing.push("t".into());
        }
        for (prefix, columns) in [("q", &q), ("tau", &tau)] {
            missing.extend(
                columns.iter().enumerate().filter(|(_, c)| c.is_none()).map(|(j, _)| format!("{prefix}{}", j + 1)),
            );
        }
        // Velocities and accelerations come together or not at all.
        let given = |columns: &[Option<usize>]| columns.iter().any(Option::is_some);
        if given(&qd) || given(&qdd) {
            for (prefix, columns) in [("qd", &qd), ("qdd", &qdd)] {
                missing.extend(
                    columns.iter().enumerate().filter(|(_, c)| c.is_none()).map(|(j, _)| format!("{prefix}{}", j + 1)),
                );
            }
        }
        if !missing.is_empty() {
            return Err(error(DataProblem::MissingColumns { missing, found: names }));
        }
        let mut rows: Vec<(usize, Vec<f64>)> = Vec::new();
        for (index, line) in lines {
            let line_number = index + 1;
            let fields: Vec<&str> = line.split(',').map(str::trim).collect();
            if fields.len() != names.len() {
                return Err(error(DataProblem::RowLength {
                    line: line_number,
                    expected: names.len(),
                    found: fields.len(),
                }));
            }
            let mut values = Vec::with_capacity(fields.len());
            for (field, name) in fields.iter().zip(&names) {
                let value: f64 = field.parse().map_err(|_| {
                    error(DataProblem::NotANumber {
                        line: line_number,
                        column: name.clone(),
                        text: (*field).to_owned(),
                    })
                })?;
                if !value.is_finite() {
                    return Err(error(DataProblem::NotFinite { line: line_number, column: name.clone() }));
                }
                values.push(value);
            }
            rows.push((line_number, values));
        }
        let time_column = time.unwrap_or_default();
        for pair in rows.windows(2) {
            let (previous, (line, next)) = (pair[0].1[time_column], (&pair[1].0, &pair[1].1));
            if next[time_column] <= previous {
                return Err(error(DataProblem::TimeNotIncreasing { line: *line, previous, time: next[time_column] }));
            }
        }
        let take = |columns: &[Option<usize>]| -> Vec<Vec<f64>> {
            rows.iter().map(|(_, values)| columns.iter().map(|c| c.map_or(0.0, |c| values[c])).collect()).collect()
        };
        let motion = given(&qd);
        Ok(Log {
            time: rows.iter().map(|(_, values)| values[time_column]).collect(),
            q: take(&q),
            qd: motion.then(|| take(&qd)),
            qdd: motion.then(|| take(&qdd)),
            tau: take(&tau),
        })
    }

    /// The log with velocities and accelerations: its own, or estimated from the positions by
    /// the zero-phase filter at `cutoff` Hz and central differences, the ends left out ([the
    /// module](self)).
    pub fn with_motion(self, file: &Path, cutoff: f64) -> Result<Log, DataError> {
        if self.qd.is_some() {
            return Ok(self);
        }
        let error = |problem| DataError { file: file.to_owned(), problem };
        let step = steady_step(&self.time, file, SteadyFor::Differences)?;
        let filter = Butterworth::below(cutoff, step).map_err(error)?;
        let samples = self.time.len();
        // Eight time constants of the filter (`1 / (2π f_c)` each), in samples.
        let pad = (8.0 / (std::f64::consts::TAU * cutoff * step)).ceil() as usize;
        // The reflection carries value and slope over, not curvature: the accelerations settle
        // within the same eight time constants (to e⁻⁸), which are left out at each end.
        let needed = pad.saturating_mul(2).saturating_add(3);
        if samples < needed {
            return Err(error(DataProblem::TooFewSamples { samples, needed }));
        }
        let q = filter.columns(&self.q, pad, Ends::Reflected);
        let inner = pad + 1..samples - pad - 1;
        let (qd, qdd) = differences(&q, step, inner.clone().map(|i| (i - 1, i, i + 1)));
        Ok(Log {
            time: self.time[inner.clone()].to_vec(),
            qd: Some(qd),
            qdd: Some(qdd),
            q: q[inner.clone()].to_vec(),
            tau: self.tau[inner].to_vec(),
        })
    }

    /// One period of a periodic motion logged over several, every series averaged over the
    /// whole periods, sample by sample: the noise of positions and torques falls as `1/√P` for
    /// `P` periods. Without the log's own velocities and accelerations they are estimated from
    /// the mean positions as [`Log::with_motion`] does, the filter and the differences wrapping
    /// round the period, so that no sample is left out. `period` (s) must be a whole number of
    /// the log's steady sample steps; samples past the last whole period are not used.
    pub fn period_mean(self, file: &Path, period: f64, cutoff: f64) -> Result<Log, DataError> {
        let error = |problem| DataError { file: file.to_owned(), problem };
        let step = steady_step(&self.time, file, SteadyFor::Periods)?;
        let steps = period / step;
        let length = steps.round();
        // The last period's samples within a tenth of a step of the first's.
        let drift = (steps - length).abs() * (self.time.len() as f64 / length.max(1.0));
        if !(length >= 3.0 && drift <= 0.1) {
            return Err(error(DataProblem::PeriodNotWhole { period, step }));
        }
        let length = length as usize;
        let periods = self.time.len() / length;
        if periods < 2 {
            let span = self.time[self.time.len() - 1] - self.time[0] + step;
            return Err(error(DataProblem::TooFewPeriods { period, span }));
        }
        let mean = |series: &[Vec<f64>]| -> Vec<Vec<f64>> {
            (0..length)
                .map(|k| {
                    (0..series[k].len())
                        .map(|j| (0..periods).map(|p| series[p * length + k][j]).sum::<f64>() / periods as f64)
                        .collect()
                })
                .collect()
        };
        let (q, tau, time) = (mean(&self.q), mean(&self.tau), self.time[..length].to_vec());
        if let (Some(qd), Some(qdd)) = (&self.qd, &self.qdd) {
            return Ok(Log { time, q, qd: Some(mean(qd)), qdd: Some(mean(qdd)), tau });
        }
        let filter = Butterworth::below(cutoff, step).map_err(error)?;
        // Round the period at least once, and over four times the eight time constants
        // `with_motion` lets the filter settle in before and after the samples it keeps.
        let settle = (8.0 / (std::f64::consts::TAU * cutoff * step)).ceil() as usize;
        // (Past 64 periods a filter that has not settled has taken the motion out anyway.)
        let q = filter.columns(&q, settle.saturating_mul(4).clamp(length, 64 * length), Ends::Periodic);
        let (qd, qdd) = differences(&q, step, (0..length).map(|i| ((i + length - 1) % length, i, (i + 1) % length)));
        Ok(Log { time, q, qd: Some(qd), qdd: Some(qdd), tau })
    }
}

/// The sample step of `time`, where every step is within 1 % of the mean.
fn steady_step(time: &[f64], file: &Path, needed_by: SteadyFor) -> Result<f64, DataError> {
    let samples = time.len();
    if samples < 3 {
        return Err(DataError { file: file.to_owned(), problem: DataProblem::TooFewSamples { samples, needed: 3 } });
    }
    let mean = (time[samples - 1] - time[0]) / (samples - 1) as f64;
    for (k, pair) in time.windows(2).enumerate() {
        let step = pair[1] - pair[0];
        if (step - mean).abs() > 0.01 * mean {
            let problem = DataProblem::NotUniform { line: k + 3, step, mean, needed_by };
            return Err(DataError { file: file.to_owned(), problem });
        }
    }
    Ok(mean)
}

/// Central differences of `q` at the samples `(before, at, after)`: velocities and
/// accelerations.
fn differences(
    q: &[Vec<f64>],
    step: f64,
    at: impl Iterator<Item = (usize, usize, usize)>,
) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    at.map(|(before, i, after)| {
        let joints = 0..q[i].len();
        let qd = joints.clone().map(|j| (q[after][j] - q[before][j]) / (2.0 * step)).collect();
        let qdd = joints.map(|j| (q[after][j] - 2.0 * q[i][j] + q[before][j]) / (step * step)).collect();
        (qd, qdd)
    })
    .unzip()
}

/// How a series is carried on past its ends before it is filtered.
#[derive(Clone, Copy)]
enum Ends {
    /// By its odd reflection about each end (`2 x₀ − xₖ`), which carries on value and slope.
    Reflected,
    /// Round again: the series is one period.
    Periodic,
}

/// A second-order Butterworth low-pass section (bilinear transform, the cut-off prewarped).
struct Butterworth {
    b: [f64; 3],
    a: [f64; 2],
}

impl Butterworth {
    /// At `cutoff` cycles per sample (below ½).
    fn low_pass(cutoff: f64) -> Butterworth {
        let k = (std::f64::consts::PI * cutoff).tan();
        let norm = 1.0 / (1.0 + std::f64::consts::SQRT_2 * k + k * k);
        let b0 = k * k * norm;
        Butterworth {
            b: [b0, 2.0 * b0, b0],
            a: [2.0 * (k * k - 1.0) * norm, (1.0 - std::f64::consts::SQRT_2 * k + k * k) * norm],
        }
    }

    /// At `cutoff` Hz for samples `step` s apart, a cut-off below the Nyquist frequency.
    fn below(cutoff: f64, step: f64) -> Result<Butterworth, DataProblem> {
        let nyquist = 0.5 / step;
        if cutoff >= nyquist {
            return Err(DataProblem::CutoffTooHigh { cutoff, nyquist });
        }
        Ok(Butterworth::low_pass(cutoff * step))
    }

    /// The section run over `x` from its first value at rest (unit gain at zero frequency).
    fn forwards(&self, x: &[f64]) -> Vec<f64> {
        let (mut x1, mut x2, mut y1, mut y2) = (x[0], x[0], x[0], x[0]);
        x.iter()
            .map(|&x0| {
                let y0 = self.b[0] * x0 + self.b[1] * x1 + self.b[2] * x2 - self.a[0] * y1 - self.a[1] * y2;
                (x2, x1, y2, y1) = (x1, x0, y1, y0);
                y0
            })
            .collect()
    }

    /// Forwards, then backwards: no phase shift. The series is first carried on past each end
    /// by `pad` samples, as `ends` says, so that the filter's start-up passes before the
    /// samples begin.
    fn zero_phase(&self, x: &[f64], pad: usize, ends: Ends) -> Vec<f64> {
        let n = x.len();
        let pad = match ends {
            Ends::Reflected => pad.min(n - 1),
            Ends::Periodic => pad,
        };
        let at = |i: isize| -> f64 {
            let last = n as isize - 1;
            match ends {
                Ends::Reflected if i < 0 => 2.0 * x[0] - x[i.unsigned_abs()],
                Ends::Reflected if i > last => 2.0 * x[n - 1] - x[(2 * last - i) as usize],
                Ends::Reflected => x[i as usize],
                Ends::Periodic => x[i.rem_euclid(n as isize) as usize],
            }
        };
        let extended: Vec<f64> = (-(pad as isize)..(n + pad) as isize).map(at).collect();
        let mut y = self.forwards(&extended);
        y.reverse();
        let mut y = self.forwards(&y);
        y.reverse();
        y[pad..pad + n].to_vec()
    }

    /// [`Butterworth::zero_phase`] on each joint's column of `series` (one row per sample).
    fn columns(&self, series: &[Vec<f64>], pad: usize, ends: Ends) -> Vec<Vec<f64>> {
        let dof = series[0].len();
        let columns: Vec<Vec<f64>> = (0..dof)
            .map(|j| self.zero_phase(&series.iter().map(|row| row[j]).collect::<Vec<_>>(), pad, ends))
            .collect();
        (0..series.len()).map(|i| columns.iter().map(|c| c[i]).collect()).collect()
    }
}

/// One base parameter as identified.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Estimate {
    /// The standard parameter it keeps.
    pub name: String,
    /// Its combination of standard parameters.
    pub formula: String,
    /// The estimate.
    pub value: f64,
    /// Its standard deviation.
    pub std_dev: f64,
    /// What the description's parameters give.
    pub described: f64,
}

/// What identification finds.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Identification {
    /// The base parameters, in the order of the generated `base_parameters`.
    pub parameters: Vec<Estimate>,
    /// Of the weighted stacked base regressor: its largest singular value over its smallest.
    pub condition_number: f64,
    /// Per joint, of the measured less the predicted torques (N·m, N).
    pub residual_rms: Vec<f64>,
    /// Per joint, the weight's `σⱼ` (N·m, N).
    pub sigma: Vec<f64>,
    /// The samples used.
    pub samples: usize,
    /// The samples' times and their measured and predicted torques, for the plot.
    #[serde(skip)]
    pub time: Vec<f64>,
    /// Per sample, per joint.
    #[serde(skip)]
    pub measured: Vec<Vec<f64>>,
    /// Per sample, per joint: `Y_b β`.
    #[serde(skip)]
    pub predicted: Vec<Vec<f64>>,
    /// With [`Fit::consistent`], the standard parameters of bodies that can exist nearest the
    /// fit.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub consistent: Option<Consistent>,
}

/// How [`identify_with`] fits a log.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Fit {
    /// Keep one sample in this many (1: all), after the regressor and the torques alike have
    /// gone through the same zero-phase low-pass at 0.8 of the kept samples' Nyquist frequency
    /// (Gautier's parallel filtering): what lies above the kept rate, a drive's ripple or the
    /// noise of a fast log, is taken out rather than aliased, and `Y β = τ` still holds, the
    /// filter being linear and the same on both sides. The log must be sampled at a steady rate.
    pub decimate: NonZeroUsize,
    /// Find, beside the least-squares base parameters, standard parameters every body of which
    /// is physically consistent and that reproduce the fit ([`Consistent`], the module
    /// `consistent`'s method).
    pub consistent: bool,
}

impl Default for Fit {
    fn default() -> Fit {
        Fit { decimate: NonZeroUsize::MIN, consistent: false }
    }
}

/// The base parameters of `model` from `log` (with its motion, [`Log::with_motion`]), read from
/// `file`, every sample fitted.
pub fn identify(model: &Model, log: &Log, file: &Path) -> Result<Identification, DataError> {
    identify_with(model, log, file, Fit::default())
}

/// [`identify`], the log fitted as `fit` says.
pub fn identify_with(model: &Model, log: &Log, file: &Path, fit: Fit) -> Result<Identification, DataError> {
    let base = model.base();
    let regressor = Generated::BaseRegressor.lower(model);
    let (qd, qdd) = (log.qd.as_ref().unwrap_or(&log.q), log.qdd.as_ref().unwrap_or(&log.q));
    let stacked = stack(&regressor, log, (qd, qdd), base.count());
    let measured = DVector::from_iterator(stacked.nrows(), log.tau.iter().flatten().copied());
    let described = parameters::standard(&model.frames);
    let standard = fit.consistent.then(|| {
        let names = (0..described.len()).map(parameters::name).collect();
        consistent::Standard::of_chain(base.matrix(described.len()), described.clone(), names)
    });
    let columns = Parameters {
        names: base.kept().map(parameters::name).collect(),
        formulas: (0..base.count()).map(|b| base.formula(b)).collect(),
        described: base.values(&described),
        standard,
    };
    fit_columns(stacked, measured, &log.time, model.dof(), fit, columns, file)
}

/// What the columns of a stacked regressor stand for: per column, the parameter it keeps, its
/// combination of parameters, and what the description gives for it.
struct Parameters {
    names: Vec<String>,
    formulas: Vec<String>,
    described: Vec<f64>,
    /// For the consistent fit, the standard parameters behind them.
    standard: Option<consistent::Standard>,
}

/// The weighted least-squares fit of [the module](self): the torques `measured` on the
/// regressor `stacked` (one row per joint of each sample at `time`, `dof` to a sample, a column
/// per parameter of `columns`), decimated first as `fit` says.
fn fit_columns(
    stacked: DMatrix<f64>,
    measured: DVector<f64>,
    time: &[f64],
    dof: usize,
    fit: Fit,
    columns: Parameters,
    file: &Path,
) -> Result<Identification, DataError> {
    let error = |problem| DataError { file: file.to_owned(), problem };
    let b = stacked.ncols();
    let factor = fit.decimate.get();
    // More samples than parameters, so that each joint's residual has a variance (counted
    // before decimation, which keeps one in `factor` and leaves the filter's ends out).
    let needed = (b + 1).saturating_mul(factor).saturating_add(if factor == 1 {
        0
    } else {
        decimation_pad(factor).saturating_mul(2)
    });
    if time.len() < needed {
        return Err(error(DataProblem::TooFewSamples { samples: time.len(), needed }));
    }
    let (stacked, measured, time) = if factor == 1 {
        (stacked, measured, time.to_vec())
    } else {
        steady_step(time, file, SteadyFor::Decimation)?;
        decimated(&stacked, &measured, time, dof, factor)
    };
    let samples = time.len();
    // Ordinary least squares, then each joint's rows weighted by its residuals' deviation.
    let ordinary = solve(&stacked, &measured);
    let residual = &measured - &stacked * &ordinary;
    let sigma: Vec<f64> = (0..dof)
        .map(|j| {
            let sum: f64 = (0..samples).map(|s| residual[s * dof + j].powi(2)).sum();
            let scale: f64 = (0..samples).map(|s| measured[s * dof + j].powi(2)).sum::<f64>() / samples as f64;
            // Exact data leaves no residual: a floor keeps the weights finite.
            (sum / (samples - b) as f64).sqrt().max(1e-12 * scale.sqrt()).max(f64::MIN_POSITIVE)
        })
        .collect();
    let weighted = DMatrix::from_fn(samples * dof, b, |row, col| stacked[(row, col)] / sigma[row % dof]);
    let weighted_tau = DVector::from_fn(samples * dof, |row, _| measured[row] / sigma[row % dof]);
    let svd = weighted.clone().svd(true, true);
    let (largest, smallest) = (svd.singular_values.max(), svd.singular_values.min());
    let condition_number = largest / smallest;
    if smallest <= RANK_TOLERANCE * largest {
        let weakest_direction = (0..b)
            .min_by(|&i, &j| svd.singular_values[i].total_cmp(&svd.singular_values[j]))
            .map(|k| svd.v_t.as_ref().map(|v| v.row(k).transpose()));
        let weakest = weakest_direction
            .flatten()
            .and_then(|v| (0..b).max_by(|&i, &j| v[i].abs().total_cmp(&v[j].abs())))
            .map_or_else(String::new, |k| columns.formulas[k].clone());
        return Err(error(DataProblem::RankDeficient { condition: condition_number, weakest }));
    }
    let beta = solve(&weighted, &weighted_tau);
    // The weighted residuals' variance, about 1 by construction, scales the covariance.
    let weighted_residual = &weighted_tau - &weighted * &beta;
    let variance = weighted_residual.norm_squared() / (samples * dof - b) as f64;
    let covariance =
        (weighted.transpose() * &weighted).try_inverse().unwrap_or_else(|| DMatrix::zeros(b, b)) * variance;
    let predicted = &stacked * &beta;
    let consistent = match &columns.standard {
        Some(standard) => Some(
            consistent::consistent(&stacked, &measured, &beta, dof, standard)
                .ok_or_else(|| error(DataProblem::ConsistencyFailed))?,
        ),
        None => None,
    };
    let Parameters { names, formulas, described, .. } = columns;
    Ok(Identification {
        parameters: names
            .into_iter()
            .zip(formulas)
            .zip(described)
            .enumerate()
            .map(|(k, ((name, formula), described))| Estimate {
                name,
                formula,
                value: beta[k],
                std_dev: covariance[(k, k)].max(0.0).sqrt(),
                described,
            })
            .collect(),
        condition_number,
        residual_rms: (0..dof)
            .map(|j| {
                ((0..samples).map(|s| (measured[s * dof + j] - predicted[s * dof + j]).powi(2)).sum::<f64>()
                    / samples as f64)
                    .sqrt()
            })
            .collect(),
        sigma,
        samples,
        time,
        measured: measured.as_slice().chunks(dof).map(<[f64]>::to_vec).collect(),
        predicted: predicted.as_slice().chunks(dof).map(<[f64]>::to_vec).collect(),
        consistent,
    })
}

/// The base regressor at every sample, stacked: `S · DOF` rows of `b`.
fn stack(regressor: &Function, log: &Log, (qd, qdd): (&[Vec<f64>], &[Vec<f64>]), b: usize) -> DMatrix<f64> {
    let mut values = Vec::new();
    let mut rows: Vec<f64> = Vec::new();
    for s in 0..log.time.len() {
        let inputs = Inputs(&[(Arg::Q, &log.q[s]), (Arg::Qd, &qd[s]), (Arg::Qdd, &qdd[s])]);
        rows.extend(regressor.eval_in(inputs, &mut values));
    }
    DMatrix::from_row_slice(rows.len() / b, b, &rows)
}

/// Gautier's parallel filtering and decimation ([`Fit::decimate`]): each joint's torques and
/// each column of its rows of `stacked` through the same zero-phase low-pass at 0.8 of the
/// decimated Nyquist frequency, then one sample in `factor` kept, with its time. The samples of
/// the first and last eight time constants of the filter are not kept: there the reflection
/// the filter starts from is of the torques' noise too, which the regressor does not share.
fn decimated(
    stacked: &DMatrix<f64>,
    measured: &DVector<f64>,
    time: &[f64],
    dof: usize,
    factor: usize,
) -> (DMatrix<f64>, DVector<f64>, Vec<f64>) {
    let filter = Butterworth::low_pass(decimation_cutoff(factor));
    let pad = decimation_pad(factor);
    let kept: Vec<usize> = (pad..time.len() - pad).step_by(factor).collect();
    let filtered = |series: &dyn Fn(usize) -> f64| -> Vec<f64> {
        let all = filter.zero_phase(&(0..time.len()).map(series).collect::<Vec<_>>(), pad, Ends::Reflected);
        kept.iter().map(|&s| all[s]).collect()
    };
    let mut rows = DMatrix::zeros(kept.len() * dof, stacked.ncols());
    let mut torques = DVector::zeros(kept.len() * dof);
    for j in 0..dof {
        for (k, value) in filtered(&|s| measured[s * dof + j]).into_iter().enumerate() {
            torques[k * dof + j] = value;
        }
        for column in 0..stacked.ncols() {
            for (k, value) in filtered(&|s| stacked[(s * dof + j, column)]).into_iter().enumerate() {
                rows[(k * dof + j, column)] = value;
            }
        }
    }
    (rows, torques, kept.iter().map(|&s| time[s]).collect())
}

/// The anti-alias filter's cut-off for keeping one sample in `factor`, in cycles per sample:
/// 0.8 of the kept samples' Nyquist frequency.
fn decimation_cutoff(factor: usize) -> f64 {
    0.8 * 0.5 / factor as f64
}

/// Eight time constants (`1 / (2π f_c)` each) of the anti-alias filter, in samples.
fn decimation_pad(factor: usize) -> usize {
    (8.0 / (std::f64::consts::TAU * decimation_cutoff(factor))).ceil() as usize
}

/// The least-squares solution of `a x = y`, by the SVD.
fn solve(a: &DMatrix<f64>, y: &DVector<f64>) -> DVector<f64> {
    let svd = a.clone().svd(true, true);
    let tolerance = RANK_TOLERANCE * svd.singular_values.max();
    svd.solve(y, tolerance).unwrap_or_else(|_| DVector::zeros(a.ncols()))
}

impl Identification {
    /// The summary `eomgen identify` prints: each base parameter with its deviation and the
    /// description's value, then the fit.
    pub fn summary(&self) -> String {
        let mut out = format!(
            "{} samples; condition number of the weighted regressor {:.3e} (its columns unscaled, in the \
             parameters' units: `excite`'s, of scaled columns, measures the motion alone)\n\n{:<6} {:>14} {:>12} \
             {:>14}  combination\n",
            self.samples, self.condition_number, "base", "identified", "std dev", "described"
        );
        for p in &self.parameters {
            out.push_str(&format!(
                "{:<6} {:>14.6e} {:>12.3e} {:>14.6e}  {}\n",
                p.name, p.value, p.std_dev, p.described, p.formula
            ));
        }
        out.push_str("\njoint  residual RMS  σ\n");
        for (j, (rms, sigma)) in self.residual_rms.iter().zip(&self.sigma).enumerate() {
            out.push_str(&format!("{:<6} {rms:>12.4e}  {sigma:.4e}\n", j + 1));
        }
        if let Some(consistent) = &self.consistent {
            out.push_str(
                "\nPhysically consistent standard parameters (each body's pseudo-inertia positive definite; \
                 Wensing, Kim and Slotine 2017):\n",
            );
            for chunk in consistent.standard.chunks(5) {
                let line: Vec<String> = chunk.iter().map(|p| format!("{:<5} {:>13.6e}", p.name, p.value)).collect();
                out.push_str(&format!("  {}\n", line.join("   ")));
            }
            let margins: Vec<String> = consistent.margin.iter().map(|m| format!("{m:.2e}")).collect();
            out.push_str(&format!(
                "each body's smallest over largest pseudo-inertia eigenvalue: {}\njoint  residual RMS, consistent  (least squares)\n",
                margins.join(", ")
            ));
            for (j, (rms, fitted)) in consistent.residual_rms.iter().zip(&self.residual_rms).enumerate() {
                out.push_str(&format!("{:<6} {rms:>12.4e}  ({fitted:.4e})\n", j + 1));
            }
        }
        out
    }

    /// Measured and predicted torques against time, one panel per joint, as SVG.
    pub fn plot(&self) -> String {
        let dof = self.residual_rms.len();
        let (width, panel, margin) = (720.0, 160.0, 48.0);
        let height = panel * dof as f64 + margin;
        let (t0, t1) = (self.time[0], *self.time.last().unwrap_or(&self.time[0]));
        let x = |t: f64| margin + (width - 1.5 * margin) * (t - t0) / (t1 - t0).max(f64::MIN_POSITIVE);
        let mut svg = format!(
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{width}\" height=\"{height}\" font-family=\"sans-serif\" font-size=\"12\">\n"
        );
        for j in 0..dof {
            let top = margin / 2.0 + panel * j as f64;
            let all = self.measured.iter().chain(&self.predicted).map(|row| row[j]);
            let (low, high) = all.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| (l.min(v), h.max(v)));
            let span = (high - low).max(f64::MIN_POSITIVE);
            let y = |v: f64| top + (panel - 24.0) * (1.0 - (v - low) / span);
            for (series, colour, label) in
                [(&self.measured, "#999999", "measured"), (&self.predicted, "#d62728", "predicted")]
            {
                let points: Vec<String> = self
                    .time
                    .iter()
                    .zip(series.iter())
                    .map(|(&t, row)| format!("{:.1},{:.1}", x(t), y(row[j])))
                    .collect();
                svg.push_str(&format!(
                    "<polyline fill=\"none\" stroke=\"{colour}\" stroke-width=\"1\" points=\"{}\"><title>{label}</title></polyline>\n",
                    points.join(" ")
                ));
            }
            svg.push_str(&format!(
                "<text x=\"{margin}\" y=\"{:.1}\">joint {}: measured (grey), predicted (red); {low:.3} … {high:.3}</text>\n",
                top + panel - 8.0,
                j + 1
            ));
        }
        svg.push_str("</svg>\n");
        svg
    }
}
