#!/usr/bin/env bash
# Fresh machine to a compiled strategy: installs packages, builds, compiles the arch scene.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
./build/tool/rsc compile examples/arch.rscene -o out/arch "$@"
