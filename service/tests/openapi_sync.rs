//! `api/openapi.yaml` is the document utoipa generates from the code; this test fails when they
//! differ. `HPR_UPDATE_OPENAPI=1 cargo test -p hpr-service --test openapi_sync` rewrites it.

use std::path::PathBuf;

use serde_json::Value;

fn path() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../api/openapi.yaml"))
}

/// The committed file equals the generated document.
#[test]
fn regress_openapi_yaml_is_in_sync() {
    let generated = hpr_service::server::openapi::yaml();
    if std::env::var_os("HPR_UPDATE_OPENAPI").is_some_and(|v| v == "1") {
        std::fs::write(path(), &generated).unwrap();
    }
    let committed = std::fs::read_to_string(path())
        .unwrap_or_else(|e| panic!("{}: {e}; run with HPR_UPDATE_OPENAPI=1 to write it", path().display()));
    assert!(committed == generated, "api/openapi.yaml differs from the code's document: run `HPR_UPDATE_OPENAPI=1 cargo test -p hpr-service --test openapi_sync`");
}

/// The summary's schema lists exactly the fields a real summary has.
#[test]
fn regress_summary_schema_matches_summary() {
    let doc: Value = serde_json::to_value(hpr_service::server::openapi::spec()).unwrap();
    let props = doc["components"]["schemas"]["Summary"]["properties"].as_object().unwrap();
    let mut schema: Vec<&String> = props.keys().collect();
    let sim = hpr_service::examples::flight("hpr54-j").unwrap().build().unwrap();
    let summary = serde_json::to_value(hpr_service::stream::summary(&sim).unwrap()).unwrap();
    let mut real: Vec<&String> = summary.as_object().unwrap().keys().collect();
    schema.sort();
    real.sort();
    assert_eq!(schema, real);
}

/// Every error response of the API is documented with the one envelope.
#[test]
fn regress_errors_use_the_envelope() {
    let doc: Value = serde_json::to_value(hpr_service::server::openapi::spec()).unwrap();
    let mut n = 0;
    for (_, item) in doc["paths"].as_object().unwrap() {
        for (_, op) in item.as_object().unwrap() {
            for (code, resp) in op["responses"].as_object().unwrap() {
                if code.starts_with('4') || code.starts_with('5') {
                    let r = resp["content"]["application/json"]["schema"]["$ref"].as_str().unwrap_or("");
                    assert_eq!(r, "#/components/schemas/ErrorBody", "{code}");
                    n += 1;
                }
            }
        }
    }
    // 8 errors each for the three POSTs (400, 401, 408, 413, 415, 422, 429, 503), a 404 and a 503.
    assert_eq!(n, 26);
}
