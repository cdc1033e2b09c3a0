//! The environment on the wire: the site, gravity and the Earth's rotation, the atmosphere and
//! the wind, checked into the engine's `Environment`.

use hpr_engine::atmosphere::{Atmosphere, AtmosphereTable, Wind, WindTable};
use hpr_engine::earth::{Earth, EarthModel, Geodetic};
use hpr_engine::frames::Vec3;
use hpr_engine::sim::Environment;
use serde::{Deserialize, Serialize};

use super::{err, finite, positive, FieldError};

/// The environment.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct EnvironmentSpec {
    /// Geodetic latitude, degrees.
    pub latitude_deg: f64,
    /// Longitude, degrees east.
    pub longitude_deg: f64,
    /// Site elevation above sea level, m (ellipsoidal height minus the geoid undulation). Give
    /// this or `ellipsoidal_height_m`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub elevation_m: Option<f64>,
    /// Site height above the WGS84 ellipsoid, m (what a GNSS receiver reports). Give this or
    /// `elevation_m`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ellipsoidal_height_m: Option<f64>,
    /// Geoid undulation N, m: the height of sea level above the ellipsoid at the site.
    #[serde(default)]
    pub geoid_undulation_m: f64,
    /// Gravity: `normal` (WGS84 Somigliana, default) or a constant in m/s².
    #[serde(default)]
    pub gravity: GravitySpec,
    /// Whether the Earth turns under the flight (Coriolis force), default true. With a constant
    /// gravity, true keeps the WGS84 ellipsoid and its rotation with gravity of that magnitude
    /// along the normal; false gives a flat, non-rotating Earth.
    #[serde(default = "yes")]
    pub earth_rotation: bool,
    /// The atmosphere.
    #[serde(default)]
    pub atmosphere: AtmosphereSpec,
    /// The wind.
    #[serde(default)]
    pub wind: WindSpec,
}

fn yes() -> bool {
    true
}

/// Gravity.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq, Default, utoipa::ToSchema)]
#[serde(deny_unknown_fields, rename_all = "snake_case")]
pub enum GravitySpec {
    /// WGS84 normal gravity.
    #[default]
    Normal,
    /// Constant, m/s².
    #[serde(rename = "constant_m_s2")]
    Constant(f64),
}

/// The atmosphere.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq, Default, utoipa::ToSchema)]
#[serde(deny_unknown_fields, rename_all = "snake_case")]
pub enum AtmosphereSpec {
    /// US Standard Atmosphere 1976.
    #[default]
    Isa,
    /// A table against height above sea level.
    Table {
        /// Heights, m.
        height_m: Vec<f64>,
        /// Pressures, Pa.
        pressure_pa: Vec<f64>,
        /// Temperatures, K.
        temperature_k: Vec<f64>,
    },
}

/// The wind (where it blows to: east and north components).
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq, utoipa::ToSchema)]
#[serde(deny_unknown_fields, rename_all = "snake_case")]
pub enum WindSpec {
    /// The same at every height.
    Constant {
        /// Towards east, m/s.
        east_m_s: f64,
        /// Towards north, m/s.
        north_m_s: f64,
    },
    /// A table against height above sea level.
    Table {
        /// Heights, m.
        height_m: Vec<f64>,
        /// Towards east, m/s.
        east_m_s: Vec<f64>,
        /// Towards north, m/s.
        north_m_s: Vec<f64>,
    },
    /// The same at every height, as a forecast gives it: a speed and the direction it blows
    /// from, degrees clockwise from north (270: a west wind, blowing towards the east).
    From {
        /// Speed, m/s, >= 0.
        speed_m_s: f64,
        /// Where it blows from, degrees clockwise from north.
        from_deg: f64,
    },
}

impl Default for WindSpec {
    fn default() -> Self {
        WindSpec::Constant { east_m_s: 0.0, north_m_s: 0.0 }
    }
}

