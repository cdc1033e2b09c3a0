//! The rocket's airframe as checked engine types: an ordered list of components from the nose
//! tip (nose cone, body tubes, transitions, fin sets, rail guides, point masses), each placed at
//! a station in metres aft of the nose tip (the body point (0, 0, −s), `frames`).
//!
//! From it come the airframe's mass properties without motors (a [`RigidBody`]) and its normal
//! force component by component (Barrowman 1967, with RocketPy 1.13.0's conventions so that the
//! two codes fly the same slopes), as the [`LiftSurface`]s and [`Roll`] of `aero`. The model
//! page is `docs/rocket-and-aerodynamics.md`; the choices are ADR 0008 (component mass
//! properties) and ADR 0009 (Barrowman normal force).

mod mass;
mod nose;
mod planform;
#[cfg(test)]
mod tests;

pub use crate::aero::rocketpy::{cp_station_m, fin_set_cn_alpha, rocketpy_beta, FinInterference};
pub(crate) use nose::nose_radius_and_slope;
pub use nose::{nose_cp_from_tip_m, nose_volume_fraction, radius_at, NoseShape};
pub use planform::{AreaMoments, PlanformAero};

use crate::frames::{Body, Mat3};
use crate::mass::RigidBody;
use core::f64::consts::PI;
use mass::{assemble, part_mass_properties};

/// Errors in a rocket's airframe description.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum RocketError {
    /// A field that is out of range, with its path from the airframe (`components[2].span_m`).
    #[error("{path}: {reason}")]
    Invalid {
        /// The field at fault.
        path: String,
        /// Why.
        reason: String,
    },
}

/// The highest Mach number the aerodynamic models cover (spec: Aerodynamics in flight).
pub const LIFT_TABLE_MAX_MACH: f64 = crate::aero::rocketpy::LIFT_TABLE_MAX_MACH;

/// How a part's mass is given.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PartMass {
    /// A weighed mass, optionally with its centre of mass from the part's forward end; the
    /// inertia is that of the part's shape (a thin shell for bodies of revolution, the
    /// planform for fins) scaled to this mass, about the shape's own centroid.
    Given {
        /// Mass, kg (≥ 0).
        mass_kg: f64,
        /// Centre of mass, m aft of the part's forward end; the shape's centroid when `None`.
        cg_from_fore_m: Option<f64>,
    },
    /// A material: bodies of revolution are shells of `wall_thickness_m` (solid when `None`),
    /// fins are flat plates of their `thickness_m` (wall thickness must then be `None`).
    Material {
        /// Density, kg/m³.
        density_kg_m3: f64,
        /// Wall thickness, m, measured along the outer surface's normal.
        wall_thickness_m: Option<f64>,
    },
}

/// A component's outer surface as the drag buildup sees it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Surface {
    /// Equivalent sand-grain roughness height, m: it sets the roughness-limited skin friction
    /// (Niskanen 2013, eq. 3.83 and table 3.2 after Hoerner 1965).
    pub roughness_m: f64,
    /// A drag coefficient on the rocket's reference area that replaces this component's
    /// computed friction, pressure and base drag (OpenRocket's component drag override).
    pub cd_override: Option<f64>,
}

impl Surface {
    /// Regular paint, OpenRocket's default finish: 60 µm (Niskanen 2013, table 3.2).
    pub const REGULAR_PAINT_M: f64 = 60e-6;
}

impl Default for Surface {
    fn default() -> Self {
        Self { roughness_m: Self::REGULAR_PAINT_M, cd_override: None }
    }
}

/// A nose cone, its tip at the placement station.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NoseCone {
    /// Profile.
    pub shape: NoseShape,
    /// Length, m.
    pub length_m: f64,
    /// Base radius, m.
    pub base_radius_m: f64,
    /// Outer surface.
    pub surface: Surface,
    /// Mass.
    pub mass: PartMass,
}

