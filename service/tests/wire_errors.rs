//! The flight description refuses bad input with the field's path and the reason, and takes
//! motors from inline points, `.eng` text and CSV.

use hpr_service::examples;
use hpr_service::wire::{Flight, ThrustSpec};
use serde_json::{json, Value};

fn example() -> Value {
    serde_json::from_str(examples::text("hpr98-l").unwrap()).unwrap()
}

fn build_err(v: Value) -> String {
    let f: Flight = serde_json::from_value(v).expect("parses");
    f.build().expect_err("must be refused").to_string()
}

#[test]
fn invalid_values_name_the_field_path_and_reason() {
    let mut v = example();
    v["rocket"]["components"][7]["span_m"] = json!(0.0);
    assert_eq!(build_err(v), "rocket.components[7].span_m: must be > 0");

    let mut v = example();
    v["environment"]["latitude_deg"] = json!(95.0);
    assert_eq!(build_err(v), "environment.latitude_deg: must be within ±90");

    let mut v = example();
    v["launch"]["inclination_deg"] = json!(0.0);
    assert_eq!(build_err(v), "launch.inclination_deg: must be above 0 and at most 90");

    let mut v = example();
    v["parachutes"][1]["cd_s_m2"] = json!(-1.0);
    assert_eq!(build_err(v), "parachutes[1].cd_s_m2: must be > 0 and finite");

    let mut v = example();
    v["motors"][0]["thrust"] = json!({"points": [[0.0, 0.0], [1.0, 100.0], [0.5, 50.0]]});
    let e = build_err(v);
    assert!(e.starts_with("motors[0].thrust."), "{e}");

    let mut v = example();
    v["rocket"]["aerodynamics"]["power_off_drag"] = json!([[0.0, 0.5], [0.0, 0.6]]);
    let e = build_err(v);
    assert!(e.starts_with("rocket.aerodynamics.power_off_drag: "), "{e}");

    let mut v = example();
    v["settings"] = json!({"time_cap_s": 0.0});
    assert_eq!(build_err(v), "settings.time_cap_s: must be > 0 and finite");
}

#[test]
fn unknown_fields_and_wrong_types_are_refused_by_the_parser() {
    let mut v = example();
    v["rocket"]["colour"] = json!("red");
    let e = serde_json::from_value::<Flight>(v).unwrap_err().to_string();
    assert!(e.contains("unknown field `colour`"), "{e}");
    let mut v = example();
    v["launch"]["rail_length_m"] = json!("five");
    assert!(serde_json::from_value::<Flight>(v).is_err());
}

/// A RASP `.eng` motor of our own making (ISO-8859-1 with a degree sign in a comment, CRLF line
/// ends, no (0, 0) first point): the masses and sizes come from its header.
#[test]
fn motors_from_eng_text_and_csv() {
    let eng = b"; hpr test motor \xb0 made up\r\nT400 54 400 0-6-10 0.480 0.900 HPR\r\n0.02 380\r\n0.5 420\r\n1.5 380\r\n1.8 0\r\n";
    let text: String = eng.iter().map(|&b| b as char).collect();
    let mut v = example();
    v["motors"][0] =
        json!({"nozzle_station_m": 2.28, "thrust": {"eng": {"text": text}}, "nozzle_exit_radius_m": 0.012});
    let f: Flight = serde_json::from_value(v.clone()).unwrap();
    let sim = f.build().unwrap();
    let m = &sim.vehicle.motors[0].motor;
    assert!((m.dry_mass_kg - 0.42).abs() < 1e-12);
    assert_eq!(m.curve.knots_s()[0], 0.0, "a (0, 0) point is put first");
    assert!((m.burn_time_s() - 1.8).abs() < 1e-12);

    let mut v2 = v.clone();
    v2["motors"][0]["thrust"] = json!({"csv": "time_s,thrust_n\n0,0\n0.02,380\n0.5,420\n1.5,380\n1.8,0\n"});
    v2["motors"][0]["propellant_mass_kg"] = json!(0.48);
    v2["motors"][0]["dry_mass_kg"] = json!(0.42);
    v2["motors"][0]["length_m"] = json!(0.4);
    v2["motors"][0]["diameter_m"] = json!(0.054);
    let f2: Flight = serde_json::from_value(v2).unwrap();
    let sim2 = f2.build().unwrap();
    assert_eq!(sim2.vehicle.motors[0].motor.curve, sim.vehicle.motors[0].motor.curve);

    // A CSV with a line that is not two numbers names the line.
    let mut v3 = v.clone();
    v3["motors"][0]["thrust"] = json!({"csv": "0,0\n0.5,abc\n"});
    v3["motors"][0]["propellant_mass_kg"] = json!(0.48);
    let e = build_err(v3);
    assert!(e.starts_with("motors[0].thrust.csv: line 2"), "{e}");
}

