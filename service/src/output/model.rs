//! The records every format writes: a flight's [`Row`] (also the sample of each event), its
//! events' heads, and its [`Summary`]. Each derives serde and the OpenAPI schema, and is built
//! once from the engine's `Sample` or `Summary` at the boundary.

use hpr_engine::frames::{Body, Vec3};
use hpr_engine::recorder::{self, EventKind, Sample};
use hpr_engine::summary as engine;
use serde::Serialize;

use super::record::{record, Cell, ToCell};

/// The phase of the flight.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, utoipa::ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum Phase {
    /// At rest on the pad.
    Pad,
    /// Guided along the rail.
    Rail,
    /// Free flight, six degrees of freedom.
    Free,
    /// Under one or more open parachutes.
    Descent,
}

impl From<recorder::Phase> for Phase {
    fn from(p: recorder::Phase) -> Self {
        match p {
            recorder::Phase::Pad => Phase::Pad,
            recorder::Phase::Rail => Phase::Rail,
            recorder::Phase::Free => Phase::Free,
            recorder::Phase::Descent => Phase::Descent,
        }
    }
}

impl Phase {
    /// The wire name.
    pub fn name(self) -> &'static str {
        match self {
            Phase::Pad => "pad",
            Phase::Rail => "rail",
            Phase::Free => "free",
            Phase::Descent => "descent",
        }
    }
}

impl ToCell for Phase {
    fn cell(&self) -> Cell<'_> {
        Cell::Name(self.name())
    }
}

record! {
    /// Position, velocity, attitude and loads at one instant (a row, or an event's sample): SI,
    /// the centre of mass from the pad in the launch frame (east, north, up).
    pub struct Row {
        /// Time, s.
        t_s: f64,
        /// The phase.
        phase: Phase,
        /// Centre of mass east of the pad, m.
        east_m: f64,
        /// North of the pad, m.
        north_m: f64,
        /// Up from the pad (launch frame), m.
        up_m: f64,
        /// Height above the pad's ellipsoidal height, m.
        height_agl_m: f64,
        /// Geodetic latitude (WGS84), degrees.
        latitude_deg: f64,
        /// Longitude (WGS84), degrees east.
        longitude_deg: f64,
        /// Velocity east, m/s.
        v_east_m_s: f64,
        /// Velocity north, m/s.
        v_north_m_s: f64,
        /// Velocity up, m/s.
        v_up_m_s: f64,
        /// Speed, m/s.
        speed_m_s: f64,
        /// Attitude quaternion body → launch frame (w, x, y, z).
        q_wxyz: [f64; 4],
        /// Body rates, rad/s.
        omega_rad_s: [f64; 3],
        /// Total angle of attack, degrees.
        alpha_deg: f64,
        /// Mach number.
        mach: f64,
        /// Dynamic pressure, Pa.
        q_pa: f64,
        /// Thrust, N.
        thrust_n: f64,
        /// Mass, kg.
        mass_kg: f64,
        /// Centre of mass station, m aft of the nose tip.
        cg_station_m: f64,
        /// Aerodynamic force in body axes, N.
        aero_force_body_n: [f64; 3],
        /// Acceleration of the centre of dry mass, m/s² (kinematic: gravity's pull included, as
        /// the summary's `max_accel_m_s2`).
        accel_m_s2: f64,
    }
}

impl Row {
    /// The row of a sample, heights from the pad's ellipsoidal height `site_h_m`, the
    /// acceleration of the body point `dry_cg` (the centre of dry mass).
    pub fn of(s: &Sample, site_h_m: f64, dry_cg: &Vec3<Body>) -> Self {
        Row {
            t_s: s.t_s,
            phase: s.phase.into(),
            east_m: s.r_cm.x(),
            north_m: s.r_cm.y(),
            up_m: s.r_cm.z(),
            height_agl_m: s.h_cm_m - site_h_m,
            latitude_deg: s.lat_lon_deg.0,
            longitude_deg: s.lat_lon_deg.1,
            v_east_m_s: s.v_cm.x(),
            v_north_m_s: s.v_cm.y(),
            v_up_m_s: s.v_cm.z(),
            speed_m_s: s.v_cm.norm(),
            q_wxyz: s.q_wxyz,
            omega_rad_s: [s.omega.x(), s.omega.y(), s.omega.z()],
            alpha_deg: s.alpha_rad.to_degrees(),
            mach: s.mach,
            q_pa: s.q_pa,
            thrust_n: s.thrust_n,
            mass_kg: s.mass_kg,
            cg_station_m: s.cg_station_m,
            aero_force_body_n: [s.aero_force.x(), s.aero_force.y(), s.aero_force.z()],
            accel_m_s2: s.velocity_and_acceleration_of(dry_cg).1.norm(),
        }
    }
}

