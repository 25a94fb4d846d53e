//! The base parameters: the fewest combinations of the standard parameters
//! ([`crate::model::parameters`]) that the dynamics depend on, and so the most that measured
//! motion and torques can identify.
//!
//! Found numerically, at generation time: the regressor `Y(q, q̇, q̈)` (the generated
//! `regressor`, evaluated by [`Function::eval`]) stacked at [`STATES`] states drawn by a fixed
//! generator, its columns taken in `π`'s order and each kept if it is not, to a relative
//! [`TOLERANCE`], a combination of the columns kept before it (Gram–Schmidt, twice over, on
//! the stacked columns: a rank-revealing QR whose pivots are `π`'s order). A column that is such
//! a combination, `y_j = Σ k_i y_i`, is grouped into them: the base parameter of kept column `i`
//! is `π_i + Σ_j k_ij π_j`. Taking the columns from the base outwards and, in each body, the
//! inertia before the first moments before the mass groups them as the textbooks do (Khalil and
//! Dombre 2002, §9.4; Gautier and Khalil 1990): a body's mass goes into the inertia and first
//! moments of the bodies before it (`ZZ1 + IA1 + l₁² M2`), not the other way round.

use super::{Function, Inputs};
use crate::algebra::graph::Arg;
use crate::catalogue::model::Model;
use crate::model::parameters;

/// The states the regressor is stacked at.
pub const STATES: usize = 2 * parameters::PER_JOINT + 8;

/// A column whose part outside the span of the columns before it is below this fraction of its
/// length is a combination of them (and one of length below it times the longest column's is
/// zero).
pub const TOLERANCE: f64 = 1e-8;

/// Significant digits a grouping coefficient is rounded to: the least squares that find it are
/// good to about 1e-14, and `0.0169` reads better than `0.016900000000000002`.
const DIGITS: usize = 12;

/// The base parameters as combinations of the standard ones.
#[derive(Clone, Debug, PartialEq)]
pub struct BaseParameters {
    /// Each base parameter's standard parameters with their coefficients: the kept one first,
    /// with 1, then those grouped into it in `π`'s order.
    pub groups: Vec<Vec<(usize, f64)>>,
}

impl BaseParameters {
    /// The analysis of `model`'s regressor.
    pub fn analyse(model: &Model) -> BaseParameters {
        BaseParameters::group(model.stacked_regressor())
    }

    /// The grouping of the parameters whose regressor's columns, stacked, are `columns`, in the
    /// order they are taken ([the module](self)), each coefficient to [`DIGITS`] significant
    /// digits.
    pub fn group(columns: &[Vec<f64>]) -> BaseParameters {
        BaseParameters::group_to(columns, rounded)
    }

    /// [`BaseParameters::group`], each coefficient as `round` leaves it.
    fn group_to(columns: &[Vec<f64>], round: fn(f64) -> f64) -> BaseParameters {
        let longest = columns.iter().map(|c| norm(c)).fold(0.0, f64::max);
        // Orthonormal basis of the kept columns, and R: each kept column in that basis.
        let (mut basis, mut kept, mut r): (Vec<Vec<f64>>, Vec<usize>, Vec<Vec<f64>>) =
            (Vec::new(), Vec::new(), Vec::new());
        let mut grouped: Vec<(usize, Vec<f64>)> = Vec::new();
        for (j, column) in columns.iter().enumerate() {
            let length = norm(column);
            if length <= TOLERANCE * longest {
                continue;
            }
            let (residual, coordinates) = project_out(&basis, column);
            let left = norm(&residual);
            if left > TOLERANCE * length {
                basis.push(residual.iter().map(|x| x / left).collect());
                let mut in_basis = coordinates;
                in_basis.push(left);
                r.push(in_basis);
                kept.push(j);
            } else {
                grouped.push((j, solve_upper(&r, &coordinates)));
            }
        }
        let mut groups: Vec<Vec<(usize, f64)>> = kept.iter().map(|&i| vec![(i, 1.0)]).collect();
        for (j, k) in grouped {
            let size = norm(&columns[j]);
            for (i, &coefficient) in k.iter().enumerate() {
                // A share of the column below the tolerance is rounding, not a grouping.
                if coefficient.abs() * norm(&columns[kept[i]]) > TOLERANCE * size {
                    groups[i].push((j, round(coefficient)));
                }
            }
        }
        for group in &mut groups {
            group[1..].sort_by_key(|&(j, _)| j);
        }
        BaseParameters { groups }
    }

