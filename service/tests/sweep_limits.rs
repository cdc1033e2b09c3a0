//! A site's limits: the aggregate's fractions outside the waiver, above the ceiling and inside
//! a keep-out area against a brute-force count over the run lines (with an independent test of
//! each: a distance for the circle, a box for the axis-aligned road); the Wilson interval against
//! its closed form; a sweep that lands all inside gives 0 with the interval [0, z²/(n + z²)]; the
//! 99 % circle against the sorted distances; and a single flight's verdict.

mod common;

use axum::body::{to_bytes, Body};
use axum::http::{header, Request, StatusCode};
use hpr_service::server::{app, AppState, Settings};
use serde_json::{json, Value};
use tower::ServiceExt;

const Z: f64 = 1.959_963_984_540_054;

fn sweep(body: Value) -> (Vec<Value>, Value) {
    common::sweep_lines(body, 32)
}

fn club(runs: u64) -> Value {
    let mut body: Value = serde_json::from_str(include_str!("../examples/sweeps/club.json")).unwrap();
    body["runs"] = json!(runs);
    body
}

/// Wilson's 95 % interval in closed form (Wilson 1927), to compare with the aggregate's.
fn wilson(k: f64, n: f64) -> [f64; 2] {
    let p = k / n;
    let c = p + Z * Z / (2.0 * n);
    let h = Z * (p * (1.0 - p) / n + Z * Z / (4.0 * n * n)).sqrt();
    let d = 1.0 + Z * Z / n;
    [((c - h) / d).max(0.0), ((c + h) / d).min(1.0)]
}

fn check_fraction(f: &Value, k: u64, n: u64, what: &str) {
    assert_eq!((f["count"].as_u64().unwrap(), f["of"].as_u64().unwrap()), (k, n), "{what}: {f}");
    let [lo, hi] = wilson(k as f64, n as f64);
    let w = &f["wilson_95"];
    // The same formula; the bounds may differ by a few ulps in the order of the operations.
    assert!(
        (w[0].as_f64().unwrap() - lo).abs() < 1e-15 && (w[1].as_f64().unwrap() - hi).abs() < 1e-15,
        "{what}: {w} vs [{lo}, {hi}]"
    );
}

/// The club example's verdicts against a brute-force count. The waiver is a 1,000 m circle at
/// the pad: a landing is outside when its distance from the pad is over 1,000 m. The ceiling
/// is 4,300 m above sea level, 2,900 m above the pad at 1,400 m. The road is the box
/// [−106.9654°, −106.9648°] × [32.97°, 33.01°].
#[test]
fn val_limit_fractions_against_brute_force_counts() {
    let (runs, agg) = sweep(club(400));
    let (mut outside, mut above, mut road, mut landed, mut apogees) = (0, 0, 0, 0, 0);
    let mut dist = Vec::new();
    for r in &runs {
        let s = &r["summary"];
        if let (Some(e), Some(n)) = (s["landing_east_m"].as_f64(), s["landing_north_m"].as_f64()) {
            landed += 1;
            dist.push(e.hypot(n));
            outside += u64::from(e.hypot(n) > 1000.0);
            let (lon, lat) =
                (s["landing_longitude_deg"].as_f64().unwrap(), s["landing_latitude_deg"].as_f64().unwrap());
            road += u64::from((-106.9654..=-106.9648).contains(&lon) && (32.97..=33.01).contains(&lat));
            assert_eq!(r["limits"]["inside_waiver"], json!(e.hypot(n) <= 1000.0));
        }
        if let Some(a) = s["apogee_agl_m"].as_f64() {
            apogees += 1;
            above += u64::from(a > 2900.0);
        }
    }
    let l = &agg["limits"];
    check_fraction(&l["outside_waiver"], outside, landed, "waiver");
    check_fraction(&l["above_ceiling"], above, apogees, "ceiling");
    check_fraction(&l["keep_out"][0]["inside"], road, landed, "road");
    assert_eq!(l["keep_out"][0]["name"], "county road");
    assert_eq!(l["ceiling_agl_m"], json!(2900.0));
    assert!(outside > 5 && above > 0, "a test that counts something: {outside} outside, {above} above");
    eprintln!("of {landed}: {outside} outside the waiver, {above} above the ceiling, {road} on the road");

    // The 99 % circle: at least 99 % of the distances are within it, and no landing's distance
    // below it would do (the ⌈0.99 n⌉-th smallest).
    dist.sort_by(f64::total_cmp);
    let k = (99 * dist.len()).div_ceil(100);
    // serde_json parses floats to within an ulp unless its float_roundtrip feature is on, so the
    // distances recomputed here from the parsed run lines may differ from the server's by that.
    let r99_server = agg["landing"]["pad_circle_99_m"].as_f64().unwrap();
    let r99 = dist[k - 1];
    assert!((r99_server - r99).abs() <= 4.0 * f64::EPSILON * r99, "{r99_server} vs {r99}");
    assert!(dist.iter().filter(|d| **d <= r99).count() * 100 >= 99 * dist.len());
    assert!(dist.iter().filter(|d| **d < r99).count() * 100 < 99 * dist.len());
}

