//! What can be wrong with a robot description, and how it is shown to a person.
//!
//! A wrong description is one [`Error::Description`] holding every [`Problem`] found in it (up
//! to [`MAX_PROBLEMS`]), in file order. A problem found in the text carries a [`Location`] (byte
//! span, line, column and the line itself), and one about a `[[joints]]` row carries the row
//! index (0-based here, "joint 1" for the first row when shown) and the field. The other
//! variants of [`Error`] are about files and folders, not about what a description says.
//! [`Error`]'s `Display` renders each problem like rustc does, separated by blank lines, and this
//! module is the only place that knows how ([`write_plain`] for a message about no text):
//!
//! ```text
//! error: unknown field `aplha` in joint 1
//!  --> robots/arm.toml:7:1
//!   |
//! 7 | aplha = 0.5
//!   | ^^^^^ unknown field
//!   |
//!   = help: did you mean `alpha`? known fields: type, a, alpha, d, theta, limits, friction, armature, link
//! ```

use std::fmt;
use std::io;
use std::ops::Range;
use std::path::{Path, PathBuf};

use eomgen_runtime::chain::{JointKind, SNAP_TOLERANCE};

use crate::suggest::closest;

/// A place in a description's text.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Location {
    /// Byte range in the source.
    pub span: Range<usize>,
    /// 1-based line of the span's start.
    pub line: usize,
    /// 1-based column of the span's start, counted in characters.
    pub column: usize,
    /// The line holding the span's start, without its line break.
    pub line_text: String,
    /// How many characters of `line_text` the span covers (at least 1).
    pub width: usize,
}

impl Location {
    /// The location of `span` in `source`; the span is clamped to the source and widened to
    /// character boundaries.
    pub fn new(source: &str, span: Range<usize>) -> Location {
        let floor = |mut i: usize| {
            i = i.min(source.len());
            while !source.is_char_boundary(i) {
                i -= 1;
            }
            i
        };
        let start = floor(span.start);
        let end = floor(span.end.max(span.start)).max(start);
        let line_start = source[..start].rfind('\n').map_or(0, |i| i + 1);
        let line_end = source[start..].find('\n').map_or(source.len(), |i| start + i);
        let line_text = source[line_start..line_end].trim_end_matches('\r').to_owned();
        let line = source[..start].matches('\n').count() + 1;
        let column = source[line_start..start].chars().count() + 1;
        let width = source[start..end.min(line_end)].chars().count().max(1);
        Location { span: start..end, line, column, line_text, width }
    }
}

/// The most problems of one description that an [`Error`] keeps and shows; the rest are counted.
pub const MAX_PROBLEMS: usize = 20;

/// A problem with the file itself, before any TOML is read.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum FileProblem {
    /// The path names a directory.
    Directory,
    /// The file has no content (0 bytes or only whitespace).
    Empty,
    /// The file is not text: `byte` at `offset` (1-based `line` and `column`) is not valid
    /// UTF-8, or is a NUL.
    Binary {
        /// Byte offset of the bad byte.
        offset: usize,
        /// The bad byte.
        byte: u8,
        /// Its 1-based line.
        line: usize,
        /// Its 1-based column, in characters of the valid text before it.
        column: usize,
    },
    /// Options of a URDF's reading ([`UrdfOptions`](crate::UrdfOptions)) given for a TOML
    /// description, which has no tree to choose a chain from and says its own name and gravity.
    UrdfOptions {
        /// The options given, by their field names: `base`, `tip`, `name`, `gravity`,
        /// `inertia_warn`.
        given: Vec<&'static str>,
    },
}

/// A problem with a field's presence or type.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum FieldProblem {
    /// The table has no field of this name; `known` are the fields it has.
    Unknown {
        /// The fields the table accepts.
        known: &'static [&'static str],
    },
    /// A required field is absent.
    Missing,
    /// The value has the wrong TOML type.
    WrongType {
        /// The TOML type the field takes.
        expected: &'static str,
        /// The TOML type it holds.
        found: String,
    },
    /// An entry of an array has the wrong TOML type.
    WrongElementType {
        /// The TOML type the entries take.
        expected: &'static str,
        /// The TOML type this entry has.
        found: String,
    },
    /// A string field (or a one-key table such as `shape`) holds none of the accepted words,
    /// `known`.
    UnknownVariant {
        /// The word given.
        found: Box<str>,
        /// The accepted words.
        known: Vec<&'static str>,
    },
}

