#!/usr/bin/env bash
# Times one robot's generated functions as a commit had them against the working tree's, in one
# criterion run, old and new interleaved twice, so that a change is measured against its own
# baseline on the same machine in the same minutes (BENCHMARKS.md §15):
#
#   bash bench/ab.sh BASE ROBOT [FUNCTION…]
#
# BASE is a commit (`git show BASE:generated/ROBOT.rs`), ROBOT a bundled robot; the new side is
# the working tree's `generated/ROBOT.rs`, so regenerate it first after a change to the generator
# (`cargo run -p eomgen-codegen -- generate robots/*.toml --out-dir generated`). The functions are
# any of the generated ones that take `(q, qd, x)`, `inverse_dynamics_derivatives` and
# `forward_dynamics_derivatives` by default. The crate is built in release in target/ab, its one
# dependency eomgen-runtime, as a user's crate builds the module; a build error is shown whole.
# With AB_COLD=MIB each call is timed alone after reading MIB mebibytes (64: so that neither side's code or
# constants are in any cache, as a control loop's tick may find them; 2: out of the level-two cache only).
#
# A large function's time depends on where the linker places it: the same 51 kB function, old and
# new byte for byte, took 1.64 µs on one side of one binary and 1.15 µs on the other (BENCHMARKS.md
# §17). So the crate is built and timed once per placement, every function aligned to each of
# AB_ALIGN's powers of two (`-C llvm-args=-align-all-functions=K`; default "4 5 6": 16 bytes, the
# target's own, 32 and 64), and a difference counts only where it holds in every placement.
set -euo pipefail
cd "$(dirname "$0")/.."
root="$PWD"
[[ $# -ge 2 ]] || { echo "usage: bash bench/ab.sh BASE ROBOT [FUNCTION…]" >&2; exit 2; }
base=$1
robot=$2
shift 2
functions=("$@")
[[ ${#functions[@]} -gt 0 ]] || functions=(inverse_dynamics_derivatives forward_dynamics_derivatives)

crate="$root/target/ab"
mkdir -p "$crate/src" "$crate/benches"
git show "$base:generated/$robot.rs" > "$crate/src/old.rs"
cp "generated/$robot.rs" "$crate/src/new.rs"
cat > "$crate/Cargo.toml" <<TOML
[package]
name = "ab"
version = "0.0.0"
edition = "2024"

[dependencies]
eomgen-runtime = { path = "$root/runtime" }

[dev-dependencies]
criterion = { version = "0.5", default-features = false, features = ["cargo_bench_support"] }

[[bench]]
name = "ab"
harness = false

[workspace]
TOML
cp Cargo.lock "$crate/Cargo.lock"
printf 'pub mod old {\n    include!("old.rs");\n}\npub mod new {\n    include!("new.rs");\n}\n' > "$crate/src/lib.rs"
{
    echo 'use criterion::{Criterion, black_box, criterion_group, criterion_main};'
    if [[ -n ${AB_COLD:-} ]]; then
        echo 'fn evict(buffer: &[u8]) { let mut sum = 0u8; for line in buffer.chunks_exact(64) { sum = sum.wrapping_add(line[0]); } black_box(sum); }'
    fi
    echo 'fn ab(c: &mut Criterion) {'
    echo '    let q: [f64; ab::new::DOF] = core::array::from_fn(|i| 0.3 + 0.1 * i as f64);'
    echo '    let qd: [f64; ab::new::DOF] = core::array::from_fn(|i| -0.2 + 0.07 * i as f64);'
    echo '    let x: [f64; ab::new::DOF] = core::array::from_fn(|i| 0.5 - 0.05 * i as f64);'
    if [[ -n ${AB_COLD:-} ]]; then
        echo "    let buffer: Vec<u8> = (0..${AB_COLD}usize << 20).map(|i| (i / 64) as u8).collect();"
    fi
    echo "    let mut group = c.benchmark_group(\"$robot\");"
    if [[ -n ${AB_COLD:-} ]]; then echo '    group.sample_size(20);'; fi
    echo '    for round in 1..=2 {'
    for function in "${functions[@]}"; do
        for side in old new; do
            call="ab::$side::$function(black_box(&q), black_box(&qd), black_box(&x))"
            if [[ -n ${AB_COLD:-} ]]; then
                echo "        group.bench_function(format!(\"$function/$side/{round}\"), |b| b.iter_custom(|n| { let mut t = std::time::Duration::ZERO; for _ in 0..n { evict(&buffer); let start = std::time::Instant::now(); black_box($call); t += start.elapsed(); } t }));"
            else
                echo "        group.bench_function(format!(\"$function/$side/{round}\"), |b| b.iter(|| $call));"
            fi
        done
    done
    echo '    }'
    echo '    group.finish();'
    echo '}'
    echo 'criterion_group!(benches, ab);'
    echo 'criterion_main!(benches);'
} > "$crate/benches/ab.rs"
cd "$crate"
for align in ${AB_ALIGN:-4 5 6}; do
    echo "functions aligned to $((1 << align)) bytes:"
    export RUSTFLAGS="-C llvm-args=-align-all-functions=$align" CARGO_TARGET_DIR="$crate/target/align-$align"
    cargo bench --offline -q --bench ab --no-run
    cargo bench --offline -q --bench ab -- --warm-up-time 1 --measurement-time 3 2>&1 \
        | grep -E '^[a-z0-9_]+/[a-z_]+/(old|new)/[12] +time:|^[a-z0-9_]+/[a-z_]+/(old|new)/[12]$|^ +time:' \
        | paste -s -d' ' | sed 's/ \([a-z0-9_]*\/[a-z_]*\/\(old\|new\)\/[12]\)/\n\1/g' | sed 's/  */ /g'
done
