//! Flights on computed aerodynamics from the wire: the examples fly on it by default; a flight
//! through Mach 1 lands with no collapse of the step at the transonic joins; Mach 5 stops the
//! flight with a typed error naming the time and the Mach number; the design warnings come as
//! `warning` lines; `hpr aero` and `POST /aerodynamics` give the same table.

use hpr_engine::aero::Drag;
use hpr_engine::sim::SimError;
use hpr_service::examples;
use hpr_service::server::{serve, AppState, Settings};
use hpr_service::wire::Flight;
use serde_json::{json, Value};
use std::time::Duration;
use tokio::io::{AsyncReadExt, AsyncWriteExt};
use tokio::net::TcpStream;
use tokio::time::timeout;

fn example(name: &str) -> Value {
    serde_json::from_str(examples::text(name).unwrap()).unwrap()
}

fn build(v: &Value) -> hpr_engine::sim::Simulation {
    serde_json::from_value::<Flight>(v.clone()).unwrap().build().unwrap()
}

/// Both examples describe their rockets by their components alone, and fly to the ground on
/// the computed drag and normal force. Each lands within 1.5 % of the apogee it reaches on its
/// own drag tabulated (`hpr aero`'s C_D at ISA sea level every 0.01 in Mach, declared as
/// `power_off_drag`): the flight's drag differs from that table only by the skin friction's
/// Reynolds number at height (the air a quarter thinner at 2.7 km raises C_f about 2 %, on the
/// two thirds of the drag that is friction: lower) and by the burning nozzle's exit taken off
/// the base during the burn (higher); measured +0.45 % (hpr98-l) and +0.43 % (hpr54-j). A drag
/// path that lost a term or applied one twice would be off by several percent.
#[test]
fn regress_examples_fly_on_computed_aerodynamics() {
    for name in examples::names() {
        let v = example(name);
        let sim = build(&v);
        assert!(matches!(sim.vehicle.aero.drag, Drag::Computed(_)), "{name} declares its drag");
        let s = hpr_service::stream::summary(&sim).unwrap();
        assert_eq!(s.termination.to_string(), "ground_hit", "{name}");
        let air = hpr_engine::aero::report::ReportAir::default();
        let table: Vec<[f64; 2]> = (0..=300)
            .map(|i| {
                let m = f64::from(i) / 100.0;
                [m, sim.vehicle.aero.coefficients(m, 0.0, 1.0, &air).cd_total]
            })
            .collect();
        let mut declared = v.clone();
        declared["rocket"]["aerodynamics"] = json!({"power_off_drag": table});
        let d = hpr_service::stream::summary(&build(&declared)).unwrap();
        let (a, b) = (s.apogee_agl_m.unwrap(), d.apogee_agl_m.unwrap());
        eprintln!("{name}: apogee {a:.1} m computed, {b:.1} m on its own table ({:+.3} %)", 100.0 * (a / b - 1.0));
        assert!((a / b - 1.0).abs() < 0.015, "{name}: {a} m against {b} m");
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

    // The fins' root chord (0.15 m, the furthest aft point of this planform) from 1.25 m ends
    // at 1.40 m, 0.08 m past the tube's end at 1.32 m.
    let mut past = example("hpr54-j");
    past["rocket"]["components"][5]["station_m"] = json!(1.25);
    let w = warning(&fly(&past), "fins_past_aft_end");
    assert!((w["value"].as_f64().unwrap() - 0.08).abs() < 1e-12 && w["threshold"] == json!(0.0), "{w}");

    let mut weak = example("hpr54-j");
    weak["motors"][0]["thrust"]["parametric"]["total_impulse_ns"] = json!(120.0);
    weak["motors"][0]["thrust"]["parametric"]["burn_time_s"] = json!(3.0);
    let s = fly(&weak);
    let codes = warning_codes(&s);
    assert!(codes.contains(&"thrust_to_weight_low".to_string()), "{codes:?}");
    assert!(codes.contains(&"rail_exit_speed_low".to_string()), "{codes:?}");
    let exit = s.lines().position(|l| l.contains("\"event\":\"rail_exit\"")).unwrap();
    assert!(s.lines().nth(exit + 1).unwrap().contains("rail_exit_speed_low"), "after the rail exit");
    // Each value is the quantity its threshold is held to: the summary's rail-exit speed (the
    // centre of dry mass's, bit for bit), and 40 N of average thrust (120 N·s over 3 s) over the
    // liftoff weight at standard gravity.
    let summary: Value = serde_json::from_str(s.lines().last().unwrap()).unwrap();
    let w = warning(&s, "rail_exit_speed_low");
    assert_eq!(w["value"], summary["rail_exit_speed_m_s"]);
    assert_eq!(w["threshold"], json!(15.0));
    let w = warning(&s, "thrust_to_weight_low");
    let tw = 40.0 / (summary["liftoff_mass_kg"].as_f64().unwrap() * 9.806_65);
    assert!((w["value"].as_f64().unwrap() / tw - 1.0).abs() < 1e-12 && w["threshold"] == json!(5.0), "{w}");
}

fn warning(stream: &str, code: &str) -> Value {
    stream
        .lines()
        .filter_map(|l| serde_json::from_str::<Value>(l).ok())
        .find(|v| v["type"] == "warning" && v["code"] == code)
        .unwrap_or_else(|| panic!("no {code} warning"))
}

async fn start() -> std::net::SocketAddr {
    let listener = tokio::net::TcpListener::bind("127.0.0.1:0").await.unwrap();
    let addr = listener.local_addr().unwrap();
    let state = AppState::new(Settings { worker_threads: 1, ..Settings::default() }).unwrap();
    tokio::spawn(serve(listener, state, std::future::pending()));
    addr
}

/// One POST over a real socket as HTTP/1.0 (the body ends when the server closes), within a
/// minute: the status, the content type and the body.
async fn post(addr: std::net::SocketAddr, path: &str, body: &Value) -> (u16, String, String) {
    let body = body.to_string();
    let mut s = TcpStream::connect(addr).await.unwrap();
    let req = format!(
        "POST {path} HTTP/1.0\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\nContent-Length: {}\r\n\r\n{body}",
        body.len()
    );
    s.write_all(req.as_bytes()).await.unwrap();
    let mut raw = Vec::new();
    timeout(Duration::from_secs(60), s.read_to_end(&mut raw)).await.expect("an answer within a minute").unwrap();
    let raw = String::from_utf8(raw).unwrap();
    let (head, body) = raw.split_once("\r\n\r\n").unwrap();
    let code = head.split_whitespace().nth(1).unwrap().parse().unwrap();
    let ct = head
        .lines()
        .find_map(|l| l.to_ascii_lowercase().strip_prefix("content-type: ").map(str::to_string))
        .unwrap_or_default();
    (code, ct, body.to_string())
}

fn lines(body: &str) -> Vec<Value> {
    body.lines().map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("{e}: {l}"))).collect()
}

