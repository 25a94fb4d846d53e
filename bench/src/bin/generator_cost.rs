//! The generator's cost as the chain grows: for the planar revolute chains of N = 1 … MAX
//! (`src/chains.rs`), the wall-clock time of `eomgen_codegen::generate` (derivation and
//! emission), the emitted lines, the operation counts of each function, and the time `rustc -O`
//! takes to compile the emitted module.
//!
//! ```text
//! cargo run --release -p eomgen-bench --bin generator_cost -- [MAX]      # MAX defaults to 20
//! ```
//!
//! The compile time is of `rustc --edition 2024 --crate-type lib -O` on a file holding the module,
//! against an `eomgen-runtime` built once (untimed) in a scratch crate under the system's temp
//! folder. Rows print as they finish.

use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, exit};
use std::time::Instant;

use eomgen_bench::{FUNCTIONS, chains};
use eomgen_codegen::Scalar;
use eomgen_codegen::internal::Model;

fn main() {
    let max: usize = std::env::args().nth(1).map_or(20, |arg| {
        arg.parse().unwrap_or_else(|_| {
            eprintln!("usage: generator_cost [MAX]");
            exit(2)
        })
    });
    let scratch = std::env::temp_dir().join("eomgen-generator-cost");
    let runtime = runtime_rlib(&scratch);

    let names: Vec<&str> = FUNCTIONS.iter().map(|entry| entry.name()).collect();
    println!("| N | generate (ms) | lines | rustc -O (s) | {} |", names.join(" | "));
    println!("|{}", "---|".repeat(4 + FUNCTIONS.len()));
    for n in 1..=max {
        let chain = chains::planar_chain(n);
        let start = Instant::now();
        let source = eomgen_codegen::generate(
            &chain,
            Path::new(&format!("{}.toml", chain.name)),
            Scalar::F64,
            eomgen_codegen::Selection::ALL,
        );
        let generate_ms = start.elapsed().as_secs_f64() * 1e3;
        let lines = source.lines().count();

        let model = Model::derive(&chain);
        let counts: Vec<String> = FUNCTIONS
            .iter()
            .map(|entry| {
                let c = entry.lower(&model).op_count();
                format!("{}/{}/{}/{}", c.mul, c.add, c.div, c.trig)
            })
            .collect();

        let file = scratch.join(format!("{}.rs", chain.name));
        write(&file, &format!("pub mod {} {{\n{source}\n}}\n", chain.name));
        let start = Instant::now();
        let status = Command::new("rustc")
            .args(["--edition", "2024", "--crate-type", "lib", "-O", "--crate-name", &chain.name])
            .arg("--extern")
            .arg(format!("eomgen_runtime={}", runtime.rlib.display()))
            .arg("-L")
            .arg(format!("dependency={}", runtime.deps.display()))
            .arg("--out-dir")
            .arg(scratch.join("out"))
            .arg(&file)
            .status()
            .unwrap_or_else(|e| fail(&format!("cannot run rustc: {e}")));
        if !status.success() {
            fail(&format!("rustc failed on {}", file.display()));
        }
        let compile_s = start.elapsed().as_secs_f64();
        println!("| {n} | {generate_ms:.1} | {lines} | {compile_s:.2} | {} |", counts.join(" | "));
        let _ = std::io::stdout().flush();
    }
    println!("\nOperation counts are mul/add/div/trig (`OpCount`; trig counts sin_cos, sin, cos, atan2 calls).");
}

struct Runtime {
    rlib: PathBuf,
    deps: PathBuf,
}

/// Builds `eomgen-runtime` (release, default features) in a scratch crate and finds its rlib.
fn runtime_rlib(scratch: &Path) -> Runtime {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap_or_else(|| fail("bench/ has no parent"));
    let runtime = root.join("runtime");
    write(
        &scratch.join("Cargo.toml"),
        &format!(
            "[package]\nname = \"generator-cost-scratch\"\nversion = \"0.0.0\"\nedition = \"2024\"\npublish = false\n\n\
             [dependencies]\neomgen-runtime = {{ path = {:?} }}\n\n[workspace]\n",
            runtime.display().to_string()
        ),
    );
    write(&scratch.join("src/lib.rs"), "pub use eomgen_runtime;\n");
    let _ = std::fs::copy(root.join("Cargo.lock"), scratch.join("Cargo.lock"));
    let target = scratch.join("target");
    let status = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_owned()))
        .args(["build", "--release", "-q", "--manifest-path"])
        .arg(scratch.join("Cargo.toml"))
        .env("CARGO_TARGET_DIR", &target)
        .status()
        .unwrap_or_else(|e| fail(&format!("cannot run cargo: {e}")));
    if !status.success() {
        fail("building eomgen-runtime in the scratch crate failed");
    }
    let deps = target.join("release/deps");
    let rlib = std::fs::read_dir(&deps)
        .unwrap_or_else(|e| fail(&format!("{}: {e}", deps.display())))
        .filter_map(|entry| entry.ok().map(|e| e.path()))
        .filter(|path| {
            path.file_name().is_some_and(|name| {
                let name = name.to_string_lossy();
                name.starts_with("libeomgen_runtime-") && name.ends_with(".rlib")
            })
        })
        .max_by_key(|path| std::fs::metadata(path).and_then(|m| m.modified()).ok())
        .unwrap_or_else(|| fail(&format!("no libeomgen_runtime-*.rlib in {}", deps.display())));
    Runtime { rlib, deps }
}

fn write(path: &Path, contents: &str) {
    if let Some(parent) = path.parent() {
        let _ = std::fs::create_dir_all(parent);
    }
    std::fs::write(path, contents).unwrap_or_else(|e| fail(&format!("{}: {e}", path.display())));
}

fn fail(message: &str) -> ! {
    eprintln!("error: {message}");
    exit(1)
}
