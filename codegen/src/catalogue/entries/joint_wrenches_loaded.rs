//! `joint_wrenches_loaded`: `joint_wrenches` with a wrench on the robot at its tool.

use eomgen_runtime::chain::Api;

use crate::algebra::graph::{Arg, Id};
use crate::catalogue::builder::Builder;
use crate::catalogue::{Dim, Form, Output, Spec};

const SPEC: Spec = Spec {
    name: "joint_wrenches_loaded",
    args: &[Arg::Q, Arg::Qd, Arg::Qdd, Arg::ToolWrench],
    output: Output::Matrix(Dim::Dof, Dim::Fixed(6)),
    doc: &[
        "The joint reaction wrenches of a motion against a load at the tool: for each joint, `[fx, fy, fz, mx, my, mz]`, N and N·m, as [`joint_wrenches`] gives them (in the joint's frame, at its origin, from the body before the joint on the body after it), with the load `tool_wrench` acting on the robot.",
        "",
        "`tool_wrench` is `[fx, fy, fz, mx, my, mz]`, N and N·m, the wrench the load exerts on the robot, in the base frame's axes, about the tool frame's origin, as [`inverse_dynamics_loaded`] takes it; with it zero this is [`joint_wrenches`].",
    ],
    in_trait: None,
    batch: None,
    eval: Some("joint_wrenches_loaded"),
    forms: &[Form::NewtonEuler],
    build: joint_wrenches_loaded,
};

fn joint_wrenches_loaded(b: &mut Builder, _: Form) -> Vec<Id> {
    let (qd, qdd) = (b.inputs(Arg::Qd), b.inputs(Arg::Qdd));
    let load = b.tool_load();
    let wrenches = b.joint_wrenches(&qd, &qdd, b.model.frames.gravity, load);
    wrenches.into_iter().flat_map(|(f, m)| f.into_iter().chain(m)).collect()
}

/// The entry, the same for both APIs.
pub(crate) fn spec(_: Api) -> Spec {
    SPEC
}
