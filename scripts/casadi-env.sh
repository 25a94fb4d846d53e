#!/usr/bin/env bash
# Creates (once) the Python environment of the CasADi cross-check and prints its python.
#
#   export EOMGEN_PYTHON=$(scripts/casadi-env.sh | tail -n1)
#   cargo test --test casadi_crosscheck
#
# The venv lives at "${CARGO_TARGET_DIR:-target}/casadi-venv" (a relative CARGO_TARGET_DIR is
# taken from the repository root). Idempotent: pip runs only when casadi is missing or its
# version differs from the pin in tests/casadi/requirements.txt. Progress goes to stderr; the
# last line on stdout is the venv's python.
set -euo pipefail

fail() {
    echo "casadi-env.sh: error: $*" >&2
    exit 1
}

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
requirements="$root/tests/casadi/requirements.txt"
[[ -f "$requirements" ]] || fail "missing $requirements"

target="${CARGO_TARGET_DIR:-target}"
[[ "$target" = /* ]] || target="$root/$target"
venv="$target/casadi-venv"
python="$venv/bin/python"

pinned="$(sed -n 's/^casadi==\([^[:space:]#]*\).*/\1/p' "$requirements" | head -n1)"
[[ -n "$pinned" ]] || fail "no 'casadi==VERSION' line in $requirements"

if [[ ! -x "$python" ]]; then
    command -v python3 >/dev/null || fail "python3 not found on PATH"
    echo "casadi-env.sh: creating venv $venv" >&2
    mkdir -p "$target"
    python3 -m venv "$venv" >&2 || fail "python3 -m venv $venv failed (is the venv module installed? e.g. apt-get install python3-venv)"
fi

installed="$("$python" -c 'import casadi; print(casadi.__version__)' 2>/dev/null || true)"
if [[ "$installed" != "$pinned" ]]; then
    echo "casadi-env.sh: installing casadi $pinned (found: ${installed:-none})" >&2
    "$python" -m pip install --disable-pip-version-check -q -r "$requirements" >&2 \
        || fail "pip install -r $requirements failed (network access to PyPI needed)"
    installed="$("$python" -c 'import casadi; print(casadi.__version__)' 2>/dev/null || true)"
    [[ "$installed" == "$pinned" ]] || fail "casadi $pinned still not importable from $python (found: ${installed:-none})"
fi
echo "casadi-env.sh: casadi $installed ready" >&2
echo "$python"