/// A cylindrical body tube.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyTube {
    /// Length, m.
    pub length_m: f64,
    /// Outer radius, m.
    pub radius_m: f64,
    /// Outer surface.
    pub surface: Surface,
    /// Mass.
    pub mass: PartMass,
}

/// A transition (shoulder or boattail) between two radii. Its profile is a nose shape of base
/// radius |r_aft − r_fore| standing on the smaller radius, its tip at the smaller end
/// (OpenRocket's unclipped transitions, Niskanen 2013, appendix A); conical by default.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transition {
    /// Length, m.
    pub length_m: f64,
    /// Radius at the forward end, m (≥ 0).
    pub fore_radius_m: f64,
    /// Radius at the aft end, m (≥ 0; not both zero).
    pub aft_radius_m: f64,
    /// Profile between the radii.
    pub shape: NoseShape,
    /// Outer surface.
    pub surface: Surface,
    /// Mass.
    pub mass: PartMass,
}

impl Transition {
    /// The volume inside the profile, m³: a frustum's πL(r₁² + r₁r₂ + r₂²)/3 for a conical
    /// transition, the profile's integral by the mass properties' quadrature otherwise.
    pub fn volume_m3(&self) -> f64 {
        let (r1, r2) = (self.fore_radius_m, self.aft_radius_m);
        if self.shape == NoseShape::Conical {
            PI * self.length_m * (r1 * r1 + r1 * r2 + r2 * r2) / 3.0
        } else {
            mass::shaped_transition_volume(self)
        }
    }
}

/// A fin's cross-section, for the pressure drag of its edges (Niskanen 2013, section 3.4.4).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum FinCrossSection {
    /// Square leading and trailing edges.
    #[default]
    Square,
    /// Rounded leading and trailing edges.
    Rounded,
    /// A rounded leading edge and a tapering trailing edge.
    Airfoil,
}

/// One fin's outline, x aft of the root's leading edge along the body and y outward from the
/// root.
#[derive(Clone, Debug, PartialEq)]
pub enum FinPlanform {
    /// A trapezoid: root chord a, tip chord b, span s, and the tip's leading edge m aft of the
    /// root's.
    Trapezoidal {
        /// Root chord a, m.
        root_chord_m: f64,
        /// Tip chord b, m (≥ 0).
        tip_chord_m: f64,
        /// Span s from root to tip, m.
        span_m: f64,
        /// Leading-edge sweep m: axial distance from the root's to the tip's leading edge, m.
        sweep_m: f64,
    },
    /// Half an ellipse on the root chord: the chord at y is c_r √(1 − (y/s)²), centred on the
    /// root chord's middle (OpenRocket's elliptical fins).
    Elliptical {
        /// Root chord, m.
        root_chord_m: f64,
        /// Span, m.
        span_m: f64,
    },
    /// A polygon from the root's leading edge (0, 0) out and round to its trailing edge
    /// (c_r, 0), closed along the root; it must not cross itself.
    FreeForm {
        /// The outline's points (x, y), m.
        points_m: Vec<[f64; 2]>,
    },
}

/// The most points a free-form fin outline may have (its checks are quadratic in them).
pub const MAX_FIN_POINTS: usize = 512;

impl FinPlanform {
    /// The root chord, m.
    pub fn root_chord_m(&self) -> f64 {
        match self {
            FinPlanform::Trapezoidal { root_chord_m, .. } | FinPlanform::Elliptical { root_chord_m, .. } => {
                *root_chord_m
            }
            FinPlanform::FreeForm { points_m } => points_m.last().map_or(0.0, |p| p[0]),
        }
    }
    /// The span, m: the outline's largest y.
    pub fn span_m(&self) -> f64 {
        match self {
            FinPlanform::Trapezoidal { span_m, .. } | FinPlanform::Elliptical { span_m, .. } => *span_m,
            FinPlanform::FreeForm { points_m } => points_m.iter().map(|p| p[1]).fold(0.0, f64::max),
        }
    }
    /// The fin's axial extent (fore, aft) from the root's leading edge, m.
    pub fn axial_extent_m(&self) -> (f64, f64) {
        match self {
            FinPlanform::Trapezoidal { root_chord_m, tip_chord_m, sweep_m, .. } => {
                (sweep_m.min(0.0), root_chord_m.max(sweep_m + tip_chord_m))
            }
            FinPlanform::Elliptical { root_chord_m, .. } => (0.0, *root_chord_m),
            FinPlanform::FreeForm { points_m } => {
                points_m.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| (lo.min(p[0]), hi.max(p[0])))
            }
        }
    }
}

