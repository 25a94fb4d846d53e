//! `jacobian`: the tool's geometric Jacobian, planar (3 rows) or spatial (6 rows).

use eomgen_runtime::chain::Api;

use crate::algebra::graph::{Arg, Id, indexed};
use crate::algorithms::kinematics;
use crate::catalogue::builder::Builder;
use crate::catalogue::{Dim, Form, Output, Spec, Trait};

const JACOBIAN: Spec = Spec {
    name: "jacobian",
    args: &[Arg::Q],
    output: Output::Matrix(Dim::Fixed(3), Dim::Dof),
    doc: &[
        "The tool frame's planar geometric Jacobian in the base frame: rows `vx`, `vy` (m/s) and `ωz` (rad/s),",
        "one column per joint, so that `[vx, vy, ωz] = J(q) q̇`.",
    ],
    in_trait: Some(Trait::Kinematics),
    batch: None,
    eval: Some("jacobian"),
    forms: &[Form::Lagrange],
    build: jacobian,
};

fn jacobian(b: &mut Builder, _: Form) -> Vec<Id> {
    let jacobian = &b.model.kinematics().jacobian;
    b.matrix("j", jacobian).concat()
}

const JACOBIAN_6: Spec = Spec {
    name: "jacobian",
    args: &[Arg::Q],
    output: Output::Matrix(Dim::Fixed(6), Dim::Dof),
    doc: &[
        "The geometric Jacobian of the tool frame's origin in the base frame: rows `vx`, `vy`, `vz` (m/s) and",
        "`ωx`, `ωy`, `ωz` (rad/s), one column per joint, so that `[v, ω] = J(q) q̇`.",
    ],
    in_trait: Some(Trait::Kinematics),
    batch: None,
    eval: Some("jacobian"),
    forms: &[Form::Recursive],
    build: jacobian_6,
};

fn jacobian_6(b: &mut Builder, _: Form) -> Vec<Id> {
    let frames = &b.model.frames;
    let joints = b.joint_poses();
    let tool = b.tool_frame(&joints);
    b.steps(&[
        "Per joint, its axis in the base frame (`R s_ω`) and, for a joint that turns, `axis × (tool − o)`; for one that slides, its direction (`j11`, …).",
    ]);
    let columns = kinematics::jacobian(&mut b.ring(), frames, &joints, tool.origin);
    let mut outputs = Vec::with_capacity(6 * columns.len());
    for row in 0..6 {
        for (j, column) in columns.iter().enumerate() {
            outputs.push(b.named(column[row], indexed("j", &[row, j])));
        }
    }
    outputs
}

/// The entry for a module of `api`.
pub(crate) fn spec(api: Api) -> Spec {
    match api {
        Api::Planar => JACOBIAN,
        Api::Spatial => JACOBIAN_6,
    }
}
