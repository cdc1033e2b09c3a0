//! The flight description on the wire: one JSON document, `Flight`, with `rocket`, `motors`,
//! `parachutes`, `environment`, `launch` and `settings`. Serde types with
//! `deny_unknown_fields`, turned into the engine's checked `Simulation` by [`Flight::build`],
//! which names the field path and the reason of every error
//! (`rocket.components[2].span_m: must be > 0`). SI units, named in the fields; degrees only
//! where a field says `_deg`.
//!
//! One file a part of the description: `rocket` (airframe and aerodynamics), `motor`,
//! `recovery` (parachutes), `environment`, `launch` (the rail) and `settings`.

mod brakes;
mod environment;
mod launch;
mod motor;
mod recovery;
mod rocket;
mod settings;

pub use brakes::{AirBrakesSpec, BrakeInterpolationSpec, BrakeModeSpec};
pub use environment::{from_bearing, AtmosphereSpec, EnvironmentSpec, GravitySpec, WindSpec};
pub use launch::{FreeStartSpec, LaunchSpec, StartPointSpec};
pub use motor::{parametric_curve, parse_csv_curve, GrainsSpec, MotorSpec, PropellantTableSpec, ThrustSpec};
pub use recovery::{ParachuteSpec, TriggerSpec};
pub use rocket::tag_component_schemas;
pub use rocket::{
    AeroSpec, BodyTubeSpec, CdSpec, ComponentSpec, CrossSectionSpec, EllipticalFinSetSpec, FinSetSpec, FinishName,
    FinishSpec, FreeFormFinSetSpec, LaunchLugSpec, MassOverrideSpec, NormalForceSpec, NormalForceTableSpec,
    NoseConeSpec, NoseShapeSpec, OffsetsSpec, PartMassSpec, PointMassSpec, RailButtonSpec, RocketSpec, TransitionSpec,
    TubeFinSetSpec,
};
pub use settings::{IntegratorSpec, SettingsSpec, StopAtSpec, FLIGHT_TOLERANCE, SWEEP_TOLERANCE};

use hpr_engine::sim::Simulation;
use hpr_engine::vehicle::{Guide, Vehicle};
use serde::{Deserialize, Serialize};

/// An error in a flight description: the field's path and the reason.
#[derive(Debug, Clone, PartialEq, thiserror::Error, Serialize, utoipa::ToSchema)]
#[error("{path}: {reason}")]
pub struct FieldError {
    /// JSON path of the field, dotted, with [i] for list items.
    pub path: String,
    /// Why it is refused.
    pub reason: String,
}

fn err(path: impl Into<String>, reason: impl Into<String>) -> FieldError {
    FieldError { path: path.into(), reason: reason.into() }
}

/// A whole flight.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct Flight {
    /// The airframe and its aerodynamics.
    pub rocket: RocketSpec,
    /// The motors.
    pub motors: Vec<MotorSpec>,
    /// Recovery.
    #[serde(default)]
    pub parachutes: Vec<ParachuteSpec>,
    /// Air brakes, deployed on a schedule.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub air_brakes: Vec<AirBrakesSpec>,
    /// Site, gravity, air, wind.
    pub environment: EnvironmentSpec,
    /// The rail.
    pub launch: LaunchSpec,
    /// Integration settings and limits.
    #[serde(default)]
    pub settings: SettingsSpec,
}

/// The most components of an airframe: a checked flight's every derivative visits each one,
/// so their number bounds a flight's cost. Real designs have tens (the largest OpenRocket
/// example here has 27).
pub const MAX_COMPONENTS: usize = 256;
/// The most fins in one fin set (the reference designs have 1 to 8): the set's mass
/// properties and normal force are computed fin by fin.
pub const MAX_FIN_COUNT: u32 = 64;
/// The most points of a free-form fin's outline.
pub const MAX_FREE_FORM_POINTS: usize = 1000;
/// The most motors of a flight (clusters and stages of real rockets have a handful).
pub const MAX_MOTORS: usize = 16;
/// The most parachutes of a flight.
pub const MAX_PARACHUTES: usize = 16;

fn at_most(path: &str, n: usize, max: usize) -> Result<(), FieldError> {
    if n > max {
        return Err(err(path, format!("{n} items: at most {max}")));
    }
    Ok(())
}

