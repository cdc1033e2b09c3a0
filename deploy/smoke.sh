#!/usr/bin/env bash
# Builds the static binary and the FROM-scratch image with podman, runs it on 127.0.0.1 and calls
# it as a user's CI would: /healthz and /readyz; a flight whose every NDJSON line parses and whose
# summary is last; a small sweep with its aggregate; a bad request with its 422 envelope; then
# SIGTERM (podman stop) and a clean exit 0. Installs podman and runc from Debian when missing.
# Part of .ci/run (step "container"). PORT picks the port (default 18080).
set -euo pipefail
cd "$(dirname "$0")/.."
PORT="${PORT:-18080}"
if ! command -v podman >/dev/null || ! command -v runc >/dev/null; then
  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq podman runc >/dev/null
fi
RUSTFLAGS="-C target-feature=+crt-static" cargo build --release -p hpr-service --target x86_64-unknown-linux-gnu
bin=target/x86_64-unknown-linux-gnu/release/hpr
ldd "$bin" 2>&1 | grep -q "statically linked" || { echo "the binary is not static" >&2; exit 1; }
# This sandbox needs these two settings for podman run (no setrlimit, no systemd cgroups); a
# real host does not.
work="$(mktemp -d)"
printf '[containers]\ndefault_ulimits = []\n[engine]\ncgroup_manager = "cgroupfs"\n' > "$work/containers.conf"
export CONTAINERS_CONF="$work/containers.conf"
mkdir "$work/ctx" && cp "$bin" "$work/ctx/"
podman build -q -t hpr:smoke -f deploy/Containerfile "$work/ctx" >/dev/null
name="hpr-smoke-$$"
podman --runtime runc run -d --name "$name" --network host -e HPR_ADDR="127.0.0.1:$PORT" hpr:smoke >/dev/null
cleanup() {
  podman --runtime runc rm -f "$name" >/dev/null 2>&1 || true
  rm -rf "$work"
}
trap cleanup EXIT
base="http://127.0.0.1:$PORT"
for _ in $(seq 1 100); do
  curl -fsS "$base/healthz" >/dev/null 2>&1 && break
  sleep 0.1
done
curl -fsS "$base/healthz" | grep -q '"ok"' && echo "healthz: ok"
curl -fsS "$base/readyz" | grep -q '"ready"' && echo "readyz: ok"
curl -fsS "$base/docs/" | grep -qi swagger && echo "docs page: ok"
json=(-H 'content-type: application/json')
curl -fsS "${json[@]}" -X POST "$base/flights" -d '{"example":"hpr98-l","output":{"rows_every_s":0.5}}' > "$work/flight.ndjson"
curl -fsS "${json[@]}" -X POST "$base/sweeps" -d '{"example":"hpr54-j","runs":50,"seed":7,"dispersion":{"wind.east_m_s":{"normal":{"std":2}}},"output":{"progress_every":10}}' > "$work/sweep.ndjson"
code=$(curl -sS -o "$work/bad.json" -w '%{http_code}' "${json[@]}" -X POST "$base/flights" -d '{"example":"hpr98-l","overrides":{"/rocket/components/1/length_m":-1}}')
python3 - "$work" "$code" <<'EOF'
import json, sys
work, code = sys.argv[1], sys.argv[2]
lines = [json.loads(l) for l in open(f"{work}/flight.ndjson")]
types = [l["type"] for l in lines]
assert types[-1] == "summary" and types.count("summary") == 1, types[-3:]
assert types.count("row") > 10 and "event" in types, types[:5]
assert lines[-1]["termination"] == "ground_hit", lines[-1]
print(f"flight: {len(lines)} lines parse, summary last, apogee {lines[-1]['apogee_agl_m']:.1f} m")
runs = [json.loads(l) for l in open(f"{work}/sweep.ndjson")]
agg = runs[-1]
assert agg["type"] == "aggregate" and agg["runs"] == 50 and agg["succeeded"] == 50, agg
assert sum(1 for r in runs if r["type"] == "run") == 50
assert [r["index"] for r in runs if r["type"] == "run"] == list(range(50))
print(f"sweep: 50 runs in order, aggregate last, mean apogee {agg['apogee_agl_m']['mean']:.1f} m")
bad = json.load(open(f"{work}/bad.json"))
assert code == "422", code
assert bad["error"]["code"] == "invalid_value" and bad["error"]["path"].startswith("flight.rocket.components[1]"), bad
print(f"bad request: 422 at {bad['error']['path']}: {bad['error']['reason']}")
EOF
# SIGTERM, as an orchestrator stops a pod: the process must exit 0 within the drain.
podman --runtime runc stop -t 20 "$name" >/dev/null
status=$(podman inspect "$name" --format '{{.State.ExitCode}}')
[ "$status" = "0" ] || { echo "exit status $status after SIGTERM" >&2; podman logs "$name" | tail -5 >&2; exit 1; }
echo "SIGTERM: exit 0"
echo "smoke: ok ($(du -h "$bin" | cut -f1) static binary)"
