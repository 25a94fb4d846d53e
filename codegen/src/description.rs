//! Robot descriptions: a TOML file naming a DH table or origin rows, a URDF or an MJCF model,
//! read into a validated [`Chain`]. [`read`] is the way in ([`read_text`] for a text in hand);
//! [`load`] and [`parse`] are its shorthands for the chain alone.
//!
//! The format is documented in `docs/description.md`. Reading happens in
//! three steps, each in its own module:
//! 1. `format`: the parsed TOML document is walked into the description's schema; unknown or
//!    missing fields and wrong TOML types are recorded with the row and field they are in.
//! 2. `validate`: every value is checked and converted to SI units, and the chain as a whole
//!    is checked, planarity last ([`eomgen_runtime::reference::check_planar`]).
//! 3. The result is the runtime's numeric model, [`Chain`], which the generator and the
//!    reference algorithms take.
//!
//! Both steps record every problem they find and go on, so that one [`Error`] tells the user
//! everything that can be found in one reading. What stops the reading early: a file that is
//! empty or not text, and a TOML syntax error (the parser does not recover from one, so
//! nothing after it can be read); and the checks of the chain as a whole need every row
//! readable and valid, so they run only when no other problem was found.
//!
//! A link with `inertia_check = "warn"` turns its inconsistent mass properties into warnings
//! ([`Warning`]): the chain is built, and [`read`] returns them beside it. With
//! `inertia_check = "accept"` the same bodies are taken knowingly: [`read`] returns them marked
//! [`Warning::accepted`], for a person reviewing the description, and a build leaves them out
//! ([`Loaded::without_accepted`]). What is valid but looks like a slip is a warning too,
//! whatever the description says: an angle in radians that reads as degrees (`alpha = 90`), a
//! rounded multiple of π/2 (`alpha = 1.5708`), and a spatial chain left on the default gravity
//! (see `validate`).
//!
//! A misspelt row header (`[[joint]]`) makes the TOML itself invalid when the rows have
//! `[joints.link]` tables: `recover` reads such a file as it was meant, so that the misspelling
//! is reported with its "did you mean `joints`" rather than as a duplicate key.
//!
//! Nothing here prints; [`Error`]'s and [`Warning`]'s `Display` render the problems against the
//! source text.

mod dh_table;
mod format;
mod mjcf;
mod recover;
mod tree;
mod urdf;
mod validate;
mod write;
mod xml;

use std::cell::RefCell;
use std::fs;
use std::ops::Range;
use std::path::Path;

use eomgen_runtime::chain::Chain;

use crate::error::{Error, FieldProblem, FileProblem, Location, MAX_PROBLEMS, Problem, ProblemKind, Warning};

pub use dh_table::{DhTable, dh_table};
pub use urdf::{ReadOptions, Reading, URDF_GRAVITY, module_name};
pub use write::to_toml;

/// Problems, each with its span in the text.
type Recorded = RefCell<Vec<(Option<Range<usize>>, Problem)>>;

/// The problems found in one description so far, the warnings, and what the description
/// accepts knowingly.
#[derive(Default)]
struct Findings {
    problems: Recorded,
    warnings: Recorded,
    accepted: Recorded,
    /// Each row's joint's name, where the description gives a good one, for the problems about
    /// the row to name it.
    names: RefCell<Vec<Option<String>>>,
}

impl Findings {
    fn add(&self, span: Option<Range<usize>>, row: Option<usize>, field: &str, kind: ProblemKind) {
        let problem = self.problem(row, field, kind);
        self.problems.borrow_mut().push((span, problem));
    }

    /// Records a problem that the description accepts: a warning, not an error.
    fn warn(&self, span: Option<Range<usize>>, row: Option<usize>, field: &str, kind: ProblemKind) {
        let problem = self.problem(row, field, kind);
        self.warnings.borrow_mut().push((span, problem));
    }

    /// Records a problem that the description accepts knowingly (`inertia_check = "accept"`):
    /// neither an error nor a warning, but shown to a person reviewing it.
    fn accept(&self, span: Option<Range<usize>>, row: Option<usize>, field: &str, kind: ProblemKind) {
        let problem = self.problem(row, field, kind);
        self.accepted.borrow_mut().push((span, problem));
    }

    /// A problem about `row` and `field`; the row's joint is named when the problems are taken
    /// out ([`Findings::named`]).
    fn problem(&self, row: Option<usize>, field: &str, kind: ProblemKind) -> Problem {
        Problem { location: None, row, joint: None, field: field.to_owned(), kind }
    }

    /// The names of the rows' joints, for every problem about a row to name it, whenever it was
    /// found.
    fn name_rows(&self, names: Vec<Option<String>>) {
        *self.names.borrow_mut() = names;
    }

    /// `problem` with its row's joint named, when the description names it.
    fn named(&self, problem: Problem) -> Problem {
        let joint = problem.row.and_then(|row| self.names.borrow().get(row).cloned().flatten());
        Problem { joint, ..problem }
    }

    fn is_empty(&self) -> bool {
        self.problems.borrow().is_empty()
    }

