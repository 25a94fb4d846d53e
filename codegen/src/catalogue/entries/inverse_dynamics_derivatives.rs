//! `inverse_dynamics_derivatives`: `∂τ/∂q` and `∂τ/∂q̇` by differentiating the torques' graph.

use eomgen_runtime::chain::Api;

use crate::algebra::graph::{Arg, Id};
use crate::catalogue::builder::Builder;
use crate::catalogue::{Dim, Form, Output, Spec, Trait};

const SPEC: Spec = Spec {
    name: "inverse_dynamics_derivatives",
    args: &[Arg::Q, Arg::Qd, Arg::Qdd],
    output: Output::Matrices(2, Dim::Dof, Dim::Dof),
    doc: &[
        "The derivatives of `inverse_dynamics` at a motion: `(∂τ/∂q, ∂τ/∂q̇)`, row `i`, column `j` the derivative of `τᵢ` by `qⱼ` (by `q̇ⱼ`): N·m/rad and N·m·s/rad (N/m, N·s/m for prismatic joints).",
        "",
        "`∂τ/∂q̈` is `M(q)` (`mass_matrix`). Viscous friction is in `∂τ/∂q̇`; Coulomb friction, `coulomb · sign(q̇)`, is constant away from `q̇ = 0` and adds nothing, at `q̇ = 0` too, where `τ` jumps and has no derivative. Exact: the torques' own expression graph differentiated, or, where it takes fewer operations, `∂τ/∂q̇ = 2C(q, q̇) + diag(viscous)` from the Christoffel symbols of `M`.",
    ],
    in_trait: Some(Trait::Derivatives),
    batch: None,
    eval: Some("inverse_dynamics_derivatives"),
    forms: &[Form::Lagrange, Form::NewtonEuler, Form::Recursive, Form::Loops],
    build: inverse_dynamics_derivatives,
};

/// In [`Form::Recursive`] and [`Form::Loops`], the Newton–Euler torques' `∂τ/∂q` with `∂τ/∂q̇`
/// from `M`'s Christoffel symbols ([`Builder::state_partials`]).
fn inverse_dynamics_derivatives(b: &mut Builder, form: Form) -> Vec<Id> {
    let qdd = b.inputs(Arg::Qdd);
    let tau = b.torques(form, Some(&qdd), false);
    if form == Form::Lagrange || form == Form::NewtonEuler {
        b.steps(&[
            "`∂τ/∂qⱼ` and `∂τ/∂q̇ⱼ` by differentiating the torques' graph, each derivative named after what it differentiates (`dtau1_dq2`, `dw3z_dqd1`).",
        ]);
        return b.state_partials(&tau, None, false);
    }
    let along = form == Form::Loops;
    b.steps(&[if along {
        "`∂τ/∂q` by differentiating the torques' graph along each joint's direction, one column of it in each pass of a loop over the joints whose motion the value depends on (`dw3z_dq[k]`, `dtau1_dq`: row 1)."
    } else {
        "`∂τ/∂qⱼ` by differentiating the torques' graph, each derivative named after what it differentiates (`dtau1_dq2`, `dw3z_dq1`)."
    }]);
    let m = b.mass_matrix(form);
    b.steps(&[
        "`∂τ/∂q̇ = 2C + diag(viscous)`: `∂M/∂qₖ` by differentiating the graph of `M`, the Christoffel symbols `∂M_ij/∂q_k + ∂M_ik/∂q_j − ∂M_jk/∂q_i` contracted with `q̇`, and the viscous friction on the diagonal (`dtau1_dqd2`).",
    ]);
    b.state_partials(&tau, Some(&m), along)
}

/// The entry, the same for both APIs.
pub(crate) fn spec(_: Api) -> Spec {
    SPEC
}
