//! Fused sines and cosines for the joint angles generated code reads, in `f64` and in `f32`: one
//! argument reduction, two short polynomials, no call, no branch but the range check. Both are
//! within 1 ulp of `libm` (tested over ±1000 rad and at every multiple of π/4 there); arguments
//! beyond the reduction's range (±2²⁰·π/2 in `f64`, ±2¹²·π/2 in `f32`), infinities and NaN go to
//! `libm::sincos` / `libm::sincosf`. The `f32` kernel computes in `f32` only (for
//! microcontrollers with a single-precision FPU) with polynomials of degree 7 and 6 instead of
//! 13 and 12.
//!
//! Reduction: `x = n·π/2 + r` with `n` the nearest integer to `x·2/π` and `|r| ≤ π/4`, `π/2`
//! split into three parts of which the first two have few significant bits (33 in `f64`, 12 in
//! `f32`), so `n·part` is exact within the range, and the rounding of the one inexact
//! difference is carried as a tail. Kernels: polynomials in `r`, fitted to within a fraction of
//! an ulp on `|r| ≤ π/4`. The sign of a zero is not kept: `sin(−0)` is `+0`.
//!
//! Width: the kernel runs on as many angles at once as the target's vector registers hold (two
//! `f64` with SSE2, four with AVX; twice as many `f32`), and its multiply–adds are fused where the
//! target has FMA and `std` is on (`-C target-cpu=x86-64-v3`, say); the portable build computes
//! the same formulas with separate products and sums. Both are tested (`scripts/test.sh` runs
//! these tests a second time with `x86-64-v3` where the machine has it).
//!
//! Cost (callgrind, through an `#[inline(never)]` wrapper): on the x86-64 baseline 91
//! instructions for 2 `f64` angles and 276 for 6, against 191 for two calls of `libm::sincos`;
//! with `x86-64-v3` 67 for 2 and 172 for 6. BENCHMARKS.md has the table.

