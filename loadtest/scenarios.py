#!/usr/bin/env python3
"""Named load scenarios against `hpr serve` on this machine (loopback only), every response
checked in full: every line parses, the counts are as asked, and the bytes equal a quiet run's
(the same request alone, before the load). Prints one JSON line per scenario: requests,
throughput, latency percentiles (time to the whole response), statuses, errors by kind, and the
server's peak RSS (VmHWM).

Scenarios (--scenario, several allowed; default all):
  summary_flights   many clients, each flying summary-only flights (rows off)
  rows_flights      flights streaming a row every 0.01 s
  sweeps            concurrent 1,000-run sweeps, more than the sweep slots: the extra get 503
  slow_readers      clients that read a row stream slowly, beside normal flights
  disconnects       clients that leave midway through sweeps and flights, then normal requests
  single            one client, summary-only flights one after another: the baseline for `mix`
  mix               sweeps running the whole time, single flights beside them (their latency)
  saturation        ever more concurrent flights, up to past the slots: 503 with Retry-After

Every loop is bounded in count and time (--timeout per request, default 120 s).
"""

import argparse
import http.client
import json
import os
import signal
import socket
import subprocess
import sys
import threading
import time

LOOPBACK = ("127.0.0.1", "localhost", "::1")


def post(addr, path, body, timeout, read=True):
    host, port = addr
    conn = http.client.HTTPConnection(host, port, timeout=timeout)
    t0 = time.monotonic()
    conn.request("POST", path, body=body, headers={"Content-Type": "application/json"})
    r = conn.getresponse()
    data = r.read() if read else b""
    elapsed = time.monotonic() - t0
    retry = r.getheader("retry-after")
    conn.close()
    return r.status, data, elapsed, retry


def get(addr, path, timeout=10):
    conn = http.client.HTTPConnection(*addr, timeout=timeout)
    conn.request("GET", path)
    r = conn.getresponse()
    data = r.read()
    conn.close()
    return r.status, data


def metrics(addr):
    text = get(addr, "/metrics")[1].decode()
    return {l.split()[0]: float(l.split()[1]) for l in text.splitlines() if l and not l.startswith("#")}


def peak_rss_kib(pid):
    try:
        for line in open(f"/proc/{pid}/status"):
            if line.startswith("VmHWM:"):
                return int(line.split()[1])
    except OSError:
        return None
    return None


def percentiles(xs):
    if not xs:
        return {}
    s = sorted(xs)
    pick = lambda p: s[min(len(s) - 1, int(round(p * (len(s) - 1))))]
    return {"p50_ms": round(pick(0.5) * 1e3, 1), "p90_ms": round(pick(0.9) * 1e3, 1),
            "p99_ms": round(pick(0.99) * 1e3, 1), "max_ms": round(s[-1] * 1e3, 1)}


class Tally:
    """Thread-safe results of one scenario."""

    def __init__(self):
        self.lock = threading.Lock()
        self.latencies = []
        self.statuses = {}
        self.errors = {}
        self.bytes = 0

    def add(self, status, elapsed, nbytes=0, error=None):
        with self.lock:
            self.statuses[status] = self.statuses.get(status, 0) + 1
            if status == 200 and error is None:
                self.latencies.append(elapsed)
            self.bytes += nbytes
            if error:
                self.errors[error] = self.errors.get(error, 0) + 1


def check_body(data, quiet, last_type):
    """The body's lines parse, the last is `last_type`, and the bytes equal the quiet run's."""
    lines = data.decode().splitlines()
    try:
        parsed = [json.loads(l) for l in lines]
    except ValueError:
        return "a line that does not parse"
    if not parsed or parsed[-1].get("type") != last_type:
        return f"last line {parsed[-1].get('type') if parsed else None}"
    if quiet is not None and data != quiet:
        return "bytes differ from the quiet run"
    return None


