//! A sweep's whole response is the same, byte for byte, for 1, 2 and 16 worker threads and for
//! any batch split: run i's draws come from its own ChaCha8 stream keyed by (seed, i), lines
//! go out in index order and the aggregate sums in index order.

use axum::body::{to_bytes, Body};
use axum::http::{header, Request, StatusCode};
use hpr_service::server::{app, AppState, Settings};
use serde_json::json;
use tower::ServiceExt;

fn body() -> String {
    json!({
        "example": "hpr54-j", "runs": 20, "seed": 2024,
        "overrides": {"/settings/tolerance": 1e-5},
        "dispersion": {
            "/rocket/components/2/mass_kg": {"normal": {"std": 0.05}, "scale": "relative"},
            "/rocket/aerodynamics/drag_factor": {"triangular": {"low": -0.05, "mode": 0.0, "high": 0.08}},
            "/parachutes/0/cd_s_m2": {"choices": [1.0, 1.2, 1.4], "scale": "value"},
            "launch.inclination_deg": {"uniform": {"low": -2, "high": 1}},
            "wind.east_m_s": {"normal": {"mean": 2, "std": 1.5}}
        },
        "output": {"progress_every": 3}
    })
    .to_string()
}

async fn sweep(threads: usize, batch: u64) -> Vec<u8> {
    let state = AppState::new(Settings { worker_threads: threads, sweep_batch: batch, ..Settings::default() }).unwrap();
    assert_eq!(state.pool_threads(), threads);
    let req =
        Request::post("/sweeps").header(header::CONTENT_TYPE, "application/json").body(Body::from(body())).unwrap();
    let r = app(state).oneshot(req).await.unwrap();
    assert_eq!(r.status(), StatusCode::OK);
    to_bytes(r.into_body(), 64 << 20).await.unwrap().to_vec()
}

/// 1, 2 and 16 threads, batches of 64, 7 and 1: the same bytes.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn regress_sweep_bytes_independent_of_threads_and_batches() {
    let one = sweep(1, 64).await;
    let text = String::from_utf8(one.clone()).unwrap();
    assert!(text.lines().last().unwrap().starts_with(r#"{"type":"aggregate""#), "{}", text.lines().last().unwrap());
    assert_eq!(text.lines().filter(|l| l.starts_with(r#"{"type":"run""#)).count(), 20);
    for (threads, batch) in [(2, 7), (16, 1)] {
        let other = sweep(threads, batch).await;
        assert!(one == other, "{threads} threads, batches of {batch}: the bytes differ");
    }
    // The CLI's `hpr sweep` gives the same bytes too.
    let dir = std::env::temp_dir().join(format!("hpr-sweep-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("sweep.json");
    std::fs::write(&file, body()).unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_hpr"))
        .args(["sweep", "--threads", "2", "--batch", "5"])
        .arg(&file)
        .output()
        .unwrap();
    std::fs::remove_dir_all(&dir).ok();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(out.stdout == one, "hpr sweep differs from POST /sweeps");
}
