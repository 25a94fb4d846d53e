#!/usr/bin/env bash
# Prints the table of instructions per call (callgrind) of every function × case ×
# implementation, with the ratios to CasADi's C and to the reference RNEA. See BENCHMARKS.md.
#
#   bash bench/instructions.sh [--calls K] [--jobs J] [--only SUBSTRING]
#
# Needs valgrind and EOMGEN_PYTHON (set here from scripts/casadi-env.sh if unset).
set -euo pipefail
cd "$(dirname "$0")/.."
if [[ -z "${EOMGEN_PYTHON:-}" ]]; then
    EOMGEN_PYTHON="$(bash scripts/casadi-env.sh | tail -n 1)"
    export EOMGEN_PYTHON
fi
command -v valgrind >/dev/null || { echo "instructions.sh: valgrind not found" >&2; exit 1; }
cargo build --release -q -p eomgen-bench --bin instructions
exec "${CARGO_TARGET_DIR:-target}/release/instructions" table "$@"
