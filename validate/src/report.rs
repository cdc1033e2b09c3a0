//! Each metric of a flight beside RocketPy's, with its tolerance and verdict, and the three
//! ways to print them: a plain table, one JSON object per case and variant, and the Markdown
//! of `docs/validation.md`.
//!
//! # Tolerances, and why
//!
//! With the declared drag `b` (a constant C_D of 0.5 on the same reference area, power on and
//! off), both codes fly the same thrust curve, mass flow (ṁ = −F/c, c = I/m_p), masses, centres,
//! inertias, Barrowman slopes (engine/tests/val_rocketpy_barrowman.rs: equal to 1e-9), gravity,
//! Coriolis terms and standard atmosphere (engine/tests/val_rocketpy_environment.rs: equal to
//! RocketPy's sampling, ~1e-7). What is left is what the two codes do differently on purpose,
//! each worth well under 1% of a height, speed or time:
//!
//! - hpr's rail equation keeps the terms of the centre of mass moving inside the body, which
//!   RocketPy's `udot_rail1` drops; hpr guides the rocket until its last button leaves, RocketPy
//!   frees it at the first (spec, "The rail": 1.2–1.3 m/s² at an ignition spike, about 1% of
//!   the peak acceleration);
//! - RocketPy 1.13.0 takes the moments about the wrong point during the burn (spec, "RocketPy's
//!   equations, corrected"), which turns the rocket a little in calm air too;
//! - RocketPy's parachutes carry an added mass of air and open at the first sample of its
//!   trigger (100–105 Hz), hpr's open at the located trigger with no added mass; terminal speeds
//!   do not depend on the mass carried, so descent times and landing speeds still agree
//!   (spec: within 0.03%);
//! - the sampling of the results: RocketPy's maxima are taken on its solution points, hpr's on
//!   its accepted steps and events (both adaptive, 1e-8 and RocketPy's defaults).
//!
//! Hence [`REL_TOL`] = 3% on apogee, apogee time, max speed, max powered acceleration, rail
//! exit speed, impact time and impact speed: a few times the largest of these effects (the
//! spec's whole-flight comparison finds +1.78% at worst over six rockets), tight enough that
//! any error of conversion or of physics this tool exists to catch (a wrong mass, centre,
//! slope, drag area, gravity or rail point, each 5–30%) fails.
//!
//! The drift of apogee and landing in calm air is scored at [`DRIFT_REL_TOL`] = 2% of the
//! horizontal drift distance, per component, with a floor of [`DRIFT_FLOOR_M`] = 1 m. A drift
//! is a vector, and its error is naturally measured against its length: the small cross-range
//! component (Calisto's 5 m west, from Coriolis alone) cannot be held to 2% of itself, whose
//! size is set by second-order effects (the roll attitude of the fins, RocketPy's rail button
//! angle, the earth's curvature). The floor is about one rocket's length, the scale of where
//! each code puts the centre of dry mass on the pad. Windy drifts are reported, not scored:
//! RocketPy 1.13.0's turning into the wind is known wrong during the burn (spec, "RocketPy's
//! equations, corrected"), so a disagreement there is not evidence about hpr.
//!
//! With the examples' own drag (`a`), hpr flies the file the example names (Calisto, Valetudo)
//! or, where the declaration is not a file, the table RocketPy sampled; a file's table equals
//! the sampled one at every sampled Mach number (`crate::sources`), so the same tolerances are
//! applied and metrics are scored the same way.

use serde::Serialize;
use serde_json::Value;

use crate::measure::Measured;
use crate::sources::{InputSource, IMPULSE_REL_TOL};

/// Relative tolerance on heights, times, speeds and accelerations (module doc).
pub const REL_TOL: f64 = 0.03;
/// Relative tolerance on a calm-air drift, of the horizontal drift distance (module doc).
pub const DRIFT_REL_TOL: f64 = 0.02;
/// Absolute floor of the drift tolerance, m (module doc).
pub const DRIFT_FLOOR_M: f64 = 1.0;

/// How a metric is judged.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// Scored and within tolerance.
    Pass,
    /// Scored and outside tolerance.
    Fail,
    /// Reported, within the tolerance shown.
    ReportWithin,
    /// Reported, outside the tolerance shown.
    ReportOutside,
    /// One of the two values is missing.
    Missing,
}

