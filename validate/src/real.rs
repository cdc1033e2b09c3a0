//! Real flights: hpr's apogee against what measured rockets did and against RocketPy's on the
//! same inputs (`hpr-validate real-flights --cases DIR`, `docs/real-flights.md`).
//!
//! For every case of the folder that `measured_data_summary.json` gives a measured apogee, the
//! case is converted as the whole-flight comparison converts it ([`crate::rocketpy`]) with the
//! example's shipped drag (variant `a`) on the day's weather where the case carries one (its
//! `real` environment, flown as hpr's table atmosphere and wind) or on ISA without wind (its
//! `calm` one) otherwise, and flown; RocketPy's apogee for the same inputs is its results file
//! `<case>_a_<environment>.json`. A case that cannot be converted or flown is a failure line and
//! the others still fly.
//!
//! The drag hpr flies is a [`DragSource`]: the example's shipped curve, or hpr's own drag computed
//! from the geometry in the inputs (the same converted flight with its declared drag removed, so
//! that the wire computes it; refused with the wire's reason where the build cannot).

use std::path::Path;

use serde::Serialize;
use serde_json::Value;

use crate::rocketpy::{Case, DragVariant, Weather};
use crate::{Failure, ValidateError};

/// The measured apogees' file in a cases folder.
pub const MEASURED_FILE: &str = "measured_data_summary.json";

/// Which drag hpr flies.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum DragSource {
    /// The example's own drag curve (RocketPy's variant `a`).
    Shipped,
    /// hpr's drag computed from the rocket's geometry.
    Computed,
}

impl DragSource {
    /// The word used in the tables.
    pub fn word(self) -> &'static str {
        match self {
            DragSource::Shipped => "shipped",
            DragSource::Computed => "computed",
        }
    }
}

/// One case: the three apogees, m above the ground.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Row {
    /// The case.
    pub case: String,
    /// The air flown: `real` (the day's weather) or `isa` (no weather in the case).
    pub weather: Weather,
    /// The drag hpr flew.
    pub drag: DragSource,
    /// The measured apogee.
    pub measured_apogee_m_agl: f64,
    /// RocketPy's, on the same inputs (`None` where the folder has no results for them).
    pub rocketpy_apogee_m_agl: Option<f64>,
    /// hpr's.
    pub hpr_apogee_m_agl: Option<f64>,
}

impl Row {
    /// (code − measured)/measured, percent.
    fn err_pct(code: Option<f64>, measured: f64) -> Option<f64> {
        code.map(|c| 100.0 * (c - measured) / measured)
    }
    /// hpr's error against the measurement, percent.
    pub fn hpr_err_pct(&self) -> Option<f64> {
        Self::err_pct(self.hpr_apogee_m_agl, self.measured_apogee_m_agl)
    }
    /// RocketPy's error against the measurement, percent.
    pub fn rocketpy_err_pct(&self) -> Option<f64> {
        Self::err_pct(self.rocketpy_apogee_m_agl, self.measured_apogee_m_agl)
    }
    /// (hpr − RocketPy)/RocketPy, percent.
    pub fn hpr_vs_rocketpy_pct(&self) -> Option<f64> {
        match (self.hpr_apogee_m_agl, self.rocketpy_apogee_m_agl) {
            (Some(h), Some(r)) => Some(100.0 * (h - r) / r),
            _ => None,
        }
    }
}

/// The mean and worst of a set of absolute errors, percent, and where the worst is.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Errors {
    /// How many cases.
    pub cases: usize,
    /// Mean of |error|, percent.
    pub mean_abs_pct: f64,
    /// Largest |error|, percent (signed as found).
    pub worst_pct: f64,
    /// Its case.
    pub worst_case: String,
}

fn errors(rows: &[&Row], pick: impl Fn(&Row) -> Option<f64>) -> Option<Errors> {
    let v: Vec<(f64, &str)> = rows.iter().filter_map(|r| Some((pick(r)?, r.case.as_str()))).collect();
    let (worst, case) = v.iter().copied().max_by(|a, b| a.0.abs().total_cmp(&b.0.abs()))?;
    Some(Errors {
        cases: v.len(),
        mean_abs_pct: v.iter().map(|x| x.0.abs()).sum::<f64>() / v.len() as f64,
        worst_pct: worst,
        worst_case: case.to_string(),
    })
}

/// The summary of one drag source's rows.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Summary {
    /// The drag.
    pub drag: DragSource,
    /// hpr against the measurements, over the cases both codes flew.
    pub hpr: Option<Errors>,
    /// RocketPy against the measurements, over the same cases.
    pub rocketpy: Option<Errors>,
    /// hpr against RocketPy.
    pub hpr_vs_rocketpy: Option<Errors>,
}

