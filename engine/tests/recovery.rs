//! Parachutes: triggers located on their roots, lags, and the point-mass descent under the
//! canopies against its closed form.

use hpr_engine::atmosphere::Wind;
use hpr_engine::fixtures::{self, flat_env, no_aero, test_flight, uniform_air, vehicle};
use hpr_engine::frames::{Attitude, Vec3};
use hpr_engine::recorder::{EventKind, Memory, Phase, Termination};
use hpr_engine::sim::{FreeStart, Parachute, Simulation, Trigger};

const G: f64 = 9.81;

/// A parachute without added air.
fn chute(name: &str, cd_s_m2: f64, trigger: Trigger, lag_s: f64) -> Parachute {
    Parachute { name: name.into(), cd_s_m2, trigger, lag_s, added_air_m3: 0.0 }
}

/// Dropped from rest in a vacuum-like body (no body drag), the rocket falls freely until its
/// canopy opens at t = 1 s (a time trigger at 0.5 s with a 0.5 s lag), at v = g·1 s; then the
/// point mass under C_D S follows v(t) = v_t tanh(g′ (t − 1)/v_t + artanh(v₁/v_t)),
/// v_t = √(2 m g/(ρ C_D S)) (quadratic drag, as in the terminal-velocity test), with
/// g′ = g m/(m + ρ V_a) for a canopy carrying an added air volume V_a: the added mass is in the
/// inertia, not the weight, so the terminal speed is the same and the approach to it slower
/// (m + m_a) ds/dt = m g − ½ρ C_D S s². The integrator's tolerance bounds the error to ~1e-8 of
/// v_t; 1e-7 leaves room for the restart.
#[test]
fn analytic_descent_under_canopy_follows_tanh() {
    for added_air_m3 in [0.0, 2.0] {
        let env = flat_env(G, uniform_air(101_325.0, 288.15), Wind::CALM);
        let mut sim = Simulation::new(vehicle(no_aero(), false), env, fixtures::rail());
        sim.free_start = Some(FreeStart {
            t_s: 0.0,
            r_o: Vec3::new(0.0, 0.0, 5000.0),
            v_o: Vec3::zeros(),
            attitude: Attitude::from_rail(core::f64::consts::FRAC_PI_2, 0.0),
            omega: Vec3::zeros(),
        });
        sim.parachutes.push(Parachute { added_air_m3, ..chute("main", 1.0, Trigger::Time(0.5), 0.5) });
        sim.settings.time_cap_s = 60.0;
        let mut rec = Memory::default();
        let out = sim.run(&mut rec).unwrap();
        assert_eq!(out.termination, Termination::TimeCap);
        let open = rec.events.iter().find(|e| matches!(e.kind, EventKind::ParachuteOpen { index: 0 })).unwrap();
        assert_eq!(open.sample.t_s, 1.0);
        let m = sim.vehicle.dry().mass_kg;
        let rho = sim.env.atmosphere.air(0.0).unwrap().density_kg_m3;
        let vt = (2.0 * m * G / (rho * 1.0)).sqrt();
        let g_eff = G * m / (m + rho * added_air_m3);
        let v1 = G * 1.0;
        let mut worst: f64 = 0.0;
        for s in rec.steps.iter().filter(|s| s.phase == Phase::Descent) {
            let exact = vt * (g_eff * (s.t_s - 1.0) / vt + (v1 / vt).atanh()).tanh();
            worst = worst.max((-s.v_cm.z() - exact).abs() / vt);
        }
        assert!(worst < 1e-7, "V_a = {added_air_m3}: descent speed left the closed form by {worst:e} v_t");
        // Before the opening it fell freely.
        assert!((open.sample.v_cm.z() + v1).abs() < 1e-9, "speed at opening {}", open.sample.v_cm.z());
    }
}