/// A problem with a well-typed value.
#[derive(Clone, Debug, PartialEq)]
pub enum ValueProblem {
    /// NaN or ±infinity.
    NotFinite(f64),
    /// Larger in magnitude than `bound` (in `unit`), which no real robot needs.
    TooLarge {
        /// The value given, in `unit`.
        value: f64,
        /// The largest magnitude accepted, in `unit`.
        bound: f64,
        /// The unit of both, as written in the message.
        unit: &'static str,
    },
    /// An array with the wrong number of entries.
    WrongLength {
        /// How many entries the field takes.
        expected: usize,
        /// How many it has.
        found: usize,
    },
    /// A quantity that cannot be negative (friction coefficients, armature) is.
    Negative(f64),
    /// A body's mass is negative.
    NegativeMass(f64),
    /// A body has zero mass but a non-zero inertia.
    ZeroMassWithInertia,
    /// The inertia tensor has a negative eigenvalue.
    InertiaNotPositive {
        /// The principal moments (eigenvalues), kg·m².
        moments: [f64; 3],
    },
    /// The principal moments violate `I1 + I2 ≥ I3`.
    InertiaTriangle {
        /// The principal moments (eigenvalues), kg·m².
        moments: [f64; 3],
    },
    /// `limits = [lower, upper]` with `lower ≥ upper`.
    LimitsReversed {
        /// The first entry, in SI units.
        lower: f64,
        /// The second entry, in SI units.
        upper: f64,
    },
    /// `limits`, `friction` or `armature` on a `fixed` row, which has no joint variable.
    NotOnFixedRow,
    /// `name` cannot become a Rust module name.
    BadName {
        /// Why not, as written in the message.
        reason: &'static str,
        /// A name close to it that would do, if there is one.
        suggestion: Option<String>,
    },
    /// A joint's or a link's `name` cannot name it.
    BadLabel {
        /// Why not, as written under the caret.
        reason: &'static str,
    },
    /// A joint's or a link's `name` is the name of an earlier row's.
    NameTaken {
        /// `"joint"` or `"link"`.
        of: &'static str,
        /// The earlier row, 1-based.
        row: usize,
    },
    /// A shape's dimension or a density is zero or negative.
    NotPositive(f64),
    /// A tube's walls (m) meet: no hole is left in its `width` × `height` section.
    WallTooThick {
        /// The wall thickness, m.
        wall: f64,
        /// The section's outer width, m.
        width: f64,
        /// The section's outer height, m.
        height: f64,
    },
    /// `inertia` given beside a `shape`, which determines it.
    InertiaWithShape,
    /// `density` given beside `mass` on a shaped link.
    MassAndDensity,
    /// `density` on a link without a `shape`.
    DensityWithoutShape,
    /// `density` on a thin rod, which has no volume.
    RodHasNoVolume,
    /// A DH parameter given in a row that gives its placement by `origin` or `axis`.
    DhWithOrigin,
    /// A joint `axis` of zero length, which has no direction.
    ZeroAxis,
    /// `inertia_check` on a link with a `shape`, whose inertia is always consistent.
    InertiaCheckWithShape,
    /// An angle in radians that is larger than 2π and, read as degrees, a whole multiple of 15°
    /// (`alpha = 90` without `angles = "degrees"`). Only ever a warning: the value is taken as
    /// written.
    LooksLikeDegrees {
        /// The value written, taken as radians.
        value: f64,
        /// The same number read as degrees, in radians (snapped like any angle).
        radians: f64,
    },
    /// In a file of degrees (`angles = "degrees"`), a value that reads as radians: an angle
    /// within 1e-4 of a non-zero multiple of π/2 read as radians (`alpha = 1.5708`, which is
    /// 1.57°), or a revolute joint's limits both under 7 in magnitude (`limits = [-2.9, 2.9]`,
    /// ±2.9° as written). Only ever a warning: the value is taken as written, in degrees.
    LooksLikeRadians {
        /// The value written, taken as degrees.
        value: f64,
        /// What it would be if it were radians, in degrees, rounded as a person writes them
        /// (90 for 1.5708; two decimals where no whole number is near).
        degrees: f64,
    },
    /// An `alpha` or `theta` in radians within 1e-3 rad of a non-zero multiple of π/2, but not
    /// within the snap tolerance ([`eomgen_runtime::chain::SNAP_TOLERANCE`]) that would make it
    /// that multiple (`alpha = 1.5708`). Only ever a warning: the value is taken as written.
    NearRightAngle {
        /// The value written, rad.
        value: f64,
        /// `k` of the multiple `k · π/2` it is close to: a whole number, not zero.
        quarter_turns: f64,
        /// That multiple, `k · π/2`, rad: what the value would be taken as if written exactly.
        multiple: f64,
    },
}

impl ValueProblem {
    /// Whether `inertia_check = "warn"` turns this problem into a warning (and
    /// `inertia_check = "accept"` into an accepted finding, [`Warning::accepted`]): a body that is
    /// inconsistent as published (a zero mass with inertia, a bare rotor inertia; principal moments
    /// that violate the triangle inequality) but whose mass matrix is still symmetric and positive
    /// semi-definite. A negative principal moment, a negative mass and every other problem stay
    /// errors: no computation can use them.
    pub fn is_accepted_by_warn(&self) -> bool {
        match self {
            ValueProblem::ZeroMassWithInertia | ValueProblem::InertiaTriangle { .. } => true,
            ValueProblem::NotFinite(_)
            | ValueProblem::TooLarge { .. }
            | ValueProblem::WrongLength { .. }
            | ValueProblem::Negative(_)
            | ValueProblem::NegativeMass(_)
            | ValueProblem::InertiaNotPositive { .. }
            | ValueProblem::LimitsReversed { .. }
            | ValueProblem::NotOnFixedRow
            | ValueProblem::BadName { .. }
            | ValueProblem::BadLabel { .. }
            | ValueProblem::NameTaken { .. }
            | ValueProblem::NotPositive(_)
            | ValueProblem::WallTooThick { .. }
            | ValueProblem::InertiaWithShape
            | ValueProblem::MassAndDensity
            | ValueProblem::DensityWithoutShape
            | ValueProblem::RodHasNoVolume
            | ValueProblem::DhWithOrigin
            | ValueProblem::ZeroAxis
            | ValueProblem::InertiaCheckWithShape
            | ValueProblem::LooksLikeDegrees { .. }
            | ValueProblem::LooksLikeRadians { .. }
            | ValueProblem::NearRightAngle { .. } => false,
        }
    }
}

