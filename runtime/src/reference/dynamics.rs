//! Inverse dynamics (RNEA), the mass matrix (CRBA), forward dynamics and energies.
//!
//! Each body's quantities are in its own frame's coordinates (frame `i`); `ⁱX_λ` is the Plücker
//! transform from the parent body's coordinates (the base for row 0) to body `i`'s.
//!
//! The recursion is generic over its scalar: in `f64` it gives the dynamics, in dual numbers
//! (`num_dual::Dual64`, one joint variable seeded per pass) their exact derivatives.

use nalgebra::{DMatrix, DVector, Isometry3, Matrix6, Point3, RealField, Vector3, Vector6};
use num_dual::Dual64;

use super::assert_dof;
use super::kinematics::{RowParts, joint_twist, row_poses};
use super::spatial::{cross_force, cross_motion, motion_transform, spatial_inertia, spatial_vector};
use crate::chain::Chain;

/// A row's joint as the dynamics sees it.
struct BodyJoint<T: RealField + Copy> {
    /// The joint variable's index in `q`.
    index: usize,
    /// The motion subspace `Sᵢ`: body `i`'s twist per unit joint velocity, body coordinates.
    axis: Vector6<T>,
    /// Reflected rotor inertia, kg·m² (kg for prismatic).
    armature: f64,
}

/// One row as a rigid body at a configuration.
struct Body<T: RealField + Copy> {
    /// `None` for a fixed row.
    joint: Option<BodyJoint<T>>,
    /// `ⁱX_λ`, from the parent's coordinates to this body's.
    from_parent: Matrix6<T>,
    /// Spatial inertia about the frame origin, body coordinates; zero for a massless row.
    inertia: Matrix6<T>,
}

impl<T: RealField + Copy> Body<T> {
    /// `Sᵢ · rate` for a joint-space vector `rates` (velocities or accelerations); zero for a
    /// fixed row.
    fn joint_motion(&self, rates: &[T]) -> Vector6<T> {
        self.joint.as_ref().map_or_else(Vector6::zeros, |joint| joint.axis * rates[joint.index])
    }
}

/// The bodies of `chain` at joint positions `q`, base to tool.
fn bodies<T: RealField + Copy>(chain: &Chain, q: &[T]) -> Vec<Body<T>> {
    chain
        .rows_with_joints()
        .zip(RowParts::of_chain(chain, q))
        .map(|((row, joint), parts)| {
            // The joint frame sits `post` before the body frame, hence ᴮX_J = X(post).
            let joint = joint.map(|joint| BodyJoint {
                index: joint.index,
                axis: motion_transform(&parts.post) * joint_twist(joint.variable),
                armature: row.armature,
            });
            let inertia =
                row.link.as_ref().map_or_else(Matrix6::zeros, |link| spatial_inertia(link).map(nalgebra::convert));
            Body { joint, from_parent: motion_transform(&parts.transform()), inertia }
        })
        .collect()
}

/// A body's spatial velocity and acceleration, body coordinates.
struct BodyMotion<T: RealField + Copy> {
    velocity: Vector6<T>,
    acceleration: Vector6<T>,
}

/// The forward pass: each body's velocity and acceleration for joint velocities `qd` and
/// accelerations `qdd`, with the base at rest but accelerating by `base_acceleration`
/// (base coordinates).
fn body_motions<T: RealField + Copy>(
    bodies: &[Body<T>],
    qd: &[T],
    qdd: &[T],
    base_acceleration: Vector6<T>,
) -> Vec<BodyMotion<T>> {
    let mut velocity = Vector6::zeros();
    let mut acceleration = base_acceleration;
    bodies
        .iter()
        .map(|body| {
            let joint_velocity = body.joint_motion(qd);
            velocity = body.from_parent * velocity + joint_velocity;
            acceleration =
                body.from_parent * acceleration + body.joint_motion(qdd) + cross_motion(&velocity) * joint_velocity;
            BodyMotion { velocity, acceleration }
        })
        .collect()
}

