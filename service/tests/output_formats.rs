//! Every output format, through HTTP and the CLI: the registered content types, the same bytes
//! for any thread count and batch size (decision 0013, now for every format), the same bytes as
//! the CLI, and the numbers each format carries checked against the engine: each run's landing
//! latitude and longitude through the engine's Earth, the summary's descent rates against the
//! terminal velocity, the plots' points against the rows.

use axum::body::{to_bytes, Body};
use axum::http::{header, Request, StatusCode};
use hpr_engine::atmosphere::Atmosphere;
use hpr_engine::earth::Geodetic;
use hpr_engine::frames::Vec3;
use hpr_service::server::{app, AppState, Settings};
use serde_json::{json, Value};
use tower::ServiceExt;

const FORMATS: [&str; 5] = ["ndjson", "csv", "geojson", "kml", "svg"];

async fn post(threads: usize, batch: u64, path: &str, body: &Value) -> (StatusCode, String, Vec<u8>) {
    let state = AppState::new(Settings { worker_threads: threads, sweep_batch: batch, ..Settings::default() }).unwrap();
    let req = Request::post(path).header(header::CONTENT_TYPE, "application/json").body(Body::from(body.to_string()));
    let r = app(state).oneshot(req.unwrap()).await.unwrap();
    let ct = r.headers()[header::CONTENT_TYPE].to_str().unwrap().to_string();
    (r.status(), ct, to_bytes(r.into_body(), 256 << 20).await.unwrap().to_vec())
}

fn hpr(args: &[&str]) -> Vec<u8> {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_hpr")).args(args).output().unwrap();
    assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    out.stdout
}

/// A sweep of the bigger example with draws that move its landing, and some runs that fail
/// (an inclination above 90°), so that every format also writes failed runs.
fn sweep_body(format: &str) -> Value {
    json!({
        "example": "hpr98-l", "runs": 24, "seed": 7,
        "overrides": {"/settings/tolerance": 1e-5},
        "dispersion": {
            "/motors/0/thrust/parametric/total_impulse_ns": {"normal": {"std": 0.02}, "scale": "relative"},
            "launch.inclination_deg": {"uniform": {"low": -3, "high": 6}},
            "wind.east_m_s": {"normal": {"std": 2}},
            "wind.north_m_s": {"normal": {"std": 2}}
        },
        "output": {"progress_every": 5, "format": format}
    })
}

fn content_type(format: &str) -> &'static str {
    match format {
        "ndjson" => "application/x-ndjson",
        "csv" => "text/csv; charset=utf-8; header=present",
        "geojson" => "application/geo+json",
        "kml" => "application/vnd.google-earth.kml+xml",
        _ => "image/svg+xml",
    }
}

