//! `joint_wrenches`: the force and moment each joint carries, from the inward pass of
//! Newton–Euler.

use eomgen_runtime::chain::Api;

use crate::algebra::graph::{Arg, Id};
use crate::catalogue::builder::Builder;
use crate::catalogue::{Dim, Form, Output, Spec};

const SPEC: Spec = Spec {
    name: "joint_wrenches",
    args: &[Arg::Q, Arg::Qd, Arg::Qdd],
    output: Output::Matrix(Dim::Dof, Dim::Fixed(6)),
    doc: &[
        "The joint reaction wrenches of a motion: for each joint, `[fx, fy, fz, mx, my, mz]`, the force (N) and the moment (N·m) that the body before the joint exerts on the body after it, at the origin of the joint's frame and in its axes.",
        "",
        "A joint's frame is the frame of the body after the joint, at the joint: in modified DH, Craig's frame `i` itself (z along the joint's axis); in standard DH, whose frame `i` is at the link's far end, frame `i − 1` turned by `θᵢ` (origin on axis `i`, z along it, x along `xᵢ`; a prismatic joint's frame also slides by `dᵢ`, a helical joint's by its pitch times `qᵢ`); for a row placed as a URDF joint, the child link's frame (the joint's `axis` through its origin). Friction and armature are the joint's own and are not in the wrench; its component along the joint's motion (the moment about a revolute joint's axis, the force along a prismatic joint's; for a helical joint, the moment plus its pitch times the force, both along the axis) is the torque `inverse_dynamics` gives less friction and armature, and the other five are what the bearing and the link's root carry.",
    ],
    in_trait: None,
    batch: None,
    eval: Some("joint_wrenches"),
    forms: &[Form::NewtonEuler],
    build: joint_wrenches,
};

fn joint_wrenches(b: &mut Builder, _: Form) -> Vec<Id> {
    let (qd, qdd) = (b.inputs(Arg::Qd), b.inputs(Arg::Qdd));
    let wrenches = b.joint_wrenches(&qd, &qdd, b.model.frames.gravity, None);
    wrenches.into_iter().flat_map(|(f, m)| f.into_iter().chain(m)).collect()
}

/// The entry, the same for both APIs.
pub(crate) fn spec(_: Api) -> Spec {
    SPEC
}
