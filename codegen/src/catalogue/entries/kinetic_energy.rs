//! `kinetic_energy`: `½ q̇ᵀ M q̇`.

use eomgen_runtime::chain::Api;

use crate::algebra::graph::{Arg, Id};
use crate::algorithms::energy;
use crate::catalogue::builder::Builder;
use crate::catalogue::{Form, Output, Spec, Trait};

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
        let canonical = b.canonical();
        return vec![b.poly(&canonical.kinetic_energy)];
    }
    let m = b.mass_matrix(form);
    b.steps(&["`½ q̇ᵀ M q̇`, each off-diagonal pair once."]);
    vec![energy::kinetic(&mut b.ring(), &m)]
}

/// The entry, the same for both APIs.
pub(crate) fn spec(_: Api) -> Spec {
    SPEC
}
