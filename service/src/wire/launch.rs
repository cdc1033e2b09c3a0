//! The launch rail on the wire, checked into the engine's `Rail`.

use hpr_engine::sim::Rail;
use serde::{Deserialize, Serialize};

use super::{err, finite, non_negative, FieldError};

/// The rail.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct LaunchSpec {
    /// Rail length, m.
    pub rail_length_m: f64,
    /// Inclination above the horizon, degrees (90 is vertical).
    pub inclination_deg: f64,
    /// Heading, degrees clockwise from north.
    #[serde(default)]
    pub heading_deg: f64,
    /// Coulomb friction coefficient.
    #[serde(default)]
    pub friction: f64,
}

impl LaunchSpec {
    /// Checks the rail and builds it.
    pub(super) fn build(&self) -> Result<Rail, FieldError> {
        let l = self;
        let incl = finite("launch.inclination_deg", l.inclination_deg)?;
        if !(incl > 0.0 && incl <= 90.0) {
            return Err(err("launch.inclination_deg", "must be above 0 and at most 90"));
        }
        let rail = Rail {
            length_m: non_negative("launch.rail_length_m", l.rail_length_m)?,
            elevation_rad: incl.to_radians(),
            heading_rad: finite("launch.heading_deg", l.heading_deg)?.to_radians(),
            friction: non_negative("launch.friction", l.friction)?,
        };

        Ok(rail)
    }
}
