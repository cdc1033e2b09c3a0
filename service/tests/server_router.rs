//! Every route and every error of the router, called in process with `oneshot` (no socket).

use axum::body::{to_bytes, Body};
use axum::http::{header, Request, StatusCode};
use axum::response::Response;
use hpr_service::server::{app, AppState, Settings};
use serde_json::{json, Value};
use tower::ServiceExt;

fn state(settings: Settings) -> AppState {
    AppState::new(settings).expect("a pool")
}

fn small() -> Settings {
    Settings { worker_threads: 2, ..Settings::default() }
}

async fn call(state: &AppState, req: Request<Body>) -> Response {
    app(state.clone()).oneshot(req).await.expect("the router is infallible")
}

fn post(path: &str, body: impl Into<Body>) -> Request<Body> {
    Request::post(path).header(header::CONTENT_TYPE, "application/json").body(body.into()).unwrap()
}

fn get(path: &str) -> Request<Body> {
    Request::get(path).body(Body::empty()).unwrap()
}

async fn text(r: Response) -> String {
    String::from_utf8(to_bytes(r.into_body(), 64 << 20).await.unwrap().to_vec()).unwrap()
}

async fn error_of(r: Response, status: StatusCode) -> Value {
    assert_eq!(r.status(), status);
    assert_eq!(r.headers()[header::CONTENT_TYPE], "application/json");
    let v: Value = serde_json::from_str(&text(r).await).unwrap();
    assert!(v["error"]["code"].is_string() && v["error"]["reason"].is_string(), "envelope: {v}");
    v
}

