//! A TOML description's problems in its own words: its fields and rows (`alpha` of joint 3), its
//! fixes in TOML.

use std::fmt;

use eomgen_runtime::chain::SNAP_TOLERANCE;

use super::values::{Parts, number, right_angles};
use super::{ChainProblem, FieldProblem, ValueProblem};
use crate::suggest::closest;

/// A row as a message names it: "joint 3", or "joint 3 (`elbow`)" when its joint has a name.
#[derive(Clone, Copy)]
pub(super) struct Row<'a> {
    /// 0-based.
    pub(super) index: usize,
    /// The joint's name, when the description gives it.
    pub(super) name: Option<&'a str>,
}

impl fmt::Display for Row<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.name {
            Some(name) => write!(f, "joint {} (`{name}`)", self.index + 1),
            None => write!(f, "joint {}", self.index + 1),
        }
    }
}

/// "joint 3", "joint 3's `link`" or "the description" for the table holding `field`.
pub(super) fn scope(row: Option<Row>, field: &str) -> String {
    let parent = field.rsplit_once('.').map(|(parent, _)| parent);
    match (row, parent) {
        (Some(row), None) => format!("{row}"),
        (Some(row), Some(parent)) => format!("{row}'s `{parent}`"),
        (None, None) => "the description".to_owned(),
        (None, Some(parent)) => format!("`{parent}`"),
    }
}

/// "`alpha` of joint 3" or "`gravity`".
pub(super) fn subject(row: Option<Row>, field: &str) -> String {
    match (row, field) {
        (Some(row), "") => format!("{row}"),
        (Some(row), field) => format!("`{field}` of {row}"),
        (None, "") => "the description".to_owned(),
        (None, field) => format!("`{field}`"),
    }
}

pub(super) fn leaf(field: &str) -> &str {
    field.rsplit_once('.').map_or(field, |(_, leaf)| leaf)
}

/// The list of `known` words, led by the one `typo` was probably meant to be.
pub(super) fn did_you_mean(typo: &str, what: &str, known: &[&'static str]) -> String {
    let suggestion = closest(typo, known);
    let known = known.join(", ");
    match suggestion {
        Some(s) => format!("did you mean `{s}`? {what}: {known}"),
        None => format!("{what}: {known}"),
    }
}

pub(super) fn field_parts(row: Option<Row>, field: &str, problem: &FieldProblem) -> Parts {
    match problem {
        FieldProblem::Unknown { known } => {
            Parts::new(format!("unknown field `{}` in {}", leaf(field), scope(row, field)))
                .label("unknown field".to_owned())
                .help(did_you_mean(leaf(field), "known fields", known))
        }
        FieldProblem::Missing => {
            let parts = Parts::new(format!("missing field `{}` in {}", leaf(field), scope(row, field)))
                .label(format!("`{}` is required here", leaf(field)));
            match missing_help(row.is_some(), field) {
                Some(help) => parts.help(help.to_owned()),
                None => parts,
            }
        }
        FieldProblem::WrongType { expected, found } => {
            Parts::new(format!("{} must be {expected}, found {found}", subject(row, field)))
                .label(format!("expected {expected}"))
        }
        FieldProblem::WrongElementType { expected, found } => {
            Parts::new(format!("every entry of {} must be {expected}, found {found}", subject(row, field)))
                .label(format!("expected {expected}"))
        }
        FieldProblem::UnknownVariant { found, known } => {
            Parts::new(format!("unknown value \"{found}\" for {}", subject(row, field)))
                .label("not an accepted value".to_owned())
                .help(did_you_mean(found, "accepted values", known))
        }
    }
}

/// How to add a required field.
pub(super) fn missing_help(in_row: bool, field: &str) -> Option<&'static str> {
    Some(match (in_row, field) {
        (false, "name") => "add `name = \"my_arm\"` (snake_case; it names the generated module) at the top",
        (false, "convention") => {
            "add `convention = \"standard\"` (distal: Spong, Corke) or `\"modified\"` (proximal: Craig)"
        }
        (true, "type") => "add `type = \"revolute\"`, `\"prismatic\"`, `\"helical\"` or `\"fixed\"`",
        (true, "pitch") => {
            "a helical joint advances `pitch` metres along its axis per radian it turns: add e.g. \
             `pitch = 0.0031831` (a lead of 20 mm per turn is 0.02 / 2π m/rad; negative for a \
             left-handed screw)"
        }
        (true, "link.mass" | "link.com" | "link.inertia") => {
            "a link needs `mass` (kg), `com` ([x, y, z], m, in the row's frame) and `inertia` \
             ([ixx, iyy, izz, ixy, ixz, iyz], kg·m², about the centre of mass), or a `shape` \
             such as `{ box = [length, width, height] }` with its `density` or `mass`"
        }
        (true, "link.density") => {
            "a link with a `shape` needs its `density` (kg/m³) or its `mass` (kg), e.g. `density = 2700.0`"
        }
        _ => return None,
    })
}

