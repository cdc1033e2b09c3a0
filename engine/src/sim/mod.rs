//! The flight: the equations of motion in each phase, the events and the termination rules,
//! driven step by step through the integrator (spec: State, Equations of motion, Aerodynamics in
//! flight, Phases, Events and termination, Integration settings).
//!
//! The state y has 13 components: the nose tip's position r_O (L, m), its velocity v_O (L, m/s),
//! the attitude quaternion q = (w, x, y, z) turning body axes into L, and the body rates ω
//! relative to L (body axes, rad/s).

mod descent;
mod eom;
mod runner;

use std::sync::Arc;

use crate::atmosphere::{Atmosphere, AtmosphereError, Wind};
use crate::earth::Earth;
use crate::frames::{Attitude, Body, Launch, Vec3};
use crate::ode::Method;
use crate::recorder::{Phase, Recorder, RecorderStop, Sample, Termination};
use crate::vehicle::{Vehicle, VehicleError};

/// Number of state components.
pub const N: usize = 13;
/// The state vector.
pub type State = [f64; N];

/// The environment: the Earth, the air and the wind.
#[derive(Clone, Debug)]
pub struct Environment {
    /// The Earth and the launch site.
    pub earth: Earth,
    /// The atmosphere.
    pub atmosphere: Atmosphere,
    /// The wind.
    pub wind: Wind,
}

/// The launch rail.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rail {
    /// Length, m.
    pub length_m: f64,
    /// Elevation above the horizon, rad (π/2 is vertical).
    pub elevation_rad: f64,
    /// Heading, rad clockwise from north.
    pub heading_rad: f64,
    /// Coulomb friction coefficient on the guides' reaction (default zero: no source gives one).
    pub friction: f64,
}

/// What opens a parachute.
#[derive(Clone, Debug, PartialEq)]
pub enum Trigger {
    /// At apogee.
    Apogee,
    /// When the centre of mass comes down through this height above the launch site, m.
    HeightOnDescent(f64),
    /// At this time after the flight's start, s.
    Time(f64),
    /// At this delay after another parachute opens, s.
    AfterParachute {
        /// The other parachute's index.
        index: usize,
        /// Delay, s.
        delay_s: f64,
    },
    /// When the named user event fires.
    UserEvent(String),
    /// When every condition given holds, in free flight or under a canopy: the centre of mass's
    /// vertical speed below a value, its height above the launch site above another, the static
    /// pressure there above or below others (RocketPy's trigger functions of the state and the
    /// pressure, as the Camoes example's `vz < 5 and z > 300`, or a barometric `p > 92 kPa`).
    /// It fires when the last of them comes to hold, on the way up as well as down.
    Conditions {
        /// The vertical speed must be below this, m/s (positive up).
        vertical_speed_below_m_s: Option<f64>,
        /// The height above the launch site must be above this, m.
        height_above_m: Option<f64>,
        /// The static pressure at the centre of mass, in the flight's atmosphere, must be
        /// above this, Pa (a barometric altimeter's "below a height").
        pressure_above_pa: Option<f64>,
        /// It must be below this, Pa.
        pressure_below_pa: Option<f64>,
    },
    /// At a delay after the first event of this name (`EventKind::name`: "burnout",
    /// "apogee", "rail_exit", …).
    AfterEvent {
        /// The event's name.
        event: String,
        /// Delay, s.
        delay_s: f64,
    },
}

/// A parachute: its drag area, its trigger and its lag (spec: Recovery; descent model in
/// `docs/decisions/0010-descent-model.md`).
#[derive(Clone, Debug, PartialEq)]
pub struct Parachute {
    /// Name.
    pub name: String,
    /// Drag coefficient times reference area, m².
    pub cd_s_m2: f64,
    /// Trigger.
    pub trigger: Trigger,
    /// Time from trigger to open, s.
    pub lag_s: f64,
    /// The air the open canopy carries along, as a volume V_a: its added mass is ρ V_a, in the
    /// descent's inertia but not its weight (ADR 0010, 2026-12-22 amendment). 0 for none.
    pub added_air_m3: f64,
}