/// A set of identical fins spaced evenly around the body, the root chord's leading edge at the
/// placement station; the first fin lies at `roll_rad` from x_B toward y_B.
#[derive(Clone, Debug, PartialEq)]
pub struct FinSet {
    /// Number of fins (≥ 1).
    pub count: u32,
    /// One fin's outline.
    pub planform: FinPlanform,
    /// Plate thickness, m.
    pub thickness_m: f64,
    /// Cant angle δ, rad; positive cant drives a positive roll about z_B.
    pub cant_rad: f64,
    /// Body radius at the fin root, m.
    pub body_radius_m: f64,
    /// The 2-D section lift slope at zero angle, per radian; `None` is a flat plate's 2π
    /// (thin-airfoil theory). RocketPy takes it from an airfoil table's slope at zero.
    pub section_lift_slope_per_rad: Option<f64>,
    /// Cross-section of the edges.
    pub cross_section: FinCrossSection,
    /// Roll angle of the first fin about z_B from x_B, rad.
    pub roll_rad: f64,
    /// Outer surface.
    pub surface: Surface,
    /// Mass of the whole set.
    pub mass: PartMass,
}

impl FinSet {
    /// A trapezoidal set with no roll offset, square edges and the default surface: the fin
    /// set RocketPy describes.
    #[allow(clippy::too_many_arguments)]
    pub fn trapezoidal(
        count: u32,
        root_chord_m: f64,
        tip_chord_m: f64,
        span_m: f64,
        sweep_m: f64,
        thickness_m: f64,
        cant_rad: f64,
        body_radius_m: f64,
        section_lift_slope_per_rad: Option<f64>,
        mass: PartMass,
    ) -> Self {
        Self {
            count,
            planform: FinPlanform::Trapezoidal { root_chord_m, tip_chord_m, span_m, sweep_m },
            thickness_m,
            cant_rad,
            body_radius_m,
            section_lift_slope_per_rad,
            cross_section: FinCrossSection::Square,
            roll_rad: 0.0,
            surface: Surface::default(),
            mass,
        }
    }
}

/// A set of tube fins: short open tubes along the body, touching it, spaced evenly around it;
/// the first lies at `roll_rad` from x_B toward y_B.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TubeFinSet {
    /// Number of tubes (≥ 1).
    pub count: u32,
    /// Length of each tube, m.
    pub length_m: f64,
    /// Outer radius of each tube, m.
    pub outer_radius_m: f64,
    /// Inner radius of each tube, m (< outer).
    pub inner_radius_m: f64,
    /// Body radius where they sit, m.
    pub body_radius_m: f64,
    /// Roll angle of the first tube about z_B from x_B, rad.
    pub roll_rad: f64,
    /// Outer surface.
    pub surface: Surface,
    /// Mass of the whole set.
    pub mass: PartMass,
}

/// A rail button: it guides along the rail over its outer diameter, from the placement station.
/// Its drag comes from its side area (OpenRocket's rail buttons: a standoff, a notch between
/// two flanges).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RailButton {
    /// Outer diameter, m.
    pub outer_diameter_m: f64,
    /// Inner (notch) diameter, m (≤ outer).
    pub inner_diameter_m: f64,
    /// Height above the body, m.
    pub height_m: f64,
    /// Height of the standoff below the notch, m.
    pub base_height_m: f64,
    /// Height of the outer flange above the notch, m.
    pub flange_height_m: f64,
    /// Outer surface.
    pub surface: Surface,
    /// Mass, kg (a point on the axis at its middle).
    pub mass_kg: f64,
}

