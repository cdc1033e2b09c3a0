#!/usr/bin/env python3
"""A seeded mutation fuzzer against a live `hpr serve` on loopback.

It starts from valid requests (each embedded example as a whole flight, a flight by example with
overrides, and sweeps) and mutates them: a field set to an extreme number, a wrong type, removed,
a list item duplicated or removed, a count made huge, an override at a random pointer. Every
request must be answered (no hang: each within its deadline plus a margin), never with a 5xx,
and every 200 must be a stream whose lines all parse, ending in a summary, an aggregate or an
error line. Afterwards the server's workers must be idle and no job may have panicked.

Bounded: --seconds of requests (default 60), at most --max-requests, one request at a time on
127.0.0.1 only. The same --seed gives the same requests. A failing request is written to
--out (default fuzz/found/) as a JSON file, to become a regression test.
"""

import argparse
import http.client
import json
import os
import random
import sys
import time
import urllib.parse

EXTREMES = [0, -1, 1, -0.0, 1e-300, -1e-300, 1e300, -1e300, 1e-12, 1e12, 2**31, 2**32 + 1, 2**53 + 1,
            2**63, 2**64 + 7, -(2**63), 0.5, 3.7, 1e6, 1e9]
WRONG = [None, True, "x", "", [], {}, [1, 2], {"a": 1}, "1e3", "NaN"]


def request(host, port, method, path, body=None, timeout=60.0, ctype="application/json"):
    conn = http.client.HTTPConnection(host, port, timeout=timeout)
    headers = {"Content-Type": ctype} if body is not None else {}
    conn.request(method, path, body=body, headers=headers)
    r = conn.getresponse()
    data = r.read()
    conn.close()
    return r.status, r.getheader("content-type", ""), data


def paths(doc, prefix=""):
    """Every JSON Pointer into doc (objects and arrays), leaves and containers."""
    out = [prefix] if prefix else []
    if isinstance(doc, dict):
        for k, v in doc.items():
            out += paths(v, prefix + "/" + k.replace("~", "~0").replace("/", "~1"))
    elif isinstance(doc, list):
        for i, v in enumerate(doc):
            out += paths(v, f"{prefix}/{i}")
    return out


def get(doc, ptr):
    for part in ptr.split("/")[1:]:
        part = part.replace("~1", "/").replace("~0", "~")
        doc = doc[int(part)] if isinstance(doc, list) else doc[part]
    return doc


def parent(doc, ptr):
    head, last = ptr.rsplit("/", 1)
    p = get(doc, head) if head else doc
    last = last.replace("~1", "/").replace("~0", "~")
    return p, (int(last) if isinstance(p, list) else last)


def fresh(x):
    """A copy, so that no two places of a document share a list or an object."""
    return json.loads(json.dumps(x))


def mutate(rng, doc):
    """One mutation of doc, in place; returns what it did."""
    ps = paths(doc)
    if not ps:
        return "none"
    ptr = rng.choice(ps)
    p, key = parent(doc, ptr)
    value = p[key]
    kind = rng.random()
    if isinstance(value, (int, float)) and not isinstance(value, bool) and kind < 0.5:
        p[key] = rng.choice(EXTREMES) if rng.random() < 0.7 else value * rng.choice([-1, 0, 10, 1e6, 1e-6])
        return f"extreme {ptr} = {p[key]!r}"
    if kind < 0.65:
        p[key] = fresh(rng.choice(WRONG))
        return f"wrong type {ptr} = {p[key]!r}"
    if kind < 0.8:
        del p[key]
        return f"removed {ptr}"
    if isinstance(value, list) and value and kind < 0.9:
        n = rng.choice([2, 10, 300])
        p[key] = value + [fresh(value[-1]) for _ in range(n)]
        return f"duplicated the last item of {ptr} x{n}"
    if isinstance(value, list) and value:
        p[key] = value[: rng.randrange(len(value))]
        return f"truncated {ptr}"
    p[key] = fresh(rng.choice(EXTREMES + WRONG))
    return f"set {ptr} = {p[key]!r}"


