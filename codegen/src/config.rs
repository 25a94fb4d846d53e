//! The `build.rs` API, in the style of `prost-build`:
//!
//! ```no_run
//! // build.rs
//! eomgen_codegen::Config::new().robot("robots/arm.toml").generate_or_exit();
//! ```
//!
//! Each description becomes `$OUT_DIR/<name>.rs` (its `name` field), written only when its bytes
//! change and atomically (a temporary file in the same folder, then a rename), so an error never
//! leaves a half-written file and an unchanged robot does not make cargo rebuild.

use std::path::{Path, PathBuf};

use crate::catalogue::selection::Selection;
use crate::description::ReadOptions;
use crate::emit::Scalar;
use crate::error::{Error, Warning};
use crate::pipeline::Robot;

/// What to generate and where.
///
/// A folder of descriptions generated into another folder (a build script leaves out
/// `out_dir`, so the modules go to `OUT_DIR`, and keeps the `cargo:rerun-if-changed` lines):
///
/// ```
/// use std::fs;
///
/// let root = std::env::temp_dir().join(format!("eomgen-config-example-{}", std::process::id()));
/// let (robots, out) = (root.join("robots"), root.join("out"));
/// fs::create_dir_all(&robots)?;
/// fs::write(
///     robots.join("pendulum.toml"),
///     r#"
/// name = "pendulum"
/// convention = "standard"
///
/// [[joints]]
/// type = "revolute"
/// a = 0.5
///
/// [joints.link]
/// mass = 1.0
/// com = [-0.25, 0.0, 0.0]
/// inertia = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
/// "#,
/// )?;
///
/// let written = eomgen_codegen::Config::new().robots_in(&robots).out_dir(&out).rerun_if_changed(false).generate()?;
/// assert_eq!(written, [out.join("pendulum.rs")]);
/// assert!(fs::read_to_string(&written[0])?.contains("pub fn mass_matrix("));
/// fs::remove_dir_all(&root)?;
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// The options of one robot (`base`, `tip`, `module_name`, `gravity`, `inertia_warn`, `read_options`,
/// `functions`) follow its [`Config::robot`] or [`Config::robots_in`] and apply to it alone;
/// written before any robot, they apply to every robot added after them:
///
/// ```no_run
/// eomgen_codegen::Config::new()
///     .functions(["core"]) // every robot below: the kinematics and the equations of motion
///     .robot("robots/arm.toml")
///     .robot("urdf/panda.urdf").tip("panda_hand_tcp").module_name("panda_hand")
///     .robot("urdf/panda.urdf").tip("panda_link8").functions(["core", "derivatives"])
///     .generate_or_exit();
/// ```
///
/// An option of a URDF's or an MJCF model's reading on a TOML description is an error
/// ([`FileProblem::TreeOptions`]): a TOML file gives its own `name` and `gravity`, and has no tree
/// to choose a chain from.
///
/// [`FileProblem::TreeOptions`]: crate::FileProblem::TreeOptions
#[derive(Clone, Debug, Default)]
pub struct Config {
    robots: Vec<Source>,
    out_dir: Option<PathBuf>,
    scalar: Scalar,
    file_suffix: String,
    rerun_if_changed: bool,
    /// The options of the robots added after them, set before the first one.
    defaults: Options,
}

/// The options of one robot, or the defaults of the robots added after them.
#[derive(Clone, Debug, Default)]
struct Options {
    read: ReadOptions,
    /// The names given to [`Config::functions`], checked at [`Config::write`]; `None` for all.
    functions: Option<Vec<String>>,
}

/// What [`Config::write`] did: the files, in the order the robots were added, and the warnings
/// of the descriptions.
#[derive(Clone, Debug)]
pub struct Written {
    /// The module files, one per robot, in the order the robots were added.
    pub files: Vec<PathBuf>,
    /// Every description's warnings, in the same order.
    pub warnings: Vec<Warning>,
}

/// Where descriptions come from, in the order they were added, with their options.
#[derive(Clone, Debug)]
struct Source {
    path: PathBuf,
    /// A folder of descriptions ([`Config::robots_in`]) rather than one file ([`Config::robot`]).
    folder: bool,
    options: Options,
}

impl Config {
    /// Nothing to generate yet, output to `OUT_DIR` as `<name>.rs`, `f64`, `cargo:rerun-if-changed`
    /// lines on.
    pub fn new() -> Config {
        Config { rerun_if_changed: true, ..Config::default() }
    }