/// A problem with the chain as a whole.
#[derive(Clone, Debug, PartialEq)]
pub enum ChainProblem {
    /// No `[[joints]]` rows.
    NoRows,
    /// Only `fixed` rows: nothing moves.
    NoJointVariable,
    /// More rows than the generator accepts.
    TooLong {
        /// The rows given.
        rows: usize,
        /// The most accepted.
        max: usize,
    },
    /// More joint variables than the generator derives closed forms for.
    TooManyJoints {
        /// The joint variables given.
        joints: usize,
        /// The most accepted.
        max: usize,
    },
    /// The problem's row moves no inertia of its own: `M(q)` is singular.
    MovesNoInertia,
    /// `api = "planar"`, but the problem's row moves the chain out of the base x–y plane.
    NotPlanar {
        /// The row's joint kind.
        kind: JointKind,
        /// The joint axis, a unit vector in the base frame, where it is out of place.
        axis: [f64; 3],
        /// What is wrong, from [`eomgen_runtime::reference::check_planar`].
        reason: String,
    },
    /// The chain has the spatial API and carries mass, but the description gives no `gravity`,
    /// so the default (along −y, which suits a planar arm drawn in the x–y plane) was taken.
    /// Only ever a warning: the default stands.
    DefaultGravity {
        /// The default taken, m/s², base frame.
        gravity: [f64; 3],
        /// Why the chain is spatial: the 0-based row that moves it out of the base x–y plane, or
        /// `None` for a planar chain given `api = "spatial"`.
        out_of_plane: Option<usize>,
    },
}

/// What is wrong, by where in the reading it was found.
#[derive(Clone, Debug, PartialEq)]
pub enum ProblemKind {
    /// The file is empty or not text; nothing else is looked at.
    File(FileProblem),
    /// The text is not valid TOML (the parser's message); nothing else is looked at.
    Syntax(String),
    /// A field is unknown, missing or of the wrong type.
    Field(FieldProblem),
    /// A value is well-typed but not acceptable.
    Value(ValueProblem),
    /// The chain of a TOML description as a whole is not acceptable (a URDF's is a
    /// [`UrdfProblem::Chain`], which names its links and joints).
    Chain(ChainProblem),
    /// What a URDF file says is not acceptable, or not a chain eomgen can take.
    Urdf(UrdfProblem),
}

/// A problem with a URDF file. Elements are named as a person finds them: "joint `elbow`",
/// "link `forearm`'s `<inertial>`".
#[derive(Clone, Debug, PartialEq)]
pub enum UrdfProblem {
    /// The text is not well-formed XML (the parser's message).
    NotXml(String),
    /// The text ends before the top element is closed: the file is cut short.
    Truncated,
    /// The file uses xacro (`xacro:` elements or `${…}` expressions), which must be expanded first.
    Xacro,
    /// The top element is not `<robot>`.
    NotRobot {
        /// The top element's name.
        found: String,
    },
    /// `<robot>` has no `<link>`.
    NoLinks,
    /// An element lacks an attribute it needs.
    MissingAttribute {
        /// The element, in words.
        element: String,
        /// The attribute.
        attribute: &'static str,
    },
    /// An element lacks a child element it needs (a joint's `<parent>`, an inertial's `<mass>`).
    MissingElement {
        /// The element, in words.
        element: String,
        /// The child element's tag.
        child: &'static str,
    },
    /// An attribute is not the numbers it should hold.
    NotNumbers {
        /// The element and attribute, in words.
        element: String,
        /// How many numbers it takes.
        expected: usize,
        /// The text found.
        found: String,
    },
    /// A value is well-formed but not acceptable (not finite, a zero axis, a body that cannot be).
    Value {
        /// The element, in words.
        element: String,
        /// What is wrong.
        problem: ValueProblem,
    },
    /// Two links, or two joints, share a name.
    DuplicateName {
        /// `"link"` or `"joint"`.
        what: &'static str,
        /// The shared name.
        name: String,
    },
    /// A joint names a link that does not exist.
    UnknownLink {
        /// The joint.
        joint: String,
        /// The link named.
        link: String,
        /// A close existing link's name, if any.
        suggestion: Option<String>,
    },
    /// A link is the child of two joints.
    TwoParents {
        /// The link.
        link: String,
        /// The joint that names it first.
        first: String,
        /// The joint that names it again.
        second: String,
    },
    /// The joints form a cycle through this link.
    Cycle {
        /// A link on the cycle.
        link: String,
        /// The joints of the cycle, in file order.
        joints: Vec<String>,
    },
    /// More than one link is nobody's child.
    Roots {
        /// The links that are nobody's child, in file order.
        roots: Vec<String>,
    },
    /// A joint type that is not URDF's.
    UnknownJointType {
        /// The joint.
        joint: String,
        /// The type given.
        found: String,
    },
    /// A joint on the chain is of a type eomgen does not model (`floating`, `planar`), or
    /// follows another (`mimic`).
    Unsupported {
        /// The joint.
        joint: String,
        /// What it is.
        kind: &'static str,
    },
    /// The base or tip asked for is no link of the file.
    NoSuchLink {
        /// `"base"` or `"tip"`.
        end: &'static str,
        /// The name asked for.
        name: String,
        /// A close existing link's name, if any.
        suggestion: Option<String>,
    },
    /// The tip asked for does not hang below the base.
    NotBelow {
        /// The base link.
        base: String,
        /// The tip link.
        tip: String,
        /// The nearest link both hang below, where they are on different branches (siblings, or
        /// cousins); `None` where the base hangs below the tip (the two are the other way round).
        above_both: Option<String>,
    },
    /// No tip is given and the tree below the base has more than one leaf.
    AmbiguousTip {
        /// The base link.
        base: String,
        /// The leaves below it.
        leaves: Vec<String>,
    },
    /// The chain from the base to the tip is not one eomgen takes: its joints are all `fixed`,
    /// too many of them move, or one moves no inertia.
    Chain {
        /// What is wrong.
        problem: ChainProblem,
        /// The chain's base and tip links.
        ends: (String, String),
        /// The joint the problem points at, with the link it moves (its child): the first joint
        /// of the chain when none moves, `None` when the chain has no joint.
        joint: Option<(String, String)>,
    },
}

