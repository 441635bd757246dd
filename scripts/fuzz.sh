#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/) with clang in their own build directory and runs each for SECONDS
# (default 60) from its seed corpus (fuzz/corpus/) plus what earlier runs found (build-fuzz/corpus/). Prints
# executions and coverage (libFuzzer's cov and ft) per target; exits 1 when a target crashed, leaked, timed
# out or ran out of memory, naming the input that reproduces it (build-fuzz/bin/fuzz_TARGET FILE runs it
# again).
#   bash scripts/fuzz.sh [--build-only] [SECONDS] [TARGET...]
#       targets: map_loader pose_log dds_fastdds dds_cyclonedds node_set bridge_client (default: all)
# DTRRT_FUZZ_BUILD sets the build directory (default build-fuzz), DTRRT_FUZZ_JOBS how many targets run at once
# (default 1), DTRRT_FUZZ_OPT the optimisation level (default 1; CI's short pass builds at 0, in three
# quarters of the time, and runs half as fast). scripts/test.sh builds at idle priority beside the main
# suite (--build-only) and runs each target for 10 s after it.
set -euo pipefail
cd "$(dirname "$0")/.."

all_targets=(map_loader pose_log dds_fastdds dds_cyclonedds node_set bridge_client)
seconds=60
build_only=0
if [[ ${1:-} == --build-only ]]; then
  build_only=1
  shift
fi
if (($#)) && [[ $1 =~ ^[0-9]+$ ]]; then
  seconds=$1
  shift
fi
targets=("$@")
((${#targets[@]})) || targets=("${all_targets[@]}")
for t in "${targets[@]}"; do
  if [[ " ${all_targets[*]} " != *" $t "* ]]; then
    echo "fuzz.sh: unknown target '$t' (${all_targets[*]})" >&2
    exit 2
  fi
done
command -v clang++-14 >/dev/null || { echo "fuzz.sh: clang++-14 missing (bash scripts/deps.sh)" >&2; exit 2; }

build=${DTRRT_FUZZ_BUILD:-build-fuzz}
start=$SECONDS
mkdir -p "$build"
# Ninja, when the directory is new: it starts each file as soon as its headers exist, where make waits for
# whole libraries (a third longer here). Line tables only: quick to build, and reports name the line.
generator=()
[[ ! -f $build/CMakeCache.txt ]] && command -v ninja >/dev/null && generator=(-G Ninja)
flags="-O${DTRRT_FUZZ_OPT:-1} -gline-tables-only"
CC=clang-14 CXX=clang++-14 cmake "${generator[@]}" -S . -B "$build" -DDTRRT_FUZZ=ON -DDTRRT_BUILD_TESTS=OFF \
  -DDTRRT_BUILD_BENCHMARKS=OFF -DCMAKE_BUILD_TYPE=Fuzz -DCMAKE_C_FLAGS_FUZZ="$flags" \
  -DCMAKE_CXX_FLAGS_FUZZ="$flags" >"$build/configure.log" 2>&1 ||
  { cat "$build/configure.log" >&2; exit 1; }
cmake --build "$build" -j "$(nproc)" --target "${targets[@]/#/fuzz_}" >"$build/build.log" 2>&1 ||
  { tail -n 50 "$build/build.log" >&2; exit 1; }
echo "fuzz: built ${#targets[@]} target(s) in $((SECONDS - start)) s"
((build_only)) && exit 0

# Both vendors' DDS targets read the same CDR seeds.
seed_dir() { case $1 in dds_*) echo fuzz/corpus/dds ;; *) echo "fuzz/corpus/$1" ;; esac; }

# One target: its log, exit code and wall time land in $build/logs/.
run() {
  local t=$1 rc=0 began=$SECONDS
  local corpus="$build/corpus/$t" artifacts="$build/artifacts/$t" log="$build/logs/$t.log"
  mkdir -p "$corpus" "$artifacts"
  # New inputs go to the first directory (the build's), never into the seeds in the repository.
  "$build/bin/fuzz_$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$artifacts/" "$corpus" "$(seed_dir "$t")" >"$log" 2>&1 || rc=$?
  echo "$rc $((SECONDS - began))" >"$build/logs/$t.result"
}

# DTRRT_FUZZ_JOBS targets at a time (default 1: each gets a core of its own on a shared machine).
mkdir -p "$build/logs"
jobs=${DTRRT_FUZZ_JOBS:-1}
for t in "${targets[@]}"; do
  while (($(jobs -rp | wc -l) >= jobs)); do wait -n || true; done
  run "$t" &
done
wait

failed=()
for t in "${targets[@]}"; do
  log="$build/logs/$t.log"
  read -r rc took <"$build/logs/$t.result"
  last=$(grep -E '^#[0-9]+' "$log" | tail -n 1 || true)
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
  cov=$(sed -n 's/.* cov: \([0-9]*\).*/\1/p' <<<"$last")
  ft=$(sed -n 's/.* ft: \([0-9]*\).*/\1/p' <<<"$last")
  corp=$(sed -n 's/.* corp: \([0-9]*\)\/.*/\1/p' <<<"$last")
  printf 'fuzz %-15s %10s execs in %4s s  cov %6s  ft %6s  corpus %5s' "$t" "${execs:-?}" "$took" \
    "${cov:-?}" "${ft:-?}" "${corp:-?}"
  if ((rc == 0)); then
    echo "  ok"
    continue
  fi
  failed+=("$t")
  reproducer=$(sed -n 's/.*Test unit written to \(.*\)$/\1/p' "$log" | tail -n 1)
  echo "  FAILED (exit $rc)"
  echo "  reproducer: ${reproducer:-none written, see $log}"
  echo "  replay:     $build/bin/fuzz_$t ${reproducer:-FILE}"
  grep -E -A 12 '^==[0-9]+==ERROR|runtime error|^==[0-9]+== ERROR|ALARM|out-of-memory|deadly signal' "$log" |
    grep -v '^ *#[0-9]' | head -n 20 | sed 's/^/    /'
done
echo "fuzz: ${#targets[@]} target(s), $((SECONDS - start)) s in all"
if ((${#failed[@]})); then
  echo "fuzz: FAILED: ${failed[*]} (logs in $build/logs/)"
  exit 1
fi
