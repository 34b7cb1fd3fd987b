#!/usr/bin/env bash
# Issue 29, items 7, 11, 12 and 13: the memory and time of the largest inputs the limits
# allow, and of those just past them (refused at once), as /usr/bin/time -v's peak resident
# set and wall time of one senka process each (32x32 images: the cost is the geometry).
#
#   docs/bench/limits.sh [SENKA]     (default target/release/senka --features wgpu build)
set -euo pipefail
cd "$(dirname "$0")/../.."
senka=${1:-target/release/senka}
[[ -x $senka ]] || { echo "limits.sh: no $senka (cargo build --release)" >&2; exit 2; }
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT

prim() { # prim FILE KIND SEGMENTS RINGS SHADOW
    printf '[render]\nwidth = 32\nheight = 32\n[camera]\nposition = [0.0, 3.0, 4.0]\ntarget = [0.0, 0.0, 0.0]\n[[light]]\nkind = "point"\nposition = [1.0, 4.0, 2.0]\nshadow = "%s"\n[[object]]\nprimitive = "%s"\nsegments = %d\nrings = %d\n' \
        "$5" "$2" "$3" "$4" >"$dir/$1"
}
prim sphere_max.toml sphere 2048 1024 none
prim sphere_max_volume.toml sphere 2048 1024 volume
prim torus_max_volume.toml torus 2048 1024 volume
prim sphere_4096.toml sphere 4096 4096 none
python3 - "$dir" <<'PY'
import sys
d = sys.argv[1]
# 16 MiB of one array of zeros (5.6 million values), and 999,990 values (under the limit).
open(f'{d}/zeros_16mib.toml', 'w').write('foo = [' + ', '.join(['0'] * 5_592_000) + ']\n')
open(f'{d}/zeros_under_limit.toml', 'w').write('foo = [' + ', '.join(['0'] * 999_990) + ']\n')
PY
printf '[render]\nwidth = 32\nheight = 32\n[camera]\nposition = [0.0, 2.0, 4.0]\ntarget = [0.0, 0.0, 0.0]\n[[object]]\nprimitive = "sphere"\n' >"$dir/small.toml"
mkdir -p "$dir/cache"
SENKA_PIPELINE_CACHE="$dir/cache" "$senka" render "$dir/small.toml" --out "$dir/o.png" >/dev/null
cache=$(ls "$dir/cache"/pipelines-*.bin)
rm "$cache"
ln -s /dev/zero "$cache"

echo "machine: $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
printf '%-44s %5s %14s %10s\n' case exit "peak RSS MiB" "wall"
run() { # run NAME ARGS...
    local name=$1
    shift
    set +e
    /usr/bin/time -v "$@" >/dev/null 2>"$dir/time.txt"
    local code=$?
    set -e
    printf '%-44s %5s %14s %10s\n' "$name" "$code" \
        "$(awk -F': ' '/Maximum resident/ {print int($2 / 1024)}' "$dir/time.txt")" \
        "$(awk -F': ' '/Elapsed/ {print $2}' "$dir/time.txt")"
    [[ $code -eq 0 ]] || grep -m1 '^senka' "$dir/time.txt" | cut -c1-150 | sed 's/^/    /'
}
run "sphere 2048x1024 (the largest)" "$senka" render "$dir/sphere_max.toml" --out "$dir/o.png"
run "sphere 2048x1024, volume light" "$senka" render "$dir/sphere_max_volume.toml" --out "$dir/o.png"
run "torus 2048x1024, volume light" "$senka" render "$dir/torus_max_volume.toml" --out "$dir/o.png"
run "sphere 4096x4096 (refused)" "$senka" render "$dir/sphere_4096.toml" --out "$dir/o.png"
run "bench --sweep triangles --sizes 4194304" "$senka" bench --sweep triangles --sizes 4194304 --width 32 --height 32 --frames 1 --backends ash
run "bench --sweep triangles --sizes 16000000" "$senka" bench --sweep triangles --sizes 16000000 --width 32 --height 32 --frames 1 --backends ash
run "scene: 16 MiB of foo = [0, ...] (refused)" "$senka" render "$dir/zeros_16mib.toml" --out "$dir/o.png"
run "scene: 999,990 values (unknown key)" "$senka" render "$dir/zeros_under_limit.toml" --out "$dir/o.png"
run "pipeline cache a link to /dev/zero" env SENKA_PIPELINE_CACHE="$dir/cache" "$senka" render "$dir/small.toml" --out "$dir/o.png"
