//! `eomgen excite`: a motion that excites every base parameter, for identification. Each joint
//! follows a finite Fourier series of `L` harmonics of one base frequency `ω = 2π / T`
//! (Swevers, Ganseman, Tükel, De Schutter and Van Brussel, "Optimal robot excitation and
//! identification", IEEE Trans. Robotics and Automation 13(5), 1997):
//!
//! `qⱼ(t) = qⱼ₀ + Σₗ aⱼₗ / (ω l) sin(ω l t) − bⱼₗ / (ω l) cos(ω l t)`,
//!
//! periodic, so that the robot can run it over and over and the periods be averaged. It starts
//! and ends at rest at a given pose (the middle of each joint's range by default): `q̇ = q̈ = 0`
//! at `t = 0`, which holds when `Σₗ aⱼₗ = 0` and `Σₗ l bⱼₗ = 0`, so every candidate's
//! coefficients are projected onto those planes (at least two harmonics are needed), and the
//! offset puts `qⱼ(0)` at the pose.
//!
//! The coefficients are chosen to make the condition number of the base regressor stacked over
//! one period small (its columns scaled to unit length first, so that the units of the
//! parameters do not count): a fixed number of random draws, then a pattern search (compass
//! search) from the best, all from a fixed seed (the same robot gives the same motion). Every
//! candidate is fitted into each joint's limits ([`JointLimits`]) by shrinking its amplitudes:
//! its range less 5 % of its span at each end (a joint without limits swings within
//! ±[`DEFAULT_SWING`] of its pose, rad, m for a slider), its speed and its acceleration. The
//! torque limits, which couple the joints through the dynamics, are met last: the chosen motion's
//! amplitudes, every joint's alike, are shrunk by bisection until the inverse dynamics at every
//! written sample stays within them (its condition number is then the written motion's).

use nalgebra::DMatrix;

use crate::algebra::graph::Arg;
use crate::catalogue::identifiable::SplitMix;
use crate::catalogue::model::Model;
use crate::catalogue::{Function, Generated, Inputs};

/// The half-range of a joint without limits.
pub const DEFAULT_SWING: f64 = 1.0;

/// What one joint's motion must stay within; `None` for no limit.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct JointLimits {
    /// `[lower, upper]`: rad, m for a slider.
    pub position: Option<[f64; 2]>,
    /// The largest `|q̇|`: rad/s, m/s.
    pub velocity: Option<f64>,
    /// The largest `|q̈|`: rad/s², m/s².
    pub acceleration: Option<f64>,
    /// The largest `|τ|` by the inverse dynamics along the motion: N·m, N.
    pub effort: Option<f64>,
}

impl JointLimits {
    /// These limits narrowed to `fraction` (in `(0, 1]`): the range about its middle, the
    /// others times it.
    pub fn narrowed(self, fraction: f64) -> JointLimits {
        JointLimits {
            position: self.position.map(|[low, high]| {
                let (middle, half) = (0.5 * (low + high), 0.5 * (high - low) * fraction);
                [middle - half, middle + half]
            }),
            velocity: self.velocity.map(|v| v * fraction),
            acceleration: self.acceleration.map(|a| a * fraction),
            effort: self.effort.map(|e| e * fraction),
        }
    }
}

/// Why no motion can be made; `joint` counts from 0.
#[derive(Clone, Debug, PartialEq)]
#[allow(missing_docs, reason = "each variant says what its fields are")]
pub enum ExciteError {
    /// A motion at rest at its start needs two harmonics (one has no freedom left).
    TooFewHarmonics,
    /// The start pose is outside a joint's range (less its margins).
    StartOutside { joint: usize, start: f64, range: [f64; 2] },
    /// At rest at the start pose, a joint's torque (gravity's, friction's) already exceeds its
    /// limit.
    EffortAtRest { joint: usize, torque: f64, limit: f64 },
    /// The limits leave a joint no room to move: a start on the edge of its range, or torque
    /// limits that only holding still keeps to.
    NoRoom { joint: usize },
    /// A period that is no whole number of samples at the rate, which a log of the written
    /// samples could not be averaged over.
    PeriodNotWhole { period: f64, rate: f64 },
}

