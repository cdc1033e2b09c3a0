//! The flight description on the wire: one JSON document, `Flight`, with `rocket`, `motors`,
//! `parachutes`, `environment`, `launch` and `settings`. Serde types with
//! `deny_unknown_fields`, turned into the engine's checked `Simulation` by [`Flight::build`],
//! which names the field path and the reason of every error
//! (`rocket.components[2].span_m: must be > 0`). SI units, named in the fields; degrees only
//! where a field says `_deg`.

use hpr_engine::aero::{Aerodynamics, Drag, MachTable};
use hpr_engine::atmosphere::{Atmosphere, AtmosphereTable, Wind, WindTable};
use hpr_engine::earth::{Earth, EarthModel, Geodetic};
use hpr_engine::frames::{Mat3, Vec3};
use hpr_engine::motor::{self, Grains, Motor, Propellant, ThrustCurve};
use hpr_engine::ode::Method;
use hpr_engine::rocket::{self, Airframe, MassOverride, PartMass, Placed};
use hpr_engine::sim::{FlightSettings, Parachute, Rail, Simulation, Trigger};
use hpr_engine::vehicle::{Guide, MotorMount, Vehicle};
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
    /// Site, gravity, air, wind.
    pub environment: EnvironmentSpec,
    /// The rail.
    pub launch: LaunchSpec,
    /// Integration settings and limits.
    #[serde(default)]
    pub settings: SettingsSpec,
}

/// The airframe.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct RocketSpec {
    /// Components, ordered from the nose tip.
    pub components: Vec<ComponentSpec>,
    /// Declared dry mass properties of everything but the motors, replacing the computed ones.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass_override: Option<MassOverrideSpec>,
    /// Reference diameter, m (default: the largest body diameter).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reference_diameter_m: Option<f64>,
    /// The aerodynamic model.
    pub aerodynamics: AeroSpec,
}

/// Declared mass properties (RocketPy's `Rocket(mass, inertia, center_of_mass_without_motor)`).
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct MassOverrideSpec {
    /// Mass without motors, kg.
    pub mass_kg: f64,
    /// Centre of mass, m aft of the nose tip.
    pub cg_station_m: f64,
    /// Inertia about that centre: [I_11, I_22, I_33] (transverse, transverse, axial) or the six
    /// [I_11, I_22, I_33, I_12, I_13, I_23], kg·m².
    pub inertia_kg_m2: Vec<f64>,
}

/// How a part's mass is given.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq, utoipa::ToSchema)]
#[serde(deny_unknown_fields, untagged)]
pub enum PartMassSpec {
    /// A weighed mass, optionally with its centre from the part's forward end.
    Given {
        /// kg.
        mass_kg: f64,
        /// m aft of the part's forward end.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        cg_from_fore_m: Option<f64>,
    },
    /// A material.
    Material {
        /// kg/m³.
        density_kg_m3: f64,
        /// m; solid when absent.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        wall_thickness_m: Option<f64>,
    },
}

impl Default for PartMassSpec {
    fn default() -> Self {
        PartMassSpec::Given { mass_kg: 0.0, cg_from_fore_m: None }
    }
}

/// Nose-cone profiles.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, utoipa::ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum NoseShapeSpec {
    /// Straight cone.
    Conical,
    /// Tangent ogive.
    Ogive,
    /// Von Kármán (Haack, C = 0).
    VonKarman,
    /// LV-Haack (C = 1/3).
    LvHaack,
    /// Parabolic series with K = 0.5 ("parabolic").
    Parabolic,
    /// Power series with n = 0.5.
    PowerHalf,
    /// Elliptical.
    Elliptical,
    /// Haack series with parameter C (0 von Kármán, 1/3 LV-Haack).
    Haack {
        /// C.
        c: f64,
    },
    /// Parabolic series with parameter K (0 cone, 0.5 half, 0.75 three-quarter, 1 full).
    ParabolicSeries {
        /// K.
        k: f64,
    },
    /// Power series r = R (x/L)^n, 0 < n ≤ 1.
    PowerSeries {
        /// n.
        n: f64,
    },
}

