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

pub mod computed;
pub mod convert;
pub mod measure;
pub mod openrocket;
pub mod openrocket_compare;
pub mod openrocket_report;
pub mod outline;
pub mod real;
pub mod report;
pub mod rocketpy;
pub mod sources;

use std::path::{Path, PathBuf};

use serde::Serialize;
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

/// A case or variant that could not be compared, and why: a line of the report while the others
/// still fly.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Failure {
    /// The case.
    pub case: String,
    /// The variant, when the failure is of one variant and not of the whole case.
    pub variant: Option<String>,
    /// Why, naming the field or file.
    pub reason: String,
}

impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.variant {
            Some(v) => write!(f, "{} {}: not compared: {}", self.case, v, self.reason),
            None => write!(f, "{}: not compared: {}", self.case, self.reason),
        }
    }
}

/// Every comparison that could be made, and a line for each case or variant that could not.
#[derive(Clone, Debug, Default)]
pub struct Run {
    /// The comparisons, in case and variant order.
    pub comparisons: Vec<report::Comparison>,
    /// What could not be compared.
    pub failures: Vec<Failure>,
}

/// The names of the `<case>_inputs.json` files in `dir`, sorted.
pub fn input_files(dir: &Path) -> Result<Vec<PathBuf>, ValidateError> {
    let read_err = |e: std::io::Error| ValidateError::Read { path: dir.display().to_string(), reason: e.to_string() };
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .map_err(read_err)?
        .filter_map(|e| e.ok().and_then(|e| e.file_name().into_string().ok()))
        .filter(|n| n.ends_with("_inputs.json"))
        .collect();
    names.sort();
    Ok(names.into_iter().map(|n| dir.join(n)).collect())
}

/// Every `<case>_inputs.json` of `dir` that reads, in name order, and a failure naming each that
/// does not, so that one bad case does not stop the others.
pub(crate) fn load_cases(dir: &Path) -> Result<(Vec<rocketpy::Case>, Vec<Failure>), ValidateError> {
    let mut cases = Vec::new();
    let mut failures = Vec::new();
    for path in input_files(dir)? {
        match rocketpy::Case::load(&path) {
            Ok(c) => cases.push(c),
            Err(e) => failures.push(Failure { case: case_name(&path), variant: None, reason: e.to_string() }),
        }
    }
    Ok((cases, failures))
}

/// The case name of an inputs file (`calisto` for `calisto_inputs.json`).
pub fn case_name(path: &Path) -> String {
    let file = path.file_name().and_then(|n| n.to_str()).unwrap_or_default();
    file.strip_suffix("_inputs.json").unwrap_or(file).to_string()
}

/// Every case in `dir` (sorted by name) with the variants found beside it (sorted).
pub fn discover(dir: &Path) -> Result<Vec<CaseVariants>, ValidateError> {
    let (found, failures) = discover_all(dir)?;
    match failures.into_iter().next() {
        Some(f) => Err(ValidateError::Read { path: f.case, reason: f.reason }),
        None => Ok(found),
    }
}

/// A case with the variants found beside it.
pub type CaseVariants = (rocketpy::Case, Vec<VariantFile>);

/// Every case in `dir` that reads, with its variants, and a failure for each that does not.
pub fn discover_all(dir: &Path) -> Result<(Vec<CaseVariants>, Vec<Failure>), ValidateError> {
    let read_err = |e: std::io::Error| ValidateError::Read { path: dir.display().to_string(), reason: e.to_string() };
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .map_err(read_err)?
        .filter_map(|e| e.ok().and_then(|e| e.file_name().into_string().ok()))
        .collect();
    names.sort();
    let mut out = Vec::new();
    let mut failures = Vec::new();
    for n in names.iter().filter(|n| n.ends_with("_inputs.json")) {
        let case = match rocketpy::Case::load(&dir.join(n)) {
            Ok(c) => c,
            Err(e) => {
                failures.push(Failure { case: case_name(&dir.join(n)), variant: None, reason: e.to_string() });
                continue;
            }
        };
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
    Ok((out, failures))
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
/// written there as `<case>_<variant>.flight.json`, the JSON `hpr fly` reads. The first case or
/// variant that cannot be compared is the error (`run_report` gives every one as a line).
pub fn run_dir_dumping(dir: &Path, dump: Option<&Path>) -> Result<Vec<report::Comparison>, ValidateError> {
    let run = run_report(dir, dump)?;
    match run.failures.into_iter().next() {
        Some(f) => Err(ValidateError::Build { reason: f.to_string() }),
        None => Ok(run.comparisons),
    }
}

/// Writes a converted flight to `dir` as `<case>_<variant>.flight.json`, the JSON `hpr fly` reads.
pub(crate) fn write_flight(
    dir: &Path,
    case: &str,
    variant: &str,
    flight: &impl Serialize,
) -> Result<(), ValidateError> {
    let path = dir.join(format!("{case}_{variant}.flight.json"));
    let write_err = |reason: String| ValidateError::Read { path: path.display().to_string(), reason };
    let json = serde_json::to_string_pretty(flight).map_err(|e| write_err(e.to_string()))?;
    std::fs::write(&path, json + "\n").map_err(|e| write_err(format!("cannot write: {e}")))
}

/// Every comparison that can be made of the cases in `dir`, and a failure line for each case or
/// variant that cannot (a field with no hpr form, a file missing, a flight that fails), so that
/// one bad case does not stop the others.
pub fn run_report(dir: &Path, dump: Option<&Path>) -> Result<Run, ValidateError> {
    let (cases, mut failures) = discover_all(dir)?;
    let mut out = Vec::new();
    for (case, variants) in cases {
        for v in &variants {
            let (c, converted) = match compare_converted(&case, v) {
                Ok(x) => x,
                Err(e) => {
                    failures.push(Failure {
                        case: case.name.clone(),
                        variant: Some(v.variant.clone()),
                        reason: e.to_string(),
                    });
                    continue;
                }
            };
            if let Some(d) = dump {
                write_flight(d, &case.name, &v.variant, &converted.flight)?;
            }
            out.push(c);
        }
    }
    failures.sort_by(|a, b| (&a.case, &a.variant).cmp(&(&b.case, &b.variant)));
    Ok(Run { comparisons: out, failures })
}
