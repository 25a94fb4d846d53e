//! Where the build scripts of `bench/` and `bench/pinocchio/` keep what a peer costs minutes to
//! build (Pinocchio's harness, CasADi's exported C and its library): a folder of the target
//! directory named by a hash of everything the result depends on, so that every profile and
//! every `cargo clippy` (whose wrapper gives the crates other fingerprints, and reruns their
//! build scripts) finds it built, and it is built again only when an input changes.

use std::hash::{DefaultHasher, Hasher};
use std::path::{Path, PathBuf};

/// `<target>/peers/<name>-<hash of inputs>`, from a build script's `OUT_DIR`
/// (`<target>/<profile>/build/<package>-<hash>/out`).
pub fn folder(out_dir: &Path, name: &str, inputs: &[&[u8]]) -> PathBuf {
    let mut hasher = DefaultHasher::new();
    for input in inputs {
        hasher.write_usize(input.len());
        hasher.write(input);
    }
    let build = out_dir.ancestors().find(|dir| dir.file_name().is_some_and(|name| name == "build"));
    let target = build.and_then(Path::parent).and_then(Path::parent).unwrap_or(out_dir);
    target.join("peers").join(format!("{name}-{:016x}", hasher.finish()))
}

/// The compiler `cc` will run for `language` (`"CC"` or `"CXX"`) and the flags it will add from
/// the environment (`CFLAGS`/`CXXFLAGS` and their per-target spellings), as inputs of a
/// [`folder`]: a build with `CXXFLAGS=-march=x86-64-v3` is another build than the cached one.
/// Prints the `rerun-if-env-changed` lines for them, which `cc` leaves to its caller here
/// (`cargo_metadata(false)`).
pub fn compiler(language: &str) -> Vec<u8> {
    let flags = if language == "CXX" { "CXXFLAGS" } else { "CFLAGS" };
    let target = std::env::var("TARGET").unwrap_or_default();
    let names = [
        language.to_owned(),
        flags.to_owned(),
        format!("TARGET_{flags}"),
        format!("{flags}_{target}"),
        format!("{flags}_{}", target.replace('-', "_")),
    ];
    let mut key = Vec::new();
    for name in names {
        println!("cargo:rerun-if-env-changed={name}");
        key.extend(std::env::var(&name).unwrap_or_default().into_bytes());
        key.push(0);
    }
    key
}

/// Builds `folder`'s contents with `build` in a staging folder beside it, then renames it into
/// place, so that an interrupted build leaves nothing that looks complete; another build that
/// finished the same folder meanwhile stands. `Err` with a message when it cannot be placed.
pub fn build_into(folder: &Path, build: impl FnOnce(&Path)) -> Result<(), String> {
    let staging = folder.with_extension(format!("staging-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&staging);
    std::fs::create_dir_all(&staging).map_err(|e| format!("cannot create {}: {e}", staging.display()))?;
    build(&staging);
    if std::fs::rename(&staging, folder).is_err() {
        let _ = std::fs::remove_dir_all(&staging);
        if !folder.is_dir() {
            return Err(format!("cannot move {} to {}", staging.display(), folder.display()));
        }
    }
    Ok(())
}
