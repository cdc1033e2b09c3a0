//! What a flight reports: a `Sample` of everything derived at one instant, the events in order,
//! and the rows a recorder keeps. The recorder is a seam (a trait) so that the CLI and the
//! service can stream rows as they come and tests can keep them.

use crate::frames::{Body, Launch, Vec3};

/// The phase of the flight.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Phase {
    /// At rest on the pad.
    #[default]
    Pad,
    /// Guided along the rail, one degree of freedom.
    Rail,
    /// Free flight, six degrees of freedom.
    Free,
    /// Under one or more open parachutes, the centre of mass as a point mass.
    Descent,
}

impl Phase {
    /// Lowercase name for the wire.
    pub fn name(self) -> &'static str {
        match self {
            Phase::Pad => "pad",
            Phase::Rail => "rail",
            Phase::Free => "free",
            Phase::Descent => "descent",
        }
    }
}

/// Everything derived from the state at one instant (its default: zeros, on the pad).
#[derive(Clone, Copy, Debug, Default)]
pub struct Sample {
    /// Time, s.
    pub t_s: f64,
    /// Phase.
    pub phase: Phase,
    /// Nose-tip position in L, m.
    pub r_o: Vec3<Launch>,
    /// Nose-tip velocity in L, m/s.
    pub v_o: Vec3<Launch>,
    /// Attitude quaternion (w, x, y, z), body to L, normalized.
    pub q_wxyz: [f64; 4],
    /// Body rates relative to L, body axes, rad/s.
    pub omega: Vec3<Body>,
    /// Centre of mass in L, m.
    pub r_cm: Vec3<Launch>,
    /// Velocity of the centre of mass (of the body point there), m/s.
    pub v_cm: Vec3<Launch>,
    /// Acceleration of the nose tip in L, m/s².
    pub a_o: Vec3<Launch>,
    /// Angular acceleration, body axes, rad/s².
    pub omega_dot: Vec3<Body>,
    /// Ellipsoidal height of the centre of mass, m.
    pub h_cm_m: f64,
    /// Rate of that height, û·v_cm, m/s.
    pub h_cm_rate_m_s: f64,
    /// Geodetic latitude and longitude of the centre of mass, degrees.
    pub lat_lon_deg: (f64, f64),
    /// Airspeed at the centre of mass, m/s.
    pub airspeed_m_s: f64,
    /// Mach number at the centre of mass.
    pub mach: f64,
    /// Dynamic pressure, Pa.
    pub q_pa: f64,
    /// Total angle of attack, rad.
    pub alpha_rad: f64,
    /// The airspeed's component along z_B at the centre of mass, m/s (positive nose first).
    pub axial_airspeed_m_s: f64,
    /// Thrust, N.
    pub thrust_n: f64,
    /// Mass, kg.
    pub mass_kg: f64,
    /// Centre of mass station, m aft of the nose tip.
    pub cg_station_m: f64,
    /// Aerodynamic force, body axes, N.
    pub aero_force: Vec3<Body>,
    /// Weight (gravity and Coriolis), body axes, N.
    pub weight: Vec3<Body>,
    /// Travel along the rail since the start, m (rail and pad phases; frozen after).
    pub rail_travel_m: f64,
}

impl Sample {
    /// The velocity in L of a body point `p` (from the nose tip), m/s.
    pub fn velocity_of(&self, p: &Vec3<Body>) -> Vec3<Launch> {
        let rot = crate::frames::Attitude::from_wxyz(self.q_wxyz[0], self.q_wxyz[1], self.q_wxyz[2], self.q_wxyz[3]);
        self.v_o + rot.apply(&self.omega.cross(p))
    }
    /// The acceleration in L of a body point `p` fixed in the body, m/s².
    pub fn acceleration_of(&self, p: &Vec3<Body>) -> Vec3<Launch> {
        let rot = crate::frames::Attitude::from_wxyz(self.q_wxyz[0], self.q_wxyz[1], self.q_wxyz[2], self.q_wxyz[3]);
        let w = self.omega;
        self.a_o + rot.apply(&(self.omega_dot.cross(p) + w.cross(&w.cross(p))))
    }
    /// The velocity and the acceleration in L of a body point `p` fixed in the body (as
    /// [`Sample::velocity_of`] and [`Sample::acceleration_of`], with the attitude turned into a
    /// matrix once), m/s and m/s².
    pub fn velocity_and_acceleration_of(&self, p: &Vec3<Body>) -> (Vec3<Launch>, Vec3<Launch>) {
        let [qw, qx, qy, qz] = self.q_wxyz;
        let rm = crate::frames::RotMatrix::<Body, Launch>::from_wxyz(qw, qx, qy, qz);
        let w = self.omega;
        let wp = w.cross(p);
        (self.v_o + rm.apply(&wp), self.a_o + rm.apply(&(self.omega_dot.cross(p) + w.cross(&wp))))
    }
    /// The position in L of a body point `p`.
    pub fn position_of(&self, p: &Vec3<Body>) -> Vec3<Launch> {
        let rot = crate::frames::Attitude::from_wxyz(self.q_wxyz[0], self.q_wxyz[1], self.q_wxyz[2], self.q_wxyz[3]);
        self.r_o + rot.apply(p)
    }
}