impl std::fmt::Display for ExciteError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ExciteError::TooFewHarmonics => {
                write!(f, "a motion that starts and ends at rest needs at least two harmonics (--harmonics 2 or more)")
            }
            ExciteError::StartOutside { joint, start, range } => write!(
                f,
                "the start pose puts joint {} at {start}, outside [{}, {}], its range less 5 % of its span at each end; give a --start inside it",
                joint + 1,
                range[0],
                range[1]
            ),
            ExciteError::EffortAtRest { joint, torque, limit } => write!(
                f,
                "at rest at the start pose joint {} already takes {torque:.4} (N·m or N), beyond its effort limit {limit}; give another --start, or a larger limit",
                joint + 1
            ),
            ExciteError::NoRoom { joint } => write!(
                f,
                "the limits leave joint {} no room to move from its start (a start at the edge of its range, or torque limits only holding still keeps to); give a --start inside its range, or wider limits",
                joint + 1
            ),
            ExciteError::PeriodNotWhole { period, rate } => write!(
                f,
                "a period of {period} s at {rate} samples per second is {} samples, not a whole number; give a period and a rate whose product is one",
                period * rate
            ),
        }
    }
}

impl std::error::Error for ExciteError {}

/// Each joint's largest excursions along the written motion.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Peaks {
    /// The least and the largest `q`.
    pub position: [f64; 2],
    /// The largest `|q̇|`.
    pub velocity: f64,
    /// The largest `|q̈|`.
    pub acceleration: f64,
    /// The largest `|τ|` of the inverse dynamics along it.
    pub effort: f64,
}

/// How the motion is made.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Options {
    /// The period `T`, s.
    pub period: f64,
    /// The harmonics per joint, `L`: at least 2 (a motion at rest at its start leaves one no
    /// freedom).
    pub harmonics: usize,
    /// Samples per second of the written trajectory.
    pub rate: f64,
}

impl Default for Options {
    fn default() -> Options {
        Options { period: 10.0, harmonics: 5, rate: 100.0 }
    }
}

/// One period of the motion, sampled.
#[derive(Clone, Debug, PartialEq)]
pub struct Excitation {
    /// s, from 0, one period.
    pub time: Vec<f64>,
    /// Per sample, per joint: rad, m for prismatic joints.
    pub q: Vec<Vec<f64>>,
    /// Per sample, per joint: the series' exact derivative.
    pub qd: Vec<Vec<f64>>,
    /// Per sample, per joint.
    pub qdd: Vec<Vec<f64>>,
    /// The condition number of the column-scaled stacked base regressor over the samples.
    pub condition_number: f64,
    /// Per joint, the motion's peaks, to hold against its limits.
    pub peaks: Vec<Peaks>,
}

/// Each joint's series: offset and the `a`, `b` of each harmonic.
#[derive(Clone, Debug)]
struct Series {
    offset: Vec<f64>,
    a: Vec<Vec<f64>>,
    b: Vec<Vec<f64>>,
}

impl Series {
    /// `(q, q̇, q̈)` at `t`.
    fn at(&self, omega: f64, t: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let n = self.offset.len();
        let (mut q, mut qd, mut qdd) = (self.offset.clone(), vec![0.0; n], vec![0.0; n]);
        for j in 0..n {
            for (l, (&a, &b)) in self.a[j].iter().zip(&self.b[j]).enumerate() {
                let w = omega * (l + 1) as f64;
                let (s, c) = (w * t).sin_cos();
                q[j] += a / w * s - b / w * c;
                qd[j] += a * c + b * s;
                qdd[j] += -a * w * s + b * w * c;
            }
        }
        (q, qd, qdd)
    }