/// The summaries, one per drag source present in `rows`. Each compares the two codes over the
/// cases both flew, so the means are of the same cases.
pub fn summaries(rows: &[Row]) -> Vec<Summary> {
    let mut out = Vec::new();
    for drag in [DragSource::Shipped, DragSource::Computed] {
        let both: Vec<&Row> = rows
            .iter()
            .filter(|r| r.drag == drag && r.hpr_apogee_m_agl.is_some() && r.rocketpy_apogee_m_agl.is_some())
            .collect();
        if rows.iter().all(|r| r.drag != drag) {
            continue;
        }
        out.push(Summary {
            drag,
            hpr: errors(&both, Row::hpr_err_pct),
            rocketpy: errors(&both, Row::rocketpy_err_pct),
            hpr_vs_rocketpy: errors(&both, Row::hpr_vs_rocketpy_pct),
        });
    }
    out
}

/// The measured apogee of each case in `dir`'s [`MEASURED_FILE`], by case name.
pub fn measured(dir: &Path) -> Result<Vec<(String, f64)>, ValidateError> {
    let path = dir.join(MEASURED_FILE);
    let text = std::fs::read_to_string(&path)
        .map_err(|e| ValidateError::Read { path: path.display().to_string(), reason: e.to_string() })?;
    let doc: Value = serde_json::from_str(&text)
        .map_err(|e| ValidateError::Read { path: path.display().to_string(), reason: format!("not JSON: {e}") })?;
    let obj = doc.as_object().ok_or_else(|| ValidateError::Read {
        path: path.display().to_string(),
        reason: "not an object of cases".into(),
    })?;
    Ok(obj.iter().filter_map(|(k, v)| Some((k.clone(), v.get("measured_apogee_m_agl")?.as_f64()?))).collect())
}

/// The environment a case's real-flight row flies: `real` where it has one, else `calm`.
fn environment_of(case: &Case) -> Option<&'static str> {
    let keys = case.environment_keys();
    ["real", "calm"].into_iter().find(|k| keys.iter().any(|x| x == k))
}

/// RocketPy's apogee for the case's variant `a` on `env`, from its results file beside the case.
fn rocketpy_apogee(dir: &Path, case: &str, env: &str) -> Option<f64> {
    let text = std::fs::read_to_string(dir.join(format!("{case}_a_{env}.json"))).ok()?;
    serde_json::from_str::<Value>(&text).ok()?.get("apogee_m_agl")?.as_f64()
}

/// Converts and flies one case with one drag source.
fn fly(case: &Case, env: &str, drag: DragSource) -> Result<(Weather, f64), ValidateError> {
    let mut converted = case.convert(DragVariant::A, env)?;
    if drag == DragSource::Computed {
        // No declared drag: the wire computes it from the geometry the converter put on it
        // (refused, with the wire's reason, where the build has no computed drag).
        let aero = &mut converted.flight.rocket.aerodynamics;
        aero.power_off_drag = None;
        aero.power_on_drag = None;
    }
    let m = crate::measure::fly(&converted)?;
    let apogee = m.apogee_agl_m.ok_or_else(|| ValidateError::Flight { reason: "no apogee".into() })?;
    Ok((converted.weather, apogee))
}

/// Every row of the cases in `dir` that have a measured apogee, for each drag source, and a
/// failure line for each case that cannot be flown.
pub fn run(dir: &Path, drags: &[DragSource]) -> Result<(Vec<Row>, Vec<Failure>), ValidateError> {
    let measured = measured(dir)?;
    let mut rows = Vec::new();
    let mut failures = Vec::new();
    for path in crate::input_files(dir)? {
        let name = crate::case_name(&path);
        let Some(&(_, apogee)) = measured.iter().find(|(c, _)| *c == name) else { continue };
        let case = match Case::load(&path) {
            Ok(c) => c,
            Err(e) => {
                failures.push(Failure { case: name, variant: None, reason: e.to_string() });
                continue;
            }
        };
        let Some(env) = environment_of(&case) else {
            failures.push(Failure {
                case: name,
                variant: None,
                reason: "environments: neither a `real` nor a `calm` environment".into(),
            });
            continue;
        };
        for &drag in drags {
            match fly(&case, env, drag) {
                Ok((weather, hpr)) => rows.push(Row {
                    case: name.clone(),
                    weather,
                    drag,
                    measured_apogee_m_agl: apogee,
                    rocketpy_apogee_m_agl: rocketpy_apogee(dir, &name, env),
                    hpr_apogee_m_agl: Some(hpr),
                }),
                Err(e) => failures.push(Failure {
                    case: name.clone(),
                    variant: Some(format!("a_{env} ({} drag)", drag.word())),
                    reason: e.to_string(),
                }),
            }
        }
    }
    Ok((rows, failures))
}

