//! Forward kinematics and the geometric Jacobian, spatial and planar.

use nalgebra::{DMatrix, Isometry3, Matrix4, Quaternion, RealField, Translation3, UnitQuaternion, Vector3, Vector6};

use super::assert_dof;
use super::spatial::{motion_transform, spatial_vector};
use crate::chain::{Chain, Convention, Factor, Row, Variable};
use crate::{Pose2, Pose3};

/// A row's transform from frame `i−1` to frame `i`, its [`Row::factors`] split at the one its
/// joint variable adds to: `pre · joint · post`. Over `f64`, or dual numbers (whose
/// derivative parts come from the joint variable alone).
pub(super) struct RowParts<T: RealField + Copy> {
    /// The constant factors before the joint's (all four for a fixed row).
    pub pre: Isometry3<T>,
    /// The joint's factor, `Rz(θ + q)`, `Tz(d + q)` or, helical, `Rz(θ + q) Tz(pitch · q)` (the
    /// identity for a fixed row); its z axis is the joint axis.
    pub joint: Isometry3<T>,
    /// The constant factors after the joint's.
    pub post: Isometry3<T>,
}

impl<T: RealField + Copy> RowParts<T> {
    /// The parts of `row` with its joint variable at `q` (rad or m; ignored for a fixed row).
    pub fn new(convention: Convention, row: &Row, q: T) -> RowParts<T> {
        let (factors, moving) = row.factors(convention);
        let product = |factors: &[Factor]| {
            scalar_isometry(&factors.iter().fold(Isometry3::identity(), |product, &f| product * f.isometry()))
        };
        match (moving, row.kind.variable()) {
            (Some(k), Some(variable)) => RowParts {
                pre: product(&factors[..k]),
                joint: advanced(factors[k], variable, q),
                post: product(&factors[k + 1..]),
            },
            _ => RowParts { pre: product(&factors), joint: Isometry3::identity(), post: Isometry3::identity() },
        }
    }

    /// The parts of each row of `chain` at joint positions `q`.
    pub fn of_chain(chain: &Chain, q: &[T]) -> Vec<RowParts<T>> {
        chain
            .rows_with_joints()
            .map(|(row, joint)| {
                RowParts::new(chain.convention, row, joint.map_or_else(T::zero, |joint| q[joint.index]))
            })
            .collect()
    }

    /// `(i−1)T(i) = pre · joint · post`.
    pub fn transform(&self) -> Isometry3<T> {
        self.pre * self.joint * self.post
    }
}

/// A constant `f64` isometry in the scalar `T`.
fn scalar_isometry<T: RealField + Copy>(isometry: &Isometry3<f64>) -> Isometry3<T> {
    let c = |x: f64| -> T { nalgebra::convert(x) };
    let q = isometry.rotation.quaternion();
    let rotation = UnitQuaternion::new_unchecked(Quaternion::new(c(q.w), c(q.i), c(q.j), c(q.k)));
    Isometry3::from_parts(Translation3::from(isometry.translation.vector.map(c)), rotation)
}

/// The joint's factor carried on by `q` about or along z: `Rz(θ)` becomes `Rz(θ + q)`, and
/// a helical joint's `Rz(θ + q) Tz(pitch · q)`.
fn advanced<T: RealField + Copy>(factor: Factor, variable: Variable, q: T) -> Isometry3<T> {
    let (zero, c) = (T::zero(), |x: f64| -> T { nalgebra::convert(x) });
    let advance = match variable {
        Variable::Screw { pitch } => c(pitch) * q,
        Variable::Angle | Variable::Displacement => zero,
    };
    match factor {
        Factor::RotZ(theta) => Isometry3::from_parts(
            Translation3::new(zero, zero, advance),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), c(theta) + q),
        ),
        Factor::TransZ(d) => Isometry3::translation(zero, zero, c(d) + q),
        constant => unreachable!("Row::factors moves a RotZ or a TransZ, not {constant:?}"),
    }
}

/// Where a row's joint and frame are, relative to the base frame.
pub(super) struct RowPose<T: RealField + Copy> {
    /// Base → the frame after the row's joint part; its z axis is the joint axis.
    pub joint_frame: Isometry3<T>,
    /// Base → frame `i`, the frame after the row.
    pub frame: Isometry3<T>,
}