/// What happened at an event.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, utoipa::ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum EventName {
    /// The force along the rail overcame friction.
    Liftoff,
    /// The last guide left the rail.
    RailExit,
    /// The speed along the rail fell to zero.
    Stall,
    /// A motor burnt out.
    Burnout,
    /// The centre of mass stopped rising.
    Apogee,
    /// A parachute's trigger fired.
    ParachuteTrigger,
    /// A parachute opened.
    ParachuteOpen,
    /// A user event fired.
    User,
    /// The centre of mass came down to the pad's height.
    GroundHit,
}

impl EventName {
    /// The wire name.
    pub fn name(self) -> &'static str {
        match self {
            EventName::Liftoff => "liftoff",
            EventName::RailExit => "rail_exit",
            EventName::Stall => "stall",
            EventName::Burnout => "burnout",
            EventName::Apogee => "apogee",
            EventName::ParachuteTrigger => "parachute_trigger",
            EventName::ParachuteOpen => "parachute_open",
            EventName::User => "user",
            EventName::GroundHit => "ground_hit",
        }
    }
}

/// Which motor, parachute or user event an event is about.
#[derive(Clone, Debug, PartialEq, Serialize, utoipa::ToSchema)]
#[serde(untagged)]
pub enum EventDetail {
    /// A burnout's motor.
    Motor {
        /// Index in `motors`.
        motor: usize,
    },
    /// A parachute's trigger or opening.
    Parachute {
        /// Index in `parachutes`.
        parachute: usize,
    },
    /// A user event's name.
    User {
        /// Its name.
        name: String,
    },
}

/// An event's name and detail (the line carries the sample's [`Row`] fields after them).
#[derive(Clone, Debug, PartialEq, Serialize, utoipa::ToSchema)]
pub struct EventHead {
    /// What happened.
    pub event: EventName,
    /// The motor, parachute or name, for the events that have one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub detail: Option<EventDetail>,
}

impl EventHead {
    /// The head of an engine event.
    pub fn of(kind: &EventKind) -> Self {
        let (event, detail) = match kind {
            EventKind::Liftoff => (EventName::Liftoff, None),
            EventKind::RailExit => (EventName::RailExit, None),
            EventKind::Stall => (EventName::Stall, None),
            EventKind::Burnout { motor } => (EventName::Burnout, Some(EventDetail::Motor { motor: *motor })),
            EventKind::Apogee => (EventName::Apogee, None),
            EventKind::ParachuteTrigger { index } => {
                (EventName::ParachuteTrigger, Some(EventDetail::Parachute { parachute: *index }))
            }
            EventKind::ParachuteOpen { index } => {
                (EventName::ParachuteOpen, Some(EventDetail::Parachute { parachute: *index }))
            }
            EventKind::User { name } => (EventName::User, Some(EventDetail::User { name: name.clone() })),
            EventKind::GroundHit => (EventName::GroundHit, None),
        };
        EventHead { event, detail }
    }
}

/// How a flight ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, utoipa::ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum Termination {
    /// It came back to the ground.
    GroundHit,
    /// The motors burnt out with the rocket still on the pad.
    NoLiftoff,
    /// It lifted off, then stopped on the rail after burnout.
    StalledOnRail,
    /// The time cap was reached.
    TimeCap,
    /// The step limit was reached.
    StepLimit,
    /// It reached apogee, where `settings.stop_at` stops it.
    Apogee,
}

