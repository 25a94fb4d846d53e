//! `identify --consistent`: standard parameters every body can have, that reproduce the
//! base-parameter fit.
//!
//! Least squares on the base parameters knows nothing of bodies: noise, or a light link, can
//! give an estimate no distribution of mass has. A body's ten inertial parameters are those of
//! a physical body exactly when its pseudo-inertia `J = [[½ tr(Ī) 1 − Ī, h], [hᵀ, m]]` (`Ī` the
//! inertia about the frame's origin, `h = m c`) is positive definite (Wensing, Kim and Slotine,
//! "Linear matrix inequalities for physically consistent inertial parameter identification",
//! IEEE RA-L 2017): `m > 0`, and the body's second moments of mass those of a positive density.
//!
//! The consistent estimate is the standard parameters `π` that minimise the mean squared
//! change of the predicted torques from the least-squares fit, `|Y_b (K π − β̂)|² / (S n)`
//! (`K` the base parameters' combinations, `Y_b` the stacked base regressor), relative to the
//! mean squared torque, plus a regularisation of `10⁻⁸` times each body's parameters' squared
//! change from the description's scaled by its own size (it settles what the torques do not
//! show), with every body's `J` positive definite. It is solved by a log-det barrier
//! `−μ Σ log det J` and Newton's method (a damped step that keeps every `J` positive definite,
//! by its Cholesky factorisation), `μ` from 10⁻² down to 10⁻¹² by tenfold steps (which bounds the loss of fit to `4 · bodies · 10⁻¹²`
//! of the mean squared torque): a
//! semidefinite programme solved by the barrier method of Boyd and Vandenberghe's *Convex
//! Optimization* (2004, §11.3), in nalgebra alone. Friction and armature are not bounded, and
//! a frame the description gives no body keeps none.

use nalgebra::{DMatrix, DVector, Matrix4};

use crate::model::parameters::PER_JOINT;

/// A body's inertial parameters: `XX XY XZ YY YZ ZZ MX MY MZ M`.
const BODY: usize = 10;

/// The regularisation's weight, relative to the mean squared torque.
const REGULARISATION: f64 = 1e-8;

/// The barrier's weights, from the first to the last.
const BARRIER: (f64, f64) = (1e-2, 1e-12);

/// Newton steps per barrier weight at most.
const STEPS: usize = 100;

/// What a consistent fit needs beside the base fit.
pub(super) struct Standard {
    /// `K`: row `b`, base parameter `b` as a combination of the standard parameters.
    pub combination: DMatrix<f64>,
    /// The standard parameters the fit starts from, each body's physically consistent (the
    /// description's, say); those not free keep these values.
    pub start: Vec<f64>,
    /// The offset in `π` of each body's ten inertial parameters: those held consistent, and the
    /// only ones the fit changes besides `joints`.
    pub bodies: Vec<usize>,
    /// Other parameters the fit may change (friction, armature), unbounded.
    pub joints: Vec<usize>,
    /// Each standard parameter's name.
    pub names: Vec<String>,
}

impl Standard {
    /// Standard parameters of a chain, `PER_JOINT` to a joint frame, with `start` its
    /// described ones: the bodies of the frames that carry mass, and every frame's armature and
    /// friction.
    pub fn of_chain(combination: DMatrix<f64>, start: Vec<f64>, names: Vec<String>) -> Standard {
        let frames = start.len() / PER_JOINT;
        let bodies: Vec<usize> = (0..frames).map(|k| k * PER_JOINT).filter(|&at| start[at + BODY - 1] > 0.0).collect();
        let joints = (0..frames).flat_map(|k| k * PER_JOINT + BODY..(k + 1) * PER_JOINT).collect();
        Standard { combination, start, bodies, joints, names }
    }
}

/// A named standard parameter's consistent value.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Named {
    /// `ZZ2`; for a payload, `ZZ`.
    pub name: String,
    /// Its value.
    pub value: f64,
}

/// The consistent estimate.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Consistent {
    /// Every standard parameter, each body's pseudo-inertia positive definite.
    pub standard: Vec<Named>,
    /// Its base parameters, in the order of [`Identification::parameters`](super::Identification).
    pub base: Vec<f64>,
    /// Per joint, of the measured less the torques it predicts (N·m, N): against the
    /// least-squares fit's, what consistency costs.
    pub residual_rms: Vec<f64>,
    /// Per body, the smallest eigenvalue of its pseudo-inertia over its largest: positive.
    pub margin: Vec<f64>,
}

