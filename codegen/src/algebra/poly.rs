//! The canonical form: trigonometric polynomials in the joint angles whose coefficients are
//! polynomials in the other variables (prismatic positions, velocities, accelerations).
//!
//! Every expression of a chain's kinematics and dynamics lives in the ring spanned by
//! `m(x) · cos(k·θ)` and `m(x) · sin(k·θ)`, where `m` is a monomial in the polynomial variables
//! and `k` an integer frequency vector over the angles. Writing an expression as a sum over that
//! basis, with `k` normalised so its first non-zero entry is positive, is unique: two
//! expressions are equal as functions exactly when their terms are equal. So `sin²θ + cos²θ`
//! is the constant 1, `cos θ₁ cos(θ₁+θ₂) + sin θ₁ sin(θ₁+θ₂)` is `cos θ₂`, and a mass matrix
//! comes out in the compact closed form a textbook prints, with no identity search.
//!
//! Products use the product-to-sum identities; derivatives act on each term. Coefficients are
//! `f64`: the structural constants (½, 2, frequencies) are exact in binary, and a sum that
//! cancels to within rounding of its operands is dropped as the zero it is.

use std::collections::BTreeMap;
use std::collections::btree_map::Entry;

/// A polynomial variable, by index into the caller's table.
pub type Var = u16;

/// A product of polynomial variables: `(var, exponent)` sorted by variable, exponents ≥ 1.
#[derive(Clone, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Monomial(Vec<(Var, u32)>);

impl Monomial {
    /// The empty product, 1.
    pub fn one() -> Monomial {
        Monomial(Vec::new())
    }

    pub fn var(var: Var) -> Monomial {
        Monomial(vec![(var, 1)])
    }

    /// `(var, exponent)` pairs, sorted by variable.
    pub fn factors(&self) -> &[(Var, u32)] {
        &self.0
    }

    pub fn is_one(&self) -> bool {
        self.0.is_empty()
    }

    fn mul(&self, other: &Monomial) -> Monomial {
        let mut factors = self.0.clone();
        for &(var, exp) in &other.0 {
            match factors.binary_search_by_key(&var, |&(v, _)| v) {
                Ok(at) => factors[at].1 += exp,
                Err(at) => factors.insert(at, (var, exp)),
            }
        }
        Monomial(factors)
    }

    /// `∂/∂var` as `(exponent, monomial with it lowered)`, or `None` when `var` is absent.
    fn derivative(&self, var: Var) -> Option<(u32, Monomial)> {
        let at = self.0.iter().position(|&(v, _)| v == var)?;
        let exp = self.0[at].1;
        let mut factors = self.0.clone();
        if exp == 1 {
            factors.remove(at);
        } else {
            factors[at].1 -= 1;
        }
        Some((exp, Monomial(factors)))
    }

    fn eval(&self, vars: &[f64]) -> f64 {
        self.0.iter().map(|&(v, e)| vars[usize::from(v)].powi(e as i32)).product()
    }
}

/// Which of the pair a harmonic is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Wave {
    Cos,
    Sin,
}

/// `cos(k·θ)` or `sin(k·θ)` with `k` normalised: its first non-zero entry is positive, and the
/// zero frequency only as `cos`, the constant 1.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Harmonic {
    pub wave: Wave,
    pub freq: Vec<i32>,
}

impl Harmonic {
    /// The constant 1 over `angles` angles.
    pub fn one(angles: usize) -> Harmonic {
        Harmonic { wave: Wave::Cos, freq: vec![0; angles] }
    }

    pub fn is_one(&self) -> bool {
        self.freq.iter().all(|&k| k == 0)
    }

    /// Brings `(wave, freq)` to normal form; the returned sign multiplies the coefficient
    /// (0 for `sin 0`).
    fn normalised(wave: Wave, mut freq: Vec<i32>) -> (f64, Harmonic) {
        match freq.iter().find(|&&k| k != 0) {
            None => {
                let sign = if wave == Wave::Cos { 1.0 } else { 0.0 };
                (sign, Harmonic { wave: Wave::Cos, freq })
            }
            Some(&first) if first < 0 => {
                freq.iter_mut().for_each(|k| *k = -*k);
                let sign = if wave == Wave::Cos { 1.0 } else { -1.0 };
                (sign, Harmonic { wave, freq })
            }
            Some(_) => (1.0, Harmonic { wave, freq }),
        }
    }

