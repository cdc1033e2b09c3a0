//! The features the measured real flights need (issue 9), each against a closed form: a motor
//! whose propellant is a table against time (hybrid and liquid motors, decision 0015), measured
//! thrust curves whose test-stand noise dips below zero, air brakes on a schedule (decision
//! 0016) and parachute triggers on conditions of the flight.

use hpr_engine::atmosphere::Wind;
use hpr_engine::brakes::{AirBrakes, BrakeMode};
use hpr_engine::fixtures::{self, flat_env, no_aero, test_flight, uniform_air, vehicle};
use hpr_engine::frames::{Attitude, Vec3};
use hpr_engine::motor::{Motor, Propellant, PropellantTable, TableInertia, ThrustCurve};
use hpr_engine::recorder::{EventKind, Memory};
use hpr_engine::sim::{FreeStart, Parachute, Simulation, Trigger};
use hpr_engine::vehicle::MotorMount;

const G: f64 = 9.81;

/// A table motor of constant thrust F whose propellant, centred on the airframe's own centre of
/// mass, falls linearly at k kg/s: the centre of mass stays put (r′ = r″ = 0) and m̈ = 0, so the
/// axial equation T04 = T − m r″ − 2ṁ r′ + m̈(n − r) is the thrust alone and a vertical climb in a
/// vacuum follows Tsiolkovsky's v(t) = v0 + (F/k) ln(m(t0)/m(t)) − g (t − t0).
fn climb(with_flow: bool) -> (f64, f64) {
    let (f, m_p0, burn, k) = (600.0, 1.2, 2.0, 0.6);
    let mut veh = vehicle(no_aero(), false);
    let nozzle = 2.158;
    let cg_m = nozzle - veh.airframe.cg_station_m;
    let table = PropellantTable::new(
        vec![0.0, 1.0, burn],
        vec![m_p0, m_p0 - k, m_p0 - 2.0 * k],
        with_flow.then(|| vec![-k; 3]),
        vec![cg_m; 3],
        TableInertia::Given(vec![(0.05, 0.001), (0.03, 0.0006), (0.0, 0.0)]),
    )
    .expect("a valid table");
    let motor = Motor {
        curve: ThrustCurve::new(vec![(0.0, f), (burn, f)]).expect("valid"),
        propellant: Propellant::Table(Box::new(table)),
        dry_mass_kg: 0.0,
        dry_cg_m: cg_m,
        dry_inertia_kgm2: (0.0, 0.0),
        nozzle_exit_radius_m: 0.0,
        reference_pressure_pa: None,
    };
    veh.motors.push(MotorMount { motor, nozzle_station_m: nozzle, ignition_s: 0.0 });
    let (t0, v0) = (0.25, 30.0);
    let env = flat_env(G, uniform_air(101_325.0, 288.15), Wind::CALM);
    let mut sim = Simulation::new(veh, env, fixtures::rail());
    sim.free_start = Some(FreeStart {
        t_s: t0,
        r_o: Vec3::new(0.0, 0.0, 100.0),
        v_o: Vec3::new(0.0, 0.0, v0),
        attitude: Attitude::from_rail(core::f64::consts::FRAC_PI_2, 0.0),
        omega: Vec3::zeros(),
    });
    sim.settings.time_cap_s = 1.9;
    let mut rec = Memory::default();
    sim.run(&mut rec).expect("flies");
    let end = rec.steps.last().expect("steps");
    let m_air = sim.vehicle.airframe.mass_kg;
    let m = |t: f64| m_air + m_p0 - k * t;
    let exact = v0 + (f / k) * (m(t0) / m(end.t_s)).ln() - G * (end.t_s - t0);
    (end.v_o.z(), exact)
}

/// The climb on a linear mass table and on its Hermite form with the table's own flow: both are
/// the same line, so both must end at the rocket equation's speed. Dormand–Prince at 1e-8 over
/// 1.65 s of a smooth climb to 85 m/s keeps the speed within ~1e-7 m/s (the spec's powered climb
/// measures 3.6e-8 m/s); 1e-6 m/s fails any error in the table's mass, flow or centre, which
/// moves the end speed by millimetres per second or more.
#[test]
fn analytic_table_motor_climb_follows_the_rocket_equation() {
    for with_flow in [false, true] {
        let (flown, exact) = climb(with_flow);
        assert!(
            (flown - exact).abs() < 1e-6,
            "with flow {with_flow}: flown {flown} m/s, rocket equation {exact} m/s ({:e})",
            flown - exact
        );
    }
}

