//! The TOML schema of a robot description, read from the parsed document into a
//! [`Description`] whose every field has the right TOML type.
//!
//! The document is walked by hand rather than deserialized with serde: a derived deserializer
//! stops at its first error and reports it as a sentence, while this walk knows at each step
//! which row and field it is in, records every unknown, missing or ill-typed field in
//! [`Findings`], and goes on. A field that could not be read is left out (`None`, or
//! [`Reported`]); its problem is already recorded, so no chain is built from the result.
//!
//! Nothing here judges values: a description read without problems may still be rejected by
//! [`super::validate`]. Numbers keep their spans so that later problems can point at them.
//! Arrays are read as `Vec`s whatever their length; lengths are checked in [`super::validate`].

use std::ops::Range;

use eomgen_runtime::chain::{Api, Convention, JointKind};
use toml_edit::{Item, Table, TableLike, Value};

use super::Findings;
use crate::error::{FieldProblem, ProblemKind};
use crate::suggest::closest;

/// A value as written, with its byte span in the text (which every value parsed from a document
/// has; `None` stands in for one that had not).
#[derive(Clone, Debug)]
pub(super) struct Spanned<T> {
    pub value: T,
    span: Option<Range<usize>>,
}

impl<T> Spanned<T> {
    fn new(span: Option<Range<usize>>, value: T) -> Spanned<T> {
        Spanned { value, span }
    }

    /// Where the value is.
    pub fn span(&self) -> Option<Range<usize>> {
        self.span.clone()
    }
}

/// A number as written, with its span.
pub(super) type Number = Spanned<f64>;

/// An array of numbers as written, with its span.
pub(super) type Numbers = Spanned<Vec<Number>>;

/// A field (or a whole part of the description) could not be read; the problem is recorded.
#[derive(Clone, Copy, Debug)]
pub(super) struct Reported;

/// A whole description file, as far as it could be read.
#[derive(Debug)]
pub(super) struct Description {
    /// `None` when missing or not a string.
    pub name: Option<Spanned<String>>,
    /// `Ok(None)` when absent (a file of origin rows needs none), `Err` when not an accepted word
    /// or absent because a misspelt key meant it.
    pub convention: Result<Option<Convention>, Reported>,
    pub gravity: Result<Option<Numbers>, Reported>,
    pub angles: Angles,
    /// `api = "planar" | "spatial"`; `None` when not given (the chain's planarity decides) or
    /// not an accepted word.
    pub api: Option<Api>,
    /// The rows; `None` for a row that is not a table. `Err` when `joints` is not an array.
    pub joints: Result<Vec<Option<Joint>>, Reported>,
}

/// `angles = "radians" | "degrees"`: the unit of `alpha`, `theta` and revolute `limits`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(super) enum Angles {
    #[default]
    Radians,
    Degrees,
}

/// One `[[joints]]` row. An optional field that could not be read is `None`, like an absent
/// one.
#[derive(Debug)]
pub(super) struct Joint {
    /// The row's table: its `[[joints]]` header, or the inline table.
    pub span: Option<Range<usize>>,
    /// `None` when missing or not an accepted word. A helical kind's pitch is 0 here: the row's
    /// `pitch` is read beside it and checked with the other values.
    pub kind: Option<JointKind>,
    /// `pitch = 0.002`, a helical joint's advance, m/rad: required on a helical row, read on any
    /// other only to be rejected.
    pub pitch: Option<Number>,
    pub a: Option<Number>,
    pub alpha: Option<Number>,
    pub d: Option<Number>,
    pub theta: Option<Number>,
    /// `origin = { xyz, rpy }`, placing the row as a URDF joint is placed.
    pub origin: Option<Origin>,
    /// `axis = [x, y, z]`, the joint's axis in the frame after `origin`.
    pub axis: Option<Numbers>,
    pub limits: Option<Numbers>,
    pub friction: Option<Friction>,
    pub armature: Option<Number>,
    /// `max_velocity = 2.175`: the joint's largest speed, rad/s or m/s (what `excite` keeps to).
    pub max_velocity: Option<Number>,
    /// `max_effort = 87.0`: the joint's largest torque, N·m or N.
    pub max_effort: Option<Number>,
    pub link: Option<Link>,
    /// `name = "shoulder_pan"`, the joint's name; `None` when absent or not a string.
    pub name: Option<Spanned<String>>,
    /// `link_name = "upper_arm"`, the name of the link after the joint.
    pub link_name: Option<Spanned<String>>,
}

