#!/usr/bin/env bash
# Installs fmi-sim (crates.io, the rust-fmi project's FMI 2.0/3.0 simulator CLI) into
# target/tools/fmi-sim, then (unless --install-only) runs tests/fmpy/test_importers_fmi3.py's
# fmi-sim tests: fmi-sim runs both FMUs' default experiment, with U at its start value and
# driven from an input CSV, and its outputs are compared with FMPy's simulate_fmu.
# Not part of `cargo fmu test`: building fmi-sim (arrow, bindgen) takes longer than that
# whole step budget allows (README, importers). Its bindgen needs Debian's libclang-dev,
# installed here with apt-get when missing and we are root.
# Needs: `cargo fmu package` run before (target/fmu/*.fmu) and the .venv of `cargo fmu test`.
set -euo pipefail
cd "$(dirname "$0")/.."

VERSION=0.7.0
ROOT=target/tools/fmi-sim
BIN="$ROOT/bin/fmi-sim"

if ! dpkg-query -W -f='${Status}' libclang-dev 2>/dev/null | grep -q 'install ok installed'; then
  if [ "$(id -u)" != 0 ]; then
    echo "fmi-sim needs Debian's libclang-dev (bindgen): apt-get install libclang-dev" >&2
    exit 1
  fi
  echo "==> installing Debian's libclang-dev for fmi-sim's bindgen (apt-get, once)"
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q libclang-dev \
    || { apt-get update -q && DEBIAN_FRONTEND=noninteractive apt-get install -y -q libclang-dev; }
fi

# fmi-sim 0.7.0 prints its version as "Error: fmi-sim 0.7.0" on stderr and exits 1
if [ -x "$BIN" ] && grep -q "fmi-sim $VERSION\$" <<<"$("$BIN" --version 2>&1 || true)"; then
  echo "==> fmi-sim $VERSION is installed ($BIN)"
else
  echo "==> cargo install --locked fmi-sim --version $VERSION --root $ROOT"
  cargo install --locked fmi-sim --version "$VERSION" --root "$ROOT"
fi

[ "${1:-}" = --install-only ] && exit 0
TRILAYER_FMI_SIM="$PWD/$BIN" .venv/bin/python -m pytest -ra -p no:cacheprovider \
  tests/fmpy/test_importers_fmi3.py -k fmi_sim