/// One airframe component, `kind`-tagged; `station_m` is its forward end, m aft of the nose tip.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq, utoipa::ToSchema)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum ComponentSpec {
    /// A nose cone.
    NoseCone {
        /// Station of the tip, m.
        #[serde(default)]
        station_m: f64,
        /// Profile.
        shape: NoseShapeSpec,
        /// Length, m.
        length_m: f64,
        /// Base radius, m.
        base_radius_m: f64,
        /// Mass.
        #[serde(default)]
        mass: PartMassSpec,
    },
    /// A body tube.
    BodyTube {
        /// Station of the forward end, m.
        station_m: f64,
        /// Length, m.
        length_m: f64,
        /// Outer radius, m.
        radius_m: f64,
        /// Mass.
        #[serde(default)]
        mass: PartMassSpec,
    },
    /// A conical transition (shoulder or boattail).
    Transition {
        /// Station of the forward end, m.
        station_m: f64,
        /// Length, m.
        length_m: f64,
        /// Forward radius, m.
        fore_radius_m: f64,
        /// Aft radius, m.
        aft_radius_m: f64,
        /// Mass.
        #[serde(default)]
        mass: PartMassSpec,
    },
    /// A set of trapezoidal fins.
    FinSet {
        /// Station of the root chord's leading edge, m.
        station_m: f64,
        /// Number of fins.
        count: u32,
        /// Root chord, m.
        root_chord_m: f64,
        /// Tip chord, m.
        tip_chord_m: f64,
        /// Span, m.
        span_m: f64,
        /// Leading-edge sweep length, m.
        #[serde(default)]
        sweep_m: f64,
        /// Thickness, m.
        #[serde(default)]
        thickness_m: f64,
        /// Cant, degrees.
        #[serde(default)]
        cant_deg: f64,
        /// Body radius at the root, m.
        body_radius_m: f64,
        /// Section lift slope, per radian (default 2π, a flat plate).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        section_lift_slope_per_rad: Option<f64>,
        /// Mass.
        #[serde(default)]
        mass: PartMassSpec,
    },
    /// A rail button.
    RailButton {
        /// Station of its forward edge, m.
        station_m: f64,
        /// Outer diameter, m.
        outer_diameter_m: f64,
        /// Mass, kg.
        #[serde(default)]
        mass_kg: f64,
    },
    /// A launch lug.
    LaunchLug {
        /// Station of its forward end, m.
        station_m: f64,
        /// Length, m.
        length_m: f64,
        /// Mass, kg.
        #[serde(default)]
        mass_kg: f64,
    },
    /// A point mass on the axis.
    PointMass {
        /// Station, m.
        station_m: f64,
        /// Mass, kg.
        mass_kg: f64,
    },
}

/// A drag coefficient: a constant, or a table of [Mach, C_D] pairs (linear, constant beyond).
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq, utoipa::ToSchema)]
#[serde(untagged)]
pub enum CdSpec {
    /// One value.
    Constant(f64),
    /// [[Mach, C_D], …].
    Table(Vec<[f64; 2]>),
}

/// The aerodynamics.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct AeroSpec {
    /// Declared drag, power off (RocketPy's `power_off_drag`).
    pub power_off_drag: CdSpec,
    /// Declared drag, power on (default: the power-off drag).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub power_on_drag: Option<CdSpec>,
    /// Normal-force model: `barrowman` (per component, the default) or `none`.
    #[serde(default)]
    pub normal_force: NormalForceSpec,
}

/// Normal-force models.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Default, utoipa::ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum NormalForceSpec {
    /// Barrowman per component (nose, transitions, fins).
    #[default]
    Barrowman,
    /// None: drag only.
    None,
}

