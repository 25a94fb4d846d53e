//! A fused sine and cosine for `f64`, for the joint angles generated code reads: one argument
//! reduction, two short polynomials, no call. Within 1 ulp of `libm` (tested over ±1000 rad and
//! at every multiple of π/4 there); arguments beyond ±2²⁰·π/2, infinities and NaN go to
//! `libm::sincos`.
//!
//! Reduction: `x = n·π/2 + r` with `n` the nearest integer to `x·2/π` and `|r| ≤ π/4`, `π/2`
//! split into three parts of which the first two have 33 significant bits, so `n·part` is exact
//! for `|n| < 2²⁰`, and the rounding of the one inexact difference is carried as a tail.
//! Kernels: polynomials of degree 13 (sin) and 12 (cos) in `r`, fitted to within a tenth of an
//! ulp on `|r| ≤ π/4`. The sign of a zero is not kept: `sin(−0)` is `+0`.
//!
//! Width: the kernel runs on as many angles at once as the target's vector registers hold (two
//! with SSE2, four with AVX), and its multiply–adds are fused where the target has FMA and `std`
//! is on (`-C target-cpu=x86-64-v3`, say); the portable build computes the same formulas with
//! separate products and sums. Both are tested (`scripts/test.sh` runs these tests a second time
//! with `x86-64-v3` where the machine has it).
//!
//! Cost (callgrind, through an `#[inline(never)]` wrapper): on the x86-64 baseline about 95
//! instructions for 2 angles and 288 for 6, against 191 for two calls of `libm::sincos`; with
//! `x86-64-v3` 70 for 2 and 175 for 6. BENCHMARKS.md has the table.

/// `π/2 = PIO2_1 + PIO2_2 + PIO2_3`, the first two with 33 significant bits.
const PIO2_1: f64 = 1.5707963267341256;
const PIO2_2: f64 = 6.077100506303966e-11;
const PIO2_3: f64 = 2.0222662487959506e-21;

/// Past `2²⁰·π/2` the product `n · PIO2_1` is no longer exact.
const MEDIUM: f64 = 1647099.3291652855;

/// `1.5 · 2⁵²`: adding it rounds to an integer and leaves that integer in the low bits.
const TO_INTEGER: f64 = 6755399441055744.0;

/// `sin r = r + r z S(z)` with `z = r²`: `S` is the Chebyshev fit (near-minimax) of degree 5 to
/// `(sin √z / √z − 1) / z` on `[0, (π/4)²]`, computed with 40-digit arithmetic (mpmath's
/// `chebyfit`); its error there is below 2.1·10⁻¹⁷, a tenth of an ulp of the result.
const SIN: [f64; 6] = [
    -0.16666666666666666,
    0.008333333333330948,
    -0.00019841269836756774,
    2.7557316101617874e-06,
    -2.505113165023518e-08,
    1.5918115263265974e-10,
];

/// `cos r = 1 − z/2 + z² C(z)`: `C` fits `(cos √z − 1 + z/2) / z²` the same way, error below
/// 1.3·10⁻¹⁸.
const COS: [f64; 6] = [
    0.041666666666666664,
    -0.0013888888888887398,
    2.480158729876456e-05,
    -2.7557317271145144e-07,
    2.087614614655861e-09,
    -1.1382623647474604e-11,
];

/// `a · b + c`: one fused multiply–add where the target has FMA (through `std`'s `mul_add`,
/// which `core` lacks), else a product and a sum. Every use below is exact or within the
/// kernel's error budget either way.
#[inline(always)]
fn mul_add(a: f64, b: f64, c: f64) -> f64 {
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
fn horner(z: f64, c: &[f64; 6]) -> f64 {
    c[..5].iter().rev().fold(c[5], |sum, &ci| mul_add(sum, z, ci))
}

/// `(sin x, cos x)`, x in radians.
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    if x.is_nan() || x.abs() >= MEDIUM {
        return libm::sincos(x);
    }
    kernel(x)
}