impl Verdict {
    /// The table's word.
    pub fn word(self) -> &'static str {
        match self {
            Verdict::Pass => "PASS",
            Verdict::Fail => "FAIL",
            Verdict::ReportWithin => "REPORT",
            Verdict::ReportOutside => "REPORT*",
            Verdict::Missing => "MISSING",
        }
    }
}

/// One metric compared.
#[derive(Clone, Debug, Serialize)]
pub struct Row {
    /// RocketPy's field name in the results file.
    pub metric: &'static str,
    /// Unit.
    pub unit: &'static str,
    /// RocketPy's value.
    pub rocketpy: Option<f64>,
    /// hpr's value.
    pub hpr: Option<f64>,
    /// (hpr − RocketPy)/|RocketPy|, percent.
    pub diff_pct: Option<f64>,
    /// hpr − RocketPy, in the metric's unit.
    pub diff_abs: Option<f64>,
    /// The allowed |hpr − RocketPy|, in the metric's unit.
    pub tolerance_abs: f64,
    /// The tolerance as written in the table (`3%`, `2% of 531 m`).
    pub tolerance: String,
    /// Whether it is scored.
    pub scored: bool,
    /// The verdict.
    pub verdict: Verdict,
    /// The cause of a known gap, when the metric is one (then it is not scored).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gap: Option<&'static str>,
}

/// One case and variant compared.
#[derive(Clone, Debug, Serialize)]
pub struct Comparison {
    /// The case.
    pub case: String,
    /// The variant (`b_calm`).
    pub variant: String,
    /// The metrics.
    pub rows: Vec<Row>,
    /// Everything hpr measured.
    pub hpr: Measured,
    /// Where the thrust and drag came from, and how the files compare with RocketPy's curves
    /// (filled by [`crate::compare_converted`]; empty from [`compare`] alone).
    pub inputs: Vec<InputSource>,
}

impl Comparison {
    /// Whether every scored metric passes.
    pub fn passes(&self) -> bool {
        self.rows.iter().all(|r| !r.scored || r.verdict == Verdict::Pass)
    }
}

/// A difference whose cause is found and lies in RocketPy, not hpr: the metric is reported,
/// not scored, with the cause. Each entry names a case, a wind and a metric (both drags).
pub struct KnownGap {
    /// The case.
    pub case: &'static str,
    /// The wind (`calm`, `wind5W`, …).
    pub wind: &'static str,
    /// RocketPy's field name.
    pub metric: &'static str,
    /// The cause, with its evidence.
    pub cause: &'static str,
}

/// The known gaps (`docs/validation.md`, "Gaps").
pub const KNOWN_GAPS: &[KnownGap] = &[KnownGap {
    case: "ndrt2020",
    wind: "calm",
    metric: "landing_x_m_east",
    cause: "RocketPy's lift is C_Nα·α up to α = 180° (AeroSurface.compute_forces_and_moments, cl = clalpha·α), \
                hpr's C_Nα·sin α; NDRT 2020 flies straight up in still air and falls tail first for the second before \
                its drogue opens, where RocketPy's lift is π/sin α times hpr's and throws it 1.3 m east. RocketPy \
                flown with C_Nα·sin α lands at −1.491 m, hpr at −1.503 m.",
}];

fn known_gap(case: &str, wind: &str, metric: &str) -> Option<&'static KnownGap> {
    KNOWN_GAPS.iter().find(|g| g.case == case && g.wind == wind && g.metric == metric)
}

#[derive(Clone, Copy)]
enum Tol {
    Rel,
    Drift,
}

