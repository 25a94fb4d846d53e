//! A URDF's problems in its own words: its elements, links and joints by name, its fixes in URDF.

use std::path::{Path, PathBuf};

use super::toml::{chain_parts, did_you_mean, value_help};
use super::values::{Parts, ends_parts, listed, number, value_label, value_message};
use super::{ChainProblem, UrdfProblem, ValueProblem};

/// Where the help of a xacro file suggests writing it expanded, beside it: `arm.urdf.xacro` and
/// `arm.xacro` to `arm.urdf`, a `.urdf` file holding xacro (which the expansion must not
/// overwrite) to `arm.expanded.urdf`.
pub(super) fn expanded_xacro(file: &Path) -> PathBuf {
    let name = file.file_name().map_or_else(|| "robot".into(), |name| name.to_string_lossy().into_owned());
    let stem = name.strip_suffix(".xacro").map_or(name.as_str(), |stem| stem.strip_suffix(".urdf").unwrap_or(stem));
    let expanded = match name.strip_suffix(".urdf") {
        Some(stem) => format!("{stem}.expanded.urdf"),
        None => format!("{stem}.urdf"),
    };
    file.with_file_name(expanded)
}

/// URDF's joint types.
pub(super) const URDF_JOINT_TYPES: &[&str] = &["revolute", "continuous", "prismatic", "fixed", "floating", "planar"];

/// The words of a URDF's problem in `file`: its elements, links and joints by name, its fixes in
/// URDF.
pub(super) fn urdf_parts(file: &Path, problem: &UrdfProblem) -> Parts {
    match problem {
        UrdfProblem::NotXml(message) => {
            Parts::new("the file is not well-formed XML".to_owned()).label(message.clone()).help(
                "a URDF is XML: each element is closed (`<link …/>`, or `<link …>` … `</link>`) within the one it \
                 is in, and each attribute's value is quoted"
                    .to_owned(),
            )
        }
        UrdfProblem::Truncated => Parts::new("the file ends before `</robot>`".to_owned())
            .label("the file ends here".to_owned())
            .help("is it cut short? each element must be closed, and `</robot>` closes the file".to_owned()),
        UrdfProblem::Xacro => {
            let source = file.display();
            let expanded = expanded_xacro(file);
            let expanded = expanded.display();
            Parts::new("the file is a xacro file, not a URDF".to_owned()).label("xacro".to_owned()).help(format!(
                "expand it first: `xacro {source} > {expanded}` (ROS's xacro), then give eomgen `{expanded}`"
            ))
        }
        UrdfProblem::NotRobot { found } => Parts::new(format!("the top element is `<{found}>`, not `<robot>`"))
            .label("expected `<robot name=\"…\">`".to_owned())
            .help(
                "a URDF is one `<robot>` element holding the robot's `<link>`s and `<joint>`s; is this file in \
                 another format (SDF, MJCF)?"
                    .to_owned(),
            ),
        UrdfProblem::NoLinks => Parts::new("`<robot>` has no `<link>`".to_owned())
            .label("no `<link>` in it".to_owned())
            .help("a URDF describes a robot as `<link>`s joined by `<joint>`s, from its base to its tool".to_owned()),
        UrdfProblem::MissingAttribute { element, attribute } => {
            Parts::new(format!("{element} has no `{attribute}` attribute"))
                .label(format!("`{attribute}` missing"))
                .maybe_help(missing_attribute_help(attribute))
        }
        UrdfProblem::MissingElement { element, child } => Parts::new(format!("{element} has no `<{child}>`"))
            .label(format!("`<{child}>` missing"))
            .maybe_help(missing_element_help(child).map(str::to_owned)),
        UrdfProblem::NotNumbers { element, expected, found } => not_numbers_parts(element, *expected, found),
        UrdfProblem::Value { element, problem } => {
            Parts::new(value_message(element, problem)).label(value_label(problem)).maybe_help(urdf_value_help(problem))
        }
        UrdfProblem::DuplicateName { what, name } => Parts::new(format!("two {what}s are named `{name}`"))
            .label("the second".to_owned())
            .help(format!("each {what} needs a name of its own: rename one of them")),
        UrdfProblem::UnknownLink { joint, link, suggestion } => {
            Parts::new(format!("joint `{joint}` names link `{link}`, which the file does not have"))
                .label("no such link".to_owned())
                .maybe_help(suggestion.as_ref().map(|suggestion| format!("did you mean `{suggestion}`?")))
        }
        UrdfProblem::TwoParents { link, first, second } => {
            Parts::new(format!("link `{link}` is the child of two joints, `{first}` and `{second}`"))
                .label(format!("`{second}` names it too"))
                .help("a URDF is a tree: each link hangs from one joint".to_owned())
        }
        UrdfProblem::Cycle { link, joints } => {
            let joints = match &joints[..] {
                [joint] => format!("joint `{joint}` forms"),
                [first @ .., last] => format!("joints {} and `{last}` form", listed(first)),
                [] => "the joints form".to_owned(),
            };
            Parts::new(format!("{joints} a cycle through link `{link}`"))
                .help("a URDF is a tree: follow the `<parent>` links up from here".to_owned())
        }
        UrdfProblem::Roots { roots } => {
            Parts::new(format!("the file has {} root links: {}", roots.len(), listed(roots)))
                .help("a URDF is one tree: join the parts with a joint (a `fixed` one if they do not move)".to_owned())
        }
        UrdfProblem::UnknownJointType { joint, found } => {
            Parts::new(format!("joint `{joint}` is of type `{found}`, which URDF does not define"))
                .label("unknown type".to_owned())
                .help(did_you_mean(found, "URDF's joint types", URDF_JOINT_TYPES))
        }
        UrdfProblem::Unsupported { joint, kind } => {
            Parts::new(format!("joint `{joint}` on the chain is {kind}, which eomgen does not model"))
                .label("not supported on the chain".to_owned())
                .help(
                    "eomgen takes serial chains of one-degree-of-freedom joints moved independently; choose a \
                     chain that avoids this joint (`--base`, `--tip`), or make it `fixed`"
                        .to_owned(),
                )
        }
        UrdfProblem::Ends(problem) => ends_parts(problem, ("link", "links")),
        UrdfProblem::Chain { problem, ends, joint } => urdf_chain_parts(problem, ends, joint.as_ref()),
    }
}