/// A user event: fires each time `f` of the sample rises through zero, on the rail, in free
/// flight and under parachute.
#[derive(Clone)]
pub struct UserEvent {
    /// Name.
    pub name: String,
    /// The event function.
    pub f: Arc<dyn Fn(&Sample) -> f64 + Send + Sync>,
}

impl core::fmt::Debug for UserEvent {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("UserEvent").field("name", &self.name).finish()
    }
}

/// A start in free flight at a given state, for tests and analyses (instead of the pad).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FreeStart {
    /// Start time, s.
    pub t_s: f64,
    /// Nose-tip position in L, m.
    pub r_o: Vec3<Launch>,
    /// Nose-tip velocity in L, m/s.
    pub v_o: Vec3<Launch>,
    /// Attitude.
    pub attitude: Attitude,
    /// Body rates, rad/s.
    pub omega: Vec3<Body>,
}

/// The body point a free start's position and velocity are given at.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StartPoint {
    /// The centre of mass at the start time, propellant included: the point a flight's rows
    /// give, so that a row starts a flight where it was.
    CentreOfMass,
    /// The centre of dry mass (the airframe and the motors' cases): RocketPy's state.
    CentreOfDryMass,
    /// The nose tip, the point the state integrates.
    NoseTip,
}

/// The shortest row interval, s: the rows' clock advances by additions of it, which a much
/// smaller interval would not move (1 + 1e-20 = 1), and a microsecond is finer than any sensor.
pub const MIN_ROW_INTERVAL_S: f64 = 1e-6;

/// Integration settings (spec: Integration settings).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FlightSettings {
    /// The integrator.
    pub method: Method,
    /// The time cap, s.
    pub time_cap_s: f64,
    /// The step limit.
    pub max_steps: u64,
    /// Interval between recorder rows, s (None: no rows).
    pub rows_every_s: Option<f64>,
    /// Keep the whole base's drag under power (OpenRocket's practice) instead of power-on drag.
    pub full_base_drag_under_power: bool,
    /// With Dormand–Prince, integrate the point-mass descent under canopies by the L-stable
    /// Rosenbrock method RODASP at the same tolerance (default), where the explicit method's
    /// steps are held at its stability limit (decision 0018); `false` keeps Dormand–Prince.
    pub stiff_descent: bool,
    /// Where the flight ends: on the ground (default) or at apogee.
    pub stop_at: StopAt,
}

/// Where a flight ends.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum StopAt {
    /// Back on the ground (or at the time cap).
    #[default]
    Ground,
    /// At apogee, its event and the rows up to it recorded: for a study of the climb, and as
    /// RocketPy's `terminate_on_apogee`.
    Apogee,
}

impl Default for FlightSettings {
    fn default() -> Self {
        Self {
            method: Method::DormandPrince54 { rtol: 1e-8, atol: 1e-8 },
            time_cap_s: 3600.0,
            max_steps: 1_000_000,
            rows_every_s: None,
            full_base_drag_under_power: false,
            stiff_descent: true,
            stop_at: StopAt::Ground,
        }
    }
}

/// Why a flight failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SimError {
    /// The description does not make a flight.
    #[error("{field}: {reason}")]
    Input {
        /// The field at fault.
        field: String,
        /// Why.
        reason: String,
    },
    /// The vehicle's description.
    #[error(transparent)]
    Vehicle(#[from] VehicleError),
    /// The flow is outside the aerodynamic models.
    #[error("flow at Mach {mach:.2} is outside the aerodynamic models (t = {t_s:.3} s)")]
    Aero {
        /// Mach number.
        mach: f64,
        /// When.
        t_s: f64,
    },
    /// The air is outside the atmosphere model.
    #[error("atmosphere at t = {t_s:.3} s: {source}")]
    Atmosphere {
        /// When.
        t_s: f64,
        /// What.
        source: AtmosphereError,
    },
    /// The state became non-finite.
    #[error("state became non-finite at t = {t_s:.3} s in {stage}")]
    NonFinite {
        /// When.
        t_s: f64,
        /// Where.
        stage: &'static str,
    },
    /// The adaptive step collapsed.
    #[error("the step size collapsed at t = {t_s:.6} s")]
    StepTooSmall {
        /// When.
        t_s: f64,
    },
    /// The recorder stopped the flight.
    #[error("at t = {t_s:.3} s: {stop}")]
    Recorder {
        /// When.
        t_s: f64,
        /// Why.
        stop: RecorderStop,
    },
}

