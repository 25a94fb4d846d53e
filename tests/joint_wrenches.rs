//! `joint_wrenches` and the `_loaded` entries checked against what they must be, independently
//! of any recursion: at rest every joint carries the weight of everything beyond it (force and
//! moment summed from the bodies' masses and centres of mass placed by forward kinematics); in
//! any motion every body moves as Newton and Euler say under the wrenches of its two joints
//! (its accelerations from the joint axes alone, `J q̈ + J̇ q̇`), with a load at the tool or
//! without; a wrench's component along its joint is `inverse_dynamics` less friction and
//! armature; a load at the tool adds `−Jᵀ f` to the torques, and a pure force is the weight of a
//! point mass at the tool. On random planar and spatial chains (both conventions, prismatic and
//! fixed rows) and every bundled robot, through the derived graphs. The comparison with the
//! reference's RNEA is in the cross-checks (`tests/common`'s `against_reference`).

mod common;

use approx::assert_relative_eq;
use common::{random_and_bundled_chains, random_state};
use eomgen_codegen::internal::{Generated, Symbolic};
use eomgen_runtime::chain::{Chain, Factor, Variable};
use eomgen_runtime::geometry::MassProperties;
use eomgen_runtime::reference;
use nalgebra::{Isometry3, Matrix3, Point3, Vector3};
use rand::rngs::SmallRng;
use rand::{Rng, SeedableRng};

const SEED: u64 = 0x3d0f_1a5e;
const CHAINS: usize = 40;

/// Base → each joint's frame, where its wrench is reported, and its axis in the base frame: the
/// rows before it, then its own row's factors up to and including the one its variable adds to
/// (the axis is that frame's z), and the rest of the row where the row's own frame is on the
/// joint ([`Row::frame_at_joint`](eomgen_runtime::chain::Row::frame_at_joint): modified DH, URDF).
fn joint_frames(chain: &Chain, q: &[f64]) -> Vec<(Isometry3<f64>, Vector3<f64>)> {
    let mut row_frame = Isometry3::identity();
    let mut frames = Vec::new();
    for (row, joint) in chain.rows_with_joints() {
        let (factors, moving) = row.factors(chain.convention);
        let mut axis = None;
        for (k, &factor) in factors.iter().enumerate() {
            let moved = match (joint.as_ref().filter(|_| Some(k) == moving), factor) {
                (Some(joint), Factor::RotZ(theta)) => Factor::RotZ(theta + q[joint.index]),
                (Some(joint), Factor::TransZ(d)) => Factor::TransZ(d + q[joint.index]),
                (_, factor) => factor,
            };
            row_frame *= moved.isometry();
            if let Some(joint) = joint.as_ref().filter(|_| Some(k) == moving) {
                // A screw advances along the axis it turns about.
                if let Variable::Screw { pitch } = joint.variable {
                    row_frame *= Factor::TransZ(pitch * q[joint.index]).isometry();
                }
                axis = Some(row_frame.rotation * Vector3::z());
                if !row.frame_at_joint(chain.convention) {
                    frames.push((row_frame, row_frame.rotation * Vector3::z()));
                }
            }
        }
        if let Some(axis) = axis.filter(|_| row.frame_at_joint(chain.convention)) {
            frames.push((row_frame, axis));
        }
    }
    frames
}

/// Each row's link as `(row index, mass, centre of mass in the base frame)`.
fn masses(chain: &Chain, q: &[f64]) -> Vec<(usize, f64, Point3<f64>)> {
    let frames = reference::link_frames(chain, q);
    chain
        .rows
        .iter()
        .zip(frames)
        .enumerate()
        .filter_map(|(i, (row, frame))| {
            let link = row.link.as_ref()?;
            let rotation = nalgebra::Matrix3::from_fn(|r, c| frame.rotation[r][c]);
            let com = Vector3::from(frame.position) + rotation * Vector3::from(link.com);
            Some((i, link.mass, Point3::from(com)))
        })
        .collect()
}

