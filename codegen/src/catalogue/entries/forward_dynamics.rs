//! `forward_dynamics`: `q̈` from `M q̈ = τ − bias` by an unrolled `LDLᵀ` solve.

use eomgen_runtime::chain::Api;

use crate::algebra::graph::{Arg, Id};
use crate::algorithms::ldlt;
use crate::catalogue::builder::Builder;
use crate::catalogue::{Dim, Form, Generated, Output, Spec, Trait};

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

/// `M q̈ = τ − bias` by `M = L D Lᵀ` ([`ldlt::solve`]), the bias terms `C q̇ + g + friction`
/// computed in `form`, `M` in the form the module's `mass_matrix` keeps.
fn forward_dynamics(b: &mut Builder, form: Form) -> Vec<Id> {
    let kept = Generated::MassMatrix.lower(b.model).form;
    let m = b.mass_matrix(kept);
    let bias = b.torques(form, false, false);
    let rhs: Vec<Vec<Id>> = bias
        .iter()
        .enumerate()
        .map(|(i, &bias)| {
            let tau = b.graph.input(Arg::Tau, i);
            vec![tau, b.graph.neg(bias)]
        })
        .collect();
    b.steps(&[
        "`M = L D Lᵀ`: the pivots `d1`, … (and `inv_d1`), the factor `l21`, …; `L z = τ − bias` (`z1`, …); `q̈ = L⁻ᵀ D⁻¹ z` (`qdd1`, …).",
    ]);
    ldlt::solve(&mut b.graph, &m, &rhs)
}

/// The entry, the same for both APIs.
pub(crate) fn spec(_: Api) -> Spec {
    SPEC
}
