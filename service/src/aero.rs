//! The aerodynamic coefficient table of a flight's rocket (`hpr aero`, `POST /aerodynamics`):
//! NDJSON, a `stability` line, a `warning` line for each design warning, then a
//! `coefficients` line for each Mach number and angle of attack asked for, taken through the
//! engine's own loads call at ISA sea level (docs/aerodynamics.md).

use std::collections::BTreeMap;

use hpr_engine::aero::report::{Coefficients, ReportAir};
use hpr_engine::sim::Simulation;
use hpr_engine::stability::{StabilityReport, Warning, STABILITY_MACH};
use serde::{Deserialize, Serialize};
use serde_json::Value;

use crate::request::{build_flight, resolve_flight, FlightLimits};
use crate::wire::{FieldError, Flight};

/// The Mach numbers of the table when none are asked for (OpenRocket's reference table's).
pub const DEFAULT_MACH: [f64; 17] =
    [0.05, 0.1, 0.2, 0.3, 0.5, 0.7, 0.8, 0.9, 0.95, 1.0, 1.05, 1.1, 1.2, 1.5, 2.0, 2.5, 3.0];
/// The angles of attack of the table when none are asked for, degrees.
pub const DEFAULT_ALPHA_DEG: [f64; 2] = [0.0, 2.0];
/// The most Mach numbers one table may ask for.
pub const MAX_MACH_POINTS: usize = 512;
/// The most angles one table may ask for.
pub const MAX_ALPHA_POINTS: usize = 91;

/// The body of `POST /aerodynamics`.
#[derive(Clone, Debug, Default, Deserialize, Serialize, PartialEq, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct AeroRequest {
    /// The flight whose rocket is tabulated (give this or `example`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub flight: Option<Flight>,
    /// The name of an embedded example (see `GET /examples`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub example: Option<String>,
    /// Values to set in the flight, by JSON Pointer (RFC 6901).
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    #[schema(value_type = Object)]
    pub overrides: BTreeMap<String, Value>,
    /// Mach numbers, each in [0, 5) (default OpenRocket's 0.05 … 3).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mach: Option<Vec<f64>>,
    /// Angles of attack, degrees, each in [0, 90] (default 0 and 2).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub alpha_deg: Option<Vec<f64>>,
}

/// One line of the table's stream, told by its `type`.
#[derive(Serialize, utoipa::ToSchema)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum AeroLine {
    /// The stability report.
    Stability(StabilityLine),
    /// A design warning.
    Warning(WarningLine),
    /// The coefficients at one Mach number and angle.
    Coefficients(CoefficientsLine),
}

/// The stability report (`hpr_engine::stability`): the centre of mass at liftoff and burnout,
/// the centre of pressure and static margin against Mach, the liftoff mass and thrust-to-weight.
#[derive(Serialize, utoipa::ToSchema)]
pub struct StabilityLine {
    /// Mass at liftoff, kg.
    pub liftoff_mass_kg: f64,
    /// Centre of mass at liftoff, m aft of the nose tip.
    pub cg_liftoff_station_m: f64,
    /// Centre of mass after the last burnout, m aft of the nose tip.
    pub cg_burnout_station_m: f64,
    /// The motors lit at the start: average thrust over the liftoff weight (null without one).
    pub thrust_to_weight: Option<f64>,
    /// The Mach numbers of the lists below.
    pub mach: Vec<f64>,
    /// The centre of pressure at each, m aft of the nose tip (null without a normal force).
    pub cp_station_m: Vec<Option<f64>>,
    /// The static margin at liftoff at each, calibres.
    pub static_margin_liftoff_cal: Vec<Option<f64>>,
    /// The static margin after burnout at each, calibres.
    pub static_margin_burnout_cal: Vec<Option<f64>>,
}

impl From<StabilityReport> for StabilityLine {
    fn from(r: StabilityReport) -> Self {
        Self {
            liftoff_mass_kg: r.liftoff_mass_kg,
            cg_liftoff_station_m: r.cg_liftoff_station_m,
            cg_burnout_station_m: r.cg_burnout_station_m,
            thrust_to_weight: r.thrust_to_weight,
            mach: STABILITY_MACH.to_vec(),
            cp_station_m: r.cp_station_m,
            static_margin_liftoff_cal: r.static_margin_liftoff_cal,
            static_margin_burnout_cal: r.static_margin_burnout_cal,
        }
    }
}

/// What a warning is about.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, utoipa::ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum WarningCode {
    /// The static margin at liftoff (Mach 0.3) is below one calibre.
    StaticMarginLow,
    /// The centre of pressure is ahead of the centre of mass at liftoff.
    StaticMarginNegative,
    /// A fin set reaches past the body's aft end.
    FinsPastAftEnd,
    /// The rocket leaves the rail slower than 15 m/s.
    RailExitSpeedLow,
    /// The liftoff thrust-to-weight is below 5.
    ThrustToWeightLow,
}

/// A design warning: it does not stop the flight. In a flight's stream, the design's warnings
/// come before the first line and a slow rail exit's after the `rail_exit` event.
#[derive(Clone, Debug, PartialEq, Serialize, utoipa::ToSchema)]
pub struct WarningLine {
    /// What it is about.
    pub code: WarningCode,
    /// For a person.
    pub message: String,
    /// The value found.
    pub value: f64,
    /// The threshold it is held to.
    pub threshold: f64,
}

impl From<&Warning> for WarningLine {
    fn from(w: &Warning) -> Self {
        use hpr_engine::stability::WarningCode as W;
        Self {
            code: match w.code {
                W::StaticMarginLow => WarningCode::StaticMarginLow,
                W::StaticMarginNegative => WarningCode::StaticMarginNegative,
                W::FinsPastAftEnd => WarningCode::FinsPastAftEnd,
                W::RailExitSpeedLow => WarningCode::RailExitSpeedLow,
                W::ThrustToWeightLow => WarningCode::ThrustToWeightLow,
            },
            message: w.message.clone(),
            value: w.value,
            threshold: w.threshold,
        }
    }
}

