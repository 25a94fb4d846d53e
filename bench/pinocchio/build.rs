//! Compiles `harness.cpp` against the headers of the `pin` wheel (Pinocchio 4.1.0, with Eigen
//! from `cmeel-eigen`) that `scripts/casadi-env.sh` installs into the venv of `EOMGEN_PYTHON`.
//!
//! One translation unit, `-O3 -DNDEBUG`, about three minutes of one core and 4 GB: it depends
//! only on the harness and the venv, so cargo rebuilds it only when one of them changes.

use std::path::PathBuf;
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
    println!("cargo:rerun-if-changed={}", include.join("pinocchio/config.hpp").display());
    cc::Build::new()
        .cpp(true)
        .file("harness.cpp")
        .include(&include)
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
        .compile("eomgen_pinocchio");
}

fn fail(message: &str) -> ! {
    eprintln!("eomgen-pinocchio build: {message}");
    exit(1);
}
