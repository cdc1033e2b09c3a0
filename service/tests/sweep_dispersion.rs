//! Dispersions on real inputs: one factor on a whole thrust curve or drag table, the wind as a
//! speed and a direction, truncated normals and the rail's tilt through vertical, and the worked
//! club example of docs/service.md.

mod common;

use std::path::PathBuf;

use hpr_service::examples;
use hpr_service::wire::Flight;
use serde_json::{json, Value};

fn reference(rel: &str) -> PathBuf {
    let dir = std::env::var_os("HPR_REFERENCE_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../shared/reference")));
    let p = dir.join(rel);
    assert!(p.exists(), "reference data missing: {} (set HPR_REFERENCE_DIR)", p.display());
    p
}

/// Runs a sweep request on two threads; returns its run lines and the aggregate.
fn sweep(body: Value) -> (Vec<Value>, Value) {
    common::sweep_lines(body, 32)
}

/// hpr98-l on a real Cesaroni M1670 `.eng` curve (RocketPy's data folder).
fn on_real_motor() -> Value {
    let eng = std::fs::read_to_string(reference("rocketpy/data/motors/cesaroni/Cesaroni_M1670.eng")).unwrap();
    let mut f: Value = serde_json::from_str(examples::text("hpr98-l").unwrap()).unwrap();
    f["motors"][0] = json!({"nozzle_station_m": 2.28, "thrust": {"eng": {"text": eng}}, "nozzle_exit_radius_m": 0.02});
    f
}

/// A factor of 1.02 on a real `.eng` curve gives exactly 1.02 times its impulse: every thrust
/// value is multiplied by the one number and the trapezoid impulse is linear in them, so the
/// ratio is 1.02 to the rounding of a sum of 15 products (a few units in the last place, 1e-15).
/// A `total_impulse_ns` scales the curve to that impulse, to the same rounding.
#[test]
fn analytic_thrust_factor_scales_a_real_curves_impulse_exactly() {
    let build = |f: &Value| Flight::from_json(&f.to_string()).unwrap().build().unwrap();
    let impulse = |f: &Value| build(f).vehicle.motors[0].motor.curve.total_impulse_ns();
    let base = on_real_motor();
    let mut scaled = base.clone();
    scaled["motors"][0]["thrust_factor"] = json!(1.02);
    let (i0, i1) = (impulse(&base), impulse(&scaled));
    assert!((i1 / i0 - 1.02).abs() < 1e-15, "impulse {i0} N·s × 1.02 gave {i1}: ratio {}", i1 / i0);
    assert_eq!(
        build(&base).vehicle.motors[0].motor.burn_time_s(),
        build(&scaled).vehicle.motors[0].motor.burn_time_s()
    );
    let mut total = base.clone();
    total["motors"][0]["total_impulse_ns"] = json!(6000.0);
    assert!((impulse(&total) / 6000.0 - 1.0).abs() < 1e-15, "{}", impulse(&total));
    // In a sweep, the factor is a dispersible number although the flight leaves it at 1.
    let (runs, _) = sweep(json!({"flight": base, "runs": 3, "seed": 5,
        "dispersion": {"/motors/0/thrust_factor": {"normal": {"std": 0.02}, "scale": "relative"}}}));
    assert!(runs.iter().all(|r| r["summary"]["termination"] == "ground_hit"));
    assert_ne!(runs[0]["sampled"]["/motors/0/thrust_factor"], json!(1.0));
}

fn std_apogee(agg: &Value) -> f64 {
    agg["apogee_agl_m"]["std"].as_f64().unwrap()
}

