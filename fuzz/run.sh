#!/usr/bin/env bash
# The fuzzing step of .ci/run: the seeded mutation fuzzer (fuzz/mutate.py) against a live
# `hpr serve` on 127.0.0.1 for FUZZ_SECONDS (default 60) with seed FUZZ_SEED (default 1): no
# 5xx, no hang, every stream well formed, the workers idle and no panic afterwards, and the
# server exits 0 on SIGTERM. The parsers' own property tests (service/tests/fuzz_parsers.rs)
# run with README's test command.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=target/release/hpr
cargo build --release -p hpr-service  # a no-op after the tests step; never a stale binary
port=$(python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])')
log=$(mktemp)
HPR_FLIGHT_DEADLINE_S=10 HPR_SWEEP_DEADLINE_S=20 RUST_LOG=warn "$bin" serve --addr "127.0.0.1:$port" --worker-threads 2 2>"$log" &
pid=$!
trap 'kill $pid 2>/dev/null || true; rm -f "$log"' EXIT
for _ in $(seq 1 100); do curl -fsS "http://127.0.0.1:$port/healthz" >/dev/null 2>&1 && break; sleep 0.1; done
python3 fuzz/mutate.py --addr "127.0.0.1:$port" --seconds "${FUZZ_SECONDS:-60}" --seed "${FUZZ_SEED:-1}" --deadline-s 20
kill -TERM $pid
wait $pid
if grep -E ' ERROR |panicked' "$log"; then
  echo "the server logged an error or a panic" >&2
  exit 1
fi
echo "fuzz: ok"
