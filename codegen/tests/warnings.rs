//! Every description in `codegen/tests/warnings/` is valid but warned about: it loads and
//! generates, and its warnings are exactly the text of the `.expected` file beside it. A case is
//! one of two kinds:
//! - an **inertia case** accepts an inconsistent body with `inertia_check = "warn"`; without the
//!   field (the line commented out) the same file is rejected with those problems as errors, and
//!   with `inertia_check = "accept"` it is taken without a warning, its findings given only to
//!   who asks for them ([`eomgen_codegen::read`]), as notes;
//! - a **plain case**, whose first line starts with [`PLAIN`], says something valid that looks
//!   like a slip (an angle in radians that reads as degrees, a rounded π/2, a spatial chain on the
//!   default gravity): no field accepts it and it is never an error, so it has no
//!   `inertia_check`, and none of its warnings is one `inertia_check = "warn"` accepts.
//!
//! The file name in the rendered text is relative to the workspace root, as a user running
//! `eomgen check codegen/tests/warnings/x.toml` there would see it. To add a case, add `x.toml`
//! and run with `EOMGEN_BLESS=1` to write `x.expected`; then read it.

mod common;

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

use eomgen_codegen::{ChainProblem, Error, Loaded, Problem, ProblemKind, Scalar, ValueProblem, Warning};
use eomgen_runtime::chain::Api;
use eomgen_runtime::geometry::MassProperties;

/// How the first line of a plain case starts.
const PLAIN: &str = "# plain warning:";

/// The field an inertia case turns its errors into warnings with.
const ACCEPT: &str = "inertia_check = \"warn\"";

/// The field that takes the same bodies knowingly, without a warning.
const ACCEPT_QUIETLY: &str = "inertia_check = \"accept\"";

/// The line under an accepted finding's rendering, after the padding of its line number.
const ACCEPTED_NOTE: &str =
    "= note: accepted as published: this `link` has `inertia_check = \"accept\"`, so builds do not warn of it";

fn workspace() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("codegen sits in the workspace")
}

fn warnings_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/warnings")
}

/// The names of the cases: every `codegen/tests/warnings/*.toml`.
fn cases() -> Vec<String> {
    common::toml_stems(&warnings_dir())
}

fn path_of(name: &str) -> PathBuf {
    warnings_dir().join(format!("{name}.toml"))
}

fn source_of(name: &str) -> String {
    fs::read_to_string(path_of(name)).unwrap()
}

/// Whether the case `name` is a plain case (its first line starts with [`PLAIN`]), and not an
/// inertia case. Each case is exactly one of the two.
fn is_plain(name: &str) -> bool {
    let source = source_of(name);
    let plain = source.starts_with(PLAIN);
    assert_ne!(plain, source.contains(ACCEPT), "{name}: a case is either plain or accepts with `{ACCEPT}`");
    plain
}

/// The cases of one kind.
fn cases_of(plain: bool) -> Vec<String> {
    cases().into_iter().filter(|name| is_plain(name) == plain).collect()
}

/// The warnings of the description `source` (a test's own, not a case).
fn warnings_of(source: &str) -> Vec<ProblemKind> {
    let loaded = eomgen_codegen::read_text(source, Path::new("robot.toml"), &Default::default())
        .map(eomgen_codegen::Loaded::without_accepted)
        .unwrap_or_else(|error| panic!("{error}\n{source}"));
    loaded.warnings.into_iter().map(|warning| warning.problem.kind).collect()
}

/// A two-joint description with `top` at the top level and `first` in the first row: spatial
/// when `first` turns the second joint's axis out of base z, planar otherwise.
fn two_joints(top: &str, first: &str) -> String {
    let link = "[joints.link]\nmass = 1.0\ncom = [0.0, 0.0, 0.0]\ninertia = [0.01, 0.01, 0.01, 0.0, 0.0, 0.0]";
    format!(
        "name = \"arm\"\nconvention = \"standard\"\n{top}\n\n\
         [[joints]]\ntype = \"revolute\"\na = 0.3\n{first}\n{link}\n\n\
         [[joints]]\ntype = \"revolute\"\na = 0.2\n{link}\n"
    )
}

