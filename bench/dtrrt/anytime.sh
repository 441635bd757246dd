#!/usr/bin/env bash
# The planner's anytime tables (issue 12): every scenario of the bench's set, --budget-s 1 on the CPU clock.
#   bash bench/dtrrt/anytime.sh [SEEDS (100)] [more dtrrt_bench options...]
# Run after a build (build/bin/dtrrt_bench and build/scenarios/ exist). The set: the three public scenarios of
# ../shared/scenarios and the bench's own six (bench/scenarios/make_scenarios.py, drawn into build/scenarios/).
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
seeds="${1:-100}"
shift || true
shared="$root/../shared/scenarios"
own="$root/build/scenarios"
for f in "$root/build/bin/dtrrt_bench" "$own/long_aisles.scenario.yaml" "$shared/open.scenario.yaml"; do
  [[ -e "$f" ]] || { echo "anytime.sh: $f is missing (build first: cmake --build build)" >&2; exit 2; }
done
exec "$root/build/bin/dtrrt_bench" --planner dtrrt --seeds "$seeds" --budget-s 1 --clock cpu "$@" \
  "$shared"/{open,obstacles,narrow}.scenario.yaml \
  "$own"/{facing_away,warehouse,maze,pillars,zigzag,long_aisles}.scenario.yaml
