"""Build and fly a RocketPy 1.13.0 flight from a case's normalized inputs.

A case is a `<case>_inputs.json` in the reference data's normalized format (the reference
README, "Reading an inputs file"). Everything here is read from the normalized fields every
case has, not from the example's literal inputs, so that cases never seen before fly too:
the thrust curve as RocketPy used it, the effective drag table RocketPy sampled, each
aerodynamic surface's geometry and position, the rail buttons, the parachutes, the flight's
keyword arguments and the environment variants. A case whose inputs this builder cannot express
raises `Unsupported` naming the field and the reason.

Run as a script it flies one case and variant, times `Flight(...)` (rocket construction
excluded, as the reference data's timings are) and prints one JSON line:

    python rocketpy_case.py --inputs DIR/calisto_inputs.json --variant a_calm --repeats 5
"""

import argparse
import json
import math
import os
import statistics
import sys
import tempfile
import time


class Unsupported(Exception):
    """The case has an input this builder cannot give RocketPy."""

    def __init__(self, field, reason):
        super().__init__(f"{field}: {reason}")
        self.field = field
        self.reason = reason


def _pairs(xs, ys):
    return [[float(x), float(y)] for x, y in zip(xs, ys)]


def environment(case, env_key):
    """The RocketPy Environment of `environments[env_key]`: ISA, ISA with a constant wind, or
    the sampled profile of a weather file (`profile`)."""
    from rocketpy import Environment

    envs = case["environments"]
    if env_key not in envs:
        raise Unsupported(f"environments.{env_key}", "no such environment in the case")
    e = envs[env_key]
    kw = dict(e.get("constructor_kwargs") or {})
    if "date" in kw and isinstance(kw["date"], list):
        kw["date"] = tuple(kw["date"])
    env = Environment(**kw)
    profile = e.get("profile")
    if profile:
        h = profile["height_asl_m"]
        env.set_atmospheric_model(
            type="custom_atmosphere",
            pressure=_pairs(h, profile["pressure_pa"]),
            temperature=_pairs(h, profile["temperature_k"]),
            wind_u=_pairs(h, profile["wind_u_east_m_s"]),
            wind_v=_pairs(h, profile["wind_v_north_m_s"]),
        )
    else:
        u = e.get("wind_u_east_m_s") or 0.0
        v = e.get("wind_v_north_m_s") or 0.0
        if u == 0.0 and v == 0.0 and "standard_atmosphere" in str(e.get("atmospheric_model", "")):
            env.set_atmospheric_model(type="standard_atmosphere")
        else:
            env.set_atmospheric_model(type="custom_atmosphere", wind_u=u, wind_v=v)
    return env


def _thrust_points(motor):
    pts = motor["thrust_curve_as_used_by_rocketpy"]["points_t_s_thrust_N"]
    return [[float(t), float(f)] for t, f in pts]


def _tuple3(v):
    return tuple(v) if isinstance(v, list) else v


def motor(case):
    """The RocketPy motor, from its class and constructor arguments, with the thrust curve as
    RocketPy used it in place of any file."""
    from rocketpy import GenericMotor, HybridMotor, LiquidMotor, SolidMotor

    m = case["rocket"]["motor"]
    cls = m.get("class")
    kw = dict(m.get("constructor_kwargs") or {})
    kw["thrust_source"] = _thrust_points(m)
    # The as-used curve already ends at the burnout RocketPy took; its burn time follows.
    kw.setdefault("burn_time", (m["burn_start_time_s"], m["burn_out_time_s"]))
    if "dry_inertia" in kw:
        kw["dry_inertia"] = _tuple3(kw["dry_inertia"])
    if cls == "SolidMotor":
        return SolidMotor(**kw)
    if cls == "GenericMotor":
        return GenericMotor(**kw)
    if cls in ("HybridMotor", "LiquidMotor"):
        tanks = kw.pop("tanks", [])
        make = HybridMotor if cls == "HybridMotor" else LiquidMotor
        mot = make(**_accepted(make, kw, "rocket.motor.constructor_kwargs"))
        for i, t in enumerate(tanks):
            mot.add_tank(tank(t, f"rocket.motor.constructor_kwargs.tanks[{i}]"), t["add_tank_position"])
        return mot
    raise Unsupported("rocket.motor.class", f"{cls!r} is not a motor class this builder knows")