/// A drogue at apogee and a main at 300 m: the triggers come at apogee and exactly at 300 m on
/// the way down (root-found to 1e-10 s at ~30 m/s), each opening one lag later, and the rocket
/// lands under the main at a speed near its canopy's terminal velocity.
#[test]
fn dual_deployment_triggers_on_their_roots() {
    let mut sim = test_flight(Wind::Constant(Vec3::new(3.0, 0.0, 0.0)));
    sim.parachutes.push(chute("drogue", 0.3, Trigger::Apogee, 1.0));
    sim.parachutes.push(chute("main", 4.0, Trigger::HeightOnDescent(300.0), 1.5));
    let mut rec = Memory::default();
    let out = sim.run(&mut rec).unwrap();
    assert_eq!(out.termination, Termination::GroundHit);
    let names: Vec<&str> = rec.events.iter().map(|e| e.kind.name()).collect();
    assert_eq!(
        names,
        [
            "liftoff",
            "rail_exit",
            "burnout",
            "apogee",
            "parachute_trigger",
            "parachute_open",
            "parachute_trigger",
            "parachute_open",
            "ground_hit"
        ]
    );
    let t = |i: usize| rec.events[i].sample.t_s;
    assert_eq!(t(4), t(3));
    assert!((t(5) - t(4) - 1.0).abs() < 1e-12);
    assert!((t(7) - t(6) - 1.5).abs() < 1e-12);
    let site_h = sim.env.earth.site().h_m;
    assert!(
        (rec.events[6].sample.h_cm_m - site_h - 300.0).abs() < 1e-6,
        "main triggered at {} m",
        rec.events[6].sample.h_cm_m - site_h
    );
    // Landing: the main's terminal speed at the ground's density, within 1% (it has had over
    // 250 m to settle; the time constant v_t/g is about a second).
    let hit = rec.events.last().unwrap();
    let m = sim.vehicle.dry().mass_kg;
    let rho = sim.env.atmosphere.air(site_h).unwrap().density_kg_m3;
    let vt = (2.0 * m * 9.8 / (rho * 4.3)).sqrt();
    let v_air = (hit.sample.v_cm - Vec3::new(3.0, 0.0, 0.0)).norm();
    assert!((v_air - vt).abs() / vt < 0.01, "landing airspeed {v_air} vs terminal {vt}");
    // Under the canopies it drifts with the wind: the horizontal speed relative to the air
    // has decayed to nothing.
    assert!((hit.sample.v_cm.x() - 3.0).abs() < 0.05, "east speed at landing {}", hit.sample.v_cm.x());
}

/// A parachute set to open a delay after burnout opens at burnout + delay + lag, in free
/// flight before apogee, and the rocket then descends under it.
#[test]
fn a_timer_after_burnout_opens_the_canopy() {
    let mut sim = test_flight(Wind::CALM);
    sim.parachutes.push(chute("timer", 0.5, Trigger::AfterEvent { event: "burnout".into(), delay_s: 6.0 }, 0.5));
    let mut rec = Memory::default();
    let out = sim.run(&mut rec).unwrap();
    assert_eq!(out.termination, Termination::GroundHit);
    let open = rec.events.iter().find(|e| matches!(e.kind, EventKind::ParachuteOpen { .. })).unwrap();
    assert!((open.sample.t_s - (3.2 + 6.5)).abs() < 1e-12, "opened at {}", open.sample.t_s);
    let apogee = rec.events.iter().find(|e| e.kind == EventKind::Apogee).unwrap();
    assert!(apogee.sample.t_s > open.sample.t_s);
    assert_eq!(apogee.sample.phase, Phase::Descent);

    let mut bad = test_flight(Wind::CALM);
    bad.parachutes.push(chute("x", 0.5, Trigger::AfterEvent { event: "lunch".into(), delay_s: 1.0 }, 0.0));
    assert!(
        matches!(bad.run(&mut Memory::default()), Err(hpr_engine::sim::SimError::Input { field, .. }) if field == "parachutes[0].trigger.event")
    );
}

/// A canopy with no lag opens at the instant of its trigger (Prometheus 2022's are so), and
/// everything the recorder receives comes in time order: rows, events and step ends.
#[test]
fn a_zero_lag_canopy_opens_at_its_trigger_and_reports_stay_in_order() {
    use hpr_engine::recorder::{Event, Recorder, RecorderStop, Sample};
    #[derive(Default)]
    struct Order {
        last: f64,
        bad: Vec<(f64, f64)>,
        inner: Memory,
    }
    impl Order {
        fn see(&mut self, t: f64) {
            if t < self.last {
                self.bad.push((self.last, t));
            }
            self.last = t;
        }
    }
    impl Recorder for Order {
        fn row(&mut self, s: &Sample) -> Result<(), RecorderStop> {
            self.see(s.t_s);
            self.inner.row(s)
        }
        fn event(&mut self, e: &Event) -> Result<(), RecorderStop> {
            self.see(e.sample.t_s);
            self.inner.event(e)
        }
        fn step(&mut self, s: &Sample) -> Result<(), RecorderStop> {
            self.see(s.t_s);
            self.inner.step(s)
        }
    }
    let mut sim = test_flight(Wind::CALM);
    sim.settings.rows_every_s = Some(0.05);
    sim.parachutes.push(chute("drogue", 0.3, Trigger::Apogee, 0.0));
    sim.parachutes.push(chute("main", 3.0, Trigger::HeightOnDescent(400.0), 0.0));
    let mut rec = Order::default();
    sim.run(&mut rec).unwrap();
    assert!(rec.bad.is_empty(), "out of order: {:?}", &rec.bad[..rec.bad.len().min(5)]);
    let ev = &rec.inner.events;
    let at = |name: &str, n: usize| ev.iter().filter(|e| e.kind.name() == name).nth(n).unwrap().sample.t_s;
    assert_eq!(at("parachute_open", 0), at("apogee", 0));
    assert_eq!(at("parachute_open", 1), at("parachute_trigger", 1));
    let site_h = sim.env.earth.site().h_m;
    let main_open = ev.iter().filter(|e| e.kind.name() == "parachute_open").nth(1).unwrap();
    assert!((main_open.sample.h_cm_m - site_h - 400.0).abs() < 1e-6);
}