/// `J̇(q, q̇) q̇` of [`spatial_jacobian`](super::spatial_jacobian): the tool frame origin's
/// acceleration (m/s²) and the tool frame's angular acceleration (rad/s²) in the base frame when
/// `q̈ = 0`, rows `ax, ay, az, αx, αy, αz`.
///
/// By the forward pass with `q̈ = 0` and no gravity: the last body's spatial acceleration
/// `[ω̇; a]` in its frame, whose linear part is the acceleration of the body-fixed point at the
/// origin, plus `ω × v` for the classical acceleration of the moving origin, turned into base axes.
pub fn spatial_jacobian_dot_qd(chain: &Chain, q: &[f64], qd: &[f64]) -> Vector6<f64> {
    assert_dof(chain, "q", q);
    assert_dof(chain, "qd", qd);
    let bodies = bodies(chain, q);
    let rest = vec![0.0; qd.len()];
    let Some(tool) = body_motions(&bodies, qd, &rest, Vector6::zeros()).pop() else { return Vector6::zeros() };
    let (omega, velocity) = (tool.velocity.fixed_rows::<3>(0), tool.velocity.fixed_rows::<3>(3));
    let linear = tool.acceleration.fixed_rows::<3>(3) + omega.cross(&velocity);
    let rotation = row_poses(chain, q).last().map_or_else(Isometry3::identity, |pose| pose.frame).rotation;
    let mut result = Vector6::zeros();
    result.fixed_rows_mut::<3>(0).copy_from(&(rotation * linear));
    result.fixed_rows_mut::<3>(3).copy_from(&(rotation * tool.acceleration.fixed_rows::<3>(0)));
    result
}

/// The planar rows of [`spatial_jacobian_dot_qd`]: `ax`, `ay` (m/s²) and `αz` (rad/s²), the
/// `J̇ q̇` of [`jacobian`](super::jacobian).
pub fn jacobian_dot_qd(chain: &Chain, q: &[f64], qd: &[f64]) -> Vector3<f64> {
    let spatial = spatial_jacobian_dot_qd(chain, q, qd);
    Vector3::new(spatial[0], spatial[1], spatial[5])
}

/// RNEA's two passes for the rigid bodies alone (no armature, no friction) under gravitational
/// acceleration `gravity` (m/s², base frame), with the wrench `tool_wrench` acting on the robot
/// at its tool (`[fx, fy, fz, mx, my, mz]`, base axes, about the tool frame's origin): the
/// bodies, and the spatial force `[n; f]` each body's row transmits to it from its parent, about
/// the body frame's origin in its coordinates (what moves it and everything beyond it).
fn transmitted<T: RealField + Copy>(
    chain: &Chain,
    (q, qd, qdd): (&[T], &[T], &[T]),
    gravity: Vector3<T>,
    tool_wrench: &[f64; 6],
) -> (Vec<Body<T>>, Vec<Vector6<T>>) {
    let bodies = bodies(chain, q);
    // Gravity acts on every body as if the base accelerated upwards at −gravity.
    let motions = body_motions(&bodies, qd, qdd, spatial_vector(&Vector3::zeros(), &-gravity));
    // Newton–Euler: the net force on each body, then (tool to base) what its row transmits.
    let mut forces: Vec<Vector6<T>> = bodies
        .iter()
        .zip(&motions)
        .map(|(body, motion)| {
            let momentum = body.inertia * motion.velocity;
            body.inertia * motion.acceleration + cross_force(&motion.velocity) * momentum
        })
        .collect();
    // The last body's frame is the tool frame: the load, turned into its axes, is a wrench the
    // joints need not supply.
    if let (Some(tool), Some(last)) = (row_poses(chain, q).last(), forces.last_mut()) {
        let to_tool = tool.frame.rotation.inverse();
        let [fx, fy, fz, mx, my, mz] = tool_wrench.map(nalgebra::convert::<f64, T>);
        let (force, moment) = (to_tool * Vector3::new(fx, fy, fz), to_tool * Vector3::new(mx, my, mz));
        *last -= spatial_vector(&moment, &force);
    }
    for i in (1..bodies.len()).rev() {
        let carried = bodies[i].from_parent.transpose() * forces[i];
        forces[i - 1] += carried;
    }
    (bodies, forces)
}

/// RNEA for the rigid bodies alone (no armature, no friction) under gravitational acceleration
/// `gravity` (m/s², base frame): `M_rb(q) q̈ + C(q, q̇) q̇ + g(q)`.
fn rigid_body_torques<T: RealField + Copy>(
    chain: &Chain,
    q: &[T],
    qd: &[T],
    qdd: &[T],
    gravity: Vector3<T>,
) -> DVector<T> {
    loaded_rigid_body_torques(chain, (q, qd, qdd), gravity, &[0.0; 6])
}