    /// The product as a sum of two harmonics, `(coefficient, harmonic)` each.
    fn mul(&self, other: &Harmonic) -> [(f64, Harmonic); 2] {
        let sum: Vec<i32> = self.freq.iter().zip(&other.freq).map(|(a, b)| a + b).collect();
        let diff: Vec<i32> = self.freq.iter().zip(&other.freq).map(|(a, b)| a - b).collect();
        // cos a cos b = ½ cos(a−b) + ½ cos(a+b)     sin a sin b = ½ cos(a−b) − ½ cos(a+b)
        // sin a cos b = ½ sin(a+b) + ½ sin(a−b)     cos a sin b = ½ sin(a+b) − ½ sin(a−b)
        let (wave, diff_sign, sum_sign) = match (self.wave, other.wave) {
            (Wave::Cos, Wave::Cos) => (Wave::Cos, 0.5, 0.5),
            (Wave::Sin, Wave::Sin) => (Wave::Cos, 0.5, -0.5),
            (Wave::Sin, Wave::Cos) => (Wave::Sin, 0.5, 0.5),
            (Wave::Cos, Wave::Sin) => (Wave::Sin, -0.5, 0.5),
        };
        let (ds, d) = Harmonic::normalised(wave, diff);
        let (ss, s) = Harmonic::normalised(wave, sum);
        [(diff_sign * ds, d), (sum_sign * ss, s)]
    }

    fn eval(&self, angles: &[f64]) -> f64 {
        let phase: f64 = self.freq.iter().zip(angles).map(|(&k, &a)| f64::from(k) * a).sum();
        match self.wave {
            Wave::Cos => phase.cos(),
            Wave::Sin => phase.sin(),
        }
    }
}

/// One basis element: a harmonic times a monomial.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Basis {
    pub harmonic: Harmonic,
    pub monomial: Monomial,
}

/// A trigonometric polynomial in canonical form: a sum of coefficient × [`Basis`], no zero
/// coefficients, ordered (so iteration, and everything emitted from it, is deterministic).
#[derive(Clone, Debug, PartialEq)]
pub struct TrigPoly {
    angles: usize,
    terms: BTreeMap<Basis, f64>,
}

impl TrigPoly {
    pub fn zero(angles: usize) -> TrigPoly {
        TrigPoly { angles, terms: BTreeMap::new() }
    }

    pub fn constant(angles: usize, value: f64) -> TrigPoly {
        TrigPoly::term(value, Harmonic::one(angles), Monomial::one())
    }

    /// `cos θᵢ` or `sin θᵢ`.
    pub fn angle(angles: usize, wave: Wave, angle: usize) -> TrigPoly {
        let mut freq = vec![0; angles];
        freq[angle] = 1;
        TrigPoly::term(1.0, Harmonic { wave, freq }, Monomial::one())
    }

    /// The polynomial variable `var`.
    pub fn var(angles: usize, var: Var) -> TrigPoly {
        TrigPoly::term(1.0, Harmonic::one(angles), Monomial::var(var))
    }

    fn term(coefficient: f64, harmonic: Harmonic, monomial: Monomial) -> TrigPoly {
        let mut poly = TrigPoly::zero(harmonic.freq.len());
        poly.accumulate(Basis { harmonic, monomial }, coefficient);
        poly
    }

    /// How many angles the frequency vectors run over.
    pub fn angles(&self) -> usize {
        self.angles
    }

    pub fn is_zero(&self) -> bool {
        self.terms.is_empty()
    }

    /// The terms, `(basis, coefficient)`, in canonical order.
    pub fn terms(&self) -> impl Iterator<Item = (&Basis, f64)> {
        self.terms.iter().map(|(basis, &c)| (basis, c))
    }

    /// Adds `coefficient × basis`, dropping the term when it cancels to within rounding.
    fn accumulate(&mut self, basis: Basis, coefficient: f64) {
        if coefficient == 0.0 {
            return;
        }
        match self.terms.entry(basis) {
            Entry::Vacant(slot) => {
                slot.insert(coefficient);
            }
            Entry::Occupied(mut slot) => {
                let before = *slot.get();
                let after = before + coefficient;
                let scale = before.abs().max(coefficient.abs());
                if after.abs() <= 8.0 * f64::EPSILON * scale {
                    slot.remove();
                } else {
                    *slot.get_mut() = after;
                }
            }
        }
    }

    pub fn add(&self, other: &TrigPoly) -> TrigPoly {
        let mut sum = self.clone();
        sum.add_assign_scaled(other, 1.0);
        sum
    }

    pub fn sub(&self, other: &TrigPoly) -> TrigPoly {
        let mut difference = self.clone();
        difference.add_assign_scaled(other, -1.0);
        difference
    }

    /// `self += factor × other`.
    pub fn add_assign_scaled(&mut self, other: &TrigPoly, factor: f64) {
        for (basis, &c) in &other.terms {
            self.accumulate(basis.clone(), factor * c);
        }
    }

    pub fn scale(&self, factor: f64) -> TrigPoly {
        let mut scaled = TrigPoly::zero(self.angles);
        scaled.add_assign_scaled(self, factor);
        scaled
    }

