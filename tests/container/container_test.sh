#!/usr/bin/env bash
# Builds the vsplan image (deploy/Dockerfile) with rootful Podman and runs it
# for real: the server container on loopback, a public scenario posted and
# certified, SIGTERM, a clean exit; then the cell of deploy/compose.yaml (the
# server and a simulated robot in two containers, DDS unicast between them
# on a container network) with podman-compose: a plan executed on the robot
# to convergence. Prints the runtime image size (target < 250 MB), the
# start-to-ready time and the execution's outcome.
#
#   tests/container/container_test.sh REPO_ROOT VSPLAN_CLI [WORK_DIR]
#
# Podman's settings for these machines (runc; explicit nofile and nproc
# limits; overlay storage under WORK_DIR through CONTAINERS_CONF and
# CONTAINERS_STORAGE_CONF; no registry, so the base image is made by
# debootstrap from the configured Debian mirror and imported under the name
# the FROM line uses; host networking for the build and the server alone;
# netavark with aardvark-dns for the compose network, whose containers find
# each other by service name). WORK_DIR (default
# /var/tmp/vsplan-container) keeps the base rootfs and the layer cache
# between runs; it must lie outside the repository.
set -euo pipefail
root=$(cd "$1" && pwd)
cli=$2
work=${3:-/var/tmp/vsplan-container}
image=localhost/vsplan:test
container=vsplan-container-test-$$

log() { printf 'container_test: %s\n' "$*"; }
fail() { log "FAIL: $*"; exit 1; }

setup_podman() {
  if ! command -v podman >/dev/null || ! command -v runc >/dev/null || ! command -v debootstrap >/dev/null; then
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends podman runc debootstrap >/dev/null
  fi
  if ! command -v podman-compose >/dev/null || [[ ! -x /usr/lib/podman/aardvark-dns ]]; then
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
      podman-compose netavark aardvark-dns >/dev/null
  fi
  mkdir -p "$work"
  printf '[storage]\ndriver = "overlay"\nrunroot = "%s/run"\ngraphroot = "%s/storage"\n' "$work" "$work" \
    > "$work/storage.conf"
  local nofile
  nofile=$(ulimit -Hn)
  printf '[containers]\ndefault_ulimits = ["nofile=%s:%s", "nproc=32768:32768"]\n[engine]\nruntime = "runc"\n[network]\nnetwork_backend = "netavark"\n' \
    "$nofile" "$nofile" > "$work/containers.conf"
  export CONTAINERS_STORAGE_CONF=$work/storage.conf CONTAINERS_CONF=$work/containers.conf
}