/// `origin = { xyz, rpy }`, each optional.
#[derive(Debug)]
pub(super) struct Origin {
    pub xyz: Option<Numbers>,
    pub rpy: Option<Numbers>,
}

/// `friction = { viscous, coulomb }`, each optional.
#[derive(Debug)]
pub(super) struct Friction {
    pub span: Option<Range<usize>>,
    pub viscous: Option<Number>,
    pub coulomb: Option<Number>,
}

/// `inertia_check = "check" | "warn" | "accept"` in a `[joints.link]`: whether a body that is
/// inconsistent as published is an error (the default), accepted with a warning, or accepted
/// knowingly, without one ([`crate::ValueProblem::is_accepted_by_warn`] says which problems
/// the last two accept).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(super) enum InertiaCheck {
    #[default]
    Check,
    Warn,
    Accept,
}

/// `[joints.link]`: the body a row carries, written in one of two ways.
#[derive(Debug)]
pub(super) enum Link {
    /// Its mass properties: `mass`, `com` and `inertia`, all required, and how strictly they
    /// are judged. A `density` here is read only to be rejected.
    Given { mass: Number, com: Numbers, inertia: Numbers, density: Option<Number>, check: InertiaCheck },
    /// A `shape` of some `density` or `mass`, centred on `com` or in the default place. An
    /// `inertia` or an `inertia_check` here is read only to be rejected.
    Shaped {
        solid: Solid,
        amount: Amount,
        com: Option<Numbers>,
        inertia: Option<Numbers>,
        check: Option<Spanned<InertiaCheck>>,
    },
}

/// How much matter a shaped link holds.
#[derive(Debug)]
pub(super) enum Amount {
    /// `mass`, kg.
    Mass(Number),
    /// `density`, kg/m³.
    Density(Number),
    /// Both were written: the `density`, to be rejected.
    Both { density: Number },
}

/// `shape = { box = [length, width, height] }` and the others, as written: a solid along the
/// row's x axis. Dimensions in m; the array lengths are checked in [`super::validate`].
#[derive(Debug)]
pub(super) enum Solid {
    /// `[length, width, height]`.
    Box(Numbers),
    /// `[length, width, height, wall]`: a hollow rectangular tube.
    Tube(Numbers),
    /// `[length, radius]`.
    Cylinder(Numbers),
    /// `length`: a thin rod.
    Rod(Number),
}

/// The fields of the top level, in documentation order.
pub const TOP_FIELDS: &[&str] = &["name", "convention", "gravity", "angles", "api", "joints"];
/// The fields of a `[[joints]]` row.
pub const JOINT_FIELDS: &[&str] = &[
    "type",
    "pitch",
    "name",
    "a",
    "alpha",
    "d",
    "theta",
    "origin",
    "axis",
    "limits",
    "friction",
    "armature",
    "max_velocity",
    "max_effort",
    "link",
    "link_name",
];
/// The fields of `origin`.
pub const ORIGIN_FIELDS: &[&str] = &["xyz", "rpy"];
/// The fields of `friction`.
pub const FRICTION_FIELDS: &[&str] = &["viscous", "coulomb"];
/// The fields of `link`.
pub const LINK_FIELDS: &[&str] = &["mass", "com", "inertia", "inertia_check", "shape", "density"];
/// The solids a `link.shape` can be.
const SOLIDS: &[&str] = &["box", "tube", "cylinder", "rod"];
/// What `link.shape` holds, in words.
const ONE_SOLID: &str = "one solid such as `{ box = [length, width, height] }`";