/// [`rigid_body_torques`] with the wrench `tool_wrench` on the robot at its tool.
fn loaded_rigid_body_torques<T: RealField + Copy>(
    chain: &Chain,
    motion: (&[T], &[T], &[T]),
    gravity: Vector3<T>,
    tool_wrench: &[f64; 6],
) -> DVector<T> {
    let (bodies, forces) = transmitted(chain, motion, gravity, tool_wrench);
    let mut torques = DVector::zeros(chain.dof());
    for (body, force) in bodies.iter().zip(&forces) {
        if let Some(joint) = &body.joint {
            torques[joint.index] = joint.axis.dot(force);
        }
    }
    torques
}

/// The reaction wrench of each joint for the motion `q`, `qd`, `qdd`, `[fx, fy, fz, mx, my, mz]`
/// (N, N·m): what the body before the joint exerts on the body after it, friction and armature
/// not included, at the origin of the joint's frame and in its axes. The joint's frame is the
/// frame of the body after the joint, at the joint: the row's own frame `i` where that is on the
/// joint ([`Row::frame_at_joint`](crate::chain::Row::frame_at_joint): Craig's frame `i`, a URDF
/// child link's frame), otherwise (standard DH) frame `i − 1` carried through the row's factors
/// up to the joint's own (`pre · joint`), whose z axis is the joint axis and whose factors after
/// it (`post`) lead to frame `i`.
pub fn joint_wrenches(chain: &Chain, q: &[f64], qd: &[f64], qdd: &[f64]) -> Vec<[f64; 6]> {
    joint_wrenches_loaded(chain, q, qd, qdd, &[0.0; 6])
}

/// [`joint_wrenches`] with a load on the robot at its tool: `tool_wrench`, `[fx, fy, fz, mx, my,
/// mz]` (N, N·m), acting *on* the robot, in the base frame's axes about the tool frame's origin
/// (a 1 N weight hanging from the tool is `[0, 0, -1, 0, 0, 0]` for gravity along −z).
pub fn joint_wrenches_loaded(
    chain: &Chain,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    tool_wrench: &[f64; 6],
) -> Vec<[f64; 6]> {
    assert_dof(chain, "q", q);
    assert_dof(chain, "qd", qd);
    assert_dof(chain, "qdd", qdd);
    let (_, forces) = transmitted(chain, (q, qd, qdd), Vector3::from(chain.gravity), tool_wrench);
    let mut wrenches = vec![[0.0; 6]; chain.dof()];
    for (((row, joint), parts), force) in chain.rows_with_joints().zip(RowParts::of_chain(chain, q)).zip(&forces) {
        if let Some(joint) = joint {
            // ᴶX*_B = (ᴮX_J)ᵀ: the force from body coordinates to the joint frame's, where that
            // is not the body's own.
            let at_joint = if row.frame_at_joint(chain.convention) {
                *force
            } else {
                motion_transform(&parts.post).transpose() * force
            };
            wrenches[joint.index] = [at_joint[3], at_joint[4], at_joint[5], at_joint[0], at_joint[1], at_joint[2]];
        }
    }
    wrenches
}

/// Joint torques (N·m, N for prismatic) for the motion `q`, `qd`, `qdd`:
/// `τ = M(q) q̈ + C(q, q̇) q̇ + g(q) + friction(q̇)`, armature included in `M`.
pub fn inverse_dynamics(chain: &Chain, q: &[f64], qd: &[f64], qdd: &[f64]) -> DVector<f64> {
    assert_dof(chain, "q", q);
    assert_dof(chain, "qd", qd);
    assert_dof(chain, "qdd", qdd);
    rigid_body_torques(chain, q, qd, qdd, Vector3::from(chain.gravity))
        + rotor_torques(chain, qdd)
        + friction(chain, qd)
}

/// The torques `k q̈` of the joints' armatures.
fn rotor_torques(chain: &Chain, qdd: &[f64]) -> DVector<f64> {
    DVector::from_iterator(chain.dof(), chain.joints().map(|joint| joint.row.armature * qdd[joint.index]))
}

