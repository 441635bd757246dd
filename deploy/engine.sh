# shellcheck shell=bash
# Sourced by deploy/build-image.sh and deploy/run.sh: finds the container engine and its compose front end.
# DTRRT_ENGINE=podman|docker picks one; otherwise podman, then docker, and docker only when its engine answers
# (a docker client without a daemon is common, e.g. a CLI installed for remote use).

# podman on a machine like the project's needs these settings (deploy/containers.conf); a user's own wins.
export CONTAINERS_CONF=${CONTAINERS_CONF:-$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/containers.conf}

engine_install_hint() {
  cat >&2 <<'EOF'
Install podman (Debian/Ubuntu: apt-get install podman podman-compose runc netavark aardvark-dns, or
bash scripts/deps.sh), or Docker Engine with its compose plugin and a running daemon.
EOF
}

# Prints the engine's command (podman or docker), or explains what was tried and fails.
find_engine() {
  local candidates=(podman docker) tried=() e
  case ${DTRRT_ENGINE:-} in
    "") ;;
    podman | docker) candidates=("$DTRRT_ENGINE") ;;
    *) echo "DTRRT_ENGINE=$DTRRT_ENGINE: expected podman or docker" >&2; return 2 ;;
  esac
  for e in "${candidates[@]}"; do
    if ! command -v "$e" >/dev/null; then
      tried+=("$e: not on PATH")
    elif [[ $e == docker ]] && ! docker info >/dev/null 2>&1; then
      tried+=("docker: $(command -v docker) is there but 'docker info' reaches no engine")
    else
      echo "$e"; return 0
    fi
  done
  echo "no container engine found. Tried:" >&2
  printf '  - %s\n' "${tried[@]}" >&2
  engine_install_hint
  return 1
}

# Prints the compose command for an engine (words split by spaces), or explains and fails.
find_compose() {
  case $1 in
    podman)
      if command -v podman-compose >/dev/null; then echo podman-compose; return 0; fi
      echo "podman is there but podman-compose is not on PATH (apt-get install podman-compose)" >&2 ;;
    docker)
      if docker compose version >/dev/null 2>&1; then echo docker compose; return 0; fi
      if command -v docker-compose >/dev/null; then echo docker-compose; return 0; fi
      echo "docker is there but neither 'docker compose' nor docker-compose works (install docker-compose-plugin)" >&2 ;;
  esac
  return 1
}
