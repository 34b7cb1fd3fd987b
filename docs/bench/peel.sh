#!/usr/bin/env bash
# Issue 30, item 4: what `transparency_order = "exact"` costs against "sorted" on
# assets/scenes/glass.toml (up to 4 layers where the bubble covers the crossed pair): the
# GPU time of every transparency step (each step named `transparent ...` or `lighting: ...
# transparent ...`: the layer count, each layer's peel depth, stencil counts and shading;
# sorted: each object's nearest depth, counts and shading), medians over the timed frames,
# and each frame's median wall time.
#
#   docs/bench/peel.sh [SENKA [BASELINE]] [FRAMES]
#
# SENKA defaults to target/release/senka. With BASELINE (another build, e.g. the start
# commit's), the two are run alternately, three rounds, each printing its figures, so both
# see the same moments of a shared machine. Ends with `exact/sorted` per binary.
set -euo pipefail
cd "$(dirname "$0")/../.."
senka=${1:-target/release/senka}
base=${2:-}
frames=${3:-8}
[[ -x $senka ]] || { echo "peel.sh: no $senka (cargo build --release)" >&2; exit 2; }
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
sed 's/^transparency_order = "exact"/transparency_order = "sorted"/' assets/scenes/glass.toml \
    >"$dir/glass_sorted.toml"
grep -q '"sorted"' "$dir/glass_sorted.toml" || { echo "peel.sh: glass.toml is not exact" >&2; exit 1; }
cp assets/scenes/glass.toml "$dir/glass_exact.toml"

# run BINARY LABEL: one bench of both scenes (ash), their transparency steps summed.
run() {
    "$1" bench --scene "$dir/glass_exact.toml" --scene "$dir/glass_sorted.toml" \
        --frames "$frames" --backends ash --json "$dir/$2.json" >/dev/null
    python3 - "$dir/$2.json" "$2" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
out = {}
for s in d["scenes"]:
    ash = s["backends"]["ash"]
    mine = {k: v["median"] for k, v in ash["gpu_ms"].items() if "transparent" in k}
    order = "exact" if "exact" in s["scene"] else "sorted"
    out[order] = (sum(mine.values()), len(mine), ash["wall_ms"]["median"])
(e, ne, we), (so, ns, ws) = out["exact"], out["sorted"]
print(f"{sys.argv[2]:>9}: exact {e:6.1f} ms ({ne} steps; frame {we:6.1f})"
      f"  sorted {so:6.1f} ms ({ns} steps; frame {ws:6.1f})  exact/sorted {e / so:.2f}")
PY
}

uptime
rounds=1
[[ -n $base ]] && rounds=3
for _ in $(seq "$rounds"); do
    run "$senka" new
    [[ -n $base ]] && run "$base" baseline
done
uptime
