//! Forward kinematics and the planar geometric Jacobian.

use nalgebra::{DMatrix, Isometry3, Matrix4, Translation3, UnitQuaternion, Vector3, Vector6};

use super::spatial::{motion_transform, spatial_vector};
use super::{assert_dof, rows_with_joints};
use crate::Pose2;
use crate::chain::{Chain, Convention, JointKind, Row};

/// A row's transform from frame `i−1` to frame `i`, split as `pre · joint · post`.
pub(super) struct RowParts {
    /// Constant: identity (standard) or `Rx(α) · Tx(a)` (modified).
    pub pre: Isometry3<f64>,
    /// `Rz(θ [+ q]) · Tz(d [+ q])`; its z axis is the joint axis.
    pub joint: Isometry3<f64>,
    /// Constant: `Tx(a) · Rx(α)` (standard) or identity (modified).
    pub post: Isometry3<f64>,
}

impl RowParts {
    /// The parts of `row` with its joint variable at `q` (rad or m; ignored for a fixed row).
    pub fn new(convention: Convention, row: &Row, q: f64) -> RowParts {
        let dh = row.dh;
        let (theta, d) = match row.kind {
            JointKind::Revolute => (dh.theta + q, dh.d),
            JointKind::Prismatic => (dh.theta, dh.d + q),
            JointKind::Fixed => (dh.theta, dh.d),
        };
        let joint = Isometry3::from_parts(
            Translation3::new(0.0, 0.0, d),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), theta),
        );
        // Tx(a) and Rx(α) commute, so this is both the standard post and the modified pre part.
        let along_x = Isometry3::from_parts(
            Translation3::new(dh.a, 0.0, 0.0),
            UnitQuaternion::from_axis_angle(&Vector3::x_axis(), dh.alpha),
        );
        let identity = Isometry3::identity();
        match convention {
            Convention::Standard => RowParts { pre: identity, joint, post: along_x },
            Convention::Modified => RowParts { pre: along_x, joint, post: identity },
        }
    }

    /// The parts of each row of `chain` at joint positions `q`.
    pub fn of_chain(chain: &Chain, q: &[f64]) -> Vec<RowParts> {
        rows_with_joints(chain)
            .map(|(row, joint)| RowParts::new(chain.convention, row, joint.map_or(0.0, |k| q[k])))
            .collect()
    }

    /// `(i−1)T(i) = pre · joint · post`.
    pub fn transform(&self) -> Isometry3<f64> {
        self.pre * self.joint * self.post
    }
}

/// Where a row's joint and frame are, relative to the base frame.
pub(super) struct RowPose {
    /// Base → the frame after the row's joint part; its z axis is the joint axis.
    pub joint_frame: Isometry3<f64>,
    /// Base → frame `i`, the frame after the row.
    pub frame: Isometry3<f64>,
}

/// The pose of each row's joint and frame at joint positions `q`.
pub(super) fn row_poses(chain: &Chain, q: &[f64]) -> Vec<RowPose> {
    let mut frame = Isometry3::identity();
    RowParts::of_chain(chain, q)
        .into_iter()
        .map(|parts| {
            let joint_frame = frame * parts.pre * parts.joint;
            frame = joint_frame * parts.post;
            RowPose { joint_frame, frame }
        })
        .collect()
}

/// Base → frame `i` (the frame after row `i`) for each row, at joint positions `q` (rad or m).
pub fn frames(chain: &Chain, q: &[f64]) -> Vec<Isometry3<f64>> {
    assert_dof(chain, "q", q);
    row_poses(chain, q).into_iter().map(|pose| pose.frame).collect()
}

/// The homogeneous transform `(i−1)T(i)` of each row (`0T1`, `1T2`, …) at joint positions `q`.
pub fn row_transforms(chain: &Chain, q: &[f64]) -> Vec<Matrix4<f64>> {
    assert_dof(chain, "q", q);
    RowParts::of_chain(chain, q).iter().map(|parts| parts.transform().to_homogeneous()).collect()
}

/// Base → tool frame (the frame after the last row); the identity for a chain without rows.
fn tool_frame(chain: &Chain, q: &[f64]) -> Isometry3<f64> {
    frames(chain, q).last().copied().unwrap_or_else(Isometry3::identity)
}

/// The homogeneous transform `0T_tool` at joint positions `q`.
pub fn tool_transform(chain: &Chain, q: &[f64]) -> Matrix4<f64> {
    tool_frame(chain, q).to_homogeneous()
}

/// The tool frame's planar pose in the base frame at joint positions `q`.
pub fn tool_pose(chain: &Chain, q: &[f64]) -> Pose2 {
    pose2(&tool_frame(chain, q))
}

/// The planar pose of a frame given in the base frame: `x`, `y` of its origin (m) and
/// `phi = atan2(R₁₀, R₀₀)` (rad), the angle of its x axis about base z (meaningless if that
/// axis points along base z).
pub fn pose2(frame: &Isometry3<f64>) -> Pose2 {
    let rotation = frame.rotation.to_rotation_matrix();
    let r = rotation.matrix();
    Pose2 { x: frame.translation.x, y: frame.translation.y, phi: r[(1, 0)].atan2(r[(0, 0)]) }
}

/// The unit twist of a row's joint in the coordinates of the frame after its joint part:
/// rotation about (revolute) or translation along (prismatic) that frame's z axis, per unit
/// joint velocity; `None` for a fixed row.
pub(super) fn joint_twist(kind: JointKind) -> Option<Vector6<f64>> {
    match kind {
        JointKind::Revolute => Some(spatial_vector(&Vector3::z(), &Vector3::zeros())),
        JointKind::Prismatic => Some(spatial_vector(&Vector3::zeros(), &Vector3::z())),
        JointKind::Fixed => None,
    }
}

/// The planar geometric Jacobian (3 × dof) of the tool frame's origin at joint positions `q`:
/// rows vx, vy (m/s) and ωz (rad/s) in the base frame, per unit joint velocity.
pub fn jacobian(chain: &Chain, q: &[f64]) -> DMatrix<f64> {
    assert_dof(chain, "q", q);
    let poses = row_poses(chain, q);
    let tool = poses.last().map_or_else(Vector3::zeros, |pose| pose.frame.translation.vector);
    let mut jacobian = DMatrix::zeros(3, chain.dof());
    for ((row, joint), pose) in rows_with_joints(chain).zip(&poses) {
        let (Some(k), Some(twist)) = (joint, joint_twist(row.kind)) else { continue };
        // The twist in base coordinates: ω, and the velocity of the point at the base origin.
        let twist = motion_transform(&pose.joint_frame.inverse()) * twist;
        let angular = twist.fixed_rows::<3>(0);
        let linear = twist.fixed_rows::<3>(3) + angular.cross(&tool);
        jacobian[(0, k)] = linear.x;
        jacobian[(1, k)] = linear.y;
        jacobian[(2, k)] = angular.z;
    }
    jacobian
}
