//! Every bad description in `tests/bad/` (TOML), `tests/bad_urdf/` (URDF) and `tests/bad_mjcf/`
//! (MJCF), at the workspace root, is rejected with exactly the rendered error in the `.expected` file beside it.
//!
//! The file name in the rendered error is relative to the workspace root, as a user running
//! `eomgen check tests/bad/x.toml` there would see it. To add a case, add `x.toml` (or
//! `x.urdf` to `tests/bad_urdf/`) and run with `EOMGEN_BLESS=1` to write `x.expected`; then
//! read it.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

use eomgen_codegen::{
    ChainProblem, EndsProblem, Error, FieldProblem, FileProblem, Problem, ProblemKind, ReadOptions, UrdfProblem,
    ValueProblem,
};

fn workspace() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("codegen sits in the workspace")
}

/// A folder of bad descriptions: every `*.{extension}` in it is a case, beside its `.expected`.
#[derive(Clone, Copy)]
struct Corpus {
    /// The folder, relative to the workspace root.
    folder: &'static str,
    /// The extension of its descriptions.
    extension: &'static str,
}

/// The bad TOML descriptions.
const TOML: Corpus = Corpus { folder: "tests/bad", extension: "toml" };

/// The bad URDFs, each read with the default options (the root to its one leaf, z-up gravity).
const URDF: Corpus = Corpus { folder: "tests/bad_urdf", extension: "urdf" };

/// The bad MJCF models, each read with the default options.
const MJCF: Corpus = Corpus { folder: "tests/bad_mjcf", extension: "xml" };

impl Corpus {
    fn dir(self) -> PathBuf {
        workspace().join(self.folder)
    }

    /// The description of case `name`.
    fn path(self, name: &str) -> PathBuf {
        self.dir().join(format!("{name}.{}", self.extension))
    }

    /// The description of case `name` as a user in the workspace root names it.
    fn relative(self, name: &str) -> String {
        format!("{}/{name}.{}", self.folder, self.extension)
    }

    /// The error of case `name`.
    fn error(self, name: &str) -> Error {
        match eomgen_codegen::load(&self.path(name)) {
            Ok(chain) => panic!("{} was accepted: {chain:?}", self.relative(name)),
            Err(error) => error,
        }
    }

    /// The rendered error of case `name`, with the workspace prefix removed.
    fn render(self, name: &str) -> String {
        let prefix = format!("{}/", workspace().display());
        self.error(name).to_string().replace(&prefix, "")
    }

    /// The expected rendered error of case `name`, as the file holds it (ending in a newline).
    fn expected(self, name: &str) -> String {
        fs::read_to_string(self.dir().join(format!("{name}.expected"))).unwrap()
    }

    /// Checks one case; returns a description of the mismatch, if any.
    fn check(self, name: &str) -> Result<(), String> {
        let actual = self.render(name);
        let expected_path = self.dir().join(format!("{name}.expected"));
        if std::env::var_os("EOMGEN_BLESS").is_some() {
            fs::write(&expected_path, format!("{actual}\n")).unwrap();
            return Ok(());
        }
        let expected = fs::read_to_string(&expected_path)
            .map_err(|e| format!("{name}: cannot read {}: {e}", expected_path.display()))?;
        if actual == expected.strip_suffix('\n').unwrap_or(&expected) {
            Ok(())
        } else {
            Err(format!("{name}:\n--- expected\n{expected}\n--- actual\n{actual}\n"))
        }
    }

    /// The names of the cases: the stems of every `*.{extension}` in the folder, sorted.
    fn cases(self) -> Vec<String> {
        let mut names: Vec<String> = fs::read_dir(self.dir())
            .unwrap()
            .map(|entry| entry.unwrap().path())
            .filter(|path| path.extension().is_some_and(|e| e == self.extension))
            .map(|path| path.file_stem().unwrap().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }

    /// Every case renders its expected error.
    fn check_all(self) {
        let cases = self.cases();
        let failures: Vec<String> = cases.iter().filter_map(|name| self.check(name).err()).collect();
        assert!(failures.is_empty(), "{} of {} cases differ:\n{}", failures.len(), cases.len(), failures.join("\n"));
    }

    /// Every `.expected` file has its description beside it.
    fn check_no_stray_expected(self) {
        for entry in fs::read_dir(self.dir()).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().is_some_and(|e| e == "expected") {
                let description = path.with_extension(self.extension);
                assert!(description.exists(), "{} has no .{} beside it", path.display(), self.extension);
            }
        }
    }