/// A motor at its station.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct MotorSpec {
    /// Station of the nozzle exit, m aft of the nose tip.
    pub nozzle_station_m: f64,
    /// Ignition time, s.
    #[serde(default)]
    pub ignition_s: f64,
    /// The thrust curve.
    pub thrust: ThrustSpec,
    /// Propellant mass, kg (default: the `.eng` file's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub propellant_mass_kg: Option<f64>,
    /// Dry mass, kg (default: the `.eng` file's total less propellant).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dry_mass_kg: Option<f64>,
    /// Centre of dry mass, m forward of the nozzle exit (default: half the motor's length).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dry_cg_m: Option<f64>,
    /// Dry inertia about the centre of dry mass: [transverse, axial], kg·m² (default: a solid
    /// cylinder of the motor's size).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dry_inertia_kg_m2: Option<[f64; 2]>,
    /// Motor length, m (default: the `.eng` file's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub length_m: Option<f64>,
    /// Motor diameter, m (default: the `.eng` file's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub diameter_m: Option<f64>,
    /// Propellant centre, m forward of the nozzle exit (lumped propellant; default mid-length).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub propellant_cg_m: Option<f64>,
    /// RocketPy `SolidMotor` grains; without them the propellant is a lumped cylinder.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub grains: Option<GrainsSpec>,
    /// Nozzle exit radius, m.
    #[serde(default)]
    pub nozzle_exit_radius_m: f64,
    /// The pressure the curve was measured at, Pa (thrust is corrected to ambient pressure).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reference_pressure_pa: Option<f64>,
}

/// Grain data (RocketPy `SolidMotor`).
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct GrainsSpec {
    /// Grain count.
    pub count: u32,
    /// Density, kg/m³.
    pub density_kg_m3: f64,
    /// Outer radius, m.
    pub outer_radius_m: f64,
    /// Initial inner radius, m.
    pub initial_inner_radius_m: f64,
    /// Initial height, m.
    pub initial_height_m: f64,
    /// Separation, m.
    pub separation_m: f64,
    /// Centre of the grain stack, m forward of the nozzle exit.
    pub cg_m: f64,
}

/// A thrust curve.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq, utoipa::ToSchema)]
#[serde(deny_unknown_fields, rename_all = "snake_case")]
pub enum ThrustSpec {
    /// Inline [[t, F], …] points, s and N.
    Points(Vec<[f64; 2]>),
    /// The text of a RASP `.eng` file, and which motor of it (default the first).
    Eng {
        /// File text.
        text: String,
        /// Designation to pick.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        designation: Option<String>,
    },
    /// Two-column CSV text: time (s), thrust (N); a non-numeric first line is a header.
    Csv(String),
    /// hpr's own parametric curve: a 5% rise, a linear burn from `start` to `end` of the
    /// average thrust, and a 5% tail-off, scaled to the total impulse.
    Parametric {
        /// Total impulse, N·s.
        total_impulse_ns: f64,
        /// Burn time, s.
        burn_time_s: f64,
        /// Thrust at the start of the burn over the average (1 neutral, >1 regressive).
        #[serde(default = "one")]
        start_over_average: f64,
    },
}

fn one() -> f64 {
    1.0
}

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
    /// After another parachute (by index) opens.
    AfterParachute {
        /// Index in `parachutes`.
        index: usize,
        /// Delay, s.
        delay_s: f64,
    },
}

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
}

impl Default for WindSpec {
    fn default() -> Self {
        WindSpec::Constant { east_m_s: 0.0, north_m_s: 0.0 }
    }
}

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

fn cd_table(path: &str, cd: &CdSpec) -> Result<MachTable, FieldError> {
    match cd {
        CdSpec::Constant(c) => Ok(MachTable::constant(non_negative(path, *c)?)),
        CdSpec::Table(rows) => {
            if rows.iter().any(|r| !(r[1] >= 0.0)) {
                return Err(err(path, "drag coefficients must be >= 0"));
            }
            MachTable::new(path, rows.iter().map(|r| r[0]).collect(), rows.iter().map(|r| r[1]).collect())
                .map_err(|e| err(path, e.to_string().split_once(": ").map_or(e.to_string(), |x| x.1.to_string())))
        }
    }
}

fn part_mass(path: &str, m: &PartMassSpec) -> Result<PartMass, FieldError> {
    Ok(match m {
        PartMassSpec::Given { mass_kg, cg_from_fore_m } => PartMass::Given {
            mass_kg: non_negative(&format!("{path}.mass_kg"), *mass_kg)?,
            cg_from_fore_m: cg_from_fore_m.map(|c| finite(&format!("{path}.cg_from_fore_m"), c)).transpose()?,
        },
        PartMassSpec::Material { density_kg_m3, wall_thickness_m } => PartMass::Material {
            density_kg_m3: non_negative(&format!("{path}.density_kg_m3"), *density_kg_m3)?,
            wall_thickness_m: wall_thickness_m.map(|w| positive(&format!("{path}.wall_thickness_m"), w)).transpose()?,
        },
    })
}