/// The warnings rendered as the command line prints them (each followed by a blank line), with
/// the workspace prefix removed.
fn rendered(warnings: &[Warning]) -> String {
    let prefix = format!("{}/", workspace().display());
    warnings.iter().map(|warning| format!("{warning}\n\n")).collect::<String>().replace(&prefix, "")
}

fn load(name: &str) -> Loaded {
    eomgen_codegen::read(&path_of(name), &Default::default())
        .map(eomgen_codegen::Loaded::without_accepted)
        .unwrap_or_else(|error| panic!("{name}: {error}"))
}

#[test]
fn every_case_renders_its_expected_warnings() {
    let cases = cases();
    assert!(cases.len() >= 2, "{cases:?}");
    for name in cases {
        let loaded = load(&name);
        assert!(!loaded.warnings.is_empty(), "{name}: no warning");
        let actual = rendered(&loaded.warnings);
        let expected_path = warnings_dir().join(format!("{name}.expected"));
        if std::env::var_os("EOMGEN_BLESS").is_some() {
            fs::write(&expected_path, &actual).unwrap();
            continue;
        }
        let expected = fs::read_to_string(&expected_path).unwrap();
        assert_eq!(actual, expected, "{name}");
        // The warning reads as the error would: the same words, `warning:` for `error:`.
        assert!(actual.lines().filter(|l| l.contains(": `link.")).all(|l| l.starts_with("warning: ")), "{actual}");
    }
}

#[test]
fn every_case_generates_with_the_same_warnings() {
    for name in cases() {
        let loaded = load(&name);
        let generated = eomgen_codegen::generate_all(
            &[path_of(&name)],
            Scalar::F64,
            eomgen_codegen::Selection::ALL,
            &Default::default(),
        )
        .unwrap();
        assert_eq!(generated.modules.len(), 1);
        assert!(generated.modules[0].code.contains(&format!("from {name}.toml")), "{name}");
        assert_eq!(generated.warnings, loaded.warnings, "{name}");
    }
}

#[test]
fn there_are_cases_of_both_kinds() {
    let (plain, inertia) = (cases_of(true), cases_of(false));
    assert!(plain.len() >= 3 && inertia.len() >= 2, "{plain:?} {inertia:?}");
}

#[test]
fn without_the_field_every_inertia_case_is_rejected_with_its_warnings_as_errors() {
    for name in cases_of(false) {
        let warnings: Vec<Problem> = load(&name).warnings.into_iter().map(|warning| warning.problem).collect();
        // Commented out in place, so that every span stays where it was.
        let source = source_of(&name);
        let checked = source.replace(ACCEPT, "#nertia_check = \"warn\"");
        let errors = match eomgen_codegen::parse(&checked, &path_of(&name)) {
            Ok(chain) => panic!("{name}: accepted without `inertia_check`: {chain:?}"),
            Err(Error::Description { problems, more: 0, .. }) => problems,
            Err(error) => panic!("{name}: {error:?}"),
        };
        // A zero mass with inertia is rejected before its moments are judged, so the errors are
        // the warnings less those that follow it in the same link.
        let mut remaining = warnings.iter();
        for error in &errors {
            assert!(remaining.any(|warning| warning == error), "{name}: {error:?} is not a warning: {warnings:?}");
        }
        assert!(!errors.is_empty(), "{name}");
    }
}

#[test]
fn no_plain_case_warns_of_what_inertia_check_accepts() {
    for name in cases_of(true) {
        for warning in load(&name).warnings {
            let accepted =
                matches!(&warning.problem.kind, ProblemKind::Value(problem) if problem.is_accepted_by_warn());
            assert!(!accepted, "{name}: {warning}");
        }
    }
}

