#!/usr/bin/env bash
# Installs the dependencies, then configures and builds into build/ (executables in build/bin/).
# With arguments, builds only those targets (the demo builds its six executables, not the tests).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
if (($#)); then
  cmake --build build -j "$(nproc)" --target "$@"
else
  cmake --build build -j "$(nproc)"
fi
