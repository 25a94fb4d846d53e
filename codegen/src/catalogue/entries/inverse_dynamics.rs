//! `inverse_dynamics`: `τ = M q̈ + C q̇ + g + friction`, the closed form or Newton–Euler.

use eomgen_runtime::chain::Api;

use crate::algebra::graph::{Arg, Id};
use crate::catalogue::builder::Builder;
use crate::catalogue::{Dim, Form, Output, Spec, Trait};

const SPEC: Spec = Spec {
    name: "inverse_dynamics",
    args: &[Arg::Q, Arg::Qd, Arg::Qdd],
    output: Output::Vector(Dim::Dof),
    doc: &[
        "Joint torques for a motion: `τ = M(q) q̈ + C(q, q̇) q̇ + g(q) + friction(q̇)`, N·m (N for prismatic joints).",
        "",
        "Friction is `viscous · q̇ + coulomb · sign(q̇)` per joint, with `sign(0) = 0`.",
    ],
    in_trait: Some(Trait::Dynamics),
    batch: Some("tau"),
    eval: Some("tau"),
    forms: &[Form::Lagrange, Form::NewtonEuler],
    build: inverse_dynamics,
};

fn inverse_dynamics(b: &mut Builder, form: Form) -> Vec<Id> {
    let qdd = b.inputs(Arg::Qdd);
    b.torques(form, Some(&qdd), false)
}

/// The entry, the same for both APIs.
pub(crate) fn spec(_: Api) -> Spec {
    SPEC
}