    /// Every coefficient times `factor`, the offsets keeping `q(0)` where it is.
    fn scaled(mut self, omega: f64, factor: f64) -> Series {
        for j in 0..self.offset.len() {
            let at_zero = self.at_zero(omega, j);
            for (a, b) in self.a[j].iter_mut().zip(&mut self.b[j]) {
                *a *= factor;
                *b *= factor;
            }
            self.offset[j] += at_zero * (1.0 - factor);
        }
        self
    }

    /// Joint `j`'s `q(0)` less its offset: `−Σₗ bₗ / (ω l)`.
    fn at_zero(&self, omega: f64, j: usize) -> f64 {
        -self.b[j].iter().enumerate().map(|(l, b)| b / (omega * (l + 1) as f64)).sum::<f64>()
    }

    /// At rest at `start` at `t = 0`, then the amplitudes shrunk into `bounds` over the sample
    /// times `times` ([the module](self)).
    fn fitted(mut self, omega: f64, times: &[f64], bounds: &[Bounds]) -> Series {
        for (j, bound) in bounds.iter().enumerate() {
            // q̇(0) = Σ a = 0 and q̈(0) = ω Σ l b = 0: the projections onto those planes.
            let count = self.a[j].len() as f64;
            let mean = self.a[j].iter().sum::<f64>() / count;
            self.a[j].iter_mut().for_each(|a| *a -= mean);
            let (moment, squares) = self.b[j]
                .iter()
                .enumerate()
                .fold((0.0, 0.0), |(m, q), (l, b)| (m + (l + 1) as f64 * b, q + ((l + 1) * (l + 1)) as f64));
            for (l, b) in self.b[j].iter_mut().enumerate() {
                *b -= moment / squares * (l + 1) as f64;
            }
            self.offset[j] = bound.start - self.at_zero(omega, j);
        }
        let samples: Vec<_> = times.iter().map(|&t| self.at(omega, t)).collect();
        for (j, bound) in bounds.iter().enumerate() {
            let mut factor: f64 = 1.0;
            for (q, qd, qdd) in &samples {
                let swing = q[j] - bound.start;
                if swing > 0.0 {
                    factor = factor.min((bound.range[1] - bound.start) / swing);
                } else if swing < 0.0 {
                    factor = factor.min((bound.start - bound.range[0]) / -swing);
                }
                factor = factor.min(bound.velocity / qd[j].abs()).min(bound.acceleration / qdd[j].abs());
            }
            for (a, b) in self.a[j].iter_mut().zip(&mut self.b[j]) {
                *a *= factor;
                *b *= factor;
            }
            self.offset[j] = bound.start - self.at_zero(omega, j);
        }
        self
    }
}

/// One joint's bounds for the kinematic fit: the range less its margins, the start inside it,
/// the largest speed and acceleration (infinite for none).
#[derive(Clone, Copy, Debug)]
struct Bounds {
    range: [f64; 2],
    start: f64,
    velocity: f64,
    acceleration: f64,
}

