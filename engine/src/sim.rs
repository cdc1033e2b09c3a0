//! The flight: the equations of motion in each phase, the events and the termination rules,
//! driven step by step through the integrator (spec: State, Equations of motion, Aerodynamics in
//! flight, Phases, Events and termination, Integration settings).
//!
//! The state y has 13 components: the nose tip's position r_O (L, m), its velocity v_O (L, m/s),
//! the attitude quaternion q = (w, x, y, z) turning body axes into L, and the body rates ω
//! relative to L (body axes, rad/s).

use std::sync::Arc;

use crate::atmosphere::{Atmosphere, AtmosphereError, Wind};
use crate::earth::Earth;
use crate::frames::{Attitude, Body, Launch, Mat3, Vec3};
use crate::ode::{self, Method, StepError, Stepper, System};
use crate::recorder::{Event, EventKind, Phase, Recorder, RecorderStop, Sample, Termination};
use crate::vehicle::{motor_time, Vehicle, VehicleError};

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
}

impl Default for FlightSettings {
    fn default() -> Self {
        Self {
            method: Method::DormandPrince54 { rtol: 1e-8, atol: 1e-8 },
            time_cap_s: 3600.0,
            max_steps: 1_000_000,
            rows_every_s: None,
            full_base_drag_under_power: false,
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
    /// Derivative evaluations.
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
            if !(dt > 0.0 && dt.is_finite()) {
                return bad("settings.rows_every_s", "must be positive and finite");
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
            if self.env.earth.height_m(&cm) < self.env.earth.site().h_m {
                return bad("free_start.r_o", "the centre of mass starts underground");
            }
        }
        Ok(())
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
        let mut r = Runner::new(self);
        r.ctx.phase = Phase::Free;
        r.set_interval(t);
        Ok(r.ctx.eval(t, y)?.dy)
    }

    /// Flies the flight from its start to its end, reporting to `rec`.
    pub fn run(&self, rec: &mut dyn Recorder) -> Result<Outcome, SimError> {
        self.validate()?;
        Runner::new(self).run(rec)
    }
}

/// Sum of open parachute drag areas, and whether any is open.
#[derive(Clone, Copy, Debug, Default)]
struct Chutes {
    cd_s_m2: f64,
}

/// What the derivative depends on besides (t, y): the phase and the current interval.
struct Ctx<'a> {
    sim: &'a Simulation,
    phase: Phase,
    interval: (f64, f64),
    burning: Vec<bool>,
    any_burning: bool,
    chutes: Chutes,
    /// Rail axis in L (pad and rail phases).
    axis: Vec3<Launch>,
    /// Nose-tip position at the start (for rail travel).
    r_o0: Vec3<Launch>,
    /// The mass properties over an interval where no motor burns (they are constant there),
    /// with the inverse of the inertia about the centre of mass.
    fixed_mass: Option<crate::vehicle::MassProps>,
    fixed_ic_inv: Option<nalgebra::Matrix3<f64>>,
    /// The dry parts' moments, which every mass property sums the propellant onto.
    dry: crate::vehicle::DryMoments,
    /// Under a canopy with no motor burning: the centre of mass's offset from the nose tip in
    /// L, R(q) r, constant because the attitude and the mass are (set where an interval
    /// starts, with the state at hand).
    descent_offset: Option<Vec3<Launch>>,
    /// Each motor's nozzle gyration tensor S_k = (r_e²/4) diag(1, 1, 2) + |n|² 1 − n nᵀ about
    /// the nose tip (spec: T21), constant through the flight.
    nozzle_gyration: Vec<Mat3<Body>>,
    /// The last derivative's (t, y) and sample: the integrator's last stage is at the step's
    /// end, so the step-end sample and event probes there reuse it. Boxed and written in
    /// place: moving a sample at every evaluation cost 6% of a flight.
    last: Option<Box<LastEval>>,
}

/// The point and the sample of the last derivative evaluation (t is NaN when they no longer
/// hold: NaN matches no time, and the box is kept for the next evaluation).
struct LastEval {
    t: f64,
    y: State,
    s: Sample,
}

/// Everything the derivative computes, kept for the sample.
struct Eval {
    dy: State,
    s: Sample,
    /// On the pad and the rail: the net force along the rail, T20·z_B − μ|T20_⊥|, N.
    rail_force_n: f64,
}

/// The total angle of attack, between z_B and the airflow at the centre of mass, rad.
#[inline]
fn angle_of_attack(s: &Sample) -> f64 {
    if s.airspeed_m_s > 0.0 {
        (s.axial_airspeed_m_s / s.airspeed_m_s).clamp(-1.0, 1.0).acos()
    } else {
        0.0
    }
}

/// Each motor's nozzle gyration tensor S_k = (r_e²/4) diag(1, 1, 2) + |n|² 1 − n nᵀ about the
/// nose tip (spec: T21).
fn nozzle_gyration(veh: &Vehicle) -> Vec<Mat3<Body>> {
    veh.motors
        .iter()
        .map(|mm| {
            let re2 = mm.motor.nozzle_exit_radius_m.powi(2);
            Mat3::diag(0.25 * re2, 0.25 * re2, 0.5 * re2) + Mat3::steiner(1.0, &mm.nozzle())
        })
        .collect()
}

/// The state's attitude as the matrix turning body axes into L, from the quaternion of any
/// length (the same rotation as the normalized one's, spec: State).
#[inline]
fn attitude_matrix(y: &State) -> crate::frames::RotMatrix<Body, Launch> {
    crate::frames::RotMatrix::from_wxyz(y[6], y[7], y[8], y[9])
}

/// The state's attitude, normalized (spec: State): by one square root and one division.
#[inline]
fn quat_of(y: &State) -> Attitude {
    let k = 1.0 / (y[6] * y[6] + y[7] * y[7] + y[8] * y[8] + y[9] * y[9]).sqrt();
    Attitude::from_unit(nalgebra::UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(
        y[6] * k,
        y[7] * k,
        y[8] * k,
        y[9] * k,
    )))
}

impl<'a> Ctx<'a> {
    /// The derivative and the sample at (t, y).
    fn eval(&self, t: f64, y: &State) -> Result<Eval, SimError> {
        let mut dy = [0.0; N];
        let mut s = Sample::default();
        let rail_force_n = self.eval_into::<true>(t, y, &mut dy, &mut s)?;
        Ok(Eval { dy, s, rail_force_n })
    }

