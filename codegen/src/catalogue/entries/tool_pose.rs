//! `tool_pose`: the tool frame's pose, planar (`Pose2`, `φ` read off the canonical form) or
//! spatial (`Pose3`); [`pose_3`] is shared with `link_poses`.

use eomgen_runtime::chain::Api;

use crate::algebra::graph::{Arg, Id, indexed};
use crate::algebra::vector::Pose;
use crate::catalogue::builder::Builder;
use crate::catalogue::{Form, Output, Spec, Trait};

const TOOL_POSE: Spec = Spec {
    name: "tool_pose",
    args: &[Arg::Q],
    output: Output::Pose2,
    doc: &[
        "The tool frame's planar pose in the base frame: `x`, `y` in m, `phi` in rad.",
        "",
        "`phi` is the angle of the tool's x axis from the base x axis, the plain sum of the joint angles and",
        "offsets (not wrapped to (−π, π]).",
    ],
    in_trait: Some(Trait::Kinematics),
    batch: None,
    eval: Some("tool_pose"),
    forms: &[Form::Lagrange],
    build: tool_pose,
};

fn tool_pose(b: &mut Builder, _: Form) -> Vec<Id> {
    let tool = b.model.kinematics().tool();
    let (x, y) = (b.poly(&tool.origin[0]), b.poly(&tool.origin[1]));
    let phi = b.phi(tool);
    vec![x, y, phi]
}

const TOOL_POSE_3: Spec = Spec {
    name: "tool_pose",
    args: &[Arg::Q],
    output: Output::Pose3,
    doc: &[
        "The tool frame's pose in the base frame: `position` in m, `rotation` row-major (its columns are the",
        "tool frame's axes in the base frame).",
    ],
    in_trait: Some(Trait::Kinematics),
    batch: None,
    eval: None,
    forms: &[Form::Recursive],
    build: tool_pose_3,
};

/// A pose's nodes in the order of [`Output::Pose3`], named `{x,y,z}{k}` and `r{k}_{ij}`.
pub(super) fn pose_3(b: &mut Builder, pose: &Pose<Id>, k: Option<usize>) -> Vec<Id> {
    let mut outputs = Vec::with_capacity(12);
    for (axis, &p) in ["x", "y", "z"].iter().zip(&pose.origin) {
        outputs.push(match k {
            Some(k) => b.named(p, indexed(axis, &[k])),
            None => p,
        });
    }
    for i in 0..3 {
        for j in 0..3 {
            let r = pose.rotation[i][j];
            outputs.push(match k {
                Some(k) => b.named(r, format!("{}_{}{}", indexed("r", &[k]), i + 1, j + 1)),
                None => r,
            });
        }
    }
    outputs
}

fn tool_pose_3(b: &mut Builder, _: Form) -> Vec<Id> {
    let joints = b.joint_poses();
    let tool = b.tool_frame(&joints);
    pose_3(b, &tool, None)
}

/// The entry for a module of `api`.
pub(crate) fn spec(api: Api) -> Spec {
    match api {
        Api::Planar => TOOL_POSE,
        Api::Spatial => TOOL_POSE_3,
    }
}
