#!/usr/bin/env bash
# Installs, on Debian 12 (x86-64), every program `cargo fmu package` and `cargo fmu test`
# call beyond rustup's toolchain and Python, then checks that each one runs: the list, with
# the package of each, is scripts/tools.txt. A program that is still missing or does not
# run stops the script with the package that provides it, before any build starts.
#
#   sudo bash scripts/install-tools.sh            # install what is missing, then check
#   bash scripts/install-tools.sh --check         # check only (no root needed)
#
# The cross builds need no rustup target (only Debian's and PyPI's registries are used):
# Debian's rustc-web + cargo-web build std from rust-web-src for each target
# (-Zbuild-std); rustup's toolchain stays the default on PATH. rust-web-llvm, a Recommends
# of rustc-web, is named explicitly: apt-get runs with --no-install-recommends, and
# rustc-web strips Apple targets with its rust-objcopy; its llvm-22 brings llvm-lipo. Only
# what is used is installed: mingw-w64's win32 variant (not the posix one as well), the
# dynamically linked qemu-user (a quarter of qemu-user-static's size). zig and
# cargo-zigbuild (the macOS linker) come from PyPI, pinned in scripts/cross-requirements.txt,
# into the venv $CROSS_VENV (default target/cross/venv).
# With rustup online, `rustup target add x86_64-pc-windows-gnu x86_64-apple-darwin
# aarch64-apple-darwin aarch64-unknown-linux-gnu` replaces the rust-web packages.
set -euo pipefail
cd "$(dirname "$0")/.."

TOOLS=scripts/tools.txt
CROSS_VENV="${CROSS_VENV:-target/cross/venv}"
REQUIREMENTS=scripts/cross-requirements.txt
export CROSS_VENV

# The rows of tools.txt: package | check | what calls it.
rows() { grep -v '^\s*\(#\|$\)' "$TOOLS"; }
field() { cut -d'|' -f"$1" <<<"$2" | sed 's/^ *//; s/ *$//'; }

# check: every program runs; prints the missing ones with their package; exit 1 if any.
check() {
  local failed=0 row package test
  while IFS= read -r row; do
    package=$(field 1 "$row")
    test=$(field 2 "$row")
    if ! bash -c "$test" >/dev/null 2>&1; then
      echo "install-tools: missing or not running: \`$test\` ($(field 3 "$row")); provided by ${package/pypi:/PyPI }" >&2
      failed=1
    fi
  done < <(rows)
  return "$failed"
}

if [[ ${1:-} == --check ]]; then
  check && echo "install-tools: all $(rows | wc -l) tools of $TOOLS run"
  exit
fi

start=$SECONDS
# The packages of the tools that do not run (each once).
missing=()
while IFS= read -r row; do
  p=$(field 1 "$row")
  [[ $p == pypi:* || " ${missing[*]} " == *" $p "* ]] && continue
  bash -c "$(field 2 "$row")" >/dev/null 2>&1 || missing+=("$p")
done < <(rows)
if ((${#missing[@]})); then
  if [[ $(id -u) != 0 ]]; then
    echo "install-tools: needs root for: apt-get install ${missing[*]}" >&2
    exit 1
  fi
  echo "install-tools: apt-get install ${missing[*]}"
  apt-get update -q
  # -q (not -qq): apt's progress lines show that a long download is moving.
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"
  echo "install-tools: apt packages installed in $((SECONDS - start)) s"
fi

stamp="$CROSS_VENV/.cross-requirements"
if ! cmp -s "$REQUIREMENTS" "$stamp" 2>/dev/null; then
  t0=$SECONDS
  [[ -x "$CROSS_VENV/bin/python" ]] || python3 -m venv "$CROSS_VENV"
  "$CROSS_VENV/bin/python" -m pip install --disable-pip-version-check --no-input -q -r "$REQUIREMENTS"
  cp "$REQUIREMENTS" "$stamp"
  echo "install-tools: $REQUIREMENTS installed into $CROSS_VENV in $((SECONDS - t0)) s"
fi

if ! check; then
  echo "install-tools: the tools above are still missing after installing; install their packages and run again" >&2
  exit 1
fi
echo "install-tools: all $(rows | wc -l) tools of $TOOLS run ($((SECONDS - start)) s); $(/usr/bin/rustc --version), zig $("$CROSS_VENV/bin/python" -m ziglang version)"
