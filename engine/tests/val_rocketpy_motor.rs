//! The motor model against RocketPy 1.13.0 and OpenRocket 23.09.
//!
//! Provenance: `rocketpy/cases/<case>_inputs.json` holds each example motor's constructor
//! arguments, the thrust curve as RocketPy used it, and RocketPy's own propellant mass, centre
//! of mass and inertia sampled over the burn (`timeseries_motor_frame`, 41 samples).
//! `openrocket/motors/index.json` holds what OpenRocket's motor database says of each `.eng`
//! file exported from it. The reference data are read at run time from `HPR_REFERENCE_DIR`.

use std::fs;
use std::path::{Path, PathBuf};

use hpr_engine::motor::{parse_eng, Grains, Motor, Propellant, ThrustCurve};
use serde_json::Value;

fn reference_dir() -> PathBuf {
    let dir = std::env::var("HPR_REFERENCE_DIR")
        .unwrap_or_else(|_| concat!(env!("CARGO_MANIFEST_DIR"), "/../../shared/reference").to_owned());
    let dir = PathBuf::from(dir);
    assert!(
        dir.join("rocketpy").is_dir() && dir.join("openrocket").is_dir(),
        "reference data missing: {} has no rocketpy/ and openrocket/ (set HPR_REFERENCE_DIR)",
        dir.display()
    );
    dir
}

fn read_json(path: &Path) -> Value {
    let text = fs::read_to_string(path).unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{} is not JSON: {e}", path.display()))
}

fn num(v: &Value, key: &str) -> f64 {
    v[key].as_f64().unwrap_or_else(|| panic!("`{key}` is not a number in {v}"))
}

fn series(v: &Value, key: &str) -> Vec<f64> {
    v[key]
        .as_array()
        .unwrap_or_else(|| panic!("`{key}` is not an array"))
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect()
}

/// A RocketPy example motor built from its literal inputs, with what RocketPy derived from them.
struct Case {
    name: &'static str,
    motor: Motor,
    json: Value,
    /// +1 when RocketPy's positions grow from the nozzle forward, −1 when they grow towards
    /// the nozzle (`combustion_chamber_to_nozzle`).
    csys: f64,
}

fn case(name: &'static str) -> Case {
    let json = read_json(&reference_dir().join(format!("rocketpy/cases/{name}_inputs.json")));
    let m = json["rocket"]["motor"].clone();
    let kw = &m["constructor_kwargs"];
    let attrs = &m["rocketpy_attrs"];
    let csys = match m["coordinate_system_orientation"].as_str() {
        Some("nozzle_to_combustion_chamber") => 1.0,
        Some("combustion_chamber_to_nozzle") => -1.0,
        other => panic!("{name}: unknown motor orientation {other:?}"),
    };
    let nozzle = num(attrs, "nozzle_position");
    // Our positions are metres forward of the nozzle exit.
    let forward = |p: f64| csys * (p - nozzle);
    let points: Vec<(f64, f64)> = m["thrust_curve_as_used_by_rocketpy"]["points_t_s_thrust_N"]
        .as_array()
        .expect("points")
        .iter()
        .map(|p| (p[0].as_f64().unwrap(), p[1].as_f64().unwrap()))
        .collect();
    let curve = ThrustCurve::new(points).expect("RocketPy's curve is a valid curve");
    let propellant = match m["class"].as_str() {
        Some("SolidMotor") => Propellant::Grains(Grains {
            count: kw["grain_number"].as_u64().expect("grain_number") as u32,
            density_kg_m3: num(kw, "grain_density"),
            outer_radius_m: num(kw, "grain_outer_radius"),
            initial_inner_radius_m: num(kw, "grain_initial_inner_radius"),
            initial_height_m: num(kw, "grain_initial_height"),
            separation_m: num(kw, "grain_separation"),
            cg_m: forward(num(kw, "grains_center_of_mass_position")),
        }),
        // RocketPy's GenericMotor: the propellant is a solid cylinder filling the chamber.
        Some("GenericMotor") => Propellant::Lumped {
            mass_kg: num(kw, "propellant_initial_mass"),
            cg_m: forward(num(kw, "chamber_position")),
            length_m: num(kw, "chamber_height"),
            radius_m: num(kw, "chamber_radius"),
        },
        other => panic!("{name}: motor class {other:?} is not covered by the model"),
    };
    let motor = Motor {
        curve,
        propellant,
        dry_mass_kg: num(attrs, "dry_mass"),
        dry_cg_m: forward(num(attrs, "center_of_dry_mass_position")),
        dry_inertia_kgm2: (num(attrs, "dry_I_11"), num(attrs, "dry_I_33")),
        nozzle_exit_radius_m: num(attrs, "nozzle_radius"),
        reference_pressure_pa: None,
    };
    motor.validate().expect("the example motor is valid");
    Case { name, motor, json: m, csys }
}

