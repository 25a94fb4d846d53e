//! Robot descriptions: a TOML file naming a DH table, read into a validated [`Chain`].
//!
//! The format is documented in the README ("Robot description format"). Reading happens in
//! three steps, each in its own module:
//! 1. `format`: the TOML schema as serde types; the TOML crate's errors (syntax, unknown or
//!    missing fields, wrong types) are translated to [`Error`]s that name the row and field,
//!    with `locate` finding which key of the document a span is in.
//! 2. `validate`: every value is checked and converted to SI units, and the chain as a whole
//!    is checked, planarity last ([`eomgen_runtime::reference::check_planar`]).
//! 3. The result is the runtime's numeric model, [`Chain`], which the generator and the
//!    reference algorithms take.
//!
//! Nothing here prints; [`Error`]'s `Display` renders an error against the source text.

mod format;
mod locate;
pub(crate) mod suggest;
mod validate;
mod write;

use std::fs;
use std::path::Path;

use eomgen_runtime::chain::Chain;

use crate::error::{Error, FileProblem};

pub use format::{FRICTION_FIELDS, JOINT_FIELDS, LINK_FIELDS, TOP_FIELDS};
pub use validate::{DEFAULT_GRAVITY, MAX_NAME_LEN, MAX_ROWS, SNAP_TOLERANCE, snap};
pub use write::to_toml;

/// Parses and validates the description `source`; `file` names it in errors.
pub fn parse(source: &str, file: &Path) -> Result<Chain, Error> {
    if source.trim().is_empty() {
        return Err(Error::File { file: file.to_owned(), problem: FileProblem::Empty });
    }
    let description = format::deserialize(source, file)?;
    validate::chain(&description, source, file)
}

/// Reads, parses and validates the description file at `path`.
pub fn load(path: &Path) -> Result<Chain, Error> {
    let io = |source| Error::Io { file: path.to_owned(), source };
    let file_error = |problem| Error::File { file: path.to_owned(), problem };
    if fs::metadata(path).map_err(io)?.is_dir() {
        return Err(file_error(FileProblem::Directory));
    }
    let bytes = fs::read(path).map_err(io)?;
    // Where a bad byte sits, as line and column of the valid text before it.
    let binary = |text: &str, offset: usize, byte: u8| {
        let before = &text[..offset];
        let line = before.matches('\n').count() + 1;
        let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
        file_error(FileProblem::Binary { offset, byte, line, column })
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
    parse(&source, path)
}
