#!/usr/bin/env bash
# Creates (once) the Python environment of the CasADi cross-check and prints its python.
#
#   export EOMGEN_PYTHON=$(scripts/casadi-env.sh | tail -n1)
#   cargo test --test casadi_crosscheck
#
# The venv lives at "${CARGO_TARGET_DIR:-target}/casadi-venv" (a relative CARGO_TARGET_DIR is
# taken from the repository root). Idempotent: pip runs only when a package pinned in
# tests/casadi/requirements.txt (CasADi, Pinocchio's wheel, Eigen's headers) is missing or at
# another version. Progress goes to stderr; the last line on stdout is the venv's python.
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

# Every `name==version` line of the requirements, as "name==version" words.
pinned="$(sed -n 's/^\([A-Za-z0-9_.-]*==[^[:space:]#]*\).*/\1/p' "$requirements" | tr '\n' ' ')"
[[ "$pinned" == *casadi==* ]] || fail "no 'casadi==VERSION' line in $requirements"

if [[ ! -x "$python" ]]; then
    command -v python3 >/dev/null || fail "python3 not found on PATH"
    echo "casadi-env.sh: creating venv $venv" >&2
    mkdir -p "$target"
    python3 -m venv "$venv" >&2 || fail "python3 -m venv $venv failed (is the venv module installed? e.g. apt-get install python3-venv)"
fi

# The installed versions of the pinned packages, read from their metadata (nothing imported).
installed() {
    "$python" - $pinned <<'PY' 2>/dev/null || true
import sys
from importlib import metadata
found = []
for requirement in sys.argv[1:]:
    name = requirement.split("==")[0]
    try:
        found.append(f"{name}=={metadata.version(name)}")
    except metadata.PackageNotFoundError:
        pass
print(" ".join(found))
PY
}
if [[ "$(installed) " != "$pinned" ]]; then
    echo "casadi-env.sh: installing $pinned(found: $(installed))" >&2
    "$python" -m pip install --disable-pip-version-check -q -r "$requirements" >&2 \
        || fail "pip install -r $requirements failed (network access to PyPI needed)"
    [[ "$(installed) " == "$pinned" ]] || fail "$pinned still not installed in $venv (found: $(installed))"
fi
echo "casadi-env.sh: ${pinned% } ready" >&2
echo "$python"