/// How `convention` is written in a description.
pub(super) fn convention_word(convention: Convention) -> &'static str {
    match convention {
        Convention::Standard => "standard",
        Convention::Modified => "modified",
    }
}

/// Reads the parsed document `root`; every problem found goes to `found`.
pub(super) fn read(root: &Table, found: &Findings) -> Description {
    let reader = Reader { found, row: None };
    let meant = reader.unknown_keys(root, "", TOP_FIELDS);
    let conventions =
        [Convention::Standard, Convention::Modified].map(|convention| (convention_word(convention), convention));
    let angles = [("radians", Angles::Radians), ("degrees", Angles::Degrees)];
    let apis = [Api::Planar, Api::Spatial].map(|api| (api.name(), api));
    Description {
        name: reader.required(root, None, "name", &meant).and_then(|field| reader.string(&field)).ok(),
        convention: match reader.optional(root, "convention") {
            Some(field) => reader.word(&field, &conventions).map(Some),
            None if meant.contains(&"convention") => Err(Reported),
            None => Ok(None),
        },
        gravity: reader
            .optional(root, "gravity")
            .map(|field| reader.numbers(&field, "an array of 3 numbers"))
            .transpose(),
        angles: reader.optional(root, "angles").and_then(|field| reader.word(&field, &angles).ok()).unwrap_or_default(),
        api: reader.optional(root, "api").and_then(|field| reader.word(&field, &apis).ok()),
        joints: reader.joints(root, &meant),
    }
}

/// What a field, a row or an array entry holds.
#[derive(Clone, Copy)]
enum Node<'a> {
    Item(&'a Item),
    Value(&'a Value),
    Table(&'a Table),
}

impl<'a> Node<'a> {
    fn value(self) -> Option<&'a Value> {
        match self {
            Node::Item(item) => item.as_value(),
            Node::Value(value) => Some(value),
            Node::Table(_) => None,
        }
    }

    fn table_like(self) -> Option<&'a dyn TableLike> {
        match self {
            Node::Item(item) => item.as_table_like(),
            Node::Value(value) => value.as_inline_table().map(|table| table as &dyn TableLike),
            Node::Table(table) => Some(table),
        }
    }

    /// The TOML type, with its article: "a string", "an inline table", …
    fn found(self) -> String {
        let type_name = match self {
            Node::Item(item) => item.type_name(),
            Node::Value(value) => value.type_name(),
            Node::Table(_) => "table",
        };
        let article = if type_name.starts_with(['a', 'e', 'i', 'o', 'u']) { "an" } else { "a" };
        format!("{article} {type_name}")
    }
}

/// A field as found: what it holds, its dotted path inside the row (or the top level) and
/// where it is (its value, or its key when the value has no span of its own, as a table
/// written with dotted keys has not).
struct Field<'a> {
    node: Node<'a>,
    path: String,
    span: Option<Range<usize>>,
}

/// A number, as TOML writes it: a float or an integer.
fn number_in(value: &Value) -> Option<f64> {
    match value {
        Value::Float(float) => Some(*float.value()),
        // As the TOML deserializer does: integers beyond 2^53 round to the nearest f64.
        Value::Integer(integer) => Some(*integer.value() as f64),
        Value::String(_) | Value::Boolean(_) | Value::Datetime(_) | Value::Array(_) | Value::InlineTable(_) => None,
    }
}

/// The last key of a dotted path.
fn leaf(path: &str) -> &str {
    path.rsplit_once('.').map_or(path, |(_, leaf)| leaf)
}

/// Reads fields and records their problems, in one row (or at the top level).
#[derive(Clone, Copy)]
struct Reader<'a> {
    found: &'a Findings,
    row: Option<usize>,
}

impl<'a> Reader<'a> {
    fn problem(&self, span: Option<Range<usize>>, path: &str, problem: FieldProblem) -> Reported {
        self.found.add(span, self.row, path, ProblemKind::Field(problem));
        Reported
    }

    fn wrong_type(&self, field: &Field, expected: &'static str) -> Reported {
        self.problem(field.span.clone(), &field.path, FieldProblem::WrongType { expected, found: field.node.found() })
    }

