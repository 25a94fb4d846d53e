#!/usr/bin/env bash
# Seeds a target's corpus, then fuzzes it:
#
#   bash fuzz/run.sh                                   # parse_derive_emit (TOML), until stopped
#   bash fuzz/run.sh urdf -max_total_time=3600         # an hour of the URDF reader
#   bash fuzz/run.sh mjcf -max_total_time=3600         # an hour of the MJCF reader
#   bash fuzz/run.sh identify_log -max_total_time=600  # ten minutes of identify's CSV log
#   bash fuzz/run.sh all -max_total_time=3600          # each target in turn, an hour each
#
# The targets: parse_derive_emit (a TOML description through the whole pipeline), urdf (a URDF
# through the same), mjcf (an MJCF model through the same), identify_log (a CSV log through `identify`); any libFuzzer flag after the
# target's name works. cargo-fuzz needs nightly-only compiler flags (sanitizers, coverage
# instrumentation); RUSTC_BOOTSTRAP=1 lets a stable toolchain accept them. Needs
# `cargo install cargo-fuzz`.
set -euo pipefail
cd "$(dirname "$0")"

target=parse_derive_emit
if [[ $# -gt 0 && $1 != -* ]]; then
    target=$1
    shift
fi

# Every bundled description, bad one and test log that the target reads, as its seeds.
seed() {
    local corpus=corpus/$1
    mkdir -p "$corpus"
    case $1 in
        parse_derive_emit) cp ../robots/*.toml ../tests/bad/*.toml "$corpus"/ ;;
        urdf) cp ../tests/data/urdf/*.urdf ../tests/bad_urdf/*.urdf "$corpus"/ ;;
        mjcf)
            # Named by their folder too: dm_control and Gymnasium both have a reacher.xml.
            for model in ../tests/data/mjcf/*/*.xml; do
                cp "$model" "$corpus/$(basename "$(dirname "$model")")_$(basename "$model")"
            done
            cp ../tests/bad_mjcf/*.xml "$corpus"/
            # Includes are found beside the model the target names, fuzz/seeds/mjcf/.
            mkdir -p seeds/mjcf && cp -r ../tests/data/mjcf/dm_control/common seeds/mjcf/
            ;;
        identify_log) cp seeds/identify_log/*.csv "$corpus"/ ;;
        *) echo "run.sh: no target $1 (parse_derive_emit, urdf, mjcf, identify_log or all)" >&2; exit 2 ;;
    esac
}

run() {
    seed "$1"
    RUSTC_BOOTSTRAP=1 cargo fuzz run "$1" "corpus/$1" -- -timeout=10 "${@:2}"
}

if [[ $target == all ]]; then
    for one in parse_derive_emit urdf mjcf identify_log; do
        run "$one" "$@"
    done
else
    run "$target" "$@"
fi
