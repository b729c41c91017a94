#!/usr/bin/env bash
# Prints, one per line, the Debian packages that provide the shared libraries
# the given programs load (ldd), for a runtime image that installs runtime
# packages and no -dev ones. Run where the programs were built.
#   deploy/runtime-packages.sh build/service/vsplan-server build/clients/vsplan
set -euo pipefail
for program in "$@"; do
  ldd "$program" | awk '/=> \//{print $3}'
done | sort -u | while read -r library; do
  resolved=$(readlink -f "$library")
  # Merged /usr: dpkg may know the file under either path.
  dpkg -S "$resolved" 2>/dev/null || dpkg -S "${resolved#/usr}" 2>/dev/null ||
    { echo "runtime-packages: no package owns $library" >&2; exit 1; }
done | cut -d: -f1 | sort -u
