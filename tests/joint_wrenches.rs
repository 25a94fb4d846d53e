//! `joint_wrenches` checked against what it must be, independently of any recursion: at rest
//! every joint carries the weight of everything beyond it (force and moment summed from the
//! bodies' masses and centres of mass placed by forward kinematics), and in any motion its
//! component along the joint is `inverse_dynamics` less friction and armature. On random planar
//! and spatial chains (both conventions, prismatic and fixed rows) and every bundled robot,
//! through the derived graphs. The comparison with the reference's RNEA is in the cross-checks
//! (`tests/common`'s `against_reference`).

mod common;

use approx::assert_relative_eq;
use common::{bundled_robots, random_chain, random_spatial_chain, random_state};
use eomgen_codegen::internal::{Generated, Symbolic};
use eomgen_runtime::chain::{Chain, Factor, Variable};
use eomgen_runtime::reference;
use nalgebra::{Isometry3, Point3, Vector3};
use rand::SeedableRng;
use rand::rngs::SmallRng;

const SEED: u64 = 0x3d0f_1a5e;
const CHAINS: usize = 40;

/// Base → each joint's frame (z along its axis, moving with the body after it): the rows
/// before it, then its own row's factors up to and including the one its variable adds to.
fn joint_frames(chain: &Chain, q: &[f64]) -> Vec<Isometry3<f64>> {
    let mut row_frame = Isometry3::identity();
    let mut frames = Vec::new();
    for (row, joint) in chain.rows_with_joints() {
        let (factors, moving) = row.factors(chain.convention);
        for (k, &factor) in factors.iter().enumerate() {
            let moved = match (joint.as_ref().filter(|_| Some(k) == moving), factor) {
                (Some(joint), Factor::RotZ(theta)) => Factor::RotZ(theta + q[joint.index]),
                (Some(joint), Factor::TransZ(d)) => Factor::TransZ(d + q[joint.index]),
                (_, factor) => factor,
            };
            row_frame *= moved.isometry();
            if joint.is_some() && Some(k) == moving {
                frames.push(row_frame);
            }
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
        .map(|(joint, frame)| {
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
    let mut rng = SmallRng::seed_from_u64(SEED);
    let mut chains: Vec<Chain> = (0..CHAINS).map(|_| random_chain(&mut rng)).collect();
    chains.extend((0..CHAINS).map(|_| random_spatial_chain(&mut rng)));
    chains.extend(bundled_robots().iter().map(|path| eomgen_codegen::load(path).unwrap_or_else(|e| panic!("{e}"))));
    chains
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
        for joint in chain.joints() {
            let wrench = &wrenches[6 * joint.index..6 * joint.index + 6];
            let along = match joint.variable {
                Variable::Angle => wrench[5],
                Variable::Displacement => wrench[2],
            };
            let rigid = tau[joint.index] - friction[joint.index] - joint.row.armature * qdd[joint.index];
            assert_relative_eq!(along, rigid, epsilon = 1e-10, max_relative = 1e-10);
            worst = worst.max((along - rigid).abs() / rigid.abs().max(1.0));
        }
    }
    println!("joint wrenches along the joints: worst error {worst:.2e} of the torque (or 1)");
}
