//! Phases, events, terminations, determinism and reuse of whole flights (spec: Verification).

use std::sync::Arc;

use hpr_engine::atmosphere::Wind;
use hpr_engine::fixtures::{self, flat_env, test_aero, test_flight, vehicle};
use hpr_engine::frames::{Launch, Vec3};
use hpr_engine::ode::Method;
use hpr_engine::recorder::{Event, EventKind, Memory, Phase, Recorder, RecorderStop, Sample, Termination};
use hpr_engine::sim::{FreeStart, SimError, Simulation, UserEvent};

fn kinds(rec: &Memory) -> Vec<&'static str> {
    rec.events.iter().map(|e| e.kind.name()).collect()
}

fn apogee(rec: &Memory) -> &Event {
    rec.events.iter().find(|e| e.kind == EventKind::Apogee).expect("an apogee")
}

/// A normal flight: liftoff, rail exit, burnout, apogee and ground hit in that order; the
/// apogee and the ground are located on the exact height to well under a micrometre (event
/// tolerance 1e-10 s times rates of at most tens of m/s); rows fall on the interval.
#[test]
fn events_come_in_order_and_sit_on_their_roots() {
    let mut sim = test_flight(Wind::CALM);
    sim.settings.rows_every_s = Some(0.5);
    let mut rec = Memory::default();
    let out = sim.run(&mut rec).unwrap();
    assert_eq!(out.termination, Termination::GroundHit);
    assert_eq!(kinds(&rec), ["liftoff", "rail_exit", "burnout", "apogee", "ground_hit"]);
    let times: Vec<f64> = rec.events.iter().map(|e| e.sample.t_s).collect();
    assert!(times.windows(2).all(|w| w[0] < w[1]), "event times not increasing: {times:?}");
    let apo = apogee(&rec);
    assert!(apo.sample.h_cm_rate_m_s.abs() < 1e-6, "vertical speed at apogee {}", apo.sample.h_cm_rate_m_s);
    let hit = rec.events.last().unwrap();
    let site_h = sim.env.earth.site().h_m;
    assert!((hit.sample.h_cm_m - site_h).abs() < 1e-6, "height at ground hit {}", hit.sample.h_cm_m - site_h);
    for (i, r) in rec.rows.iter().enumerate() {
        assert_eq!(r.t_s, i as f64 * 0.5, "row {i} off the interval");
    }
    assert_eq!(rec.rows.len(), (hit.sample.t_s / 0.5).floor() as usize + 1);
    // The burnout is the motor's.
    let bo = rec.events.iter().find(|e| e.kind.name() == "burnout").unwrap();
    assert_eq!(bo.sample.t_s, 3.2);
}

