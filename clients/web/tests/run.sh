#!/usr/bin/env bash
# The web client in headless Chromium and the output formats checked with real libraries.
# Installs what it needs itself: Debian's chromium (no browser download) and, in a venv under
# target/, Playwright, geojson, shapely, fastkml and lxml from PyPI. Every step is bounded.
set -euo pipefail
cd "$(dirname "$0")/../../.."
if ! command -v chromium >/dev/null; then
  timeout 300 apt-get update -qq
  DEBIAN_FRONTEND=noninteractive timeout 600 apt-get install -y -qq chromium >/dev/null
fi
venv=target/web-venv
if [ ! -x "$venv/bin/python" ]; then
  python3 -m venv "$venv"
fi
timeout 600 "$venv/bin/pip" install -q playwright geojson shapely fastkml lxml
timeout 900 cargo build --release -p hpr-service
out=target/web-test
mkdir -p "$out"
timeout 600 "$venv/bin/python" clients/web/tests/check_formats.py --binary target/release/hpr --out "$out"
timeout 600 "$venv/bin/python" clients/web/tests/test_browser.py --binary target/release/hpr --out "$out" \
  --chromium "$(command -v chromium)"
