//! `jacobian_dot_qd`: `J̇(q, q̇) q̇`, the tool's acceleration when the joints do not accelerate.

use eomgen_runtime::chain::Api;

use crate::algebra::Ring;
use crate::algebra::canonical::{PolyRing, Quantity};
use crate::algebra::graph::{Arg, Id, indexed};
use crate::algebra::poly::TrigPoly;
use crate::algorithms::{kinematics, newton_euler};
use crate::catalogue::builder::Builder;
use crate::catalogue::model::{ClosedForm, Model};
use crate::catalogue::{Dim, Form, Generated, Output, Spec, Trait};

const PLANAR: Spec = Spec {
    name: "jacobian_dot_qd",
    args: &[Arg::Q, Arg::Qd],
    output: Output::Vector(Dim::Fixed(3)),
    doc: &[
        "`J̇(q, q̇) q̇` of the planar Jacobian: `ax`, `ay` (m/s²) and `αz` (rad/s²), the tool frame's acceleration in the base frame when `q̈ = 0`, so that its acceleration is `J q̈ + J̇ q̇` (for operational-space and acceleration-level control).",
    ],
    in_trait: Some(Trait::Kinematics),
    batch: None,
    eval: Some("jacobian_dot_qd"),
    forms: &[Form::Lagrange],
    build: planar,
};

const SPATIAL: Spec = Spec {
    output: Output::Vector(Dim::Fixed(6)),
    doc: &[
        "`J̇(q, q̇) q̇` of the geometric Jacobian of the tool frame's origin: `ax`, `ay`, `az` (m/s²) and `αx`, `αy`, `αz` (rad/s²), the tool's acceleration in the base frame when `q̈ = 0`, so that its acceleration is `J q̈ + J̇ q̇` (for operational-space and acceleration-level control).",
    ],
    forms: &[Form::Recursive],
    build: spatial,
    ..PLANAR
};

fn planar(b: &mut Builder, _: Form) -> Vec<Id> {
    b.vector("jdqd", closed_form(b.model))
}

/// The closed form: `Σⱼ Σₖ ∂Jᵢⱼ/∂qₖ q̇ₖ q̇ⱼ` of the canonical Jacobian, per row
/// ([`kinematics::jacobian_dot_qd`]), of a planar model.
pub(crate) fn closed_form(model: &Model) -> &[TrigPoly] {
    let derive = |model: &Model, r: &mut PolyRing| {
        let rows = r.insert_matrix(&model.kinematics().jacobian);
        let qd: Vec<_> = (0..model.dof()).map(|j| r.input(Quantity::Velocity, j)).collect();
        let jdqd = kinematics::jacobian_dot_qd(r, &rows, &qd);
        ClosedForm::Vector(r.vector(&jdqd))
    };
    model.closed_form(Generated::JacobianDotQd, derive).vector()
}

/// The outward Newton–Euler pass with `q̈ = 0` and no gravity: the tool's acceleration.
fn spatial(b: &mut Builder, _: Form) -> Vec<Id> {
    let joints = b.joint_poses();
    let qd = b.inputs(Arg::Qd);
    let rest = vec![b.graph.constant(0.0); qd.len()];
    b.newton_euler_outwards();
    b.steps(&[
        "The tool's acceleration `a + U p` at its place `p` on the last joint frame, and that frame's `ω̇`, turned into base axes (`jdqd1`, …).",
    ]);
    let frames = &b.model.frames;
    let acceleration = newton_euler::tool_acceleration(&mut b.ring(), frames, &joints, (&qd, &rest));
    acceleration.iter().enumerate().map(|(row, &value)| b.named(value, indexed("jdqd", &[row]))).collect()
}

/// The entry for a module of `api`.
pub(crate) fn spec(api: Api) -> Spec {
    match api {
        Api::Planar => PLANAR,
        Api::Spatial => SPATIAL,
    }
}
