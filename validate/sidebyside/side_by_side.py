#!/usr/bin/env python3
"""hpr against RocketPy 1.13.0, flight for flight, on the same machine in one run.

For every case of a cases folder in the RocketPy cases' format and every variant it has
(`<drag>_<environment>`, from its inputs' `drag_variants` and `environments`):

- RocketPy: `rocketpy_case.py` builds the rocket from the case's normalized inputs in a virtual
  environment with `rocketpy==1.13.0` (created here when missing) and times `Flight(...)`,
  rocket construction excluded, the median of `--repeats` flights;
- hpr: `hpr-validate convert` converts the same case, and `hpr sweep --threads 1`
  flies `--hpr-runs` undispersed runs of it at the single flight's tolerance (1e-8) and one run;
  the time per flight is the difference over the extra runs, so that the process's start and the
  flight's first build are not counted, the median of `--hpr-repeats` such pairs. The
  evaluations and steps are `hpr fly`'s summary.

With `--drag computed`, hpr flies each case on its own aerodynamics instead (no declared drag,
the computed normal force: `hpr-validate convert --drag computed`), variant
`computed_<environment>`, beside RocketPy's flight of the shipped drag on the same environment
(`a_<environment>`): the two codes then fly different drag, the point of computing it.

Prints one JSON line per case and variant:
{"case", "variant", "rocketpy_ms", "hpr_ms", "ratio", "hpr_evaluations", "hpr_steps", ...}
and a case either code cannot fly as {"case", "variant", "error": {...}}. Outside CI: a RocketPy
flight takes 0.15-10 s here.

    python3 validate/sidebyside/side_by_side.py --cases ../shared/reference/rocketpy/cases
"""

import argparse
import glob
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
ROCKETPY = "rocketpy==1.13.0"
TOLERANCE = 1e-8


def ensure_venv(venv):
    py = os.path.join(venv, "bin", "python")
    ok = os.path.exists(py) and subprocess.run(
        [py, "-c", "import importlib.metadata as m; assert m.version('rocketpy') == '1.13.0'"],
        capture_output=True).returncode == 0
    if not ok:
        print(f"side_by_side: creating {venv} with {ROCKETPY}", file=sys.stderr)
        subprocess.run([sys.executable, "-m", "venv", venv], check=True)
        subprocess.run([py, "-m", "pip", "install", "-q", ROCKETPY], check=True)
    return py


def binaries(args):
    if args.hpr and args.hpr_validate:
        return args.hpr, args.hpr_validate
    subprocess.run(["cargo", "build", "--release", "-q", "-p", "hpr-service", "-p", "hpr-validate"], cwd=REPO,
                   check=True)
    target = os.environ.get("CARGO_TARGET_DIR", os.path.join(REPO, "target"))
    return os.path.join(target, "release", "hpr"), os.path.join(target, "release", "hpr-validate")


def variants(inputs):
    """The case's name and variants: every `<drag>_<environment>` of its inputs that has a results
    file `<case>_<variant>.json` beside them (a folder of real flights pairs only some), or every
    pair when none has one."""
    with open(inputs) as f:
        case = json.load(f)
    name = case.get("case") or os.path.basename(inputs)[: -len("_inputs.json")]
    pairs = [f"{d}_{e}" for d in sorted(case.get("drag_variants", {})) for e in case.get("environments", {})]
    folder = os.path.dirname(inputs)
    present = [v for v in pairs if os.path.exists(os.path.join(folder, f"{name}_{v}.json"))]
    return name, present or pairs


def time_sweep(hpr, flight, runs, tmp):
    body = {"flight": flight, "runs": runs, "seed": 0, "dispersion": {}}
    path = os.path.join(tmp, f"sweep_{runs}.json")
    with open(path, "w") as f:
        json.dump(body, f)
    t0 = time.perf_counter()
    p = subprocess.run([hpr, "sweep", "--threads", "1", "--quiet", path], capture_output=True, text=True)
    wall = time.perf_counter() - t0
    if p.returncode != 0:
        raise RuntimeError(p.stderr.strip()[-400:])
    agg = json.loads(p.stdout.strip().splitlines()[-1])
    if agg.get("succeeded") != runs:
        raise RuntimeError(f"the sweep's aggregate: {json.dumps(agg)[:400]}")
    return wall