    /// The number of base parameters.
    pub fn count(&self) -> usize {
        self.groups.len()
    }

    /// The standard parameter each base parameter keeps (its column of the regressor).
    pub fn kept(&self) -> impl Iterator<Item = usize> + '_ {
        self.groups.iter().map(|group| group[0].0)
    }

    /// `K`: row `b` the coefficients of base parameter `b` on each of `standard` parameters.
    pub fn matrix(&self, standard: usize) -> nalgebra::DMatrix<f64> {
        let mut k = nalgebra::DMatrix::zeros(self.count(), standard);
        for (b, group) in self.groups.iter().enumerate() {
            for &(j, coefficient) in group {
                k[(b, j)] = coefficient;
            }
        }
        k
    }

    /// The base parameters' values for the standard parameters `pi`.
    pub fn values(&self, pi: &[f64]) -> Vec<f64> {
        self.groups.iter().map(|group| group.iter().map(|&(j, k)| k * pi[j]).sum()).collect()
    }

    /// Base parameter `b` written out: `ZZ1 + IA1 + 0.0169 M2`.
    pub fn formula(&self, b: usize) -> String {
        self.formula_named(b, parameters::name)
    }

    /// [`BaseParameters::formula`], parameter `j` named `name(j)`.
    pub fn formula_named(&self, b: usize, name: impl Fn(usize) -> String) -> String {
        let mut text = String::new();
        for &(j, k) in &self.groups[b] {
            let name = name(j);
            let term = match (text.is_empty(), k) {
                (true, _) => name,
                (false, 1.0) => format!(" + {name}"),
                (false, -1.0) => format!(" − {name}"),
                (false, k) if k < 0.0 => format!(" − {} {name}", -k),
                (false, k) => format!(" + {k} {name}"),
            };
            text.push_str(&term);
        }
        text
    }
}

/// The described bodies' standard parameters regrouped (Khalil and Dombre 2002, §9.4; Khalil and
/// Kleinfinger 1987): each base parameter of the bodies' ten numbers (armature and friction left
/// out) in the slot of the parameter it keeps, every other body parameter zero, the armature and
/// friction as described. The torques `τ(q, q̇, q̈)` of these bodies are those of the described
/// ones (their difference is a combination of the regressor's columns that is zero), and so are
/// `M`, `C` and everything else the torques' projections on the joints give; the joint wrenches
/// and the potential energy are not. A revolute joint's body keeps no mass, no first moment
/// along its axis and no `YY`: its `M`, `MZ` and `YY` are grouped into the bodies before it,
/// and the recursions that move it skip their products.
///
/// The grouping is numerical, its coefficients good to about 1e-14, so it is checked: `None`
/// unless `Y (π − π_regrouped)` is below [`REGROUPED_TOLERANCE`] times `Y π` at the analysis's
/// states, in which case the dynamics move the described bodies.
pub fn regrouped(model: &Model) -> Option<Vec<f64>> {
    let body = |j: usize| j % parameters::PER_JOINT < parameters::at::ARMATURE;
    let mut columns = model.stacked_regressor().to_vec();
    for (j, column) in columns.iter_mut().enumerate() {
        if !body(j) {
            column.fill(0.0);
        }
    }
    let pi = parameters::standard(&model.frames);
    let groups = BaseParameters::group_to(&columns, |x| x).groups;
    let mut regrouped: Vec<f64> = pi.iter().enumerate().map(|(j, &x)| if body(j) { 0.0 } else { x }).collect();
    for group in &groups {
        regrouped[group[0].0] = group.iter().map(|&(j, k)| k * pi[j]).sum();
    }
    same_torques(&columns, &pi, &regrouped).then_some(regrouped)
}