/// A launch lug: it guides along the rail over its length, from the placement station.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LaunchLug {
    /// Length, m.
    pub length_m: f64,
    /// Outer diameter, m.
    pub outer_diameter_m: f64,
    /// Inner diameter, m (< outer).
    pub inner_diameter_m: f64,
    /// Outer surface.
    pub surface: Surface,
    /// Mass, kg (a point on the axis at its middle).
    pub mass_kg: f64,
}

/// A point mass on the axis at the placement station (ballast, avionics, a recovery bay).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointMass {
    /// Mass, kg.
    pub mass_kg: f64,
}

/// One component of the airframe.
#[derive(Clone, Debug, PartialEq)]
pub enum Component {
    /// A nose cone.
    NoseCone(NoseCone),
    /// A body tube.
    BodyTube(BodyTube),
    /// A transition.
    Transition(Transition),
    /// A fin set.
    FinSet(FinSet),
    /// A tube fin set.
    TubeFinSet(TubeFinSet),
    /// A rail button.
    RailButton(RailButton),
    /// A launch lug.
    LaunchLug(LaunchLug),
    /// A point mass.
    PointMass(PointMass),
}

/// A component at its station: m aft of the nose tip to its forward end (a point mass's
/// position).
#[derive(Clone, Debug, PartialEq)]
pub struct Placed {
    /// Station of the forward end, m aft of the nose tip.
    pub station_m: f64,
    /// The component.
    pub component: Component,
}

/// Declared dry mass properties that replace the computed ones, as RocketPy's
/// `Rocket(mass, inertia, center_of_mass_without_motor)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MassOverride {
    /// Mass, kg.
    pub mass_kg: f64,
    /// Centre of mass, m aft of the nose tip.
    pub cg_station_m: f64,
    /// Inertia about the centre of mass, body axes, kg·m².
    pub inertia_cg: Mat3<Body>,
}

impl MassOverride {
    /// From principal moments about the centre of mass: two transverse and the axial.
    pub fn principal(mass_kg: f64, cg_station_m: f64, transverse_kg_m2: [f64; 2], axial_kg_m2: f64) -> Self {
        Self { mass_kg, cg_station_m, inertia_cg: Mat3::diag(transverse_kg_m2[0], transverse_kg_m2[1], axial_kg_m2) }
    }
}

/// A checked airframe: components from the nose tip and an optional declared mass.
#[derive(Clone, Debug, PartialEq)]
pub struct Airframe {
    components: Vec<Placed>,
    mass_override: Option<MassOverride>,
    /// The parts' assembled mass properties, computed once when no override replaces them.
    computed: Option<RigidBody>,
}

fn invalid(path: impl Into<String>, reason: impl Into<String>) -> RocketError {
    RocketError::Invalid { path: path.into(), reason: reason.into() }
}

/// Checks that `v` is finite and positive.
fn positive(path: &str, field: &str, v: f64) -> Result<(), RocketError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(invalid(format!("{path}.{field}"), "must be > 0"))
    }
}

/// Checks that `v` is finite and non-negative.
fn non_negative(path: &str, field: &str, v: f64) -> Result<(), RocketError> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(invalid(format!("{path}.{field}"), "must be finite and >= 0"))
    }
}

fn check_part_mass(path: &str, mass: &PartMass, length_m: f64, is_fin: bool) -> Result<(), RocketError> {
    let path = format!("{path}.mass");
    match *mass {
        PartMass::Given { mass_kg, cg_from_fore_m } => {
            non_negative(&path, "mass_kg", mass_kg)?;
            if let Some(cg) = cg_from_fore_m {
                if !(cg.is_finite() && (0.0..=length_m).contains(&cg)) {
                    return Err(invalid(format!("{path}.cg_from_fore_m"), "must lie on the part"));
                }
            }
        }
        PartMass::Material { density_kg_m3, wall_thickness_m } => {
            non_negative(&path, "density_kg_m3", density_kg_m3)?;
            match (wall_thickness_m, is_fin) {
                (Some(_), true) => {
                    return Err(invalid(
                        format!("{path}.wall_thickness_m"),
                        "must be none for a fin set (its own dimensions give its volume)",
                    ))
                }
                (Some(t), false) => positive(&path, "wall_thickness_m", t)?,
                (None, _) => {}
            }
        }
    }
    Ok(())
}