/// One kernel per float type: `$float` with the unsigned integer `$bits` of its width.
macro_rules! kernel {
    (
        $float:ident, $bits:ident, $fallback:path,
        pio2: [$pio2_1:expr; $($pio2_exact:expr),+; $($pio2_rest:expr),+],
        medium: $medium:expr,
        to_integer: $to_integer:expr,
        sin: $sin:expr,
        cos: $cos:expr,
        compensated_cos: $compensated:expr,
        lanes: $lanes:expr $(,)?
    ) => {
        /// `π/2 = PIO2_1 + Σ PIO2_EXACT + Σ PIO2_REST`, all but the last parts with so few
        /// significant bits that their products with `n` are exact.
        const PIO2_1: $float = $pio2_1;
        const PIO2_EXACT: &[$float] = &[$($pio2_exact),+];
        const PIO2_REST: &[$float] = &[$($pio2_rest),+];

        /// Past this, the product `n · PIO2_1` is no longer exact.
        const MEDIUM: $float = $medium;

        /// `1.5 · 2^(mantissa bits)`: adding it rounds to an integer and leaves that integer in
        /// the low bits.
        const TO_INTEGER: $float = $to_integer;

        /// `sin r = r + r z S(z)` with `z = r²`.
        const SIN: &[$float] = &$sin;

        /// `cos r = 1 − z/2 + z² C(z)`.
        const COS: &[$float] = &$cos;

        /// The kernel's width: the lanes of the widest vector register the target has.
        const LANES: usize = $lanes;

        /// `a · b + c`: one fused multiply–add where the target has FMA (through `std`'s
        /// `mul_add`, which `core` lacks), else a product and a sum. Every use below is exact or
        /// within the kernel's error budget either way.
        #[inline(always)]
        fn mul_add(a: $float, b: $float, c: $float) -> $float {
            #[cfg(all(feature = "std", target_feature = "fma"))]
            {
                a.mul_add(b, c)
            }
            #[cfg(not(all(feature = "std", target_feature = "fma")))]
            {
                a * b + c
            }
        }

        /// `Σ cᵢ zⁱ` by Horner's rule.
        #[inline(always)]
        fn horner(z: $float, c: &[$float]) -> $float {
            let (last, rest) = c.split_last().expect("a polynomial has a coefficient");
            rest.iter().rev().fold(*last, |sum, &ci| mul_add(sum, z, ci))
        }

        /// `(sin x, cos x)`, x in radians.
        #[inline]
        pub fn sin_cos(x: $float) -> ($float, $float) {
            if x.is_nan() || x.abs() >= MEDIUM {
                return $fallback(x);
            }
            kernel(x)
        }

        /// `sin_cos` of every entry, [`LANES`] at a time: the kernel has no branches, so each
        /// group runs in the lanes of one vector register, and a short last group is filled up
        /// with its last entry.
        #[inline]
        pub fn sin_cos_array<const N: usize>(x: [$float; N]) -> ([$float; N], [$float; N]) {
            let mut sin = [0.0; N];
            let mut cos = [0.0; N];
            // `&` rather than `all`, so that there is no branch per entry; `<` is false for NaN.
            if x.iter().fold(true, |fast, v| fast & (v.abs() < MEDIUM)) {
                let full = N - N % LANES;
                for start in (0..full).step_by(LANES) {
                    let (s, c) = lanes(core::array::from_fn(|lane| x[start + lane]));
                    sin[start..start + LANES].copy_from_slice(&s);
                    cos[start..start + LANES].copy_from_slice(&c);
                }
                if full < N {
                    // The last entries, the group filled up with the last one.
                    let mut group = [x[N - 1]; LANES];
                    group[..N - full].copy_from_slice(&x[full..]);
                    let (s, c) = lanes(group);
                    sin[full..].copy_from_slice(&s[..N - full]);
                    cos[full..].copy_from_slice(&c[..N - full]);
                }
            } else {
                for i in 0..N {
                    (sin[i], cos[i]) = sin_cos(x[i]);
                }
            }
            (sin, cos)
        }

        /// The kernel on [`LANES`] arguments side by side.
        #[inline(always)]
        fn lanes(x: [$float; LANES]) -> ([$float; LANES], [$float; LANES]) {
            let (mut sin, mut cos) = ([0.0; LANES], [0.0; LANES]);
            for lane in 0..LANES {
                (sin[lane], cos[lane]) = kernel(x[lane]);
            }
            (sin, cos)
        }

        /// The reduction and the polynomials for `|x| < MEDIUM`, branch-free.
        #[inline(always)]
        fn kernel(x: $float) -> ($float, $float) {
            let shifted = mul_add(x, core::$float::consts::FRAC_2_PI, TO_INTEGER);
            let quadrant = shifted.to_bits();
            let n = shifted - TO_INTEGER;
            // r + tail = x − n π/2, subtracting the parts in turn: the first difference and the
            // products of the short parts are exact, each later difference is exact where it
            // cancels and otherwise has its rounding recovered exactly (|head| ≥ |n·part|), the
            // last parts are far below it. (The tail starts at −0, which adds as nothing.)
            let (head, tail) = PIO2_EXACT.iter().fold((mul_add(-n, PIO2_1, x), -0.0), |(head, tail), &part| {
                let product = n * part;
                let next = head - product;
                (next, tail + ((head - next) - product))
            });
            let tail = PIO2_REST.iter().fold(tail, |tail, &part| mul_add(-n, part, tail));
            // The polynomials take the head alone: the tail's effect on them is below their
            // last bit, and on the results it is carried below.
            let r = head;

            let z = r * r;
            // sin(r + t) ≈ sin r + t, cos(r + t) ≈ cos r − r t.
            let sin = r + mul_add(r * z, horner(z, SIN), tail);
            let one_minus = mul_add(-0.5, z, 1.0);
            let cos = if $compensated {
                // With the rounding error of 1 − z/2, exactly, and the tail's −r t.
                let error = (1.0 - one_minus) - 0.5 * z;
                one_minus + (mul_add(z * z, horner(z, COS), error) - r * tail)
            } else {
                // Both are below the last bit in `f64`.
                mul_add(z * z, horner(z, COS), one_minus)
            };

            // Quadrant n mod 4: (sin, cos) of x is (s, c), (c, −s), (−s, −c), (−c, s). An odd n
            // swaps the two (through their difference in bits, masked), then bit 1 of n and of
            // n + 1 give the signs.
            let odd = (0 as $bits).wrapping_sub(quadrant & 1);
            let (s, c) = (sin.to_bits(), cos.to_bits());
            let swap = (s ^ c) & odd;
            let sin_sign = (quadrant & 2) << ($bits::BITS - 2);
            let cos_sign = (quadrant.wrapping_add(1) & 2) << ($bits::BITS - 2);
            ($float::from_bits(s ^ swap ^ sin_sign), $float::from_bits(c ^ swap ^ cos_sign))
        }
    };
}

