//! Spatial (6-D) vector algebra after Featherstone, *Rigid Body Dynamics Algorithms*, ch. 2.
//!
//! A motion vector (velocity, acceleration) is `[ω; v]`: the angular part, then the linear
//! velocity of the body-fixed point at the coordinate origin. A force vector is `[n; f]`: the
//! moment about the coordinate origin, then the force. Both are written in the axes of one
//! frame, which each user names.
//!
//! Generic over the scalar: `f64`, or dual numbers for the derivatives of the dynamics.

use nalgebra::{Isometry3, Matrix3, Matrix6, RealField, Vector3, Vector6};

use crate::geometry::MassProperties;

/// The 6×6 matrix `[[top_left, top_right], [bottom_left, bottom_right]]`.
fn from_blocks<T: RealField + Copy>(
    top_left: &Matrix3<T>,
    top_right: &Matrix3<T>,
    bottom_left: &Matrix3<T>,
    bottom_right: &Matrix3<T>,
) -> Matrix6<T> {
    let mut matrix = Matrix6::zeros();
    matrix.fixed_view_mut::<3, 3>(0, 0).copy_from(top_left);
    matrix.fixed_view_mut::<3, 3>(0, 3).copy_from(top_right);
    matrix.fixed_view_mut::<3, 3>(3, 0).copy_from(bottom_left);
    matrix.fixed_view_mut::<3, 3>(3, 3).copy_from(bottom_right);
    matrix
}

/// The spatial vector `[angular; linear]`: `[ω; v]` for motion, `[n; f]` for force.
pub fn spatial_vector<T: RealField + Copy>(angular: &Vector3<T>, linear: &Vector3<T>) -> Vector6<T> {
    Vector6::new(angular.x, angular.y, angular.z, linear.x, linear.y, linear.z)
}

/// `v×` for motion vectors (Featherstone's `crm`): `cross_motion(v) * m` is `v × m`.
pub fn cross_motion<T: RealField + Copy>(v: &Vector6<T>) -> Matrix6<T> {
    let angular = v.fixed_rows::<3>(0).cross_matrix();
    let linear = v.fixed_rows::<3>(3).cross_matrix();
    from_blocks(&angular, &Matrix3::zeros(), &linear, &angular)
}

/// `v×*` for force vectors (Featherstone's `crf`): `cross_force(v) * f` is `v ×* f`, and
/// `cross_force(v) = −cross_motion(v)ᵀ`.
pub fn cross_force<T: RealField + Copy>(v: &Vector6<T>) -> Matrix6<T> {
    -cross_motion(v).transpose()
}

/// The Plücker transform `ᴮX_A` that rewrites motion vectors from frame A's coordinates in
/// frame B's, where `pose` is frame B in frame A (`p_A = pose · p_B`).
///
/// Its transpose rewrites force vectors the other way, from B's coordinates in A's.
pub fn motion_transform<T: RealField + Copy>(pose: &Isometry3<T>) -> Matrix6<T> {
    // E rotates A's axes into B's; the linear part moves the reference point to B's origin.
    let rotation = pose.rotation.to_rotation_matrix().matrix().transpose();
    let origin = pose.translation.vector.cross_matrix();
    from_blocks(&rotation, &Matrix3::zeros(), &(-(rotation * origin)), &rotation)
}

/// The spatial inertia about the frame's origin, in the frame's axes, of a body with mass
/// properties `body` (mass kg, centre of mass m, inertia about the centre of mass kg·m²).
pub fn spatial_inertia(body: &MassProperties) -> Matrix6<f64> {
    let mass = body.mass;
    let about_com = Matrix3::from_fn(|r, c| body.tensor()[r][c]);
    let com = Vector3::from(body.com).cross_matrix();
    // Parallel axis theorem for the rotational block; the coupling blocks are m·c× and m·c×ᵀ.
    from_blocks(
        &(about_com + mass * com * com.transpose()),
        &(mass * com),
        &(mass * com.transpose()),
        &(mass * Matrix3::identity()),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Translation3, UnitQuaternion};

    fn some_pose() -> Isometry3<f64> {
        Isometry3::from_parts(Translation3::new(0.3, -0.7, 1.1), UnitQuaternion::from_euler_angles(0.4, -1.2, 2.3))
    }

    #[test]
    fn motion_transform_of_the_inverse_pose_is_the_inverse() {
        let pose = some_pose();
        let product = motion_transform(&pose) * motion_transform(&pose.inverse());
        assert!((product - Matrix6::identity()).amax() < 1e-14);
    }

    #[test]
    fn motion_transform_moves_the_linear_velocity_to_the_new_origin() {
        // A pure rotation about A's z axis through A's origin, seen from a frame B whose origin
        // sits at r in A: the point at B's origin moves with ω × r.
        let pose = some_pose();
        let omega = Vector3::new(0.0, 0.0, 2.0);
        let in_a = spatial_vector(&omega, &Vector3::zeros());
        let in_b = motion_transform(&pose) * in_a;
        let rotation_ba = pose.rotation.inverse();
        let expected = spatial_vector(&(rotation_ba * omega), &(rotation_ba * omega.cross(&pose.translation.vector)));
        assert!((in_b - expected).amax() < 1e-14);
    }

    #[test]
    fn cross_products_match_their_definitions() {
        let v = Vector6::new(0.1, -0.2, 0.3, 1.0, 2.0, -3.0);
        let m = Vector6::new(-0.5, 0.7, 0.2, 0.4, -0.1, 0.9);
        let (w, u) = (v.fixed_rows::<3>(0), v.fixed_rows::<3>(3));
        let (mw, mu) = (m.fixed_rows::<3>(0), m.fixed_rows::<3>(3));
        let expected_motion = spatial_vector(&w.cross(&mw), &(w.cross(&mu) + u.cross(&mw)));
        let expected_force = spatial_vector(&(w.cross(&mw) + u.cross(&mu)), &w.cross(&mu));
        assert!((cross_motion(&v) * m - expected_motion).amax() < 1e-15);
        assert!((cross_force(&v) * m - expected_force).amax() < 1e-15);
    }

    #[test]
    fn spatial_inertia_gives_the_kinetic_energy_of_a_point_mass() {
        let body = MassProperties { mass: 2.0, com: [0.5, -0.25, 0.1], inertia: [0.0; 6] };
        let v = Vector6::new(0.3, -0.4, 1.2, 0.5, 0.6, -0.7);
        let omega = v.fixed_rows::<3>(0).into_owned();
        let com_velocity = v.fixed_rows::<3>(3) + omega.cross(&Vector3::from(body.com));
        let energy = 0.5 * v.dot(&(spatial_inertia(&body) * v));
        assert!((energy - 0.5 * body.mass * com_velocity.norm_squared()).abs() < 1e-14);
    }
}
