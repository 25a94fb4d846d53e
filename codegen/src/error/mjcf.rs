//! An MJCF file's problems in its own words: its elements and attributes as MuJoCo's XML
//! reference names them, its bodies and joints by name, its fixes in MJCF.

use super::toml::{did_you_mean, value_help};
use super::urdf::urdf_chain_parts;
use super::values::{Parts, ends_parts, number, value_label, value_message};
use super::{ChainProblem, MjcfProblem, ValueProblem};

/// The words of an MJCF file's problem.
pub(super) fn mjcf_parts(problem: &MjcfProblem) -> Parts {
    match problem {
        MjcfProblem::NotXml(message) => {
            Parts::new("the file is not well-formed XML".to_owned()).label(message.clone()).help(
                "an MJCF model is XML: each element is closed within the one it is in, and each value quoted"
                    .to_owned(),
            )
        }
        MjcfProblem::Truncated => Parts::new("the file ends before `</mujoco>`".to_owned())
            .label("the file ends here".to_owned())
            .help("is it cut short? each element must be closed, and `</mujoco>` closes the file".to_owned()),
        MjcfProblem::NotMujoco { found } => Parts::new(format!("the top element is `<{found}>`, not `<mujoco>`"))
            .label("expected `<mujoco model=\"…\">`".to_owned())
            .help("an MJCF model is one `<mujoco>` element; an included file is one too".to_owned()),
        MjcfProblem::Include { file, reason } => {
            Parts::new(format!("the included file `{file}` cannot be read: {reason}"))
                .label("this include".to_owned())
                .help(
                    "an `<include file=\"…\">` is found relative to the folder of the model that includes it"
                        .to_owned(),
                )
        }
        MjcfProblem::MissingAttribute { element, attribute } => {
            Parts::new(format!("{element} has no `{attribute}` attribute")).label(format!("`{attribute}` missing"))
        }
        MjcfProblem::NotNumbers { element, expected: (fewest, most), found } => {
            let numbers = match (fewest, most) {
                (1, 1) => "a number".to_owned(),
                (fewest, most) if fewest == most => format!("{fewest} numbers"),
                (fewest, most) => format!("{fewest} to {most} numbers"),
            };
            let message = if found.trim().is_empty() {
                format!("{element} is missing or empty, where MJCF takes {numbers}")
            } else {
                format!("{element} is `{found}`, not {numbers}")
            };
            let misspelt = found.split_whitespace().any(|word| word.parse::<f64>().is_err());
            Parts::new(message).label(format!("expected {numbers}, separated by spaces")).maybe_help(misspelt.then(
                || {
                    "write numbers as `0.02` or `2e-2`, without units: MJCF's are m, kg and s, and degrees unless \
                 `<compiler angle=\"radian\">`"
                        .to_owned()
                },
            ))
        }
        MjcfProblem::TwoOrientations { element, given } => Parts::new(format!(
            "{element} has {} orientations: {}",
            given.len(),
            given.iter().map(|attribute| format!("`{attribute}`")).collect::<Vec<_>>().join(", ")
        ))
        .label("the second".to_owned())
        .help("MJCF takes one of `quat`, `axisangle`, `euler`, `xyaxes`, `zaxis` per element: keep one".to_owned()),
        MjcfProblem::Keyword { element, found, known } => Parts::new(format!("{element} is `{found}`"))
            .label("not a keyword it takes".to_owned())
            .help(did_you_mean(found, "the keywords", known)),
        MjcfProblem::Value { element, problem } => {
            Parts::new(value_message(element, problem)).label(value_label(problem)).maybe_help(mjcf_value_help(problem))
        }
        MjcfProblem::DuplicateName { what, name } => Parts::new(format!("two {} are named `{name}`", plural(what)))
            .label("the second".to_owned())
            .help(format!("each {what} needs a name of its own: rename one of them")),
        MjcfProblem::UnknownClass { element, class, suggestion } => {
            Parts::new(format!("{element} names default class `{class}`, which the file does not define"))
                .label("no such class".to_owned())
                .maybe_help(suggestion.as_ref().map(|suggestion| format!("did you mean `{suggestion}`?")))
        }
        MjcfProblem::Unsupported { element, what, help } => {
            Parts::new(format!("{element} is {what}, which eomgen does not model"))
                .label("here".to_owned())
                .help((*help).to_owned())
        }
        MjcfProblem::Ends(problem) => ends_parts(problem, ("body", "bodies")),
        MjcfProblem::Chain { problem: ChainProblem::MovesNoInertia, joint: Some((joint, body)), .. } => {
            Parts::new(format!(
                "joint `{joint}` moves no mass or inertia that the joints before it do not already move, so the \
                 mass matrix is singular"
            ))
            .label("this joint".to_owned())
            .help(format!(
                "give body `{body}` or a body below it a `<geom>` with mass or an `<inertial>`, or remove the joint"
            ))
        }
        MjcfProblem::Chain { problem, ends, joint } => urdf_chain_parts(problem, ends, joint.as_ref()),
    }
}

/// `what`, more than one: "bodies", "joints", "default classes".
fn plural(what: &str) -> String {
    match what.strip_suffix('y') {
        Some(stem) => format!("{stem}ies"),
        None if what.ends_with('s') => format!("{what}es"),
        None => format!("{what}s"),
    }
}

/// How to fix a value problem of an MJCF file, when there is more to say than the message.
fn mjcf_value_help(problem: &ValueProblem) -> Option<String> {
    Some(match problem {
        ValueProblem::NotFinite(_) => "give a finite number; MJCF's units are m, kg and s".to_owned(),
        ValueProblem::TooLarge { .. } => {
            "values this large are taken for mistakes; MJCF's units are m, kg and s".to_owned()
        }
        ValueProblem::Negative(_) => {
            "`damping`, `frictionloss` and `armature` are 0 or more; leave one out for none".to_owned()
        }
        ValueProblem::NegativeMass(_) => "a mass is in kg, 0 or more".to_owned(),
        ValueProblem::ZeroMassWithInertia => "give the body's mass, or its inertia as 0".to_owned(),
        ValueProblem::InertiaNotPositive { .. } | ValueProblem::InertiaTriangle { .. } => {
            "the moments are about the centre of mass, in kg·m²: `diaginertia` (principal) or `fullinertia` \
             (`ixx iyy izz ixy ixz iyz`)"
                .to_owned()
        }
        ValueProblem::LimitsReversed { .. } => "`range` is `lower upper`, lower first".to_owned(),
        ValueProblem::ZeroAxis => {
            "give the direction the joint turns about or slides along, e.g. `axis=\"0 0 1\"`".to_owned()
        }
        ValueProblem::LooksLikeDegrees { value, radians } => format!(
            "`<compiler angle=\"radian\">` makes angles radians: {}° is `{radians:?}`; or remove `angle=\"radian\"`, \
             as MJCF's angles are degrees by default",
            number(*value)
        ),
        ValueProblem::LooksLikeRadians { value, degrees } => format!(
            "MJCF's angles are degrees unless `<compiler angle=\"radian\">` says otherwise: `{}` rad is `{}`°; add \
             `<compiler angle=\"radian\"/>` if the file's angles are radians",
            number(*value),
            number(*degrees)
        ),
        ValueProblem::BadName { .. } | ValueProblem::BadLabel { .. } => return value_help("", problem),
        ValueProblem::NotPositive(_) => "a geom's sizes and density are positive".to_owned(),
        _ => return None,
    })
}
