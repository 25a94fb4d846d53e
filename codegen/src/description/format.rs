//! The TOML schema of a robot description as serde types, and the translation of the TOML
//! deserializer's errors into [`Error`]s that name the row and the field.
//!
//! Nothing here judges values: a description that deserializes may still be rejected by
//! [`super::validate`]. Numbers keep their spans ([`Spanned`]) so that later errors can point
//! at them. Arrays are read as `Vec`s, not fixed-size arrays, because the TOML deserializer
//! silently drops surplus entries of a fixed-size array; their lengths are checked in
//! [`super::validate`].

use std::path::Path;

use std::fmt;

use serde::de::value::MapAccessDeserializer;
use serde::de::{Error as _, MapAccess, Visitor};
use serde::{Deserialize, Deserializer};
use toml::Spanned;

use super::locate::{self, Segment};
use crate::error::{Error, FieldProblem, Location};

/// A number as written, with its span.
pub(super) type Number = Spanned<f64>;

/// A whole description file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct Description {
    pub name: Spanned<String>,
    pub convention: Spanned<Convention>,
    pub gravity: Option<Spanned<Vec<Number>>>,
    pub angles: Option<Spanned<Angles>>,
    #[serde(default)]
    pub joints: Vec<Spanned<Joint>>,
}

/// `convention = "standard" | "modified"`.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub(super) enum Convention {
    Standard,
    Modified,
}

/// `angles = "radians" | "degrees"`: the unit of `alpha`, `theta` and revolute `limits`.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub(super) enum Angles {
    #[default]
    Radians,
    Degrees,
}

/// `type = "revolute" | "prismatic" | "fixed"`.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub(super) enum Kind {
    Revolute,
    Prismatic,
    Fixed,
}

/// One `[[joints]]` row.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct Joint {
    #[serde(rename = "type")]
    pub kind: Spanned<Kind>,
    pub a: Option<Number>,
    pub alpha: Option<Number>,
    pub d: Option<Number>,
    pub theta: Option<Number>,
    pub limits: Option<Spanned<Vec<Number>>>,
    // Tables are not wrapped in `Spanned`: the TOML deserializer cannot give a span to a table
    // written with dotted keys (`friction.viscous = 0.1`).
    pub friction: Option<Friction>,
    pub armature: Option<Number>,
    pub link: Option<Link>,
}

/// `friction = { viscous, coulomb }`, each optional.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct Friction {
    pub viscous: Option<Number>,
    pub coulomb: Option<Number>,
}

/// `[joints.link]`: the body a row carries, written in one of two ways.
#[derive(Debug)]
pub(super) enum Link {
    /// Its mass properties: `mass`, `com` and `inertia`, all required. A `density` here is
    /// read only to be rejected.
    Given { mass: Number, com: Spanned<Vec<Number>>, inertia: Spanned<Vec<Number>>, density: Option<Number> },
    /// A `shape` of some `density` or `mass`, centred on `com` or in the default place. An
    /// `inertia` here is read only to be rejected.
    Shaped { shape: Shape, amount: Amount, com: Option<Spanned<Vec<Number>>>, inertia: Option<Spanned<Vec<Number>>> },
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

/// `shape = { box = [length, width, height] }` and the others: a solid along the row's x axis.
/// Dimensions in m; the array lengths are checked in [`super::validate`].
#[derive(Debug, Deserialize)]
#[serde(rename_all = "lowercase")]
pub(super) enum Shape {
    /// `[length, width, height]`.
    Box(Spanned<Vec<Number>>),
    /// `[length, width, height, wall]`: a hollow rectangular tube.
    Tube(Spanned<Vec<Number>>),
    /// `[length, radius]`.
    Cylinder(Spanned<Vec<Number>>),
    /// `length`: a thin rod.
    Rod(Number),
}

/// The fields of a `link` table as written, before the choice between its two forms.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct LinkFields {
    mass: Option<Number>,
    com: Option<Spanned<Vec<Number>>>,
    inertia: Option<Spanned<Vec<Number>>>,
    shape: Option<Shape>,
    density: Option<Number>,
}

impl LinkFields {
    /// The link, or the name of the first required field that is missing: without a `shape`,
    /// `mass`, `com` and `inertia` (in that order, as before shapes existed); with one, its
    /// `density` or its `mass`.
    fn into_link(self) -> Result<Link, &'static str> {
        let LinkFields { mass, com, inertia, shape, density } = self;
        match (shape, mass, com, inertia) {
            (None, Some(mass), Some(com), Some(inertia)) => Ok(Link::Given { mass, com, inertia, density }),
            (None, None, ..) => Err("mass"),
            (None, _, None, _) => Err("com"),
            (None, ..) => Err("inertia"),
            (Some(shape), mass, com, inertia) => {
                let amount = match (mass, density) {
                    (Some(mass), None) => Amount::Mass(mass),
                    (None, Some(density)) => Amount::Density(density),
                    (Some(_), Some(density)) => Amount::Both { density },
                    (None, None) => return Err("density"),
                };
                Ok(Link::Shaped { shape, amount, com, inertia })
            }
        }
    }
}