impl From<recorder::Termination> for Termination {
    fn from(t: recorder::Termination) -> Self {
        match t {
            recorder::Termination::GroundHit => Termination::GroundHit,
            recorder::Termination::NoLiftoff => Termination::NoLiftoff,
            recorder::Termination::StalledOnRail => Termination::StalledOnRail,
            recorder::Termination::TimeCap => Termination::TimeCap,
            recorder::Termination::StepLimit => Termination::StepLimit,
            recorder::Termination::Apogee => Termination::Apogee,
        }
    }
}

impl Termination {
    /// The wire name.
    pub fn name(self) -> &'static str {
        match self {
            Termination::GroundHit => "ground_hit",
            Termination::NoLiftoff => "no_liftoff",
            Termination::StalledOnRail => "stalled_on_rail",
            Termination::TimeCap => "time_cap",
            Termination::StepLimit => "step_limit",
            Termination::Apogee => "apogee",
        }
    }
}

impl ToCell for Termination {
    fn cell(&self) -> Cell<'_> {
        Cell::Name(self.name())
    }
}

record! {
    /// A flight's whole-flight numbers (the last line of `POST /flights`, each sweep run's
    /// summary, `hpr fly --format summary`). Speeds and accelerations are of the centre of dry
    /// mass; heights of the centre of mass above the pad's ellipsoidal height.
    pub struct Summary {
        /// How it ended.
        termination: Termination,
        /// Apogee of the centre of mass above the pad, m.
        apogee_agl_m: Option<f64>,
        /// Time of apogee, s.
        apogee_time_s: Option<f64>,
        /// East of the pad at apogee, m.
        apogee_east_m: Option<f64>,
        /// North of the pad at apogee, m.
        apogee_north_m: Option<f64>,
        /// Largest speed, m/s.
        max_speed_m_s: f64,
        /// Largest Mach number.
        max_mach: f64,
        /// Largest acceleration, m/s².
        max_accel_m_s2: f64,
        /// Largest acceleration while a motor burns, m/s².
        max_accel_powered_m_s2: f64,
        /// Rail exit time, s.
        rail_exit_time_s: Option<f64>,
        /// Speed at rail exit, m/s.
        rail_exit_speed_m_s: Option<f64>,
        /// Last burnout, s.
        burnout_time_s: Option<f64>,
        /// Time of ground contact, s.
        impact_time_s: Option<f64>,
        /// Speed at ground contact, m/s.
        impact_speed_m_s: Option<f64>,
        /// East of the pad at landing, m.
        landing_east_m: Option<f64>,
        /// North of the pad at landing, m.
        landing_north_m: Option<f64>,
        /// Static margin at liftoff, calibres.
        static_margin_cal: Option<f64>,
        /// Accepted steps.
        steps: u64,
        /// Derivative evaluations.
        evaluations: u64,
        /// Latitude of the centre of mass at apogee (WGS84), degrees.
        apogee_latitude_deg: Option<f64>,
        /// Longitude at apogee, degrees east.
        apogee_longitude_deg: Option<f64>,
        /// Latitude of the centre of mass at ground contact (WGS84), degrees.
        landing_latitude_deg: Option<f64>,
        /// Longitude at ground contact, degrees east.
        landing_longitude_deg: Option<f64>,
        /// The vertical part of the impact: the rate at which the centre of mass's height falls
        /// at ground contact, m/s (positive down).
        impact_vertical_speed_m_s: Option<f64>,
        /// Per parachute, in the flight's order: the rate the height falls at the end of the
        /// stage it was the last to open (at the next opening or at ground contact), m/s; null
        /// if it never opened, or opened together with the next.
        descent_rate_m_s: Vec<Option<f64>>,
        /// The stability report (docs/aerodynamics.md): mass at liftoff, kg.
        liftoff_mass_kg: Option<f64>,
        /// The average thrust of the motors lit at the start over the liftoff weight.
        thrust_to_weight: Option<f64>,
        /// Centre of mass at liftoff, m aft of the nose tip.
        cg_liftoff_station_m: Option<f64>,
        /// Centre of mass after the last burnout, m aft of the nose tip.
        cg_burnout_station_m: Option<f64>,
        /// The Mach numbers the next three lists are given at.
        stability_mach: Vec<Option<f64>>,
        /// The centre of pressure at each of them, m aft of the nose tip.
        cp_station_m: Vec<Option<f64>>,
        /// The static margin at liftoff at each of them, calibres.
        static_margin_liftoff_cal: Vec<Option<f64>>,
        /// The static margin after burnout at each of them, calibres.
        static_margin_burnout_cal: Vec<Option<f64>>,
    }
}