impl ComponentSpec {
    fn to_engine(&self, path: &str) -> Result<Placed, FieldError> {
        use rocket::Component as C;
        let pm = |m: &PartMassSpec| part_mass(&format!("{path}.mass"), m);
        let (station_m, component) = match self {
            ComponentSpec::NoseCone { station_m, shape, length_m, base_radius_m, mass } => {
                let shape = match shape {
                    NoseShapeSpec::Conical => rocket::NoseShape::Conical,
                    NoseShapeSpec::Ogive => rocket::NoseShape::Ogive,
                    NoseShapeSpec::VonKarman => rocket::NoseShape::VonKarman,
                    NoseShapeSpec::LvHaack => rocket::NoseShape::Haack { c: 1.0 / 3.0 },
                    NoseShapeSpec::Parabolic => rocket::NoseShape::Parabolic { k: 0.5 },
                    NoseShapeSpec::PowerHalf => rocket::NoseShape::PowerSeries { n: 0.5 },
                    NoseShapeSpec::Elliptical => rocket::NoseShape::Elliptical,
                    NoseShapeSpec::Haack { c } => rocket::NoseShape::Haack { c: *c },
                    NoseShapeSpec::ParabolicSeries { k } => rocket::NoseShape::Parabolic { k: *k },
                    NoseShapeSpec::PowerSeries { n } => rocket::NoseShape::PowerSeries { n: *n },
                };
                (
                    *station_m,
                    C::NoseCone(rocket::NoseCone {
                        shape,
                        length_m: *length_m,
                        base_radius_m: *base_radius_m,
                        mass: pm(mass)?,
                    }),
                )
            }
            ComponentSpec::BodyTube { station_m, length_m, radius_m, mass } => (
                *station_m,
                C::BodyTube(rocket::BodyTube { length_m: *length_m, radius_m: *radius_m, mass: pm(mass)? }),
            ),
            ComponentSpec::Transition { station_m, length_m, fore_radius_m, aft_radius_m, mass } => (
                *station_m,
                C::Transition(rocket::Transition {
                    length_m: *length_m,
                    fore_radius_m: *fore_radius_m,
                    aft_radius_m: *aft_radius_m,
                    mass: pm(mass)?,
                }),
            ),
            ComponentSpec::FinSet {
                station_m,
                count,
                root_chord_m,
                tip_chord_m,
                span_m,
                sweep_m,
                thickness_m,
                cant_deg,
                body_radius_m,
                section_lift_slope_per_rad,
                mass,
            } => (
                *station_m,
                C::FinSet(rocket::FinSet {
                    count: *count,
                    root_chord_m: *root_chord_m,
                    tip_chord_m: *tip_chord_m,
                    span_m: *span_m,
                    sweep_m: *sweep_m,
                    thickness_m: *thickness_m,
                    cant_rad: finite(&format!("{path}.cant_deg"), *cant_deg)?.to_radians(),
                    body_radius_m: *body_radius_m,
                    section_lift_slope_per_rad: *section_lift_slope_per_rad,
                    mass: pm(mass)?,
                }),
            ),
            ComponentSpec::RailButton { station_m, outer_diameter_m, mass_kg } => (
                *station_m,
                C::RailButton(rocket::RailButton { outer_diameter_m: *outer_diameter_m, mass_kg: *mass_kg }),
            ),
            ComponentSpec::LaunchLug { station_m, length_m, mass_kg } => {
                (*station_m, C::LaunchLug(rocket::LaunchLug { length_m: *length_m, mass_kg: *mass_kg }))
            }
            ComponentSpec::PointMass { station_m, mass_kg } => {
                (*station_m, C::PointMass(rocket::PointMass { mass_kg: *mass_kg }))
            }
        };
        Ok(Placed { station_m, component })
    }
}