/// [`inverse_dynamics`] with a load on the robot at its tool (`tool_wrench` as for
/// [`joint_wrenches_loaded`]): `τ = M q̈ + C q̇ + g + friction − Jᵀ f`, the torques that move the
/// robot while it resists the load.
pub fn inverse_dynamics_loaded(
    chain: &Chain,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    tool_wrench: &[f64; 6],
) -> DVector<f64> {
    assert_dof(chain, "q", q);
    assert_dof(chain, "qd", qd);
    assert_dof(chain, "qdd", qdd);
    let rigid = loaded_rigid_body_torques(chain, (q, qd, qdd), Vector3::from(chain.gravity), tool_wrench);
    rigid + rotor_torques(chain, qdd) + friction(chain, qd)
}

/// The gravity torques `g(q) = ∂V/∂q` (N·m, N for prismatic) at joint positions `q`.
pub fn gravity(chain: &Chain, q: &[f64]) -> DVector<f64> {
    assert_dof(chain, "q", q);
    let rest = vec![0.0; chain.dof()];
    rigid_body_torques(chain, q, &rest, &rest, Vector3::from(chain.gravity))
}

/// The Coriolis and centrifugal torques `C(q, q̇) q̇` (N·m, N for prismatic), without friction.
pub fn coriolis(chain: &Chain, q: &[f64], qd: &[f64]) -> DVector<f64> {
    assert_dof(chain, "q", q);
    assert_dof(chain, "qd", qd);
    rigid_body_torques(chain, q, qd, &vec![0.0; chain.dof()], Vector3::zeros())
}

/// The joint friction torques (N·m, N for prismatic) at joint velocities `qd`.
pub fn friction(chain: &Chain, qd: &[f64]) -> DVector<f64> {
    assert_dof(chain, "qd", qd);
    DVector::from_iterator(chain.dof(), chain.joints().map(|joint| joint.row.friction.torque(qd[joint.index])))
}

/// The joint-space mass matrix `M(q)` (kg·m², kg, kg·m mixed) by the composite-rigid-body
/// algorithm, armature on the diagonal.
pub fn mass_matrix(chain: &Chain, q: &[f64]) -> DMatrix<f64> {
    assert_dof(chain, "q", q);
    let bodies = bodies(chain, q);
    // The composite inertia of each body and everything after it, body coordinates.
    let mut composite: Vec<Matrix6<f64>> = bodies.iter().map(|body| body.inertia).collect();
    for i in (1..bodies.len()).rev() {
        let to_child = &bodies[i].from_parent;
        let carried = to_child.transpose() * composite[i] * to_child;
        composite[i - 1] += carried;
    }
    let mut mass_matrix = DMatrix::zeros(chain.dof(), chain.dof());
    for (i, body) in bodies.iter().enumerate() {
        let Some(joint) = &body.joint else { continue };
        // The force that accelerates the composite body i at unit joint acceleration, carried
        // down to each earlier joint.
        let mut force = composite[i] * joint.axis;
        mass_matrix[(joint.index, joint.index)] = joint.axis.dot(&force) + joint.armature;
        for j in (0..i).rev() {
            force = bodies[j + 1].from_parent.transpose() * force;
            if let Some(earlier) = &bodies[j].joint {
                let entry = earlier.axis.dot(&force);
                mass_matrix[(joint.index, earlier.index)] = entry;
                mass_matrix[(earlier.index, joint.index)] = entry;
            }
        }
    }
    mass_matrix
}

/// Joint accelerations `q̈ = M⁻¹ (τ − C q̇ − g − friction)` under joint torques `tau`, by a
/// Cholesky solve; `None` if `M(q)` is not positive definite.
pub fn forward_dynamics(chain: &Chain, q: &[f64], qd: &[f64], tau: &[f64]) -> Option<DVector<f64>> {
    assert_dof(chain, "tau", tau);
    let bias = inverse_dynamics(chain, q, qd, &vec![0.0; chain.dof()]);
    let cholesky = mass_matrix(chain, q).cholesky()?;
    Some(cholesky.solve(&(DVector::from_column_slice(tau) - bias)))
}