/// On a 3 m rail tilted to 1.3 rad, the rocket leaves when its last button's aft edge passes the
/// top: after travelling L − (s_aft − s_guide), located to 1e-6 m (speeds of ~20 m/s times the
/// event tolerance). On the rail it moves along the rail only (across it within 1e-9 m, the
/// rounding of a few thousand additions of metre-sized numbers) and does not turn; friction
/// μ = 0.3 makes it leave later and slower.
#[test]
fn rail_exit_comes_at_the_last_guide() {
    let mut sim = test_flight(Wind::CALM);
    sim.rail.length_m = 3.0;
    sim.rail.elevation_rad = 1.3;
    sim.settings.rows_every_s = Some(0.002);
    sim.settings.time_cap_s = 2.0;
    let mut rec = Memory::default();
    sim.run(&mut rec).unwrap();
    let exit = rec.events.iter().find(|e| e.kind == EventKind::RailExit).unwrap();
    let travel_expected = 3.0 - (2.158 - 2.069);
    let axis = sim.rail_axis();
    let p = sim.pad_state();
    let r0 = Vec3::<Launch>::new(p[0], p[1], p[2]);
    let travel = (exit.sample.r_o - r0).dot(&axis);
    assert!((travel - travel_expected).abs() < 1e-6, "left after {travel} m, expected {travel_expected} m");
    let mut worst_across: f64 = 0.0;
    for r in rec.rows.iter().filter(|r| r.phase == Phase::Rail) {
        let d = r.r_o - r0;
        worst_across = worst_across.max((d - axis * d.dot(&axis)).norm());
        assert_eq!(r.omega.norm(), 0.0);
        assert_eq!(r.q_wxyz, rec.rows[0].q_wxyz);
    }
    assert!(worst_across < 1e-9, "moved {worst_across:e} m across the rail");

    let mut rough = sim.clone();
    rough.rail.friction = 0.3;
    let mut rec2 = Memory::default();
    rough.run(&mut rec2).unwrap();
    let exit2 = rec2.events.iter().find(|e| e.kind == EventKind::RailExit).unwrap();
    assert!(exit2.sample.t_s > exit.sample.t_s + 1e-3, "friction did not delay the exit");
    // Friction's work per unit mass along the travel s is μ g cos E · s, so v² falls by
    // 2 μ g cos E s; the thrust seen at each point of the travel shifts by the small delay, so
    // 5% covers it.
    let dv2 = exit.sample.v_o.norm().powi(2) - exit2.sample.v_o.norm().powi(2);
    let expected = 2.0 * 0.3 * 9.80 * 1.3f64.cos() * travel_expected;
    assert!((dv2 - expected).abs() < 0.05 * expected, "v² fell by {dv2}, expected {expected}");
}

/// A 10 km rail (the spec's 2000 m was for Valetudo's smaller motor; this one leaves a 2000 m
/// rail at 58 m/s): the rocket climbs through burnout, slows and stops on the rail; only liftoff
/// and burnout are recorded.
#[test]
fn a_very_long_rail_stalls_the_rocket() {
    let mut sim = test_flight(Wind::CALM);
    sim.rail.length_m = 10_000.0;
    let mut rec = Memory::default();
    let out = sim.run(&mut rec).unwrap();
    assert_eq!(out.termination, Termination::StalledOnRail);
    assert_eq!(kinds(&rec), ["liftoff", "burnout"]);
}

/// Each way a flight can end: the ground; no liftoff (μ = 20 at 60°: friction beats thrust);
/// the time cap at exactly its time; the step limit at exactly its count.
#[test]
fn every_termination_kind() {
    let mut rec = Memory::default();
    assert_eq!(test_flight(Wind::CALM).run(&mut rec).unwrap().termination, Termination::GroundHit);

    let mut sticky = test_flight(Wind::CALM);
    sticky.rail.friction = 20.0;
    sticky.rail.elevation_rad = 60f64.to_radians();
    rec.clear();
    let out = sticky.run(&mut rec).unwrap();
    assert_eq!(out.termination, Termination::NoLiftoff);
    assert_eq!(kinds(&rec), ["burnout"]);
    assert_eq!(out.last.v_o.norm(), 0.0);

    let mut capped = test_flight(Wind::CALM);
    capped.settings.time_cap_s = 5.0;
    rec.clear();
    let out = capped.run(&mut rec).unwrap();
    assert_eq!(out.termination, Termination::TimeCap);
    assert_eq!(out.last.t_s, 5.0);

    let mut limited = test_flight(Wind::CALM);
    limited.settings.max_steps = 40;
    rec.clear();
    let out = limited.run(&mut rec).unwrap();
    assert_eq!(out.termination, Termination::StepLimit);
    assert_eq!(out.steps, 40);
}

