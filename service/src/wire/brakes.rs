//! Air brakes on the wire: a drag device's C_D table against deployment level and Mach, its
//! reference area, whether it replaces or adds to the rocket's drag, and its open-loop schedule
//! of level against time sampled by a controller, checked into the engine's `AirBrakes`
//! (`hpr_engine::brakes`, decision 0016).

use hpr_engine::brakes::{AirBrakes, BrakeError, BrakeInterpolation, BrakeMode};
use serde::{Deserialize, Serialize};

use super::{err, FieldError};

/// An air brake.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct AirBrakesSpec {
    /// Name.
    #[serde(default = "default_name")]
    pub name: String,
    /// Deployment levels of the table's rows (0 retracted, 1 fully out), increasing.
    pub levels: Vec<f64>,
    /// Mach numbers of the table's columns, increasing.
    pub mach: Vec<f64>,
    /// C_D at each level (rows) and Mach number (columns), on `reference_area_m2`, read between
    /// its points by `interpolation`.
    pub cd: Vec<Vec<f64>>,
    /// How `cd` is read between its points: `bilinear` (default; held beyond the edges) or
    /// `shepard` (RocketPy's default for a two-input table, to fly a RocketPy model as it does).
    #[serde(default, skip_serializing_if = "is_bilinear")]
    pub interpolation: BrakeInterpolationSpec,
    /// The area the coefficients refer to, m² (default: the rocket's reference area).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reference_area_m2: Option<f64>,
    /// `replace`: while deployed, the brake's C_D·A stands for the whole rocket's drag (its table
    /// is the rocket's drag with the brakes out); `add`: it adds to the rocket's.
    pub mode: BrakeModeSpec,
    /// The schedule: [time s, level] points, interpolated linearly, held beyond the ends.
    pub schedule: Vec<[f64; 2]>,
    /// The controller's rate, Hz: it samples the schedule at t = 0, 1/rate, 2/rate, … and holds
    /// each level until the next sample.
    pub controller_rate_hz: f64,
    /// Clamp the sampled levels to [0, 1] (default); without it a level outside is an error.
    #[serde(default = "yes")]
    pub clamp: bool,
}

fn default_name() -> String {
    "air brakes".into()
}

fn yes() -> bool {
    true
}

fn is_bilinear(i: &BrakeInterpolationSpec) -> bool {
    *i == BrakeInterpolationSpec::Bilinear
}

/// How a brake's drag table is read between its points (decision 0016).
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq, utoipa::ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum BrakeInterpolationSpec {
    /// Bilinear in the level × Mach grid, held constant beyond its edges.
    #[default]
    Bilinear,
    /// Shepard's inverse-distance weighting (d⁻³) over every point, also beyond the edges:
    /// RocketPy 1.13.0's default for a `Function` of two inputs.
    Shepard,
}

/// Replace or add.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq, utoipa::ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum BrakeModeSpec {
    /// The brake's drag replaces the rocket's while deployed.
    Replace,
    /// The brake's drag adds to the rocket's.
    Add,
}

/// Checks and builds the air brakes; `rocket_area_m2` is the rocket's reference area.
pub(super) fn build(specs: &[AirBrakesSpec], rocket_area_m2: f64) -> Result<Vec<AirBrakes>, FieldError> {
    specs
        .iter()
        .enumerate()
        .map(|(k, b)| {
            let schedule: Vec<(f64, f64)> = b.schedule.iter().map(|p| (p[0], p[1])).collect();
            AirBrakes::new(
                b.name.clone(),
                b.levels.clone(),
                b.mach.clone(),
                b.cd.clone(),
                b.reference_area_m2.unwrap_or(rocket_area_m2),
                match b.mode {
                    BrakeModeSpec::Replace => BrakeMode::Replace,
                    BrakeModeSpec::Add => BrakeMode::Add,
                },
                &schedule,
                b.controller_rate_hz,
                b.clamp,
            )
            .map(|brake| {
                brake.with_interpolation(match b.interpolation {
                    BrakeInterpolationSpec::Bilinear => BrakeInterpolation::Bilinear,
                    BrakeInterpolationSpec::Shepard => BrakeInterpolation::Shepard,
                })
            })
            .map_err(|e| match e {
                BrakeError::Invalid { field, reason } => err(format!("air_brakes[{k}].{field}"), reason),
                #[allow(unreachable_patterns)]
                other => err(format!("air_brakes[{k}]"), other.to_string()),
            })
        })
        .collect()
}