const CASES: [&str; 4] = ["calisto", "valetudo", "ndrt2020", "prometheus2022"];

/// Largest |ours − RocketPy's| over the samples, divided by `scale`.
fn worst(ours: &[f64], theirs: &[f64], scale: f64) -> f64 {
    assert_eq!(ours.len(), theirs.len());
    ours.iter().zip(theirs).map(|(a, b)| (a - b).abs() / scale).fold(0.0, f64::max)
}

/// The scalar summaries: the same curve integrated by the trapezoid rule gives RocketPy's
/// total impulse, and the grain formula its propellant mass, to rounding.
#[test]
fn val_rocketpy_motor_impulse_mass_exhaust_velocity() {
    for name in CASES {
        let c = case(name);
        let m = &c.json;
        let rel = |ours: f64, theirs: f64| ((ours - theirs) / theirs).abs();
        let d_i = rel(c.motor.curve.total_impulse_ns(), num(m, "total_impulse_Ns"));
        let d_m = rel(c.motor.propellant.initial_mass_kg(), num(m, "propellant_initial_mass_kg"));
        let d_c = rel(c.motor.exhaust_velocity_m_s(), num(m, "exhaust_velocity_m_s"));
        let d_b = rel(c.motor.burn_time_s(), num(m, "burn_out_time_s"));
        eprintln!("{name}: impulse {d_i:.1e}, propellant mass {d_m:.1e}, exhaust velocity {d_c:.1e}");
        // Same formulas on the same numbers; only the order of the floating-point sums differs
        // (RocketPy integrates with numpy), a few ulps over 10–40 terms.
        assert!(d_i < 1e-12 && d_m < 1e-12 && d_c < 1e-12 && d_b == 0.0, "{name}");
    }
}

/// RocketPy's time series of the motor over the burn: propellant mass, total mass, the motor's
/// centre of mass, its transverse inertia about that centre and its axial inertia, and the
/// grains' core radius and height.
///
/// Tolerances. For the grain motors RocketPy's propellant mass is not m_p0(1 − I/I_total) but
/// N ρ V(r_i, h) of a geometry it integrates with LSODA (rtol 1e-11) and then interpolates
/// linearly between the solver's own steps; that interpolation is what differs from our exact
/// inversion of the same relation. Measured: at most 8.5e-5 of the initial mass (Calisto),
/// 4e-5 (NDRT 2020), 1.3e-5 (Valetudo); CG within 1.1e-5 m; inertias within 9e-5 of their
/// initial values. The bound 3e-4 of the initial value is 3.5 times the worst of these.
/// For Prometheus 2022 (a GenericMotor: a lumped cylinder) RocketPy resamples the propellant
/// inertia on a coarser grid, and its I/m ratio wanders by up to ±1% from the constant
/// (3r² + h²)/12 it is defined as; our inertia is that formula exactly. Measured 2.4e-3 of the
/// initial inertia; bound 5e-3.
#[test]
fn val_rocketpy_motor_timeseries() {
    for name in CASES {
        let c = case(name);
        let ts = &c.json["timeseries_motor_frame"];
        let t = series(ts, "t_s");
        let m0 = c.motor.propellant.initial_mass_kg();
        let dry = c.motor.dry_mass_kg;
        let (dry_it, dry_ia) = c.motor.dry_inertia_kgm2;
        let (mut mass, mut total, mut cg, mut i11, mut i33) = (vec![], vec![], vec![], vec![], vec![]);
        let (mut r_i, mut h) = (vec![], vec![]);
        for &t_s in &t {
            let p = c.motor.propellant_at(t_s);
            let m_tot = p.mass_kg + dry;
            let x = (p.mass_kg * p.cg_m + dry * c.motor.dry_cg_m) / m_tot;
            // Both parts moved to the motor's own centre of mass by the parallel-axis theorem
            // (RocketPy 1.13.0 Motor.I_11: parallel_axis_theorem_from_com on each part).
            let i_t = p.inertia_transverse_kgm2
                + p.mass_kg * (p.cg_m - x).powi(2)
                + dry_it
                + dry * (c.motor.dry_cg_m - x).powi(2);
            mass.push(p.mass_kg);
            total.push(m_tot);
            // Back to RocketPy's axis for the comparison.
            cg.push(c.csys * x);
            i11.push(i_t);
            i33.push(p.inertia_axial_kgm2 + dry_ia);
            if let Propellant::Grains(g) = &c.motor.propellant {
                let (r, hh) = g.inner_radius_and_height_m(p.mass_kg);
                r_i.push(r);
                h.push(hh);
            }
        }
        let rp_i11 = series(ts, "I_11_about_motor_cm_kgm2");
        let rp_i33 = series(ts, "I_33_kgm2");
        let d_mass = worst(&mass, &series(ts, "propellant_mass_kg"), m0);
        let d_total = worst(&total, &series(ts, "total_mass_kg"), m0 + dry);
        let d_cg = worst(&cg, &series(ts, "center_of_mass_m"), 1.0);
        let d_i11 = worst(&i11, &rp_i11, rp_i11[0]);
        let d_i33 = worst(&i33, &rp_i33, rp_i33[0]);
        eprintln!(
            "{}: propellant mass {d_mass:.2e} of m0, total mass {d_total:.2e}, CG {d_cg:.2e} m, \
             I_11 {d_i11:.2e} of I0, I_33 {d_i33:.2e} of I0",
            c.name
        );
        let inertia_tol = if matches!(c.motor.propellant, Propellant::Grains(_)) { 3e-4 } else { 5e-3 };
        assert!(d_mass < 3e-4, "{name}: propellant mass differs by {d_mass:.2e} of m0");
        assert!(d_total < 3e-4, "{name}: total mass differs by {d_total:.2e}");
        // CG shifts are mass differences times lever arms under 0.1 m: 3e-4 · 0.1 m.
        assert!(d_cg < 3e-5, "{name}: CG differs by {d_cg:.2e} m");
        assert!(d_i11 < inertia_tol, "{name}: I_11 differs by {d_i11:.2e} of I0");
        assert!(d_i33 < inertia_tol, "{name}: I_33 differs by {d_i33:.2e} of I0");
        if !r_i.is_empty() {
            let rp_r = series(ts, "grain_inner_radius_m");
            let rp_h = series(ts, "grain_height_m");
            let d_r = worst(&r_i, &rp_r, rp_r[0]);
            let d_h = worst(&h, &rp_h, rp_h[0]);
            eprintln!("{}: core radius {d_r:.2e} of r_i0, grain height {d_h:.2e} of h0", c.name);
            // The geometry carries the same interpolation error as the mass: measured at most
            // 1.05e-4 of r_i0 and 2.6e-5 of h0 (Calisto).
            assert!(d_r < 3e-4 && d_h < 3e-4, "{name}: grain geometry {d_r:.2e}, {d_h:.2e}");
        }
    }
}

