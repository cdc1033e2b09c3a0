//! The airframe's normal force against RocketPy 1.13.0 on its example rockets.
//!
//! Provenance: `rocketpy/cases/<case>_inputs.json` in the reference directory (see its
//! README.md), written by RocketPy 1.13.0: each aerodynamic surface's geometry, position, local
//! centre of pressure `cpz` and lift slope `rocketpy_clalpha_vs_mach` on the surface's own
//! reference area (π r² of its `rocket_radius`), and the rocket's static margin at t = 0.
//!
//! Positions: RocketPy measures them along its user axis, `tail_to_nose` (increasing towards
//! the nose) or `nose_to_tail`, from an origin of the example's choosing. The nose cone's
//! position is its tip, so a position z is the station s = σ (z_nose − z) aft of the nose tip,
//! σ = +1 for `tail_to_nose` and −1 for `nose_to_tail`, and a surface's centre of pressure
//! (RocketPy: z − σ cpz) is at station s + cpz.
//!
//! Tolerances: hpr uses the same closed forms as RocketPy for these surfaces (Barrowman's
//! nose and conical-transition slopes and centres, Diederich's fin correlation with RocketPy's
//! β and interference factor, the tangent-ogive volume), evaluated in double precision; the
//! differences are rounding of a different order of operations, about 1e-15. The bound 1e-9
//! relative leaves room for that and for the 17-digit JSON numbers, and still catches any change
//! of formula: the nearest alternatives (plain Prandtl–Glauert to Mach 1, Barrowman's exact
//! LV-Haack CP) differ by more than 1e-3.

use hpr_engine::frames::Mat3;
use hpr_engine::rocket::{
    cp_station_m, Airframe, Component, FinSet, MassOverride, NoseCone, NoseShape, PartMass, Placed, Surface, Transition,
};
use serde_json::Value;
use std::f64::consts::PI;
use std::path::PathBuf;

const CASES: [&str; 4] = ["calisto", "ndrt2020", "prometheus2022", "valetudo"];
/// Same formulas in double precision: see the module doc.
const REL_TOL: f64 = 1e-9;

fn reference_dir() -> PathBuf {
    std::env::var_os("HPR_REFERENCE_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../shared/reference")))
}

