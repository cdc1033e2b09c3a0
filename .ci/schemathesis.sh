#!/usr/bin/env bash
# Schemathesis (4.x, from PyPI) against a live `hpr serve` on 127.0.0.1, from the server's own
# /openapi.json and its request examples: no 5xx, every status, content type, header and JSON
# body as documented, every response within 30 s. Bounded: ST_SECONDS of generation (default
# 120), a fixed seed. The server's limits are lowered (runs, deadlines) so that generated sweeps
# stay small; what is checked is the contract, not the throughput.
set -euo pipefail
cd "$(dirname "$0")/.."
venv="${HPR_CI_VENV:-$HOME/.cache/hpr-ci/venv}"
if [ ! -x "$venv/bin/st" ]; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install -q "schemathesis>=4,<5"
fi
"$venv/bin/st" --version
bin=target/release/hpr
cargo build --release -p hpr-service  # a no-op after the tests step; never a stale binary
port=$(python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])')
log=$(mktemp)
HPR_MAX_RUNS=200 HPR_FLIGHT_DEADLINE_S=5 HPR_SWEEP_DEADLINE_S=10 RUST_LOG=warn \
  "$bin" serve --addr "127.0.0.1:$port" --worker-threads 2 2>"$log" &
pid=$!
trap 'kill $pid 2>/dev/null || true; rm -f "$log"' EXIT
for _ in $(seq 1 100); do curl -fsS "http://127.0.0.1:$port/healthz" >/dev/null 2>&1 && break; sleep 0.1; done
# The coverage phase is left out: schemathesis 4.32 fails inside Hypothesis on this schema
# ("AST constructor recursion depth mismatch"), a bug of the tool, not of the API.
"$venv/bin/st" run "http://127.0.0.1:$port/openapi.json" \
  --max-time "${ST_SECONDS:-120}" --seed 1 -w 2 \
  --phases examples,fuzzing,stateful \
  -c not_a_server_error,status_code_conformance,content_type_conformance,response_schema_conformance,response_headers_conformance \
  --request-timeout 30 --max-response-time 30
# Afterwards the server is still ready and its workers idle (within 30 s: the last requests'
# work may still be ending).
curl -fsS "http://127.0.0.1:$port/readyz" | grep -q ready
for _ in $(seq 1 300); do
  metrics=$(curl -fsS "http://127.0.0.1:$port/metrics")
  echo "$metrics" | grep -q '^hpr_jobs_pending 0$' && break
  sleep 0.1
done
echo "$metrics" | grep -E '^hpr_(panics_total|jobs_pending|pool_busy_flights) '
echo "$metrics" | grep -q '^hpr_panics_total 0$'
echo "$metrics" | grep -q '^hpr_jobs_pending 0$'
kill -TERM $pid
wait $pid
echo "schemathesis: ok"