/// The thrust curve RocketPy used for Calisto, NDRT 2020 and Prometheus 2022 is the `.eng` file
/// with a (0, 0) point in front (and NDRT's clipped at its declared burn time 3.433 s): the
/// parser with the (0, 0) rule reproduces it exactly.
#[test]
fn val_rocketpy_motor_eng_curves_match_rocketpy() {
    let root = reference_dir().join("rocketpy");
    for (name, file) in [
        ("calisto", "data/motors/cesaroni/Cesaroni_M1670.eng"),
        ("ndrt2020", "data/motors/cesaroni/Cesaroni_4895L1395-P.eng"),
        ("prometheus2022", "data/motors/cesaroni/Cesaroni_7579M1520-P.eng"),
    ] {
        let bytes = fs::read(root.join(file)).expect("motor file");
        let motors = parse_eng(&bytes).unwrap_or_else(|e| panic!("{file}: {e}"));
        assert_eq!(motors.len(), 1, "{file}");
        let ours = &motors[0].curve;
        let theirs = case(name).motor.curve;
        let t_end = theirs.burn_time_s();
        let mut worst_f: f64 = 0.0;
        for (&t, &f) in theirs.knots_s().iter().zip(theirs.thrusts_n()) {
            worst_f = worst_f.max((ours.thrust_n(t) - f).abs());
        }
        // The same numbers parsed from the same text; the clipped end point is RocketPy's linear
        // interpolation at 3.433 s, which ours repeats to rounding.
        assert!(worst_f < 1e-9, "{file}: thrust differs by {worst_f} N");
        let d_i = (ours.impulse_ns(t_end) - theirs.total_impulse_ns()).abs();
        assert!(d_i < 1e-9, "{file}: impulse to {t_end} s differs by {d_i} N·s");
    }
}

