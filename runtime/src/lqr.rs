//! The discrete-time linear–quadratic regulator: the stabilising solution `P` of the discrete
//! algebraic Riccati equation
//!
//! ```text
//! P = Q + Aᵀ P A − Aᵀ P B (R + Bᵀ P B)⁻¹ Bᵀ P A
//! ```
//!
//! and the gain `K = (R + Bᵀ P B)⁻¹ Bᵀ P A` of the control `u[k] = −K x[k]` that minimises
//! `Σ x[k]ᵀ Q x[k] + u[k]ᵀ R u[k]` along `x[k+1] = A x[k] + B u[k]` ([`dare`]); and, for a robot,
//! the gain that holds it at a pose, from its generated derivatives ([`hold`]). Fixed sizes, no
//! allocation, no panics, `no_std`.
//!
//! ```
//! use eomgen_runtime::lqr::dare;
//!
//! // A double integrator sampled at 0.1 s, position and velocity weighted, force cheap.
//! let (h, a) = (0.1, [[1.0, 0.1], [0.0, 1.0]]);
//! let b = [[h * h / 2.0], [h]];
//! let regulator = dare(&a, &b, &[[1.0, 0.0], [0.0, 0.1]], &[[0.01]]).expect("stabilisable and detectable");
//! assert!(regulator.residual < 1e-12);
//! assert!(regulator.gain[0][0] > 0.0 && regulator.gain[0][1] > 0.0); // push back toward 0
//! ```

use crate::integrate::State;
use crate::linearise::{Linear, linearise};
use crate::matrix::{add, identity, inverse, largest, multiply, sub, transpose};
use crate::{Derivatives, Dynamics};

/// The doublings [`dare`] takes at most. Each squares the horizon it has summed (`2ᵏ` steps after
/// `k`), so a stabilisable system converges in a few dozen; what has not by then has no
/// stabilising solution or is not finite.
pub const MAX_DOUBLINGS: usize = 64;

/// The relative change of `P` in one doubling below which [`dare`] stops.
const CONVERGED: f64 = 1e-15;

/// A regulator: the gain, the Riccati solution it comes from, and how well it solves the equation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lqr<const S: usize, const M: usize> {
    /// `K`, `M × S`: the control is `u = −K x`, `x` the deviation from the point of linearisation.
    pub gain: [[f64; S]; M],
    /// `P`, `S × S`, symmetric positive semi-definite: the cost to go from `x` is `xᵀ P x`.
    pub cost: [[f64; S]; S],
    /// `‖P − (Q + Aᵀ P A − Aᵀ P B (R + Bᵀ P B)⁻¹ Bᵀ P A)‖max / ‖P‖max`: how far `P` is from
    /// solving the equation, relative to its size.
    pub residual: f64,
    /// The doublings it took.
    pub doublings: usize,
}

/// Why [`dare`] found no regulator.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RiccatiError {
    /// A matrix to invert is singular to working precision: `R` (which must be positive
    /// definite), or `I + G H` of a doubling, or `R + Bᵀ P B`.
    Singular,
    /// `P` did not settle within [`MAX_DOUBLINGS`] doublings, or stopped being finite: `(A, B)`
    /// is not stabilisable (an unstable mode no input reaches), or `(A, Q^½)` not detectable, or
    /// an entry is not finite.
    NoConvergence {
        /// The doublings taken before it gave up.
        doublings: usize,
    },
}

impl core::fmt::Display for RiccatiError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            RiccatiError::Singular => f.write_str(
                "the Riccati equation has no solution here: a matrix to invert is singular (is R positive definite?)",
            ),
            RiccatiError::NoConvergence { doublings } => write!(
                f,
                "the Riccati iteration did not converge in {doublings} doublings: is (A, B) stabilisable and \
                 (A, Q^1/2) detectable, and every entry finite?"
            ),
        }
    }
}

impl core::error::Error for RiccatiError {}

