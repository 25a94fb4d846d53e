//! What eomgen promises a build that runs it: the same bytes from every process and every
//! checkout, files replaced whole or not at all, generated code that turns hostile joint values
//! into NaN rather than a panic or a plausible number, and a generator that survives any input
//! (the proptest twin of the `fuzz/` target) in bounded time.

#[macro_use]
mod common;

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant, SystemTime};

use eomgen_codegen::internal::Generated;
use eomgen_codegen::internal::write_if_changed;
use eomgen_codegen::{Config, Error, Scalar};
use proptest::prelude::*;
use proptest::test_runner::{Config as ProptestConfig, RngSeed, TestRunner};
use rand::rngs::SmallRng;
use rand::{Rng, SeedableRng};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// The checked-in `generated/` file of `robot`.
fn checked_in(robot: &Path) -> Vec<u8> {
    let chain = eomgen_codegen::load(robot).unwrap_or_else(|e| panic!("{e}"));
    let file = root().join("generated").join(format!("{}.rs", chain.name));
    fs::read(&file).unwrap_or_else(|e| panic!("cannot read {}: {e}", file.display()))
}

/// A fresh folder under the target's temporary directory, removed on drop.
struct TempDir(PathBuf);

impl TempDir {
    fn new(name: &str) -> TempDir {
        static COUNT: AtomicUsize = AtomicUsize::new(0);
        let unique = format!("robustness-{name}-{}-{}", std::process::id(), COUNT.fetch_add(1, Ordering::Relaxed));
        let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(unique);
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).expect("temporary folder");
        TempDir(dir)
    }

    fn path(&self) -> &Path {
        &self.0
    }

    /// The names in the folder, sorted.
    fn listing(&self) -> Vec<String> {
        let mut names: Vec<String> = fs::read_dir(&self.0)
            .expect("temporary folder readable")
            .map(|entry| entry.expect("readable entry").file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = fs::remove_dir_all(&self.0);
    }
}

// ---------------------------------------------------------------------------------------------
// Determinism: two processes, two checkouts, the command line and the checked-in files agree.

/// The `eomgen` executable of this checkout, built (once, if stale) by cargo in this test's
/// target directory and profile: the root package's tests do not get `CARGO_BIN_EXE_eomgen`.
fn eomgen_binary() -> &'static Path {
    static BINARY: OnceLock<PathBuf> = OnceLock::new();
    BINARY.get_or_init(|| {
        let target_dir = Path::new(env!("CARGO_TARGET_TMPDIR")).parent().expect("the tmp folder is in the target dir");
        let mut command = Command::new(env!("CARGO"));
        command
            .args(["build", "--quiet", "-p", "eomgen-codegen", "--bin", "eomgen", "--message-format=json"])
            .arg("--target-dir")
            .arg(target_dir)
            .current_dir(root());
        // The profile is the folder this test's executable is in (`target/<profile>/deps`):
        // `debug` for cargo's dev profile, `suite` for scripts/test.sh's.
        let exe = std::env::current_exe().expect("the test's executable");
        let folder = exe.parent().and_then(Path::parent).and_then(Path::file_name).expect("target/<profile>/deps");
        let profile = match folder.to_str().expect("a UTF-8 profile name") {
            "debug" => "dev",
            other => other,
        };
        command.args(["--profile", profile]);
        let output = command.output().expect("cargo runs");
        assert!(output.status.success(), "building eomgen failed:\n{}", String::from_utf8_lossy(&output.stderr));
        String::from_utf8_lossy(&output.stdout)
            .lines()
            .rev()
            .filter_map(|line| serde_json::from_str::<serde_json::Value>(line).ok())
            .find_map(|message| message["executable"].as_str().map(PathBuf::from))
            .expect("cargo names the eomgen executable")
    })
}

/// Runs `eomgen args…` in `dir`; panics unless it succeeds.
fn eomgen(args: &[&Path], dir: &Path) -> Vec<u8> {
    let output: Output = Command::new(eomgen_binary()).args(args).current_dir(dir).output().expect("eomgen runs");
    assert!(
        output.status.success(),
        "eomgen {args:?} (in {}) failed:\n{}",
        dir.display(),
        String::from_utf8_lossy(&output.stderr)
    );
    output.stdout
}

/// Where two byte strings first differ, for a readable failure.
fn first_difference(a: &[u8], b: &[u8]) -> String {
    let at = a.iter().zip(b).position(|(x, y)| x != y).unwrap_or(a.len().min(b.len()));
    let line = a[..at].iter().filter(|&&c| c == b'\n').count() + 1;
    format!("first difference at byte {at} (line {line}); lengths {} and {}", a.len(), b.len())
}

#[test]
fn two_processes_print_the_checked_in_bytes() {
    for robot in common::bundled_robots() {
        let relative = robot.strip_prefix(root()).expect("robots/ is in the checkout");
        let generate = Path::new("generate");
        let first = eomgen(&[generate, relative], root());
        let second = eomgen(&[generate, relative], root());
        let expected = checked_in(&robot);
        assert!(first == second, "{}: two runs differ: {}", relative.display(), first_difference(&first, &second));
        assert!(
            first == expected,
            "`eomgen generate {}` is not generated/ byte for byte: {}",
            relative.display(),
            first_difference(&first, &expected)
        );
        // The library, in this process, writes the same bytes too: tests/generated_files.rs.
    }
}

