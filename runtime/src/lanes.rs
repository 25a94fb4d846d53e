//! Many states per call: [`Lanes`], `L` values computed side by side, and the helpers the
//! generated batch functions (`inverse_dynamics_batch`, …) use to move states in and out of it.
//!
//! A generated module's `*_batch` function evaluates the same formula as its single-state
//! function on [`Lanes`] instead of `f64` (or `f32`): every operation works on `L` states at
//! once, lane by lane, so the compiler runs it in vector registers, and the sines and cosines
//! of `L` states go through the kernel side by side. Each lane does exactly the operations of
//! the single-state function, in the same order, so the results are the same to the last bit.
//!
//! ```
//! use eomgen_runtime::Real;
//! use eomgen_runtime::lanes::{Lanes, LengthMismatch, gather, scatter};
//!
//! // A pendulum's gravity torque, written once for any `Real`, run on four states at once.
//! fn torque<T: Real + core::ops::Mul<Output = T>>(weight: T, q: T) -> T {
//!     weight * q.cos()
//! }
//! let q = [[0.0], [0.5], [1.0], [1.5], [2.0]];
//! let mut tau = [[0.0]; 5];
//! for start in (0..q.len()).step_by(4) {
//!     let [angle] = gather::<f64, 1, 4>(&q, start);
//!     scatter(&[torque(Lanes::splat(2.0), angle)], &mut tau, start);
//! }
//! assert_eq!(tau[3][0], torque(2.0, 1.5));
//! assert_eq!(LengthMismatch::check(3, &[("qd", 3), ("tau", 2)]), Err(LengthMismatch { argument: "tau", expected: 3, found: 2 }));
//! ```

use core::ops::{Add, Div, Mul, Neg, Sub};

use crate::Real;

/// `L` values of `T` computed side by side, each operation lane by lane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lanes<T, const L: usize>(pub [T; L]);

impl<T: Copy, const L: usize> Lanes<T, L> {
    /// `value` in every lane.
    #[inline(always)]
    pub fn splat(value: T) -> Self {
        Lanes([value; L])
    }

    /// `f` of each lane.
    #[inline(always)]
    fn map(self, f: impl Fn(T) -> T) -> Self {
        Lanes(self.0.map(f))
    }

    /// `f` of each pair of lanes.
    #[inline(always)]
    fn zip(self, other: Self, f: impl Fn(T, T) -> T) -> Self {
        Lanes(core::array::from_fn(|lane| f(self.0[lane], other.0[lane])))
    }
}

macro_rules! lane_wise {
    ($($trait:ident $method:ident $op:tt),*) => {$(
        impl<T: Copy + $trait<Output = T>, const L: usize> $trait for Lanes<T, L> {
            type Output = Self;
            #[inline(always)]
            fn $method(self, other: Self) -> Self {
                self.zip(other, |a, b| a $op b)
            }
        }
    )*};
}

lane_wise!(Add add +, Sub sub -, Mul mul *, Div div /);

impl<T: Copy + Neg<Output = T>, const L: usize> Neg for Lanes<T, L> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        self.map(|a| -a)
    }
}

/// [`Real`] for lanes of `f64` and of `f32`: the sines and cosines of all lanes through the
/// kernel side by side ([`Real::sin_cos_array`] of the lanes), the rest lane by lane.
macro_rules! real_lanes {
    ($($float:ident),*) => {$(
        impl<const L: usize> Real for Lanes<$float, L> {
            #[inline(always)]
            fn sin_cos(self) -> (Self, Self) {
                let (sin, cos) = <$float as Real>::sin_cos_array(self.0);
                (Lanes(sin), Lanes(cos))
            }
            /// One kernel call per entry, its lanes side by side (the trait's default would go
            /// through `array::map`, which the compiler does not always inline).
            #[inline(always)]
            fn sin_cos_array<const N: usize>(x: [Self; N]) -> ([Self; N], [Self; N]) {
                let (mut sin, mut cos) = ([Lanes::splat(0.0); N], [Lanes::splat(0.0); N]);
                for i in 0..N {
                    (sin[i], cos[i]) = x[i].sin_cos();
                }
                (sin, cos)
            }
            #[inline(always)]
            fn sin(self) -> Self {
                self.sin_cos().0
            }
            #[inline(always)]
            fn cos(self) -> Self {
                self.sin_cos().1
            }
            #[inline(always)]
            fn atan2(self, x: Self) -> Self {
                self.zip(x, Real::atan2)
            }
            #[inline(always)]
            fn sqrt(self) -> Self {
                self.map(Real::sqrt)
            }
            #[inline(always)]
            fn signum0(self) -> Self {
                self.map(Real::signum0)
            }
            #[inline(always)]
            fn from_f64(value: f64) -> Self {
                Lanes::splat(<$float as Real>::from_f64(value))
            }
        }
    )*};
}

real_lanes!(f64, f32);