impl Summary {
    /// A summary of a flight that reported nothing, with room for `parachutes` descent rates:
    /// the shape of a sweep's summaries before any has flown (the CSV header).
    pub fn prototype(parachutes: usize) -> Self {
        Summary {
            termination: Termination::TimeCap,
            apogee_agl_m: None,
            apogee_time_s: None,
            apogee_east_m: None,
            apogee_north_m: None,
            max_speed_m_s: 0.0,
            max_mach: 0.0,
            max_accel_m_s2: 0.0,
            max_accel_powered_m_s2: 0.0,
            rail_exit_time_s: None,
            rail_exit_speed_m_s: None,
            burnout_time_s: None,
            impact_time_s: None,
            impact_speed_m_s: None,
            landing_east_m: None,
            landing_north_m: None,
            static_margin_cal: None,
            steps: 0,
            evaluations: 0,
            apogee_latitude_deg: None,
            apogee_longitude_deg: None,
            landing_latitude_deg: None,
            landing_longitude_deg: None,
            impact_vertical_speed_m_s: None,
            descent_rate_m_s: vec![None; parachutes],
            liftoff_mass_kg: None,
            thrust_to_weight: None,
            cg_liftoff_station_m: None,
            cg_burnout_station_m: None,
            stability_mach: vec![None; hpr_engine::stability::STABILITY_MACH.len()],
            cp_station_m: vec![None; hpr_engine::stability::STABILITY_MACH.len()],
            static_margin_liftoff_cal: vec![None; hpr_engine::stability::STABILITY_MACH.len()],
            static_margin_burnout_cal: vec![None; hpr_engine::stability::STABILITY_MACH.len()],
        }
    }
}

impl From<&engine::Summary> for Summary {
    fn from(s: &engine::Summary) -> Self {
        Summary {
            termination: s.termination.into(),
            apogee_agl_m: s.apogee_agl_m,
            apogee_time_s: s.apogee_time_s,
            apogee_east_m: s.apogee_east_m,
            apogee_north_m: s.apogee_north_m,
            max_speed_m_s: s.max_speed_m_s,
            max_mach: s.max_mach,
            max_accel_m_s2: s.max_accel_m_s2,
            max_accel_powered_m_s2: s.max_accel_powered_m_s2,
            rail_exit_time_s: s.rail_exit_time_s,
            rail_exit_speed_m_s: s.rail_exit_speed_m_s,
            burnout_time_s: s.burnout_time_s,
            impact_time_s: s.impact_time_s,
            impact_speed_m_s: s.impact_speed_m_s,
            landing_east_m: s.landing_east_m,
            landing_north_m: s.landing_north_m,
            static_margin_cal: s.static_margin_cal,
            steps: s.steps,
            evaluations: s.evaluations,
            apogee_latitude_deg: s.apogee_lat_lon_deg.map(|p| p.0),
            apogee_longitude_deg: s.apogee_lat_lon_deg.map(|p| p.1),
            landing_latitude_deg: s.landing_lat_lon_deg.map(|p| p.0),
            landing_longitude_deg: s.landing_lat_lon_deg.map(|p| p.1),
            impact_vertical_speed_m_s: s.impact_vertical_speed_m_s,
            descent_rate_m_s: s.descent_rate_m_s.clone(),
            liftoff_mass_kg: s.liftoff_mass_kg,
            thrust_to_weight: s.thrust_to_weight,
            cg_liftoff_station_m: s.cg_liftoff_station_m,
            cg_burnout_station_m: s.cg_burnout_station_m,
            stability_mach: s.stability_mach.clone(),
            cp_station_m: s.cp_station_m.clone(),
            static_margin_liftoff_cal: s.static_margin_liftoff_cal.clone(),
            static_margin_burnout_cal: s.static_margin_burnout_cal.clone(),
        }
    }
}

impl std::fmt::Display for Termination {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}
