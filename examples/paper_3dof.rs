//! The seed paper's 3-DOF arms: torques along cubic motions with and without its 1 N tool load,
//! the joint reaction wrenches, and the stresses at each link's root, from the generated code.
//!
//! ```text
//! cargo run --example paper_3dof [-- OUT_DIR] [--short]
//! ```
//!
//! 1. The planar arm (`robots/paper_3dof_planar.toml`): all three joints 0 → 90° by a cubic over
//!    5 s (the paper's profiles are in figures we cannot read), torques at every second without
//!    and with 1 N straight down at the tool (`inverse_dynamics_loaded`).
//! 2. The spatial arm (`robots/paper_3dof_spatial.toml`): joints 1 and 2 through 90° in
//!    opposite directions (CW, CCW), joint 3 through 60° CW, cubic over 5 s; torques without
//!    the load, with it as a wrench, and with it as a point mass of its weight on a fixed row
//!    (the difference is the load's inertia).
//! 3. Both arms, both load cases: each joint's reaction force and moment (`joint_wrenches`,
//!    `joint_wrenches_loaded`) and the von Mises stress at each link's root (`SECTIONS` and
//!    `eomgen_runtime::stress`), with no FE model; where the stress peaks, against the paper's
//!    finite-element finding ("mostly at the joints of link 2").
//!
//! Writes `paper_3dof_torques.svg`, `paper_3dof_stresses.svg`, `paper_3dof_reactions.svg` and
//! `paper_3dof.csv` into OUT_DIR (`target/experiments` by default), samples every 10 ms (50 ms
//! with `--short`).

#[path = "support/figures.rs"]
mod figures;
#[path = "support/paper_3dof.rs"]
mod paper_3dof;

fn main() -> std::process::ExitCode {
    figures::main(paper_3dof::run)
}
