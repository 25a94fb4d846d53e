//! `generated/` holds the emitted code of every bundled robot, checked in for reading; this
//! test fails when a file there differs from a fresh generation, or is missing, or is extra.

mod common;

use std::path::Path;

const REFRESH: &str = "cargo run -p eomgen-codegen -- generate robots/*.toml --out-dir generated";

#[test]
fn generated_files_are_fresh() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let robots = common::bundled_robots();
    let mut stale = Vec::new();
    let mut expected_files = Vec::new();
    for robot in &robots {
        let chain = eomgen_codegen::load(robot).unwrap_or_else(|e| panic!("{e}"));
        let fresh = eomgen_codegen::generate(&chain, robot, eomgen_codegen::Scalar::F64);
        let file = format!("{}.rs", chain.name);
        let checked_in = std::fs::read_to_string(root.join("generated").join(&file)).unwrap_or_default();
        if checked_in != fresh {
            stale.push(format!("generated/{file}"));
        }
        expected_files.push(file);
    }
    let extra: Vec<String> = std::fs::read_dir(root.join("generated"))
        .expect("generated/ exists")
        .map(|entry| entry.expect("readable entry").file_name().to_string_lossy().into_owned())
        .filter(|name| !expected_files.contains(name))
        .collect();
    assert!(stale.is_empty(), "stale or missing: {}\nrefresh them with:\n    {REFRESH}", stale.join(", "));
    assert!(extra.is_empty(), "generated/ has files no description produces: {}", extra.join(", "));
}