/// One thing wrong with a description.
#[derive(Clone, Debug, PartialEq)]
pub struct Problem {
    /// Where in the text, when known.
    pub location: Option<Location>,
    /// The 0-based `[[joints]]` row it is about, if any.
    pub row: Option<usize>,
    /// The dotted field path inside the row (or the top level), e.g. `alpha`, `link.mass`;
    /// empty when the problem is about no one field.
    pub field: String,
    /// What is wrong.
    pub kind: ProblemKind,
}

/// Why robot descriptions could not be loaded, or their modules not written.
///
/// [`Error::Description`] is the user's file being wrong; every other variant is about reading
/// or writing files, or about several descriptions given together.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The description in `file` is wrong: its first [`MAX_PROBLEMS`] problems in file order,
    /// and how many more were found.
    Description {
        /// The description file.
        file: PathBuf,
        /// Its problems, at most [`MAX_PROBLEMS`].
        problems: Vec<Problem>,
        /// How many more were found and are not in `problems`.
        more: usize,
    },
    /// The file could not be read (missing, unreadable).
    Io {
        /// The file or folder.
        file: PathBuf,
        /// Why it could not be read.
        #[source]
        source: io::Error,
    },
    /// A generated file could not be written.
    Write {
        /// The file or folder.
        file: PathBuf,
        /// Why it could not be written.
        #[source]
        source: io::Error,
    },
    /// The build-script API was asked to write to `OUT_DIR`, but it is not set (not running
    /// inside a build script).
    NoOutDir,
    /// Two descriptions given together share a `name`, so both would become `<name>.rs`.
    DuplicateName {
        /// The shared name.
        name: String,
        /// The description given first.
        first: PathBuf,
        /// The one given later, which the error points at.
        second: PathBuf,
    },
    /// A build would write one generated file twice with different contents: two [`crate::Config`]s
    /// generate a robot of the same name into one folder (its `f64` and its `f32` module, say).
    /// Nothing of the second is written.
    WrittenTwice {
        /// The file.
        file: PathBuf,
    },
    /// A function to generate was named that the catalogue does not have
    /// ([`crate::Config::functions`], `eomgen generate --functions`).
    UnknownFunction {
        /// The name as given.
        name: String,
        /// The known name nearest to it, if one is near.
        suggestion: Option<&'static str>,
    },
    /// The functions to generate were given as an empty list.
    NoFunctions,
    /// Several of the descriptions given together ([`crate::load_all`]) are wrong: each one's
    /// error, in the order the files were given; always two or more.
    Several(Vec<Error>),
}

