//! The `build.rs` API on bad input: every description in `tests/bad/` fails `Config::generate`
//! (and `eomgen check`) with exactly the error in its `.expected` file and writes nothing; a
//! directory, an unreadable file and two descriptions of one module name fail too; and, end to
//! end, a crate whose build script calls `generate_or_exit` on a bad description fails to build
//! with the error rendered against the file (line, caret, help), not a panic with a backtrace.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

use eomgen_codegen::{Config, Error};

fn workspace() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("codegen sits in the workspace")
}

fn bad_dir() -> PathBuf {
    workspace().join("tests/bad")
}

/// A fresh folder under the target's temporary directory, removed on drop.
struct TempDir(PathBuf);

impl TempDir {
    fn new(name: &str) -> TempDir {
        let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("build-api-{name}-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).expect("temporary folder");
        TempDir(dir)
    }

    fn path(&self) -> &Path {
        &self.0
    }

    fn is_empty(&self) -> bool {
        fs::read_dir(&self.0).expect("temporary folder readable").next().is_none()
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = fs::remove_dir_all(&self.0);
    }
}

/// What a build script's `Config` does with `robot`, writing into `out_dir`.
fn generate(robot: &Path, out_dir: &Path) -> Result<Vec<PathBuf>, Error> {
    Config::new().robot(robot).out_dir(out_dir).rerun_if_changed(false).generate()
}

/// The names of the cases: every `tests/bad/*.toml`, sorted.
fn cases() -> Vec<String> {
    let mut names: Vec<String> = fs::read_dir(bad_dir())
        .expect("tests/bad exists")
        .map(|entry| entry.expect("readable entry").path())
        .filter(|path| path.extension().is_some_and(|e| e == "toml"))
        .map(|path| path.file_stem().expect("a file name").to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[test]
fn every_bad_description_fails_the_build_api_with_its_expected_error() {
    let out = TempDir::new("bad");
    let prefix = format!("{}/", workspace().display());
    let cases = cases();
    let mut failures = Vec::new();
    for name in &cases {
        let expected_path = bad_dir().join(format!("{name}.expected"));
        let expected = fs::read_to_string(&expected_path)
            .unwrap_or_else(|e| panic!("cannot read {}: {e}", expected_path.display()));
        let expected = expected.strip_suffix('\n').unwrap_or(&expected);
        match generate(&bad_dir().join(format!("{name}.toml")), out.path()) {
            Ok(files) => failures.push(format!("{name}: accepted, wrote {files:?}")),
            Err(error) => {
                let actual = error.to_string().replace(&prefix, "");
                if actual != expected {
                    failures.push(format!("{name}:\n--- expected\n{expected}\n--- actual\n{actual}\n"));
                }
            }
        }
    }
    assert!(failures.is_empty(), "{} of {} cases differ:\n{}", failures.len(), cases.len(), failures.join("\n"));
    assert!(out.is_empty(), "a failed generation wrote into the output folder");
    println!("{} bad descriptions rejected by Config::generate with their expected errors", cases.len());
}

/// The command line, run in the workspace root as a user would, prints the same errors:
/// `eomgen check tests/bad/x.toml` exits 1 with exactly `x.expected` on stderr and nothing on
/// stdout. (`bad_descriptions.rs` runs a few of the cases so; this runs them all.)
#[test]
fn every_bad_description_fails_the_command_line_with_its_expected_error() {
    let cases = cases();
    let mut failures = Vec::new();
    for name in &cases {
        let output = Command::new(env!("CARGO_BIN_EXE_eomgen"))
            .args(["check", &format!("tests/bad/{name}.toml")])
            .current_dir(workspace())
            .output()
            .expect("eomgen runs");
        let expected = fs::read_to_string(bad_dir().join(format!("{name}.expected"))).expect("expected error");
        if output.status.code() != Some(1) || !output.stdout.is_empty() || stderr_of(&output) != expected {
            failures.push(format!("{name}: {output:?}\n--- expected\n{expected}"));
        }
    }
    assert!(failures.is_empty(), "{} of {} cases differ:\n{}", failures.len(), cases.len(), failures.join("\n"));
}

#[test]
fn a_directory_fails_the_build_api() {
    let temp = TempDir::new("directory");
    let dir = temp.path().join("arm.toml");
    fs::create_dir(&dir).unwrap();
    let out = temp.path().join("out");
    let error = generate(&dir, &out).expect_err("a directory is not a description");
    let expected = format!(
        "error: `{0}` is a directory\n --> {0}\n  = help: give the path of a robot description file, e.g. \
         robots/arm.toml",
        dir.display()
    );
    assert_eq!(error.to_string(), expected);
}

/// The rendered error of a file that cannot be read for `reason`.
fn cannot_read(path: &Path, reason: &str) -> String {
    format!("error: cannot read `{0}`: {reason}\n --> {0}", path.display())
}

#[test]
fn an_unreadable_file_fails_the_build_api() {
    let temp = TempDir::new("unreadable");
    let out = temp.path().join("out");
    let robot = temp.path().join("arm.toml");
    fs::copy(workspace().join("robots/paper_2dof.toml"), &robot).unwrap();

    // A path that no one can read, root included: one that goes through a regular file.
    let through_a_file = robot.join("arm.toml");
    let error = generate(&through_a_file, &out).expect_err("a path through a file cannot be read");
    assert!(matches!(error, Error::Io { .. }), "{error:?}");
    assert_eq!(error.to_string(), cannot_read(&through_a_file, "Not a directory"));

    // A file without read permission; root reads it anyway, so there the case cannot be made.
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        fs::set_permissions(&robot, fs::Permissions::from_mode(0o000)).unwrap();
        if fs::read(&robot).is_ok() {
            println!(
                "note: chmod 000 does not stop this user (root?) from reading a file, so the permission case is \
                 not tested here; the path through a regular file above is the unreadable case"
            );
        } else {
            let error = generate(&robot, &out).expect_err("an unreadable file");
            assert_eq!(error.to_string(), cannot_read(&robot, "Permission denied"));
        }
        fs::set_permissions(&robot, fs::Permissions::from_mode(0o644)).unwrap();
    }
    assert!(!out.exists() || fs::read_dir(&out).unwrap().next().is_none(), "something was written");
}

fn stderr_of(output: &std::process::Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

/// The README's build script, on a bad description, in a temporary crate: `cargo build` fails
/// and shows the rendered error, with no panic and no backtrace.
#[test]
fn a_build_script_on_a_bad_description_prints_the_error_without_a_panic() {
    let case = "misspelt_field";
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("build_api_user");
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(dir.join("src")).expect("temporary crate folder");
    fs::copy(bad_dir().join(format!("{case}.toml")), dir.join("robot.toml")).expect("description copied");
    fs::copy(workspace().join("Cargo.lock"), dir.join("Cargo.lock")).expect("lock file copied");
    fs::write(
        dir.join("Cargo.toml"),
        format!(
            "[package]\nname = \"bad_user\"\nversion = \"0.0.0\"\nedition = \"2024\"\n\n\
             [build-dependencies]\neomgen-codegen = {{ path = {:?}, default-features = false }}\n\n[workspace]\n",
            env!("CARGO_MANIFEST_DIR")
        ),
    )
    .expect("manifest written");
    fs::write(
        dir.join("build.rs"),
        "fn main() {\n    eomgen_codegen::Config::new().robot(\"robot.toml\").generate_or_exit();\n}\n",
    )
    .expect("build script written");
    fs::write(dir.join("src/lib.rs"), "").expect("library written");

    // tests/build_script.rs builds a user crate with the same build dependency and lock file:
    // sharing its target folder means one of the two compiles eomgen-codegen, not both.
    let target = Path::new(env!("CARGO_TARGET_TMPDIR")).join("build_script_user/target");
    let output = Command::new(env!("CARGO"))
        .args(["build", "--quiet"])
        .current_dir(&dir)
        .env("CARGO_TARGET_DIR", &target)
        // As the root's tests build it there (tests/common/mod.rs, `users_cargo`), or it is compiled again.
        .env("CARGO_PROFILE_DEV_BUILD_OVERRIDE_DEBUG", "false")
        // A user with backtraces on must still see the message, not a trace.
        .env("RUST_BACKTRACE", "1")
        .output()
        .expect("cargo runs");
    let stderr = stderr_of(&output);
    assert!(!output.status.success(), "the build succeeded on a bad description:\n{stderr}");
    assert!(
        !stderr.contains("panicked") && !stderr.contains("stack backtrace"),
        "the build script panicked:\n{stderr}"
    );
    assert!(stderr.contains("exit status: 1"), "the build script did not exit with status 1:\n{stderr}");
    // Cargo shows a failed build script's stderr indented; each line of the error must be there
    // as rendered, the file named as the build script named it.
    let expected = fs::read_to_string(bad_dir().join(format!("{case}.expected"))).expect("expected error");
    let expected = expected.replace(&format!("tests/bad/{case}.toml"), "robot.toml");
    for line in expected.lines() {
        assert!(stderr.lines().any(|l| l.strip_prefix("  ") == Some(line)), "missing line {line:?} in:\n{stderr}");
    }
    assert!(stderr.contains("  --> robot.toml:11:1") && stderr.contains("^^^^^ unknown field"), "{stderr}");
    // The rerun line came before the failure, so fixing the file re-runs the build script.
    assert!(stderr.contains("cargo:rerun-if-changed=robot.toml"), "{stderr}");
}

/// Two descriptions with the same `name` would both become `<name>.rs` (and `pub mod <name>`):
/// the second would silently replace the first. Both the build API and the command line must
/// refuse, name the module and both files, and write nothing.
#[test]
fn two_descriptions_with_the_same_name_are_an_error() {
    let temp = TempDir::new("same-name");
    let first = workspace().join("robots/paper_2dof.toml");
    let second = temp.path().join("paper_2dof_copy.toml");
    let text = fs::read_to_string(&first).unwrap();
    fs::write(&second, text.replacen("a = 0.13", "a = 0.25", 1)).unwrap();
    let out = temp.path().join("out");

    let result = Config::new().robot(&first).robot(&second).out_dir(&out).rerun_if_changed(false).generate();
    let written: Vec<String> = fs::read_dir(&out)
        .map(|entries| entries.map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect())
        .unwrap_or_default();
    match result {
        Ok(files) => panic!(
            "Config::generate accepted two robots named `paper_2dof`; {} written {files:?}, the second replacing the \
             first",
            files.len()
        ),
        Err(error) => {
            let message = error.to_string();
            for needle in ["paper_2dof", &first.display().to_string(), &second.display().to_string()] {
                assert!(message.contains(needle), "the error does not name {needle}:\n{message}");
            }
        }
    }
    assert!(written.is_empty(), "written before the error: {written:?}");

    let output = Command::new(env!("CARGO_BIN_EXE_eomgen"))
        .arg("generate")
        .args([&first, &second])
        .arg("--out-dir")
        .arg(&out)
        .output()
        .expect("eomgen runs");
    assert_eq!(output.status.code(), Some(1), "`eomgen generate` accepted two robots named `paper_2dof`: {output:?}");
    assert!(stderr_of(&output).contains("paper_2dof"), "{}", stderr_of(&output));
    assert!(!out.join("paper_2dof.rs").exists(), "`eomgen generate` wrote before the error");
}

/// Several descriptions given together are all read, so one run names every bad file: the
/// error is each bad file's own, rendered as when it is given alone, in the order given
/// (a duplicate name among the good ones included), and nothing is written.
#[test]
fn every_bad_description_given_together_is_reported() {
    let temp = TempDir::new("several-bad");
    let good = workspace().join("robots/paper_2dof.toml");
    let copy = temp.path().join("paper_2dof_copy.toml");
    fs::copy(&good, &copy).unwrap();
    let [first, second] = ["bad_name_digit", "com_wrong_length"].map(|name| bad_dir().join(format!("{name}.toml")));
    let out = temp.path().join("out");
    let alone = |robot: &Path| generate(robot, &out).expect_err("a bad description").to_string();
    let expected = [alone(&first), alone(&second)];

    let robots = [&first, &good, &second, &copy];
    let mut config = Config::new();
    for robot in robots {
        config.robot(robot);
    }
    let error = config.out_dir(&out).rerun_if_changed(false).generate().expect_err("three bad inputs");
    let Error::Several(errors) = &error else { panic!("not one error per bad file: {error:?}") };
    assert_eq!(errors.len(), 3, "{error}");
    assert!(matches!(&errors[2], Error::DuplicateName { name, .. } if name == "paper_2dof"), "{:?}", errors[2]);
    let shown = format!("{}\n\n{}\n\n{}", expected[0], expected[1], errors[2]);
    assert_eq!(error.to_string(), shown);
    assert!(!out.exists(), "written before the error");

    let output = Command::new(env!("CARGO_BIN_EXE_eomgen")).arg("generate").args(robots).output().expect("eomgen runs");
    assert_eq!(output.status.code(), Some(1), "{output:?}");
    assert!(stderr_of(&output).contains(&shown), "{}", stderr_of(&output));
}

/// `robots_in` is a setter like the others: it chains, and the folder is read by `generate`,
/// so a description added between the two is generated, in file-name order among the folder's
/// and in call order with the robots added one by one.
#[test]
fn robots_in_chains_and_the_folder_is_read_by_generate() {
    let temp = TempDir::new("robots-in");
    let folder = temp.path().join("robots");
    fs::create_dir(&folder).unwrap();
    fs::copy(workspace().join("robots/polar_rp.toml"), folder.join("polar_rp.toml")).unwrap();
    fs::write(folder.join("notes.txt"), "not a description").unwrap();
    let out = temp.path().join("out");
    let mut config = Config::new();
    config.robot(workspace().join("robots/planar_3r.toml")).robots_in(&folder).out_dir(&out).rerun_if_changed(false);
    // Added after `robots_in`, before `generate`.
    fs::copy(workspace().join("robots/paper_2dof.toml"), folder.join("paper_2dof.toml")).unwrap();
    let written = config.generate().unwrap_or_else(|error| panic!("{error}"));
    assert_eq!(written, ["planar_3r", "paper_2dof", "polar_rp"].map(|name| out.join(format!("{name}.rs"))));
    for file in &written {
        assert!(file.is_file(), "{} was not written", file.display());
    }
}

/// A folder that cannot be read is an error of `generate`, naming the folder; nothing is
/// written, not even the output folder.
#[test]
fn robots_in_a_missing_folder_fails_generate_naming_the_folder() {
    let temp = TempDir::new("robots-in-missing");
    let folder = temp.path().join("no_such_robots");
    let out = temp.path().join("out");
    let error = Config::new()
        .robots_in(&folder)
        .robot(workspace().join("robots/paper_2dof.toml"))
        .out_dir(&out)
        .rerun_if_changed(false)
        .generate()
        .expect_err("the folder does not exist");
    assert_eq!(error.to_string(), cannot_read(&folder, "No such file or directory"));
    assert!(!out.exists(), "the output folder was created");
}

/// Options follow the robot they are written after: one URDF twice, with two tips, two names
/// and two sets of functions, beside a TOML robot that takes the defaults written before any
/// robot (here `functions`), in one `Config`.
#[test]
fn each_robot_has_its_own_options() {
    let temp = TempDir::new("per-robot");
    let panda = workspace().join("tests/data/urdf/panda.urdf");
    let written = Config::new()
        .functions(["core"])
        .robot(workspace().join("robots/planar_3r.toml"))
        .robot(&panda)
        .tip("panda_hand_tcp")
        .module_name("panda_hand")
        .robot(&panda)
        .tip("panda_link8")
        .functions(["gravity"])
        .out_dir(temp.path())
        .rerun_if_changed(false)
        .generate()
        .unwrap_or_else(|error| panic!("{error}"));
    assert_eq!(written, ["planar_3r", "panda_hand", "panda"].map(|name| temp.path().join(format!("{name}.rs"))));
    let [planar, hand, flange] = [0, 1, 2].map(|i| fs::read_to_string(&written[i]).unwrap());
    for core in [&planar, &hand] {
        assert!(core.contains("pub fn mass_matrix(") && !core.contains("pub fn regressor("), "not the core group");
    }
    assert!(hand.contains("panda_hand_tcp_joint"), "the hand's module does not reach the hand's tip");
    assert!(flange.contains("pub fn gravity(") && !flange.contains("pub fn mass_matrix("), "not gravity alone");
    assert!(!flange.contains("panda_hand_tcp_joint"), "the flange's module reaches past panda_link8");
}

/// `robots_in` reads a folder's URDFs too, each with the folder's options.
#[test]
fn robots_in_reads_urdfs() {
    let temp = TempDir::new("robots-in-urdf");
    let folder = temp.path().join("robots");
    fs::create_dir(&folder).unwrap();
    fs::copy(workspace().join("tests/data/urdf/ur5.urdf"), folder.join("ur5.urdf")).unwrap();
    let out = temp.path().join("out");
    let written = Config::new()
        .robots_in(&folder)
        .base("base_link")
        .tip("tool0")
        .out_dir(&out)
        .rerun_if_changed(false)
        .generate()
        .unwrap_or_else(|error| panic!("{error}"));
    assert_eq!(written, [out.join("ur5.rs")]);
}

/// A build script reads an MJCF model as it reads a URDF, with its own tip, name and functions.
#[test]
fn a_build_script_reads_an_mjcf_model() {
    let temp = TempDir::new("mjcf");
    let model = workspace().join("tests/data/mjcf/dm_control/acrobot.xml");
    let written = Config::new()
        .robot(&model)
        .tip("tip")
        .module_name("swing")
        .functions(["core"])
        .out_dir(temp.path())
        .rerun_if_changed(false)
        .generate()
        .unwrap_or_else(|error| panic!("{error}"));
    assert_eq!(written, [temp.path().join("swing.rs")]);
    let module = fs::read_to_string(&written[0]).unwrap();
    assert!(module.contains("pub fn mass_matrix(") && !module.contains("pub fn regressor("), "not the core group");
    assert!(module.contains("elbow"), "the module does not reach the acrobot's elbow");
}

/// A URDF's option on a TOML description is an error naming the file and the option, whether it
/// is the robot's own or a default written before it; nothing is written.
#[test]
fn a_urdf_option_on_a_toml_description_is_an_error() {
    let temp = TempDir::new("urdf-option-on-toml");
    let toml = workspace().join("robots/paper_2dof.toml");
    let own = Config::new().robot(&toml).tip("tool0").out_dir(temp.path()).rerun_if_changed(false).generate();
    let default = Config::new().gravity([0.0, 0.0, -9.81]).robot(&toml).out_dir(temp.path()).generate();
    for (error, option) in [(own, "`--tip` (`.tip(…)`)"), (default, "`--gravity` (`.gravity(…)`)")] {
        let text = error.expect_err("a URDF option on a TOML file").to_string();
        let expected =
            format!("is a TOML description, and {option} is an option of the reading of a URDF or an MJCF model");
        assert!(text.contains(&expected) && text.contains("paper_2dof.toml"), "{text}");
    }
    assert!(temp.is_empty(), "something was written");
}