#[test]
fn alpha_90_in_radians_warns_that_it_looks_like_degrees() {
    let Loaded { chain, warnings, .. } = load("degrees_in_radians");
    // Taken as written: 90 rad.
    assert_eq!(chain.rows[0].dh().unwrap().alpha.to_bits(), 90.0f64.to_bits());
    let found: Vec<(Option<usize>, &str, &ProblemKind)> =
        warnings.iter().map(|w| (w.problem.row, w.problem.field.as_str(), &w.problem.kind)).collect();
    let [(Some(0), "alpha", alpha), (Some(1), "limits", limits)] = found[..] else { panic!("{found:?}") };
    let ProblemKind::Value(ValueProblem::LooksLikeDegrees { value: 90.0, radians }) = alpha else {
        panic!("{alpha:?}")
    };
    assert_eq!(radians.to_bits(), std::f64::consts::FRAC_PI_2.to_bits());
    assert!(matches!(limits, ProblemKind::Value(ValueProblem::LooksLikeDegrees { value: -135.0, .. })), "{limits:?}");
    // With `angles = "degrees"` the same numbers are right angles, and say nothing.
    let degrees = source_of("degrees_in_radians").replace("gravity =", "angles = \"degrees\"\ngravity =");
    assert_eq!(warnings_of(&degrees), []);
}

#[test]
#[allow(clippy::approx_constant, reason = "the rounded constants are what the test is about")]
fn alpha_1_5708_warns_how_far_it_is_from_a_right_angle() {
    let Loaded { chain, warnings, .. } = load("rounded_right_angle");
    assert_eq!(chain.rows[0].dh().unwrap().alpha.to_bits(), 1.5708f64.to_bits());
    let kinds: Vec<&ProblemKind> = warnings.iter().map(|w| &w.problem.kind).collect();
    let [ProblemKind::Value(alpha), ProblemKind::Value(theta)] = kinds[..] else { panic!("{kinds:?}") };
    let right = std::f64::consts::FRAC_PI_2;
    assert_eq!(*alpha, ValueProblem::NearRightAngle { value: 1.5708, quarter_turns: 1.0, multiple: right });
    assert_eq!(*theta, ValueProblem::NearRightAngle { value: 3.1416, quarter_turns: 2.0, multiple: 2.0 * right });
    let shown = warnings[0].to_string();
    assert!(shown.contains("3.7e-6 rad from π/2") && shown.contains("`1.5707963267948966`"), "{shown}");
    // The value the help names is snapped, and says nothing.
    let exact =
        source_of("rounded_right_angle").replace("1.5708", "1.5707963267948966").replace("3.1416", "3.141592653589793");
    assert_eq!(warnings_of(&exact), []);
}

#[test]
fn a_spatial_chain_without_gravity_warns_of_the_default() {
    let Loaded { chain, warnings, .. } = load("spatial_default_gravity");
    assert_eq!((chain.api, chain.gravity), (Api::Spatial, [0.0, -9.81, 0.0]));
    let [warning] = &warnings[..] else { panic!("{warnings:?}") };
    let problem = ChainProblem::DefaultGravity { gravity: [0.0, -9.81, 0.0], out_of_plane: Some(1) };
    assert_eq!(warning.problem.kind, ProblemKind::Chain(problem));
    assert_eq!(
        warning.problem.location.as_ref().map(|l| l.line_text.as_str()),
        Some("name = \"spatial_default_gravity\"")
    );
    // Any `gravity`, the default's value too, says nothing.
    for gravity in ["[0.0, 0.0, -9.81]", "[0.0, -9.81, 0.0]"] {
        let given =
            source_of("spatial_default_gravity").replace("convention =", &format!("gravity = {gravity}\nconvention ="));
        assert_eq!(warnings_of(&given), [], "{gravity}");
    }
    // A planar chain takes the default silently, unless it asks for the spatial API.
    assert_eq!(warnings_of(&two_joints("", "")), []);
    let asked = ChainProblem::DefaultGravity { gravity: [0.0, -9.81, 0.0], out_of_plane: None };
    assert_eq!(warnings_of(&two_joints("api = \"spatial\"", "")), [ProblemKind::Chain(asked)]);
    // Nor does a spatial chain that carries no mass for gravity to act on.
    let massless = "name = \"arm\"\nconvention = \"standard\"\n\n\
                    [[joints]]\ntype = \"revolute\"\nalpha = 1.5707963267948966\narmature = 0.1\n\n\
                    [[joints]]\ntype = \"revolute\"\narmature = 0.1\n";
    assert_eq!(warnings_of(massless), []);
}