/// The discrete-time LQR of `x[k+1] = A x[k] + B u[k]` with state weight `Q` (`S × S`, symmetric
/// positive semi-definite) and input weight `R` (`M × M`, symmetric positive definite).
///
/// By the doubling algorithm (Anderson 1978; the structure-preserving form of Chu, Fan, Lin and
/// Wang 2004): `A₀ = A`, `G₀ = B R⁻¹ Bᵀ`, `H₀ = Q`, then with `W = I + Gₖ Hₖ`,
/// `Aₖ₊₁ = Aₖ W⁻¹ Aₖ`, `Gₖ₊₁ = Gₖ + Aₖ W⁻¹ Gₖ Aₖᵀ`, `Hₖ₊₁ = Hₖ + Aₖᵀ Hₖ W⁻¹ Aₖ`; `Hₖ` is the
/// cost of the first `2ᵏ` steps and converges quadratically to the stabilising `P` when
/// `(A, B)` is stabilisable and `(A, Q^½)` detectable. It stops when `H` changes by less than
/// 1e-15 of its size, and gives `P`, `K` and the residual of the equation at `P`.
///
/// # Errors
///
/// [`RiccatiError::Singular`] if `R`, a doubling's `I + G H` or `R + Bᵀ P B` cannot be inverted;
/// [`RiccatiError::NoConvergence`] if `P` does not settle in [`MAX_DOUBLINGS`] doublings.
pub fn dare<const S: usize, const M: usize>(
    a: &[[f64; S]; S],
    b: &[[f64; M]; S],
    q: &[[f64; S]; S],
    r: &[[f64; M]; M],
) -> Result<Lqr<S, M>, RiccatiError> {
    let b_t = transpose(b);
    let r_inverse = inverse(r).ok_or(RiccatiError::Singular)?;
    let (mut a_k, mut g_k, mut h_k) = (*a, multiply(&multiply(b, &r_inverse), &b_t), *q);
    for doubling in 1..=MAX_DOUBLINGS {
        let w_inverse = inverse(&add(&identity(), &multiply(&g_k, &h_k))).ok_or(RiccatiError::Singular)?;
        let a_w = multiply(&a_k, &w_inverse);
        let next_a = multiply(&a_w, &a_k);
        let next_g = add(&g_k, &multiply(&multiply(&a_w, &g_k), &transpose(&a_k)));
        let next_h = add(&h_k, &multiply(&multiply(&transpose(&a_k), &h_k), &multiply(&w_inverse, &a_k)));
        let size = largest(&next_h);
        let change = largest(&sub(&next_h, &h_k));
        (a_k, g_k, h_k) = (next_a, next_g, next_h);
        // A `P` no longer finite (NaN included) never settles: it is given up at once.
        let settled = size.is_finite() && change <= CONVERGED * size;
        if settled {
            return regulator(a, b, q, r, &h_k, doubling);
        }
        if !size.is_finite() {
            return Err(RiccatiError::NoConvergence { doublings: doubling });
        }
    }
    Err(RiccatiError::NoConvergence { doublings: MAX_DOUBLINGS })
}

/// The gain and the residual at the Riccati solution `h` (symmetrised).
fn regulator<const S: usize, const M: usize>(
    a: &[[f64; S]; S],
    b: &[[f64; M]; S],
    q: &[[f64; S]; S],
    r: &[[f64; M]; M],
    h: &[[f64; S]; S],
    doublings: usize,
) -> Result<Lqr<S, M>, RiccatiError> {
    let cost: [[f64; S]; S] = core::array::from_fn(|i| core::array::from_fn(|j| 0.5 * (h[i][j] + h[j][i])));
    let (a_t, b_t) = (transpose(a), transpose(b));
    let p_a = multiply(&cost, a);
    let b_t_p_a = multiply(&b_t, &p_a);
    let inner = inverse(&add(r, &multiply(&multiply(&b_t, &cost), b))).ok_or(RiccatiError::Singular)?;
    let gain = multiply(&inner, &b_t_p_a);
    let riccati = sub(&add(q, &multiply(&a_t, &p_a)), &multiply(&transpose(&b_t_p_a), &gain));
    let residual = largest(&sub(&riccati, &cost)) / largest(&cost).max(f64::MIN_POSITIVE);
    Ok(Lqr { gain, cost, residual, doublings })
}

/// The regulator that holds `robot` at rest at `pose` under a controller sampled every `period`
/// seconds, holding its torques between samples: `robot`'s dynamics linearised about the pose
/// under its gravity torques ([`linearise`]), sampled by zero-order hold
/// ([`Linear::discretise`]), and [`dare`] with the diagonal weights `state_weights` (the `S = 2 N`
/// states `q₁ … q_N, q̇₁ … q̇_N`, per rad² and (rad/s)²) and `torque_weights` (per (N·m)²; per m²
/// and N² for prismatic joints). The torques are then `g(pose) − K [q − pose; q̇]`.
///
/// # Errors
///
/// As [`dare`]'s: [`RiccatiError::Singular`] for a zero torque weight, and
/// [`RiccatiError::NoConvergence`] where the pose cannot be held.
pub fn hold<R: Dynamics<N> + Derivatives<N>, const N: usize, const S: usize>(
    robot: R,
    pose: &[f64; N],
    state_weights: &[f64; S],
    torque_weights: &[f64; N],
    period: f64,
) -> Result<Lqr<S, N>, RiccatiError> {
    const { assert!(S == 2 * N, "the state has S = 2 N entries: positions, then velocities") };
    let at_rest = State::at_rest(*pose);
    let continuous: Linear<N, S> = linearise(robot, &at_rest, &R::gravity(pose));
    let sampled = continuous.discretise(period);
    let diagonal = |weights: &[f64; S]| -> [[f64; S]; S] {
        core::array::from_fn(|i| core::array::from_fn(|j| if i == j { weights[i] } else { 0.0 }))
    };
    let torques: [[f64; N]; N] =
        core::array::from_fn(|i| core::array::from_fn(|j| if i == j { torque_weights[i] } else { 0.0 }));
    dare(&sampled.a, &sampled.b, &diagonal(state_weights), &torques)
}