/// The coefficients at one Mach number and angle of attack, on the reference area and length,
/// at ISA sea level (docs/aerodynamics.md, Reports).
#[derive(Serialize, utoipa::ToSchema)]
pub struct CoefficientsLine {
    /// Mach number.
    pub mach: f64,
    /// Angle of attack, degrees.
    pub alpha_deg: f64,
    /// Reynolds number on the rocket's length (computed drag), or null.
    pub reynolds: Option<f64>,
    /// Normal-force slope per radian: the small-angle sum at α = 0, C_N/α above.
    pub cn_alpha_per_rad: f64,
    /// Normal-force coefficient at α.
    pub cn: f64,
    /// Centre of pressure, m aft of the nose tip (null without a normal force).
    pub cp_station_m: Option<f64>,
    /// Drag coefficient at α = 0.
    pub cd_total: f64,
    /// Its skin friction (computed drag; null for a declared one).
    pub cd_friction: Option<f64>,
    /// Its pressure drag (computed drag).
    pub cd_pressure: Option<f64>,
    /// Its base drag (computed drag).
    pub cd_base: Option<f64>,
    /// Axial-force coefficient at α.
    pub ca: f64,
    /// Roll forcing from the cant.
    pub c_l0: f64,
    /// Roll damping per unit p d/2V.
    pub c_lp: f64,
    /// Pitch damping per unit q d/2V about `cg_station_m`, from the components' local flows.
    pub c_mq: f64,
    /// The centre of mass the moments are about (liftoff), m aft of the nose tip.
    pub cg_station_m: f64,
}

impl From<Coefficients> for CoefficientsLine {
    fn from(c: Coefficients) -> Self {
        Self {
            mach: c.mach,
            alpha_deg: c.alpha_deg,
            reynolds: c.reynolds,
            cn_alpha_per_rad: c.cn_alpha_per_rad,
            cn: c.cn,
            cp_station_m: c.cp_station_m,
            cd_total: c.cd_total,
            cd_friction: c.cd_friction,
            cd_pressure: c.cd_pressure,
            cd_base: c.cd_base,
            ca: c.ca,
            c_l0: c.c_l0,
            c_lp: c.c_lp,
            c_mq: c.c_mq,
            cg_station_m: c.cg_station_m,
        }
    }
}

/// A checked table: the rocket and what to tabulate.
pub struct AeroTable {
    sim: Simulation,
    mach: Vec<f64>,
    alpha_deg: Vec<f64>,
}

fn err(path: impl Into<String>, reason: impl Into<String>) -> FieldError {
    FieldError { path: path.into(), reason: reason.into() }
}

/// Checks a list of numbers: at most `max`, each finite and within [lo, hi) (or hi included).
fn check_list(path: &str, v: &[f64], max: usize, lo: f64, hi: f64, hi_open: bool) -> Result<(), FieldError> {
    if v.is_empty() || v.len() > max {
        return Err(err(path, format!("needs 1 to {max} values")));
    }
    for (i, x) in v.iter().enumerate() {
        let ok = x.is_finite() && *x >= lo && if hi_open { *x < hi } else { *x <= hi };
        if !ok {
            let end = if hi_open { ")" } else { "]" };
            return Err(err(format!("{path}[{i}]"), format!("must be within [{lo}, {hi}{end}")));
        }
    }
    Ok(())
}

impl AeroTable {
    /// A table of `flight`'s rocket at these Mach numbers and angles (degrees); the field paths
    /// of errors are `mach[i]` and `alpha_deg[i]`.
    pub fn new(flight: &Flight, mach: Vec<f64>, alpha_deg: Vec<f64>) -> Result<Self, FieldError> {
        check_list("mach", &mach, MAX_MACH_POINTS, 0.0, 5.0, true)?;
        check_list("alpha_deg", &alpha_deg, MAX_ALPHA_POINTS, 0.0, 90.0, false)?;
        let sim = build_flight(flight, &FlightLimits::default())?;
        Ok(Self { sim, mach, alpha_deg })
    }

    /// The design warnings.
    pub fn warnings(&self) -> Vec<Warning> {
        self.sim.design_warnings()
    }

    /// The whole stream, a line each, newline-terminated.
    pub fn ndjson(&self) -> String {
        let mut out = String::new();
        let mut line = |l: &AeroLine| {
            out.push_str(&serde_json::to_string(l).expect("numbers serialize"));
            out.push('\n');
        };
        line(&AeroLine::Stability(self.sim.stability().into()));
        for w in self.warnings() {
            line(&AeroLine::Warning((&w).into()));
        }
        let aero = &self.sim.vehicle.aero;
        let cg = self.sim.stability().cg_liftoff_station_m;
        let air = ReportAir::default();
        for &m in &self.mach {
            for &a in &self.alpha_deg {
                line(&AeroLine::Coefficients(aero.coefficients(m, a.to_radians(), cg, &air).into()));
            }
        }
        out
    }
}

impl AeroRequest {
    /// Resolves the flight (with its overrides) and checks the lists.
    pub fn check(&self) -> Result<AeroTable, FieldError> {
        let flight = resolve_flight(self.flight.as_ref(), self.example.as_deref(), &self.overrides)?;
        AeroTable::new(
            &flight,
            self.mach.clone().unwrap_or_else(|| DEFAULT_MACH.to_vec()),
            self.alpha_deg.clone().unwrap_or_else(|| DEFAULT_ALPHA_DEG.to_vec()),
        )
    }
}
