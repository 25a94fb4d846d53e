//! Small dense matrices as fixed-size arrays, row-major: what [`crate::linearise`] and
//! [`crate::lqr`] compute with, without allocating.

use crate::integrate::Scalar;

/// The `S × S` identity.
pub(crate) fn identity<const S: usize, T: Scalar>() -> [[T; S]; S] {
    core::array::from_fn(|i| core::array::from_fn(|j| T::from_f64(if i == j { 1.0 } else { 0.0 })))
}

/// `x + y`.
pub(crate) fn add<const R: usize, const C: usize, T: Scalar>(x: &[[T; C]; R], y: &[[T; C]; R]) -> [[T; C]; R] {
    core::array::from_fn(|i| core::array::from_fn(|j| x[i][j] + y[i][j]))
}

/// `x − y`.
pub(crate) fn sub<const R: usize, const C: usize, T: Scalar>(x: &[[T; C]; R], y: &[[T; C]; R]) -> [[T; C]; R] {
    core::array::from_fn(|i| core::array::from_fn(|j| x[i][j] - y[i][j]))
}

/// `x y` for `x` of `R × K` and `y` of `K × C`.
pub(crate) fn multiply<const R: usize, const K: usize, const C: usize, T: Scalar>(
    x: &[[T; K]; R],
    y: &[[T; C]; K],
) -> [[T; C]; R] {
    core::array::from_fn(|i| core::array::from_fn(|j| (0..K).fold(T::from_f64(0.0), |sum, k| sum + x[i][k] * y[k][j])))
}

/// `xᵀ`.
pub(crate) fn transpose<const R: usize, const C: usize, T: Scalar>(x: &[[T; C]; R]) -> [[T; R]; C] {
    core::array::from_fn(|i| core::array::from_fn(|j| x[j][i]))
}

/// The largest absolute entry, `‖x‖max`.
pub(crate) fn largest<const R: usize, const C: usize, T: Scalar>(x: &[[T; C]; R]) -> T {
    let zero = T::from_f64(0.0);
    x.iter().flatten().fold(zero, |worst, &v| {
        let v = if v < zero { -v } else { v };
        if v > worst { v } else { worst }
    })
}

/// `x⁻¹` by Gauss–Jordan elimination with partial pivoting, or `None` when a pivot is zero or
/// smaller than `2⁻⁵²` of the largest entry of its column's candidates and the matrix's scale
/// (singular to working precision), or not finite.
pub(crate) fn inverse<const S: usize, T: Scalar>(x: &[[T; S]; S]) -> Option<[[T; S]; S]> {
    let zero = T::from_f64(0.0);
    let abs = |v: T| if v < zero { -v } else { v };
    let scale = largest(x);
    let tiny = scale * T::from_f64(f64::EPSILON);
    let (mut left, mut right) = (*x, identity::<S, T>());
    for column in 0..S {
        let pivot_row = (column..S)
            .fold(column, |best, row| if abs(left[row][column]) > abs(left[best][column]) { row } else { best });
        let pivot = left[pivot_row][column];
        // A NaN pivot fails the comparison too.
        let usable = abs(pivot) > tiny;
        if !usable {
            return None;
        }
        left.swap(column, pivot_row);
        right.swap(column, pivot_row);
        let reciprocal = T::from_f64(1.0) / pivot;
        let (pivot_left, pivot_right) = (left[column].map(|v| v * reciprocal), right[column].map(|v| v * reciprocal));
        (left[column], right[column]) = (pivot_left, pivot_right);
        for row in (0..S).filter(|&row| row != column) {
            let factor = left[row][column];
            for (value, p) in left[row].iter_mut().zip(pivot_left) {
                *value = *value - factor * p;
            }
            for (value, p) in right[row].iter_mut().zip(pivot_right) {
                *value = *value - factor * p;
            }
        }
    }
    Some(right)
}
