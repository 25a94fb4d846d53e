//! The Lagrange equations of motion: `M(q) = Σ_b m_b J_vbᵀ J_vb + J_ωbᵀ (R_b I_b R_bᵀ) J_ωb` over
//! the bodies (each lumped into the joint frame it rides on), `C` from the Christoffel symbols of
//! any `M`, and `C q̇`.

use super::kinematics::linear_jacobian;
use crate::algebra::Ring;
use crate::algebra::canonical::Quantity;
use crate::algebra::vector::{Linear, Pose, Vector};
use crate::model::frames::JointFrames;

/// `M(q)` from the bodies' Jacobians, armature not included; row-major, both triangles.
pub fn mass_matrix<R: Ring>(r: &mut R, frames: &JointFrames, joints: &[Pose<R::E>]) -> Vec<Vec<R::E>> {
    let dof = frames.dof();
    let zero = r.constant(0.0);
    // Each joint's axis of rotation in the base frame (zero for a joint that slides).
    let axes: Vec<Vector<R::E>> = frames
        .joints
        .iter()
        .zip(joints)
        .map(|(frame, pose)| {
            let angular = r.vector(frame.joint.subspace().angular);
            r.apply(&pose.rotation, angular)
        })
        .collect();
    let mut upper = vec![vec![zero; dof]; dof];
    for (b, (frame, pose)) in frames.joints.iter().zip(joints).enumerate() {
        let Some(body) = &frame.body else { continue };
        // The centre of mass `o + R c`, summed left to right.
        let com: Vector<R::E> = std::array::from_fn(|i| {
            let mut terms = vec![pose.origin[i]];
            for k in 0..3 {
                let c = r.constant(body.com[k]);
                terms.push(r.mul(&[pose.rotation[i][k], c]));
            }
            r.add(&terms)
        });
        let jv = linear_jacobian(r, com, dof);
        let inertia = rotated_inertia(r, &pose.rotation, &body.tensor());
        // Only the joints up to this body's turn it.
        let jw: Vec<Vector<R::E>> = (0..dof).map(|j| if j <= b { axes[j] } else { [zero; 3] }).collect();
        let iw: Vec<Vector<R::E>> = jw.iter().map(|&w| r.apply(&inertia, w)).collect();
        let mass = r.constant(body.mass);
        for i in 0..dof {
            for j in i..dof {
                let translation = {
                    let v = r.dot(jv[i], jv[j]);
                    r.mul(&[v, mass])
                };
                let rotation = r.dot(jw[i], iw[j]);
                upper[i][j] = r.add(&[upper[i][j], translation, rotation]);
            }
        }
    }
    (0..dof).map(|i| (0..dof).map(|j| upper[i.min(j)][i.max(j)]).collect()).collect()
}

/// `R I Rᵀ`: an inertia tensor given in a frame, in the base frame's axes.
fn rotated_inertia<R: Ring>(r: &mut R, rotation: &[[R::E; 3]; 3], tensor: &[[f64; 3]; 3]) -> [[R::E; 3]; 3] {
    let tensor = r.matrix(*tensor);
    let ri = r.product(rotation, &tensor);
    std::array::from_fn(|i| std::array::from_fn(|j| r.dot(ri[i], rotation[j])))
}

/// The Coriolis matrix from the Christoffel symbols of `m` (so that `Ṁ − 2C` is skew):
/// `C_ij = Σ_k ½ (∂M_ij/∂q_k + ∂M_ik/∂q_j − ∂M_jk/∂q_i) q̇_k`, row-major.
pub fn coriolis_matrix<R: Ring>(r: &mut R, m: &[Vec<R::E>]) -> Vec<Vec<R::E>> {
    christoffel_contracted(r, m, Some(0.5))
}

/// `∂(C q̇)/∂q̇ = 2C`, row-major: `C q̇` is the quadratic form `Σ_jk Γ_ijk q̇_j q̇_k` whose
/// coefficients, the Christoffel symbols of `m`, are symmetric in `j` and `k`, so its derivative
/// by `q̇_j` is `2 Σ_k Γ_ijk q̇_k` (Siciliano et al., *Robotics*, §7.2).
pub fn coriolis_by_velocity<R: Ring>(r: &mut R, m: &[Vec<R::E>]) -> Vec<Vec<R::E>> {
    christoffel_contracted(r, m, None)
}

/// `Σ_k scale (∂M_ij/∂q_k + ∂M_ik/∂q_j − ∂M_jk/∂q_i) q̇_k` of `m`, row-major; no `scale` is 1.
fn christoffel_contracted<R: Ring>(r: &mut R, m: &[Vec<R::E>], scale: Option<f64>) -> Vec<Vec<R::E>> {
    let dof = m.len();
    let flat: Vec<R::E> = m.concat();
    let dm: Vec<Vec<R::E>> = (0..dof).map(|k| r.d_position(&flat, k)).collect();
    let scale = scale.map(|scale| r.constant(scale));
    (0..dof)
        .map(|i| {
            (0..dof)
                .map(|j| {
                    let terms: Vec<R::E> = (0..dof)
                        .map(|k| {
                            let sum = r.add(&[dm[k][i * dof + j], dm[j][i * dof + k]]);
                            let christoffel = r.sub(sum, dm[i][j * dof + k]);
                            let qd = r.input(Quantity::Velocity, k);
                            match scale {
                                Some(scale) => r.mul(&[scale, christoffel, qd]),
                                None => r.mul(&[christoffel, qd]),
                            }
                        })
                        .collect();
                    r.add(&terms)
                })
                .collect()
        })
        .collect()
}