import_base_image() {
  if podman image exists localhost/debian:bookworm-slim; then return; fi
  local mirror
  mirror=$(awk '/^URIs:/{print $2; exit}' /etc/apt/sources.list.d/debian.sources 2>/dev/null || true)
  mirror=${mirror:-http://deb.debian.org/debian}
  if [[ ! -e $work/rootfs/etc/debian_version ]]; then
    log "debootstrap bookworm from $mirror"
    debootstrap --variant=minbase bookworm "$work/rootfs" "$mirror" >/dev/null
  fi
  slim_rootfs
  tar -C "$work/rootfs" --exclude='./var/cache/apt/archives/*.deb' --exclude='./var/lib/apt/lists/*' \
    --exclude='./usr/share/doc/*' --exclude='./usr/share/man/*' --exclude='./usr/share/locale/*' \
    --exclude='./usr/share/info/*' -c . |
    podman import --change 'CMD ["/bin/bash"]' - localhost/debian:bookworm-slim >/dev/null
}

# What Debian's official bookworm-slim image adds to a minbase rootfs: dpkg
# skips documentation, manuals and translations, and apt keeps no packages.
slim_rootfs() {
  cat > "$work/rootfs/etc/dpkg/dpkg.cfg.d/docker" <<'CFG'
path-exclude /usr/share/doc/*
path-include /usr/share/doc/*/copyright
path-exclude /usr/share/man/*
path-exclude /usr/share/groff/*
path-exclude /usr/share/info/*
path-exclude /usr/share/lintian/*
path-exclude /usr/share/linda/*
path-exclude /usr/share/locale/*
CFG
  cat > "$work/rootfs/etc/apt/apt.conf.d/docker-clean" <<'CFG'
DPkg::Post-Invoke { "rm -f /var/cache/apt/archives/*.deb /var/cache/apt/archives/partial/*.deb /var/cache/apt/*.bin || true"; };
APT::Update::Post-Invoke { "rm -f /var/cache/apt/archives/*.deb /var/cache/apt/archives/partial/*.deb /var/cache/apt/*.bin || true"; };
Dir::Cache::pkgcache "";
Dir::Cache::srcpkgcache "";
CFG
}

build_image() {
  local start=$SECONDS
  podman build --format docker --network=host -f "$root/deploy/Dockerfile" -t "$image" "$root" \
    > "$work/build.log" 2>&1 || { tail -40 "$work/build.log"; fail "podman build"; }
  log "image built in $((SECONDS - start)) s"
}

free_port() { python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'; }

run_and_check() {
  local port size_bytes
  port=$(free_port)
  size_bytes=$(podman image inspect --format '{{.Size}}' "$image")
  log "runtime image size $((size_bytes / 1000000)) MB (target < 250 MB)"
  (( size_bytes < 250000000 )) || fail "image is $size_bytes bytes"
  local started=$EPOCHREALTIME
  podman run -d --name "$container" --network=host -e VSPLAN_HOST=127.0.0.1 -e "VSPLAN_PORT=$port" "$image" \
    >/dev/null
  trap 'podman rm -f "$container" >/dev/null 2>&1 || true' EXIT
  local url=http://127.0.0.1:$port ready=""
  for _ in $(seq 1 300); do
    if curl -fsS "$url/readyz" >/dev/null 2>&1; then ready=$EPOCHREALTIME; break; fi
    sleep 0.05
  done
  [[ -n $ready ]] || { podman logs "$container" | tail -20; fail "not ready within 15 s"; }
  log "start to ready $(python3 -c "print(f'{($ready - $started):.2f}')") s"
  [[ $(podman inspect --format '{{.Config.User}}' "$container") == 10001 ]] || fail "not running as uid 10001"
  "$cli" synth "$root/tests/data/scenarios/pinhole-dice-obstacle.json" > "$work/request.json"
  local status
  status=$(curl -sS -o "$work/plan.json" -w '%{http_code}' -H 'Content-Type: application/json' \
    --data-binary @"$work/request.json" "$url/v1/plans")
  [[ $status == 201 ]] || { head -c 500 "$work/plan.json"; fail "POST /v1/plans answered $status"; }
  python3 - "$work/plan.json" <<'PY' || fail "the plan is not certified"
import json, sys
plan = json.load(open(sys.argv[1]))
assert plan["certified"] and plan["certificate"]["certified"], plan["certificate"]
PY
  log "POST /v1/plans: 201, certified"
  podman exec "$container" vsplan health --server "$url" || fail "vsplan health inside the container"
  podman kill --signal TERM "$container" >/dev/null
  local code
  code=$(podman wait "$container")
  [[ $code == 0 ]] || { podman logs "$container" | tail -20; fail "exit status $code after SIGTERM"; }
  log "SIGTERM: exit status 0"
  podman rm -f "$container" >/dev/null
  trap - EXIT
}

# The compose cell: POST a plan to the published port, run it on the robot
# container (robot_id sim-robot) through POST /v1/executions with the plan
# inline, and wait for the robot to report convergence.
run_compose_cell() {
  local port
  compose=(podman-compose -p "vsplan-test-$$" -f "$root/deploy/compose.yaml")
  port=$(free_port)
  export VSPLAN_IMAGE=$image VSPLAN_PORT=$port
  trap '"${compose[@]}" down -t 5 >/dev/null 2>&1 || true; podman network rm -f "vsplan-test-$$_cell" >/dev/null 2>&1 || true' EXIT
  "${compose[@]}" up -d > "$work/compose.log" 2>&1 || { tail -20 "$work/compose.log"; fail "compose up"; }
  local url=http://127.0.0.1:$port ready=""
  for _ in $(seq 1 300); do
    if curl -fsS "$url/readyz" >/dev/null 2>&1; then ready=yes; break; fi
    sleep 0.05
  done
  [[ -n $ready ]] || { "${compose[@]}" logs 2>&1 | tail -20; fail "compose server not ready within 15 s"; }
  local status
  status=$(curl -sS -o "$work/plan.json" -w '%{http_code}' -H 'Content-Type: application/json' \
    --data-binary @"$work/request.json" "$url/v1/plans")
  [[ $status == 201 ]] || fail "compose: POST /v1/plans answered $status"
  { printf '{"robot_id":"sim-robot","plan":'; cat "$work/plan.json"; printf '}'; } > "$work/execution-request.json"
  status=$(curl -sS -o "$work/execution.json" -w '%{http_code}' -H 'Content-Type: application/json' \
    --data-binary @"$work/execution-request.json" "$url/v1/executions")
  [[ $status == 202 ]] || { cat "$work/execution.json"; fail "compose: POST /v1/executions answered $status"; }
  local id state=pending
  id=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["id"])' "$work/execution.json")
  for _ in $(seq 1 600); do
    curl -fsS -o "$work/execution.json" "$url/v1/executions/$id" || fail "compose: GET /v1/executions/$id"
    state=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["state"])' "$work/execution.json")
    [[ $state == pending || $state == tracking ]] || break
    sleep 0.2
  done
  [[ $state == converged ]] || { cat "$work/execution.json"; "${compose[@]}" logs 2>&1 | tail -30; \
    fail "compose: the execution ended $state"; }
  log "compose cell: execution on the robot container converged: $(python3 - "$work/execution.json" <<'PY'
import json, sys
e = json.load(open(sys.argv[1]))
print(f"final feature error {e.get('feature_error_rms_px')} px, {e.get('visible_features')} features visible")
PY
)"
  "${compose[@]}" down -t 10 >/dev/null 2>&1 || fail "compose down"
  podman network rm -f "vsplan-test-$$_cell" >/dev/null 2>&1 || true
  trap - EXIT
}

setup_podman
if [[ ${VSPLAN_CONTAINER_REUSE_IMAGE:-0} == 1 ]] && podman image exists "$image"; then
  log "reusing the image $image (VSPLAN_CONTAINER_REUSE_IMAGE=1)"
else
  import_base_image
  build_image
fi
run_and_check
"$cli" synth "$root/tests/data/scenarios/pinhole-dice-obstacle.json" > "$work/request.json"
run_compose_cell
log "PASS"
