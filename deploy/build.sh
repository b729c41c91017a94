#!/usr/bin/env bash
# Configures and builds vsplan out of source in build/ (ccache when present).
# Warnings are errors, as in CI. VSPLAN_BUILD_DIR moves the build folder;
# VSPLAN_CMAKE_ARGS adds configure options (the container image builds with
# "-DVSPLAN_BUILD_TESTS=OFF -DVSPLAN_BUILD_BENCHMARKS=OFF").
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${VSPLAN_BUILD_DIR:-$root/build}"
generator=()
command -v ninja >/dev/null 2>&1 && generator=(-G Ninja)
if [[ ! -f "$build/CMakeCache.txt" ]]; then
  # shellcheck disable=SC2086  # VSPLAN_CMAKE_ARGS is a list of options
  cmake -S "$root" -B "$build" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release -DVSPLAN_WERROR=ON ${VSPLAN_CMAKE_ARGS:-}
fi
cmake --build "$build" -j "$(nproc)"
