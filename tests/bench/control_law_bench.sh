#!/usr/bin/env bash
# The robot's control-law step beside ViSP's vpServo::computeControlLaw in the
# same run: the two Google Benchmark programs alternate three times (the
# machine is shared; alternation spreads its drift over both), medians of 5
# repetitions each. ViSP's peer is built only when ViSP is installed
# (deploy/install-deps.sh --peer); it also prints ViSP's own tutorial known
# answers (191 iterations...) that core's tests assert.
#   bash tests/bench/control_law_bench.sh [BUILD_DIR]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${1:-$root/build}"
ours="$build/tests/bench/vsplan_control_bench"
peer="$build/tests/bench/visp_peer/vsplan_visp_peer_bench"
flags=(--benchmark_repetitions=5 --benchmark_report_aggregates_only=true)
[[ -x "$peer" ]] && "$peer" --tutorial 2>/dev/null | grep -v "Excess velocity"
for round in 1 2 3; do
  echo "round $round"
  "$ours" "${flags[@]}" 2>/dev/null | grep _median
  if [[ -x "$peer" ]]; then
    "$peer" "${flags[@]}" 2>/dev/null | grep _median
  else
    echo "(ViSP peer not built: deploy/install-deps.sh --peer, then re-run cmake)"
  fi
done