impl<'de> Deserialize<'de> for Link {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Link, D::Error> {
        deserializer.deserialize_struct("Link", LINK_FIELDS, LinkVisitor)
    }
}

/// Reads a `link` table through [`LinkFields`] and reports a missing field from inside the
/// table's visit, so that the TOML deserializer gives the error the table's span, as it does
/// for a derived struct's missing field.
struct LinkVisitor;

impl<'de> Visitor<'de> for LinkVisitor {
    type Value = Link;

    fn expecting(&self, formatter: &mut fmt::Formatter) -> fmt::Result {
        formatter.write_str("struct Link")
    }

    fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<Link, A::Error> {
        let fields = LinkFields::deserialize(MapAccessDeserializer::new(map))?;
        fields.into_link().map_err(A::Error::missing_field)
    }
}

/// The fields of the top level, in documentation order.
pub const TOP_FIELDS: &[&str] = &["name", "convention", "gravity", "angles", "joints"];
/// The fields of a `[[joints]]` row.
pub const JOINT_FIELDS: &[&str] = &["type", "a", "alpha", "d", "theta", "limits", "friction", "armature", "link"];
/// The fields of `friction`.
pub const FRICTION_FIELDS: &[&str] = &["viscous", "coulomb"];
/// The fields of `link`.
pub const LINK_FIELDS: &[&str] = &["mass", "com", "inertia", "shape", "density"];
/// The solids a `link.shape` can be.
const SHAPES: &[&str] = &["box", "tube", "cylinder", "rod"];

/// The words accepted by a string-valued field, by field name.
fn variants(field: &str) -> &'static [&'static str] {
    match field {
        "convention" => &["standard", "modified"],
        "angles" => &["radians", "degrees"],
        "type" => &["revolute", "prismatic", "fixed"],
        "link.shape" => SHAPES,
        _ => &[],
    }
}

/// The fields of the table at `table` (a dotted path inside a row, or the top level).
fn fields(in_row: bool, table: &str) -> &'static [&'static str] {
    match (in_row, table) {
        (false, "") => TOP_FIELDS,
        (true, "") => JOINT_FIELDS,
        (true, "friction") => FRICTION_FIELDS,
        (true, "link") => LINK_FIELDS,
        _ => &[],
    }
}

/// What a field holds, in words, for type errors.
fn expected(in_row: bool, field: &str) -> Option<&'static str> {
    Some(match (in_row, field) {
        (false, "name" | "convention" | "angles") | (true, "type") => "a string",
        (false, "gravity") | (true, "link.com") => "an array of 3 numbers",
        (false, "joints") => "an array of tables ([[joints]])",
        (true, "limits") => "an array of 2 numbers",
        (true, "link.inertia") => "an array of 6 numbers",
        (true, "link.shape") => "one solid such as `{ box = [length, width, height] }`",
        (true, "link.shape.box") => "an array of 3 numbers",
        (true, "link.shape.tube") => "an array of 4 numbers",
        (true, "link.shape.cylinder") => "an array of 2 numbers",
        (true, "" | "friction" | "link") => "a table",
        (
            true,
            "a" | "alpha" | "d" | "theta" | "armature" | "friction.viscous" | "friction.coulomb" | "link.mass"
            | "link.density" | "link.shape.rod",
        ) => "a number",
        _ => return None,
    })
}

/// Deserializes `source`, turning the TOML crate's errors into [`Error`]s.
pub(super) fn deserialize(source: &str, file: &Path) -> Result<Description, Error> {
    toml::from_str(source).map_err(|error| translate(&error, source, file))
}

/// Where a deserialization error is: its row, its field path inside the row (or the top level),
/// whether it is about one entry of an array, and the TOML type found there.
struct Place {
    row: Option<usize>,
    field: String,
    in_array: bool,
    found: Option<&'static str>,
}

impl Place {
    /// Reads a path of keys and indices such as `joints[2].link.mass`.
    fn new(path: &[Segment], found: Option<&'static str>) -> Place {
        let (row, rest) = match path {
            [Segment::Key(joints), Segment::Index(row), rest @ ..] if joints == "joints" => (Some(*row), rest),
            _ => (None, path),
        };
        let mut keys = Vec::new();
        let mut in_array = false;
        for segment in rest {
            match segment {
                Segment::Key(key) if !in_array => keys.push(key.as_str()),
                _ => in_array = true,
            }
        }
        Place { row, field: keys.join("."), in_array, found }
    }

