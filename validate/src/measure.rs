//! Flying a converted case and measuring it as RocketPy measures its own flights.
//!
//! RocketPy 1.13.0 integrates the centre of dry mass (the rocket's and the motor's dry parts),
//! which it starts at (0, 0, elevation): its heights, drifts, speeds and accelerations are that
//! point's (`Flight.x/y/z/vx/…/ax…`; the results' `acceleration_note`). hpr integrates the nose
//! tip and starts the rocket with its aft end at the origin of the launch frame L, so the same
//! body point sits a little above and beside the pad. Every metric is therefore taken at the
//! centre of dry mass D, as a body point (`Sample::position_of/velocity_of/acceleration_of`),
//! and relative to where D starts:
//!
//! - heights are D's ellipsoidal height minus D's height at t = 0 (RocketPy's z − elevation);
//! - drifts east and north are D's position in L minus D's position at t = 0 (RocketPy's x, y);
//! - the rail exit is RocketPy's: D has travelled `effective_1rl` along the rail, the upper
//!   button at the rail's top (a user event; hpr's own `RailExit` waits for the last guide);
//! - the impact is RocketPy's: D comes back down to its launch height (a user event; hpr's own
//!   `GroundHit` waits for the centre of mass to reach the site's height);
//! - maxima of speed, Mach and acceleration are over every accepted step's end and every event
//!   up to that impact, accelerations kinematic (gravity not removed) and zero on the pad, the
//!   powered maximum over [ignition, burnout] of the motor.
//!
//! The parachutes' height triggers are RocketPy's heights of D above its launch height, raised
//! on the wire by D's launch height above the site (`rocketpy::Converted::trigger_lift_m`), so
//! the simulation is the converted flight's own.

use std::sync::Arc;

use hpr_engine::earth::Earth;
use hpr_engine::frames::{Body, Launch, Vec3};
use hpr_engine::recorder::{Event, EventKind, Phase, Recorder, RecorderStop, Sample};
use hpr_engine::sim::{Simulation, UserEvent};
use serde::Serialize;

use crate::rocketpy::Converted;
use crate::ValidateError;

/// Name of the user event at RocketPy's rail exit.
pub const RAIL_EXIT_EVENT: &str = "rocketpy_rail_exit";
/// Name of the user event at RocketPy's impact.
pub const IMPACT_EVENT: &str = "rocketpy_impact";

/// What a flight measured, in RocketPy's definitions (see the module doc). `None` where the
/// flight did not reach the event.
#[derive(Clone, Debug, Default, Serialize, PartialEq)]
pub struct Measured {
    /// Apogee of D above its launch height, m.
    pub apogee_agl_m: Option<f64>,
    /// Time of apogee, s.
    pub apogee_time_s: Option<f64>,
    /// D's drift east at apogee, m.
    pub apogee_east_m: Option<f64>,
    /// D's drift north at apogee, m.
    pub apogee_north_m: Option<f64>,
    /// Largest speed of D, m/s.
    pub max_speed_m_s: f64,
    /// Largest Mach number.
    pub max_mach: f64,
    /// Largest acceleration of D while the motor burns, m/s².
    pub max_accel_powered_m_s2: f64,
    /// RocketPy's rail exit: time, s.
    pub rail_exit_time_s: Option<f64>,
    /// Speed of D at RocketPy's rail exit, m/s.
    pub rail_exit_speed_m_s: Option<f64>,
    /// hpr's own rail exit (the last guide off the rail), s.
    pub hpr_rail_exit_time_s: Option<f64>,
    /// Whether the flight starts in free flight from a given state (RocketPy's
    /// `initial_solution`): it has no rail, and RocketPy's "rail exit" is its start.
    pub starts_free: bool,
    /// Burnout, s.
    pub burnout_time_s: Option<f64>,
    /// RocketPy's impact (D back at its launch height): time, s.
    pub impact_time_s: Option<f64>,
    /// Speed of D there, m/s.
    pub impact_speed_m_s: Option<f64>,
    /// D's drift east there, m.
    pub landing_east_m: Option<f64>,
    /// D's drift north there, m.
    pub landing_north_m: Option<f64>,
    /// The flight's last state, wherever it ended (a time cap, RocketPy's `max_time`, or the
    /// ground): time, s.
    pub end_time_s: f64,
    /// Speed of D there, m/s.
    pub end_speed_m_s: f64,
    /// D's drift east there, m.
    pub end_east_m: f64,
    /// D's drift north there, m.
    pub end_north_m: f64,
    /// How hpr's flight ended.
    pub termination: String,
    /// Accepted steps.
    pub steps: u64,
}