    /// The derivative at (t, y) into `dy_out` and, with `SAMPLE`, the sample into `s_out`;
    /// returns the net force along the rail on the pad and the rail (T20·z_B − μ|T20_⊥|, N),
    /// zero otherwise. The inner stages of a step need no sample: without it the compiler drops
    /// what only the sample uses.
    #[inline]
    fn eval_into<const SAMPLE: bool>(
        &self,
        t: f64,
        y: &State,
        dy_out: &mut State,
        s_out: &mut Sample,
    ) -> Result<f64, SimError> {
        let sim = self.sim;
        let veh = &sim.vehicle;
        let earth = &sim.env.earth;
        let r_o = Vec3::<Launch>::new(y[0], y[1], y[2]);
        let v_o = Vec3::<Launch>::new(y[3], y[4], y[5]);
        if let (false, Some(offset)) = (SAMPLE, self.descent_offset) {
            // A step's inner stages under a canopy need the point mass's acceleration alone:
            // the same arithmetic as below, without what only the sample or the body uses.
            let m = self.fixed_mass.map_or(f64::NAN, |p| p.m_kg);
            let local = earth.local(&(r_o + offset));
            let h_asl = local.h_m - earth.geoid_undulation_m();
            let (air, _) = sim
                .env
                .atmosphere
                .air_and_inverse_sound_speed(h_asl)
                .map_err(|source| SimError::Atmosphere { t_s: t, source })?;
            let wind = sim.env.wind.at(h_asl);
            let w_l = local.gravity * m - earth.rotation().cross(&v_o) * (2.0 * m);
            let v_rel = v_o - wind;
            let drag = v_rel * (-0.5 * air.density_kg_m3 * self.chutes.cd_s_m2 * v_rel.norm());
            let a = (w_l + drag) * (1.0 / m);
            let dy = [y[3], y[4], y[5], a.x(), a.y(), a.z(), 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
            if !dy.iter().all(|v| v.is_finite()) {
                return Err(SimError::NonFinite { t_s: t, stage: "derivative" });
            }
            *dy_out = dy;
            return Ok(0.0);
        }
        let rot = quat_of(y);
        // Body → L as a matrix, and L → body by its transpose.
        let rm = attitude_matrix(y);
        let free = self.phase == Phase::Free;
        let w = if free { Vec3::<Body>::new(y[10], y[11], y[12]) } else { Vec3::zeros() };

        // Each burning motor's (ṁ_k, m̈_k), from the mass properties' own differences.
        let mut rates = [(0.0, 0.0); 4];
        let ms = match &self.fixed_mass {
            Some(p) => crate::vehicle::MassState {
                p: *p,
                mdot: 0.0,
                r_dot: Vec3::zeros(),
                r_ddot: Vec3::zeros(),
                i_o_dot: Mat3::zeros(),
            },
            None => veh.mass_state_on(&self.dry, t, self.interval, &self.burning, self.any_burning, &mut rates),
        };
        let m = ms.p.m_kg;
        let r = ms.p.r;
        let p_cm = r_o + rm.apply(&r);
        let local = earth.local(&p_cm);
        let h = local.h_m;
        let h_asl = h - earth.geoid_undulation_m();
        let (air, inv_sound) = sim
            .env
            .atmosphere
            .air_and_inverse_sound_speed(h_asl)
            .map_err(|source| SimError::Atmosphere { t_s: t, source })?;
        let wind = sim.env.wind.at(h_asl);
        // Off free flight ω = 0 and the centre of mass moves with the nose tip.
        let v_cm = if free { v_o + rm.apply(&w.cross(&r)) } else { v_o };
        let v_air_b = rm.apply_inverse(&(v_cm - wind));
        let speed = v_air_b.norm();
        let mach = speed * inv_sound;
        let rho = air.density_kg_m3;
        let q_pa = 0.5 * rho * speed * speed;

        // Gravity and Coriolis at the centre of mass (spec: W).
        let g = local.gravity;
        let omega_e = earth.rotation();
        let w_l = g * m - omega_e.cross(&v_cm) * (2.0 * m);
        let w_b = rm.apply_inverse(&w_l);

        let mut dy = [0.0; N];
        let mut aero_b: Vec3<Body>;
        let mut thrust = 0.0;
        let mut a_o_l = Vec3::<Launch>::zeros();
        let mut omega_dot = Vec3::<Body>::zeros();
        let mut rail_force_n = 0.0;

        if self.phase == Phase::Descent {
            // Point-mass descent under the open canopies: −½ρ C_D S |v_rel| v_rel
            // (RocketPy 1.13.0, Flight.u_dot_parachute, without its added mass; ADR 0010).
            let v_rel = v_cm - wind;
            let drag = v_rel * (-0.5 * rho * self.chutes.cd_s_m2 * v_rel.norm());
            let a = (w_l + drag) * (1.0 / m);
            aero_b = rm.apply_inverse(&drag);
            a_o_l = a;
            dy[0] = y[3];
            dy[1] = y[4];
            dy[2] = y[5];
            dy[3] = a.x();
            dy[4] = a.y();
            dy[5] = a.z();
        } else {
            let aero = &veh.aero;
            let area = aero.reference_area_m2;
            if mach > aero.max_mach && !aero.surfaces.is_empty() {
                return Err(SimError::Aero { mach, t_s: t });
            }
            // Axial force from the whole rocket's drag: −q A C_A cos α z_B, written
            // −½ρ A C_A V u_z so that it opposes the axial flow from either end and vanishes
            // broadside (ADR 0002).
            let powered = self.any_burning && !sim.settings.full_base_drag_under_power;
            let cd = if powered { aero.drag.power_on.at(mach) } else { aero.drag.power_off.at(mach) };
            aero_b = Vec3::new(0.0, 0.0, -0.5 * rho * area * cd * speed * v_air_b.z());
            let mut moment_b = Vec3::<Body>::zeros();
            // Normal force component by component, each in its own local flow
            // v_O − wind + ω × p_i, as C_Nα sin α along the crossflow (spec; Niskanen 2013
            // eq. 3.16–3.17): −½ρ A C_Nα |v_i| v_⊥.
            if !aero.surfaces.is_empty() {
                let v_o_air = rm.apply_inverse(&(v_o - wind));
                for surf in &aero.surfaces {
                    let p = Vec3::<Body>::new(0.0, 0.0, -surf.station_m);
                    let v_i = v_o_air + w.cross(&p);
                    let k = -0.5 * rho * area * surf.cn_alpha.at(mach) * v_i.norm();
                    let f = Vec3::<Body>::new(k * v_i.x(), k * v_i.y(), 0.0);
                    aero_b += f;
                    moment_b += p.cross(&f);
                }
            }
            // Roll forcing and damping (spec: Roll): ½ρ V A d C_l0 u_z + ρ V A d² C_lp p / 4.
            if let Some(roll) = &aero.roll {
                let d = aero.reference_length_m;
                let mz = 0.5 * rho * speed * area * d * roll.c_l0 * v_air_b.z()
                    + 0.25 * rho * speed * area * d * d * roll.c_lp * w.z();
                moment_b += Vec3::new(0.0, 0.0, mz);
            }

            // Thrust and the mass terms (spec: T03, T04, T20, T21).
            let mut sum_mdot_nr = Vec3::<Body>::zeros();
            let mut sum_mddot_nr = Vec3::<Body>::zeros();
            let mut sum_mdot_s = Mat3::<Body>::zeros();
            let mut m_t = Vec3::<Body>::zeros();
            // With no motor burning every one of these terms is zero (the mass properties are
            // fixed): the loop and the sums below are skipped.
            let motors: &[crate::vehicle::MotorMount] = if self.any_burning { &veh.motors } else { &[] };
            for (k, mm) in motors.iter().enumerate() {
                if !self.burning[k] {
                    continue;
                }
                let tk = mm.motor.thrust_while_burning_n(motor_time(mm, t, true), air.pressure_pa);
                thrust += tk;
                let n = mm.nozzle();
                m_t += n.cross(&Vec3::new(0.0, 0.0, tk));
                if ms.mdot != 0.0 {
                    let (mdot_k, mddot_k) = match rates.get(k) {
                        Some(r) => *r,
                        None => veh.motor_rates(k, t, self.interval, true),
                    };
                    let nr = n - r;
                    sum_mdot_nr += nr * mdot_k;
                    sum_mddot_nr += nr * mddot_k;
                    sum_mdot_s = sum_mdot_s + self.nozzle_gyration[k] * mdot_k;
                }
            }
            let burning = self.any_burning;
            let thrust_b = Vec3::<Body>::new(0.0, 0.0, thrust);
            let t03 = sum_mdot_nr * 2.0 - ms.r_dot * (2.0 * m);
            let t04 = thrust_b - ms.r_ddot * m - ms.r_dot * (2.0 * ms.mdot) + sum_mddot_nr;

            match self.phase {
                Phase::Free => {
                    let mr = r * m;
                    let i_o = ms.p.i_o;
                    let (t20, t21) = if burning {
                        (
                            -w.cross(&w.cross(&mr)) + w.cross(&t03) + t04 + w_b + aero_b,
                            -w.cross(&i_o.apply(&w))
                                + (sum_mdot_s - ms.i_o_dot).apply(&w)
                                + r.cross(&w_b)
                                + moment_b
                                + m_t,
                        )
                    } else {
                        // T03, T04, the mass-flow terms and the thrust moment are zero.
                        (-w.cross(&w.cross(&mr)) + w_b + aero_b, -w.cross(&i_o.apply(&w)) + r.cross(&w_b) + moment_b)
                    };
                    let rhs = t21 - r.cross(&t20);
                    let wd = match &self.fixed_ic_inv {
                        Some(inv) => inv * rhs.v,
                        None => {
                            let i_c = i_o - Mat3::steiner(m, &r);
                            i_c.m
                                .try_inverse()
                                .map(|inv| inv * rhs.v)
                                .ok_or(SimError::NonFinite { t_s: t, stage: "inertia" })?
                        }
                    };
                    omega_dot = Vec3::from_raw(wd);
                    let a_o_b = t20 * (1.0 / m) - omega_dot.cross(&r);
                    a_o_l = rm.apply(&a_o_b);
                    // q̇ = ½ q ⊗ (0, ω), with the normalized q.
                    let q = rot.q.quaternion();
                    let wq = nalgebra::Quaternion::new(0.0, w.x(), w.y(), w.z());
                    let qd = q * wq * 0.5;
                    dy[6] = qd.w;
                    dy[7] = qd.i;
                    dy[8] = qd.j;
                    dy[9] = qd.k;
                    dy[10] = omega_dot.x();
                    dy[11] = omega_dot.y();
                    dy[12] = omega_dot.z();
                }
                Phase::Rail | Phase::Pad => {
                    // With ω = 0, T20 = T04 + W + A; the rail takes the part across the axis
                    // and Coulomb friction μ|T20_⊥| opposes the motion (spec: Phases).
                    let t20 = t04 + w_b + aero_b;
                    let along = t20.z();
                    let across = (t20.x() * t20.x() + t20.y() * t20.y()).sqrt();
                    rail_force_n = along - sim.rail.friction * across;
                    let a = rail_force_n / m;
                    if self.phase == Phase::Rail {
                        a_o_l = self.axis * a;
                    }
                }
                Phase::Descent => unreachable!(),
            }
            if self.phase != Phase::Pad {
                dy[0] = y[3];
                dy[1] = y[4];
                dy[2] = y[5];
                dy[3] = a_o_l.x();
                dy[4] = a_o_l.y();
                dy[5] = a_o_l.z();
            }
        }

        if !dy.iter().all(|v| v.is_finite()) {
            return Err(SimError::NonFinite { t_s: t, stage: "derivative" });
        }
        *dy_out = dy;
        if !SAMPLE {
            return Ok(rail_force_n);
        }
        let up = local.up;
        *s_out = Sample {
            t_s: t,
            phase: self.phase,
            r_o,
            v_o,
            q_wxyz: rot.wxyz(),
            omega: w,
            r_cm: p_cm,
            v_cm,
            a_o: a_o_l,
            omega_dot,
            h_cm_m: h,
            h_cm_rate_m_s: up.dot(&v_cm),
            lat_lon_deg: (f64::NAN, f64::NAN),
            airspeed_m_s: speed,
            mach,
            q_pa,
            // Filled in by `Runner::bare_sample` for the samples that are kept: the arccosine
            // cost 5% of a flight when taken at every evaluation.
            alpha_rad: f64::NAN,
            axial_airspeed_m_s: v_air_b.z(),
            thrust_n: thrust,
            mass_kg: m,
            cg_station_m: -r.z(),
            aero_force: aero_b,
            weight: w_b,
            rail_travel_m: (r_o - self.r_o0).dot(&self.axis),
        };
        Ok(rail_force_n)
    }

    /// Forgets the last derivative's point, when the equations change under it (a new interval,
    /// a canopy opening).
    fn forget_last(&mut self) {
        if let Some(l) = &mut self.last {
            l.t = f64::NAN;
        }
    }

    /// The last derivative's sample, when it was taken at (t, y).
    #[inline]
    fn cached(&self, t: f64, y: &State) -> Option<&Sample> {
        match &self.last {
            Some(l) if l.t == t && l.y == *y => Some(&l.s),
            _ => None,
        }
    }

    /// The pad's force margin along the rail: T20·z_B − μ|T20_⊥| with ω = 0 (spec: Pad).
    fn pad_margin(&self, t: f64, y: &State) -> Result<f64, SimError> {
        Ok(self.eval(t, y)?.rail_force_n)
    }
}

impl System<N> for Ctx<'_> {
    type Error = SimError;
    fn deriv(&mut self, t: f64, y: &State, dy: &mut State) -> Result<(), SimError> {
        let mut unused = Sample::default();
        self.eval_into::<false>(t, y, dy, &mut unused).map(|_| ())
    }
    /// At a step's end the sample is kept: the step's end sample and the event probes there
    /// reuse it.
    fn deriv_at_end(&mut self, t: f64, y: &State, dy: &mut State) -> Result<(), SimError> {
        let mut last = match self.last.take() {
            Some(b) => b,
            None => Box::new(LastEval { t: f64::NAN, y: [f64::NAN; N], s: Sample::default() }),
        };
        last.t = f64::NAN;
        let r = self.eval_into::<true>(t, y, dy, &mut last.s);
        if r.is_ok() {
            last.t = t;
            last.y = *y;
        }
        self.last = Some(last);
        r.map(|_| ())
    }
}

