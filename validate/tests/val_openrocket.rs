//! hpr against OpenRocket 23.09 on OpenRocket's own example designs (issue 10).
//!
//! Provenance: `openrocket/` in the reference directory (its README.md and aero/README.md):
//! OpenRocket 23.09 built from its release-23.09 tag, its `BarrowmanCalculator` at ISA sea level
//! on each design's geometry (`aero/<design>.json`), and its flights of each design's first
//! simulation in calm air (`flights/examples_sim0.json`), with its motors (`motors/`).
//!
//! The bars and their tolerances are argued in `validate/src/openrocket_report.rs`;
//! `docs/validation-openrocket.md` gives every number.

use std::path::PathBuf;

use hpr_validate::openrocket_compare::{run_dir, DesignResult};
use hpr_validate::openrocket_report::{bars, rel, APOGEE_TOL, CD_TOL, CN_ALPHA_TOL, CP_TOL};

fn reference_dir() -> PathBuf {
    let root = std::env::var_os("HPR_REFERENCE_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../shared/reference")));
    let dir = root.join("openrocket");
    assert!(dir.join("aero").is_dir(), "reference data missing: {} has no aero/; set HPR_REFERENCE_DIR", dir.display());
    dir
}

fn all() -> Vec<DesignResult> {
    let all = run_dir(&reference_dir()).unwrap_or_else(|e| panic!("the comparison failed: {e}"));
    // The reference holds 13 designs; at least the single-stage, on-axis ones are built.
    assert!(all.len() >= 13, "expected at least 13 designs, found {}", all.len());
    assert!(all.iter().filter(|d| d.unsupported.is_none()).count() >= 9, "fewer than 9 designs built");
    all
}

/// The built rocket weighs what OpenRocket's does at launch, and its centre of mass is where
/// OpenRocket's own flight has it: the comparison is of aerodynamics and flight, not of mass
/// models.
#[test]
fn val_openrocket_launch_mass_and_centre() {
    for d in all().iter().filter(|d| d.unsupported.is_none()) {
        let m = d.mass.as_ref().unwrap_or_else(|| panic!("{}: no flight was built", d.design));
        // The masses are OpenRocket's own per component, summed: equal to rounding (measured 5.6e-16).
        let dm = rel(Some(m.hpr_launch_mass_kg), Some(m.openrocket_launch_mass_kg)).unwrap();
        assert!(dm.abs() < 1e-12, "{}: launch mass differs by {dm:e}", d.design);
        // OpenRocket's time series starts 0.01 s into the burn; the propellant burnt by then moves
        // the centre by well under a millimetre (measured at most 0.55 mm), so 1 mm. The
        // configuration's `launch_cg_x_m` is not used: OpenRocket's `calculateLaunch` places the
        // motor differently from its own simulation (6.7 mm on "Dual parachute deployment").
        let (_, _, cg) = m.openrocket_flight_first_row.unwrap_or_else(|| panic!("{}: no time series", d.design));
        let dx = m.hpr_launch_cg_x_m - cg;
        assert!(dx.abs() < 1e-3, "{}: launch centre of mass {dx:+.2e} m from OpenRocket's flight", d.design);
    }
}

/// C_Nα and the centre of pressure within 3 % of OpenRocket's at Mach ≤ 0.5, α = 0, on every
/// design built (the one- and two-fin sets of "Simulation extensions" included: hpr gives each
/// fin its own roll position, as OpenRocket does).
#[test]
fn val_openrocket_subsonic_normal_force() {
    let all = all();
    assert_eq!((CN_ALPHA_TOL, CP_TOL), (0.03, 0.03)); // argued in openrocket_report.rs
    let mut failed = Vec::new();
    let mut scored = 0;
    for b in bars(&all).iter().filter(|b| b.bar == "cn_alpha" || b.bar == "cp") {
        scored += 1;
        eprintln!("{} {}: worst {:+.3e} at {}", b.design, b.bar, b.worst_rel.unwrap_or(f64::NAN), b.at);
        if !b.holds() {
            failed.push(format!("{} {}: {:?} at {}", b.design, b.bar, b.worst_rel, b.at));
        }
    }
    assert!(scored >= 18, "expected at least 9 designs scored on both bars, found {scored} bars");
    assert!(failed.is_empty(), "outside 3 %:\n{}", failed.join("\n"));
}

/// hpr's own total C_D within 10 % of OpenRocket's below Mach 0.8 (α = 0) on every design
/// built, and its calm apogee on its own aerodynamics within 5 % of OpenRocket's on every
/// single-stage design built (tolerances argued in openrocket_report.rs).
#[test]
fn val_openrocket_drag_and_calm_apogee() {
    let all = all();
    assert_eq!((CD_TOL, APOGEE_TOL), (0.10, 0.05));
    let b = bars(&all);
    let mut failed = Vec::new();
    for x in b.iter().filter(|b| b.bar == "cd_total" || b.bar == "apogee") {
        eprintln!("{} {}: worst {:+.3e} at {}", x.design, x.bar, x.worst_rel.unwrap_or(f64::NAN), x.at);
        if !x.holds() {
            failed.push(format!("{} {}: {:?} at {}", x.design, x.bar, x.worst_rel, x.at));
        }
    }
    let scored = |name: &str| b.iter().filter(|x| x.bar == name).count();
    assert!(scored("cd_total") >= 9 && scored("apogee") >= 9, "fewer than 9 designs scored");
    assert!(failed.is_empty(), "outside the bars:\n{}", failed.join("\n"));
}