fn check_surface(path: &str, s: &Surface) -> Result<(), RocketError> {
    if !(s.roughness_m.is_finite() && s.roughness_m >= 0.0) {
        return Err(invalid(format!("{path}.finish"), "roughness must be finite and >= 0"));
    }
    if let Some(cd) = s.cd_override {
        non_negative(path, "cd_override", cd)?;
    }
    Ok(())
}

/// A nose profile's parameter within its family's range; `path` is the shape's.
fn check_shape(path: &str, shape: NoseShape) -> Result<(), RocketError> {
    let in_range = |field: &str, v: f64, lo: f64, hi: f64, lo_open: bool, msg: &str| {
        let ok = v.is_finite() && v <= hi && if lo_open { v > lo } else { v >= lo };
        if ok {
            Ok(())
        } else {
            Err(invalid(format!("{path}.{field}"), msg))
        }
    };
    match shape {
        NoseShape::Haack { c } => in_range("c", c, 0.0, 2.0 / 3.0, false, "must be in [0, 2/3]"),
        NoseShape::Parabolic { k } => in_range("k", k, 0.0, 1.0, false, "must be in [0, 1]"),
        NoseShape::PowerSeries { n } => in_range("n", n, 0.0, 1.0, true, "must be in (0, 1]"),
        NoseShape::OgiveSeries { k } => in_range("k", k, 0.0, 1.0, false, "must be in [0, 1]"),
        _ => Ok(()),
    }
}

/// Whether segments p1–p2 and q1–q2 cross or touch, other than at a shared end point.
fn segments_cross(p1: [f64; 2], p2: [f64; 2], q1: [f64; 2], q2: [f64; 2]) -> bool {
    let cross = |o: [f64; 2], a: [f64; 2], b: [f64; 2]| (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
    let (d1, d2) = (cross(q1, q2, p1), cross(q1, q2, p2));
    let (d3, d4) = (cross(p1, p2, q1), cross(p1, p2, q2));
    ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0)) && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
}

/// A free-form outline: enough finite points, from (0, 0) to (c_r > 0, 0), on or outside the
/// root, not crossing itself, with an area.
fn check_outline(path: &str, points: &[[f64; 2]]) -> Result<(), RocketError> {
    let p = format!("{path}.points_m");
    if points.len() < 3 || points.len() > MAX_FIN_POINTS {
        return Err(invalid(p, format!("needs 3 to {MAX_FIN_POINTS} points")));
    }
    for (i, q) in points.iter().enumerate() {
        if !(q[0].is_finite() && q[1].is_finite()) {
            return Err(invalid(format!("{p}[{i}]"), "must be finite"));
        }
        if q[1] < 0.0 {
            return Err(invalid(format!("{p}[{i}]"), "must not lie inside the body (y >= 0)"));
        }
    }
    let (first, last) = (points[0], points[points.len() - 1]);
    if first != [0.0, 0.0] {
        return Err(invalid(format!("{p}[0]"), "must be the root's leading edge, [0, 0]"));
    }
    if !(last[1] == 0.0 && last[0] > 0.0) {
        return Err(invalid(format!("{p}[{}]", points.len() - 1), "must be the root's trailing edge, [c_r > 0, 0]"));
    }
    // The closed outline's edges: the points in order, then the root back to the start.
    let n = points.len();
    let edge = |i: usize| (points[i], points[(i + 1) % n]);
    for i in 0..n {
        for j in i + 2..n {
            if i == 0 && j == n - 1 {
                continue;
            }
            let (a, b) = edge(i);
            let (c, d) = edge(j);
            if segments_cross(a, b, c, d) {
                return Err(invalid(p, format!("the outline crosses itself (edges {i} and {j})")));
            }
        }
    }
    let area: f64 = (0..n).map(|i| points[i][0] * points[(i + 1) % n][1] - points[(i + 1) % n][0] * points[i][1]).sum();
    if !(area.abs() > 0.0) {
        return Err(invalid(p, "the outline encloses no area"));
    }
    Ok(())
}

