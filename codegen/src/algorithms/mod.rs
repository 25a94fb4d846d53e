//! The algorithms, each written once over any [`crate::algebra::Ring`] and reading only the
//! model ([`crate::model`]): forward kinematics and Jacobians, the Lagrange derivation, the
//! composite-rigid-body algorithm, recursive Newton–Euler, gravity by composite moments, the
//! energies, and the `LDLᵀ` solve of forward dynamics.

pub mod crba;
pub mod energy;
pub mod gravity;
pub mod kinematics;
pub mod lagrange;
pub mod ldlt;
pub mod newton_euler;

#[cfg(test)]
pub(crate) mod fixtures;

use crate::algebra::Ring;

/// `m` with each joint's armature (its reflected rotor inertia, kg·m², kg for a prismatic joint;
/// constants, or parameters) on its diagonal: what every form of the mass matrix adds to the
/// bodies' own.
pub fn add_armature<R: Ring>(r: &mut R, m: &mut [Vec<R::E>], armature: &[R::E]) {
    for (k, &armature) in armature.iter().enumerate() {
        m[k][k] = r.add(&[m[k][k], armature]);
    }
}
