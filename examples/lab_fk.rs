//! The seed lab's experiment: command joint trajectories to the two-link arm, simulate it, and
//! check the forward kinematics of the measured joint angles against a second model.
//!
//! ```text
//! cargo run --example lab_fk [-- OUT_DIR] [--short]
//! ```
//!
//! The lab robot (`robots/lab_2dof.toml`: 0.40 m and 0.20 m box links at 1000 kg/m³, limits
//! 0–180°, the end-effector block as a fixed row) follows a cubic spline through six via points
//! in 10 s (the first 2 s with `--short`) under joint PD control with gravity compensation at
//! 1 kHz, simulated by RK4 at the lab's 1 ms. The measured joint angles go through the generated
//! `lab_2dof::tool_pose`, through the generic reference forward kinematics (the lab's second
//! model, its rigidBodyTree) and through the lab's own formula `x = L1 cos θ1 + L2 cos(θ1 + θ2)`,
//! `y = L1 sin θ1 + L2 sin(θ1 + θ2)`.
//!
//! Writes `lab_joint_angles.svg`, `lab_tracking_error.svg`, `lab_tool_path.svg` and
//! `lab_fk.csv` into OUT_DIR (`target/experiments` by default).

#[path = "support/figures.rs"]
mod figures;
#[path = "support/lab_fk.rs"]
mod lab_fk;

fn main() -> std::process::ExitCode {
    figures::main(lab_fk::run)
}