/// A body's pseudo-inertia from its ten parameters `p`.
pub fn pseudo_inertia(p: &[f64]) -> Matrix4<f64> {
    let [xx, xy, xz, yy, yz, zz, mx, my, mz, m] = std::array::from_fn(|i| p[i]);
    let half = 0.5 * (xx + yy + zz);
    Matrix4::new(
        half - xx,
        -xy,
        -xz,
        mx, //
        -xy,
        half - yy,
        -yz,
        my, //
        -xz,
        -yz,
        half - zz,
        mz, //
        mx,
        my,
        mz,
        m,
    )
}

/// The smallest eigenvalue of `j` over its largest (negative when `j` is not positive
/// semidefinite).
pub fn margin(j: &Matrix4<f64>) -> f64 {
    let eigenvalues = j.symmetric_eigenvalues();
    eigenvalues.min() / eigenvalues.max().abs().max(f64::MIN_POSITIVE)
}

/// The consistent estimate for the least-squares base parameters `beta` of the stacked base
/// regressor `stacked`, whose rows predict `measured` (`dof` to a sample); `None` when Newton's
/// method finds no step (a singular problem).
pub(super) fn consistent(
    stacked: &DMatrix<f64>,
    measured: &DVector<f64>,
    beta: &DVector<f64>,
    dof: usize,
    standard: &Standard,
) -> Option<Consistent> {
    let rows = stacked.nrows() as f64;
    let scale = (measured.norm_squared() / rows).max(f64::MIN_POSITIVE);
    let gram = stacked.transpose() * stacked / (rows * scale);
    let start = interior(standard);
    // The free parameters, the bodies' first.
    let free: Vec<usize> =
        standard.bodies.iter().flat_map(|&at| at..at + BODY).chain(standard.joints.iter().copied()).collect();
    let k = DMatrix::from_fn(standard.combination.nrows(), free.len(), |b, v| standard.combination[(b, free[v])]);
    let fixed: DVector<f64> = {
        let mut pi = DVector::from_vec(start.clone());
        for &i in &free {
            pi[i] = 0.0;
        }
        &standard.combination * pi
    };
    let target = beta - fixed;
    let weights: Vec<f64> = regularisation_weights(standard, &start, free.len());
    let origin = DVector::from_fn(free.len(), |v, _| start[free[v]]);
    let problem = Problem {
        gram: &gram,
        k: &k,
        target: &target,
        weights: &weights,
        origin: &origin,
        bodies: standard.bodies.len(),
    };
    let mut v = origin.clone();
    let mut mu = BARRIER.0;
    while mu >= BARRIER.1 * 0.999 {
        v = problem.minimise(v, mu)?;
        mu *= 0.1;
    }
    let mut pi = start;
    for (&i, &value) in free.iter().zip(v.iter()) {
        pi[i] = value;
    }
    let base = &standard.combination * DVector::from_column_slice(&pi);
    let predicted = stacked * &base;
    let samples = stacked.nrows() / dof;
    Some(Consistent {
        standard: standard.names.iter().zip(&pi).map(|(name, &value)| Named { name: name.clone(), value }).collect(),
        base: base.iter().copied().collect(),
        residual_rms: (0..dof)
            .map(|j| {
                let sum: f64 = (0..samples).map(|s| (measured[s * dof + j] - predicted[s * dof + j]).powi(2)).sum();
                (sum / samples as f64).sqrt()
            })
            .collect(),
        margin: standard.bodies.iter().map(|&at| margin(&pseudo_inertia(&pi[at..at + BODY]))).collect(),
    })
}

/// `standard.start`, each body moved inside the consistent set where it is on its edge (a
/// point mass, a thin rod): a ball of a thousandth of its mass and of its own size added, its
/// size doubled until the pseudo-inertia is positive definite.
fn interior(standard: &Standard) -> Vec<f64> {
    let mut start = standard.start.clone();
    for &at in &standard.bodies {
        let body = &mut start[at..at + BODY];
        let (mass, size) = (body[BODY - 1], size(body));
        let mut share = 1e-3;
        while pseudo_inertia(body).cholesky().is_none() && share < 1e3 {
            // J += share · diag(m L², m L², m L², m): Ī gains 2 share m L² on its diagonal.
            let added = 2.0 * share * mass * size * size;
            for i in [0, 3, 5] {
                body[i] += added;
            }
            body[BODY - 1] += share * mass;
            share *= 2.0;
        }
    }
    start
}

/// A body's size, m: the radius of gyration of its inertia about the frame's origin, at least
/// its centre of mass's distance and a centimetre.
fn size(body: &[f64]) -> f64 {
    let m = body[BODY - 1];
    let gyration = ((body[0] + body[3] + body[5]) / m).abs().sqrt();
    let centre = (body[6] * body[6] + body[7] * body[7] + body[8] * body[8]).sqrt() / m;
    gyration.max(centre).max(0.01)
}