/// Every `.eng` file of the reference data parses, one motor each, with sensible numbers.
#[test]
fn val_rocketpy_motor_every_reference_eng_file_parses() {
    let root = reference_dir();
    let mut files = Vec::new();
    let mut stack = vec![root.join("rocketpy/data/motors"), root.join("openrocket/motors")];
    while let Some(dir) = stack.pop() {
        for entry in fs::read_dir(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display())) {
            let path = entry.expect("dir entry").path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|e| e.eq_ignore_ascii_case("eng")) {
                files.push(path);
            }
        }
    }
    files.sort();
    // 3 Cesaroni and 1 AeroTech in RocketPy's data, 29 exported from OpenRocket.
    assert_eq!(files.len(), 33, "reference .eng files: {files:?}");
    for path in &files {
        let motors = parse_eng(&fs::read(path).expect("read")).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert_eq!(motors.len(), 1, "{}", path.display());
        let m = &motors[0];
        let c = &m.curve;
        assert_eq!(c.knots_s()[0], 0.0);
        assert!(c.total_impulse_ns() > 1.0 && c.total_impulse_ns() < 20_000.0, "{}", path.display());
        assert!(m.diameter_m >= 0.010 && m.diameter_m <= 0.2, "{}", path.display());
        assert!(m.length_m > m.diameter_m && m.length_m < 2.0, "{}", path.display());
        assert!(m.propellant_mass_kg > 0.0 && m.propellant_mass_kg < m.total_mass_kg, "{}", path.display());
        // Effective exhaust velocity of amateur solid and hybrid motors: black powder about
        // 500–800 m/s, composites 1500–2300 m/s.
        let c_eff = c.total_impulse_ns() / m.propellant_mass_kg;
        assert!((400.0..2500.0).contains(&c_eff), "{}: c = {c_eff} m/s", path.display());
    }
}

/// The OpenRocket export: each file's header and curve match OpenRocket's database entry, and
/// the propellant left at each knot is OpenRocket's mass curve (OpenRocket too takes the mass
/// burnt as proportional to the impulse delivered).
#[test]
fn val_openrocket_motor_files_match_database() {
    let dir = reference_dir().join("openrocket/motors");
    let index = read_json(&dir.join("index.json"));
    let entries = index["motors"].as_array().expect("motors");
    assert_eq!(entries.len(), 29);
    let mut worst_impulse: f64 = 0.0;
    let mut worst_mass: f64 = 0.0;
    for e in entries {
        let file = e["eng_file"].as_str().expect("eng_file");
        let motors = parse_eng(&fs::read(dir.join(file)).expect("read")).unwrap_or_else(|err| panic!("{file}: {err}"));
        let m = &motors[0];
        assert_eq!(m.designation, e["designation"].as_str().unwrap(), "{file}");
        assert_eq!(m.manufacturer, e["manufacturer_token_in_eng"].as_str().unwrap(), "{file}");
        assert_eq!(m.delays, e["standard_delays"].as_str().unwrap(), "{file}");
        // Millimetres to metres: one rounding.
        assert!((m.diameter_m - num(e, "diameter_m")).abs() < 1e-12, "{file}");
        assert!((m.length_m - num(e, "length_m")).abs() < 1e-12, "{file}");
        // The database's propellant mass is launch − burnout mass, one subtraction away from
        // the header's number.
        assert!((m.propellant_mass_kg - num(e, "propellant_mass_kg")).abs() < 1e-15, "{file}");
        assert_eq!(m.total_mass_kg, num(e, "launch_mass_kg"), "{file}");
        assert_eq!(m.curve.knots_s().len(), e["data_points"].as_u64().unwrap() as usize, "{file}");
        assert_eq!(m.curve.burn_time_s(), num(e, "last_time_point_s"), "{file}");
        let i_or = num(e, "total_impulse_Ns");
        worst_impulse = worst_impulse.max(((m.curve.total_impulse_ns() - i_or) / i_or).abs());
        // OpenRocket's total-mass curve at its knots, against dry + our propellant left.
        let motor = Motor {
            curve: m.curve.clone(),
            propellant: Propellant::Lumped {
                mass_kg: m.propellant_mass_kg,
                cg_m: 0.5 * m.length_m,
                length_m: m.length_m,
                radius_m: 0.5 * m.diameter_m,
            },
            dry_mass_kg: m.total_mass_kg - m.propellant_mass_kg,
            dry_cg_m: 0.5 * m.length_m,
            dry_inertia_kgm2: (0.0, 0.0),
            nozzle_exit_radius_m: 0.0,
            reference_pressure_pa: None,
        };
        motor.validate().expect("valid");
        let cgt = &e["cg_vs_time"];
        for (t, m_or) in series(cgt, "time_s").into_iter().zip(series(cgt, "mass_kg")) {
            let ours = motor.propellant_at(t).mass_kg + motor.dry_mass_kg;
            worst_mass = worst_mass.max((ours - m_or).abs() / m.total_mass_kg);
        }
    }
    eprintln!("OpenRocket: total impulse {worst_impulse:.1e} relative, mass at knots {worst_mass:.1e} of launch mass");
    // Both are trapezoid sums over the same points; OpenRocket accumulates the mass knot by
    // knot, so only summation order differs.
    assert!(worst_impulse < 1e-12, "impulse differs by {worst_impulse:.1e}");
    assert!(worst_mass < 1e-12, "mass curve differs by {worst_mass:.1e}");
}