fn load(case: &str) -> Value {
    let path = reference_dir().join("rocketpy/cases").join(format!("{case}_inputs.json"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| {
        panic!("reference data missing: cannot read {} ({e}); set HPR_REFERENCE_DIR", path.display())
    });
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: not JSON ({e})", path.display()))
}

fn num(v: &Value, key: &str) -> f64 {
    v[key].as_f64().unwrap_or_else(|| panic!("field {key} missing or not a number in {v}"))
}

fn z_of(surface: &Value) -> f64 {
    surface["position_rocket_frame_xyz"][2].as_f64().expect("surface position z")
}

/// A RocketPy case rebuilt as an hpr airframe, with what the test compares.
struct Case {
    name: &'static str,
    airframe: Airframe,
    reference_area_m2: f64,
    radius_m: f64,
    /// σ and z_nose of the position conversion.
    sigma: f64,
    z_nose: f64,
    rocket: Value,
}

impl Case {
    fn station(&self, z: f64) -> f64 {
        self.sigma * (self.z_nose - z)
    }
}

fn build(name: &'static str) -> Case {
    let doc = load(name);
    let rocket = doc["rocket"].clone();
    let sigma = match rocket["coordinate_system_orientation"].as_str() {
        Some("tail_to_nose") => 1.0,
        Some("nose_to_tail") => -1.0,
        other => panic!("{name}: unknown coordinate_system_orientation {other:?}"),
    };
    let surfaces = rocket["aerodynamic_surfaces"].as_array().expect("aerodynamic_surfaces").clone();
    let nose = surfaces.iter().find(|s| s["type"] == "NoseCone").expect("a nose cone");
    let z_nose = z_of(nose);
    let station = |z: f64| sigma * (z_nose - z);
    // The airframe's mass is RocketPy's declared one; the parts weigh nothing here.
    let no_mass = PartMass::Given { mass_kg: 0.0, cg_from_fore_m: None };
    let mut components = Vec::new();
    for s in &surfaces {
        let at = station(z_of(s));
        let component = match s["type"].as_str() {
            Some("NoseCone") => {
                let kind = s["kind"].as_str().unwrap().replace(' ', "").to_lowercase();
                let shape = match kind.as_str() {
                    "vonkarman" => NoseShape::VonKarman,
                    "tangent" | "ogive" | "tangentogive" => NoseShape::Ogive,
                    "conical" => NoseShape::Conical,
                    "elliptical" => NoseShape::Elliptical,
                    other => panic!("{name}: nose kind {other} not mapped in this test"),
                };
                Component::NoseCone(NoseCone {
                    shape,
                    length_m: num(s, "length"),
                    base_radius_m: num(s, "base_radius"),
                    surface: Surface::default(),
                    mass: no_mass,
                })
            }
            Some("TrapezoidalFins") => {
                let g = &s["geometry"];
                // RocketPy's section slope is its airfoil table's slope at zero angle: the first
                // segment of the linear interpolation it differentiates there.
                let slope = s.get("airfoil").filter(|a| !a.is_null()).map(|a| {
                    let t = a["table_as_loaded"].as_array().unwrap();
                    let p = |i: usize, j: usize| t[i][j].as_f64().unwrap();
                    let per = (p(1, 1) - p(0, 1)) / (p(1, 0) - p(0, 0));
                    match a["angle_unit"].as_str() {
                        Some("degrees") => per * 180.0 / PI,
                        _ => per,
                    }
                });
                Component::FinSet(FinSet::trapezoidal(
                    s["n"].as_u64().unwrap() as u32,
                    num(s, "root_chord"),
                    num(g, "tip_chord"),
                    num(s, "span"),
                    num(g, "sweep_length"),
                    0.0,
                    num(s, "cant_angle_rad"),
                    num(s, "rocket_radius"),
                    slope,
                    no_mass,
                ))
            }
            Some("Tail") => Component::Transition(Transition {
                length_m: num(s, "length"),
                fore_radius_m: num(s, "top_radius"),
                aft_radius_m: num(s, "bottom_radius"),
                shape: NoseShape::Conical,
                surface: Surface::default(),
                mass: no_mass,
            }),
            other => panic!("{name}: surface type {other:?} not mapped in this test"),
        };
        components.push(Placed { station_m: at, component });
    }
    let i = &rocket["inertia_without_motor_about_own_cm_kgm2"];
    let inertia = nalgebra::Matrix3::new(
        num(i, "I_11"),
        num(i, "I_12"),
        num(i, "I_13"),
        num(i, "I_12"),
        num(i, "I_22"),
        num(i, "I_23"),
        num(i, "I_13"),
        num(i, "I_23"),
        num(i, "I_33"),
    );
    let mass_override = MassOverride {
        mass_kg: num(&rocket, "mass_without_motor_kg"),
        cg_station_m: station(num(&rocket, "center_of_mass_without_motor_m")),
        inertia_cg: Mat3::from_raw(inertia),
    };
    let airframe = Airframe::new(components, Some(mass_override)).unwrap_or_else(|e| panic!("{name}: {e}"));
    Case {
        name,
        airframe,
        reference_area_m2: num(&rocket, "reference_area_m2"),
        radius_m: num(&rocket, "radius_m"),
        sigma,
        z_nose,
        rocket,
    }
}

fn rel(a: f64, b: f64) -> f64 {
    if b == 0.0 {
        a.abs()
    } else {
        (a / b - 1.0).abs()
    }
}

/// Every surface's lift slope at each Mach number RocketPy sampled (0 to 2), and its centre of
/// pressure station, match RocketPy's. RocketPy's slopes are on each surface's own reference
/// area; they are put on the rocket's by the ratio of the areas, as its `Rocket` does.
#[test]
fn val_rocketpy_surface_slopes_and_centres_of_pressure() {
    let mut worst_slope: f64 = 0.0;
    let mut worst_cp_m: f64 = 0.0;
    for name in CASES {
        let case = build(name);
        let ours = case.airframe.lift_surfaces(case.reference_area_m2);
        let theirs = case.rocket["aerodynamic_surfaces"].as_array().unwrap();
        assert_eq!(ours.len(), theirs.len(), "{name}: one lift surface per RocketPy surface");
        for (o, t) in ours.iter().zip(theirs) {
            let area_ratio = num(t, "reference_area") / case.reference_area_m2;
            for p in t["rocketpy_clalpha_vs_mach"].as_array().unwrap() {
                let (mach, cla) = (p[0].as_f64().unwrap(), p[1].as_f64().unwrap());
                let e = rel(o.cn_alpha.at(mach), cla * area_ratio);
                worst_slope = worst_slope.max(e);
                assert!(
                    e < REL_TOL,
                    "{name} {}: CNα at Mach {mach} {} vs RocketPy {}",
                    o.name,
                    o.cn_alpha.at(mach),
                    cla * area_ratio
                );
            }
            let cp = case.station(z_of(t)) + num(t, "cpz");
            let e = (o.station_m.at(0.0) - cp).abs();
            worst_cp_m = worst_cp_m.max(e);
            assert!(
                e < REL_TOL * cp.abs().max(1.0),
                "{name} {}: CP station {} vs RocketPy {cp}",
                o.name,
                o.station_m.at(0.0)
            );
        }
    }
    eprintln!("worst relative CNα difference {worst_slope:e}; worst CP difference {worst_cp_m:e} m");
}

/// The whole rocket's centre of pressure against Mach and RocketPy's static margin at t = 0,
/// (cp − cg)/(2 r) in calibres at Mach 0 with the centre of mass RocketPy gives at ignition
/// (its motor included, which the airframe alone does not know).
#[test]
fn val_rocketpy_static_margin_and_total_cp() {
    let mut worst_margin: f64 = 0.0;
    let mut worst_cp: f64 = 0.0;
    for name in CASES {
        let case = build(name);
        let surfaces = case.airframe.lift_surfaces(case.reference_area_m2);
        for p in case.rocket["cp_position_vs_mach_m"].as_array().unwrap() {
            let (mach, z_cp) = (p[0].as_f64().unwrap(), p[1].as_f64().unwrap());
            let ours = cp_station_m(&surfaces, mach).expect("a non-zero total slope");
            let e = (ours - case.station(z_cp)).abs();
            worst_cp = worst_cp.max(e);
            // A station of about 1 m: 1e-9 relative is 1e-9 m.
            assert!(e < REL_TOL, "{name}: total CP at Mach {mach} {ours} vs RocketPy {}", case.station(z_cp));
        }
        let cg = case.station(num(&case.rocket, "center_of_mass_t0_m"));
        let margin = (cp_station_m(&surfaces, 0.0).unwrap() - cg) / (2.0 * case.radius_m);
        let theirs = num(&case.rocket, "static_margin_t0_cal");
        let e = rel(margin, theirs);
        worst_margin = worst_margin.max(e);
        assert!(e < REL_TOL, "{}: static margin {margin} vs RocketPy {theirs} calibres", case.name);
    }
    eprintln!("worst total-CP difference {worst_cp:e} m; worst relative static-margin difference {worst_margin:e}");
}

/// The fins' interference factors and roll geometry equal the numbers RocketPy reports for
/// the same fins (its `lift_interference_factor`, `roll_forcing_interference_factor`,
/// `roll_damping_interference_factor`, `Yma`, `roll_geometrical_constant`): same closed forms.
#[test]
fn val_rocketpy_fin_interference_and_roll_geometry() {
    let mut worst: f64 = 0.0;
    for name in CASES {
        let case = build(name);
        let theirs = case.rocket["aerodynamic_surfaces"].as_array().unwrap();
        for (p, t) in case.airframe.components().iter().zip(theirs) {
            if let Component::FinSet(f) = &p.component {
                let k = f.interference();
                let g = &t["geometry"];
                for (ours, key) in [
                    (k.lift, "lift_interference_factor"),
                    (k.roll_forcing, "roll_forcing_interference_factor"),
                    (k.roll_damping, "roll_damping_interference_factor"),
                    (k.y_mac_m, "Yma"),
                    (k.roll_constant_m4, "roll_geometrical_constant"),
                ] {
                    let e = rel(ours, num(g, key));
                    worst = worst.max(e);
                    assert!(e < REL_TOL, "{name}: {key} {ours} vs RocketPy {}", num(g, key));
                }
            }
        }
    }
    eprintln!("worst relative fin-factor difference {worst:e}");
}

/// RocketPy's declared dry mass, converted to stations, is what the airframe reports.
#[test]
fn val_rocketpy_declared_mass_becomes_the_airframe_mass() {
    for name in CASES {
        let case = build(name);
        let rb = case.airframe.mass_properties();
        assert_eq!(rb.mass_kg, num(&case.rocket, "mass_without_motor_kg"), "{name}");
        let cg = case.station(num(&case.rocket, "center_of_mass_without_motor_m"));
        assert!((rb.cg_station_m - cg).abs() < 1e-15, "{name}: {} vs {cg}", rb.cg_station_m);
        let i33 = num(&case.rocket["inertia_without_motor_about_own_cm_kgm2"], "I_33");
        assert_eq!(rb.inertia_cg.m[(2, 2)], i33, "{name}");
    }
}

/// The computed normal force (ADR 0026) with body lift off, against RocketPy's on its four
/// examples, per surface and as a static margin. At Mach 0 to 0.5 the two share every formula
/// (Barrowman's noses and tails, Diederich's fins with the section slope over √(1 − M²), the
/// same interference factors), so each surface's slope and centre of pressure agree to 1e-9;
/// from Mach 0.8 they part (RocketPy holds its β at 0.6, the computed model joins a
/// supersonic one), which is not compared. The static margin at t = 0 is within 0.1 calibre
/// (the bar; measured the same 4e-14 as the RocketPy model).
#[test]
fn val_rocketpy_computed_normal_force_without_body_lift() {
    use hpr_engine::aero::{computed_lift, BuildOptions};
    let mut worst_margin: f64 = 0.0;
    for name in CASES {
        let case = build(name);
        let mut opts = BuildOptions::new(2.0 * case.radius_m);
        opts.body_lift = false;
        let lift = computed_lift(case.airframe.components(), &opts);
        let theirs = case.rocket["aerodynamic_surfaces"].as_array().unwrap();
        assert_eq!(lift.kinds().len(), theirs.len(), "{name}: one surface per RocketPy surface");
        for (k, t) in theirs.iter().enumerate() {
            let area_ratio = num(t, "reference_area") / case.reference_area_m2;
            for p in t["rocketpy_clalpha_vs_mach"].as_array().unwrap() {
                let (mach, cla) = (p[0].as_f64().unwrap(), p[1].as_f64().unwrap());
                if mach > 0.5 {
                    continue;
                }
                let (ours, x) = lift.surface_at(k, mach);
                assert!(
                    rel(ours, cla * area_ratio) < REL_TOL,
                    "{name} surface {k} at Mach {mach}: {ours} vs {}",
                    cla * area_ratio
                );
                let cp = case.station(z_of(t)) + num(t, "cpz");
                assert!((x - cp).abs() < REL_TOL * cp.abs().max(1.0), "{name} surface {k}: CP {x} vs {cp}");
            }
        }
        let cg = case.station(num(&case.rocket, "center_of_mass_t0_m"));
        let margin = (lift.cp_station_m(0.0).unwrap() - cg) / (2.0 * case.radius_m);
        let d = (margin - num(&case.rocket, "static_margin_t0_cal")).abs();
        worst_margin = worst_margin.max(d);
        assert!(d < 0.1, "{name}: static margin {margin} vs RocketPy's");
    }
    eprintln!("worst static-margin difference {worst_margin:e} calibres");
}
