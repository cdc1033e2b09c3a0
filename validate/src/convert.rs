//! Every flight a folder of cases describes, converted and written without flying
//! (`hpr-validate convert --cases DIR --out OUT [--drag computed]`): each case's drag variants on
//! each environment its inputs declare, or hpr's computed aerodynamics on each environment, as
//! `<case>_<variant>.flight.json`, whether or not RocketPy's results for it are beside the
//! inputs. What the side-by-side timing and a user's own runs fly on a folder of new cases; the
//! whole-flight comparison (`rocketpy --dump-flights`) writes only the flights it compares.

use std::path::Path;

use crate::rocketpy::DragVariant;
use crate::{Failure, ValidateError};

/// Which drag the written flights fly.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Drag {
    /// Each drag variant the inputs declare (`a`: the shipped drag, `b`: C_D 0.5), variant
    /// `<drag>_<environment>`.
    Declared,
    /// hpr's computed aerodynamics in place of the declared drag, variant
    /// `computed_<environment>`.
    Computed,
}

/// Converts every case in `dir` and writes each flight to `out`; returns the variants written
/// (`<case>_<variant>`, in order) and a failure naming the field for each case or variant that
/// cannot be converted, so that one bad case does not stop the others.
pub fn run(dir: &Path, drag: Drag, out: &Path) -> Result<(Vec<String>, Vec<Failure>), ValidateError> {
    let mut written = Vec::new();
    let (cases, mut failures) = crate::load_cases(dir)?;
    for case in &cases {
        let name = &case.name;
        let drags: Vec<(String, Option<DragVariant>)> = match drag {
            Drag::Declared => case.drag_keys().into_iter().map(|k| (k.clone(), DragVariant::from_key(&k))).collect(),
            Drag::Computed => vec![("computed".to_string(), Some(DragVariant::A))],
        };
        let environments = case.environment_keys();
        if drags.is_empty() || environments.is_empty() {
            failures.push(Failure {
                case: name.clone(),
                variant: None,
                reason: "drag_variants and environments: the inputs declare no flight".into(),
            });
            continue;
        }
        for (label, d) in &drags {
            for env in &environments {
                let variant = format!("{label}_{env}");
                let converted = match d {
                    Some(d) => case.convert(*d, env),
                    None => Err(ValidateError::Field {
                        case: name.clone(),
                        field: format!("drag_variants.{label}"),
                        reason: "not a drag variant hpr knows (a: the shipped drag, b: C_D 0.5)".into(),
                    }),
                };
                let written_one = converted.and_then(|mut c| {
                    if drag == Drag::Computed {
                        crate::computed::on_computed_aerodynamics(&mut c);
                    }
                    crate::write_flight(out, name, &variant, &c.flight)
                });
                match written_one {
                    Ok(()) => written.push(format!("{name}_{variant}")),
                    Err(e) => {
                        failures.push(Failure { case: name.clone(), variant: Some(variant), reason: e.to_string() })
                    }
                }
            }
        }
    }
    Ok((written, failures))
}
