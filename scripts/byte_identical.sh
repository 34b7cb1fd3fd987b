#!/usr/bin/env bash
# Every shipped scene (assets/scenes/**/*.toml; those BASE has too) rendered by this tree's
# build and by the build of an earlier commit, on the ash and the wgpu backend, and each
# pair of PNGs compared byte for byte (`cmp`); also a few debug views and overrides whose plans the
# shipped scenes do not reach (the stencil, shadow-mask, cascades and normals views, 4
# samples, forced shadow volumes). A refactoring of the backends must change no byte.
#
#   scripts/byte_identical.sh [BASE]      (BASE: a commit, default cb883ac)
#
# The base is built from a `git worktree` of BASE in a temporary directory with its own
# target (seeded from this tree's target/release when there is one, so only senka itself
# is compiled), unless SENKA_BASE_BIN names a prebuilt binary of it. This tree's build is
# `cargo build --release --features wgpu`, unless SENKA_BIN names one.
# Exit status: 0 when every image is byte-identical, 1 when one differs or fails to render.
set -euo pipefail

base=${1:-cb883ac}
cd "$(dirname "$0")/.."
root=$PWD
tmp=$(mktemp -d)
cleanup() {
    if [[ -d $tmp/base-tree ]]; then git worktree remove --force "$tmp/base-tree" || true; fi
    rm -rf "$tmp"
}
trap cleanup EXIT

new_bin=${SENKA_BIN:-}
if [[ -z $new_bin ]]; then
    cargo build --release --features wgpu --quiet
    new_bin=$root/target/release/senka
fi
base_bin=${SENKA_BASE_BIN:-}
if [[ -z $base_bin ]]; then
    echo "building $base in a worktree of its own ($tmp/base-tree)"
    git worktree add --quiet --detach "$tmp/base-tree" "$base"
    mkdir -p "$tmp/base-target"
    if [[ -d $root/target/release ]]; then
        cp -a "$root/target/release" "$tmp/base-target/release"
    fi
    (cd "$tmp/base-tree" && CARGO_TARGET_DIR="$tmp/base-target" \
        cargo build --release --features wgpu --quiet)
    base_bin=$tmp/base-target/release/senka
fi
for b in "$new_bin" "$base_bin"; do
    [[ -x $b ]] || { echo "byte_identical.sh: no binary $b" >&2; exit 2; }
done

# NAME SCENE [ARGS...]: one case, rendered on both backends by both builds.
cases=()
while IFS= read -r scene; do
    name=${scene#assets/scenes/}
    if git cat-file -e "$base:$scene" 2>/dev/null; then
        cases+=("${name%.toml}|$scene|")
    else
        echo "new     ${name%.toml}: not in $base, not compared"
    fi
done < <(find assets/scenes -name '*.toml' | sort)
cases+=(
    "shadow_volumes --debug stencil|assets/scenes/shadow_volumes.toml|--debug stencil"
    "shadow_maps --debug shadow-mask|assets/scenes/shadow_maps.toml|--debug shadow-mask"
    "cascades --debug cascades|assets/scenes/cascades.toml|--debug cascades"
    "default --debug normals|assets/scenes/default.toml|--debug normals"
    "default --shadows volume|assets/scenes/default.toml|--shadows volume"
    "planar --shading flat|assets/scenes/planar.toml|--shading flat"
    "mirror --shadows pcf|assets/scenes/mirror.toml|--shadows pcf"
)

same=0
total=0
failed=0
for c in "${cases[@]}"; do
    IFS='|' read -r name scene args <<<"$c"
    read -ra extra <<<"$args"
    for backend in ash wgpu; do
        total=$((total + 1))
        out=$tmp/$(echo "$name" | tr ' /' '__').$backend
        ok=1
        for which in base new; do
            bin=$base_bin
            [[ $which == new ]] && bin=$new_bin
            if ! "$bin" render "$scene" --backend "$backend" "${extra[@]}" \
                --out "$out.$which.png" >/dev/null 2>"$out.$which.err"; then
                echo "FAILED  $name ($backend, $which build): $(grep -v XDG_RUNTIME_DIR "$out.$which.err" | tail -1)"
                ok=0
            fi
        done
        [[ $ok == 1 ]] || { failed=$((failed + 1)); continue; }
        if cmp -s "$out.base.png" "$out.new.png"; then
            same=$((same + 1))
            printf 'same    %-36s %s\n' "$name" "$backend"
        else
            failed=$((failed + 1))
            printf 'DIFFER  %-36s %s: %s\n' "$name" "$backend" \
                "$(cmp "$out.base.png" "$out.new.png" | head -1)"
        fi
    done
done
echo "$same of $total images byte-identical between this tree (HEAD $(git rev-parse --short HEAD) and its changes) and $base"
[[ $failed == 0 ]]
