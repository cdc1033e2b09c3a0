//! The real-flight cases (issue 9): RocketPy 1.13.0's examples of rockets whose flights were
//! measured, in the normalized case format, flown by hpr on the same inputs and put beside
//! RocketPy's flights and the measured apogees; and the converter's handling of the forms those
//! inputs take (a hybrid motor's tables, air brakes, a trigger on conditions, the day's weather,
//! noisy measured curves, cases it cannot convert).
//!
//! Provenance: `rocketpy/realflights/cases/` in the reference directory (its README.md):
//! `<case>_inputs.json`, RocketPy's results `<case>_<drag>_<environment>.json` and
//! `measured_data_summary.json`, and the files they name under `rocketpy/realflights/data/`.

use std::path::{Path, PathBuf};

use hpr_engine::recorder::{EventKind, Memory};
use hpr_validate::real::{self, DragSource};
use hpr_validate::report::Verdict;
use hpr_validate::rocketpy::{Case, DragVariant, Weather};
use serde_json::Value;

fn reference() -> PathBuf {
    let root = std::env::var_os("HPR_REFERENCE_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../shared/reference")));
    let dir = root.join("rocketpy/realflights/cases");
    assert!(dir.is_dir(), "reference data missing: {} is not a directory; set HPR_REFERENCE_DIR", dir.display());
    root
}

fn cases_dir() -> PathBuf {
    reference().join("rocketpy/realflights/cases")
}

