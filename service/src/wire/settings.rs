//! Integration settings on the wire: the integrator, its tolerance or step, the time cap and the
//! step limit, checked into the engine's `FlightSettings`.

use hpr_engine::ode::Method;
use hpr_engine::sim::FlightSettings;
use serde::{Deserialize, Serialize};

use super::{err, positive, FieldError};

/// Integration settings and limits.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct SettingsSpec {
    /// `dormand_prince` (default) or `rk4`.
    #[serde(default)]
    pub integrator: IntegratorSpec,
    /// Relative and absolute tolerance (Dormand–Prince). When it is not given: 1e-8 for a
    /// flight (`FLIGHT_TOLERANCE`, the spec's), 1e-6 for each run of a sweep
    /// (`SWEEP_TOLERANCE`; decision 0014).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tolerance: Option<f64>,
    /// RK4 step, s.
    #[serde(default = "rk4_step")]
    pub rk4_step_s: f64,
    /// Time cap, s.
    #[serde(default = "cap")]
    pub time_cap_s: f64,
    /// Step limit.
    #[serde(default = "steps")]
    pub max_steps: u64,
    /// Where the flight ends: `ground` (default) or `apogee` (its summary then has no landing).
    #[serde(default, skip_serializing_if = "is_ground")]
    pub stop_at: StopAtSpec,
}

fn is_ground(s: &StopAtSpec) -> bool {
    *s == StopAtSpec::Ground
}

/// Where a flight ends.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq, Default, utoipa::ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum StopAtSpec {
    /// Back on the ground.
    #[default]
    Ground,
    /// At apogee.
    Apogee,
}

/// The tolerance of a flight whose settings give none (the spec's FlightSettings::default).
pub const FLIGHT_TOLERANCE: f64 = 1e-8;
/// The tolerance of each run of a sweep whose flight gives none (decision 0014: a dispersion's
/// runs need their integration error far below the sweep's own statistical error, not 1e-8).
pub const SWEEP_TOLERANCE: f64 = 1e-6;
fn rk4_step() -> f64 {
    1e-3
}
fn cap() -> f64 {
    3600.0
}
fn steps() -> u64 {
    1_000_000
}

impl Default for SettingsSpec {
    fn default() -> Self {
        Self {
            integrator: IntegratorSpec::DormandPrince,
            tolerance: None,
            rk4_step_s: rk4_step(),
            time_cap_s: cap(),
            max_steps: steps(),
            stop_at: StopAtSpec::Ground,
        }
    }
}

/// Integrators.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Default, utoipa::ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum IntegratorSpec {
    /// Dormand–Prince 5(4), adaptive.
    #[default]
    DormandPrince,
    /// RK4 at a fixed step.
    Rk4,
}

impl SettingsSpec {
    /// Checks the settings and builds them; `default_tolerance` stands where none is given.
    pub(super) fn build(&self, default_tolerance: f64) -> Result<FlightSettings, FieldError> {
        let s = self;
        let method = match s.integrator {
            IntegratorSpec::DormandPrince => {
                let t = positive("settings.tolerance", s.tolerance.unwrap_or(default_tolerance))?;
                Method::DormandPrince54 { rtol: t, atol: t }
            }
            IntegratorSpec::Rk4 => Method::Rk4 { step_s: positive("settings.rk4_step_s", s.rk4_step_s)? },
        };
        if s.max_steps == 0 {
            return Err(err("settings.max_steps", "must be at least 1"));
        }
        let settings = FlightSettings {
            method,
            time_cap_s: positive("settings.time_cap_s", s.time_cap_s)?,
            max_steps: s.max_steps,
            rows_every_s: None,
            full_base_drag_under_power: false,
            stiff_descent: true,
            stop_at: match s.stop_at {
                StopAtSpec::Ground => hpr_engine::sim::StopAt::Ground,
                StopAtSpec::Apogee => hpr_engine::sim::StopAt::Apogee,
            },
        };
        Ok(settings)
    }
}