/// The regularisation's weight on each free parameter: `10⁻⁸` over its body's scale squared
/// (`m L²`, `m L`, `m` for inertia, first moment, mass); none on the joints' parameters.
fn regularisation_weights(standard: &Standard, start: &[f64], free: usize) -> Vec<f64> {
    let mut weights = vec![0.0; free];
    for (b, &at) in standard.bodies.iter().enumerate() {
        let body = &start[at..at + BODY];
        let (m, l) = (body[BODY - 1], size(body));
        for i in 0..BODY {
            let unit = match i {
                0..6 => m * l * l,
                6..9 => m * l,
                _ => m,
            };
            weights[b * BODY + i] = REGULARISATION / (unit * unit);
        }
    }
    weights
}

/// The barrier problem in the free parameters `v`, the bodies' ten each first:
/// `½ (K v − t)ᵀ G (K v − t) + ½ Σ wᵢ (vᵢ − oᵢ)² − μ Σ log det J_b(v)`.
struct Problem<'a> {
    gram: &'a DMatrix<f64>,
    k: &'a DMatrix<f64>,
    target: &'a DVector<f64>,
    weights: &'a [f64],
    origin: &'a DVector<f64>,
    bodies: usize,
}

impl Problem<'_> {
    /// The objective at `v`, `None` where a body's pseudo-inertia is not positive definite.
    fn value(&self, v: &DVector<f64>, mu: f64) -> Option<f64> {
        let r = self.k * v - self.target;
        let fit = 0.5 * r.dot(&(self.gram * &r));
        let regularisation: f64 = 0.5
            * v.iter().zip(self.origin.iter()).zip(self.weights).map(|((x, o), w)| w * (x - o).powi(2)).sum::<f64>();
        let mut barrier = 0.0;
        for b in 0..self.bodies {
            let factor = pseudo_inertia(&v.as_slice()[b * BODY..(b + 1) * BODY]).cholesky()?;
            barrier -= 2.0 * factor.l().diagonal().iter().map(|d| d.ln()).sum::<f64>();
        }
        Some(fit + regularisation + mu * barrier)
    }

    /// Newton's method from the strictly feasible `v` at barrier weight `mu`.
    fn minimise(&self, mut v: DVector<f64>, mu: f64) -> Option<DVector<f64>> {
        let units: [Matrix4<f64>; BODY] = std::array::from_fn(|i| {
            let mut p = [0.0; BODY];
            p[i] = 1.0;
            pseudo_inertia(&p)
        });
        let mut value = self.value(&v, mu)?;
        for _ in 0..STEPS {
            let r = self.k * &v - self.target;
            let mut gradient = self.k.transpose() * (self.gram * &r);
            let mut hessian = self.k.transpose() * self.gram * self.k;
            for (i, ((x, o), w)) in v.iter().zip(self.origin.iter()).zip(self.weights).enumerate() {
                gradient[i] += w * (x - o);
                hessian[(i, i)] += w;
            }
            for b in 0..self.bodies {
                let inverse = pseudo_inertia(&v.as_slice()[b * BODY..(b + 1) * BODY]).try_inverse()?;
                let products: Vec<Matrix4<f64>> = units.iter().map(|a| inverse * a).collect();
                for i in 0..BODY {
                    gradient[b * BODY + i] -= mu * products[i].trace();
                    for j in 0..BODY {
                        hessian[(b * BODY + i, b * BODY + j)] += mu * (products[i] * products[j]).trace();
                    }
                }
            }
            // A ridge far below the problem's own curvature keeps a parameter nothing settles
            // (a joint's, unseen by the motion) from making the system singular.
            let largest = hessian.diagonal().max().max(f64::MIN_POSITIVE);
            for i in 0..hessian.nrows() {
                hessian[(i, i)] += 1e-14 * largest;
            }
            let step = -(hessian.cholesky()?.solve(&gradient));
            let decrement = -gradient.dot(&step);
            if decrement <= 1e-14 * (1.0 + value.abs()) {
                break;
            }
            // Backtracking: inside the feasible set, and down by a quarter of the prediction.
            let mut t = 1.0;
            loop {
                let trial = &v + &step * t;
                if let Some(trial_value) = self.value(&trial, mu)
                    && trial_value <= value - 0.25 * t * decrement
                {
                    (v, value) = (trial, trial_value);
                    break;
                }
                t *= 0.5;
                if t < 1e-12 {
                    return Some(v);
                }
            }
        }
        Some(v)
    }
}