/// A motion for `model` within `limits` (each joint's, in `q` order) that starts and ends at
/// rest at `start` (`None`: the middle of each joint's range, 0 without one).
pub fn design(
    model: &Model,
    limits: &[JointLimits],
    start: Option<&[f64]>,
    options: Options,
) -> Result<Excitation, ExciteError> {
    let n = model.dof();
    if options.harmonics < 2 {
        return Err(ExciteError::TooFewHarmonics);
    }
    let samples = options.period * options.rate;
    if (samples - samples.round()).abs() > 1e-9 * samples.max(1.0) || samples.round() < 1.0 {
        return Err(ExciteError::PeriodNotWhole { period: options.period, rate: options.rate });
    }
    let regressor = Generated::BaseRegressor.lower(model);
    let omega = std::f64::consts::TAU / options.period;
    let mut bounds = Vec::with_capacity(n);
    for (j, limit) in limits.iter().enumerate() {
        let range = match limit.position {
            Some([low, high]) => [low + 0.05 * (high - low), high - 0.05 * (high - low)],
            None => {
                let centre = start.map_or(0.0, |start| start[j]);
                [centre - DEFAULT_SWING, centre + DEFAULT_SWING]
            }
        };
        let at = start.map_or(0.5 * (range[0] + range[1]), |start| start[j]);
        if !(range[0]..=range[1]).contains(&at) {
            return Err(ExciteError::StartOutside { joint: j, start: at, range });
        }
        let velocity = limit.velocity.unwrap_or(f64::INFINITY);
        bounds.push(Bounds { range, start: at, velocity, acceleration: limit.acceleration.unwrap_or(f64::INFINITY) });
    }
    // The condition number is judged at a few samples per harmonic; the result is written denser.
    let judged: Vec<f64> = {
        let count = (8 * options.harmonics * n).max(4 * model.base().count() / n.max(1) + 8);
        (0..count).map(|k| options.period * k as f64 / count as f64).collect()
    };
    let mut random = SplitMix(0xe1c1_7e5e);
    let mut draw = || -> Vec<Vec<f64>> {
        (0..n).map(|_| (0..options.harmonics).map(|_| 2.0 * random.unit() - 1.0).collect()).collect()
    };
    let cost = |series: &Series| condition(&regressor, series, omega, &judged);
    let mut best: Option<(f64, Series)> = None;
    for _ in 0..24 {
        let candidate = Series { offset: vec![0.0; n], a: draw(), b: draw() }.fitted(omega, &judged, &bounds);
        let c = cost(&candidate);
        if best.as_ref().is_none_or(|(b, _)| c < *b) {
            best = Some((c, candidate));
        }
    }
    let (mut best_cost, mut best) = best.unwrap_or_else(|| unreachable!("24 draws"));
    // Pattern search: each coefficient up and down by a step that halves when nothing helps.
    let mut step = 0.5;
    for _ in 0..6 {
        let mut improved = false;
        for j in 0..n {
            for l in 0..options.harmonics {
                for (which, sign) in [(0, 1.0), (0, -1.0), (1, 1.0), (1, -1.0)] {
                    let mut candidate = best.clone();
                    let coefficient = if which == 0 { &mut candidate.a[j][l] } else { &mut candidate.b[j][l] };
                    *coefficient += sign * step;
                    let candidate = candidate.fitted(omega, &judged, &bounds);
                    let c = cost(&candidate);
                    if c < best_cost {
                        (best_cost, best, improved) = (c, candidate, true);
                    }
                }
            }
        }
        if !improved {
            step *= 0.5;
        }
    }
    let count = samples.round() as usize;
    let time: Vec<f64> = (0..count).map(|k| k as f64 / options.rate).collect();
    let dynamics = Generated::InverseDynamics.lower(model);
    let best = within_efforts(&dynamics, best.fitted(omega, &time, &bounds), omega, &time, limits)?;
    let states: Vec<_> = time.iter().map(|&t| best.at(omega, t)).collect();
    let condition_number = condition(&regressor, &best, omega, &time);
    let torques = efforts(&dynamics, &best, omega, &time);
    let peaks = (0..n)
        .map(|j| Peaks {
            position: states
                .iter()
                .fold([f64::INFINITY, f64::NEG_INFINITY], |[l, h], s| [l.min(s.0[j]), h.max(s.0[j])]),
            velocity: states.iter().fold(0.0, |m, s| m.max(s.1[j].abs())),
            acceleration: states.iter().fold(0.0, |m, s| m.max(s.2[j].abs())),
            effort: torques.iter().fold(0.0, |m, tau| m.max(tau[j].abs())),
        })
        .collect::<Vec<Peaks>>();
    if let Some(joint) = peaks.iter().position(|peak| peak.velocity == 0.0) {
        return Err(ExciteError::NoRoom { joint });
    }
    Ok(Excitation {
        q: states.iter().map(|s| s.0.clone()).collect(),
        qd: states.iter().map(|s| s.1.clone()).collect(),
        qdd: states.iter().map(|s| s.2.clone()).collect(),
        time,
        condition_number,
        peaks,
    })
}

