#!/usr/bin/env bash
# Makes docs/viewer.png: the built-in viewer in headless Chromium, mid-run on the `open` scenario (the bridge's
# viewer test, tests/bridge/cases.py viewer, with its screenshots kept). Needs a build (bash scripts/build.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
DTRRT_BIN_DIR=$PWD/build/bin DTRRT_SHARED_DIR=${DTRRT_SHARED_DIR:-$PWD/../shared} DTRRT_SCREENSHOT_DIR=$out \
  python3 tests/bridge/cases.py viewer
cp "$out/viewer-midrun.png" docs/viewer.png
cp "$out/viewer-phone.png" docs/viewer-phone.png
echo "wrote docs/viewer.png and docs/viewer-phone.png"