/// `sin_cos` of every entry, [`LANES`] at a time: the kernel has no branches, so each group runs
/// in the lanes of one vector register, and a short last group is filled up with its last entry.
#[inline]
pub fn sin_cos_array<const N: usize>(x: [f64; N]) -> ([f64; N], [f64; N]) {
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

/// The kernel's width: the `f64` lanes of the widest vector register the target has (AVX's
/// four, else SSE2's two).
const LANES: usize = if cfg!(target_feature = "avx") { 4 } else { 2 };

/// The kernel on [`LANES`] arguments side by side.
#[inline(always)]
fn lanes(x: [f64; LANES]) -> ([f64; LANES], [f64; LANES]) {
    let (mut sin, mut cos) = ([0.0; LANES], [0.0; LANES]);
    for lane in 0..LANES {
        (sin[lane], cos[lane]) = kernel(x[lane]);
    }
    (sin, cos)
}

/// The reduction and the polynomials for `|x| < MEDIUM`, branch-free.
#[inline(always)]
fn kernel(x: f64) -> (f64, f64) {
    let shifted = mul_add(x, core::f64::consts::FRAC_2_PI, TO_INTEGER);
    let quadrant = shifted.to_bits();
    let n = shifted - TO_INTEGER;
    // r + tail = x − n π/2: the first difference and both products of 33-bit parts are exact,
    // the rounding of the second difference is recovered exactly (|a| ≥ |b|), the third part is
    // far below it.
    let (a, b) = (mul_add(-n, PIO2_1, x), n * PIO2_2);
    let head = a - b;
    let tail = mul_add(-n, PIO2_3, (a - head) - b);
    let r = head + tail;
    let tail = (head - r) + tail;

    let z = r * r;
    // sin(r + t) ≈ sin r + t; the tail's effect on the cosine, −r t, is below its last bit.
    let sin = r + mul_add(r * z, horner(z, &SIN), tail);
    let cos = mul_add(z * z, horner(z, &COS), mul_add(-0.5, z, 1.0));

    // Quadrant n mod 4: (sin, cos) of x is (s, c), (c, −s), (−s, −c), (−c, s). An odd n swaps
    // the two (through their difference in bits, masked), then bit 1 of n and of n + 1 give the
    // signs.
    let odd = 0u64.wrapping_sub(quadrant & 1);
    let (s, c) = (sin.to_bits(), cos.to_bits());
    let swap = (s ^ c) & odd;
    let sin_sign = (quadrant & 2) << 62;
    let cos_sign = (quadrant.wrapping_add(1) & 2) << 62;
    (f64::from_bits(s ^ swap ^ sin_sign), f64::from_bits(c ^ swap ^ cos_sign))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Distance in units in the last place (counting across zero).
    fn ulps(a: f64, b: f64) -> u64 {
        let key = |v: f64| {
            let bits = v.to_bits() as i64;
            if bits < 0 { i64::MIN.wrapping_sub(bits) } else { bits }
        };
        key(a).abs_diff(key(b))
    }

    fn check(x: f64, worst: &mut (u64, f64)) {
        let (s, c) = sin_cos(x);
        let (ls, lc) = libm::sincos(x);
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
            check(-1000.0 + 2000.0 * (i as f64) / 400_000.0, &mut worst);
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            check((state >> 11) as f64 / (1u64 << 53) as f64 * 2000.0 - 1000.0, &mut worst);
        }
        // Multiples of π/4 and their neighbours: the quadrant edges.
        for k in -1300..=1300 {
            let x = k as f64 * core::f64::consts::FRAC_PI_4;
            for nudge in [-2, -1, 0, 1, 2] {
                check(f64::from_bits((x.to_bits() as i64 + nudge) as u64), &mut worst);
            }
        }
        println!("worst error against libm: {} ulp at x = {}", worst.0, worst.1);
        assert!(worst.0 <= 1, "{} ulp at x = {}", worst.0, worst.1);
    }

    #[test]
    fn the_array_form_agrees_with_the_scalar_one() {
        let x = [0.0, -0.0, 1e-300, 0.3, -2.5, 700.0, 1e7, f64::NAN];
        let (s, c) = sin_cos_array(x);
        for i in 0..x.len() {
            let (si, ci) = sin_cos(x[i]);
            assert!(s[i].to_bits() == si.to_bits() || (s[i].is_nan() && si.is_nan()), "sin {}", x[i]);
            assert!(c[i].to_bits() == ci.to_bits() || (c[i].is_nan() && ci.is_nan()), "cos {}", x[i]);
        }
        // An odd count: the last entry fills a pair of its own.
        let fast = [0.1, -0.2, 3.0, -1000.0, 1e-3];
        let (s, c) = sin_cos_array(fast);
        for i in 0..fast.len() {
            assert_eq!((s[i], c[i]), sin_cos(fast[i]));
        }
    }

    #[test]
    fn special_values() {
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
        // −0 gives +0, equal to libm's −0 (the reduction's sum drops the sign of zero).
        assert_eq!(sin_cos(-0.0), (0.0, 1.0));
        let (s, c) = sin_cos(f64::NAN);
        assert!(s.is_nan() && c.is_nan());
        let (s, c) = sin_cos(f64::INFINITY);
        assert!(s.is_nan() && c.is_nan());
        // Past the fast range the result is libm's.
        assert_eq!(sin_cos(1e7), libm::sincos(1e7));
        assert_eq!(sin_cos(-1e300), libm::sincos(-1e300));
    }
}