    /// Every case of `required` is in the folder.
    fn check_covers(self, required: &[&str]) {
        let cases = self.cases();
        for name in required {
            assert!(cases.iter().any(|case| case == name), "{} is missing", self.relative(name));
        }
    }

    /// The one problem of case `name`.
    fn problem_of(self, name: &str) -> Problem {
        match self.error(name) {
            Error::Description { mut problems, more: 0, .. } if problems.len() == 1 => problems.remove(0),
            error => panic!("{name}: not one problem: {error:?}"),
        }
    }

    /// The problems of case `name`, which must be in file order, and how many more there were.
    fn problems_in_file_order(self, name: &str) -> (Vec<Problem>, usize) {
        match self.error(name) {
            Error::Description { problems, more, .. } => {
                let lines: Vec<usize> = problems.iter().filter_map(|p| p.location.as_ref()).map(|l| l.line).collect();
                assert!(lines.is_sorted(), "{name}: not in file order: {lines:?}");
                (problems, more)
            }
            error => panic!("{name}: {error:?}"),
        }
    }
}

#[test]
fn every_bad_description_renders_its_expected_error() {
    TOML.check_all();
}

#[test]
fn every_bad_urdf_renders_its_expected_error() {
    URDF.check_all();
}

#[test]
fn every_bad_mjcf_renders_its_expected_error() {
    MJCF.check_all();
}

#[test]
fn every_expected_file_has_its_description() {
    TOML.check_no_stray_expected();
    URDF.check_no_stray_expected();
    MJCF.check_no_stray_expected();
}

#[test]
fn the_cases_cover_every_kind_of_mistake() {
    let required = [
        "syntax_error",
        "wrong_type",
        "unknown_field",
        "misspelt_field",
        "missing_type",
        "missing_mass",
        "nan",
        "inf",
        "huge_length",
        "huge_mass",
        "inertia_not_psd",
        "inertia_triangle",
        "zero_mass_with_inertia",
        "negative_mass",
        "not_planar_revolute",
        "not_planar_prismatic",
        "api_misspelt",
        "api_wrong_type",
        "inertia_check_unknown_word",
        "inertia_check_misspelt",
        "inertia_check_with_shape",
        "inertia_check_warn_not_psd",
        "limits_reversed",
        "limits_on_fixed_row",
        "bad_name_uppercase",
        "bad_name_keyword",
        "bad_name_digit",
        "empty_chain",
        "only_fixed_rows",
        "empty_file",
        "binary_file",
        "too_many_rows",
        "several_rows",
        "several_fields_one_row",
        "fixed_row_that_moves",
        "structure_and_values",
        "too_many_problems",
    ];
    TOML.check_covers(&required);
}

#[test]
fn the_urdf_cases_cover_every_kind_of_mistake() {
    URDF.check_covers(&[
        "missing_parent",
        "unknown_parent_link",
        "cycle",
        "two_roots",
        "two_parents",
        "unknown_joint_type",
        "floating_on_chain",
        "mimic_on_chain",
        "not_finite",
        "not_numbers",
        "zero_axis",
        "negative_mass",
        "impossible_inertia",
        "xacro",
        "xacro_undeclared",
        "not_xml",
        "not_robot",
        "duplicate_link",
        "ambiguous_tip",
        "no_moving_joint",
        "one_link",
        "moves_no_inertia",
        "too_many_joints",
        "huge_mass",
        "huge_length",
        "zero_mass_with_inertia",
        "limits_reversed",
        "no_links",
        "truncated",
        "truncated_in_tag",
        "empty_file",
        "several_problems",
    ]);
}

/// Loads `tests/bad/{name}.toml` and returns its one problem.
fn problem_of(name: &str) -> Problem {
    TOML.problem_of(name)
}

