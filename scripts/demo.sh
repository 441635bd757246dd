#!/usr/bin/env bash
# Builds what the demo needs (the node executables and the launcher, not the tests and benchmarks), then runs
# the demo: the whole node set on the project's own demo world, headless.
# It ends with a summary (the goal reached or not, travel time, clearance, plan times) and writes
# build/demo/demo.svg, the executed path over the planner's final trees. Exit status 0 = goal reached.
# Pass a node-set file to run another one, e.g. `bash scripts/demo.sh deploy/demo-mixed.yaml`.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh planner_node controller_node sim_node mapping localization mission bridge dtrrt_launch
nodeset=${1:-deploy/demo-fastdds.yaml}
shift || true
mkdir -p build/demo
fastdds shm clean >/dev/null 2>&1 || true
exec build/bin/dtrrt_launch "$nodeset" --set out_dir="$PWD/build/demo" "$@"