/// The bundled robots whose checked-in module is under 150 kB (the planar chains and the
/// spatial ones of up to four joints), for the sweeps that check how the command line writes
/// rather than what: a six- or seven-joint module takes seconds to generate, and
/// [`two_processes_print_the_checked_in_bytes`] has them all.
fn small_robots() -> Vec<PathBuf> {
    let robots: Vec<PathBuf> =
        common::bundled_robots().into_iter().filter(|robot| checked_in(robot).len() < 150_000).collect();
    assert!(robots.len() >= 8, "the small robots are most of robots/: {robots:?}");
    robots
}

#[test]
fn out_dir_generation_writes_the_checked_in_bytes() {
    let out = TempDir::new("out-dir");
    let mut args: Vec<&Path> = vec![Path::new("generate")];
    let robots = small_robots();
    args.extend(robots.iter().map(PathBuf::as_path));
    args.extend([Path::new("--out-dir"), out.path()]);
    eomgen(&args, root());
    let mut expected_names = Vec::new();
    for robot in &robots {
        let name = eomgen_codegen::load(robot).unwrap_or_else(|e| panic!("{e}")).name;
        let written = fs::read(out.path().join(format!("{name}.rs"))).expect("one file per robot");
        assert!(written == checked_in(robot), "{name}.rs: {}", first_difference(&written, &checked_in(robot)));
        expected_names.push(format!("{name}.rs"));
    }
    expected_names.sort();
    assert_eq!(out.listing(), expected_names, "--out-dir leaves exactly one file per robot");
}

#[test]
fn the_bytes_do_not_depend_on_where_the_checkout_lives() {
    let near = TempDir::new("checkout-a");
    let far = TempDir::new("checkout-b");
    for robot in small_robots() {
        let file_name = robot.file_name().expect("a file name");
        let a_dir = near.path().join("robots");
        let b_dir = far.path().join("a much/deeper checkout/with spaces/robots");
        fs::create_dir_all(&a_dir).unwrap();
        fs::create_dir_all(&b_dir).unwrap();
        let (a, b) = (a_dir.join(file_name), b_dir.join(file_name));
        fs::copy(&robot, &a).unwrap();
        fs::copy(&robot, &b).unwrap();
        let generate = Path::new("generate");
        let from_a = eomgen(&[generate, &a], root());
        let from_b = eomgen(&[generate, &b], root());
        // Run from inside the copy, with a path relative to it, too.
        let relative = eomgen(&[generate, Path::new(file_name)], &b_dir);
        let expected = checked_in(&robot);
        for (how, bytes) in [("absolute path A", &from_a), ("absolute path B", &from_b), ("relative path", &relative)] {
            assert!(*bytes == expected, "{file_name:?} by {how}: {}", first_difference(bytes, &expected));
        }
        let text = String::from_utf8_lossy(&from_b);
        let header = text.lines().next().unwrap_or_default();
        assert!(header.contains(&format!("from {}.", file_name.to_string_lossy())), "header: {header}");
        assert!(!text.contains("deeper checkout") && !text.contains(env!("CARGO_TARGET_TMPDIR")));
    }
}

// ---------------------------------------------------------------------------------------------
// Atomic writes.

/// A time well in the past, to see whether a write touched a file.
fn long_ago() -> SystemTime {
    SystemTime::UNIX_EPOCH + Duration::from_secs(1_000_000_000)
}

fn set_mtime(path: &Path, time: SystemTime) {
    fs::File::options().write(true).open(path).and_then(|file| file.set_modified(time)).expect("mtime set");
}

fn mtime(path: &Path) -> SystemTime {
    fs::metadata(path).and_then(|m| m.modified()).expect("mtime readable")
}

#[cfg(unix)]
fn inode(path: &Path) -> u64 {
    std::os::unix::fs::MetadataExt::ino(&fs::metadata(path).expect("metadata"))
}

#[test]
fn write_if_changed_replaces_the_file_by_a_rename_and_leaves_nothing_behind() {
    let dir = TempDir::new("write");
    let path = dir.path().join("arm.rs");
    write_if_changed(&path, "// one\n").expect("first write");
    assert_eq!(fs::read_to_string(&path).unwrap(), "// one\n");
    assert_eq!(dir.listing(), ["arm.rs"], "a temporary file was left behind");
    #[cfg(unix)]
    let before = inode(&path);
    write_if_changed(&path, "// two, longer\n").expect("second write");
    assert_eq!(fs::read_to_string(&path).unwrap(), "// two, longer\n");
    assert_eq!(dir.listing(), ["arm.rs"], "a temporary file was left behind");
    // A new inode: the old file was replaced whole by a rename, never rewritten in place,
    // so a reader (or a crash) sees either the old bytes or the new ones.
    #[cfg(unix)]
    assert_ne!(inode(&path), before, "the file was rewritten in place");
}

