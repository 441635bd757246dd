#!/usr/bin/env bash
# Builds everything, then runs the demo.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
exec build/bin/dds_latency_bench --sizes 64,1024,102400,1048576 --pairs all --csv build/dds_latency.csv
