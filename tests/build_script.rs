//! End to end, the way the README tells users: a temporary crate whose `build.rs` is three lines,
//! `#![no_std]`, depending on `eomgen-runtime` without its `std` feature, generating a random
//! planar chain and a random spatial one in `f64` and in `f32`, and modules of some functions only
//! (`Config::functions`); built with clippy denying warnings,
//! `pedantic` included, documented with rustdoc denying warnings, then run, and its numbers
//! compared with the reference. And the same manifest's dependency tree: the generator without
//! the command line's dependencies.

mod common;

use std::path::Path;
use std::process::Command;

use common::{random_chain, random_spatial_chain, random_state, run, to_toml, users_cargo};
use eomgen_runtime::reference;
use rand::SeedableRng;
use rand::rngs::SmallRng;

/// The README's manifest of a user crate, the paths made absolute: the runtime without `std`,
/// the generator without its command line.
fn users_manifest(workspace: &Path) -> String {
    let path = |p: &str| workspace.join(p).display().to_string();
    format!(
        "[package]\nname = \"user\"\nversion = \"0.0.0\"\nedition = \"2024\"\n\n\
         [dependencies]\neomgen-runtime = {{ path = {:?}, default-features = false }}\n\n\
         [build-dependencies]\neomgen-codegen = {{ path = {:?}, default-features = false }}\n\n[workspace]\n",
        path("runtime"),
        path("codegen")
    )
}

#[test]
fn a_users_build_script_generates_no_std_code_that_runs() {
    let workspace = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("build_script_user");
    let _ = std::fs::remove_dir_all(dir.join("src"));
    std::fs::create_dir_all(dir.join("src")).expect("temporary crate folder");
    std::fs::create_dir_all(dir.join("examples")).expect("examples folder");

    let mut rng = SmallRng::seed_from_u64(0x5eed_0005);
    let at_least_3 = |chains: fn(&mut SmallRng) -> eomgen_runtime::chain::Chain, rng: &mut SmallRng| loop {
        let chain = chains(rng);
        if chain.dof() >= 3 {
            break chain;
        }
    };
    let mut robots = Vec::new();
    for (name, chains) in
        [("random", (|rng| random_chain(rng)) as fn(&mut SmallRng) -> _), ("spatial", |rng| random_spatial_chain(rng))]
    {
        let mut chain = at_least_3(chains, &mut rng);
        chain.name = name.to_owned();
        let state = random_state(&mut rng, chain.dof());
        std::fs::write(dir.join(format!("{name}.toml")), to_toml(&chain)).expect("description written");
        robots.push((chain, state));
    }
    std::fs::copy(workspace.join("Cargo.lock"), dir.join("Cargo.lock")).expect("lock file copied");
    std::fs::write(dir.join("Cargo.toml"), users_manifest(workspace)).expect("manifest written");
    std::fs::write(
        dir.join("build.rs"),
        "fn main() {\n    eomgen_codegen::Config::new().robot(\"random.toml\").robot(\"spatial.toml\").generate_or_exit();\n    \
         let f32_dir = std::path::Path::new(&std::env::var(\"OUT_DIR\").unwrap()).join(\"f32\");\n    \
         eomgen_codegen::Config::new().robot(\"random.toml\").robot(\"spatial.toml\").scalar(eomgen_codegen::Scalar::F32).out_dir(&f32_dir).generate_or_exit();\n    \
         eomgen_codegen::Config::new().robot(\"random.toml\").functions([\"core\"]).file_suffix(\"_core\").generate_or_exit();\n    \
         eomgen_codegen::Config::new().robot(\"spatial.toml\").functions([\"gravity\", \"regressor\"]).scalar(eomgen_codegen::Scalar::F32).file_suffix(\"_some\").out_dir(&f32_dir).generate_or_exit();\n}\n",
    )
    .expect("build script written");
    std::fs::write(
        dir.join("src/lib.rs"),
        "#![no_std]\n#![warn(clippy::pedantic)]\n\npub mod random {\n    eomgen_runtime::include_robot!(\"random\");\n}\n\n\
         pub mod random_f32 {\n    include!(concat!(env!(\"OUT_DIR\"), \"/f32/random.rs\"));\n}\n\n\
         pub mod spatial {\n    eomgen_runtime::include_robot!(\"spatial\");\n}\n\n\
         pub mod spatial_f32 {\n    include!(concat!(env!(\"OUT_DIR\"), \"/f32/spatial.rs\"));\n}\n\n\
         pub mod random_core {\n    eomgen_runtime::include_robot!(\"random_core\");\n}\n\n\
         pub mod spatial_some {\n    include!(concat!(env!(\"OUT_DIR\"), \"/f32/spatial_some.rs\"));\n}\n",
    )
    .expect("library written");
    let calls: String = robots
        .iter()
        .map(|(chain, (q, qd, qdd))| {
            let f32s = |v: &[f64]| v.iter().map(|&x| x as f32).collect::<Vec<_>>();
            format!(
                "    println!(\"{{:?}}\", user::{name}::inverse_dynamics(&{q:?}, &{qd:?}, &{qdd:?}));\n    \
                 println!(\"{{:?}}\", user::{name}_f32::inverse_dynamics(&{:?}, &{:?}, &{:?}));\n",
                f32s(q),
                f32s(qd),
                f32s(qdd),
                name = chain.name
            )
        })
        .collect();
    // The modules of some functions: the core's through its `Dynamics` implementation, the
    // other's gravity, which is all it has of the dynamics.
    let [(random, (q, qd, qdd)), (spatial, (q_spatial, _, _))] = robots.as_slice() else { unreachable!() };
    let q_f32: Vec<f32> = q_spatial.iter().map(|&x| x as f32).collect();
    let calls = format!(
        "{calls}    println!(\"{{:?}}\", <user::{random}_core::Random as eomgen_runtime::Dynamics<{{ user::{random}_core::DOF }}>>::inverse_dynamics(&{q:?}, &{qd:?}, &{qdd:?}));\n    \
         println!(\"{{:?}}\", user::{spatial}_some::gravity(&{q_f32:?}));\n",
        random = random.name,
        spatial = spatial.name,
    );
    std::fs::write(dir.join("examples/run.rs"), format!("fn main() {{\n{calls}}}\n")).expect("example written");

    let target = dir.join("target");
    run(&mut users_cargo(&dir, &target, &["clippy", "--quiet", "--all-targets", "--", "-D", "warnings"]));
    // A user documenting their crate with warnings denied sees none from the generated modules.
    run(users_cargo(&dir, &target, &["doc", "--quiet", "--no-deps"]).env("RUSTDOCFLAGS", "-D warnings"));
    let stdout = run(&mut users_cargo(&dir, &target, &["run", "--quiet", "--example", "run"]));
    let parse = |line: &str| -> Vec<f64> {
        line.trim_matches(|c| c == '[' || c == ']').split(", ").map(|v| v.parse().expect("a number")).collect()
    };
    let mut lines = stdout.lines();
    for (chain, (q, qd, qdd)) in &robots {
        let (tau, tau32) = (parse(lines.next().expect("f64 line")), parse(lines.next().expect("f32 line")));
        let expected = reference::inverse_dynamics(chain, q, qd, qdd);
        let mut worst64: f64 = 0.0;
        let mut worst32: f64 = 0.0;
        for i in 0..chain.dof() {
            approx::assert_relative_eq!(tau[i], expected[i], epsilon = 1e-10, max_relative = 1e-10);
            // f32 carries ~7 digits; the error grows with the magnitude of the terms.
            approx::assert_relative_eq!(tau32[i], expected[i], epsilon = 2e-3, max_relative = 2e-3);
            worst64 = worst64.max((tau[i] - expected[i]).abs());
            worst32 = worst32.max((tau32[i] - expected[i]).abs());
        }
        println!(
            "user crate, {} ({} joints, {} API): worst |τ − reference| f64 {worst64:.2e}, f32 {worst32:.2e}",
            chain.name,
            chain.dof(),
            chain.api.name()
        );
    }
    // The core module computes what the whole one does, to the bit: the same graphs.
    let tau_core = parse(lines.next().expect("core line"));
    let (random_chain, (q, qd, qdd)) = &robots[0];
    let expected = reference::inverse_dynamics(random_chain, q, qd, qdd);
    for (core, expected) in tau_core.iter().zip(&expected) {
        approx::assert_relative_eq!(*core, *expected, epsilon = 1e-10, max_relative = 1e-10);
    }
    let g32 = parse(lines.next().expect("gravity line"));
    let (spatial_chain, (q, _, _)) = &robots[1];
    let zeros = vec![0.0; spatial_chain.dof()];
    let expected = reference::inverse_dynamics(spatial_chain, q, &zeros, &zeros);
    let mut worst: f64 = 0.0;
    for (g, expected) in g32.iter().zip(&expected) {
        approx::assert_relative_eq!(*g, *expected, epsilon = 2e-3, max_relative = 2e-3);
        worst = worst.max((g - expected).abs());
    }
    println!("user crate, modules of some functions: core τ and f32 gravity as the reference's (worst {worst:.2e})");
}