fn positive(path: &str, v: f64) -> Result<f64, FieldError> {
    if v > 0.0 && v.is_finite() {
        Ok(v)
    } else {
        Err(err(path, "must be > 0 and finite"))
    }
}

fn non_negative(path: &str, v: f64) -> Result<f64, FieldError> {
    if v >= 0.0 && v.is_finite() {
        Ok(v)
    } else {
        Err(err(path, "must be >= 0 and finite"))
    }
}

fn finite(path: &str, v: f64) -> Result<f64, FieldError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(err(path, "must be finite"))
    }
}

impl Flight {
    /// Parses a flight from JSON text; the error names the place in the text.
    pub fn from_json(text: &str) -> Result<Self, serde_json::Error> {
        serde_json::from_str(text)
    }

    /// Checks every field and builds the engine's simulation; a tolerance the settings do not
    /// give is `FLIGHT_TOLERANCE`.
    pub fn build(&self) -> Result<Simulation, FieldError> {
        self.build_with_tolerance(FLIGHT_TOLERANCE)
    }

    /// `build`, with `default_tolerance` where the settings give no tolerance (a sweep's runs
    /// use `SWEEP_TOLERANCE`).
    pub fn build_with_tolerance(&self, default_tolerance: f64) -> Result<Simulation, FieldError> {
        // Counts first: every check after them costs in proportion.
        at_most("rocket.components", self.rocket.components.len(), MAX_COMPONENTS)?;
        at_most("motors", self.motors.len(), MAX_MOTORS)?;
        at_most("parachutes", self.parachutes.len(), MAX_PARACHUTES)?;
        let (airframe, aero) = self.rocket.build()?;
        let motors = self
            .motors
            .iter()
            .enumerate()
            .map(|(k, m)| m.to_engine(&format!("motors[{k}]")))
            .collect::<Result<Vec<_>, _>>()?;
        let guides =
            airframe.guides().into_iter().map(|(f, a)| Guide { fore_station_m: f, aft_station_m: a }).collect();
        let vehicle = Vehicle {
            airframe: airframe.mass_properties(),
            motors,
            aero,
            guides,
            aft_end_station_m: airframe.aft_end_station_m(),
            fins_past_aft_end_m: airframe.fins_past_aft_end_m(),
            offsets: self.rocket.offsets_in_body()?,
        };
        vehicle.validate().map_err(|e| match e {
            // The offsets are the rocket's own field on the wire.
            hpr_engine::vehicle::VehicleError::Invalid { field, reason } if field.starts_with("offsets.") => {
                err(format!("rocket.{field}"), reason)
            }
            hpr_engine::vehicle::VehicleError::Invalid { field, reason } => err(format!("vehicle.{field}"), reason),
            #[allow(unreachable_patterns)]
            other => err("vehicle", other.to_string()),
        })?;
        let environment = self.environment.build()?;
        let rail = self.launch.build()?;
        let parachutes = recovery::build(&self.parachutes)?;
        let settings = self.settings.build(default_tolerance)?;
        let air_brakes = brakes::build(&self.air_brakes, vehicle.aero.reference_area_m2)?;
        let mut sim = Simulation::new(vehicle, environment, rail);
        sim.parachutes = parachutes;
        sim.air_brakes = air_brakes;
        sim.settings = settings;
        if let Some(fs) = &self.launch.free_start {
            sim.free_start = Some(fs.build(&sim, "launch.free_start")?);
        }
        sim.validate().map_err(|e| match e {
            // The engine's free start is the launch's on the wire; its nose tip's position is
            // the start's height there.
            hpr_engine::sim::SimError::Input { field, reason } if field == "free_start.r_o" => {
                err("launch.free_start.up_m", reason)
            }
            hpr_engine::sim::SimError::Input { field, reason } if field.starts_with("free_start") => {
                err(format!("launch.{field}"), reason)
            }
            hpr_engine::sim::SimError::Input { field, reason } => err(field, reason),
            other => err("flight", other.to_string()),
        })?;
        Ok(sim)
    }
}

/// The checked conversion at the boundary: every field is validated once here, and the engine
/// never re-checks user input.
impl TryFrom<&Flight> for Simulation {
    type Error = FieldError;
    fn try_from(f: &Flight) -> Result<Self, FieldError> {
        f.build()
    }
}
