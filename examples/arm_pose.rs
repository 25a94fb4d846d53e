//! Draws the seed robots in the plane at chosen configurations: links as the solids they are,
//! joints, and every DH frame's x (red) and y (green) axes, from the generated `link_poses`.
//!
//! ```text
//! cargo run --example arm_pose [-- OUT_DIR] [--short]
//! ```
//!
//! - `lab_arm_poses.svg`: the lab arm at the eight configurations of its forward-kinematics
//!   table (0.40 and 0.20 m box links 30 mm wide, the 40 mm end-effector block, the base
//!   cylinder of radius 20 mm), each titled with the tool pose eomgen computes and the lab's.
//! - `paper_arm_poses.svg`: the paper arm (15 and 13 mm hollow boxes) along its cubic, every
//!   second (every 2.5 s with `--short`).
//! - `arm_poses.csv`: every configuration's frames.
//!
//! Files go to OUT_DIR (`target/experiments` by default).

#[path = "support/arm_pose.rs"]
mod arm_pose;
#[path = "support/figures.rs"]
mod figures;

fn main() -> std::process::ExitCode {
    figures::main(arm_pose::run)
}
