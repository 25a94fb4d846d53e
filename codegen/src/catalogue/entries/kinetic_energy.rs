//! `kinetic_energy`: `½ q̇ᵀ M q̇`.

use eomgen_runtime::chain::Api;

use crate::algebra::canonical::PolyRing;
use crate::algebra::graph::{Arg, Id};
use crate::algebra::poly::TrigPoly;
use crate::algorithms::energy;
use crate::catalogue::builder::Builder;
use crate::catalogue::model::{ClosedForm, Model};
use crate::catalogue::{Form, Generated, Output, Spec, Trait};

const SPEC: Spec = Spec {
    name: "kinetic_energy",
    args: &[Arg::Q, Arg::Qd],
    output: Output::Scalar,
    doc: &["Kinetic energy `½ q̇ᵀ M(q) q̇`, J, armature included."],
    in_trait: Some(Trait::Dynamics),
    batch: None,
    eval: None,
    forms: &[Form::Lagrange, Form::Recursive],
    build: kinetic_energy,
};

fn kinetic_energy(b: &mut Builder, form: Form) -> Vec<Id> {
    if form == Form::Lagrange {
        return vec![b.poly(closed_form(b.model))];
    }
    let m = b.mass_matrix(form);
    b.steps(&["`½ q̇ᵀ M q̇`, each off-diagonal pair once."]);
    vec![energy::kinetic(&mut b.ring(), &m)]
}

/// The closed form: `½ q̇ᵀ M q̇` of the closed-form `M` ([`super::mass_matrix::closed_form`]),
/// armature included, of a planar model.
pub(crate) fn closed_form(model: &Model) -> &TrigPoly {
    let derive = |model: &Model, r: &mut PolyRing| {
        let m = r.insert_matrix(super::mass_matrix::closed_form(model));
        let kinetic = energy::kinetic(r, &m);
        ClosedForm::Scalar(r.get(kinetic).clone())
    };
    model.closed_form(Generated::KineticEnergy, derive).scalar()
}

/// The entry, the same for both APIs.
pub(crate) fn spec(_: Api) -> Spec {
    SPEC
}
