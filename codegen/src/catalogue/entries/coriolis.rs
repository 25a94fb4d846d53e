//! `coriolis`: `C(q, q̇) q̇`, the closed form or Newton–Euler with no acceleration and no gravity.

use eomgen_runtime::chain::Api;

use crate::algebra::canonical::PolyRing;
use crate::algebra::graph::{Arg, Id, indexed};
use crate::algebra::poly::TrigPoly;
use crate::algorithms::lagrange;
use crate::catalogue::builder::Builder;
use crate::catalogue::model::{ClosedForm, Model};
use crate::catalogue::{Dim, Form, Generated, Output, Spec, Trait};

const SPEC: Spec = Spec {
    name: "coriolis",
    args: &[Arg::Q, Arg::Qd],
    output: Output::Vector(Dim::Dof),
    doc: &["The Coriolis and centrifugal torques `C(q, q̇) q̇`: N·m (N for prismatic joints)."],
    in_trait: Some(Trait::Dynamics),
    batch: None,
    eval: Some("coriolis"),
    forms: &[Form::Lagrange, Form::NewtonEuler],
    build: coriolis,
};

/// `C(q, q̇) q̇` in `form`: the closed form, or the recursion with no acceleration and no
/// gravity.
fn coriolis(b: &mut Builder, form: Form) -> Vec<Id> {
    let model = b.model;
    match form {
        Form::Lagrange => b.vector("cqd", closed_form(model)),
        Form::NewtonEuler | Form::Recursive | Form::Loops => {
            let zero = b.graph.constant(0.0);
            let qd = b.inputs(Arg::Qd);
            b.steps(&["Newton–Euler with `q̈ = 0` and no gravity, so that only the velocity products remain."]);
            let torques = b.newton_euler(&qd, &vec![zero; model.dof()], [0.0; 3], None);
            torques.into_iter().enumerate().map(|(i, t)| b.named(t, indexed("cqd", &[i]))).collect()
        }
    }
}

/// The closed form: the closed-form `C` ([`super::coriolis_matrix::closed_form`]) times `q̇`,
/// of a planar model.
pub(crate) fn closed_form(model: &Model) -> &[TrigPoly] {
    let derive = |model: &Model, r: &mut PolyRing| {
        let c = r.insert_matrix(super::coriolis_matrix::closed_form(model));
        let coriolis = lagrange::coriolis(r, &c);
        ClosedForm::Vector(r.vector(&coriolis))
    };
    model.closed_form(Generated::Coriolis, derive).vector()
}

/// The entry, the same for both APIs.
pub(crate) fn spec(_: Api) -> Spec {
    SPEC
}