/// Every landing inside a 100 km waiver: 0 outside, and the interval [0, z²/(n + z²)].
#[test]
fn analytic_all_inside_gives_zero_with_the_right_interval() {
    let mut body = club(50);
    body["limits"] = json!({"waiver": {"circle": {"radius_m": 100_000.0}}});
    let (_, agg) = sweep(body);
    let f = &agg["limits"]["outside_waiver"];
    assert_eq!(f["count"], 0);
    assert_eq!(f["fraction"], json!(0.0));
    assert_eq!(f["wilson_95"], json!([0.0, Z * Z / (50.0 + Z * Z)]));
}

/// A single flight says whether it stayed inside: the example inside a 5 km waiver, and not
/// inside a 10 m one; a keep-out polygon with longitude and latitude swapped is refused.
#[tokio::test]
async fn regress_single_flight_verdict() {
    let state = AppState::new(Settings { worker_threads: 1, ..Settings::default() }).unwrap();
    let call = |body: Value| {
        let state = state.clone();
        async move {
            let req = Request::post("/flights")
                .header(header::CONTENT_TYPE, "application/json")
                .body(Body::from(body.to_string()));
            let r = app(state).oneshot(req.unwrap()).await.unwrap();
            let status = r.status();
            (status, String::from_utf8(to_bytes(r.into_body(), 64 << 20).await.unwrap().to_vec()).unwrap())
        }
    };
    for (radius, inside) in [(5000.0, true), (10.0, false)] {
        let (status, text) = call(json!({"example": "hpr98-l", "output": {"rows_every_s": 0},
            "limits": {"waiver": {"circle": {"radius_m": radius}}, "ceiling": {"altitude_m": 10000.0, "datum": "agl"}}}))
        .await;
        assert_eq!(status, StatusCode::OK);
        let last: Value = serde_json::from_str(text.lines().last().unwrap()).unwrap();
        assert_eq!(last["type"], "summary");
        assert_eq!(last["limits"]["inside_waiver"], json!(inside));
        assert_eq!(last["limits"]["above_ceiling"], json!(false));
        assert_eq!(last["limits"]["stayed_inside"], json!(inside));
    }
    let swapped =
        json!({"type": "Polygon", "coordinates": [[[32.9, -106.9], [33.0, -106.9], [33.0, -107.0], [32.9, -106.9]]]});
    let (status, text) = call(json!({"example": "hpr98-l", "limits": {"keep_out": [swapped]}})).await;
    assert_eq!(status, StatusCode::UNPROCESSABLE_ENTITY, "{text}");
    assert!(text.contains("limits.keep_out[0]"), "{text}");
}
