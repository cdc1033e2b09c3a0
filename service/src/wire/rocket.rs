//! The airframe on the wire: its components from the nose tip, an optional declared dry mass,
//! the reference diameter and the aerodynamic model, checked into the engine's `Airframe` and
//! `Aerodynamics`.

use hpr_engine::aero::{Aerodynamics, Drag, MachTable};
use hpr_engine::frames::Mat3;
use hpr_engine::rocket::{self, Airframe, MassOverride, PartMass, Placed};
use serde::{Deserialize, Serialize};

use super::{err, finite, non_negative, positive, FieldError};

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

impl RocketSpec {
    /// Checks the airframe and builds it with its aerodynamics.
    pub(super) fn build(&self) -> Result<(Airframe, Aerodynamics), FieldError> {
        let r = self;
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
        Ok((airframe, aero))
    }
}
