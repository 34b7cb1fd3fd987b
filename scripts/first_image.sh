#!/usr/bin/env bash
# Time to first image: the whole `senka render` process (start, instance and device,
# pipelines, upload, the frame, the PNG), cold and warm, for each backend the build has.
#
#   scripts/first_image.sh [RUNS] [SCENE] [-- RENDER ARGS...]
#
# RUNS (default 9) runs of each (build, backend, cold/warm), interleaved, so that a change
# of load on a shared machine falls on every one alike; the median, min and max of each.
#   cold: MESA_SHADER_CACHE_DISABLE=true and SENKA_PIPELINE_CACHE=off: nothing compiled
#         before is reused, by Mesa or by senka's pipeline cache.
#   warm: both caches on, in a directory of this script's own, filled by one run first.
# Build first: cargo build --release --features wgpu (without the feature: ash alone).
# SENKA_BIN=A:B:... times these builds of senka instead of target/release/senka, runs of
# each interleaved with the others' (a copy of an older build, to compare).
set -euo pipefail

runs=9
scene=assets/scenes/default.toml
if [[ $# -gt 0 && $1 != -- ]]; then runs=$1; shift; fi
if [[ $# -gt 0 && $1 != -- ]]; then scene=$1; shift; fi
if [[ $# -gt 0 && $1 == -- ]]; then shift; fi
extra=("$@")

cd "$(dirname "$0")/.."
IFS=: read -ra builds <<<"${SENKA_BIN:-target/release/senka}"
for senka in "${builds[@]}"; do
    [[ -x $senka ]] || { echo "first_image.sh: no $senka: cargo build --release --features wgpu" >&2; exit 2; }
done
[[ $runs =~ ^[1-9][0-9]*$ ]] || { echo "first_image.sh: RUNS must be a positive integer, not '$runs'" >&2; exit 2; }
[[ -f $scene ]] || { echo "first_image.sh: no scene file $scene" >&2; exit 2; }

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# One run of build $1 with backend $2, cold or warm ($3); prints its wall time in seconds,
# or nothing when senka failed (its message in $tmp/err).
run() {
    local senka=$1 backend=$2 cache=$3 t0 t1
    local env=(MESA_SHADER_CACHE_DISABLE=true SENKA_PIPELINE_CACHE=off)
    if [[ $cache == warm ]]; then
        env=(MESA_SHADER_CACHE_DIR="$tmp/mesa" SENKA_PIPELINE_CACHE="$tmp/senka")
    fi
    t0=$(date +%s%N)
    if env "${env[@]}" "$senka" render "$scene" --width 640 --height 480 --backend "$backend" \
        --out "$tmp/out.png" "${extra[@]}" >/dev/null 2>"$tmp/err"; then
        t1=$(date +%s%N)
        printf '%.3f\n' "$(echo "scale=4; ($t1 - $t0) / 1000000000" | bc)"
    fi
}

# Every (build, backend) that draws the scene: the warm-up run fills the warm caches; a
# backend the build lacks, or that cannot draw this scene, is left out with senka's message.
pairs=()
for senka in "${builds[@]}"; do
    for b in ash wgpu; do
        if [[ -n $(run "$senka" "$b" warm) ]]; then
            pairs+=("$senka $b")
        else
            echo "$senka --backend $b: left out: $(grep -v XDG_RUNTIME_DIR "$tmp/err" | head -1)"
        fi
    done
done
[[ ${#pairs[@]} -gt 0 ]] || exit 1

echo "scene $scene at 640x480 ${extra[*]}; $runs runs of each, interleaved"
echo "load before: $(uptime)"
declare -A times
for ((i = 0; i < runs; i++)); do
    for pair in "${pairs[@]}"; do
        read -r senka b <<<"$pair"
        for cache in warm cold; do
            times[$pair $cache]+="$(run "$senka" "$b" "$cache") "
        done
    done
done
echo "load after:  $(uptime)"

printf '%-28s %-7s %-5s %9s %9s %9s %5s\n' build backend cache median_s min_s max_s runs
for pair in "${pairs[@]}"; do
    read -r senka b <<<"$pair"
    for cache in warm cold; do
        # shellcheck disable=SC2086 # the times are one word each
        sorted=$(printf '%s\n' ${times[$pair $cache]} | sort -n)
        n=$(echo "$sorted" | grep -c . || true)
        if [[ $n -eq 0 ]]; then
            printf '%-28s %-7s %-5s %9s\n' "$senka" "$b" "$cache" failed
            continue
        fi
        # The middle run (of an even count, the lower of the two middle ones).
        median=$(echo "$sorted" | sed -n "$(((n + 1) / 2))p")
        printf '%-28s %-7s %-5s %9s %9s %9s %5s\n' "$senka" "$b" "$cache" "$median" \
            "$(echo "$sorted" | head -1)" "$(echo "$sorted" | tail -1)" "$n"
    done
done
