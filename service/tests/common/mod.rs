//! What the in-process sweep tests share: a sweep request run on a real two-thread pool through
//! the server's own `run_sweep`, its NDJSON parsed back into lines.

use hpr_service::request::FlightLimits;
use hpr_service::sweep::{run_sweep, NoHooks, SweepLimits, SweepRequest};
use serde_json::Value;

/// Runs a sweep request on two threads in batches of `batch` runs; returns its run lines and the
/// aggregate (the last line).
pub fn sweep_lines(body: Value, batch: u64) -> (Vec<Value>, Value) {
    let req: SweepRequest = serde_json::from_value(body).unwrap();
    let plan = req.check(&SweepLimits { max_runs: 10_000, flight: FlightLimits::default() }).unwrap();
    let pool = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap();
    let mut text = Vec::new();
    let mut writer = plan.writer();
    run_sweep(&plan, &pool, batch, &|| false, &NoHooks, &mut *writer, |chunk, _| {
        text.extend_from_slice(&chunk);
        Ok(())
    })
    .unwrap();
    let lines: Vec<Value> =
        String::from_utf8(text).unwrap().lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    let aggregate = lines.last().unwrap().clone();
    (lines.into_iter().filter(|l| l["type"] == "run").collect(), aggregate)
}
