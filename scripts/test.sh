#!/usr/bin/env bash
# Builds everything, then runs the whole test suite (unit, DDS and integration tests), a short pass of every
# fuzzer, and the unit, node and closed-loop tests once more under ASan and UBSan.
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
# The ASan + UBSan build and the fuzzers' build compile beside the main suite at idle priority (SCHED_IDLE):
# they take only the CPU that the suite's node sets, which mostly wait on real time, leave unused, and never
# delay them.
mkdir -p build/asan build/fuzz
export DTRRT_FUZZ_BUILD=$PWD/build/fuzz DTRRT_FUZZ_OPT=0 DTRRT_FUZZ_JOBS=2
(
  chrt --idle 0 bash scripts/sanitize.sh address --build-only
  chrt --idle 0 bash scripts/fuzz.sh --build-only
) >build/background-build.log 2>&1 &
background=$!
ctest --test-dir build --output-on-failure --timeout 600 -j 2 || status=$?
fastdds shm clean >/dev/null 2>&1 || true
if ! wait "$background"; then
  echo "a background build failed (it is retried below):" >&2
  tail -n 50 build/background-build.log >&2
fi
# A short pass of every fuzzer (10 s each, two at a time), then the unit, node and closed-loop tests again
# under ASan and UBSan (build/asan).
bash scripts/fuzz.sh 10 || status=$?
bash scripts/sanitize.sh address || status=$?
exit $status