/// How a flight went.
#[derive(Clone, Debug)]
pub struct Outcome {
    /// How it ended.
    pub termination: Termination,
    /// The last sample.
    pub last: Sample,
    /// Accepted steps.
    pub steps: u64,
    /// Derivative evaluations: every evaluation of the equations of motion the flight made
    /// except its rows'. The integrators' (`Stepper::evaluations`: every stage of every trial
    /// step and the starting-step estimates; RODASP's Jacobian counted as two), the derivative
    /// at each interval's start, the pad's liftoff margins, and the samples of events, of step
    /// ends cut by an event and of user event functions, where no cached derivative served.
    pub evaluations: u64,
}

/// A flight to simulate: vehicle, environment, rail, recovery and settings. `Send + Sync`: one
/// simulation can be flown from many threads, and gives the same bits every time.
#[derive(Clone, Debug)]
pub struct Simulation {
    /// The vehicle.
    pub vehicle: Vehicle,
    /// The environment.
    pub env: Environment,
    /// The rail.
    pub rail: Rail,
    /// Parachutes.
    pub parachutes: Vec<Parachute>,
    /// User events.
    pub user_events: Vec<UserEvent>,
    /// Settings.
    pub settings: FlightSettings,
    /// A free-flight start instead of the pad.
    pub free_start: Option<FreeStart>,
    /// Air brakes (`crate::brakes`), in the order their drag is combined.
    pub air_brakes: Vec<crate::brakes::AirBrakes>,
}

#[cfg(test)]
thread_local! {
    /// Every evaluation of the equations of motion on this thread (`Ctx::eval_into`), for the
    /// test that holds `Outcome::evaluations` to the calls made.
    pub(crate) static DERIVATIVE_CALLS: core::cell::Cell<u64> = const { core::cell::Cell::new(0) };
}

/// The event location tolerance in time, s: with vertical speeds and accelerations of at most
/// a few hundred m/s and m/s², this places heights to well under a micrometre.
const EVENT_TOL_S: f64 = 1e-10;

impl Simulation {
    /// A simulation from the pad with default settings, no parachutes and no user events.
    pub fn new(vehicle: Vehicle, env: Environment, rail: Rail) -> Self {
        Self {
            vehicle,
            env,
            rail,
            parachutes: Vec::new(),
            user_events: Vec::new(),
            settings: FlightSettings::default(),
            free_start: None,
            air_brakes: Vec::new(),
        }
    }

