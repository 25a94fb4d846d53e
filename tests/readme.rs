//! The README's code, held to the code: its quick start (the robot, the manifest, the build script
//! and the control-loop call) built and run as a user's crate and compared with the reference,
//! and its picture of the generated code what the generator writes and `eomgen equations`
//! prints. (Its commands are run by `codegen/tests/command_line.rs`, which has the binary.)

mod common;

use std::path::Path;

use common::{run, users_cargo};
use eomgen_codegen::internal::{Model, Notation, equations};
use eomgen_runtime::reference;

fn readme() -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("README.md")).expect("README.md")
}

/// The README's fenced blocks of `language`, each its text without the fences.
fn blocks(readme: &str, language: &str) -> Vec<String> {
    let mut found = Vec::new();
    let mut lines = readme.lines();
    let opening = format!("```{language}");
    while let Some(line) = lines.next() {
        if line == opening {
            let body: Vec<&str> = lines.by_ref().take_while(|line| *line != "```").collect();
            found.push(body.join("\n") + "\n");
        }
    }
    found
}

/// The one block of `language` whose first line is `first`.
fn block(readme: &str, language: &str, first: &str) -> String {
    let mut matching = blocks(readme, language).into_iter().filter(|block| block.lines().next() == Some(first));
    let found = matching.next().unwrap_or_else(|| panic!("the README has no ```{language} block starting `{first}`"));
    assert!(matching.next().is_none(), "the README has two blocks starting `{first}`");
    found
}

#[test]
fn the_quick_start_builds_a_crate_whose_control_step_is_the_inverse_dynamics() {
    let workspace = Path::new(env!("CARGO_MANIFEST_DIR"));
    let text = readme();
    let robot = block(&text, "toml", "# robots/arm.toml");
    let manifest = block(&text, "toml", "# Cargo.toml");
    let build = block(&text, "rust", "// build.rs");
    let library = block(&text, "rust", "// src/lib.rs");

    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("readme_user");
    let _ = std::fs::remove_dir_all(&dir);
    for folder in ["robots", "src", "examples"] {
        std::fs::create_dir_all(dir.join(folder)).expect("the crate's folders");
    }
    let path = |p: &str| workspace.join(p).display().to_string();
    let manifest = manifest
        .replace("\"…/runtime\"", &format!("{:?}", path("runtime")))
        .replace("\"…/codegen\"", &format!("{:?}", path("codegen")));
    assert!(!manifest.contains('…'), "a path of the README's manifest was not replaced:\n{manifest}");
    let manifest =
        format!("[package]\nname = \"user\"\nversion = \"0.0.0\"\nedition = \"2024\"\n\n{manifest}\n[workspace]\n");
    std::fs::write(dir.join("Cargo.toml"), manifest).expect("manifest");
    std::fs::copy(workspace.join("Cargo.lock"), dir.join("Cargo.lock")).expect("lock file");
    std::fs::write(dir.join("robots/arm.toml"), &robot).expect("robot");
    std::fs::write(dir.join("build.rs"), &build).expect("build script");
    std::fs::write(dir.join("src/lib.rs"), &library).expect("library");

    let chain = eomgen_codegen::parse(&robot, Path::new("arm.toml")).unwrap_or_else(|e| panic!("{e}"));
    let n = chain.dof();
    let (q, qd, qdd): (Vec<f64>, Vec<f64>, Vec<f64>) =
        ((0..n).map(|j| [0.3, -0.1, 0.5][j % 3]).collect(), vec![0.7; n], (0..n).map(|j| 1.0 + j as f64).collect());
    std::fs::write(
        dir.join("examples/step.rs"),
        format!("fn main() {{\n    println!(\"{{:?}}\", user::control_step(&{q:?}, &{qd:?}, &{qdd:?}));\n}}\n"),
    )
    .expect("example");

    // tests/build_script.rs builds a user crate of the same dependencies: one of them compiles them.
    let target = Path::new(env!("CARGO_TARGET_TMPDIR")).join("build_script_user/target");
    run(&mut users_cargo(
        &dir,
        &target,
        &["clippy", "--quiet", "--lib", "--", "-D", "warnings", "-W", "clippy::pedantic"],
    ));
    let stdout = run(&mut users_cargo(&dir, &target, &["run", "--quiet", "--example", "step"]));
    let tau: Vec<f64> = stdout
        .trim()
        .trim_matches(|c| c == '[' || c == ']')
        .split(", ")
        .map(|v| v.parse().expect("a number"))
        .collect();
    let expected = reference::inverse_dynamics(&chain, &q, &qd, &qdd);
    let mut worst: f64 = 0.0;
    for (got, expected) in tau.iter().zip(expected.iter()) {
        approx::assert_relative_eq!(*got, *expected, epsilon = 1e-12, max_relative = 1e-12);
        worst = worst.max((got - expected).abs());
    }
    assert_eq!(tau.len(), n);
    println!("README quick start: control_step is the reference's inverse dynamics (worst {worst:.1e} N·m)");
}

/// The README's picture: its functions are the generated module's, to the character, and its
/// equations lines that `eomgen equations` prints.
#[test]
fn the_picture_is_what_the_generator_writes_and_prints() {
    let workspace = Path::new(env!("CARGO_MANIFEST_DIR"));
    let text = readme();
    let module = std::fs::read_to_string(workspace.join("generated/paper_2dof.rs")).expect("generated/paper_2dof.rs");
    let code = block(&text, "rust", "pub fn mass_matrix(q: &[f64; DOF]) -> [[f64; DOF]; DOF] {");
    for function in code.split("\n\n") {
        let function = function.trim_end().to_owned() + "\n";
        assert!(module.contains(&function), "generated/paper_2dof.rs has no\n{function}");
    }
    let chain = eomgen_codegen::load(&workspace.join("robots/paper_2dof.toml")).unwrap_or_else(|e| panic!("{e}"));
    let printed = equations(&Model::derive(&chain), Notation::Text);
    let shown = block(&text, "text", "M11 = 0.000486297 + 0.000290519 cos(q2)");
    for line in shown.lines() {
        assert!(
            printed.lines().any(|printed| printed.trim() == line),
            "`eomgen equations` prints no `{line}`:\n{printed}"
        );
    }
}
