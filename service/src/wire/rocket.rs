//! The airframe on the wire: its components from the nose tip, an optional declared dry mass,
//! the reference diameter and the aerodynamic model, checked into the engine's `Airframe` and
//! `Aerodynamics`.
//!
//! Each component kind is its own struct (`NoseConeSpec`, `FinSetSpec`, …) in a `kind`-tagged
//! enum, so that code building a description names the fields it sets and takes the rest from
//! `Default`.

use hpr_engine::aero::{
    computed_drag_and_lift, computed_lift, Aerodynamics, BuildOptions, Drag, DragBuildup, Lift, MachAlphaTable,
    MachTable, NormalTable,
};
use hpr_engine::frames::Mat3;
use hpr_engine::rocket::{self, Airframe, MassOverride, PartMass, Placed};
use serde::{Deserialize, Serialize};

use super::{err, finite, non_negative, positive, FieldError};

/// The airframe.
#[derive(Clone, Debug, Default, Deserialize, Serialize, PartialEq, utoipa::ToSchema)]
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
    /// The aerodynamic model (default: everything computed from the components).
    #[serde(default)]
    pub aerodynamics: AeroSpec,
    /// Lines of action off the axis, for a rocket built off true (default: none).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub offsets: Option<OffsetsSpec>,
}

/// Where the aerodynamic force and the thrust act off the rocket's axis, as [x, y] in body axes,
/// m (ADR 0042): each adds the moment e × F. Body axes at launch: z along the rail, x horizontal
/// to the right of the rail's heading, y completing them (toward the rail's lower side); they
/// turn with the rocket. RocketPy's `add_cm_eccentricity(x, y)` is both at [−x, −y] in its body
/// axes.
#[derive(Clone, Debug, Default, Deserialize, Serialize, PartialEq, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct OffsetsSpec {
    /// The aerodynamic force's line (centre of pressure and drag) from the axis, m (default 0).
    #[serde(default)]
    pub aero_m: [f64; 2],
    /// The thrust's line from the axis, every motor's, m (default 0).
    #[serde(default)]
    pub thrust_m: [f64; 2],
}

/// Declared mass properties (RocketPy's `Rocket(mass, inertia, center_of_mass_without_motor)`).
#[derive(Clone, Debug, Default, Deserialize, Serialize, PartialEq, utoipa::ToSchema)]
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

/// Nose-cone and transition profiles.
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, utoipa::ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum NoseShapeSpec {
    /// Straight cone.
    #[default]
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
    /// OpenRocket's ogive with parameter κ in [0, 1]: 1 the tangent ogive, smaller values
    /// secant ogives, 0 a cone.
    OgiveSeries {
        /// κ.
        k: f64,
    },
}

/// A surface finish: one of OpenRocket's named finishes (its roughness heights, after Hoerner
/// 1965) or a roughness height.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, utoipa::ToSchema)]
#[serde(untagged, deny_unknown_fields)]
pub enum FinishSpec {
    /// A named finish.
    Named(FinishName),
    /// An equivalent sand-grain roughness height.
    Roughness {
        /// m.
        roughness_m: f64,
    },
}

impl Default for FinishSpec {
    fn default() -> Self {
        FinishSpec::Named(FinishName::Normal)
    }
}

/// OpenRocket's named finishes and their roughness heights.
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq, utoipa::ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum FinishName {
    /// Rough, 500 µm.
    Rough,
    /// Rough unfinished, 250 µm.
    RoughUnfinished,
    /// Unfinished, 150 µm.
    Unfinished,
    /// Regular paint, 60 µm (the default).
    #[default]
    Normal,
    /// Smooth paint, 20 µm.
    Smooth,
    /// Optimum paint, 5 µm.
    Optimum,
    /// Polished, 2 µm.
    Polished,
    /// Finished and polished, 0.5 µm.
    FinishPolished,
    /// Mirror, 0.
    Mirror,
}

impl FinishSpec {
    fn roughness_m(&self) -> f64 {
        match self {
            FinishSpec::Roughness { roughness_m } => *roughness_m,
            FinishSpec::Named(n) => match n {
                FinishName::Rough => 500e-6,
                FinishName::RoughUnfinished => 250e-6,
                FinishName::Unfinished => 150e-6,
                FinishName::Normal => 60e-6,
                FinishName::Smooth => 20e-6,
                FinishName::Optimum => 5e-6,
                FinishName::Polished => 2e-6,
                FinishName::FinishPolished => 0.5e-6,
                FinishName::Mirror => 0.0,
            },
        }
    }
}

