#!/usr/bin/env bash
# Sets everything up on a fresh Debian 12 machine (as root), builds, and runs
# the main job: render the request a user would send for a public scenario
# (two views of nine dice dots, a mis-calibrated pinhole, a sphere between
# the views), estimate the relative pose and structure, plan a certified path
# around the sphere and print the plan (11 samples).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/deploy/install-deps.sh"
"$root/deploy/build.sh"
build="${VSPLAN_BUILD_DIR:-$root/build}"
scenario="${1:-$root/tests/data/scenarios/pinhole-dice-obstacle.json}"
request="$(mktemp --suffix=.json)"
trap 'rm -f "$request"' EXIT
"$build/clients/vsplan" synth "$scenario" > "$request"
echo "request: $(wc -c < "$request") bytes from $(basename "$scenario")" >&2
"$build/clients/vsplan" plan "$request" --samples 11
