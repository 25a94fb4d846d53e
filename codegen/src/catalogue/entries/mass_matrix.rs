//! `mass_matrix`: `M(q)`, the closed form or the composite-rigid-body algorithm.

use eomgen_runtime::chain::Api;

use crate::algebra::graph::{Arg, Id};
use crate::catalogue::builder::Builder;
use crate::catalogue::{Dim, Form, Output, Spec, Trait};

const SPEC: Spec = Spec {
    name: "mass_matrix",
    args: &[Arg::Q],
    output: Output::Matrix(Dim::Dof, Dim::Dof),
    doc: &[
        "The joint-space mass matrix `M(q)`, symmetric positive definite, armature included: kg·m², kg for prismatic rows and columns.",
    ],
    in_trait: Some(Trait::Dynamics),
    batch: Some("m"),
    eval: Some("mass_matrix"),
    forms: &[Form::Lagrange, Form::Recursive],
    build: mass_matrix,
};

fn mass_matrix(b: &mut Builder, form: Form) -> Vec<Id> {
    b.mass_matrix(form).concat()
}

/// The entry, the same for both APIs.
pub(crate) fn spec(_: Api) -> Spec {
    SPEC
}