/// The inverse dynamics (`dynamics`, friction and armature included) at each of `times` along
/// `series`.
fn efforts(dynamics: &Function, series: &Series, omega: f64, times: &[f64]) -> Vec<Vec<f64>> {
    let mut values = Vec::new();
    times
        .iter()
        .map(|&t| {
            let (q, qd, qdd) = series.at(omega, t);
            dynamics.eval_in(Inputs(&[(Arg::Q, &q), (Arg::Qd, &qd), (Arg::Qdd, &qdd)]), &mut values)
        })
        .collect()
}

/// `series` with every joint's amplitudes shrunk alike, by bisection to 1e-3 of the factor,
/// until its torques at `times` are within the `limits`' efforts; itself when they are.
fn within_efforts(
    dynamics: &Function,
    series: Series,
    omega: f64,
    times: &[f64],
    limits: &[JointLimits],
) -> Result<Series, ExciteError> {
    let over = |torques: &[Vec<f64>]| -> Option<(usize, f64, f64)> {
        torques.iter().flat_map(|tau| tau.iter().copied().enumerate()).find_map(|(j, torque)| {
            limits[j].effort.filter(|&limit| torque.abs() > limit).map(|limit| (j, torque, limit))
        })
    };
    if limits.iter().all(|limit| limit.effort.is_none()) || over(&efforts(dynamics, &series, omega, times)).is_none() {
        return Ok(series);
    }
    if let Some((joint, torque, limit)) = over(&efforts(dynamics, &series.clone().scaled(omega, 0.0), omega, &[0.0])) {
        return Err(ExciteError::EffortAtRest { joint, torque, limit });
    }
    let (mut low, mut high) = (0.0, 1.0);
    while high - low > 1e-3 {
        let middle = 0.5 * (low + high);
        if over(&efforts(dynamics, &series.clone().scaled(omega, middle), omega, times)).is_some() {
            high = middle;
        } else {
            low = middle;
        }
    }
    Ok(series.scaled(omega, low))
}

/// The condition number of the base regressor stacked at `times`, its columns scaled to unit
/// length.
fn condition(regressor: &Function, series: &Series, omega: f64, times: &[f64]) -> f64 {
    let mut values = Vec::new();
    let mut rows = Vec::new();
    for &t in times {
        let (q, qd, qdd) = series.at(omega, t);
        rows.extend(regressor.eval_in(Inputs(&[(Arg::Q, &q), (Arg::Qd, &qd), (Arg::Qdd, &qdd)]), &mut values));
    }
    let b = rows.len() / (times.len() * series.offset.len()).max(1);
    let mut stacked = DMatrix::from_row_slice(rows.len() / b.max(1), b, &rows);
    for mut column in stacked.column_iter_mut() {
        let norm = column.norm();
        if norm > 0.0 {
            column /= norm;
        }
    }
    let singular = stacked.singular_values();
    singular.max() / singular.min().max(f64::MIN_POSITIVE)
}

impl Excitation {
    /// The motion as CSV: `t, q1 … qn, qd1 … qdn, qdd1 … qddn`, what `eomgen identify` reads
    /// once the torques are logged beside it as `tau1 … taun`.
    pub fn csv(&self) -> String {
        let n = self.q.first().map_or(0, Vec::len);
        let names = ["q", "qd", "qdd"].iter().flat_map(|p| (1..=n).map(move |j| format!("{p}{j}")));
        let mut out = std::iter::once("t".to_owned()).chain(names).collect::<Vec<_>>().join(",");
        out.push('\n');
        for (k, &t) in self.time.iter().enumerate() {
            let fields = [&self.q[k], &self.qd[k], &self.qdd[k]].into_iter().flatten().map(|x| format!("{x:e}"));
            out.push_str(&std::iter::once(format!("{t}")).chain(fields).collect::<Vec<_>>().join(","));
            out.push('\n');
        }
        out
    }
}