/// How to fix a value problem of `field`, when there is more to say than the message.
pub(super) fn value_help(field: &str, problem: &ValueProblem) -> Option<String> {
    Some(match problem {
        ValueProblem::WrongLength { found, .. } => return array_order(field, *found),
        ValueProblem::NotFinite(_)
        | ValueProblem::Negative(_)
        | ValueProblem::NegativeMass(_)
        | ValueProblem::NotPositive(_) => return None,
        ValueProblem::TooLarge { .. } => "values this large are taken for mistakes; the units are m, kg, s and rad \
                                          (degrees with `angles = \"degrees\"`)"
            .to_owned(),
        ValueProblem::ZeroMassWithInertia => {
            "give the body's mass, or remove the `link` table for a massless row".to_owned()
        }
        ValueProblem::InertiaNotPositive { .. } => "the order is [ixx, iyy, izz, ixy, ixz, iyz], about the centre of \
                                                    mass; check the signs and the products of inertia"
            .to_owned(),
        ValueProblem::InertiaTriangle { .. } => "no principal moment of a rigid body exceeds the sum of the other \
                                                 two; the order is [ixx, iyy, izz, ixy, ixz, iyz], about the \
                                                 centre of mass"
            .to_owned(),
        ValueProblem::LimitsReversed { .. } => {
            "a joint that cannot move is a `fixed` row; `[0, 0]` (or no `limits`) means no limits".to_owned()
        }
        ValueProblem::NotOnFixedRow => format!(
            "remove `{}`, or make the row \"revolute\" or \"prismatic\"",
            field.split('.').next().unwrap_or(field)
        ),
        ValueProblem::BadName { suggestion: Some(s), .. } => {
            format!("use snake_case starting with a letter, e.g. `{s}`")
        }
        ValueProblem::BadName { suggestion: None, .. } => "use snake_case starting with a letter".to_owned(),
        ValueProblem::BadLabel { .. } => "a name is one line of text (`shoulder_pan`, `panda_joint4`); the generated \
                                          module lists it in `JOINT_NAMES` or `LINK_NAMES` and in its doc comments"
            .to_owned(),
        ValueProblem::NameTaken { of, .. } => {
            format!("each {of} has a name of its own; the generated module tells them apart by it")
        }
        ValueProblem::WallTooThick { .. } => "the order is [length, width, height, wall]; a wall is thinner than \
                                              half the smaller side, and a solid bar is a `box`"
            .to_owned(),
        ValueProblem::InertiaWithShape => "remove `inertia` to compute it from the shape, or remove `shape` to give \
                                           `mass`, `com` and `inertia`"
            .to_owned(),
        ValueProblem::MassAndDensity => "give the body's density (kg/m³) or its mass (kg), not both".to_owned(),
        ValueProblem::DensityWithoutShape => "describe the body with `shape = { box = [length, width, height] }` \
                                              (or `tube`, `cylinder`, `rod`), or remove `density`"
            .to_owned(),
        ValueProblem::RodHasNoVolume => "give the rod's `mass` (kg) instead".to_owned(),
        ValueProblem::DhWithOrigin => "place the row either by `a`, `alpha`, `d`, `theta` in the file's convention, \
                                       or by `origin = { xyz, rpy }` and `axis` as a URDF joint, not both"
            .to_owned(),
        ValueProblem::ZeroAxis => "give the direction the joint turns about or slides along, e.g. `[0, 0, 1]`; it \
                                   need not be of unit length"
            .to_owned(),
        ValueProblem::InertiaCheckWithShape => "remove `inertia_check`".to_owned(),
        ValueProblem::ZeroPitch => "a helical joint of pitch 0 is a revolute joint: write `type = \"revolute\"`, \
                                    or give the advance per radian, m/rad (a lead of 20 mm per turn is \
                                    0.0031831)"
            .to_owned(),
        ValueProblem::PitchWithoutScrew => {
            "remove `pitch`, or make the row `type = \"helical\"`, a screw that advances `pitch` m per rad".to_owned()
        }
        ValueProblem::LooksLikeDegrees { value, radians } => format!(
            "write the angle in radians: {}° is `{radians:?}`; or, if every angle of the file is in degrees, \
             `angles = \"degrees\"` at the top level (then every `alpha`, `theta` and revolute `limits` is read \
             in degrees, those in radians too)",
            number(*value)
        ),
        ValueProblem::LooksLikeRadians { degrees, .. } => format!(
            "the file's angles are in degrees (`angles = \"degrees\"`): write this one in degrees, `{}`",
            number(*degrees)
        ),
        ValueProblem::NearRightAngle { quarter_turns, multiple, .. } => format!(
            "an angle is taken as a multiple of π/2 only within {SNAP_TOLERANCE:e} rad of it (its sines and cosines \
             are then exact in the generated code); write {} as `{multiple:?}`, or give the angles in degrees \
             (`angles = \"degrees\"` at the top level) and write `{}`",
            right_angles(*quarter_turns),
            number(quarter_turns * 90.0)
        ),
    })
}