#[test]
fn unchanged_output_is_not_rewritten() {
    let dir = TempDir::new("unchanged");
    let path = dir.path().join("arm.rs");
    write_if_changed(&path, "// same\n").expect("first write");
    set_mtime(&path, long_ago());
    #[cfg(unix)]
    let before = inode(&path);
    write_if_changed(&path, "// same\n").expect("second write");
    assert_eq!(mtime(&path), long_ago(), "unchanged bytes were written again (cargo would rebuild)");
    #[cfg(unix)]
    assert_eq!(inode(&path), before);
    write_if_changed(&path, "// different\n").expect("third write");
    assert!(mtime(&path) > long_ago(), "changed bytes did not update the file's time");
    assert_eq!(dir.listing(), ["arm.rs"]);
}

#[test]
fn a_failed_write_leaves_no_temporary_file() {
    let dir = TempDir::new("failed-write");
    // The target is a directory: the temporary file can be written, the rename cannot.
    let path = dir.path().join("arm.rs");
    fs::create_dir(&path).unwrap();
    let error = write_if_changed(&path, "// code\n").expect_err("a file cannot replace a directory");
    assert!(matches!(error, Error::Write { .. }), "{error:?}");
    assert_eq!(dir.listing(), ["arm.rs"], "the temporary file was left behind");
    // The folder does not exist: nothing can be written at all.
    let error = write_if_changed(&dir.path().join("missing/arm.rs"), "// code\n").expect_err("no folder");
    assert!(error.to_string().starts_with("error: cannot write `"), "{error}");
    assert_eq!(dir.listing(), ["arm.rs"]);
}

