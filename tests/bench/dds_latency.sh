#!/usr/bin/env bash
# Reference publication to reception over loopback DDS (vsplan_dds_latency:
# the contract's TrackingReference with its QoS, two processes), measured two
# ways — one-way from the stamps (same host clock) and half the round trip of
# a reference answered by a RobotFeedback — beside Cyclone's ddsperf ping/pong
# (reliable, keep last 1, 128-byte KS samples, waitset; half its round trip)
# in the same run, at 1 kHz and at the robot's 100 Hz. Loopback only: the
# tools apply deploy/cyclonedds-loopback.xml (ours in code, ddsperf through
# CYCLONEDDS_URI); domains 90-95 and 100-105. vsplan_dds_latency_raw sends the
# same samples through Cyclone's C API alone (what vsplan's C++ layer costs).
#   bash tests/bench/dds_latency.sh [BUILD_DIR]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${1:-$root/build}"
bench="$build/tests/bench/vsplan_dds_latency"
raw="$build/tests/bench/vsplan_dds_latency_raw"
export CYCLONEDDS_URI="file://$root/deploy/cyclonedds-loopback.xml"

one_way() {  # label program domain count rate: a subscriber, then a publisher, on one domain
  "$2" sub "$3" "$4" "$5" > "$tmp/sub.json" &
  local sub=$!
  sleep 0.3
  "$2" pub "$3" "$4" "$5"
  wait "$sub"
  echo "$1 TrackingReference at $5 Hz: $(cat "$tmp/sub.json")"
}

run_vsplan() {  # domain count rate: one-way, then half the round trip
  one_way vsplan "$bench" "$1" "$2" "$3"
  "$bench" pong "$(( $1 + 10 ))" "$2" "$3" &
  local pong=$!
  sleep 0.3
  echo "vsplan TrackingReference at $3 Hz: $("$bench" ping "$(( $1 + 10 ))" "$2" "$3")"
  wait "$pong"
}

run_raw() {  # domain count rate: the same samples through Cyclone's C API alone
  one_way "raw C" "$raw" "$1" "$2" "$3"
}

run_ddsperf() {  # domain seconds rate
  ddsperf -D "$(( $2 + 2 ))" -i "$1" pong waitset > /dev/null 2>&1 &
  local pong=$!
  sleep 0.5
  ddsperf -D "$2" -i "$1" ping "$3Hz" size 128 waitset > "$tmp/ping.txt" 2>&1 || true
  kill "$pong" 2> /dev/null || true
  wait "$pong" 2> /dev/null || true
  # The per-second lines after the first (discovery): the median of their
  # percentiles, in us. ddsperf prints half the round trip already
  # (ddsperf.c: update_roundtrip (..., (tnow - source_timestamp) / 2, ...)),
  # so its figures are not halved again.
  python3 - "$tmp/ping.txt" "$3" <<'PY'
import re, statistics, sys
lines = [l for l in open(sys.argv[1]) if " 50% " in l][1:]
p50 = statistics.median(float(re.search(r" 50% ([0-9.]+)us", l).group(1)) for l in lines)
p99 = statistics.median(float(re.search(r" 99% ([0-9.]+)us", l).group(1)) for l in lines)
print(f"ddsperf ping/pong at {sys.argv[2]} Hz: half round trip p50 {p50:.1f} us, p99 {p99:.1f} us "
      f"(median of {len(lines)} per-second figures)")
PY
}

tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
run_vsplan 90 5000 1000
run_raw 94 5000 1000
run_ddsperf 91 5 1000
run_vsplan 92 1000 100
run_raw 95 1000 100
run_ddsperf 93 10 100