    /// Adds a robot description, TOML, URDF or MJCF; may be called several times, for one file
    /// too (the same URDF with two tips, say). The options written after it are its own.
    pub fn robot(&mut self, path: impl AsRef<Path>) -> &mut Config {
        let options = self.defaults.clone();
        self.robots.push(Source { path: path.as_ref().to_path_buf(), folder: false, options });
        self
    }

    /// Adds every description in `dir`, `*.toml`, `*.urdf`, `*.xml` and `*.mjcf`, in file-name
    /// order; the options written after it apply to each. The folder is read by
    /// [`Config::generate`], which reports a folder it cannot read.
    pub fn robots_in(&mut self, dir: impl AsRef<Path>) -> &mut Config {
        let options = self.defaults.clone();
        self.robots.push(Source { path: dir.as_ref().to_path_buf(), folder: true, options });
        self
    }

    /// The options being written: the last robot's, or before any robot the defaults.
    fn options(&mut self) -> &mut Options {
        match self.robots.last_mut() {
            Some(source) => &mut source.options,
            None => &mut self.defaults,
        }
    }

    /// Writes into `dir` instead of `OUT_DIR`.
    pub fn out_dir(&mut self, dir: impl AsRef<Path>) -> &mut Config {
        self.out_dir = Some(dir.as_ref().to_path_buf());
        self
    }

    /// A URDF's or an MJCF model's chain starts at link (MJCF body) `base` (by default the URDF's
    /// root link, MJCF's world).
    pub fn base(&mut self, base: &str) -> &mut Config {
        self.options().read.base = Some(base.to_owned());
        self
    }

    /// A URDF's or an MJCF model's chain ends at link (MJCF body or site) `tip`, whose frame is the
    /// tool frame (by default the one leaf below the base; a tree with several, a robot with a
    /// gripper say, needs it).
    pub fn tip(&mut self, tip: &str) -> &mut Config {
        self.options().read.tip = Some(tip.to_owned());
        self
    }

    /// A URDF's or an MJCF model's module is named `name` rather than after the robot's `name`
    /// (MJCF's `model`).
    pub fn module_name(&mut self, name: &str) -> &mut Config {
        self.options().read.name = Some(name.to_owned());
        self
    }

    /// A URDF's or an MJCF model's gravity, m/s² in its base link's frame, rather than a URDF's
    /// `[0, 0, −9.81]` (ROS's z up) or the model's `<option gravity>`.
    pub fn gravity(&mut self, gravity: [f64; 3]) -> &mut Config {
        self.options().read.gravity = Some(gravity);
        self
    }

    /// A URDF's link or an MJCF body whose inertia no rigid body can have is accepted with a
    /// warning, as `inertia_check = "warn"` accepts one in a TOML link.
    pub fn inertia_warn(&mut self) -> &mut Config {
        self.options().read.inertia_warn = true;
        self
    }

    /// Every option of reading the robot being written at once ([`ReadOptions`]), as the
    /// command line hands them on; it replaces what `base`, `tip`, `module_name`, `gravity` and
    /// `inertia_warn` set for it before.
    pub fn read_options(&mut self, options: ReadOptions) -> &mut Config {
        self.options().read = options;
        self
    }

    /// Emits only the functions named, in catalogue order whatever the order given: function
    /// names (`mass_matrix`) or groups, `core` (the kinematics, the link poses and the equations
    /// of motion: what the runtime's `Kinematics` and `Dynamics` traits need), `derivatives`,
    /// `identification` (the parameters, the regressors and the `_with` functions), `wrenches`
    /// (the joint wrenches and the torques under a tool load), or `all`. Without it a module has
    /// every function.
    ///
    /// What only the functions left out needed goes with them: the constants of the parameters,
    /// the batch forms' types, `SECTIONS`, and each trait's implementation unless every one of
    /// its methods is emitted. An unknown name is an error at [`Config::write`], with the nearest
    /// known name ([`Error::UnknownFunction`]); so is an empty list ([`Error::NoFunctions`]).
    ///
    /// ```no_run
    /// // build.rs: a controller that needs the dynamics and their derivatives, nothing else
    /// eomgen_codegen::Config::new().robot("robots/arm.toml").functions(["core", "derivatives"]).generate_or_exit();
    /// ```
    pub fn functions<S: AsRef<str>>(&mut self, names: impl IntoIterator<Item = S>) -> &mut Config {
        self.options().functions = Some(names.into_iter().map(|name| name.as_ref().to_owned()).collect());
        self
    }

