//! hpr on its own aerodynamics against RocketPy on the drag each example ships
//! (`hpr-validate rocketpy --cases DIR --drag computed`): every case and environment converted as
//! the whole-flight comparison converts it ([`crate::rocketpy`], variant `a`), then flown with
//! its declared drag removed and the computed normal force, so that hpr computes both from the
//! geometry the converter built; its apogee beside RocketPy's with the shipped drag
//! (`<case>_a_<env>.json`) and beside the measured apogee where the folder has a flight log
//! (`measured_data_summary.json`). Reported, not scored: the two drags differ, and how much is
//! the point (docs/validation.md).

use std::path::Path;

use hpr_service::wire::NormalForceSpec;
use serde::Serialize;
use serde_json::Value;

use crate::rocketpy::{Converted, DragVariant};
use crate::{Failure, ValidateError};

/// One case and environment.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Row {
    /// The case.
    pub case: String,
    /// The environment.
    pub environment: String,
    /// hpr's apogee on its computed aerodynamics, m above the ground (RocketPy's measure).
    pub hpr_computed_apogee_m_agl: f64,
    /// RocketPy's on the drag the example ships.
    pub rocketpy_shipped_apogee_m_agl: Option<f64>,
    /// The measured apogee, where the folder has one for the case.
    pub measured_apogee_m_agl: Option<f64>,
}

impl Row {
    /// (hpr − RocketPy)/RocketPy, percent.
    pub fn vs_rocketpy_pct(&self) -> Option<f64> {
        self.rocketpy_shipped_apogee_m_agl.map(|r| 100.0 * (self.hpr_computed_apogee_m_agl - r) / r)
    }
    /// (hpr − measured)/measured, percent.
    pub fn vs_measured_pct(&self) -> Option<f64> {
        self.measured_apogee_m_agl.map(|m| 100.0 * (self.hpr_computed_apogee_m_agl - m) / m)
    }
    /// RocketPy's (on the shipped drag) − measured, over measured, percent.
    pub fn rocketpy_vs_measured_pct(&self) -> Option<f64> {
        match (self.rocketpy_shipped_apogee_m_agl, self.measured_apogee_m_agl) {
            (Some(r), Some(m)) => Some(100.0 * (r - m) / m),
            _ => None,
        }
    }
}

/// The converted flight with its declared drag taken away and the computed normal force, so that
/// hpr computes both from the geometry the converter built.
pub fn on_computed_aerodynamics(converted: &mut Converted) {
    let aero = &mut converted.flight.rocket.aerodynamics;
    aero.power_off_drag = None;
    aero.power_on_drag = None;
    aero.normal_force = NormalForceSpec::Computed;
}

fn rocketpy_apogee(dir: &Path, case: &str, env: &str) -> Option<f64> {
    let text = std::fs::read_to_string(dir.join(format!("{case}_a_{env}.json"))).ok()?;
    serde_json::from_str::<Value>(&text).ok()?.get("apogee_m_agl")?.as_f64()
}

/// Every case and environment of `dir` flown on hpr's computed aerodynamics, and a failure line
/// for each that cannot be. `hpr-validate convert --drag computed` writes the same flights.
pub fn run(dir: &Path) -> Result<(Vec<Row>, Vec<Failure>), ValidateError> {
    let measured = if dir.join(crate::real::MEASURED_FILE).exists() { crate::real::measured(dir)? } else { Vec::new() };
    let mut rows = Vec::new();
    let (cases, mut failures) = crate::load_cases(dir)?;
    for case in &cases {
        let name = &case.name;
        for env in case.environment_keys() {
            let flown = case.convert(DragVariant::A, &env).and_then(|mut converted| {
                on_computed_aerodynamics(&mut converted);
                crate::measure::fly(&converted)?
                    .apogee_agl_m
                    .ok_or_else(|| ValidateError::Flight { reason: "no apogee".into() })
            });
            match flown {
                Ok(apogee) => rows.push(Row {
                    case: name.clone(),
                    environment: env.clone(),
                    hpr_computed_apogee_m_agl: apogee,
                    rocketpy_shipped_apogee_m_agl: rocketpy_apogee(dir, name, &env),
                    measured_apogee_m_agl: measured.iter().find(|(c, _)| c == name).map(|x| x.1),
                }),
                Err(e) => failures.push(Failure {
                    case: name.clone(),
                    variant: Some(format!("a_{env} (computed aerodynamics)")),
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

/// The rows as a Markdown table.
pub fn markdown(rows: &[Row], failures: &[Failure]) -> String {
    let mut out = String::from(
        "| case | environment | hpr, computed (m) | RocketPy, shipped drag (m) | hpr vs RocketPy | measured (m) | hpr vs measured | RocketPy vs measured |\n|---|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        out.push_str(&format!(
            "| {} | {} | {:.1} | {} | {} | {} | {} | {} |\n",
            r.case,
            r.environment,
            r.hpr_computed_apogee_m_agl,
            m(r.rocketpy_shipped_apogee_m_agl),
            pct(r.vs_rocketpy_pct()),
            m(r.measured_apogee_m_agl),
            pct(r.vs_measured_pct()),
            pct(r.rocketpy_vs_measured_pct())
        ));
    }
    for f in failures {
        out.push_str(&format!("\nnot flown: {f}\n"));
    }
    out
}