/// Something a valid description says that is probably not what its author meant: the chain is
/// built, and the problem is shown as `warning:`, with a caret under the value.
///
/// Two kinds: an inconsistent body that a link explicitly accepts (`inertia_check = "warn"`),
/// shown with the words and the caret of the error it would otherwise be
/// ([`ValueProblem::is_accepted_by_warn`]); and what is valid but looks like a slip, which is never an
/// error: an angle in radians that reads as degrees ([`ValueProblem::LooksLikeDegrees`]), a rounded
/// multiple of π/2 ([`ValueProblem::NearRightAngle`]), and a spatial chain on the default gravity
/// ([`ChainProblem::DefaultGravity`]).
///
/// A body accepted knowingly (`inertia_check = "accept"`) is no warning: [`crate::load_with_warnings`]
/// and [`crate::Config`] leave it out. [`crate::Loaded::load_with_accepted`] gives it, for a person
/// reviewing the description (`eomgen check`), as a `Warning` with [`Warning::accepted`] set,
/// shown as `note:` with the words and the caret of the warning `"warn"` would give.
#[derive(Clone, Debug, PartialEq)]
pub struct Warning {
    /// The description it is about.
    pub file: PathBuf,
    /// What is inconsistent, and where.
    pub problem: Problem,
    /// Whether the description accepts it knowingly (`inertia_check = "accept"`): then it is
    /// shown as a `note:`, and only where asked for ([`crate::Loaded::load_with_accepted`]).
    pub accepted: bool,
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let level = if self.accepted { Level::Note } else { Level::Warning };
        self.problem.render(f, level, &self.file)
    }
}

impl Error {
    /// The problems of a wrong description, in file order; none for the other variants
    /// ([`Error::Several`] holds each file's error).
    pub fn problems(&self) -> &[Problem] {
        match self {
            Error::Description { problems, .. } => problems,
            Error::Io { .. }
            | Error::Write { .. }
            | Error::NoOutDir
            | Error::DuplicateName { .. }
            | Error::WrittenTwice { .. }
            | Error::UnknownFunction { .. }
            | Error::NoFunctions
            | Error::Several(_) => &[],
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Description { file, problems, more } => {
                for (index, problem) in problems.iter().enumerate() {
                    if index > 0 {
                        f.write_str("\n\n")?;
                    }
                    problem.render(f, Level::Error, file)?;
                }
                if *more > 0 {
                    let plural = if *more == 1 { "problem is" } else { "problems are" };
                    let message =
                        format!("{more} more {plural} not shown ({} in `{}`)", more + problems.len(), file.display());
                    f.write_str("\n\n")?;
                    write_plain(f, &message, Some("fix the ones above and check again"))?;
                }
                Ok(())
            }
            Error::Io { file, source } => {
                let message = format!("cannot read `{}`: {}", file.display(), io_reason(source));
                render(f, Level::Error, &message, None, None, Some((file, None)))
            }
            Error::Write { file, source } => {
                let message = format!("cannot write `{}`: {}", file.display(), io_reason(source));
                render(f, Level::Error, &message, None, None, Some((file, None)))
            }
            Error::WrittenTwice { file } => write_plain(
                f,
                &format!(
                    "`{}` is written twice in this build, with different contents: two `Config`s generate a robot \
                     of this name into one folder (its f64 and its f32 module, say)",
                    file.display()
                ),
                Some(
                    "give one of them its own file name with `.file_suffix(\"_f32\")` (and include it as \
                     `include_robot!(\"<name>_f32\")`), or its own `.out_dir(…)`",
                ),
            ),
            Error::UnknownFunction { name, suggestion } => {
                let known = "`eomgen generate --help` lists the functions and their groups";
                let help = match suggestion {
                    Some(suggestion) => format!("did you mean `{suggestion}`? {known}"),
                    None => known.to_owned(),
                };
                write_plain(f, &format!("no function or group named `{name}` to generate"), Some(&help))
            }
            Error::NoFunctions => write_plain(
                f,
                "no function to generate: the list of functions is empty",
                Some(
                    "name functions or groups (`eomgen generate --help` lists them), or leave the list out for every function",
                ),
            ),
            Error::NoOutDir => write_plain(
                f,
                "OUT_DIR is not set",
                Some("call this from a build script, or give the output directory explicitly"),
            ),
            Error::DuplicateName { name, first, second } => render(
                f,
                Level::Error,
                &format!("`{}` and `{}` are both named `{name}`", first.display(), second.display()),
                None,
                Some(&format!(
                    "each robot becomes the module and the file `{name}.rs`; give one of them another `name`"
                )),
                Some((second, None)),
            ),
            Error::Several(errors) => {
                for (index, error) in errors.iter().enumerate() {
                    if index > 0 {
                        f.write_str("\n\n")?;
                    }
                    error.fmt(f)?;
                }
                Ok(())
            }
        }
    }
}

/// Writes a diagnostic that points at no file: `error: {message}`, then `  = help: {help}`.
/// Every eomgen error that is about no text is shown this way (the command line's usage errors
/// too).
pub fn write_plain(f: &mut fmt::Formatter<'_>, message: &str, help: Option<&str>) -> fmt::Result {
    render(f, Level::Error, message, None, help, None)
}

