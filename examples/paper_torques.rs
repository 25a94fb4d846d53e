//! The seed paper's experiment: joint torques of its two-link arm along its cubic trajectory.
//!
//! ```text
//! cargo run --example paper_torques [-- OUT_DIR] [--short]
//! ```
//!
//! 1. The paper's table: its sampled states through the generated `paper_2dof::inverse_dynamics`
//!    (thin-rod links, as the paper models them), next to the torques it printed.
//! 2. The whole motion, θ1 from 0 to 90° and θ2 = −θ1 by a cubic over 5 s, sampled at 1 ms
//!    (10 ms with `--short`): τ1 and τ2 against time (the paper's figures 5 and 6).
//! 3. The same arm with the links its simulation used, hollow boxes 15 × 15 × 1 mm and
//!    13 × 13 × 1 mm, described by their `shape` (eomgen computes their inertia): once with the
//!    paper's masses, once at the density of aluminium; the average deviation from the
//!    thin-rod model, which the paper puts at 15 % between its two models.
//! 4. The paper's 1 N vertical load at the tool, `τ −= Jᵀ f` through the generated Jacobian.
//!
//! Writes `paper_torques.svg`, `paper_joint_motion.svg`, `paper_tool_load.svg` and
//! `paper_torques.csv` into OUT_DIR (`target/experiments` by default).

#[path = "support/figures.rs"]
mod figures;
#[path = "support/paper_torques.rs"]
mod paper_torques;

fn main() -> std::process::ExitCode {
    figures::main(paper_torques::run)
}