    /// Records every key of `table` (at dotted path `table_path`) that is not in `known`, and
    /// returns the fields those keys were probably meant to be: when one of them is missing, the
    /// unknown key's "did you mean" already says so, and it is not reported again.
    fn unknown_keys(
        &self,
        table: &dyn TableLike,
        table_path: &str,
        known: &'static [&'static str],
    ) -> Vec<&'static str> {
        let mut meant = Vec::new();
        for (name, _) in table.iter().filter(|(name, _)| !known.contains(name)) {
            let path = if table_path.is_empty() { name.to_owned() } else { format!("{table_path}.{name}") };
            let span = table.key(name).and_then(|key| key.span());
            self.problem(span, &path, FieldProblem::Unknown { known });
            meant.extend(closest(name, known));
        }
        meant
    }

    /// Records that `path` is missing from the table at `table_span`, unless it is one of the
    /// fields an unknown key was `meant` to be.
    fn missing(&self, table_span: Option<Range<usize>>, path: &str, meant: &[&str]) -> Reported {
        if meant.contains(&leaf(path)) { Reported } else { self.problem(table_span, path, FieldProblem::Missing) }
    }

    /// The field at `path` (its last key looked up in `table`), if present.
    fn optional<'t>(&self, table: &'t dyn TableLike, path: &str) -> Option<Field<'t>> {
        let (key, item) = table.get_key_value(leaf(path))?;
        Some(Field { node: Node::Item(item), path: path.to_owned(), span: item.span().or_else(|| key.span()) })
    }

    /// The field at `path`; when absent, [`Reader::missing`].
    fn required<'t>(
        &self,
        table: &'t dyn TableLike,
        table_span: Option<Range<usize>>,
        path: &str,
        meant: &[&str],
    ) -> Result<Field<'t>, Reported> {
        self.optional(table, path).ok_or_else(|| self.missing(table_span, path, meant))
    }

    fn table<'t>(&self, field: &Field<'t>) -> Result<&'t dyn TableLike, Reported> {
        field.node.table_like().ok_or_else(|| self.wrong_type(field, "a table"))
    }

    fn number(&self, field: &Field) -> Result<Number, Reported> {
        let value = field.node.value();
        match value.and_then(number_in) {
            Some(number) => Ok(Spanned::new(value.and_then(Value::span), number)),
            None => Err(self.wrong_type(field, "a number")),
        }
    }

    /// An optional number; `None` when absent or not a number (recorded).
    fn optional_number(&self, table: &dyn TableLike, path: &str) -> Option<Number> {
        self.optional(table, path).and_then(|field| self.number(&field).ok())
    }

    /// An array of numbers, of any length. One problem per field: the first entry that is not
    /// a number.
    fn numbers(&self, field: &Field, expected: &'static str) -> Result<Numbers, Reported> {
        let Some(Value::Array(array)) = field.node.value() else {
            return Err(self.wrong_type(field, expected));
        };
        let numbers = array.iter().map(|entry| match number_in(entry) {
            Some(number) => Ok(Spanned::new(entry.span(), number)),
            None => {
                let problem =
                    FieldProblem::WrongElementType { expected: "a number", found: Node::Value(entry).found() };
                Err(self.problem(entry.span(), &field.path, problem))
            }
        });
        Ok(Spanned::new(array.span(), numbers.collect::<Result<_, _>>()?))
    }

    fn string(&self, field: &Field) -> Result<Spanned<String>, Reported> {
        match field.node.value() {
            Some(value @ Value::String(string)) => Ok(Spanned::new(value.span(), string.value().clone())),
            _ => Err(self.wrong_type(field, "a string")),
        }
    }

    /// One of the accepted `words`, given as a string.
    fn word<T: Copy>(&self, field: &Field, words: &[(&'static str, T)]) -> Result<T, Reported> {
        let word = self.string(field)?;
        match words.iter().find(|(known, _)| *known == word.value) {
            Some((_, value)) => Ok(*value),
            None => {
                let known = words.iter().map(|(known, _)| *known).collect();
                let problem = FieldProblem::UnknownVariant { found: word.value.as_str().into(), known };
                Err(self.problem(word.span(), &field.path, problem))
            }
        }
    }

    /// The rows: none when `joints` is absent. When an unknown key was `meant` to be `joints`
    /// (`[[joint]]`), its "did you mean" says what is wrong with the rows: they are not read, and
    /// nothing more is said of a `joints` that is absent or only a table (which `[joints.link]`
    /// headers under `[[joint]]` make).
    fn joints(&self, root: &Table, meant: &[&str]) -> Result<Vec<Option<Joint>>, Reported> {
        let misspelt = meant.contains(&"joints");
        match self.optional(root, "joints") {
            None | Some(Field { node: Node::Item(Item::Table(_)), .. }) if misspelt => Err(Reported),
            None => Ok(Vec::new()),
            Some(field) => self.rows(&field),
        }
    }

    /// The rows of `joints`, an array of tables (`[[joints]]`) or an array of inline tables.
    fn rows(&self, field: &Field) -> Result<Vec<Option<Joint>>, Reported> {
        let in_row = |row| Reader { row: Some(row), ..*self };
        match field.node {
            Node::Item(Item::ArrayOfTables(tables)) => {
                Ok(tables.iter().enumerate().map(|(row, table)| in_row(row).joint(Node::Table(table))).collect())
            }
            node => match node.value() {
                Some(Value::Array(array)) => {
                    Ok(array.iter().enumerate().map(|(row, value)| in_row(row).joint(Node::Value(value))).collect())
                }
                _ => Err(self.wrong_type(field, "an array of tables ([[joints]])")),
            },
        }
    }

    fn joint(&self, node: Node) -> Option<Joint> {
        let span = match node {
            Node::Table(table) => table.span(),
            Node::Item(item) => item.span(),
            Node::Value(value) => value.span(),
        };
        let row = Field { node, path: String::new(), span: span.clone() };
        let table = self.table(&row).ok()?;
        let meant = self.unknown_keys(table, "", JOINT_FIELDS);
        let kinds = [JointKind::Revolute, JointKind::Prismatic, JointKind::Helical { pitch: 0.0 }, JointKind::Fixed]
            .map(|kind| (kind.name(), kind));
        let kind = self.required(table, span.clone(), "type", &meant).and_then(|field| self.word(&field, &kinds)).ok();
        let pitch = match kind {
            Some(JointKind::Helical { .. }) => {
                self.required(table, span.clone(), "pitch", &meant).and_then(|field| self.number(&field)).ok()
            }
            _ => self.optional_number(table, "pitch"),
        };
        Some(Joint {
            kind,
            pitch,
            a: self.optional_number(table, "a"),
            alpha: self.optional_number(table, "alpha"),
            d: self.optional_number(table, "d"),
            theta: self.optional_number(table, "theta"),
            origin: self.optional(table, "origin").and_then(|field| self.origin(&field).ok()),
            axis: self.optional(table, "axis").and_then(|field| self.numbers(&field, "an array of 3 numbers").ok()),
            limits: self.optional(table, "limits").and_then(|field| self.numbers(&field, "an array of 2 numbers").ok()),
            friction: self.optional(table, "friction").and_then(|field| self.friction(&field).ok()),
            armature: self.optional_number(table, "armature"),
            max_velocity: self.optional_number(table, "max_velocity"),
            max_effort: self.optional_number(table, "max_effort"),
            link: self.optional(table, "link").and_then(|field| self.link(&field).ok()),
            name: self.optional(table, "name").and_then(|field| self.string(&field).ok()),
            link_name: self.optional(table, "link_name").and_then(|field| self.string(&field).ok()),
            span,
        })
    }

    fn origin(&self, field: &Field) -> Result<Origin, Reported> {
        let table = self.table(field)?;
        self.unknown_keys(table, "origin", ORIGIN_FIELDS);
        let numbers =
            |path| self.optional(table, path).and_then(|field| self.numbers(&field, "an array of 3 numbers").ok());
        Ok(Origin { xyz: numbers("origin.xyz"), rpy: numbers("origin.rpy") })
    }

    fn friction(&self, field: &Field) -> Result<Friction, Reported> {
        let table = self.table(field)?;
        self.unknown_keys(table, "friction", FRICTION_FIELDS);
        Ok(Friction {
            span: field.span.clone(),
            viscous: self.optional_number(table, "friction.viscous"),
            coulomb: self.optional_number(table, "friction.coulomb"),
        })
    }

    /// The link in one of its two forms. A link with a field that could not be read is left
    /// out whole: which form it has, and so which fields it needs, may hang on that field.
    fn link(&self, field: &Field) -> Result<Link, Reported> {
        let table = self.table(field)?;
        let meant = self.unknown_keys(table, "link", LINK_FIELDS);
        let numbers =
            |path, expected| self.optional(table, path).map(|field| self.numbers(&field, expected)).transpose();
        let mass = self.optional(table, "link.mass").map(|field| self.number(&field)).transpose();
        let com = numbers("link.com", "an array of 3 numbers");
        let inertia = numbers("link.inertia", "an array of 6 numbers");
        let density = self.optional(table, "link.density").map(|field| self.number(&field)).transpose();
        let solid = self.optional(table, "link.shape").map(|field| self.solid(&field)).transpose();
        let checks = [("check", InertiaCheck::Check), ("warn", InertiaCheck::Warn), ("accept", InertiaCheck::Accept)];
        let check = self
            .optional(table, "link.inertia_check")
            .map(|field| self.word(&field, &checks).map(|check| Spanned::new(field.span.clone(), check)))
            .transpose();
        let (mass, com, inertia, density, solid, check) = (mass?, com?, inertia?, density?, solid?, check?);
        let missing = |path| Err(self.missing(field.span.clone(), path, &meant));
        match (solid, mass, com, inertia) {
            (None, Some(mass), Some(com), Some(inertia)) => {
                let check = check.map(|check| check.value).unwrap_or_default();
                Ok(Link::Given { mass, com, inertia, density, check })
            }
            // The first one missing, in the order they are documented (the help names all three).
            (None, None, ..) => missing("link.mass"),
            (None, _, None, _) => missing("link.com"),
            (None, ..) => missing("link.inertia"),
            (Some(solid), mass, com, inertia) => {
                let amount = match (mass, density) {
                    (Some(mass), None) => Amount::Mass(mass),
                    (None, Some(density)) => Amount::Density(density),
                    (Some(_), Some(density)) => Amount::Both { density },
                    (None, None) => return missing("link.density"),
                };
                Ok(Link::Shaped { solid, amount, com, inertia, check })
            }
        }
    }

    /// `shape = { box = […] }`: a table of exactly one known solid.
    fn solid(&self, field: &Field) -> Result<Solid, Reported> {
        let table = field.node.table_like().ok_or_else(|| self.wrong_type(field, ONE_SOLID))?;
        let mut entries = table.iter();
        let (Some((name, item)), None) = (entries.next(), entries.next()) else {
            let found = if table.is_empty() { "an empty table" } else { "a table with several keys" };
            let problem = FieldProblem::WrongType { expected: ONE_SOLID, found: found.to_owned() };
            return Err(self.problem(field.span.clone(), &field.path, problem));
        };
        let key_span = table.key(name).and_then(|key| key.span());
        let dimensions = Field {
            node: Node::Item(item),
            path: format!("{}.{name}", field.path),
            span: item.span().or(key_span.clone()),
        };
        match name {
            "box" => self.numbers(&dimensions, "an array of 3 numbers").map(Solid::Box),
            "tube" => self.numbers(&dimensions, "an array of 4 numbers").map(Solid::Tube),
            "cylinder" => self.numbers(&dimensions, "an array of 2 numbers").map(Solid::Cylinder),
            "rod" => self.number(&dimensions).map(Solid::Rod),
            _ => {
                let problem = FieldProblem::UnknownVariant { found: name.into(), known: SOLIDS.to_vec() };
                Err(self.problem(key_span, &field.path, problem))
            }
        }
    }
}