fn check_component(path: &str, c: &Component) -> Result<(), RocketError> {
    match c {
        Component::NoseCone(n) => {
            positive(path, "length_m", n.length_m)?;
            positive(path, "base_radius_m", n.base_radius_m)?;
            check_shape(&format!("{path}.shape"), n.shape)?;
            check_surface(path, &n.surface)?;
            check_part_mass(path, &n.mass, n.length_m, false)
        }
        Component::BodyTube(t) => {
            positive(path, "length_m", t.length_m)?;
            positive(path, "radius_m", t.radius_m)?;
            check_surface(path, &t.surface)?;
            check_part_mass(path, &t.mass, t.length_m, false)
        }
        Component::Transition(t) => {
            positive(path, "length_m", t.length_m)?;
            non_negative(path, "fore_radius_m", t.fore_radius_m)?;
            non_negative(path, "aft_radius_m", t.aft_radius_m)?;
            if t.fore_radius_m == 0.0 && t.aft_radius_m == 0.0 {
                return Err(invalid(format!("{path}.aft_radius_m"), "one of the radii must be > 0"));
            }
            check_shape(&format!("{path}.shape"), t.shape)?;
            check_surface(path, &t.surface)?;
            check_part_mass(path, &t.mass, t.length_m, false)
        }
        Component::FinSet(f) => {
            if f.count < 1 {
                return Err(invalid(format!("{path}.count"), "must be >= 1"));
            }
            match &f.planform {
                FinPlanform::Trapezoidal { root_chord_m, tip_chord_m, span_m, sweep_m } => {
                    positive(path, "root_chord_m", *root_chord_m)?;
                    non_negative(path, "tip_chord_m", *tip_chord_m)?;
                    positive(path, "span_m", *span_m)?;
                    if !sweep_m.is_finite() {
                        return Err(invalid(format!("{path}.sweep_m"), "must be finite"));
                    }
                }
                FinPlanform::Elliptical { root_chord_m, span_m } => {
                    positive(path, "root_chord_m", *root_chord_m)?;
                    positive(path, "span_m", *span_m)?;
                }
                FinPlanform::FreeForm { points_m } => check_outline(path, points_m)?,
            }
            non_negative(path, "thickness_m", f.thickness_m)?;
            if !(f.cant_rad.is_finite() && f.cant_rad.abs() < PI / 4.0) {
                return Err(invalid(format!("{path}.cant_rad"), "must be finite and within ±π/4"));
            }
            positive(path, "body_radius_m", f.body_radius_m)?;
            if let Some(s) = f.section_lift_slope_per_rad {
                positive(path, "section_lift_slope_per_rad", s)?;
            }
            if !f.roll_rad.is_finite() {
                return Err(invalid(format!("{path}.roll_rad"), "must be finite"));
            }
            if matches!(f.mass, PartMass::Material { .. }) && f.thickness_m <= 0.0 {
                return Err(invalid(format!("{path}.thickness_m"), "must be > 0 for a mass from a material"));
            }
            check_surface(path, &f.surface)?;
            let (fore, aft) = f.planform.axial_extent_m();
            check_part_mass(path, &f.mass, aft - fore, true)
        }
        Component::TubeFinSet(t) => {
            if t.count < 1 {
                return Err(invalid(format!("{path}.count"), "must be >= 1"));
            }
            positive(path, "length_m", t.length_m)?;
            positive(path, "outer_radius_m", t.outer_radius_m)?;
            non_negative(path, "inner_radius_m", t.inner_radius_m)?;
            if t.inner_radius_m >= t.outer_radius_m {
                return Err(invalid(format!("{path}.inner_radius_m"), "must be below the outer radius"));
            }
            positive(path, "body_radius_m", t.body_radius_m)?;
            if !t.roll_rad.is_finite() {
                return Err(invalid(format!("{path}.roll_rad"), "must be finite"));
            }
            check_surface(path, &t.surface)?;
            check_part_mass(path, &t.mass, t.length_m, true)
        }
        Component::RailButton(b) => {
            positive(path, "outer_diameter_m", b.outer_diameter_m)?;
            non_negative(path, "inner_diameter_m", b.inner_diameter_m)?;
            if b.inner_diameter_m > b.outer_diameter_m {
                return Err(invalid(format!("{path}.inner_diameter_m"), "must not exceed the outer diameter"));
            }
            non_negative(path, "height_m", b.height_m)?;
            non_negative(path, "base_height_m", b.base_height_m)?;
            non_negative(path, "flange_height_m", b.flange_height_m)?;
            if b.base_height_m + b.flange_height_m > b.height_m {
                return Err(invalid(format!("{path}.height_m"), "must be at least the base and flange heights"));
            }
            check_surface(path, &b.surface)?;
            non_negative(path, "mass_kg", b.mass_kg)
        }
        Component::LaunchLug(l) => {
            positive(path, "length_m", l.length_m)?;
            positive(path, "outer_diameter_m", l.outer_diameter_m)?;
            non_negative(path, "inner_diameter_m", l.inner_diameter_m)?;
            if l.inner_diameter_m >= l.outer_diameter_m {
                return Err(invalid(format!("{path}.inner_diameter_m"), "must be below the outer diameter"));
            }
            check_surface(path, &l.surface)?;
            non_negative(path, "mass_kg", l.mass_kg)
        }
        Component::PointMass(p) => non_negative(path, "mass_kg", p.mass_kg),
    }
}

