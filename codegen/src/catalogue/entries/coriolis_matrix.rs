//! `coriolis_matrix`: `C(q, q̇)` from the Christoffel symbols of `M`.

use eomgen_runtime::chain::Api;

use crate::algebra::canonical::PolyRing;
use crate::algebra::graph::{Arg, Id, indexed};
use crate::algebra::poly::TrigPoly;
use crate::algorithms::lagrange;
use crate::catalogue::builder::Builder;
use crate::catalogue::model::{ClosedForm, Model};
use crate::catalogue::{Dim, Form, Generated, Output, Spec, Trait};

const SPEC: Spec = Spec {
    name: "coriolis_matrix",
    args: &[Arg::Q, Arg::Qd],
    output: Output::Matrix(Dim::Dof, Dim::Dof),
    doc: &["The Coriolis matrix `C(q, q̇)` from the Christoffel symbols of `M`, so that `Ṁ − 2C` is skew-symmetric."],
    in_trait: Some(Trait::Dynamics),
    batch: None,
    eval: None,
    forms: &[Form::Lagrange, Form::Recursive],
    build: coriolis_matrix,
};

fn coriolis_matrix(b: &mut Builder, form: Form) -> Vec<Id> {
    if form == Form::Lagrange {
        return b.matrix("cm", closed_form(b.model)).concat();
    }
    let m = b.mass_matrix(form);
    b.steps(&[
        "`∂M/∂qₖ` by differentiating the graph of `M`, each derivative named after what it differentiates (`dm12_dq3`, `dic2_11_dq3`).",
        "The Christoffel symbols `½ (∂M_ij/∂q_k + ∂M_ik/∂q_j − ∂M_jk/∂q_i)` contracted with `q̇` (`cm11`, …).",
    ]);
    let c = lagrange::coriolis_matrix(&mut b.ring(), &m);
    let dof = c.len();
    (0..dof * dof).map(|k| b.named(c[k / dof][k % dof], indexed("cm", &[k / dof, k % dof]))).collect()
}

/// The closed form: the Christoffel symbols of the closed-form `M`
/// ([`super::mass_matrix::closed_form`]) contracted with `q̇`, of a planar model.
pub(crate) fn closed_form(model: &Model) -> &[Vec<TrigPoly>] {
    let derive = |model: &Model, r: &mut PolyRing| {
        let m = r.insert_matrix(super::mass_matrix::closed_form(model));
        let c = lagrange::coriolis_matrix(r, &m);
        ClosedForm::Matrix(r.matrix(&c))
    };
    model.closed_form(Generated::CoriolisMatrix, derive).matrix()
}

/// The entry, the same for both APIs.
pub(crate) fn spec(_: Api) -> Spec {
    SPEC
}