/// `C(q, q̇) q̇`.
pub fn coriolis<R: Ring>(r: &mut R, c: &[Vec<R::E>]) -> Vec<R::E> {
    c.iter()
        .map(|row| {
            let terms: Vec<R::E> = row
                .iter()
                .enumerate()
                .map(|(j, &c_ij)| {
                    let qd = r.input(Quantity::Velocity, j);
                    r.mul(&[c_ij, qd])
                })
                .collect();
            r.add(&terms)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use eomgen_runtime::chain::Convention;

    use super::*;
    use crate::algebra::canonical::PolyRing;
    use crate::algebra::poly::{Basis, Harmonic, Monomial, Wave};
    use crate::algorithms::fixtures::{assert_same, ring, spatial_rpr, two_link};
    use crate::algorithms::{crba, kinematics};

    fn cos_q2() -> Basis {
        Basis { harmonic: Harmonic { wave: Wave::Cos, freq: vec![0, 1] }, monomial: Monomial::one() }
    }

    #[test]
    fn two_link_mass_matrix_is_the_textbook_closed_form() {
        for convention in [Convention::Standard, Convention::Modified] {
            let (chain, [l1, _, lc1, lc2, m1, m2, i1, i2]) = two_link(convention);
            let frames = JointFrames::from_rows(&chain);
            let mut r = ring(&frames);
            let joints = kinematics::joint_poses(&mut r, &frames);
            let m: Vec<Vec<_>> = mass_matrix(&mut r, &frames, &joints)
                .iter()
                .map(|row| row.iter().map(|&p| r.get(p).clone()).collect())
                .collect();
            let expected = [
                [
                    (i1 + i2 + m1 * lc1 * lc1 + m2 * (l1 * l1 + lc2 * lc2), 2.0 * m2 * l1 * lc2),
                    (i2 + m2 * lc2 * lc2, m2 * l1 * lc2),
                ],
                [(i2 + m2 * lc2 * lc2, m2 * l1 * lc2), (i2 + m2 * lc2 * lc2, 0.0)],
            ];
            for i in 0..2 {
                for j in 0..2 {
                    // Only a constant and a cos q2 term: no q1, no sin, nothing left of sin² + cos².
                    assert!(!m[i][j].depends_on_angle(0), "M{}{} depends on q1: {:?}", i + 1, j + 1, m[i][j]);
                    let mut constant = 0.0;
                    let mut cos = 0.0;
                    for (basis, c) in m[i][j].terms() {
                        if basis.harmonic.is_one() && basis.monomial.is_one() {
                            constant = c;
                        } else {
                            assert_eq!(basis, &cos_q2(), "M{}{} has a term other than cos q2", i + 1, j + 1);
                            cos = c;
                        }
                    }
                    approx::assert_relative_eq!(constant, expected[i][j].0, max_relative = 1e-14);
                    approx::assert_relative_eq!(cos, expected[i][j].1, max_relative = 1e-14, epsilon = 1e-300);
                }
            }
        }
    }

    #[test]
    fn mass_matrix_derivative_minus_twice_coriolis_is_skew_symmetric() {
        for convention in [Convention::Standard, Convention::Modified] {
            let frames = JointFrames::from_rows(&spatial_rpr(convention));
            let mut r = ring(&frames);
            let joints = kinematics::joint_poses(&mut r, &frames);
            let m = mass_matrix(&mut r, &frames, &joints);
            let c = coriolis_matrix(&mut r, &m);
            let n = frames.dof();
            // Ṁ_ij = Σ_k ∂M_ij/∂q_k q̇_k.
            let flat: Vec<_> = m.concat();
            let dm: Vec<Vec<_>> = (0..n).map(|k| r.d_position(&flat, k)).collect();
            let mdot = |r: &mut PolyRing, i: usize, j: usize| {
                let terms: Vec<_> = (0..n)
                    .map(|k| {
                        let qd = r.input(Quantity::Velocity, k);
                        r.mul(&[dm[k][i * n + j], qd])
                    })
                    .collect();
                r.add(&terms)
            };
            let two = r.constant(2.0);
            let mut sums = Vec::new();
            for (i, j) in (0..n).flat_map(|i| (0..n).map(move |j| (i, j))) {
                // N = Ṁ − 2C; N + Nᵀ = 0.
                let (mij, mji) = (mdot(&mut r, i, j), mdot(&mut r, j, i));
                let (cij, cji) = (r.mul(&[two, c[i][j]]), r.mul(&[two, c[j][i]]));
                let (nij, nji) = (r.sub(mij, cij), r.sub(mji, cji));
                sums.push(r.add(&[nij, nji]));
            }
            // The sums must vanish: their coefficients are compared with M's.
            let scale = r.get(m[0][0]).terms().map(|(_, c)| c.abs()).fold(0.0, f64::max);
            for (k, &s) in sums.iter().enumerate() {
                let worst = r.get(s).terms().map(|(_, c)| c.abs()).fold(0.0, f64::max) / scale;
                assert!(worst < 1e-13, "N + Nᵀ entry {k}: {worst:.1e}");
            }
        }
    }

    #[test]
    fn lagrange_and_the_composite_rigid_body_algorithm_give_the_same_mass_matrix() {
        for convention in [Convention::Standard, Convention::Modified] {
            let frames = JointFrames::from_rows(&spatial_rpr(convention));
            let mut r = ring(&frames);
            let joints = kinematics::joint_poses(&mut r, &frames);
            let lagrange = mass_matrix(&mut r, &frames, &joints).concat();
            let crba = crba::mass_matrix(&mut r, &frames, crate::model::parameters::Bodies::Described).concat();
            assert_same(&r, &lagrange, &crba, 1e-13, "M by Lagrange vs CRBA");
        }
    }
}
