//! The motor and drag files RocketPy 1.13.0's example cases name, read by hpr's own parsers
//! through the wire, against the curves RocketPy flew; and the converted flight's JSON, alone,
//! flying the same flight.
//!
//! Provenance: `rocketpy/cases/<case>_inputs.json` in the reference directory (its README.md),
//! and the files they name under `rocketpy/data/` (RocketPy's `data/` folder, MIT licence):
//! `thrust_curve_as_used_by_rocketpy` and `effective_cd_sampled_from_rocketpy` are RocketPy's
//! own curve and table after it read those files.
//!
//! Tolerances are argued in `validate/src/sources.rs` (module doc): 1e-9 of the peak thrust,
//! 1e-9 relative on the total impulse, 1e-12 on C_D, since both codes read the same decimal
//! numbers and differ only in the rounding of an interpolation.

use std::path::PathBuf;

use hpr_service::wire::{Flight, ThrustSpec};
use hpr_validate::rocketpy::{Case, Converted, DragVariant};
use hpr_validate::sources::{CD_ABS_TOL, IMPULSE_REL_TOL, THRUST_REL_TOL};

fn cases_dir() -> PathBuf {
    let root = std::env::var_os("HPR_REFERENCE_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../shared/reference")));
    let dir = root.join("rocketpy/cases");
    assert!(dir.is_dir(), "reference data missing: {} is not a directory; set HPR_REFERENCE_DIR", dir.display());
    dir
}