/// The words of an attribute that is not the `expected` numbers, but `found`.
pub(super) fn not_numbers_parts(element: &str, expected: usize, found: &str) -> Parts {
    let (numbers, label) = match expected {
        1 => ("a number".to_owned(), "expected a number".to_owned()),
        _ => (format!("{expected} numbers"), format!("expected {expected} numbers, separated by spaces")),
    };
    let message = if found.trim().is_empty() {
        format!("{element} is empty")
    } else {
        format!("{element} is `{found}`, not {numbers}")
    };
    let misspelt = found.split_whitespace().any(|word| word.parse::<f64>().is_err());
    Parts::new(message).label(label).maybe_help(
        misspelt.then(|| "write numbers as `0.02` or `2e-2`, in SI units (m, kg, rad) and without the unit".to_owned()),
    )
}

/// How to give the attribute `attribute` that a URDF element lacks.
pub(super) fn missing_attribute_help(attribute: &str) -> Option<String> {
    Some(match attribute {
        "name" => "add `name=\"…\"`: each link, and each joint, has a name of its own".to_owned(),
        "type" => "add `type=\"…\"`: `revolute`, `continuous`, `prismatic` or `fixed`".to_owned(),
        "link" => "add `link=\"…\"` naming one of the file's `<link>`s".to_owned(),
        "value" => "add `value=\"…\"`, the link's mass in kg".to_owned(),
        "ixx" | "iyy" | "izz" | "ixy" | "ixz" | "iyz" => format!(
            "add `{attribute}=\"…\"`: `<inertia>` takes all six of `ixx`, `iyy`, `izz`, `ixy`, `ixz`, `iyz` (kg·m², \
             about the centre of mass), a product of inertia that vanishes as `0`"
        ),
        _ => return None,
    })
}

/// How to give the child element `child` that a URDF element lacks.
pub(super) fn missing_element_help(child: &str) -> Option<&'static str> {
    Some(match child {
        "parent" => "add `<parent link=\"…\"/>` naming the link this joint hangs from",
        "child" => "add `<child link=\"…\"/>` naming the link this joint moves",
        "mass" => "add `<mass value=\"…\"/>`, the link's mass in kg",
        "inertia" => {
            "add `<inertia ixx=\"…\" iyy=\"…\" izz=\"…\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/>` (kg·m², about the centre of \
             mass), or remove the `<inertial>` of a massless link"
        }
        _ => return None,
    })
}