def _accepted(make, kw, path):
    """The keywords `make` takes: a record may keep notes beside a constructor's arguments
    (Hedy's tanks' CoolProp densities), which the constructor would refuse; each left out is said
    on standard error."""
    import inspect

    takes = inspect.signature(make).parameters
    if any(p.kind is inspect.Parameter.VAR_KEYWORD for p in takes.values()):
        return kw
    for k in sorted(set(kw) - set(takes)):
        print(f"rocketpy_case: {path}.{k} is not an argument of {make.__name__}: left out", file=sys.stderr)
    return {k: v for k, v in kw.items() if k in takes}


def tank(t, path):
    """A RocketPy tank from its recorded `add_tank` call."""
    from rocketpy import CylindricalTank, Fluid, LevelBasedTank, MassBasedTank, MassFlowRateBasedTank, SphericalTank

    g = t["geometry"]
    if g.get("class") == "CylindricalTank":
        geometry = CylindricalTank(g["radius"], g["height"], g.get("spherical_caps", False))
    elif g.get("class") == "SphericalTank":
        geometry = SphericalTank(g["radius"])
    else:
        raise Unsupported(f"{path}.geometry.class", f"{g.get('class')!r} is not a tank geometry this builder knows")
    liquid = Fluid(t["liquid"]["name"], t["liquid"]["density"])
    gas = Fluid(t["gas"]["name"], t["gas"]["density"])
    common = dict(name=t["name"], geometry=geometry, flux_time=t["flux_time"], liquid=liquid, gas=gas)
    cls = t.get("tank_class")
    if cls == "MassFlowRateBasedTank":
        return MassFlowRateBasedTank(
            **common,
            initial_liquid_mass=t["initial_liquid_mass"],
            initial_gas_mass=t["initial_gas_mass"],
            liquid_mass_flow_rate_in=t["liquid_mass_flow_rate_in"],
            gas_mass_flow_rate_in=t["gas_mass_flow_rate_in"],
            liquid_mass_flow_rate_out=t["liquid_mass_flow_rate_out"],
            gas_mass_flow_rate_out=t["gas_mass_flow_rate_out"],
        )
    if cls == "MassBasedTank":
        return MassBasedTank(**common, liquid_mass=t["liquid_mass"], gas_mass=t["gas_mass"])
    if cls == "LevelBasedTank":
        return LevelBasedTank(**common, liquid_height=t["liquid_height"])
    raise Unsupported(f"{path}.tank_class", f"{cls!r} is not a tank class this builder knows")


def _drag(case, variant):
    dv = case["drag_variants"]
    if variant not in dv:
        raise Unsupported(f"drag_variants.{variant}", "no such drag variant in the case")
    t = dv[variant]["effective_cd_sampled_from_rocketpy"]
    return _pairs(t["mach"], t["power_off"]), _pairs(t["mach"], t["power_on"])


def _airfoil(s, tmpdir, path):
    """A surface's airfoil as RocketPy takes it: a file of (angle, c_l) and its unit."""
    a = s.get("airfoil")
    if not a:
        return None
    table = a.get("table_as_loaded")
    if not table:
        raise Unsupported(f"{path}.airfoil", "an airfoil without its table")
    f = os.path.join(tmpdir, f"airfoil_{abs(hash(path))}.csv")
    with open(f, "w") as out:
        for x, y in table:
            out.write(f"{x!r},{y!r}\n")
    return (f, a.get("angle_unit", "radians"))