/// Several threads of one process (a user's tests, or a build script generating in parallel)
/// writing the same file: every write succeeds, and a reader only ever sees one writer's whole
/// bytes, never a mix or a truncated file.
#[test]
fn concurrent_writes_of_one_file_are_each_atomic() {
    let dir = TempDir::new("concurrent");
    let path = dir.path().join("arm.rs");
    // Large enough that writing one takes a while; each thread's bytes are recognisable.
    let contents: Vec<String> = (0..4).map(|t| format!("// writer {t}\n").repeat(20_000)).collect();
    write_if_changed(&path, &contents[0]).expect("first write");
    let stop = std::sync::atomic::AtomicBool::new(false);
    let (errors, torn) = std::thread::scope(|scope| {
        let writers: Vec<_> = (0..4)
            .map(|t| {
                let (path, contents) = (&path, &contents);
                scope.spawn(move || {
                    (0..50)
                        .filter_map(|i| write_if_changed(path, &contents[(t + i) % 4]).err())
                        .map(|error| error.to_string())
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        let reader = scope.spawn(|| {
            let mut torn = 0;
            while !stop.load(Ordering::Relaxed) {
                let seen = fs::read_to_string(&path).unwrap_or_default();
                torn += usize::from(!contents.contains(&seen));
            }
            torn
        });
        let errors: Vec<String> = writers.into_iter().flat_map(|writer| writer.join().unwrap()).collect();
        stop.store(true, Ordering::Relaxed);
        (errors, reader.join().unwrap())
    });
    let leftovers: Vec<String> = dir.listing().into_iter().filter(|name| name != "arm.rs").collect();
    assert!(
        errors.is_empty() && torn == 0 && leftovers.is_empty(),
        "{} of 200 concurrent writes failed (first: {:?}), a reader saw {torn} torn files, left behind: {leftovers:?}",
        errors.len(),
        errors.first()
    );
}

#[test]
fn a_bad_description_leaves_the_earlier_good_output_untouched() {
    let out = TempDir::new("keep-good");
    let sources = TempDir::new("keep-good-src");
    let good = root().join("robots/paper_2dof.toml");
    let written = Config::new().robot(&good).out_dir(out.path()).rerun_if_changed(false).generate().expect("good");
    let file = out.path().join("paper_2dof.rs");
    assert_eq!(written, std::slice::from_ref(&file));
    let bytes = fs::read(&file).unwrap();
    set_mtime(&file, long_ago());

    // The same robot (same `name`, so the same output file) with one number broken.
    let text = fs::read_to_string(&good).unwrap();
    let broken = text.replacen("a = 0.13", "a = nan", 1);
    assert_ne!(broken, text, "robots/paper_2dof.toml no longer has `a = 0.13`; update this test");
    let bad = sources.path().join("paper_2dof.toml");
    fs::write(&bad, broken).unwrap();
    let error = Config::new().robot(&bad).out_dir(out.path()).rerun_if_changed(false).generate().expect_err("bad");
    assert!(error.to_string().contains("must be finite"), "{error}");

    assert!(fs::read(&file).unwrap() == bytes, "the good output was changed");
    assert_eq!(mtime(&file), long_ago(), "the good output was rewritten");
    assert_eq!(out.listing(), ["paper_2dof.rs"], "something else was written");
}

// ---------------------------------------------------------------------------------------------
// Generated code on hostile joint values.

/// A generated function with uniform arguments: `(q, q̇, q̈ or τ)`, outputs flattened.
type Function = Box<dyn Fn(&[f64], &[f64], &[f64]) -> Vec<f64>>;

/// Every function of bundled robot module `$robot`, as `(DOF, [(name, Function)])`, in
/// catalogue order.
macro_rules! functions_of {
    ($robot:ident) => {{
        const N: usize = eomgen::robots::$robot::DOF;
        let call = call_generated!($robot);
        let v = |x: &[f64]| -> [f64; N] { std::array::from_fn(|i| x[i]) };
        let functions = Generated::ALL.map(|entry| {
            let function: Function = Box::new(move |q, qd, third| {
                let mut out = Vec::new();
                call(entry, &v(q), &v(qd), &v(third), &mut out);
                out
            });
            (entry.name(), function)
        });
        (N, functions)
    }};
}

const HOSTILE: [f64; 3] = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY];

/// A random finite state `[q, q̇, q̈ or τ]`.
fn finite_state(rng: &mut SmallRng, dof: usize) -> [Vec<f64>; 3] {
    [(); 3].map(|()| (0..dof).map(|_| rng.gen_range(-3.0..3.0)).collect())
}

fn call(function: &Function, state: &[Vec<f64>; 3]) -> Vec<f64> {
    function(&state[0], &state[1], &state[2])
}

/// Checks one robot; returns how many outputs were checked.
///
/// 1. Every argument hostile at once (all NaN, all +∞, all −∞): each output is non-finite, a
///    constant of the robot (the same at several random finite states, like the Jacobian's ω
///    row or a constant mass-matrix entry), or, at ±∞, zero: the limit of a quotient by an
///    infinite term (`M⁻¹` of an arm whose prismatic joint reaches infinitely far, in
///    `forward_dynamics_derivatives`), or, at ±∞, the value at ±1e300: a finite limit (a
///    regressor's Coulomb column, `sign(q̇)`). No hostile value may come out as a plausible number.
/// 2. One entry NaN, the rest a random finite state: each output is NaN, or does not depend on
///    that entry (the same for finite values of either sign there). NaN has no sign and no
///    order, so any output that depends on it must be NaN; for ±∞ a finite limit is legitimate
///    (Coulomb friction's `sign(+∞) = 1`), so (1) is all that is asked of them.
fn check_hostile(robot: &str, dof: usize, functions: &[(&str, Function)]) -> usize {
    let mut rng = SmallRng::seed_from_u64(0x5eed_0007);
    let mut checked = 0;
    for (name, function) in functions {
        let finite: Vec<Vec<f64>> = (0..4).map(|_| call(function, &finite_state(&mut rng, dof))).collect();
        for hostile in HOSTILE {
            let out = call(function, &[vec![hostile; dof], vec![hostile; dof], vec![hostile; dof]]);
            // The value at the largest numbers short of ∞, where an output has a finite limit
            // (a regressor's Coulomb column, `sign(q̇)`).
            let far = hostile
                .is_infinite()
                .then(|| call(function, &std::array::from_fn(|_| vec![hostile.signum() * 1e300; dof])));
            for (j, value) in out.iter().enumerate() {
                let constant = finite.iter().all(|f| f[j] == *value);
                let vanishing = hostile.is_infinite() && *value == 0.0;
                let limit = far.as_ref().is_some_and(|far| far[j] == *value);
                assert!(
                    !value.is_finite() || constant || vanishing || limit,
                    "{robot}::{name} with every argument {hostile}: output {j} is {value}, which is neither \
                     non-finite nor a constant (at finite states: {:?})",
                    finite.iter().map(|f| f[j]).collect::<Vec<_>>()
                );
                checked += 1;
            }
        }
        for argument in 0..3 {
            for entry in 0..dof {
                let base = finite_state(&mut rng, dof);
                let with = |value: f64| {
                    let mut state = base.clone();
                    state[argument][entry] = value;
                    call(function, &state)
                };
                let nan = with(f64::NAN);
                let others: Vec<Vec<f64>> = [-2.5, -0.3, 0.0, 0.4, 2.9].map(with).to_vec();
                for (j, value) in nan.iter().enumerate() {
                    let independent = others.iter().all(|o| o[j] == *value);
                    assert!(
                        value.is_nan() || independent,
                        "{robot}::{name} with argument {argument} entry {entry} NaN (state {base:?}): output {j} \
                         is {value}, but it depends on that entry: {:?}",
                        others.iter().map(|o| o[j]).collect::<Vec<_>>()
                    );
                    checked += 1;
                }
            }
        }
    }
    checked
}

macro_rules! hostile_test {
    ($robot:ident, $test:ident) => {
        #[test]
        fn $test() {
            let (dof, functions) = functions_of!($robot);
            let checked = check_hostile(stringify!($robot), dof, &functions);
            println!("{}: {checked} outputs on NaN/±inf inputs, every one NaN, inf or constant", stringify!($robot));
        }
    };
}

hostile_test!(lab_2dof, hostile_joint_values_give_nan_lab_2dof);
hostile_test!(paper_2dof, hostile_joint_values_give_nan_paper_2dof);
hostile_test!(planar_3r, hostile_joint_values_give_nan_planar_3r);
hostile_test!(polar_rp, hostile_joint_values_give_nan_polar_rp);
hostile_test!(gantry_prr, hostile_joint_values_give_nan_gantry_prr);
hostile_test!(cart_pole, hostile_joint_values_give_nan_cart_pole);
hostile_test!(chain_6r, hostile_joint_values_give_nan_chain_6r);
hostile_test!(paper_3dof_planar, hostile_joint_values_give_nan_paper_3dof_planar);
hostile_test!(paper_3dof_spatial, hostile_joint_values_give_nan_paper_3dof_spatial);
hostile_test!(scara, hostile_joint_values_give_nan_scara);
hostile_test!(scara_screw, hostile_joint_values_give_nan_scara_screw);
hostile_test!(panda, hostile_joint_values_give_nan_panda);
hostile_test!(panda_urdf, hostile_joint_values_give_nan_panda_urdf);
hostile_test!(ur5, hostile_joint_values_give_nan_ur5);
hostile_test!(acrobot, hostile_joint_values_give_nan_acrobot);
hostile_test!(pusher, hostile_joint_values_give_nan_pusher);
hostile_test!(puma560, hostile_joint_values_give_nan_puma560);
hostile_test!(puma560_modified, hostile_joint_values_give_nan_puma560_modified);
hostile_test!(stanford, hostile_joint_values_give_nan_stanford);

// ---------------------------------------------------------------------------------------------
// Any input through parse → derive → emit → syn: the proptest twin of `fuzz/`.

/// The fuzz target's bound: longer chains are accepted by the library (up to its own joint
/// limit) but take seconds to derive, so random inputs past it are only parsed.
const MAX_FUZZ_DOF: usize = 8;

/// The longest one input may take, parse to `syn`, in a debug build.
const CASE_TIME_LIMIT: Duration = Duration::from_secs(20);

/// What one input did.
#[derive(Debug, PartialEq, Eq)]
enum Outcome {
    Rejected,
    /// Accepted with more joints than [`MAX_FUZZ_DOF`]; not derived.
    TooLongToDerive,
    Generated,
}

/// Parses `text`; if accepted, generates it and parses the result with `syn`. Panics (with the
/// input) if the generated code is not Rust or the input took too long; any panic of the library
/// fails the test too, and proptest then shrinks the input.
fn parse_derive_emit(text: &str, scalar: Scalar) -> Outcome {
    let start = Instant::now();
    let outcome = match eomgen_codegen::parse(text, Path::new("fuzz.toml")) {
        Err(error) => {
            let message = error.to_string();
            assert!(message.starts_with("error: "), "an error does not render as one: {message}\ninput:\n{text}");
            Outcome::Rejected
        }
        Ok(chain) if chain.dof() > MAX_FUZZ_DOF => Outcome::TooLongToDerive,
        Ok(chain) => {
            let code = eomgen_codegen::generate(&chain, Path::new("fuzz.toml"), scalar, eomgen_codegen::Selection::ALL);
            if let Err(error) = syn::parse_file(&code) {
                panic!("generated code does not parse: {error}\ninput:\n{text}\ncode:\n{code}");
            }
            Outcome::Generated
        }
    };
    let elapsed = start.elapsed();
    assert!(elapsed < CASE_TIME_LIMIT, "one input took {elapsed:?}:\n{text}");
    outcome
}

/// A number as a description would write it: mostly plausible, sometimes hostile.
fn number() -> impl Strategy<Value = String> {
    prop_oneof![
        6 => (-1.0f64..1.0).prop_map(|v| format!("{v:?}")),
        2 => prop::sample::select(vec!["0", "0.0", "-0.0", "1", "90", "-90", "180", "0.5", "1.5707963267948966"])
            .prop_map(String::from),
        1 => prop::sample::select(vec![
            "nan", "-nan", "inf", "-inf", "+inf", "1e308", "-1e308", "1e6", "1000000.0000001", "1e9", "1e12", "1e-320",
            "5e-324", "0x10", "1_000", "1e", ".5", "00", "9223372036854775807", "-9223372036854775808",
            "99999999999999999999", "\"0.5\"", "true", "[]", "{}", "1979-05-27", "07:32:00",
        ])
        .prop_map(String::from),
    ]
}

/// An array of numbers, usually of length `usual`.
fn numbers(usual: usize) -> impl Strategy<Value = String> {
    prop_oneof![
        6 => prop::collection::vec(number(), usual..=usual),
        1 => prop::collection::vec(number(), 0..8),
    ]
    .prop_map(|values| format!("[{}]", values.join(", ")))
}

/// A body: usually valid (a rod, a disc, a point mass), sometimes random.
fn link() -> impl Strategy<Value = String> {
    let valid = || {
        prop::sample::select(vec![
            "mass = 1.0\ncom = [-0.1, 0.0, 0.0]\ninertia = [0.0, 0.01, 0.01, 0.0, 0.0, 0.0]",
            "mass = 0.5\ncom = [0.05, 0.01, 0.0]\ninertia = [0.001, 0.002, 0.003, 0.0, 0.0, 0.0]",
            "mass = 2.0\ncom = [0.0, 0.0, 0.0]\ninertia = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]",
            "mass = 0.0\ncom = [0.0, 0.0, 0.0]\ninertia = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]",
        ])
    };
    prop_oneof![
        4 => valid().prop_map(|body| format!("[joints.link]\n{body}")),
        1 => valid().prop_map(|body| format!("link = {{ {} }}", body.replace('\n', ", "))),
        2 => (number(), numbers(3), numbers(6))
            .prop_map(|(mass, com, inertia)| format!("[joints.link]\nmass = {mass}\ncom = {com}\ninertia = {inertia}")),
        1 => (number(), numbers(3)).prop_map(|(mass, com)| format!("link.mass = {mass}\nlink.com = {com}")),
    ]
}

/// One line (or table) inside a `[[joints]]` row, valid or not.
fn joint_line() -> impl Strategy<Value = String> {
    prop_oneof![
        3 => (prop::sample::select(vec!["a", "d", "theta"]), number()).prop_map(|(key, v)| format!("{key} = {v}")),
        2 => prop::sample::select(vec!["0", "90", "-90", "180", "1.5707963267948966", "45"])
            .prop_map(|alpha| format!("alpha = {alpha}")),
        1 => (prop::sample::select(vec!["aplha", "mass", "lenght", "Type", "joints", ""]), number())
            .prop_map(|(key, v)| format!("{key} = {v}")),
        1 => numbers(2).prop_map(|limits| format!("limits = {limits}")),
        1 => (number(), number()).prop_map(|(v, c)| format!("friction = {{ viscous = {v}, coulomb = {c} }}")),
        1 => number().prop_map(|armature| format!("armature = {armature}")),
        2 => link(),
        1 => prop::sample::select(vec![
            "[[joints]]", "[joints]", "[joints.link.more]", "[[joints.link]]", "= 1", "a =", "a = 1 2", "\"a", "'",
            "type = [\"revolute\"]", "friction = 1", "link = 1", "# comment", "\u{feff}", "\t\t", "a = \"\u{0}\"",
            "a\u{301} = 1", "\u{10FFFF} = 1", "link = { mass = 1, com = [0, 0, 0], inertia = [0, 0, 0, 0, 0, 0], x = 1 }",
        ])
        .prop_map(String::from),
    ]
}

/// A `[[joints]]` row: usually a type and a few lines.
fn row() -> impl Strategy<Value = String> {
    let kind = prop_oneof![
        6 => Just("type = \"revolute\""),
        2 => Just("type = \"prismatic\""),
        2 => Just("type = \"fixed\""),
        1 => prop::sample::select(vec!["type = \"revolut\"", "type = 1", "", "type = \"REVOLUTE\""]),
    ];
    (kind, prop::collection::vec(joint_line(), 0..6)).prop_map(|(kind, lines)| {
        let mut text = format!("[[joints]]\n{kind}\n");
        // Body tables end a row's own keys, so they go last.
        let (tables, keys): (Vec<_>, Vec<_>) = lines.into_iter().partition(|line| line.starts_with("[joints.link]"));
        for line in keys.into_iter().chain(tables) {
            text.push_str(&line);
            text.push('\n');
        }
        text
    })
}

/// A whole description assembled from valid and invalid fragments, keys repeated, garbage
/// lines: mostly rejected, by TOML or by validation.
fn noisy_description() -> impl Strategy<Value = String> {
    let name = prop_oneof![
        8 => Just("name = \"fuzz\"".to_owned()),
        1 => prop::sample::select(vec!["Arm", "fn", "std", "1arm", "", "arm-2", "a b", "ärm", "_"])
            .prop_map(|name| format!("name = {name:?}")),
        1 => Just(String::new()),
    ];
    let convention = prop_oneof![
        4 => Just("convention = \"standard\""),
        4 => Just("convention = \"modified\""),
        1 => prop::sample::select(vec!["", "convention = \"craig\"", "convention = 1"]),
    ];
    let extra = prop::collection::vec(
        prop_oneof![
            numbers(3).prop_map(|g| format!("gravity = {g}")),
            prop::sample::select(vec![
                "angles = \"degrees\"",
                "angles = \"radians\"",
                "angles = \"grads\"",
                "joints = 1"
            ])
            .prop_map(String::from),
            number().prop_map(|v| format!("gravit = {v}")),
        ],
        0..3,
    );
    (name, convention, extra, prop::collection::vec(row(), 0..10)).prop_map(|(name, convention, extra, rows)| {
        format!("{name}\n{convention}\n{}\n\n{}", extra.join("\n"), rows.join("\n"))
    })
}

/// A plausible number: what a careful user writes.
fn plausible() -> impl Strategy<Value = String> {
    prop_oneof![
        3 => (-1.0f64..1.0).prop_map(|v| format!("{v:?}")),
        1 => prop::sample::select(vec!["0", "0.5", "1", "-0.25", "0.0"]).prop_map(String::from),
    ]
}

/// A well-formed row: each key once, in order, plausible values; the chain it is in may still
/// be invalid (not planar, a joint that moves nothing, limits reversed).
fn clean_row() -> impl Strategy<Value = String> {
    let kind = prop::sample::select(vec!["revolute", "revolute", "revolute", "prismatic", "fixed"]);
    let angle = prop_oneof![
        4 => Just("0"),
        3 => prop::sample::select(vec!["90", "-90", "180", "1.5707963267948966", "-1.5707963267948966", "30"]),
    ];
    let dh = (
        prop::option::of(plausible()),
        prop::option::of(angle),
        prop::option::of(plausible()),
        prop::option::of(plausible()),
    );
    let joint = (
        prop::option::weighted(0.2, (-2.0f64..0.0, 0.0f64..2.0)),
        prop::option::weighted(0.3, (0.0f64..1.0, 0.0f64..1.0)),
        prop::option::weighted(0.3, 0.0f64..0.5),
    );
    let body = prop::option::weighted(
        0.8,
        (
            0.0f64..3.0,
            [-0.5f64..0.5, -0.5f64..0.5, -0.5f64..0.5],
            [0.0f64..0.1, 0.0f64..0.1, 0.0f64..0.1],
            prop::bool::weighted(0.2),
        ),
    );
    (kind, dh, joint, body).prop_map(|(kind, (a, alpha, d, theta), (limits, friction, armature), body)| {
        let mut text = format!("[[joints]]\ntype = \"{kind}\"\n");
        for (key, value) in [("a", a), ("alpha", alpha.map(String::from)), ("d", d), ("theta", theta)] {
            if let Some(value) = value {
                text.push_str(&format!("{key} = {value}\n"));
            }
        }
        // A fixed row has no joint variable to limit, rub or drive.
        if kind != "fixed" {
            if let Some((lower, upper)) = limits {
                text.push_str(&format!("limits = [{lower:?}, {upper:?}]\n"));
            }
            if let Some((viscous, coulomb)) = friction {
                text.push_str(&format!("friction = {{ viscous = {viscous:?}, coulomb = {coulomb:?} }}\n"));
            }
            if let Some(armature) = armature {
                text.push_str(&format!("armature = {armature:?}\n"));
            }
        }
        if let Some((mass, [x, y, z], [sx, sy, sz], off_diagonal)) = body {
            // Principal moments from second moments obey the triangle inequality.
            let [ixx, iyy, izz] = [sy + sz, sx + sz, sx + sy].map(|moment| mass * moment);
            let ixy = if off_diagonal { 0.1 * ixx.min(iyy) } else { 0.0 };
            text.push_str(&format!(
                "\n[joints.link]\nmass = {mass:?}\ncom = [{x:?}, {y:?}, {z:?}]\n\
                 inertia = [{ixx:?}, {iyy:?}, {izz:?}, {ixy:?}, 0.0, 0.0]\n"
            ));
        }
        text
    })
}

/// A well-formed description of 1–9 rows.
fn clean_description() -> impl Strategy<Value = String> {
    let header = (
        prop::sample::select(vec!["standard", "modified"]),
        prop::option::weighted(0.3, [plausible(), plausible(), plausible()]),
        prop::option::weighted(0.3, prop::sample::select(vec!["degrees", "radians"])),
    );
    (header, prop::collection::vec(clean_row(), 1..10)).prop_map(|((convention, gravity, angles), rows)| {
        let mut text = format!("name = \"fuzz\"\nconvention = \"{convention}\"\n");
        if let Some([x, y, z]) = gravity {
            text.push_str(&format!("gravity = [{x}, {y}, {z}]\n"));
        }
        if let Some(angles) = angles {
            text.push_str(&format!("angles = \"{angles}\"\n"));
        }
        format!("{text}\n{}", rows.join("\n"))
    })
}

/// A bundled robot with a few random edits: a byte range deleted, a fragment inserted, a byte
/// replaced.
fn mutated_robot() -> impl Strategy<Value = String> {
    let texts: Vec<String> =
        common::bundled_robots().iter().map(|robot| fs::read_to_string(robot).expect("readable")).collect();
    let edit = (any::<prop::sample::Index>(), 0usize..3, 0usize..24, joint_line(), any::<u8>());
    (prop::sample::select(texts), prop::collection::vec(edit, 1..4)).prop_map(|(text, edits)| {
        let mut bytes = text.into_bytes();
        for (at, kind, length, fragment, byte) in edits {
            let at = at.index(bytes.len() + 1);
            match kind {
                0 => drop(bytes.drain(at..(at + length).min(bytes.len()))),
                1 => drop(bytes.splice(at..at, format!("\n{fragment}\n").into_bytes())),
                _ if at < bytes.len() => bytes[at] = byte,
                _ => bytes.push(byte),
            }
        }
        String::from_utf8_lossy(&bytes).into_owned()
    })
}

/// A random valid chain (the property tests' generator) as a description, sometimes with one
/// line dropped or repeated.
fn random_chain_text() -> impl Strategy<Value = String> {
    (any::<u64>(), prop::option::weighted(0.3, (any::<prop::sample::Index>(), any::<bool>()))).prop_map(
        |(seed, edit)| {
            let text = common::to_toml(&common::random_chain(&mut SmallRng::seed_from_u64(seed)));
            let Some((line, repeat)) = edit else { return text };
            let mut lines: Vec<&str> = text.lines().collect();
            let at = line.index(lines.len());
            if repeat {
                lines.insert(at, lines[at]);
            } else {
                lines.remove(at);
            }
            lines.join("\n")
        },
    )
}

/// Random bytes, read as text the way the fuzz target does (lossily).
fn random_text() -> impl Strategy<Value = String> {
    prop::collection::vec(any::<u8>(), 0..400).prop_map(|bytes| String::from_utf8_lossy(&bytes).into_owned())
}

#[test]
fn any_input_is_rejected_with_an_error_or_generates_code_that_parses() {
    let cases = 600;
    let config = ProptestConfig {
        cases,
        failure_persistence: None,
        // Reproducible in CI; set PROPTEST_RNG_SEED to explore other inputs.
        rng_seed: RngSeed::Fixed(std::env::var("PROPTEST_RNG_SEED").ok().and_then(|s| s.parse().ok()).unwrap_or(7)),
        ..ProptestConfig::default()
    };
    let input = prop_oneof![
        3 => clean_description(),
        2 => noisy_description(),
        2 => mutated_robot(),
        2 => random_chain_text(),
        1 => random_text(),
    ];
    let counts = std::cell::RefCell::new([0usize; 3]);
    let slowest = std::cell::Cell::new(Duration::ZERO);
    let start = Instant::now();
    TestRunner::new(config)
        .run(&(input, any::<bool>()), |(text, f32)| {
            let case = Instant::now();
            let outcome = parse_derive_emit(&text, if f32 { Scalar::F32 } else { Scalar::F64 });
            slowest.set(slowest.get().max(case.elapsed()));
            counts.borrow_mut()[outcome as usize] += 1;
            Ok(())
        })
        .unwrap_or_else(|failure| panic!("{failure}"));
    let [rejected, too_long, generated] = *counts.borrow();
    println!(
        "{cases} random descriptions in {:.1?}: {rejected} rejected, {generated} generated and parsed by syn, \
         {too_long} accepted with more than {MAX_FUZZ_DOF} joints (not derived); slowest {:.1?}",
        start.elapsed(),
        slowest.get()
    );
    // The generator must reach every stage, or the test checks nothing.
    assert!(generated >= cases as usize / 10, "only {generated} of {cases} inputs were accepted");
    assert!(rejected >= cases as usize / 10, "only {rejected} of {cases} inputs were rejected");
}

/// Inputs a random generator rarely makes: each ends quickly, without a stack overflow or a
/// panic, in an error (or, for the valid one behind a byte-order mark, in code).
#[test]
fn pathological_inputs_end_quickly() {
    let row = "[[joints]]\ntype = \"revolute\"\na = 0.1\nlink = { mass = 1.0, com = [0.0, 0.0, 0.0], inertia = [0.0, 0.0, \
               0.0, 0.0, 0.0, 0.0] }\n";
    let deep =
        |open: &str, close: &str| format!("name = \"x\"\ngravity = {}{}\n", open.repeat(50_000), close.repeat(50_000));
    let cases: Vec<(&str, String)> = vec![
        ("nested arrays", deep("[", "]")),
        ("nested inline tables", format!("name = \"x\"\nlink = {}1{}\n", "{ a = ".repeat(50_000), " }".repeat(50_000))),
        ("unclosed arrays", format!("name = \"x\"\ngravity = {}\n", "[".repeat(100_000))),
        ("10 000 rows", format!("name = \"long\"\nconvention = \"standard\"\n{}", row.repeat(10_000))),
        // An unknown key this long takes seconds in a debug build (the "did you mean" search).
        ("a 256 KB key", format!("name = \"x\"\nconvention = \"standard\"\n{} = 1\n", "a".repeat(1 << 18))),
        ("a 1 MB name", format!("name = \"{}\"\nconvention = \"standard\"\n{row}", "a".repeat(1 << 20))),
        (
            "a 1 MB number",
            format!("name = \"x\"\nconvention = \"standard\"\n[[joints]]\na = 0.{}\n", "1".repeat(1 << 20)),
        ),
        ("many keys", (0..50_000).map(|i| format!("k{i} = {i}\n")).collect()),
        ("only comments", "# a\n".repeat(100_000)),
        ("NUL bytes", "name = \"x\"\0\0\0\n".to_owned()),
        ("a byte-order mark", format!("\u{feff}name = \"x\"\nconvention = \"standard\"\n{row}")),
    ];
    for (what, text) in cases {
        let start = Instant::now();
        let outcome = parse_derive_emit(&text, Scalar::F64);
        let elapsed = start.elapsed();
        println!("{what}: {outcome:?} in {elapsed:.1?}");
        assert!(elapsed < Duration::from_secs(10), "{what} took {elapsed:?}");
        let expected = if what == "a byte-order mark" { Outcome::Generated } else { Outcome::Rejected };
        assert_eq!(outcome, expected, "{what}");
    }
}

/// Random chains of the kind the property tests use, emitted as text and read back: accepted,
/// and generated code that parses, for both scalars.
#[test]
fn random_valid_descriptions_round_trip_to_code_that_parses() {
    let mut rng = SmallRng::seed_from_u64(0x5eed_0008);
    for _ in 0..12 {
        let chain = common::random_chain(&mut rng);
        let text = common::to_toml(&chain);
        let scalar = if rng.gen_bool(0.5) { Scalar::F32 } else { Scalar::F64 };
        let outcome = parse_derive_emit(&text, scalar);
        assert!(
            outcome == Outcome::Generated,
            "a valid chain was {outcome:?}:\n{text}\n{:?}",
            eomgen_codegen::parse(&text, Path::new("fuzz.toml"))
        );
    }
}