fn check_override(o: &MassOverride) -> Result<(), RocketError> {
    let path = "mass_override";
    positive(path, "mass_kg", o.mass_kg)?;
    if !o.cg_station_m.is_finite() {
        return Err(invalid(format!("{path}.cg_station_m"), "must be finite"));
    }
    let m = o.inertia_cg.m;
    let ipath = format!("{path}.inertia_cg");
    if m.iter().any(|v| !v.is_finite()) {
        return Err(invalid(ipath, "must be finite"));
    }
    let scale = m.abs().max();
    if (m - m.transpose()).abs().max() > 1e-9 * scale {
        return Err(invalid(ipath, "must be symmetric"));
    }
    // A physical inertia has positive principal moments, each no larger than the sum of the
    // other two (the triangle inequality of the second moments).
    let e = nalgebra::SymmetricEigen::new(m).eigenvalues;
    if e.iter().any(|&v| v <= 0.0) {
        return Err(invalid(ipath, "principal moments must be > 0"));
    }
    let sum = e.sum();
    if e.iter().any(|&v| v > (sum - v) * (1.0 + 1e-9)) {
        return Err(invalid(ipath, "each principal moment must not exceed the sum of the other two"));
    }
    Ok(())
}

impl Airframe {
    /// Checks every field and builds the airframe. `components` run from the nose tip; at
    /// least one is a nose cone, body tube or transition; a nose cone may only be the first of
    /// those.
    pub fn new(components: Vec<Placed>, mass_override: Option<MassOverride>) -> Result<Self, RocketError> {
        let mut body_parts = 0usize;
        for (i, p) in components.iter().enumerate() {
            let path = format!("components[{i}]");
            if !(p.station_m.is_finite() && p.station_m >= 0.0) {
                return Err(invalid(format!("{path}.station_m"), "must be finite and >= 0"));
            }
            check_component(&path, &p.component)?;
            match &p.component {
                Component::NoseCone(_) if body_parts > 0 => {
                    return Err(invalid(path, "a nose cone must be the first body component"));
                }
                Component::NoseCone(_) | Component::BodyTube(_) | Component::Transition(_) => body_parts += 1,
                _ => {}
            }
        }
        if body_parts == 0 {
            return Err(invalid("components", "needs at least one nose cone, body tube or transition"));
        }
        if let Some(o) = &mass_override {
            check_override(o)?;
        }
        let mut airframe = Self { components, mass_override, computed: None };
        if mass_override.is_none() {
            airframe.computed = Some(airframe.computed_mass_properties());
        }
        // Every part's mass is finite and non-negative once checked, so the sum is too.
        if mass_override.is_none() && airframe.computed_mass_properties().mass_kg <= 0.0 {
            return Err(invalid("components", "total mass must be > 0 without a mass override"));
        }
        Ok(airframe)
    }

