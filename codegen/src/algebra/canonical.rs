//! The canonical form of [`super::poly`] as a [`Ring`]: the algorithms run on it derive a planar
//! chain's equations as the closed forms a textbook prints.
//!
//! Joint variable `j` (0-based, row order, fixed rows skipped) appears as the angle `θⱼ` when
//! its joint turns and as the polynomial variable `qⱼ` when it slides (a helical joint does
//! both, so both appear); `q̇ⱼ` and `q̈ⱼ` are
//! polynomial variables too (see [`Symbols`]).

use eomgen_runtime::chain::{Variable, cos_sin_snapped};

use super::Ring;
use super::poly::{TrigPoly, Var, Wave};

/// The three kinds of joint quantity: a ring's inputs and a polynomial variable's meaning.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quantity {
    Position,
    Velocity,
    Acceleration,
}

/// Where each joint's position, velocity and acceleration live in a [`TrigPoly`].
///
/// Angles are indexed by joint (an angle of a prismatic joint never occurs); variables are
/// `q` (prismatic and helical positions) at `j`, `q̇` at `dof + j`, `q̈` at `2 dof + j`.
#[derive(Clone, Debug, PartialEq)]
pub struct Symbols {
    /// What each joint variable is, in `q` order.
    pub variables: Vec<Variable>,
}

impl Symbols {
    pub fn dof(&self) -> usize {
        self.variables.len()
    }

    /// The variable of joint `joint`'s `quantity`.
    pub fn var(&self, quantity: Quantity, joint: usize) -> Var {
        let block = match quantity {
            Quantity::Position => 0,
            Quantity::Velocity => 1,
            Quantity::Acceleration => 2,
        };
        Var::try_from(block * self.dof() + joint).expect("chains are bounded far below 2¹⁶ / 3 joints")
    }

    /// What a variable stands for: `(quantity, joint)`.
    pub fn quantity_of(&self, var: Var) -> (Quantity, usize) {
        let (block, joint) = (usize::from(var) / self.dof(), usize::from(var) % self.dof());
        let quantity = match block {
            0 => Quantity::Position,
            1 => Quantity::Velocity,
            _ => Quantity::Acceleration,
        };
        (quantity, joint)
    }

    /// `∂f/∂qⱼ`, through the angle or the variable as the joint's variable says.
    pub fn d_position(&self, f: &TrigPoly, joint: usize) -> TrigPoly {
        match self.variables[joint] {
            Variable::Angle => f.d_angle(joint),
            Variable::Displacement => f.d_var(self.var(Quantity::Position, joint)),
            Variable::Screw { .. } => f.d_angle(joint).add(&f.d_var(self.var(Quantity::Position, joint))),
        }
    }
}

/// A handle to a polynomial of a [`PolyRing`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Poly(u32);

/// Trigonometric polynomials as a [`Ring`]: an arena the handles index.
pub struct PolyRing {
    /// The meaning of the polynomial variables.
    pub symbols: Symbols,
    polys: Vec<TrigPoly>,
}

impl PolyRing {
    pub fn new(symbols: Symbols) -> PolyRing {
        PolyRing { symbols, polys: Vec::new() }
    }

    /// The polynomial `p` stands for.
    pub fn get(&self, p: Poly) -> &TrigPoly {
        &self.polys[p.0 as usize]
    }

    /// A handle to `poly` (derived in another ring, say).
    pub fn insert(&mut self, poly: &TrigPoly) -> Poly {
        self.push(poly.clone())
    }

    /// Handles to the entries of the matrix `m`, row by row.
    pub fn insert_matrix(&mut self, m: &[Vec<TrigPoly>]) -> Vec<Vec<Poly>> {
        m.iter().map(|row| row.iter().map(|poly| self.insert(poly)).collect()).collect()
    }

    /// The polynomials the handles `v` stand for.
    pub fn vector(&self, v: &[Poly]) -> Vec<TrigPoly> {
        v.iter().map(|&p| self.get(p).clone()).collect()
    }

    /// The polynomials the handles of the matrix `m` stand for, row by row.
    pub fn matrix(&self, m: &[Vec<Poly>]) -> Vec<Vec<TrigPoly>> {
        m.iter().map(|row| self.vector(row)).collect()
    }

    fn push(&mut self, poly: TrigPoly) -> Poly {
        let handle = Poly(u32::try_from(self.polys.len()).expect("derivations are bounded by validation"));
        self.polys.push(poly);
        handle
    }

    fn dof(&self) -> usize {
        self.symbols.dof()
    }
}

impl Ring for PolyRing {
    type E = Poly;

    fn constant(&mut self, value: f64) -> Poly {
        let poly = if value == 0.0 { TrigPoly::zero(self.dof()) } else { TrigPoly::constant(self.dof(), value) };
        self.push(poly)
    }

    fn as_constant(&self, e: Poly) -> Option<f64> {
        let poly = self.get(e);
        let mut terms = poly.terms();
        match (terms.next(), terms.next()) {
            (None, _) => Some(0.0),
            (Some((basis, c)), None) if basis.harmonic.is_one() && basis.monomial.is_one() => Some(c),
            _ => None,
        }
    }

