//! `mass_matrix`: `M(q)`, the closed form or the composite-rigid-body algorithm.

use eomgen_runtime::chain::Api;

use crate::algebra::Ring;
use crate::algebra::canonical::PolyRing;
use crate::algebra::graph::{Arg, Id};
use crate::algebra::poly::TrigPoly;
use crate::algorithms::{self, kinematics, lagrange};
use crate::catalogue::builder::Builder;
use crate::catalogue::model::{ClosedForm, Model};
use crate::catalogue::{Dim, Form, Generated, Output, Spec, Trait};

const SPEC: Spec = Spec {
    name: "mass_matrix",
    args: &[Arg::Q],
    output: Output::Matrix(Dim::Dof, Dim::Dof),
    doc: &[
        "The joint-space mass matrix `M(q)`, symmetric positive definite, armature included: kg·m², kg for prismatic rows and columns.",
    ],
    in_trait: Some(Trait::Dynamics),
    batch: Some("m"),
    eval: Some("mass_matrix"),
    forms: &[Form::Lagrange, Form::Recursive],
    build: mass_matrix,
};

fn mass_matrix(b: &mut Builder, form: Form) -> Vec<Id> {
    b.mass_matrix(form).concat()
}

/// The closed form, armature included, symmetric: `Σ_b m_b J_vbᵀ J_vb + J_ωbᵀ I_b J_ωb` over
/// the bodies' Jacobians ([`lagrange::mass_matrix`]), of a planar model.
pub(crate) fn closed_form(model: &Model) -> &[Vec<TrigPoly>] {
    let derive = |model: &Model, r: &mut PolyRing| {
        let joints = kinematics::joint_poses(r, &model.frames);
        let mut m = lagrange::mass_matrix(r, &model.frames, &joints);
        let armature: Vec<_> = model.frames.joints.iter().map(|frame| r.constant(frame.armature)).collect();
        algorithms::add_armature(r, &mut m, &armature);
        ClosedForm::Matrix(r.matrix(&m))
    };
    model.closed_form(Generated::MassMatrix, derive).matrix()
}

/// The entry, the same for both APIs.
pub(crate) fn spec(_: Api) -> Spec {
    SPEC
}
