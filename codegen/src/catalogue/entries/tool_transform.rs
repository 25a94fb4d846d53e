//! `tool_transform`: the homogeneous transform `0T_tool`.

use eomgen_runtime::chain::Api;

use crate::algebra::graph::{Arg, Id, indexed};
use crate::catalogue::builder::Builder;
use crate::catalogue::{Dim, Form, Output, Spec, Trait};

const SPEC: Spec = Spec {
    name: "tool_transform",
    args: &[Arg::Q],
    output: Output::Matrix(Dim::Fixed(4), Dim::Fixed(4)),
    doc: &["The homogeneous transform from the base frame to the tool frame, `0T_tool`, row-major; translation in m."],
    in_trait: Some(Trait::Kinematics),
    batch: None,
    eval: Some("tool_transform"),
    forms: &[Form::Lagrange, Form::Recursive],
    build: tool_transform,
};

fn tool_transform(b: &mut Builder, form: Form) -> Vec<Id> {
    let (rotation, origin): (Vec<Vec<Id>>, Vec<Id>) = match form {
        Form::Lagrange => {
            let tool = b.model.kinematics().tool();
            let rotation = tool.rotation.iter().map(|row| row.iter().map(|r| b.poly(r)).collect()).collect();
            (rotation, tool.origin.iter().map(|p| b.poly(p)).collect())
        }
        Form::NewtonEuler | Form::Recursive | Form::Loops => {
            let joints = b.joint_poses();
            let tool = b.tool_frame(&joints);
            (tool.rotation.iter().map(|row| row.to_vec()).collect(), tool.origin.to_vec())
        }
    };
    let mut outputs = Vec::new();
    for (i, (row, &p)) in rotation.iter().zip(&origin).enumerate() {
        for (j, &r) in row.iter().enumerate() {
            outputs.push(b.named(r, indexed("h", &[i, j])));
        }
        outputs.push(b.named(p, indexed("h", &[i, 3])));
    }
    let (zero, one) = (b.graph.constant(0.0), b.graph.constant(1.0));
    outputs.extend([zero, zero, zero, one]);
    outputs
}

/// The entry, the same for both APIs.
pub(crate) fn spec(_: Api) -> Spec {
    SPEC
}
