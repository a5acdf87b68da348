#!/usr/bin/env bash
# A new user's first run, proven in a fresh Debian 12 root: debootstrap a minimal root
# (variant minbase, from this machine's Debian mirror), install in it only what README.md
# names as prerequisites, clone this repository into it and run the README's two commands,
# `cargo fmu demo` and then `cargo fmu test`. Prints, per step, wall time, CPU time
# (user + sys of the step's processes) and the load average (the machine may be shared),
# and what was downloaded: apt (MB of .deb files), pip (MB of its cache) and crates.
#
#   sudo bash scripts/fresh-machine.sh [ROOT]     # ROOT: default /var/tmp/trilayer-fresh
#
# What is not as on a real fresh machine, and why:
# - Rust: rustup cannot download a toolchain here, so the host's rustup toolchain
#   ($RUST_TOOLCHAIN, default: the one running `rustc` here) is bind-mounted read-only at
#   /opt/rust and put first on PATH: what `rustup default stable` gives, without the rustup
#   proxies. gcc and libc6-dev are installed with it (rustc links through `cc`; every Rust
#   install needs a C linker).
# - The egress proxy's CA certificates of this machine (/usr/local/share/ca-certificates)
#   are copied into the root, and PIP_CERT points pip at the system bundle (Debian 12's
#   pip 23 reads only its own certifi bundle otherwise). A machine without such a proxy
#   needs neither.
# - The repository is cloned from this checkout's HEAD (committed state only), on the host.
# Everything runs inside the chroot: Wine (it only needs /proc, /dev and /tmp), qemu-user
# (called directly as qemu-aarch64-static -L ..., no binfmt_misc), headless Chromium
# (--no-sandbox, /dev/shm).
set -euo pipefail
[[ $(id -u) == 0 ]] || { echo "fresh-machine: needs root (debootstrap, chroot, mount)" >&2; exit 1; }
command -v debootstrap >/dev/null || { echo "fresh-machine: apt-get install debootstrap" >&2; exit 1; }

