#!/usr/bin/env bash
# Configures and builds vsplan out of source in build/ (ccache when present).
# Warnings are errors, as in CI.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${VSPLAN_BUILD_DIR:-$root/build}"
generator=()
command -v ninja >/dev/null 2>&1 && generator=(-G Ninja)
if [[ ! -f "$build/CMakeCache.txt" ]]; then
  cmake -S "$root" -B "$build" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release -DVSPLAN_WERROR=ON
fi
cmake --build "$build" -j "$(nproc)"
