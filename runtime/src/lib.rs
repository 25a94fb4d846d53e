//! What eomgen-generated code and its users depend on.
//!
//! Without features this crate is `#![no_std]` and holds only the small types and traits the
//! generated modules use ([`Pose2`], [`Pose3`], [`Kinematics`], [`Dynamics`], [`Derivatives`]), the scalar
//! shim ([`Real`]) and the lanes of their batch forms ([`lanes`]), with the simulation,
//! trajectory and control code built on them. The
//! `nalgebra` feature (`no_std` too) converts [`Pose3`] to and from nalgebra's `Isometry3`. The
//! `std` feature (on by default, with `nalgebra`) adds the numeric chain model ([`chain`]) and
//! the generic reference algorithms ([`reference`](mod@reference)) that every generated function
//! is checked against.
//!
//! A planar chain's module gives a [`Pose2`] tool pose and a 3-row Jacobian (rows `vx, vy, ωz`),
//! a spatial chain's a [`Pose3`] and a 6-row Jacobian (rows `vx, vy, vz, ωx, ωy, ωz`): the tool
//! frame origin's velocity, then the tool frame's angular velocity, in the base frame.
#![cfg_attr(not(feature = "std"), no_std)]
#![warn(missing_docs)]

mod matrix;
mod pose;
mod real;
mod traits;
mod trig;

pub mod control;
pub mod geometry;
pub mod integrate;
pub mod lanes;
pub mod linearise;
pub mod lqr;
pub mod stress;
pub mod trajectory;

#[cfg(feature = "std")]
pub mod chain;
#[cfg(feature = "std")]
pub mod reference;

pub use pose::{Pose2, Pose3};
pub use real::Real;
pub use traits::{Derivatives, Dynamics, JointMatrix, Kinematics};

/// Includes the module that `eomgen_codegen::Config` generated for robot `name` into `OUT_DIR`.
///
/// Shown as text, not run as a doctest: it needs the `OUT_DIR` of a build script that ran
/// `eomgen_codegen::Config`.
///
/// ```text
/// pub mod arm {
///     eomgen_runtime::include_robot!("arm");
/// }
/// ```
#[macro_export]
macro_rules! include_robot {
    ($name:literal) => {
        include!(concat!(env!("OUT_DIR"), "/", $name, ".rs"));
    };
}
