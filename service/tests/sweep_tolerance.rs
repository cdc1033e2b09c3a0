//! A sweep's runs fly at `SWEEP_TOLERANCE` (1e-6) when the flight gives no tolerance, and at
//! the flight's own when it gives one (decision 0014); the aggregate says which. The looser
//! default moves each run by far less than the sweep's own statistical error.

mod common;

use hpr_service::examples;
use hpr_service::wire::{FLIGHT_TOLERANCE, SWEEP_TOLERANCE};
use serde_json::{json, Value};

/// The `loadtest/` dispersion of `hpr98-l` (impulse, payload, drogue, rail angles, wind).
fn dispersion() -> Value {
    serde_json::from_str(include_str!("../../loadtest/hpr98-l-dispersion.json")).unwrap()
}

/// Runs a sweep request on two threads; returns its run lines' summaries and the aggregate.
fn sweep(body: Value) -> (Vec<Value>, Value) {
    let (runs, aggregate) = common::sweep_lines(body, 16);
    (runs.into_iter().map(|l| l["summary"].clone()).collect(), aggregate)
}

/// `hpr fly`'s summary of the example at `tolerance`, as JSON parsed from its text, as the
/// sweep's lines are (serde_json's parser may round a number's last bit, the same way for the
/// same text: equal texts give equal values).
fn fly(tolerance: f64) -> Value {
    let mut flight = examples::flight("hpr98-l").unwrap();
    flight.settings.tolerance = Some(tolerance);
    let sim = flight.build().unwrap();
    serde_json::from_str(&serde_json::to_string(&hpr_service::stream::summary(&sim).unwrap()).unwrap()).unwrap()
}

/// Undispersed runs are the example's flight: at 1e-6 with no tolerance given, and at 1e-8 when
/// the flight gives 1e-8, each bit for bit `hpr fly`'s summary at that tolerance; and the
/// aggregate reports the tolerance the runs flew at.
#[test]
fn regress_sweep_default_tolerance_and_an_explicit_one() {
    let (runs, agg) = sweep(json!({"example": "hpr98-l", "runs": 2, "seed": 1}));
    assert_eq!(agg["tolerance"], json!(SWEEP_TOLERANCE));
    let at_sweep = fly(SWEEP_TOLERANCE);
    assert_eq!(runs[0], at_sweep);
    assert_eq!(runs[1], at_sweep);
    // The default is not the flight's 1e-8: the two summaries differ (in the step count at least).
    let at_flight = fly(FLIGHT_TOLERANCE);
    assert_ne!(at_sweep, at_flight);

    let (runs, agg) =
        sweep(json!({"example": "hpr98-l", "runs": 1, "seed": 1, "overrides": {"/settings/tolerance": 1e-8}}));
    assert_eq!(agg["tolerance"], json!(1e-8));
    assert_eq!(runs[0], at_flight);
}

/// Decision 0014's argument, checked: a dispersion's integration error should stay far below
/// the sweep's statistical resolution, the standard error σ/√N of its mean apogee. Over 200
/// dispersed runs (σ ≈ 65 m, so σ/√N ≈ 4.6 m), every run's apogee and landing point at the
/// sweep's default (1e-6) are within 1 % of σ/√N (about 4.6 cm) of the same run at 1e-8. The
/// 10,000-run sweep of docs/perf.md measured at most 8.7 mm (apogee) and 1.6 mm (landing);
/// these 200 runs, 5.6 mm and 1.3 mm against a bound of 4.5 cm.
#[test]
fn val_sweep_tolerance_error_far_below_the_statistical_error() {
    let base = json!({"example": "hpr98-l", "runs": 200, "seed": 7, "dispersion": dispersion()});
    let (loose, agg) = sweep(base.clone());
    let mut tight_body = base;
    tight_body["overrides"] = json!({"/settings/tolerance": 1e-8});
    let (tight, agg_tight) = sweep(tight_body);
    let sigma = agg_tight["apogee_agl_m"]["std"].as_f64().unwrap();
    let bound = 0.01 * sigma / (tight.len() as f64).sqrt();
    let (mut worst_apogee, mut worst_landing) = (0.0_f64, 0.0_f64);
    for (a, b) in loose.iter().zip(&tight) {
        let f = |v: &Value, k: &str| v[k].as_f64().unwrap();
        worst_apogee = worst_apogee.max((f(a, "apogee_agl_m") - f(b, "apogee_agl_m")).abs());
        worst_landing = worst_landing.max(
            (f(a, "landing_east_m") - f(b, "landing_east_m")).hypot(f(a, "landing_north_m") - f(b, "landing_north_m")),
        );
    }
    println!("σ {sigma:.2} m, bound {bound:.4} m; largest differences: apogee {worst_apogee:.2e} m, landing {worst_landing:.2e} m");
    assert!(
        worst_apogee < bound && worst_landing < bound,
        "apogee {worst_apogee:e} m, landing {worst_landing:e} m against {bound:e} m"
    );
    let mean = |v: &Value| v["apogee_agl_m"]["mean"].as_f64().unwrap();
    assert!((mean(&agg) - mean(&agg_tight)).abs() < bound);
}
