#!/usr/bin/env bash
# Builds the unit, node and closed-loop tests with clang and a sanitizer in their own build directory, then
# runs them (ctest labels core, eval, launch, nodes and closed_loop; the node tests start the sanitized node
# executables). Any report fails the test that caused it. The transport label's DDS round trips are left to
# the release build (CI time); the DDS fuzzers run the same conversions under ASan.
#   bash scripts/sanitize.sh [address|thread] [--build-only] [CTEST_ARGS...]
#     address  ASan + UBSan (the default; .ci/run runs it), into build/asan
#     thread   ThreadSanitizer, into build/tsan; by default only the node tests (-L nodes)
#     --build-only  build, run nothing (scripts/test.sh builds beside the main suite, then runs)
# DTRRT_SANITIZE_BUILD sets the build directory.
set -euo pipefail
cd "$(dirname "$0")/.."

kind=${1:-address}
(($#)) && shift
build_only=0
if [[ ${1:-} == --build-only ]]; then
  build_only=1
  shift
fi
case $kind in
  address) labels='^(core|eval|launch|nodes|closed_loop)$' ;;
  thread) labels='^nodes$' ;;
  *) echo "sanitize.sh: unknown sanitizer '$kind' (address or thread)" >&2; exit 2 ;;
esac
command -v clang++-14 >/dev/null || { echo "sanitize.sh: clang++-14 missing (bash scripts/deps.sh)" >&2; exit 2; }
build=${DTRRT_SANITIZE_BUILD:-build/${kind/address/asan}}
build=${build/thread/tsan}
start=$SECONDS
mkdir -p "$build"

# Ninja when the directory is new (see fuzz.sh). -O1: a third of -O0's test time for a little more build.
generator=()
[[ ! -f $build/CMakeCache.txt ]] && command -v ninja >/dev/null && generator=(-G Ninja)
flags="-O1 -gline-tables-only"
CC=clang-14 CXX=clang++-14 cmake "${generator[@]}" -S . -B "$build" -DDTRRT_SANITIZE="$kind" \
  -DDTRRT_BUILD_BENCHMARKS=OFF -DCMAKE_BUILD_TYPE=Sanitize -DCMAKE_C_FLAGS_SANITIZE="$flags" \
  -DCMAKE_CXX_FLAGS_SANITIZE="$flags" >"$build/configure.log" 2>&1 ||
  { cat "$build/configure.log" >&2; exit 1; }
# The test executables of those labels, and the nodes that the node tests start.
targets=(dtrrt_core_tests test_atomic_file dtrrt_eval_tests launch_unit_test launch_process_test
  test_mapping_logic test_localization_logic test_localization_replay test_localization_kill test_mapping_node
  test_service_params test_input_checks test_node_startup closed_loop_tests onboard_tests
  mapping localization planner_node sim_node mission)
cmake --build "$build" -j "$(nproc)" --target "${targets[@]}" >"$build/build.log" 2>&1 ||
  { tail -n 50 "$build/build.log" >&2; exit 1; }
echo "sanitize ($kind): built in $((SECONDS - start)) s"
((build_only)) && exit 0

# Third-party libraries are not instrumented: what they leak at exit (DDS singletons) is theirs, not ours.
supp=$PWD/scripts/sanitizers
# new_delete_type_mismatch=0: Fast DDS 2.9.1's own ~RTPSWriter and ~RTPSReader free a member with the wrong
# size (libfastrtps.so, on every writer and reader deleted), and ASan cannot suppress that check per library.
# Our code is held to it at compile time instead (-Wnon-virtual-dtor, and -Wall's -Wdelete-non-virtual-dtor).
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:strict_string_checks=1:check_initialization_order=1"
ASAN_OPTIONS+=":new_delete_type_mismatch=0"
export LSAN_OPTIONS="suppressions=$supp/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:suppressions=$supp/ubsan.supp"
export TSAN_OPTIONS="halt_on_error=0:exitcode=66:second_deadlock_stack=1:suppressions=$supp/tsan.supp"
fastdds shm clean >/dev/null 2>&1 || true
status=0
ctest --test-dir "$build" -L "$labels" --output-on-failure --timeout 900 -j 2 "$@" || status=$?
fastdds shm clean >/dev/null 2>&1 || true
echo "sanitize ($kind): $((SECONDS - start)) s in all"
exit $status