/// The simulation of a converted case: its flight as built from the wire (gravity, trigger
/// heights and all), with the two user events of RocketPy's rail exit and impact.
pub fn simulation(c: &Converted) -> Result<Simulation, ValidateError> {
    let mut sim = c.flight.build().map_err(|e| ValidateError::Build { reason: e.to_string() })?;
    let dry = sim.vehicle.dry().cg();
    let earth = sim.env.earth.clone();
    let h0 = earth.height_m(&dry_cg_on_pad(&sim));
    let travel = c.rail_exit_travel_m;
    // A flight that starts free has no rail to leave.
    if sim.free_start.is_none() {
        sim.user_events
            .push(UserEvent { name: RAIL_EXIT_EVENT.into(), f: Arc::new(move |s: &Sample| s.rail_travel_m - travel) });
    }
    // D's height falling through its launch height, armed only on the way down in free flight or
    // under a parachute, so that the start (where it is zero) and the climb cannot fire it: it is
    // −1 while unarmed and negative from apogee until it crosses.
    sim.user_events.push(UserEvent {
        name: IMPACT_EVENT.into(),
        f: Arc::new(move |s: &Sample| {
            let armed = matches!(s.phase, Phase::Free | Phase::Descent) && s.h_cm_rate_m_s < 0.0;
            if armed {
                h0 - earth.height_m(&s.position_of(&dry))
            } else {
                -1.0
            }
        }),
    });
    sim.validate().map_err(|e| ValidateError::Build { reason: e.to_string() })?;
    Ok(sim)
}

/// The centre of dry mass D's position in L on the pad.
pub fn dry_cg_on_pad(sim: &Simulation) -> Vec3<Launch> {
    let dry = sim.vehicle.dry().cg();
    let y = sim.pad_state();
    let att = hpr_engine::frames::Attitude::from_wxyz(y[6], y[7], y[8], y[9]);
    Vec3::new(y[0], y[1], y[2]) + att.apply(&dry)
}

struct Watch {
    dry: Vec3<Body>,
    earth: Earth,
    h0: f64,
    p0: Vec3<Launch>,
    powered: (f64, f64),
    done: bool,
    m: Measured,
}

impl Watch {
    fn see(&mut self, s: &Sample) {
        if self.done {
            return;
        }
        let m = &mut self.m;
        m.max_speed_m_s = m.max_speed_m_s.max(s.velocity_of(&self.dry).norm());
        m.max_mach = m.max_mach.max(s.mach);
        if s.phase != Phase::Pad && s.t_s >= self.powered.0 && s.t_s <= self.powered.1 {
            m.max_accel_powered_m_s2 = m.max_accel_powered_m_s2.max(s.acceleration_of(&self.dry).norm());
        }
    }
    fn drift(&self, s: &Sample) -> (f64, f64) {
        let p = s.position_of(&self.dry) - self.p0;
        (p.x(), p.y())
    }
}

impl Recorder for Watch {
    fn step(&mut self, s: &Sample) -> Result<(), RecorderStop> {
        let (x, y) = self.drift(s);
        (self.m.end_time_s, self.m.end_east_m, self.m.end_north_m) = (s.t_s, x, y);
        self.m.end_speed_m_s = s.velocity_of(&self.dry).norm();
        self.see(s);
        Ok(())
    }
    fn event(&mut self, e: &Event) -> Result<(), RecorderStop> {
        let s = &e.sample;
        self.see(s);
        if self.done {
            return Ok(());
        }
        match &e.kind {
            EventKind::Apogee => {
                let (x, y) = self.drift(s);
                self.m.apogee_agl_m = Some(self.earth.height_m(&s.position_of(&self.dry)) - self.h0);
                self.m.apogee_time_s = Some(s.t_s);
                self.m.apogee_east_m = Some(x);
                self.m.apogee_north_m = Some(y);
            }
            EventKind::RailExit => self.m.hpr_rail_exit_time_s = Some(s.t_s),
            EventKind::Burnout { .. } => self.m.burnout_time_s = Some(self.m.burnout_time_s.unwrap_or(0.0).max(s.t_s)),
            EventKind::User { name } if name == RAIL_EXIT_EVENT && self.m.rail_exit_time_s.is_none() => {
                self.m.rail_exit_time_s = Some(s.t_s);
                self.m.rail_exit_speed_m_s = Some(s.velocity_of(&self.dry).norm());
            }
            EventKind::User { name } if name == IMPACT_EVENT => {
                let (x, y) = self.drift(s);
                self.m.impact_time_s = Some(s.t_s);
                self.m.impact_speed_m_s = Some(s.velocity_of(&self.dry).norm());
                self.m.landing_east_m = Some(x);
                self.m.landing_north_m = Some(y);
                self.done = true;
            }
            _ => {}
        }
        Ok(())
    }
}

/// Flies the converted case and measures it.
pub fn fly(c: &Converted) -> Result<Measured, ValidateError> {
    let sim = simulation(c)?;
    let dry = sim.vehicle.dry().cg();
    let p0 = dry_cg_on_pad(&sim);
    let ign = sim.vehicle.motors.iter().map(|m| m.ignition_s).fold(f64::INFINITY, f64::min);
    let mut w = Watch {
        dry,
        earth: sim.env.earth.clone(),
        h0: sim.env.earth.height_m(&p0),
        p0,
        powered: (ign, sim.vehicle.last_burnout_s()),
        done: false,
        m: Measured { starts_free: sim.free_start.is_some(), ..Measured::default() },
    };
    let out = sim.run(&mut w).map_err(|e| ValidateError::Flight { reason: e.to_string() })?;
    w.m.termination = out.termination.name().to_string();
    w.m.steps = out.steps;
    Ok(w.m)
}