/// The derivatives of [`inverse_dynamics`] at a motion: `(∂τ/∂q, ∂τ/∂q̇)`, row `i`, column `j`
/// the derivative of `τᵢ` by `qⱼ` (by `q̇ⱼ`).
///
/// Exact, by forward-mode automatic differentiation: the RNEA run once per joint variable and
/// per argument on dual numbers (`num_dual::Dual64`), that variable seeded with derivative 1;
/// the torques' derivative parts are a column. The armature's `k q̈` depends on neither; viscous
/// friction adds its coefficient to `∂τ/∂q̇`'s diagonal, and Coulomb friction, constant away from
/// `q̇ = 0`, adds nothing (at `q̇ = 0` too, as the generated code).
pub fn inverse_dynamics_derivatives(chain: &Chain, q: &[f64], qd: &[f64], qdd: &[f64]) -> (DMatrix<f64>, DMatrix<f64>) {
    assert_dof(chain, "q", q);
    assert_dof(chain, "qd", qd);
    assert_dof(chain, "qdd", qdd);
    let n = chain.dof();
    let constant = |x: &[f64]| -> Vec<Dual64> { x.iter().map(|&v| Dual64::from(v)).collect() };
    let seeded = |x: &[f64], j: usize| -> Vec<Dual64> {
        x.iter().enumerate().map(|(k, &v)| Dual64::new(v, if k == j { 1.0 } else { 0.0 })).collect()
    };
    let gravity = Vector3::from(chain.gravity).map(Dual64::from);
    let (at_q, at_qd, at_qdd) = (constant(q), constant(qd), constant(qdd));
    let (mut by_q, mut by_qd) = (DMatrix::zeros(n, n), DMatrix::zeros(n, n));
    for j in 0..n {
        let tau = rigid_body_torques(chain, &seeded(q, j), &at_qd, &at_qdd, gravity);
        by_q.set_column(j, &tau.map(|t| t.eps));
        let tau = rigid_body_torques(chain, &at_q, &seeded(qd, j), &at_qdd, gravity);
        by_qd.set_column(j, &tau.map(|t| t.eps));
    }
    for joint in chain.joints() {
        by_qd[(joint.index, joint.index)] += joint.row.friction.viscous;
    }
    (by_q, by_qd)
}

/// The derivatives of [`forward_dynamics`] under torques `tau`: `(∂q̈/∂q, ∂q̈/∂q̇, M⁻¹)`, as
/// `∂q̈/∂x = −M⁻¹ ∂τ/∂x` at `q̈ = forward_dynamics(q, q̇, τ)` ([`inverse_dynamics_derivatives`]
/// there, `M⁻¹` from the Cholesky factor of [`mass_matrix`]); `None` if `M(q)` is not positive
/// definite.
pub fn forward_dynamics_derivatives(
    chain: &Chain,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
) -> Option<(DMatrix<f64>, DMatrix<f64>, DMatrix<f64>)> {
    let qdd = forward_dynamics(chain, q, qd, tau)?;
    let inverse = mass_matrix(chain, q).cholesky()?.inverse();
    let (by_q, by_qd) = inverse_dynamics_derivatives(chain, q, qd, qdd.as_slice());
    Some((-&inverse * by_q, -&inverse * by_qd, inverse))
}

/// The kinetic energy (J) at joint positions `q` and velocities `qd`: `½ Σ vᵢᵀ Iᵢ vᵢ` over the
/// bodies plus `½ Σ armature · q̇²` over the joints.
pub fn kinetic_energy(chain: &Chain, q: &[f64], qd: &[f64]) -> f64 {
    assert_dof(chain, "q", q);
    assert_dof(chain, "qd", qd);
    let bodies = bodies(chain, q);
    let rest = vec![0.0; chain.dof()];
    let motions = body_motions(&bodies, qd, &rest, Vector6::zeros());
    let of_bodies: f64 = bodies
        .iter()
        .zip(&motions)
        .map(|(body, motion)| 0.5 * motion.velocity.dot(&(body.inertia * motion.velocity)))
        .sum();
    let of_rotors: f64 = chain
        .joints()
        .map(|joint| {
            let rate = qd[joint.index];
            0.5 * joint.row.armature * rate * rate
        })
        .sum();
    of_bodies + of_rotors
}

/// The potential energy (J) in the gravity field at joint positions `q`:
/// `V = −Σ mᵢ gravityᵀ p_com,i`, zero with every body at the base origin.
pub fn potential_energy(chain: &Chain, q: &[f64]) -> f64 {
    assert_dof(chain, "q", q);
    let gravity = Vector3::from(chain.gravity);
    chain
        .rows
        .iter()
        .zip(row_poses(chain, q))
        .filter_map(|(row, pose)| {
            let link = row.link.as_ref()?;
            let com_in_base = pose.frame * Point3::from(link.com);
            Some(-link.mass * gravity.dot(&com_in_base.coords))
        })
        .sum()
}
