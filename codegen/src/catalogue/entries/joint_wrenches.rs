//! `joint_wrenches`: the force and moment each joint carries, from the inward pass of
//! Newton–Euler.

use eomgen_runtime::chain::Api;

use crate::algebra::graph::{Arg, Id};
use crate::algorithms::newton_euler;
use crate::catalogue::builder::Builder;
use crate::catalogue::{Dim, Form, Output, Spec};

const SPEC: Spec = Spec {
    name: "joint_wrenches",
    args: &[Arg::Q, Arg::Qd, Arg::Qdd],
    output: Output::Matrix(Dim::Dof, Dim::Fixed(6)),
    doc: &[
        "The joint reaction wrenches of a motion: for each joint, `[fx, fy, fz, mx, my, mz]`, the force (N) and the moment (N·m) that the body before the joint exerts on the body after it, at the origin of the joint's frame and in its axes.",
        "",
        "A joint's frame has its z axis along the joint's axis and moves with the body after the joint: in standard DH, frame `i − 1` turned by `θᵢ` (origin on axis `i`, x along `xᵢ`; a prismatic joint's frame also slides by `dᵢ`); in modified DH, frame `i` (a revolute joint's frame before its constant `dᵢ` along z). Friction and armature are the joint's own and are not in the wrench; its component about a revolute joint's z axis (along a prismatic joint's) is the torque `inverse_dynamics` gives less friction and armature, and the other five are what the bearing and the link's root carry.",
    ],
    in_trait: None,
    batch: None,
    eval: Some("joint_wrenches"),
    forms: &[Form::NewtonEuler],
    build: joint_wrenches,
};

fn joint_wrenches(b: &mut Builder, _: Form) -> Vec<Id> {
    let model = b.model;
    let n = model.dof();
    let qd: Vec<Id> = (0..n).map(|j| b.graph.input(Arg::Qd, j)).collect();
    let qdd: Vec<Id> = (0..n).map(|j| b.graph.input(Arg::Qdd, j)).collect();
    b.steps(&[
        "Newton–Euler outwards: each joint frame's angular velocity and acceleration and its origin's acceleration, gravity as an upward acceleration of the base (`w3x`, `dw3x`, `a3x`: joint frame 3's, in its axes).",
        "Newton–Euler inwards: each body's centre-of-mass acceleration and its `I ω`, `I ω̇` (`ac3x`, `iw3x`, `idw3x`), then the force and moment on everything beyond each joint (`f3x`, `n3x`), carried joint by joint to the base.",
    ]);
    let wrenches = newton_euler::joint_wrenches(&mut b.ring(), &model.frames, (&qd, &qdd), model.frames.gravity);
    wrenches.into_iter().flat_map(|(f, m)| f.into_iter().chain(m)).collect()
}

/// The entry, the same for both APIs.
pub(crate) fn spec(_: Api) -> Spec {
    SPEC
}