/// The wrench `[fx, fy, fz, mx, my, mz]` each joint carries at rest: minus the weight of every
/// link from its row on, and minus that weight's moment about the joint frame's origin, in the
/// joint frame's axes.
fn static_wrenches(chain: &Chain, q: &[f64]) -> Vec<[f64; 6]> {
    let gravity = Vector3::from(chain.gravity);
    let links = masses(chain, q);
    chain
        .joints()
        .zip(joint_frames(chain, q))
        .map(|(joint, (frame, _))| {
            let origin = Point3::from(frame.translation.vector);
            let (mut force, mut moment) = (Vector3::zeros(), Vector3::zeros());
            for &(_, mass, com) in links.iter().filter(|(row, ..)| *row >= joint.row_index) {
                let weight = mass * gravity;
                force -= weight;
                moment -= (com - origin).cross(&weight);
            }
            let (f, n) = (frame.rotation.inverse() * force, frame.rotation.inverse() * moment);
            [f.x, f.y, f.z, n.x, n.y, n.z]
        })
        .collect()
}

/// The chains checked: random planar and spatial ones, then the bundled robots.
fn chains() -> Vec<Chain> {
    random_and_bundled_chains(SEED, CHAINS)
}

#[test]
fn at_rest_every_joint_carries_the_weight_beyond_it() {
    let mut rng = SmallRng::seed_from_u64(SEED ^ 1);
    let mut worst: f64 = 0.0;
    for chain in chains() {
        let symbolic = Symbolic::of(&chain, [Generated::JointWrenches]);
        let n = chain.dof();
        for _ in 0..3 {
            let (q, ..) = random_state(&mut rng, n);
            let zero = vec![0.0; n];
            let got = symbolic.call(Generated::JointWrenches, &q, &zero, &zero);
            let expected: Vec<f64> = static_wrenches(&chain, &q).concat();
            let scale = expected.iter().fold(1e-3_f64, |m, x| m.max(x.abs()));
            for (&g, &e) in got.iter().zip(&expected) {
                assert_relative_eq!(g, e, epsilon = 1e-12 * scale, max_relative = 1e-12);
                worst = worst.max((g - e).abs() / scale);
            }
        }
    }
    println!("joint wrenches at rest: worst error {worst:.2e} of the largest component");
}

#[test]
fn along_its_joint_a_wrench_is_the_torque_without_friction_and_armature() {
    let mut rng = SmallRng::seed_from_u64(SEED ^ 2);
    let mut worst: f64 = 0.0;
    for chain in chains() {
        let symbolic = Symbolic::of(&chain, [Generated::JointWrenches, Generated::InverseDynamics]);
        let (q, qd, qdd) = random_state(&mut rng, chain.dof());
        let wrenches = symbolic.call(Generated::JointWrenches, &q, &qd, &qdd);
        let tau = symbolic.call(Generated::InverseDynamics, &q, &qd, &qdd);
        let friction = reference::friction(&chain, &qd);
        for (joint, (frame, axis)) in chain.joints().zip(joint_frames(&chain, &q)) {
            let wrench = &wrenches[6 * joint.index..6 * joint.index + 6];
            // The axis in the joint's frame: z, or a URDF joint's `axis`.
            let axis = frame.rotation.inverse() * axis;
            let (force, moment) =
                (Vector3::new(wrench[0], wrench[1], wrench[2]), Vector3::new(wrench[3], wrench[4], wrench[5]));
            let along = match joint.variable {
                Variable::Angle => moment.dot(&axis),
                Variable::Displacement => force.dot(&axis),
                Variable::Screw { pitch } => moment.dot(&axis) + pitch * force.dot(&axis),
            };
            let rigid = tau[joint.index] - friction[joint.index] - joint.row.armature * qdd[joint.index];
            assert_relative_eq!(along, rigid, epsilon = 1e-10, max_relative = 1e-10);
            worst = worst.max((along - rigid).abs() / rigid.abs().max(1.0));
        }
    }
    println!("joint wrenches along the joints: worst error {worst:.2e} of the torque (or 1)");
}