/// The Hermite table reproduces a cubic exactly (its basis spans the cubics), with its derivative
/// the flow; between knots and at them, to rounding (1e-15 of the masses).
#[test]
fn analytic_hermite_table_is_exact_on_a_cubic() {
    let m = |t: f64| 5.0 - 0.5 * t - 0.3 * t * t + 0.02 * t * t * t;
    let dm = |t: f64| -0.5 - 0.6 * t + 0.06 * t * t;
    let ts = vec![0.0, 0.7, 1.5, 3.0];
    let table = PropellantTable::new(
        ts.clone(),
        ts.iter().map(|&t| m(t)).collect(),
        Some(ts.iter().map(|&t| dm(t)).collect()),
        vec![0.4; 4],
        TableInertia::Cylinder { length_m: 0.5, radius_m: 0.05 },
    )
    .expect("valid");
    for k in 0..=60 {
        let t = 3.0 * f64::from(k) / 60.0;
        let (mass, flow, cg, (it, ia)) = table.at(t);
        assert!((mass - m(t)).abs() < 1e-14, "t = {t}: {mass} vs {}", m(t));
        assert!((flow - dm(t)).abs() < 1e-13, "t = {t}: flow {flow} vs {}", dm(t));
        assert_eq!(cg, 0.4);
        // The solid cylinder of the current mass (Beer & Johnston).
        assert!((it - mass * (3.0 * 0.0025 + 0.25) / 12.0).abs() < 1e-15 && (ia - 0.5 * mass * 0.0025).abs() < 1e-15);
    }
    // Held beyond the ends.
    assert_eq!(table.at(10.0).0, m(3.0));
    assert_eq!(table.at(-1.0).0, 5.0);
}

/// A table that gains mass, or whose flow would make the mass rise between samples, is refused
/// with the field named.
#[test]
fn regress_table_refuses_what_is_not_a_burning_motor() {
    let cyl = || TableInertia::Cylinder { length_m: 0.5, radius_m: 0.05 };
    let e = PropellantTable::new(vec![0.0, 1.0], vec![1.0, 1.2], None, vec![0.4; 2], cyl()).unwrap_err();
    assert!(e.to_string().starts_with("propellant.table.mass_kg[1]: 1.2 kg is more than"), "{e}");
    // Slopes of −5 kg/s where the secant is −0.5: α = β = 10, far past Fritsch–Carlson's 9.
    let e =
        PropellantTable::new(vec![0.0, 1.0], vec![1.0, 0.5], Some(vec![-5.0, -5.0]), vec![0.4; 2], cyl()).unwrap_err();
    assert!(e.to_string().starts_with("propellant.table.mass_flow_kg_s[0]"), "{e}");
}

/// A measured curve with noise below zero flies as max(F, 0): each negative sample raised to zero,
/// each zero crossing a knot, and the impulse removed is the area below zero. Here a 100 N step
/// down to −2 N at 1 s (the crossing at 1 − 0.1·2/102 s) and back to 0 at 1.2 s: the triangles
/// below zero sum to ½·2·(0.1·2/102) + ½·2·0.2 = 0.2019… N·s.
#[test]
fn analytic_negative_samples_are_clipped_at_their_crossings() {
    let c = ThrustCurve::new(vec![(0.0, 0.0), (0.9, 100.0), (1.0, -2.0), (1.2, 0.0)]).expect("flies");
    let tc = 0.9 + 0.1 * 100.0 / 102.0;
    assert_eq!(c.knots_s().len(), 5);
    assert!((c.knots_s()[2] - tc).abs() < 1e-15);
    assert_eq!(c.thrusts_n(), &[0.0, 100.0, 0.0, 0.0, 0.0]);
    let below = 0.5 * 2.0 * (1.0 - tc) + 0.5 * 2.0 * 0.2;
    assert_eq!(c.clipped().samples, 1);
    assert!((c.clipped().impulse_ns - below).abs() < 1e-14, "{}", c.clipped().impulse_ns);
    // The impulse flown is the positive triangle's, ½·0.9·100 + ½·(tc − 0.9)·100.
    assert!((c.total_impulse_ns() - (45.0 + 50.0 * (tc - 0.9))).abs() < 1e-12);
}

