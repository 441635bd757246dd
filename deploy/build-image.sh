#!/usr/bin/env bash
# Builds the node image with no network access: the executables of BIN_DIR, the shared libraries ldd lists for
# them, the dynamic loader and the deploy data, imported as a single-layer image (no base image, no shell).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
repo=$(dirname "$here")
nodes=(planner_node controller_node sim_node mapping localization mission dtrrt_launch)
optional=(dds_latency_bench bridge)  # when they were built: figures across containers, and the viewer

usage() {
  cat <<EOF
Usage: deploy/build-image.sh [--tag IMAGE] [BIN_DIR]

Builds the image IMAGE (default dtrrt:latest) from BIN_DIR (default $repo/build/bin): ${nodes[*]}
(and ${optional[*]} when present), their shared libraries and the dynamic loader, deploy/maps, deploy/worlds,
deploy/config and the shared scenarios (DTRRT_SHARED_DIR, default $repo/../shared), laid out under /dtrrt.
No network access: no base image is pulled. Engine: podman, or docker when 'docker info' works
(DTRRT_ENGINE=podman|docker picks one). Build the executables first: bash scripts/build.sh ${nodes[*]}
EOF
}

tag=dtrrt:latest
bin_dir=$repo/build/bin
while (($#)); do
  case $1 in
    -h | --help) usage; exit 0 ;;
    --tag) tag=${2:?--tag needs a value}; shift 2 ;;
    -*) echo "unknown option $1" >&2; usage >&2; exit 2 ;;
    *) bin_dir=$1; shift ;;
  esac
done

# shellcheck source-path=SCRIPTDIR source=engine.sh
source "$here/engine.sh"
engine=$(find_engine)
for exe in "${nodes[@]}"; do
  [[ -x $bin_dir/$exe ]] || { echo "$bin_dir/$exe is missing: bash scripts/build.sh ${nodes[*]}" >&2; exit 1; }
done
shared=${DTRRT_SHARED_DIR:-$repo/../shared}
[[ -f $shared/scenarios/robot.yaml ]] || { echo "no scenarios in $shared (set DTRRT_SHARED_DIR)" >&2; exit 1; }

rootfs=$(mktemp -d "${TMPDIR:-/tmp}/dtrrt-rootfs.XXXXXX")
trap 'rm -rf "$rootfs"' EXIT
mkdir -p "$rootfs"/{dtrrt/bin,dtrrt/deploy,etc,tmp,out}
chmod 1777 "$rootfs/tmp"

exes=("${nodes[@]}")
for exe in "${optional[@]}"; do [[ -x $bin_dir/$exe ]] && exes+=("$exe"); done
for exe in "${exes[@]}"; do
  cp "$bin_dir/$exe" "$rootfs/dtrrt/bin/"
  # Each library lands at the path the loader found it, so the loader's default directories find it again.
  ldd "$bin_dir/$exe" | awk '/not found/ { print "missing:" $1; next } $(NF-1) ~ /^\// { print $(NF-1) }'
done | sort -u | while read -r lib; do
  [[ $lib == missing:* ]] && { echo "ldd: ${lib#missing:} not found" >&2; exit 1; }
  cp -L --parents "$lib" "$rootfs/"
done

cp -r "$repo/deploy/maps" "$repo/deploy/worlds" "$repo/deploy/config" "$rootfs/dtrrt/deploy/"
cp -r "$shared/scenarios" "$rootfs/dtrrt/"
# glibc's built-in files and dns lookups (merged into libc since 2.34) serve --dds-peer's service names.
echo "hosts: files dns" >"$rootfs/etc/nsswitch.conf"
touch "$rootfs/etc/hosts" "$rootfs/etc/resolv.conf"

old=$("$engine" image inspect --format '{{.Id}}' "$tag" 2>/dev/null || true)
quiet=()
[[ $engine == podman ]] && quiet=(--quiet)  # docker import is terse already
tar --owner=0 --group=0 --numeric-owner -C "$rootfs" -c . |
  "$engine" import "${quiet[@]}" --change "ENV PATH=/dtrrt/bin" --change "WORKDIR /dtrrt" - "$tag" >/dev/null
# The image the tag named before is left dangling: remove it unless a container still uses it.
new=$("$engine" image inspect --format '{{.Id}}' "$tag")
if [[ -n $old && $old != "$new" ]]; then "$engine" rmi "$old" >/dev/null 2>&1 || true; fi
echo "built $tag with $engine: $(du -sh "$rootfs" | cut -f1), ${exes[*]}"
