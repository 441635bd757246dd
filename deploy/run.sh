#!/usr/bin/env bash
# Runs a compose node set with whatever engine this machine has, builds the image first when it is missing, and
# removes the set's containers and networks at the end. The exit status is mission's.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
repo=$(dirname "$here")

usage() {
  cat <<EOF
Usage: deploy/run.sh [-p PROJECT] [--rebuild] demo|split|COMPOSE_FILE [COMPOSE_UP_ARGS...]

Runs deploy/compose/demo.yaml (the demo, one container per node) or deploy/compose/split.yaml (offboard/onboard
groups joined by one internal network) with podman-compose, or docker compose when a Docker engine answers.
Exit status: mission's (0 = goal reached without a collision). Outputs: DTRRT_OUT_DIR (default
build/compose/PROJECT). Environment: DTRRT_DDS, DTRRT_DOMAIN, DTRRT_NAMESPACE, DTRRT_IMAGE (default dtrrt:latest),
DTRRT_ENGINE=podman|docker, and the scenario variables listed in split.yaml. CONTAINERS_CONF defaults to
deploy/containers.conf (podman on Debian 12 with hybrid cgroups needs it).
  -p, --project NAME  compose project name (default dtrrt-demo / dtrrt-split): run two sets at once under two
                      names and two DTRRT_DOMAIN values
  --rebuild           rebuild the image from build/bin first
EOF
}

project="" rebuild=0 file=""
while (($#)) && [[ -z $file ]]; do
  case $1 in
    -h | --help) usage; exit 0 ;;
    -p | --project) project=${2:?--project needs a name}; shift 2 ;;
    --rebuild) rebuild=1; shift ;;
    demo | split) file=$here/compose/$1.yaml; shift ;;
    -*) echo "unknown option $1" >&2; usage >&2; exit 2 ;;
    *) file=$(realpath "$1"); shift ;;
  esac
done
[[ -n $file ]] || { usage >&2; exit 2; }
[[ -f $file ]] || { echo "no compose file $file" >&2; exit 2; }
project=${project:-dtrrt-$(basename "$file" .yaml)}

# shellcheck source-path=SCRIPTDIR source=engine.sh
source "$here/engine.sh"
engine=$(find_engine)
compose_cmd=$(find_compose "$engine")
read -ra compose <<<"$compose_cmd"

export DTRRT_IMAGE=${DTRRT_IMAGE:-dtrrt:latest}
if ((rebuild)) || ! "$engine" image inspect "$DTRRT_IMAGE" >/dev/null 2>&1; then
  bash "$here/build-image.sh" --tag "$DTRRT_IMAGE"
fi
export DTRRT_OUT_DIR=${DTRRT_OUT_DIR:-$repo/build/compose/$project}
mkdir -p "$DTRRT_OUT_DIR"

down() {
  "${compose[@]}" -p "$project" -f "$file" down >/dev/null 2>&1 || true
  # podman-compose 1.0.x leaves the project's networks behind.
  if [[ $engine == podman ]]; then
    podman network ls -q --filter "label=io.podman.compose.project=$project" | xargs -r podman network rm >/dev/null
  fi
}
down  # what an interrupted run left
trap down EXIT
status=0
"${compose[@]}" -p "$project" -f "$file" up --exit-code-from mission "$@" || status=$?
echo "mission exit status $status; outputs in $DTRRT_OUT_DIR"
exit $status
