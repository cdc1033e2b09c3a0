//! The three validation pages in `docs/` are the reports `hpr-validate` prints with `--markdown`
//! on the reference data; each test fails when its committed page differs from the report, as
//! `service/tests/openapi_sync.rs` does for `api/openapi.yaml`. Without them a changed flight or
//! a new paragraph of `validate/src/notes.md` left the page quoting numbers no run gives.
//! `HPR_UPDATE_DOCS=1 cargo test --release -p hpr-validate --test docs_in_sync` rewrites them.
//!
//! The pages are built from the reference folder (`HPR_REFERENCE_DIR`, `../shared/reference` by
//! default): a folder with other cases gives other pages, and these tests say so.

use std::path::{Path, PathBuf};

use hpr_validate::real::{self, DragSource};

fn reference() -> PathBuf {
    let root = std::env::var_os("HPR_REFERENCE_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../shared/reference")));
    assert!(root.is_dir(), "reference data missing: {} is not a directory; set HPR_REFERENCE_DIR", root.display());
    root
}

fn page(name: &str) -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../docs")).join(name)
}

/// Compares the committed page with the report, rewriting it first under `HPR_UPDATE_DOCS=1`.
/// The message names the first line that differs, so that a failure says what moved.
fn check(path: &Path, generated: &str, command: &str) {
    if std::env::var_os("HPR_UPDATE_DOCS").is_some_and(|v| v == "1") {
        std::fs::write(path, generated).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    }
    let committed = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    if committed == generated {
        return;
    }
    let (n, old, new) = committed
        .lines()
        .map(Some)
        .chain(std::iter::repeat(None))
        .zip(generated.lines().map(Some).chain(std::iter::repeat(None)))
        .take(committed.lines().count().max(generated.lines().count()) + 1)
        .enumerate()
        .find(|(_, (a, b))| a != b)
        .map(|(i, (a, b))| (i + 1, a.unwrap_or("(end of page)"), b.unwrap_or("(end of report)")))
        .unwrap_or((0, "(the same lines)", "(a different ending)"));
    panic!(
        "{} is not the report `{command}` prints on {}: line {n} reads\n  {old}\nwhere the report has\n  {new}\n\
         Regenerate it with `HPR_UPDATE_DOCS=1 cargo test --release -p hpr-validate --test docs_in_sync` \
         (or the command above, from the repository root).",
        path.display(),
        reference().display()
    );
}

/// `docs/validation.md`: the whole-flight comparison with RocketPy on `rocketpy/cases`.
#[test]
fn regress_docs_validation_md_is_the_report() {
    let cases = reference().join("rocketpy/cases");
    let run = hpr_validate::run_report(&cases, None).unwrap_or_else(|e| panic!("the comparison failed: {e}"));
    assert!(run.failures.is_empty(), "cases that could not be compared: {:?}", run.failures);
    let generated = hpr_validate::report::markdown(&run.comparisons);
    check(&page("validation.md"), &generated, "hpr-validate rocketpy --cases DIR --markdown");
}

/// `docs/real-flights.md`: the real flights on the shipped and the computed drag.
#[test]
fn regress_docs_real_flights_md_is_the_report() {
    let cases = reference().join("rocketpy/realflights/cases");
    let (rows, failures) = real::run(&cases, &[DragSource::Shipped, DragSource::Computed])
        .unwrap_or_else(|e| panic!("the real flights failed: {e}"));
    assert!(failures.is_empty(), "cases that could not be flown: {failures:?}");
    let generated = real::markdown(&rows, &failures);
    check(&page("real-flights.md"), &generated, "hpr-validate real-flights --cases DIR --computed-drag --markdown");
}

/// `docs/validation-openrocket.md`: OpenRocket's example designs.
#[test]
fn regress_docs_validation_openrocket_md_is_the_report() {
    let dir = reference().join("openrocket");
    let all = hpr_validate::openrocket_compare::run_dir(&dir).unwrap_or_else(|e| panic!("the comparison failed: {e}"));
    let generated = hpr_validate::openrocket_report::markdown(&all);
    check(&page("validation-openrocket.md"), &generated, "hpr-validate openrocket --cases DIR --markdown");
}
