#!/usr/bin/env bash
# Installs every Debian 12 package the project needs to build, test and run. Safe to re-run.
set -euo pipefail
packages=(
  build-essential cmake pkg-config git
  cyclonedds-dev cyclonedds-tools libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  libeigen3-dev libprotobuf-dev protobuf-compiler
  libgtest-dev libgmock-dev
  libyaml-cpp-dev libcli11-dev libspdlog-dev libfmt-dev libnanoflann-dev
  libwebsocketpp-dev libasio-dev nlohmann-json3-dev libpng-dev
  iproute2 procps python3
  # DDS Security: scripts/make_pki.sh makes the test PKI with the openssl command (tests/security)
  openssl
  # containers (deploy/run.sh, tests/deploy/containers): podman as root, netavark for DNS on internal networks
  podman podman-compose runc netavark aardvark-dns iptables nftables
  # the bridge's tests: Foxglove's own client (npm packages, tests/bridge) and the viewer in headless Chromium
  nodejs chromium
  # the fuzzers (scripts/fuzz.sh, ctest label fuzz): clang with libFuzzer and the sanitizer runtimes; ninja
  clang-14 libclang-rt-14-dev ninja-build
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# npm comes with nodejs from NodeSource; Debian's nodejs needs Debian's npm beside it.
command -v npm >/dev/null 2>&1 || dpkg-query -W -f='${Status}' npm 2>/dev/null | grep -q "install ok installed" ||
  missing+=(npm)
if ((${#missing[@]})); then
  sudo_cmd=()
  [[ $(id -u) -ne 0 ]] && sudo_cmd=(sudo)
  echo "installing: ${missing[*]}"
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
