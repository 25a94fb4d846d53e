//! The scalar shim: the few math functions generated code calls, for `f64` and `f32`, the same
//! with and without `std`: sines and cosines by the fused kernels of `trig`, the rest through
//! `libm`.

/// A floating-point scalar that generated code can compute with.
///
/// ```
/// use core::ops::Mul;
/// use eomgen_runtime::Real;
///
/// // Written once, as generated code is, for f64 and f32: the tip of a link at angle q.
/// fn tip<T: Real + Mul<Output = T>>(length: T, q: T) -> (T, T) {
///     let (s, c) = q.sin_cos();
///     (length * c, length * s)
/// }
/// let (x, y) = tip(2.0f64, 0.5);
/// assert!((x - 2.0 * 0.5f64.cos()).abs() < 1e-15 && (y - 2.0 * 0.5f64.sin()).abs() < 1e-15);
/// let (x, _) = tip(2.0f32, 0.5);
/// assert!((x - 2.0 * 0.5f32.cos()).abs() < 1e-6);
/// // The sign of Coulomb friction: zero at rest.
/// assert_eq!([(-3.0f64).signum0(), 0.0f64.signum0(), 2.0f64.signum0()], [-1.0, 0.0, 1.0]);
/// ```
pub trait Real: Copy {
    /// Sine and cosine of `self` (radians), as `(sin, cos)`.
    fn sin_cos(self) -> (Self, Self);
    /// [`Real::sin_cos`] of every entry, as `(sines, cosines)`; at least as fast as one by one.
    #[inline]
    fn sin_cos_array<const N: usize>(x: [Self; N]) -> ([Self; N], [Self; N]) {
        let pairs = x.map(Real::sin_cos);
        (pairs.map(|(s, _)| s), pairs.map(|(_, c)| c))
    }
    /// Sine of `self` (radians).
    fn sin(self) -> Self;
    /// Cosine of `self` (radians).
    fn cos(self) -> Self;
    /// `atan2(self, x)`, radians in (−π, π].
    fn atan2(self, x: Self) -> Self;
    /// The square root; NaN for a negative `self`.
    fn sqrt(self) -> Self;
    /// −1, 0 or 1 with the sign of `self`; 0 for ±0 and NaN for NaN (Coulomb friction).
    fn signum0(self) -> Self;
    /// `value` in this type, rounded to the nearest for `f32` (constants in generic code).
    fn from_f64(value: f64) -> Self;
}

/// [`Real::signum0`], one body for both types (a trait default would need comparison and
/// multiplication bounds on every `Real`).
macro_rules! signum0 {
    () => {
        #[inline]
        fn signum0(self) -> Self {
            if self > 0.0 {
                1.0
            } else if self < 0.0 {
                -1.0
            } else {
                // 0 for ±0, NaN for NaN.
                self * 0.0
            }
        }
    };
}

impl Real for f64 {
    #[inline]
    fn sin_cos(self) -> (f64, f64) {
        crate::trig::sin_cos(self)
    }
    #[inline]
    fn sin_cos_array<const N: usize>(x: [f64; N]) -> ([f64; N], [f64; N]) {
        crate::trig::sin_cos_array(x)
    }
    #[inline]
    fn sin(self) -> f64 {
        crate::trig::sin_cos(self).0
    }
    #[inline]
    fn cos(self) -> f64 {
        crate::trig::sin_cos(self).1
    }
    #[inline]
    fn atan2(self, x: f64) -> f64 {
        libm::atan2(self, x)
    }
    #[inline]
    fn sqrt(self) -> f64 {
        libm::sqrt(self)
    }
    signum0!();
    #[inline]
    fn from_f64(value: f64) -> f64 {
        value
    }
}

impl Real for f32 {
    #[inline]
    fn sin_cos(self) -> (f32, f32) {
        crate::trig::single::sin_cos(self)
    }
    #[inline]
    fn sin_cos_array<const N: usize>(x: [f32; N]) -> ([f32; N], [f32; N]) {
        crate::trig::single::sin_cos_array(x)
    }
    #[inline]
    fn sin(self) -> f32 {
        crate::trig::single::sin_cos(self).0
    }
    #[inline]
    fn cos(self) -> f32 {
        crate::trig::single::sin_cos(self).1
    }
    #[inline]
    fn atan2(self, x: f32) -> f32 {
        libm::atan2f(self, x)
    }
    #[inline]
    fn sqrt(self) -> f32 {
        libm::sqrtf(self)
    }
    signum0!();
    #[inline]
    fn from_f64(value: f64) -> f32 {
        value as f32
    }
}
