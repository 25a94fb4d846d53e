//! The linearisation of a robot's dynamics about a state, continuous and sampled, for LQR, MPC
//! and their kin.
//!
//! With the state `x = [q; q̇]` and the torques `τ` as input, the equations of motion are
//! `ẋ = f(x, τ) = [q̇; FD(q, q̇, τ)]`. About `(x₀, τ₀)`, to first order,
//! `δẋ = A δx + B δτ` with
//!
//! ```text
//! A = [ 0       I      ]      B = [ 0   ]
//!     [ ∂q̈/∂q   ∂q̈/∂q̇ ]          [ M⁻¹ ]
//! ```
//!
//! from the robot's [`Derivatives::forward_dynamics_derivatives`] ([`linearise`]). A controller
//! running at a period `h` that holds its torque between samples sees the zero-order-hold
//! discretisation `δx[k+1] = A_d δx[k] + B_d δτ[k]`, `A_d = e^{A h}`, `B_d = ∫₀ʰ e^{A s} ds B`
//! ([`Linear::discretise`]).
//!
//! Sizes are fixed: `N` joints and `S = 2 N` states, both as const parameters (Rust cannot yet
//! write `2 * N` in a type); a wrong `S` fails to compile. Nothing allocates or panics.
//!
//! ```
//! # mod doc { include!("../doc/pendulum.rs"); }
//! # use doc::Pendulum; // the 1-DOF pendulum of the `Dynamics` example: 1 kg, 1 m, q = 0 horizontal
//! use eomgen_runtime::integrate::State;
//! use eomgen_runtime::linearise::{Linear, linearise};
//!
//! // Upright (q = π/2), held by no torque: an inverted pendulum, q̈ = g δq + δτ.
//! let upright = State::at_rest([core::f64::consts::FRAC_PI_2]);
//! let continuous: Linear<1, 2> = linearise(Pendulum, &upright, &[0.0]);
//! assert_eq!(continuous.a, [[0.0, 1.0], [9.81, 0.0]]);
//! assert_eq!(continuous.b, [[0.0], [1.0]]);
//!
//! // Sampled at 1 kHz: e^{A h} = [[cosh w h, sinh(w h)/w], [w sinh w h, cosh w h]], w = √g.
//! let sampled = continuous.discretise(1e-3);
//! let w = 9.81f64.sqrt();
//! assert!((sampled.a[0][0] - (w * 1e-3).cosh()).abs() < 1e-15);
//! assert!((sampled.b[0][0] - ((w * 1e-3).cosh() - 1.0) / 9.81).abs() < 1e-18);
//! ```

use crate::Derivatives;
use crate::integrate::{Scalar, State};
use crate::matrix::{add, identity, multiply};

/// `δẋ = A δx + B δτ` (continuous time), or `δx[k+1] = A δx[k] + B δτ[k]` (sampled), for
/// `x = [q; q̇]` with `N` joints and `S = 2 N` states.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Linear<const N: usize, const S: usize, T = f64> {
    /// The state matrix, `S × S`: rows and columns `q₁ … q_N, q̇₁ … q̇_N`.
    pub a: [[T; S]; S],
    /// The input matrix, `S × N`: a column per joint torque.
    pub b: [[T; N]; S],
}

/// The continuous-time linearisation of `robot`'s dynamics about `state` under torques `tau`
/// (the torques that hold a pose are its gravity torques): `A = [[0, I], [∂q̈/∂q, ∂q̈/∂q̇]]`,
/// `B = [[0], [M⁻¹]]`, from its generated `forward_dynamics_derivatives`.
pub fn linearise<R: Derivatives<N, T>, const N: usize, const S: usize, T: Scalar>(
    _robot: R,
    state: &State<N, T>,
    tau: &[T; N],
) -> Linear<N, S, T> {
    const { assert!(S == 2 * N, "a linearisation has S = 2 N states: positions, then velocities") };
    let (by_q, by_qd, inverse_mass) = R::forward_dynamics_derivatives(&state.q, &state.qd, tau);
    let zero = T::from_f64(0.0);
    let a = core::array::from_fn(|i| {
        core::array::from_fn(|j| match (i < N, j < N) {
            (true, true) => zero,
            (true, false) => T::from_f64(if j - N == i { 1.0 } else { 0.0 }),
            (false, true) => by_q[i - N][j],
            (false, false) => by_qd[i - N][j - N],
        })
    });
    let b = core::array::from_fn(|i| if i < N { [zero; N] } else { inverse_mass[i - N] });
    Linear { a, b }
}

/// Terms of the exponential's series after scaling: with `‖A h‖ ≤ 1/2` the first one left out
/// is below `2⁻¹³ / 14! ≈ 1.4e-15` of the sum.
const SERIES_TERMS: usize = 12;

/// Halvings of the period at most: enough for any finite `‖A h‖` below `2⁶³`; what is larger
/// (or not finite) gives a result that is not finite either.
const MAX_HALVINGS: usize = 64;

impl<const N: usize, const S: usize, T: Scalar> Linear<N, S, T> {
    /// The zero-order-hold discretisation at the sampling period `period` (s) of this
    /// continuous-time system: `A_d = e^{A h}`, `B_d = Γ B` with `Γ = ∫₀ʰ e^{A s} ds`.
    ///
    /// By scaling and squaring: `h` is halved until `‖A h‖∞ ≤ 1/2`, where `Γ = h Ψ` and
    /// `e^{A h} = I + A h Ψ` with `Ψ = Σₖ (A h)ᵏ / (k + 1)!` summed to 12 terms (the rest is below
    /// the rounding of `f64`); then each doubling `Γ(2h) = (I + e^{A h}) Γ(h)`,
    /// `e^{2 A h} = (e^{A h})²`. Exact to a few ulps of the entries for the periods of a control
    /// loop; a period that needs many doublings (a stiff `A`, or `h` long against the system's
    /// time constants) loses digits as any scaling and squaring does.
    #[must_use]
    pub fn discretise(&self, period: T) -> Linear<N, S, T> {
        let zero = T::from_f64(0.0);
        let half = T::from_f64(0.5);
        let abs = |x: T| if x < zero { -x } else { x };
        let norm = self.a.iter().fold(zero, |worst, row| {
            let sum = row.iter().fold(zero, |sum, &x| sum + abs(x));
            if sum > worst { sum } else { worst }
        });
        let (mut step, mut halvings) = (period, 0);
        while abs(step) * norm > half && halvings < MAX_HALVINGS {
            step = step * half;
            halvings += 1;
        }
        let scaled: [[T; S]; S] = self.a.map(|row| row.map(|x| x * step));
        // Ψ by Horner: I + Ah/2 (I + Ah/3 (… (I + Ah/13))).
        let mut psi = identity::<S, T>();
        for k in (1..=SERIES_TERMS).rev() {
            let factor = T::from_f64(1.0 / (k as f64 + 1.0));
            let product = multiply(&scaled, &psi);
            psi = add(&identity(), &product.map(|row| row.map(|x| x * factor)));
        }
        let mut exponential = add(&identity(), &multiply(&scaled, &psi));
        let mut integral = psi.map(|row| row.map(|x| x * step));
        for _ in 0..halvings {
            integral = multiply(&add(&identity(), &exponential), &integral);
            exponential = multiply(&exponential, &exponential);
        }
        Linear { a: exponential, b: multiply(&integral, &self.b) }
    }
}