    /// Emits code in `f32` (or `f64`, the default).
    pub fn scalar(&mut self, scalar: Scalar) -> &mut Config {
        self.scalar = scalar;
        self
    }

    /// Writes each robot's module to `<name><suffix>.rs` instead of `<name>.rs`, so that one
    /// robot's `f64` and `f32` modules can sit in one folder:
    /// `Config::new().robot("ur5.toml").scalar(Scalar::F32).file_suffix("_f32")` writes
    /// `ur5_f32.rs`, which `eomgen_runtime::include_robot!("ur5_f32")` includes. Without it, the
    /// second of two such `Config`s in one build is an error ([`Error::WrittenTwice`]).
    pub fn file_suffix(&mut self, suffix: &str) -> &mut Config {
        self.file_suffix = suffix.to_owned();
        self
    }

    /// Whether to print `cargo:rerun-if-changed` for each description and folder (on by
    /// default).
    pub fn rerun_if_changed(&mut self, on: bool) -> &mut Config {
        self.rerun_if_changed = on;
        self
    }

    /// [`Config::generate`] for a build script: on error, prints it (file, line, caret, help)
    /// and exits with status 1 instead of panicking with a backtrace.
    pub fn generate_or_exit(&self) -> Vec<PathBuf> {
        self.generate().unwrap_or_else(|error| {
            eprintln!("{error}");
            std::process::exit(1)
        })
    }

    /// Generates every robot; returns the files, in the order the robots were added. Each
    /// warning of a description ([`Warning`]) is printed as `cargo:warning=` lines, one per
    /// line of its rendered text, so that cargo shows it whole.
    pub fn generate(&self) -> Result<Vec<PathBuf>, Error> {
        let Written { files, warnings } = self.write()?;
        for warning in warnings {
            for line in warning.to_string().lines() {
                println!("cargo:warning={line}");
            }
        }
        Ok(files)
    }

    /// [`Config::generate`] without printing the warnings: they are returned beside the files,
    /// for a caller that shows them its own way (the command line, on standard error).
    ///
    /// Every description is read, checked and generated ([`crate::pipeline::generate_all`]) before
    /// anything is written; then each module is written to `<out_dir>/<name>.rs`, atomically
    /// and only when its bytes change ([`write_if_changed`]).
    pub fn write(&self) -> Result<Written, Error> {
        let out_dir = match &self.out_dir {
            Some(dir) => dir.clone(),
            None => std::env::var_os("OUT_DIR").map(PathBuf::from).ok_or(Error::NoOutDir)?,
        };
        let robots = self.descriptions()?;
        let generated = crate::pipeline::generate_each(&robots, self.scalar)?;
        std::fs::create_dir_all(&out_dir).map_err(|source| Error::Write { file: out_dir.clone(), source })?;
        let modules: Vec<(PathBuf, String)> = generated
            .modules
            .into_iter()
            .map(|module| (out_dir.join(format!("{}{}.rs", module.name, self.file_suffix)), module.code))
            .collect();
        claim(&modules)?;
        for (path, code) in &modules {
            write_if_changed(path, code)?;
        }
        Ok(Written { files: modules.into_iter().map(|(path, _)| path).collect(), warnings: generated.warnings })
    }

    /// The description files with their options, folders expanded in file-name order; prints
    /// the `cargo:rerun-if-changed` lines (a folder's too: a robot added to it regenerates).
    fn descriptions(&self) -> Result<Vec<Robot>, Error> {
        let mut robots = Vec::new();
        for Source { path, folder, options } in &self.robots {
            let selection = match &options.functions {
                Some(names) => crate::pipeline::selection(names)?,
                None => Selection::ALL,
            };
            let files = if *folder { descriptions_in(path)? } else { vec![path.clone()] };
            robots.extend(files.into_iter().map(|path| Robot { path, options: options.read.clone(), selection }));
            if self.rerun_if_changed {
                println!("cargo:rerun-if-changed={}", path.display());
            }
        }
        Ok(robots)
    }
}

/// Records, for this process (one build script run), which contents each file gets; a file given
/// other contents than an earlier [`Config::write`] gave it is [`Error::WrittenTwice`], before
/// anything of this write is written. The same contents again are not (a build script may
/// generate twice).
fn claim(modules: &[(PathBuf, String)]) -> Result<(), Error> {
    use std::collections::BTreeMap;
    use std::sync::Mutex;
    static WRITTEN: Mutex<BTreeMap<PathBuf, u64>> = Mutex::new(BTreeMap::new());
    let digest = |code: &str| {
        use std::hash::{Hash, Hasher};
        let mut hasher = std::collections::hash_map::DefaultHasher::new();
        code.hash(&mut hasher);
        hasher.finish()
    };
    let mut written = WRITTEN.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
    if let Some((file, _)) = modules.iter().find(|(path, code)| written.get(path).is_some_and(|&d| d != digest(code))) {
        return Err(Error::WrittenTwice { file: file.clone() });
    }
    for (path, code) in modules {
        written.insert(path.clone(), digest(code));
    }
    Ok(())
}

