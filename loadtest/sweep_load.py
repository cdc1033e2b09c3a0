#!/usr/bin/env python3
"""Load generator for `hpr serve`: posts Monte Carlo sweeps of an embedded example to a server
on this machine, reads the NDJSON stream line by line, and reports the time from request to
aggregate and the server's peak resident memory (VmHWM from /proc/PID/status).

Standard library only. Loopback only: the address must be 127.0.0.0/8 or ::1, and every loop is
bounded in count and time. See loadtest/README.md for the scenarios.

    python3 loadtest/sweep_load.py --binary target/release/hpr --runs 1000 10000 20000
    python3 loadtest/sweep_load.py --addr 127.0.0.1:8080 --pid 1234 --runs 10000
"""

import argparse
import ipaddress
import json
import os
import signal
import socket
import subprocess
import sys
import time

# The sweep's perturbations, shared with `service/benches/sweep.rs` and
# `service/tests/sweep_tolerance.rs`.
with open(os.path.join(os.path.dirname(os.path.abspath(__file__)), "hpr98-l-dispersion.json")) as _f:
    DISPERSION = json.load(_f)


def loopback(host):
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return host == "localhost"


def vm_hwm_kb(pid):
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith("VmHWM:"):
                return int(line.split()[1])
    return None


def sweep(host, port, example, runs, seed, timeout_s, tolerance=None):
    """Posts one sweep (HTTP/1.0, so the body is close-delimited) and reads it to the end. With
    `tolerance`, the runs fly at it instead of the sweep's default (decision 0014)."""
    req = {"example": example, "runs": runs, "seed": seed, "dispersion": DISPERSION,
           "output": {"progress_every": max(1, runs // 100)}}
    if tolerance is not None:
        req["overrides"] = {"/settings/tolerance": tolerance}
    body = json.dumps(req).encode()
    t0 = time.monotonic()
    s = socket.create_connection((host, port), timeout=timeout_s)
    s.sendall(b"POST /sweeps HTTP/1.0\r\nHost: %s\r\nContent-Type: application/json\r\nContent-Length: %d\r\n\r\n"
              % (host.encode(), len(body)) + body)
    f = s.makefile("rb")
    status = f.readline().decode()
    code = int(status.split()[1])
    while f.readline() not in (b"\r\n", b""):
        pass
    first = None
    counts = {}
    last = None
    nbytes = 0
    for raw in f:
        nbytes += len(raw)
        if first is None:
            first = time.monotonic() - t0
        kind = raw[9:raw.index(b'"', 9)].decode() if raw.startswith(b'{"type":"') else "?"
        counts[kind] = counts.get(kind, 0) + 1
        last = raw
        if time.monotonic() - t0 > timeout_s:
            raise TimeoutError(f"the sweep took over {timeout_s} s")
    total = time.monotonic() - t0
    s.close()
    agg = json.loads(last) if last else {}
    return {"status": code, "runs": runs, "seconds_to_aggregate": round(total, 3),
            "seconds_to_first_line": round(first or 0.0, 4), "flights_per_s": round(runs / total, 1),
            "lines": counts, "mib": round(nbytes / 2**20, 2), "last_type": agg.get("type"),
            "failed": agg.get("failed", {}).get("total"), "tolerance": agg.get("tolerance"),
            "apogee_mean_m": agg.get("apogee_agl_m", {}).get("mean")}


def start_server(binary, port, threads):
    env = dict(os.environ, RUST_LOG="warn")
    p = subprocess.Popen([binary, "serve", "--addr", f"127.0.0.1:{port}", "--worker-threads", str(threads),
                          "--max-runs", "100000"], stderr=subprocess.PIPE, env=env)
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline:
        line = p.stderr.readline().decode()
        if not line:
            raise RuntimeError("the server exited before listening")
        if line.startswith("hpr: listening on "):
            return p, int(line.rsplit(":", 1)[1])
    raise RuntimeError("the server did not start within 30 s")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--binary", help="start this hpr binary for each size (fresh process: peak RSS per size)")
    ap.add_argument("--addr", default="127.0.0.1:0", help="server address (with --binary, port 0 picks one)")
    ap.add_argument("--pid", type=int, help="the running server's pid, for its peak RSS")
    ap.add_argument("--threads", type=int, default=0, help="worker threads of a started server (0: one per core)")
    ap.add_argument("--example", default="hpr98-l")
    ap.add_argument("--runs", type=int, nargs="+", default=[1000, 10000, 20000])
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--tolerance", type=float, help="the runs' tolerance (default: the sweep's, 1e-6)")
    ap.add_argument("--timeout", type=float, default=300.0, help="seconds one sweep may take")
    a = ap.parse_args()
    host, port = a.addr.rsplit(":", 1)
    host = host.strip("[]")
    if not loopback(host):
        sys.exit("loopback addresses only")
    results = []
    for runs in a.runs[:10]:
        proc = None
        pid = a.pid
        p = int(port)
        if a.binary:
            proc, p = start_server(a.binary, p, a.threads)
            pid = proc.pid
        try:
            r = sweep(host, p, a.example, runs, a.seed, a.timeout, a.tolerance)
            if pid:
                r["server_peak_rss_mib"] = round(vm_hwm_kb(pid) / 1024, 1)
            results.append(r)
            print(json.dumps(r), flush=True)
        finally:
            if proc:
                proc.send_signal(signal.SIGTERM)
                proc.wait(timeout=30)
    return results


if __name__ == "__main__":
    main()
