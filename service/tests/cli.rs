//! The `hpr` command line: its NDJSON, its summary, and its errors (a message and a non-zero
//! exit, never a panic).

use std::process::Command;

fn hpr(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_hpr")).args(args).output().expect("runs")
}

#[test]
fn fly_an_example_prints_events_rows_and_a_summary_last() {
    let out = hpr(&["fly", "--example", "hpr98-l", "--rows-every", "1"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    let lines: Vec<serde_json::Value> = text.lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    let types: Vec<&str> = lines.iter().map(|l| l["type"].as_str().unwrap()).collect();
    assert_eq!(*types.last().unwrap(), "summary");
    assert_eq!(types.iter().filter(|t| **t == "summary").count(), 1);
    let events: Vec<&str> =
        lines.iter().filter(|l| l["type"] == "event").map(|l| l["event"].as_str().unwrap()).collect();
    assert_eq!(events.first(), Some(&"liftoff"));
    assert_eq!(events.last(), Some(&"ground_hit"));
    let summary = lines.last().unwrap();
    for key in [
        "termination",
        "apogee_agl_m",
        "apogee_time_s",
        "apogee_east_m",
        "apogee_north_m",
        "max_speed_m_s",
        "max_mach",
        "max_accel_m_s2",
        "max_accel_powered_m_s2",
        "rail_exit_time_s",
        "rail_exit_speed_m_s",
        "burnout_time_s",
        "impact_time_s",
        "impact_speed_m_s",
        "landing_east_m",
        "landing_north_m",
        "static_margin_cal",
    ] {
        assert!(!summary[key].is_null(), "summary lacks {key}");
    }
    assert_eq!(summary["termination"], "ground_hit");
    // Rows every second of a flight of impact_time seconds, plus the one at t = 0.
    let rows = types.iter().filter(|t| **t == "row").count();
    let impact = summary["impact_time_s"].as_f64().unwrap();
    assert_eq!(rows, impact.floor() as usize + 1);
    // The same input gives the same bytes.
    let again = hpr(&["fly", "--example", "hpr98-l", "--rows-every", "1"]);
    assert_eq!(text.as_bytes(), &again.stdout[..]);
}

#[test]
fn summary_format_and_example_listing() {
    let out = hpr(&["fly", "--example", "hpr54-j", "--format", "summary"]);
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["termination"], "ground_hit");
    let list = String::from_utf8(hpr(&["examples"]).stdout).unwrap();
    assert!(list.lines().any(|l| l.starts_with("hpr98-l\t")));
    let ex = hpr(&["example", "hpr54-j"]);
    let _: hpr_service::wire::Flight = serde_json::from_slice(&ex.stdout).unwrap();
}

#[test]
fn bad_input_is_a_message_and_a_nonzero_exit() {
    let dir = std::env::temp_dir().join(format!("hpr-cli-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(hpr_service::examples::text("hpr98-l").unwrap()).unwrap();
    v["rocket"]["components"][7]["span_m"] = serde_json::json!(-0.1);
    let path = dir.join("bad.json");
    std::fs::write(&path, v.to_string()).unwrap();
    let out = hpr(&["fly", path.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("rocket.components[7].span_m: must be > 0"), "{err}");

    std::fs::write(&path, "{not json").unwrap();
    let out = hpr(&["fly", path.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("invalid flight JSON"));

    let out = hpr(&["fly", "--example", "nope"]);
    assert_eq!(out.status.code(), Some(1));
    let out = hpr(&["fly", "--example", "hpr98-l", "--rows-every", "-1"]);
    assert!(!out.status.success());
    std::fs::remove_dir_all(&dir).ok();
}