/// What the entries of the array `field` are, in order, for an array of the wrong length
/// (`found` entries); `None` for a field whose order goes without saying.
pub(super) fn array_order(field: &str, found: usize) -> Option<String> {
    Some(match field {
        "link.inertia" => {
            let order = "the order is [ixx, iyy, izz, ixy, ixz, iyz] (kg·m², about the centre of mass, along this \
                         row's frame's axes)";
            if found == 3 {
                format!(
                    "{order}; for a body whose principal axes are the frame's, write the three products as zeros: \
                         [ixx, iyy, izz, 0.0, 0.0, 0.0]"
                )
            } else {
                order.to_owned()
            }
        }
        "link.com" => "the order is [x, y, z] (m, in this row's frame)".to_owned(),
        "gravity" => "the order is [gx, gy, gz] (m/s², in the base frame), e.g. [0.0, 0.0, -9.81]".to_owned(),
        "limits" => "the order is [lower, upper], with lower < upper".to_owned(),
        "link.shape.box" => "the order is [length, width, height] (m)".to_owned(),
        "link.shape.tube" => "the order is [length, width, height, wall] (m)".to_owned(),
        "link.shape.cylinder" => "the order is [length, radius] (m)".to_owned(),
        "origin.xyz" => "the order is [x, y, z] (m, in the previous row's frame)".to_owned(),
        "origin.rpy" => "the order is [roll, pitch, yaw]: Rz(yaw) Ry(pitch) Rx(roll), about fixed axes".to_owned(),
        "axis" => "the order is [x, y, z], in the frame after `origin`".to_owned(),
        _ => return None,
    })
}

pub(super) fn chain_parts(row: Option<Row>, problem: &ChainProblem) -> Parts {
    // The row's joint, for the problems that have one.
    let joint = row.map_or_else(|| "joint 1".to_owned(), |row| row.to_string());
    match problem {
        ChainProblem::NoRows => Parts::new("the chain has no rows".to_owned())
            .help("add a [[joints]] table for each row, from the base to the tool".to_owned()),
        ChainProblem::NoJointVariable => Parts::new("the chain has no joint variable: every row is `fixed`".to_owned())
            .help("make at least one row `revolute` or `prismatic`".to_owned()),
        ChainProblem::TooLong { rows, max } => {
            Parts::new(format!("the chain has {rows} rows; at most {max} are supported"))
                .label(format!("row {}", max + 1))
        }
        ChainProblem::TooManyJoints { joints, max } => {
            Parts::new(format!("the chain has {joints} joint variables; eomgen derives closed forms for at most {max}"))
                .label(format!("joint variable {}", max + 1))
                .help(
                    "the equations grow as the fourth power of the joint count; split the chain, or make rows \
                     that never move `fixed`"
                        .to_owned(),
                )
        }
        ChainProblem::MovesNoInertia => Parts::new(format!(
            "{joint} moves no mass or inertia that the joints before it do not already move, so the mass matrix is singular"
        ))
        .label("this joint".to_owned())
        .help("give a body after it some mass or inertia, or set this joint's `armature`".to_owned()),
        ChainProblem::NotPlanar { kind, axis, reason } => {
            let [x, y, z] = axis.map(|c| c + 0.0);
            Parts::new(format!(
                "{joint} ({}) makes the chain spatial, but `api = \"planar\"` asks for the planar API",
                kind.name()
            ))
            .label(format!("its axis is [{x:.3}, {y:.3}, {z:.3}] in the base frame"))
            .help(format!("{reason}; or remove `api = \"planar\"`, and the chain gets the spatial API"))
        }
        ChainProblem::DefaultGravity { gravity, out_of_plane } => {
            let written = gravity.map(number).join(", ");
            let label = match out_of_plane {
                Some(row) => format!("spatial: joint {} moves out of the base x–y plane", row + 1),
                None => "spatial: `api = \"spatial\"`".to_owned(),
            };
            let [x, y, z] = gravity;
            Parts::new(format!("`gravity` is not given, so this spatial chain takes the default, [{written}]"))
                .label(label)
                .help(format!(
                    "the default suits a planar arm drawn in the x–y plane; for an arm on a z-up base, write \
                     `gravity = [0.0, 0.0, -9.81]` at the top level, or write the default, \
                     `gravity = [{x:?}, {y:?}, {z:?}]`, to keep it without this warning"
                ))
        }
    }
}
