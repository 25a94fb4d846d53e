//! Generic reference algorithms for a [`Chain`]: forward kinematics, the geometric Jacobian,
//! the recursive Newton–Euler inverse dynamics (RNEA), the composite-rigid-body mass matrix
//! (CRBA), energies and the planarity check.
//!
//! They are written for clarity, not speed, and every generated function is checked against
//! them. The dynamics use spatial (6-D) vectors after Featherstone, *Rigid Body Dynamics
//! Algorithms* (2008), so nothing here assumes the chain is planar except [`check_planar`],
//! [`pose2`] and the planar rows of [`jacobian`].
//!
//! Kinematics, spatial and planar:
//!
//! | spatial (any chain)                          | planar (a planar chain's API)          |
//! |----------------------------------------------|----------------------------------------|
//! | [`tool_frame`]: the tool frame, a [`Pose3`]  | [`tool_pose`]: a [`Pose2`]             |
//! | [`link_frames`]: every row's frame, [`Pose3`]s | [`pose2`] of each                    |
//! | [`tool_transform`]: `0T_tool`, 4×4           |                                        |
//! | [`spatial_jacobian`]: 6 × dof, rows `vx, vy, vz, ωx, ωy, ωz` | [`jacobian`]: 3 × dof, rows `vx, vy, ωz` |
//! | [`spatial_jacobian_dot_qd`]: `J̇ q̇`, 6 rows  | [`jacobian_dot_qd`]: `J̇ q̇`, 3 rows     |
//!
//! The derivatives of the dynamics, [`inverse_dynamics_derivatives`] and
//! [`forward_dynamics_derivatives`], are exact: the same RNEA run on dual numbers.
//!
//! Both Jacobians are the tool frame origin's velocity and the tool frame's angular velocity in
//! the base frame, per unit joint velocity.
//!
//! [`Pose3`]: crate::Pose3
//! [`Pose2`]: crate::Pose2
//!
//! # Model
//! Every row is its own body, attached to frame `i` (the frame after the row); a fixed row is a
//! body on a zero-DOF joint, a row without [`Row::link`] a massless body. Each row's transform,
//! the product of its four [`Row::factors`], is split at the factor its joint variable adds to:
//! `pre · joint(q) · post`, where `joint(q)` is that factor with `q` added (`Rz(θ + q)` or
//! `Tz(d + q)`) and `pre`, `post` are the constant factors before and after it (a fixed row is
//! all `pre`). For example a standard revolute row is `I · Rz(θ + q) · Tz(d) Tx(a) Rx(α)`, a
//! modified prismatic one `Rx(α) Tx(a) Rz(θ) · Tz(d + q) · I`.
//!
//! The joint axis is the z axis of the frame after the joint part. Joint variables are indexed
//! in row order, skipping fixed rows ([`Chain::joints`]).
//!
//! ```
//! use eomgen_runtime::chain::{Api, Chain, Convention, Dh, JointKind, Row};
//! use eomgen_runtime::geometry::Shape;
//! use eomgen_runtime::reference;
//!
//! // A thin rod 0.5 m long and 2 kg on a revolute joint; its standard DH frame sits at its tip.
//! let rod = Shape::Rod { length: 0.5 }.body(2.0, [-0.25, 0.0, 0.0]);
//! let row = Row { link: Some(rod), ..Row::new(JointKind::Revolute, Dh { a: 0.5, ..Dh::default() }) };
//! let chain =
//!     Chain { name: "rod".into(), convention: Convention::Standard, gravity: [0.0, -9.81, 0.0], rows: vec![row], api: Api::Planar };
//! assert!(reference::check_planar(&chain).is_ok());
//!
//! let q = [0.3];
//! let tool = reference::tool_pose(&chain, &q);
//! assert!((tool.x - 0.5 * q[0].cos()).abs() < 1e-15 && (tool.y - 0.5 * q[0].sin()).abs() < 1e-15);
//! // The same frame in space, and the 6-row Jacobian: the tip moves in x–y, turning about z.
//! assert_eq!(reference::tool_frame(&chain, &q).position[0], tool.x);
//! let jacobian = reference::spatial_jacobian(&chain, &q);
//! let (vz, omega) = (jacobian[(2, 0)], [jacobian[(3, 0)], jacobian[(4, 0)], jacobian[(5, 0)]]);
//! assert!(vz.abs() < 1e-15 && omega[0].abs() < 1e-15 && omega[1].abs() < 1e-15 && (omega[2] - 1.0).abs() < 1e-15);
//! // About the joint: M = m l²/3, g(q) = m g (l/2) cos q.
//! assert!((reference::mass_matrix(&chain, &q)[(0, 0)] - 2.0 * 0.25 / 3.0).abs() < 1e-15);
//! assert!((reference::gravity(&chain, &q)[0] - 2.0 * 9.81 * 0.25 * q[0].cos()).abs() < 1e-14);
//! // Inverse and forward dynamics undo each other.
//! let tau = reference::inverse_dynamics(&chain, &q, &[1.0], &[2.0]);
//! let qdd = reference::forward_dynamics(&chain, &q, &[1.0], tau.as_slice()).unwrap();
//! assert!((qdd[0] - 2.0).abs() < 1e-13);
//! ```
//!
//! # Panics
//! Every function that takes joint-space slices (`q`, `qd`, `qdd`, `tau`) panics if a slice's
//! length differs from [`Chain::dof`].
//!
//! [`Row::link`]: crate::chain::Row::link
//! [`Row::factors`]: crate::chain::Row::factors
//! [`Convention::Standard`]: crate::chain::Convention::Standard
//! [`Convention::Modified`]: crate::chain::Convention::Modified

mod dynamics;
mod kinematics;
mod planarity;
mod spatial;

pub use dynamics::{
    coriolis, forward_dynamics, forward_dynamics_derivatives, friction, gravity, inverse_dynamics,
    inverse_dynamics_derivatives, inverse_dynamics_loaded, jacobian_dot_qd, joint_wrenches, joint_wrenches_loaded,
    kinetic_energy, mass_matrix, potential_energy, spatial_jacobian_dot_qd,
};
pub use kinematics::{
    jacobian, link_frames, pose2, row_transforms, spatial_jacobian, tool_frame, tool_pose, tool_transform,
};
pub use planarity::{NotPlanar, check_planar};

use crate::chain::Chain;

/// Panics unless `values` (named `name` in the message) has one entry per joint variable.
fn assert_dof(chain: &Chain, name: &str, values: &[f64]) {
    assert_eq!(
        values.len(),
        chain.dof(),
        "`{name}` has {} values but chain `{}` has {} joint variables",
        values.len(),
        chain.name,
        chain.dof()
    );
}