/// With the README's `default-features = false`, a build script user compiles the generator
/// alone: nothing that only the `eomgen` command line uses (its `cli` feature: clap and
/// serde_json) is in the user crate's dependency tree, resolved offline from the workspace's lock.
#[test]
fn a_users_build_script_compiles_the_generator_without_the_command_line() {
    let workspace = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("build_script_tree");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("src")).expect("temporary crate folder");
    std::fs::write(dir.join("src/lib.rs"), "#![no_std]\n").expect("library written");
    std::fs::copy(workspace.join("Cargo.lock"), dir.join("Cargo.lock")).expect("lock file copied");
    std::fs::write(dir.join("Cargo.toml"), users_manifest(workspace)).expect("manifest written");

    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let tree = run(Command::new(&cargo)
        .args(["tree", "--offline", "--edges", "normal,build", "--prefix", "none", "--format", "{p}"])
        .current_dir(&dir));
    let crates: Vec<&str> = tree.lines().filter_map(|line| line.split(' ').next()).collect();
    assert!(crates.contains(&"eomgen-codegen"), "the tree has no eomgen-codegen:\n{tree}");
    let command_line_only: Vec<&str> =
        crates.iter().copied().filter(|name| name.starts_with("clap") || *name == "serde_json").collect();
    assert!(
        command_line_only.is_empty(),
        "a build script user compiles the command line's dependencies {command_line_only:?}:\n{tree}"
    );
}