/// Writes a diagnostic the way rustc does: the message, then, when `at` names a file, ` --> ` and
/// the file (with the line and a caret under the span when the location is known), then the help
/// and, for a [`Level::Note`], the line that says why it is only a note.
fn render(
    f: &mut fmt::Formatter<'_>,
    level: Level,
    message: &str,
    label: Option<&str>,
    help: Option<&str>,
    at: Option<(&Path, Option<&Location>)>,
) -> fmt::Result {
    let note = match level {
        Level::Note => Some(ACCEPTED_NOTE),
        Level::Error | Level::Warning => None,
    };
    let level = match level {
        Level::Error => "error",
        Level::Warning => "warning",
        Level::Note => "note",
    };
    write!(f, "{level}: {message}")?;
    let location = match at {
        None => None,
        Some((file, None)) => {
            write!(f, "\n --> {}", file.display())?;
            None
        }
        Some((file, Some(location))) => Some((file, location)),
    };
    let Some((file, location)) = location else {
        if let Some(help) = help {
            write!(f, "\n  = help: {help}")?;
        }
        if let Some(note) = note {
            write!(f, "\n  = note: {note}")?;
        }
        return Ok(());
    };
    let number = location.line.to_string();
    let pad = " ".repeat(number.len());
    writeln!(f, "\n{pad}--> {}:{}:{}", file.display(), location.line, location.column)?;
    writeln!(f, "{pad} |")?;
    // Tabs are shown as four spaces, so the carets stay under the span.
    let shown = location.line_text.replace('\t', "    ");
    let before: usize =
        location.line_text.chars().take(location.column - 1).map(|c| if c == '\t' { 4 } else { 1 }).sum();
    writeln!(f, "{number} |{}{shown}", if shown.is_empty() { "" } else { " " })?;
    write!(f, "{pad} | {}{}", " ".repeat(before), "^".repeat(location.width))?;
    if let Some(label) = label {
        write!(f, " {label}")?;
    }
    if help.is_some() || note.is_some() {
        write!(f, "\n{pad} |")?;
    }
    if let Some(help) = help {
        write!(f, "\n{pad} = help: {help}")?;
    }
    if let Some(note) = note {
        write!(f, "\n{pad} = note: {note}")?;
    }
    Ok(())
}

/// Why a [`Level::Note`] is not a warning.
const ACCEPTED_NOTE: &str =
    "accepted as published: this `link` has `inertia_check = \"accept\"`, so builds do not warn of it";

/// What a rendered diagnostic is: `error:`, `warning:`, or `note:` for a warning that the
/// description accepts knowingly ([`Warning::accepted`]).
#[derive(Clone, Copy)]
enum Level {
    Error,
    Warning,
    Note,
}

impl Problem {
    /// Renders this problem of `file` as a diagnostic of `level`.
    fn render(&self, f: &mut fmt::Formatter<'_>, level: Level, file: &Path) -> fmt::Result {
        let Parts { message, label, mut help } = self.parts(file);
        if let (Level::Error, Some(accept)) = (level, self.how_to_accept()) {
            help = Some(help.map_or(accept.to_owned(), |help| format!("{help}; {accept}")));
        }
        render(f, level, &message, label.as_deref(), help.as_deref(), Some((file, self.location.as_ref())))
    }

    /// How to take this problem's body as published, when it is one that a warning may accept
    /// ([`ValueProblem::is_accepted_by_warn`]): in a TOML link or for a URDF.
    fn how_to_accept(&self) -> Option<&'static str> {
        match &self.kind {
            ProblemKind::Value(problem) if problem.is_accepted_by_warn() => Some(
                "to use a published model as printed, set `inertia_check = \"accept\"` in this `link`, or `\"warn\"` \
                 to accept it with a warning on every build",
            ),
            ProblemKind::Urdf(UrdfProblem::Value { problem, .. }) if problem.is_accepted_by_warn() => Some(
                "to use a vendor's model as published, `--inertia-warn` (`UrdfOptions::inertia_warn` in a build \
                 script) accepts it with a warning",
            ),
            _ => None,
        }
    }

    /// The message, the caret label and the help line of this problem of `file`.
    fn parts(&self, file: &Path) -> Parts {
        let Problem { row, field, .. } = self;
        match &self.kind {
            ProblemKind::File(problem) => file_parts(file, problem),
            ProblemKind::Syntax(message) => Parts::new("the file is not valid TOML".to_owned()).label(message.clone()),
            ProblemKind::Field(problem) => field_parts(*row, field, problem),
            ProblemKind::Value(problem) => {
                let parts = Parts::new(value_message(&subject(*row, field), problem)).label(value_label(problem));
                match value_help(field, problem) {
                    Some(help) => parts.help(help),
                    None => parts,
                }
            }
            ProblemKind::Chain(problem) => chain_parts(*row, problem),
            ProblemKind::Urdf(problem) => urdf_parts(file, problem),
        }
    }
}

/// Where the help of a xacro file suggests writing it expanded, beside it: `arm.urdf.xacro` and
/// `arm.xacro` to `arm.urdf`, a `.urdf` file holding xacro (which the expansion must not
/// overwrite) to `arm.expanded.urdf`.
fn expanded_xacro(file: &Path) -> PathBuf {
    let name = file.file_name().map_or_else(|| "robot".into(), |name| name.to_string_lossy().into_owned());
    let stem = name.strip_suffix(".xacro").map_or(name.as_str(), |stem| stem.strip_suffix(".urdf").unwrap_or(stem));
    let expanded = match name.strip_suffix(".urdf") {
        Some(stem) => format!("{stem}.expanded.urdf"),
        None => format!("{stem}.urdf"),
    };
    file.with_file_name(expanded)
}