fn case(name: &str) -> Case {
    let path = cases_dir().join(format!("{name}_inputs.json"));
    Case::load(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn num(v: &Value, pointer: &str) -> f64 {
    v.pointer(pointer).and_then(Value::as_f64).unwrap_or_else(|| panic!("{pointer} missing"))
}

fn nums(v: &Value, pointer: &str) -> Vec<f64> {
    v.pointer(pointer)
        .and_then(Value::as_array)
        .unwrap_or_else(|| panic!("{pointer} missing"))
        .iter()
        .map(|x| x.as_f64().expect("a number"))
        .collect()
}

/// Every variant of every real-flight case (ISA in calm air and the day's weather, both drags)
/// converts and flies, and its heights, speeds, times and accelerations are within 3% of
/// RocketPy's, as the whole-flight comparison scores them (tolerances argued in report.rs). The
/// largest measured is +2.14%, Andromeda's peak powered acceleration on the real weather: its
/// team's static-fire curve starts with a spike on the rail, where hpr's rail equation keeps the
/// centre of mass's motion in the body that RocketPy's drops (docs/validation.md).
#[test]
fn val_rocketpy_real_flight_cases_fly_within_3pct() {
    let run = hpr_validate::run_report(&cases_dir(), None).expect("the folder reads");
    assert!(run.failures.is_empty(), "not compared: {:?}", run.failures);
    // Eight cases: five with a_calm, b_calm and a_real, two with a_calm and b_calm, and
    // ndrt2020's a_real alone.
    assert!(run.comparisons.len() >= 20, "{} variants", run.comparisons.len());
    let mut bad = Vec::new();
    for c in &run.comparisons {
        for r in c.rows.iter().filter(|r| r.scored && r.verdict != Verdict::Pass) {
            bad.push(format!("{} {} {}: {:?} vs {:?}", c.case, c.variant, r.metric, r.hpr, r.rocketpy));
        }
    }
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}

/// The real-flights report: every case with a measured apogee has its row, on the day's weather
/// where the case carries one, and hpr's apogee is within 1% of RocketPy's on the same inputs
/// (the bar: the equations are the same, the gap is the integrator and the rail;
/// measured worst +0.35%, NDRT 2020 in its day's wind, where RocketPy 1.13.0's moment point turns
/// it further into the wind, docs/validation.md). Camoes, whose air-brake table now flies with
/// RocketPy's Shepard weights, is within 0.05% (measured +0.003%; bilinear, it was −0.18%, which
/// this rejects). And the second bar: hpr's mean absolute error against the measured apogees is
/// no worse than RocketPy's on the same inputs (3.166% against 3.169%, a margin of 0.003 points:
/// a change that moves one apogee by 0.03% of its height in the wrong direction fails it).
#[test]
fn val_real_flights_apogees_within_1pct_of_rocketpy() {
    let dir = cases_dir();
    let (rows, failures) = real::run(&dir, &[DragSource::Shipped]).expect("the report runs");
    assert!(failures.is_empty(), "{failures:?}");
    let measured = real::measured(&dir).expect("measured apogees");
    assert_eq!(rows.len(), measured.len(), "a row for every measured case");
    for r in &rows {
        let c = case(&r.case);
        let real_weather = c.environment_keys().iter().any(|k| k == "real");
        assert_eq!(r.weather == Weather::Real, real_weather, "{}: weather {:?}", r.case, r.weather);
        let d = r.hpr_vs_rocketpy_pct().unwrap_or_else(|| panic!("{}: no RocketPy apogee", r.case));
        assert!(
            d.abs() < 1.0,
            "{}: hpr {:?} m, RocketPy {:?} m ({d:+.3}%)",
            r.case,
            r.hpr_apogee_m_agl,
            r.rocketpy_apogee_m_agl
        );
        if r.case == "camoes" {
            assert!(d.abs() < 0.05, "camoes: {d:+.3}% from RocketPy; its brakes' interpolation?");
        }
    }
    let err = |f: fn(&real::Row) -> Option<f64>| -> f64 {
        rows.iter().map(|r| f(r).expect("an error").abs()).sum::<f64>() / rows.len() as f64
    };
    let (hpr, rocketpy) = (err(real::Row::hpr_err_pct), err(real::Row::rocketpy_err_pct));
    assert!(hpr <= rocketpy, "mean absolute error against the measurements: hpr {hpr:.4}%, RocketPy {rocketpy:.4}%");
    for s in real::summaries(&rows) {
        eprintln!("{s:?}");
    }
}

/// Defiance's hybrid motor flies as a propellant table from RocketPy's own series: at every
/// sample the motor hpr built has RocketPy's total mass, centre of mass and transverse inertia
/// about that centre. They are the same numbers put back together by the parallel-axis theorem,
/// so they agree to rounding: 1e-9 of the values.
#[test]
fn val_rocketpy_defiance_table_motor_has_rocketpys_mass_properties() {
    let c = case("defiance");
    let conv = c.convert(DragVariant::A, "calm").expect("converts");
    let sim = conv.flight.build().expect("builds");
    let mm = &sim.vehicle.motors[0];
    let m = &c.inputs["rocket"]["motor"];
    let ts = &m["timeseries_motor_frame"];
    let t0 = num(m, "/burn_start_time_s");
    assert_eq!(mm.ignition_s, t0);
    let (m_dry, z_dry) = (mm.motor.dry_mass_kg, mm.motor.dry_cg_m);
    let i_dry = mm.motor.dry_inertia_kgm2.0;
    let (t, total, z, i11) = (
        nums(ts, "/t_s"),
        nums(ts, "/total_mass_kg"),
        nums(ts, "/center_of_mass_m"),
        nums(ts, "/I_11_about_motor_cm_kgm2"),
    );
    for k in 0..t.len() {
        let p = mm.motor.propellant_at(t[k] - t0);
        let mass = m_dry + p.mass_kg;
        let cg = (m_dry * z_dry + p.mass_kg * p.cg_m) / mass;
        let inertia =
            i_dry + m_dry * (z_dry - cg).powi(2) + p.inertia_transverse_kgm2 + p.mass_kg * (p.cg_m - cg).powi(2);
        assert!((mass - total[k]).abs() < 1e-9 * total[k], "t = {}: mass {mass} vs {}", t[k], total[k]);
        // The motor's frame runs nozzle to chamber from the nozzle at 0, as hpr's does.
        assert!((cg - z[k]).abs() < 1e-9, "t = {}: centre {cg} vs {}", t[k], z[k]);
        assert!((inertia - i11[k]).abs() < 1e-9 * i11[k], "t = {}: I_11 {inertia} vs {}", t[k], i11[k]);
    }
    assert!(conv.flight.motors[0].propellant_table.as_ref().unwrap().mass_flow_kg_s.is_some());
    // A mass flow its masses cannot have (RocketPy's SEB example: −1.73 kg/s at ignition where
    // the mass falls by 0.57 kg/s) is not flown, and said so: the flow comes from the masses.
    let mut inconsistent = c.clone();
    inconsistent.inputs["rocket"]["motor"]["timeseries_motor_frame"]["mass_flow_rate_kg_s"][0] = (-10.0).into();
    let conv = inconsistent.convert(DragVariant::A, "calm").expect("converts");
    assert!(conv.flight.motors[0].propellant_table.as_ref().unwrap().mass_flow_kg_s.is_none());
    let note = conv.inputs.iter().find(|i| i.input == "motor").expect("a line about the flow");
    assert!(
        note.note.contains("mass_flow_rate_kg_s[0]") && note.note.contains("from the propellant masses"),
        "{}",
        note.note
    );
    conv.flight.build().expect("builds");
}

/// Camoes's air brakes apply RocketPy's levels: at every controller tick RocketPy recorded in
/// its a_calm flight, hpr's level is the one RocketPy applied (the same schedule sampled at the
/// same ticks and clamped: equal to the rounding of the tick times, 1e-9), and the table's
/// C_D at its own grid points is the literal table's, exactly, and between them RocketPy's.
#[test]
fn val_rocketpy_camoes_air_brakes_apply_rocketpys_levels() {
    let c = case("camoes");
    let sim = c.convert(DragVariant::A, "calm").expect("converts").flight.build().expect("builds");
    assert_eq!(sim.air_brakes.len(), 1);
    let b = &sim.air_brakes[0];
    let ab = &c.inputs["rocket"]["air_brakes"];
    let applied = ab["levels_applied_by_rocketpy_a_calm (time_s, level)"].as_array().expect("levels");
    assert!(applied.len() > 200);
    for p in applied {
        let (t, level) = (p[0].as_f64().expect("t"), p[1].as_f64().expect("level"));
        // A tick's own time may round either side of hpr's k/rate; the level just after it.
        let ours = b.level_at(t + 1e-9);
        assert!((ours - level).abs() < 1e-9, "t = {t}: hpr {ours}, RocketPy {level}");
    }
    for row in ab["literal"]["drag_coefficient_curve"].as_array().expect("table") {
        let (l, m, cd) = (row[0].as_f64().unwrap(), row[1].as_f64().unwrap(), row[2].as_f64().unwrap());
        assert_eq!(b.cd(l, m), cd, "level {l}, Mach {m}");
    }
    // Between the points and beyond the table, RocketPy 1.13.0's own `Function` of this table
    // (`Function(rows, inputs=["Deployment Level", "Mach"]).get_value_opt`, evaluated here) at
    // full deployment, Mach 0.15, 0.35 and 0.55 (where the bilinear grid reads 1.0434, 0.9720
    // and 0.9351), below the lowest Mach and above the highest: the same sum of 121 weights in
    // another order, so equal to rounding, 1e-12.
    for (l, m, theirs) in [
        (1.0, 0.15, 1.0211399590453416),
        (1.0, 0.35, 0.958804357254721),
        (1.0, 0.55, 0.9252438439461137),
        (0.37, 0.05, 0.7975127802347023),
        (0.5, 1.3, 0.8783964722713105),
    ] {
        let ours = b.cd(l, m);
        assert!((ours - theirs).abs() < 1e-12, "level {l}, Mach {m}: hpr {ours}, RocketPy {theirs}");
    }
    // A controller of the flight's state (RocketPy's air-brakes guide example, as its Red
    // example flies it) has no schedule to fly: refused, and said why.
    let mut closed = c.clone();
    let brakes = closed.inputs["rocket"]["air_brakes"].as_object_mut().unwrap();
    brakes.remove("schedule_unclamped_sampled_0p1s");
    brakes.insert("controller_type".into(), "closed_loop".into());
    let err = closed.convert(DragVariant::A, "calm").unwrap_err().to_string();
    assert!(err.contains("/rocket/air_brakes/controller_type") && err.contains("schedule"), "{err}");
}

/// Camoes's drogue trigger, "vz < 5 m/s and z > 300 m ASL" on the way up, fires where hpr's
/// vertical speed falls through 5 m/s, before apogee; RocketPy checks it at 400 Hz, so it sees it
/// up to 2.5 ms later, and the two flights' vertical speeds differ by their apogee times' gap
/// (hpr's comes 3.5 ms after RocketPy's on the day's weather; 0.02 s before it with the brakes'
/// table read bilinearly). 0.1 s bounds both; a trigger on the wrong condition (apogee, or the
/// descent) is off by 0.5 s or more.
#[test]
fn val_rocketpy_camoes_trigger_on_conditions_fires_before_apogee() {
    let c = case("camoes");
    let conv = c.convert(DragVariant::A, "real").expect("converts");
    let sim = hpr_validate::measure::simulation(&conv).expect("builds");
    let mut rec = Memory::default();
    sim.run(&mut rec).expect("flies");
    let trig = rec.events.iter().find(|e| matches!(e.kind, EventKind::ParachuteTrigger { .. })).expect("triggers");
    let apogee = rec.events.iter().find(|e| e.kind == EventKind::Apogee).expect("apogee");
    assert!(trig.sample.t_s < apogee.sample.t_s);
    assert!((trig.sample.h_cm_rate_m_s - 5.0).abs() < 1e-6, "{}", trig.sample.h_cm_rate_m_s);
    let results: Value =
        serde_json::from_str(&std::fs::read_to_string(cases_dir().join("camoes_a_real.json")).unwrap()).unwrap();
    let theirs = num(&results, "/parachute_events/0/trigger_detected_time_s");
    assert!((trig.sample.t_s - theirs).abs() < 0.1, "hpr {} s, RocketPy {theirs} s", trig.sample.t_s);
}

/// The day's weather flies as RocketPy took it: at every height of Andromeda's profile hpr's
/// table atmosphere gives RocketPy's pressure and temperature (they are its knots: to the
/// rounding of the logarithm's round trip, 1e-9) and the wind exactly. Its speed of sound is the
/// gas law's on that temperature, RocketPy's to the two gas constants' difference (8e-6
/// measured; 2e-5 allowed). Its density is the gas law's too, where RocketPy interpolates the
/// density between the weather file's pressure levels on its own: the two differ by the
/// curvature of p/T between levels, 2.7e-4 at most in Andromeda's profile (2.0e-4 Astra's,
/// 2.2e-4 Cavour's, 1.6e-4 Camoes's, measured here), so 5e-4.
#[test]
fn val_rocketpy_real_weather_is_rocketpys_air() {
    let c = case("andromeda");
    let conv = c.convert(DragVariant::A, "real").expect("converts");
    assert_eq!(conv.weather, Weather::Real);
    let sim = conv.flight.build().expect("builds");
    let p = &c.inputs["environments"]["real"]["profile"];
    let (h, pr, t, rho, a, u, v) = (
        nums(p, "/height_asl_m"),
        nums(p, "/pressure_pa"),
        nums(p, "/temperature_k"),
        nums(p, "/density_kg_m3"),
        nums(p, "/speed_of_sound_m_s"),
        nums(p, "/wind_u_east_m_s"),
        nums(p, "/wind_v_north_m_s"),
    );
    for k in 0..h.len() {
        let air = sim.env.atmosphere.air(h[k]).expect("inside the table");
        assert!((air.pressure_pa - pr[k]).abs() < 1e-9 * pr[k], "{} m: p {} vs {}", h[k], air.pressure_pa, pr[k]);
        assert!((air.temperature_k - t[k]).abs() < 1e-12 * t[k]);
        assert!((air.density_kg_m3 / rho[k] - 1.0).abs() < 5e-4, "{} m: ρ {} vs {}", h[k], air.density_kg_m3, rho[k]);
        assert!((air.speed_of_sound_m_s / a[k] - 1.0).abs() < 2e-5);
        let w = sim.env.wind.at(h[k]);
        assert_eq!((w.x(), w.y()), (u[k], v[k]), "{} m", h[k]);
    }
    // A hair below the ground (the last step before the ground event) still finds air.
    assert!(sim.env.atmosphere.air(h[0] - 1.0).is_ok());
}

/// A temporary copy of the real-flight folder's `cases/` with its `data/` linked beside it.
struct Scratch(PathBuf);

impl Scratch {
    fn new(tag: &str) -> Self {
        let root = std::env::temp_dir().join(format!("hpr-validate-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&root);
        std::fs::create_dir_all(root.join("cases")).unwrap();
        Scratch(root)
    }
    fn cases(&self) -> PathBuf {
        self.0.join("cases")
    }
    fn copy_case(&self, name: &str, as_name: &str, edit: impl Fn(&mut Value)) {
        let src = cases_dir();
        for f in std::fs::read_dir(&src).unwrap().filter_map(Result::ok) {
            let n = f.file_name().into_string().unwrap();
            if let Some(rest) = n.strip_prefix(&format!("{name}_")) {
                let mut doc: Value = serde_json::from_str(&std::fs::read_to_string(f.path()).unwrap()).unwrap();
                if rest == "inputs.json" {
                    edit(&mut doc);
                }
                std::fs::write(self.cases().join(format!("{as_name}_{rest}")), doc.to_string()).unwrap();
            }
        }
    }
    fn link_data(&self, data: &Path) {
        #[cfg(unix)]
        std::os::unix::fs::symlink(data, self.0.join("data")).unwrap();
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// A case the converter cannot convert is a line of the report naming the field and the reason,
/// and the other cases still fly: a copy of Astra with a nose shape hpr has no form for.
#[test]
fn regress_a_case_that_cannot_convert_is_a_line_and_the_others_fly() {
    let s = Scratch::new("broken");
    s.link_data(&reference().join("rocketpy/realflights/data"));
    s.copy_case("astra", "astra", |_| {});
    s.copy_case("astra", "broken", |d| d["rocket"]["aerodynamic_surfaces"][0]["kind"] = "bulbous".into());
    let summary: Value =
        serde_json::from_str(&std::fs::read_to_string(cases_dir().join(real::MEASURED_FILE)).unwrap()).unwrap();
    let astra = summary["astra"].clone();
    std::fs::write(
        s.cases().join(real::MEASURED_FILE),
        serde_json::json!({"astra": astra, "broken": astra}).to_string(),
    )
    .unwrap();
    let run = hpr_validate::run_report(&s.cases(), None).expect("the folder reads");
    assert!(run.comparisons.iter().any(|c| c.case == "astra"), "astra did not fly");
    assert!(!run.comparisons.iter().any(|c| c.case == "broken"));
    assert!(!run.failures.is_empty() && run.failures.iter().all(|f| f.case == "broken"), "{:?}", run.failures);
    let line = run.failures[0].to_string();
    assert!(line.contains("/rocket/aerodynamic_surfaces/0/kind") && line.contains("bulbous"), "{line}");
    let (rows, failures) = real::run(&s.cases(), &[DragSource::Shipped]).expect("runs");
    assert_eq!(rows.len(), 1, "astra's row");
    assert!(failures.iter().all(|f| f.case == "broken") && !failures.is_empty());
}

/// A measured thrust curve whose test-stand noise dips below zero flies: Andromeda's static-fire
/// curve with its first sample, 1.83 N at ignition, read as −0.5 N (file and RocketPy's curve as
/// used alike). The converter reads the file, the thrust flown is max(F, 0) as RocketPy's net
/// thrust (the crossing at 0.5/10.71 ms a knot), the note says what was clipped, and the apogee
/// moves by what the lost impulse can move it: 1.2e-3 N·s of 9867 N·s, 1e-7, so well under 1e-5.
#[test]
fn regress_negative_thrust_samples_fly_clipped() {
    let s = Scratch::new("negative");
    let data = reference().join("rocketpy/realflights/data");
    // data/ with its own rockets/andromeda (the edited curve), the motors linked.
    let local = s.0.join("data");
    std::fs::create_dir_all(local.join("rockets/andromeda")).unwrap();
    #[cfg(unix)]
    std::os::unix::fs::symlink(data.join("motors"), local.join("motors")).unwrap();
    let src = data.join("rockets/andromeda");
    std::fs::copy(src.join("drag_coefficient.csv"), local.join("rockets/andromeda/drag_coefficient.csv")).unwrap();
    let text = std::fs::read_to_string(src.join("thrust_curve.csv")).unwrap();
    assert!(text.starts_with("0,1.82787768\n"));
    let edited = text.replacen("0,1.82787768\n", "0,-0.5\n", 1);
    std::fs::write(local.join("rockets/andromeda/thrust_curve.csv"), edited).unwrap();
    s.copy_case("andromeda", "andromeda", |d| {
        d["rocket"]["motor"]["thrust_curve_as_used_by_rocketpy"]["points_t_s_thrust_N"][0][1] = (-0.5).into();
    });
    let c = Case::load(&s.cases().join("andromeda_inputs.json")).expect("loads");
    let conv = c.convert(DragVariant::A, "calm").expect("converts");
    let t = conv.inputs.iter().find(|i| i.input == "thrust").expect("thrust");
    assert!(t.file.is_some(), "the file was not flown: {}", t.note);
    assert!(t.note.contains("1 samples below zero clipped"), "{}", t.note);
    let sim = conv.flight.build().expect("builds");
    let curve = &sim.vehicle.motors[0].motor.curve;
    assert_eq!(&curve.thrusts_n()[..3], &[0.0, 0.0, 10.2104442]);
    let clipped = hpr_validate::measure::fly(&conv).expect("flies").apogee_agl_m.unwrap();
    let plain = hpr_validate::measure::fly(&case("andromeda").convert(DragVariant::A, "calm").unwrap())
        .unwrap()
        .apogee_agl_m
        .unwrap();
    assert!((clipped / plain - 1.0).abs() < 1e-5, "clipped {clipped} m, as shipped {plain} m");
}

/// hpr on its own drag, computed from the geometry in the inputs (`--computed-drag`): every case
/// flies, and every apogee is within 15% of the measured one. What the cases leave out of the
/// geometry is given OpenRocket's defaults (ADR 0036: 3 mm square fins, 1010 buttons, regular
/// paint), which is not what each team built (measured: −11.9% Prometheus 2022 to +4.5%, mean
/// 4.8%; the drag traced against the shipped curves in real_notes.md); 15% still fails a
/// conversion that loses a part of the drag buildup or the rocket (no fins: tens of percent), and
/// the goal (under 3%) is reported, not asserted.
#[test]
fn val_real_flights_fly_on_computed_drag() {
    let (rows, failures) = real::run(&cases_dir(), &[DragSource::Computed]).expect("the report runs");
    assert!(failures.is_empty(), "{failures:?}");
    assert_eq!(rows.len(), real::measured(&cases_dir()).expect("measured").len());
    for r in &rows {
        let e = r.hpr_err_pct().expect("an apogee");
        assert!(e.abs() < 15.0, "{}: {e:+.2}% on computed drag", r.case);
    }
    for s in real::summaries(&rows) {
        eprintln!("{s:?}");
    }
}

/// `hpr-validate rocketpy --drag computed` on the real-flight folder: every case and environment
/// flies on hpr's own aerodynamics, each beside RocketPy's apogee on the shipped drag (where the
/// folder has its `a` results) and the measured one. `real-flights --computed-drag` flies the
/// same conversion on the same computed drag but keeps RocketPy's normal force; the two models
/// differ by the body lift and the fins at their own roll positions, which a stable rocket flying
/// at small angles feels only through its weathercocking: the apogees agree within 0.2 %
/// (measured at most 0.087 %, NDRT 2020). The measured errors are held to the same 15 % as there
/// (argued above). The binary prints one table line per row and refuses `--dump-flights`, which
/// `convert --drag computed` does instead: it writes each row's flight (what `side_by_side.py
/// --drag computed` times), with no declared drag and the computed normal force. Read back and
/// flown, each gives its row's apogee bit for bit: the
/// numbers are written in their shortest exact form and read correctly rounded (decision 0039;
/// with serde_json's default parser 1.3208499999999999 read back as 1.32085, and Camoes `real`
/// flew 3.1e-8 higher).
#[test]
fn val_rocketpy_drag_computed_puts_three_apogees_side_by_side() {
    let (rows, failures) = hpr_validate::computed::run(&cases_dir()).expect("the folder reads");
    assert!(failures.is_empty(), "{failures:?}");
    let (real_rows, _) = real::run(&cases_dir(), &[DragSource::Computed]).expect("the report runs");
    let measured = real::measured(&cases_dir()).expect("measured");
    for (name, _) in &measured {
        assert!(rows.iter().any(|r| &r.case == name), "{name} not flown");
    }
    for r in &real_rows {
        let env = if r.weather == Weather::Real { "real" } else { "calm" };
        let ours = rows.iter().find(|x| x.case == r.case && x.environment == env).expect("the same environment");
        let d = ours.hpr_computed_apogee_m_agl / r.hpr_apogee_m_agl.unwrap() - 1.0;
        eprintln!("{} {env}: computed normal force against RocketPy's, apogee {d:e}", r.case);
        assert!(d.abs() < 2e-3, "{} {env}: {d:e}", r.case);
        assert_eq!(ours.measured_apogee_m_agl, Some(r.measured_apogee_m_agl));
        assert_eq!(ours.rocketpy_shipped_apogee_m_agl, r.rocketpy_apogee_m_agl, "{} {env}", r.case);
    }
    for r in &rows {
        let e = r.vs_measured_pct().expect("every case here was measured");
        assert!(e.abs() < 15.0, "{} {}: {e:+.2}%", r.case, r.environment);
    }
    // `hpr-validate <sub> --cases DIR <rest>`.
    let validate = |sub: &str, rest: &[&str]| {
        let mut c = std::process::Command::new(env!("CARGO_BIN_EXE_hpr-validate"));
        c.arg(sub).arg("--cases").arg(cases_dir()).args(rest);
        c
    };
    let out = validate("rocketpy", &["--drag", "computed"]).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    assert_eq!(text.lines().filter(|l| l.starts_with("| ") && !l.starts_with("| case")).count(), rows.len(), "{text}");
    let dump = std::env::temp_dir().join(format!("hpr-validate-computed-dump-{}", std::process::id()));
    let refused = validate("rocketpy", &["--drag", "computed", "--dump-flights"]).arg(&dump).output().unwrap();
    assert_eq!(refused.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&refused.stderr).contains("convert --drag computed"));
    let out = validate("convert", &["--drag", "computed", "--out"]).arg(&dump).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(std::fs::read_dir(&dump).unwrap().count(), rows.len(), "one file a row");
    for r in &rows {
        let path = dump.join(format!("{}_computed_{}.flight.json", r.case, r.environment));
        let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let flight: hpr_service::wire::Flight = serde_json::from_str(&text).unwrap();
        let aero = &flight.rocket.aerodynamics;
        assert!(aero.power_off_drag.is_none() && aero.power_on_drag.is_none(), "{}: a declared drag", path.display());
        assert_eq!(aero.normal_force, hpr_service::wire::NormalForceSpec::Computed);
        let mut converted = case(&r.case).convert(DragVariant::A, &r.environment).expect("converts");
        converted.flight = flight;
        let apogee = hpr_validate::measure::fly(&converted).expect("flies").apogee_agl_m;
        assert_eq!(apogee, Some(r.hpr_computed_apogee_m_agl), "{}", path.display());
    }
    std::fs::remove_dir_all(&dump).unwrap();
}