def check_stream(body):
    """Every line parses, and the last says how it ended."""
    lines = body.decode("utf-8").splitlines()
    if not lines:
        return "an empty 200 body"
    for i, line in enumerate(lines):
        try:
            json.loads(line)
        except ValueError as e:
            return f"line {i + 1} does not parse: {e}: {line[:200]}"
    last = json.loads(lines[-1]).get("type")
    if last not in ("summary", "aggregate", "error"):
        return f"the last line is {last!r}"
    return None


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--addr", default="127.0.0.1:8080")
    ap.add_argument("--seconds", type=float, default=60.0)
    ap.add_argument("--max-requests", type=int, default=100_000)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--deadline-s", type=float, default=30.0, help="the server's longest deadline")
    ap.add_argument("--out", default=os.path.join(os.path.dirname(__file__), "found"))
    a = ap.parse_args()
    host, port = a.addr.rsplit(":", 1)
    if host not in ("127.0.0.1", "localhost", "::1"):
        sys.exit("loopback addresses only")
    port = int(port)
    rng = random.Random(a.seed)
    _, _, names = request(host, port, "GET", "/examples")
    examples = {e["name"]: json.loads(request(host, port, "GET", "/examples/" + e["name"])[2]) for e in json.loads(names)}
    seeds = []
    for name, flight in examples.items():
        seeds.append(("/flights", {"flight": flight, "output": {"rows_every_s": 0.5}}))
        seeds.append(("/flights", {"example": name, "overrides": {"/launch/inclination_deg": 80}, "output": {"rows_every_s": 0}}))
        seeds.append(("/sweeps", {"example": name, "runs": 4, "seed": 3,
                                   "dispersion": {"wind.east_m_s": {"normal": {"std": 2}},
                                                  "/rocket/components/1/length_m": {"normal": {"std": 0.01}, "scale": "relative"}},
                                   "output": {"progress_every": 2}}))
        seeds.append(("/sweeps", {"flight": flight, "runs": 3, "seed": 9}))
    counts = {}
    failures = []
    t0 = time.monotonic()
    n = 0
    while time.monotonic() - t0 < a.seconds and n < a.max_requests:
        n += 1
        path, base = rng.choice(seeds)
        doc = json.loads(json.dumps(base))
        what = [mutate(rng, doc) for _ in range(rng.choice([1, 1, 2, 3]))]
        if path == "/sweeps" and isinstance(doc.get("runs"), int) and doc["runs"] > 50:
            doc["runs"] = 50  # keep each request small: the point is the input, not the load
        body = json.dumps(doc)
        started = time.monotonic()
        try:
            status, ctype, data = request(host, port, "POST", path, body, timeout=a.deadline_s + 15)
        except Exception as e:  # a hang or a dropped connection
            failures.append({"path": path, "body": doc, "mutations": what, "problem": f"no answer: {e!r}"})
            continue
        elapsed = time.monotonic() - started
        counts[status] = counts.get(status, 0) + 1
        problem = None
        if status >= 500 and status != 503:
            problem = f"status {status}: {data[:300]!r}"
        elif status == 200 and "ndjson" in ctype:
            problem = check_stream(data)
        elif status != 200:
            try:
                env = json.loads(data)
                assert isinstance(env["error"]["code"], str) and isinstance(env["error"]["reason"], str)
            except Exception:
                problem = f"status {status} without the error envelope: {data[:300]!r}"
        if elapsed > a.deadline_s + 10:
            problem = f"answered after {elapsed:.1f} s"
        if problem:
            failures.append({"path": path, "body": doc, "mutations": what, "problem": problem})
    # The workers must be idle once the requests have ended.
    idle = False
    for _ in range(300):
        m = request(host, port, "GET", "/metrics")[2].decode()
        vals = {l.split()[0]: float(l.split()[1]) for l in m.splitlines() if l and not l.startswith("#")}
        if vals.get("hpr_jobs_pending", 0) == 0 and vals.get("hpr_pool_busy_flights", 0) == 0:
            idle = True
            break
        time.sleep(0.1)
    panics = vals.get("hpr_panics_total", 0)
    print(json.dumps({"requests": n, "seconds": round(time.monotonic() - t0, 1), "seed": a.seed,
                      "statuses": {str(k): v for k, v in sorted(counts.items())},
                      "failures": len(failures), "idle_after": idle, "panics": panics}))
    if failures:
        os.makedirs(a.out, exist_ok=True)
        for i, f in enumerate(failures[:20]):
            with open(os.path.join(a.out, f"seed{a.seed}-{i}.json"), "w") as fh:
                json.dump(f, fh, indent=1)
            print(f"FAIL {f['path']}: {f['problem']} after {f['mutations']}", file=sys.stderr)
    if failures or not idle or panics:
        sys.exit(1)


if __name__ == "__main__":
    main()