    /// Left to right: `((a + b) + c) + …`.
    fn add(&mut self, terms: &[Poly]) -> Poly {
        let mut sum = TrigPoly::zero(self.dof());
        for &t in terms {
            sum.add_assign_scaled(self.get(t), 1.0);
        }
        self.push(sum)
    }

    /// Left to right; a constant factor scales, which is the same product to the bit.
    fn mul(&mut self, factors: &[Poly]) -> Poly {
        let mut product: Option<TrigPoly> = None;
        for &f in factors {
            let next = match (&product, self.as_constant(f)) {
                (None, _) => self.get(f).clone(),
                (Some(p), Some(k)) => p.scale(k),
                (Some(p), None) => p.mul(self.get(f)),
            };
            if next.is_zero() {
                return self.push(next);
            }
            product = Some(next);
        }
        let product = product.unwrap_or_else(|| TrigPoly::constant(self.dof(), 1.0));
        self.push(product)
    }

    fn neg(&mut self, a: Poly) -> Poly {
        let negated = self.get(a).scale(-1.0);
        self.push(negated)
    }

    fn sub(&mut self, a: Poly, b: Poly) -> Poly {
        let difference = self.get(a).sub(self.get(b));
        self.push(difference)
    }

    fn input(&mut self, quantity: Quantity, joint: usize) -> Poly {
        let var = self.symbols.var(quantity, joint);
        let poly = TrigPoly::var(self.dof(), var);
        self.push(poly)
    }

    /// `cos(θ₀ + θⱼ)` and `sin(θ₀ + θⱼ)` by the addition formulas.
    fn joint_cos_sin(&mut self, joint: usize, offset: f64) -> (Poly, Poly) {
        let n = self.dof();
        let (ct, st) = cos_sin_snapped(offset);
        let (cq, sq) = (TrigPoly::angle(n, Wave::Cos, joint), TrigPoly::angle(n, Wave::Sin, joint));
        let (c, s) = (cq.scale(ct).sub(&sq.scale(st)), sq.scale(ct).add(&cq.scale(st)));
        (self.push(c), self.push(s))
    }

    fn d_position(&mut self, outputs: &[Poly], joint: usize) -> Vec<Poly> {
        outputs
            .iter()
            .map(|&y| {
                let derivative = self.symbols.d_position(self.get(y), joint);
                self.push(derivative)
            })
            .collect()
    }

    fn name(&mut self, e: Poly, _: impl FnOnce() -> String) -> Poly {
        e
    }
}

/// `φ = Σⱼ kⱼ θⱼ + offset`, rad: a planar frame's angle when it is linear in the joint angles.
#[derive(Clone, Debug, PartialEq)]
pub struct Phase {
    pub freq: Vec<i32>,
    pub offset: f64,
}

impl Phase {
    /// Reads `φ` off `cos φ = r00`, `sin φ = r10` when both are a single harmonic of one phase.
    ///
    /// With `φ = s k·θ + φ₀` (`k` normalised, `s = ±1`): `r00 = cos φ₀ cos k·θ − s sin φ₀ sin k·θ`
    /// and `r10 = sin φ₀ cos k·θ + s cos φ₀ sin k·θ`.
    pub fn of(r00: &TrigPoly, r10: &TrigPoly) -> Option<Phase> {
        let n = r00.angles();
        let mut freq: Option<Vec<i32>> = None;
        let mut coefficients = [[0.0; 2]; 2]; // [r00, r10] × [cos, sin]
        for (which, poly) in [r00, r10].into_iter().enumerate() {
            for (basis, c) in poly.terms() {
                if !basis.monomial.is_one() {
                    return None;
                }
                let wave = if basis.harmonic.is_one() { Wave::Cos } else { basis.harmonic.wave };
                if !basis.harmonic.is_one() {
                    match &freq {
                        Some(f) if *f != basis.harmonic.freq => return None,
                        _ => freq = Some(basis.harmonic.freq.clone()),
                    }
                }
                coefficients[which][usize::from(wave == Wave::Sin)] = c;
            }
        }
        let [[a, b], [c, d]] = coefficients;
        let Some(freq) = freq else {
            // No angle moves this frame's x axis: a constant direction.
            let unit = (a.hypot(c) - 1.0).abs() < 1e-9 && b == 0.0 && d == 0.0;
            return unit.then(|| Phase { freq: vec![0; n], offset: c.atan2(a) });
        };
        // A constant part of either entry means the harmonic basis split was not one phase.
        let has_constant = [r00, r10].iter().any(|p| p.terms().any(|(basis, _)| basis.harmonic.is_one()));
        let sign = d * a - b * c;
        let consistent = (sign.abs() - 1.0).abs() < 1e-9 && (d - sign * a).abs() < 1e-9 && (b + sign * c).abs() < 1e-9;
        (consistent && !has_constant)
            .then(|| Phase { freq: freq.iter().map(|&k| k * sign.round() as i32).collect(), offset: c.atan2(a) })
    }

    pub fn eval(&self, q: &[f64]) -> f64 {
        self.freq.iter().zip(q).map(|(&k, &a)| f64::from(k) * a).sum::<f64>() + self.offset
    }
}