/// The parametric curve delivers its declared total impulse over its burn time.
#[test]
fn parametric_curve_delivers_its_impulse() {
    let f = examples::flight("hpr98-l").unwrap();
    let ThrustSpec::Parametric { total_impulse_ns, burn_time_s, .. } = f.motors[0].thrust else { panic!() };
    let sim = f.build().unwrap();
    let c = &sim.vehicle.motors[0].motor.curve;
    assert!((c.total_impulse_ns() - total_impulse_ns).abs() < 1e-9 * total_impulse_ns);
    assert_eq!(c.burn_time_s(), burn_time_s);
}

/// The site's height may be given above sea level or above the ellipsoid (then h − N is the
/// height the atmosphere sees); one of the two, not both.
#[test]
fn site_height_above_sea_level_or_the_ellipsoid() {
    let mut v = example();
    v["environment"]["geoid_undulation_m"] = json!(-25.0);
    let asl: Flight = serde_json::from_value(v.clone()).unwrap();
    let mut e = v.clone();
    e["environment"].as_object_mut().unwrap().remove("elevation_m");
    e["environment"]["ellipsoidal_height_m"] = json!(1375.0);
    let ell: Flight = serde_json::from_value(e.clone()).unwrap();
    let (a, b) = (asl.build().unwrap(), ell.build().unwrap());
    assert_eq!(a.env.earth.site().h_m, 1375.0);
    assert_eq!(a.env.earth.site(), b.env.earth.site());
    e["environment"]["elevation_m"] = json!(1400.0);
    assert_eq!(
        build_err(e.clone()),
        "environment.ellipsoidal_height_m: give either elevation_m or ellipsoidal_height_m, not both"
    );
    e["environment"].as_object_mut().unwrap().remove("elevation_m");
    e["environment"].as_object_mut().unwrap().remove("ellipsoidal_height_m");
    assert_eq!(build_err(e), "environment.elevation_m: required (or ellipsoidal_height_m)");
}

/// The real-flight features on the wire (issue 9): a motor whose propellant is a table against
/// time, air brakes on a schedule and a trigger on conditions build, and their errors name the
/// field: a table that gains mass, one given with a lumped propellant's fields, air brakes whose
/// levels do not increase, and a trigger with no condition.
#[test]
fn real_flight_features_build_and_name_their_fields() {
    let table = json!({"t_s": [0.0, 1.0, 2.0], "mass_kg": [1.0, 0.5, 0.0], "cg_m": [0.4, 0.35, 0.3],
                       "inertia_kg_m2": [[0.02, 0.001], [0.01, 0.0005], [0.0, 0.0]]});
    let brakes = json!([{"levels": [0.0, 1.0], "mach": [0.0, 1.0], "cd": [[0.0, 0.0], [1.2, 1.4]],
                         "reference_area_m2": 0.01, "mode": "add", "schedule": [[0.0, 0.0], [5.0, 1.0]],
                         "controller_rate_hz": 10.0}]);
    let mut v = example();
    v["motors"][0]["propellant_table"] = table.clone();
    v["motors"][0]["propellant_mass_kg"] = Value::Null;
    v["air_brakes"] = brakes.clone();
    v["parachutes"][0]["trigger"] = json!({"conditions": {"vertical_speed_below_m_s": 5.0, "height_above_m": 200.0}});
    let f: Flight = serde_json::from_value(v.clone()).expect("parses");
    let sim = f.build().expect("builds");
    assert_eq!(sim.air_brakes.len(), 1);
    assert!((sim.air_brakes[0].level_at(2.55) - 0.5).abs() < 1e-12, "the schedule's 0.5 at the tick 2.5 s");

    let mut bad = v.clone();
    bad["motors"][0]["propellant_table"]["mass_kg"] = json!([1.0, 1.2, 0.0]);
    let e = build_err(bad);
    assert!(e.starts_with("motors[0].propellant_table.mass_kg[1]: 1.2 kg is more than"), "{e}");

    let mut bad = v.clone();
    bad["motors"][0]["propellant_mass_kg"] = json!(1.0);
    assert_eq!(build_err(bad), "motors[0].propellant_mass_kg: not with propellant_table, which gives the propellant");

    let mut bad = v.clone();
    bad["air_brakes"][0]["levels"] = json!([0.0, 0.0]);
    assert_eq!(build_err(bad), "air_brakes[0].levels[1]: must increase");

    let mut bad = v;
    bad["parachutes"][0]["trigger"] = json!({"conditions": {}});
    let e = build_err(bad);
    assert!(e.starts_with("parachutes[0].trigger.conditions: needs"), "{e}");
    // A barometric condition builds, and a pressure that is no pressure is refused by name.
    let mut baro = example();
    baro["parachutes"][0]["trigger"] =
        json!({"conditions": {"vertical_speed_below_m_s": 0.0, "pressure_above_pa": 92000.0}});
    let f: Flight = serde_json::from_value(baro.clone()).expect("parses");
    let sim = f.build().expect("builds");
    assert!(matches!(
        sim.parachutes[0].trigger,
        hpr_engine::sim::Trigger::Conditions { pressure_above_pa: Some(p), pressure_below_pa: None, .. } if p == 92000.0
    ));
    baro["parachutes"][0]["trigger"]["conditions"]["pressure_below_pa"] = json!(-1.0);
    let e = build_err(baro);
    assert!(e.starts_with("parachutes[0].trigger.conditions.pressure_below_pa: must be > 0"), "{e}");
}

