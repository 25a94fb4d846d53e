//! `gravity`: `g(q)`, the closed form `∂V/∂q` or composite first moments.

use eomgen_runtime::chain::Api;

use crate::algebra::canonical::PolyRing;
use crate::algebra::graph::{Arg, Id, indexed};
use crate::algebra::poly::TrigPoly;
use crate::algorithms::gravity;
use crate::catalogue::builder::Builder;
use crate::catalogue::model::{ClosedForm, Model};
use crate::catalogue::{Dim, Form, Generated, Output, Spec, Trait};

const SPEC: Spec = Spec {
    name: "gravity",
    args: &[Arg::Q],
    output: Output::Vector(Dim::Dof),
    doc: &["The gravity torques `g(q) = ∂V/∂q`: N·m (N for prismatic joints)."],
    in_trait: Some(Trait::Dynamics),
    batch: None,
    eval: Some("gravity"),
    forms: &[Form::Lagrange, Form::Recursive],
    build: gravity,
};

fn gravity(b: &mut Builder, form: Form) -> Vec<Id> {
    if form == Form::Lagrange {
        return b.vector("g", closed_form(b.model));
    }
    // The field outwards, the composite bodies' first moments inwards.
    let model = b.model;
    b.steps(&[
        "Each joint frame in the one before it, and the field in its axes, outwards (`g3x`).",
        "The composite bodies' masses and first moments from the tip in (`mc3`, `hc3x`).",
        "Per joint, the moment `g × h` about its axis (a joint that turns) or the weight along it (one that slides).",
    ]);
    let torques = gravity::by_composites(&mut b.ring(), &model.frames, model.frames.gravity);
    torques.into_iter().enumerate().map(|(i, t)| b.named(t, indexed("g", &[i]))).collect()
}

/// The closed form: `∂V/∂q` of the closed-form potential energy
/// ([`super::potential_energy::closed_form`]), of a planar model.
pub(crate) fn closed_form(model: &Model) -> &[TrigPoly] {
    let derive = |model: &Model, r: &mut PolyRing| {
        let potential = r.insert(super::potential_energy::closed_form(model));
        let torques = gravity::from_potential(r, potential, model.dof());
        ClosedForm::Vector(r.vector(&torques))
    };
    model.closed_form(Generated::Gravity, derive).vector()
}

/// The entry, the same for both APIs.
pub(crate) fn spec(_: Api) -> Spec {
    SPEC
}