/// Engine errors from the rocket module carry paths from the airframe; prefix them.
fn rocket_err(e: rocket::RocketError) -> FieldError {
    match e {
        rocket::RocketError::Invalid { path, reason } => err(format!("rocket.{path}"), reason),
        #[allow(unreachable_patterns)]
        other => err("rocket", other.to_string()),
    }
}

fn motor_err(prefix: &str, e: motor::MotorError) -> FieldError {
    match e {
        motor::MotorError::Invalid { field, reason } => err(format!("{prefix}.{field}"), reason),
        motor::MotorError::Eng { line, reason } => {
            err(format!("{prefix}.thrust.eng.text"), format!("line {line}: {reason}"))
        }
        #[allow(unreachable_patterns)]
        other => err(prefix, other.to_string()),
    }
}

/// Parses two-column CSV text of (t, F).
pub fn parse_csv_curve(text: &str) -> Result<Vec<(f64, f64)>, String> {
    let mut pts = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let mut it = line.split([',', ';', '\t']).map(str::trim);
        let (a, b) = (it.next().unwrap_or(""), it.next().unwrap_or(""));
        match (a.parse::<f64>(), b.parse::<f64>()) {
            (Ok(t), Ok(f)) => pts.push((t, f)),
            _ if i == 0 && pts.is_empty() => continue, // a header line
            _ => return Err(format!("line {}: expected two numbers, got {line:?}", i + 1)),
        }
    }
    Ok(pts)
}

/// hpr's parametric curve (see [`ThrustSpec::Parametric`]).
pub fn parametric_curve(total_impulse_ns: f64, burn_time_s: f64, start_over_average: f64) -> Vec<(f64, f64)> {
    // Shape on unit time and unit average: rise over 5%, linear from s to 2 − s over the
    // middle, tail-off over the last 5%; then scaled so the integral is the total impulse.
    let s = start_over_average;
    let e = 2.0 - s;
    let shape = [(0.0, 0.0), (0.05, s), (0.95, e), (1.0, 0.0)];
    let area: f64 = shape.windows(2).map(|w| 0.5 * (w[0].1 + w[1].1) * (w[1].0 - w[0].0)).sum();
    let k = total_impulse_ns / (area * burn_time_s);
    shape.iter().map(|(t, f)| (t * burn_time_s, f * k)).collect()
}

