//! Whole flights of RocketPy 1.13.0's example rockets, flown by hpr and measured as RocketPy
//! measures them, against RocketPy's own results (spec, "Whole flights against RocketPy").
//!
//! Provenance: `rocketpy/cases/<case>_inputs.json` and `<case>_<drag>_<wind>.json` in the
//! reference directory (its README.md): RocketPy 1.13.0 from PyPI flying four of its examples
//! with their own drag (`a`) and a constant C_D of 0.5 (`b`), in calm air and in a wind.
//!
//! Tolerances are argued in `validate/src/report.rs` (module doc): 3% on apogee, apogee time,
//! max speed, max powered acceleration, rail exit speed, impact time and impact speed, for
//! what the two codes do differently on purpose (the rail equation, RocketPy's moment point
//! during the burn, its parachute added mass and trigger sampling), each well under 1%; calm
//! drifts within 2% of the drift distance per component, with a 1 m floor. Windy drifts are
//! reported, not scored. `docs/validation.md` gives every number.

use std::path::PathBuf;

use hpr_validate::report::{Comparison, Verdict, DRIFT_FLOOR_M, DRIFT_REL_TOL, REL_TOL};
use hpr_validate::rocketpy::{Case, Converted, DragVariant};
use serde_json::Value;

fn cases_dir() -> PathBuf {
    let root = std::env::var_os("HPR_REFERENCE_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../shared/reference")));
    let dir = root.join("rocketpy/cases");
    assert!(dir.is_dir(), "reference data missing: {} is not a directory; set HPR_REFERENCE_DIR", dir.display());
    dir
}

fn all() -> Vec<Comparison> {
    let all = hpr_validate::run_dir(&cases_dir()).unwrap_or_else(|e| panic!("the comparison failed: {e}"));
    // Four cases, each with two drags in two winds.
    assert!(all.len() >= 16, "expected at least 16 case variants, found {}", all.len());
    all
}

fn failures(all: &[Comparison], pick: impl Fn(&str) -> bool) -> Vec<String> {
    let mut out = Vec::new();
    for c in all {
        for r in c.rows.iter().filter(|r| r.scored && pick(r.metric)) {
            if r.verdict != Verdict::Pass {
                out.push(format!(
                    "{} {} {}: RocketPy {:?}, hpr {:?} ({:+.3}%, tolerance {})",
                    c.case,
                    c.variant,
                    r.metric,
                    r.rocketpy,
                    r.hpr,
                    r.diff_pct.unwrap_or(f64::NAN),
                    r.tolerance
                ));
            }
        }
    }
    out
}

fn is_drift(metric: &str) -> bool {
    metric.contains("_x_m_") || metric.contains("_y_m_")
}

/// Apogee, apogee time, max speed, max powered acceleration, rail exit speed, impact time and
/// impact speed of every case and variant within 3% of RocketPy's.
#[test]
fn val_rocketpy_whole_flights_heights_speeds_times() {
    let all = all();
    // 3%: a few times the largest difference the codes' deliberate differences make (report.rs).
    assert_eq!(REL_TOL, 0.03);
    let mut worst: f64 = 0.0;
    for c in &all {
        for r in c.rows.iter().filter(|r| r.scored && !is_drift(r.metric)) {
            worst = worst.max(r.diff_pct.unwrap_or(f64::INFINITY).abs());
        }
    }
    eprintln!("worst scored height/speed/time/acceleration difference: {worst:.3}%");
    let f = failures(&all, |m| !is_drift(m));
    assert!(f.is_empty(), "{} metrics outside 3%:\n{}", f.len(), f.join("\n"));
}

/// The drift of apogee and landing in calm air, east and north, within 2% of RocketPy's
/// drift distance (at least 1 m) of RocketPy's.
#[test]
fn val_rocketpy_whole_flights_calm_drift() {
    let all = all();
    // 2% of the drift's length, per component, floor 1 m: argued in report.rs.
    assert_eq!((DRIFT_REL_TOL, DRIFT_FLOOR_M), (0.02, 1.0));
    let scored = all.iter().flat_map(|c| c.rows.iter()).filter(|r| r.scored && is_drift(r.metric)).count();
    // Every calm flight scores four drift components (two drags times four cases: 32), less the
    // known gaps, which are reported instead (report.rs KNOWN_GAPS: NDRT 2020's calm landing
    // east, both drags).
    let gaps = 2 * hpr_validate::report::KNOWN_GAPS.iter().filter(|g| g.wind == "calm").count();
    assert!(scored >= 32 - gaps, "expected at least {} scored drift components, found {scored}", 32 - gaps);
    let f = failures(&all, is_drift);
    assert!(f.is_empty(), "{} drift components outside tolerance:\n{}", f.len(), f.join("\n"));
}

// RocketPy's `initial_solution` (a flight that goes on from a given state: a second stage, a
// flight after an event) flown as hpr's free start (ADR 0043), checked on RocketPy's own states:
// `calisto_trajectory.csv` holds its state [t, x, y, z, vx, vy, vz, e0, e1, e2, e3, w1, w2, w3]
// in calm air with its own drag every 0.1 s, to ten significant digits.

/// RocketPy's state of Calisto at `t` s (a row of its trajectory).
fn rocketpy_state(t: f64) -> Vec<f64> {
    let path = cases_dir().join("calisto_trajectory.csv");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("t,x,y,z,vx,vy,vz,e0,e1,e2,e3,w1,w2,w3"), "{}: header", path.display());
    lines
        .map(|l| l.split(',').map(|x| x.parse::<f64>().expect("a number")).collect::<Vec<f64>>())
        .find(|row| (row[0] - t).abs() < 1e-9)
        .unwrap_or_else(|| panic!("no state at {t} s"))
}