    /// Moves every span recorded so far by `to_source`: from a rewritten text
    /// ([`recover::Rewritten`]) back to the text as written.
    fn remap(&self, to_source: impl Fn(Range<usize>) -> Range<usize>) {
        for recorded in [&self.problems, &self.warnings, &self.accepted] {
            for (span, _) in recorded.borrow_mut().iter_mut() {
                *span = span.take().map(&to_source);
            }
        }
    }

    /// The error of `file` holding the problems in file order (those about no place in the text
    /// first); the first [`MAX_PROBLEMS`] are kept, located in `source`, and the rest counted.
    fn into_error(self, source: &str, file: &Path) -> Error {
        let problems: Vec<_> =
            self.problems.take().into_iter().map(|(span, problem)| (span, self.named(problem))).collect();
        let count = problems.len();
        let problems: Vec<Problem> = located(problems, source, MAX_PROBLEMS)
            .into_iter()
            .map(|(problem, location)| Problem { location, ..problem })
            .collect();
        Error::Description { file: file.to_owned(), more: count - problems.len(), problems }
    }

    /// The warnings of `file` and what it accepts knowingly (marked [`Warning::accepted`]),
    /// together in file order, located in `source`.
    fn into_warnings(self, source: &str, file: &Path) -> Vec<Warning> {
        let warned = self.warnings.take().into_iter().map(|(span, problem)| (span, (self.named(problem), false)));
        let accepted = self.accepted.take().into_iter().map(|(span, problem)| (span, (self.named(problem), true)));
        let warnings = located(warned.chain(accepted).collect(), source, usize::MAX);
        warnings
            .into_iter()
            .map(|((problem, accepted), location)| Warning {
                file: file.to_owned(),
                problem: Problem { location, ..problem },
                accepted,
            })
            .collect()
    }
}

/// The first `limit` of `found` in file order (those about no place in the text first), each
/// with its location in `source` (each location costs a pass over the text, so only the kept
/// ones are located).
fn located<T>(mut found: Vec<(Option<Range<usize>>, T)>, source: &str, limit: usize) -> Vec<(T, Option<Location>)> {
    found.sort_by_key(|(span, _)| span.as_ref().map(|span| span.start));
    found.into_iter().take(limit).map(|(span, item)| (item, span.map(|span| Location::new(source, span)))).collect()
}

/// A valid description: its chain, and the warnings about what it accepts.
#[derive(Clone, Debug)]
pub struct Loaded {
    /// The validated chain.
    pub chain: Chain,
    /// In file order: the inconsistent bodies that links accept with `inertia_check = "warn"`, and
    /// what looks like a slip (an angle that reads as degrees or as a rounded multiple of π/2, a
    /// spatial chain on the default gravity); and the bodies accepted with `inertia_check =
    /// "accept"`, marked [`Warning::accepted`].
    pub warnings: Vec<Warning>,
    /// For a format that describes a tree (URDF, MJCF), what its reading decided: the chain's ends, the
    /// joints locked, the links lumped.
    pub tree: Option<Reading>,
}

impl Loaded {
    /// Without what the description accepts knowingly ([`Warning::accepted`]): the warnings a
    /// build prints ([`crate::Config`]).
    #[must_use]
    pub fn without_accepted(self) -> Loaded {
        Loaded { warnings: self.warnings.into_iter().filter(|warning| !warning.accepted).collect(), ..self }
    }
}

/// The error of a file that is not a description at all.
fn file_error(file: &Path, problem: FileProblem) -> Error {
    let found = Findings::default();
    found.add(None, None, "", ProblemKind::File(problem));
    found.into_error("", file)
}

/// [`read_text`] with no options, the chain alone: the description `source`, which `file` names
/// in errors.
pub fn parse(source: &str, file: &Path) -> Result<Chain, Error> {
    read_text(source, file, &ReadOptions::default()).map(|loaded| loaded.chain)
}

/// [`read`] for the description `source`, which `file` names in errors and warnings (and whose
/// name or top element chooses its format: `.xml` or `<mujoco>` MJCF, `.urdf` or other XML a
/// URDF, TOML otherwise).
pub fn read_text(source: &str, file: &Path, options: &ReadOptions) -> Result<Loaded, Error> {
    parse_all_findings(source, file, options)
}

/// The formats a description may be in.
#[derive(Clone, Copy, PartialEq)]
enum Format {
    Toml,
    Urdf,
    Mjcf,
}

/// The format of `source` (from `file`): MJCF for a name ending in `.xml` or `.mjcf`, or XML text
/// whose top element is `<mujoco>`; URDF for a name ending in `.urdf`, or other text that starts
/// as XML does (no TOML file starts with `<`); TOML otherwise.
fn format_of(source: &str, file: &Path) -> Format {
    let extension = file.extension().map(|extension| extension.to_string_lossy().to_ascii_lowercase());
    match extension.as_deref() {
        Some("xml" | "mjcf") => Format::Mjcf,
        Some("urdf") => Format::Urdf,
        _ if !source.trim_start().starts_with('<') => Format::Toml,
        _ => match roxmltree::Document::parse(source) {
            Ok(document) if document.root_element().has_tag_name("mujoco") => Format::Mjcf,
            _ => Format::Urdf,
        },
    }
}

