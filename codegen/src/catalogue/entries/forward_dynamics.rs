//! `forward_dynamics`: `q̈` from `M q̈ = τ − bias` by an unrolled `LDLᵀ` solve.

use eomgen_runtime::chain::Api;

use crate::algebra::graph::{Arg, Id};
use crate::catalogue::builder::Builder;
use crate::catalogue::{Dim, Form, Output, Spec, Trait};

const SPEC: Spec = Spec {
    name: "forward_dynamics",
    args: &[Arg::Q, Arg::Qd, Arg::Tau],
    output: Output::Vector(Dim::Dof),
    doc: &[
        "Joint accelerations under torques: solves `M(q) q̈ = τ − C(q, q̇) q̇ − g(q) − friction(q̇)` by an unrolled",
        "`LDLᵀ` factorisation of `M`. `M` is positive definite for every valid description (each joint moves a body",
        "with mass or inertia, or has armature), so the pivots `d` are positive and the divisions safe.",
    ],
    in_trait: Some(Trait::Dynamics),
    batch: Some("qdd"),
    eval: None,
    forms: &[Form::Lagrange, Form::NewtonEuler],
    build: forward_dynamics,
};

fn forward_dynamics(b: &mut Builder, form: Form) -> Vec<Id> {
    let m = b.kept_mass_matrix();
    b.forward_dynamics(form, &m)
}

/// The entry, the same for both APIs.
pub(crate) fn spec(_: Api) -> Spec {
    SPEC
}
