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

/// A number is read as the double nearest to it, as Rust's own literals are, so the text
/// serde_json writes for a double reads back to that double, 17 significant digits included
/// (decision 0039): a flight written out (`--dump-flights`, a saved request) flies as it was.
/// Without `float_roundtrip` serde_json's parser read 1.3208499999999999 as 1.32085, a double
/// away (seen in a dumped Astra flight). Checked on named values, through a flight document and
/// its `Value` (a sweep parses to one first), and on 200,000 doubles spread over every exponent.
#[test]
fn regress_numbers_read_correctly_rounded() {
    for x in [1.3208499999999999_f64, 0.9835499999999999, 100000.00000000001, 130.65331632653061] {
        let text = serde_json::to_string(&x).unwrap();
        assert_eq!(serde_json::from_str::<f64>(&text).unwrap(), x, "{text}");
        let mut v = example();
        v["rocket"]["components"][0]["station_m"] = json!(x);
        let doc = serde_json::to_string(&v).unwrap();
        let back: Value = serde_json::from_str(&doc).unwrap();
        assert_eq!(back["rocket"]["components"][0]["station_m"].as_f64(), Some(x), "{text} in a Value");
        let f: Flight = serde_json::from_str(&doc).expect("parses");
        let again = serde_json::to_value(&f).unwrap();
        assert_eq!(again["rocket"]["components"][0]["station_m"].as_f64(), Some(x), "{text} in a Flight");
    }
    // A 64-bit linear congruential generator's bits (Knuth's MMIX constants), every finite double.
    let mut s: u64 = 0x2545_f491_4f6c_dd1d;
    let mut n = 0;
    while n < 200_000 {
        s = s.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
        let x = f64::from_bits(s);
        if !x.is_finite() {
            continue;
        }
        let text = serde_json::to_string(&x).unwrap();
        assert_eq!(serde_json::from_str::<f64>(&text).unwrap().to_bits(), x.to_bits(), "{text}");
        n += 1;
    }
}