/// Offsets of the thrust and aerodynamic lines (ADR 0042) build into the vehicle in body axes,
/// zero is no term at all, and an offset that is not finite or lies outside the body is refused
/// with its field.
#[test]
fn offsets_build_and_name_their_fields() {
    let mut v = example();
    v["rocket"]["offsets"] = json!({"aero_m": [0.002, -0.001], "thrust_m": [0.0, 0.003]});
    let f: Flight = serde_json::from_value(v.clone()).expect("parses");
    let sim = f.build().expect("builds");
    let o = sim.vehicle.offsets;
    assert_eq!(o.aero_m.map(|e| (e.x(), e.y(), e.z())), Some((0.002, -0.001, 0.0)));
    assert_eq!(o.thrust_m.map(|e| (e.x(), e.y(), e.z())), Some((0.0, 0.003, 0.0)));

    let mut zero = example();
    zero["rocket"]["offsets"] = json!({"thrust_m": [0.0, 0.0]});
    let f: Flight = serde_json::from_value(zero).expect("parses");
    assert_eq!(f.build().expect("builds").vehicle.offsets, Default::default());

    let mut bad = v.clone();
    bad["rocket"]["offsets"]["thrust_m"] = json!([0.5, 0.0]);
    let e = build_err(bad);
    assert!(e.starts_with("rocket.offsets.thrust_m: 0.5 m from the axis is outside the body"), "{e}");

    let mut bad = v;
    bad["rocket"]["offsets"]["colour"] = json!(1);
    let e = serde_json::from_value::<Flight>(bad).unwrap_err().to_string();
    assert!(e.contains("unknown field `colour`"), "{e}");
}

/// `settings.stop_at` is a closed set: `apogee` builds a flight that ends at its apogee (the
/// same apogee as the whole flight's), and another word is refused by the parser, naming both.
#[test]
fn stop_at_apogee_builds_and_other_words_are_refused() {
    let mut v = example();
    v["settings"] = json!({"stop_at": "apogee"});
    let f: Flight = serde_json::from_value(v.clone()).expect("parses");
    let sim = f.build().expect("builds");
    assert_eq!(sim.settings.stop_at, hpr_engine::sim::StopAt::Apogee);
    let mut rec = hpr_engine::recorder::Memory::default();
    let out = sim.run(&mut rec).expect("flies");
    assert_eq!(out.termination.name(), "apogee");
    let whole: Flight = serde_json::from_value(example()).expect("parses");
    let mut rec_whole = hpr_engine::recorder::Memory::default();
    whole.build().expect("builds").run(&mut rec_whole).expect("flies");
    let apogee = |r: &hpr_engine::recorder::Memory| {
        r.events.iter().find(|e| e.kind == hpr_engine::recorder::EventKind::Apogee).expect("apogee").sample.h_cm_m
    };
    assert_eq!(apogee(&rec).to_bits(), apogee(&rec_whole).to_bits());
    v["settings"]["stop_at"] = json!("burnout");
    let e = serde_json::from_value::<Flight>(v).unwrap_err().to_string();
    assert!(e.contains("unknown variant `burnout`, expected `ground` or `apogee`"), "{e}");
}

/// The free start of a flight at `s`, one of its own samples, as the wire takes it: the fields a
/// row prints (the centre of mass, its velocity, the attitude and the body rates).
fn free_start_of(s: &hpr_engine::recorder::Sample) -> Value {
    json!({
        "t_s": s.t_s,
        "east_m": s.r_cm.x(), "north_m": s.r_cm.y(), "up_m": s.r_cm.z(),
        "v_east_m_s": s.v_cm.x(), "v_north_m_s": s.v_cm.y(), "v_up_m_s": s.v_cm.z(),
        "q_wxyz": s.q_wxyz,
        "omega_rad_s": [s.omega.x(), s.omega.y(), s.omega.z()],
    })
}

