//! The energies: kinetic `½ q̇ᵀ M q̇` and potential `V = −Σ mᵢ gᵀ pᵢ`.

use crate::algebra::Ring;
use crate::algebra::canonical::Quantity;
use crate::algebra::vector::{Linear, Pose};
use crate::model::frames::JointFrames;

/// `½ q̇ᵀ M q̇`, each off-diagonal pair once.
pub fn kinetic<R: Ring>(r: &mut R, m: &[Vec<R::E>]) -> R::E {
    let half = r.constant(0.5);
    let mut terms = Vec::new();
    for (i, row) in m.iter().enumerate() {
        let qd_i = r.input(Quantity::Velocity, i);
        terms.push(r.mul(&[half, row[i], qd_i, qd_i]));
        for (j, &m_ij) in row.iter().enumerate().skip(i + 1) {
            let qd_j = r.input(Quantity::Velocity, j);
            terms.push(r.mul(&[m_ij, qd_i, qd_j]));
        }
    }
    r.add(&terms)
}

/// `V = −Σ_b m_b gᵀ p_b` over every body, J: each joint frame's lumped body at its centre of
/// mass `o + R c`, and the base's bodies, which never move.
pub fn potential<R: Ring>(r: &mut R, frames: &JointFrames, joints: &[Pose<R::E>], gravity: [f64; 3]) -> R::E {
    let mut terms = Vec::new();
    if let Some(base) = &frames.base_body {
        let height: f64 = (0..3).map(|k| gravity[k] * base.com[k]).sum();
        terms.push(r.constant(-base.mass * height));
    }
    let g = r.vector(gravity);
    for (frame, pose) in frames.joints.iter().zip(joints) {
        let Some(body) = &frame.body else { continue };
        let c = r.vector(body.com);
        let offset = r.apply(&pose.rotation, c);
        let com = r.vadd(pose.origin, offset);
        let height = r.dot(g, com);
        let minus_m = r.constant(-body.mass);
        terms.push(r.mul(&[minus_m, height]));
    }
    r.add(&terms)
}