/// Per-parachute progress.
#[derive(Clone, Copy, Debug, PartialEq)]
enum ChuteState {
    Armed,
    Triggered { open_at_s: f64 },
    Open,
}

/// A point (t, y) and the centre of mass's height and rate there.
type LightMemo = (f64, State, (f64, f64));

/// One event function's kind, for the search in a step.
#[derive(Clone, Debug, PartialEq)]
enum Probe {
    Liftoff,
    RailExit,
    Stall,
    Apogee,
    Ground,
    ChuteHeight(usize),
    User(usize),
}

impl Probe {
    /// Whether the probe is a function of the centre of mass's height and its rate alone.
    fn is_light(&self) -> bool {
        matches!(self, Probe::Apogee | Probe::Ground | Probe::ChuteHeight(_))
    }
}

struct Runner<'a> {
    ctx: Ctx<'a>,
    stops: Vec<f64>,
    chutes: Vec<ChuteState>,
    apogee_done: bool,
    lifted_off: bool,
    next_row_s: f64,
    steps: u64,
    /// The buffer of `probes_into`.
    probe_buf: Vec<Probe>,
    /// The last two (t, y) whose centre-of-mass height and rate the event probes asked for,
    /// and which of the two was asked last: a step's probes ask at its start and its end, and
    /// its end is the next step's start.
    light_memo: [core::cell::Cell<Option<LightMemo>>; 2],
    light_recent: core::cell::Cell<usize>,
}

