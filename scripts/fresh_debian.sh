#!/usr/bin/env bash
# The new user's check: `.ci/run` on a fresh Debian 12, with nothing of this machine's but
# its Rust toolchain.
#
#   scripts/fresh_debian.sh [--registry-cache] [--keep] [ROOT]
#
# As root, on a Debian-like host with `debootstrap` (apt-get install debootstrap):
#  1. debootstrap --variant=minbase --include=gcc bookworm into ROOT (default: a new
#     directory under /var/tmp), from deb.debian.org;
#     this machine's local CAs (/usr/local/share/ca-certificates) are copied in, for a
#     network that inspects TLS;
#  2. a clean clone of this checkout's HEAD (committed work only) at ROOT/work/senka, and
#     ../shared beside it, bound read-only;
#  3. the toolchain bound read-only: ~/.rustup and ~/.cargo at the same paths (no toolchain
#     can be downloaded here); cargo's own home inside the root is new and writable
#     (CARGO_HOME=/root/cargo-home), so every crate is fetched from crates.io as on a new
#     machine. --registry-cache binds this machine's ~/.cargo/registry there instead
#     (read-write: cargo locks it), for a slow network; say so when quoting a result;
#  4. /dev, /dev/pts and /proc mounted; then `bash .ci/run` inside, as root, stdin closed,
#     with an environment of its own (HOME, PATH, CARGO_HOME, RUSTUP_HOME, TERM only);
#  5. the default scene rendered (`cargo run --release`, with the test build's features so
#     nothing is built again), and its PNG checked.
# Prints .ci/run's output, ends with "fresh_debian: PASS" or "fresh_debian: FAIL (...)",
# exit 0 or 1. Everything is unmounted on exit; ROOT is removed after a pass unless
# --keep (it is kept after a failure, to look into; remove it with `rm -rf --one-file-system`
# once `findmnt | grep ROOT` shows nothing mounted under it).
set -euo pipefail

registry_cache=0
keep=0
root=""
while [[ $# -gt 0 ]]; do
    case $1 in
    --registry-cache) registry_cache=1 ;;
    --keep) keep=1 ;;
    -h | --help) sed -n '2,24p' "$0"; exit 0 ;;
    -*) echo "fresh_debian.sh: unknown option $1" >&2; exit 2 ;;
    *) root=$1 ;;
    esac
    shift
done

repo=$(cd "$(dirname "$0")/.." && pwd)
[[ $(id -u) -eq 0 ]] || { echo "fresh_debian.sh: run as root (debootstrap, chroot, mount)" >&2; exit 2; }
command -v debootstrap >/dev/null || { echo "fresh_debian.sh: no debootstrap: apt-get install debootstrap" >&2; exit 2; }
user_home=${SUDO_USER:+$(getent passwd "$SUDO_USER" | cut -d: -f6)}
user_home=${user_home:-$HOME}
for d in "$user_home/.cargo/bin" "$user_home/.rustup/toolchains"; do
    [[ -d $d ]] || { echo "fresh_debian.sh: no Rust toolchain at $d (rustup's)" >&2; exit 2; }
done
shared=$(cd "$repo/.." && pwd)/shared
[[ -d $shared ]] || { echo "fresh_debian.sh: no $shared beside the checkout" >&2; exit 2; }

if [[ -z $root ]]; then
    root=$(mktemp -d /var/tmp/senka-fresh-debian.XXXXXX)
elif [[ -e $root && -n $(ls -A "$root") ]]; then
    echo "fresh_debian.sh: $root exists and is not empty (a fresh root is the point)" >&2
    exit 2
fi
mkdir -p "$root"
root=$(cd "$root" && pwd)

