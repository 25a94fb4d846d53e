//! 3-vectors, 3×3 matrices and poses of ring elements, and the operations the algorithms are
//! written in, for every [`Ring`] ([`Linear`] is implemented for all of them).

use super::Ring;

/// A 3-vector.
pub type Vector<E> = [E; 3];
/// A row-major 3×3 matrix.
pub type Matrix<E> = [[E; 3]; 3];

/// A frame's pose in another frame.
#[derive(Clone, Copy, Debug)]
pub struct Pose<E> {
    /// Row-major rotation: the frame's axes are its columns.
    pub rotation: Matrix<E>,
    /// The frame's origin, m.
    pub origin: Vector<E>,
}

impl<E: Copy> Pose<E> {
    /// The frame's z axis: a joint frame's axis.
    pub fn z(&self) -> Vector<E> {
        [self.rotation[0][2], self.rotation[1][2], self.rotation[2][2]]
    }
}

/// `Mᵀ`.
pub fn transpose<E: Copy>(m: &Matrix<E>) -> Matrix<E> {
    std::array::from_fn(|i| std::array::from_fn(|j| m[j][i]))
}

/// Vector and matrix operations on the elements of a ring.
pub trait Linear: Ring {
    fn vector(&mut self, v: [f64; 3]) -> Vector<Self::E> {
        v.map(|x| self.constant(x))
    }

    fn matrix(&mut self, m: [[f64; 3]; 3]) -> Matrix<Self::E> {
        m.map(|row| self.vector(row))
    }

    fn zero_vector(&mut self) -> Vector<Self::E> {
        self.vector([0.0; 3])
    }

    fn vadd(&mut self, a: Vector<Self::E>, b: Vector<Self::E>) -> Vector<Self::E> {
        std::array::from_fn(|i| self.add(&[a[i], b[i]]))
    }

    fn vsub(&mut self, a: Vector<Self::E>, b: Vector<Self::E>) -> Vector<Self::E> {
        std::array::from_fn(|i| self.sub(a[i], b[i]))
    }

    /// `k v`.
    fn scale(&mut self, k: Self::E, v: Vector<Self::E>) -> Vector<Self::E> {
        v.map(|x| self.mul(&[k, x]))
    }

    fn dot(&mut self, a: Vector<Self::E>, b: Vector<Self::E>) -> Self::E {
        let terms: Vec<Self::E> = (0..3).map(|i| self.mul(&[a[i], b[i]])).collect();
        self.add(&terms)
    }

    fn cross(&mut self, a: Vector<Self::E>, b: Vector<Self::E>) -> Vector<Self::E> {
        std::array::from_fn(|i| {
            let (j, k) = ((i + 1) % 3, (i + 2) % 3);
            let (p, m) = (self.mul(&[a[j], b[k]]), self.mul(&[a[k], b[j]]));
            self.sub(p, m)
        })
    }

    /// `m v`.
    fn apply(&mut self, m: &Matrix<Self::E>, v: Vector<Self::E>) -> Vector<Self::E> {
        std::array::from_fn(|i| self.dot(m[i], v))
    }

    /// `mᵀ v`.
    fn apply_transpose(&mut self, m: &Matrix<Self::E>, v: Vector<Self::E>) -> Vector<Self::E> {
        self.apply(&transpose(m), v)
    }

    /// `a b`.
    fn product(&mut self, a: &Matrix<Self::E>, b: &Matrix<Self::E>) -> Matrix<Self::E> {
        std::array::from_fn(|i| std::array::from_fn(|j| self.dot(a[i], [b[0][j], b[1][j], b[2][j]])))
    }

    /// `Rz` of the angle whose cosine and sine are `(c, s)`.
    fn rot_z(&mut self, (c, s): (Self::E, Self::E)) -> Matrix<Self::E> {
        let (zero, one) = (self.constant(0.0), self.constant(1.0));
        let minus_s = self.neg(s);
        [[c, minus_s, zero], [s, c, zero], [zero, zero, one]]
    }

    /// The identity pose.
    fn identity(&mut self) -> Pose<Self::E> {
        Pose { rotation: self.matrix([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]), origin: self.zero_vector() }
    }

    /// `pose · (rotation, translation)`: a frame given in `pose`'s frame, in the outer one.
    fn compose(&mut self, pose: &Pose<Self::E>, then: &Pose<Self::E>) -> Pose<Self::E> {
        let moved = self.apply(&pose.rotation, then.origin);
        Pose { rotation: self.product(&pose.rotation, &then.rotation), origin: self.vadd(pose.origin, moved) }
    }
}

impl<R: Ring + ?Sized> Linear for R {}