/// The pose of each row's joint and frame at joint positions `q`.
pub(super) fn row_poses<T: RealField + Copy>(chain: &Chain, q: &[T]) -> Vec<RowPose<T>> {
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
pub fn link_frames(chain: &Chain, q: &[f64]) -> Vec<Pose3> {
    assert_dof(chain, "q", q);
    row_poses(chain, q).into_iter().map(|pose| Pose3::from(pose.frame)).collect()
}

/// The homogeneous transform `(i−1)T(i)` of each row (`0T1`, `1T2`, …) at joint positions `q`.
pub fn row_transforms(chain: &Chain, q: &[f64]) -> Vec<Matrix4<f64>> {
    assert_dof(chain, "q", q);
    RowParts::of_chain(chain, q).iter().map(|parts| parts.transform().to_homogeneous()).collect()
}

/// Base → tool frame (the frame after the last row); the identity for a chain without rows.
fn tool_isometry(chain: &Chain, q: &[f64]) -> Isometry3<f64> {
    assert_dof(chain, "q", q);
    row_poses(chain, q).last().map_or_else(Isometry3::identity, |pose| pose.frame)
}

/// The tool frame (the frame after the last row) in the base frame at joint positions `q`.
pub fn tool_frame(chain: &Chain, q: &[f64]) -> Pose3 {
    Pose3::from(tool_isometry(chain, q))
}

/// The homogeneous transform `0T_tool` at joint positions `q`.
pub fn tool_transform(chain: &Chain, q: &[f64]) -> Matrix4<f64> {
    tool_isometry(chain, q).to_homogeneous()
}

/// The tool frame's planar pose in the base frame at joint positions `q`.
pub fn tool_pose(chain: &Chain, q: &[f64]) -> Pose2 {
    pose2(&tool_frame(chain, q))
}

/// The planar pose of a frame given in the base frame: `x`, `y` of its origin (m) and
/// `phi = atan2(R₁₀, R₀₀)` (rad), the angle of its x axis about base z (meaningless if that
/// axis points along base z).
pub fn pose2(frame: &Pose3) -> Pose2 {
    let r = &frame.rotation;
    Pose2 { x: frame.position[0], y: frame.position[1], phi: r[1][0].atan2(r[0][0]) }
}

/// The unit twist of a joint in the coordinates of the frame after its joint part: rotation
/// about (an angle) or translation along (a displacement) that frame's z axis, or both (a
/// screw, `pitch` m along per rad about), per unit joint velocity.
pub(super) fn joint_twist<T: RealField + Copy>(variable: Variable) -> Vector6<T> {
    match variable {
        Variable::Angle => spatial_vector(&Vector3::z(), &Vector3::zeros()),
        Variable::Displacement => spatial_vector(&Vector3::zeros(), &Vector3::z()),
        Variable::Screw { pitch } => {
            spatial_vector(&Vector3::z(), &(Vector3::z() * nalgebra::convert::<f64, T>(pitch)))
        }
    }
}

/// The geometric Jacobian (6 × dof) of the tool frame's origin at joint positions `q`: rows
/// vx, vy, vz (m/s), then ωx, ωy, ωz (rad/s), in the base frame, per unit joint velocity.
///
/// Column `j` is joint `j`'s unit twist carried to the base frame (its axis through the joint
/// frame's origin, by the Plücker transform), its linear part moved to the tool frame's origin.
pub fn spatial_jacobian(chain: &Chain, q: &[f64]) -> DMatrix<f64> {
    assert_dof(chain, "q", q);
    let poses = row_poses(chain, q);
    let tool = poses.last().map_or_else(Vector3::zeros, |pose| pose.frame.translation.vector);
    let mut jacobian = DMatrix::zeros(6, chain.dof());
    for joint in chain.joints() {
        // The twist in base coordinates: ω, and the velocity of the point at the base origin.
        let twist = motion_transform(&poses[joint.row_index].joint_frame.inverse()) * joint_twist(joint.variable);
        let angular = twist.fixed_rows::<3>(0);
        let linear = twist.fixed_rows::<3>(3) + angular.cross(&tool);
        jacobian.fixed_view_mut::<3, 1>(0, joint.index).copy_from(&linear);
        jacobian.fixed_view_mut::<3, 1>(3, joint.index).copy_from(&angular);
    }
    jacobian
}

/// The planar geometric Jacobian (3 × dof) of the tool frame's origin at joint positions `q`:
/// rows vx, vy (m/s) and ωz (rad/s) in the base frame, per unit joint velocity (rows 0, 1 and 5
/// of [`spatial_jacobian`]).
pub fn jacobian(chain: &Chain, q: &[f64]) -> DMatrix<f64> {
    spatial_jacobian(chain, q).select_rows(&[0, 1, 5])
}
