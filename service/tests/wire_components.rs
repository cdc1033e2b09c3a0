//! The airframe's component kinds on the wire: every kind parses, builds and serializes back
//! to the same description; unknown fields inside a component and bad values are refused with
//! the field's path.

use hpr_service::examples;
use hpr_service::wire::Flight;
use serde_json::{json, Value};

fn example() -> Value {
    serde_json::from_str(examples::text("hpr98-l").unwrap()).unwrap()
}

/// The example with every component kind and option the wire offers added to it.
fn every_kind() -> Value {
    let mut v = example();
    let c = v["rocket"]["components"].as_array_mut().unwrap();
    c[0]["finish"] = json!("polished");
    c[1]["finish"] = json!({"roughness_m": 3e-5});
    c.push(json!({"kind": "elliptical_fin_set", "station_m": 0.9, "count": 2, "root_chord_m": 0.08,
        "span_m": 0.03, "thickness_m": 0.002, "body_radius_m": 0.049, "cross_section": "rounded",
        "roll_deg": 45.0, "mass": {"mass_kg": 0.02}}));
    c.push(json!({"kind": "free_form_fin_set", "station_m": 1.2, "count": 3,
        "points_m": [[0.0, 0.0], [0.02, 0.03], [0.06, 0.03], [0.08, 0.0]], "thickness_m": 0.002,
        "body_radius_m": 0.049, "cross_section": "airfoil", "finish": "smooth", "mass": {"mass_kg": 0.03}}));
    c.push(json!({"kind": "tube_fin_set", "station_m": 2.1, "count": 6, "length_m": 0.1,
        "outer_radius_m": 0.02, "inner_radius_m": 0.019, "body_radius_m": 0.049, "mass": {"mass_kg": 0.05}}));
    c.push(json!({"kind": "launch_lug", "station_m": 1.0, "length_m": 0.05, "outer_diameter_m": 0.01,
        "inner_diameter_m": 0.008, "cd_override": 0.01}));
    c.push(json!({"kind": "transition", "station_m": 2.28, "length_m": 0.05, "fore_radius_m": 0.04,
        "aft_radius_m": 0.0, "shape": {"ogive_series": {"k": 0.5}}}));
    c[5]["height_m"] = json!(0.012);
    v["rocket"]["aerodynamics"]["drag_factor"] = json!(1.1);
    v["rocket"]["aerodynamics"]["normal_force"] = json!("none");
    v
}

fn build_err(v: Value) -> String {
    let f: Flight = serde_json::from_value(v).expect("parses");
    f.build().expect_err("must be refused").to_string()
}

/// Every kind parses, builds, and serializes back to a document that parses to the same flight.
#[test]
fn regress_every_component_kind_builds_and_round_trips() {
    let f: Flight = serde_json::from_value(every_kind()).expect("parses");
    f.build().expect("builds");
    let again: Flight = serde_json::from_str(&serde_json::to_string(&f).unwrap()).unwrap();
    assert_eq!(f, again);
}

/// A component's unknown field is refused by the parser, naming it.
#[test]
fn regress_unknown_component_field_is_refused() {
    let mut v = example();
    v["rocket"]["components"][7]["colour"] = json!("red");
    let e = serde_json::from_value::<Flight>(v).unwrap_err().to_string();
    assert!(e.contains("unknown field `colour`"), "{e}");
}

/// The new fields' values are checked with their paths.
#[test]
fn regress_component_errors_name_the_field() {
    let mut v = every_kind();
    v["rocket"]["components"][10]["points_m"] = json!([[0.0, 0.0], [0.1, 0.1], [0.0, 0.1], [0.1, 0.0]]);
    let e = build_err(v);
    assert!(e.starts_with("rocket.components[10].points_m: the outline crosses itself"), "{e}");

    let mut v = every_kind();
    v["rocket"]["components"][11]["inner_radius_m"] = json!(0.02);
    assert_eq!(build_err(v), "rocket.components[11].inner_radius_m: must be below the outer radius");

    let mut v = every_kind();
    v["rocket"]["components"][1]["finish"] = json!({"roughness_m": -1.0});
    assert_eq!(build_err(v), "rocket.components[1].finish: roughness must be finite and >= 0");

    let mut v = every_kind();
    v["rocket"]["components"][13]["shape"] = json!({"ogive_series": {"k": 1.5}});
    assert_eq!(build_err(v), "rocket.components[13].shape.k: must be in [0, 1]");

    let mut v = every_kind();
    v["rocket"]["aerodynamics"]["drag_factor"] = json!(0.0);
    assert_eq!(build_err(v), "rocket.aerodynamics.drag_factor: must be > 0 and finite");

    let mut v = example();
    v["rocket"]["aerodynamics"] = json!({"power_on_drag": 0.4});
    assert_eq!(build_err(v), "rocket.aerodynamics.power_on_drag: needs power_off_drag as well");

    let mut v = example();
    v["rocket"]["components"][5]["height_m"] = json!(0.001);
    v["rocket"]["components"][5]["base_height_m"] = json!(0.002);
    assert_eq!(build_err(v), "rocket.components[5].height_m: must be at least the base and flange heights");
}

/// The RocketPy model has no tube fins; it says so.
#[test]
fn regress_rocketpy_model_refuses_tube_fins() {
    let mut v = every_kind();
    v["rocket"]["aerodynamics"]["normal_force"] = json!("rocketpy");
    let e = build_err(v);
    assert!(e.starts_with("rocket.components[11]: tube fins"), "{e}");
}
