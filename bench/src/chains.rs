//! The benchmarks' chains built from a formula rather than written by hand: the planar revolute
//! chains, and a generic spatial one.
//!
//! Shared by `build.rs` (which writes each as a description file and generates it) and the
//! library (the textbook formula uses the same constants). Chain `n` has `n` standard-DH
//! revolute rows in the x–y plane: link `i` (from 0) is a thin rod of length [`length`]`(i)` and
//! mass [`mass`]`(i)` with its centre of mass mid-link (`com = [-a/2, 0, 0]`) and inertia
//! `m a² / 12` about its centre; every joint has the same friction and armature; gravity is
//! `[0, -9.81, 0]`. The spatial chain ([`spatial_chain`]) is the generic arm whose constants
//! nothing folds but its right angles.

use eomgen_runtime::chain::{Api, Chain, Convention, Dh, Friction, JointKind, Row};
use eomgen_runtime::geometry::MassProperties;

/// The chain lengths the benchmarks compare at.
pub const LENGTHS: [usize; 7] = [1, 2, 3, 4, 6, 8, 12];

/// Gravitational acceleration, m/s², along −y of the base frame.
pub const GRAVITY: f64 = 9.81;
/// Viscous friction of every joint, N·m·s/rad.
pub const VISCOUS: f64 = 0.05;
/// Coulomb friction of every joint, N·m.
pub const COULOMB: f64 = 0.02;
/// Reflected rotor inertia of every joint, kg·m².
pub const ARMATURE: f64 = 0.001;

/// Link `i`'s length (DH `a`), m: 0.30, 0.32, … 0.38, repeating.
pub const fn length(i: usize) -> f64 {
    0.3 + 0.02 * (i % 5) as f64
}

/// Link `i`'s mass, kg: 1.50, 1.46, … 1.14, repeating.
pub const fn mass(i: usize) -> f64 {
    1.5 - 0.04 * (i % 10) as f64
}

/// Link `i`'s moment of inertia about its centre of mass, kg·m², a thin rod: `m a² / 12`.
pub const fn rod_inertia(i: usize) -> f64 {
    mass(i) * length(i) * length(i) / 12.0
}

/// The module (and description) name of chain `n`: `chain_n3`.
pub fn name(n: usize) -> String {
    format!("chain_n{n}")
}

/// The planar revolute chain of `n` links.
pub fn planar_chain(n: usize) -> Chain {
    let rows = (0..n)
        .map(|i| {
            let a = length(i);
            let rod = rod_inertia(i);
            Row {
                friction: Friction { viscous: VISCOUS, coulomb: COULOMB },
                armature: ARMATURE,
                link: Some(MassProperties {
                    mass: mass(i),
                    com: [-a / 2.0, 0.0, 0.0],
                    inertia: [0.0, rod, rod, 0.0, 0.0, 0.0],
                }),
                ..Row::new(JointKind::Revolute, Dh { a, ..Dh::default() })
            }
        })
        .collect();
    Chain { name: name(n), convention: Convention::Standard, gravity: [0.0, -GRAVITY, 0.0], rows, api: Api::Planar }
}

/// The module (and description) name of the generic spatial chain of `n` joints: `spatial_n7`.
pub fn spatial_name(n: usize) -> String {
    format!("spatial_n{n}")
}

/// A generic spatial arm of `n` revolute joints, standard DH: the twists alternate `±π/2`, as an
/// arm's do; every `a` and `d` differs and none is zero; each body has its centre of mass off
/// every axis and a full inertia tensor (products of inertia too), so that nothing folds but the
/// right angles. Friction and armature as the planar chains'; gravity `[0, 0, −9.81]`.
pub fn spatial_chain(n: usize) -> Chain {
    let rows = (0..n)
        .map(|i| {
            let k = i as f64;
            let alpha = if i % 2 == 0 { core::f64::consts::FRAC_PI_2 } else { -core::f64::consts::FRAC_PI_2 };
            let mass = 3.0 - 0.3 * k;
            Row {
                friction: Friction { viscous: VISCOUS, coulomb: COULOMB },
                armature: ARMATURE,
                link: Some(MassProperties {
                    mass,
                    com: [-0.02 - 0.005 * k, 0.015 + 0.002 * k, -0.03 + 0.004 * k],
                    // ixx, iyy, izz, ixy, ixz, iyz about the centre of mass: positive definite.
                    inertia: [0.02, 0.018, 0.012, 0.001, -0.0008, 0.0005].map(|x| x * mass / 3.0),
                }),
                ..Row::new(JointKind::Revolute, Dh { a: 0.05 + 0.03 * k, alpha, d: 0.12 - 0.01 * k, theta: 0.0 })
            }
        })
        .collect();
    Chain {
        name: spatial_name(n),
        convention: Convention::Standard,
        gravity: [0.0, 0.0, -GRAVITY],
        rows,
        api: Api::Spatial,
    }
}
