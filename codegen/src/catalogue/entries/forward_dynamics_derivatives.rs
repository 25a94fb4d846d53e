//! `forward_dynamics_derivatives`: `∂q̈/∂q`, `∂q̈/∂q̇` and `∂q̈/∂τ = M⁻¹` by differentiating the
//! forward dynamics' graph.

use eomgen_runtime::chain::Api;

use crate::algebra::graph::{Arg, Id};
use crate::catalogue::builder::Builder;
use crate::catalogue::{Dim, Form, Output, Spec, Trait};

const SPEC: Spec = Spec {
    name: "forward_dynamics_derivatives",
    args: &[Arg::Q, Arg::Qd, Arg::Tau],
    output: Output::Matrices(3, Dim::Dof, Dim::Dof),
    doc: &[
        "The derivatives of `forward_dynamics` under torques `τ`: `(∂q̈/∂q, ∂q̈/∂q̇, M⁻¹)`, row `i`, column `j` the derivative of `q̈ᵢ` by `qⱼ` (by `q̇ⱼ`, by `τⱼ`): 1/s², 1/s and 1/(kg·m²) for revolute joints.",
        "",
        "What a linearisation of `ẋ = f(x, τ)`, `x = [q; q̇]`, needs: `A = [[0, I], [∂q̈/∂q, ∂q̈/∂q̇]]`, `B = [[0], [M⁻¹]]`. They equal `−M⁻¹ ∂τ/∂q` and `−M⁻¹ ∂τ/∂q̇` at `q̈ = forward_dynamics(q, q̇, τ)`. Coulomb friction adds nothing, as for `inverse_dynamics_derivatives`. Exact: the `LDLᵀ` solve's own expression graph, differentiated.",
    ],
    in_trait: Some(Trait::Derivatives),
    batch: None,
    eval: Some("forward_dynamics_derivatives"),
    forms: &[Form::Lagrange, Form::NewtonEuler],
    build: forward_dynamics_derivatives,
};

fn forward_dynamics_derivatives(b: &mut Builder, form: Form) -> Vec<Id> {
    let qdd = b.forward_dynamics(form);
    b.steps(&[
        "`∂q̈/∂qⱼ`, `∂q̈/∂q̇ⱼ`, `∂q̈/∂τⱼ` by differentiating the solve's graph, each derivative named after what it differentiates (`dqdd1_dq2`, `dz2_dtau1`).",
    ]);
    b.partials(&qdd, "qdd", &[Arg::Q, Arg::Qd, Arg::Tau])
}

/// The entry, the same for both APIs.
pub(crate) fn spec(_: Api) -> Spec {
    SPEC
}