/// With no wind and no Earth rotation, a vertical flight has nothing to tip it over: after
/// apogee it falls back tail first, where the fins' C_Nα sin α vanishes, and must still land
/// without the step size collapsing (spec: under 20,000 evaluations).
#[test]
fn a_calm_vertical_flight_falls_tail_first_and_lands() {
    let env = flat_env(9.81, hpr_engine::atmosphere::Atmosphere::Isa1976, Wind::CALM);
    let mut rail = fixtures::rail();
    rail.elevation_rad = core::f64::consts::FRAC_PI_2;
    let sim = Simulation::new(vehicle(test_aero(), true), env, rail);
    let mut rec = Memory::default();
    let out = sim.run(&mut rec).unwrap();
    assert_eq!(out.termination, Termination::GroundHit);
    assert!(out.evaluations < 20_000, "{} evaluations", out.evaluations);
    // It did fall tail first: some time after apogee it comes down at over 10 m/s with the
    // nose still up. (Tail first is unstable, so the rounding-sized tilt of the rail's attitude
    // grows and it may turn over later.)
    let t_apo = rec.events.iter().find(|e| e.kind == EventKind::Apogee).unwrap().sample.t_s;
    let tail_first = rec.steps.iter().filter(|s| s.t_s > t_apo).any(|s| {
        let rot = hpr_engine::frames::Attitude::from_wxyz(s.q_wxyz[0], s.q_wxyz[1], s.q_wxyz[2], s.q_wxyz[3]);
        rot.apply(&Vec3::new(0.0, 0.0, 1.0)).z() > 0.99 && s.v_cm.z() < -10.0
    });
    assert!(tail_first, "never fell tail first");
}

/// RK4 at 2, 1 and 0.5 ms gives the Dormand–Prince apogee to the spec's bar, 1.2e-5 m and
/// 2.1e-7 s, at every step (measured: about 1.4e-7 m and 1.9e-9 s, which is Dormand–Prince's
/// own error at 1e-8: RK4's error at 2 ms is already below it).
#[test]
fn solvers_agree_on_the_apogee() {
    let dp = {
        let mut rec = Memory::default();
        test_flight(Wind::CALM).run(&mut rec).unwrap();
        apogee(&rec).sample
    };
    let mut errs = Vec::new();
    for step_s in [2e-3, 1e-3, 5e-4] {
        let mut sim = test_flight(Wind::CALM);
        sim.settings.method = Method::Rk4 { step_s };
        let mut rec = Memory::default();
        sim.run(&mut rec).unwrap();
        let a = apogee(&rec).sample;
        errs.push(((a.h_cm_m - dp.h_cm_m).abs(), (a.t_s - dp.t_s).abs()));
    }
    for (dh, dt) in &errs {
        assert!(*dh < 1.2e-5 && *dt < 2.1e-7, "RK4: apogee off by {dh:e} m and {dt:e} s ({errs:?})");
    }
}

/// A user event on the time of burnout fires there, and the burnout is still recorded once.
#[test]
fn burnout_at_a_user_event() {
    let mut sim = test_flight(Wind::CALM);
    sim.user_events.push(UserEvent { name: "thrust_gone".into(), f: Arc::new(|s: &Sample| s.t_s - 3.2) });
    let mut rec = Memory::default();
    sim.run(&mut rec).unwrap();
    let names = kinds(&rec);
    assert_eq!(names.iter().filter(|k| **k == "burnout").count(), 1);
    let user = rec.events.iter().find(|e| e.kind.name() == "user").unwrap();
    assert_eq!(user.sample.t_s, 3.2);
}

/// Two runs of one simulation, and a second simulation built the same way, record the same bits
/// in every channel at every step.
#[test]
fn determinism_bit_for_bit() {
    let sim = test_flight(Wind::Constant(Vec3::new(5.0, 0.0, 0.0)));
    let mut a = Memory::default();
    let mut b = Memory::default();
    let mut c = Memory::default();
    sim.run(&mut a).unwrap();
    sim.run(&mut b).unwrap();
    test_flight(Wind::Constant(Vec3::new(5.0, 0.0, 0.0))).run(&mut c).unwrap();
    assert!(!a.steps.is_empty());
    for other in [&b, &c] {
        assert_eq!(a.steps.len(), other.steps.len());
        for (x, y) in a.steps.iter().zip(&other.steps) {
            assert_eq!(format!("{x:?}"), format!("{y:?}"));
        }
    }
    // Across threads too.
    let h = std::thread::spawn(move || {
        let mut d = Memory::default();
        sim.run(&mut d).unwrap();
        d
    });
    let d = h.join().unwrap();
    assert_eq!(format!("{:?}", d.steps.last()), format!("{:?}", a.steps.last()));
}