fn case(name: &str) -> Case {
    let path = cases_dir().join(format!("{name}_inputs.json"));
    Case::load(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The index of the case's first aerodynamic surface of RocketPy type `kind`.
fn surface_index(c: &Case, kind: &str) -> usize {
    c.inputs["rocket"]["aerodynamic_surfaces"]
        .as_array()
        .expect("surfaces")
        .iter()
        .position(|s| s["type"] == kind)
        .unwrap_or_else(|| panic!("{} has no {kind}", c.name))
}

fn convert(name: &str, drag: DragVariant) -> Converted {
    case(name).convert(drag, "calm").unwrap_or_else(|e| panic!("{name} {}: {e}", drag.key()))
}

/// Every case's thrust comes from its own `.eng` or `.csv` file, and the curve hpr built from
/// it equals RocketPy's curve as used: thrust at every knot, burn time and total impulse.
#[test]
fn val_rocketpy_thrust_files_give_rocketpys_curve() {
    for name in ["calisto", "ndrt2020", "prometheus2022", "valetudo"] {
        let c = convert(name, DragVariant::B);
        let t = c.inputs.iter().find(|i| i.input == "thrust").expect("a thrust source");
        assert!(t.file.is_some(), "{name}: thrust not read from a file: {}", t.note);
        assert!(
            matches!(c.flight.motors[0].thrust, ThrustSpec::Eng { .. } | ThrustSpec::Csv(_)),
            "{name}: the wire does not carry the file's text"
        );
        let k = t.check.as_ref().expect("a file read is checked");
        // 1e-9 of the peak thrust and 1e-9 of the impulse: the rounding of one interpolation,
        // a thousand times over (sources.rs).
        assert!(k.max_abs_diff <= k.tolerance, "{name}: thrust differs by {} N", k.max_abs_diff);
        assert!(k.tolerance <= THRUST_REL_TOL * 2300.0, "{name}: tolerance {} N", k.tolerance);
        let imp = k.impulse_rel_diff.expect("impulse compared");
        assert!(imp.abs() <= IMPULSE_REL_TOL, "{name}: impulse differs by {imp:e}");
        // RocketPy's reported total impulse is its integral of the same linear curve: the same
        // trapezoid sums, so the same 1e-9.
        let rep = k.impulse_rel_diff_reported.expect("RocketPy reports its impulse");
        assert!(rep.abs() <= IMPULSE_REL_TOL, "{name}: reported impulse differs by {rep:e}");
    }
}

/// NDRT 2020 declares a burn time of 3.433 s on an L1395 file that ends at 3.45 s: RocketPy cuts
/// the curve there, with the thrust interpolated at 3.433 s, 100·(3.45 − 3.433)/0.1 = 17 N, and
/// so does the text hpr is given.
#[test]
fn val_rocketpy_ndrt2020_thrust_cut_at_burn_time() {
    let c = convert("ndrt2020", DragVariant::B);
    let t = c.inputs.iter().find(|i| i.input == "thrust").expect("a thrust source");
    assert_eq!(t.file.as_deref(), Some("data/motors/cesaroni/Cesaroni_4895L1395-P.eng"));
    assert!(t.note.contains("cut at the declared burn_time 3.433 s"), "{}", t.note);
    let ThrustSpec::Eng { text, .. } = &c.flight.motors[0].thrust else { panic!("not an .eng text") };
    assert!(!text.contains("3.45 0"), "the file's last point was kept:\n{text}");
    let sim = c.flight.build().expect("builds");
    let curve = &sim.vehicle.motors[0].motor.curve;
    assert_eq!(curve.burn_time_s(), 3.433);
    // 17 N to the rounding of one interpolation of numbers of order 100 (RocketPy's own value is
    // 17.00000000000034).
    let f_end = curve.thrusts_n()[curve.thrusts_n().len() - 1];
    assert!((f_end - 17.0).abs() < 1e-9, "end thrust {f_end} N");
}

/// Calisto's and Valetudo's drag files, read by hpr's CSV parser, give RocketPy's sampled drag at
/// every sampled Mach number; the other declarations (constants, Prometheus 2022's inline table
/// and "1.02 x power_off") fall back to the sampled table, and say so.
#[test]
fn val_rocketpy_drag_files_give_rocketpys_table() {
    for (name, drag, files) in [
        ("calisto", DragVariant::A, true),
        ("valetudo", DragVariant::A, true),
        ("ndrt2020", DragVariant::A, false),
        ("prometheus2022", DragVariant::A, false),
        ("calisto", DragVariant::B, false),
    ] {
        let c = convert(name, drag);
        for input in ["power_off_drag", "power_on_drag"] {
            let d = c.inputs.iter().find(|i| i.input == input).expect("a drag source");
            assert_eq!(d.file.is_some(), files, "{name} {} {input}: {}", drag.key(), d.note);
            match &d.check {
                Some(k) => {
                    // 1e-12 in C_D: the rounding of a linear interpolation of values near 1 (sources.rs).
                    assert_eq!(k.tolerance, CD_ABS_TOL);
                    assert!(
                        k.max_abs_diff <= CD_ABS_TOL,
                        "{name} {input}: C_D differs by {:e} at Mach {}",
                        k.max_abs_diff,
                        k.at
                    );
                    assert_eq!(k.points, 301, "{name} {input}: RocketPy samples Mach 0 to 3 by 0.01");
                }
                None => assert!(d.note.contains("not a file"), "{name} {input}: {}", d.note),
            }
        }
    }
}

/// The converted flight's JSON, read back as a user's flight file is read (`hpr fly FILE`),
/// flies the flight the comparison measures: constant gravity on the turning Earth (NDRT 2020),
/// the raised trigger heights and the files' text are all in it.
#[test]
fn regress_flight_json_alone_reproduces_the_flight() {
    for name in ["calisto", "ndrt2020"] {
        let c = convert(name, DragVariant::A);
        let json = serde_json::to_string_pretty(&c.flight).expect("serializes");
        let back = Flight::from_json(&json).unwrap_or_else(|e| panic!("{name}: the JSON does not read back: {e}"));
        let direct = hpr_validate::measure::fly(&c).expect("flies");
        let reread = hpr_validate::measure::fly(&Converted { flight: back, ..c.clone() }).expect("flies");
        for (what, a, b) in [
            ("apogee", direct.apogee_agl_m, reread.apogee_agl_m),
            ("impact time", direct.impact_time_s, reread.impact_time_s),
            ("landing east", direct.landing_east_m, reread.landing_east_m),
        ] {
            let (a, b) = (a.expect("measured"), b.expect("measured"));
            // serde_json writes the shortest round-trip decimal of each number but may read one
            // back a unit in the last place off; the flight then differs by the integrator's
            // response to that, far below its own 1e-8 tolerance: 1e-9 relative, floor 1 µm.
            assert!((a - b).abs() <= 1e-9 * a.abs().max(1e3), "{name} {what}: {a} direct, {b} from the JSON");
        }
    }
}

/// A file that does not give the curve RocketPy flew is not flown: the converter flies RocketPy's
/// curve as used instead, and the note names the file's difference. One knot of Calisto's curve
/// as used moved by 1 N is caught (the difference found is the 1 N put in, to the rounding of
/// numbers of order 2000, 1e-12), and the flight flies RocketPy's moved curve.
#[test]
fn regress_file_that_differs_from_rocketpys_curve_is_not_flown() {
    let mut c = case("calisto");
    let knot = c
        .inputs
        .pointer_mut("/rocket/motor/thrust_curve_as_used_by_rocketpy/points_t_s_thrust_N/5/1")
        .expect("a sixth knot");
    let moved = knot.as_f64().expect("a thrust") + 1.0;
    *knot = serde_json::json!(moved);
    let conv = c.convert(DragVariant::B, "calm").expect("converts on RocketPy's curve");
    let t = conv.inputs.iter().find(|i| i.input == "thrust").expect("a thrust source");
    assert!(t.file.is_none(), "{}", t.note);
    assert!(
        t.note.contains("differs from RocketPy's by 1e0") && t.note.contains("RocketPy's curve as used flown"),
        "{}",
        t.note
    );
    let ThrustSpec::Points(p) = &conv.flight.motors[0].thrust else { panic!("not RocketPy's points") };
    assert_eq!(p[5][1], moved);
}

/// A file the case names that is not there is an error naming the path.
#[test]
fn regress_missing_named_file_is_an_error_naming_the_path() {
    let mut c = case("calisto");
    c.data_root = std::env::temp_dir().join("hpr-validate-no-such-reference-root");
    let msg = c.convert(DragVariant::B, "calm").expect_err("the motor file is missing").to_string();
    assert!(msg.contains("hpr-validate-no-such-reference-root/data/motors/cesaroni/Cesaroni_M1670.eng"), "{msg}");
}

/// An airfoil given as a file alone, or as a bare list of points, gives the fins the section
/// slope the case's own loaded table gives (RocketPy's slope at 1e-3 of the linear lift curve:
/// the first segment of NACA0012-radians.txt, 0.11/0.017453293 per rad): the same numbers read
/// three ways, so the same slope to the last bit.
#[test]
fn regress_airfoil_as_file_or_points_gives_the_same_slope() {
    let slope = |c: &Case| {
        let conv = c.convert(DragVariant::B, "calm").expect("converts");
        conv.flight
            .rocket
            .components
            .iter()
            .find_map(|k| match k {
                hpr_service::wire::ComponentSpec::FinSet(f) => f.section_lift_slope_per_rad,
                _ => None,
            })
            .expect("a fin set with an airfoil slope")
    };
    let base = case("calisto");
    let loaded = slope(&base);
    assert!((loaded - 0.11 / 0.017453293).abs() < 1e-12, "{loaded}");
    let fins = base.inputs["rocket"]["aerodynamic_surfaces"]
        .as_array()
        .expect("surfaces")
        .iter()
        .position(|s| s.get("airfoil").is_some_and(|a| !a.is_null()))
        .expect("calisto's fins have an airfoil");
    let mut file_only = base.clone();
    let a = &mut file_only.inputs["rocket"]["aerodynamic_surfaces"][fins]["airfoil"];
    let table = a["table_as_loaded"].clone();
    a.as_object_mut().expect("an object").remove("table_as_loaded");
    assert_eq!(slope(&file_only), loaded);
    let mut points = base.clone();
    points.inputs["rocket"]["aerodynamic_surfaces"][fins]["airfoil"] = table;
    assert_eq!(slope(&points), loaded);
}

/// The stability report on each converted case (variant `a`, RocketPy's normal force) against
/// the numbers RocketPy prints for the same rocket. The liftoff mass is the same sum of the same
/// inputs, and the thrust-to-weight RocketPy's average thrust (total impulse over burn time, the
/// same knots) over that weight at standard gravity: 1e-12 relative allows rounding (measured
/// 2e-16). The static margins at Mach 0 share RocketPy's slopes and stations (ADR 0009): at
/// liftoff to 1e-12 calibre (measured 1.3e-13); at burnout to 1e-8 (measured 3.4e-9: RocketPy's
/// centre of mass there is of its motor's sampled time series, hpr's of the motor's dry centre),
/// far inside the 0.1 calibre.
#[test]
fn val_rocketpy_stability_report() {
    for name in ["calisto", "ndrt2020", "prometheus2022", "valetudo"] {
        let inputs: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(cases_dir().join(format!("{name}_inputs.json"))).unwrap())
                .unwrap();
        let r = &inputs["rocket"];
        let num = |v: &serde_json::Value, k: &str| v[k].as_f64().unwrap_or_else(|| panic!("{name}: no {k}"));
        let sim = convert(name, DragVariant::A).flight.build().expect("builds");
        let s = sim.stability();
        assert_eq!(hpr_engine::stability::STABILITY_MACH[0], 0.0);
        let m0 = num(r, "total_mass_t0_kg");
        assert!((s.liftoff_mass_kg / m0 - 1.0).abs() < 1e-12, "{name}: liftoff mass {} vs {m0}", s.liftoff_mass_kg);
        let lift = s.static_margin_liftoff_cal[0].expect("a margin");
        let burnt = s.static_margin_burnout_cal[0].expect("a margin");
        let (l0, b0) = (num(r, "static_margin_t0_cal"), num(r, "static_margin_burnout_cal"));
        eprintln!(
            "{name}: margin differences at liftoff {:e}, at burnout {:e}; mass {:e}, T/W {:e}",
            lift - l0,
            burnt - b0,
            s.liftoff_mass_kg / m0 - 1.0,
            s.thrust_to_weight.unwrap() / (num(&r["motor"], "average_thrust_N") / (m0 * 9.806_65)) - 1.0
        );
        assert!((lift - l0).abs() < 1e-12, "{name}: liftoff margin {lift} vs RocketPy's {l0}");
        assert!((burnt - b0).abs() < 1e-8, "{name}: burnout margin {burnt} vs RocketPy's {b0}");
        assert!(burnt > lift, "{name}: the centre of mass moves forward as the propellant burns");
        let motor = &r["motor"];
        let tw = num(motor, "average_thrust_N") / (m0 * 9.806_65);
        let ours = s.thrust_to_weight.expect("a motor lit at the start");
        assert!((ours / tw - 1.0).abs() < 1e-12, "{name}: thrust-to-weight {ours} vs {tw}");
    }
}

/// What the cases leave out of their fins and rail buttons is given OpenRocket 23.09's defaults
/// (ADR 0036): every fin 3 mm thick with square edges, or airfoil edges where the case names an
/// airfoil (Calisto's NACA 0012 file), and every rail button OpenRocket's 1010 button, 9.7 mm
/// across, centred on RocketPy's position. Exact: the converter writes the constants.
#[test]
fn val_rocketpy_unstated_fin_section_and_buttons_are_openrockets_defaults() {
    use hpr_service::wire::{ComponentSpec, CrossSectionSpec};
    use hpr_validate::rocketpy::{BUTTON_DIAMETER_M, FIN_THICKNESS_M};
    assert_eq!((FIN_THICKNESS_M, BUTTON_DIAMETER_M), (0.003, 0.0097));
    for name in ["calisto", "ndrt2020", "prometheus2022", "valetudo"] {
        let c = convert(name, DragVariant::A);
        let names_airfoil = case(name).inputs["rocket"]["aerodynamic_surfaces"]
            .as_array()
            .unwrap()
            .iter()
            .any(|s| s["type"] == "TrapezoidalFins" && !s["airfoil"].is_null());
        let (mut fins, mut buttons) = (0, 0);
        for comp in &c.flight.rocket.components {
            match comp {
                ComponentSpec::FinSet(f) => {
                    fins += 1;
                    assert_eq!(f.thickness_m, FIN_THICKNESS_M, "{name}");
                    let want = if names_airfoil { CrossSectionSpec::Airfoil } else { CrossSectionSpec::Square };
                    assert_eq!(f.cross_section, want, "{name}");
                }
                ComponentSpec::RailButton(b) => {
                    buttons += 1;
                    assert_eq!(b.outer_diameter_m, BUTTON_DIAMETER_M, "{name}");
                    assert_eq!((b.height_m, b.inner_diameter_m), (None, None), "{name}: hpr's proportions");
                }
                _ => {}
            }
        }
        assert_eq!((fins, buttons), (1, 2), "{name}");
    }
    assert!(case("calisto").inputs["rocket"]["aerodynamic_surfaces"]
        .as_array()
        .unwrap()
        .iter()
        .any(|s| !s["airfoil"].is_null()));
}

/// `hpr-validate convert` on a folder it has never seen: Calisto's inputs renamed, with a wind
/// from the south it was never given and no RocketPy results beside them, a case whose drag
/// variant hpr does not know, and one whose inputs are not JSON. Every flight the readable
/// inputs declare is written (both drag variants and the computed aerodynamics on both
/// environments) and flies to the ground; each failure is a line naming the case, the variant
/// and the field, the others still written, the exit code 2. On the shared folder its declared
/// flights are, byte for byte, those the whole-flight comparison writes (`rocketpy
/// --dump-flights`), so what the side-by-side timing flies is what the comparison checks.
#[test]
fn regress_convert_writes_every_flight_of_an_unseen_folder() {
    let root = std::env::temp_dir().join(format!("hpr-validate-convert-{}", std::process::id()));
    let (cases, out) = (root.join("cases"), root.join("out"));
    std::fs::create_dir_all(&cases).unwrap();
    // The case files name their motor and drag files relative to the folder's parent.
    std::os::unix::fs::symlink(cases_dir().join("../data"), root.join("data")).unwrap();
    let text = std::fs::read_to_string(cases_dir().join("calisto_inputs.json")).unwrap();
    let mut doc: serde_json::Value = serde_json::from_str(&text).unwrap();
    doc["case"] = "kalisto".into();
    let mut south = doc["environments"]["wind5W"].clone();
    south["wind_u_east_m_s"] = 0.0.into();
    south["wind_v_north_m_s"] = 3.0.into();
    south["wind_from_direction_deg"] = 180.0.into();
    doc["environments"] = serde_json::json!({"calm": doc["environments"]["calm"].clone(), "wind3S": south});
    std::fs::write(cases.join("kalisto_inputs.json"), doc.to_string()).unwrap();
    let mut odd = doc.clone();
    odd["case"] = "odd".into();
    odd["drag_variants"]["c"] = odd["drag_variants"]["b"].clone();
    std::fs::write(cases.join("odd_inputs.json"), odd.to_string()).unwrap();
    std::fs::write(cases.join("broken_inputs.json"), "{ not json").unwrap();

    let run = |args: &[&str], cases: &std::path::Path, out: &std::path::Path| {
        std::process::Command::new(env!("CARGO_BIN_EXE_hpr-validate"))
            .arg("convert")
            .arg("--cases")
            .arg(cases)
            .arg("--out")
            .arg(out)
            .args(args)
            .output()
            .unwrap()
    };
    let declared = run(&[], &cases, &out);
    let computed = run(&["--drag", "computed"], &cases, &out);
    for o in [&declared, &computed] {
        assert_eq!(o.status.code(), Some(2), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let err = String::from_utf8_lossy(&declared.stderr);
    assert!(err.contains("odd c_calm: not converted: odd: drag_variants.c: not a drag variant"), "{err}");
    assert!(err.contains("odd c_wind3S: not converted"), "{err}");
    assert!(err.contains("broken: not converted:"), "{err}");
    let mut names: Vec<String> =
        std::fs::read_dir(&out).unwrap().map(|e| e.unwrap().file_name().into_string().unwrap()).collect();
    names.sort();
    let mut want = Vec::new();
    for case in ["kalisto", "odd"] {
        for v in ["a_calm", "a_wind3S", "b_calm", "b_wind3S", "computed_calm", "computed_wind3S"] {
            want.push(format!("{case}_{v}.flight.json"));
        }
    }
    assert_eq!(names, want);
    let mut north = std::collections::HashMap::new();
    for n in &names {
        let text = std::fs::read_to_string(out.join(n)).unwrap();
        let flight: Flight = serde_json::from_str(&text).unwrap();
        let sim = flight.build().unwrap_or_else(|e| panic!("{n}: {e}"));
        let mut rec = hpr_engine::recorder::Memory::default();
        let outcome = sim.run(&mut rec).unwrap_or_else(|e| panic!("{n}: {e}"));
        assert_eq!(outcome.termination.name(), "ground_hit", "{n}");
        north.insert(n.as_str(), rec.events.last().expect("a ground hit").sample.r_cm.y());
    }
    // The wind from the south carries the rocket north of the calm flight's landing.
    assert!(north["kalisto_a_wind3S.flight.json"] > north["kalisto_a_calm.flight.json"] + 10.0, "{north:?}");

    let (shared, compared) = (root.join("shared"), root.join("compared"));
    let o = run(&[], &cases_dir(), &shared);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_hpr-validate"))
        .args(["rocketpy", "--cases"])
        .arg(cases_dir())
        .arg("--dump-flights")
        .arg(&compared)
        .output()
        .unwrap();
    assert!(o.status.code().is_some(), "{}", String::from_utf8_lossy(&o.stderr));
    let dumped: Vec<_> = std::fs::read_dir(&compared).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(dumped.len(), 16, "the four shared cases' four variants");
    for n in &dumped {
        let a = std::fs::read(compared.join(n)).unwrap();
        let b = std::fs::read(shared.join(n)).unwrap_or_else(|e| panic!("{n:?} not converted: {e}"));
        assert!(a == b, "{n:?}: convert's flight differs from the comparison's");
    }
    std::fs::remove_dir_all(&root).unwrap();
}

/// A case of a kind no shared case has: Calisto with its fins given as RocketPy's
/// `FreeFormFins` and `EllipticalFins` (their outline under `geometry.shape_points`, as RocketPy
/// 1.13.0's `_FreeFormGeometry` holds it). Each converts and flies to the ground.
/// - The trapezoid's outline walked root first and closed by repeating its first point (as
///   RocketPy's Hedy example writes its fins) is hpr's outline of the same trapezoid, and flies
///   the trapezoid's flight. The two take the planform's numbers by different formulas (closed
///   form, polygon integrals), so their coefficients may differ by rounding, which the adaptive
///   steps can carry into the trajectory at the tolerance's scale (1e-8 relative): the apogees
///   must agree to 1e-8 relative (measured equal, bit for bit).
/// - The part of an outline below y = 0 where the body does not narrow is inside it, and is cut
///   off (ADR 0041): the same trapezoid again; over a boattail the same root is drawn down along
///   it, and the whole outline flies (its amendment).
/// - Elliptical fins keep their root chord and span.
/// - An outline that never reaches the body is a line naming the field, not a flight.
#[test]
fn regress_free_form_and_elliptical_fins_convert_and_fly() {
    let base = case("calisto");
    let fins = surface_index(&base, "TrapezoidalFins");
    let with_fins = |kind: &str, outline: Option<serde_json::Value>| {
        let mut c = base.clone();
        let s = &mut c.inputs["rocket"]["aerodynamic_surfaces"][fins];
        s["type"] = kind.into();
        let g = s["geometry"].as_object_mut().expect("a geometry");
        g.remove("tip_chord");
        g.remove("sweep_length");
        if let Some(points) = outline {
            g.insert("shape_points".into(), points);
        }
        c
    };
    let fly = |c: &Case| {
        let conv = c.convert(DragVariant::A, "calm").unwrap_or_else(|e| panic!("{e}"));
        let sim = conv.flight.build().expect("builds");
        let mut rec = hpr_engine::recorder::Memory::default();
        let outcome = sim.run(&mut rec).expect("flies");
        assert_eq!(outcome.termination.name(), "ground_hit");
        let apogee = rec
            .events
            .iter()
            .find(|e| e.kind == hpr_engine::recorder::EventKind::Apogee)
            .expect("an apogee")
            .sample
            .h_cm_m;
        (conv.flight, apogee)
    };
    let outline_of = |f: &Flight| {
        f.rocket
            .components
            .iter()
            .find_map(|k| match k {
                hpr_service::wire::ComponentSpec::FreeFormFinSet(f) => Some((f.station_m, f.points_m.clone())),
                _ => None,
            })
            .expect("a free-form fin set")
    };
    let (trapezoid, h_trapezoid) = fly(&base);
    let station = trapezoid
        .rocket
        .components
        .iter()
        .find_map(|k| match k {
            hpr_service::wire::ComponentSpec::FinSet(f) => Some(f.station_m),
            _ => None,
        })
        .expect("a fin set");
    let want = vec![[0.0, 0.0], [0.06, 0.11], [0.12, 0.11], [0.12, 0.0]];

    let root_first = serde_json::json!([[0, 0], [0.12, 0], [0.12, 0.11], [0.06, 0.11], [0, 0]]);
    let (flight, h) = fly(&with_fins("FreeFormFins", Some(root_first)));
    assert_eq!(outline_of(&flight), (station, want.clone()));
    assert!(((h - h_trapezoid) / h_trapezoid).abs() < 1e-8, "{h} against the trapezoid's {h_trapezoid}");

    let below = serde_json::json!([[0, 0], [0.12, -0.01], [0.12, 0.11], [0.06, 0.11], [0, 0]]);
    let (flight, _) = fly(&with_fins("FreeFormFins", Some(below.clone())));
    assert_eq!(outline_of(&flight), (station, want));

    // The same root over a boattail (Calisto's tail moved forward under the fins' chord) is drawn
    // down along it: kept whole, each point's height above the root kept (ADR 0041 amendment).
    let mut on_boattail = with_fins("FreeFormFins", Some(below));
    for s in on_boattail.inputs["rocket"]["aerodynamic_surfaces"].as_array_mut().expect("surfaces") {
        if s["type"] == "Tail" {
            s["position_rocket_frame_xyz"][2] = serde_json::json!(-1.10);
        }
    }
    let (flight, _) = fly(&on_boattail);
    let (at, points) = outline_of(&flight);
    assert_eq!(at, station);
    let sheared = [[0.0, 0.0], [0.06, 0.115], [0.12, 0.12], [0.12, 0.0]];
    assert_eq!(points.len(), 4, "{points:?}");
    for (p, q) in points.iter().zip(sheared) {
        assert!((p[0] - q[0]).abs() < 1e-15 && (p[1] - q[1]).abs() < 1e-15, "{points:?}");
    }

    let (flight, _) = fly(&with_fins("EllipticalFins", None));
    let e = flight
        .rocket
        .components
        .iter()
        .find_map(|k| match k {
            hpr_service::wire::ComponentSpec::EllipticalFinSet(f) => Some(f.clone()),
            _ => None,
        })
        .expect("an elliptical fin set");
    assert_eq!((e.station_m, e.root_chord_m, e.span_m, e.count), (station, 0.12, 0.11, 4));

    let floating = serde_json::json!([[0, 0.01], [0.06, 0.11], [0.12, 0.11], [0.12, 0.01]]);
    let err = with_fins("FreeFormFins", Some(floating)).convert(DragVariant::A, "calm").unwrap_err().to_string();
    assert!(
        err.contains(&format!("/rocket/aerodynamic_surfaces/{fins}/geometry/shape_points"))
            && err.contains("no edge on the body"),
        "{err}"
    );
    let err = with_fins("FreeFormFins", None).convert(DragVariant::A, "calm").unwrap_err().to_string();
    assert!(err.contains("shape_points") && err.contains("missing"), "{err}");
}

/// RocketPy 1.13.0's nose kinds as hpr's profiles: its "parabolic" is the full parabola
/// R (2x/L − (x/L)²) (K′ = 1, `NoseCone.kind`), "lv haack" (spaces and case ignored) the
/// LV-Haack, and a "powerseries" of any power in (0, 1] the power series of that power; a
/// power outside it, or none, is an error naming the field.
#[test]
fn regress_nose_kinds_are_rocketpys_profiles() {
    use hpr_service::wire::{ComponentSpec, NoseShapeSpec};
    let base = case("calisto");
    let nose = surface_index(&base, "NoseCone");
    let with = |kind: &str, power: Option<f64>| {
        let mut c = base.clone();
        c.inputs["rocket"]["aerodynamic_surfaces"][nose]["kind"] = kind.into();
        c.inputs["rocket"]["aerodynamic_surfaces"][nose]["power"] = power.map_or(serde_json::Value::Null, Into::into);
        c.convert(DragVariant::A, "calm").map(|conv| {
            conv.flight
                .rocket
                .components
                .iter()
                .find_map(|k| match k {
                    ComponentSpec::NoseCone(n) => Some(n.shape),
                    _ => None,
                })
                .expect("a nose cone")
        })
    };
    assert_eq!(with("parabolic", None).unwrap(), NoseShapeSpec::ParabolicSeries { k: 1.0 });
    assert_eq!(with("lv haack", None).unwrap(), NoseShapeSpec::LvHaack);
    assert_eq!(with("powerseries", Some(0.5)).unwrap(), NoseShapeSpec::PowerHalf);
    assert_eq!(with("powerseries", Some(0.7)).unwrap(), NoseShapeSpec::PowerSeries { n: 0.7 });
    for bad in [None, Some(1.5), Some(0.0)] {
        let err = with("powerseries", bad).unwrap_err().to_string();
        assert!(err.contains(&format!("/rocket/aerodynamic_surfaces/{nose}/power")), "{err}");
    }
}

/// What RocketPy's examples do that the shared cases do not, each converted as RocketPy flies it:
/// - a main parachute given the C_D·S of the drogue it replaces (RocketPy's Hedy example):
///   nothing changes when it opens, so it is left out, with a line saying so; a main smaller
///   than the drogue is still refused;
/// - a thrust file hpr's reader refuses (Lince's `.eng` has no RASP header): RocketPy's curve as
///   used is flown, with a line saying why;
/// - `flight_kwargs.max_time` (Lince's first flight stops under its canopy): hpr's time cap, and
///   the report compares RocketPy's last state with hpr's at that time; an `initial_solution`
///   that is not a state is an error naming it (ADR 0043 flies one that is);
/// - a trigger function "descending and below a height" is RocketPy's height trigger, and a
///   condition hpr does not know is refused (Faraday's and Valkyrie's mains);
/// - an inertia no rigid body has (Halcyon's) is refused naming the case's field; RocketPy's
///   eccentricities fly as hpr's offsets, turned into hpr's body axes; a launch angle left out
///   is RocketPy's default, and a parachute size the case gives is said to fly without
///   RocketPy's added air mass.
#[test]
fn regress_rocketpy_example_forms_convert_as_rocketpy_flies_them() {
    let base = case("calisto");
    let chute = |name: &str| {
        base.inputs["rocket"]["parachutes"].as_array().unwrap().iter().position(|p| p["name"] == name).unwrap()
    };
    let (main, drogue) = (chute("Main"), chute("Drogue"));
    let drogue_cds = base.inputs["rocket"]["parachutes"][drogue]["cd_s_m2"].clone();
    let mut same = base.clone();
    same.inputs["rocket"]["parachutes"][main]["cd_s_m2"] = drogue_cds.clone();
    let conv = same.convert(DragVariant::A, "calm").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(conv.flight.parachutes.len(), 1);
    assert_eq!((conv.flight.parachutes[0].name.as_str(), conv.flight.parachutes[0].cd_s_m2), ("Drogue", 1.0));
    assert!(conv.inputs.iter().any(|i| i.input == "parachutes" && i.note.contains("Main")), "{:?}", conv.inputs);
    assert_eq!(conv.trigger_heights_m.len(), 1);
    hpr_validate::measure::fly(&conv).unwrap_or_else(|e| panic!("{e}"));
    // A trigger function recorded as "descending and below a height" (RocketPy's Faraday and
    // Valkyrie examples write their mains so) is RocketPy's own height trigger: Calisto's main at
    // 800 m AGL gives the same flight as its numeric trigger, whether the height is above sea
    // level (2200 m, the site at 1400 m) or above the ground. A condition hpr does not know is
    // refused, not left out (it was: the main opened at apogee).
    let numeric = base.convert(DragVariant::A, "calm").unwrap_or_else(|e| panic!("{e}"));
    for below in [serde_json::json!({"z_asl_below_m": 2200.0}), serde_json::json!({"z_agl_below_m": 800.0})] {
        let mut f = base.clone();
        let mut trig = serde_json::json!({"type": "python_function", "rule": "y[5] < 0 and below", "vz_below_m_s": 0});
        trig.as_object_mut().unwrap().extend(below.as_object().unwrap().clone());
        f.inputs["rocket"]["parachutes"][main]["trigger"] = trig;
        let conv = f.convert(DragVariant::A, "calm").unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(conv.flight.parachutes, numeric.flight.parachutes, "{below}");
    }
    // Each part of a key may be spelt another unambiguous way (Valkyrie's record writes
    // `height_agl_below_m`); a height without its datum is not guessed.
    for (key, canonical) in [
        ("vertical_speed_below_m_s", Some("vz_below_m_s")),
        ("v_z_below_m_s", Some("vz_below_m_s")),
        ("height_agl_below_m", Some("z_agl_below_m")),
        ("altitude_asl_above_m", Some("z_asl_above_m")),
        ("h_agl_above_m", Some("z_agl_above_m")),
        ("height_below_m", None),
        ("z_msl_below_m", None),
        ("vz_above_m_s", None),
    ] {
        assert_eq!(hpr_validate::rocketpy::trigger_condition(key), canonical, "{key}");
    }
    let mut spelt = base.clone();
    spelt.inputs["rocket"]["parachutes"][main]["trigger"] =
        serde_json::json!({"type": "python_function", "vertical_speed_below_m_s": 0, "height_agl_below_m": 800});
    let conv = spelt.convert(DragVariant::A, "calm").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(conv.flight.parachutes, numeric.flight.parachutes);
    for (trig, says) in [
        (
            serde_json::json!({"type": "python_function", "vz_below_m_s": 0, "z_agl_below_m": 800, "height_agl_below_m": 800}),
            "given twice",
        ),
        (
            serde_json::json!({"type": "python_function", "vz_below_m_s": 0, "height_below_m": 800}),
            "/trigger/height_below_m",
        ),
        (serde_json::json!({"type": "python_function", "vz_below_m_s": -5, "z_agl_below_m": 800}), "descending"),
        (serde_json::json!({"type": "python_function", "rule": "y[2] > 0"}), "no condition"),
    ] {
        let mut f = base.clone();
        f.inputs["rocket"]["parachutes"][main]["trigger"] = trig.clone();
        let err = f.convert(DragVariant::A, "calm").unwrap_err().to_string();
        assert!(err.contains(&format!("/rocket/parachutes/{main}")) && err.contains(says), "{trig}: {err}");
    }

    // RocketPy's eccentricities fly as hpr's offsets (ADR 0042): the rocket's final cp and thrust
    // eccentricities, turned from RocketPy's body axes (rolled by the rail buttons' 45°) into
    // hpr's: (0.01, 0.01) is (0, 0.01·√2). One the record keeps without those final values is
    // refused, not flown as zero (it was, 5 % high on a test Calisto); zero ones change nothing.
    let mut off_axis = base.clone();
    let ecc = |cx: f64, cy: f64, tx: f64, ty: f64| serde_json::json!({"cp_eccentricity_x": cx, "cp_eccentricity_y": cy, "thrust_eccentricity_x": tx, "thrust_eccentricity_y": ty});
    off_axis.inputs["rocket"]["eccentricity"] = ecc(0.01, 0.01, 0.01, 0.01);
    let conv = off_axis.convert(DragVariant::A, "calm").unwrap_or_else(|e| panic!("{e}"));
    let o = conv.flight.rocket.offsets.clone().expect("offsets");
    let r2 = 0.01 * 2f64.sqrt();
    assert!(o.aero_m[0].abs() < 1e-17 && (o.aero_m[1] - r2).abs() < 1e-17 && o.thrust_m == o.aero_m, "{o:?}");
    // The turn's direction: at 30°, RocketPy's x is hpr's (cos 30°, sin 30°).
    let mut turned = off_axis.clone();
    turned.inputs["rocket"]["rail_buttons"][0]["angular_position"] = 30.0.into();
    turned.inputs["rocket"]["eccentricity"] = ecc(0.0, 0.0, 0.01, 0.0);
    let o = turned.convert(DragVariant::A, "calm").unwrap_or_else(|e| panic!("{e}")).flight.rocket.offsets.unwrap();
    assert!((o.thrust_m[0] - 0.01 * 30f64.to_radians().cos()).abs() < 1e-17 && (o.thrust_m[1] - 0.005).abs() < 1e-17);
    assert_eq!(o.aero_m, [0.0, 0.0]);
    // Flown: RocketPy 1.13.0 on these inputs (`add_cm_eccentricity(-0.01, -0.01)` on the
    // Calisto `rocketpy_case.py` builds, a_calm) reaches 3126.68 m; with its two known faults
    // corrected (freed at the last rail button, com_to_cdm's sign: docs/validation.md, "Calm
    // drifts") 2981.42 m, its apogee 1606.45 m south and its landing 1778.31 m south. The offsets
    // turn the rocket hard off the rail, where those faults weigh most (hpr is 4.7% under
    // RocketPy as it is). hpr is within 0.3% of the corrected apogee and 1% of its drifts
    // (measured −0.07%, +0.65% and +0.57%): the offsets' moments are the same, the rest is the
    // X
    let m = hpr_validate::measure::fly(&conv).unwrap_or_else(|e| panic!("{e}"));
    let (apogee, apogee_north, landing_north) =
        (m.apogee_agl_m.expect("apogee"), m.apogee_north_m.expect("apogee"), m.landing_north_m.expect("landing"));
    assert!((apogee / 2981.42 - 1.0).abs() < 3e-3, "apogee {apogee} m");
    assert!((apogee_north / -1606.45 - 1.0).abs() < 1e-2, "apogee {apogee_north} m north");
    assert!((landing_north / -1778.31 - 1.0).abs() < 1e-2, "landing {landing_north} m north");
    eprintln!("{m:?}");
    let mut partial = base.clone();
    partial.inputs["rocket"]["eccentricity"] =
        serde_json::json!({"cp_eccentricity_x": 0.0, "thrust_eccentricity_y": 0.01});
    let err = partial.convert(DragVariant::A, "calm").unwrap_err().to_string();
    assert!(err.contains("/rocket/eccentricity/thrust_eccentricity_y") && err.contains("final"), "{err}");
    let mut no_angle = off_axis.clone();
    no_angle.inputs["rocket"]["rail_buttons"][0].as_object_mut().unwrap().remove("angular_position");
    let err = no_angle.convert(DragVariant::A, "calm").unwrap_err().to_string();
    assert!(err.contains("/rocket/rail_buttons/0/angular_position"), "{err}");
    off_axis.inputs["rocket"]["eccentricity"] = ecc(0.0, 0.0, 0.0, 0.0);
    assert_eq!(off_axis.convert(DragVariant::A, "calm").unwrap_or_else(|e| panic!("{e}")).flight, numeric.flight);

    // RocketPy's flight ended at apogee (`terminate_on_apogee`, its SEB example): hpr's ends there
    // too (`stop_at: apogee`), with the whole flight's apogee and maxima, and no landing (its
    // maxima had been its whole flight's, descent included).
    let whole = hpr_validate::measure::fly(&numeric).unwrap_or_else(|e| panic!("{e}"));
    let mut to_apogee = base.clone();
    to_apogee.inputs["flight_kwargs"]["terminate_on_apogee"] = true.into();
    let conv = to_apogee.convert(DragVariant::A, "calm").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(
        (conv.flight.settings.stop_at, numeric.flight.settings.stop_at),
        (hpr_service::wire::StopAtSpec::Apogee, hpr_service::wire::StopAtSpec::Ground)
    );
    let up = hpr_validate::measure::fly(&conv).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!((up.apogee_agl_m, up.max_speed_m_s), (whole.apogee_agl_m, whole.max_speed_m_s));
    assert!(whole.impact_time_s.is_some() && up.impact_time_s.is_none(), "{:?}", up.impact_time_s);

    // A launch angle left out is RocketPy's `Flight` default (80°, 90°), said so.
    let mut unaimed = base.clone();
    let kwargs = unaimed.inputs["flight_kwargs"].as_object_mut().unwrap();
    kwargs.remove("inclination");
    kwargs.remove("heading");
    let conv = unaimed.convert(DragVariant::A, "calm").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!((conv.flight.launch.inclination_deg, conv.flight.launch.heading_deg), (80.0, 90.0));
    assert_eq!(conv.inputs.iter().filter(|i| i.input == "launch" && i.note.contains("RocketPy's default")).count(), 2);

    // Every parachute flies RocketPy's added air, k_a (2/3)π R² H (ADR 0010 amendment), less
    // that of the parachute it replaces, as its C_D·S: at the default size (R = H =
    // √(C_D·S/(1.4π))) and at a size the case gives. One that carries less air than the one it
    // replaces is refused. 1e-12 is the rounding of the volumes.
    let volume = |p: &serde_json::Value, r: f64, h: f64| {
        p["added_mass_coefficient"].as_f64().unwrap() * (2.0 / 3.0) * std::f64::consts::PI * r * r * h
    };
    let chutes = &base.inputs["rocket"]["parachutes"];
    let r_of = |k: usize| (chutes[k]["cd_s_m2"].as_f64().unwrap() / (1.4 * std::f64::consts::PI)).sqrt();
    let (v_main, v_drogue) =
        (volume(&chutes[main], r_of(main), r_of(main)), volume(&chutes[drogue], r_of(drogue), r_of(drogue)));
    let flown = |c: &hpr_validate::rocketpy::Converted, name: &str| {
        c.flight.parachutes.iter().find(|p| p.name == name).expect("flown").added_air_m3
    };
    assert!((flown(&numeric, "Drogue") - v_drogue).abs() < 1e-12);
    assert!((flown(&numeric, "Main") - (v_main - v_drogue)).abs() < 1e-12);
    let mut sized = base.clone();
    sized.inputs["rocket"]["parachutes"][drogue]["radius_m"] = 1.5.into();
    sized.inputs["rocket"]["parachutes"][drogue]["height_m"] = 1.5.into();
    let conv = sized.convert(DragVariant::A, "calm").unwrap_or_else(|e| panic!("{e}"));
    let v_sized = volume(&chutes[drogue], 1.5, 1.5);
    assert!(
        (flown(&conv, "Drogue") - v_sized).abs() < 1e-12 && (flown(&conv, "Main") - (v_main - v_sized)).abs() < 1e-12
    );
    sized.inputs["rocket"]["parachutes"][drogue]["radius_m"] = 1.6.into();
    let err = sized.convert(DragVariant::A, "calm").unwrap_err().to_string();
    assert!(err.contains(&format!("/rocket/parachutes/{main}")) && err.contains("added air"), "{err}");

    // What the audit of the fields the converter did not read found to be dropped silently where
    // a case gives it: a pressure reference for the thrust is flown (hpr has RocketPy's term);
    // trigger noise and grains burning at their cores alone are said to be left out.
    assert_eq!(numeric.flight.motors[0].reference_pressure_pa, None);
    let mut more = base.clone();
    more.inputs["rocket"]["motor"]["rocketpy_attrs"]["reference_pressure"] = 101_325.0.into();
    more.inputs["rocket"]["motor"]["rocketpy_attrs"]["only_radial_burn"] = true.into();
    more.inputs["rocket"]["parachutes"][drogue]["noise_bias_std_corr"] = serde_json::json!([0, 8.3, 0.5]);
    let conv = more.convert(DragVariant::A, "calm").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(conv.flight.motors[0].reference_pressure_pa, Some(101_325.0));
    assert!(conv.inputs.iter().any(|i| i.input == "motor" && i.note.contains("only_radial_burn")), "{:?}", conv.inputs);
    assert!(conv.inputs.iter().any(|i| i.input == "parachutes" && i.note.contains("noise")), "{:?}", conv.inputs);
    assert!(!numeric.inputs.iter().any(|i| i.note.contains("noise") || i.note.contains("only_radial_burn")));

    // An inertia no body has (Halcyon's example: I_33 = 70.074 kg·m² beside I_11 = I_22 = 24.56)
    // is refused under the case's own field.
    let mut impossible = base.clone();
    impossible.inputs["rocket"]["inertia_without_motor_about_own_cm_kgm2"]["I_33"] = 70.074.into();
    let err = impossible.convert(DragVariant::A, "calm").unwrap_err().to_string();
    assert!(err.contains("/rocket/inertia_without_motor_about_own_cm_kgm2/I_33") && err.contains("no body"), "{err}");
    let mut smaller = base.clone();
    smaller.inputs["rocket"]["parachutes"][main]["cd_s_m2"] = 0.5.into();
    let err = smaller.convert(DragVariant::A, "calm").unwrap_err().to_string();
    assert!(err.contains(&format!("/rocket/parachutes/{main}/cd_s_m2")), "{err}");

    // A header-less copy of Calisto's RASP file, in a folder of its own.
    let root = std::env::temp_dir().join(format!("hpr-validate-forms-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
    std::fs::create_dir_all(root.join("cases")).unwrap();
    std::fs::create_dir_all(root.join("data/motors")).unwrap();
    let shared = cases_dir().join("../data");
    for d in ["rockets", "airfoils"] {
        std::os::unix::fs::symlink(shared.join(d), root.join("data").join(d)).unwrap();
    }
    let eng = std::fs::read_to_string(shared.join("motors/cesaroni/Cesaroni_M1670.eng")).unwrap();
    let headerless: String = eng.lines().skip(1).map(|l| format!("{l}\n")).collect();
    std::fs::write(root.join("data/motors/headerless.eng"), headerless).unwrap();
    let mut doc = base.inputs.clone();
    doc["rocket"]["motor"]["constructor_kwargs"]["thrust_source"] = "data/motors/headerless.eng".into();
    doc["flight_kwargs"]["max_time"] = 100.0.into();
    let path = root.join("cases/calisto_inputs.json");
    std::fs::write(&path, doc.to_string()).unwrap();
    let c = Case::load(&path).unwrap();
    let conv = c.convert(DragVariant::A, "calm").unwrap_or_else(|e| panic!("{e}"));
    let thrust = conv.inputs.iter().find(|i| i.input == "thrust").unwrap();
    assert!(
        thrust.note.contains("not one hpr reads") && thrust.note.contains("RocketPy's curve as used"),
        "{}",
        thrust.note
    );
    assert!(matches!(conv.flight.motors[0].thrust, ThrustSpec::Points(_)));
    assert_eq!(conv.flight.settings.time_cap_s, 100.0);
    let m = hpr_validate::measure::fly(&conv).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!((m.termination.as_str(), m.end_time_s), ("time_cap", 100.0));
    // RocketPy's results of a flight stopped at max_time: its last state is compared with hpr's.
    let results = serde_json::json!({"terminated_by_impact": false, "impact_time_s": 100.0,
        "impact_speed_m_s": m.end_speed_m_s, "landing_x_m_east": m.end_east_m, "landing_y_m_north": m.end_north_m});
    let cmp = hpr_validate::report::compare("calisto", "a_calm", "calm", &results, &m);
    for metric in ["impact_time_s", "impact_speed_m_s", "landing_x_m_east", "landing_y_m_north"] {
        let r = cmp.rows.iter().find(|r| r.metric == metric).unwrap();
        assert_eq!(r.diff_abs, Some(0.0), "{metric}: {r:?}");
    }
    // Stopped before its apogee, RocketPy has no apogee: the row has nothing to compare, and is
    // no failure of hpr's; a value hpr lacks where RocketPy has one still is.
    let no_apogee = serde_json::json!({"terminated_by_impact": false, "impact_time_s": 100.0, "apogee_m_agl": null});
    let mut unreached = m.clone();
    unreached.apogee_agl_m = None;
    let row = |results: &serde_json::Value, m: &hpr_validate::measure::Measured| {
        let cmp = hpr_validate::report::compare("calisto", "a_calm", "calm", results, m);
        cmp.rows.into_iter().find(|r| r.metric == "apogee_m_agl").unwrap().verdict
    };
    assert_eq!(row(&no_apogee, &unreached), hpr_validate::report::Verdict::Missing);
    let apogee = serde_json::json!({"terminated_by_impact": false, "impact_time_s": 100.0, "apogee_m_agl": 3000.0});
    assert_eq!(row(&apogee, &unreached), hpr_validate::report::Verdict::Fail);
    let mut bad = doc.clone();
    bad["flight_kwargs"]["initial_solution"] = serde_json::json!([0.0, 1.0]);
    std::fs::write(&path, bad.to_string()).unwrap();
    let err = Case::load(&path).unwrap().convert(DragVariant::A, "calm").unwrap_err().to_string();
    assert!(err.contains("flight_kwargs.initial_solution") && err.contains("the 14 numbers"), "{err}");
    std::fs::remove_dir_all(&root).unwrap();
}

/// One way to break a field of a case's inputs.
#[derive(Clone, Copy, Debug)]
enum Break {
    Delete,
    Null,
    Text,
    Number(f64),
    EmptyList,
}

/// Every field of `v` (lists of more than 8 items as wholes: a table broken in one row is the
/// table's case), as a path of object keys and list indices, with the ways to break it.
fn breakable(v: &serde_json::Value, path: &mut Vec<serde_json::Value>, out: &mut Vec<(Vec<serde_json::Value>, Break)>) {
    use serde_json::Value;
    if !path.is_empty() {
        let mut ways = vec![Break::Delete, Break::Null, Break::Text];
        match v {
            Value::Number(_) => ways.extend([-1.0, 0.0, 1e300, 1e-300].map(Break::Number)),
            Value::Array(_) => ways.push(Break::EmptyList),
            _ => {}
        }
        out.extend(ways.into_iter().map(|w| (path.clone(), w)));
    }
    match v {
        Value::Object(o) => {
            for (k, x) in o {
                if path.is_empty() && matches!(k.as_str(), "notes" | "python" | "rocketpy_version") {
                    continue;
                }
                path.push(Value::from(k.as_str()));
                breakable(x, path, out);
                path.pop();
            }
        }
        Value::Array(a) if a.len() <= 8 => {
            for (i, x) in a.iter().enumerate() {
                path.push(Value::from(i));
                breakable(x, path, out);
                path.pop();
            }
        }
        _ => {}
    }
}

fn apply_break(doc: &mut serde_json::Value, path: &[serde_json::Value], how: Break) {
    use serde_json::Value;
    let (last, parents) = path.split_last().expect("a field");
    let mut at = doc;
    for p in parents {
        at = match p {
            Value::String(k) => &mut at[k.as_str()],
            _ => &mut at[p.as_u64().expect("an index") as usize],
        };
    }
    let new = match how {
        Break::Delete => {
            match (at, last) {
                (Value::Object(o), Value::String(k)) => {
                    o.remove(k);
                }
                (Value::Array(a), i) => {
                    a.remove(i.as_u64().expect("an index") as usize);
                }
                _ => unreachable!("a field of an object or a list"),
            }
            return;
        }
        Break::Null => Value::Null,
        Break::Text => Value::from("x"),
        Break::Number(x) => Value::from(x),
        Break::EmptyList => Value::Array(Vec::new()),
    };
    match last {
        Value::String(k) => at[k.as_str()] = new,
        i => at[i.as_u64().expect("an index") as usize] = new,
    }
}

/// The converter on inputs it has never seen: every field of Calisto's inputs, and every fifth
/// of Camoes's (air brakes, a condition trigger, the day's weather) and Defiance's (a hybrid's
/// propellant table), broken one at a time (deleted, null, text, −1, 0, 1e300, 1e-300, an empty
/// list). Each broken case is refused with a reason or converts; each one that converts flies
/// or fails with an error, under a step cap of 20,000 that bounds the test's time. None may
/// panic: a panic is this test's failure. Measured: 3,779 broken cases, 543 refused with the
/// field, 3,212 flown (most fields of a record are RocketPy's descriptive or derived values the
/// converter does not read), and 24 failing in flight with an error, all of them at 1e300 (a
/// wind at Mach ∞, a state that overflows, a step size that collapses under a 1e300 m² canopy).
#[test]
fn regress_broken_inputs_are_refused_or_flown_never_a_panic() {
    let real = cases_dir().parent().expect("rocketpy/").join("realflights/cases");
    let (mut tried, mut refused, mut flown, mut failed) = (0, 0, 0, 0);
    for (dir, name, every) in [(cases_dir(), "calisto", 1), (real.clone(), "camoes", 5), (real, "defiance", 5)] {
        let path = dir.join(format!("{name}_inputs.json"));
        let base = Case::load(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let mut ways = Vec::new();
        breakable(&base.inputs, &mut Vec::new(), &mut ways);
        for (path, how) in ways.iter().step_by(every) {
            let mut c = base.clone();
            apply_break(&mut c.inputs, path, *how);
            tried += 1;
            match c.convert(DragVariant::A, "calm") {
                Err(e) => {
                    assert!(!e.to_string().is_empty(), "{name} {path:?} {how:?}: an empty reason");
                    refused += 1;
                }
                Ok(mut conv) => {
                    conv.flight.settings.max_steps = 20_000;
                    match hpr_validate::measure::fly(&conv) {
                        Ok(_) => flown += 1,
                        Err(e) => {
                            if failed < 30 {
                                eprintln!("{name} {path:?} {how:?}: {e}");
                            }
                            failed += 1
                        }
                    }
                }
            }
        }
    }
    eprintln!("{tried} broken cases: {refused} refused, {flown} flown, {failed} failed in flight");
    assert!(refused > 0 && flown > 0, "{tried} broken cases: {refused} refused, {flown} flown");
}

/// A trigger on the pressure (RocketPy's trigger functions of `p`, its parachutes' barometric
/// rule): Calisto's main, "descending and below 800 m", recorded instead as "descending and the
/// pressure above the air's 800 m above the ground", opens where the height trigger opens. The
/// converter finds the height at which the flight's air has that pressure (60 halvings of
/// 30 km) and raises it as it raises the height triggers (RocketPy's centre of dry mass stands
/// on its ground, hpr's above the rail's foot), so both fire at one height: within 1e-6 m and
/// 1e-6 s (the events are located to 1e-10 s at the 18 m/s of the drogue's descent; a pressure
/// not raised would fire 1.15 m, 0.06 s, lower).
#[test]
fn regress_pressure_trigger_opens_where_the_height_trigger_does() {
    use hpr_engine::recorder::{EventKind, Memory};
    let c = case("calisto");
    let main = c.inputs["rocket"]["parachutes"]
        .as_array()
        .expect("parachutes")
        .iter()
        .position(|p| p["name"] == "Main")
        .expect("a main");
    assert_eq!(c.inputs["rocket"]["parachutes"][main]["trigger"], 800);
    let by_height = c.convert(DragVariant::A, "calm").expect("converts");
    let sim = by_height.flight.build().expect("builds");
    let elevation = c.inputs["environments"]["calm"]["elevation_m"].as_f64().expect("elevation");
    let pressure = sim.env.atmosphere.air(elevation + 800.0).expect("air").pressure_pa;
    let mut baro = c.clone();
    baro.inputs["rocket"]["parachutes"][main]["trigger"] =
        serde_json::json!({"type": "python_function", "vz_below_m_s": 0, "pressure_above_pa": pressure});
    let by_pressure = baro.convert(DragVariant::A, "calm").expect("converts");
    let opened = |conv: &Converted| {
        let mut rec = Memory::default();
        conv.flight.build().expect("builds").run(&mut rec).expect("flies");
        let i = conv.flight.parachutes.iter().position(|p| p.name == "Main").expect("the main flies");
        rec.events.iter().find(|e| e.kind == EventKind::ParachuteTrigger { index: i }).expect("triggers").sample
    };
    let (h, p) = (opened(&by_height), opened(&by_pressure));
    assert!(p.h_cm_rate_m_s < 0.0, "on the way down");
    assert!((p.h_cm_m - h.h_cm_m).abs() < 1e-6, "pressure trigger {} m, height trigger {} m", p.h_cm_m, h.h_cm_m);
    assert!((p.t_s - h.t_s).abs() < 1e-6, "pressure trigger at {} s, height trigger at {} s", p.t_s, h.t_s);
}
