#!/usr/bin/env bash
# Installs the dependencies, then configures and builds into build/ (executables in build/bin/).
# With arguments, builds only those targets (the demo builds its six executables, not the tests).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
# Ninja when the directory is new: it starts each file as soon as its headers exist, where make waits for
# whole libraries. An existing directory keeps the generator it was made with.
generator=()
[[ ! -f build/CMakeCache.txt ]] && command -v ninja >/dev/null && generator=(-G Ninja)
cmake "${generator[@]}" -S . -B build -DCMAKE_BUILD_TYPE=Release
if (($#)); then
  cmake --build build -j "$(nproc)" --target "$@"
else
  cmake --build build -j "$(nproc)"
fi
