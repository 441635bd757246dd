#!/usr/bin/env bash
# Builds everything, then runs the whole test suite (unit, DDS and integration tests), then the unit, node and
# closed-loop tests once more under ASan and UBSan.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
# The bridge's tests use pinned npm packages (tests/bridge/package-lock.json).
if [[ ! -d tests/bridge/node_modules || tests/bridge/package-lock.json -nt tests/bridge/node_modules ]]; then
  (cd tests/bridge && npm ci --no-audit --no-fund)
fi
# Fast DDS leaves shared-memory segments behind when a process is killed; start from a clean /dev/shm.
fastdds shm clean >/dev/null 2>&1 || true
status=0
ctest --test-dir build --output-on-failure --timeout 600 -j 2 || status=$?
fastdds shm clean >/dev/null 2>&1 || true
# Then the unit, node and closed-loop tests again, built with ASan and UBSan (build/asan).
bash scripts/sanitize.sh address || status=$?
exit $status
