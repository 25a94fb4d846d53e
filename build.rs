//! Generates every bundled robot of `robots/` into `OUT_DIR`, the way a user's build script does.

fn main() {
    eomgen_codegen::Config::new()
        .robots_in("robots")
        .unwrap_or_else(|error| {
            eprintln!("{error}");
            std::process::exit(1)
        })
        .generate_or_exit();
}
