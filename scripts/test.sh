#!/usr/bin/env bash
# Every test of the project: CasADi set up in a virtual environment inside the build folder
# (for the independent cross-check), formatting, clippy on everything (generated code
# included, warnings denied), the whole workspace's tests (by cargo-nextest where it is
# installed), the docs, then the examples (without the venv). Everything builds in the `suite` profile (Cargo.toml), so that clippy, the tests,
# the docs and the examples share one build of the dependencies and the build scripts' outputs;
# each step's wall-clock time goes to stderr.
set -euo pipefail
cd "$(dirname "$0")/.."

started=$SECONDS
step() {
    local from=$SECONDS
    "$@"
    echo "test.sh: $(( SECONDS - from )) s for: $*" >&2
}

EOMGEN_PYTHON="$(bash scripts/casadi-env.sh | tail -n 1)"
export EOMGEN_PYTHON
step cargo fmt --all --check
step cargo clippy --profile suite --workspace --all-targets --locked -- -D warnings
# The tests of every crate in one pool (.config/nextest.toml), where cargo-nextest is installed
# (it is on CI's machines), then the doc tests, which nextest does not run; without it,
# `cargo test`, one test binary after another.
if cargo nextest --version >/dev/null 2>&1; then
    step cargo nextest run --cargo-profile suite --workspace --locked --no-tests fail
    step cargo test --profile suite --workspace --locked --doc
else
    step cargo test --profile suite --workspace --locked
fi
# The trig kernel's FMA and AVX path (runtime/src/trig.rs), where this machine can run it: in
# its own target folder, beside the docs and the examples (each leaves a core idle at times),
# its result awaited at the end.
trig=""
if grep -qw fma /proc/cpuinfo && grep -qw avx2 /proc/cpuinfo; then
    RUSTFLAGS="-C target-cpu=x86-64-v3" CARGO_TARGET_DIR=target/x86-64-v3 \
        step cargo test --profile suite --locked -q -p eomgen-runtime --lib trig &
    trig=$!
fi
# The libraries' docs, broken links and missing docs denied.
RUSTDOCFLAGS="-D warnings" step cargo doc --profile suite --no-deps --locked -p eomgen-codegen -p eomgen-runtime
# The bundled robots' generated modules as a user's crate documents them (rustdoc warned of a
# private link in every module before).
RUSTDOCFLAGS="-D warnings" step cargo doc --profile suite --no-deps --locked -p eomgen
# The seed-experiment examples, as a user of a fresh clone runs them (short horizons), writing
# their plots: with nothing but cargo, no venv and no EOMGEN_PYTHON (the Pinocchio harness, which
# needs them, is built by its own crate's tests only).
for example in paper_torques lab_fk arm_pose paper_3dof balance; do
    step env -u EOMGEN_PYTHON cargo run --profile suite --locked --quiet --example "$example" -- --short target/experiments
done
if [ -n "$trig" ]; then
    wait "$trig"
fi
echo "test.sh: every step passed in $(( SECONDS - started )) s" >&2