#[test]
fn problems_are_typed_with_row_and_field() {
    let problem = problem_of("misspelt_field");
    assert_eq!((problem.row, problem.field.as_str()), (Some(1), "aplha"));
    assert!(matches!(problem.kind, ProblemKind::Field(FieldProblem::Unknown { .. })));
    let location = problem.location.unwrap();
    assert_eq!((location.line, location.column, location.width), (11, 1, 5));

    let problem = problem_of("missing_mass");
    assert_eq!((problem.row, problem.field.as_str()), (Some(0), "link.mass"));
    assert!(matches!(problem.kind, ProblemKind::Field(FieldProblem::Missing)));

    let problem = problem_of("nan_in_array");
    assert_eq!((problem.row, problem.field.as_str()), (Some(1), "link.com"));
    assert!(matches!(problem.kind, ProblemKind::Value(ValueProblem::NotFinite(v)) if v.is_nan()));

    let problem = problem_of("inertia_triangle");
    assert!(matches!(problem.kind, ProblemKind::Value(ValueProblem::InertiaTriangle { .. })));

    let problem = problem_of("not_planar_revolute");
    assert_eq!(problem.row, Some(1));
    assert!(matches!(problem.kind, ProblemKind::Chain(ChainProblem::NotPlanar { .. })));

    let problem = problem_of("only_fixed_rows");
    assert!(matches!(problem.kind, ProblemKind::Chain(ChainProblem::NoJointVariable)));

    let problem = problem_of("binary_file");
    assert_eq!(problem.kind, ProblemKind::File(FileProblem::Binary { offset: 0, byte: 0x89, line: 1, column: 1 }));
}

/// The problems of `tests/bad/{name}.toml`, as (row, field) pairs, and how many more there were.
fn rows_and_fields(name: &str) -> (Vec<(Option<usize>, String)>, usize) {
    let (problems, more) = TOML.problems_in_file_order(name);
    (problems.into_iter().map(|p| (p.row, p.field)).collect(), more)
}

#[test]
fn every_problem_of_a_description_is_reported_in_file_order() {
    let pairs = |list: &[(Option<usize>, &str)]| -> Vec<(Option<usize>, String)> {
        list.iter().map(|(row, field)| (*row, (*field).to_owned())).collect()
    };
    let expected = [(None, "name"), (Some(0), "aplha"), (Some(1), "a"), (Some(1), "friction.viscous")];
    let expected = [&expected[..], &[(Some(2), "theta"), (Some(2), "link.mass")]].concat();
    assert_eq!(rows_and_fields("several_rows"), (pairs(&expected), 0));
    let expected = [(Some(0), "limits"), (Some(0), "armature"), (Some(0), "colour"), (Some(0), "link.com")];
    let expected = [&expected[..], &[(Some(0), "link.inertia")]].concat();
    assert_eq!(rows_and_fields("several_fields_one_row"), (pairs(&expected), 0));
    let expected = [(None, "convention"), (Some(1), "limits"), (Some(1), "friction.coulomb"), (Some(1), "armature")];
    assert_eq!(rows_and_fields("fixed_row_that_moves"), (pairs(&expected), 0));
}

/// Where a problem points: line, column and width of the caret.
fn place(problem: &Problem) -> (usize, usize, usize) {
    let location = problem.location.as_ref().expect("a located problem");
    (location.line, location.column, location.width)
}

/// The one problem of `tests/bad_urdf/{name}.urdf` that `is` describes (others may be reported
/// beside it), and where it points.
fn urdf_problem(name: &str, is: impl Fn(&UrdfProblem) -> bool) -> (UrdfProblem, (usize, usize, usize)) {
    let (problems, _) = URDF.problems_in_file_order(name);
    let mut found = problems.iter().filter_map(|problem| match &problem.kind {
        ProblemKind::Urdf(kind) if is(kind) => Some((kind.clone(), place(problem))),
        _ => None,
    });
    let first = found.next().unwrap_or_else(|| panic!("{name}: no such problem among {problems:?}"));
    assert!(found.next().is_none(), "{name}: reported twice: {problems:?}");
    first
}