    /// The components, from the nose tip.
    pub fn components(&self) -> &[Placed] {
        &self.components
    }

    /// The declared mass properties, if any.
    pub fn mass_override(&self) -> Option<&MassOverride> {
        self.mass_override.as_ref()
    }

    /// The airframe's mass properties without motors: the override when one is declared, else
    /// the sum of the parts with their parallel-axis (Steiner) terms.
    pub fn mass_properties(&self) -> RigidBody {
        match &self.mass_override {
            Some(o) => RigidBody { mass_kg: o.mass_kg, cg_station_m: o.cg_station_m, inertia_cg: o.inertia_cg },
            None => self.computed_mass_properties(),
        }
    }

    /// The parts' mass properties assembled, ignoring any override.
    pub fn computed_mass_properties(&self) -> RigidBody {
        if let Some(c) = self.computed {
            return c;
        }
        let parts: Vec<RigidBody> = self.components.iter().map(part_mass_properties).collect();
        assemble(&parts)
    }

    /// The largest body diameter (nose base, tubes, transitions' ends), m: OpenRocket's
    /// reference diameter (Niskanen 2013, ch. 3). RocketPy takes the radius its user gives;
    /// a caller may pass any reference to the methods below instead.
    pub fn reference_diameter_m(&self) -> f64 {
        2.0 * self
            .components
            .iter()
            .map(|p| match &p.component {
                Component::NoseCone(n) => n.base_radius_m,
                Component::BodyTube(t) => t.radius_m,
                Component::Transition(t) => t.fore_radius_m.max(t.aft_radius_m),
                _ => 0.0,
            })
            .fold(0.0, f64::max)
    }

    /// The aft end of the body: the furthest aft end of a nose cone, tube or transition, m aft
    /// of the nose tip.
    pub fn aft_end_station_m(&self) -> f64 {
        self.components
            .iter()
            .filter_map(|p| match &p.component {
                Component::NoseCone(n) => Some(p.station_m + n.length_m),
                Component::BodyTube(t) => Some(p.station_m + t.length_m),
                Component::Transition(t) => Some(p.station_m + t.length_m),
                _ => None,
            })
            .fold(0.0, f64::max)
    }

    /// How far the furthest fin set (or tube fin set) reaches past the body's aft end, m, when
    /// it does by more than a millimetre.
    pub fn fins_past_aft_end_m(&self) -> Option<f64> {
        let aft = self.aft_end_station_m();
        let reach = self
            .components
            .iter()
            .filter_map(|p| match &p.component {
                Component::FinSet(f) => Some(p.station_m + f.planform.axial_extent_m().1),
                Component::TubeFinSet(t) => Some(p.station_m + t.length_m),
                _ => None,
            })
            .fold(f64::NEG_INFINITY, f64::max);
        (reach - aft > 1e-3).then_some(reach - aft)
    }

    /// The rail guides' axial extents (fore, aft stations), m aft of the nose tip: a button's
    /// over its outer diameter, a lug's over its length.
    pub fn guides(&self) -> Vec<(f64, f64)> {
        self.components
            .iter()
            .filter_map(|p| match &p.component {
                Component::RailButton(b) => Some((p.station_m, p.station_m + b.outer_diameter_m)),
                Component::LaunchLug(l) => Some((p.station_m, p.station_m + l.length_m)),
                _ => None,
            })
            .collect()
    }
}
