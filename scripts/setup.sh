#!/usr/bin/env bash
# Installs every Debian package rsc's build, tests and benchmarks need. Idempotent:
# packages already present are left alone; apt is only called when something is missing.
set -euo pipefail
PKGS=(
  build-essential cmake ninja-build pkg-config git ccache
  libyaml-cpp-dev liburdfdom-dev liburdfdom-headers-dev libassimp-dev
  libompl-dev libboost-serialization-dev libboost-filesystem-dev libboost-system-dev libode-dev
  libfcl-dev libccd-dev libeigen3-dev libgraphviz-dev graphviz
  libcli11-dev nlohmann-json3-dev libgtest-dev libgmock-dev libbenchmark-dev
  mona clang libclang-rt-14-dev
  chromium fonts-dejavu-core
  pybind11-dev python3-pybind11 python3-dev
)
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# The viewer (viewer/, docs/viewer.md) needs Node.js and npm; a Node.js already installed
# from elsewhere (it ships its own npm) is kept.
if ! command -v node >/dev/null || ! command -v npm >/dev/null; then missing+=(nodejs npm); fi
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  echo "rsc setup: installing ${missing[*]}" >&2
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "rsc setup: all packages present" >&2
fi
# The viewer's npm packages, exactly as viewer/package-lock.json pins them (npm ci).
if command -v npm >/dev/null; then
  bash "$(dirname "$0")/../viewer/install-deps.sh"
else
  echo "rsc setup: no npm: the viewer (rsc view) will be disabled" >&2
fi