#[test]
fn urdf_problems_are_typed_and_point_at_the_element() {
    let (problem, at) = urdf_problem("unknown_parent_link", |p| matches!(p, UrdfProblem::UnknownLink { .. }));
    let expected = UrdfProblem::UnknownLink {
        joint: "elbow".to_owned(),
        link: "uper_arm".to_owned(),
        suggestion: Some("upper_arm".to_owned()),
    };
    assert_eq!((problem, at), (expected, (26, 19, 8)));

    let (problem, at) = urdf_problem("missing_parent", |p| matches!(p, UrdfProblem::MissingElement { .. }));
    let expected = UrdfProblem::MissingElement { element: "joint `elbow`".to_owned(), child: "parent" };
    assert_eq!((problem, at), (expected, (25, 3, 6)));

    let (problem, at) = urdf_problem("two_parents", |p| matches!(p, UrdfProblem::TwoParents { .. }));
    let expected = UrdfProblem::TwoParents {
        link: "upper_arm".to_owned(),
        first: "shoulder".to_owned(),
        second: "elbow".to_owned(),
    };
    assert_eq!((problem, at), (expected, (27, 18, 9)));

    let (problem, _) = urdf_problem("cycle", |p| matches!(p, UrdfProblem::Cycle { .. }));
    let expected =
        UrdfProblem::Cycle { link: "upper_arm".to_owned(), joints: vec!["shoulder".to_owned(), "elbow".to_owned()] };
    assert_eq!(problem, expected);

    let (problem, at) = urdf_problem("two_roots", |p| matches!(p, UrdfProblem::Roots { .. }));
    let expected = UrdfProblem::Roots { roots: vec!["base_link".to_owned(), "tool_mount".to_owned()] };
    assert_eq!((problem, at), (expected, (11, 3, 5)));

    let (problem, at) = urdf_problem("unknown_joint_type", |p| matches!(p, UrdfProblem::UnknownJointType { .. }));
    let expected = UrdfProblem::UnknownJointType { joint: "elbow".to_owned(), found: "hinge".to_owned() };
    assert_eq!((problem, at), (expected, (25, 29, 5)));

    // At the type, or at the `<mimic>` element.
    for (name, kind, at_expected) in
        [("floating_on_chain", "floating", (25, 29, 8)), ("mimic_on_chain", "mimic", (31, 5, 6))]
    {
        let (problem, at) = urdf_problem(name, |p| matches!(p, UrdfProblem::Unsupported { .. }));
        assert!(
            matches!(&problem, UrdfProblem::Unsupported { joint, kind: what } if joint == "elbow" && what.contains(kind))
        );
        assert_eq!(at, at_expected, "{name}");
    }

    let is_value = |p: &UrdfProblem| matches!(p, UrdfProblem::Value { .. });
    let (problem, at) = urdf_problem("not_finite", is_value);
    assert!(matches!(problem, UrdfProblem::Value { problem: ValueProblem::NotFinite(v), .. } if v.is_nan()));
    assert_eq!(at, (28, 22, 3), "at the number that is not finite");
    let (problem, at) = urdf_problem("zero_axis", is_value);
    assert!(matches!(problem, UrdfProblem::Value { problem: ValueProblem::ZeroAxis, .. }));
    assert_eq!(at, (29, 16, 5));
    let (problem, at) = urdf_problem("negative_mass", is_value);
    assert!(matches!(problem, UrdfProblem::Value { problem: ValueProblem::NegativeMass(m), .. } if m == -1.0));
    assert_eq!(at, (14, 20, 4), "at the `value`");
    for name in ["huge_mass", "huge_length"] {
        let (problem, _) = urdf_problem(name, is_value);
        assert!(matches!(problem, UrdfProblem::Value { problem: ValueProblem::TooLarge { .. }, .. }), "{name}");
    }
    let (problem, at) = urdf_problem("impossible_inertia", is_value);
    assert!(matches!(problem, UrdfProblem::Value { problem: ValueProblem::InertiaTriangle { .. }, .. }));
    assert_eq!(at.0, 15);

    let (problem, at) = urdf_problem("not_numbers", |p| matches!(p, UrdfProblem::NotNumbers { .. }));
    let expected = UrdfProblem::NotNumbers {
        element: "`rpy` of joint `elbow`'s `<origin>`".to_owned(),
        expected: 3,
        found: "0 0".to_owned(),
    };
    assert_eq!((problem, at), (expected, (28, 32, 3)));

    let (problem, at) = urdf_problem("duplicate_link", |p| matches!(p, UrdfProblem::DuplicateName { .. }));
    assert_eq!((problem, at), (UrdfProblem::DuplicateName { what: "link", name: "upper_arm".to_owned() }, (11, 3, 5)));

    let (problem, at) =
        urdf_problem("ambiguous_tip", |p| matches!(p, UrdfProblem::Ends(EndsProblem::AmbiguousTip { .. })));
    let expected = UrdfProblem::Ends(EndsProblem::AmbiguousTip {
        base: "base_link".to_owned(),
        leaves: vec!["camera".to_owned(), "forearm".to_owned()],
    });
    assert_eq!((problem, at), (expected, (3, 3, 5)));

    for (name, line) in [("xacro", 3), ("xacro_undeclared", 3), ("xacro_expression", 28)] {
        let (_, at) = urdf_problem(name, |p| matches!(p, UrdfProblem::Xacro));
        assert_eq!(at.0, line, "{name}");
    }
    let (problem, at) = urdf_problem("not_robot", |p| matches!(p, UrdfProblem::NotRobot { .. }));
    assert_eq!((problem, at), (UrdfProblem::NotRobot { found: "model".to_owned() }, (2, 1, 6)));
    for name in ["not_xml", "mismatched_tag"] {
        urdf_problem(name, |p| matches!(p, UrdfProblem::NotXml(_)));
    }
    // At the end of the text, though the parser says its start.
    let (_, at) = urdf_problem("truncated", |p| matches!(p, UrdfProblem::Truncated));
    assert_eq!(at, (28, 40, 1));
    let (_, at) = urdf_problem("truncated_in_tag", |p| matches!(p, UrdfProblem::Truncated));
    assert_eq!(at, (25, 33, 1));
    let (_, at) = urdf_problem("no_links", |p| matches!(p, UrdfProblem::NoLinks));
    assert_eq!(at, (2, 1, 6));
}

