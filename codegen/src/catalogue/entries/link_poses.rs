//! `link_poses`: every row's frame in the base frame, planar or spatial.

use eomgen_runtime::chain::Api;

use super::tool_pose::pose_3;
use crate::algebra::graph::{Arg, Id, indexed};
use crate::catalogue::builder::Builder;
use crate::catalogue::{Dim, Form, Output, Spec};

const LINK_POSES: Spec = Spec {
    name: "link_poses",
    args: &[Arg::Q],
    output: Output::Poses2(Dim::Rows),
    doc: &[
        "The planar pose of each link's frame, the frame after each row of the description (fixed rows included), base frame: m and rad.",
        "",
        "Entry `k` is frame `k + 1`, the frame of link `LINK_NAMES[k]`; the last one is the tool frame.",
    ],
    in_trait: None,
    batch: None,
    eval: None,
    forms: &[Form::Lagrange],
    build: link_poses,
};

fn link_poses(b: &mut Builder, _: Form) -> Vec<Id> {
    let mut outputs = Vec::new();
    for (k, frame) in b.model.kinematics().frames.iter().enumerate() {
        let x = b.poly(&frame.origin[0]);
        let x = b.named(x, indexed("x", &[k]));
        let y = b.poly(&frame.origin[1]);
        let y = b.named(y, indexed("y", &[k]));
        let phi = b.phi(frame);
        let phi = b.named(phi, indexed("phi", &[k]));
        outputs.extend([x, y, phi]);
    }
    outputs
}

const LINK_POSES_3: Spec = Spec {
    name: "link_poses",
    args: &[Arg::Q],
    output: Output::Poses3(Dim::Rows),
    doc: &[
        "The pose of each link's frame, the frame after each row of the description (fixed rows",
        "included), in the base frame: position in m, rotation row-major.",
        "",
        "Entry `k` is frame `k + 1`, the frame of link `LINK_NAMES[k]`; the last one is the tool frame.",
    ],
    in_trait: None,
    batch: None,
    eval: None,
    forms: &[Form::Recursive],
    build: link_poses_3,
};

fn link_poses_3(b: &mut Builder, _: Form) -> Vec<Id> {
    let joints = b.joint_poses();
    let poses = b.row_poses(&joints);
    poses.iter().enumerate().flat_map(|(k, pose)| pose_3(b, pose, Some(k))).collect()
}

/// The entry for a module of `api`.
pub(crate) fn spec(api: Api) -> Spec {
    match api {
        Api::Planar => LINK_POSES,
        Api::Spatial => LINK_POSES_3,
    }
}