def run_clients(n, fn):
    threads = [threading.Thread(target=fn, args=(i,), daemon=True) for i in range(n)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()


FLIGHT = json.dumps({"example": "hpr98-l", "output": {"rows_every_s": 0}})
ROWS = json.dumps({"example": "hpr54-j", "output": {"rows_every_s": 0.01}})


def sweep_body(runs, seed=1):
    return json.dumps({"example": "hpr54-j", "runs": runs, "seed": seed,
                       "dispersion": {"wind.east_m_s": {"normal": {"std": 2}},
                                      "/rocket/components/2/mass_kg": {"normal": {"std": 0.05}, "scale": "relative"}},
                       "output": {"progress_every": 100}})


def scenario(name, addr, pid, timeout, quiet):
    t = Tally()
    t0 = time.monotonic()
    notes = {}
    if name == "summary_flights":
        def client(i):
            for _ in range(25):
                s, d, e, _ = post(addr, "/flights", FLIGHT, timeout)
                t.add(s, e, len(d), check_body(d, quiet["flight"], "summary") if s == 200 else None)
        run_clients(8, client)
    elif name == "rows_flights":
        def client(i):
            for _ in range(5):
                s, d, e, _ = post(addr, "/flights", ROWS, timeout)
                t.add(s, e, len(d), check_body(d, quiet["rows"], "summary") if s == 200 else None)
        run_clients(4, client)
        notes["rows_per_flight"] = sum(1 for l in quiet["rows"].splitlines() if l.startswith(b'{"type":"row"'))
    elif name == "sweeps":
        def client(i):
            s, d, e, retry = post(addr, "/sweeps", sweep_body(1000), timeout)
            err = check_body(d, quiet["sweep"], "aggregate") if s == 200 else None
            if s == 503 and retry is None:
                err = "503 without Retry-After"
            t.add(s, e, len(d), err)
        run_clients(4, client)  # two sweep slots by default: two 503s
    elif name == "slow_readers":
        def slow(i):
            sock = socket.create_connection(addr, timeout=timeout)
            req = (f"POST /flights HTTP/1.0\r\nHost: x\r\nContent-Type: application/json\r\n"
                   f"Content-Length: {len(ROWS)}\r\n\r\n{ROWS}").encode()
            sock.sendall(req)
            got = 0
            start = time.monotonic()
            while time.monotonic() - start < 20:
                b = sock.recv(512)
                if not b:
                    break
                got += len(b)
                time.sleep(0.05)
            sock.close()
            with t.lock:
                notes.setdefault("slow_reader_bytes", []).append(got)

        def normal(i):
            for _ in range(20):
                s, d, e, _ = post(addr, "/flights", FLIGHT, timeout)
                t.add(s, e, len(d), check_body(d, quiet["flight"], "summary") if s == 200 else None)
        ths = [threading.Thread(target=slow, args=(i,), daemon=True) for i in range(4)]
        for th in ths:
            th.start()
        time.sleep(0.5)
        run_clients(2, normal)
        for th in ths:
            th.join()
    elif name == "disconnects":
        def leaver(i):
            sock = socket.create_connection(addr, timeout=timeout)
            body = sweep_body(20000, seed=i) if i % 2 else ROWS
            path = "/sweeps" if i % 2 else "/flights"
            sock.sendall((f"POST {path} HTTP/1.0\r\nHost: x\r\nContent-Type: application/json\r\n"
                          f"Content-Length: {len(body)}\r\n\r\n{body}").encode())
            sock.recv(4096)
            sock.close()
        run_clients(6, leaver)
        idle_t0 = time.monotonic()
        while time.monotonic() - idle_t0 < 10:
            m = metrics(addr)
            if m.get("hpr_jobs_pending", 1) == 0 and m.get("hpr_pool_busy_flights", 1) == 0:
                break
            time.sleep(0.005)
        notes["idle_after_disconnects_ms"] = round((time.monotonic() - idle_t0) * 1e3, 1)
        for _ in range(10):
            s, d, e, _ = post(addr, "/flights", FLIGHT, timeout)
            t.add(s, e, len(d), check_body(d, quiet["flight"], "summary") if s == 200 else None)
    elif name == "single":
        for _ in range(100):
            s, d, e, _ = post(addr, "/flights", FLIGHT, timeout)
            t.add(s, e, len(d), check_body(d, quiet["flight"], "summary") if s == 200 else None)
            time.sleep(0.02)
    elif name == "mix":
        stop = threading.Event()
        sweep_results = []

        def sweeper(i):
            while not stop.is_set():
                s, d, e, _ = post(addr, "/sweeps", sweep_body(1000), timeout)
                sweep_results.append((s, check_body(d, quiet["sweep"], "aggregate") if s == 200 else None))
        ths = [threading.Thread(target=sweeper, args=(i,), daemon=True) for i in range(2)]
        for th in ths:
            th.start()
        time.sleep(0.3)
        for _ in range(100):
            s, d, e, _ = post(addr, "/flights", FLIGHT, timeout)
            t.add(s, e, len(d), check_body(d, quiet["flight"], "summary") if s == 200 else None)
            time.sleep(0.02)
        stop.set()
        for th in ths:
            th.join()
        notes["sweeps_beside"] = len(sweep_results)
        notes["sweep_errors"] = sum(1 for _, e in sweep_results if e)
    elif name == "saturation":
        steps = []
        for conc in (1, 2, 4, 8, 12, 16):
            sub = Tally()

            def client(i):
                for _ in range(6):
                    s, d, e, retry = post(addr, "/flights", ROWS, timeout)
                    err = check_body(d, quiet["rows"], "summary") if s == 200 else None
                    if s == 503 and retry is None:
                        err = "503 without Retry-After"
                    sub.add(s, e, len(d), err)
                    t.add(s, e, len(d), err)
            c0 = time.monotonic()
            run_clients(conc, client)
            dt = time.monotonic() - c0
            steps.append({"clients": conc, "ok_per_s": round(sub.statuses.get(200, 0) / dt, 1),
                          "503": sub.statuses.get(503, 0), "errors": sum(sub.errors.values()),
                          **percentiles(sub.latencies)})
        notes["steps"] = steps
    else:
        sys.exit(f"no scenario {name}")
    dt = time.monotonic() - t0
    out = {"scenario": name, "seconds": round(dt, 2), "requests": sum(t.statuses.values()),
           "ok_per_s": round(t.statuses.get(200, 0) / dt, 1), **percentiles(t.latencies),
           "statuses": {str(k): v for k, v in sorted(t.statuses.items())}, "errors": t.errors,
           "mb_received": round(t.bytes / 1e6, 2), "peak_rss_mib": round((peak_rss_kib(pid) or 0) / 1024, 1), **notes}
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--binary", required=True, help="the hpr binary: a fresh server per scenario")
    ap.add_argument("--scenario", action="append")
    ap.add_argument("--timeout", type=float, default=120.0)
    ap.add_argument("--threads", type=int, default=0, help="HPR_WORKER_THREADS")
    a = ap.parse_args()
    names = a.scenario or ["summary_flights", "rows_flights", "sweeps", "slow_readers", "disconnects", "single",
                           "mix", "saturation"]
    for name in names:
        env = dict(os.environ, RUST_LOG="warn", HPR_SEND_TIMEOUT_S="5")
        p = subprocess.Popen([a.binary, "serve", "--addr", "127.0.0.1:0", "--worker-threads", str(a.threads)],
                             stderr=subprocess.PIPE, env=env, text=True)
        addr = None
        t0 = time.monotonic()
        while addr is None and time.monotonic() - t0 < 30:
            line = p.stderr.readline()
            if line.startswith("hpr: listening on "):
                host, port = line.split()[-1].rsplit(":", 1)
                addr = (host, int(port))
        if addr is None or addr[0] not in LOOPBACK:
            p.kill()
            sys.exit("the server did not start on loopback")
        threading.Thread(target=lambda: [None for _ in p.stderr], daemon=True).start()
        quiet = {"flight": post(addr, "/flights", FLIGHT, a.timeout)[1],
                 "rows": post(addr, "/flights", ROWS, a.timeout)[1],
                 "sweep": post(addr, "/sweeps", sweep_body(1000), a.timeout)[1]}
        try:
            print(json.dumps(scenario(name, addr, p.pid, a.timeout, quiet)), flush=True)
        finally:
            p.send_signal(signal.SIGTERM)
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                p.kill()


if __name__ == "__main__":
    main()
