//! The two-link planar arm by the textbook formula (Spong, Hutchinson & Vidyasagar, §7.4), for
//! chain `chain_n2`: links of length `l`, centres of mass at `lc = l/2`, rod inertias
//! `I = m l² / 12`, plus the chain's armature and friction. Written by hand, not generated.

use crate::chains::{ARMATURE, COULOMB, GRAVITY, VISCOUS, length, mass, rod_inertia};

const L1: f64 = length(0);
const LC1: f64 = L1 / 2.0;
const LC2: f64 = length(1) / 2.0;
const M1: f64 = mass(0);
const M2: f64 = mass(1);
const I1: f64 = rod_inertia(0);
const I2: f64 = rod_inertia(1);

/// `M(q)`, kg·m², armature on the diagonal.
#[inline]
pub fn mass_matrix(q: &[f64; 2]) -> [[f64; 2]; 2] {
    let c2 = q[1].cos();
    let m11 = M1 * LC1 * LC1 + M2 * (L1 * L1 + LC2 * LC2 + 2.0 * L1 * LC2 * c2) + I1 + I2 + ARMATURE;
    let m12 = M2 * (LC2 * LC2 + L1 * LC2 * c2) + I2;
    let m22 = M2 * LC2 * LC2 + I2 + ARMATURE;
    [[m11, m12], [m12, m22]]
}

/// `C(q, q̇) q̇`, N·m: with `h = −m₂ l₁ lc₂ sin q₂`, `[h (2 q̇₁ q̇₂ + q̇₂²), −h q̇₁²]`.
#[inline]
pub fn coriolis(q: &[f64; 2], qd: &[f64; 2]) -> [f64; 2] {
    let h = -M2 * L1 * LC2 * q[1].sin();
    [h * (2.0 * qd[0] * qd[1] + qd[1] * qd[1]), -h * qd[0] * qd[0]]
}

/// `g(q)`, N·m, gravity along −y.
#[inline]
pub fn gravity(q: &[f64; 2]) -> [f64; 2] {
    let c1 = q[0].cos();
    let c12 = (q[0] + q[1]).cos();
    let g2 = M2 * LC2 * GRAVITY * c12;
    [(M1 * LC1 + M2 * L1) * GRAVITY * c1 + g2, g2]
}

/// `τ = M q̈ + C q̇ + g + friction`, N·m; one sine and cosine per angle, shared.
#[inline]
pub fn inverse_dynamics(q: &[f64; 2], qd: &[f64; 2], qdd: &[f64; 2]) -> [f64; 2] {
    let (s2, c2) = q[1].sin_cos();
    let (s1, c1) = q[0].sin_cos();
    let c12 = c1 * c2 - s1 * s2;
    let m11 = M1 * LC1 * LC1 + M2 * (L1 * L1 + LC2 * LC2 + 2.0 * L1 * LC2 * c2) + I1 + I2 + ARMATURE;
    let m12 = M2 * (LC2 * LC2 + L1 * LC2 * c2) + I2;
    let m22 = M2 * LC2 * LC2 + I2 + ARMATURE;
    let h = -M2 * L1 * LC2 * s2;
    let g2 = M2 * LC2 * GRAVITY * c12;
    let g1 = (M1 * LC1 + M2 * L1) * GRAVITY * c1 + g2;
    let friction = |v: f64| VISCOUS * v + COULOMB * sign(v);
    [
        m11 * qdd[0] + m12 * qdd[1] + h * (2.0 * qd[0] * qd[1] + qd[1] * qd[1]) + g1 + friction(qd[0]),
        m12 * qdd[0] + m22 * qdd[1] - h * qd[0] * qd[0] + g2 + friction(qd[1]),
    ]
}

/// `sign(v)` with `sign(0) = 0`.
#[inline]
fn sign(v: f64) -> f64 {
    if v > 0.0 {
        1.0
    } else if v < 0.0 {
        -1.0
    } else {
        0.0
    }
}
