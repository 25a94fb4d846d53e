//! The pipeline the build-script API and the command line share: every description loaded and
//! checked, then each one's model built, its catalogue lowered and its module emitted.

use std::path::{Path, PathBuf};

use eomgen_runtime::chain::Chain;

use crate::catalogue;
use crate::catalogue::model::Model;
use crate::catalogue::selection::Selection;
use crate::description::{Loaded, ReadOptions, read};
use crate::emit::{self, Scalar};
use crate::error::{Error, Warning};
use crate::suggest::closest;

/// Loads and validates every description, with its warnings, and checks that no two share a
/// `name` (each becomes the module and file `<name>.rs`). Nothing is generated until all of them
/// are good.
///
/// Every file is read even after a bad one, so that one run names every bad file: the error
/// is that file's own when only one is wrong, and [`Error::Several`] holding each one's error,
/// in the order the files were given, when more are.
/// A URDF's or an MJCF model's chain is chosen and named as `options` say.
pub fn load_all(paths: &[impl AsRef<Path>], options: &ReadOptions) -> Result<Vec<Loaded>, Error> {
    load_each(paths.iter().map(|path| (path.as_ref(), options)))
}

/// [`load_all`] with each description's own options.
fn load_each<'a>(robots: impl ExactSizeIterator<Item = (&'a Path, &'a ReadOptions)>) -> Result<Vec<Loaded>, Error> {
    let mut loaded: Vec<(Loaded, &Path)> = Vec::with_capacity(robots.len());
    let mut errors = Vec::new();
    for (path, options) in robots {
        match read(path, options).map(Loaded::without_accepted) {
            Err(error) => errors.push(error),
            Ok(one) => match loaded.iter().find(|(other, _)| other.chain.name == one.chain.name) {
                Some((_, first)) => errors.push(Error::DuplicateName {
                    name: one.chain.name,
                    first: first.to_path_buf(),
                    second: path.to_path_buf(),
                }),
                None => loaded.push((one, path)),
            },
        }
    }
    if errors.len() > 1 {
        return Err(Error::Several(errors));
    }
    match errors.pop() {
        Some(error) => Err(error),
        None => Ok(loaded.into_iter().map(|(one, _)| one).collect()),
    }
}

/// The functions and groups named in `names` ([`Selection::named`]: a function's name, `core`,
/// `derivatives`, `identification`, `wrenches` or `all`), together. An unknown name is
/// [`Error::UnknownFunction`], with the nearest known one; none at all (blanks are skipped) is
/// [`Error::NoFunctions`].
pub fn selection(names: &[impl AsRef<str>]) -> Result<Selection, Error> {
    let mut selection = Selection::NONE;
    for name in names.iter().map(|name| name.as_ref().trim()).filter(|name| !name.is_empty()) {
        let known = Selection::names();
        let named = Selection::named(name)
            .ok_or_else(|| Error::UnknownFunction { name: name.to_owned(), suggestion: closest(name, &known) })?;
        selection = selection.with(named);
    }
    if selection.is_empty() {
        return Err(Error::NoFunctions);
    }
    Ok(selection)
}

/// The generated Rust module of `chain` with the functions of `selection`, formatted, as the bytes
/// to write. `description` is the file it came from; only its file name goes into the header, so
/// the output does not depend on where the checkout lives.
pub fn generate(chain: &Chain, description: &Path, scalar: Scalar, selection: Selection) -> String {
    let model = Model::derive(chain);
    let functions = catalogue::functions(&model, selection);
    let source = description.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    emit::module(&functions, &model, &chain.name, scalar, &source, &emit::report::table(chain))
}

/// One robot's generated module: what [`generate_all`] gives back.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Module {
    /// The description's `name`: the module's name, and its file is `<name>.rs`.
    pub name: String,
    /// The formatted Rust source.
    pub code: String,
}

/// What [`generate_all`] gives back: the modules, in the order of the descriptions, and the
/// warnings of every description, in the same order.
#[derive(Clone, Debug)]
pub struct Generation {
    /// One per description, in the order given.
    pub modules: Vec<Module>,
    /// Every description's warnings, in the same order.
    pub warnings: Vec<Warning>,
}

/// Loads and checks every description ([`load_all`]), then generates each: the step that
/// [`Config::generate`](crate::Config::generate) and `eomgen generate` share. One bad description generates nothing.
pub fn generate_all(
    paths: &[impl AsRef<Path>],
    scalar: Scalar,
    selection: Selection,
    options: &ReadOptions,
) -> Result<Generation, Error> {
    let robots: Vec<Robot> = paths
        .iter()
        .map(|path| Robot { path: path.as_ref().to_path_buf(), options: options.clone(), selection })
        .collect();
    generate_each(&robots, scalar)
}

/// One description to generate, with its own options: what [`Config`](crate::Config) holds
/// for each robot it was given.
#[derive(Clone, Debug)]
pub(crate) struct Robot {
    pub path: PathBuf,
    /// How a URDF's or an MJCF model's chain is chosen and named (none may be set for a TOML description).
    pub options: ReadOptions,
    /// The functions its module has.
    pub selection: Selection,
}

/// [`generate_all`] with each robot's own options and functions.
pub(crate) fn generate_each(robots: &[Robot], scalar: Scalar) -> Result<Generation, Error> {
    let loaded = load_each(robots.iter().map(|robot| (robot.path.as_path(), &robot.options)))?;
    let mut generated = Generation { modules: Vec::with_capacity(robots.len()), warnings: Vec::new() };
    for (Loaded { chain, warnings, .. }, robot) in loaded.into_iter().zip(robots) {
        let code = generate(&chain, &robot.path, scalar, robot.selection);
        generated.modules.push(Module { name: chain.name, code });
        generated.warnings.extend(warnings);
    }
    Ok(generated)
}