impl<'a> Runner<'a> {
    fn new(sim: &'a Simulation) -> Self {
        let mut stops: Vec<f64> = Vec::new();
        for mm in &sim.vehicle.motors {
            for &k in mm.motor.curve.knots_s() {
                stops.push(mm.ignition_s + k);
            }
            stops.push(mm.ignition_s);
            stops.push(mm.burnout_s());
        }
        for p in &sim.parachutes {
            if let Trigger::Time(t) = p.trigger {
                stops.push(t + p.lag_s);
            }
        }
        stops.push(sim.settings.time_cap_s);
        stops.retain(|t| *t > 0.0 && *t <= sim.settings.time_cap_s);
        stops.sort_by(|a, b| a.partial_cmp(b).unwrap());
        stops.dedup();
        let n = sim.vehicle.motors.len();
        let ctx = Ctx {
            sim,
            phase: Phase::Pad,
            interval: (0.0, 0.0),
            burning: vec![false; n],
            any_burning: false,
            chutes: Chutes::default(),
            axis: sim.rail_axis(),
            r_o0: Vec3::zeros(),
            fixed_mass: None,
            fixed_ic_inv: None,
            dry: sim.vehicle.dry_moments(),
            descent_offset: None,
            nozzle_gyration: nozzle_gyration(&sim.vehicle),
            last: None,
        };
        Self {
            ctx,
            stops,
            chutes: vec![ChuteState::Armed; sim.parachutes.len()],
            apogee_done: false,
            lifted_off: false,
            next_row_s: 0.0,
            steps: 0,
            probe_buf: Vec::new(),
            light_memo: [core::cell::Cell::new(None), core::cell::Cell::new(None)],
            light_recent: core::cell::Cell::new(0),
        }
    }

    /// The interval [ta, tb] of stop times around t (t in [ta, tb)), and the next stop.
    fn set_interval(&mut self, t: f64) {
        let i = self.stops.partition_point(|&s| s <= t);
        let ta = if i == 0 { 0.0 } else { self.stops[i - 1] };
        let mut tb = self.stops.get(i).copied().unwrap_or(self.ctx.sim.settings.time_cap_s);
        for c in &self.chutes {
            if let ChuteState::Triggered { open_at_s } = c {
                if *open_at_s > t && *open_at_s < tb {
                    tb = *open_at_s;
                }
            }
        }
        let ta = ta.min(t);
        self.ctx.interval = (ta, tb);
        let veh = &self.ctx.sim.vehicle;
        for (k, mm) in veh.motors.iter().enumerate() {
            self.ctx.burning[k] = mm.ignition_s <= ta && tb <= mm.burnout_s();
        }
        self.ctx.any_burning = self.ctx.burning.iter().any(|b| *b);
        self.ctx.fixed_mass =
            if self.ctx.any_burning { None } else { Some(veh.mass_props_on(&self.ctx.dry, ta, &self.ctx.burning)) };
        self.ctx.fixed_ic_inv = self.ctx.fixed_mass.and_then(|p| (p.i_o - Mat3::steiner(p.m_kg, &p.r)).m.try_inverse());
        self.ctx.forget_last();
        self.ctx.descent_offset = None;
    }

    /// The sample at (t, y), with its latitude and longitude.
    fn sample(&self, t: f64, y: &State) -> Result<Sample, SimError> {
        let mut s = self.bare_sample(t, y)?;
        let g = self.ctx.sim.env.earth.geodetic(&s.r_cm);
        s.lat_lon_deg = (g.lat_rad.to_degrees(), g.lon_rad.to_degrees());
        Ok(s)
    }

    /// The sample at (t, y) without latitude and longitude (NaN), reusing the last derivative's
    /// when it was taken at the same point.
    fn bare_sample(&self, t: f64, y: &State) -> Result<Sample, SimError> {
        let mut s = match self.ctx.cached(t, y) {
            Some(s) => *s,
            None => self.ctx.eval(t, y)?.s,
        };
        s.alpha_rad = angle_of_attack(&s);
        Ok(s)
    }

    /// The sample at a step's end (t, y), as `bare_sample` gives it, left in the derivative's
    /// cache and lent from there (a step's end is nearly always the integrator's last stage).
    fn step_sample(&mut self, t: f64, y: &State) -> Result<&Sample, SimError> {
        if self.ctx.cached(t, y).is_none() {
            let mut dy = [0.0; N];
            self.ctx.deriv_at_end(t, y, &mut dy)?;
        }
        let last = self.ctx.last.as_mut().expect("the derivative at (t, y) is cached");
        last.s.alpha_rad = angle_of_attack(&last.s);
        Ok(&last.s)
    }

    fn emit(&mut self, rec: &mut dyn Recorder, kind: EventKind, t: f64, y: &State) -> Result<(), SimError> {
        let sample = self.sample(t, y)?;
        // Parachutes that wait on this event start their delay now.
        let chutes = &self.ctx.sim.parachutes;
        for (i, c) in chutes.iter().enumerate() {
            if let Trigger::AfterEvent { event, delay_s } = &c.trigger {
                if event == kind.name() && self.chutes[i] == ChuteState::Armed {
                    self.chutes[i] = ChuteState::Triggered { open_at_s: t + delay_s + c.lag_s };
                }
            }
        }
        rec.event(&Event { kind, sample }).map_err(|stop| SimError::Recorder { t_s: t, stop })
    }