/// Calisto converted (its own drag, calm air) to start from RocketPy's state at `t`.
fn calisto_from(t: f64) -> Converted {
    let path = cases_dir().join("calisto_inputs.json");
    let mut case = Case::load(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    case.inputs["flight_kwargs"]["initial_solution"] = rocketpy_state(t).into();
    case.convert(DragVariant::A, "calm").unwrap_or_else(|e| panic!("from {t} s: {e}"))
}

/// RocketPy's own state on the pad, read as a free start, is hpr's pad: its quaternion is the
/// rail's attitude (85° up, heading 0) once the 45° roll of RocketPy's body axes (Calisto's rail
/// buttons) is taken out, and its point is the centre of dry mass on the pad. The quaternion
/// matches to the CSV's ten digits (5e-11 a component; measured 2.6e-11), so 1e-9; a roll
/// turned the wrong way would be off by sin 45° = 0.7 in its z component, and a missing origin
/// shift by the centre's 1.15 m above the rail's foot.
#[test]
fn val_rocketpy_state_on_the_pad_is_hprs_pad() {
    let c = calisto_from(0.0);
    let fs = c.flight.launch.free_start.clone().expect("a free start");
    let sim = c.flight.build().expect("builds");
    let pad = sim.pad_state();
    let q = fs.q_wxyz;
    // q and −q are the same attitude.
    let sign = if q[0] * pad[6] < 0.0 { -1.0 } else { 1.0 };
    for i in 0..4 {
        assert!((sign * q[i] - pad[6 + i]).abs() < 1e-9, "q[{i}]: {} against hpr's pad {}", q[i], pad[6 + i]);
    }
    let d = hpr_validate::measure::dry_cg_on_pad(&sim);
    assert_eq!([fs.east_m, fs.north_m, fs.up_m], [d.x(), d.y(), d.z()]);
    assert_eq!([fs.v_east_m_s, fs.v_north_m_s, fs.v_up_m_s], [0.0; 3]);
}

/// Started from RocketPy's own state in the coast (5 s, after the 3.9 s burn) and at its
/// height (10 s), hpr flies Calisto's rest as RocketPy flew it: what the whole flights differ
/// by on the rail and in the burn (docs/validation.md) is gone, and the same equations of the
/// coast and descent remain. Measured: apogee +0.004 % and +0.001 %, its time +0.003 % and
/// +0.001 %, impact +0.006 % and +0.004 %, the landing 0.56 m from RocketPy's over its 662 m
/// drift. 0.01 % on the apogee and times, and 1.5 m on the landing, fail for the start's
/// origin left at the rail's foot (the centre of dry mass sits 1.15 m higher on the pad, 0.035 %
/// of the apogee) while keeping room for the CSV's ten-digit state.
#[test]
fn val_rocketpy_calisto_from_rocketpys_state_in_the_coast() {
    let results: Value = serde_json::from_str(
        &std::fs::read_to_string(cases_dir().join("calisto_a_calm.json")).expect("RocketPy's results"),
    )
    .expect("JSON");
    let rp = |k: &str| results[k].as_f64().unwrap_or_else(|| panic!("{k}"));
    for t in [5.0, 10.0] {
        let c = calisto_from(t);
        let m = hpr_validate::measure::fly(&c).expect("flies");
        assert!(m.starts_free && m.rail_exit_time_s.is_none(), "from {t} s: no rail");
        let rel = |ours: Option<f64>, k: &str| {
            let theirs = rp(k);
            let d = (ours.unwrap_or_else(|| panic!("from {t} s: no {k}")) - theirs) / theirs;
            assert!(d.abs() < 1e-4, "from {t} s: {k} {:+.4}% from RocketPy's", 100.0 * d);
        };
        rel(m.apogee_agl_m, "apogee_m_agl");
        rel(m.apogee_time_s, "apogee_time_s");
        rel(m.impact_time_s, "impact_time_s");
        let (e, n) = (m.landing_east_m.expect("landing"), m.landing_north_m.expect("landing"));
        let off = (e - rp("landing_x_m_east")).hypot(n - rp("landing_y_m_north"));
        assert!(off < 1.5, "from {t} s: landing {off:.3} m from RocketPy's");
    }
}

/// A state that is not RocketPy's 14 numbers is refused with the field and the form it needs.
/// The rail buttons' angle is read only where a start needs it: without it a flight from the
/// pad converts, and a flight from a state is refused naming it.
#[test]
fn regress_initial_solution_not_a_state_is_refused() {
    let path = cases_dir().join("calisto_inputs.json");
    let base = Case::load(&path).expect("loads");
    let mut case = base.clone();
    case.inputs["flight_kwargs"]["initial_solution"] = serde_json::json!([0.0, 1.0, 2.0]);
    let e = case.convert(DragVariant::A, "calm").expect_err("refused").to_string();
    assert!(e.contains("flight_kwargs.initial_solution") && e.contains("14 numbers"), "{e}");
    let mut no_angle = base.clone();
    no_angle.inputs["rocket"]["rail_buttons"][0].as_object_mut().expect("a button").remove("angular_position");
    no_angle.convert(DragVariant::A, "calm").expect("a flight from the pad needs no roll");
    no_angle.inputs["flight_kwargs"]["initial_solution"] = rocketpy_state(5.0).into();
    let e = no_angle.convert(DragVariant::A, "calm").expect_err("refused").to_string();
    assert!(e.contains("/rocket/rail_buttons/0/angular_position"), "{e}");
}
