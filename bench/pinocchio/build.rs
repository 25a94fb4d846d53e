//! Compiles `harness.cpp` against the headers of the `pin` wheel (Pinocchio 4.1.0, with Eigen
//! from `cmeel-eigen`) that `scripts/casadi-env.sh` installs into the venv of `EOMGEN_PYTHON`.
//!
//! One translation unit, `-O3 -DNDEBUG`, about a minute of one core and 2.8 GB (Pinocchio's
//! algorithms instantiated for the joints a chain has, `SerialJoints` in the harness): it depends
//! only on the harness and the venv, so it is compiled once for all profiles and for clippy, into
//! a folder of the target directory named by a hash of its inputs (`../peer_cache.rs`).

use std::path::{Path, PathBuf};
use std::process::{Command, exit};

#[path = "../peer_cache.rs"]
mod peer_cache;

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-changed=harness.cpp");
    println!("cargo:rerun-if-changed=../peer_cache.rs");
    println!("cargo:rerun-if-env-changed=EOMGEN_PYTHON");
    let python = std::env::var("EOMGEN_PYTHON").unwrap_or_else(|_| {
        fail(
            "EOMGEN_PYTHON is not set: the Pinocchio harness compiles against the `pin` wheel's headers.\n\
             Run `export EOMGEN_PYTHON=$(bash scripts/casadi-env.sh | tail -n1)` from the repository root first.",
        )
    });
    let output = Command::new(&python)
        .args(["-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"])
        .output()
        .unwrap_or_else(|e| fail(&format!("EOMGEN_PYTHON={python} cannot be run: {e}")));
    let purelib = PathBuf::from(String::from_utf8_lossy(&output.stdout).trim());
    let include = purelib.join("cmeel.prefix/include");
    for header in ["pinocchio/config.hpp", "eigen3/Eigen/Core"] {
        if !include.join(header).is_file() {
            fail(&format!(
                "{} is missing: the venv of EOMGEN_PYTHON={python} has no `pin`/`cmeel-eigen` wheel \
                 (scripts/casadi-env.sh installs tests/casadi/requirements.txt)",
                include.join(header).display()
            ));
        }
    }
    let config = include.join("pinocchio/config.hpp");
    println!("cargo:rerun-if-changed={}", config.display());
    let out_dir = PathBuf::from(std::env::var_os("OUT_DIR").unwrap_or_else(|| fail("OUT_DIR is not set")));
    let cache = cached_build(&out_dir, &config);
    if !cache.join("libeomgen_pinocchio.a").is_file() {
        compile(&include, &cache);
    }
    println!("cargo:rustc-link-search=native={}", cache.display());
    println!("cargo:rustc-link-lib=static=eomgen_pinocchio");
    println!("cargo:rustc-link-lib=stdc++");
}

/// Where the harness's library is kept ([`peer_cache::folder`]): keyed by the harness, this
/// build script, the pinned wheels, Pinocchio's headers, the compiler and its flags.
fn cached_build(out_dir: &Path, config: &Path) -> PathBuf {
    let pinned = Path::new("../../tests/casadi/requirements.txt");
    let files: Vec<Vec<u8>> = [Path::new("harness.cpp"), Path::new("build.rs"), pinned, config]
        .iter()
        .map(|file| std::fs::read(file).unwrap_or_else(|e| fail(&format!("cannot read {}: {e}", file.display()))))
        .collect();
    let compiler = peer_cache::compiler("CXX");
    let mut inputs: Vec<&[u8]> = files.iter().map(Vec::as_slice).collect();
    inputs.push(&compiler);
    peer_cache::folder(out_dir, "pinocchio", &inputs)
}

/// Compiles the harness into `cache` ([`peer_cache::build_into`]).
fn compile(include: &Path, cache: &Path) {
    let built = peer_cache::build_into(cache, |staging| {
        cc::Build::new()
            .cpp(true)
            .file("harness.cpp")
            .include(include)
            .include(include.join("eigen3"))
            .std("c++17")
            // Optimised and without assertions in every profile: it is a peer in the benchmarks.
            .opt_level(3)
            .debug(false)
            .define("NDEBUG", None)
            // As Pinocchio's own CMake configuration defines them for its headers.
            .define("BOOST_MPL_LIMIT_LIST_SIZE", "30")
            .define("BOOST_MPL_LIMIT_VECTOR_SIZE", "30")
            .define("BOOST_MPL_CFG_NO_PREPROCESSED_HEADERS", None)
            .define("BOOST_FUSION_INVOKE_MAX_ARITY", "12")
            // Boost's and Eigen's headers warn a great deal; the harness is checked by its test.
            .warnings(false)
            .flag("-w")
            .out_dir(staging)
            .cargo_metadata(false)
            .compile("eomgen_pinocchio");
    });
    built.unwrap_or_else(|message| fail(&message));
}

fn fail(message: &str) -> ! {
    eprintln!("eomgen-pinocchio build: {message}");
    exit(1);
}