/// A flight resumed from one of its own rows (`launch.free_start`, ADR 0043) flies on as the
/// whole flight did: from the coast (10 s) and from inside the burn (2 s, the parametric motor
/// burning to 3.2 s), its apogee and landing are the whole flight's to within the integration
/// error. The restart adds a stop at the row's time and so another step sequence: measured
/// 1.5e-5 m (apogee) and 2.2e-6 m (landing). 1 mm is the scale of hpr's error at 1e-8 against
/// its 1e-12 flights (docs/perf.md, the work–precision tables) and far below a wrong point (the
/// nose tip for the centre of mass moves the start by 1.4 m) or a wrong mass state.
#[test]
fn free_start_resumes_a_flight_from_its_own_row() {
    use hpr_engine::recorder::{EventKind, Memory, Sample};
    let whole: Flight = serde_json::from_value(example()).expect("parses");
    let mut sim = whole.build().expect("builds");
    sim.settings.rows_every_s = Some(0.5);
    let mut rec = Memory::default();
    sim.run(&mut rec).expect("flies");
    let event = |r: &Memory, k: EventKind| -> Sample { r.events.iter().find(|e| e.kind == k).expect("event").sample };
    let (apogee, ground) = (event(&rec, EventKind::Apogee), event(&rec, EventKind::GroundHit));
    for at in [2.0, 10.0] {
        let row = *rec.rows.iter().find(|s| (s.t_s - at).abs() < 1e-6).expect("a row there");
        let mut v = example();
        v["launch"]["free_start"] = free_start_of(&row);
        let f: Flight = serde_json::from_value(v).expect("parses");
        let mut r = Memory::default();
        let out = f.build().expect("builds").run(&mut r).expect("flies");
        assert_eq!(out.termination.name(), "ground_hit");
        assert!(!r.events.iter().any(|e| e.kind == EventKind::Liftoff || e.kind == EventKind::RailExit));
        let (a, g) = (event(&r, EventKind::Apogee), event(&r, EventKind::GroundHit));
        let da = a.h_cm_m - apogee.h_cm_m;
        let dg = (g.r_cm - ground.r_cm).norm();
        eprintln!("from {at} s: apogee {da:+.3e} m, at {:+.3e} s; landing {dg:.3e} m", a.t_s - apogee.t_s);
        assert!(da.abs() < 1e-3, "from {at} s: apogee {da:+e} m from the whole flight's");
        assert!(dg < 1e-3, "from {at} s: landing {dg:e} m from the whole flight's");
    }
}

/// A free start's fields are checked with their paths: a quaternion far from unit length, a
/// time before the flight's start, a centre of mass below the pad or at no finite height
/// (1e300 m up overflows the geodetic conversion), a point not in the set, an unknown field.
#[test]
fn free_start_names_its_bad_fields() {
    let start = json!({
        "t_s": 5.0, "east_m": 10.0, "north_m": 0.0, "up_m": 800.0,
        "v_east_m_s": 0.0, "v_north_m_s": 0.0, "v_up_m_s": 150.0,
        "q_wxyz": [1.0, 0.0, 0.0, 0.0],
    });
    let with = |edit: &dyn Fn(&mut Value)| {
        let mut v = example();
        let mut s = start.clone();
        edit(&mut s);
        v["launch"]["free_start"] = s;
        v
    };
    let f: Flight = serde_json::from_value(with(&|_| {})).expect("parses");
    f.build().expect("a vertical start at 800 m builds");
    let e = build_err(with(&|s| s["q_wxyz"] = json!([2.0, 0.0, 0.0, 0.0])));
    assert!(e.starts_with("launch.free_start.q_wxyz: has length 2"), "{e}");
    let e = build_err(with(&|s| s["t_s"] = json!(-1.0)));
    assert!(e.starts_with("launch.free_start.t_s: must be at or after"), "{e}");
    let e = build_err(with(&|s| s["up_m"] = json!(-50.0)));
    assert!(e.starts_with("launch.free_start.up_m: puts the centre of mass below the pad"), "{e}");
    let e = build_err(with(&|s| s["up_m"] = json!(1e300)));
    assert!(e.starts_with("launch.free_start.up_m: puts the centre of mass at no finite height"), "{e}");
    let e = serde_json::from_value::<Flight>(with(&|s| s["point"] = json!("tail"))).unwrap_err().to_string();
    assert!(e.contains("unknown variant `tail`"), "{e}");
    let e = serde_json::from_value::<Flight>(with(&|s| s["speed"] = json!(1))).unwrap_err().to_string();
    assert!(e.contains("unknown field `speed`"), "{e}");
}