#[test]
fn a_urdf_chain_that_cannot_move_is_a_chain_problem_naming_its_joint() {
    let names = |(first, second): (&str, &str)| (first.to_owned(), second.to_owned());
    let too_many = ChainProblem::TooManyJoints { joints: 25, max: 24 };
    let cases = [
        ("no_moving_joint", ChainProblem::NoJointVariable, "forearm", Some(("shoulder", "upper_arm")), (18, 3, 6)),
        ("one_link", ChainProblem::NoJointVariable, "base_link", None, (2, 1, 6)),
        ("moves_no_inertia", ChainProblem::MovesNoInertia, "forearm", Some(("elbow", "forearm")), (19, 3, 6)),
        ("too_many_joints", too_many, "link25", Some(("joint25", "link25")), (53, 3, 6)),
    ];
    for (name, problem, tip, joint, at) in cases {
        let found = URDF.problem_of(name);
        let found_at = place(&found);
        let ends = names(("base_link", tip));
        let expected = ProblemKind::Urdf(UrdfProblem::Chain { problem, ends, joint: joint.map(names) });
        assert_eq!((found.kind, found_at), (expected, at), "{name}");
    }
}

/// `tests/bad_urdf/{name}.urdf` loaded with `--inertia-warn`: its warnings, or its error, rendered
/// with the workspace prefix removed.
fn with_inertia_warn(name: &str) -> Result<Vec<String>, String> {
    let options = ReadOptions { inertia_warn: true, ..ReadOptions::default() };
    let prefix = format!("{}/", workspace().display());
    let relative = |text: String| text.replace(&prefix, "");
    match eomgen_codegen::read(&URDF.path(name), &options) {
        Ok(loaded) => Ok(loaded.warnings.iter().map(|warning| relative(warning.to_string())).collect()),
        Err(error) => Err(relative(error.to_string())),
    }
}

#[test]
fn inertia_warn_accepts_what_inertia_check_warn_accepts() {
    let warnings = with_inertia_warn("impossible_inertia").unwrap();
    let expected = URDF.expected("impossible_inertia");
    // The error's words as a warning, without the help's way to accept it.
    let expected = expected.replacen("error:", "warning:", 1);
    let expected = expected.split("; to use a vendor's model").next().unwrap();
    assert_eq!(warnings, [expected]);
    let warnings = with_inertia_warn("zero_mass_with_inertia").unwrap();
    assert!(warnings.len() == 1 && warnings[0].starts_with("warning: `value` of link `forearm`"), "{warnings:?}");
    // A negative principal moment is no body at all.
    let error = with_inertia_warn("not_positive_inertia").unwrap_err();
    assert_eq!(format!("{error}\n"), URDF.expected("not_positive_inertia"));
}