mounts=() # in mount order; unmounted in reverse
bind() { # bind SRC DST [ro]
    mkdir -p "$2"
    mount --bind "$1" "$2"
    mounts+=("$2")
    if [[ ${3:-} == ro ]]; then mount -o remount,bind,ro "$2"; fi
}
cleanup() {
    local i
    for ((i = ${#mounts[@]} - 1; i >= 0; i--)); do
        umount "${mounts[i]}" 2>/dev/null || umount -l "${mounts[i]}" || true
    done
}
trap cleanup EXIT

t0=$SECONDS
echo "==> debootstrap bookworm (minbase, gcc) into $root"
debootstrap --variant=minbase --include=gcc bookworm "$root" http://deb.debian.org/debian \
    >"$root.debootstrap.log" 2>&1 || { tail -20 "$root.debootstrap.log"; echo "fresh_debian: FAIL (debootstrap)"; exit 1; }
echo "==> debootstrap: $((SECONDS - t0))s"
cp -L /etc/resolv.conf "$root/etc/resolv.conf"
# The host's own certificate authorities (a network that inspects TLS, as this one does,
# needs its CA on every machine behind it): the ca-certificates package .ci/run installs
# adds them to the root's bundle, which cargo reads to reach crates.io.
if compgen -G "/usr/local/share/ca-certificates/*.crt" >/dev/null; then
    echo "==> this machine's local CAs, for its network: $(cd /usr/local/share/ca-certificates && echo *.crt)"
    mkdir -p "$root/usr/local/share/ca-certificates"
    cp /usr/local/share/ca-certificates/*.crt "$root/usr/local/share/ca-certificates/"
fi

echo "==> clean clone of $(git -C "$repo" rev-parse --short HEAD) ($(git -C "$repo" log -1 --format=%s | cut -c1-60))"
git clone --quiet --no-local "$repo" "$root/work/senka"
git -C "$root/work/senka" checkout --quiet --detach "$(git -C "$repo" rev-parse HEAD)"
bind "$shared" "$root/work/shared" ro

bind /dev "$root/dev"
bind /dev/pts "$root/dev/pts"
mkdir -p "$root/proc"
mount -t proc proc "$root/proc"
mounts+=("$root/proc")
bind "$user_home/.rustup" "$root/root/.rustup" ro
bind "$user_home/.cargo" "$root/root/.cargo" ro
mkdir -p "$root/root/cargo-home"
if [[ $registry_cache -eq 1 ]]; then
    echo "==> cargo's registry: this machine's ($user_home/.cargo/registry), not downloaded"
    bind "$user_home/.cargo/registry" "$root/root/cargo-home/registry"
fi

inside=(env -i HOME=/root TERM=dumb LANG=C.UTF-8
    PATH=/root/.cargo/bin:/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin
    CARGO_HOME=/root/cargo-home RUSTUP_HOME=/root/.rustup)
echo "==> .ci/run inside (as root, no stdin)"
t1=$SECONDS
set +e
chroot "$root" "${inside[@]}" bash -c 'cd /work/senka && bash .ci/run' </dev/null
ci=$?
set -e
echo "==> .ci/run: exit $ci after $((SECONDS - t1))s"
if [[ $ci -ne 0 ]]; then
    echo "fresh_debian: FAIL (.ci/run exit $ci; root kept at $root)"
    exit 1
fi

echo "==> senka (the default scene) inside"
set +e
chroot "$root" "${inside[@]}" bash -c \
    'cd /work/senka && cargo run --release --features wgpu --quiet && file_magic=$(head -c 8 out/default.png | od -An -tx1 | tr -d " \n") && echo "out/default.png: $(stat -c %s out/default.png) bytes, magic $file_magic" && [ "$file_magic" = 89504e470d0a1a0a ]' </dev/null
rendered=$?
set -e
if [[ $rendered -ne 0 ]]; then
    echo "fresh_debian: FAIL (the default scene did not render; root kept at $root)"
    exit 1
fi
echo "fresh_debian: PASS ($((SECONDS - t0))s in all)"
cleanup
mounts=()
if [[ $keep -eq 0 ]]; then
    if ! findmnt -rn -o TARGET | grep -qF "$root"; then
        rm -rf --one-file-system "$root" "$root.debootstrap.log"
    else
        echo "fresh_debian.sh: something is still mounted under $root; left in place" >&2
    fi
fi