/// East and north components of a wind of `speed` blowing from the bearing `from_deg`: towards
/// the opposite bearing, so u = −s sin φ, v = −s cos φ (the meteorological convention, WMO-No. 8,
/// "Guide to Instruments and Methods of Observation", 2018, vol. I, ch. 5, §5.1.1).
pub fn from_bearing(speed_m_s: f64, from_deg: f64) -> (f64, f64) {
    let (s, c) = from_deg.to_radians().sin_cos();
    (-speed_m_s * s, -speed_m_s * c)
}

impl EnvironmentSpec {
    /// Checks the site, the air and the wind and builds the environment.
    pub fn build(&self) -> Result<Environment, FieldError> {
        let e = self;
        let lat = finite("environment.latitude_deg", e.latitude_deg)?;
        if lat.abs() > 90.0 {
            return Err(err("environment.latitude_deg", "must be within ±90"));
        }
        let lon = finite("environment.longitude_deg", e.longitude_deg)?;
        let n = finite("environment.geoid_undulation_m", e.geoid_undulation_m)?;
        // Heights above sea level are h − N (spec: Events and termination, Heights).
        let elev = match (e.elevation_m, e.ellipsoidal_height_m) {
            (Some(asl), None) => finite("environment.elevation_m", asl)?,
            (None, Some(h)) => finite("environment.ellipsoidal_height_m", h)? - n,
            (Some(_), Some(_)) => {
                return Err(err(
                    "environment.ellipsoidal_height_m",
                    "give either elevation_m or ellipsoidal_height_m, not both",
                ))
            }
            (None, None) => return Err(err("environment.elevation_m", "required (or ellipsoidal_height_m)")),
        };
        let model = match (&e.gravity, e.earth_rotation) {
            (GravitySpec::Normal, rotating) => EarthModel::Wgs84 { rotating },
            (GravitySpec::Constant(g), false) => {
                EarthModel::Flat { g_m_s2: positive("environment.gravity.constant_m_s2", *g)? }
            }
            (GravitySpec::Constant(g), true) => EarthModel::Wgs84ConstantGravity {
                g_m_s2: positive("environment.gravity.constant_m_s2", *g)?,
                rotating: true,
            },
        };
        let site = Geodetic { lat_rad: lat.to_radians(), lon_rad: lon.to_radians(), h_m: elev + n };
        let earth = Earth::new(site, n, model).map_err(|e| err("environment", e.to_string()))?;
        let atmosphere = match &e.atmosphere {
            AtmosphereSpec::Isa => Atmosphere::Isa1976,
            AtmosphereSpec::Table { height_m, pressure_pa, temperature_k } => Atmosphere::Table(
                AtmosphereTable::new(height_m.clone(), pressure_pa.clone(), temperature_k.clone())
                    .map_err(|e| err("environment.atmosphere.table", e.to_string()))?,
            ),
        };
        let wind = match &e.wind {
            WindSpec::Constant { east_m_s, north_m_s } => Wind::Constant(Vec3::new(
                finite("environment.wind.constant.east_m_s", *east_m_s)?,
                finite("environment.wind.constant.north_m_s", *north_m_s)?,
                0.0,
            )),
            WindSpec::From { speed_m_s, from_deg } => {
                let speed = super::non_negative("environment.wind.from.speed_m_s", *speed_m_s)?;
                let (e, n) = from_bearing(speed, finite("environment.wind.from.from_deg", *from_deg)?);
                Wind::Constant(Vec3::new(e, n, 0.0))
            }
            WindSpec::Table { height_m, east_m_s, north_m_s } => Wind::Table(
                WindTable::new(height_m.clone(), east_m_s.clone(), north_m_s.clone())
                    .map_err(|e| err("environment.wind.table", e.to_string()))?,
            ),
        };
        // Check the air at the pad now, so a table that misses the site is a 422, not a flight error.
        atmosphere.air(elev).map_err(|e| err("environment.atmosphere", format!("at the site's elevation: {e}")))?;

        Ok(Environment { earth, atmosphere, wind })
    }
}
