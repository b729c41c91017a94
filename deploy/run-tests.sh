#!/usr/bin/env bash
# Sets everything up on a fresh Debian 12 machine (as root) and runs every
# test; ends with CTest's summary line and fails when any test fails.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/deploy/install-deps.sh"
"$root/deploy/build.sh"
build="${VSPLAN_BUILD_DIR:-$root/build}"
ctest --test-dir "$build" --output-on-failure -j "$(nproc)"