/// The `*.toml`, `*.urdf`, `*.xml` and `*.mjcf` (MJCF) files of `dir`, sorted; an error names
/// the folder.
fn descriptions_in(dir: &Path) -> Result<Vec<PathBuf>, Error> {
    let error = |source| Error::Io { file: dir.to_path_buf(), source };
    let mut found = Vec::new();
    for entry in std::fs::read_dir(dir).map_err(error)? {
        let path = entry.map_err(error)?.path();
        if path.extension().is_some_and(|ext| ["toml", "urdf", "xml", "mjcf"].iter().any(|known| ext == *known)) {
            found.push(path);
        }
    }
    found.sort();
    Ok(found)
}

/// Writes `contents` to `path` unless it already holds exactly them; atomically.
pub fn write_if_changed(path: &Path, contents: &str) -> Result<(), Error> {
    if std::fs::read(path).is_ok_and(|old| old == contents.as_bytes()) {
        return Ok(());
    }
    use std::io::Write;
    use std::sync::atomic::{AtomicU64, Ordering};
    // Unique per call, across processes (pid) and threads (counter); `create_new` turns any
    // collision into an error instead of a shared, truncated file.
    static NEXT: AtomicU64 = AtomicU64::new(0);
    let error = |source| Error::Write { file: path.to_path_buf(), source };
    let file_name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let unique = NEXT.fetch_add(1, Ordering::Relaxed);
    let temporary = path.with_file_name(format!(".{file_name}.{}.{unique}.tmp", std::process::id()));
    let written = std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&temporary)
        .and_then(|mut file| file.write_all(contents.as_bytes()))
        .and_then(|()| std::fs::rename(&temporary, path));
    written.map_err(|source| {
        let _ = std::fs::remove_file(&temporary);
        error(source)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A folder of one description, for one test.
    fn folder(test: &str) -> (PathBuf, PathBuf) {
        let root = std::env::temp_dir().join(format!("eomgen-config-{test}-{}", std::process::id()));
        let robots = root.join("robots");
        std::fs::create_dir_all(&robots).expect("a temporary folder");
        let robot = robots.join("pendulum.toml");
        let text = "name = \"pendulum\"\nconvention = \"standard\"\n\n[[joints]]\ntype = \"revolute\"\na = 0.5\n\n\
                    [joints.link]\nmass = 1.0\ncom = [-0.25, 0.0, 0.0]\ninertia = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]\n";
        std::fs::write(&robot, text).expect("the description written");
        (root, robot)
    }

    #[test]
    fn one_robot_in_f64_and_f32_in_one_folder_needs_a_file_suffix() {
        let (root, robot) = folder("suffix");
        let out = root.join("out");
        let write = |scalar: Scalar, suffix: &str| {
            Config::new().robot(&robot).out_dir(&out).scalar(scalar).file_suffix(suffix).rerun_if_changed(false).write()
        };
        let f64_module = write(Scalar::F64, "").expect("the f64 module");
        assert_eq!(f64_module.files, [out.join("pendulum.rs")]);
        let bytes = std::fs::read(out.join("pendulum.rs")).expect("written");
        // The f32 module into the same file: an error that says so, and the f64 module kept.
        let error = write(Scalar::F32, "").expect_err("the same file with other contents");
        assert!(matches!(&error, Error::WrittenTwice { file } if *file == out.join("pendulum.rs")), "{error:?}");
        assert!(error.to_string().contains("file_suffix"), "{error}");
        assert_eq!(std::fs::read(out.join("pendulum.rs")).expect("still there"), bytes);
        // With a suffix, both; and the same module written again is no error.
        assert_eq!(write(Scalar::F32, "_f32").expect("the f32 module").files, [out.join("pendulum_f32.rs")]);
        assert!(std::fs::read_to_string(out.join("pendulum_f32.rs")).expect("written").contains("f32"));
        write(Scalar::F64, "").expect("the same bytes again");
        std::fs::remove_dir_all(&root).expect("cleaned up");
    }
}
