//! `forward_dynamics_derivatives`: `∂q̈/∂q`, `∂q̈/∂q̇` and `∂q̈/∂τ = M⁻¹`, as `−M⁻¹ ∂τ/∂x` at
//! the accelerations forward dynamics gives, through its own factorisation of `M`.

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
        "What a linearisation of `ẋ = f(x, τ)`, `x = [q; q̇]`, needs: `A = [[0, I], [∂q̈/∂q, ∂q̈/∂q̇]]`, `B = [[0], [M⁻¹]]`. Coulomb friction adds nothing, as for `inverse_dynamics_derivatives`. Exact: `∂q̈/∂x = −M⁻¹ ∂τ/∂x` at `q̈ = forward_dynamics(q, q̇, τ)` (`τ(q, q̇, q̈(q, q̇, τ))` is `τ` itself), with `∂τ/∂x` the torques' graph differentiated at those accelerations held fixed (or, where it takes fewer operations, `∂τ/∂q̇ = 2C + diag(viscous)` from the Christoffel symbols of `M`), and `M⁻¹` applied by the factors `M = L D Lᵀ` that forward dynamics computes.",
    ],
    in_trait: Some(Trait::Derivatives),
    batch: None,
    eval: Some("forward_dynamics_derivatives"),
    forms: &[Form::Lagrange, Form::NewtonEuler, Form::Recursive, Form::Loops],
    build: forward_dynamics_derivatives,
};

fn forward_dynamics_derivatives(b: &mut Builder, form: Form) -> Vec<Id> {
    let n = b.model.dof();
    let m = b.kept_mass_matrix();
    let qdd = b.forward_dynamics(form, &m);
    let accelerations = b.inputs(Arg::Qdd);
    let tau = b.torques(form, Some(&accelerations), false);
    let christoffel = form == Form::Recursive || form == Form::Loops;
    b.steps(&[match form {
        Form::Loops => "`∂τ/∂q` of the torques at those accelerations, one column in each pass of a loop over the joints whose motion the value depends on (`dtau1_dq[k]`), and `∂τ/∂q̇ = 2C + diag(viscous)` from the Christoffel symbols of `M` (`dtau1_dqd2`).",
        Form::Recursive => "`∂τ/∂qⱼ` of the torques at those accelerations (`dtau1_dq2`), and `∂τ/∂q̇ = 2C + diag(viscous)` from the Christoffel symbols of `M` (`dtau1_dqd2`).",
        Form::Lagrange | Form::NewtonEuler => "`∂τ/∂qⱼ`, `∂τ/∂q̇ⱼ` of the torques at those accelerations (`dtau1_dq2`, `dtau1_dqd2`).",
    }]);
    b.steps(&[if form == Form::Loops {
        "Each column of `∂q̈/∂q̇` and `M⁻¹` by the same factors, `M x = −∂τ/∂q̇ⱼ`, `M x = eⱼ`, before the loops, and of `∂q̈/∂q`, `M x = −∂τ/∂qⱼ`, after them on the loops' arrays (`dqdd1_dq2` from `dtau1_dq[1]`, …, `dqdd1_dtau2`)."
    } else {
        "Each column of `∂q̈/∂q`, `∂q̈/∂q̇` and `M⁻¹` by the same factors: `M x = −∂τ/∂xⱼ`, `M x = eⱼ` (`dqdd1_dq2`, `dqdd1_dtau2`)."
    }]);
    let by_state = b.state_partials(&tau, christoffel.then_some(&m[..]), form == Form::Loops);
    let by_state = b.graph.substitute(&by_state, Arg::Qdd, &qdd);
    let mut outputs = vec![b.graph.constant(0.0); 3 * n * n];
    for (matrix, arg) in [Arg::Q, Arg::Qd, Arg::Tau].into_iter().enumerate() {
        for j in 0..n {
            let rhs: Vec<Vec<Id>> = (0..n)
                .map(|i| match arg {
                    Arg::Tau => vec![b.graph.constant(if i == j { 1.0 } else { 0.0 })],
                    _ => vec![b.graph.neg(by_state[matrix * n * n + i * n + j])],
                })
                .collect();
            let column = b.solve(&m, &rhs);
            for (i, &entry) in column.iter().enumerate() {
                let name = format!("dqdd{}_d{}{}", i + 1, arg.name(), j + 1);
                outputs[matrix * n * n + i * n + j] = b.named(entry, name);
            }
        }
    }
    outputs
}

/// The entry, the same for both APIs.
pub(crate) fn spec(_: Api) -> Spec {
    SPEC
}