/// A fin's cross-section.
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq, utoipa::ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum CrossSectionSpec {
    /// Square leading and trailing edges (the default).
    #[default]
    Square,
    /// Rounded edges.
    Rounded,
    /// A rounded leading edge and a tapering trailing edge.
    Airfoil,
}

fn is_default<T: Default + PartialEq>(v: &T) -> bool {
    *v == T::default()
}

/// A nose cone, its tip at `station_m`.
#[derive(Clone, Debug, Default, Deserialize, Serialize, PartialEq, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct NoseConeSpec {
    /// Station of the tip, m.
    #[serde(default)]
    pub station_m: f64,
    /// Profile.
    pub shape: NoseShapeSpec,
    /// Length, m.
    pub length_m: f64,
    /// Base radius, m.
    pub base_radius_m: f64,
    /// Surface finish (default regular paint, 60 µm).
    #[serde(default, skip_serializing_if = "is_default")]
    pub finish: FinishSpec,
    /// A drag coefficient on the reference area replacing this part's computed drag.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cd_override: Option<f64>,
    /// Mass.
    #[serde(default)]
    pub mass: PartMassSpec,
}

/// A body tube.
#[derive(Clone, Debug, Default, Deserialize, Serialize, PartialEq, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct BodyTubeSpec {
    /// Station of the forward end, m.
    pub station_m: f64,
    /// Length, m.
    pub length_m: f64,
    /// Outer radius, m.
    pub radius_m: f64,
    /// Surface finish (default regular paint, 60 µm).
    #[serde(default, skip_serializing_if = "is_default")]
    pub finish: FinishSpec,
    /// A drag coefficient on the reference area replacing this part's computed drag.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cd_override: Option<f64>,
    /// Mass.
    #[serde(default)]
    pub mass: PartMassSpec,
}

/// A transition (shoulder or boattail): a nose profile of base |r_aft − r_fore| standing on the
/// smaller radius, tip at the smaller end; conical by default.
#[derive(Clone, Debug, Default, Deserialize, Serialize, PartialEq, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct TransitionSpec {
    /// Station of the forward end, m.
    pub station_m: f64,
    /// Length, m.
    pub length_m: f64,
    /// Forward radius, m.
    pub fore_radius_m: f64,
    /// Aft radius, m.
    pub aft_radius_m: f64,
    /// Profile (default conical).
    #[serde(default, skip_serializing_if = "is_default")]
    pub shape: NoseShapeSpec,
    /// Surface finish (default regular paint, 60 µm).
    #[serde(default, skip_serializing_if = "is_default")]
    pub finish: FinishSpec,
    /// A drag coefficient on the reference area replacing this part's computed drag.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cd_override: Option<f64>,
    /// Mass.
    #[serde(default)]
    pub mass: PartMassSpec,
}

