//! hpr-validate: whole flights of hpr against RocketPy 1.13.0's own flights of its example
//! rockets (spec, "Whole flights against RocketPy"; `docs/validation.md`; ADR 0011).
//!
//! For every `<case>_inputs.json` in a directory, [`rocketpy::Case`] converts RocketPy's
//! description into an hpr flight, reading the motor and drag files it names relative to the
//! directory's parent and checking them against what RocketPy flew ([`sources`]); every `<case>_<drag>_<wind>.json` beside it names a variant
//! (drag `a` or `b`, a wind of the case's `environments`) and holds RocketPy's results;
//! [`measure::fly`] flies the variant and measures it as RocketPy measures, and
//! [`report::compare`] puts each metric beside RocketPy's with its tolerance.
#![warn(missing_docs)]

pub mod measure;
pub mod report;
pub mod rocketpy;
pub mod sources;

use std::path::{Path, PathBuf};

use serde_json::Value;

/// Why a comparison could not be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ValidateError {
    /// A file could not be read or parsed.
    #[error("{path}: {reason}")]
    Read {
        /// The file.
        path: String,
        /// Why.
        reason: String,
    },
    /// A field of a case is missing or has no hpr form.
    #[error("{case}: {field}: {reason}")]
    Field {
        /// The case.
        case: String,
        /// The field (a JSON pointer or a dotted path).
        field: String,
        /// Why.
        reason: String,
    },
    /// A file the case names does not give the curve or table RocketPy flew.
    #[error("{case}: {file}: {reason}")]
    CrossCheck {
        /// The case.
        case: String,
        /// The file.
        file: String,
        /// How it differs.
        reason: String,
    },
    /// The converted flight was refused by hpr.
    #[error("the converted flight does not build: {reason}")]
    Build {
        /// hpr's reason.
        reason: String,
    },
    /// The flight failed.
    #[error("the flight failed: {reason}")]
    Flight {
        /// hpr's reason.
        reason: String,
    },
}

/// One variant found beside a case: its name (`b_calm`) and its results file.
#[derive(Clone, Debug)]
pub struct VariantFile {
    /// `<drag>_<wind>`.
    pub variant: String,
    /// The results file.
    pub path: PathBuf,
}

/// Every case in `dir` (sorted by name) with the variants found beside it (sorted).
pub fn discover(dir: &Path) -> Result<Vec<(rocketpy::Case, Vec<VariantFile>)>, ValidateError> {
    let read_err = |e: std::io::Error| ValidateError::Read { path: dir.display().to_string(), reason: e.to_string() };
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .map_err(read_err)?
        .filter_map(|e| e.ok().and_then(|e| e.file_name().into_string().ok()))
        .collect();
    names.sort();
    let mut out = Vec::new();
    for n in names.iter().filter(|n| n.ends_with("_inputs.json")) {
        let case = rocketpy::Case::load(&dir.join(n))?;
        let prefix = format!("{}_", case.name);
        let mut variants = Vec::new();
        for f in &names {
            let Some(v) = f.strip_prefix(&prefix).and_then(|r| r.strip_suffix(".json")) else { continue };
            if v == "inputs" {
                continue;
            }
            // A variant is `<drag>_<wind>` with a known drag letter; other files (a trajectory,
            // a Monte Carlo summary) are not flights to compare.
            let Some((d, _)) = v.split_once('_') else { continue };
            if rocketpy::DragVariant::from_key(d).is_none() {
                continue;
            }
            variants.push(VariantFile { variant: v.to_string(), path: dir.join(f) });
        }
        out.push((case, variants));
    }
    Ok(out)
}

/// Flies one variant of a case and compares it with RocketPy's results.
pub fn compare_variant(case: &rocketpy::Case, v: &VariantFile) -> Result<report::Comparison, ValidateError> {
    compare_converted(case, v).map(|(c, _)| c)
}

/// The drag and wind of a variant (`b_calm`).
fn split_variant(case: &rocketpy::Case, v: &VariantFile) -> Result<(rocketpy::DragVariant, String), ValidateError> {
    let (d, wind) = v.variant.split_once('_').unwrap_or((&v.variant, "calm"));
    let drag = rocketpy::DragVariant::from_key(d).ok_or_else(|| ValidateError::Field {
        case: case.name.clone(),
        field: "variant".into(),
        reason: format!("unknown drag {d:?}"),
    })?;
    Ok((drag, wind.to_string()))
}

/// Converts, flies and compares one variant, and gives the converted flight with the comparison.
pub fn compare_converted(
    case: &rocketpy::Case,
    v: &VariantFile,
) -> Result<(report::Comparison, rocketpy::Converted), ValidateError> {
    let text = std::fs::read_to_string(&v.path)
        .map_err(|e| ValidateError::Read { path: v.path.display().to_string(), reason: e.to_string() })?;
    let results: Value = serde_json::from_str(&text)
        .map_err(|e| ValidateError::Read { path: v.path.display().to_string(), reason: format!("not JSON: {e}") })?;
    let (drag, wind) = split_variant(case, v)?;
    let converted = case.convert(drag, &wind)?;
    let measured = measure::fly(&converted)?;
    let mut c = report::compare(&case.name, &v.variant, &wind, &results, &measured);
    c.inputs = converted.inputs.clone();
    Ok((c, converted))
}

/// Every comparison of every case in `dir`, in order.
pub fn run_dir(dir: &Path) -> Result<Vec<report::Comparison>, ValidateError> {
    run_dir_dumping(dir, None)
}

/// Every comparison of every case in `dir`, in order; with `dump`, each converted flight is also
/// written there as `<case>_<variant>.flight.json`, the JSON `hpr fly` reads.
pub fn run_dir_dumping(dir: &Path, dump: Option<&Path>) -> Result<Vec<report::Comparison>, ValidateError> {
    let mut out = Vec::new();
    for (case, variants) in discover(dir)? {
        for v in &variants {
            let (c, converted) = compare_converted(&case, v).map_err(|e| match e {
                ValidateError::Build { reason } => {
                    ValidateError::Build { reason: format!("{} {}: {reason}", case.name, v.variant) }
                }
                ValidateError::Flight { reason } => {
                    ValidateError::Flight { reason: format!("{} {}: {reason}", case.name, v.variant) }
                }
                other => other,
            })?;
            if let Some(d) = dump {
                let path = d.join(format!("{}_{}.flight.json", case.name, v.variant));
                let write_err = |reason: String| ValidateError::Read { path: path.display().to_string(), reason };
                let json = serde_json::to_string_pretty(&converted.flight).map_err(|e| write_err(e.to_string()))?;
                std::fs::write(&path, json + "\n").map_err(|e| write_err(format!("cannot write: {e}")))?;
            }
            out.push(c);
        }
    }
    Ok(out)
}