/// `POST /aerodynamics` on a real socket gives the bytes `hpr aero` prints for the same
/// example and lists: a stability line, then a coefficients line per Mach number and angle
/// (Mach outer). The numbers hold together: the stability line's Mach 0.1 margin is the
/// coefficients line's (x_cp − x_cg)/d at Mach 0.1 and α = 0 (the same two stations, so 1e-12);
/// at 4° the normal force exceeds C_Nα α by the body lift; C_D grows through Mach 1 (the wave
/// drag) and its parts sum to it. A Mach
/// number at 5 is refused with its path, before any table.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn regress_aerodynamics_route_equals_cli() {
    let addr = start().await;
    let body = json!({"example": "hpr98-l", "mach": [0.1, 0.5, 1.2], "alpha_deg": [0.0, 4.0]});
    let (code, ct, http) = post(addr, "/aerodynamics", &body).await;
    assert_eq!(code, 200, "{http}");
    assert_eq!(ct, "application/x-ndjson");
    let cli = std::process::Command::new(env!("CARGO_BIN_EXE_hpr"))
        .args(["aero", "--example", "hpr98-l", "--mach", "0.1,0.5,1.2", "--alpha-deg", "0,4"])
        .output()
        .unwrap();
    assert!(cli.status.success(), "{}", String::from_utf8_lossy(&cli.stderr));
    assert_eq!(http.as_bytes(), cli.stdout);
    let lines = lines(&http);
    assert_eq!(lines[0]["type"], "stability");
    let st = &lines[0];
    let coeffs: Vec<&Value> = lines.iter().filter(|l| l["type"] == "coefficients").collect();
    assert_eq!(coeffs.len(), 6);
    let f = |v: &Value, k: &str| v[k].as_f64().unwrap_or_else(|| panic!("no {k} in {v}"));
    assert_eq!((f(coeffs[1], "mach"), f(coeffs[1], "alpha_deg")), (0.1, 4.0), "Mach outer, angle inner");
    let at = st["mach"].as_array().unwrap().iter().position(|m| m == &json!(0.1)).unwrap();
    let d = 2.0 * 0.049;
    let margin = (f(coeffs[0], "cp_station_m") - f(coeffs[0], "cg_station_m")) / d;
    let reported = st["static_margin_liftoff_cal"][at].as_f64().unwrap();
    assert!((margin - reported).abs() < 1e-12, "{margin} vs {reported}");
    assert_eq!(f(coeffs[0], "cg_station_m"), f(st, "cg_liftoff_station_m"));
    // Past the linear C_Nα α, the body lift K (A_plan/A_ref) sin²α with Galejs's K = 1.1: more
    // than the 1.70 m tube's planform alone gives and less than a cylinder the rocket's whole
    // 2.28 m would (the nose and the boattail have less planform than their cylinders).
    let (slope, cn4) = (f(coeffs[0], "cn_alpha_per_rad"), f(coeffs[1], "cn"));
    let a = 4f64.to_radians();
    let body = |len: f64| 1.1 * (len * d) / (std::f64::consts::PI * d * d / 4.0) * a.sin().powi(2);
    let excess = cn4 - slope * a;
    assert!(excess > body(1.70) && excess < body(2.28), "C_N(4°) {cn4} = C_Nα α + {excess}, C_Nα {slope}");
    // Through Mach 1 the pressure drag rises (the nose's and fins' wave drag: measured 1.8
    // times) and the skin friction falls (a higher Reynolds number, and compressibility).
    let (sub, sup) = (coeffs[0], coeffs[4]);
    assert!(f(sup, "cd_pressure") > 1.5 * f(sub, "cd_pressure"), "pressure drag {sub} {sup}");
    assert!(f(sup, "cd_friction") < f(sub, "cd_friction"), "friction {sub} {sup}");
    for c in &coeffs {
        // The split is the total's, to rounding; the axial force grows with the angle.
        let parts = f(c, "cd_friction") + f(c, "cd_pressure") + f(c, "cd_base");
        assert!((parts - f(c, "cd_total")).abs() < 1e-12, "the parts are not the total: {c}");
        assert!(f(c, "ca") >= f(c, "cd_total") - 1e-12, "{c}");
    }

    let (code, _, e) = post(addr, "/aerodynamics", &json!({"example": "hpr98-l", "mach": [0.3, 5.0]})).await;
    assert_eq!(code, 422, "{e}");
    let v: Value = serde_json::from_str(&e).unwrap();
    assert_eq!(v["error"]["path"], "mach[1]", "{v}");
}