    fn join(&self, name: &str) -> String {
        if self.field.is_empty() { name.to_owned() } else { format!("{}.{name}", self.field) }
    }
}

fn translate(error: &toml::de::Error, source: &str, file: &Path) -> Error {
    let file = file.to_owned();
    let message = error.message().trim().replace('\n', "; ");
    let span = error.span();
    let location = span.clone().map(|span| Box::new(Location::new(source, span)));
    let document = match toml_edit::ImDocument::parse(source) {
        Ok(document) => document,
        Err(_) => return Error::Syntax { file, location, message },
    };
    let root = document.as_table();
    let hit = match &span {
        Some(span) => locate::path_at(root, span.start),
        None => locate::Hit::default(),
    };
    let place = Place::new(&hit.path, hit.found);
    let in_row = place.row.is_some();
    let row = place.row;

    if quoted_after(&message, "unknown field `").is_some() {
        let field = place.field.clone();
        let table = field.rsplit_once('.').map_or("", |(table, _)| table);
        let known = fields(in_row, table);
        return Error::Field { file, location, row, field, problem: FieldProblem::Unknown { known } };
    }
    if let Some(name) = quoted_after(&message, "missing field `") {
        // The span is the table that lacks the field: the innermost table there that should
        // have a field of this name.
        let offset = span.as_ref().map_or(0, |span| span.start);
        let table = locate::tables_at(root, offset)
            .into_iter()
            .map(|path| Place::new(&path, None))
            .find(|table| fields(table.row.is_some(), &table.field).contains(&name))
            .unwrap_or_else(|| Place::new(&[], None));
        // Pointing at the whole file would say nothing.
        let at_top = table.row.is_none() && table.field.is_empty();
        return Error::Field {
            file,
            location: if at_top { None } else { location },
            row: table.row,
            field: table.join(name),
            problem: FieldProblem::Missing,
        };
    }
    if let Some(found) = quoted_after(&message, "unknown variant `") {
        // A table-valued choice (`shape = { sphere = 1 }`) points at its key: the field is the table.
        let field = match place.field.rsplit_once('.') {
            Some((parent, _)) if variants(&place.field).is_empty() && !variants(parent).is_empty() => parent.to_owned(),
            _ => place.field,
        };
        let problem = FieldProblem::UnknownVariant { found: found.into(), known: variants(&field) };
        return Error::Field { file, location, row, field, problem };
    }
    // A table-valued choice must hold exactly one key.
    if message.starts_with("wanted exactly 1 element")
        && let Some(expected) = expected(in_row, &place.field)
    {
        let found = if message.contains("found 0") { "an empty table" } else { "a table with several keys" };
        let problem = FieldProblem::WrongType { expected, found: found.to_owned() };
        return Error::Field { file, location, row, field: place.field, problem };
    }
    // "wanted string or table" is what a non-string gets where a word is expected.
    if message.starts_with("invalid type: ") || message.starts_with("wanted string or table") {
        let serde_found = || {
            let found = message.trim_start_matches("invalid type: ");
            found.split(", expected").next().unwrap_or(found).to_owned()
        };
        if place.in_array {
            let found = place.found.map_or_else(serde_found, with_article);
            let problem = FieldProblem::WrongElementType { expected: "a number", found };
            return Error::Field { file, location, row, field: place.field, problem };
        }
        // The innermost field with a known type: for `gravity.x = 1`, `gravity`.
        let typed = (0..=hit.path.len()).rev().find_map(|len| {
            let prefix = &hit.path[..len];
            let place = Place::new(prefix, locate::type_at(root, prefix));
            expected(place.row.is_some(), &place.field).map(|expected| (place, expected))
        });
        if let Some((place, expected)) = typed {
            let found = place.found.map_or_else(serde_found, with_article);
            let problem = FieldProblem::WrongType { expected, found };
            return Error::Field { file, location, row: place.row, field: place.field, problem };
        }
    }
    Error::Field { file, location, row, field: place.field, problem: FieldProblem::Other(message) }
}

/// The text between `prefix` and the next backtick, when `message` starts with `prefix`.
fn quoted_after<'m>(message: &'m str, prefix: &str) -> Option<&'m str> {
    let rest = message.strip_prefix(prefix)?;
    rest.split('`').next()
}

/// "a string", "an integer", … for a TOML type name.
fn with_article(type_name: &str) -> String {
    let article = if type_name.starts_with(['a', 'e', 'i', 'o', 'u']) { "an" } else { "a" };
    format!("{article} {type_name}")
}
