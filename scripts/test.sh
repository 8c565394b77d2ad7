#!/usr/bin/env bash
# Fresh machine to a full test run: installs packages, builds, runs every test with CTest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
cd "${RSC_BUILD_DIR:-build}"
ctest --output-on-failure -j "${RSC_JOBS:-$(nproc)}" "$@"