/// Puts hpr's measurements of one variant beside RocketPy's `results`.
pub fn compare(case: &str, variant: &str, wind: &str, results: &Value, m: &Measured) -> Comparison {
    let calm = wind == "calm";
    let rp = |k: &str| results.get(k).and_then(Value::as_f64);
    let apogee_drift = rp("apogee_horizontal_drift_m")
        .or_else(|| Some(rp("apogee_x_m_east")?.hypot(rp("apogee_y_m_north")?)))
        .unwrap_or(0.0);
    let landing_drift =
        rp("landing_drift_m").or_else(|| Some(rp("landing_x_m_east")?.hypot(rp("landing_y_m_north")?))).unwrap_or(0.0);
    // (field, unit, ours, tolerance kind, scored, drift length for the drift tolerance)
    type Spec = (&'static str, &'static str, Option<f64>, Tol, bool, f64);
    // RocketPy's flight stopped before its impact (`max_time`, Lince's example): its "impact" and
    // "landing" are its last state, compared with hpr's at the same time cap, or, where hpr's
    // flight ended elsewhere (`terminate_on_apogee`), not compared.
    let stopped_early = results.get("terminated_by_impact").and_then(Value::as_bool) == Some(false);
    let same_end = stopped_early && rp("impact_time_s").is_some_and(|t| (m.end_time_s - t).abs() <= 1e-9 * t.abs());
    let end = |at_impact: Option<f64>, at_end: f64| match (stopped_early, same_end) {
        (false, _) => at_impact,
        (true, true) => Some(at_end),
        (true, false) => None,
    };
    // Whether the flights' ends are compared (scored) at all.
    let ends = !stopped_early || same_end;
    // A flight that starts free (RocketPy's `initial_solution`) has no rail: RocketPy's rail exit
    // is its start state, not something either code computed.
    let railed = !m.starts_free;
    let spec: Vec<Spec> = vec![
        ("apogee_m_agl", "m", m.apogee_agl_m, Tol::Rel, true, 0.0),
        ("apogee_time_s", "s", m.apogee_time_s, Tol::Rel, true, 0.0),
        ("max_speed_m_s", "m/s", Some(m.max_speed_m_s), Tol::Rel, true, 0.0),
        ("max_mach", "", Some(m.max_mach), Tol::Rel, false, 0.0),
        ("max_acceleration_power_on_m_s2", "m/s²", Some(m.max_accel_powered_m_s2), Tol::Rel, true, 0.0),
        ("out_of_rail_time_s", "s", m.rail_exit_time_s, Tol::Rel, false, 0.0),
        ("out_of_rail_speed_m_s", "m/s", m.rail_exit_speed_m_s, Tol::Rel, railed, 0.0),
        ("burnout_time_s", "s", m.burnout_time_s, Tol::Rel, false, 0.0),
        ("impact_time_s", "s", end(m.impact_time_s, m.end_time_s), Tol::Rel, ends, 0.0),
        ("impact_speed_m_s", "m/s", end(m.impact_speed_m_s, m.end_speed_m_s), Tol::Rel, ends, 0.0),
        ("apogee_x_m_east", "m", m.apogee_east_m, Tol::Drift, calm, apogee_drift),
        ("apogee_y_m_north", "m", m.apogee_north_m, Tol::Drift, calm, apogee_drift),
        ("landing_x_m_east", "m", end(m.landing_east_m, m.end_east_m), Tol::Drift, calm && ends, landing_drift),
        ("landing_y_m_north", "m", end(m.landing_north_m, m.end_north_m), Tol::Drift, calm && ends, landing_drift),
    ];
    let rows = spec
        .into_iter()
        .map(|(metric, unit, ours, tol, scored, drift)| {
            let gap = known_gap(case, wind, metric).map(|g| g.cause);
            let scored = scored && gap.is_none();
            let theirs = rp(metric);
            let (tolerance_abs, tolerance) = match (tol, theirs) {
                (Tol::Rel, Some(t)) => (REL_TOL * t.abs(), format!("{:.0}%", REL_TOL * 100.0)),
                (Tol::Rel, None) => (f64::NAN, format!("{:.0}%", REL_TOL * 100.0)),
                (Tol::Drift, _) => {
                    let a = (DRIFT_REL_TOL * drift).max(DRIFT_FLOOR_M);
                    (a, format!("±{a:.1} m"))
                }
            };
            let (diff_abs, diff_pct, verdict) = match (ours, theirs) {
                (Some(o), Some(t)) => {
                    let d = o - t;
                    let within = d.abs() <= tolerance_abs;
                    let v = match (scored, within) {
                        (true, true) => Verdict::Pass,
                        (true, false) => Verdict::Fail,
                        (false, true) => Verdict::ReportWithin,
                        (false, false) => Verdict::ReportOutside,
                    };
                    (Some(d), if t != 0.0 { Some(100.0 * d / t.abs()) } else { None }, v)
                }
                // RocketPy has no value where its flight never got there (a flight stopped at
                // `max_time` before apogee has none): nothing to compare. hpr's missing one that
                // RocketPy has is a failure where the row is scored.
                _ => (None, None, if scored && theirs.is_some() { Verdict::Fail } else { Verdict::Missing }),
            };
            Row {
                metric,
                unit,
                rocketpy: theirs,
                hpr: ours,
                diff_pct,
                diff_abs,
                tolerance_abs,
                tolerance,
                scored,
                verdict,
                gap,
            }
        })
        .collect();
    Comparison { case: case.to_string(), variant: variant.to_string(), rows, hpr: m.clone(), inputs: Vec::new() }
}

