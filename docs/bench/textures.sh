#!/usr/bin/env bash
# Issue 29, item 9: the memory a scene's kd textures take, as /usr/bin/time -v's peak
# resident set of one `senka render` (64x64), for the largest texture a file may hold
# (an all-zero 8192 x 8192 RGB PNG: 196 KB of file, 341 MiB decoded with its mip levels).
#
#   docs/bench/textures.sh [SENKA]     (default target/release/senka; writes under $TMPDIR)
#
# Cases: one material naming it; four materials naming it (shared: one decoded copy);
# four distinct such files (the fourth passes config.rs MAX_TEXTURE_TOTAL_BYTES, 1 GiB:
# refused with exit 2 before it is decoded). Each on --backend ash and reference.
set -euo pipefail
cd "$(dirname "$0")/../.."
senka=${1:-target/release/senka}
[[ -x $senka ]] || { echo "textures.sh: no $senka (cargo build --release)" >&2; exit 2; }
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT

python3 - "$dir" <<'PY'
import struct, sys, zlib
d = sys.argv[1]
def chunk(t, b): return struct.pack('>I', len(b)) + t + b + struct.pack('>I', zlib.crc32(t + b) & 0xffffffff)
w = h = 8192
c = zlib.compressobj(9)
data = b''.join(c.compress(b'\0' * (1 + 3 * w)) for _ in range(h)) + c.flush()
png = b'\x89PNG\r\n\x1a\n' + chunk(b'IHDR', struct.pack('>IIBBBBB', w, h, 8, 2, 0, 0, 0)) + chunk(b'IDAT', data) + chunk(b'IEND', b'')
for name in ['t0', 't1', 't2', 't3']:
    # Distinct files: one more zero-length ancillary chunk name each (same texels).
    extra = chunk(name.encode().ljust(4, b'x')[:4].lower(), b'') if name != 't0' else b''
    open(f'{d}/{name}.png', 'wb').write(png[:33] + extra + png[33:])
PY
scene() { # scene FILE TEXTURE...
    local out=$1; shift
    {
        printf '[render]\nwidth = 64\nheight = 64\n[camera]\nposition = [0.0, 3.0, 4.0]\ntarget = [0.0, 0.0, 0.0]\n'
        printf '[[light]]\nkind = "point"\nposition = [1.0, 4.0, 2.0]\n'
        local i=0
        for t in "$@"; do printf '[[material]]\nname = "m%d"\nkd = [0.8, 0.8, 0.8]\nkd_texture = "%s.png"\n' $i "$t"; i=$((i + 1)); done
        i=0
        for t in "$@"; do printf '[[object]]\nprimitive = "plane"\nsize = [2.0, 2.0]\ntranslate = [%d.0, 0.0, 0.0]\nmaterial = "m%d"\n' $i $i; i=$((i + 1)); done
    } >"$dir/$out"
}
scene one.toml t0
scene shared.toml t0 t0 t0 t0
scene distinct.toml t0 t1 t2 t3

echo "machine: $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg); $($senka --version 2>/dev/null || echo senka)"
printf '%-14s %-10s %6s %14s %10s\n' case backend exit "peak RSS MiB" "wall s"
for case in one shared distinct; do
    for backend in ash reference; do
        set +e
        /usr/bin/time -v "$senka" render "$dir/$case.toml" --backend $backend --out "$dir/out.png" \
            >/dev/null 2>"$dir/time.txt"
        code=$?
        set -e
        rss=$(awk -F': ' '/Maximum resident/ {print int($2 / 1024)}' "$dir/time.txt")
        wall=$(awk -F': ' '/Elapsed/ {print $2}' "$dir/time.txt")
        printf '%-14s %-10s %6s %14s %10s\n' "$case" "$backend" "$code" "$rss" "$wall"
        [[ $code -eq 0 ]] || grep -m1 '^senka' "$dir/time.txt" | cut -c1-160 | sed 's/^/    /'
    done
done