struct StopAt(f64);
impl Recorder for StopAt {
    fn step(&mut self, s: &Sample) -> Result<(), RecorderStop> {
        if s.t_s > self.0 {
            return Err(RecorderStop { reason: "enough".into() });
        }
        Ok(())
    }
}

fn assert_send_sync<T: Send + Sync>() {}

/// A recorder's error ends the flight with that error; starts underground or before the flight's
/// start are refused; a cleared recorder records the same rows again; the simulation, the
/// environment and the recorder are Send + Sync.
#[test]
fn errors_and_reuse() {
    assert_send_sync::<Simulation>();
    assert_send_sync::<hpr_engine::sim::Environment>();
    assert_send_sync::<Memory>();

    let sim = test_flight(Wind::CALM);
    let err = sim.run(&mut StopAt(1.0)).unwrap_err();
    assert!(matches!(err, SimError::Recorder { t_s, .. } if t_s > 1.0 && t_s < 1.1), "{err:?}");

    let mut under = test_flight(Wind::CALM);
    under.free_start = Some(FreeStart {
        t_s: 0.0,
        r_o: Vec3::new(0.0, 0.0, -10.0),
        v_o: Vec3::zeros(),
        attitude: hpr_engine::frames::Attitude::from_rail(1.5, 0.0),
        omega: Vec3::zeros(),
    });
    assert!(matches!(under.run(&mut Memory::default()), Err(SimError::Input { .. })));
    let mut early = under.clone();
    early.free_start.as_mut().unwrap().t_s = -1.0;
    early.free_start.as_mut().unwrap().r_o = Vec3::new(0.0, 0.0, 100.0);
    assert!(matches!(early.run(&mut Memory::default()), Err(SimError::Input { .. })));

    let mut sim = test_flight(Wind::CALM);
    sim.settings.rows_every_s = Some(1.0);
    let mut rec = Memory::default();
    sim.run(&mut rec).unwrap();
    let first = format!("{:?}", rec.rows);
    rec.clear();
    sim.run(&mut rec).unwrap();
    assert_eq!(first, format!("{:?}", rec.rows));
}

/// Flow faster than the normal-force models cover is an error naming the Mach number and the
/// time, not a silent extrapolation.
#[test]
fn mach_beyond_the_models_is_an_error() {
    let mut sim = test_flight(Wind::CALM);
    sim.vehicle.aero.max_mach = 0.3;
    match sim.run(&mut Memory::default()) {
        Err(SimError::Aero { mach, t_s }) => assert!(mach > 0.3 && mach < 0.31 && t_s > 0.0, "mach {mach} at {t_s}"),
        other => panic!("expected an aero error, got {other:?}"),
    }
}

/// Bad settings are refused before flying, naming the field.
#[test]
fn bad_settings_name_the_field() {
    let mut sim = test_flight(Wind::CALM);
    sim.settings.time_cap_s = f64::NAN;
    match sim.run(&mut Memory::default()) {
        Err(SimError::Input { field, .. }) => assert_eq!(field, "settings.time_cap_s"),
        other => panic!("{other:?}"),
    }
    let mut sim = test_flight(Wind::CALM);
    sim.rail.elevation_rad = -0.1;
    assert!(matches!(sim.run(&mut Memory::default()), Err(SimError::Input { field, .. }) if field == "rail.elevation"));
}