/// On a real socket, `POST /flights` streams the design's warnings first (each with its value
/// and threshold), flies on and ends with the summary; `POST /aerodynamics` lists the same
/// warnings; and a flight past Mach 5 ends its stream with an error line naming the time and
/// the Mach number.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn regress_socket_warnings_and_mach_five() {
    let addr = start().await;
    let mut unstable = example("hpr54-j");
    unstable["rocket"]["components"][5]["station_m"] = json!(0.45);
    let (code, _, body) = post(addr, "/flights", &json!({"flight": unstable, "output": {"rows_every_s": 0}})).await;
    assert_eq!(code, 200, "{body}");
    let l = lines(&body);
    assert_eq!(l[0]["type"], "warning", "{}", l[0]);
    assert_eq!(l[0]["code"], "static_margin_negative");
    assert!(l[0]["value"].as_f64().unwrap() < 0.0 && l[0]["threshold"] == json!(0.0), "{}", l[0]);
    assert_eq!(l.last().unwrap()["type"], "summary", "the flight goes on");
    let (_, _, table) = post(addr, "/aerodynamics", &json!({"flight": unstable, "mach": [0.3]})).await;
    let t = lines(&table);
    assert_eq!(t[1], l[0], "the table's warning is the flight's");
    let at = t[0]["mach"].as_array().unwrap().iter().position(|m| m == &json!(0.3)).unwrap();
    assert_eq!(t[0]["static_margin_liftoff_cal"][at], l[0]["value"], "the warning's value is the margin at Mach 0.3");

    let mut fast = example("hpr54-j");
    fast["motors"][0]["thrust"]["parametric"]["total_impulse_ns"] = json!(40000.0);
    fast["motors"][0]["thrust"]["parametric"]["burn_time_s"] = json!(3.0);
    fast["motors"][0]["propellant_mass_kg"] = json!(1.0);
    let (code, _, body) = post(addr, "/flights", &json!({"flight": fast, "output": {"rows_every_s": 0}})).await;
    assert_eq!(code, 200, "{body}");
    let last = lines(&body).pop().unwrap();
    assert_eq!(last["type"], "error", "{last}");
    let msg = last["message"].as_str().unwrap();
    // "flight failed: flow at Mach 5.02 is outside the aerodynamic models (t = 0.401 s)": the
    // Mach number of the first evaluation at or past 5 (the step before it was below), while
    // the motor burns.
    let after = |key: &str| -> f64 {
        let rest = &msg[msg.find(key).unwrap_or_else(|| panic!("no {key:?} in {msg}")) + key.len()..];
        rest.split(|c: char| !(c.is_ascii_digit() || c == '.')).next().unwrap().parse().unwrap()
    };
    assert!(msg.starts_with("flight failed: flow at Mach "), "{msg}");
    assert!((5.0..5.1).contains(&after("Mach ")), "{msg}");
    assert!(after("t = ") > 0.0 && after("t = ") < 3.0, "{msg}");
}

/// The CLI puts the design's warnings on stderr and still flies (exit 0, the summary on
/// stdout); `hpr aero` on the same file warns the same way.
#[test]
fn regress_cli_warns_on_stderr() {
    let mut unstable = example("hpr54-j");
    unstable["rocket"]["components"][5]["station_m"] = json!(0.45);
    let path = std::env::temp_dir().join(format!("hpr-aero-warn-{}.json", std::process::id()));
    std::fs::write(&path, unstable.to_string()).unwrap();
    for args in [&["fly", "--format", "summary"][..], &["aero", "--mach", "0.3"][..]] {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_hpr")).args(args).arg(&path).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success(), "{args:?}: {err}");
        assert!(err.lines().any(|l| l.starts_with("hpr: warning: unstable")), "{args:?}: {err}");
        assert!(!out.stdout.is_empty(), "{args:?}");
    }
    std::fs::remove_file(&path).ok();
}