#[test]
fn angles_that_are_not_slips_say_nothing() {
    let gravity = "gravity = [0.0, 0.0, -9.81]";
    for first in [
        // Within 2π, or not a multiple of 15°, or not a whole number.
        "alpha = 6.0",
        "theta = -6.0",
        "alpha = 100",
        "theta = 22.5",
        // Exactly a multiple of π/2, or snapped to one; far enough from one; near 0.
        "alpha = 1.5707963267948966",
        "alpha = -1.5707963267948966",
        "theta = 3.141592653589793",
        "alpha = 1.570796326794897",
        "alpha = 1.569",
        "theta = 3.14",
        "theta = 0.0005",
        // Limits are not judged by their distance to π/2, only by whether they read as degrees.
        "limits = [-1.5708, 3.1416]",
        "limits = [-170, 170]",
    ] {
        assert_eq!(warnings_of(&two_joints(gravity, first)), [], "{first}");
    }
    // In degrees, and for a prismatic joint's limits (metres), 90 is 90.
    assert_eq!(warnings_of(&two_joints(&format!("{gravity}\nangles = \"degrees\""), "alpha = 90\ntheta = -180")), []);
    let prismatic =
        two_joints(gravity, "").replacen("type = \"revolute\"", "type = \"prismatic\"\nlimits = [0, 90]", 1);
    assert_eq!(warnings_of(&prismatic), []);
    // But the degrees slip is found in `theta` and in either limit, and the rounding in `theta`.
    for (first, value) in [("theta = -180", -180.0f64), ("limits = [0, 360]", 360.0), ("limits = [-720, 3]", -720.0)] {
        let kinds = warnings_of(&two_joints(gravity, first));
        let [ProblemKind::Value(ValueProblem::LooksLikeDegrees { value: found, .. })] = kinds[..] else {
            panic!("{first}: {kinds:?}")
        };
        assert_eq!(found.to_bits(), value.to_bits(), "{first}");
    }
    let kinds = warnings_of(&two_joints(gravity, "theta = -4.7124"));
    assert!(
        matches!(kinds[..], [ProblemKind::Value(ValueProblem::NearRightAngle { quarter_turns: -3.0, .. })]),
        "{kinds:?}"
    );
}

#[test]
fn a_massless_link_with_inertia_becomes_a_body_of_mass_zero() {
    let Loaded { chain, warnings, .. } = load("puma560_arm");
    let link = MassProperties { mass: 0.0, com: [0.0; 3], inertia: [0.0, 0.35, 0.0, 0.0, 0.0, 0.0] };
    assert_eq!(chain.rows[0].link, Some(link));
    let kinds: Vec<&ProblemKind> = warnings.iter().map(|w| &w.problem.kind).collect();
    assert!(matches!(kinds[0], ProblemKind::Value(ValueProblem::ZeroMassWithInertia)), "{kinds:?}");
}

#[test]
fn the_cli_prints_the_warnings_on_stderr_before_its_output() {
    for name in cases() {
        let relative = format!("codegen/tests/warnings/{name}.toml");
        let expected = fs::read_to_string(warnings_dir().join(format!("{name}.expected"))).unwrap();
        for args in
            [&["check", &relative][..], &["equations", &relative], &["ops", &relative], &["generate", &relative]]
        {
            let output =
                Command::new(env!("CARGO_BIN_EXE_eomgen")).args(args).current_dir(workspace()).output().unwrap();
            assert_eq!(output.status.code(), Some(0), "{args:?}: {output:?}");
            assert_eq!(String::from_utf8_lossy(&output.stderr), expected, "{args:?}");
            assert!(!output.stdout.is_empty(), "{args:?}");
        }
    }
}