repo=$(cd "$(dirname "$0")/.." && pwd)
root="${1:-/var/tmp/trilayer-fresh}"
toolchain="${RUST_TOOLCHAIN:-$(rustc --print sysroot)}"
commit=$(git -C "$repo" rev-parse "${COMMIT:-HEAD}")
# The first Debian mirror of this machine's apt sources (deb822 or one-line format).
mirror=$(sed -n 's/^URIs: *\(http[^ ]*\/debian\)\/\?$/\1/p' /etc/apt/sources.list.d/*.sources 2>/dev/null | head -n 1)
[[ -n $mirror ]] || mirror=$(awk '$1 == "deb" && $2 ~ /\/debian\/?$/ { print $2; exit }' /etc/apt/sources.list 2>/dev/null)
[[ -n $mirror ]] || mirror=http://deb.debian.org/debian
summary=()
log_dir="$root.logs"

unmount() {
  for m in dev sys proc opt/rust; do
    if mountpoint -q "$root/$m" 2>/dev/null; then umount -R -l "$root/$m" || true; fi
  done
}
trap unmount EXIT

load() { cut -d' ' -f1-3 /proc/loadavg; }
deb_mb() { du -cb "$root"/var/cache/apt/archives/*.deb 2>/dev/null | awk 'END { printf "%.0f", $1 / 1e6 }' || true; }

# step NAME COMMAND...: run it, its output to the terminal and to $log_dir/NAME.log, and
# record wall, CPU (user + sys of the children) and the load average before and after.
step() {
  local name=$1; shift
  local load0 t0 c0 c1 rc=0
  load0=$(load)
  t0=$(date +%s.%N)
  cpu; c0=$(cpu_value)
  echo; echo "=== fresh-machine: $name"
  # errexit holds inside the subshell (it would not in a `|| ...` context)
  set +e
  (set -e; "$@") 2>&1 | tee "$log_dir/$name.log"
  rc=${PIPESTATUS[0]}
  set -e
  cpu; c1=$(cpu_value)
  local wall cpu_s
  wall=$(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { print b - a }')
  cpu_s=$(awk -v a="$c0" -v b="$c1" 'BEGIN { print b - a }')
  summary+=("$(printf '%-28s %7.0f s wall %7.0f s CPU   load %s -> %s' "$name" "$wall" "$cpu_s" "$load0" "$(load)")")
  if [[ $rc != 0 ]]; then
    echo "=== fresh-machine: $name FAILED (exit $rc), log in $log_dir/$name.log" >&2
    report
    exit "$rc"
  fi
}

# CPU seconds (user + sys) of this shell's ended children, from bash's `times` (run in
# this shell: in a $(...) subshell it would count the subshell's children only).
cpu() {
  times >"$log_dir/.times"
  sed -n 2p "$log_dir/.times" | awk '{
    s = 0
    for (i = 1; i <= 2; i++) { split($i, a, "m"); s += a[1] * 60 + a[2] }
    printf "%.1f", s }' >"$log_dir/.cpu"
}
cpu_value() { cat "$log_dir/.cpu"; }

report() {
  echo
  echo "=== fresh-machine summary (commit ${commit:0:12}, $(nproc) cores, $(date -u '+%F %H:%M UTC'))"
  printf '%s\n' "${summary[@]}"
  # pip keeps no cache in the venvs' installs: its "Downloading NAME (SIZE)" lines count.
  local pip crates crate_mb
  pip=$(cat "$log_dir"/*.log 2>/dev/null | grep -a -o 'Downloading [^ ]* ([0-9.]* [kM]B)' |
    awk '{ v = $3; gsub(/\(/, "", v); if ($4 ~ /kB/) v /= 1000; s += v; n++ } END { printf "%d files, %.0f MB", n, s }') || true
  crates=$(find "$root/root/.cargo/registry/cache" -name '*.crate' 2>/dev/null | wc -l) || true
  crate_mb=$(find "$root/root/.cargo/registry/cache" -name '*.crate' -printf '%s\n' 2>/dev/null |
    awk '{ s += $1 } END { printf "%.0f", s / 1e6 }') || true
  echo "downloaded: debootstrap ${base_mb:-?} MB of .deb files, apt ${apt_mb:-$(deb_mb)} MB after it (the prerequisites ${prereq_mb:-?} MB), pip ${pip:-?}, $crates crates (${crate_mb:-0} MB)"
}

in_root() {
  chroot "$root" /usr/bin/env -i HOME=/root LANG=C.UTF-8 TERM=dumb \
    PATH=/opt/rust/bin:/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
    PIP_CERT=/etc/ssl/certs/ca-certificates.crt \
    bash -c "$1"
}

make_root() {
  unmount
  rm -rf "$root"
  debootstrap --variant=minbase bookworm "$root" "$mirror"
}

mount_root() {
  mount -t proc proc "$root/proc"
  mount -t sysfs sys "$root/sys"
  mount --rbind /dev "$root/dev" && mount --make-rslave "$root/dev"
  mkdir -p "$root/opt/rust"
  mount --bind -o ro "$toolchain" "$root/opt/rust"
  cp /etc/resolv.conf "$root/etc/resolv.conf"
  # The Debian suites of this machine's apt sources, as a Debian 12 installer writes them
  # (debootstrap's own sources.list has bookworm main only, without the updates and the
  # security suite, where rustc-web and rust-web-llvm are).
  rm -f "$root/etc/apt/sources.list"
  grep -l 'debian' /etc/apt/sources.list.d/*.sources 2>/dev/null | xargs -r cp -t "$root/etc/apt/sources.list.d/"
  [[ -n $(ls "$root"/etc/apt/sources.list.d/ 2>/dev/null) ]] || grep '^deb .*debian' /etc/apt/sources.list >"$root/etc/apt/sources.list"
  cat "$root"/etc/apt/sources.list.d/* "$root/etc/apt/sources.list" 2>/dev/null | grep -E '^(URIs|Suites|deb )' || true
  # No services start in the root.
  printf '#!/bin/sh\nexit 101\n' >"$root/usr/sbin/policy-rc.d"
  chmod +x "$root/usr/sbin/policy-rc.d"
}

prerequisites() {
  mkdir -p "$root/usr/local/share/ca-certificates"
  cp /usr/local/share/ca-certificates/*.crt "$root/usr/local/share/ca-certificates/" 2>/dev/null || true
  in_root 'apt-get update -q && DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends \
    python3 python3-venv git ca-certificates gcc libc6-dev && update-ca-certificates'
  in_root 'rustc --version && cargo --version && python3 --version && git --version'
}

clone() {
  git clone -q --no-hardlinks "$repo" "$root/root/trilayer-fmu"
  git -C "$root/root/trilayer-fmu" checkout -q "$commit"
  echo "cloned $commit into /root/trilayer-fmu"
}

mkdir -p "$(dirname "$root")"
rm -rf "$log_dir"
mkdir -p "$log_dir"
echo "fresh-machine: root $root, mirror $mirror, Rust toolchain $toolchain, commit $commit"
step "debootstrap (minbase)" make_root
base_mb=$(deb_mb)
rm -f "$root"/var/cache/apt/archives/*.deb
step "mount, resolv.conf" mount_root
step "prerequisites (apt)" prerequisites
prereq_mb=$(deb_mb)
step "git clone" clone
step "cargo fmu demo" in_root 'cd /root/trilayer-fmu && cargo fmu demo'
step "cargo fmu test" in_root 'cd /root/trilayer-fmu && cargo fmu test'
apt_mb=$(deb_mb)
report