/// Parses and validates the description `source`: its chain, with its warnings and what it
/// accepts knowingly; `file` names it. A tree (URDF, MJCF) is read as `options` say.
fn parse_all_findings(source: &str, file: &Path, options: &ReadOptions) -> Result<Loaded, Error> {
    if source.trim().is_empty() {
        return Err(file_error(file, FileProblem::Empty));
    }
    let found = Findings::default();
    let format = format_of(source, file);
    let given = options.given();
    if format == Format::Toml && !given.is_empty() {
        return Err(file_error(file, FileProblem::TreeOptions { given }));
    }
    if format != Format::Toml {
        let read = match format {
            Format::Mjcf => mjcf::read(source, file, options, &found),
            _ => urdf::read(source, options, &found),
        };
        return match read {
            Some((chain, reading)) if found.is_empty() => {
                Ok(Loaded { chain, warnings: found.into_warnings(source, file), tree: Some(reading) })
            }
            _ => Err(found.into_error(source, file)),
        };
    }
    let chain = match toml_edit::ImDocument::parse(source) {
        Ok(document) => read_toml(document.as_table(), &found),
        // A misspelt row header may be what made the TOML invalid: read the text as it was meant,
        // so that the misspelling is what is reported.
        Err(error) => {
            if let Some(rewritten) = recover::misspelt_rows(source) {
                read_rewritten(&rewritten, &found)
            } else {
                syntax_error(&error, &found);
                None
            }
        }
    };
    match chain {
        Some(chain) if found.is_empty() => {
            Ok(Loaded { chain, warnings: found.into_warnings(source, file), tree: None })
        }
        _ => Err(found.into_error(source, file)),
    }
}

/// Reads the parsed TOML document `root` and checks it.
fn read_toml(root: &toml_edit::Table, found: &Findings) -> Option<Chain> {
    let description = format::read(root, found);
    validate::chain(&description, found)
}

/// Reads and checks the text `rewritten` from one made invalid by a misspelt row header, its
/// spans taken back to the text as written.
fn read_rewritten(rewritten: &recover::Rewritten, found: &Findings) -> Option<Chain> {
    let parsed = toml_edit::ImDocument::parse(rewritten.text.as_str());
    let chain = match &parsed {
        // The reading reports the misspelt key, as in a file that is valid TOML.
        Ok(document) => read_toml(document.as_table(), found),
        Err(error) => {
            syntax_error(error, found);
            None
        }
    };
    found.remap(|span| rewritten.source_span(span));
    // Invalid for another reason too: both are reported, the misspelling here.
    if parsed.is_err() {
        let problem = FieldProblem::Unknown { known: format::TOP_FIELDS };
        found.add(Some(rewritten.misspelt.clone()), None, &rewritten.key, ProblemKind::Field(problem));
    }
    chain
}

/// Records the parser's `error`: nothing after it can be read.
fn syntax_error(error: &toml_edit::TomlError, found: &Findings) {
    let message = error.message().trim().replace('\n', "; ");
    found.add(error.span(), None, "", ProblemKind::Syntax(message));
}

/// [`read`] with no options, the chain alone.
pub fn load(path: &Path) -> Result<Chain, Error> {
    read(path, &ReadOptions::default()).map(|loaded| loaded.chain)
}

/// Reads, parses and validates the description file at `path` (TOML, a URDF or an MJCF model,
/// by its name or its text, as [`read_text`] says), a tree's chain chosen and named as `options`
/// say (an option a TOML description cannot take is an error): the chain, its warnings with what it accepts knowingly
/// among them ([`Loaded::without_accepted`] leaves those out), and what reading a tree decided.
/// Every problem found is in the error, rendered against the file.
pub fn read(path: &Path, options: &ReadOptions) -> Result<Loaded, Error> {
    let io = |source| Error::Io { file: path.to_owned(), source };
    if fs::metadata(path).map_err(io)?.is_dir() {
        return Err(file_error(path, FileProblem::Directory));
    }
    let bytes = fs::read(path).map_err(io)?;
    // Where a bad byte sits, as line and column of the valid text before it.
    let binary = |text: &str, offset: usize, byte: u8| {
        let before = &text[..offset];
        let line = before.matches('\n').count() + 1;
        let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
        file_error(path, FileProblem::Binary { offset, byte, line, column })
    };
    let source = match String::from_utf8(bytes) {
        Ok(source) => source,
        Err(error) => {
            let offset = error.utf8_error().valid_up_to();
            let byte = error.as_bytes()[offset];
            let valid = std::str::from_utf8(&error.as_bytes()[..offset]).unwrap_or_default();
            return Err(binary(valid, offset, byte));
        }
    };
    if let Some(offset) = source.find('\0') {
        return Err(binary(&source, offset, 0));
    }
    parse_all_findings(&source, path, options)
}