/// Whether `warning` is of a kind that `inertia_check = "warn"` (or `"accept"`) takes.
fn is_inertia_finding(warning: &Warning) -> bool {
    matches!(&warning.problem.kind, ProblemKind::Value(problem) if problem.is_accepted_by_warn())
}

/// `source` written to a file of its own under cargo's temporary directory, named `name.toml`.
fn written(name: &str, source: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("warnings-{}", std::process::id()));
    fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("{name}.toml"));
    fs::write(&path, source).unwrap();
    path
}

#[test]
fn accept_takes_what_warn_takes_without_a_warning() {
    for name in cases_of(false) {
        let warned = load(&name);
        let source = source_of(&name).replace(ACCEPT, ACCEPT_QUIETLY);
        let path = written(&name, &source);
        // The same chain, and no warning: not from loading, generating or a build's `Config`.
        let quiet = eomgen_codegen::read(&path, &Default::default())
            .map(eomgen_codegen::Loaded::without_accepted)
            .unwrap_or_else(|error| panic!("{name}: {error}"));
        assert_eq!(quiet.chain, warned.chain, "{name}");
        let others: Vec<&Warning> = warned.warnings.iter().filter(|warning| !is_inertia_finding(warning)).collect();
        assert_eq!(quiet.warnings.iter().collect::<Vec<_>>(), others, "{name}");
        assert!(quiet.warnings.iter().all(|warning| !warning.accepted), "{name}");
        let generated =
            eomgen_codegen::generate_all(&[&path], Scalar::F64, eomgen_codegen::Selection::ALL, &Default::default())
                .unwrap();
        assert_eq!(generated.warnings, quiet.warnings, "{name}");
        let out_dir = path.with_extension("out");
        let built = eomgen_codegen::Config::new().robot(&path).out_dir(&out_dir).rerun_if_changed(false).write();
        assert_eq!(built.unwrap().warnings, quiet.warnings, "{name}");
        // Asked for, the findings are those `"warn"` gives, in the same order, marked accepted.
        let reviewed = eomgen_codegen::read(&path, &Default::default()).unwrap();
        assert_eq!(reviewed.chain, warned.chain, "{name}");
        assert_eq!(reviewed.warnings.len(), warned.warnings.len(), "{name}");
        for (note, warning) in reviewed.warnings.iter().zip(&warned.warnings) {
            assert_eq!(note.accepted, is_inertia_finding(warning), "{name}: {note}");
            assert_eq!(
                (note.problem.row, &note.problem.field, &note.problem.kind),
                (warning.problem.row, &warning.problem.field, &warning.problem.kind),
                "{name}"
            );
            // Shown as the warning would be, as a note, with the line that says why.
            let (note, warning) = (
                note.to_string(),
                warning.to_string().replace(&path_of(&name).display().to_string(), &path.display().to_string()),
            );
            let tail =
                note.strip_prefix(&warning.replacen("warning: ", "note: ", 1)).unwrap_or_else(|| panic!("{note}"));
            assert!(tail.starts_with('\n') && tail.trim_start().starts_with(ACCEPTED_NOTE), "{note}");
        }
        let reparsed = eomgen_codegen::read_text(&source, &path, &Default::default()).unwrap();
        assert_eq!(reparsed.warnings, reviewed.warnings, "{name}");
        let _ = fs::remove_dir_all(&out_dir);
        let _ = fs::remove_file(&path);
    }
}

/// The bundled descriptions, `robots/*.toml`.
fn robots() -> Vec<PathBuf> {
    let dir = workspace().join("robots");
    common::toml_stems(&dir).into_iter().map(|name| dir.join(format!("{name}.toml"))).collect()
}

