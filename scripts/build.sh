#!/usr/bin/env bash
# Configures and builds rsc (Release) into ${RSC_BUILD_DIR:-build}.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${RSC_BUILD_DIR:-build}
JOBS=${RSC_JOBS:-$(nproc)}
EXTRA=()
[ "${CI:-}" = "true" ] && EXTRA+=(-DRSC_WERROR=ON)
gen=()
command -v ninja >/dev/null && gen=(-G Ninja)
if [ ! -f "$BUILD_DIR/CMakeCache.txt" ]; then
  cmake -S . -B "$BUILD_DIR" "${gen[@]}" -DCMAKE_BUILD_TYPE=Release "${EXTRA[@]}" "$@"
elif [ $# -gt 0 ] || [ ${#EXTRA[@]} -gt 0 ]; then
  cmake -S . -B "$BUILD_DIR" "${EXTRA[@]}" "$@"
fi
cmake --build "$BUILD_DIR" -j "$JOBS"