fn num(v: Option<f64>, digits: usize) -> String {
    match v {
        Some(x) => format!("{x:.digits$}"),
        None => "—".into(),
    }
}

fn digits(unit: &str) -> usize {
    if unit.is_empty() {
        4
    } else {
        3
    }
}

fn is_drift_metric(m: &str) -> bool {
    m.contains("_x_m_") || m.contains("_y_m_")
}

/// The plain table of one comparison.
pub fn table(c: &Comparison) -> String {
    let mut s = format!("{} {}\n", c.case, c.variant);
    s += &format!(
        "  {:<32} {:>14} {:>14} {:>9} {:>10}  {}\n",
        "metric", "RocketPy", "hpr", "diff %", "tolerance", "verdict"
    );
    for r in &c.rows {
        let d = digits(r.unit);
        s += &format!(
            "  {:<32} {:>14} {:>14} {:>9} {:>10}  {}\n",
            format!("{} ({})", r.metric, if r.unit.is_empty() { "-" } else { r.unit }),
            num(r.rocketpy, d),
            num(r.hpr, d),
            r.diff_pct.map_or("—".into(), |p| format!("{p:+.3}")),
            r.tolerance,
            r.verdict.word()
        );
    }
    s
}

fn rel_text(v: Option<f64>) -> String {
    match v {
        Some(0.0) => "0".into(),
        Some(x) => format!("{x:+.2e}"),
        None => "—".into(),
    }
}

/// The section of `docs/validation.md` on the files read: one row per case, input and source,
/// with the variants that fly it and its comparison with what RocketPy flew.
fn inputs_markdown(all: &[Comparison]) -> String {
    let mut s = String::from("## Inputs: the files each case names\n\n");
    s += "Each motor and drag file a case names is read (relative to the cases directory's parent) and handed to the wire as \
          its text (`.eng`, `.csv`) or its rows (drag CSV), so that hpr's own parsers fly it; a declaration that is not a file \
          falls back to RocketPy's normalized field. Each file read is checked, on the flight hpr built, against RocketPy's curve \
          as used (thrust at every knot of either curve, burn time, total impulse) or its sampled drag table (C_D at every \
          sampled Mach number); a difference beyond the tolerance (`validate/src/sources.rs`) stops the tool. \
          Impulse differences are relative: against RocketPy's curve as used (checked, tolerance ";
    s += &format!("{IMPULSE_REL_TOL:e}) and against its reported `total_impulse_Ns` (reported).\n\n");
    s += "| case | variants | input | source | note | points | max \\|Δ\\| (at) | tolerance | impulse Δ (curve; reported) |\n|---|---|---|---|---|---:|---|---|---|\n";
    // One row per distinct (case, input, source, note), with the variants that share it.
    let mut rows: Vec<(String, &InputSource, Vec<String>)> = Vec::new();
    for c in all {
        for i in &c.inputs {
            match rows.iter_mut().find(|(case, r, _)| *case == c.case && **r == *i) {
                Some((_, _, vs)) => vs.push(c.variant.clone()),
                None => rows.push((c.case.clone(), i, vec![c.variant.clone()])),
            }
        }
    }
    // Per case, the thrust first, then the drags in the order met.
    rows.sort_by_key(|(case, i, _)| (case.clone(), i.input != "thrust"));
    for (case, i, variants) in rows {
        let (unit, at) = if i.input == "thrust" { (" N", " s") } else { ("", "") };
        let (points, diff, tol, imp) = match &i.check {
            Some(k) => (
                k.points.to_string(),
                if k.max_abs_diff == 0.0 {
                    "0 (equal at every point)".into()
                } else {
                    format!("{:.2e}{unit} (at {}{at})", k.max_abs_diff, k.at)
                },
                format!("{:.1e}{unit}", k.tolerance),
                match k.impulse_rel_diff {
                    Some(a) => format!("{}; {}", rel_text(Some(a)), rel_text(k.impulse_rel_diff_reported)),
                    None => "—".into(),
                },
            ),
            None => ("—".into(), "—".into(), "—".into(), "—".into()),
        };
        s += &format!(
            "| {case} | {} | {} | {} | {} | {points} | {diff} | {tol} | {imp} |\n",
            variants.join(", "),
            i.input,
            i.file.as_deref().map_or("normalized field".to_string(), |f| format!("`{f}`")),
            i.note,
        );
    }
    s += "\n";
    s
}