/// What every fin set shares: count, thickness, cant, body radius, section slope,
/// cross-section, roll position, finish and mass.
macro_rules! fin_set_spec {
    ($(#[$doc:meta])* $name:ident { $($(#[$fdoc:meta])* pub $field:ident: $ty:ty,)* }) => {
        $(#[$doc])*
        #[derive(Clone, Debug, Default, Deserialize, Serialize, PartialEq, utoipa::ToSchema)]
        #[serde(deny_unknown_fields)]
        pub struct $name {
            /// Station of the root chord's leading edge, m.
            pub station_m: f64,
            /// Number of fins, 1 to 64.
            #[schema(minimum = 1, maximum = 64)]
            pub count: u32,
            $($(#[$fdoc])* pub $field: $ty,)*
            /// Thickness, m.
            #[serde(default)]
            pub thickness_m: f64,
            /// Cant, degrees.
            #[serde(default)]
            pub cant_deg: f64,
            /// Body radius at the root, m.
            pub body_radius_m: f64,
            /// Section lift slope, per radian (default 2π, a flat plate).
            #[serde(default, skip_serializing_if = "Option::is_none")]
            pub section_lift_slope_per_rad: Option<f64>,
            /// Cross-section of the edges (default square).
            #[serde(default, skip_serializing_if = "is_default")]
            pub cross_section: CrossSectionSpec,
            /// Roll position of the first fin, degrees from x_B toward y_B (default 0).
            #[serde(default, skip_serializing_if = "is_default")]
            pub roll_deg: f64,
            /// Surface finish (default regular paint, 60 µm).
            #[serde(default, skip_serializing_if = "is_default")]
            pub finish: FinishSpec,
            /// A drag coefficient on the reference area replacing this set's computed drag.
            #[serde(default, skip_serializing_if = "Option::is_none")]
            pub cd_override: Option<f64>,
            /// Mass of the whole set.
            #[serde(default)]
            pub mass: PartMassSpec,
        }
    };
}

fin_set_spec! {
    /// A set of trapezoidal fins.
    FinSetSpec {
        /// Root chord, m.
        pub root_chord_m: f64,
        /// Tip chord, m.
        pub tip_chord_m: f64,
        /// Span, m.
        pub span_m: f64,
        /// Leading-edge sweep length, m.
        #[serde(default)]
        pub sweep_m: f64,
    }
}

fin_set_spec! {
    /// A set of elliptical fins: half an ellipse on the root chord.
    EllipticalFinSetSpec {
        /// Root chord, m.
        pub root_chord_m: f64,
        /// Span, m.
        pub span_m: f64,
    }
}

fin_set_spec! {
    /// A set of free-form fins: one fin's outline as points (x aft of the root's leading edge,
    /// y out from the root), from [0, 0] round to the root's trailing edge [c_r, 0].
    FreeFormFinSetSpec {
        /// The outline's points [x, y], m.
        pub points_m: Vec<[f64; 2]>,
    }
}

/// A set of tube fins: short tubes along the body, touching it, spaced evenly round it.
#[derive(Clone, Debug, Default, Deserialize, Serialize, PartialEq, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct TubeFinSetSpec {
    /// Station of the tubes' forward ends, m.
    pub station_m: f64,
    /// Number of tubes, 1 to 64.
    #[schema(minimum = 1, maximum = 64)]
    pub count: u32,
    /// Length of each tube, m.
    pub length_m: f64,
    /// Outer radius of each tube, m.
    pub outer_radius_m: f64,
    /// Inner radius of each tube, m.
    pub inner_radius_m: f64,
    /// Body radius where they sit, m.
    pub body_radius_m: f64,
    /// Roll position of the first tube, degrees from x_B toward y_B (default 0).
    #[serde(default, skip_serializing_if = "is_default")]
    pub roll_deg: f64,
    /// Surface finish (default regular paint, 60 µm).
    #[serde(default, skip_serializing_if = "is_default")]
    pub finish: FinishSpec,
    /// A drag coefficient on the reference area replacing this set's computed drag.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cd_override: Option<f64>,
    /// Mass of the whole set.
    #[serde(default)]
    pub mass: PartMassSpec,
}

/// A rail button. Its drag needs its height; without one it is OpenRocket's default 1010
/// button scaled to the outer diameter (height = outer diameter, notch 0.82 of it, base and
/// flange 0.21 of the height each).
#[derive(Clone, Debug, Default, Deserialize, Serialize, PartialEq, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct RailButtonSpec {
    /// Station of its forward edge, m.
    pub station_m: f64,
    /// Outer diameter, m.
    pub outer_diameter_m: f64,
    /// Height above the body, m (default the outer diameter).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub height_m: Option<f64>,
    /// Diameter of the notch, m (default 0.82 of the outer).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inner_diameter_m: Option<f64>,
    /// Height of the standoff below the notch, m (default 0.21 of the height).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub base_height_m: Option<f64>,
    /// Height of the flange above the notch, m (default 0.21 of the height).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub flange_height_m: Option<f64>,
    /// Surface finish (default regular paint, 60 µm).
    #[serde(default, skip_serializing_if = "is_default")]
    pub finish: FinishSpec,
    /// A drag coefficient on the reference area replacing this part's computed drag.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cd_override: Option<f64>,
    /// Mass, kg.
    #[serde(default)]
    pub mass_kg: f64,
}

/// A launch lug: a short tube on the body. Its drag needs its diameters; without them it is
/// OpenRocket's default lug (10 mm outside, a 1 mm wall).
#[derive(Clone, Debug, Default, Deserialize, Serialize, PartialEq, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct LaunchLugSpec {
    /// Station of its forward end, m.
    pub station_m: f64,
    /// Length, m.
    pub length_m: f64,
    /// Outer diameter, m (default 0.010).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub outer_diameter_m: Option<f64>,
    /// Inner diameter, m (default the outer less 2 mm).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inner_diameter_m: Option<f64>,
    /// Surface finish (default regular paint, 60 µm).
    #[serde(default, skip_serializing_if = "is_default")]
    pub finish: FinishSpec,
    /// A drag coefficient on the reference area replacing this part's computed drag.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cd_override: Option<f64>,
    /// Mass, kg.
    #[serde(default)]
    pub mass_kg: f64,
}

/// A point mass on the axis.
#[derive(Clone, Debug, Default, Deserialize, Serialize, PartialEq, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct PointMassSpec {
    /// Station, m.
    pub station_m: f64,
    /// Mass, kg.
    pub mass_kg: f64,
}

