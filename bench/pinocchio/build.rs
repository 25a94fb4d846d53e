//! Compiles `harness.cpp` against the headers of the `pin` wheel (Pinocchio 4.1.0, with Eigen
//! from `cmeel-eigen`) that `scripts/casadi-env.sh` installs into the venv of `EOMGEN_PYTHON`.
//!
//! One translation unit, `-O3 -DNDEBUG`, about three minutes of one core and 4 GB: it depends
//! only on the harness and the venv, so it is compiled once for all profiles and for clippy, into
//! a folder of the target directory named by a hash of its inputs ([`cached_build`]).

use std::hash::{DefaultHasher, Hash, Hasher};
use std::path::{Path, PathBuf};
use std::process::{Command, exit};

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-changed=harness.cpp");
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

/// Where the harness's library is kept: `<target>/peers/pinocchio-<key>`, the key a hash of what
/// the object depends on (the harness, this build script, the pinned wheels, Pinocchio's headers,
/// the compiler).
/// Every profile and every `cargo clippy`, whose wrapper gives this crate other fingerprints,
/// finds the library there, so the three-minute compile happens once per change of its inputs.
fn cached_build(out_dir: &Path, config: &Path) -> PathBuf {
    let mut hasher = DefaultHasher::new();
    let pinned = Path::new("../../tests/casadi/requirements.txt");
    for file in [Path::new("harness.cpp"), Path::new("build.rs"), pinned, config] {
        let bytes = std::fs::read(file).unwrap_or_else(|e| fail(&format!("cannot read {}: {e}", file.display())));
        bytes.hash(&mut hasher);
    }
    std::env::var("CXX").ok().hash(&mut hasher);
    // OUT_DIR is <target>/<profile>/build/<package>-<hash>/out.
    let build = out_dir.ancestors().find(|dir| dir.file_name().is_some_and(|name| name == "build"));
    let target = build.and_then(Path::parent).and_then(Path::parent).unwrap_or(out_dir);
    target.join("peers").join(format!("pinocchio-{:016x}", hasher.finish()))
}

/// Compiles the harness into `cache`, through a staging folder renamed into place, so that an
/// interrupted build leaves no library that looks complete.
fn compile(include: &Path, cache: &Path) {
    let staging = cache.with_extension(format!("staging-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&staging);
    std::fs::create_dir_all(&staging).unwrap_or_else(|e| fail(&format!("cannot create {}: {e}", staging.display())));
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
        .out_dir(&staging)
        .cargo_metadata(false)
        .compile("eomgen_pinocchio");
    // Another build may have finished the same library meanwhile: then its copy stands.
    if std::fs::rename(&staging, cache).is_err() {
        let _ = std::fs::remove_dir_all(&staging);
        if !cache.join("libeomgen_pinocchio.a").is_file() {
            fail(&format!("cannot move the compiled harness to {}", cache.display()));
        }
    }
}

fn fail(message: &str) -> ! {
    eprintln!("eomgen-pinocchio build: {message}");
    exit(1);
}
