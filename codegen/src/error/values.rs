//! The words of a diagnostic (`Parts`), and what every reader says of a value problem alike: its
//! message and the words under the caret; only the help is worded per format (`toml`, `urdf`).

use super::{EndsProblem, ValueProblem};

/// The message of a value problem about `subject` ("`alpha` of joint 3").
pub(super) fn value_message(subject: &str, problem: &ValueProblem) -> String {
    match problem {
        ValueProblem::NotFinite(value) => format!("{subject} must be finite, found {}", number(*value)),
        ValueProblem::TooLarge { value, bound, unit } => {
            format!("{subject} must be within ±{bound:e} {unit}, found {}", number(*value))
        }
        ValueProblem::WrongLength { expected, found } => {
            format!("{subject} must have {expected} entries, found {found}")
        }
        ValueProblem::Negative(value) => format!("{subject} must not be negative, found {}", number(*value)),
        ValueProblem::NegativeMass(value) => format!("{subject} must not be negative, found {} kg", number(*value)),
        ValueProblem::ZeroMassWithInertia => format!("{subject} is zero but the inertia is not"),
        ValueProblem::InertiaNotPositive { moments } => {
            format!("{subject} is not positive semi-definite: principal moments {}", moments_text(moments))
        }
        ValueProblem::InertiaTriangle { moments } => {
            format!("{subject} is not physically possible: principal moments {}", moments_text(moments))
        }
        ValueProblem::LimitsReversed { lower, upper } => format!(
            "{subject} must be [lower, upper] with lower < upper, found [{}, {}]",
            number(*lower),
            number(*upper)
        ),
        ValueProblem::NotOnFixedRow => format!("{subject} is not allowed on a fixed row"),
        ValueProblem::BadName { .. } => format!("{subject} cannot be a Rust module name"),
        ValueProblem::BadLabel { .. } => format!("{subject} cannot be used as a name"),
        ValueProblem::NameTaken { of, row } => {
            let owner = if *of == "joint" { format!("joint {row}") } else { format!("joint {row}'s {of}") };
            format!("{subject} is already the name of {owner}")
        }
        ValueProblem::NotPositive(value) => format!("{subject} must be positive, found {}", number(*value)),
        ValueProblem::WallTooThick { wall, width, height } => format!(
            "{subject} has walls {} m thick, which fill its {} × {} m section",
            number(*wall),
            number(*width),
            number(*height)
        ),
        ValueProblem::InertiaWithShape => format!("{subject} cannot be given with a `shape`"),
        ValueProblem::MassAndDensity => format!("{subject} cannot be given with `mass`"),
        ValueProblem::DensityWithoutShape => format!("{subject} needs a `shape` to fill"),
        ValueProblem::RodHasNoVolume => format!("{subject} cannot fill a thin rod"),
        ValueProblem::DhWithOrigin => format!("{subject} cannot be given in a row placed by `origin` and `axis`"),
        ValueProblem::ZeroAxis => format!("{subject} has no direction"),
        ValueProblem::ZeroPitch => format!("{subject} must not be zero"),
        ValueProblem::PitchWithoutScrew => format!("{subject} is for a helical joint only"),
        ValueProblem::InertiaCheckWithShape => format!("{subject} has nothing to accept on a link with a `shape`"),
        ValueProblem::LooksLikeDegrees { value, .. } => {
            format!("{subject} is read as {} rad; did you mean {}°?", number(*value), number(*value))
        }
        ValueProblem::LooksLikeRadians { value, .. } => {
            format!("{subject} is read as {}°; did you mean {} rad?", number(*value), number(*value))
        }
        ValueProblem::NearRightAngle { value, quarter_turns, multiple } => {
            let name = right_angles(*quarter_turns);
            format!(
                "{subject} is {} rad, {:.1e} rad from {name}: too far to be taken as {name}",
                number(*value),
                (value - multiple).abs()
            )
        }
    }
}

