//! `standard_parameters`: `π`, the description's values of what the dynamics are linear in.

use eomgen_runtime::chain::Api;

use crate::algebra::graph::Id;
use crate::catalogue::builder::Builder;
use crate::catalogue::{Dim, Form, Output, Spec};
use crate::model::parameters;

const SPEC: Spec = Spec {
    name: "standard_parameters",
    args: &[],
    output: Output::Vector(Dim::Parameters),
    doc: &[
        "The standard dynamic parameters `π` of the description, thirteen per joint, joint after joint: the body riding on joint `k`'s frame (its origin and axes, the frame `joint_wrenches` reports in: Craig's frame `k` in modified DH, frame `k − 1` turned by `θₖ` in standard DH (slid by `dₖ` for a prismatic joint, by its pitch times `qₖ` for a helical one), the child link's frame of a URDF joint) as its inertia tensor about that origin `XXk XYk XZk YYk YZk ZZk` (kg·m²), its first moments `MXk MYk MZk` (mass times centre of mass, kg·m) and its mass `Mk` (kg); then the joint's armature `IAk` (kg·m², kg for a prismatic joint), viscous `FVk` and Coulomb `FCk` friction.",
        "",
        "`inverse_dynamics(q, qd, qdd)` is `regressor(q, qd, qdd) · standard_parameters()`; [`PARAMETER_NAMES`] names them.",
    ],
    in_trait: None,
    batch: None,
    eval: None,
    forms: &[Form::NewtonEuler],
    build: standard_parameters,
};

fn standard_parameters(b: &mut Builder, _: Form) -> Vec<Id> {
    parameters::standard(&b.model.frames).into_iter().map(|value| b.graph.constant(value)).collect()
}

/// The entry, the same for both APIs.
pub(crate) fn spec(_: Api) -> Spec {
    SPEC
}