#[test]
fn the_bundled_published_models_are_accepted_without_warnings() {
    let mut accepting = Vec::new();
    for path in robots() {
        let name = path.file_stem().unwrap().to_string_lossy().into_owned();
        let loaded = eomgen_codegen::read(&path, &Default::default())
            .map(eomgen_codegen::Loaded::without_accepted)
            .unwrap_or_else(|error| panic!("{error}"));
        assert_eq!(loaded.warnings, [], "{name}: a build would print {} warnings", loaded.warnings.len());
        let accepted = eomgen_codegen::read(&path, &Default::default()).unwrap().warnings;
        assert!(accepted.iter().all(|warning| warning.accepted && is_inertia_finding(warning)), "{name}");
        if !accepted.is_empty() {
            accepting.push((name, accepted.len()));
        }
    }
    // The PUMA 560's bare rotor inertia of link 1 (a zero mass, moments 0, 0, 0.35) and its
    // link 3; the Stanford arm's link 5.
    let expected = [("puma560", 3), ("puma560_modified", 3), ("stanford", 1)].map(|(name, n)| (name.to_owned(), n));
    assert_eq!(accepting, expected);
}

#[test]
fn an_accepted_body_is_shown_as_a_note() {
    let path = workspace().join("robots/stanford.toml");
    let [note] = &eomgen_codegen::read(&path, &Default::default()).unwrap().warnings[..] else { panic!() };
    assert_eq!(
        rendered(std::slice::from_ref(note)),
        "note: `link.inertia` of joint 5 is not physically possible: principal moments 0, 0.0004, 0.003\n  \
         --> robots/stanford.toml:86:11\n   \
         |\n\
         86 | inertia = [0.003, 0.0004, 0.0, 0.0, 0.0, 0.0]\n   \
         |           ^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^ violates I1 + I2 ≥ I3\n   \
         |\n   \
         = help: no principal moment of a rigid body exceeds the sum of the other two; the order is [ixx, iyy, \
         izz, ixy, ixz, iyz], about the centre of mass\n   \
         = note: accepted as published: this `link` has `inertia_check = \"accept\"`, so builds do not warn of \
         it\n\n"
    );
}

/// `eomgen check` shows what a description accepts knowingly; the other subcommands do not.
#[test]
fn the_cli_shows_accepted_bodies_in_check_alone() {
    let relative = "robots/stanford.toml";
    let accepted = eomgen_codegen::read(&workspace().join(relative), &Default::default()).unwrap().warnings;
    for (args, stderr) in [(&["check", relative][..], rendered(&accepted)), (&["ops", relative], String::new())] {
        let output = Command::new(env!("CARGO_BIN_EXE_eomgen")).args(args).current_dir(workspace()).output().unwrap();
        assert_eq!(output.status.code(), Some(0), "{args:?}: {output:?}");
        assert_eq!(String::from_utf8_lossy(&output.stderr), stderr, "{args:?}");
    }
}

/// A screw's range is many turns: 90 rad of a helical joint is not taken for 90° as a revolute
/// joint's would be, in a file of radians; nor a range under 7 for radians in a file of degrees.
#[test]
fn a_helical_joints_turns_are_no_slip_of_units() {
    let screw = |angles: &str, limits: &str| {
        format!(
            "name = \"press\"\nconvention = \"standard\"\nangles = \"{angles}\"\n\n[[joints]]\ntype = \"helical\"\n\
             pitch = 0.002\nlimits = {limits}\n\n[joints.link]\nmass = 1.0\ncom = [0.0, 0.0, 0.1]\n\
             inertia = [0.01, 0.01, 0.001, 0.0, 0.0, 0.0]\n"
        )
    };
    for (angles, limits) in [("radians", "[0.0, 90.0]"), ("degrees", "[0.0, 6.0]")] {
        let warnings = warnings_of(&screw(angles, limits));
        // Only the spatial chain left on the default gravity.
        assert!(warnings.iter().all(|kind| !matches!(kind, ProblemKind::Value(_))), "{angles} {limits}: {warnings:?}");
    }
    // The same numbers on a revolute joint are warned of.
    let revolute = screw("radians", "[0.0, 90.0]").replace("type = \"helical\"\npitch = 0.002", "type = \"revolute\"");
    assert!(warnings_of(&revolute).iter().any(|kind| matches!(kind, ProblemKind::Value(_))));
}