/// A rail no longer than the distance from the last guide to the aft end (here none at all)
/// guides nothing: the rocket leaves it at liftoff and flies to the ground.
#[test]
fn regress_a_zero_length_rail_frees_the_rocket_at_liftoff() {
    let mut sim = test_flight(Wind::CALM);
    sim.rail.length_m = 0.0;
    let mut rec = Memory::default();
    let out = sim.run(&mut rec).unwrap();
    assert_eq!(out.termination, Termination::GroundHit);
    assert_eq!(kinds(&rec)[..2], ["liftoff", "rail_exit"]);
    assert_eq!(rec.events[0].sample.t_s, rec.events[1].sample.t_s);
}

/// Weathercocking (spec: Loft lesson L20): off a vertical rail into a 5 m/s wind blowing east,
/// the fins turn the nose into the relative wind, so by burnout the axis leans west (upwind)
/// and the apogee lies upwind of the pad. In calm air only the Earth's rotation moves it west:
/// the Coriolis acceleration 2Ω cos φ v_up integrates to x ≈ 2Ω cos φ ∫ z dt ≈
/// 2·7.29e-5·0.77·(2/3)·2100 m·20 s ≈ 3 m at apogee; the windy apogee must lie upwind by far
/// more than that.
#[test]
fn weathercocking_turns_the_rocket_into_the_wind() {
    let fly = |wind: Wind| {
        let mut sim = test_flight(wind);
        sim.rail.elevation_rad = core::f64::consts::FRAC_PI_2;
        let mut rec = Memory::default();
        sim.run(&mut rec).unwrap();
        let bo = rec.events.iter().find(|e| e.kind.name() == "burnout").unwrap().sample;
        let rot = hpr_engine::frames::Attitude::from_wxyz(bo.q_wxyz[0], bo.q_wxyz[1], bo.q_wxyz[2], bo.q_wxyz[3]);
        let axis_east = rot.apply(&Vec3::new(0.0, 0.0, 1.0)).x();
        (axis_east, apogee(&rec).sample.r_cm)
    };
    let (calm_axis, calm_apo) = fly(Wind::CALM);
    let (wind_axis, wind_apo) = fly(Wind::Constant(Vec3::new(5.0, 0.0, 0.0)));
    let calm_drift = (calm_apo.x().powi(2) + calm_apo.y().powi(2)).sqrt();
    assert!(calm_drift < 5.0 && calm_axis.abs() < 1e-3, "calm: drift {calm_drift} m, axis east {calm_axis}");
    assert!(wind_axis < -0.01, "axis east component at burnout {wind_axis}: not into the wind");
    assert!(wind_apo.x() < -10.0 * calm_drift, "windy apogee {} m east, calm drift {calm_drift} m", wind_apo.x());
}

/// The summary's largest speed is found between step ends, on the cubic through their speeds
/// and rates, so it no longer depends on where the steps end: on the windy test flight at 1e-6
/// and at 1e-10 it agrees to 1e-4 m/s (measured 4e-6 m/s: the cubic's error h⁴/384·|v⁗| at
/// steps of some 30 ms, plus the integration error of the states at 1e-6). The largest speed
/// of the step ends alone differed by 0.022 m/s (215.9605 against 215.9826 m/s).
#[test]
fn regress_max_speed_does_not_depend_on_the_steps() {
    let max_speed = |tol: f64| {
        let mut sim = test_flight(Wind::Constant(Vec3::new(5.0, 0.0, 0.0)));
        sim.settings.method = Method::DormandPrince54 { rtol: tol, atol: tol };
        let mut sink = hpr_engine::recorder::Discard;
        let mut rec = hpr_engine::summary::SummaryRecorder::new(&sim, &mut sink);
        let out = sim.run(&mut rec).unwrap();
        rec.finish(&sim, &out).max_speed_m_s
    };
    let (loose, tight) = (max_speed(1e-6), max_speed(1e-10));
    assert!((loose - tight).abs() < 1e-4, "{loose} m/s at 1e-6 against {tight} m/s at 1e-10");
}
