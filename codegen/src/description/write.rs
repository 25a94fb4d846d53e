//! The other direction: a [`Chain`] written as a robot description, for tools that make chains
//! (random chains in tests, chain families in benchmarks) and hand them to readers of the format.

use std::fmt::Write;

use eomgen_runtime::chain::{Chain, Dh, Friction, JointKind, Origin, Placement};
use eomgen_runtime::geometry::{Placed, Shape};

use super::format::convention_word;
use super::validate::inertia_problem;

/// `chain` as a robot description (the format `parse` reads), every number written so that it
/// reads back to the same bits: `parse(&to_toml(&chain), ..)` gives `chain` again.
pub fn to_toml(chain: &Chain) -> String {
    let mut text = String::new();
    let convention = convention_word(chain.convention);
    let [gx, gy, gz] = chain.gravity;
    // Writing to a String cannot fail.
    let _ = writeln!(text, "name = {:?}", chain.name);
    // The convention places DH rows only: a chain of origin rows has none to give.
    if chain.has_dh_rows() {
        let _ = writeln!(text, "convention = \"{convention}\"");
    }
    let _ = writeln!(text, "gravity = [{gx:?}, {gy:?}, {gz:?}]");
    // Said, not left to the default: a reader who turns the file to degrees sees what it holds.
    let _ = writeln!(text, "angles = \"radians\"");
    for row in &chain.rows {
        let kind = row.kind.name();
        let _ = writeln!(text, "\n[[joints]]\ntype = \"{kind}\"");
        if let JointKind::Helical { pitch } = row.kind {
            let _ = writeln!(text, "pitch = {pitch:?}");
        }
        if let Some(name) = &row.name {
            let _ = writeln!(text, "name = {name:?}");
        }
        if let Some(name) = &row.link_name {
            let _ = writeln!(text, "link_name = {name:?}");
        }
        match row.placement {
            Placement::Dh(Dh { a, alpha, d, theta }) => {
                let _ = writeln!(text, "a = {a:?}\nalpha = {alpha:?}\nd = {d:?}\ntheta = {theta:?}");
            }
            Placement::Origin(Origin { xyz: [x, y, z], rpy: [roll, pitch, yaw], axis: [ax, ay, az] }) => {
                let _ =
                    writeln!(text, "origin = {{ xyz = [{x:?}, {y:?}, {z:?}], rpy = [{roll:?}, {pitch:?}, {yaw:?}] }}");
                // A fixed row has no axis to give.
                if row.kind != JointKind::Fixed {
                    let _ = writeln!(text, "axis = [{ax:?}, {ay:?}, {az:?}]");
                }
            }
        }
        if let Some([lower, upper]) = row.limits {
            let _ = writeln!(text, "limits = [{lower:?}, {upper:?}]");
        }
        // The description format gives fixed rows neither friction nor armature.
        if row.kind != JointKind::Fixed {
            let Friction { viscous, coulomb } = row.friction;
            let _ = writeln!(text, "friction = {{ viscous = {viscous:?}, coulomb = {coulomb:?} }}");
            let _ = writeln!(text, "armature = {:?}", row.armature);
        }
        for (field, limit) in [("max_velocity", row.max_velocity), ("max_effort", row.max_effort)] {
            if let Some(limit) = limit {
                let _ = writeln!(text, "{field} = {limit:?}");
            }
        }
        match (&row.link, &row.shape) {
            // A shaped link: its solid, its mass and its centroid; the inertia follows from them
            // as it did when the chain was read.
            (link, Some(Placed { shape, centroid: [cx, cy, cz] })) => {
                let _ = writeln!(text, "\n[joints.link]\nshape = {{ {} }}", solid(shape));
                let _ = writeln!(text, "mass = {:?}", link.map_or(0.0, |link| link.mass));
                let _ = writeln!(text, "com = [{cx:?}, {cy:?}, {cz:?}]");
            }
            (Some(link), None) => {
                let [cx, cy, cz] = link.com;
                let [ixx, iyy, izz, ixy, ixz, iyz] = link.inertia;
                let _ = writeln!(text, "\n[joints.link]\nmass = {:?}", link.mass);
                let _ = writeln!(text, "com = [{cx:?}, {cy:?}, {cz:?}]");
                let _ = writeln!(text, "inertia = [{ixx:?}, {iyy:?}, {izz:?}, {ixy:?}, {ixz:?}, {iyz:?}]");
                // A body read only because it was accepted with a warning (a URDF's with
                // `--inertia-warn`) is accepted so again.
                if (link.mass == 0.0 && link.inertia != [0.0; 6]) || inertia_problem(&link.inertia).is_some() {
                    let _ = writeln!(text, "inertia_check = \"warn\"");
                }
            }
            (None, None) => {}
        }
    }
    text
}

/// A solid as the `shape` field spells it: `tube = [length, width, height, wall]`, ….
fn solid(shape: &Shape) -> String {
    match *shape {
        Shape::Box { length, width, height } => format!("box = [{length:?}, {width:?}, {height:?}]"),
        Shape::Tube { length, width, height, wall } => format!("tube = [{length:?}, {width:?}, {height:?}, {wall:?}]"),
        Shape::Cylinder { length, radius } => format!("cylinder = [{length:?}, {radius:?}]"),
        Shape::Rod { length } => format!("rod = {length:?}"),
    }
}