/// One drag factor scales the whole declared table coherently. On a rocket whose C_D is the
/// same at every Mach (a constant written as a table), a normal 8 % factor is the same sweep as
/// dispersing the constant itself by 8 %: the same draw (the one key's first word of each
/// run's stream) gives c·(1 + d) either way, so the apogees and their spread agree to the last
/// bit; 1e-12 allows only rounding. And on the example's real table, dispersing each point on
/// its own under-disperses the apogee (the table the example declared before it flew on computed
/// aerodynamics), as the issue measured (σ 94 m against 214 m): here
/// under 60 % of the coherent factor's spread.
#[test]
fn val_coherent_drag_factor_is_the_constant_cd_sweep() {
    let mut table: Value = serde_json::from_str(examples::text("hpr98-l").unwrap()).unwrap();
    table["rocket"]["aerodynamics"]["power_off_drag"] = json!([[0.0, 0.5], [1.0, 0.5], [3.0, 0.5]]);
    table["rocket"]["aerodynamics"]["power_on_drag"] = json!([[0.0, 0.5], [1.0, 0.5], [3.0, 0.5]]);
    let mut constant = table.clone();
    constant["rocket"]["aerodynamics"]["power_off_drag"] = json!(0.5);
    constant["rocket"]["aerodynamics"].as_object_mut().unwrap().remove("power_on_drag");
    let n = 200;
    let eight = json!({"normal": {"std": 0.08}, "scale": "relative"});
    let (_, by_factor) = sweep(
        json!({"flight": table, "runs": n, "seed": 3, "dispersion": {"/rocket/aerodynamics/drag_factor": eight}}),
    );
    let (_, by_constant) = sweep(
        json!({"flight": constant, "runs": n, "seed": 3, "dispersion": {"/rocket/aerodynamics/power_off_drag": eight}}),
    );
    let (a, b) = (std_apogee(&by_factor), std_apogee(&by_constant));
    assert!((a / b - 1.0).abs() < 1e-12, "apogee σ {a} m with the factor, {b} m with the constant");
    assert!(a > 50.0, "an 8 % drag spread moves the apogee: σ {a} m");

    // The table the example declared before it flew on computed aerodynamics.
    let mut real: Value = serde_json::from_str(examples::text("hpr98-l").unwrap()).unwrap();
    real["rocket"]["aerodynamics"] = json!({
        "power_off_drag": [[0.0, 0.48], [0.6, 0.46], [0.9, 0.52], [1.05, 0.70], [1.2, 0.66], [2.0, 0.52]],
        "power_on_drag": [[0.0, 0.42], [0.6, 0.40], [0.9, 0.46], [1.05, 0.63], [1.2, 0.60], [2.0, 0.47]],
        "normal_force": "rocketpy"
    });
    let (_, coherent) =
        sweep(json!({"flight": real, "runs": n, "seed": 3, "dispersion": {"/rocket/aerodynamics/drag_factor": eight}}));
    let mut each = serde_json::Map::new();
    for which in ["power_off_drag", "power_on_drag"] {
        for k in 0..real["rocket"]["aerodynamics"][which].as_array().unwrap().len() {
            each.insert(format!("/rocket/aerodynamics/{which}/{k}/1"), eight.clone());
        }
    }
    let (_, pointwise) = sweep(json!({"flight": real, "runs": n, "seed": 3, "dispersion": each}));
    let (c, p) = (std_apogee(&coherent), std_apogee(&pointwise));
    eprintln!("apogee σ: coherent factor {c:.1} m, each point alone {p:.1} m, constant-C_D {b:.1} m");
    assert!(p < 0.6 * c, "each point alone σ {p} m, one factor σ {c} m");
}

/// A normal draw of the rail's inclination around 87° crosses 90° and fails those runs; the
/// tilt from vertical (3° ± 3°) goes through vertical to lean the other way, and none fails.
/// A truncated normal never leaves its bounds.
#[test]
fn regress_tilt_through_vertical_and_truncated_draws() {
    let base = json!({"example": "hpr54-j", "runs": 60, "seed": 11, "overrides": {"/launch/inclination_deg": 87.0}});
    let mut by_inclination = base.clone();
    by_inclination["dispersion"] = json!({"launch.inclination_deg": {"normal": {"std": 3.0}}});
    let (_, agg) = sweep(by_inclination);
    // P(z > 1) = 16 %: about 10 of 60 runs above 90°.
    assert!(agg["failed"]["total"].as_u64().unwrap() >= 5, "{}", agg["failed"]);
    let mut by_tilt = base.clone();
    by_tilt["dispersion"] = json!({"launch.tilt_deg": {"normal": {"std": 3.0}}});
    let (runs, agg) = sweep(by_tilt);
    assert_eq!(agg["failed"]["total"], 0, "{}", agg["failed"]);
    // A rail leaning the other way lands the other way: heading 0, so north of the pad for a
    // positive tilt and south for a negative one, in the example's light wind.
    let through: Vec<&Value> =
        runs.iter().filter(|r| r["sampled"]["launch.tilt_deg"].as_f64().unwrap() < -2.0).collect();
    assert!(!through.is_empty());
    assert!(through.iter().all(|r| r["summary"]["apogee_north_m"].as_f64().unwrap() < 0.0));

    let mut truncated = base.clone();
    truncated["dispersion"] = json!({"/launch/heading_deg": {"normal": {"mean": 10.0, "std": 30.0, "min": 0.0, "max": 20.0}, "scale": "value"}});
    let (runs, _) = sweep(truncated);
    for r in &runs {
        let h = r["sampled"]["/launch/heading_deg"].as_f64().unwrap();
        assert!((0.0..=20.0).contains(&h), "{h}");
    }
}