/// On OpenRocket's own C_D against Mach, hpr's calm flight of every single-stage design built
/// (the supersonic one included) lands its apogee, largest speed and apogee time within 1 % of
/// OpenRocket's. The masses, motor curves, rod and air are the same; what is left is the normal
/// force (hpr's; the flights are calm and near vertical, so it barely acts), the drag's Reynolds
/// number (OpenRocket's table is at sea level, its flight's friction follows the altitude: a few
/// tenths of a percent of C_D at 2.5 km) and OpenRocket's integration (RK4 at its 0.05 s step,
/// apogee found at a step). Measured: at most 0.2 % on the apogees.
#[test]
fn val_openrocket_flight_on_openrocket_drag() {
    let all = all();
    let mut flown = 0;
    let mut failed = Vec::new();
    for d in all.iter().filter(|d| d.unsupported.is_none() && d.stage_count == 1) {
        for f in d.flights.iter().filter(|f| f.flight.ends_with("openrocket_drag")) {
            flown += 1;
            for (what, h, o) in [
                ("apogee", f.hpr.apogee_m, f.openrocket.apogee_m),
                ("max speed", f.hpr.max_speed_m_s, f.openrocket.max_speed_m_s),
                ("time to apogee", f.hpr.time_to_apogee_s, f.openrocket.time_to_apogee_s),
            ] {
                let r = rel(h, o);
                eprintln!(
                    "{} {} {what}: hpr {h:?}, OpenRocket {o:?}, {:+.3e}",
                    d.design,
                    f.flight,
                    r.unwrap_or(f64::NAN)
                );
                if !r.is_some_and(|r| r.abs() <= 0.01) {
                    failed.push(format!("{} {} {what}: hpr {h:?}, OpenRocket {o:?}", d.design, f.flight));
                }
            }
        }
    }
    // Nine calm flights and the supersonic one.
    assert!(flown >= 10, "expected at least 10 flights on OpenRocket's drag, found {flown}");
    assert!(failed.is_empty(), "outside 1 %:\n{}", failed.join("\n"));
}

/// A design the tool cannot build is listed with the component that stops it and why; the
/// others still run.
#[test]
fn val_openrocket_unbuilt_designs_name_the_component() {
    let all = all();
    let unbuilt: Vec<_> = all.iter().filter_map(|d| d.unsupported.as_ref().map(|u| (&d.design, u))).collect();
    // The reference holds two multi-stage designs, one with parallel boosters and one with pods.
    assert!(unbuilt.len() >= 4, "expected at least 4 unbuilt designs, found {unbuilt:?}");
    for (design, why) in unbuilt {
        assert!(why.contains("geometry/children/"), "{design}: the reason names no component: {why}");
        assert!(
            ["pods", "parallel boosters", "axial stage"].iter().any(|k| why.contains(k)),
            "{design}: unexpected reason: {why}"
        );
    }
}

/// The converter works from the format's fields, not from the designs it was written on: a
/// design edited as an unseen one might be (another nose shape, a pod set added, an unknown
/// aerodynamic kind) builds or says which component stops it and why.
#[test]
fn val_openrocket_converter_on_edited_designs() {
    let dir = reference_dir().join("aero");
    let first = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .min()
        .expect("a geometry file");
    let doc: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&first).unwrap()).unwrap();
    let tmp = std::env::temp_dir().join(format!("hpr-val-openrocket-{}", std::process::id()));
    std::fs::create_dir_all(&tmp).unwrap();
    let build = |doc: &serde_json::Value, name: &str| {
        let path = tmp.join(format!("{name}.json"));
        std::fs::write(&path, serde_json::to_string(doc).unwrap()).unwrap();
        hpr_validate::openrocket::Design::load(&path).unwrap().rocket()
    };
    // The first stage's first child is the nose cone in every design of the format's examples.
    let nose = "/geometry/children/0/children/0";
    assert_eq!(doc.pointer(&format!("{nose}/kind")).and_then(|k| k.as_str()), Some("NoseCone"));

    let mut power = doc.clone();
    *power.pointer_mut(&format!("{nose}/shape")).unwrap() = "POWER".into();
    *power.pointer_mut(&format!("{nose}/shape_parameter")).unwrap() = 0.5.into();
    let built = build(&power, "power").expect("a power-series nose builds");
    assert!(built.spec.build().is_ok());

    let mut pods = doc.clone();
    let mut pod = doc.pointer(nose).unwrap().clone();
    pod["kind"] = "PodSet".into();
    pod["name"] = "Side pods".into();
    pod["children"] = serde_json::json!([]);
    pods.pointer_mut("/geometry/children/0/children").unwrap().as_array_mut().unwrap().push(pod);
    let why = build(&pods, "pods").unwrap_err().to_string();
    assert!(why.contains("PodSet \"Side pods\"") && why.contains("pods"), "{why}");

    let mut odd = doc.clone();
    *odd.pointer_mut(&format!("{nose}/kind")).unwrap() = "Canard".into();
    let why = build(&odd, "odd").unwrap_err().to_string();
    assert!(why.contains(&format!("geometry{}", &nose["/geometry".len()..])) && why.contains("\"Canard\""), "{why}");
    std::fs::remove_dir_all(&tmp).ok();
}
