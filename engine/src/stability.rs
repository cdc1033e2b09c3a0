//! The stability report and the design warnings a flight gives before and as it flies: the
//! centre of mass at liftoff and at burnout, the centre of pressure and static margin against
//! Mach, the liftoff mass and thrust-to-weight, and OpenRocket users' rules of thumb with their
//! thresholds (a static margin of at least one calibre, fins ending at the body, 15 m/s off the
//! rail, a thrust-to-weight of 5). What each is taken at: ADR 0029, docs/aerodynamics.md.

use crate::sim::Simulation;

/// The Mach numbers the static margin is reported at: Mach 0 first (the static margin RocketPy
/// reports), then through the transonic region to Mach 3.
pub const STABILITY_MACH: [f64; 12] = [0.0, 0.1, 0.3, 0.5, 0.8, 0.9, 1.0, 1.1, 1.2, 1.5, 2.0, 3.0];

/// The Mach number of the liftoff margin the warnings hold to a calibre: 0.3, about where a
/// high-power rocket leaves the rail (OpenRocket's stability readout is at the launch speed).
pub const WARNING_MACH: f64 = 0.3;

/// A static margin below this, calibres, is warned of (OpenRocket's "marginal stability").
pub const MIN_STATIC_MARGIN_CAL: f64 = 1.0;
/// A rail-exit speed below this, m/s, is warned of (the usual minimum for fins to steer).
pub const MIN_RAIL_EXIT_SPEED_M_S: f64 = 15.0;
/// A liftoff thrust-to-weight below this is warned of (the usual 5:1 rule).
pub const MIN_THRUST_TO_WEIGHT: f64 = 5.0;

/// The stability report of a flight's vehicle.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct StabilityReport {
    /// Mass at liftoff (with the motors lit at the start loaded), kg.
    pub liftoff_mass_kg: f64,
    /// Centre of mass at liftoff, m aft of the nose tip.
    pub cg_liftoff_station_m: f64,
    /// Centre of mass after the last burnout, m aft of the nose tip.
    pub cg_burnout_station_m: f64,
    /// The motors lit at the start: their average thrust (total impulse over burn time) over
    /// the liftoff weight at standard gravity; None without a motor.
    pub thrust_to_weight: Option<f64>,
    /// The centre of pressure at each of [`STABILITY_MACH`], m aft of the nose tip.
    pub cp_station_m: Vec<Option<f64>>,
    /// The static margin at liftoff at each of [`STABILITY_MACH`], calibres.
    pub static_margin_liftoff_cal: Vec<Option<f64>>,
    /// The static margin after burnout at each of [`STABILITY_MACH`], calibres.
    pub static_margin_burnout_cal: Vec<Option<f64>>,
}

/// What a design warning is about.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum WarningCode {
    /// The static margin at liftoff is below one calibre.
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

/// A design warning: it does not stop the flight.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Warning {
    /// What it is about.
    pub code: WarningCode,
    /// For a person.
    pub message: String,
    /// The value found.
    pub value: f64,
    /// The threshold it is held to.
    pub threshold: f64,
}

/// Standard gravity, m/s² (for the thrust-to-weight rule, as rocketeers state it).
const G0: f64 = 9.806_65;

impl Simulation {
    fn burning_at_s(&self, t: f64) -> Vec<bool> {
        self.vehicle.motors.iter().map(|m| t >= m.ignition_s && t < m.burnout_s()).collect()
    }

    /// The stability report.
    pub fn stability(&self) -> StabilityReport {
        let veh = &self.vehicle;
        let t0 = veh.motors.iter().map(|m| m.ignition_s).fold(f64::INFINITY, f64::min).max(0.0);
        let t0 = if t0.is_finite() { t0 } else { 0.0 };
        let lift = veh.mass_props(t0, &self.burning_at_s(t0));
        let t_end = veh.last_burnout_s().max(t0);
        let burnt = veh.mass_props(t_end, &vec![false; veh.motors.len()]);
        let (cg0, cg1) = (-lift.r.z(), -burnt.r.z());
        let aero = &veh.aero;
        let margin = |cg: f64| STABILITY_MACH.iter().map(|&m| aero.static_margin_cal(m, cg)).collect();
        let lit: Vec<_> = veh.motors.iter().filter(|m| m.ignition_s <= t0).collect();
        let thrust: f64 = lit.iter().map(|m| m.motor.curve.total_impulse_ns() / m.motor.burn_time_s()).sum();
        StabilityReport {
            liftoff_mass_kg: lift.m_kg,
            cg_liftoff_station_m: cg0,
            cg_burnout_station_m: cg1,
            thrust_to_weight: (!lit.is_empty()).then(|| thrust / (lift.m_kg * G0)),
            cp_station_m: STABILITY_MACH.iter().map(|&m| aero.lift.cp_station_m(m)).collect(),
            static_margin_liftoff_cal: margin(cg0),
            static_margin_burnout_cal: margin(cg1),
        }
    }

    /// The warnings known before the flight: the static margin at liftoff (Mach 0.3, where
    /// rockets leave the rail), fins past the aft end, and the thrust-to-weight.
    pub fn design_warnings(&self) -> Vec<Warning> {
        let r = self.stability();
        let mut out = Vec::new();
        let at = STABILITY_MACH.iter().position(|&m| m == WARNING_MACH).expect("listed");
        if let Some(Some(sm)) = r.static_margin_liftoff_cal.get(at) {
            if *sm < 0.0 {
                out.push(Warning {
                    code: WarningCode::StaticMarginNegative,
                    message: format!(
                        "unstable: the centre of pressure is {:.2} calibres ahead of the centre of mass at liftoff",
                        -sm
                    ),
                    value: *sm,
                    threshold: 0.0,
                });
            } else if *sm < MIN_STATIC_MARGIN_CAL {
                out.push(Warning {
                    code: WarningCode::StaticMarginLow,
                    message: format!(
                        "marginal stability: static margin {sm:.2} calibres at liftoff, below {MIN_STATIC_MARGIN_CAL}"
                    ),
                    value: *sm,
                    threshold: MIN_STATIC_MARGIN_CAL,
                });
            }
        }
        if let Some(past) = self.vehicle.fins_past_aft_end_m {
            out.push(Warning {
                code: WarningCode::FinsPastAftEnd,
                message: format!("a fin set reaches {:.3} m past the body's aft end", past),
                value: past,
                threshold: 0.0,
            });
        }
        if let Some(tw) = r.thrust_to_weight {
            if tw < MIN_THRUST_TO_WEIGHT {
                out.push(Warning {
                    code: WarningCode::ThrustToWeightLow,
                    message: format!("thrust-to-weight {tw:.2} at liftoff, below {MIN_THRUST_TO_WEIGHT}"),
                    value: tw,
                    threshold: MIN_THRUST_TO_WEIGHT,
                });
            }
        }
        out
    }
}

/// The warning for a rail-exit speed, if it is below [`MIN_RAIL_EXIT_SPEED_M_S`].
pub fn rail_exit_warning(speed_m_s: f64) -> Option<Warning> {
    (speed_m_s < MIN_RAIL_EXIT_SPEED_M_S).then(|| Warning {
        code: WarningCode::RailExitSpeedLow,
        message: format!("leaves the rail at {speed_m_s:.1} m/s, below {MIN_RAIL_EXIT_SPEED_M_S}"),
        value: speed_m_s,
        threshold: MIN_RAIL_EXIT_SPEED_M_S,
    })
}
