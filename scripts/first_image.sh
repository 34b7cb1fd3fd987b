#!/usr/bin/env bash
# Time to first image: the whole `senka render` process (start, instance and device,
# pipelines, upload, the frame, the PNG), cold and warm, for each backend the build has.
#
#   scripts/first_image.sh [RUNS] [SCENE] [-- RENDER ARGS...]
#
# RUNS (default 9) runs of each (backend, cold/warm) pair, interleaved, so that a change of
# load on a shared machine falls on every pair alike; the median, min and max of each.
#   cold: MESA_SHADER_CACHE_DISABLE=true and SENKA_PIPELINE_CACHE=off: nothing compiled
#         before is reused, by Mesa or by senka's pipeline cache.
#   warm: both caches on, in a directory of this script's own, filled by one run first.
# Build first: cargo build --release --features wgpu (without the feature: ash alone).
# SENKA_BIN=PATH times another build of senka (a copy of an older one, to compare).
set -euo pipefail

runs=9
scene=assets/scenes/default.toml
if [[ $# -gt 0 && $1 != -- ]]; then runs=$1; shift; fi
if [[ $# -gt 0 && $1 != -- ]]; then scene=$1; shift; fi
if [[ $# -gt 0 && $1 == -- ]]; then shift; fi
extra=("$@")

cd "$(dirname "$0")/.."
senka=${SENKA_BIN:-target/release/senka}
[[ -x $senka ]] || { echo "first_image.sh: no $senka: cargo build --release --features wgpu" >&2; exit 2; }
[[ $runs =~ ^[1-9][0-9]*$ ]] || { echo "first_image.sh: RUNS must be a positive integer, not '$runs'" >&2; exit 2; }
[[ -f $scene ]] || { echo "first_image.sh: no scene file $scene" >&2; exit 2; }

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
warm_env=(MESA_SHADER_CACHE_DIR="$tmp/mesa" SENKA_PIPELINE_CACHE="$tmp/senka")
cold_env=(MESA_SHADER_CACHE_DISABLE=true SENKA_PIPELINE_CACHE=off)

# One run; prints its wall time in seconds, or nothing when senka failed.
run() { # backend env...
    local backend=$1; shift
    local t0 t1
    t0=$(date +%s%N)
    if env "$@" "$senka" render "$scene" --width 640 --height 480 --backend "$backend" \
        --out "$tmp/$backend.png" "${extra[@]}" >/dev/null 2>"$tmp/err"; then
        t1=$(date +%s%N)
        echo "scale=3; ($t1 - $t0) / 1000000000" | bc
    fi
}

backends=()
for b in ash wgpu; do
    # The warm-up run fills the warm caches; a backend the build lacks, or that cannot draw
    # this scene, is left out with senka's message.
    if [[ -n $(run "$b" "${warm_env[@]}") ]]; then
        backends+=("$b")
    else
        echo "$b: left out: $(grep -v XDG_RUNTIME_DIR "$tmp/err" | head -1)"
    fi
done
[[ ${#backends[@]} -gt 0 ]] || exit 1

echo "scene $scene at 640x480 ${extra[*]}; $runs runs of each, interleaved"
echo "load before: $(uptime)"
declare -A times
for ((i = 0; i < runs; i++)); do
    for b in "${backends[@]}"; do
        times[$b,warm]+="$(run "$b" "${warm_env[@]}") "
        times[$b,cold]+="$(run "$b" "${cold_env[@]}") "
    done
done
echo "load after:  $(uptime)"

printf '%-6s %-5s %9s %9s %9s %5s\n' backend cache median_s min_s max_s runs
for b in "${backends[@]}"; do
    for mode in warm cold; do
        # shellcheck disable=SC2086 # the times are one word each
        sorted=$(printf '%s\n' ${times[$b,$mode]} | sort -n)
        n=$(echo "$sorted" | grep -c .)
        if [[ $n -eq 0 ]]; then
            printf '%-6s %-5s %9s\n' "$b" "$mode" failed
            continue
        fi
        # The middle run (of an even count, the lower of the two middle ones).
        median=$(echo "$sorted" | sed -n "$(((n + 1) / 2))p")
        printf '%-6s %-5s %9s %9s %9s %5s\n' "$b" "$mode" "$median" \
            "$(echo "$sorted" | head -1)" "$(echo "$sorted" | tail -1)" "$n"
    done
done
