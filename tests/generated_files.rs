//! `generated/` holds the emitted code of every bundled robot, checked in for reading; one test
//! fails when a file there differs from a fresh generation, or is missing, or is extra, another
//! when a sum in it adds a term and subtracts it again.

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
        let fresh =
            eomgen_codegen::generate(&chain, robot, eomgen_codegen::Scalar::F64, eomgen_codegen::Selection::ALL);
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

/// The top-level terms of a sum as written, each with its sign: `a - (b + c) + d * e` is
/// `+a`, `-(b + c)`, `+d * e`.
fn signed_terms(expression: &str) -> Vec<(bool, String)> {
    let mut terms = Vec::new();
    let (mut depth, mut positive, mut term) = (0_i32, true, String::new());
    let mut previous = ' ';
    for c in expression.chars() {
        match c {
            '(' | '[' => depth += 1,
            ')' | ']' => depth -= 1,
            '+' | '-' if depth == 0 && (term.trim().is_empty() || previous == ' ') => {
                if !term.trim().is_empty() {
                    terms.push((positive, term.trim().to_owned()));
                    positive = true;
                }
                if c == '-' {
                    positive = !positive;
                }
                term.clear();
                previous = c;
                continue;
            }
            _ => {}
        }
        term.push(c);
        previous = c;
    }
    if !term.trim().is_empty() {
        terms.push((positive, term.trim().to_owned()));
    }
    terms
}

/// No generated expression adds a term and subtracts it again (`-t3 - t4 + t3 + t4`, which the
/// graph once left in the PUMA's Coriolis matrix): terms that cancel are cancelled before
/// emission.
#[test]
fn no_generated_sum_adds_and_subtracts_the_same_term() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut cancelling = Vec::new();
    let mut sums = 0;
    for robot in common::bundled_robots() {
        let chain = eomgen_codegen::load(&robot).unwrap_or_else(|e| panic!("{e}"));
        let file = format!("{}.rs", chain.name);
        let code = std::fs::read_to_string(root.join("generated").join(&file)).expect("generated module");
        for statement in code.split("let ").skip(1) {
            let Some((name, rest)) = statement.split_once(" = ") else { continue };
            if !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
                continue;
            }
            let Some((expression, _)) = rest.split_once(';') else { continue };
            let terms = signed_terms(&expression.replace('\n', " "));
            sums += usize::from(terms.len() > 1);
            let pair = terms.iter().find(|(sign, term)| terms.iter().any(|(s, t)| s != sign && t == term));
            if let Some((_, term)) = pair {
                cancelling.push(format!("generated/{file}: {name} = {} (`{term}`)", expression.trim()));
            }
        }
    }
    println!("{sums} sums of two terms or more read, {} with a term that cancels", cancelling.len());
    assert!(sums > 1000, "the sums were not found: {sums}");
    assert!(cancelling.is_empty(), "terms that cancel:\n{}", cancelling.join("\n"));
}

/// BENCHMARKS.md §12's table (written by `scripts/module-cost.sh`) gives each 6- or 7-joint
/// bundled robot's module size with every function and with the `core` group: every row's
/// byte count is what the generator writes now, and every such robot has both rows.
#[test]
fn benchmarks_module_sizes_are_current() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(root.join("BENCHMARKS.md")).expect("BENCHMARKS.md");
    let (_, table) = text.split_once("<!-- module-cost:begin -->\n").expect("the module-cost markers");
    let (table, _) = table.split_once("<!-- module-cost:end -->").expect("the end marker");
    let rows: Vec<Vec<&str>> = table
        .lines()
        .skip(2)
        .map(|line| line.trim_matches('|').split('|').map(|cell| cell.trim().trim_matches('`')).collect())
        .collect();
    let mut stale = Vec::new();
    let mut expected_rows = 0;
    for robot in common::bundled_robots() {
        let chain = eomgen_codegen::load(&robot).unwrap_or_else(|e| panic!("{e}"));
        if !(6..=7).contains(&chain.dof()) {
            continue;
        }
        for functions in ["all", "core"] {
            expected_rows += 1;
            let selection = eomgen_codegen::selection(&[functions]).expect("a group");
            let bytes = eomgen_codegen::generate(&chain, &robot, eomgen_codegen::Scalar::F64, selection).len();
            let row =
                rows.iter().find(|row| row.first() == Some(&chain.name.as_str()) && row.get(2) == Some(&functions));
            match row.and_then(|row| row.get(3)) {
                Some(written) if *written == bytes.to_string() => {}
                written => stale.push(format!("{} {functions}: {written:?} written, {bytes} now", chain.name)),
            }
        }
    }
    assert!(
        stale.is_empty() && rows.len() == expected_rows,
        "BENCHMARKS.md §12 is stale ({} rows for {expected_rows}): {}\nrefresh it with: bash scripts/module-cost.sh",
        rows.len(),
        stale.join("; ")
    );
}
