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
# The ASan + UBSan build compiles beside the main suite at idle priority (SCHED_IDLE): it takes only the CPU
# that the suite's node sets, which mostly wait on real time, leave unused, and never delays them.
mkdir -p build/asan
chrt --idle 0 bash scripts/sanitize.sh address --build-only >build/asan/background-build.log 2>&1 &
sanitize_build=$!
ctest --test-dir build --output-on-failure --timeout 600 -j 2 || status=$?
fastdds shm clean >/dev/null 2>&1 || true
# Then the unit, node and closed-loop tests again, in that build (build/asan).
if ! wait "$sanitize_build"; then
  echo "the sanitizer build failed:" >&2
  tail -n 50 build/asan/background-build.log >&2
fi
bash scripts/sanitize.sh address || status=$?
exit $status
