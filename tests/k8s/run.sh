#!/usr/bin/env bash
# Validates deploy/k8s/*.yaml against the Kubernetes schemas (see
# validate_manifests.mjs), installing the validator from the npm registry
# into tests/k8s/node_modules on first use (versions pinned in package.json).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
if [[ ! -d $here/node_modules/kubernetes-models ]]; then
  (cd "$here" && npm install --no-audit --no-fund --silent)
fi
cd "$here" && node validate_manifests.mjs "$root"/deploy/k8s/*.yaml
