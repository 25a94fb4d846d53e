//! Robot descriptions: a TOML file naming a DH table, read into a validated [`Chain`].
//!
//! The format is documented in the README ("Robot description format"). Reading happens in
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
//! ([`Warning`]): the chain is built, and [`load_with_warnings`] returns them beside it. What is
//! valid but looks like a slip is a warning too, whatever the description says: an angle in
//! radians that reads as degrees (`alpha = 90`), a rounded multiple of π/2 (`alpha = 1.5708`),
//! and a spatial chain left on the default gravity (see `validate`).
//!
//! Nothing here prints; [`Error`]'s and [`Warning`]'s `Display` render the problems against the
//! source text.

mod format;
mod validate;
mod write;

use std::cell::RefCell;
use std::fs;
use std::ops::Range;
use std::path::Path;

use eomgen_runtime::chain::Chain;

use crate::error::{Error, FileProblem, Location, MAX_PROBLEMS, Problem, ProblemKind, Warning};

pub use write::to_toml;

/// Problems, each with its span in the text.
type Recorded = RefCell<Vec<(Option<Range<usize>>, Problem)>>;

/// The problems found in one description so far, and the warnings.
#[derive(Default)]
struct Findings {
    problems: Recorded,
    warnings: Recorded,
}

impl Findings {
    fn add(&self, span: Option<Range<usize>>, row: Option<usize>, field: &str, kind: ProblemKind) {
        let problem = Problem { location: None, row, field: field.to_owned(), kind };
        self.problems.borrow_mut().push((span, problem));
    }

    /// Records a problem that the description accepts: a warning, not an error.
    fn warn(&self, span: Option<Range<usize>>, row: Option<usize>, field: &str, kind: ProblemKind) {
        let problem = Problem { location: None, row, field: field.to_owned(), kind };
        self.warnings.borrow_mut().push((span, problem));
    }

    fn is_empty(&self) -> bool {
        self.problems.borrow().is_empty()
    }

    /// The error of `file` holding the problems in file order (those about no place in the text
    /// first); the first [`MAX_PROBLEMS`] are kept, located in `source`, and the rest counted.
    fn into_error(self, source: &str, file: &Path) -> Error {
        let count = self.problems.borrow().len();
        let problems = located(self.problems, source, MAX_PROBLEMS);
        Error::Description { file: file.to_owned(), more: count - problems.len(), problems }
    }

    /// The warnings of `file`, in file order, located in `source`.
    fn into_warnings(self, source: &str, file: &Path) -> Vec<Warning> {
        let warnings = located(self.warnings, source, usize::MAX);
        warnings.into_iter().map(|problem| Warning { file: file.to_owned(), problem }).collect()
    }
}

/// The first `limit` of `found` in file order (those about no place in the text first), located
/// in `source` (each location costs a pass over the text, so only the kept ones are located).
fn located(found: Recorded, source: &str, limit: usize) -> Vec<Problem> {
    let mut found = found.into_inner();
    found.sort_by_key(|(span, _)| span.as_ref().map(|span| span.start));
    found
        .into_iter()
        .take(limit)
        .map(|(span, problem)| Problem { location: span.map(|span| Location::new(source, span)), ..problem })
        .collect()
}

/// A valid description: its chain, and the warnings about what it accepts.
#[derive(Clone, Debug)]
pub struct Loaded {
    /// The validated chain.
    pub chain: Chain,
    /// In file order: the inconsistent bodies that links accept with `inertia_check = "warn"`, and
    /// what looks like a slip (an angle that reads as degrees or as a rounded multiple of π/2, a
    /// spatial chain on the default gravity).
    pub warnings: Vec<Warning>,
}

/// The error of a file that is not a description at all.
fn file_error(file: &Path, problem: FileProblem) -> Error {
    let found = Findings::default();
    found.add(None, None, "", ProblemKind::File(problem));
    found.into_error("", file)
}

/// Parses and validates the description `source`; `file` names it in errors. Warnings are
/// dropped: [`parse_with_warnings`] returns them.
pub fn parse(source: &str, file: &Path) -> Result<Chain, Error> {
    parse_with_warnings(source, file).map(|loaded| loaded.chain)
}

/// Parses and validates the description `source`, and returns its warnings beside the chain;
/// `file` names it in errors and warnings.
pub fn parse_with_warnings(source: &str, file: &Path) -> Result<Loaded, Error> {
    if source.trim().is_empty() {
        return Err(file_error(file, FileProblem::Empty));
    }
    let found = Findings::default();
    let chain = match toml_edit::ImDocument::parse(source) {
        Ok(document) => {
            let description = format::read(document.as_table(), &found);
            validate::chain(&description, &found)
        }
        Err(error) => {
            let message = error.message().trim().replace('\n', "; ");
            found.add(error.span(), None, "", ProblemKind::Syntax(message));
            None
        }
    };
    match chain {
        Some(chain) if found.is_empty() => Ok(Loaded { chain, warnings: found.into_warnings(source, file) }),
        _ => Err(found.into_error(source, file)),
    }
}

/// Reads, parses and validates the description file at `path`. Warnings are dropped:
/// [`load_with_warnings`] returns them, and what shows a description to a person uses it.
pub fn load(path: &Path) -> Result<Chain, Error> {
    load_with_warnings(path).map(|loaded| loaded.chain)
}

/// Reads, parses and validates the description file at `path`, and returns its warnings
/// beside the chain.
pub fn load_with_warnings(path: &Path) -> Result<Loaded, Error> {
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
    parse_with_warnings(&source, path)
}