/// A body thrown straight up in uniform air whose only drag is an air brake deployed at t_d:
/// a vacuum parabola until then, and from then on quadratic drag, v(t) = v_t tan(atan(v_d/v_t)
/// − g (t − t_d)/v_t) with v_t = √(2 m g/(ρ C_D A)), so apogee comes at
/// t_d + (v_t/g) atan(v_d/v_t). The level change is a stop time, so no kink lies inside a step.
/// At tolerance 1e-8 on a state whose height is of order 10³ m the vertical speed carries an
/// error of about 1e-6 m/s, which moves the zero of the rate by 1e-6/g ≈ 1e-7 s (measured
/// 1.7e-7 s); 1e-6 s holds that, and a brake force wrong by any factor (the ½, the area, the
/// level) moves the apogee by a second or more.
#[test]
fn analytic_air_brake_drag_follows_the_quadratic_drag_climb() {
    let (v0, t_d, cd, area) = (150.0, 1.0, 1.2, 0.01);
    let env = flat_env(G, uniform_air(101_325.0, 288.15), Wind::CALM);
    let mut sim = Simulation::new(vehicle(no_aero(), false), env, fixtures::rail());
    sim.free_start = Some(FreeStart {
        t_s: 0.0,
        r_o: Vec3::new(0.0, 0.0, 100.0),
        v_o: Vec3::new(0.0, 0.0, v0),
        attitude: Attitude::from_rail(core::f64::consts::FRAC_PI_2, 0.0),
        omega: Vec3::zeros(),
    });
    // Sampled at 20 Hz: 0 at the tick 0.95 s, fully out at the tick 1.0 s.
    let brake = AirBrakes::new(
        "brake".into(),
        vec![0.0, 1.0],
        vec![0.0, 2.0],
        vec![vec![0.0, 0.0], vec![cd, cd]],
        area,
        BrakeMode::Replace,
        &[(0.95, 0.0), (t_d, 1.0)],
        20.0,
        true,
    )
    .expect("valid");
    sim.air_brakes.push(brake);
    sim.settings.time_cap_s = 30.0;
    let mut rec = Memory::default();
    sim.run(&mut rec).expect("flies");
    let apogee = rec.events.iter().find(|e| matches!(e.kind, EventKind::Apogee)).expect("an apogee");
    let m = sim.vehicle.dry().mass_kg;
    let rho = sim.env.atmosphere.air(0.0).expect("air").density_kg_m3;
    let vt = (2.0 * m * G / (rho * cd * area)).sqrt();
    let v_d = v0 - G * t_d;
    let exact = t_d + (vt / G) * (v_d / vt).atan();
    assert!((apogee.sample.t_s - exact).abs() < 1e-6, "apogee at {} s, closed form {exact} s", apogee.sample.t_s);
    // A step ends exactly at the deployment.
    assert!(rec.steps.iter().any(|s| s.t_s == t_d), "no step ends at the deployment");
}

/// Air brakes that add C_D = 0.5 on the rocket's own area, out from the start, fly the rocket
/// whose own C_D is 1.0: the same drag area, so the same flight to the rounding of the two sums
/// (1e-9 of the apogee); and retracted brakes change nothing, bit for bit.
#[test]
fn conserve_added_brake_is_the_doubled_drag() {
    let area = test_flight(Wind::CALM).vehicle.aero.reference_area_m2;
    let brake = |level: f64| {
        AirBrakes::new(
            "brake".into(),
            vec![0.0, 1.0],
            vec![0.0, 1.0],
            vec![vec![0.5, 0.5], vec![0.5, 0.5]],
            area,
            BrakeMode::Add,
            &[(0.0, level)],
            10.0,
            true,
        )
        .expect("valid")
    };
    let apogee = |sim: &Simulation| {
        let mut rec = Memory::default();
        sim.run(&mut rec).expect("flies");
        let e = rec.events.iter().find(|e| matches!(e.kind, EventKind::Apogee)).expect("apogee").sample;
        (e.h_cm_m, e.t_s)
    };
    let mut braked = test_flight(Wind::CALM);
    braked.air_brakes.push(brake(1.0));
    let mut doubled = test_flight(Wind::CALM);
    doubled.vehicle.aero.drag = hpr_engine::aero::Drag::declared(hpr_engine::aero::MachTable::constant(1.0));
    let (a, b) = (apogee(&braked), apogee(&doubled));
    assert!((a.0 - b.0).abs() < 1e-9 * b.0, "braked {} m, doubled drag {} m", a.0, b.0);
    let mut retracted = test_flight(Wind::CALM);
    retracted.air_brakes.push(brake(0.0));
    let plain = test_flight(Wind::CALM);
    assert_eq!(apogee(&retracted).0.to_bits(), apogee(&plain).0.to_bits());
}

