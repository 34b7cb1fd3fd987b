#!/bin/sh
# Reruns every benchmark of the README's "Benchmarks" section and writes its files here:
# the bench scenes' JSON and tables, and one sweep per axis (CSV, SVG plot, JSON, table).
# Usage, from the checkout: docs/bench/run.sh [FRAMES] (default 10; the sweeps take 7 a size).
# Takes about 2 minutes on 2 quiet cores with lavapipe; build first:
#   cargo build --release --features wgpu
set -eu
cd "$(dirname "$0")/../.."
frames=${1:-10}
senka=target/release/senka
out=docs/bench
all=ash,wgpu,wgpu-dynamic-offsets
small="--frames 7 --width 640 --height 360"
uptime | tee "$out/load.txt"
$senka bench --scene assets/scenes/bench/lecture.toml --scene assets/scenes/bench/dragon.toml \
    --scene assets/scenes/bench/many_lights.toml --frames "$frames" --backends $all \
    --json "$out/scenes.json" | tee "$out/scenes.txt"
$senka bench --scene assets/scenes/bench/many_objects.toml --frames "$frames" --backends $all \
    --json "$out/many_objects.json" | tee "$out/many_objects.txt"
sweep() { # AXIS NAME BACKENDS SIZES
    $senka bench --sweep "$1" --sizes "$4" $small --backends "$3" \
        --csv "$out/sweep_$2.csv" --plot "$out/sweep_$2.svg" --json "$out/sweep_$2.json" \
        | tee "$out/sweep_$2.txt"
}
sweep lights lights $all 1,2,4,8,16,32
sweep objects objects $all 8,16,32,64
sweep objects objects_large $all 64,256,1024,4096,16384
sweep triangles triangles $all 10000,50000,100000,250000,500000,1000000
uptime | tee -a "$out/load.txt"
