//! Flights on computed aerodynamics from the wire: the examples fly on it by default; a flight
//! through Mach 1 lands with no collapse of the step at the transonic joins; Mach 5 stops the
//! flight with a typed error naming the time and the Mach number; the design warnings come as
//! `warning` lines; `hpr aero` and `POST /aerodynamics` give the same table.

use axum::body::{to_bytes, Body};
use axum::http::{header, Request, StatusCode};
use hpr_engine::aero::Drag;
use hpr_engine::recorder::Termination;
use hpr_engine::sim::SimError;
use hpr_service::examples;
use hpr_service::server::{app, AppState, Settings};
use hpr_service::wire::Flight;
use serde_json::{json, Value};
use tower::ServiceExt;

fn example(name: &str) -> Value {
    serde_json::from_str(examples::text(name).unwrap()).unwrap()
}

fn build(v: &Value) -> hpr_engine::sim::Simulation {
    serde_json::from_value::<Flight>(v.clone()).unwrap().build().unwrap()
}

/// Both examples describe their rockets by their components alone, and fly to the ground on
/// the computed drag and normal force.
#[test]
fn regress_examples_fly_on_computed_aerodynamics() {
    for name in examples::names() {
        let sim = build(&example(name));
        assert!(matches!(sim.vehicle.aero.drag, Drag::Computed(_)), "{name} declares its drag");
        let s = hpr_service::stream::summary(&sim).unwrap();
        assert_eq!(s.termination.to_string(), "ground_hit", "{name}");
        assert!(s.apogee_agl_m.unwrap() > 500.0, "{name}");
    }
}

/// hpr54-j on twice its motor's impulse passes Mach 1 (to Mach 1.7) on the computed drag and
/// lands. The drag and the fins' slope are continuous through Mach 0.9–1.5 (linear between grid
/// points 0.01 apart, the fins' quartic join C¹), so the adaptive step does not collapse: the
/// flight, twice as high and long, takes fewer than twice the evaluations of the subsonic one
/// (measured 1.46 times), where a step collapse at a join would cost thousands.
#[test]
fn analytic_flight_through_mach_one_lands() {
    let base = example("hpr54-j");
    let mut fast = base.clone();
    fast["motors"][0]["thrust"]["parametric"]["total_impulse_ns"] = json!(1400.0);
    fast["motors"][0]["propellant_mass_kg"] = json!(0.70);
    let slow = hpr_service::stream::summary(&build(&base)).unwrap();
    let s = hpr_service::stream::summary(&build(&fast)).unwrap();
    eprintln!("max Mach {:.3}, evaluations {} against {}", s.max_mach, s.evaluations, slow.evaluations);
    assert_eq!(s.termination.to_string(), "ground_hit");
    assert!(s.max_mach > 1.2, "max Mach {}", s.max_mach);
    assert!((s.evaluations as f64) < 2.0 * slow.evaluations as f64, "{} evaluations", s.evaluations);
}

/// A rocket pushed past Mach 5 stops with `SimError::Aero`, naming the time and the Mach number
/// (spec: Limits), at the first evaluation at or beyond Mach 5.
#[test]
fn regress_mach_five_stops_with_a_typed_error() {
    let mut v = example("hpr54-j");
    v["motors"][0]["thrust"]["parametric"]["total_impulse_ns"] = json!(40000.0);
    v["motors"][0]["thrust"]["parametric"]["burn_time_s"] = json!(3.0);
    v["motors"][0]["propellant_mass_kg"] = json!(1.0);
    let sim = build(&v);
    match sim.run(&mut hpr_engine::recorder::Discard) {
        Err(e @ SimError::Aero { mach, t_s }) => {
            assert!((5.0..5.1).contains(&mach), "Mach {mach}");
            assert!(t_s > 0.0 && t_s < 3.0, "t {t_s}");
            assert!(e.to_string().starts_with("flow at Mach 5.0"), "{e}");
        }
        other => panic!("expected the Mach 5 error, got {:?}", other.map(|o| o.termination)),
    }
    let _ = Termination::GroundHit;
}

fn warning_codes(stream: &str) -> Vec<String> {
    stream
        .lines()
        .filter_map(|l| serde_json::from_str::<Value>(l).ok())
        .filter(|v| v["type"] == "warning")
        .map(|v| v["code"].as_str().unwrap().to_string())
        .collect()
}

