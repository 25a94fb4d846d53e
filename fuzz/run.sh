#!/usr/bin/env bash
# Seeds the corpus with every bundled robot and bad description, then fuzzes the target:
#
#   bash fuzz/run.sh                          # until stopped
#   bash fuzz/run.sh -max_total_time=600      # ten minutes; any libFuzzer flag works
#
# cargo-fuzz needs nightly-only compiler flags (sanitizers, coverage instrumentation);
# RUSTC_BOOTSTRAP=1 lets a stable toolchain accept them. Needs `cargo install cargo-fuzz`.
set -euo pipefail
cd "$(dirname "$0")"
corpus=corpus/parse_derive_emit
mkdir -p "$corpus"
cp ../robots/*.toml ../tests/bad/*.toml "$corpus"/
RUSTC_BOOTSTRAP=1 exec cargo fuzz run parse_derive_emit "$corpus" -- -timeout=10 "$@"