def hpr_side(hpr, flight_path, runs, repeats, tmp):
    with open(flight_path) as f:
        flight = json.load(f)
    flight.setdefault("settings", {})["tolerance"] = TOLERANCE
    one = os.path.join(tmp, "flight.json")
    with open(one, "w") as f:
        json.dump(flight, f)
    p = subprocess.run([hpr, "fly", one, "--format", "summary"], capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError(p.stderr.strip()[-400:])
    summary = json.loads(p.stdout)
    per = []
    for _ in range(repeats):
        t_n = time_sweep(hpr, flight, runs, tmp)
        t_1 = time_sweep(hpr, flight, 1, tmp)
        per.append((t_n - t_1) / (runs - 1))
    return summary, per


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", required=True, help="a folder of <case>_inputs.json (the RocketPy cases' format)")
    ap.add_argument("--variants", help="comma-separated variants to fly (default: every one a case has)")
    ap.add_argument("--repeats", type=int, default=5, help="RocketPy flights timed per variant (median)")
    ap.add_argument("--hpr-runs", type=int, default=500, help="undispersed runs per hpr timing")
    ap.add_argument("--hpr-repeats", type=int, default=3, help="hpr timings per variant (median)")
    ap.add_argument("--venv", default=os.path.join(REPO, "target", "rocketpy-venv"))
    ap.add_argument("--hpr", help="the hpr binary (default: build it)")
    ap.add_argument("--hpr-validate", help="the hpr-validate binary (default: build it)")
    ap.add_argument("--drag", choices=["declared", "computed"], default="declared",
                    help="hpr on the case's declared drag (default) or on its own computed aerodynamics")
    args = ap.parse_args()

    py = ensure_venv(args.venv)
    hpr, validate = binaries(args)
    only = set(args.variants.split(",")) if args.variants else None
    with tempfile.TemporaryDirectory() as tmp:
        dump = os.path.join(tmp, "flights")
        os.makedirs(dump)
        # The converter writes every flight it can convert, whether or not RocketPy's results
        # are in the folder; the others are missing from `dump`, and its stderr says why.
        computed = args.drag == "computed"
        conv = subprocess.run([validate, "convert", "--cases", args.cases, "--out", dump, "--drag", args.drag],
                              capture_output=True, text=True)
        for inputs in sorted(glob.glob(os.path.join(args.cases, "*_inputs.json"))):
            name, vs = variants(inputs)
            if computed:
                # RocketPy's side is the shipped drag (`a`) on each environment hpr flies.
                vs = [v for v in vs if v.startswith("a_")]
            for v in vs:
                hv = "computed_" + v[len("a_"):] if computed else v
                if only and hv not in only:
                    continue
                out = {"case": name, "variant": hv}
                if computed:
                    out["rocketpy_variant"] = v
                flight_path = os.path.join(dump, f"{name}_{hv}.flight.json")
                if not os.path.exists(flight_path):
                    # The converter's line for this case and variant (it writes one per flight
                    # it could not convert, `<case> <variant>: not converted: why`).
                    why = [l for l in conv.stderr.splitlines() if l.startswith(f"{name} {hv}:")]
                    out["error"] = {"side": "hpr", "reason": "hpr-validate did not convert this case and variant",
                                    "converter": (why[0] if why else conv.stderr.strip())[-400:]}
                    print(json.dumps(out), flush=True)
                    continue
                rp = subprocess.run([py, "-W", "ignore", os.path.join(HERE, "rocketpy_case.py"), "--inputs", inputs,
                                     "--variant", v, "--repeats", str(args.repeats)], capture_output=True, text=True)
                try:
                    r = json.loads(rp.stdout.strip().splitlines()[-1])
                except (IndexError, json.JSONDecodeError):
                    r = {"error": {"side": "rocketpy", "reason": rp.stderr.strip()[-400:]}}
                if "error" in r:
                    out["error"] = r["error"]
                    print(json.dumps(out), flush=True)
                    continue
                try:
                    summary, per = hpr_side(hpr, flight_path, args.hpr_runs, args.hpr_repeats, tmp)
                except RuntimeError as e:
                    out["error"] = {"side": "hpr", "reason": str(e)}
                    print(json.dumps(out), flush=True)
                    continue
                hpr_ms = 1e3 * statistics.median(per)
                out.update(
                    rocketpy_ms=r["rocketpy_ms"],
                    hpr_ms=hpr_ms,
                    ratio=r["rocketpy_ms"] / hpr_ms,
                    hpr_evaluations=summary["evaluations"],
                    hpr_steps=summary["steps"],
                    hpr_us_per_evaluation=1e3 * hpr_ms / summary["evaluations"],
                    rocketpy_ms_all=r["rocketpy_ms_all"],
                    hpr_ms_all=[1e3 * p for p in per],
                    rocketpy_apogee_m_agl=r["rocketpy_apogee_m_agl"],
                    hpr_apogee_m_agl=summary["apogee_agl_m"],
                    tolerance=TOLERANCE,
                )
                print(json.dumps(out), flush=True)


if __name__ == "__main__":
    main()