def rocket(case, variant, tmpdir):
    """The RocketPy Rocket: declared dry mass properties, the effective drag table of the drag
    variant, the motor, every aerodynamic surface, the rail buttons and the parachutes."""
    from rocketpy import Rocket

    r = case["rocket"]
    off, on = _drag(case, variant)
    inertia = r["inertia_without_motor_about_own_cm_kgm2"]
    i6 = tuple(float(inertia.get(k, 0.0)) for k in ("I_11", "I_22", "I_33", "I_12", "I_13", "I_23"))
    rk = Rocket(
        radius=r["radius_m"],
        mass=r["mass_without_motor_kg"],
        inertia=i6 if any(i6[3:]) else i6[:3],
        power_off_drag=off,
        power_on_drag=on,
        center_of_mass_without_motor=r["center_of_mass_without_motor_m"],
        coordinate_system_orientation=r["coordinate_system_orientation"],
    )
    rk.add_motor(motor(case), position=r["motor_position_m"])
    for i, s in enumerate(r["aerodynamic_surfaces"]):
        path = f"rocket.aerodynamic_surfaces[{i}]"
        z = s["position_rocket_frame_xyz"][2]
        kind = s["type"]
        if kind == "NoseCone":
            rk.add_nose(
                length=s["length"], kind=s["kind"], position=z, bluffness=s.get("bluffness") or 0,
                power=s.get("power"), base_radius=s.get("base_radius"), name=s.get("name", "Nose Cone"),
            )
        elif kind == "TrapezoidalFins":
            g = s.get("geometry", {})
            rk.add_trapezoidal_fins(
                n=s["n"], root_chord=s["root_chord"], tip_chord=g.get("tip_chord", s.get("tip_chord")),
                span=s["span"], position=z, cant_angle=s.get("cant_angle", 0.0),
                sweep_length=g.get("sweep_length", s.get("sweep_length")), radius=s.get("rocket_radius"),
                airfoil=_airfoil(s, tmpdir, path), name=s.get("name", "Fins"),
            )
        elif kind == "EllipticalFins":
            rk.add_elliptical_fins(
                n=s["n"], root_chord=s["root_chord"], span=s["span"], position=z,
                cant_angle=s.get("cant_angle", 0.0), radius=s.get("rocket_radius"),
                airfoil=_airfoil(s, tmpdir, path), name=s.get("name", "Fins"),
            )
        elif kind == "FreeFormFins":
            pts = s.get("shape_points") or s.get("geometry", {}).get("shape_points")
            if not pts:
                raise Unsupported(f"{path}.shape_points", "free-form fins without their outline")
            rk.add_free_form_fins(
                n=s["n"], shape_points=[tuple(p) for p in pts], position=z,
                cant_angle=s.get("cant_angle", 0.0), radius=s.get("rocket_radius"),
                airfoil=_airfoil(s, tmpdir, path), name=s.get("name", "Fins"),
            )
        elif kind == "Tail":
            rk.add_tail(
                top_radius=s["top_radius"], bottom_radius=s["bottom_radius"], length=s["length"], position=z,
                radius=s.get("rocket_radius"), name=s.get("name", "Tail"),
            )
        else:
            raise Unsupported(f"{path}.type", f"{kind!r} is not a surface this builder knows")
    for b in r.get("rail_buttons") or []:
        rk.set_rail_buttons(
            upper_button_position=b["upper_button_position_m"], lower_button_position=b["lower_button_position_m"],
            angular_position=b.get("angular_position", 45),
        )
    for i, p in enumerate(r.get("parachutes") or []):
        rk.add_parachute(
            name=p["name"], cd_s=p["cd_s_m2"], trigger=trigger(p["trigger"], f"rocket.parachutes[{i}].trigger"),
            sampling_rate=p.get("sampling_rate_hz", 100), lag=p.get("lag_s", 0),
            noise=tuple(p.get("noise_bias_std_corr") or (0, 0, 0)),
        )
    if r.get("air_brakes"):
        air_brakes(rk, r["air_brakes"])
    # The rocket's final eccentricities (add_cm_eccentricity sets both to minus its own).
    ecc = r.get("eccentricity") or {}
    if all(isinstance(ecc.get(k), (int, float)) for k in ECCENTRICITIES):
        rk.add_cp_eccentricity(ecc["cp_eccentricity_x"], ecc["cp_eccentricity_y"])
        rk.add_thrust_eccentricity(ecc["thrust_eccentricity_x"], ecc["thrust_eccentricity_y"])
    return rk


ECCENTRICITIES = ("cp_eccentricity_x", "cp_eccentricity_y", "thrust_eccentricity_x", "thrust_eccentricity_y")


# A recorded trigger function's conditions, as the converter reads them
# (`rocketpy.rs`, TRIGGER_CONDITIONS): each a test on RocketPy's trigger arguments (p, h, y),
# h the height above the ground and y[2] above sea level, y[5] the vertical speed.
CONDITIONS = {
    "vz_below_m_s": lambda v: lambda p, h, y: y[5] < v,
    "z_asl_above_m": lambda v: lambda p, h, y: y[2] > v,
    "z_agl_above_m": lambda v: lambda p, h, y: h > v,
    "z_asl_below_m": lambda v: lambda p, h, y: y[2] < v,
    "z_agl_below_m": lambda v: lambda p, h, y: h < v,
    "pressure_above_pa": lambda v: lambda p, h, y: p > v,
    "pressure_below_pa": lambda v: lambda p, h, y: p < v,
}


def condition(key):
    """A recorded condition's key in its canonical form, or None: the converter's own reading
    (`rocketpy.rs`, `trigger_condition`): the speed as vz, v_z or vertical_speed, a height as z,
    h, height or altitude, always with asl or agl, the pressure as p or pressure."""
    parts = key.split("_")
    if len(parts) == 3 and parts[0] in ("p", "pressure") and parts[2] == "pa":
        c = f"pressure_{parts[1]}_pa"
        return c if c in CONDITIONS else None
    if parts[-3:] == ["below", "m", "s"] and parts[:-3] in (["vz"], ["v", "z"], ["vertical", "speed"]):
        return "vz_below_m_s"
    if len(parts) == 4 and parts[0] in ("z", "h", "height", "altitude") and parts[3] == "m":
        c = f"z_{parts[1]}_{parts[2]}_m"
        return c if c in CONDITIONS else None
    return None