/// Whether the parameters `a` and `b` give the same torques at the states the regressor's
/// `columns` are stacked at: `Y b` within [`REGROUPED_TOLERANCE`] of the largest entry of `Y a`.
fn same_torques(columns: &[Vec<f64>], a: &[f64], b: &[f64]) -> bool {
    let rows = columns.first().map_or(0, Vec::len);
    let torques = |p: &[f64]| -> Vec<f64> {
        (0..rows).map(|i| columns.iter().zip(p).map(|(column, x)| column[i] * x).sum()).collect()
    };
    let (first, second) = (torques(a), torques(b));
    let scale = first.iter().fold(0.0, |m: f64, x| m.max(x.abs()));
    let worst = first.iter().zip(&second).fold(0.0, |m: f64, (x, y)| m.max((x - y).abs()));
    worst <= REGROUPED_TOLERANCE * scale
}

/// How far the regrouped bodies' torques may be from the described ones', relative to the
/// largest torque at the analysis's states: rounding, not physics.
pub const REGROUPED_TOLERANCE: f64 = 1e-13;

/// The regressor's columns, each its values at [`STATES`] states one after the other.
pub(crate) fn stacked(model: &Model, regressor: &Function) -> Vec<Vec<f64>> {
    let n = model.dof();
    let p = Arg::Parameters.len(n);
    let mut random = SplitMix(0x5eed_ba5e);
    let mut columns = vec![Vec::with_capacity(STATES * n); p];
    let mut values = Vec::new();
    for _ in 0..STATES {
        let mut draw = |scale: f64| -> Vec<f64> { (0..n).map(|_| scale * (2.0 * random.unit() - 1.0)).collect() };
        let (q, qd, qdd) = (draw(std::f64::consts::PI), draw(2.0), draw(4.0));
        let y = regressor.eval_in(Inputs(&[(Arg::Q, &q), (Arg::Qd, &qd), (Arg::Qdd, &qdd)]), &mut values);
        for row in y.chunks(p) {
            for (column, &entry) in columns.iter_mut().zip(row) {
                column.push(entry);
            }
        }
    }
    columns
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// `v` less its projection on the orthonormal `basis`, and its coordinates there (classical
/// Gram–Schmidt, run twice: what the first leaves of the basis's directions, the second takes).
fn project_out(basis: &[Vec<f64>], v: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let mut residual = v.to_vec();
    let mut coordinates = vec![0.0; basis.len()];
    for _ in 0..2 {
        for (e, c) in basis.iter().zip(&mut coordinates) {
            let along: f64 = e.iter().zip(&residual).map(|(a, b)| a * b).sum();
            *c += along;
            for (x, a) in residual.iter_mut().zip(e) {
                *x -= along * a;
            }
        }
    }
    (residual, coordinates)
}

/// `k` with `R k = c`, `R` upper-triangular given by its columns (`r[i]` is column `i`, `i + 1`
/// long).
fn solve_upper(r: &[Vec<f64>], c: &[f64]) -> Vec<f64> {
    let mut k = c.to_vec();
    for i in (0..k.len()).rev() {
        k[i] /= r[i][i];
        let ki = k[i];
        for (l, kl) in k.iter_mut().enumerate().take(i) {
            *kl -= r[i][l] * ki;
        }
    }
    k
}

/// `x` to [`DIGITS`] significant digits.
fn rounded(x: f64) -> f64 {
    format!("{x:.*e}", DIGITS - 1).parse().unwrap_or(x)
}

/// Steele, Lea and Flood's SplitMix64: a fixed, portable stream of numbers, so that the same
/// chain gives the same analysis everywhere.
pub(crate) struct SplitMix(pub(crate) u64);

impl SplitMix {
    /// A number in `[0, 1)`.
    pub(crate) fn unit(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Three parameters whose third column is the sum of the other two: moving the third into
    /// them keeps the torques, and a change anywhere else does not, down to the tolerance.
    #[test]
    fn the_check_tells_a_regrouping_from_other_parameters() {
        let columns = vec![vec![1.0, 0.0, 2.0], vec![0.0, 1.0, -1.0], vec![1.0, 1.0, 1.0]];
        let described = [1.0, 2.0, 3.0];
        assert!(same_torques(&columns, &described, &[4.0, 5.0, 0.0]));
        assert!(!same_torques(&columns, &described, &[4.0, 5.0 + 1e-9, 0.0]));
        assert!(!same_torques(&columns, &described, &[1.0, 2.0, 0.0]));
    }
}