/// A random load at the tool, `[fx, fy, fz, mx, my, mz]` (N, N·m).
fn random_wrench(rng: &mut impl Rng) -> [f64; 6] {
    std::array::from_fn(|_| rng.gen_range(-2.0..2.0))
}

#[test]
fn a_load_at_the_tool_adds_minus_jacobian_transpose_times_the_load_to_the_torques() {
    let mut rng = SmallRng::seed_from_u64(SEED ^ 3);
    let mut worst: f64 = 0.0;
    for chain in chains() {
        let symbolic = Symbolic::of(&chain, [Generated::InverseDynamics, Generated::InverseDynamicsLoaded]);
        let (q, qd, qdd) = random_state(&mut rng, chain.dof());
        let wrench = random_wrench(&mut rng);
        let free = symbolic.call(Generated::InverseDynamics, &q, &qd, &qdd);
        let loaded = symbolic.call_loaded(Generated::InverseDynamicsLoaded, &q, &qd, &qdd, &wrench);
        let jacobian = reference::spatial_jacobian(&chain, &q);
        for (i, (l, f)) in loaded.iter().zip(&free).enumerate() {
            let jt_f: f64 = (0..6).map(|row| jacobian[(row, i)] * wrench[row]).sum();
            let scale = f.abs().max(jt_f.abs()).max(1.0);
            assert_relative_eq!(l - f, -jt_f, epsilon = 1e-12 * scale, max_relative = 1e-12);
            worst = worst.max(((l - f) + jt_f).abs() / scale);
        }
    }
    println!("loaded − free torques against −Jᵀ f: worst error {worst:.2e} of the torque (or 1)");
}

#[test]
fn a_pure_force_at_the_tool_is_the_weight_of_a_point_mass_there() {
    let mut rng = SmallRng::seed_from_u64(SEED ^ 4);
    let mut worst: f64 = 0.0;
    for chain in chains() {
        // The seed paper's load: 1 N of weight, a point mass of 1 N / |g| at the tool's origin
        // (0.102 kg at 9.81 m/s²), on the last row, whose frame is the tool frame.
        let g = Vector3::from(chain.gravity);
        if g.norm() == 0.0 {
            continue;
        }
        let point = MassProperties { mass: 1.0 / g.norm(), ..MassProperties::default() };
        let mut carrying = chain.clone();
        let last = carrying.rows.last_mut().expect("a chain has rows");
        last.link = Some(last.link.map_or(point, |link| link.combine(&point)));
        let (q, ..) = random_state(&mut rng, chain.dof());
        let zero = vec![0.0; chain.dof()];
        let weight = point.mass * g;
        let wrench = [weight.x, weight.y, weight.z, 0.0, 0.0, 0.0];
        let loaded = Symbolic::of(&chain, [Generated::InverseDynamicsLoaded]).call_loaded(
            Generated::InverseDynamicsLoaded,
            &q,
            &zero,
            &zero,
            &wrench,
        );
        let with_mass = Symbolic::of(&carrying, [Generated::InverseDynamics]);
        let expected = with_mass.call(Generated::InverseDynamics, &q, &zero, &zero);
        for (l, e) in loaded.iter().zip(&expected) {
            assert_relative_eq!(l, e, epsilon = 1e-12 * e.abs().max(1.0), max_relative = 1e-12);
            worst = worst.max((l - e).abs() / e.abs().max(1.0));
        }
    }
    println!("a 1 N force against a point mass of its weight: worst error {worst:.2e} of the torque (or 1)");
}

