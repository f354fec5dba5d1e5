#!/usr/bin/env bash
# Builds the web viewer's bundle, viewer/dist/{index.html,viewer.js,viewer.css}, with npm:
# `npm ci` (from the lock file) when node_modules is missing or older than the lock, then
# `npm run build` (esbuild) when a source is newer than the bundle. Quiet when up to date.
set -euo pipefail
cd "$(dirname "$0")/../viewer"
if ! command -v npm >/dev/null 2>&1; then
  echo "build-viewer: npm is missing (scripts/install-deps.sh installs it)" >&2
  exit 1
fi
if [ ! -f node_modules/.package-lock.json ] || [ package-lock.json -nt node_modules/.package-lock.json ]; then
  echo "build-viewer: npm ci (three.js, uPlot, esbuild, playwright-core)" >&2
  npm ci --no-audit --no-fund --loglevel=error
fi
if [ ! -f dist/viewer.js ] || [ -n "$(find src build.mjs package-lock.json -newer dist/viewer.js -print -quit)" ]; then
  npm run --silent build
fi