/// URDF's joint types.
const URDF_JOINT_TYPES: &[&str] = &["revolute", "continuous", "prismatic", "fixed", "floating", "planar"];

/// The words of a URDF's problem in `file`: its elements, links and joints by name, its fixes in
/// URDF.
fn urdf_parts(file: &Path, problem: &UrdfProblem) -> Parts {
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
        UrdfProblem::NoSuchLink { end, name, suggestion } => {
            Parts::new(format!("the {end} link `{name}` is not in the file"))
                .maybe_help(suggestion.as_ref().map(|suggestion| format!("did you mean `{suggestion}`?")))
        }
        UrdfProblem::NotBelow { base, tip, above_both: None } => {
            Parts::new(format!("link `{tip}` does not hang below link `{base}`, so they bound no chain"))
                .help("the base is the fixed end, the tip the moving one: is it the other way round?".to_owned())
        }
        UrdfProblem::NotBelow { base, tip, above_both: Some(common) } => Parts::new(format!(
            "links `{base}` and `{tip}` are on different branches below link `{common}`, so they bound no chain"
        ))
        .help(format!(
            "a chain runs from the base down to a link below it: give a base that `{tip}` hangs below, `{common}` or a link above it"
        )),
        UrdfProblem::AmbiguousTip { base, leaves } => {
            Parts::new(format!("the tree below link `{base}` ends in {} links, so the tip is not clear", leaves.len()))
                .help(format!("choose one with `--tip` (or `.tip(…)` in a build script): {}", listed(leaves)))
        }
        UrdfProblem::Chain { problem, ends, joint } => urdf_chain_parts(problem, ends, joint.as_ref()),
    }
}

/// Names in backticks, separated by commas: "`camera`, `forearm`".
fn listed(names: &[String]) -> String {
    names.iter().map(|name| format!("`{name}`")).collect::<Vec<_>>().join(", ")
}

/// The words of an attribute that is not the `expected` numbers, but `found`.
fn not_numbers_parts(element: &str, expected: usize, found: &str) -> Parts {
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
fn missing_attribute_help(attribute: &str) -> Option<String> {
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
fn missing_element_help(child: &str) -> Option<&'static str> {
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
fn urdf_value_help(problem: &ValueProblem) -> Option<String> {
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
        | ValueProblem::InertiaCheckWithShape
        | ValueProblem::LooksLikeRadians { .. }
        | ValueProblem::NearRightAngle { .. } => return None,
    })
}