/// Joint `k`'s axis in the base frame, the origin of its frame (on the axis), whether it turns, and how far it
/// slides along the axis per unit of its variable (1 prismatic, the pitch helical, 0 revolute).
struct Axis {
    z: Vector3<f64>,
    origin: Vector3<f64>,
    turns: bool,
    advance: f64,
}

/// The joint axes at `q`, from the joint frames of forward kinematics.
fn axes(chain: &Chain, q: &[f64]) -> Vec<Axis> {
    chain
        .joints()
        .zip(joint_frames(chain, q))
        .map(|(joint, (frame, z))| Axis {
            z,
            origin: frame.translation.vector,
            turns: joint.variable.is_angle(),
            advance: match joint.variable {
                Variable::Angle => 0.0,
                Variable::Displacement => 1.0,
                Variable::Screw { pitch } => pitch,
            },
        })
        .collect()
}

/// The motion of the body after joint `k` at joint velocities `qd` and accelerations `qdd`,
/// base frame, from the joint axes alone: its angular velocity `Σ zᵢ q̇ᵢ` and acceleration
/// `Σ zᵢ q̈ᵢ + żᵢ q̇ᵢ` (`żᵢ = ωᵢ₋₁ × zᵢ`, the axis riding on the body before it), and a point
/// `c` of it moving with `v = J_c q̇`, `a = J_c q̈ + J̇_c q̇`.
struct BodyMotion<'a> {
    axes: &'a [Axis],
    qd: &'a [f64],
    qdd: &'a [f64],
}

impl BodyMotion<'_> {
    /// ω of the body after joint `k` (`None`: the base).
    fn omega(&self, k: Option<usize>) -> Vector3<f64> {
        let Some(k) = k else { return Vector3::zeros() };
        self.axes[..=k].iter().zip(self.qd).filter(|(axis, _)| axis.turns).map(|(axis, &qd)| axis.z * qd).sum()
    }

    /// `żᵢ`.
    fn axis_rate(&self, i: usize) -> Vector3<f64> {
        self.omega(i.checked_sub(1)).cross(&self.axes[i].z)
    }

    /// ω̇ of the body after joint `k`.
    fn omega_rate(&self, k: usize) -> Vector3<f64> {
        (0..=k)
            .filter(|&i| self.axes[i].turns)
            .map(|i| self.axes[i].z * self.qdd[i] + self.axis_rate(i) * self.qd[i])
            .sum()
    }

    /// The velocity of the point `c` moving with the body after joint `k` (`None`: the base).
    fn velocity(&self, k: Option<usize>, c: Vector3<f64>) -> Vector3<f64> {
        let Some(k) = k else { return Vector3::zeros() };
        (0..=k)
            .map(|i| {
                let axis = &self.axes[i];
                let swing = if axis.turns { axis.z.cross(&(c - axis.origin)) } else { Vector3::zeros() };
                (swing + axis.z * axis.advance) * self.qd[i]
            })
            .sum()
    }

    /// The acceleration of the point `c` moving with the body after joint `k`.
    fn acceleration(&self, k: usize, c: Vector3<f64>) -> Vector3<f64> {
        let v = self.velocity(Some(k), c);
        (0..=k)
            .map(|i| {
                let axis = &self.axes[i];
                let z_rate = self.axis_rate(i);
                let slide = (axis.z * self.qdd[i] + z_rate * self.qd[i]) * axis.advance;
                if axis.turns {
                    // The point of the body before the joint at the joint's origin (which a
                    // helical joint moves along z, so that it leaves `z × lever` as it is).
                    let origin_rate = self.velocity(i.checked_sub(1), axis.origin);
                    let lever = c - axis.origin;
                    axis.z.cross(&lever) * self.qdd[i]
                        + (z_rate.cross(&lever) + axis.z.cross(&(v - origin_rate))) * self.qd[i]
                        + slide
                } else {
                    slide
                }
            })
            .sum()
    }
}