    /// Value of an event function at (t, y).
    fn probe(&self, p: &Probe, t: f64, y: &State) -> Result<f64, SimError> {
        let sim = self.ctx.sim;
        Ok(match p {
            Probe::Liftoff => self.ctx.pad_margin(t, y)?,
            Probe::RailExit => {
                let r_o = Vec3::<Launch>::new(y[0], y[1], y[2]);
                (r_o - self.ctx.r_o0).dot(&self.ctx.axis) - sim.rail_exit_travel_m()
            }
            // Speed along the rail, falling through zero: negated so every probe fires rising.
            Probe::Stall => -Vec3::<Launch>::new(y[3], y[4], y[5]).dot(&self.ctx.axis),
            Probe::Apogee | Probe::Ground | Probe::ChuteHeight(_) => self.light_probe(p, self.light(t, y)),
            Probe::User(i) => {
                let s = self.bare_sample(t, y)?;
                (sim.user_events[*i].f)(&s)
            }
        })
    }

    /// The value of a probe that watches the centre of mass's height (`Probe::is_light`) from
    /// that height and its rate.
    fn light_probe(&self, p: &Probe, (h, rate): (f64, f64)) -> f64 {
        let sim = self.ctx.sim;
        match p {
            Probe::Apogee => -rate,
            Probe::Ground => sim.env.earth.site().h_m - h,
            Probe::ChuteHeight(i) => {
                let Trigger::HeightOnDescent(above) = sim.parachutes[*i].trigger else { unreachable!() };
                sim.env.earth.site().h_m + above - h
            }
            _ => unreachable!("not a height probe"),
        }
    }

    /// Height of the centre of mass and its rate, without the full derivative.
    fn light(&self, t: f64, y: &State) -> (f64, f64) {
        for (i, slot) in self.light_memo.iter().enumerate() {
            if let Some((tm, ym, v)) = slot.get() {
                if tm == t && ym == *y {
                    self.light_recent.set(i);
                    return v;
                }
            }
        }
        let v = match self.ctx.cached(t, y) {
            Some(s) => (s.h_cm_m, s.h_cm_rate_m_s),
            None => self.light_uncached(t, y),
        };
        // Into the slot asked for less recently.
        let i = 1 - self.light_recent.get();
        self.light_memo[i].set(Some((t, *y, v)));
        self.light_recent.set(i);
        v
    }

    fn light_uncached(&self, t: f64, y: &State) -> (f64, f64) {
        let sim = self.ctx.sim;
        let r = match &self.ctx.fixed_mass {
            Some(p) => p.r,
            None => sim.vehicle.mass_props_on(&self.ctx.dry, t, &self.ctx.burning).r,
        };
        let w = if self.ctx.phase == Phase::Free { Vec3::<Body>::new(y[10], y[11], y[12]) } else { Vec3::zeros() };
        // The same arithmetic as the derivative's, so that both give the same bits.
        let rm = attitude_matrix(y);
        let p = Vec3::<Launch>::new(y[0], y[1], y[2]) + rm.apply(&r);
        let v_o = Vec3::<Launch>::new(y[3], y[4], y[5]);
        let v = if self.ctx.phase == Phase::Free { v_o + rm.apply(&w.cross(&r)) } else { v_o };
        let local = sim.env.earth.local(&p);
        (local.h_m, local.up.dot(&v))
    }

    /// Whether an event cuts the step: it changes the equations, or it triggers a parachute
    /// whose opening must become a stop time.
    fn cuts(&self, p: &Probe) -> bool {
        let chutes = &self.ctx.sim.parachutes;
        match p {
            Probe::Liftoff | Probe::RailExit | Probe::Stall | Probe::Ground | Probe::ChuteHeight(_) => true,
            Probe::Apogee => chutes.iter().any(|c| {
                c.trigger == Trigger::Apogee
                    || matches!(&c.trigger, Trigger::AfterEvent { event, .. } if event == "apogee")
            }),
            Probe::User(i) => {
                let name = &self.ctx.sim.user_events[*i].name;
                chutes.iter().any(|c| {
                    matches!(&c.trigger, Trigger::UserEvent(n) if n == name)
                        || matches!(&c.trigger, Trigger::AfterEvent { event, .. } if event == "user")
                })
            }
        }
    }

    /// The event functions watched in the current phase, into `v` (a buffer kept from step to
    /// step: allocating it every step cost 2% of a flight).
    fn probes_into(&self, v: &mut Vec<Probe>) {
        let sim = self.ctx.sim;
        v.clear();
        match self.ctx.phase {
            Phase::Pad => v.push(Probe::Liftoff),
            Phase::Rail => {
                v.push(Probe::RailExit);
                v.push(Probe::Stall);
                for i in 0..sim.user_events.len() {
                    v.push(Probe::User(i));
                }
            }
            Phase::Free | Phase::Descent => {
                if !self.apogee_done {
                    v.push(Probe::Apogee);
                }
                v.push(Probe::Ground);
                for (i, p) in sim.parachutes.iter().enumerate() {
                    if matches!(p.trigger, Trigger::HeightOnDescent(_))
                        && self.chutes[i] == ChuteState::Armed
                        && self.apogee_done
                    {
                        v.push(Probe::ChuteHeight(i));
                    }
                }
                for i in 0..sim.user_events.len() {
                    v.push(Probe::User(i));
                }
            }
        }
    }

    /// Opens every parachute due at or before `t` (time triggers reaching their time, triggered
    /// ones at the end of their lag, and those waiting on another's opening with no delay), and
    /// in free flight hands the flight to the point-mass descent. Returns whether any opened.
    fn open_due(&mut self, rec: &mut dyn Recorder, t: f64, y: &mut State) -> Result<bool, SimError> {
        let sim = self.ctx.sim;
        let mut opened = false;
        loop {
            let mut more = false;
            for i in 0..sim.parachutes.len() {
                if let Trigger::Time(tt) = sim.parachutes[i].trigger {
                    if self.chutes[i] == ChuteState::Armed && tt + sim.parachutes[i].lag_s <= t {
                        self.chutes[i] = ChuteState::Triggered { open_at_s: t };
                    }
                }
                let ChuteState::Triggered { open_at_s } = self.chutes[i] else { continue };
                if open_at_s > t {
                    continue;
                }
                self.chutes[i] = ChuteState::Open;
                self.ctx.chutes.cd_s_m2 += sim.parachutes[i].cd_s_m2;
                if self.ctx.phase == Phase::Free {
                    // The centre of mass carries on as a point mass; the body stops turning and
                    // moves rigidly with it. Done before the event, so that the opening's sample
                    // is of the open canopy.
                    let s = self.sample(t, y)?;
                    y[3] = s.v_cm.x();
                    y[4] = s.v_cm.y();
                    y[5] = s.v_cm.z();
                    y[10] = 0.0;
                    y[11] = 0.0;
                    y[12] = 0.0;
                    self.ctx.phase = Phase::Descent;
                }
                // The equations changed at (t, y): the derivative cached there (the step's
                // last stage, without this canopy) no longer holds. The opening's sample then
                // carries the canopy's drag: with an instant opening, the largest deceleration
                // of the descent, whatever the step.
                self.ctx.forget_last();
                self.emit(rec, EventKind::ParachuteOpen { index: i }, t, y)?;
                opened = true;
                more = true;
                for j in 0..sim.parachutes.len() {
                    if let Trigger::AfterParachute { index, delay_s } = sim.parachutes[j].trigger {
                        if index == i && self.chutes[j] == ChuteState::Armed {
                            self.chutes[j] = ChuteState::Triggered { open_at_s: t + delay_s + sim.parachutes[j].lag_s };
                            self.emit(rec, EventKind::ParachuteTrigger { index: j }, t, y)?;
                        }
                    }
                }
            }
            if !more {
                break;
            }
        }
        Ok(opened)
    }