    /// Checks everything that can be checked before flying.
    pub fn validate(&self) -> Result<(), SimError> {
        self.vehicle.validate()?;
        let bad = |field: &str, reason: &str| Err(SimError::Input { field: field.into(), reason: reason.into() });
        let r = &self.rail;
        if !(r.length_m >= 0.0 && r.length_m.is_finite()) {
            return bad("rail.length_m", "must be finite and not negative");
        }
        if !(r.elevation_rad > 0.0 && r.elevation_rad <= core::f64::consts::FRAC_PI_2) {
            return bad("rail.elevation", "must be above the horizon and at most vertical");
        }
        if !r.heading_rad.is_finite() {
            return bad("rail.heading", "must be finite");
        }
        if !(r.friction >= 0.0 && r.friction.is_finite()) {
            return bad("rail.friction", "must be finite and not negative");
        }
        let s = &self.settings;
        if !(s.time_cap_s > 0.0 && s.time_cap_s.is_finite()) {
            return bad("settings.time_cap_s", "must be positive and finite");
        }
        if s.max_steps == 0 {
            return bad("settings.max_steps", "must be at least 1");
        }
        if let Some(dt) = s.rows_every_s {
            if !(dt >= MIN_ROW_INTERVAL_S && dt.is_finite()) {
                return bad("settings.rows_every_s", "must be finite and at least 1e-6 s");
            }
        }
        match s.method {
            Method::Rk4 { step_s } if !(step_s > 0.0 && step_s.is_finite()) => {
                return bad("settings.method.step_s", "must be positive and finite")
            }
            Method::DormandPrince54 { rtol, atol }
                if !(rtol > 0.0 && atol > 0.0 && rtol.is_finite() && atol.is_finite()) =>
            {
                return bad("settings.method", "tolerances must be positive and finite")
            }
            _ => {}
        }
        for (i, p) in self.parachutes.iter().enumerate() {
            if !(p.cd_s_m2 > 0.0 && p.cd_s_m2.is_finite()) {
                return bad(&format!("parachutes[{i}].cd_s_m2"), "must be positive and finite");
            }
            if !(p.added_air_m3 >= 0.0 && p.added_air_m3.is_finite()) {
                return bad(&format!("parachutes[{i}].added_air_m3"), "must be finite and not negative");
            }
            if !(p.lag_s >= 0.0 && p.lag_s.is_finite()) {
                return bad(&format!("parachutes[{i}].lag_s"), "must be finite and not negative");
            }
            match &p.trigger {
                Trigger::HeightOnDescent(h) if !h.is_finite() => {
                    return bad(&format!("parachutes[{i}].trigger"), "height must be finite")
                }
                Trigger::Time(t) if !(t.is_finite() && *t >= 0.0) => {
                    return bad(&format!("parachutes[{i}].trigger"), "time must be finite and not negative")
                }
                Trigger::AfterParachute { index, delay_s }
                    if *index >= self.parachutes.len() || *index == i || !(*delay_s >= 0.0) =>
                {
                    return bad(
                        &format!("parachutes[{i}].trigger"),
                        "must name another parachute, with a delay not negative",
                    )
                }
                Trigger::Conditions {
                    vertical_speed_below_m_s: v,
                    height_above_m: h,
                    pressure_above_pa: pa,
                    pressure_below_pa: pb,
                } => {
                    let all = [v, h, pa, pb];
                    if all.iter().all(|c| c.is_none()) {
                        return bad(&format!("parachutes[{i}].trigger"), "needs at least one condition");
                    }
                    if all.iter().any(|c| c.is_some_and(|c| !c.is_finite())) {
                        return bad(&format!("parachutes[{i}].trigger"), "conditions must be finite");
                    }
                    if [pa, pb].iter().any(|p| p.is_some_and(|p| p <= 0.0)) {
                        return bad(&format!("parachutes[{i}].trigger"), "a pressure must be above zero");
                    }
                }
                Trigger::UserEvent(n) if !self.user_events.iter().any(|u| &u.name == n) => {
                    return bad(&format!("parachutes[{i}].trigger"), "names no user event")
                }
                Trigger::AfterEvent { event, delay_s } => {
                    const NAMES: [&str; 6] = ["liftoff", "rail_exit", "burnout", "apogee", "parachute_open", "user"];
                    if !NAMES.contains(&event.as_str()) {
                        return bad(
                            &format!("parachutes[{i}].trigger.event"),
                            "must be one of liftoff, rail_exit, burnout, apogee, parachute_open, user",
                        );
                    }
                    if !(delay_s.is_finite() && *delay_s >= 0.0) {
                        return bad(&format!("parachutes[{i}].trigger.delay_s"), "must be finite and not negative");
                    }
                }
                _ => {}
            }
        }
        if let Some(fs) = &self.free_start {
            if !(fs.t_s >= 0.0 && fs.t_s < s.time_cap_s) {
                return bad("free_start.t_s", "must be at or after the flight's start (t = 0) and before the time cap");
            }
            if !(fs.r_o.is_finite() && fs.v_o.is_finite() && fs.omega.is_finite()) {
                return bad("free_start", "state must be finite");
            }
            let cm = fs.r_o + fs.attitude.apply(&self.vehicle.mass_props(fs.t_s, &self.burning_at(fs.t_s)).r);
            let h = self.env.earth.height_m(&cm);
            if !h.is_finite() {
                return bad("free_start.r_o", "puts the centre of mass at no finite height");
            }
            if h < self.env.earth.site().h_m {
                return bad("free_start.r_o", "puts the centre of mass below the pad's height");
            }
        }
        Ok(())
    }