impl MotorSpec {
    fn to_engine(&self, path: &str) -> Result<MotorMount, FieldError> {
        let p = |f: &str| format!("{path}.{f}");
        let mut eng_dims: Option<(f64, f64, f64, f64)> = None; // (diameter, length, propellant, total)
        let points: Vec<(f64, f64)> = match &self.thrust {
            ThrustSpec::Points(v) => v.iter().map(|r| (r[0], r[1])).collect(),
            ThrustSpec::Csv(text) => parse_csv_curve(text).map_err(|e| err(p("thrust.csv"), e))?,
            ThrustSpec::Eng { text, designation } => {
                // The file's bytes are ISO-8859-1; JSON carried them as characters, so each
                // character below U+0100 is its byte again.
                let bytes: Vec<u8> =
                    text.chars().map(|c| if (c as u32) < 0x100 { c as u32 as u8 } else { b'?' }).collect();
                let motors = motor::parse_eng(&bytes).map_err(|e| motor_err(path, e))?;
                let m = match designation {
                    Some(d) => motors
                        .into_iter()
                        .find(|m| &m.designation == d)
                        .ok_or_else(|| err(p("thrust.eng.designation"), "no motor of that designation in the file"))?,
                    None => {
                        motors.into_iter().next().ok_or_else(|| err(p("thrust.eng.text"), "no motor in the file"))?
                    }
                };
                eng_dims = Some((m.diameter_m, m.length_m, m.propellant_mass_kg, m.total_mass_kg));
                m.curve.knots_s().iter().copied().zip(m.curve.thrusts_n().iter().copied()).collect()
            }
            ThrustSpec::Parametric { total_impulse_ns, burn_time_s, start_over_average } => {
                positive(&p("thrust.parametric.total_impulse_ns"), *total_impulse_ns)?;
                positive(&p("thrust.parametric.burn_time_s"), *burn_time_s)?;
                if !(*start_over_average > 0.0 && *start_over_average < 2.0) {
                    return Err(err(p("thrust.parametric.start_over_average"), "must be between 0 and 2"));
                }
                parametric_curve(*total_impulse_ns, *burn_time_s, *start_over_average)
            }
        };
        let curve = ThrustCurve::new(points).map_err(|e| match e {
            motor::MotorError::Invalid { field, reason } => err(format!("{path}.thrust.{field}"), reason),
            other => motor_err(path, other),
        })?;
        let prop_mass = match (self.propellant_mass_kg, eng_dims, &self.grains) {
            (Some(m), _, _) => positive(&p("propellant_mass_kg"), m)?,
            (None, Some((_, _, m, _)), _) => m,
            (None, None, Some(_)) => f64::NAN, // from the grains below
            (None, None, None) => return Err(err(p("propellant_mass_kg"), "required without a .eng file or grains")),
        };
        let length = match (self.length_m, eng_dims) {
            (Some(l), _) => positive(&p("length_m"), l)?,
            (None, Some((_, l, _, _))) => l,
            (None, None) => f64::NAN,
        };
        let diameter = match (self.diameter_m, eng_dims) {
            (Some(d), _) => positive(&p("diameter_m"), d)?,
            (None, Some((d, _, _, _))) => d,
            (None, None) => f64::NAN,
        };
        let dry_mass = match (self.dry_mass_kg, eng_dims) {
            (Some(m), _) => non_negative(&p("dry_mass_kg"), m)?,
            (None, Some((_, _, mp, mt))) => mt - mp,
            (None, None) => return Err(err(p("dry_mass_kg"), "required without a .eng file")),
        };
        let need_size = |what: &str| err(p(what), "required without a .eng file (or give length_m and diameter_m)");
        let dry_cg = match self.dry_cg_m {
            Some(c) => finite(&p("dry_cg_m"), c)?,
            None if length.is_finite() => 0.5 * length,
            None => return Err(need_size("dry_cg_m")),
        };
        let dry_inertia = match self.dry_inertia_kg_m2 {
            Some([t, a]) => {
                (non_negative(&p("dry_inertia_kg_m2[0]"), t)?, non_negative(&p("dry_inertia_kg_m2[1]"), a)?)
            }
            None if length.is_finite() && diameter.is_finite() => {
                // A solid cylinder of the motor's size (Lumped: the same convention as the propellant).
                let r = 0.5 * diameter;
                (dry_mass * (3.0 * r * r + length * length) / 12.0, 0.5 * dry_mass * r * r)
            }
            None => return Err(need_size("dry_inertia_kg_m2")),
        };
        let propellant = match &self.grains {
            Some(g) => Propellant::Grains(Grains {
                count: g.count,
                density_kg_m3: g.density_kg_m3,
                outer_radius_m: g.outer_radius_m,
                initial_inner_radius_m: g.initial_inner_radius_m,
                initial_height_m: g.initial_height_m,
                separation_m: g.separation_m,
                cg_m: g.cg_m,
            }),
            None => {
                if !(length.is_finite() && diameter.is_finite()) {
                    return Err(need_size("length_m"));
                }
                Propellant::Lumped {
                    mass_kg: prop_mass,
                    cg_m: self
                        .propellant_cg_m
                        .map(|c| finite(&p("propellant_cg_m"), c))
                        .transpose()?
                        .unwrap_or(0.5 * length),
                    length_m: length,
                    radius_m: 0.5 * diameter,
                }
            }
        };
        let motor = Motor {
            curve,
            propellant,
            dry_mass_kg: dry_mass,
            dry_cg_m: dry_cg,
            dry_inertia_kgm2: dry_inertia,
            nozzle_exit_radius_m: non_negative(&p("nozzle_exit_radius_m"), self.nozzle_exit_radius_m)?,
            reference_pressure_pa: self
                .reference_pressure_pa
                .map(|v| positive(&p("reference_pressure_pa"), v))
                .transpose()?,
        };
        motor.validate().map_err(|e| motor_err(path, e))?;
        Ok(MotorMount {
            motor,
            nozzle_station_m: finite(&p("nozzle_station_m"), self.nozzle_station_m)?,
            ignition_s: non_negative(&p("ignition_s"), self.ignition_s)?,
        })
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
        // The airframe.
        let r = &self.rocket;
        let placed = r
            .components
            .iter()
            .enumerate()
            .map(|(i, c)| c.to_engine(&format!("rocket.components[{i}]")))
            .collect::<Result<Vec<_>, _>>()?;
        let mass_override = match &r.mass_override {
            None => None,
            Some(o) => {
                let p = "rocket.mass_override";
                let i = &o.inertia_kg_m2;
                let inertia = match i.len() {
                    3 => Mat3::diag(i[0], i[1], i[2]),
                    6 => Mat3::from_raw(nalgebra::Matrix3::new(i[0], i[3], i[4], i[3], i[1], i[5], i[4], i[5], i[2])),
                    _ => return Err(err(format!("{p}.inertia_kg_m2"), "must have 3 or 6 entries")),
                };
                Some(MassOverride { mass_kg: o.mass_kg, cg_station_m: o.cg_station_m, inertia_cg: inertia })
            }
        };
        let airframe = Airframe::new(placed, mass_override).map_err(rocket_err)?;
        let d_ref = match r.reference_diameter_m {
            Some(d) => positive("rocket.reference_diameter_m", d)?,
            None => airframe.reference_diameter_m(),
        };
        let area = core::f64::consts::PI * 0.25 * d_ref * d_ref;
        let power_off = cd_table("rocket.aerodynamics.power_off_drag", &r.aerodynamics.power_off_drag)?;
        let power_on = match &r.aerodynamics.power_on_drag {
            Some(cd) => cd_table("rocket.aerodynamics.power_on_drag", cd)?,
            None => power_off.clone(),
        };
        let (surfaces, roll) = match r.aerodynamics.normal_force {
            NormalForceSpec::Barrowman => (airframe.lift_surfaces(area), airframe.roll(area, d_ref)),
            NormalForceSpec::None => (Vec::new(), None),
        };
        let aero = Aerodynamics {
            reference_area_m2: area,
            reference_length_m: d_ref,
            drag: Drag { power_off, power_on },
            surfaces,
            roll,
            max_mach: rocket::LIFT_TABLE_MAX_MACH,
        };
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
        };
        vehicle.validate().map_err(|e| match e {
            hpr_engine::vehicle::VehicleError::Invalid { field, reason } => err(format!("vehicle.{field}"), reason),
            #[allow(unreachable_patterns)]
            other => err("vehicle", other.to_string()),
        })?;