/// How to fix a value problem of a URDF, when there is more to say than the message.
pub(super) fn urdf_value_help(problem: &ValueProblem) -> Option<String> {
    let about = "about the centre of mass (the `<inertial>`'s `<origin>`), in kg·m²";
    Some(match problem {
        ValueProblem::NotFinite(_) => "give a finite number, in SI units (m, kg, rad); `nan` or `inf` is often an \
                                       exporter's placeholder for a value it could not compute"
            .to_owned(),
        ValueProblem::TooLarge { .. } => {
            "values this large are taken for mistakes; a URDF's units are m, kg, s and rad".to_owned()
        }
        ValueProblem::Negative(_) => {
            "`damping` and `friction` are coefficients, 0 or more; leave one out, or write `0`, for none".to_owned()
        }
        ValueProblem::NegativeMass(_) => {
            "a mass is in kg, 0 or more; a link without an `<inertial>` is massless".to_owned()
        }
        ValueProblem::ZeroMassWithInertia => {
            "give the link's mass, or remove its `<inertial>` to make it massless".to_owned()
        }
        ValueProblem::InertiaNotPositive { .. } => {
            format!("the moments are {about}; check the signs, and the products of inertia `ixy`, `ixz`, `iyz`")
        }
        ValueProblem::InertiaTriangle { .. } => {
            format!("no principal moment of a rigid body exceeds the sum of the other two; the moments are {about}")
        }
        ValueProblem::LimitsReversed { lower, upper } if lower == upper => {
            "a joint that cannot move is `fixed`; `lower=\"0\" upper=\"0\"`, URDF's default, means no limits".to_owned()
        }
        ValueProblem::LimitsReversed { .. } => {
            "swap `lower` and `upper`; a joint that cannot move is `fixed`".to_owned()
        }
        ValueProblem::ZeroAxis => "give the direction the joint turns about or slides along, e.g. \
                                   `<axis xyz=\"0 0 1\"/>`; it need not be of unit length"
            .to_owned(),
        ValueProblem::LooksLikeDegrees { value, radians } => {
            format!("a URDF's angles are in radians: {}° is `{radians:?}`", number(*value))
        }
        // The module name asked for, and joints' and links' names: as a TOML `name`'s.
        ValueProblem::BadName { .. } | ValueProblem::BadLabel { .. } => return value_help("", problem),
        // Names a URDF repeats are its own problem (`UrdfProblem::DuplicateName`).
        ValueProblem::NameTaken { .. } => return None,
        // What a URDF cannot say.
        ValueProblem::WrongLength { .. }
        | ValueProblem::NotOnFixedRow
        | ValueProblem::NotPositive(_)
        | ValueProblem::WallTooThick { .. }
        | ValueProblem::InertiaWithShape
        | ValueProblem::MassAndDensity
        | ValueProblem::DensityWithoutShape
        | ValueProblem::RodHasNoVolume
        | ValueProblem::DhWithOrigin
        | ValueProblem::ZeroPitch
        | ValueProblem::PitchWithoutScrew
        | ValueProblem::InertiaCheckWithShape
        | ValueProblem::LooksLikeRadians { .. }
        | ValueProblem::NearRightAngle { .. } => return None,
    })
}

/// The words of a chain problem of a URDF: its joints and links by name, its fixes the file's.
/// `joint` is the one it points at and the link that joint moves.
pub(super) fn urdf_chain_parts(
    problem: &ChainProblem,
    (base, tip): &(String, String),
    joint: Option<&(String, String)>,
) -> Parts {
    let chain = format!("the chain from link `{base}` to link `{tip}`");
    let moving = "`revolute`, `continuous` or `prismatic`";
    match (problem, joint) {
        (ChainProblem::NoJointVariable, None) => {
            let help = format!(
                "a chain needs a {moving} `<joint>` from its base to its tip; add one, or choose another tip (`--tip`)"
            );
            Parts::new(format!("the chain is link `{base}` alone: it has no joint"))
                .label("one link".to_owned())
                .help(help)
        }
        (ChainProblem::NoJointVariable, Some(_)) => {
            Parts::new(format!("{chain} has no joint variable: its joints are all `fixed`"))
                .label("the first of them".to_owned())
                .help(format!("make one of them {moving}, or choose another tip (`--tip`)"))
        }
        (ChainProblem::TooManyJoints { joints, max }, _) => {
            Parts::new(format!("{chain} has {joints} joint variables; eomgen derives closed forms for at most {max}"))
                .label(format!("beyond the first {max} joints that move"))
                .help(
                    "the equations grow as the fourth power of the joint count; choose a shorter chain (`--base`, \
                     `--tip`), or make joints that never move `fixed`"
                        .to_owned(),
                )
        }
        (ChainProblem::MovesNoInertia, Some((joint, link))) => Parts::new(format!(
            "joint `{joint}` moves no mass or inertia that the joints before it do not already move, so the mass \
             matrix is singular"
        ))
        .label("this joint".to_owned())
        .help(format!("give link `{link}` or a link after it an `<inertial>` with mass, or make the joint `fixed`")),
        // Not found in a URDF's chain, which has no API asked for.
        (problem, _) => chain_parts(None, problem),
    }
}
