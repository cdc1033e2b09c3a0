#!/usr/bin/env bash
# The .ci/run step "kubernetes": every manifest here is checked against the Kubernetes API's
# schemas (kubernetes-validate from PyPI, strict: no unknown fields), offline.
set -euo pipefail
cd "$(dirname "$0")"
venv="${HPR_CI_VENV:-$HOME/.cache/hpr-ci/venv}"
[ -x "$venv/bin/python" ] || python3 -m venv "$venv"
[ -x "$venv/bin/kubernetes-validate" ] || "$venv/bin/pip" install -q kubernetes-validate
"$venv/bin/kubernetes-validate" --strict -k 1.31.0 ./*.yaml
echo "kubernetes: ok"