/// For every format: 1, 2 and 16 threads with batches of 64, 7 and 1 give the same bytes, the
/// registered content type, and the bytes of `hpr sweep --format`; a flight's bytes over HTTP
/// are `hpr fly --format`'s.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn regress_every_format_same_bytes_for_any_threads_batches_and_the_cli() {
    let dir = std::env::temp_dir().join(format!("hpr-formats-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for format in FORMATS {
        let body = sweep_body(format);
        let (status, ct, one) = post(1, 64, "/sweeps", &body).await;
        assert_eq!(status, StatusCode::OK, "{format}");
        assert_eq!(ct, content_type(format));
        assert!(one.len() > 1000, "{format}: {} bytes", one.len());
        for (threads, batch) in [(2, 7), (16, 1)] {
            let (_, _, other) = post(threads, batch, "/sweeps", &body).await;
            assert!(one == other, "{format}: {threads} threads, batches of {batch}: the bytes differ");
        }
        let file = dir.join(format!("sweep-{format}.json"));
        std::fs::write(&file, body.to_string()).unwrap();
        let cli = hpr(&["sweep", "--threads", "2", "--batch", "5", file.to_str().unwrap()]);
        assert!(cli == one, "{format}: hpr sweep differs from POST /sweeps");

        let flight = json!({"example": "hpr54-j", "output": {"rows_every_s": 0.5, "format": format}});
        let (status, ct, http) = post(2, 64, "/flights", &flight).await;
        assert_eq!((status, ct.as_str()), (StatusCode::OK, content_type(format)));
        let cli = hpr(&["fly", "--example", "hpr54-j", "--rows-every", "0.5", "--format", format]);
        assert!(http == cli, "{format}: POST /flights differs from hpr fly");
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// Each run's landing latitude and longitude, taken back into the launch frame through the
/// engine's Earth at the pad's height, is the run's landing east and north to well under a
/// millimetre. The engine reports the geodetic position of the same point whose east and north
/// it reports (two Bowring iterations, exact to rounding), and the ground contact is located in
/// height to far below a micrometre, so the only difference left is rounding in the round trip
/// (4e-9 m, `earth::tests`): 1e-6 m bounds it with room. The GeoJSON output carries the same
/// numbers, longitude first, and the apogee's height above the ellipsoid.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn val_landing_lat_lon_through_the_engine_earth() {
    let (_, _, nd) = post(2, 64, "/sweeps", &sweep_body("ndjson")).await;
    let earth = hpr_service::examples::flight("hpr98-l").unwrap().build().unwrap().env.earth;
    let site = earth.site();
    let mut worst: f64 = 0.0;
    let mut landed = Vec::new();
    for line in String::from_utf8(nd).unwrap().lines() {
        let v: Value = serde_json::from_str(line).unwrap();
        if v["type"] != "run" || v["summary"].is_null() {
            continue;
        }
        let s = &v["summary"];
        let (lat, lon) = (s["landing_latitude_deg"].as_f64().unwrap(), s["landing_longitude_deg"].as_f64().unwrap());
        let p = earth.to_launch(&Geodetic { lat_rad: lat.to_radians(), lon_rad: lon.to_radians(), h_m: site.h_m });
        let (e, n) = (s["landing_east_m"].as_f64().unwrap(), s["landing_north_m"].as_f64().unwrap());
        worst = worst.max((p.x() - e).hypot(p.y() - n));
        landed.push((v["index"].as_u64().unwrap(), lon, lat, s["apogee_agl_m"].as_f64().unwrap()));
    }
    assert!(landed.len() >= 15, "{} runs landed", landed.len());
    assert!(worst < 1e-6, "worst landing lat/lon against east/north: {worst:e} m");
    eprintln!("landing lat/lon vs east/north: worst {worst:e} m over {} runs", landed.len());

    let (_, _, gj) = post(2, 64, "/sweeps", &sweep_body("geojson")).await;
    let doc: Value = serde_json::from_slice(&gj).unwrap();
    let features = doc["features"].as_array().unwrap();
    for (i, lon, lat, apogee) in &landed {
        let find = |kind: &str| {
            features
                .iter()
                .find(|f| f["properties"]["kind"] == kind && f["properties"]["run"] == json!(i))
                .unwrap_or_else(|| panic!("run {i} has no {kind}"))
        };
        let c = &find("landing")["geometry"]["coordinates"];
        assert_eq!((c[0].as_f64().unwrap(), c[1].as_f64().unwrap()), (*lon, *lat), "run {i}: longitude first");
        let a = &find("apogee")["geometry"]["coordinates"];
        assert!((a[2].as_f64().unwrap() - (apogee + site.h_m)).abs() < 1e-9, "run {i}: apogee height");
    }
    assert_eq!(features[0]["properties"]["kind"], "pad");
    assert_eq!(doc["aggregate"]["landing"]["count"], json!(landed.len()));
}

/// The SVG pictures hold every point: a flight's three series each have a vertex per row and
/// event, and a sweep's scatter a dot per landing.
#[test]
fn regress_svg_has_every_point() {
    let nd = String::from_utf8(hpr(&["fly", "--example", "hpr54-j", "--rows-every", "0.5"])).unwrap();
    let samples =
        nd.lines().filter(|l| l.starts_with(r#"{"type":"row""#) || l.starts_with(r#"{"type":"event""#)).count();
    let svg =
        String::from_utf8(hpr(&["fly", "--example", "hpr54-j", "--rows-every", "0.5", "--format", "svg"])).unwrap();
    let series: Vec<usize> = svg
        .split("<polyline")
        .skip(1)
        .map(|p| p.split("points=\"").nth(1).unwrap().split('"').next().unwrap().split_whitespace().count())
        .collect();
    assert_eq!(series, vec![samples; 3]);
    assert!(svg.starts_with("<?xml") && svg.trim_end().ends_with("</svg>"));

    let dir = std::env::temp_dir().join(format!("hpr-svg-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("sweep.json");
    std::fs::write(&file, sweep_body("ndjson").to_string()).unwrap();
    let nd = String::from_utf8(hpr(&["sweep", file.to_str().unwrap()])).unwrap();
    let agg: Value = serde_json::from_str(nd.lines().last().unwrap()).unwrap();
    let svg = String::from_utf8(hpr(&["sweep", "--format", "svg", file.to_str().unwrap()])).unwrap();
    std::fs::remove_dir_all(&dir).ok();
    let dots = svg.matches("<circle cx=").count() - 1; // one more in the legend
    assert_eq!(dots as u64, agg["landing"]["count"].as_u64().unwrap());
    assert_eq!(svg.matches(r#"class="ellipse""#).count(), 3);
}

/// The summary's descent numbers. Under the drogue, after 140 s of descent, the rocket falls at
/// its terminal velocity sqrt(2 m g / (ρ C_D S)) when the main opens (the drag of a point mass
/// falling through still air relative to the wind; any descent text, e.g. Knacke 1992,
/// "Parachute Recovery Systems Design Manual", eq. 5-2): within 0.5 %, the lag of the speed
/// behind a terminal velocity that changes 0.1 % a second as the air thickens, over a time
/// constant v/2g of 1 s. The vertical impact speed is the main's stage's end, and −v_up of the
/// ground contact's sample within the tilt of the local vertical there (1.2e-4 rad at 800 m
/// from the pad, against a horizontal speed of a few m/s: 1e-3 m/s).
#[test]
fn analytic_descent_rates_and_the_vertical_impact() {
    let nd = String::from_utf8(hpr(&["fly", "--example", "hpr98-l", "--rows-every", "0"])).unwrap();
    let lines: Vec<Value> = nd.lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    let s = lines.last().unwrap();
    let rates: Vec<f64> = s["descent_rate_m_s"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
    assert_eq!(rates.len(), 2);
    let event = |name: &str, k: Option<u64>| {
        lines
            .iter()
            .find(|l| l["event"] == name && k.is_none_or(|k| l["detail"]["parachute"] == json!(k)))
            .unwrap()
            .clone()
    };
    let main_open = event("parachute_open", Some(1));
    let h_asl = 1400.0 + main_open["height_agl_m"].as_f64().unwrap();
    let rho = Atmosphere::Isa1976.air(h_asl).unwrap().density_kg_m3;
    let flight = hpr_service::examples::flight("hpr98-l").unwrap();
    let sim = flight.build().unwrap();
    let p = Vec3::new(
        main_open["east_m"].as_f64().unwrap(),
        main_open["north_m"].as_f64().unwrap(),
        main_open["up_m"].as_f64().unwrap(),
    );
    let g = sim.env.earth.gravity(&p).norm();
    let m = main_open["mass_kg"].as_f64().unwrap();
    let terminal = (2.0 * m * g / (rho * flight.parachutes[0].cd_s_m2)).sqrt();
    assert!((rates[0] / terminal - 1.0).abs() < 5e-3, "drogue {} m/s against terminal {terminal} m/s", rates[0]);
    let vertical = s["impact_vertical_speed_m_s"].as_f64().unwrap();
    assert_eq!(rates[1], vertical);
    let hit = event("ground_hit", None);
    assert!((vertical + hit["v_up_m_s"].as_f64().unwrap()).abs() < 1e-3, "{vertical} against {}", hit["v_up_m_s"]);
    assert!(vertical < s["impact_speed_m_s"].as_f64().unwrap());
}

/// Imperial units are for people: the CLI's summary in feet and ft/s (1 ft = 0.3048 m), the SVG
/// labelled in feet; a data format asked for imperial is refused, naming the field.
#[tokio::test]
async fn regress_units_for_people_and_si_on_the_wire() {
    let si: Value = serde_json::from_slice(&hpr(&["fly", "--example", "hpr54-j", "--format", "summary"])).unwrap();
    let ft: Value =
        serde_json::from_slice(&hpr(&["fly", "--example", "hpr54-j", "--format", "summary", "--units", "imperial"]))
            .unwrap();
    let (m, f) = (si["apogee_agl_m"].as_f64().unwrap(), ft["apogee_agl_ft"].as_f64().unwrap());
    assert!((f * 0.3048 - m).abs() < 1e-9 * m, "{f} ft against {m} m");
    assert!(
        ft["impact_speed_ft_s"].is_number() && ft["max_accel_ft_s2"].is_number() && ft["apogee_time_s"].is_number()
    );
    let svg =
        String::from_utf8(hpr(&["fly", "--example", "hpr54-j", "--format", "svg", "--units", "imperial"])).unwrap();
    assert!(svg.contains("height above the pad, ft") && svg.contains("speed, ft/s"));
    let (status, _, body) =
        post(1, 64, "/flights", &json!({"example": "hpr54-j", "output": {"format": "csv", "units": "imperial"}})).await;
    assert_eq!(status, StatusCode::UNPROCESSABLE_ENTITY);
    let v: Value = serde_json::from_slice(&body).unwrap();
    assert_eq!(v["error"]["path"], "output.units");
}