fn pct(v: Option<f64>) -> String {
    v.map_or("—".into(), |x| format!("{x:+.2}%"))
}

fn m(v: Option<f64>) -> String {
    v.map_or("—".into(), |x| format!("{x:.1}"))
}

fn weather_word(w: Weather) -> &'static str {
    match w {
        Weather::Real => "real",
        Weather::Isa => "ISA (no weather in the case)",
    }
}

/// The table of rows and the summaries, in Markdown.
pub fn markdown_table(rows: &[Row], failures: &[Failure]) -> String {
    let mut s = String::from(
        "| case | weather | drag | measured (m AGL) | RocketPy (m AGL) | hpr (m AGL) | RocketPy − measured | hpr − measured | hpr − RocketPy |\n|---|---|---|---:|---:|---:|---:|---:|---:|\n",
    );
    for r in rows {
        s += &format!(
            "| {} | {} | {} | {:.1} | {} | {} | {} | {} | {} |\n",
            r.case,
            weather_word(r.weather),
            r.drag.word(),
            r.measured_apogee_m_agl,
            m(r.rocketpy_apogee_m_agl),
            m(r.hpr_apogee_m_agl),
            pct(r.rocketpy_err_pct()),
            pct(r.hpr_err_pct()),
            pct(r.hpr_vs_rocketpy_pct()),
        );
    }
    s += "\n";
    for sm in summaries(rows) {
        let line = |what: &str, e: &Option<Errors>| match e {
            Some(e) => format!(
                "- {what}: mean absolute {:.2}%, worst {:+.2}% ({}), over {} cases\n",
                e.mean_abs_pct, e.worst_pct, e.worst_case, e.cases
            ),
            None => format!("- {what}: no case\n"),
        };
        s += &format!("With the {} drag:\n\n", sm.drag.word());
        s += &line("hpr against the measurements", &sm.hpr);
        s += &line("RocketPy against the measurements", &sm.rocketpy);
        s += &line("hpr against RocketPy", &sm.hpr_vs_rocketpy);
        s += "\n";
    }
    for f in failures {
        s += &format!("- {f}\n");
    }
    s
}

/// The plain table.
pub fn plain_table(rows: &[Row], failures: &[Failure]) -> String {
    let mut s = format!(
        "{:<16} {:<8} {:<9} {:>10} {:>10} {:>10} {:>9} {:>9} {:>9}\n",
        "case", "weather", "drag", "measured", "RocketPy", "hpr", "RP−meas", "hpr−meas", "hpr−RP"
    );
    for r in rows {
        s += &format!(
            "{:<16} {:<8} {:<9} {:>10.1} {:>10} {:>10} {:>9} {:>9} {:>9}\n",
            r.case,
            match r.weather {
                Weather::Real => "real",
                Weather::Isa => "isa",
            },
            r.drag.word(),
            r.measured_apogee_m_agl,
            m(r.rocketpy_apogee_m_agl),
            m(r.hpr_apogee_m_agl),
            pct(r.rocketpy_err_pct()),
            pct(r.hpr_err_pct()),
            pct(r.hpr_vs_rocketpy_pct()),
        );
    }
    for sm in summaries(rows) {
        for (what, e) in [("hpr", &sm.hpr), ("RocketPy", &sm.rocketpy), ("hpr vs RocketPy", &sm.hpr_vs_rocketpy)] {
            if let Some(e) = e {
                s += &format!(
                    "{} drag, {what}: mean |error| {:.2}%, worst {:+.2}% ({}), {} cases\n",
                    sm.drag.word(),
                    e.mean_abs_pct,
                    e.worst_pct,
                    e.worst_case,
                    e.cases
                );
            }
        }
    }
    for f in failures {
        s += &format!("{f}\n");
    }
    s
}

/// `docs/real-flights.md`: how to regenerate it, the table, and the analysis kept in
/// `validate/src/real_notes.md`.
pub fn markdown(rows: &[Row], failures: &[Failure]) -> String {
    let mut s = String::from(
        "# Real flights: hpr against measured apogees and RocketPy\n\nGenerated by `hpr-validate`; regenerate from the repository root with\n\n```sh\ncargo run --release -p hpr-validate -- real-flights --cases ../shared/reference/rocketpy/realflights/cases --computed-drag --markdown > docs/real-flights.md\n```\n\nDo not edit the table by hand. The analysis after it is kept in `validate/src/real_notes.md` and printed with it. Errors are (code − measured)/measured; hpr − RocketPy is (hpr − RocketPy)/RocketPy.\n\n## The table\n\n",
    );
    s += &markdown_table(rows, failures);
    s += "\n";
    s += include_str!("real_notes.md");
    s
}
