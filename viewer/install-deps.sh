#!/usr/bin/env bash
# Installs the viewer's npm packages exactly as package-lock.json pins them (`npm ci`), unless
# node_modules already holds that lock. Used by scripts/setup.sh and by the build.
set -euo pipefail
cd "$(dirname "$0")"
if cmp -s package-lock.json node_modules/.rsc-lock 2>/dev/null; then exit 0; fi
echo "rsc viewer: npm ci (three, urdf-loader, esbuild, puppeteer-core as pinned in package-lock.json)" >&2
npm ci --no-audit --no-fund --loglevel=error
cp package-lock.json node_modules/.rsc-lock
