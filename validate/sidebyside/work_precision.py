#!/usr/bin/env python3
"""Work against precision: apogee and landing error against time per flight, hpr and RocketPy.

For every case of a cases folder in the RocketPy cases' format, one variant (default `a_calm`,
the example's own drag in still air):

- hpr: `hpr-validate convert` converts the case; `hpr fly --format summary`
  gives the apogee and landing point at Dormand–Prince 5(4) tolerances 1e-4 to 1e-10 and at
  RK4 steps of 20 to 1 ms, against a 1e-12 Dormand–Prince reference; `hpr sweep --threads 1`
  times each setting as `side_by_side.py` does (the difference of a long and a one-run sweep);
- RocketPy 1.13.0 (`rocketpy_case.py`): `Flight` at its defaults, timed, against the same
  flight at rtol = atol = 1e-8, RocketPy's own converged flight (the two codes' models differ
  by more than their integration errors, so each is measured against itself). RocketPy 1.13.0
  does not fly at 1e-9 or tighter here: Calisto's flight stops after 7 steps at the pad's height,
  so a reference that does not leave the pad is reported as an error, not as a distance.

Writes a JSON document and, with --svg, the diagram (log-log, one panel for the apogee and
one for the landing, a line per case and method). Outside CI: RocketPy's tight reference
flights take a minute or more each.

    python3 validate/sidebyside/work_precision.py --cases ../shared/reference/rocketpy/cases \\
        --venv /work/venv-rocketpy --json work_precision.json --svg docs/perf-work-precision.svg
"""

import argparse
import glob
import json
import math
import os
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import side_by_side as sbs  # noqa: E402

TOLERANCES = [1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10]
RK4_STEPS_S = [0.02, 0.01, 0.005, 0.002, 0.001]
REFERENCE_TOLERANCE = 1e-12
ROCKETPY_REFERENCE_TOL = 1e-8


