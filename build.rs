//! Generates every bundled robot of `robots/` into `OUT_DIR`, the way a user's build script does,
//! and the same robots in `f32` into `OUT_DIR/f32` (for `tests/f32_accuracy.rs`).

fn main() {
    eomgen_codegen::Config::new().robots_in("robots").generate_or_exit();
    let f32_dir = std::path::Path::new(&std::env::var_os("OUT_DIR").expect("cargo sets OUT_DIR")).join("f32");
    // `write`, not `generate`: the descriptions' warnings were printed once above.
    let written =
        eomgen_codegen::Config::new().robots_in("robots").scalar(eomgen_codegen::Scalar::F32).out_dir(f32_dir).write();
    if let Err(error) = written {
        eprintln!("{error}");
        std::process::exit(1);
    }
}
