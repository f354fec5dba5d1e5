#!/usr/bin/env bash
# The web viewer end to end in headless chromium: plan the demo scene, validate it on a coarse
# grid with packed particle frames, write the viewer folder, and run viewer/test/viewer.test.mjs
# on it (playwright-core). The screenshot lands in the build folder.
#   viewer_browser_test.sh POURPLAN DATA_DIR VIEWER_DIR SCREENSHOT
set -euo pipefail
pourplan=$1 data=$2 viewer=$3 screenshot=$4
if [ ! -f "$viewer/dist/viewer.js" ] || [ ! -d "$viewer/node_modules/playwright-core" ]; then
  echo "viewer test: the viewer is not built ($viewer/dist, $viewer/node_modules): run make viewer" >&2
  exit 1
fi
work=$(pwd)/viewer_browser_test
rm -rf "$work"
mkdir -p "$work"
cd "$work"
scene="$data/scenes/demo.yaml"
"$pourplan" plan "$scene" -o plan.json > plan.log
"$pourplan" validate "$scene" plan.json -o report.json --dx 0.012 --out frames --fps 2 > validate.log
POURPLAN_VIEWER_DIR="$viewer/dist" "$pourplan" view plan.json report.json -o view
POURPLAN_VIEWER_DIR="$viewer/dist" "$pourplan" view plan.json -o view_plan_only
node "$viewer/test/viewer.test.mjs" view plan.json "$screenshot" view_plan_only