/// The `f64` kernel.
pub mod double {
    kernel! {
        f64, u64, libm::sincos,
        // 33, 33 and 53 significant bits.
        pio2: [1.5707963267341256; 6.077100506303966e-11; 2.0222662487959506e-21],
        // 2²⁰·π/2.
        medium: 1647099.3291652855,
        // 1.5 · 2⁵².
        to_integer: 6755399441055744.0,
        // The Chebyshev fit (near-minimax) of degree 5 to `(sin √z / √z − 1) / z` on
        // `[0, (π/4)²]`, computed with 40-digit arithmetic (mpmath's `chebyfit`); its error there
        // is below 2.1·10⁻¹⁷, a tenth of an ulp of the result.
        sin: [
            -0.16666666666666666,
            0.008333333333330948,
            -0.00019841269836756774,
            2.7557316101617874e-06,
            -2.505113165023518e-08,
            1.5918115263265974e-10,
        ],
        // `(cos √z − 1 + z/2) / z²` the same way, error below 1.3·10⁻¹⁸.
        cos: [
            0.041666666666666664,
            -0.0013888888888887398,
            2.480158729876456e-05,
            -2.7557317271145144e-07,
            2.087614614655861e-09,
            -1.1382623647474604e-11,
        ],
        compensated_cos: false,
        lanes: if cfg!(target_feature = "avx") { 4 } else { 2 },
    }
}

/// The `f32` kernel.
pub mod single {
    kernel! {
        f32, u32, libm::sincosf,
        // 12 significant bits each but the last (24), so that every product but the last is
        // exact: a result near 0 (x near a multiple of π/2) needs π/2 to about 72 bits, and
        // there each difference cancels exactly.
        pio2: [1.570_800_8; -4.453_584_6e-6, -8.706_138e-10, 6.222_8e-14; 5.721_189e-18],
        // 2¹²·π/2 (rounded down).
        medium: 6433.0,
        // 1.5 · 2²³.
        to_integer: 12_582_912.0,
        // Fits as for `f64`, of degree 3 (error below 2.9·10⁻¹¹) and 2 (below 2.1·10⁻⁹), a
        // hundredth of an ulp of the result or less.
        sin: [-0.166_666_67, 0.008_333_332, -0.000_198_400_87, 2.724_992_6e-6],
        cos: [0.041_666_664, -0.001_388_830_2, 2.454_794_2e-5],
        // −r t reaches 0.4 ulp of the cosine in `f32`.
        compensated_cos: true,
        lanes: if cfg!(target_feature = "avx") { 8 } else { 4 },
    }
}

pub use double::{sin_cos, sin_cos_array};