        // The environment.
        let e = &self.environment;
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
            WindSpec::Table { height_m, east_m_s, north_m_s } => Wind::Table(
                WindTable::new(height_m.clone(), east_m_s.clone(), north_m_s.clone())
                    .map_err(|e| err("environment.wind.table", e.to_string()))?,
            ),
        };
        // Check the air at the pad now, so a table that misses the site is a 422, not a flight error.
        atmosphere.air(elev).map_err(|e| err("environment.atmosphere", format!("at the site's elevation: {e}")))?;

        // The rail.
        let l = &self.launch;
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

        // Recovery.
        let mut parachutes = Vec::new();
        for (i, c) in self.parachutes.iter().enumerate() {
            let p = format!("parachutes[{i}]");
            let trigger = match &c.trigger {
                TriggerSpec::Apogee => Trigger::Apogee,
                TriggerSpec::HeightM(h) => {
                    Trigger::HeightOnDescent(non_negative(&format!("{p}.trigger.height_m"), *h)?)
                }
                TriggerSpec::TimeS(t) => Trigger::Time(non_negative(&format!("{p}.trigger.time_s"), *t)?),
                TriggerSpec::AfterEvent { event, delay_s } => Trigger::AfterEvent {
                    event: event.clone(),
                    delay_s: non_negative(&format!("{p}.trigger.after_event.delay_s"), *delay_s)?,
                },
                TriggerSpec::AfterParachute { index, delay_s } => {
                    if *index >= self.parachutes.len() || *index == i {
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
            });
        }

        // Settings.
        let s = &self.settings;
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
        };
        let mut sim = Simulation::new(vehicle, hpr_engine::sim::Environment { earth, atmosphere, wind }, rail);
        sim.parachutes = parachutes;
        sim.settings = settings;
        sim.validate().map_err(|e| match e {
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