    /// Sends the rows due at or before `limit` inside `step`.
    fn rows_until(&mut self, rec: &mut dyn Recorder, step: &ode::Step<N>, limit: f64) -> Result<(), SimError> {
        if let Some(dt) = self.ctx.sim.settings.rows_every_s {
            while self.next_row_s <= limit {
                let yy = step.eval(self.next_row_s);
                let s = self.sample(self.next_row_s, &yy)?;
                rec.row(&s).map_err(|stop| SimError::Recorder { t_s: self.next_row_s, stop })?;
                self.next_row_s += dt;
            }
        }
        Ok(())
    }

    fn trigger(&mut self, i: usize, t: f64, rec: &mut dyn Recorder, y: &State) -> Result<(), SimError> {
        if self.chutes[i] != ChuteState::Armed {
            return Ok(());
        }
        let lag = self.ctx.sim.parachutes[i].lag_s;
        self.chutes[i] = ChuteState::Triggered { open_at_s: t + lag };
        self.emit(rec, EventKind::ParachuteTrigger { index: i }, t, y)
    }

    fn run(mut self, rec: &mut dyn Recorder) -> Result<Outcome, SimError> {
        let sim = self.ctx.sim;
        let (mut t, mut y) = match &sim.free_start {
            Some(fs) => {
                let q = fs.attitude.wxyz();
                self.ctx.phase = Phase::Free;
                self.lifted_off = true;
                (
                    fs.t_s,
                    [
                        fs.r_o.x(),
                        fs.r_o.y(),
                        fs.r_o.z(),
                        fs.v_o.x(),
                        fs.v_o.y(),
                        fs.v_o.z(),
                        q[0],
                        q[1],
                        q[2],
                        q[3],
                        fs.omega.x(),
                        fs.omega.y(),
                        fs.omega.z(),
                    ],
                )
            }
            None => (0.0, sim.pad_state()),
        };
        self.ctx.r_o0 = Vec3::new(y[0], y[1], y[2]);
        let rows_every = sim.settings.rows_every_s;
        self.next_row_s = t;
        let mut stepper: Stepper<N> = Stepper::new(sim.settings.method);
        let last_burnout = sim.vehicle.last_burnout_s();
        self.set_interval(t);
        let mut f0 = [0.0; N];
        let mut fresh = true;
        let mut last_sample = self.sample(t, &y)?;
        // The step the loop writes into, boxed so that the flight's frame stays small.
        let mut step = Box::new(ode::Step::<N>::empty());

        let termination = 'flight: loop {
            if fresh {
                self.set_interval(t);
                // Liftoff is also checked at an interval's start, for a thrust that jumps at a
                // knot (spec: Liftoff and stall).
                if self.ctx.phase == Phase::Pad && t >= 0.0 && self.ctx.pad_margin(t, &y)? > 0.0 {
                    self.emit(rec, EventKind::Liftoff, t, &y)?;
                    self.ctx.phase = Phase::Rail;
                    self.lifted_off = true;
                    stepper.restart();
                }
                // A rail shorter than the distance from the last guide to the aft end guides
                // nothing: the rocket is free as soon as it moves.
                if self.ctx.phase == Phase::Rail && self.probe(&Probe::RailExit, t, &y)? >= 0.0 {
                    self.emit(rec, EventKind::RailExit, t, &y)?;
                    self.ctx.phase = if self.ctx.chutes.cd_s_m2 > 0.0 { Phase::Descent } else { Phase::Free };
                    stepper.restart();
                }
                if self.ctx.phase == Phase::Pad && t >= last_burnout {
                    break 'flight if self.lifted_off { Termination::StalledOnRail } else { Termination::NoLiftoff };
                }
                // Under a canopy the attitude is frozen and, with no motor burning, so is the
                // centre of mass in the body: its offset from the nose tip holds until the
                // next interval.
                self.ctx.descent_offset = match (self.ctx.phase, &self.ctx.fixed_mass) {
                    (Phase::Descent, Some(p)) => Some(attitude_matrix(&y).apply(&p.r)),
                    _ => None,
                };
                self.ctx.deriv_at_end(t, &y, &mut f0)?;
                fresh = false;
            }
            // Rows due at or before t (the start, or after an event cut).
            if let Some(dt) = rows_every {
                while self.next_row_s <= t {
                    let s = self.sample(self.next_row_s.min(t), &y)?;
                    rec.row(&s).map_err(|stop| SimError::Recorder { t_s: t, stop })?;
                    self.next_row_s += dt;
                }
            }
            if self.steps >= sim.settings.max_steps {
                break 'flight Termination::StepLimit;
            }
            let tb = self.ctx.interval.1;
            stepper.step_into(&mut self.ctx, t, &y, &f0, tb, &mut step).map_err(|e| match e {
                StepError::System(e) => e,
                StepError::StepTooSmall { t_s } => SimError::StepTooSmall { t_s },
            })?;
            let step = &*step;
            self.steps += 1;

            // Events inside the step: the earliest phase change cuts it; the others before it
            // are reported in time order.
            let mut probes = core::mem::take(&mut self.probe_buf);
            self.probes_into(&mut probes);
            let mut found: Vec<(f64, Probe)> = Vec::new();
            // The centre of mass's height and rate at both ends, once for all the probes that
            // watch them.
            let lit = if probes.iter().any(Probe::is_light) {
                Some((self.light(step.t0, &step.y0), self.light(step.t1, &step.y1)))
            } else {
                None
            };
            for p in probes.drain(..) {
                let (g0, g1) = match lit {
                    Some((l0, l1)) if p.is_light() => (self.light_probe(&p, l0), self.light_probe(&p, l1)),
                    _ => (self.probe(&p, step.t0, &step.y0)?, self.probe(&p, step.t1, &step.y1)?),
                };
                // An event fires when its function rises through zero: from below zero to at or
                // above it.
                if g0 < 0.0 && g1 >= 0.0 {
                    let mut err = None;
                    let te = ode::find_root(
                        |tt| {
                            let yy = step.eval(tt);
                            match self.probe(&p, tt, &yy) {
                                Ok(v) => v,
                                Err(e) => {
                                    err.get_or_insert(e);
                                    0.0
                                }
                            }
                        },
                        step.t0,
                        step.t1,
                        g0,
                        g1,
                        EVENT_TOL_S,
                    );
                    if let Some(e) = err {
                        return Err(e);
                    }
                    found.push((te, p));
                }
            }
            self.probe_buf = probes;
            found.sort_by(|a, b| a.0.partial_cmp(&b.0).unwrap());
            let cut = found.iter().find(|(_, p)| self.cuts(p)).map(|c| c.0);
            let t_end = cut.unwrap_or(step.t1);
            let y_end = if cut.is_some() { step.eval(t_end) } else { step.y1 };

            t = t_end;
            y = y_end;
            f0 = step.f1;

            // The events up to the cut, in time order, each after the rows due before it; the
            // rows come from the dense output.
            let mut phase_changed = false;
            for (te, p) in found.iter().filter(|(te, _)| *te <= t_end) {
                self.rows_until(rec, step, *te)?;
                let mut ye = if *te == t_end { y } else { step.eval(*te) };
                match p {
                    Probe::Apogee => {
                        self.apogee_done = true;
                        self.emit(rec, EventKind::Apogee, *te, &ye)?;
                        for i in 0..sim.parachutes.len() {
                            if sim.parachutes[i].trigger == Trigger::Apogee {
                                self.trigger(i, *te, rec, &ye)?;
                            }
                        }
                    }
                    Probe::ChuteHeight(i) => self.trigger(*i, *te, rec, &ye)?,
                    Probe::User(i) => {
                        let name = &sim.user_events[*i].name;
                        self.emit(rec, EventKind::User { name: name.clone() }, *te, &ye)?;
                        for j in 0..sim.parachutes.len() {
                            if matches!(&sim.parachutes[j].trigger, Trigger::UserEvent(n) if n == name) {
                                self.trigger(j, *te, rec, &ye)?;
                            }
                        }
                    }
                    Probe::Liftoff => {
                        self.emit(rec, EventKind::Liftoff, *te, &ye)?;
                        self.ctx.phase = Phase::Rail;
                        self.lifted_off = true;
                        phase_changed = true;
                    }
                    Probe::RailExit => {
                        self.emit(rec, EventKind::RailExit, *te, &ye)?;
                        y[10] = 0.0;
                        y[11] = 0.0;
                        y[12] = 0.0;
                        // A canopy already open on the rail takes over at once.
                        self.ctx.phase = if self.ctx.chutes.cd_s_m2 > 0.0 { Phase::Descent } else { Phase::Free };
                        phase_changed = true;
                    }
                    Probe::Stall => {
                        // Back to the pad, at rest where it stopped (spec: Rail).
                        y[3] = 0.0;
                        y[4] = 0.0;
                        y[5] = 0.0;
                        if *te >= last_burnout {
                            break 'flight Termination::StalledOnRail;
                        }
                        ye = y;
                        self.emit(rec, EventKind::Stall, *te, &ye)?;
                        self.ctx.phase = Phase::Pad;
                        phase_changed = true;
                    }
                    Probe::Ground => {
                        self.emit(rec, EventKind::GroundHit, *te, &ye)?;
                        last_sample = self.sample(*te, &ye)?;
                        break 'flight Termination::GroundHit;
                    }
                }
            }
            self.rows_until(rec, step, t_end)?;
            let step_sample = self.step_sample(t_end, &y)?;
            rec.step(step_sample).map_err(|stop| SimError::Recorder { t_s: t_end, stop })?;
            last_sample = *step_sample;
            if cut.is_some() {
                // A canopy triggered here with no lag opens now.
                if self.open_due(rec, t, &mut y)? {
                    phase_changed = true;
                }
                if phase_changed {
                    stepper.restart();
                }
                fresh = true;
            }

            // At a stop time: burnouts, parachute openings, the cap, and the pad's end.
            if t >= tb {
                for (k, mm) in sim.vehicle.motors.iter().enumerate() {
                    if mm.burnout_s() == t {
                        self.emit(rec, EventKind::Burnout { motor: k }, t, &y)?;
                    }
                }
                if self.open_due(rec, t, &mut y)? {
                    stepper.restart();
                }
                if t >= sim.settings.time_cap_s {
                    break 'flight Termination::TimeCap;
                }
                if self.ctx.phase == Phase::Pad && t >= last_burnout {
                    break 'flight if self.lifted_off { Termination::StalledOnRail } else { Termination::NoLiftoff };
                }
                fresh = true;
            }
        };
        Ok(Outcome { termination, last: last_sample, steps: self.steps, evaluations: stepper.evaluations() })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixtures::{self, flat_env, no_aero, uniform_air, vehicle};