/// States `start`, `start + 1`, … `start + L − 1` of `states`, each entry's lanes side by side;
/// past the end, the last state again (the lanes it fills are not written back).
///
/// # Panics
/// If `states` is empty or `start` is past its end.
#[inline(always)]
pub fn gather<T: Copy, const N: usize, const L: usize>(states: &[[T; N]], start: usize) -> [Lanes<T, L>; N] {
    let last = states.len() - 1;
    let mut lanes = [Lanes([states[last][0]; L]); N];
    for lane in 0..L {
        let state = &states[(start + lane).min(last)];
        for i in 0..N {
            lanes[i].0[lane] = state[i];
        }
    }
    lanes
}

/// What a batch function returns per state, written back from lanes into a slice of states.
pub trait Scatter<Out> {
    /// Writes lane `k` into `out[start + k]`, for the lanes that fall inside `out`.
    fn scatter_into(&self, out: &mut [Out], start: usize);
}

impl<T: Copy, const N: usize, const L: usize> Scatter<[T; N]> for [Lanes<T, L>; N] {
    #[inline(always)]
    fn scatter_into(&self, out: &mut [[T; N]], start: usize) {
        for lane in 0..L.min(out.len().saturating_sub(start)) {
            let state = &mut out[start + lane];
            for i in 0..N {
                state[i] = self[i].0[lane];
            }
        }
    }
}

impl<T: Copy, const N: usize, const M: usize, const L: usize> Scatter<[[T; M]; N]> for [[Lanes<T, L>; M]; N] {
    #[inline(always)]
    fn scatter_into(&self, out: &mut [[[T; M]; N]], start: usize) {
        for lane in 0..L.min(out.len().saturating_sub(start)) {
            let state = &mut out[start + lane];
            for i in 0..N {
                for j in 0..M {
                    state[i][j] = self[i][j].0[lane];
                }
            }
        }
    }
}

/// [`Scatter::scatter_into`] as a function.
#[inline(always)]
pub fn scatter<Out, S: Scatter<Out>>(lanes: &S, out: &mut [Out], start: usize) {
    lanes.scatter_into(out, start);
}

/// A batch function's slices do not all hold the same number of states.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LengthMismatch {
    /// The argument whose length differs from the first's.
    pub argument: &'static str,
    /// The first argument's length (`q`'s).
    pub expected: usize,
    /// This argument's length.
    pub found: usize,
}

impl LengthMismatch {
    /// `Ok` if every `(argument, length)` of `others` has length `expected`, else the first that
    /// does not.
    ///
    /// # Errors
    /// The first argument whose length is not `expected`.
    pub fn check(expected: usize, others: &[(&'static str, usize)]) -> Result<(), LengthMismatch> {
        match others.iter().find(|(_, found)| *found != expected) {
            Some(&(argument, found)) => Err(LengthMismatch { argument, expected, found }),
            None => Ok(()),
        }
    }
}

impl core::fmt::Display for LengthMismatch {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "`{}` has {} states where `q` has {}", self.argument, self.found, self.expected)
    }
}

#[cfg(feature = "std")]
impl std::error::Error for LengthMismatch {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lanes_compute_each_lane_as_the_scalar_does() {
        let x = Lanes([0.3, -1.2, 700.0, 2.5]);
        let y = Lanes([1.5, 0.25, -3.0, 1e-3]);
        let (s, c) = x.sin_cos();
        for lane in 0..4 {
            let (a, b) = (x.0[lane], y.0[lane]);
            assert_eq!(((x * y + x) / y - x).0[lane], ((a * b + a) / b - a));
            assert_eq!((s.0[lane], c.0[lane]), a.sin_cos());
            assert_eq!((-x).signum0().0[lane], (-a).signum0());
        }
    }

    #[test]
    fn gather_pads_with_the_last_state_and_scatter_writes_only_inside() {
        let states = [[1.0, 2.0], [3.0, 4.0], [5.0, 6.0]];
        let lanes: [Lanes<f64, 4>; 2] = gather(&states, 2);
        assert_eq!(lanes, [Lanes([5.0; 4]), Lanes([6.0; 4])]);
        let mut out = [[0.0; 2]; 3];
        scatter(&gather::<f64, 2, 4>(&states, 0), &mut out, 0);
        assert_eq!(out, states);
        let matrix = [[Lanes([1.0, 2.0]), Lanes([3.0, 4.0])]];
        let mut out = [[[0.0; 2]; 1]; 3];
        scatter(&matrix, &mut out, 2);
        assert_eq!(out[2], [[1.0, 3.0]]);
        assert_eq!(out[1], [[0.0, 0.0]]);
    }

    #[test]
    fn a_length_mismatch_names_the_argument() {
        assert_eq!(LengthMismatch::check(2, &[("qd", 2), ("qdd", 2)]), Ok(()));
        let error = LengthMismatch::check(2, &[("qd", 2), ("qdd", 1), ("tau", 0)]).unwrap_err();
        assert_eq!(error.to_string(), "`qdd` has 1 states where `q` has 2");
    }
}