/// An opening's event sample is of the open canopy: its drag is the canopies' C_D·S times the
/// sample's own dynamic pressure, to rounding, for the drogue (which ends free flight) and for
/// the main (which opens under the drogue). With the opening instant, that sample is the
/// descent's largest deceleration, so the summary's maximum acceleration no longer depends on
/// the step after the opening: at 1e-8 and 1e-6 it is the same to 1e-4 (the two flights' speeds
/// at the opening differ by their integration error, mm/s in 20 m/s). Before the fix the main's
/// sample was the step's cached one, under the drogue alone (0.02 m/s² on `hpr98-l`), and the
/// maximum came from the next step's end: 142 and 126 m/s² at the two tolerances, against 154.
#[test]
fn regress_an_opening_sample_carries_the_canopy() {
    let fly = |tol: f64| {
        let mut sim = test_flight(Wind::Constant(Vec3::new(3.0, 0.0, 0.0)));
        sim.parachutes.push(chute("drogue", 0.3, Trigger::Apogee, 1.0));
        sim.parachutes.push(chute("main", 4.0, Trigger::HeightOnDescent(300.0), 1.5));
        sim.settings.method = hpr_engine::ode::Method::DormandPrince54 { rtol: tol, atol: tol };
        let mut rec = Memory::default();
        sim.run(&mut rec).unwrap();
        let dry = sim.vehicle.dry().cg();
        let opens: Vec<_> =
            rec.events.iter().filter(|e| matches!(e.kind, EventKind::ParachuteOpen { .. })).map(|e| e.sample).collect();
        let peak = rec
            .steps
            .iter()
            .chain(rec.events.iter().map(|e| &e.sample))
            .filter(|s| s.phase != Phase::Pad)
            .map(|s| s.velocity_and_acceleration_of(&dry).1.norm())
            .fold(0.0, f64::max);
        (opens, peak, dry)
    };
    let (opens, peak8, dry) = fly(1e-8);
    for (s, cd_s) in opens.iter().zip([0.3, 4.3]) {
        assert_eq!(s.phase, Phase::Descent);
        let drag = s.aero_force.norm();
        assert!((drag - s.q_pa * cd_s).abs() <= 1e-12 * drag, "drag {drag} N against q·C_D S {} N", s.q_pa * cd_s);
    }
    let main = opens[1].velocity_and_acceleration_of(&dry).1.norm();
    assert_eq!(peak8, main, "the largest acceleration is the main's opening");
    let (_, peak6, _) = fly(1e-6);
    assert!((peak6 - peak8).abs() < 1e-4 * peak8, "peak {peak6} at 1e-6 against {peak8} at 1e-8");
}

/// `StopAt::Apogee` ends the flight at its apogee event: the same event, sample for sample, as
/// the whole flight's (the flights are the same up to it), nothing recorded after it, its
/// termination `Apogee`, and fewer derivative evaluations than the flight to the ground.
#[test]
fn regress_stop_at_apogee_ends_at_the_same_apogee() {
    let mut whole = test_flight(Wind::Constant(Vec3::new(3.0, 0.0, 0.0)));
    whole.parachutes.push(chute("drogue", 0.3, Trigger::Apogee, 1.0));
    let mut up = whole.clone();
    up.settings.stop_at = hpr_engine::sim::StopAt::Apogee;
    let (mut rec_whole, mut rec_up) = (Memory::default(), Memory::default());
    let out_whole = whole.run(&mut rec_whole).unwrap();
    let out_up = up.run(&mut rec_up).unwrap();
    assert_eq!((out_whole.termination, out_up.termination), (Termination::GroundHit, Termination::Apogee));
    let apogee = |rec: &Memory| rec.events.iter().find(|e| e.kind == EventKind::Apogee).unwrap().sample;
    let (a, b) = (apogee(&rec_whole), apogee(&rec_up));
    assert_eq!((a.t_s.to_bits(), a.h_cm_m.to_bits()), (b.t_s.to_bits(), b.h_cm_m.to_bits()));
    assert_eq!(rec_up.events.last().unwrap().kind, EventKind::Apogee);
    assert!(rec_up.steps.iter().all(|s| s.t_s <= b.t_s));
    assert!(out_up.evaluations < out_whole.evaluations, "{} vs {}", out_up.evaluations, out_whole.evaluations);
}