/// The words under the caret of a value problem.
pub(super) fn value_label(problem: &ValueProblem) -> String {
    match problem {
        ValueProblem::NotFinite(_) => "not a finite number",
        ValueProblem::TooLarge { .. } => "too large",
        ValueProblem::WrongLength { expected, .. } => return format!("expected {expected} numbers"),
        ValueProblem::Negative(_) => "negative",
        ValueProblem::NegativeMass(_) => "negative mass",
        ValueProblem::ZeroMassWithInertia => "a body without mass has no inertia",
        ValueProblem::InertiaNotPositive { .. } => "a negative principal moment",
        ValueProblem::InertiaTriangle { .. } => "violates I1 + I2 ≥ I3",
        ValueProblem::LimitsReversed { lower, upper } if lower == upper => "an empty range",
        ValueProblem::LimitsReversed { .. } => "out of order",
        ValueProblem::NotOnFixedRow => "a fixed row has no joint variable",
        ValueProblem::BadName { reason, .. } | ValueProblem::BadLabel { reason } => reason,
        ValueProblem::NameTaken { of, .. } => return format!("a second {of} of this name"),
        ValueProblem::NotPositive(_) => "not positive",
        ValueProblem::WallTooThick { .. } => "no hole is left",
        ValueProblem::InertiaWithShape => "the shape gives the inertia",
        ValueProblem::MassAndDensity => "the mass is given too",
        ValueProblem::DensityWithoutShape => "no shape",
        ValueProblem::RodHasNoVolume => "a rod has no volume",
        ValueProblem::DhWithOrigin => "the row is placed by `origin` and `axis`",
        ValueProblem::ZeroAxis => "a zero vector",
        ValueProblem::ZeroPitch => "a screw that does not advance",
        ValueProblem::PitchWithoutScrew => "not a helical joint",
        ValueProblem::InertiaCheckWithShape => "a shape's inertia is always consistent",
        ValueProblem::LooksLikeDegrees { value, .. } => {
            return format!("{} rad is {:.1} turns", number(*value), value.abs() / std::f64::consts::TAU);
        }
        ValueProblem::LooksLikeRadians { value, degrees } => {
            return format!("{} rad is about {}°", number(*value), number(*degrees));
        }
        ValueProblem::NearRightAngle { quarter_turns, .. } => {
            return format!("not exactly {}", right_angles(*quarter_turns));
        }
    }
    .to_owned()
}

/// `k · π/2` in words: `π/2`, `-π/2`, `π`, `3π/2`, `2π`, …; `k` is a non-zero whole number.
pub(super) fn right_angles(quarter_turns: f64) -> String {
    let sign = if quarter_turns < 0.0 { "-" } else { "" };
    let k = quarter_turns.abs();
    let (whole, over) = if k % 2.0 == 0.0 { (k / 2.0, "") } else { (k, "/2") };
    let factor = if whole > 1.0 { number(whole) } else { String::new() };
    format!("{sign}{factor}π{over}")
}

/// A number as TOML writes it (`nan`, `inf`), otherwise as Rust does.
pub(super) fn number(value: f64) -> String {
    if value.is_nan() {
        "nan".to_owned()
    } else if value.is_infinite() {
        if value > 0.0 { "inf".to_owned() } else { "-inf".to_owned() }
    } else if value != 0.0 && (value.abs() >= 1e6 || value.abs() < 1e-4) {
        format!("{value:e}")
    } else {
        value.to_string()
    }
}

pub(super) fn moments_text(moments: &[f64; 3]) -> String {
    // Rounded to 5 significant digits, so that rounding noise does not show.
    let moments: Vec<String> = moments.iter().map(|m| number(format!("{m:.4e}").parse().unwrap_or(*m))).collect();
    moments.join(", ")
}

/// The words of a rendered error.
pub(super) struct Parts {
    pub(super) message: String,
    pub(super) label: Option<String>,
    pub(super) help: Option<String>,
}

impl Parts {
    pub(super) fn new(message: String) -> Parts {
        Parts { message, label: None, help: None }
    }

    pub(super) fn label(self, label: String) -> Parts {
        Parts { label: Some(label), ..self }
    }

    pub(super) fn help(self, help: String) -> Parts {
        Parts { help: Some(help), ..self }
    }

    /// With the help line `help`, when there is one.
    pub(super) fn maybe_help(self, help: Option<String>) -> Parts {
        Parts { help: help.or(self.help), ..self }
    }
}

/// The words of a tree's chain that cannot end where asked, its links called `one` (and `many`):
/// a URDF's links, an MJCF model's bodies.
pub(super) fn ends_parts(problem: &EndsProblem, (one, many): (&str, &str)) -> Parts {
    match problem {
        EndsProblem::NoSuch { end, name, suggestion } => {
            Parts::new(format!("the {end} {one} `{name}` is not in the file"))
                .maybe_help(suggestion.as_ref().map(|suggestion| format!("did you mean `{suggestion}`?")))
        }
        EndsProblem::NotBelow { base, tip, above_both: None } => {
            Parts::new(format!("{one} `{tip}` does not hang below {one} `{base}`, so they bound no chain"))
                .help("the base is the fixed end, the tip the moving one: is it the other way round?".to_owned())
        }
        EndsProblem::NotBelow { base, tip, above_both: Some(common) } => Parts::new(format!(
            "{many} `{base}` and `{tip}` are on different branches below {one} `{common}`, so they bound no chain"
        ))
        .help(format!(
            "a chain runs from the base down to a {one} below it: give a base that `{tip}` hangs below, `{common}` or \
             a {one} above it"
        )),
        EndsProblem::AmbiguousTip { base, leaves } => Parts::new(format!(
            "the tree below {one} `{base}` ends in {} {many}, so the tip is not clear",
            leaves.len()
        ))
        .help(format!("choose one with `--tip` (or `.tip(…)` in a build script): {}", listed(leaves))),
    }
}

/// Names in backticks, separated by commas: "`camera`, `forearm`".
pub(super) fn listed(names: &[String]) -> String {
    names.iter().map(|name| format!("`{name}`")).collect::<Vec<_>>().join(", ")
}