def trigger(t, path):
    """A parachute trigger: "apogee", a height above ground on descent, or a recorded function:
    every condition it records, all holding."""
    if isinstance(t, str) or isinstance(t, (int, float)):
        return t
    if isinstance(t, dict):
        unknown = [k for k, v in t.items() if isinstance(v, (int, float)) and condition(k) is None]
        tests = [CONDITIONS[condition(k)](float(v)) for k, v in t.items() if condition(k) and v is not None]
        if tests and not unknown:
            return lambda p, h, y: all(c(p, h, y) for c in tests)
        if unknown:
            raise Unsupported(f"{path}.{unknown[0]}", "a condition this builder does not know")
    raise Unsupported(path, "a trigger that is neither apogee, a height nor a recorded condition")


def air_brakes(rk, ab):
    """Air brakes on an open-loop schedule: the recorded level against time, held between the
    controller's samples and clamped as the example clamps it."""
    lit = ab.get("literal", {})
    curve = lit.get("drag_coefficient_curve")
    sched = ab.get("schedule_unclamped_sampled_0p1s")
    rate = ab.get("controller_sampling_rate_hz")
    if not (curve and sched and rate):
        raise Unsupported("rocket.air_brakes", "needs drag_coefficient_curve, a sampled schedule and a controller rate")
    ts = [s[0] for s in sched]
    levels = [s[1] for s in sched]

    def level_at(t):
        # The schedule is sampled every 0.1 s; the controller samples it at its own rate.
        i = max(0, min(len(ts) - 1, int(round((t - ts[0]) / (ts[1] - ts[0])))))
        return levels[i]

    def controller(time_s, sampling_rate, state, state_history, observed_variables, brakes):
        brakes.deployment_level = level_at(time_s)

    clamp = ab.get("clamp")
    rk.add_air_brakes(
        drag_coefficient_curve=curve, controller_function=controller, sampling_rate=rate,
        clamp=bool(clamp), reference_area=ab.get("reference_area_m2"),
        override_rocket_drag=bool(ab.get("override_rocket_drag", False)),
    )


def flight(case, variant, env_key, tmpdir, build_only=False):
    """Builds the rocket and the environment, then (unless `build_only`) flies; returns
    (rocket, environment, flight kwargs, flight)."""
    from rocketpy import Flight

    env = environment(case, env_key)
    rk = rocket(case, variant, tmpdir)
    kw = dict(case["flight_kwargs"])
    if build_only:
        return rk, env, kw, None
    return rk, env, kw, Flight(rocket=rk, environment=env, **kw)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--inputs", required=True, help="a <case>_inputs.json")
    ap.add_argument("--variant", required=True, help="<drag>_<environment>, e.g. a_calm")
    ap.add_argument("--repeats", type=int, default=5, help="flights timed (the median is reported)")
    ap.add_argument("--rtol", type=float, help="Flight's rtol instead of its default (1e-6)")
    ap.add_argument("--atol", type=float, help="Flight's atol for every component instead of its default")
    a = ap.parse_args()
    with open(a.inputs) as f:
        case = json.load(f)
    drag, env_key = a.variant.split("_", 1)
    from rocketpy import Flight

    out = {"case": case.get("case"), "variant": a.variant}
    try:
        with tempfile.TemporaryDirectory() as tmp:
            rk, env, kw, _ = flight(case, drag, env_key, tmp, build_only=True)
            if a.rtol is not None:
                kw["rtol"] = a.rtol
            if a.atol is not None:
                kw["atol"] = 13 * [a.atol]
            walls = []
            fl = None
            for _ in range(max(1, a.repeats)):
                t0 = time.perf_counter()
                fl = Flight(rocket=rk, environment=env, **kw)
                walls.append(time.perf_counter() - t0)
        out.update(
            rocketpy_ms=1e3 * statistics.median(walls),
            rocketpy_ms_all=[1e3 * w for w in walls],
            rocketpy_apogee_m_agl=float(fl.apogee - env.elevation),
            rocketpy_steps=len(fl.solution),
            rocketpy_impact_x_m=float(fl.x_impact),
            rocketpy_impact_y_m=float(fl.y_impact),
        )
    except Unsupported as e:
        out.update(error={"field": e.field, "reason": e.reason})
    print(json.dumps(out))


if __name__ == "__main__":
    sys.exit(main())
