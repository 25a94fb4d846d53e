//! Forward kinematics: every frame's pose by composing the joint frames from the base out, and
//! the Jacobians of a point (geometric, from the joint axes; or by differentiating its position).

use crate::algebra::Ring;
use crate::algebra::vector::{Linear, Pose, Vector};
use crate::model::frames::{Attached, JointFrames};

/// Each joint frame's pose in the base frame, after its motion.
pub fn joint_poses<R: Ring>(r: &mut R, frames: &JointFrames) -> Vec<Pose<R::E>> {
    let mut pose = r.identity();
    let mut poses = Vec::with_capacity(frames.dof());
    for (k, frame) in frames.joints.iter().enumerate() {
        let placement = frame.placement.pose(r);
        pose = r.compose(&pose, &placement);
        let motion = frame.joint.motion(r, frame.index, frame.offset);
        pose = r.compose(&pose, &motion);
        name_pose(r, &pose, k + 1);
        poses.push(pose);
    }
    poses
}

/// Names a joint frame's pose `rot{k}_{ij}` (rotation) and `o{k}x` (origin), `k` its joint.
fn name_pose<R: Ring>(r: &mut R, pose: &Pose<R::E>, k: usize) {
    for (i, row) in pose.rotation.iter().enumerate() {
        for (j, &entry) in row.iter().enumerate() {
            r.name(entry, || format!("rot{k}_{}{}", i + 1, j + 1));
        }
    }
    for (&p, axis) in pose.origin.iter().zip(["x", "y", "z"]) {
        r.name(p, || format!("o{k}{axis}"));
    }
}

/// A described frame's pose in the base frame, from the joint frames' poses.
pub fn attached_pose<R: Ring>(r: &mut R, joints: &[Pose<R::E>], frame: Attached) -> Pose<R::E> {
    let carrier = match frame.on {
        Some(j) => joints[j],
        None => r.identity(),
    };
    let placement = frame.placement.pose(r);
    r.compose(&carrier, &placement)
}

/// Each DH row's frame in the base frame (the last one is the tool frame).
pub fn row_poses<R: Ring>(r: &mut R, frames: &JointFrames, joints: &[Pose<R::E>]) -> Vec<Pose<R::E>> {
    frames.rows.iter().map(|&row| attached_pose(r, joints, row)).collect()
}

/// The geometric Jacobian of `point` (base frame) on the body of the last joint: one column per
/// joint, `[vx, vy, vz, ωx, ωy, ωz]`, each `(R s_ω) × (point − o) + R s_v` and `R s_ω` for the
/// joint's motion subspace `s` and its frame's pose `(R, o)`.
pub fn jacobian<R: Ring>(
    r: &mut R,
    frames: &JointFrames,
    joints: &[Pose<R::E>],
    point: Vector<R::E>,
) -> Vec<[R::E; 6]> {
    frames
        .joints
        .iter()
        .zip(joints)
        .map(|(frame, pose)| {
            let subspace = frame.joint.subspace();
            let angular = r.vector(subspace.angular);
            let linear = r.vector(subspace.linear);
            let axis = r.apply(&pose.rotation, angular);
            let slide = r.apply(&pose.rotation, linear);
            let v = if subspace.turns() {
                let arm = r.vsub(point, pose.origin);
                let swing = r.cross(axis, arm);
                r.vadd(swing, slide)
            } else {
                slide
            };
            [v[0], v[1], v[2], axis[0], axis[1], axis[2]]
        })
        .collect()
}

/// `J̇ q̇ = Σⱼ Σₖ ∂Jᵢⱼ/∂qₖ q̇ₖ q̇ⱼ` for each row `i` of a Jacobian given row by row, by
/// differentiation: a closed form's acceleration of what the Jacobian moves, at `q̈ = 0`.
pub fn jacobian_dot_qd<R: Ring>(r: &mut R, rows: &[Vec<R::E>], qd: &[R::E]) -> Vec<R::E> {
    rows.iter()
        .map(|row| {
            let mut terms = Vec::with_capacity(row.len() * qd.len());
            for (&entry, &rate_j) in row.iter().zip(qd) {
                for (k, &rate_k) in qd.iter().enumerate() {
                    let slope = r.d_position(&[entry], k)[0];
                    terms.push(r.mul(&[slope, rate_k, rate_j]));
                }
            }
            r.add(&terms)
        })
        .collect()
}

/// `∂p/∂qⱼ` of a point `p` for each joint `j`, as `[x, y, z]`: the linear Jacobian by
/// differentiation (what the Lagrange derivation uses, body by body).
pub fn linear_jacobian<R: Ring>(r: &mut R, point: Vector<R::E>, dof: usize) -> Vec<Vector<R::E>> {
    (0..dof)
        .map(|j| {
            let d = r.d_position(&point, j);
            [d[0], d[1], d[2]]
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use eomgen_runtime::chain::Convention;

    use super::*;
    use crate::algebra::vector::transpose;
    use crate::algorithms::fixtures::{assert_same, ring, spatial_rpr};

    #[test]
    fn the_geometric_jacobian_is_the_derivative_of_the_tool_position() {
        for convention in [Convention::Standard, Convention::Modified] {
            let frames = JointFrames::from_rows(&spatial_rpr(convention));
            let mut r = ring(&frames);
            let joints = joint_poses(&mut r, &frames);
            let tool = attached_pose(&mut r, &joints, frames.tool());
            let geometric = jacobian(&mut r, &frames, &joints, tool.origin);
            let derivative = linear_jacobian(&mut r, tool.origin, frames.dof());
            let linear = |columns: Vec<[_; 3]>| columns.concat();
            assert_same(
                &r,
                &linear(geometric.iter().map(|c| [c[0], c[1], c[2]]).collect()),
                &linear(derivative),
                1e-13,
                "linear Jacobian: joint axes vs ∂p/∂q",
            );
        }
    }

    #[test]
    fn joint_frame_rotations_are_orthonormal() {
        // RᵀR = 1 holds as polynomials: sin² + cos² is 1 in the canonical form.
        let frames = JointFrames::from_rows(&spatial_rpr(Convention::Modified));
        let mut r = ring(&frames);
        let joints = joint_poses(&mut r, &frames);
        for pose in &joints {
            let product = r.product(&transpose(&pose.rotation), &pose.rotation);
            let identity = r.identity().rotation;
            assert_same(&r, &product.concat(), &identity.concat(), 1e-14, "RᵀR");
        }
    }
}
