#!/usr/bin/env python3
"""Instructions per flight and per derivative evaluation, by callgrind, unaffected by the load.

For each flight JSON given (the files `hpr-validate convert` writes), at the
single flight's tolerance (1e-8, `--tolerance` to change): callgrind counts the instructions of
`hpr sweep --threads 1` over `--runs` undispersed runs and over one run; the flight's cost is
the difference over the extra runs, as `side_by_side.py` takes its time, so that the process's
start is not counted and each run's build is. Divided by `hpr fly`'s evaluations it gives the
instructions per evaluation, the load-independent form of `side_by_side.py`'s µs per
evaluation (docs/perf.md, 2026-12-22).

Prints one JSON line per flight:
{"case", "instructions_per_flight", "evaluations", "steps", "instructions_per_evaluation"}

    python3 validate/sidebyside/instructions.py --hpr target/release/hpr OUT/*.flight.json
"""

import argparse
import json
import os
import re
import subprocess
import sys
import tempfile


def instructions(hpr, flight, runs, tmp):
    """callgrind's total instructions of `hpr sweep --threads 1` over `runs` runs of `flight`."""
    path = os.path.join(tmp, f"sweep_{runs}.json")
    with open(path, "w") as f:
        json.dump({"flight": flight, "runs": runs, "seed": 0, "dispersion": {}}, f)
    out = os.path.join(tmp, "callgrind.out")
    p = subprocess.run(
        ["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}", hpr, "sweep", "--threads", "1", "--quiet", path],
        capture_output=True,
        text=True,
    )
    m = re.search(r"Collected : (\d+)", p.stderr)
    if p.returncode != 0 or m is None:
        raise RuntimeError(f"callgrind of the sweep failed: {p.stderr[-400:]}")
    return int(m.group(1))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--hpr", required=True, help="the hpr binary")
    ap.add_argument("--runs", type=int, default=11, help="undispersed runs of the longer sweep")
    ap.add_argument("--tolerance", type=float, default=1e-8, help="rtol = atol of every run")
    ap.add_argument("flights", nargs="+", help="flight JSON files")
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        for path in a.flights:
            with open(path) as f:
                flight = json.load(f)
            flight.setdefault("settings", {})["tolerance"] = a.tolerance
            fp = os.path.join(tmp, "flight.json")
            with open(fp, "w") as f:
                json.dump(flight, f)
            fly = subprocess.run([a.hpr, "fly", fp], capture_output=True, text=True)
            summary = json.loads(fly.stdout.strip().splitlines()[-1])
            per = (instructions(a.hpr, flight, a.runs, tmp) - instructions(a.hpr, flight, 1, tmp)) / (a.runs - 1)
            print(
                json.dumps(
                    {
                        "case": os.path.basename(path).removesuffix(".flight.json"),
                        "instructions_per_flight": round(per),
                        "evaluations": summary["evaluations"],
                        "steps": summary["steps"],
                        "instructions_per_evaluation": round(per / summary["evaluations"], 1),
                    }
                ),
                flush=True,
            )


if __name__ == "__main__":
    sys.exit(main())