/// One airframe component, `kind`-tagged; `station_m` is its forward end, m aft of the nose tip.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq, utoipa::ToSchema)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum ComponentSpec {
    /// A nose cone.
    NoseCone(NoseConeSpec),
    /// A body tube.
    BodyTube(BodyTubeSpec),
    /// A transition.
    Transition(TransitionSpec),
    /// A set of trapezoidal fins.
    FinSet(FinSetSpec),
    /// A set of elliptical fins.
    EllipticalFinSet(EllipticalFinSetSpec),
    /// A set of free-form fins.
    FreeFormFinSet(FreeFormFinSetSpec),
    /// A set of tube fins.
    TubeFinSet(TubeFinSetSpec),
    /// A rail button.
    RailButton(RailButtonSpec),
    /// A launch lug.
    LaunchLug(LaunchLugSpec),
    /// A point mass on the axis.
    PointMass(PointMassSpec),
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

/// The aerodynamics. With nothing given, drag, normal force and roll are all computed from the
/// components (docs/aerodynamics.md); a declared drag table or normal-force table replaces the
/// computed one.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct AeroSpec {
    /// Declared drag while no motor burns (RocketPy's `power_off_drag`, or a table from
    /// RASAero II or OpenRocket); absent: the computed drag.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub power_off_drag: Option<CdSpec>,
    /// Declared drag while a motor burns (default: the power-off drag); needs `power_off_drag`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub power_on_drag: Option<CdSpec>,
    /// A multiplier on the drag, declared or computed (default 1): a sweep disperses a real
    /// curve by dispersing this one factor.
    #[serde(default = "one")]
    pub drag_factor: f64,
    /// The normal-force model (default `computed`).
    #[serde(default)]
    pub normal_force: NormalForceSpec,
    /// A multiplier on the normal force, computed or declared (default 1).
    #[serde(default = "one")]
    pub normal_force_factor: f64,
    /// Body lift (tubes, noses and transitions, growing with sin²α) in the computed normal
    /// force (default true); RocketPy has none.
    #[serde(default = "yes", skip_serializing_if = "is_true")]
    pub body_lift: bool,
    /// A perfectly finished rocket: a laminar boundary layer below Re 5·10⁵ and roughness only
    /// above Re 10⁶ (OpenRocket's "perfect finish"; default false, fully turbulent).
    #[serde(default, skip_serializing_if = "is_default")]
    pub perfect_finish: bool,
}

fn one() -> f64 {
    1.0
}
fn yes() -> bool {
    true
}
fn is_true(v: &bool) -> bool {
    *v
}

impl Default for AeroSpec {
    fn default() -> Self {
        Self {
            power_off_drag: None,
            power_on_drag: None,
            drag_factor: 1.0,
            normal_force: NormalForceSpec::default(),
            normal_force_factor: 1.0,
            body_lift: true,
            perfect_finish: false,
        }
    }
}

/// Normal-force models.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq, Default, utoipa::ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum NormalForceSpec {
    /// Computed per component: Barrowman with compressibility below Mach 0.9, a transonic
    /// blend, supersonic strip theory to Mach 5, body lift (docs/aerodynamics.md).
    #[default]
    Computed,
    /// RocketPy 1.13.0's conventions: Barrowman's components with Diederich's fin correlation
    /// and RocketPy's β, no body lift (for comparisons with RocketPy; `barrowman` is an alias).
    #[serde(alias = "barrowman")]
    Rocketpy,
    /// None: drag only.
    None,
    /// A declared table of C_N and the centre of pressure against Mach and α (as RASAero II
    /// exports), replacing the computed normal force.
    Table(NormalForceTableSpec),
}