/// What happened.
#[derive(Clone, Debug, PartialEq)]
pub enum EventKind {
    /// The force along the rail overcame friction.
    Liftoff,
    /// The last guide passed the top of the rail.
    RailExit,
    /// The speed along the rail fell to zero: back to the pad.
    Stall,
    /// A motor burnt out.
    Burnout {
        /// Which motor.
        motor: usize,
    },
    /// The centre of mass's ellipsoidal height stopped rising.
    Apogee,
    /// A parachute's trigger fired (it opens after its lag).
    ParachuteTrigger {
        /// Which parachute.
        index: usize,
    },
    /// A parachute opened.
    ParachuteOpen {
        /// Which parachute.
        index: usize,
    },
    /// A user event fired.
    User {
        /// Its name.
        name: String,
    },
    /// The centre of mass came down to the launch site's height.
    GroundHit,
}

impl EventKind {
    /// Lowercase name for the wire.
    pub fn name(&self) -> &'static str {
        match self {
            EventKind::Liftoff => "liftoff",
            EventKind::RailExit => "rail_exit",
            EventKind::Stall => "stall",
            EventKind::Burnout { .. } => "burnout",
            EventKind::Apogee => "apogee",
            EventKind::ParachuteTrigger { .. } => "parachute_trigger",
            EventKind::ParachuteOpen { .. } => "parachute_open",
            EventKind::User { .. } => "user",
            EventKind::GroundHit => "ground_hit",
        }
    }
}

/// An event and the sample at its time.
#[derive(Clone, Debug)]
pub struct Event {
    /// What.
    pub kind: EventKind,
    /// The sample at the event.
    pub sample: Sample,
}

/// How the flight ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Termination {
    /// It came back to the ground.
    GroundHit,
    /// The last motor burnt out with the rocket still on the pad.
    NoLiftoff,
    /// It lifted off, then stopped on the rail after burnout.
    StalledOnRail,
    /// The time cap was reached.
    TimeCap,
    /// The step limit was reached.
    StepLimit,
    /// It reached apogee, where the settings stop it (`StopAt::Apogee`).
    Apogee,
}

impl Termination {
    /// snake_case name for the wire.
    pub fn name(self) -> &'static str {
        match self {
            Termination::GroundHit => "ground_hit",
            Termination::NoLiftoff => "no_liftoff",
            Termination::StalledOnRail => "stalled_on_rail",
            Termination::TimeCap => "time_cap",
            Termination::Apogee => "apogee",
            Termination::StepLimit => "step_limit",
        }
    }
}

/// Why a recorder stopped the flight.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("the recorder stopped the flight: {reason}")]
pub struct RecorderStop {
    /// Why (a closed stream, a row budget).
    pub reason: String,
}

/// Receives what a flight reports, in time order. Every method may stop the flight.
pub trait Recorder {
    /// A row at the requested interval (from the dense output, so the solution does not depend
    /// on it).
    fn row(&mut self, _s: &Sample) -> Result<(), RecorderStop> {
        Ok(())
    }
    /// An event, in order.
    fn event(&mut self, _e: &Event) -> Result<(), RecorderStop> {
        Ok(())
    }
    /// The end of every accepted step (for statistics over the whole solution).
    fn step(&mut self, _s: &Sample) -> Result<(), RecorderStop> {
        Ok(())
    }
}

/// A recorder that keeps everything in memory.
#[derive(Clone, Debug, Default)]
pub struct Memory {
    /// Rows.
    pub rows: Vec<Sample>,
    /// Events.
    pub events: Vec<Event>,
    /// Step ends.
    pub steps: Vec<Sample>,
}

impl Memory {
    /// Empties it, keeping its allocations.
    pub fn clear(&mut self) {
        self.rows.clear();
        self.events.clear();
        self.steps.clear();
    }
}

impl Recorder for Memory {
    fn row(&mut self, s: &Sample) -> Result<(), RecorderStop> {
        self.rows.push(*s);
        Ok(())
    }
    fn event(&mut self, e: &Event) -> Result<(), RecorderStop> {
        self.events.push(e.clone());
        Ok(())
    }
    fn step(&mut self, s: &Sample) -> Result<(), RecorderStop> {
        self.steps.push(*s);
        Ok(())
    }
}

/// A recorder that keeps nothing.
#[derive(Clone, Copy, Debug, Default)]
pub struct Discard;
impl Recorder for Discard {}