/// Each design warning comes as a `warning` line that does not stop the flight, with its
/// threshold: an unstable rocket (the fins moved to the middle), fins reaching past the aft
/// end, a slow rail exit (a long rocket on a weak motor) and a low thrust-to-weight.
#[test]
fn regress_design_warnings_are_stream_lines() {
    let fly = |v: &Value| {
        let sim = build(v);
        let mut out = Vec::new();
        let mut w = hpr_service::output::Format::Ndjson.flight_writer(hpr_service::output::FlightContext::of(&sim));
        hpr_service::stream::fly_to(&sim, None, 1000, &mut *w, &mut out).unwrap();
        String::from_utf8(out).unwrap()
    };
    let plain = fly(&example("hpr54-j"));
    assert!(warning_codes(&plain).is_empty(), "{:?}", warning_codes(&plain));

    let mut unstable = example("hpr54-j");
    unstable["rocket"]["components"][5]["station_m"] = json!(0.45);
    let s = fly(&unstable);
    assert!(warning_codes(&s).contains(&"static_margin_negative".to_string()), "{:?}", warning_codes(&s));
    assert!(s.lines().next().unwrap().contains("\"type\":\"warning\""), "warnings come first");
    assert!(s.lines().last().unwrap().starts_with("{\"type\":\"summary\""), "the flight goes on");

    let mut past = example("hpr54-j");
    past["rocket"]["components"][5]["station_m"] = json!(1.25);
    assert!(warning_codes(&fly(&past)).contains(&"fins_past_aft_end".to_string()));

    let mut weak = example("hpr54-j");
    weak["motors"][0]["thrust"]["parametric"]["total_impulse_ns"] = json!(120.0);
    weak["motors"][0]["thrust"]["parametric"]["burn_time_s"] = json!(3.0);
    let s = fly(&weak);
    let codes = warning_codes(&s);
    assert!(codes.contains(&"thrust_to_weight_low".to_string()), "{codes:?}");
    assert!(codes.contains(&"rail_exit_speed_low".to_string()), "{codes:?}");
    let exit = s.lines().position(|l| l.contains("\"event\":\"rail_exit\"")).unwrap();
    assert!(s.lines().nth(exit + 1).unwrap().contains("rail_exit_speed_low"), "after the rail exit");
}

/// `POST /aerodynamics` gives the bytes `hpr aero` prints for the same example and lists: a
/// stability line, then a coefficients line per Mach number and angle; a Mach number at 5 is
/// refused with its path.
#[tokio::test]
async fn regress_aerodynamics_route_equals_cli() {
    let state = AppState::new(Settings { worker_threads: 1, ..Settings::default() }).unwrap();
    let body = json!({"example": "hpr98-l", "mach": [0.1, 0.5, 1.2], "alpha_deg": [0.0, 4.0]}).to_string();
    let req = Request::post("/aerodynamics").header(header::CONTENT_TYPE, "application/json").body(Body::from(body));
    let r = app(state.clone()).oneshot(req.unwrap()).await.unwrap();
    assert_eq!(r.status(), StatusCode::OK);
    assert_eq!(r.headers()[header::CONTENT_TYPE], "application/x-ndjson");
    let http = to_bytes(r.into_body(), 1 << 20).await.unwrap().to_vec();
    let cli = std::process::Command::new(env!("CARGO_BIN_EXE_hpr"))
        .args(["aero", "--example", "hpr98-l", "--mach", "0.1,0.5,1.2", "--alpha-deg", "0,4"])
        .output()
        .unwrap();
    assert!(cli.status.success(), "{}", String::from_utf8_lossy(&cli.stderr));
    assert_eq!(http, cli.stdout);
    let lines: Vec<Value> =
        String::from_utf8(http).unwrap().lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    assert_eq!(lines[0]["type"], "stability");
    let coeffs: Vec<&Value> = lines.iter().filter(|l| l["type"] == "coefficients").collect();
    assert_eq!(coeffs.len(), 6);
    assert!(coeffs
        .iter()
        .all(|c| c["cd_total"].as_f64().unwrap() > 0.0 && c["cn_alpha_per_rad"].as_f64().unwrap() > 0.0));

    let bad = json!({"example": "hpr98-l", "mach": [0.3, 5.0]}).to_string();
    let req = Request::post("/aerodynamics").header(header::CONTENT_TYPE, "application/json").body(Body::from(bad));
    let r = app(state).oneshot(req.unwrap()).await.unwrap();
    assert_eq!(r.status(), StatusCode::UNPROCESSABLE_ENTITY);
    let v: Value = serde_json::from_slice(&to_bytes(r.into_body(), 1 << 20).await.unwrap()).unwrap();
    assert_eq!(v["error"]["path"], "mach[1]", "{v}");
}