def fly_summary(hpr, flight, tmp):
    path = os.path.join(tmp, "wp_flight.json")
    with open(path, "w") as f:
        json.dump(flight, f)
    p = subprocess.run([hpr, "fly", path, "--format", "summary"], capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError(p.stderr.strip()[-400:])
    return json.loads(p.stdout)


def time_per_flight(hpr, flight, tmp, budget_s, repeats):
    """The median over `repeats` of (t(N runs) − t(1 run))/(N − 1), N sized to `budget_s`."""
    t1 = sbs.time_sweep(hpr, flight, 1, tmp)
    t2 = sbs.time_sweep(hpr, flight, 21, tmp)
    per = max((t2 - t1) / 20, 1e-6)
    n = int(min(2000, max(21, budget_s / per)))
    out = []
    for _ in range(repeats):
        out.append((sbs.time_sweep(hpr, flight, n, tmp) - sbs.time_sweep(hpr, flight, 1, tmp)) / (n - 1))
    out.sort()
    return out[len(out) // 2], out


def with_settings(flight, **settings):
    f = json.loads(json.dumps(flight))
    s = f.setdefault("settings", {})
    s.pop("tolerance", None)
    s.update(settings)
    return f


def errors(s, ref):
    apogee = abs(s["apogee_agl_m"] - ref["apogee_agl_m"])
    landing = math.hypot(s["landing_east_m"] - ref["landing_east_m"], s["landing_north_m"] - ref["landing_north_m"])
    return apogee, landing


def hpr_side(hpr, flight, tmp, budget_s, repeats):
    ref = fly_summary(hpr, with_settings(flight, tolerance=REFERENCE_TOLERANCE), tmp)
    rows = []
    settings = [("dp54", t, dict(tolerance=t)) for t in TOLERANCES]
    settings += [("rk4", h, dict(integrator="rk4", rk4_step_s=h)) for h in RK4_STEPS_S]
    for method, value, kw in settings:
        f = with_settings(flight, **kw)
        s = fly_summary(hpr, f, tmp)
        ms, all_ms = time_per_flight(hpr, f, tmp, budget_s, repeats)
        ea, el = errors(s, ref)
        rows.append(dict(method=method, setting=value, apogee_error_m=ea, landing_error_m=el,
                         ms_per_flight=1e3 * ms, ms_all=[1e3 * x for x in all_ms],
                         evaluations=s["evaluations"], steps=s["steps"]))
        print(f"  hpr {method} {value:g}: apogee {ea:.2e} m, landing {el:.2e} m, {1e3 * ms:.3f} ms",
              file=sys.stderr, flush=True)
    return ref, rows


def rocketpy_side(py, inputs, variant, repeats):
    def run(extra, repeats=repeats):
        p = subprocess.run([py, "-W", "ignore", os.path.join(HERE, "rocketpy_case.py"), "--inputs", inputs,
                            "--variant", variant, "--repeats", str(repeats)] + extra, capture_output=True, text=True)
        try:
            return json.loads(p.stdout.strip().splitlines()[-1])
        except (IndexError, json.JSONDecodeError):
            return {"error": {"side": "rocketpy", "reason": p.stderr.strip()[-400:]}}

    default = run([])
    tight = run(["--rtol", str(ROCKETPY_REFERENCE_TOL), "--atol", str(ROCKETPY_REFERENCE_TOL)], repeats=1)
    if "error" in default or "error" in tight:
        return {"error": default.get("error") or tight.get("error")}
    if tight["rocketpy_apogee_m_agl"] <= 0.0 or tight["rocketpy_steps"] < 50:
        return {"error": {"side": "rocketpy", "reason": f"the reference at {ROCKETPY_REFERENCE_TOL:g} did not fly "
                          f"({tight['rocketpy_steps']} steps, apogee {tight['rocketpy_apogee_m_agl']} m AGL)"}}
    ea = abs(default["rocketpy_apogee_m_agl"] - tight["rocketpy_apogee_m_agl"])
    el = math.hypot(default["rocketpy_impact_x_m"] - tight["rocketpy_impact_x_m"],
                    default["rocketpy_impact_y_m"] - tight["rocketpy_impact_y_m"])
    return dict(apogee_error_m=ea, landing_error_m=el, ms_per_flight=default["rocketpy_ms"],
                ms_all=default["rocketpy_ms_all"], reference_ms=tight["rocketpy_ms"], reference_tolerance=ROCKETPY_REFERENCE_TOL)


# --- the diagram --------------------------------------------------------------------------

COLORS = {"calisto": "#1b6ca8", "valetudo": "#d1495b", "prometheus2022": "#2e8b57", "ndrt2020": "#8a5a9e"}


def svg(results, path):
    w, h, pad_l, pad_b, pad_t, gap = 980, 460, 70, 55, 40, 70
    panel_w = (w - pad_l - gap - 20) / 2
    panel_h = h - pad_t - pad_b
    pts = [(r["ms_per_flight"], r[k]) for c in results.values() for r in c["hpr"] + [c.get("rocketpy", {})]
           if "ms_per_flight" in r for k in ("apogee_error_m", "landing_error_m")]
    xs = [math.log10(x) for x, _ in pts if x > 0]
    ys = [math.log10(max(y, 1e-12)) for _, y in pts]
    x0, x1 = math.floor(min(xs)), math.ceil(max(xs))
    y0, y1 = math.floor(min(ys)), math.ceil(max(ys))
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" font-family="sans-serif" font-size="11">',
           f'<rect width="{w}" height="{h}" fill="white"/>']
    for p, key, title in ((0, "apogee_error_m", "apogee error, m"), (1, "landing_error_m", "landing error, m")):
        left = pad_l + p * (panel_w + gap)

        def X(v):
            return left + (math.log10(v) - x0) / (x1 - x0) * panel_w

        def Y(v):
            return pad_t + (y1 - math.log10(max(v, 10.0 ** y0))) / (y1 - y0) * panel_h

        out.append(f'<rect x="{left}" y="{pad_t}" width="{panel_w}" height="{panel_h}" fill="none" stroke="#444"/>')
        for e in range(x0, x1 + 1):
            xx = X(10.0 ** e)
            out.append(f'<line x1="{xx}" y1="{pad_t}" x2="{xx}" y2="{pad_t + panel_h}" stroke="#ddd"/>')
            out.append(f'<text x="{xx}" y="{pad_t + panel_h + 16}" text-anchor="middle">1e{e}</text>')
        for e in range(y0, y1 + 1):
            yy = Y(10.0 ** e)
            out.append(f'<line x1="{left}" y1="{yy}" x2="{left + panel_w}" y2="{yy}" stroke="#ddd"/>')
            out.append(f'<text x="{left - 6}" y="{yy + 4}" text-anchor="end">1e{e}</text>')
        out.append(f'<text x="{left + panel_w / 2}" y="{h - 12}" text-anchor="middle">time per flight, ms (log)</text>')
        out.append(f'<text x="{left + panel_w / 2}" y="{pad_t - 12}" text-anchor="middle" font-weight="bold">{title}</text>')
        for case, c in results.items():
            col = COLORS.get(case, "#555")
            for method, dash in (("dp54", ""), ("rk4", ' stroke-dasharray="5,3"')):
                rows = [r for r in c["hpr"] if r["method"] == method]
                line = " ".join(f"{X(r['ms_per_flight']):.1f},{Y(r[key]):.1f}" for r in rows)
                out.append(f'<polyline points="{line}" fill="none" stroke="{col}" stroke-width="1.6"{dash}/>')
                for r in rows:
                    shape = (f'<circle cx="{X(r["ms_per_flight"]):.1f}" cy="{Y(r[key]):.1f}" r="2.6" fill="{col}"/>'
                             if method == "dp54" else
                             f'<rect x="{X(r["ms_per_flight"]) - 2.5:.1f}" y="{Y(r[key]) - 2.5:.1f}" width="5" height="5" fill="{col}"/>')
                    out.append(shape)
            rp = c.get("rocketpy", {})
            if "ms_per_flight" in rp:
                cx, cy = X(rp["ms_per_flight"]), Y(rp[key])
                out.append(f'<path d="M{cx - 5:.1f},{cy - 5:.1f} L{cx + 5:.1f},{cy + 5:.1f} M{cx - 5:.1f},{cy + 5:.1f} '
                           f'L{cx + 5:.1f},{cy - 5:.1f}" stroke="{col}" stroke-width="2"/>')
    ly = pad_t + 8
    for i, case in enumerate(results):
        col = COLORS.get(case, "#555")
        out.append(f'<text x="{pad_l + 8}" y="{ly + 14 * i + 10}" fill="{col}">{case}</text>')
    out.append(f'<text x="{pad_l + 8}" y="{ly + 14 * len(results) + 12}" fill="#333">'
               f'● DP5(4) 1e-4…1e-10  ■ RK4 20…1 ms (dashed)  ✕ RocketPy 1.13.0 defaults</text>')
    out.append("</svg>")
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", required=True)
    ap.add_argument("--variant", default="a_calm")
    ap.add_argument("--venv", default=os.path.join(sbs.REPO, "target", "rocketpy-venv"))
    ap.add_argument("--repeats", type=int, default=3, help="timings per setting (median)")
    ap.add_argument("--budget", type=float, default=0.6, help="seconds of flying per hpr timing")
    ap.add_argument("--rocketpy-repeats", type=int, default=3)
    ap.add_argument("--no-rocketpy", action="store_true")
    ap.add_argument("--hpr")
    ap.add_argument("--hpr-validate")
    ap.add_argument("--json", required=True, help="where to write the results")
    ap.add_argument("--svg", help="where to write the diagram")
    a = ap.parse_args()
    a.hpr_repeats = a.repeats
    hpr, validate = sbs.binaries(a)
    py = None if a.no_rocketpy else sbs.ensure_venv(a.venv)
    results = {}
    with tempfile.TemporaryDirectory() as tmp:
        dump = os.path.join(tmp, "flights")
        os.makedirs(dump)
        subprocess.run([validate, "convert", "--cases", a.cases, "--out", dump], capture_output=True, text=True)
        for inputs in sorted(glob.glob(os.path.join(a.cases, "*_inputs.json"))):
            name, vs = sbs.variants(inputs)
            if a.variant not in vs:
                continue
            path = os.path.join(dump, f"{name}_{a.variant}.flight.json")
            if not os.path.exists(path):
                results[name] = {"error": "hpr-validate did not convert this case"}
                continue
            with open(path) as f:
                flight = json.load(f)
            print(f"{name} {a.variant}", file=sys.stderr, flush=True)
            ref, rows = hpr_side(hpr, flight, tmp, a.budget, a.repeats)
            results[name] = {"variant": a.variant, "reference": {k: ref[k] for k in
                             ("apogee_agl_m", "landing_east_m", "landing_north_m", "steps", "evaluations")},
                             "hpr": rows}
            if py:
                t0 = time.perf_counter()
                results[name]["rocketpy"] = rocketpy_side(py, inputs, a.variant, a.rocketpy_repeats)
                print(f"  rocketpy: {json.dumps(results[name]['rocketpy'])[:200]} ({time.perf_counter() - t0:.0f} s)",
                      file=sys.stderr, flush=True)
    with open(a.json, "w") as f:
        json.dump(results, f, indent=1)
    if a.svg:
        svg(results, a.svg)


if __name__ == "__main__":
    main()