/// The command that regenerates `docs/validation.md`.
pub const REGENERATE: &str =
    "cargo run --release -p hpr-validate -- rocketpy --cases ../shared/reference/rocketpy/cases --markdown > docs/validation.md";

/// The Markdown body of `docs/validation.md`: the tables, the worst differences and the notes.
pub fn markdown(all: &[Comparison]) -> String {
    let mut s = String::new();
    s += "# Whole flights against RocketPy 1.13.0\n\n";
    s += &format!(
        "Generated by `hpr-validate`; regenerate from the repository root with\n\n```sh\n{REGENERATE}\n```\n\n"
    );
    s += "Do not edit the tables by hand. The analysis after them is kept in `validate/src/notes.md` and printed with them.\n\n";
    s += "Verdicts: PASS/FAIL are scored; REPORT is reported and within the tolerance shown, REPORT* reported and outside it. ";
    s += "Differences are (hpr − RocketPy)/|RocketPy|. Metrics are measured as RocketPy defines them (see `validate/src/measure.rs`).\n\n";
    // Summary: worst scored difference per metric.
    s += "## Summary\n\n| metric | scored flights | worst diff | where | worst reported | where |\n|---|---|---|---|---|---|\n";
    let metrics: Vec<&'static str> = all.first().map(|c| c.rows.iter().map(|r| r.metric).collect()).unwrap_or_default();
    for m in metrics {
        let mut worst_s: Option<(f64, String)> = None;
        let mut worst_r: Option<(f64, String)> = None;
        let mut n = 0;
        for c in all {
            for r in c.rows.iter().filter(|r| r.metric == m) {
                let Some(d) = (if is_drift_metric(r.metric) { r.diff_abs } else { r.diff_pct }) else { continue };
                let slot = if r.scored {
                    n += 1;
                    &mut worst_s
                } else {
                    &mut worst_r
                };
                if slot.as_ref().is_none_or(|(w, _)| d.abs() > w.abs()) {
                    *slot = Some((d, format!("{} {}", c.case, c.variant)));
                }
            }
        }
        let is_drift = is_drift_metric(m);
        let f = |w: &Option<(f64, String)>| match w {
            Some((d, at)) if is_drift => (format!("{d:+.2} m"), at.clone()),
            Some((d, at)) => (format!("{d:+.3}%"), at.clone()),
            None => ("—".into(), "—".into()),
        };
        let (a, b) = f(&worst_s);
        let (c, d) = f(&worst_r);
        s += &format!("| {m} | {n} | {a} | {b} | {c} | {d} |\n");
    }
    let failing: Vec<String> =
        all.iter().filter(|c| !c.passes()).map(|c| format!("{} {}", c.case, c.variant)).collect();
    s += &format!(
        "\n{} flights compared, {} scored metrics, {} failing{}.\n\n",
        all.len(),
        all.iter().map(|c| c.rows.iter().filter(|r| r.scored).count()).sum::<usize>(),
        all.iter().map(|c| c.rows.iter().filter(|r| r.scored && r.verdict != Verdict::Pass).count()).sum::<usize>(),
        if failing.is_empty() { String::new() } else { format!(" (in {})", failing.join(", ")) }
    );
    s += &inputs_markdown(all);
    s += "## Every flight\n\n";
    for c in all {
        s += &format!(
            "### {} {}\n\n| metric | RocketPy | hpr | diff % | tolerance | verdict |\n|---|---:|---:|---:|---|---|\n",
            c.case, c.variant
        );
        for r in &c.rows {
            let d = digits(r.unit);
            s += &format!(
                "| {}{} | {} | {} | {} | {} | {} |\n",
                r.metric,
                if r.unit.is_empty() { String::new() } else { format!(" ({})", r.unit) },
                num(r.rocketpy, d),
                num(r.hpr, d),
                r.diff_pct.map_or("—".into(), |p| format!("{p:+.3}")),
                r.tolerance,
                r.verdict.word()
            );
        }
        for r in c.rows.iter().filter(|r| r.gap.is_some()) {
            s += &format!("\n{} is a known gap, not scored: {}\n", r.metric, r.gap.unwrap_or_default());
        }
        s += &format!(
            "\nhpr's own rail exit (last guide off the rail): {} s; termination {}; {} steps.\n\n",
            num(c.hpr.hpr_rail_exit_time_s, 4),
            c.hpr.termination,
            c.hpr.steps
        );
    }
    s += include_str!("notes.md");
    s
}
