//! The launch rail on the wire, checked into the engine's `Rail`, and a start in free flight
//! instead of it.

use hpr_engine::frames::{Attitude, Vec3};
use hpr_engine::sim::{FreeStart, Rail, Simulation, StartPoint};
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
    /// A start in free flight from a given state instead of the rail (an air start, a stage
    /// after separation, a flight resumed from a row of another): the rail is then not flown.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub free_start: Option<FreeStartSpec>,
}

/// A state to start the flight from, in free flight: the fields a flight's rows give (the
/// launch frame from the pad: east, north, up), at a time on the flight's own clock.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct FreeStartSpec {
    /// Time of the start, s, on the clock the motors' `ignition_s` and the parachutes' times
    /// use: a motor whose burn is over by then has burnt out.
    pub t_s: f64,
    /// The point the position and velocity are of.
    #[serde(default)]
    pub point: StartPointSpec,
    /// The point east of the pad, m.
    pub east_m: f64,
    /// North of the pad, m.
    pub north_m: f64,
    /// Up from the pad (launch frame), m.
    pub up_m: f64,
    /// Its velocity east, m/s.
    pub v_east_m_s: f64,
    /// North, m/s.
    pub v_north_m_s: f64,
    /// Up, m/s.
    pub v_up_m_s: f64,
    /// Attitude quaternion body → launch frame (w, x, y, z), of unit length within 1e-3 (it is
    /// normalized).
    pub q_wxyz: [f64; 4],
    /// Body rates, rad/s.
    #[serde(default)]
    pub omega_rad_s: [f64; 3],
}

/// The body point of a free start's position and velocity.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq, Default, utoipa::ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum StartPointSpec {
    /// The centre of mass at `t_s`, propellant included: what a row's position is of.
    #[default]
    CentreOfMass,
    /// The centre of dry mass (airframe and motor cases): what RocketPy's state is of.
    CentreOfDryMass,
    /// The nose tip.
    NoseTip,
}

/// How far a start's quaternion may be from unit length before it is refused (it is flown
/// normalized): a row prints it within 1e-15 of unit, and RocketPy's integrated quaternions
/// drift (1.8e-5 by 30 s in the Calisto trajectory of the reference data); a mistyped
/// component moves it further.
const QUATERNION_LENGTH_TOL: f64 = 1e-3;

impl FreeStartSpec {
    /// The engine's free start on `sim` (its vehicle gives the point's place in the body), or
    /// the field at fault. `path` is the spec's own (`launch.free_start`).
    pub(super) fn build(&self, sim: &Simulation, path: &str) -> Result<FreeStart, FieldError> {
        // The time's range and the start's height are the engine's checks (`Simulation::validate`),
        // reported under this path by `Flight::build`.
        let f = |name: &str, v: f64| finite(&format!("{path}.{name}"), v);
        let t_s = f("t_s", self.t_s)?;
        let r = Vec3::new(f("east_m", self.east_m)?, f("north_m", self.north_m)?, f("up_m", self.up_m)?);
        let v = Vec3::new(
            f("v_east_m_s", self.v_east_m_s)?,
            f("v_north_m_s", self.v_north_m_s)?,
            f("v_up_m_s", self.v_up_m_s)?,
        );
        for (i, &c) in self.q_wxyz.iter().chain(&self.omega_rad_s).enumerate() {
            let name = if i < 4 { format!("q_wxyz[{i}]") } else { format!("omega_rad_s[{}]", i - 4) };
            f(&name, c)?;
        }
        let [w, x, y, z] = self.q_wxyz;
        let len = (w * w + x * x + y * y + z * z).sqrt();
        if !((len - 1.0).abs() <= QUATERNION_LENGTH_TOL) {
            return Err(err(
                format!("{path}.q_wxyz"),
                format!("has length {len}: an attitude quaternion has unit length"),
            ));
        }
        let [p, q, rr] = self.omega_rad_s;
        let point = match self.point {
            StartPointSpec::CentreOfMass => StartPoint::CentreOfMass,
            StartPointSpec::CentreOfDryMass => StartPoint::CentreOfDryMass,
            StartPointSpec::NoseTip => StartPoint::NoseTip,
        };
        Ok(sim.free_start_at(point, t_s, r, v, Attitude::from_wxyz(w, x, y, z), Vec3::new(p, q, rr)))
    }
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
