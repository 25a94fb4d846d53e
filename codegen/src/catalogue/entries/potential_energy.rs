//! `potential_energy`: `V = −Σ mᵢ gᵀ pᵢ`.

use eomgen_runtime::chain::Api;

use crate::algebra::graph::{Arg, Id};
use crate::algorithms::energy;
use crate::catalogue::builder::Builder;
use crate::catalogue::{Form, Output, Spec, Trait};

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
        let canonical = b.canonical();
        return vec![b.poly(&canonical.potential_energy)];
    }
    let model = b.model;
    let joints = b.joint_poses();
    b.steps(&["Each joint frame's lumped body at its centre of mass `o + R c`; `V = −Σ m gᵀ p`."]);
    vec![energy::potential(&mut b.ring(), &model.frames, &joints, model.frames.gravity)]
}

/// The entry, the same for both APIs.
pub(crate) fn spec(_: Api) -> Spec {
    SPEC
}
