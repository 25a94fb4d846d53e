//! `inverse_dynamics_loaded`: the torques of a motion against a wrench at the tool,
//! `M q̈ + C q̇ + g + friction − Jᵀ f`, the closed form or Newton–Euler.

use eomgen_runtime::chain::Api;

use crate::algebra::graph::{Arg, Id};
use crate::catalogue::builder::Builder;
use crate::catalogue::{Dim, Form, Output, Spec};

const SPEC: Spec = Spec {
    name: "inverse_dynamics_loaded",
    args: &[Arg::Q, Arg::Qd, Arg::Qdd, Arg::ToolWrench],
    output: Output::Vector(Dim::Dof),
    doc: &[
        "Joint torques for a motion against a load at the tool: `τ = M(q) q̈ + C(q, q̇) q̇ + g(q) + friction(q̇) − J(q)ᵀ f`, N·m (N for prismatic joints).",
        "",
        "`tool_wrench` is `f = [fx, fy, fz, mx, my, mz]`, N and N·m: the wrench the load exerts *on* the robot, in the base frame's axes, about the tool frame's origin (a 1 N weight hanging from the tool, gravity along −z, is `[0, 0, -1, 0, 0, 0]`); `J` is the geometric Jacobian of the tool frame's origin, rows `[v, ω]`. So `−Jᵀ f` is what the joints add to hold the load, and with `f = 0` this is `inverse_dynamics`. A planar chain's torques read `fx`, `fy` and `mz` only.",
    ],
    in_trait: None,
    batch: None,
    eval: Some("tau_loaded"),
    forms: &[Form::Lagrange, Form::NewtonEuler],
    build: inverse_dynamics_loaded,
};

fn inverse_dynamics_loaded(b: &mut Builder, form: Form) -> Vec<Id> {
    let qdd = b.inputs(Arg::Qdd);
    b.torques(form, Some(&qdd), true)
}

/// The entry, the same for both APIs.
pub(crate) fn spec(_: Api) -> Spec {
    SPEC
}