    pub fn mul(&self, other: &TrigPoly) -> TrigPoly {
        let mut product = TrigPoly::zero(self.angles);
        for (a, &ca) in &self.terms {
            for (b, &cb) in &other.terms {
                let monomial = a.monomial.mul(&b.monomial);
                let coefficient = ca * cb;
                if a.harmonic.is_one() || b.harmonic.is_one() {
                    let harmonic = if a.harmonic.is_one() { &b.harmonic } else { &a.harmonic };
                    product.accumulate(Basis { harmonic: harmonic.clone(), monomial }, coefficient);
                    continue;
                }
                for (sign, harmonic) in a.harmonic.mul(&b.harmonic) {
                    let basis = Basis { harmonic, monomial: monomial.clone() };
                    product.accumulate(basis, sign * coefficient);
                }
            }
        }
        product
    }

    /// `∂/∂θᵢ`.
    pub fn d_angle(&self, angle: usize) -> TrigPoly {
        let mut derivative = TrigPoly::zero(self.angles);
        for (basis, &c) in &self.terms {
            let k = f64::from(basis.harmonic.freq[angle]);
            if k == 0.0 {
                continue;
            }
            // d/dθ cos(k·θ) = −kᵢ sin(k·θ);  d/dθ sin(k·θ) = kᵢ cos(k·θ)
            let (wave, sign) = match basis.harmonic.wave {
                Wave::Cos => (Wave::Sin, -1.0),
                Wave::Sin => (Wave::Cos, 1.0),
            };
            let harmonic = Harmonic { wave, freq: basis.harmonic.freq.clone() };
            derivative.accumulate(Basis { harmonic, monomial: basis.monomial.clone() }, sign * k * c);
        }
        derivative
    }

    /// `∂/∂var`.
    pub fn d_var(&self, var: Var) -> TrigPoly {
        let mut derivative = TrigPoly::zero(self.angles);
        for (basis, &c) in &self.terms {
            if let Some((exp, monomial)) = basis.monomial.derivative(var) {
                let harmonic = basis.harmonic.clone();
                derivative.accumulate(Basis { harmonic, monomial }, f64::from(exp) * c);
            }
        }
        derivative
    }

    /// Whether any term depends on angle `angle`.
    pub fn depends_on_angle(&self, angle: usize) -> bool {
        self.terms.keys().any(|basis| basis.harmonic.freq[angle] != 0)
    }

    /// The value at `angles` (rad) and `vars`.
    pub fn eval(&self, angles: &[f64], vars: &[f64]) -> f64 {
        self.terms.iter().map(|(basis, &c)| c * basis.harmonic.eval(angles) * basis.monomial.eval(vars)).sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cos(i: usize) -> TrigPoly {
        TrigPoly::angle(2, Wave::Cos, i)
    }

    fn sin(i: usize) -> TrigPoly {
        TrigPoly::angle(2, Wave::Sin, i)
    }

    #[test]
    fn pythagoras_is_one() {
        let one = sin(0).mul(&sin(0)).add(&cos(0).mul(&cos(0)));
        assert_eq!(one, TrigPoly::constant(2, 1.0));
    }

    #[test]
    fn angle_sums_cancel_to_the_relative_angle() {
        // cos θ₁ cos(θ₁+θ₂) + sin θ₁ sin(θ₁+θ₂) = cos θ₂
        let c12 = cos(0).mul(&cos(1)).sub(&sin(0).mul(&sin(1)));
        let s12 = sin(0).mul(&cos(1)).add(&cos(0).mul(&sin(1)));
        let relative = cos(0).mul(&c12).add(&sin(0).mul(&s12));
        assert_eq!(relative, cos(1));
    }

    #[test]
    fn derivatives_follow_the_chain_rule() {
        let x = TrigPoly::var(2, 0);
        let f = x.mul(&x).mul(&sin(0).mul(&cos(1)));
        let (a, b, v): (f64, f64, f64) = (0.3, -1.1, 0.7);
        let df_da = v * v * a.cos() * b.cos();
        let df_dv = 2.0 * v * a.sin() * b.cos();
        approx::assert_relative_eq!(f.d_angle(0).eval(&[a, b], &[v]), df_da, epsilon = 1e-15);
        approx::assert_relative_eq!(f.d_var(0).eval(&[a, b], &[v]), df_dv, epsilon = 1e-15);
    }

    #[test]
    fn constants_are_recognised() {
        let constant = TrigPoly::constant(2, 2.5);
        assert_eq!(constant.terms().count(), 1);
        assert_eq!(constant.eval(&[0.3, -0.4], &[]), 2.5);
        assert!(TrigPoly::constant(2, 0.0).is_zero());
        assert!(cos(0).sub(&cos(0)).is_zero());
    }
}
