//! Parachutes on the wire: each one's drag area, trigger and lag, checked into the engine's
//! `Parachute`s.

use hpr_engine::sim::{Parachute, Trigger};
use serde::{Deserialize, Serialize};

use super::{err, finite, non_negative, positive, FieldError};

/// A parachute.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct ParachuteSpec {
    /// Name.
    pub name: String,
    /// C_D·S, m².
    pub cd_s_m2: f64,
    /// What opens it.
    pub trigger: TriggerSpec,
    /// Trigger to open, s.
    #[serde(default)]
    pub lag_s: f64,
    /// The air the open canopy carries along, m³ (default 0): its added mass ρ V_a slows the
    /// descent's response to a change of speed, not its steady speed. For a canopy of radius R
    /// and height H, RocketPy 1.13.0 takes V_a = k_a (2/3)π R² H, with
    /// k_a = 1.068 (1 − 1.465 p − 0.25975 p² + 1.2626 p³) for porosity p (ADR 0010 amendment).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub added_air_m3: f64,
}

fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

/// Parachute triggers.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq, utoipa::ToSchema)]
#[serde(deny_unknown_fields, rename_all = "snake_case")]
pub enum TriggerSpec {
    /// At apogee.
    Apogee,
    /// Coming down through this height above the pad, m.
    HeightM(f64),
    /// At this flight time, s.
    TimeS(f64),
    /// At a delay after the first event of a kind: `liftoff`, `rail_exit`, `burnout`,
    /// `apogee` or `parachute_open`.
    AfterEvent {
        /// The event's name.
        event: String,
        /// Delay, s.
        delay_s: f64,
    },
    /// When every condition given holds, in free flight or under another canopy: the vertical
    /// speed below a value, the height above the pad above another, the static pressure above
    /// or below others (any may be left out, not all). It fires when the last of them comes to
    /// hold, on the way up as well as down (a flight computer's "slow and high enough" rule, or
    /// a barometric deployment: descending and the pressure above the value at a height).
    Conditions {
        /// Fires only while the vertical speed is below this, m/s (positive up).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        vertical_speed_below_m_s: Option<f64>,
        /// Fires only while the height above the pad is above this, m.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        height_above_m: Option<f64>,
        /// Fires only while the static pressure at the centre of mass (the flight's atmosphere at
        /// its height) is above this, Pa: a barometric altimeter's "below a height".
        #[serde(default, skip_serializing_if = "Option::is_none")]
        pressure_above_pa: Option<f64>,
        /// Fires only while that pressure is below this, Pa.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        pressure_below_pa: Option<f64>,
    },
    /// After another parachute (by index) opens.
    AfterParachute {
        /// Index in `parachutes`.
        index: usize,
        /// Delay, s.
        delay_s: f64,
    },
}

/// Checks the parachutes and builds them (an `after_parachute` trigger must name another one).
pub(super) fn build(chutes: &[ParachuteSpec]) -> Result<Vec<Parachute>, FieldError> {
    let mut parachutes = Vec::new();
    for (i, c) in chutes.iter().enumerate() {
        let p = format!("parachutes[{i}]");
        let trigger = match &c.trigger {
            TriggerSpec::Apogee => Trigger::Apogee,
            TriggerSpec::HeightM(h) => Trigger::HeightOnDescent(non_negative(&format!("{p}.trigger.height_m"), *h)?),
            TriggerSpec::TimeS(t) => Trigger::Time(non_negative(&format!("{p}.trigger.time_s"), *t)?),
            TriggerSpec::AfterEvent { event, delay_s } => Trigger::AfterEvent {
                event: event.clone(),
                delay_s: non_negative(&format!("{p}.trigger.after_event.delay_s"), *delay_s)?,
            },
            TriggerSpec::Conditions {
                vertical_speed_below_m_s,
                height_above_m,
                pressure_above_pa,
                pressure_below_pa,
            } => {
                if [vertical_speed_below_m_s, height_above_m, pressure_above_pa, pressure_below_pa]
                    .iter()
                    .all(|c| c.is_none())
                {
                    return Err(err(
                        format!("{p}.trigger.conditions"),
                        "needs one or more of vertical_speed_below_m_s, height_above_m, pressure_above_pa, pressure_below_pa",
                    ));
                }
                let field = |name: &str| format!("{p}.trigger.conditions.{name}");
                Trigger::Conditions {
                    vertical_speed_below_m_s: vertical_speed_below_m_s
                        .map(|v| finite(&field("vertical_speed_below_m_s"), v))
                        .transpose()?,
                    height_above_m: height_above_m.map(|h| finite(&field("height_above_m"), h)).transpose()?,
                    pressure_above_pa: pressure_above_pa
                        .map(|x| positive(&field("pressure_above_pa"), x))
                        .transpose()?,
                    pressure_below_pa: pressure_below_pa
                        .map(|x| positive(&field("pressure_below_pa"), x))
                        .transpose()?,
                }
            }
            TriggerSpec::AfterParachute { index, delay_s } => {
                if *index >= chutes.len() || *index == i {
                    return Err(err(format!("{p}.trigger.after_parachute.index"), "must name another parachute"));
                }
                Trigger::AfterParachute {
                    index: *index,
                    delay_s: non_negative(&format!("{p}.trigger.after_parachute.delay_s"), *delay_s)?,
                }
            }
        };
        parachutes.push(Parachute {
            name: c.name.clone(),
            cd_s_m2: positive(&format!("{p}.cd_s_m2"), c.cd_s_m2)?,
            trigger,
            lag_s: non_negative(&format!("{p}.lag_s"), c.lag_s)?,
            added_air_m3: non_negative(&format!("{p}.added_air_m3"), c.added_air_m3)?,
        });
    }

    Ok(parachutes)
}