    /// The free start whose `point` is at `r` with velocity `v` (launch frame) at `t_s`, the
    /// body at `attitude` turning at `omega`. The nose tip is the point less its body vector d
    /// from the nose: r_O = r − R d and, the body being rigid at that instant, v_O = v − R (ω × d)
    /// (the velocity the flight's samples give the centre of mass, so a row's point maps back).
    pub fn free_start_at(
        &self,
        point: StartPoint,
        t_s: f64,
        r: Vec3<Launch>,
        v: Vec3<Launch>,
        attitude: Attitude,
        omega: Vec3<Body>,
    ) -> FreeStart {
        let d = match point {
            StartPoint::CentreOfMass => self.vehicle.mass_props(t_s, &self.burning_at(t_s)).r,
            StartPoint::CentreOfDryMass => {
                let (m, first, _) = self.vehicle.dry_moments();
                first / m
            }
            StartPoint::NoseTip => Vec3::zeros(),
        };
        FreeStart { t_s, r_o: r - attitude.apply(&d), v_o: v - attitude.apply(&omega.cross(&d)), attitude, omega }
    }

    fn burning_at(&self, t: f64) -> Vec<bool> {
        self.vehicle.motors.iter().map(|m| t >= m.ignition_s && t < m.burnout_s()).collect()
    }

    /// The rail's direction in L.
    pub fn rail_axis(&self) -> Vec3<Launch> {
        Attitude::from_rail(self.rail.elevation_rad, self.rail.heading_rad).apply(&Vec3::new(0.0, 0.0, 1.0))
    }

    /// The state on the pad: at rest, on the rail's attitude, the aft end at the rail's foot
    /// (the launch frame's origin).
    pub fn pad_state(&self) -> State {
        let att = Attitude::from_rail(self.rail.elevation_rad, self.rail.heading_rad);
        let r_o = att.apply(&Vec3::new(0.0, 0.0, self.vehicle.aft_station_m()));
        let q = att.wxyz();
        [r_o.x(), r_o.y(), r_o.z(), 0.0, 0.0, 0.0, q[0], q[1], q[2], q[3], 0.0, 0.0, 0.0]
    }

    /// The rail travel at which the last guide passes the top of the rail:
    /// L − (s_aft − s_guide) (spec: Rail geometry).
    pub fn rail_exit_travel_m(&self) -> f64 {
        self.rail.length_m - (self.vehicle.aft_station_m() - self.vehicle.last_guide_station_m())
    }

    /// One evaluation of the free-flight equations of motion at (t, y), on the stop-time
    /// interval that contains t: for benchmarks and for checks from outside the crate.
    pub fn free_flight_derivative(&self, t: f64, y: &State) -> Result<State, SimError> {
        let mut r = runner::Runner::new(self);
        r.ctx.phase = Phase::Free;
        r.set_interval(t);
        Ok(r.ctx.eval(t, y)?.dy)
    }

    /// Flies the flight from its start to its end, reporting to `rec`.
    pub fn run(&self, rec: &mut dyn Recorder) -> Result<Outcome, SimError> {
        self.validate()?;
        runner::Runner::new(self).run(rec)
    }
}