/// C_N and the centre of pressure on a Mach × α grid, bilinear between the points and held
/// beyond the ends.
#[derive(Clone, Debug, Default, Deserialize, Serialize, PartialEq, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct NormalForceTableSpec {
    /// Mach numbers, increasing, ≥ 0.
    pub mach: Vec<f64>,
    /// Angles of attack, degrees, increasing from 0.
    pub alpha_deg: Vec<f64>,
    /// C_N on the reference area: one row per Mach number, one value per angle.
    pub cn: Vec<Vec<f64>>,
    /// Centre of pressure, m aft of the nose tip: one row per Mach number, one value per angle.
    pub cp_station_m: Vec<Vec<f64>>,
}

/// A declared drag, every value times `factor` (the drag factor: one draw scales the whole
/// curve coherently).
fn cd_table(path: &str, cd: &CdSpec, factor: f64) -> Result<MachTable, FieldError> {
    match cd {
        CdSpec::Constant(c) => Ok(MachTable::constant(non_negative(path, *c)? * factor)),
        CdSpec::Table(rows) => {
            if rows.iter().any(|r| !(r[1] >= 0.0)) {
                return Err(err(path, "drag coefficients must be >= 0"));
            }
            MachTable::new(path, rows.iter().map(|r| r[0]).collect(), rows.iter().map(|r| r[1] * factor).collect())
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

fn shape(s: &NoseShapeSpec) -> rocket::NoseShape {
    use rocket::NoseShape as S;
    match *s {
        NoseShapeSpec::Conical => S::Conical,
        NoseShapeSpec::Ogive => S::Ogive,
        NoseShapeSpec::VonKarman => S::VonKarman,
        NoseShapeSpec::LvHaack => S::Haack { c: 1.0 / 3.0 },
        NoseShapeSpec::Parabolic => S::Parabolic { k: 0.5 },
        NoseShapeSpec::PowerHalf => S::PowerSeries { n: 0.5 },
        NoseShapeSpec::Elliptical => S::Elliptical,
        NoseShapeSpec::Haack { c } => S::Haack { c },
        NoseShapeSpec::ParabolicSeries { k } => S::Parabolic { k },
        NoseShapeSpec::PowerSeries { n } => S::PowerSeries { n },
        NoseShapeSpec::OgiveSeries { k } => S::OgiveSeries { k },
    }
}

fn surface(finish: &FinishSpec, cd_override: Option<f64>) -> rocket::Surface {
    rocket::Surface { roughness_m: finish.roughness_m(), cd_override }
}

/// A fin or tube count, bounded: the set's mass properties and loads are computed fin by fin.
fn fin_count(path: &str, count: u32) -> Result<u32, FieldError> {
    if !(1..=super::MAX_FIN_COUNT).contains(&count) {
        return Err(err(format!("{path}.count"), format!("must be from 1 to {}", super::MAX_FIN_COUNT)));
    }
    Ok(count)
}

/// The engine's fin set from the wire's shared fields and a planform.
#[allow(clippy::too_many_arguments)]
fn fin_set(
    path: &str,
    count: u32,
    planform: rocket::FinPlanform,
    thickness_m: f64,
    cant_deg: f64,
    body_radius_m: f64,
    section_lift_slope_per_rad: Option<f64>,
    cross_section: CrossSectionSpec,
    roll_deg: f64,
    finish: &FinishSpec,
    cd_override: Option<f64>,
    mass: &PartMassSpec,
) -> Result<rocket::FinSet, FieldError> {
    Ok(rocket::FinSet {
        count: fin_count(path, count)?,
        planform,
        thickness_m,
        cant_rad: finite(&format!("{path}.cant_deg"), cant_deg)?.to_radians(),
        body_radius_m,
        section_lift_slope_per_rad,
        cross_section: match cross_section {
            CrossSectionSpec::Square => rocket::FinCrossSection::Square,
            CrossSectionSpec::Rounded => rocket::FinCrossSection::Rounded,
            CrossSectionSpec::Airfoil => rocket::FinCrossSection::Airfoil,
        },
        roll_rad: finite(&format!("{path}.roll_deg"), roll_deg)?.to_radians(),
        surface: surface(finish, cd_override),
        mass: part_mass(&format!("{path}.mass"), mass)?,
    })
}

impl ComponentSpec {
    /// The component's station, m aft of the nose tip.
    pub fn station_m(&self) -> f64 {
        match self {
            ComponentSpec::NoseCone(c) => c.station_m,
            ComponentSpec::BodyTube(c) => c.station_m,
            ComponentSpec::Transition(c) => c.station_m,
            ComponentSpec::FinSet(c) => c.station_m,
            ComponentSpec::EllipticalFinSet(c) => c.station_m,
            ComponentSpec::FreeFormFinSet(c) => c.station_m,
            ComponentSpec::TubeFinSet(c) => c.station_m,
            ComponentSpec::RailButton(c) => c.station_m,
            ComponentSpec::LaunchLug(c) => c.station_m,
            ComponentSpec::PointMass(c) => c.station_m,
        }
    }

    fn to_engine(&self, path: &str) -> Result<Placed, FieldError> {
        use rocket::Component as C;
        let pm = |m: &PartMassSpec| part_mass(&format!("{path}.mass"), m);
        let component = match self {
            ComponentSpec::NoseCone(c) => C::NoseCone(rocket::NoseCone {
                shape: shape(&c.shape),
                length_m: c.length_m,
                base_radius_m: c.base_radius_m,
                surface: surface(&c.finish, c.cd_override),
                mass: pm(&c.mass)?,
            }),
            ComponentSpec::BodyTube(c) => C::BodyTube(rocket::BodyTube {
                length_m: c.length_m,
                radius_m: c.radius_m,
                surface: surface(&c.finish, c.cd_override),
                mass: pm(&c.mass)?,
            }),
            ComponentSpec::Transition(c) => C::Transition(rocket::Transition {
                length_m: c.length_m,
                fore_radius_m: c.fore_radius_m,
                aft_radius_m: c.aft_radius_m,
                shape: shape(&c.shape),
                surface: surface(&c.finish, c.cd_override),
                mass: pm(&c.mass)?,
            }),
            ComponentSpec::FinSet(c) => C::FinSet(fin_set(
                path,
                c.count,
                rocket::FinPlanform::Trapezoidal {
                    root_chord_m: c.root_chord_m,
                    tip_chord_m: c.tip_chord_m,
                    span_m: c.span_m,
                    sweep_m: c.sweep_m,
                },
                c.thickness_m,
                c.cant_deg,
                c.body_radius_m,
                c.section_lift_slope_per_rad,
                c.cross_section,
                c.roll_deg,
                &c.finish,
                c.cd_override,
                &c.mass,
            )?),
            ComponentSpec::EllipticalFinSet(c) => C::FinSet(fin_set(
                path,
                c.count,
                rocket::FinPlanform::Elliptical { root_chord_m: c.root_chord_m, span_m: c.span_m },
                c.thickness_m,
                c.cant_deg,
                c.body_radius_m,
                c.section_lift_slope_per_rad,
                c.cross_section,
                c.roll_deg,
                &c.finish,
                c.cd_override,
                &c.mass,
            )?),
            ComponentSpec::FreeFormFinSet(c) => C::FinSet(fin_set(
                {
                    super::at_most(&format!("{path}.points_m"), c.points_m.len(), super::MAX_FREE_FORM_POINTS)?;
                    path
                },
                c.count,
                rocket::FinPlanform::FreeForm { points_m: c.points_m.clone() },
                c.thickness_m,
                c.cant_deg,
                c.body_radius_m,
                c.section_lift_slope_per_rad,
                c.cross_section,
                c.roll_deg,
                &c.finish,
                c.cd_override,
                &c.mass,
            )?),
            ComponentSpec::TubeFinSet(c) => C::TubeFinSet(rocket::TubeFinSet {
                count: fin_count(path, c.count)?,
                length_m: c.length_m,
                outer_radius_m: c.outer_radius_m,
                inner_radius_m: c.inner_radius_m,
                body_radius_m: c.body_radius_m,
                roll_rad: finite(&format!("{path}.roll_deg"), c.roll_deg)?.to_radians(),
                surface: surface(&c.finish, c.cd_override),
                mass: pm(&c.mass)?,
            }),
            ComponentSpec::RailButton(c) => {
                let height = c.height_m.unwrap_or(c.outer_diameter_m);
                C::RailButton(rocket::RailButton {
                    outer_diameter_m: c.outer_diameter_m,
                    inner_diameter_m: c.inner_diameter_m.unwrap_or(c.outer_diameter_m * (0.008 / 0.0097)),
                    height_m: height,
                    base_height_m: c.base_height_m.unwrap_or(height * (0.002 / 0.0097)),
                    flange_height_m: c.flange_height_m.unwrap_or(height * (0.002 / 0.0097)),
                    surface: surface(&c.finish, c.cd_override),
                    mass_kg: c.mass_kg,
                })
            }
            ComponentSpec::LaunchLug(c) => {
                let outer = c.outer_diameter_m.unwrap_or(0.010);
                C::LaunchLug(rocket::LaunchLug {
                    length_m: c.length_m,
                    outer_diameter_m: outer,
                    inner_diameter_m: c.inner_diameter_m.unwrap_or((outer - 0.002).max(0.0)),
                    surface: surface(&c.finish, c.cd_override),
                    mass_kg: c.mass_kg,
                })
            }
            ComponentSpec::PointMass(c) => C::PointMass(rocket::PointMass { mass_kg: c.mass_kg }),
        };
        Ok(Placed { station_m: self.station_m(), component })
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
    /// The offsets in body axes, checked finite (the engine checks them against the body).
    pub fn offsets_in_body(&self) -> Result<hpr_engine::vehicle::Offsets, FieldError> {
        let Some(o) = &self.offsets else { return Ok(Default::default()) };
        let one = |field: &str,
                   [x, y]: [f64; 2]|
         -> Result<Option<hpr_engine::frames::Vec3<hpr_engine::frames::Body>>, FieldError> {
            finite(&format!("rocket.offsets.{field}[0]"), x)?;
            finite(&format!("rocket.offsets.{field}[1]"), y)?;
            Ok((x != 0.0 || y != 0.0).then(|| hpr_engine::frames::Vec3::new(x, y, 0.0)))
        };
        Ok(hpr_engine::vehicle::Offsets { aero_m: one("aero_m", o.aero_m)?, thrust_m: one("thrust_m", o.thrust_m)? })
    }

    /// Checks the airframe and builds it with its aerodynamics (public for coefficient tables
    /// taken without a flight: `hpr-validate openrocket`).
    pub fn build(&self) -> Result<(Airframe, Aerodynamics), FieldError> {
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
        let a = &r.aerodynamics;
        let p = "rocket.aerodynamics";
        positive(&format!("{p}.drag_factor"), a.drag_factor)?;
        positive(&format!("{p}.normal_force_factor"), a.normal_force_factor)?;
        let opts = BuildOptions {
            reference_diameter_m: d_ref,
            body_lift: a.body_lift,
            perfect_finish: a.perfect_finish,
            drag_factor: a.drag_factor,
            normal_force_factor: a.normal_force_factor,
        };
        let components = airframe.components();
        // Drag and normal force both computed: one memo key for the two (writing it is most of
        // a sweep run's cost of the buildup).
        let both = matches!((&a.power_off_drag, &a.power_on_drag), (None, None))
            && matches!(a.normal_force, NormalForceSpec::Computed | NormalForceSpec::Table(_));
        let (mut built_drag, mut built_lift) = if both {
            let (d, l) = computed_drag_and_lift(components, &opts);
            (Some(d), Some(l))
        } else {
            (None, None)
        };
        let drag = match (&a.power_off_drag, &a.power_on_drag) {
            (Some(off), on) => {
                let power_off = cd_table(&format!("{p}.power_off_drag"), off, a.drag_factor)?;
                let power_on = match on {
                    Some(cd) => cd_table(&format!("{p}.power_on_drag"), cd, a.drag_factor)?,
                    None => power_off.clone(),
                };
                Drag::Declared { power_off, power_on }
            }
            (None, Some(_)) => return Err(err(format!("{p}.power_on_drag"), "needs power_off_drag as well")),
            (None, None) => {
                Drag::Computed(Box::new(built_drag.take().unwrap_or_else(|| DragBuildup::new(components, &opts))))
            }
        };
        let lift = match &a.normal_force {
            NormalForceSpec::Computed => built_lift.take().unwrap_or_else(|| computed_lift(components, &opts)),
            NormalForceSpec::Rocketpy => {
                if let Some(i) = r.components.iter().position(|c| matches!(c, ComponentSpec::TubeFinSet(_))) {
                    return Err(err(
                        format!("rocket.components[{i}]"),
                        "tube fins have no normal-force model under `rocketpy` (RocketPy has none)",
                    ));
                }
                let k = a.normal_force_factor;
                let mut surfaces = airframe.lift_surfaces(area);
                for s in &mut surfaces {
                    s.cn_alpha = s.cn_alpha.scaled(k);
                }
                Lift::from_surfaces(surfaces, airframe.roll(area, d_ref))
            }
            NormalForceSpec::None => Lift::none(),
            NormalForceSpec::Table(t) => {
                let path = format!("{p}.normal_force.table");
                let alpha: Vec<f64> = t.alpha_deg.iter().map(|a| a.to_radians()).collect();
                let table_err = |e: hpr_engine::aero::AeroError| {
                    err(&path, e.to_string().split_once(": ").map_or(e.to_string(), |x| x.1.to_string()))
                };
                if t.alpha_deg.first() != Some(&0.0) {
                    return Err(err(format!("{path}.alpha_deg"), "must start at 0"));
                }
                let k = a.normal_force_factor;
                let cn_rows: Vec<Vec<f64>> = t.cn.iter().map(|r| r.iter().map(|v| v * k).collect()).collect();
                let cn = MachAlphaTable::new(&path, t.mach.clone(), alpha.clone(), &cn_rows).map_err(table_err)?;
                let cp = MachAlphaTable::new(&path, t.mach.clone(), alpha, &t.cp_station_m).map_err(table_err)?;
                // The components still give the rotation's part of the force (the damping).
                let mut lift = built_lift.take().unwrap_or_else(|| computed_lift(components, &opts));
                lift.table = Some(NormalTable { cn, cp_station_m: cp });
                lift
            }
        };
        let aero = Aerodynamics {
            reference_area_m2: area,
            reference_length_m: d_ref,
            drag,
            lift,
            max_mach: rocket::LIFT_TABLE_MAX_MACH,
        };
        Ok((airframe, aero))
    }
}

/// The component kinds and their schemas' names, as `ComponentSpec` tags them.
const COMPONENT_KINDS: [(&str, &str); 10] = [
    ("nose_cone", "NoseConeSpec"),
    ("body_tube", "BodyTubeSpec"),
    ("transition", "TransitionSpec"),
    ("fin_set", "FinSetSpec"),
    ("elliptical_fin_set", "EllipticalFinSetSpec"),
    ("free_form_fin_set", "FreeFormFinSetSpec"),
    ("tube_fin_set", "TubeFinSetSpec"),
    ("rail_button", "RailButtonSpec"),
    ("launch_lug", "LaunchLugSpec"),
    ("point_mass", "PointMassSpec"),
];

/// Puts each component's `kind` into its own schema, and makes `ComponentSpec` a `oneOf` of
/// them told by `kind`. utoipa writes an internally tagged enum as `allOf` of the variant's
/// schema and a `kind` object, but the variant's schema forbids other properties
/// (`deny_unknown_fields`), which a validator then applies to `kind` too: no document would
/// validate.
pub fn tag_component_schemas(doc: &mut utoipa::openapi::OpenApi) {
    let Some(components) = doc.components.as_mut() else { return };
    let schemas = &mut components.schemas;
    for (kind, name) in COMPONENT_KINDS {
        let Some(schema) = schemas.get(name) else { continue };
        let mut v = serde_json::to_value(schema).expect("a schema serializes");
        v["properties"]["kind"] = serde_json::json!({ "type": "string", "enum": [kind] });
        if let Some(req) = v["required"].as_array_mut() {
            req.insert(0, serde_json::json!("kind"));
        } else {
            v["required"] = serde_json::json!(["kind"]);
        }
        schemas.insert(name.to_string(), serde_json::from_value(v).expect("the schema reads back"));
    }
    let one_of: Vec<serde_json::Value> = COMPONENT_KINDS
        .iter()
        .map(|(_, name)| serde_json::json!({ "$ref": format!("#/components/schemas/{name}") }))
        .collect();
    let mapping: serde_json::Map<String, serde_json::Value> = COMPONENT_KINDS
        .iter()
        .map(|(kind, name)| (kind.to_string(), serde_json::json!(format!("#/components/schemas/{name}"))))
        .collect();
    let spec = serde_json::json!({
        "oneOf": one_of,
        "discriminator": { "propertyName": "kind", "mapping": mapping },
        "description": "One airframe component, `kind`-tagged; `station_m` is its forward end, m aft of the nose tip."
    });
    schemas.insert("ComponentSpec".to_string(), serde_json::from_value(spec).expect("the schema reads back"));
}
