//! `potential_energy`: `V = −Σ mᵢ gᵀ pᵢ`.

use eomgen_runtime::chain::Api;

use crate::algebra::canonical::PolyRing;
use crate::algebra::graph::{Arg, Id};
use crate::algebra::poly::TrigPoly;
use crate::algorithms::{energy, kinematics};
use crate::catalogue::builder::Builder;
use crate::catalogue::model::{ClosedForm, Model};
use crate::catalogue::{Form, Generated, Output, Spec, Trait};

const SPEC: Spec = Spec {
    name: "potential_energy",
    args: &[Arg::Q],
    output: Output::Scalar,
    doc: &[
        "Potential energy in the gravity field `V = −Σ mᵢ gᵀ pᵢ`, J: zero with every centre of mass at the base origin.",
    ],
    in_trait: Some(Trait::Dynamics),
    batch: None,
    eval: None,
    forms: &[Form::Lagrange, Form::Recursive],
    build: potential_energy,
};

fn potential_energy(b: &mut Builder, form: Form) -> Vec<Id> {
    if form == Form::Lagrange {
        return vec![b.poly(closed_form(b.model))];
    }
    let model = b.model;
    let joints = b.joint_poses();
    b.steps(&["Each joint frame's lumped body at its centre of mass `o + R c`; `V = −Σ m gᵀ p`."]);
    vec![energy::potential(&mut b.ring(), &model.frames, &joints, model.frames.gravity)]
}

/// The closed form: `V = −Σ_b m_b gᵀ p_b` over the joint frames' lumped bodies, of a planar
/// model.
pub(crate) fn closed_form(model: &Model) -> &TrigPoly {
    let derive = |model: &Model, r: &mut PolyRing| {
        let joints = kinematics::joint_poses(r, &model.frames);
        let potential = energy::potential(r, &model.frames, &joints, model.frames.gravity);
        ClosedForm::Scalar(r.get(potential).clone())
    };
    model.closed_form(Generated::PotentialEnergy, derive).scalar()
}

/// The entry, the same for both APIs.
pub(crate) fn spec(_: Api) -> Spec {
    SPEC
}