#[test]
fn a_urdf_angle_that_reads_as_degrees_is_warned_about() {
    let temp = TempDir::new("urdf-degrees");
    let valid = fs::read_to_string(URDF.path("huge_mass")).unwrap().replace("1e30", "1.0");
    let source = valid.replace(r#"<origin xyz="0.5 0 0" rpy="0 0 0"/>"#, r#"<origin xyz="0.5 0 0" rpy="0 0 90"/>"#);
    let source = source.replace(r#"lower="-2.5" upper="2.5""#, r#"lower="-180" upper="180""#);
    assert_ne!(source, valid);
    let path = temp.0.join("degrees.urdf");
    fs::write(&path, source).unwrap();
    let loaded =
        eomgen_codegen::read(&path, &Default::default()).map(eomgen_codegen::Loaded::without_accepted).unwrap();
    let rendered: Vec<String> = loaded.warnings.iter().map(|warning| warning.to_string()).collect();
    let seen: Vec<(&str, (usize, usize, usize))> = rendered
        .iter()
        .zip(&loaded.warnings)
        .map(|(text, warning)| (text.lines().next().unwrap(), place(&warning.problem)))
        .collect();
    let expected = [
        ("warning: `rpy` of joint `elbow`'s `<origin>` is read as 90 rad; did you mean 90°?", (28, 36, 2)),
        ("warning: `lower` of joint `elbow`'s `<limit>` is read as -180 rad; did you mean -180°?", (30, 19, 4)),
        ("warning: `upper` of joint `elbow`'s `<limit>` is read as 180 rad; did you mean 180°?", (30, 32, 3)),
    ];
    assert_eq!(seen, expected);
    let help = "= help: a URDF's angles are in radians: 90° is `1.5707963267948966`";
    assert!(rendered[0].ends_with(help), "{}", rendered[0]);
}

#[test]
fn every_problem_of_a_urdf_is_reported_in_file_order() {
    let (problems, more) = URDF.problems_in_file_order("several_problems");
    assert_eq!(more, 0);
    let values: Vec<(usize, &str)> = problems
        .iter()
        .filter_map(|problem| match &problem.kind {
            ProblemKind::Urdf(UrdfProblem::Value { element, .. } | UrdfProblem::NotNumbers { element, .. }) => {
                Some((place(problem).0, element.as_str()))
            }
            _ => None,
        })
        .collect();
    let expected = [
        (14, "`value` of link `forearm`'s `<inertial>`'s `<mass>`"),
        (21, "`xyz` of joint `shoulder`'s `<origin>`"),
        (29, "joint `elbow`'s `<axis>`"),
    ];
    assert_eq!(values, expected);
}

#[test]
fn at_most_max_problems_are_kept_and_the_rest_counted() {
    let (problems, more) = rows_and_fields("too_many_problems");
    assert_eq!(problems.len(), eomgen_codegen::MAX_PROBLEMS);
    assert_eq!(problems[19], (Some(19), "a".to_owned()));
    assert_eq!(more, 30 - eomgen_codegen::MAX_PROBLEMS);
}

#[test]
fn a_misspelt_required_field_is_not_also_reported_missing() {
    let (problems, _) = rows_and_fields("misspelt_top_field");
    assert_eq!(problems, [(None, "convension".to_owned())]);
}

/// A fresh directory under the system's temporary directory, removed on drop.
struct TempDir(PathBuf);

impl TempDir {
    fn new(name: &str) -> TempDir {
        let dir = std::env::temp_dir().join(format!("eomgen-{name}-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        TempDir(dir)
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = fs::remove_dir_all(&self.0);
    }
}

#[test]
fn a_directory_is_not_a_description() {
    let temp = TempDir::new("directory");
    let dir = temp.0.join("arm.toml");
    fs::create_dir(&dir).unwrap();
    let error = eomgen_codegen::load(&dir).unwrap_err();
    assert!(matches!(error.problems(), [Problem { kind: ProblemKind::File(FileProblem::Directory), .. }]), "{error:?}");
    let expected = format!(
        "error: `{0}` is a directory\n --> {0}\n  = help: give the path of a robot description \
         file, e.g. robots/arm.toml",
        dir.display()
    );
    assert_eq!(error.to_string(), expected);
}

#[test]
fn a_missing_file_is_an_io_error() {
    let temp = TempDir::new("missing");
    let missing = temp.0.join("no_such_robot.toml");
    let error = eomgen_codegen::load(&missing).unwrap_err();
    assert!(matches!(&error, Error::Io { source, .. } if source.kind() == std::io::ErrorKind::NotFound));
    assert_eq!(
        error.to_string(),
        format!("error: cannot read `{0}`: No such file or directory\n --> {0}", missing.display())
    );
}

/// Runs `eomgen` in the workspace root.
fn eomgen(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_eomgen")).args(args).current_dir(workspace()).output().unwrap()
}

/// `eomgen check` on each of `names` of `corpus` prints its expected error to stderr and exits 1.
fn check_cli(corpus: Corpus, names: &[&str]) {
    for name in names {
        let output = eomgen(&["check", &corpus.relative(name)]);
        assert_eq!(output.status.code(), Some(1), "{name}: {output:?}");
        assert!(output.stdout.is_empty(), "{name}: printed to stdout: {output:?}");
        assert_eq!(String::from_utf8_lossy(&output.stderr), corpus.expected(name), "{name}");
    }
}

#[test]
fn the_cli_prints_the_rendered_error_and_exits_1() {
    check_cli(TOML, &["misspelt_field", "not_planar_prismatic", "binary_file", "inertia_not_psd", "several_rows"]);
}

#[test]
fn the_cli_prints_a_urdf_error_and_exits_1() {
    check_cli(URDF, &["unknown_parent_link", "xacro", "moves_no_inertia", "several_problems"]);
}

#[test]
fn the_cli_reports_a_missing_file_and_exits_1() {
    let output = eomgen(&["check", "tests/bad/no_such_robot.toml"]);
    assert_eq!(output.status.code(), Some(1), "{output:?}");
    assert_eq!(
        String::from_utf8_lossy(&output.stderr),
        "error: cannot read `tests/bad/no_such_robot.toml`: No such file or directory\n --> \
         tests/bad/no_such_robot.toml\n"
    );
    let output = eomgen(&["eval", "tests/bad/nan.toml", "--q", "0,0,0"]);
    assert_eq!(output.status.code(), Some(1), "{output:?}");
    assert!(String::from_utf8_lossy(&output.stderr).starts_with("error: `alpha` of joint 2"));
}

/// A base and a tip that bound no chain: the other way round, or on two branches (the camera
/// hangs from `base_link`, the forearm below the upper arm), each said as what it is.
#[test]
fn a_base_and_a_tip_on_two_branches_are_said_to_be() {
    let path = workspace().join("tests/bad_urdf/ambiguous_tip.urdf");
    let rendered = |base: &str, tip: &str| {
        let options = ReadOptions { base: Some(base.to_owned()), tip: Some(tip.to_owned()), ..ReadOptions::default() };
        let error = eomgen_codegen::read(&path, &options).expect_err("no chain");
        let problem = match error.problems() {
            [problem] => problem.kind.clone(),
            problems => panic!("{base} → {tip}: {problems:?}"),
        };
        (problem, error.to_string())
    };
    let (problem, text) = rendered("camera", "forearm");
    let above_both = Some("base_link".to_owned());
    let expected =
        UrdfProblem::Ends(EndsProblem::NotBelow { base: "camera".to_owned(), tip: "forearm".to_owned(), above_both });
    assert_eq!(problem, ProblemKind::Urdf(expected));
    assert!(text.contains("links `camera` and `forearm` are on different branches below link `base_link`"), "{text}");
    assert!(text.contains("give a base that `forearm` hangs below, `base_link` or a link above it"), "{text}");
    let (problem, text) = rendered("forearm", "upper_arm");
    let expected = UrdfProblem::Ends(EndsProblem::NotBelow {
        base: "forearm".to_owned(),
        tip: "upper_arm".to_owned(),
        above_both: None,
    });
    assert_eq!(problem, ProblemKind::Urdf(expected));
    assert!(text.contains("is it the other way round?"), "{text}");
}