/// The words of a chain problem of a URDF: its joints and links by name, its fixes the file's.
/// `joint` is the one it points at and the link that joint moves.
fn urdf_chain_parts(problem: &ChainProblem, (base, tip): &(String, String), joint: Option<&(String, String)>) -> Parts {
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

/// The words of a rendered error.
struct Parts {
    message: String,
    label: Option<String>,
    help: Option<String>,
}

impl Parts {
    fn new(message: String) -> Parts {
        Parts { message, label: None, help: None }
    }

    fn label(self, label: String) -> Parts {
        Parts { label: Some(label), ..self }
    }

    fn help(self, help: String) -> Parts {
        Parts { help: Some(help), ..self }
    }

    /// With the help line `help`, when there is one.
    fn maybe_help(self, help: Option<String>) -> Parts {
        Parts { help: help.or(self.help), ..self }
    }
}

/// The OS error without Rust's "(os error N)" suffix.
fn io_reason(error: &io::Error) -> String {
    let text = error.to_string();
    match text.find(" (os error") {
        Some(i) => text[..i].to_owned(),
        None => text,
    }
}

fn file_parts(file: &Path, problem: &FileProblem) -> Parts {
    let urdf = file.extension().is_some_and(|extension| extension.eq_ignore_ascii_case("urdf"));
    let format = if urdf { "URDF" } else { "TOML" };
    let file = file.display();
    match problem {
        FileProblem::Directory => Parts::new(format!("`{file}` is a directory"))
            .help("give the path of a robot description file, e.g. robots/arm.toml".to_owned()),
        FileProblem::Empty if urdf => Parts::new(format!("`{file}` is empty")).help(
            "a URDF needs a `<robot name=\"…\">` element holding the robot's `<link>`s and `<joint>`s".to_owned(),
        ),
        FileProblem::Empty => Parts::new(format!("`{file}` is empty"))
            .help("a description needs at least `name`, `convention` and one [[joints]] row".to_owned()),
        FileProblem::Binary { offset, byte: 0, line, column } => {
            Parts::new(format!("`{file}` contains a NUL byte at line {line}, column {column} (byte offset {offset})"))
                .help(format!("a robot description is a {format} text file; is this a binary file?"))
        }
        FileProblem::Binary { offset, byte, line, column } => Parts::new(format!(
            "`{file}` is not UTF-8: byte 0x{byte:02x} at line {line}, column {column} (byte offset {offset})"
        ))
        .help(format!("a robot description is a {format} text file in UTF-8; save it as UTF-8 (or remove the byte)")),
        FileProblem::UrdfOptions { given } => {
            let spelt: Vec<String> = given.iter().map(|&option| urdf_option(option)).collect();
            let (options, are) = match spelt.as_slice() {
                [one] => (one.clone(), "is an option"),
                [init @ .., last] => (format!("{} and {last}", init.join(", ")), "are options"),
                [] => (String::new(), "are options"),
            };
            Parts::new(format!("`{file}` is a TOML description, and {options} {are} of a URDF's reading")).help(
                "a TOML description gives its own `name` and `gravity`, and its rows are the chain; on the command \
                 line, give these flags with URDF files only, and in a build script write them after the URDF's \
                 `.robot(…)`, where they apply to it alone"
                    .to_owned(),
            )
        }
    }
}

/// A URDF option as the command line and a build script spell it: "`--tip` (`.tip(…)`)".
fn urdf_option(field: &str) -> String {
    match field {
        "name" => "`--name` (`.module_name(…)`)".to_owned(),
        "inertia_warn" => "`--inertia-warn` (`.inertia_warn()`)".to_owned(),
        other => format!("`--{other}` (`.{other}(…)`)"),
    }
}

/// "joint 3", "joint 3's `link`" or "the description" for the table holding `field`.
fn scope(row: Option<usize>, field: &str) -> String {
    let parent = field.rsplit_once('.').map(|(parent, _)| parent);
    match (row, parent) {
        (Some(row), None) => format!("joint {}", row + 1),
        (Some(row), Some(parent)) => format!("joint {}'s `{parent}`", row + 1),
        (None, None) => "the description".to_owned(),
        (None, Some(parent)) => format!("`{parent}`"),
    }
}

/// "`alpha` of joint 3" or "`gravity`".
fn subject(row: Option<usize>, field: &str) -> String {
    match (row, field) {
        (Some(row), "") => format!("joint {}", row + 1),
        (Some(row), field) => format!("`{field}` of joint {}", row + 1),
        (None, "") => "the description".to_owned(),
        (None, field) => format!("`{field}`"),
    }
}

fn leaf(field: &str) -> &str {
    field.rsplit_once('.').map_or(field, |(_, leaf)| leaf)
}

/// The list of `known` words, led by the one `typo` was probably meant to be.
fn did_you_mean(typo: &str, what: &str, known: &[&'static str]) -> String {
    let suggestion = closest(typo, known);
    let known = known.join(", ");
    match suggestion {
        Some(s) => format!("did you mean `{s}`? {what}: {known}"),
        None => format!("{what}: {known}"),
    }
}

fn field_parts(row: Option<usize>, field: &str, problem: &FieldProblem) -> Parts {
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
fn missing_help(in_row: bool, field: &str) -> Option<&'static str> {
    Some(match (in_row, field) {
        (false, "name") => "add `name = \"my_arm\"` (snake_case; it names the generated module) at the top",
        (false, "convention") => {
            "add `convention = \"standard\"` (distal: Spong, Corke) or `\"modified\"` (proximal: Craig)"
        }
        (true, "type") => "add `type = \"revolute\"`, `\"prismatic\"` or `\"fixed\"`",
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

/// The message of a value problem about `subject` ("`alpha` of joint 3").
fn value_message(subject: &str, problem: &ValueProblem) -> String {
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
fn value_label(problem: &ValueProblem) -> String {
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

/// How to fix a value problem of `field`, when there is more to say than the message.
fn value_help(field: &str, problem: &ValueProblem) -> Option<String> {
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
fn array_order(field: &str, found: usize) -> Option<String> {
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

/// `k · π/2` in words: `π/2`, `-π/2`, `π`, `3π/2`, `2π`, …; `k` is a non-zero whole number.
fn right_angles(quarter_turns: f64) -> String {
    let sign = if quarter_turns < 0.0 { "-" } else { "" };
    let k = quarter_turns.abs();
    let (whole, over) = if k % 2.0 == 0.0 { (k / 2.0, "") } else { (k, "/2") };
    let factor = if whole > 1.0 { number(whole) } else { String::new() };
    format!("{sign}{factor}π{over}")
}

/// A number as TOML writes it (`nan`, `inf`), otherwise as Rust does.
fn number(value: f64) -> String {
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

fn moments_text(moments: &[f64; 3]) -> String {
    // Rounded to 5 significant digits, so that rounding noise does not show.
    let moments: Vec<String> = moments.iter().map(|m| number(format!("{m:.4e}").parse().unwrap_or(*m))).collect();
    moments.join(", ")
}

fn chain_parts(row: Option<usize>, problem: &ChainProblem) -> Parts {
    // The row's joint, for the problems that have one.
    let joint = row.map_or(0, |row| row + 1);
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
            "joint {joint} moves no mass or inertia that the joints before it do not already move, so the mass matrix is singular"
        ))
        .label("this joint".to_owned())
        .help("give a body after it some mass or inertia, or set this joint's `armature`".to_owned()),
        ChainProblem::NotPlanar { kind, axis, reason } => {
            let [x, y, z] = axis.map(|c| c + 0.0);
            Parts::new(format!(
                "joint {joint} ({}) makes the chain spatial, but `api = \"planar\"` asks for the planar API",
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
