#!/usr/bin/env bash
# BENCHMARKS.md §12: what a generated module of 6 or 7 joints costs a user's build. For each
# bundled robot of 6–7 joints, with every function and with the `core` group alone: the module's
# source bytes, the wall-clock seconds of a debug and of a release build of a `#![no_std]`
# crate whose lib.rs is that module alone, its one dependency (eomgen-runtime) built beforehand,
# one build each, and the largest function's machine code in the release build (`nm -S`). The table between the module-cost markers is rewritten; tests/generated_files.rs
# fails when its byte counts are not what the generator writes now.
#
#   bash scripts/module-cost.sh          # about ten minutes on two cores
set -euo pipefail
cd "$(dirname "$0")/.."
root="$PWD"

cargo build --profile suite --locked -q -p eomgen-codegen
eomgen="$root/target/suite/eomgen"
crate="$root/target/module-cost"
rm -rf "$crate"
mkdir -p "$crate/src"
cat > "$crate/Cargo.toml" <<EOF
[package]
name = "module_cost"
version = "0.0.0"
edition = "2024"

[dependencies]
eomgen-runtime = { path = "$root/runtime", default-features = false }

[workspace]
EOF
cp Cargo.lock "$crate/Cargo.lock"
printf '#![no_std]\ninclude!("module.rs");\n' > "$crate/src/lib.rs"
: > "$crate/src/module.rs"
for profile in dev release; do
    (cd "$crate" && cargo build --offline -q --profile "$profile")
done

# Seconds of one build of the crate in profile $1, the dependency already built; without
# incremental compilation, as a user's first build.
build_seconds() {
    touch "$crate/src/lib.rs"
    local start end
    start=$(date +%s.%N)
    (cd "$crate" && CARGO_INCREMENTAL=0 cargo build --offline -q --profile "$1")
    end=$(date +%s.%N)
    python3 -c "print(f'{$end - $start:.1f}')"
}

rows=""
for robot in robots/*.toml; do
    dof=$("$eomgen" generate "$robot" --functions tool_pose | sed -n 's/^pub const DOF: usize = \([0-9]*\);$/\1/p')
    [[ "$dof" == 6 || "$dof" == 7 ]] || continue
    for functions in all core; do
        "$eomgen" generate "$robot" --functions "$functions" -o "$crate/src/module.rs"
        bytes=$(wc -c < "$crate/src/module.rs")
        debug=$(build_seconds dev)
        release=$(build_seconds release)
        # The largest function's machine code: `nm -S` of the release library's object code.
        read -r size name < <(nm -S -C --size-sort "$crate/target/release/libmodule_cost.rlib" 2>/dev/null \
            | awk '$3 == "T" || $3 == "t" { size = $2; $1 = $2 = $3 = ""; name = $0 } END { print size, name }')
        name="${name#"${name%%[![:space:]]*}"}"
        largest="$(( 16#$size / 1024 )) kB (\`${name##*::}\`)"
        rows+="| \`$(basename "$robot" .toml)\` | $dof | $functions | $bytes | $debug | $release | $largest |"$'\n'
        echo "module-cost.sh: $robot $functions: $bytes bytes, debug $debug s, release $release s, largest $largest" >&2
    done
done

table="| robot | joints | functions | source bytes | debug build (s) | release build (s) | largest function, release |"$'\n'
table+="|---|---|---|---|---|---|---|"$'\n'
table+="$rows"
TABLE="$table" python3 - <<'PY'
import os, re
path = "BENCHMARKS.md"
text = open(path, encoding="utf-8").read()
begin, end = "<!-- module-cost:begin -->\n", "<!-- module-cost:end -->"
if begin not in text or end not in text:
    raise SystemExit("module-cost.sh: BENCHMARKS.md has no module-cost markers")
head, rest = text.split(begin, 1)
_, tail = rest.split(end, 1)
open(path, "w", encoding="utf-8").write(head + begin + os.environ["TABLE"] + end + tail)
PY
echo "module-cost.sh: BENCHMARKS.md §12 rewritten" >&2
