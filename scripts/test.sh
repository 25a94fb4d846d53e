#!/usr/bin/env bash
# Every test of the project: CasADi set up in a virtual environment inside the build folder
# (for the independent cross-check), formatting, clippy on everything (generated code
# included, warnings denied), the whole workspace's tests, the docs, then the examples (without
# the venv).
set -euo pipefail
cd "$(dirname "$0")/.."
EOMGEN_PYTHON="$(bash scripts/casadi-env.sh | tail -n 1)"
export EOMGEN_PYTHON
cargo fmt --all --check
cargo clippy --workspace --all-targets --locked -- -D warnings
cargo test --workspace --locked
# The trig kernel's FMA and AVX path (runtime/src/trig.rs), where this machine can run it.
if grep -qw fma /proc/cpuinfo && grep -qw avx2 /proc/cpuinfo; then
    RUSTFLAGS="-C target-cpu=x86-64-v3" CARGO_TARGET_DIR=target/x86-64-v3 \
        cargo test --locked -q -p eomgen-runtime --lib trig
fi
# The libraries' docs, broken links and missing docs denied.
RUSTDOCFLAGS="-D warnings" cargo doc --no-deps --locked -p eomgen-codegen -p eomgen-runtime
# The bundled robots' generated modules as a user's crate documents them (rustdoc warned of a
# private link in every module before).
RUSTDOCFLAGS="-D warnings" cargo doc --no-deps --locked -p eomgen
# The seed-experiment examples, as a user of a fresh clone runs them (short horizons), writing
# their plots: with nothing but cargo, no venv and no EOMGEN_PYTHON (the Pinocchio harness, which
# needs them, is built by its own crate's tests only).
for example in paper_torques lab_fk arm_pose paper_3dof balance; do
    env -u EOMGEN_PYTHON cargo run --locked --quiet --example "$example" -- --short target/experiments
done