    fn ctx(sim: &Simulation, phase: Phase, interval: (f64, f64)) -> Ctx<'_> {
        let burning: Vec<bool> =
            sim.vehicle.motors.iter().map(|m| m.ignition_s <= interval.0 && interval.1 <= m.burnout_s()).collect();
        let any_burning = burning.iter().any(|b| *b);
        Ctx {
            sim,
            phase,
            interval,
            burning,
            any_burning,
            chutes: Chutes::default(),
            axis: sim.rail_axis(),
            r_o0: Vec3::zeros(),
            fixed_mass: None,
            fixed_ic_inv: None,
            dry: sim.vehicle.dry_moments(),
            descent_offset: None,
            nozzle_gyration: nozzle_gyration(&sim.vehicle),
            last: None,
        }
    }

    fn vacuum_sim(g: f64) -> Simulation {
        let env = flat_env(g, uniform_air(101_325.0, 288.15), Wind::CALM);
        Simulation::new(vehicle(no_aero(), true), env, fixtures::rail())
    }

    /// For an axisymmetric rocket turning slowly about a transverse axis, the flight equations
    /// reduce to the classical jet damping about the centre of mass,
    /// I_c ω̇ = [ṁ (r_e²/4 + l²) − İ_c] ω, l from the centre of mass to the nozzle exit
    /// (spec: "The classical limit"; Thomson 1986, Introduction to Space Dynamics, §7.9). The
    /// only difference is the rounding of central differences of smooth mass properties
    /// (h = 1e-4 s, error h² İ‴/6), far below 1e-6 relative.
    #[test]
    fn jet_damping_matches_the_classical_form() {
        let sim = vacuum_sim(0.0);
        let c = ctx(&sim, Phase::Free, (0.5, 2.5));
        let t = 1.3;
        let w = 1e-3;
        let att = Attitude::from_rail(core::f64::consts::FRAC_PI_2, 0.0).wxyz();
        let y = [0.0, 0.0, 100.0, 0.0, 0.0, 50.0, att[0], att[1], att[2], att[3], w, 0.0, 0.0];
        let e = c.eval(t, &y).unwrap();
        let wdot = e.dy[10];

        let veh = &sim.vehicle;
        let mm = &veh.motors[0];
        let ic = |t: f64| {
            let p = veh.mass_props(t, &[true]);
            (p.i_o - Mat3::steiner(p.m_kg, &p.r)).m[(0, 0)]
        };
        let h = 1e-4;
        let ic_dot = (ic(t + h) - ic(t - h)) / (2.0 * h);
        let mdot = -mm.motor.curve.thrust_n(t) / mm.motor.exhaust_velocity_m_s();
        let p = veh.mass_props(t, &[true]);
        let l = (mm.nozzle() - p.r).norm();
        let re = mm.motor.nozzle_exit_radius_m;
        let expected = (mdot * (0.25 * re * re + l * l) - ic_dot) * w / ic(t);
        assert!(((wdot - expected) / expected).abs() < 1e-6, "ω̇ {wdot:e}, classical {expected:e}");
        // The jet damps more than the falling inertia undamps: the rate decays.
        assert!(wdot < 0.0);
    }

    /// The mass rate from the central differences equals the motor's −F/c to 1e-6 relative, in
    /// the middle of an interval and where the stencil is clipped by the interval's end (the
    /// mass is quadratic in t on a linear thrust segment, so the differences are exact but for
    /// rounding, ~1e-12 kg / 1e-4 s).
    #[test]
    fn mass_rate_equals_minus_thrust_over_exhaust_velocity() {
        let sim = vacuum_sim(9.81);
        let veh = &sim.vehicle;
        let c = veh.motors[0].motor.exhaust_velocity_m_s();
        for (t, interval) in
            [(1.0, (0.5, 2.5)), (0.5 - 5e-5, (0.05, 0.5)), (0.5, (0.05, 0.5)), (0.05 + 1e-6, (0.05, 0.5))]
        {
            let ms = veh.mass_state(t, interval, &[true], true);
            let expected = -veh.motors[0].motor.curve.thrust_n(t) / c;
            assert!(((ms.mdot - expected) / expected).abs() < 1e-6, "t = {t}: ṁ {} vs −F/c {expected}", ms.mdot);
        }
        let (mk, _) = veh.motor_rates(0, 0.5, (0.05, 0.5), true);
        assert!(((mk + veh.motors[0].motor.curve.thrust_n(0.5) / c) / mk).abs() < 1e-6);
    }

    /// Under a canopy, the inner stages' short path (the frozen attitude's offset, no sample)
    /// gives the general path's derivative bit for bit, on a WGS84 Earth with wind, at a tilted
    /// attitude and a few states.
    #[test]
    fn regress_descent_short_path_is_the_general_one() {
        let site = crate::earth::Geodetic { lat_rad: 0.57, lon_rad: -1.86, h_m: 1400.0 };
        let earth = Earth::new(site, 0.0, crate::earth::EarthModel::Wgs84 { rotating: true }).unwrap();
        let env =
            Environment { earth, atmosphere: Atmosphere::Isa1976, wind: Wind::Constant(Vec3::new(3.0, -1.5, 0.0)) };
        let sim = Simulation::new(vehicle(no_aero(), true), env, fixtures::rail());
        let mut c = ctx(&sim, Phase::Descent, (10.0, 20.0));
        c.chutes.cd_s_m2 = 1.3;
        c.fixed_mass = Some(sim.vehicle.mass_props(15.0, &[false]));
        let q = Attitude::from_rail(1.2, 0.4).wxyz();
        for (i, (pos, vel)) in [([10.0, -20.0, 800.0], [3.0, 1.0, -12.0]), ([-400.0, 900.0, 50.0], [0.5, -2.0, -5.5])]
            .into_iter()
            .enumerate()
        {
            let y = [pos[0], pos[1], pos[2], vel[0], vel[1], vel[2], q[0], q[1], q[2], q[3], 0.0, 0.0, 0.0];
            let (mut general, mut short) = ([0.0; N], [0.0; N]);
            c.descent_offset = None;
            c.deriv(15.0, &y, &mut general).unwrap();
            c.descent_offset = Some(attitude_matrix(&y).apply(&c.fixed_mass.unwrap().r));
            c.deriv(15.0, &y, &mut short).unwrap();
            assert_eq!(general.map(f64::to_bits), short.map(f64::to_bits), "state {i}");
        }
    }

    /// The per-motor rates the mass state hands the derivative are `motor_rates`' own, bit for
    /// bit: in the middle of an interval, where the stencil is clipped by either end, on an
    /// interval too short for differences, and with the motor not burning (zero).
    #[test]
    fn regress_shared_stencil_gives_motor_rates_exactly() {
        let sim = vacuum_sim(9.81);
        let veh = &sim.vehicle;
        let dry = veh.dry_moments();
        for (t, interval, burning) in [
            (1.0, (0.5, 2.5), true),
            (0.5 - 5e-5, (0.05, 0.5), true),
            (0.05 + 1e-6, (0.05, 0.5), true),
            (0.3, (0.3, 0.3 + 1e-5), true),
            (1.0, (0.5, 2.5), false),
        ] {
            let mut rates = [(f64::NAN, f64::NAN); 4];
            veh.mass_state_on(&dry, t, interval, &[burning], burning, &mut rates);
            let (a, b) = if burning { veh.motor_rates(0, t, interval, true) } else { (0.0, 0.0) };
            assert_eq!(
                (rates[0].0.to_bits(), rates[0].1.to_bits()),
                (a.to_bits(), b.to_bits()),
                "t = {t}, interval {interval:?}"
            );
        }
    }

    /// On the rail at 60°, Coulomb friction μ = 0.3 on the reaction m g cos E removes exactly
    /// μ g cos E from the acceleration along the rail (no air force: the reaction is the weight's
    /// part across the rail alone).
    #[test]
    fn rail_friction_removes_mu_g_cos_e() {
        let mut sim = vacuum_sim(9.81);
        sim.rail.elevation_rad = 60f64.to_radians();
        let mut y = sim.pad_state();
        y[3] = 1.0;
        let a0 = ctx(&sim, Phase::Rail, (0.5, 2.5)).eval(1.0, &y).unwrap().s.a_o.dot(&sim.rail_axis());
        sim.rail.friction = 0.3;
        let a1 = ctx(&sim, Phase::Rail, (0.5, 2.5)).eval(1.0, &y).unwrap().s.a_o.dot(&sim.rail_axis());
        let expected = 0.3 * 9.81 * 60f64.to_radians().cos();
        assert!((a0 - a1 - expected).abs() < 1e-12, "friction took {} m/s², expected {expected}", a0 - a1);
    }
}