/// The stream of `POST /flights` is byte for byte what `hpr fly` prints for the same example
/// and row interval (both write through `stream`; this checks that nothing is lost on the way).
#[tokio::test]
async fn regress_flight_stream_equals_cli_bytes() {
    let s = state(small());
    for (example, rows) in [("hpr54-j", "0.5"), ("hpr54-j", "0")] {
        let body = json!({"example": example, "output": {"rows_every_s": rows.parse::<f64>().unwrap()}}).to_string();
        let r = call(&s, post("/flights", body)).await;
        assert_eq!(r.status(), StatusCode::OK);
        assert_eq!(r.headers()[header::CONTENT_TYPE], "application/x-ndjson");
        assert!(r.headers().contains_key("x-request-id"));
        let http = text(r).await;
        let cli = std::process::Command::new(env!("CARGO_BIN_EXE_hpr"))
            .args(["fly", "--example", example, "--rows-every", rows])
            .output()
            .unwrap();
        assert!(cli.status.success());
        assert_eq!(http.as_bytes(), &cli.stdout[..], "example {example}, rows every {rows} s");
        assert!(http.lines().last().unwrap().starts_with(r#"{"type":"summary""#));
    }
}

/// The default row interval is the CLI's, 0.1 s; `fields` keeps only the listed row fields.
#[tokio::test]
async fn regress_flight_defaults_and_fields() {
    let s = state(small());
    let r = call(
        &s,
        post(
            "/flights",
            json!({"example": "hpr54-j", "output": {"rows_every_s": 1.0, "fields": ["t_s", "up_m"]}}).to_string(),
        ),
    )
    .await;
    let body = text(r).await;
    let row = body.lines().find(|l| l.starts_with(r#"{"type":"row""#)).unwrap();
    let keys: Vec<String> =
        serde_json::from_str::<serde_json::Map<String, Value>>(row).unwrap().keys().cloned().collect();
    assert_eq!(keys.len(), 3, "{row}");
    let r = call(
        &s,
        post("/flights", json!({"example": "hpr54-j", "overrides": {"/settings/time_cap_s": 1.0}}).to_string()),
    )
    .await;
    let body = text(r).await;
    let rows: Vec<f64> = body
        .lines()
        .filter(|l| l.starts_with(r#"{"type":"row""#))
        .map(|l| serde_json::from_str::<Value>(l).unwrap()["t_s"].as_f64().unwrap())
        .collect();
    // 0 to 1 s every 0.1 s: 11 rows, 0.1 apart to rounding.
    assert_eq!(rows.len(), 11, "{rows:?}");
    assert!((rows[1] - 0.1).abs() < 1e-12);
    assert!(body.contains(r#""termination":"time_cap""#));
}

/// Malformed JSON is a 400; a value of the wrong type, a bad value, an unknown field, an
/// unknown example and a bad override are 422s naming the field path.
#[tokio::test]
async fn regress_flight_errors_name_the_path() {
    let s = state(small());
    let v = error_of(call(&s, post("/flights", "{\"example\": ")).await, StatusCode::BAD_REQUEST).await;
    assert_eq!(v["error"]["code"], "malformed_json");
    let cases = [
        (json!({"example": "hpr54-j", "overrides": {"/launch/inclination_deg": 100}}), "flight.launch.inclination_deg"),
        (json!({"example": "hpr54-j", "output": {"rows_every_s": -1}}), "output.rows_every_s"),
        (json!({"example": "hpr54-j", "output": {"rows_every_s": "often"}}), "output.rows_every_s"),
        (json!({"example": "hpr54-j", "output": {"fields": ["t_s", "colour"]}}), "output.fields[1]"),
        (json!({"example": "nope"}), "example"),
        (json!({"example": "hpr54-j", "overrides": {"/rocket/nothing/here": 1}}), "overrides./rocket/nothing/here"),
        (json!({"example": "hpr54-j", "colour": 1}), "colour"),
        (json!({}), "flight"),
    ];
    for (body, path) in cases {
        let v = error_of(call(&s, post("/flights", body.to_string())).await, StatusCode::UNPROCESSABLE_ENTITY).await;
        assert_eq!(v["error"]["code"], "invalid_value", "{body}");
        assert_eq!(v["error"]["path"].as_str().unwrap_or(""), path, "{body}: {v}");
    }
    // A whole flight with a wrong value deep inside.
    let mut flight: Value = serde_json::from_str(hpr_service::examples::text("hpr54-j").unwrap()).unwrap();
    flight["rocket"]["components"][5]["span_m"] = json!(-0.07);
    let v = error_of(
        call(&s, post("/flights", json!({"flight": flight}).to_string())).await,
        StatusCode::UNPROCESSABLE_ENTITY,
    )
    .await;
    assert!(v["error"]["path"].as_str().unwrap().starts_with("flight.rocket.components[5]"), "{v}");
}

/// A body over the limit is a 413 in the envelope.
#[tokio::test]
async fn regress_body_limit_is_413() {
    let s = state(Settings { max_body_bytes: 100, ..small() });
    let big = json!({"example": "hpr54-j", "overrides": {"/environment/latitude_deg": 39.0, "/launch/heading_deg": 10.0, "/launch/rail_length_m": 2.0}}).to_string();
    assert!(big.len() > 100);
    let v = error_of(call(&s, post("/flights", big)).await, StatusCode::PAYLOAD_TOO_LARGE).await;
    assert_eq!(v["error"]["code"], "payload_too_large");
}

/// With every slot taken the answer is 503 with Retry-After, not a queue; the rejection is
/// counted in the metrics by reason.
#[tokio::test]
async fn regress_busy_is_503_with_retry_after() {
    let s = state(Settings { max_flights: 0, max_sweeps: 0, retry_after_s: 3, ..small() });
    for (path, body) in
        [("/flights", json!({"example": "hpr54-j"})), ("/sweeps", json!({"example": "hpr54-j", "runs": 2, "seed": 1}))]
    {
        let r = call(&s, post(path, body.to_string())).await;
        assert_eq!(r.headers()[header::RETRY_AFTER], "3");
        let v = error_of(r, StatusCode::SERVICE_UNAVAILABLE).await;
        assert_eq!(v["error"]["code"], "busy");
    }
    let m = text(call(&s, get("/metrics")).await).await;
    assert!(m.contains("hpr_requests_rejected_total{reason=\"busy\"} 2"), "{m}");
}

/// A sweep streams one run line per run in order, progress lines, and the aggregate last.
#[tokio::test]
async fn regress_sweep_stream_shape() {
    let s = state(small());
    let body = json!({
        "example": "hpr54-j", "runs": 5, "seed": 3,
        "overrides": {"/settings/tolerance": 1e-5},
        "dispersion": {"/rocket/components/2/mass_kg": {"normal": {"std": 0.05}, "scale": "relative"}, "wind.north_m_s": {"uniform": {"low": -2, "high": 2}}},
        "output": {"progress_every": 2}
    });
    let r = call(&s, post("/sweeps", body.to_string())).await;
    assert_eq!(r.status(), StatusCode::OK);
    let lines: Vec<Value> = text(r).await.lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    let types: Vec<&str> = lines.iter().map(|l| l["type"].as_str().unwrap()).collect();
    assert_eq!(types, ["run", "run", "progress", "run", "run", "progress", "run", "progress", "aggregate"]);
    let idx: Vec<u64> = lines.iter().filter(|l| l["type"] == "run").map(|l| l["index"].as_u64().unwrap()).collect();
    assert_eq!(idx, [0, 1, 2, 3, 4]);
    let agg = lines.last().unwrap();
    assert_eq!(agg["runs"], 5);
    assert_eq!(agg["landing"]["ellipses"].as_array().unwrap().len(), 3);
    assert_eq!(agg["landing"]["ellipses"][0]["lat_lon_deg"].as_array().unwrap().len(), 37);
    let m = text(call(&s, get("/metrics")).await).await;
    assert!(m.contains("hpr_flights_total{kind=\"sweep_run\"} 5"), "{m}");
}

/// Sweep errors: runs out of the limit, a dispersion key that names no number, two
/// distributions at once, a bad distribution parameter.
#[tokio::test]
async fn regress_sweep_errors_name_the_path() {
    let s = state(Settings { max_runs: 10, ..small() });
    let cases = [
        (json!({"example": "hpr54-j", "runs": 11, "seed": 1}), "runs"),
        (json!({"example": "hpr54-j", "runs": 0, "seed": 1}), "runs"),
        (
            json!({"example": "hpr54-j", "runs": 2, "seed": 1, "dispersion": {"/rocket/components/2/kind": {"normal": {"std": 1}}}}),
            "dispersion./rocket/components/2/kind",
        ),
        (
            json!({"example": "hpr54-j", "runs": 2, "seed": 1, "dispersion": {"colour": {"normal": {"std": 1}}}}),
            "dispersion.colour",
        ),
        (
            json!({"example": "hpr54-j", "runs": 2, "seed": 1, "dispersion": {"/launch/heading_deg": {"normal": {"std": 1}, "uniform": {"low": 0, "high": 1}}}}),
            "dispersion./launch/heading_deg",
        ),
        (
            json!({"example": "hpr54-j", "runs": 2, "seed": 1, "dispersion": {"/launch/heading_deg": {"normal": {"std": -1}}}}),
            "dispersion./launch/heading_deg.normal.std",
        ),
        (
            json!({"example": "hpr54-j", "runs": 2, "seed": 1, "dispersion": {"/launch/heading_deg": {"choices": []}}}),
            "dispersion./launch/heading_deg.choices",
        ),
        (json!({"example": "hpr54-j", "runs": 2, "seed": -1}), "seed"),
    ];
    for (body, path) in cases {
        let v = error_of(call(&s, post("/sweeps", body.to_string())).await, StatusCode::UNPROCESSABLE_ENTITY).await;
        assert_eq!(v["error"]["path"], path, "{body}: {v}");
    }
    let v = error_of(call(&s, post("/sweeps", "[1,")).await, StatusCode::BAD_REQUEST).await;
    assert_eq!(v["error"]["code"], "malformed_json");
}

/// The examples, health, readiness, metrics, the OpenAPI document and the docs page.
#[tokio::test]
async fn regress_get_routes() {
    let s = state(small());
    let list: Value = serde_json::from_str(&text(call(&s, get("/examples")).await).await).unwrap();
    assert_eq!(list.as_array().unwrap().len(), hpr_service::examples::EXAMPLES.len());
    let r = call(&s, get("/examples/hpr98-l")).await;
    assert_eq!(r.status(), StatusCode::OK);
    assert_eq!(text(r).await, hpr_service::examples::text("hpr98-l").unwrap());
    let v = error_of(call(&s, get("/examples/nope")).await, StatusCode::NOT_FOUND).await;
    assert_eq!(v["error"]["code"], "not_found");
    error_of(call(&s, get("/no/such/route")).await, StatusCode::NOT_FOUND).await;
    let v = error_of(call(&s, get("/flights")).await, StatusCode::METHOD_NOT_ALLOWED).await;
    assert_eq!(v["error"]["code"], "method_not_allowed");
    assert_eq!(text(call(&s, get("/healthz")).await).await, r#"{"status":"ok"}"#);
    assert_eq!(text(call(&s, get("/readyz")).await).await, r#"{"status":"ready"}"#);
    let r = call(&s, get("/metrics")).await;
    assert!(r.headers()[header::CONTENT_TYPE].to_str().unwrap().starts_with("text/plain"));
    let m = text(r).await;
    for name in
        ["hpr_flights_total", "hpr_flight_duration_seconds_bucket", "hpr_sweeps_active", "hpr_requests_rejected_total"]
    {
        assert!(m.contains(name), "{name} missing from {m}");
    }
    let doc: Value = serde_json::from_str(&text(call(&s, get("/openapi.json")).await).await).unwrap();
    assert!(doc["paths"]["/sweeps"]["post"].is_object());
    assert!(doc["components"]["schemas"]["ErrorBody"].is_object());
    let r = call(&s, get("/docs/")).await;
    assert_eq!(r.status(), StatusCode::OK);
    assert!(text(r).await.contains("swagger"), "the docs page is served from the binary");
    // Shutting down: not ready, and new work refused.
    s.shutdown_token().cancel();
    error_of(call(&s, get("/readyz")).await, StatusCode::SERVICE_UNAVAILABLE).await;
    let v = error_of(
        call(&s, post("/flights", json!({"example": "hpr54-j"}).to_string())).await,
        StatusCode::SERVICE_UNAVAILABLE,
    )
    .await;
    assert_eq!(v["error"]["code"], "shutting_down");
}

/// CORS: an allowed origin gets its preflight answered, another does not; the request id the
/// client sent comes back.
#[tokio::test]
async fn regress_cors_and_request_id() {
    let s = state(Settings { cors_origins: vec!["http://localhost:5173".into()], ..small() });
    let pre = |origin: &str| {
        Request::options("/flights")
            .header(header::ORIGIN, origin)
            .header(header::ACCESS_CONTROL_REQUEST_METHOD, "POST")
            .header(header::ACCESS_CONTROL_REQUEST_HEADERS, "content-type")
            .body(Body::empty())
            .unwrap()
    };
    let ok = call(&s, pre("http://localhost:5173")).await;
    assert_eq!(ok.headers()[header::ACCESS_CONTROL_ALLOW_ORIGIN], "http://localhost:5173");
    let no = call(&s, pre("http://evil.example")).await;
    assert!(!no.headers().contains_key(header::ACCESS_CONTROL_ALLOW_ORIGIN));
    let r = call(&s, Request::get("/healthz").header("x-request-id", "abc-123").body(Body::empty()).unwrap()).await;
    assert_eq!(r.headers()["x-request-id"], "abc-123");
}
