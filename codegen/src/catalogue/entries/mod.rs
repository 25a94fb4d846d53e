//! The catalogue's entries, one file each: the entry's [`crate::catalogue::Spec`] and its
//! builder, for every formulation it lists.

pub(super) mod coriolis;
pub(super) mod coriolis_matrix;
pub(super) mod forward_dynamics;
pub(super) mod gravity;
pub(super) mod inverse_dynamics;
pub(super) mod jacobian;
pub(super) mod kinetic_energy;
pub(super) mod link_poses;
pub(super) mod mass_matrix;
pub(super) mod potential_energy;
pub(super) mod tool_pose;
pub(super) mod tool_transform;