/// A trigger on conditions fires when the last of them comes to hold: "slower than 10 m/s up and
/// above 50 m" on the way up, just before apogee, at 10 m/s to the event's location (the rate
/// changes by g·1e-10 s there); "above 100 m" alone as the rocket climbs through 100 m.
#[test]
fn analytic_condition_triggers_fire_where_their_last_condition_comes_to_hold() {
    let mut sim = test_flight(Wind::CALM);
    sim.parachutes.push(Parachute {
        name: "slow and high".into(),
        cd_s_m2: 0.3,
        trigger: Trigger::Conditions {
            vertical_speed_below_m_s: Some(10.0),
            height_above_m: Some(50.0),
            pressure_above_pa: None,
            pressure_below_pa: None,
        },
        lag_s: 1.5,
        added_air_m3: 0.0,
    });
    sim.parachutes.push(Parachute {
        name: "high".into(),
        cd_s_m2: 0.2,
        trigger: Trigger::Conditions {
            vertical_speed_below_m_s: None,
            height_above_m: Some(100.0),
            pressure_above_pa: None,
            pressure_below_pa: None,
        },
        lag_s: 100.0,
        added_air_m3: 0.0,
    });
    let mut rec = Memory::default();
    sim.run(&mut rec).expect("flies");
    let site = sim.env.earth.site().h_m;
    let trig = |i: usize| {
        rec.events.iter().find(|e| e.kind == EventKind::ParachuteTrigger { index: i }).expect("a trigger").sample
    };
    let apogee = rec.events.iter().find(|e| matches!(e.kind, EventKind::Apogee)).expect("apogee").sample;
    let slow = trig(0);
    assert!((slow.h_cm_rate_m_s - 10.0).abs() < 1e-6, "fired at {} m/s", slow.h_cm_rate_m_s);
    assert!(slow.t_s < apogee.t_s && slow.h_cm_m - site > 50.0);
    let open = rec.events.iter().find(|e| e.kind == EventKind::ParachuteOpen { index: 0 }).expect("opens");
    assert!((open.sample.t_s - slow.t_s - 1.5).abs() < 1e-12);
    let high = trig(1);
    assert!((high.h_cm_m - site - 100.0).abs() < 1e-6, "fired at {} m", high.h_cm_m - site);
    assert!(high.h_cm_rate_m_s > 10.0, "on the way up");
}

/// A trigger on the static pressure fires where the air at the centre of mass has it: "falling
/// and the pressure above the air's at 300 m" on the way down at 300 m, "the pressure below the
/// air's at 150 m" on the way up at 150 m, both to 1e-6 m (the event's 1e-10 s at tens of m/s).
/// The pressure at 300 m is also the US Standard Atmosphere's closed form for the troposphere,
/// p₀ (1 − L H/T₀)^(g₀ M/(R L)) at the geopotential height H (NOAA 1976, eq. 33a), within 1e-12
/// relative: both evaluate the same law with the same constants, so they differ by the rounding
/// of a power at most (measured: equal to the bit).
#[test]
fn analytic_pressure_triggers_fire_where_the_air_has_their_pressure() {
    let mut sim = test_flight(Wind::CALM);
    let site = sim.env.earth.site().h_m;
    let asl = |h_agl: f64| site - sim.env.earth.geoid_undulation_m() + h_agl;
    let p_at = |h_agl: f64| sim.env.atmosphere.air(asl(h_agl)).expect("in the atmosphere").pressure_pa;
    let (p300, p150) = (p_at(300.0), p_at(150.0));
    let h_geo = 6_356_766.0 * asl(300.0) / (6_356_766.0 + asl(300.0));
    let closed = 101_325.0 * (1.0 - 0.0065 * h_geo / 288.15).powf(9.80665 * 0.028_964_4 / (8.314_32 * 0.0065));
    assert!((p300 / closed - 1.0).abs() < 1e-12, "ISA at 300 m: {p300} Pa against {closed} Pa");
    let conditions = |v: Option<f64>, above: Option<f64>, below: Option<f64>| Trigger::Conditions {
        vertical_speed_below_m_s: v,
        height_above_m: None,
        pressure_above_pa: above,
        pressure_below_pa: below,
    };
    for (name, trigger) in
        [("low", conditions(Some(0.0), Some(p300), None)), ("high", conditions(None, None, Some(p150)))]
    {
        sim.parachutes.push(Parachute { name: name.into(), cd_s_m2: 0.2, trigger, lag_s: 1000.0, added_air_m3: 0.0 });
    }
    let mut rec = Memory::default();
    sim.run(&mut rec).expect("flies");
    let trig = |i: usize| {
        rec.events.iter().find(|e| e.kind == EventKind::ParachuteTrigger { index: i }).expect("a trigger").sample
    };
    let (low, high) = (trig(0), trig(1));
    assert!((low.h_cm_m - site - 300.0).abs() < 1e-6, "low fired at {} m", low.h_cm_m - site);
    assert!(low.h_cm_rate_m_s < 0.0, "on the way down");
    assert!((high.h_cm_m - site - 150.0).abs() < 1e-6, "high fired at {} m", high.h_cm_m - site);
    assert!(high.h_cm_rate_m_s > 0.0, "on the way up");
    let mut bad = test_flight(Wind::CALM);
    bad.parachutes.push(Parachute {
        name: "vacuum".into(),
        cd_s_m2: 0.2,
        trigger: conditions(None, Some(0.0), None),
        lag_s: 1.0,
        added_air_m3: 0.0,
    });
    assert!(matches!(bad.run(&mut Memory::default()), Err(hpr_engine::sim::SimError::Input { .. })));
}