/// The same three tests of each kernel against its `libm` counterpart.
#[cfg(test)]
macro_rules! kernel_tests {
    ($name:ident, $float:ident, $signed:ident, $kernel:ident, $libm:path, beyond: $beyond:expr) => {
        mod $name {
            use super::super::$kernel::{sin_cos, sin_cos_array};

            /// Distance in units in the last place (counting across zero).
            fn ulps(a: $float, b: $float) -> u64 {
                let key = |v: $float| {
                    let bits = v.to_bits() as $signed;
                    if bits < 0 { $signed::MIN.wrapping_sub(bits) } else { bits }
                };
                key(a).abs_diff(key(b)) as u64
            }

            fn check(x: $float, worst: &mut (u64, $float)) {
                let (s, c) = sin_cos(x);
                let (ls, lc) = $libm(x);
                let error = ulps(s, ls).max(ulps(c, lc));
                if error > worst.0 {
                    *worst = (error, x);
                }
            }

            #[test]
            fn within_one_ulp_of_libm_over_the_joint_range() {
                let mut worst = (0, 0.0);
                // A dense sweep and a pseudo-random one over ±1000 rad.
                let mut state = 0x9e37_79b9_7f4a_7c15u64;
                for i in 0..400_000 {
                    check((-1000.0 + 2000.0 * (i as f64) / 400_000.0) as $float, &mut worst);
                    state ^= state << 13;
                    state ^= state >> 7;
                    state ^= state << 17;
                    check(((state >> 11) as f64 / (1u64 << 53) as f64 * 2000.0 - 1000.0) as $float, &mut worst);
                }
                // Multiples of π/4 and their neighbours: the quadrant edges.
                for k in -1300..=1300 {
                    let x = (k as f64 * core::f64::consts::FRAC_PI_4) as $float;
                    for nudge in [-2, -1, 0, 1, 2] {
                        check($float::from_bits((x.to_bits() as $signed + nudge) as _), &mut worst);
                    }
                }
                println!("worst error against libm: {} ulp at x = {}", worst.0, worst.1);
                assert!(worst.0 <= 1, "{} ulp at x = {}", worst.0, worst.1);
            }

            #[test]
            fn the_array_form_agrees_with_the_scalar_one() {
                let x = [0.0, -0.0, 1e-30, 0.3, -2.5, 700.0, $beyond, $float::NAN];
                let (s, c) = sin_cos_array(x);
                for i in 0..x.len() {
                    let (si, ci) = sin_cos(x[i]);
                    assert!(s[i].to_bits() == si.to_bits() || (s[i].is_nan() && si.is_nan()), "sin {}", x[i]);
                    assert!(c[i].to_bits() == ci.to_bits() || (c[i].is_nan() && ci.is_nan()), "cos {}", x[i]);
                }
                // Counts that leave a short last group.
                let fast = [0.1, -0.2, 3.0, -1000.0, 1e-3];
                let (s, c) = sin_cos_array(fast);
                for i in 0..fast.len() {
                    assert_eq!((s[i], c[i]), sin_cos(fast[i]));
                }
                let (s, c) = sin_cos_array([0.7]);
                assert_eq!((s[0], c[0]), sin_cos(0.7));
            }

            #[test]
            fn special_values() {
                assert_eq!(sin_cos(0.0), (0.0, 1.0));
                // −0 gives +0, equal to libm's −0 (the reduction's sum drops the sign of zero).
                assert_eq!(sin_cos(-0.0), (0.0, 1.0));
                let (s, c) = sin_cos($float::NAN);
                assert!(s.is_nan() && c.is_nan());
                let (s, c) = sin_cos($float::INFINITY);
                assert!(s.is_nan() && c.is_nan());
                // Past the fast range the result is libm's.
                assert_eq!(sin_cos($beyond), $libm($beyond));
                assert_eq!(sin_cos(-$float::MAX), $libm(-$float::MAX));
            }
        }
    };
}

#[cfg(test)]
mod tests {
    kernel_tests!(double, f64, i64, double, libm::sincos, beyond: 1e7);
    kernel_tests!(single, f32, i32, single, libm::sincosf, beyond: 1e5);
}
