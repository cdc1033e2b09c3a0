//! Sweep throughput in flights per second: `run_sweep` on the embedded `hpr98-l` example with
//! a typical dispersion (motor impulse, a payload mass, the drogue, rail angles, wind), 64 runs an
//! iteration, on pools of 1 and 2 threads; the NDJSON is written into a discarding sink.
//! Criterion reports the rate as elements (flights) per second. `sweep_hpr98-l` flies the runs
//! at the sweep's default tolerance (1e-6, decision 0014), `sweep_hpr98-l_1e-8` at a single
//! flight's.
//!
//! `cargo bench -p hpr-service --bench sweep` takes about eighty seconds after the build.

use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use hpr_service::request::{parse_body, FlightLimits};
use hpr_service::sweep::{run_sweep, NoHooks, SweepLimits, SweepRequest};

const RUNS: u64 = 64;
/// The load test's perturbations of `hpr98-l`.
const DISPERSION: &str = include_str!("../../loadtest/hpr98-l-dispersion.json");

fn request(tolerance: Option<f64>) -> SweepRequest {
    let mut body = serde_json::json!({
        "example": "hpr98-l", "runs": RUNS, "seed": 1,
        "dispersion": serde_json::from_str::<serde_json::Value>(DISPERSION).expect("the dispersion parses"),
    });
    if let Some(t) = tolerance {
        body["overrides"] = serde_json::json!({"/settings/tolerance": t});
    }
    parse_body(body.to_string().as_bytes()).expect("the request parses")
}

fn bench_sweep(c: &mut Criterion) {
    for (name, tolerance) in [("sweep_hpr98-l", None), ("sweep_hpr98-l_1e-8", Some(1e-8))] {
        bench_plan(c, name, tolerance);
    }
}

fn bench_plan(c: &mut Criterion, name: &str, tolerance: Option<f64>) {
    let plan = request(tolerance)
        .check(&SweepLimits { max_runs: RUNS, flight: FlightLimits::default() })
        .expect("the request checks");
    let mut g = c.benchmark_group(name);
    g.throughput(Throughput::Elements(RUNS));
    g.sample_size(10).warm_up_time(Duration::from_secs(1)).measurement_time(Duration::from_secs(14));
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        g.bench_function(format!("{threads}_threads"), |b| {
            b.iter(|| {
                let mut writer = plan.writer();
                run_sweep(&plan, &pool, 64, &|| false, &NoHooks, &mut *writer, |chunk, _| {
                    std::hint::black_box(chunk);
                    Ok(())
                })
                .unwrap()
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench_sweep);
criterion_main!(benches);