#[test]
fn every_body_moves_as_newton_and_euler_say_under_its_joints_wrenches() {
    let mut rng = SmallRng::seed_from_u64(SEED ^ 5);
    let mut worst: f64 = 0.0;
    for chain in chains() {
        let symbolic = Symbolic::of(&chain, [Generated::JointWrenchesLoaded]);
        let n = chain.dof();
        let (q, qd, qdd) = random_state(&mut rng, n);
        let wrench = if rng.gen_bool(0.5) { random_wrench(&mut rng) } else { [0.0; 6] };
        let got = symbolic.call_loaded(Generated::JointWrenchesLoaded, &q, &qd, &qdd, &wrench);
        let frames = joint_frames(&chain, &q);
        let axes = axes(&chain, &q);
        let motion = BodyMotion { axes: &axes, qd: &qd, qdd: &qdd };
        // Each joint's wrench in the base frame's axes, about its frame's origin.
        let in_base: Vec<(Vector3<f64>, Vector3<f64>)> = frames
            .iter()
            .enumerate()
            .map(|(k, (frame, _))| {
                let w = &got[6 * k..6 * k + 6];
                (frame.rotation * Vector3::new(w[0], w[1], w[2]), frame.rotation * Vector3::new(w[3], w[4], w[5]))
            })
            .collect();
        let gravity = Vector3::from(chain.gravity);
        let link_frames = reference::link_frames(&chain, &q);
        let tool = Vector3::from(reference::tool_frame(&chain, &q).position);
        let joints: Vec<_> = chain.joints().collect();
        for (k, joint) in joints.iter().enumerate() {
            let origin = axes[k].origin;
            let (omega, omega_rate) = (motion.omega(Some(k)), motion.omega_rate(k));
            // What the body after joint k (its rows up to the next joint) needs, about `origin`.
            let rows = joint.row_index..joints.get(k + 1).map_or(chain.rows.len(), |next| next.row_index);
            let (mut force, mut moment) = (Vector3::zeros(), Vector3::zeros());
            for row in rows {
                let Some(link) = &chain.rows[row].link else { continue };
                let frame = &link_frames[row];
                let rotation = Matrix3::from_fn(|r, c| frame.rotation[r][c]);
                let com = Vector3::from(frame.position) + rotation * Vector3::from(link.com);
                let inertia = rotation * Matrix3::from_fn(|r, c| link.tensor()[r][c]) * rotation.transpose();
                let net = link.mass * (motion.acceleration(k, com) - gravity);
                force += net;
                moment += inertia * omega_rate + omega.cross(&(inertia * omega)) + (com - origin).cross(&net);
            }
            // What it gets: joint k's wrench, minus what it passes to joint k + 1, plus the load.
            let (mut applied_f, mut applied_n) = in_base[k];
            if let Some(&(f, n)) = in_base.get(k + 1) {
                applied_f -= f;
                applied_n -= n + (axes[k + 1].origin - origin).cross(&f);
            } else {
                let (f, m) =
                    (Vector3::new(wrench[0], wrench[1], wrench[2]), Vector3::new(wrench[3], wrench[4], wrench[5]));
                applied_f += f;
                applied_n += m + (tool - origin).cross(&f);
            }
            // The balance subtracts the two joints' wrenches: it is judged against their size.
            let carried = got.iter().fold(1e-3_f64, |m, x| m.max(x.abs()));
            let scale = [force, moment].iter().fold(carried, |m, v| m.max(v.amax()));
            for (needed, got) in [(force, applied_f), (moment, applied_n)] {
                for (a, b) in needed.iter().zip(got.iter()) {
                    assert_relative_eq!(a, b, epsilon = 1e-12 * scale, max_relative = 1e-12);
                    worst = worst.max((a - b).abs() / scale);
                }
            }
        }
    }
    println!("each body's Newton–Euler balance: worst error {worst:.2e} of its largest force or moment");
}