/// The worked club example (docs/service.md): "4–6 m/s from 260–280°, ±2 % impulse, ±8 % drag",
/// with the wind as a speed and a direction. Every run's wind is within what was asked, and a
/// west wind carries the landings east of the pad.
#[test]
fn val_club_example_wind_from_the_west() {
    let mut body: Value = serde_json::from_str(include_str!("../examples/sweeps/club.json")).unwrap();
    body["runs"] = json!(100);
    let (runs, agg) = sweep(body);
    assert_eq!(agg["failed"]["total"], 0);
    for r in &runs {
        let s = &r["sampled"];
        assert!((4.0..=6.0).contains(&s["wind.speed_m_s"].as_f64().unwrap()));
        assert!((260.0..=280.0).contains(&s["wind.from_deg"].as_f64().unwrap()));
    }
    assert!(agg["landing"]["east_m"]["mean"].as_f64().unwrap() > 200.0, "{}", agg["landing"]["east_m"]);
}

/// Each run's sampled value of `key` beside its summary's `metric`, in the order of the samples.
fn sampled_against(runs: &[Value], key: &str, metric: &str) -> Vec<(f64, f64)> {
    let mut v: Vec<(f64, f64)> =
        runs.iter().map(|r| (r["sampled"][key].as_f64().unwrap(), r["summary"][metric].as_f64().unwrap())).collect();
    v.sort_by(|a, b| a.0.total_cmp(&b.0));
    v
}

/// Thrust misalignment as a dispersion (ADR 0042): with `rocket.offsets` in the flight, its
/// numbers are dispersed by pointer like any other. hpr98-l's rail points north (heading 0), so
/// x_B is east and y_B the rail's lower side; a thrust line moved toward +y_B turns the nose
/// about +x_B, away from the heading, and the rocket climbs less far north. So the apogee's
/// northing falls with the sampled offset, run after run (measured: 1,055 m north at −6 mm,
/// 378 m at 0, −353 m at +6 mm in single flights), and no run fails.
#[test]
fn val_thrust_misalignment_disperses_by_pointer() {
    let mut flight: Value = serde_json::from_str(examples::text("hpr98-l").unwrap()).unwrap();
    flight["rocket"]["offsets"] = json!({"thrust_m": [0.0, 0.0]});
    let body = json!({
        "flight": flight, "runs": 40, "seed": 5,
        "dispersion": {"/rocket/offsets/thrust_m/1": {"normal": {"std": 0.003}}}
    });
    let (runs, agg) = sweep(body);
    assert_eq!(agg["failed"]["total"], 0, "{}", agg["failed"]);
    let by_offset = sampled_against(&runs, "/rocket/offsets/thrust_m/1", "apogee_north_m");
    assert!(by_offset[0].0 < -0.003 && by_offset[39].0 > 0.003, "{:?} … {:?}", by_offset[0], by_offset[39]);
    for w in by_offset.windows(2) {
        assert!(w[1].1 < w[0].1, "northing rose from {:?} to {:?}", w[0], w[1]);
    }
}

/// A sweep of a flight that starts free (`launch.free_start`, ADR 0043) disperses its start: the
/// vertical speed of a vertical start at 800 m, sampled about 150 m/s, raises the apogee run
/// after run (each run a coast; none fails). Dispersing the rail of such a flight would change
/// nothing, so it is refused with the dispersion's path instead of reported as a spread of zero.
#[test]
fn regress_free_start_disperses_its_state_and_not_its_rail() {
    let mut flight: Value = serde_json::from_str(examples::text("hpr98-l").unwrap()).unwrap();
    flight["launch"]["free_start"] = json!({
        "t_s": 5.0, "east_m": 0.0, "north_m": 0.0, "up_m": 800.0,
        "v_east_m_s": 0.0, "v_north_m_s": 0.0, "v_up_m_s": 150.0, "q_wxyz": [1.0, 0.0, 0.0, 0.0]
    });
    let body = json!({
        "flight": flight.clone(), "runs": 24, "seed": 2,
        "dispersion": {"/launch/free_start/v_up_m_s": {"normal": {"std": 5.0}}}
    });
    let (runs, agg) = sweep(body);
    assert_eq!(agg["failed"]["total"], 0, "{}", agg["failed"]);
    for w in sampled_against(&runs, "/launch/free_start/v_up_m_s", "apogee_agl_m").windows(2) {
        assert!(w[1].1 > w[0].1, "apogee fell from {:?} to {:?}", w[0], w[1]);
    }
    for key in ["launch.inclination_deg", "launch.tilt_deg", "/launch/rail_length_m"] {
        let body = json!({
            "flight": flight.clone(), "runs": 4, "seed": 2,
            "dispersion": {key: {"normal": {"std": 1.0}}}
        });
        let req: hpr_service::sweep::SweepRequest = serde_json::from_value(body).unwrap();
        let limits =
            hpr_service::sweep::SweepLimits { max_runs: 100, flight: hpr_service::request::FlightLimits::default() };
        let e =
            req.check(&limits).err().unwrap_or_else(|| panic!("{key}: dispersing the rail was accepted")).to_string();
        assert!(e.starts_with(&format!("dispersion.{key}: the flight starts free")), "{e}");
    }
}
