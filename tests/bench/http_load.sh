#!/usr/bin/env bash
# Load benchmark of vsplan-server on loopback with wrk:
#   tests/bench/http_load.sh [SECONDS=30] [CONNECTIONS=16]
# Starts the server (one planning worker per core, the default; one HTTP
# thread per connection, since cpp-httplib serves a keep-alive connection on
# one thread until it closes), then in
# the same run: GET /healthz as the HTTP floor, POST /v1/plans with the dice
# scenario's request (a certified 9-point plan) over CONNECTIONS connections,
# and the same POST over one connection (the single-plan latency through
# HTTP). Prints wrk's reports, the count of non-2xx answers and the peak RSS
# of the server and its workers (the plan store fills up during the run).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${VSPLAN_BUILD_DIR:-$root/build}"
seconds="${1:-30}"
connections="${2:-16}"
work="$(mktemp -d)"
trap 'kill "$server" 2>/dev/null || true; rm -rf "$work"' EXIT

"$build/clients/vsplan" synth "$root/tests/data/scenarios/pinhole-dice-obstacle.json" > "$work/request.json"
cat > "$work/post.lua" <<LUA
local file = io.open("$work/request.json", "rb")
wrk.method = "POST"
wrk.body = file:read("*a")
file:close()
wrk.headers["Content-Type"] = "application/json"
-- count answers that are not 2xx
local bad = 0
response = function(status, headers, body)
  if status < 200 or status > 299 then bad = bad + 1 end
end
done = function(summary, latency, requests)
  io.write(string.format("non-2xx (counted in the last thread): %d; wrk's non-2xx below\n", bad))
end
LUA

"$build/service/vsplan-server" --port 0 --threads "$connections" > "$work/listening" 2> "$work/server.log" &
server=$!
for _ in $(seq 100); do [[ -s "$work/listening" ]] && break; sleep 0.05; done
url="$(sed -E 's/.*"(http[^"]+)".*/\1/' "$work/listening")"
echo "server $url (pid $server), $(nproc) cores"

echo "== GET /healthz, $connections connections, ${seconds}s"
wrk -t2 -c"$connections" -d"${seconds}s" --latency "$url/healthz"
echo "== POST /v1/plans (dice, 9 points), $connections connections, ${seconds}s"
wrk -t2 -c"$connections" -d"${seconds}s" --latency -s "$work/post.lua" "$url/v1/plans"
echo "== POST /v1/plans, 1 connection, 10s (single-plan latency through HTTP)"
wrk -t1 -c1 -d10s --latency -s "$work/post.lua" "$url/v1/plans"

echo "== peak RSS (VmHWM) of the server and its workers"
for pid in $server $(pgrep -P "$server" || true); do
  printf "pid %s: %s\n" "$pid" "$(grep VmHWM /proc/"$pid"/status | awk '{print $2, $3}')"
done
curl -s "$url/metrics" | grep -E "^vsplan_plan_store_size|^vsplan_worker_crashes_total|^vsplan_plans_total" || true
kill -TERM "$server"
wait "$server"
echo "server exited $?"
