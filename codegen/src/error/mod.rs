//! What can be wrong with a robot description, and how it is shown to a person.
//!
//! A wrong description is one [`Error::Description`] holding every [`Problem`] found in it (up
//! to [`MAX_PROBLEMS`]), in file order. A problem found in the text carries a [`Location`] (byte
//! span, line, column and the line itself), and one about a `[[joints]]` row carries the row
//! index (0-based here, "joint 1" for the first row when shown) and the field. The other
//! variants of [`Error`] are about files and folders, not about what a description says.
//! [`Error`]'s `Display` renders each problem like rustc does, separated by blank lines, and this
//! module is the only place that knows how ([`write_plain`] for a message about no text). The
//! problem types are here, format-neutral where they can be; `render` is the one renderer,
//! `values` the words every reader shares for a value problem (its message and the label under the
//! caret), and `toml` and `urdf` each format's own words: its fields or elements, and its fixes.
//!
//! ```text
//! error: unknown field `aplha` in joint 1
//!  --> robots/arm.toml:7:1
//!   |
//! 7 | aplha = 0.5
//!   | ^^^^^ unknown field
//!   |
//!   = help: did you mean `alpha`? known fields: type, name, a, alpha, d, theta, origin, axis, limits, …
//! ```

use std::io;
use std::ops::Range;
use std::path::PathBuf;

use eomgen_runtime::chain::JointKind;

mod mjcf;
mod render;
mod toml;
mod urdf;
mod values;

pub(crate) use render::io_reason;
pub use render::write_plain;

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
    /// Options of reading a tree ([`ReadOptions`](crate::ReadOptions): a URDF's, the format
    /// that gives one today) given for a TOML description, which has no tree to choose a chain
    /// from and says its own name and gravity.
    TreeOptions {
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
    /// `limits`, `friction`, `armature`, `max_velocity` or `max_effort` on a `fixed` row, which
    /// has no joint variable.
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
    /// A helical joint's `pitch` is zero: it would not advance, a revolute joint.
    ZeroPitch,
    /// A `pitch` on a row whose joint is not helical.
    PitchWithoutScrew,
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
            | ValueProblem::ZeroPitch
            | ValueProblem::PitchWithoutScrew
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
    /// What an MJCF (MuJoCo) file says is not acceptable, or not a chain eomgen can take.
    Mjcf(MjcfProblem),
}

/// Why a tree's chain cannot end where it was asked to, or where it would by default: the
/// tree's links named as the file names them (a URDF's links, an MJCF model's bodies), each reader
/// giving the word for them.
#[derive(Clone, Debug, PartialEq)]
pub enum EndsProblem {
    /// The base or tip asked for is not in the file.
    NoSuch {
        /// `"base"` or `"tip"`.
        end: &'static str,
        /// The name asked for.
        name: String,
        /// A close existing link's name, if any.
        suggestion: Option<String>,
    },
    /// The tip does not hang below the base.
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
}

/// A problem with an MJCF file. Elements are named as MuJoCo's documentation names them, with
/// the file's names: "joint `elbow`", "body `forearm`'s `<inertial>`".
#[derive(Clone, Debug, PartialEq)]
pub enum MjcfProblem {
    /// The text is not well-formed XML (the parser's message).
    NotXml(String),
    /// The text ends before the top element is closed: the file is cut short.
    Truncated,
    /// The top element is not `<mujoco>`.
    NotMujoco {
        /// The top element's name.
        found: String,
    },
    /// An `<include>`d file cannot be read as MJCF.
    Include {
        /// The file as the `file` attribute names it.
        file: String,
        /// Why: the OS's reason, or what is wrong with its text.
        reason: String,
    },
    /// An element lacks an attribute it needs.
    MissingAttribute {
        /// The element, in words.
        element: String,
        /// The attribute.
        attribute: &'static str,
    },
    /// An attribute is not the numbers it should hold.
    NotNumbers {
        /// The element and attribute, in words.
        element: String,
        /// How many numbers it takes: `expected.0` to `expected.1`.
        expected: (usize, usize),
        /// The text found.
        found: String,
    },
    /// An attribute holds a word that is not one of its keywords (`angle="deg"`,
    /// `type="hingee"`).
    Keyword {
        /// The element and attribute, in words.
        element: String,
        /// The word found.
        found: String,
        /// The keywords it takes.
        known: &'static [&'static str],
    },
    /// A value is well-formed but not acceptable (not finite, a zero axis, a body that cannot be).
    Value {
        /// The element, in words.
        element: String,
        /// What is wrong.
        problem: ValueProblem,
    },
    /// An element gives more than one orientation.
    TwoOrientations {
        /// The element, in words.
        element: String,
        /// The orientation attributes it gives, in MJCF's order.
        given: Vec<&'static str>,
    },
    /// Two bodies, joints or default classes share a name.
    DuplicateName {
        /// `"body"`, `"joint"`, `"site"` or `"default class"`.
        what: &'static str,
        /// The shared name.
        name: String,
    },
    /// An element names a default class there is none of.
    UnknownClass {
        /// The element, in words.
        element: String,
        /// The class named.
        class: String,
        /// A close existing class's name, if any.
        suggestion: Option<String>,
    },
    /// What the file says, eomgen does not model (a ball joint on the chain, a spring, a mesh
    /// body without an `<inertial>`).
    Unsupported {
        /// The element, in words.
        element: String,
        /// What it is, in words: "a `ball` joint", "a spring (`stiffness`)".
        what: String,
        /// How to go on.
        help: &'static str,
    },
    /// The chain's base or tip is not one there can be.
    Ends(EndsProblem),
    /// The chain from the base to the tip is not one eomgen takes.
    Chain {
        /// What is wrong.
        problem: ChainProblem,
        /// The chain's base and tip bodies.
        ends: (String, String),
        /// The joint the problem points at, with the body it moves.
        joint: Option<(String, String)>,
    },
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
    /// The chain's base or tip is not one there can be.
    Ends(EndsProblem),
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
    /// The name of that row's joint, when the description gives one (shown beside its number:
    /// "joint 3 (`elbow`)").
    pub joint: Option<String>,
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
/// A body accepted knowingly (`inertia_check = "accept"`) is no warning: [`crate::Config`] and
/// [`crate::Loaded::without_accepted`] leave it out. [`crate::read`] gives it, for a person
/// reviewing the description (`eomgen check`), as a `Warning` with [`Warning::accepted`] set,
/// shown as `note:` with the words and the caret of the warning `"warn"` would give.
#[derive(Clone, Debug, PartialEq)]
pub struct Warning {
    /// The description it is about.
    pub file: PathBuf,
    /// What is inconsistent, and where.
    pub problem: Problem,
    /// Whether the description accepts it knowingly (`inertia_check = "accept"`): then it is
    /// shown as a `note:`, and only where asked for ([`crate::read`] gives it).
    pub accepted: bool,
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
