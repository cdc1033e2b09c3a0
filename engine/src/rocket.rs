//! The rocket's airframe as checked engine types: an ordered list of components from the nose
//! tip (nose cone, body tubes, transitions, fin sets, rail guides, point masses), each placed at
//! a station in metres aft of the nose tip (the body point (0, 0, −s), `frames`).
//!
//! From it come the airframe's mass properties without motors (a [`RigidBody`]) and its normal
//! force component by component (Barrowman 1967, with RocketPy 1.13.0's conventions so that the
//! two codes fly the same slopes), as the [`LiftSurface`]s and [`Roll`] of `aero`. The model
//! page is `docs/rocket-and-aerodynamics.md`; the choices are ADR 0008 (component mass
//! properties) and ADR 0009 (Barrowman normal force).

use crate::aero::{LiftSurface, MachTable, Roll};
use crate::frames::{Body, Mat3, Vec3};
use crate::mass::RigidBody;
use core::f64::consts::PI;
use nalgebra::{Matrix3, Vector3};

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

/// The highest Mach number the fin sets' lift tables are sampled to; beyond it a table holds
/// its last value. The engine's aerodynamic models stop at Mach 5 (spec: Aerodynamics in flight).
pub const LIFT_TABLE_MAX_MACH: f64 = 5.0;

/// A nose cone's profile (Crowell 1996, "The Descriptive Geometry of Nose Cones"; Niskanen
/// 2013, OpenRocket technical documentation, ch. 3).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum NoseShape {
    /// A straight cone.
    Conical,
    /// The tangent ogive: a circular arc tangent to the body at the base.
    Ogive,
    /// The Haack series with C = 0 (von Kármán, the LD-Haack shape).
    VonKarman,
    /// The Haack series with parameter `c` in [0, 2/3] (1/3 is the LV-Haack shape).
    Haack {
        /// The series parameter C.
        c: f64,
    },
    /// The parabolic series with parameter `k` in [0, 1] (1 is the full parabola, 0 a cone).
    Parabolic {
        /// The series parameter K′.
        k: f64,
    },
    /// The power series r = R (x/L)^n with `n` in (0, 1].
    PowerSeries {
        /// The exponent n.
        n: f64,
    },
    /// Half an ellipsoid of revolution.
    Elliptical,
}

/// The nose cone's radius at `x` metres aft of its tip, for a cone of `length` and base radius
/// `base_radius` (Crowell 1996; Niskanen 2013, ch. 3.8). `x` is clamped to
/// [0, length].
pub fn radius_at(shape: NoseShape, length: f64, base_radius: f64, x: f64) -> f64 {
    let (l, r) = (length, base_radius);
    let x = x.clamp(0.0, l);
    let u = x / l;
    match shape {
        NoseShape::Conical => r * u,
        NoseShape::Ogive => {
            // The arc's radius ρ = (R² + L²)/2R, centred R − ρ off the axis at the base
            // (Crowell 1996, tangent ogive).
            let rho = (r * r + l * l) / (2.0 * r);
            let t = l - x;
            ((rho * rho - t * t).max(0.0)).sqrt() + r - rho
        }
        NoseShape::VonKarman => haack_radius(r, u, 0.0),
        NoseShape::Haack { c } => haack_radius(r, u, c),
        // r = R (2u − K′u²)/(2 − K′) (Crowell 1996, parabolic series).
        NoseShape::Parabolic { k } => r * (2.0 * u - k * u * u) / (2.0 - k),
        NoseShape::PowerSeries { n } => r * u.powf(n),
        NoseShape::Elliptical => r * (1.0 - (1.0 - u) * (1.0 - u)).max(0.0).sqrt(),
    }
}

/// The Haack series r = (R/√π) √(θ − sin 2θ/2 + C sin³θ), θ = acos(1 − 2x/L) (Crowell 1996).
fn haack_radius(r: f64, u: f64, c: f64) -> f64 {
    let th = (1.0 - 2.0 * u).clamp(-1.0, 1.0).acos();
    let s = th - (2.0 * th).sin() / 2.0 + c * th.sin().powi(3);
    r * (s.max(0.0) / PI).sqrt()
}

/// The nose cone's radius r and slope dr/dx at `x` metres aft of its tip, for 0 < x < L, from
/// one evaluation of the profile: the profiles of `radius_at` (Crowell 1996) and their
/// derivatives, differentiated by hand. The mass properties take the wall's slope from here
/// instead of a finite difference, which cost two more profile evaluations a point and, with
/// its step of 1e-7 L, lost about nine digits of the slope to rounding. At the tip the slope
/// of the Haack, power-series and elliptical profiles is infinite or undefined (0/0): the
/// quadrature never samples x = 0, and the search for a thick wall's opening takes the
/// non-finite gap there as closed.
fn nose_radius_and_slope(shape: NoseShape, length: f64, base_radius: f64, x: f64) -> (f64, f64) {
    let (l, r) = (length, base_radius);
    let u = x / l;
    match shape {
        NoseShape::Conical => (r * u, r / l),
        NoseShape::Ogive => {
            // r = w + R − ρ with w = √(ρ² − (L − x)²), so r′ = (L − x)/w (Crowell 1996,
            // tangent ogive). Since w² − (ρ − R)² = L² − (L − x)² (2ρR = R² + L²), the radius
            // is also x (2L − x)/(w + ρ − R), which does not lose the digits that w + R − ρ
            // loses to cancellation when ρ ≫ R (about three for L/R = 40).
            let rho = (r * r + l * l) / (2.0 * r);
            let t = l - x;
            let w = (rho * rho - t * t).max(0.0).sqrt();
            (x * (2.0 * l - x) / (w + rho - r), t / w)
        }
        NoseShape::VonKarman => haack_radius_and_slope(r, l, u, 0.0),
        NoseShape::Haack { c } => haack_radius_and_slope(r, l, u, c),
        // r = R (2u − K′u²)/(2 − K′), so r′ = R (2 − 2K′u)/((2 − K′) L) (Crowell 1996,
        // parabolic series).
        NoseShape::Parabolic { k } => {
            (r * (2.0 * u - k * u * u) / (2.0 - k), r * (2.0 - 2.0 * k * u) / ((2.0 - k) * l))
        }
        // r = R uⁿ, so r′ = n r/x (Crowell 1996, power series).
        NoseShape::PowerSeries { n } => {
            let radius = r * u.powf(n);
            (radius, n * radius / x)
        }
        // r = R √(u (2 − u)), which is R √(1 − (1 − u)²) without its cancellation at the tip,
        // so r′ = R (1 − u)/(L √(u (2 − u))) (Crowell 1996, elliptical).
        NoseShape::Elliptical => {
            let q = (u * (2.0 - u)).max(0.0).sqrt();
            (r * q, r * (1.0 - u) / (l * q))
        }
    }
}

/// The Haack series' radius and slope at u = x/L (Crowell 1996). With cos θ = 1 − 2u the sine
/// is 2√(u (1 − u)) and sin 2θ/2 = sin θ cos θ, so one inverse tangent is the only
/// transcendental call: θ = 2 atan2(√u, √(1 − u)), which unlike acos(1 − 2u) keeps its digits
/// near the tip. From s(θ) = θ − sin θ cos θ + C sin³θ, ds/dθ = sin²θ (2 + 3C cos θ); with
/// dθ/dx = 2/(L sin θ) and r = R √(s/π), dr/dx = R² sin θ (2 + 3C cos θ)/(π L r).
fn haack_radius_and_slope(r: f64, l: f64, u: f64, c: f64) -> (f64, f64) {
    let (root_u, root_v) = (u.max(0.0).sqrt(), (1.0 - u).max(0.0).sqrt());
    let th = 2.0 * root_u.atan2(root_v);
    let sin = 2.0 * root_u * root_v;
    let cos = 1.0 - 2.0 * u;
    // θ − sin θ cos θ = (φ − sin φ)/2 with φ = 2θ. The difference loses digits as ε/θ² near the
    // tip, down to zero at the first points of the integration; below φ = 0.3 the Taylor series
    // φ³/3! − φ⁵/5! + … to φ¹³ is used instead, its truncation under 3e-18 relative.
    let phi = 2.0 * th;
    let odd = if phi < 0.3 {
        let p2 = phi * phi;
        phi * p2
            * (1.0 / 6.0
                - p2 * (1.0 / 120.0
                    - p2 * (1.0 / 5040.0 - p2 * (1.0 / 362_880.0 - p2 * (1.0 / 39_916_800.0 - p2 / 6_227_020_800.0)))))
            / 2.0
    } else {
        th - sin * cos
    };
    let s = odd + c * sin * sin * sin;
    let radius = r * (s.max(0.0) / PI).sqrt();
    let slope = r * r * sin * (2.0 + 3.0 * c * cos) / (PI * l * radius);
    (radius, slope)
}

/// The nose cone's volume V divided by A_base L, in closed form for every shape (integrals of
/// the profiles of `radius_at`, worked in docs/rocket-and-aerodynamics.md).
pub fn nose_volume_fraction(shape: NoseShape, length: f64, base_radius: f64) -> f64 {
    let (l, r) = (length, base_radius);
    match shape {
        NoseShape::Conical => 1.0 / 3.0,
        NoseShape::Ogive => {
            // V = π [L ρ² − L³/3 − (ρ − R) ρ² asin(L/ρ)] (integral of the tangent-ogive arc).
            let rho = (r * r + l * l) / (2.0 * r);
            let v = PI * (l * rho * rho - l * l * l / 3.0 - (rho - r) * rho * rho * (l / rho).min(1.0).asin());
            v / (PI * r * r * l)
        }
        NoseShape::VonKarman => 0.5,
        // V/(A L) = 1/2 + 3C/16, from ∫ (θ − sin θ cos θ + C sin³θ) sin θ dθ over [0, π].
        NoseShape::Haack { c } => 0.5 + 3.0 * c / 16.0,
        // V/(A L) = (4/3 − K′ + K′²/5)/(2 − K′)², from ∫ (2u − K′u²)² du over [0, 1].
        NoseShape::Parabolic { k } => (4.0 / 3.0 - k + k * k / 5.0) / ((2.0 - k) * (2.0 - k)),
        NoseShape::PowerSeries { n } => 1.0 / (2.0 * n + 1.0),
        NoseShape::Elliptical => 2.0 / 3.0,
    }
}

/// The nose cone's centre of pressure, m aft of its tip: X = L − V/A_base (Barrowman 1967,
/// ch. 3; Niskanen 2013, ch. 3). For the shapes RocketPy 1.13.0 names this is its `k L`
/// except the parabolic (RocketPy 0.5 L, Barrowman 7/15 L for K′ = 1) and LV-Haack (RocketPy
/// 0.563 L, Barrowman 7/16 L), where this follows Barrowman.
pub fn nose_cp_from_tip_m(shape: NoseShape, length: f64, base_radius: f64) -> f64 {
    length * (1.0 - nose_volume_fraction(shape, length, base_radius))
}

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

/// A nose cone, its tip at the placement station.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NoseCone {
    /// Profile.
    pub shape: NoseShape,
    /// Length, m.
    pub length_m: f64,
    /// Base radius, m.
    pub base_radius_m: f64,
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
    /// Mass.
    pub mass: PartMass,
}

/// A conical transition (shoulder or boattail) between two radii.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transition {
    /// Length, m.
    pub length_m: f64,
    /// Radius at the forward end, m.
    pub fore_radius_m: f64,
    /// Radius at the aft end, m.
    pub aft_radius_m: f64,
    /// Mass.
    pub mass: PartMass,
}

/// A set of identical trapezoidal fins spaced evenly around the body, the root chord's leading
/// edge at the placement station; the first fin lies along x_B.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FinSet {
    /// Number of fins (≥ 1).
    pub count: u32,
    /// Root chord a, m.
    pub root_chord_m: f64,
    /// Tip chord b, m (≥ 0).
    pub tip_chord_m: f64,
    /// Span s from root to tip, m.
    pub span_m: f64,
    /// Leading-edge sweep m: axial distance from the root's to the tip's leading edge, m.
    pub sweep_m: f64,
    /// Plate thickness, m (for the mass only).
    pub thickness_m: f64,
    /// Cant angle δ, rad; positive cant drives a positive roll about z_B.
    pub cant_rad: f64,
    /// Body radius at the fin root, m.
    pub body_radius_m: f64,
    /// The 2-D section lift slope at zero angle, per radian; `None` is a flat plate's 2π
    /// (thin-airfoil theory). RocketPy takes it from an airfoil table's slope at zero.
    pub section_lift_slope_per_rad: Option<f64>,
    /// Mass of the whole set.
    pub mass: PartMass,
}

/// A rail button: it guides along the rail over its outer diameter, from the placement station.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RailButton {
    /// Outer diameter, m.
    pub outer_diameter_m: f64,
    /// Mass, kg (a point on the axis at its middle).
    pub mass_kg: f64,
}

/// A launch lug: it guides along the rail over its length, from the placement station.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LaunchLug {
    /// Length, m.
    pub length_m: f64,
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
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Component {
    /// A nose cone.
    NoseCone(NoseCone),
    /// A body tube.
    BodyTube(BodyTube),
    /// A transition.
    Transition(Transition),
    /// A fin set.
    FinSet(FinSet),
    /// A rail button.
    RailButton(RailButton),
    /// A launch lug.
    LaunchLug(LaunchLug),
    /// A point mass.
    PointMass(PointMass),
}

/// A component at its station: m aft of the nose tip to its forward end (a point mass's
/// position).
#[derive(Clone, Copy, Debug, PartialEq)]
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
                        "must be none for a fin set (the plate is thickness_m thick)",
                    ))
                }
                (Some(t), false) => positive(&path, "wall_thickness_m", t)?,
                (None, _) => {}
            }
        }
    }
    Ok(())
}

fn check_component(path: &str, c: &Component) -> Result<(), RocketError> {
    match c {
        Component::NoseCone(n) => {
            positive(path, "length_m", n.length_m)?;
            positive(path, "base_radius_m", n.base_radius_m)?;
            let shape_path = format!("{path}.shape");
            let in_range = |field: &str, v: f64, lo: f64, hi: f64, lo_open: bool, msg: &str| {
                let ok = v.is_finite() && v <= hi && if lo_open { v > lo } else { v >= lo };
                if ok {
                    Ok(())
                } else {
                    Err(invalid(format!("{shape_path}.{field}"), msg))
                }
            };
            match n.shape {
                NoseShape::Haack { c } => in_range("c", c, 0.0, 2.0 / 3.0, false, "must be in [0, 2/3]")?,
                NoseShape::Parabolic { k } => in_range("k", k, 0.0, 1.0, false, "must be in [0, 1]")?,
                NoseShape::PowerSeries { n } => in_range("n", n, 0.0, 1.0, true, "must be in (0, 1]")?,
                _ => {}
            }
            check_part_mass(path, &n.mass, n.length_m, false)
        }
        Component::BodyTube(t) => {
            positive(path, "length_m", t.length_m)?;
            positive(path, "radius_m", t.radius_m)?;
            check_part_mass(path, &t.mass, t.length_m, false)
        }
        Component::Transition(t) => {
            positive(path, "length_m", t.length_m)?;
            positive(path, "fore_radius_m", t.fore_radius_m)?;
            positive(path, "aft_radius_m", t.aft_radius_m)?;
            check_part_mass(path, &t.mass, t.length_m, false)
        }
        Component::FinSet(f) => {
            if f.count < 1 {
                return Err(invalid(format!("{path}.count"), "must be >= 1"));
            }
            positive(path, "root_chord_m", f.root_chord_m)?;
            non_negative(path, "tip_chord_m", f.tip_chord_m)?;
            positive(path, "span_m", f.span_m)?;
            if !f.sweep_m.is_finite() {
                return Err(invalid(format!("{path}.sweep_m"), "must be finite"));
            }
            non_negative(path, "thickness_m", f.thickness_m)?;
            if !(f.cant_rad.is_finite() && f.cant_rad.abs() < PI / 4.0) {
                return Err(invalid(format!("{path}.cant_rad"), "must be finite and within ±π/4"));
            }
            positive(path, "body_radius_m", f.body_radius_m)?;
            if let Some(s) = f.section_lift_slope_per_rad {
                positive(path, "section_lift_slope_per_rad", s)?;
            }
            if matches!(f.mass, PartMass::Material { .. }) && f.thickness_m <= 0.0 {
                return Err(invalid(format!("{path}.thickness_m"), "must be > 0 for a mass from a material"));
            }
            let axial_extent = f.root_chord_m.max(f.sweep_m + f.tip_chord_m) - f.sweep_m.min(0.0);
            check_part_mass(path, &f.mass, axial_extent, true)
        }
        Component::RailButton(b) => {
            positive(path, "outer_diameter_m", b.outer_diameter_m)?;
            non_negative(path, "mass_kg", b.mass_kg)
        }
        Component::LaunchLug(l) => {
            positive(path, "length_m", l.length_m)?;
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
            match p.component {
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
            .map(|p| match p.component {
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
            .filter_map(|p| match p.component {
                Component::NoseCone(n) => Some(p.station_m + n.length_m),
                Component::BodyTube(t) => Some(p.station_m + t.length_m),
                Component::Transition(t) => Some(p.station_m + t.length_m),
                _ => None,
            })
            .fold(0.0, f64::max)
    }

    /// The rail guides' axial extents (fore, aft stations), m aft of the nose tip: a button's
    /// over its outer diameter, a lug's over its length.
    pub fn guides(&self) -> Vec<(f64, f64)> {
        self.components
            .iter()
            .filter_map(|p| match p.component {
                Component::RailButton(b) => Some((p.station_m, p.station_m + b.outer_diameter_m)),
                Component::LaunchLug(l) => Some((p.station_m, p.station_m + l.length_m)),
                _ => None,
            })
            .collect()
    }

    /// The normal-force components on `reference_area_m2`: one per nose cone, per transition
    /// whose radii differ and per fin set; tubes carry none (body lift is not modeled).
    pub fn lift_surfaces(&self, reference_area_m2: f64) -> Vec<LiftSurface> {
        let a_ref = reference_area_m2;
        let mut out = Vec::new();
        for (i, p) in self.components.iter().enumerate() {
            match p.component {
                Component::NoseCone(n) => out.push(LiftSurface {
                    name: format!("nose cone (components[{i}])"),
                    // CNα = 2 A_base/A_ref (Barrowman 1967, ch. 3; Niskanen 2013, ch. 3).
                    cn_alpha: MachTable::constant(2.0 * PI * n.base_radius_m.powi(2) / a_ref),
                    station_m: p.station_m + nose_cp_from_tip_m(n.shape, n.length_m, n.base_radius_m),
                }),
                Component::Transition(t) if t.fore_radius_m != t.aft_radius_m => {
                    out.push(LiftSurface {
                        name: format!("transition (components[{i}])"),
                        // CNα = 2 (A_aft − A_fore)/A_ref (Barrowman 1967, ch. 3                        // frustum; Niskanen 2013, ch. 3).
                        cn_alpha: MachTable::constant(
                            2.0 * PI * (t.aft_radius_m.powi(2) - t.fore_radius_m.powi(2)) / a_ref,
                        ),
                        station_m: p.station_m + transition_cp_from_fore_m(&t),
                    })
                }
                Component::FinSet(f) => out.push(LiftSurface {
                    name: format!("fin set (components[{i}])"),
                    cn_alpha: fin_lift_table(&f, a_ref),
                    station_m: p.station_m + fin_cp_from_root_le_m(&f),
                }),
                _ => {}
            }
        }
        out
    }

    /// Roll forcing and damping of the fin sets at Mach 0 (the `Roll` the engine takes is
    /// constant in Mach); `None` without fin sets. See [`Airframe::roll_at_mach`].
    pub fn roll(&self, reference_area_m2: f64, reference_length_m: f64) -> Option<Roll> {
        self.roll_at_mach(reference_area_m2, reference_length_m, 0.0)
    }

    /// Roll forcing C_l0 and damping C_lp summed over the fin sets at Mach `mach`, on the
    /// reference area and length (Barrowman 1967, roll forcing and damping, by strip theory;
    /// RocketPy 1.13.0 `Fins.evaluate_roll_parameters`); `None` without fin sets. Fins without
    /// cant give C_l0 = 0 and still damp.
    pub fn roll_at_mach(&self, reference_area_m2: f64, reference_length_m: f64, mach: f64) -> Option<Roll> {
        let (a, d) = (reference_area_m2, reference_length_m);
        let mut roll: Option<Roll> = None;
        for p in &self.components {
            if let Component::FinSet(f) = p.component {
                let g = FinGeometry::of(&f);
                let n = f64::from(f.count);
                let cna1 = fin_single_cn_alpha(&f, &g, a, mach);
                // Each fin's normal force q A CNα1 δ acts at the mean aerodynamic chord, Yma + r
                // from the axis: C_l0 = K_f n CNα1 δ (Yma + r)/d.
                let c_l0 = g.k_roll_forcing * n * cna1 * f.cant_rad * (g.y_mac + f.body_radius_m) / d;
                // A strip at radius ρ meets the air at p ρ/V; its force per unit fin area has
                // the slope CNα1 A/A_f, so the moment is K_d n q (p/V) CNα1 (A/A_f) cos δ ∫c ρ² dρ.
                // Written as q A d C_lp p d/(2V): C_lp = −2 K_d n CNα1 cos δ G/(A_f d²).
                let c_lp =
                    -2.0 * g.k_roll_damping * n * cna1 * f.cant_rad.cos() * g.roll_constant_m4 / (g.area_m2 * d * d);
                let r = roll.get_or_insert(Roll { c_l0: 0.0, c_lp: 0.0 });
                r.c_l0 += c_l0;
                r.c_lp += c_lp;
            }
        }
        roll
    }
}

/// The centre of pressure of lift surfaces at Mach `mach`: Σ CNα s / Σ CNα, m aft of the nose
/// tip (Barrowman 1967, ch. 3); `None` when the slopes sum to zero.
pub fn cp_station_m(surfaces: &[LiftSurface], mach: f64) -> Option<f64> {
    let (sum, moment) =
        surfaces.iter().fold((0.0, 0.0), |(s, m), l| (s + l.cn_alpha.at(mach), m + l.cn_alpha.at(mach) * l.station_m));
    (sum != 0.0 && sum.is_finite()).then(|| moment / sum)
}

/// A conical transition's centre of pressure from its forward end:
/// X = (L/3) [1 + (1 − r)/(1 − r²)] with r = d_fore/d_aft (Barrowman 1967, ch. 3), written
/// (L/3) [1 + 1/(1 + r)], which is the same for r ≠ 1 and finite at r = 1.
fn transition_cp_from_fore_m(t: &Transition) -> f64 {
    let r = t.fore_radius_m / t.aft_radius_m;
    t.length_m / 3.0 * (1.0 + 1.0 / (1.0 + r))
}

/// A trapezoidal fin set's centre of pressure from the root chord's leading edge:
/// X_f = m (a + 2b)/(3(a + b)) + (a + b − ab/(a + b))/6 (Barrowman 1967, ch. 3; Niskanen
/// 2013, ch. 3). RocketPy 1.13.0 uses the same, at every Mach number.
fn fin_cp_from_root_le_m(f: &FinSet) -> f64 {
    let (a, b, m) = (f.root_chord_m, f.tip_chord_m, f.sweep_m);
    m * (a + 2.0 * b) / (3.0 * (a + b)) + (a + b - a * b / (a + b)) / 6.0
}

/// The fin set's planform numbers used by the lift and roll models.
struct FinGeometry {
    /// One fin's planform area A_f = (a + b) s/2.
    area_m2: f64,
    /// Aspect ratio 2 s²/A_f.
    aspect_ratio: f64,
    /// cos γ_c of the mid-chord sweep angle γ_c = atan((m + b/2 − a/2)/s), kept as the cosine
    /// the lift slope takes at every Mach number of the table.
    cos_mid_chord_sweep: f64,
    /// Spanwise station of the mean aerodynamic chord, s (a + 2b)/(3(a + b)).
    y_mac: f64,
    /// G = ∫ c(ρ) ρ² dρ over the span, ρ from the axis.
    roll_constant_m4: f64,
    /// Fin-body lift interference K = 1 + r/(s + r).
    k_lift: f64,
    /// Roll forcing interference K_f.
    k_roll_forcing: f64,
    /// Roll damping interference K_d.
    k_roll_damping: f64,
}

impl FinGeometry {
    fn of(f: &FinSet) -> Self {
        let (a, b, s, m, r) = (f.root_chord_m, f.tip_chord_m, f.span_m, f.sweep_m, f.body_radius_m);
        let area = (a + b) * s / 2.0;
        let mid_chord_sweep_rad = ((m + 0.5 * b - 0.5 * a) / s).atan();
        let tau = (s + r) / r;
        let lambda = b / a;
        // Fin–body interference factors of Barrowman 1967 (ch. 3 for lift, the roll chapter for roll
        // forcing and damping), in terms of τ = (s + r)/r and the taper λ = b/a, as restated in
        // RocketPy 1.13.0's technical documentation (roll equations).
        let k_lift = 1.0 + 1.0 / tau;
        let k_roll_damping = 1.0
            + ((tau - lambda) / tau - (1.0 - lambda) / (tau - 1.0) * tau.ln())
                / ((tau + 1.0) * (tau - lambda) / 2.0 - (1.0 - lambda) * (tau.powi(3) - 1.0) / (3.0 * (tau - 1.0)));
        let t2 = tau * tau;
        let asn = ((t2 - 1.0) / (t2 + 1.0)).asin();
        let k_roll_forcing = (PI * PI / 4.0 * (tau + 1.0).powi(2) / t2
            + PI * (t2 + 1.0).powi(2) / (t2 * (tau - 1.0).powi(2)) * asn
            - 2.0 * PI * (tau + 1.0) / (tau * (tau - 1.0))
            + (t2 + 1.0).powi(2) / (t2 * (tau - 1.0).powi(2)) * asn * asn
            - 4.0 * (tau + 1.0) / (tau * (tau - 1.0)) * asn
            + 8.0 / (tau - 1.0).powi(2) * ((t2 + 1.0) / (2.0 * tau)).ln())
            / (PI * PI);
        Self {
            area_m2: area,
            aspect_ratio: 2.0 * s * s / area,
            cos_mid_chord_sweep: mid_chord_sweep_rad.cos(),
            y_mac: s / 3.0 * (a + 2.0 * b) / (a + b),
            // ∫_0^s (a + (b − a)η/s)(r + η)² dη, integrated by hand.
            roll_constant_m4: ((a + 3.0 * b) * s.powi(3) + 4.0 * (a + 2.0 * b) * r * s * s + 6.0 * (a + b) * s * r * r)
                / 12.0,
            k_lift,
            k_roll_forcing,
            k_roll_damping,
        }
    }
}

/// A fin set's fin–body interference factors and roll geometry (Barrowman 1967).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FinInterference {
    /// Lift interference K = 1 + r/(s + r).
    pub lift: f64,
    /// Roll forcing interference K_f.
    pub roll_forcing: f64,
    /// Roll damping interference K_d.
    pub roll_damping: f64,
    /// Spanwise station of the mean aerodynamic chord from the root, m.
    pub y_mac_m: f64,
    /// G = ∫ c(ρ) ρ² dρ over the span, ρ from the axis, m⁴.
    pub roll_constant_m4: f64,
}

impl FinSet {
    /// The set's interference factors and roll geometry.
    pub fn interference(&self) -> FinInterference {
        let g = FinGeometry::of(self);
        FinInterference {
            lift: g.k_lift,
            roll_forcing: g.k_roll_forcing,
            roll_damping: g.k_roll_damping,
            y_mac_m: g.y_mac,
            roll_constant_m4: g.roll_constant_m4,
        }
    }
}

/// The compressibility parameter β as RocketPy 1.13.0 takes it (`AeroSurface._beta`, after
/// Barrowman 1979): √(1 − M²) below Mach 0.8, held at its Mach-0.8 value 0.6 up to Mach 1.1,
/// and √(M² − 1) from Mach 1.1.
pub fn rocketpy_beta(mach: f64) -> f64 {
    if mach < 0.8 {
        (1.0 - mach * mach).sqrt()
    } else if mach < 1.1 {
        0.6
    } else {
        (mach * mach - 1.0).sqrt()
    }
}

/// One fin's normal-force slope on the reference area at Mach `mach`, by Diederich's planform
/// correlation (Diederich 1951, NACA TN 2335; Niskanen 2013, ch. 3–3.44; RocketPy 1.13.0
/// `Fins.evaluate_lift_coefficient`): with the section slope c = c_l,α/β and
/// F_D = 2π AR/(c cos γ_c), CNα1 = c F_D (A_f/A_ref) cos γ_c / (2 + F_D √(1 + 4/F_D²)).
/// At Mach 0 with c = 2π it is Barrowman's 2π AR (A_f/A_ref)/(2 + √(4 + (AR/cos γ_c)²)).
fn fin_single_cn_alpha(f: &FinSet, g: &FinGeometry, a_ref: f64, mach: f64) -> f64 {
    let cla = f.section_lift_slope_per_rad.unwrap_or(2.0 * PI) / rocketpy_beta(mach);
    let cos_g = g.cos_mid_chord_sweep;
    let fd = 2.0 * PI * g.aspect_ratio / (cla * cos_g);
    cla * fd * (g.area_m2 / a_ref) * cos_g / (2.0 + fd * (1.0 + 4.0 / (fd * fd)).sqrt())
}

/// The whole set's normal-force slope on the reference area at Mach `mach`: the single fin's
/// times the fin-body interference K = 1 + r/(s + r) (Barrowman 1967, ch. 3) and the
/// number factor n/2, or 2.37, 2.74, 2.99, 3.24 for five to eight fins (Niskanen 2013,
/// ch. 3, as RocketPy applies it). n/2 is exact for n ≥ 3 evenly spaced fins
/// and the roll-averaged value for one or two.
pub fn fin_set_cn_alpha(f: &FinSet, reference_area_m2: f64, mach: f64) -> f64 {
    fin_set_cn_alpha_of(f, &FinGeometry::of(f), reference_area_m2, mach)
}

/// `fin_set_cn_alpha` with the planform's numbers `g` computed once by the caller: the lift
/// table samples the set at some 180 Mach numbers, and the interference factors' logarithms
/// and arcsine do not depend on the Mach number.
fn fin_set_cn_alpha_of(f: &FinSet, g: &FinGeometry, reference_area_m2: f64, mach: f64) -> f64 {
    let number_factor = match f.count {
        5 => 2.37,
        6 => 2.74,
        7 => 2.99,
        8 => 3.24,
        n => f64::from(n) / 2.0,
    };
    g.k_lift * number_factor * fin_single_cn_alpha(f, g, reference_area_m2, mach)
}

/// The Mach grid of the fin tables: every 0.02 to Mach 0.8, the flat stretch of β to just
/// below 1.1, every 0.005 to Mach 1.3 (where √(M² − 1) bends fastest), every 0.02 to Mach 2
/// and every 0.05 to `LIFT_TABLE_MAX_MACH`. The points are i/50, i/200 and i/20, so RocketPy's
/// usual sample Mach numbers (0.1, 0.3, … 2.0) are on the grid.
fn fin_mach_grid() -> Vec<f64> {
    let mut g: Vec<f64> = (0..=40).map(|i| f64::from(i) / 50.0).collect();
    g.push(1.1 - 1e-9);
    g.extend((220..=260).map(|i| f64::from(i) / 200.0));
    g.extend((66..=100).map(|i| f64::from(i) / 50.0));
    g.extend((41..=100).map(|i| f64::from(i) / 20.0));
    debug_assert!(g.last().copied() == Some(LIFT_TABLE_MAX_MACH));
    g
}

fn fin_lift_table(f: &FinSet, a_ref: f64) -> MachTable {
    let mach = fin_mach_grid();
    let g = FinGeometry::of(f);
    let value = mach.iter().map(|&m| fin_set_cn_alpha_of(f, &g, a_ref, m)).collect();
    // The grid is strictly increasing and non-negative and the slopes finite for a checked
    // fin set, so the table cannot be refused; the constant fallback is unreachable.
    MachTable::new("fin set cn_alpha", mach, value).unwrap_or_else(|_| MachTable::constant(0.0))
}

// ---------------------------------------------------------------------------------------------
// Mass properties
// ---------------------------------------------------------------------------------------------

/// How a body of revolution's mass is spread.
#[derive(Clone, Copy, Debug)]
enum Wall {
    /// Solid, unit density.
    Solid,
    /// A shell of this thickness along the outer surface's normal, unit density.
    Thick(f64),
    /// A thin surface of unit areal density.
    Surface,
}

/// A distribution's moments along its length x from the forward end (per unit density).
struct AxialMoments {
    mass: f64,
    x_c: f64,
    axial: f64,
    transverse_c: f64,
}

/// The ten-point Gauss–Legendre rule on [−1, 1]: the positive half of its symmetric nodes with
/// their weights (Abramowitz & Stegun 1964, table 25.4, to the nearest double). It integrates
/// polynomials of degree 19 exactly (`analytic_gauss_legendre_table_is_exact_to_degree_19`).
const GAUSS_LEGENDRE_10: [(f64, f64); 5] = [
    (0.148_874_338_981_631_22, 0.295_524_224_714_752_87),
    (0.433_395_394_129_247_2, 0.269_266_719_309_996_35),
    (0.679_409_568_299_024_4, 0.219_086_362_515_982_04),
    (0.865_063_366_688_984_5, 0.149_451_349_150_580_6),
    (0.973_906_528_517_171_7, 0.066_671_344_308_688_14),
];

/// Halvings of a nose cone's graded coordinate toward the tip: the panels are [0, 2⁻¹²],
/// [2⁻ᵏ⁻¹, 2⁻ᵏ] for k from 11 down to 1, and [1/2, 3/4], [3/4, 1].
///
/// On u, with x = L u² (3 − 2u) and its Jacobian 6 L u (1 − u) vanishing at both ends, every
/// profile's moments are smooth inside the cone. What is left of the tip's singularities lies
/// at u = 0 or just beyond it: the power series' u^(2n); and the wall's √(1 + r′²), whose
/// r′ ∝ u^(−1/2) at a Haack or elliptical tip turns from |r′| to 1 near u ≈ (R/L)²/2 (it
/// weighs the thin surface and sets a thick wall's inner radius). Halving toward the tip keeps
/// each panel [a, 2a] as far from u = 0 as it is long: the singularity sits at −3 on the
/// panel's [−1, 1], the Bernstein ellipse through it has ρ = 3 + √8, and the ten-point rule
/// converges as ρ⁻²⁰ ≈ 5e-16 on every panel alike (Trefethen 2013, Approximation Theory and
/// Approximation Practice, ch. 19), the geometric mesh of hp methods (Schwab 1998, p- and
/// hp-Finite Element Methods). The aft half is split once more because there the integrands
/// are close to polynomials of high degree (the ogive's r⁴ is nearly of degree 24 in u) rather
/// than near a singularity. Twelve halvings reach 2.4e-4, below the slope's turn for a nose of
/// fineness L/2R up to about 20, and the panel [0, 2⁻¹²] holds under 1e-10 of a Haack nose's
/// mass, so a more slender nose loses little there.
///
/// Measured against 30-digit quadratures of the same model (mpmath's tanh-sinh, split at a
/// thick wall's opening) for the nine shapes of the tests, three walls and five geometries
/// from L/R = 1 to 40: the 140 points (about 165 with a thick wall's opening and its search)
/// agree to 1e-14 in mass, centroid and both inertias, where the 800 points of the two-point
/// rule on 400 uniform panels that this replaces erred by up to 4.5e-8, mostly at a thick
/// wall's opening, a kink it converged on only as h³. The exception is a power series with 4n
/// not an integer, whose thin surface has u^(4n − 1) at the tip, which no polynomial rule
/// resolves: for n = 0.3 its centroid errs by 1.7e-8 here and by 1e-5 on the old rule.
const NOSE_TIP_HALVINGS: usize = 12;

/// Panel ends on the integration coordinate: 0, the tip's halvings, 3/4, 1 and a thick wall's
/// opening.
const MAX_CUTS: usize = NOSE_TIP_HALVINGS + 4;

/// Steps of the bracketed root finder for a thick wall's opening; it converges in fewer (the
/// Illinois method is superlinear), and this only bounds a degenerate bracket.
const OPENING_ITERATIONS: usize = 60;

/// Mass, centroid and inertia of a body of revolution by slices (each slice a disc, annulus or
/// ring with its own transverse inertia, plus the parallel-axis term). `profile` gives the
/// outer radius and its slope dr/dx at x. `graded` integrates a nose cone on x = L u² (3 − 2u)
/// with panels halved toward the tip (see `NOSE_TIP_HALVINGS`); otherwise a tube or conical
/// transition is integrated on x = L u in one panel, because its integrands are polynomials of
/// degree at most 4 in x, which the ten-point rule integrates exactly. A thick wall's opening
/// is a panel end as well. Each point costs one evaluation of the profile.
fn revolution<F: Fn(f64) -> (f64, f64)>(profile: F, length: f64, wall: Wall, graded: bool) -> AxialMoments {
    // x and dx/du on the chosen coordinate.
    let map = |u: f64| {
        if graded {
            (length * u * u * (3.0 - 2.0 * u), 6.0 * length * u * (1.0 - u))
        } else {
            (length * u, length)
        }
    };
    let mut cuts = [0.0; MAX_CUTS];
    let mut n_cuts = 1;
    if graded {
        for k in (1..=NOSE_TIP_HALVINGS).rev() {
            cuts[n_cuts] = 0.5f64.powi(k as i32);
            n_cuts += 1;
        }
        cuts[n_cuts] = 0.75;
        n_cuts += 1;
    }
    cuts[n_cuts] = 1.0;
    n_cuts += 1;
    if let Wall::Thick(t) = wall {
        // The inner radius r − t √(1 + r′²) is clamped at the axis, so the integrand has a kink
        // where the wall opens; the rule converges only on panels that end there.
        let gap = |u: f64| {
            let (r, s) = profile(map(u).0);
            r - t * (1.0 + s * s).sqrt()
        };
        if let Some(u) = wall_opening(gap, &cuts[..n_cuts]) {
            let at = cuts[..n_cuts].partition_point(|&c| c < u);
            if cuts[at] != u {
                cuts.copy_within(at..n_cuts, at + 1);
                cuts[at] = u;
                n_cuts += 1;
            }
        }
    }
    let mut sums = SliceSums::default();
    for panel in cuts[..n_cuts].windows(2) {
        let (mid, half) = ((panel[0] + panel[1]) / 2.0, (panel[1] - panel[0]) / 2.0);
        for (node, weight) in GAUSS_LEGENDRE_10 {
            for u in [mid - half * node, mid + half * node] {
                let (x, jac) = map(u);
                let (ro, slope) = profile(x);
                sums.add(weight * half * jac, x, slice(wall, ro, slope));
            }
        }
    }
    sums.moments(length)
}

/// A slice's mass λ, axial inertia μ_a and own transverse inertia μ_t per unit length, at outer
/// radius `ro` and slope `slope`: a disc, an annulus or a ring.
fn slice(wall: Wall, ro: f64, slope: f64) -> (f64, f64, f64) {
    match wall {
        Wall::Solid => {
            let r4 = ro.powi(4);
            (PI * ro * ro, PI * r4 / 2.0, PI * r4 / 4.0)
        }
        Wall::Thick(t) => {
            // The inner surface lies t along the normal: at the same x its radius is
            // r − t √(1 + r′²), exact to first order in t.
            let ri = (ro - t * (1.0 + slope * slope).sqrt()).max(0.0);
            let d4 = ro.powi(4) - ri.powi(4);
            (PI * (ro * ro - ri * ri), PI * d4 / 2.0, PI * d4 / 4.0)
        }
        Wall::Surface => {
            let l = 2.0 * PI * ro * (1.0 + slope * slope).sqrt();
            (l, l * ro * ro, l * ro * ro / 2.0)
        }
    }
}

/// The quadrature's running sums: ∫λ, ∫λx, ∫λx², ∫μ_a and ∫μ_t.
#[derive(Default)]
struct SliceSums {
    m0: f64,
    m1: f64,
    m2: f64,
    ja: f64,
    jt: f64,
}

impl SliceSums {
    /// Adds a slice at `x` with quadrature weight `w` (dx/du included).
    fn add(&mut self, w: f64, x: f64, (lambda, mu_a, mu_t): (f64, f64, f64)) {
        self.m0 += w * lambda;
        self.m1 += w * lambda * x;
        self.m2 += w * lambda * x * x;
        self.ja += w * mu_a;
        self.jt += w * mu_t;
    }

    /// The moments, the transverse inertia carried to the centroid (parallel-axis theorem).
    fn moments(&self, length: f64) -> AxialMoments {
        let x_c = if self.m0 > 0.0 { self.m1 / self.m0 } else { length / 2.0 };
        AxialMoments { mass: self.m0, x_c, axial: self.ja, transverse_c: self.jt + self.m2 - self.m0 * x_c * x_c }
    }
}

/// Where a thick wall opens: the u at which the inner radius `gap(u)` = r − t √(1 + r′²)
/// changes sign, found between two neighbouring panel ends `cuts` (searched from the aft end)
/// and then by the Illinois method within them; `None` when the wall is closed to the axis
/// throughout or open throughout. The gap of a conical transition is linear, and for the
/// concave nose profiles here (r′ ≥ 0 and falling, so r rises and √(1 + r′²) falls) it rises
/// along the cone, so the crossing is unique. A non-finite gap (the slope's 0/0 at a pointed
/// tip) counts as closed.
fn wall_opening<G: Fn(f64) -> f64>(gap: G, cuts: &[f64]) -> Option<f64> {
    let mut hi = *cuts.last()?;
    let mut g_hi = gap(hi);
    for &lo in cuts.iter().rev().skip(1) {
        let g_lo = gap(lo);
        if (g_lo > 0.0) != (g_hi > 0.0) {
            return Some(illinois_root(&gap, lo, g_lo, hi, g_hi));
        }
        (hi, g_hi) = (lo, g_lo);
    }
    None
}

/// The sign change of `g` in [a, b], where exactly one of g(a), g(b) is positive (the other
/// may be non-finite): regula falsi with the Illinois modification, which halves the value
/// kept at an end that survives two steps in a row so that both ends close in (Dowell &
/// Jarratt 1971, BIT 11, p. 168). It bisects while an end's value is not finite.
fn illinois_root<G: Fn(f64) -> f64>(g: &G, mut a: f64, mut ga: f64, mut b: f64, mut gb: f64) -> f64 {
    let b_positive = gb > 0.0;
    let (mut kept_a, mut kept_b) = (0u8, 0u8);
    for _ in 0..OPENING_ITERATIONS {
        let secant = b - gb * (b - a) / (gb - ga);
        let c = if ga.is_finite() && gb.is_finite() && secant > a && secant < b { secant } else { 0.5 * (a + b) };
        let gc = g(c);
        if gc == 0.0 {
            return c;
        }
        if (gc > 0.0) == b_positive {
            (b, gb) = (c, gc);
            (kept_a, kept_b) = (kept_a + 1, 0);
            if kept_a >= 2 {
                ga *= 0.5;
            }
        } else {
            (a, ga) = (c, gc);
            (kept_a, kept_b) = (0, kept_b + 1);
            if kept_b >= 2 {
                gb *= 0.5;
            }
        }
        // A kink misplaced by δ costs about δ³ of the panel's share, so 1e-6 would do; the
        // bracket closes far tighter in a few more steps.
        if b - a <= 1e-13 * b.abs() {
            break;
        }
    }
    0.5 * (a + b)
}

/// A body of revolution's rigid body at its station, from its profile (outer radius and slope
/// at x) and mass description.
fn revolution_part<F: Fn(f64) -> (f64, f64)>(
    station_m: f64,
    profile: F,
    length: f64,
    mass: &PartMass,
    graded: bool,
) -> RigidBody {
    let (wall, density, given) = match *mass {
        PartMass::Given { mass_kg, cg_from_fore_m } => (Wall::Surface, None, Some((mass_kg, cg_from_fore_m))),
        PartMass::Material { density_kg_m3, wall_thickness_m } => {
            (wall_thickness_m.map_or(Wall::Solid, Wall::Thick), Some(density_kg_m3), None)
        }
    };
    let am = revolution(profile, length, wall, graded);
    let (scale, x_cg) = match (density, given) {
        (Some(rho), _) => (rho, am.x_c),
        (None, Some((m, cg))) => (if am.mass > 0.0 { m / am.mass } else { 0.0 }, cg.unwrap_or(am.x_c)),
        (None, None) => (0.0, am.x_c),
    };
    RigidBody {
        mass_kg: am.mass * scale,
        cg_station_m: station_m + x_cg,
        inertia_cg: Mat3::diag(am.transverse_c * scale, am.transverse_c * scale, am.axial * scale),
    }
}

/// A fin set's rigid body: n flat plates, the planform's moments by a three-point
/// Gauss–Legendre rule across the span (exact: the integrands are cubic in the span
/// coordinate), plate thickness neglected in the inertia. The inertia is about the point on
/// the axis at the set's axial centroid, which is its centre of mass for n ≥ 2.
fn fin_part(station_m: f64, f: &FinSet) -> RigidBody {
    let (a, b, s, m, r) = (f.root_chord_m, f.tip_chord_m, f.span_m, f.sweep_m, f.body_radius_m);
    let n = f.count as usize;
    // Planform moments of one fin, unit areal density: η across the span from the root, ρ = r + η
    // from the axis, ξ aft of the root's leading edge; the chord runs from ξ_le to ξ_te.
    let (mut area, mut i_rho, mut i_rho2, mut i_xi, mut i_xi2, mut i_rho_xi) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    let nodes = [(-(0.6f64).sqrt(), 5.0 / 9.0), (0.0, 8.0 / 9.0), ((0.6f64).sqrt(), 5.0 / 9.0)];
    for (z, w) in nodes {
        let eta = s * (z + 1.0) / 2.0;
        let w = w * s / 2.0;
        let le = m * eta / s;
        let te = le + a + (b - a) * eta / s;
        let c = te - le;
        let rho = r + eta;
        let first = (te * te - le * le) / 2.0;
        area += w * c;
        i_rho += w * rho * c;
        i_rho2 += w * rho * rho * c;
        i_xi += w * first;
        i_xi2 += w * (te.powi(3) - le.powi(3)) / 3.0;
        i_rho_xi += w * rho * first;
    }
    let xi_c = i_xi / area;
    let (mass_kg, xi_cg, density) = match f.mass {
        PartMass::Material { density_kg_m3, .. } => {
            let d = density_kg_m3 * f.thickness_m;
            (d * area * n as f64, xi_c, d)
        }
        PartMass::Given { mass_kg, cg_from_fore_m } => {
            (mass_kg, cg_from_fore_m.unwrap_or(xi_c), mass_kg / (area * n as f64))
        }
    };
    // About the centroid axially: ζ = −(ξ − ξ_c) along z_B (aft is −z_B).
    let j_zz = i_xi2 - area * xi_c * xi_c;
    let j_rz = -(i_rho_xi - xi_c * i_rho);
    let mut second = Matrix3::zeros();
    let e_z = Vector3::new(0.0, 0.0, 1.0);
    for k in 0..n {
        let phi = 2.0 * PI * k as f64 / n as f64;
        let e_r = Vector3::new(phi.cos(), phi.sin(), 0.0);
        second += e_r * e_r.transpose() * i_rho2
            + e_z * e_z.transpose() * j_zz
            + (e_r * e_z.transpose() + e_z * e_r.transpose()) * j_rz;
    }
    let inertia = (Matrix3::identity() * second.trace() - second) * density;
    RigidBody { mass_kg, cg_station_m: station_m + xi_cg, inertia_cg: Mat3::from_raw(inertia) }
}

fn point_part(station_m: f64, mass_kg: f64) -> RigidBody {
    RigidBody { mass_kg, cg_station_m: station_m, inertia_cg: Mat3::zeros() }
}

fn part_mass_properties(p: &Placed) -> RigidBody {
    let s = p.station_m;
    match p.component {
        Component::NoseCone(n) => revolution_part(
            s,
            |x| nose_radius_and_slope(n.shape, n.length_m, n.base_radius_m, x),
            n.length_m,
            &n.mass,
            true,
        ),
        Component::BodyTube(t) => revolution_part(s, |_| (t.radius_m, 0.0), t.length_m, &t.mass, false),
        Component::Transition(t) => {
            let slope = (t.aft_radius_m - t.fore_radius_m) / t.length_m;
            revolution_part(
                s,
                |x| (t.fore_radius_m + (t.aft_radius_m - t.fore_radius_m) * (x / t.length_m), slope),
                t.length_m,
                &t.mass,
                false,
            )
        }
        Component::FinSet(f) => fin_part(s, &f),
        // Guides sit on the body's surface; their offset from the axis is neglected (a 10 g
        // button 7 cm off the axis adds 5e-5 kg·m²), so they are points at their middle.
        Component::RailButton(b) => point_part(s + b.outer_diameter_m / 2.0, b.mass_kg),
        Component::LaunchLug(l) => point_part(s + l.length_m / 2.0, l.mass_kg),
        Component::PointMass(m) => point_part(s, m.mass_kg),
    }
}

/// Parts assembled: total mass, mass-weighted centre and each inertia carried to it with the
/// parallel-axis (Steiner) term m (|d|² 1 − d dᵀ).
fn assemble(parts: &[RigidBody]) -> RigidBody {
    let mass: f64 = parts.iter().map(|p| p.mass_kg).sum();
    let cg = if mass > 0.0 { parts.iter().map(|p| p.mass_kg * p.cg_station_m).sum::<f64>() / mass } else { 0.0 };
    let inertia = parts.iter().fold(Mat3::zeros(), |acc, p| {
        let d = Vec3::<Body>::new(0.0, 0.0, -(p.cg_station_m - cg));
        acc + p.inertia_cg + Mat3::steiner(p.mass_kg, &d)
    });
    RigidBody { mass_kg: mass, cg_station_m: cg, inertia_cg: inertia }
}

#[cfg(test)]
mod tests {
    use super::*;

    const RHO_NOSE: f64 = 1250.0;
    const RHO_TUBE: f64 = 1850.0;
    const RHO_FIN: f64 = 2700.0;
    const R: f64 = 0.05;
    const L_NOSE: f64 = 0.4;
    const L_TUBE: f64 = 1.2;
    const T_WALL: f64 = 0.002;
    const A: f64 = 0.12;
    const B: f64 = 0.06;
    const S: f64 = 0.1;
    const M: f64 = 0.06;
    const T_FIN: f64 = 0.003;

    fn fins(mass: PartMass) -> FinSet {
        FinSet {
            count: 4,
            root_chord_m: A,
            tip_chord_m: B,
            span_m: S,
            sweep_m: M,
            thickness_m: T_FIN,
            cant_rad: 0.0,
            body_radius_m: R,
            section_lift_slope_per_rad: None,
            mass,
        }
    }

    fn test_rocket(mass_override: Option<MassOverride>) -> Airframe {
        let nose = NoseCone {
            shape: NoseShape::VonKarman,
            length_m: L_NOSE,
            base_radius_m: R,
            mass: PartMass::Material { density_kg_m3: RHO_NOSE, wall_thickness_m: None },
        };
        let tube = BodyTube {
            length_m: L_TUBE,
            radius_m: R,
            mass: PartMass::Material { density_kg_m3: RHO_TUBE, wall_thickness_m: Some(T_WALL) },
        };
        let fin_mass = PartMass::Material { density_kg_m3: RHO_FIN, wall_thickness_m: None };
        Airframe::new(
            vec![
                Placed { station_m: 0.0, component: Component::NoseCone(nose) },
                Placed { station_m: L_NOSE, component: Component::BodyTube(tube) },
                Placed { station_m: L_NOSE + L_TUBE - A, component: Component::FinSet(fins(fin_mass)) },
            ],
            mass_override,
        )
        .expect("a valid airframe")
    }

    /// ∫_0^s (p + q η)^k dη for a linear edge, in closed form.
    fn edge_power_integral(p: f64, q: f64, k: i32) -> f64 {
        if q == 0.0 {
            p.powi(k) * S
        } else {
            ((p + q * S).powi(k + 1) - p.powi(k + 1)) / (q * f64::from(k + 1))
        }
    }

    /// A solid von Kármán nose, a thick-walled tube and four trapezoidal plates, against hand
    /// integrals: the nose's V = πR²L/2, centroid 11L/16, ∫r⁴dx = R⁴L(π² − 128/45)/(2π²) and
    /// ∫x²r²dx = 25R²L³/96 (substituting x = L(1 − cos θ)/2 in the Haack profile); the tube an
    /// annulus πρL(R² − r²) with m(R² + r²)/2 and m(3(R² + r²) + L²)/12; each fin ρt times the
    /// trapezoid's moments, its edges linear in the span.
    #[test]
    fn analytic_material_mass_properties_match_hand_integrals() {
        let got = test_rocket(None).mass_properties();

        // Nose, solid von Kármán.
        let v_nose = PI * R * R * L_NOSE / 2.0;
        let m_nose = RHO_NOSE * v_nose;
        let xc_nose = 11.0 * L_NOSE / 16.0;
        let int_r4 = R.powi(4) * L_NOSE * (PI * PI - 128.0 / 45.0) / (2.0 * PI * PI);
        let int_x2r2 = 25.0 * R * R * L_NOSE.powi(3) / 96.0;
        let ia_nose = RHO_NOSE * PI * int_r4 / 2.0;
        let it_nose = RHO_NOSE * PI * (int_r4 / 4.0 + int_x2r2) - m_nose * xc_nose * xc_nose;

        // Tube, annulus of outer R and inner R − t; the thin-shell mass 2πRLtρ is within t/2R.
        let ri = R - T_WALL;
        let m_tube = RHO_TUBE * PI * (R * R - ri * ri) * L_TUBE;
        let thin = 2.0 * PI * R * L_TUBE * T_WALL * RHO_TUBE;
        assert!((m_tube / thin - 1.0).abs() <= T_WALL / (2.0 * R) + 1e-15);
        let ia_tube = m_tube * (R * R + ri * ri) / 2.0;
        let it_tube = m_tube * (3.0 * (R * R + ri * ri) + L_TUBE * L_TUBE) / 12.0;
        let xc_tube = L_NOSE + L_TUBE / 2.0;

        // Fins: leading edge ξ = Mη/S, trailing edge ξ = A + (M + B − A)η/S.
        let sigma = RHO_FIN * T_FIN;
        let (qle, qte) = (M / S, (M + B - A) / S);
        let area = (A + B) * S / 2.0;
        let i_xi = (edge_power_integral(A, qte, 2) - edge_power_integral(0.0, qle, 2)) / 2.0;
        let i_xi2 = (edge_power_integral(A, qte, 3) - edge_power_integral(0.0, qle, 3)) / 3.0;
        let xi_c = i_xi / area;
        let g = ((A + 3.0 * B) * S.powi(3) + 4.0 * (A + 2.0 * B) * R * S * S + 6.0 * (A + B) * S * R * R) / 12.0;
        let m_fins = 4.0 * sigma * area;
        let ia_fins = 4.0 * sigma * g;
        // Two fins lie along x_B (their ρ adds nothing about x_B) and two along y_B.
        let it_fins = 4.0 * sigma * (i_xi2 - area * xi_c * xi_c) + 2.0 * sigma * g;
        let xc_fins = L_NOSE + L_TUBE - A + xi_c;

        let mass = m_nose + m_tube + m_fins;
        let cg = (m_nose * xc_nose + m_tube * xc_tube + m_fins * xc_fins) / mass;
        let steiner = |m: f64, x: f64| m * (x - cg).powi(2);
        let it = it_nose
            + it_tube
            + it_fins
            + steiner(m_nose, xc_nose)
            + steiner(m_tube, xc_tube)
            + steiner(m_fins, xc_fins);
        let ia = ia_nose + ia_tube + ia_fins;

        // The tube and fins are integrated exactly (polynomials within the rules' degree) and
        // the nose to rounding by the ten-point panels (measured 2e-16 on the inertia, where
        // the two-point rule on 400 panels used before erred by 2e-11), so 1e-13 relative and
        // 1e-13 m are the bounds.
        let rel = |x: f64, y: f64| (x / y - 1.0).abs();
        eprintln!(
            "relative errors: mass {:e}, I_xx {:e}, I_zz {:e}; cg {:e} m",
            rel(got.mass_kg, mass),
            rel(got.inertia_cg.m[(0, 0)], it),
            rel(got.inertia_cg.m[(2, 2)], ia),
            (got.cg_station_m - cg).abs()
        );
        assert!(rel(got.mass_kg, mass) < 1e-13, "mass {} vs {mass}", got.mass_kg);
        assert!((got.cg_station_m - cg).abs() < 1e-13, "cg {} vs {cg}", got.cg_station_m);
        assert!(rel(got.inertia_cg.m[(0, 0)], it) < 1e-13, "I_xx {} vs {it}", got.inertia_cg.m[(0, 0)]);
        assert!(rel(got.inertia_cg.m[(1, 1)], it) < 1e-13, "I_yy {} vs {it}", got.inertia_cg.m[(1, 1)]);
        assert!(rel(got.inertia_cg.m[(2, 2)], ia) < 1e-13, "I_zz {} vs {ia}", got.inertia_cg.m[(2, 2)]);
        // Four evenly spaced fins leave no products of inertia (to rounding of cos/sin of 90°).
        let off = got.inertia_cg.m[(0, 1)].abs() + got.inertia_cg.m[(0, 2)].abs() + got.inertia_cg.m[(1, 2)].abs();
        assert!(off < 1e-15 * it.max(1.0) + 1e-15, "products of inertia {off}");
    }

    /// A declared mass replaces the computed one exactly, as RocketPy's Rocket(mass, inertia,
    /// center_of_mass_without_motor) does; the computed properties stay available.
    #[test]
    fn analytic_mass_override_replaces_the_parts() {
        let o = MassOverride::principal(14.426, 1.278, [6.321, 6.321], 0.034);
        let a = test_rocket(Some(o));
        let rb = a.mass_properties();
        assert_eq!(rb.mass_kg, 14.426);
        assert_eq!(rb.cg_station_m, 1.278);
        assert_eq!(rb.inertia_cg.m, Matrix3::from_diagonal(&Vector3::new(6.321, 6.321, 0.034)));
        assert!((a.computed_mass_properties().mass_kg - test_rocket(None).mass_properties().mass_kg).abs() == 0.0);
        // Inertia about the nose tip adds m s² to the transverse moments.
        assert!((rb.inertia_o().m[(0, 0)] - (6.321 + 14.426 * 1.278 * 1.278)).abs() < 1e-12);
    }

    /// A given mass takes the shape's distribution: the tube's thin shell has I_axial = m R²
    /// and I_transverse = m (R²/2 + L²/12) about its middle, or about a given centre unchanged.
    #[test]
    fn analytic_given_mass_uses_the_thin_shell() {
        let rb =
            revolution_part(0.5, |_| (R, 0.0), L_TUBE, &PartMass::Given { mass_kg: 2.0, cg_from_fore_m: None }, false);
        assert!((rb.mass_kg - 2.0).abs() < 1e-14);
        assert!((rb.cg_station_m - (0.5 + L_TUBE / 2.0)).abs() < 1e-12);
        assert!((rb.inertia_cg.m[(2, 2)] - 2.0 * R * R).abs() < 1e-12);
        assert!((rb.inertia_cg.m[(0, 0)] - 2.0 * (R * R / 2.0 + L_TUBE * L_TUBE / 12.0)).abs() < 1e-12);
        let moved = revolution_part(
            0.5,
            |_| (R, 0.0),
            L_TUBE,
            &PartMass::Given { mass_kg: 2.0, cg_from_fore_m: Some(0.1) },
            false,
        );
        assert!((moved.cg_station_m - 0.6).abs() < 1e-15);
        assert_eq!(moved.inertia_cg, rb.inertia_cg);
    }

    /// Each nose shape's closed-form volume agrees with the numerical integral of its profile,
    /// so its Barrowman CP L − V/A is the one its profile implies. The ten-point panels resolve
    /// these volumes to rounding (1e-16 against a 30-digit quadrature of the ogive); the worst
    /// difference, 1.5e-13 for the ogive, is the closed form's own rounding, where L ρ² and
    /// (ρ − R) ρ² asin(L/ρ) cancel to two digits. 1e-12 is the bound.
    #[test]
    fn analytic_nose_volumes_match_their_profiles() {
        let mut worst: f64 = 0.0;
        for shape in every_nose_shape() {
            let (l, r) = (0.61, 0.1015);
            let v = revolution(|x| nose_radius_and_slope(shape, l, r, x), l, Wall::Solid, true).mass;
            let closed = nose_volume_fraction(shape, l, r) * PI * r * r * l;
            worst = worst.max((v / closed - 1.0).abs());
            assert!((v / closed - 1.0).abs() < 1e-12, "{shape:?}: {v} vs {closed}");
            assert!((radius_at(shape, l, r, l) - r).abs() < 1e-12 && radius_at(shape, l, r, 0.0).abs() < 1e-12);
        }
        eprintln!("worst relative volume error {worst:e}");
        // The classical fractions: cone 2/3, von Kármán 1/2, LV-Haack 7/16, parabola 7/15.
        assert!((nose_cp_from_tip_m(NoseShape::Conical, 1.0, 0.1) - 2.0 / 3.0).abs() < 1e-15);
        assert!((nose_cp_from_tip_m(NoseShape::VonKarman, 1.0, 0.1) - 0.5).abs() < 1e-15);
        assert!((nose_cp_from_tip_m(NoseShape::Haack { c: 1.0 / 3.0 }, 1.0, 0.1) - 7.0 / 16.0).abs() < 1e-15);
        assert!((nose_cp_from_tip_m(NoseShape::Parabolic { k: 1.0 }, 1.0, 0.1) - 7.0 / 15.0).abs() < 1e-15);
    }

    /// At Mach 0 with a flat plate, Diederich's correlation is Barrowman's fin formula
    /// 4n(s/d)²/(1 + √(1 + (2 l_m/(a + b))²)) × K, l_m the mid-chord line's length.
    #[test]
    fn analytic_fin_slope_reduces_to_barrowman() {
        let f = fins(PartMass::Given { mass_kg: 0.1, cg_from_fore_m: None });
        let d = 2.0 * R;
        let a_ref = PI * R * R;
        let l_m = (S * S + (M + B / 2.0 - A / 2.0).powi(2)).sqrt();
        let barrowman =
            4.0 * 4.0 * (S / d).powi(2) / (1.0 + (1.0 + (2.0 * l_m / (A + B)).powi(2)).sqrt()) * (1.0 + R / (S + R));
        let ours = fin_set_cn_alpha(&f, a_ref, 0.0);
        assert!((ours / barrowman - 1.0).abs() < 1e-13, "{ours} vs {barrowman}");
        // The sampled table is the closed form at its grid points and, linear between them,
        // within 1e-4 at their midpoints (measured 8.7e-5, between Mach 2 and 2.05; 5e-5 just
        // below Mach 0.8, where √(1 − M²) bends fastest).
        let table = fin_lift_table(&f, a_ref);
        let grid = fin_mach_grid();
        let mut worst: f64 = 0.0;
        for w in grid.windows(2) {
            assert!((table.at(w[0]) / fin_set_cn_alpha(&f, a_ref, w[0]) - 1.0).abs() < 1e-15);
            // The nanometre-wide step at Mach 1.1, where RocketPy's β jumps, is not interpolation.
            if w[1] - w[0] > 1e-6 {
                let m = 0.5 * (w[0] + w[1]);
                let e = (table.at(m) / fin_set_cn_alpha(&f, a_ref, m) - 1.0).abs();
                worst = worst.max(e);
            }
        }
        eprintln!("worst midpoint interpolation error {worst:e}");
        assert!(worst < 1e-4, "table interpolation off by {worst:e}");
    }

    /// Canted fins at constant speed spin up to p d/2V = −C_l0/C_lp; the forcing is odd in the
    /// cant and the damping negative and even.
    #[test]
    fn analytic_roll_forcing_is_odd_in_cant_and_damping_negative() {
        let mut f = fins(PartMass::Given { mass_kg: 0.1, cg_from_fore_m: None });
        f.cant_rad = 0.02;
        let mut g = f;
        g.cant_rad = -0.02;
        let make = |f: FinSet| {
            Airframe::new(
                vec![
                    Placed {
                        station_m: 0.0,
                        component: Component::BodyTube(BodyTube {
                            length_m: 1.0,
                            radius_m: R,
                            mass: PartMass::Given { mass_kg: 1.0, cg_from_fore_m: None },
                        }),
                    },
                    Placed { station_m: 0.8, component: Component::FinSet(f) },
                ],
                None,
            )
            .unwrap()
        };
        let (a, d) = (PI * R * R, 2.0 * R);
        let rp = make(f).roll(a, d).unwrap();
        let rn = make(g).roll(a, d).unwrap();
        assert!(rp.c_l0 > 0.0 && (rp.c_l0 + rn.c_l0).abs() < 1e-15);
        assert!(rp.c_lp < 0.0 && (rp.c_lp - rn.c_lp).abs() < 1e-15);
    }

    /// Bad fields are refused with their path.
    #[test]
    fn regress_errors_name_the_field() {
        let mut f = fins(PartMass::Given { mass_kg: 0.1, cg_from_fore_m: None });
        f.span_m = 0.0;
        let tube =
            BodyTube { length_m: 1.0, radius_m: R, mass: PartMass::Given { mass_kg: 1.0, cg_from_fore_m: None } };
        let err = Airframe::new(
            vec![
                Placed { station_m: 0.0, component: Component::BodyTube(tube) },
                Placed { station_m: 0.1, component: Component::PointMass(PointMass { mass_kg: 1.0 }) },
                Placed { station_m: 0.8, component: Component::FinSet(f) },
            ],
            None,
        )
        .unwrap_err();
        assert_eq!(err.to_string(), "components[2].span_m: must be > 0");
        let bad = MassOverride::principal(1.0, 0.5, [1.0, 1.0], 3.0);
        let err = Airframe::new(vec![Placed { station_m: 0.0, component: Component::BodyTube(tube) }], Some(bad))
            .unwrap_err();
        assert!(err.to_string().starts_with("mass_override.inertia_cg:"), "{err}");
    }

    /// The ten-point table is the Gauss–Legendre rule: its weights sum to 2 and it integrates
    /// every monomial up to degree 19 exactly over [−1, 1] (to rounding), the defining property
    /// of the n-point Gauss rule (Abramowitz & Stegun 1964, 25.4.29).
    #[test]
    fn analytic_gauss_legendre_table_is_exact_to_degree_19() {
        for k in 0..=19 {
            let sum: f64 = GAUSS_LEGENDRE_10.iter().map(|&(x, w)| w * (x.powi(k) + (-x).powi(k))).sum();
            let exact = if k % 2 == 0 { 2.0 / f64::from(k + 1) } else { 0.0 };
            assert!((sum - exact).abs() < 4e-16, "degree {k}: {sum} vs {exact}");
        }
    }

    /// The profiles' hand-differentiated slopes agree with a central difference of
    /// `radius_at`, and their radii with `radius_at` itself. The difference, with step
    /// h = 1e-5 L, errs by h² r‴/6 (about 1e-10 relative away from the tip) plus a rounding of
    /// about 1e-16 r/h (1e-11), so 1e-8 relative is the bound. The radii differ only by
    /// rounding: the Haack angle and sine are taken as 2 atan2(√u, √(1 − u)) and 2√(u (1 − u)),
    /// and `radius_at`'s ogive w + R − ρ loses about a digit to cancellation here (ρ/R ≈ 18),
    /// where the fast path's x (2L − x)/(w + ρ − R) loses none; hence 1e-14 R.
    #[test]
    fn analytic_nose_slopes_match_their_profiles() {
        let (l, r) = (0.61, 0.1015);
        let h = 1e-5 * l;
        for shape in every_nose_shape() {
            for i in 1..20 {
                let x = l * f64::from(i) / 20.0;
                let (radius, slope) = nose_radius_and_slope(shape, l, r, x);
                let fd = (radius_at(shape, l, r, x + h) - radius_at(shape, l, r, x - h)) / (2.0 * h);
                assert!(
                    (radius - radius_at(shape, l, r, x)).abs() < 1e-14 * r,
                    "{shape:?} at {x}: radius {radius} vs {}",
                    radius_at(shape, l, r, x)
                );
                assert!((slope - fd).abs() < 1e-8 * slope.abs().max(r / l), "{shape:?} at {x}: slope {slope} vs {fd}");
            }
        }
    }

    /// The rule this module used before the ten-point panels, refined: the composite two-point
    /// Gauss–Legendre rule on `panels` uniform panels of the nose's graded coordinate, with no
    /// panel end at a thick wall's opening, on the same slices. At 400 panels it erred by up to
    /// 4.5e-8, mostly at a thick wall's opening, a kink it converges on only as h³; at 2¹⁴
    /// panels its quadrature error is below 1e-14 (h⁴ on the smooth part, (400/2¹⁴)³ times the
    /// old error at the kink), and what is left is the rounding of its 32768 terms, measured
    /// up to 2.3e-13 (in the transverse inertia, where m₂ − m x_c² cancels) against 30-digit
    /// quadratures of the model.
    fn two_point_reference<F: Fn(f64) -> (f64, f64)>(
        profile: F,
        length: f64,
        wall: Wall,
        panels: usize,
    ) -> AxialMoments {
        let h = 1.0 / panels as f64;
        let gl = 0.5 / 3f64.sqrt();
        let mut sums = SliceSums::default();
        for i in 0..panels {
            let mid = (i as f64 + 0.5) * h;
            for u in [mid - gl * h, mid + gl * h] {
                let (x, jac) = (length * u * u * (3.0 - 2.0 * u), 6.0 * length * u * (1.0 - u));
                let (ro, slope) = profile(x);
                sums.add(h / 2.0 * jac, x, slice(wall, ro, slope));
            }
        }
        sums.moments(length)
    }

    fn every_nose_shape() -> [NoseShape; 9] {
        [
            NoseShape::Conical,
            NoseShape::Ogive,
            NoseShape::VonKarman,
            NoseShape::Haack { c: 1.0 / 3.0 },
            NoseShape::Haack { c: 2.0 / 3.0 },
            NoseShape::Parabolic { k: 1.0 },
            NoseShape::Parabolic { k: 0.5 },
            NoseShape::PowerSeries { n: 0.5 },
            NoseShape::Elliptical,
        ]
    }

    /// The fast path (ten-point rule on panels halved toward the tip, one panel end at a thick
    /// wall's opening) against the old rule refined to 2¹⁴ panels, for every shape, wall and a
    /// stubby and a slender cone. Both integrate the same slices, so they differ only by their
    /// quadrature and rounding errors: against 30-digit quadratures of the model the fast path
    /// errs by at most 1e-14 and the reference by 2.3e-13, hence the bound 1e-12 (measured
    /// worst difference 2e-13). A power series with 4n not an integer is left out: its thin
    /// surface's u^(4n − 1) at the tip converges slowly on both.
    #[test]
    fn val_fast_revolution_matches_the_refined_two_point_rule() {
        let mut worst: f64 = 0.0;
        for shape in every_nose_shape() {
            for (l, r, t) in [(0.61, 0.1015, 0.003), (0.8, 0.02, 0.001)] {
                for wall in [Wall::Solid, Wall::Thick(t), Wall::Surface] {
                    let profile = |x: f64| nose_radius_and_slope(shape, l, r, x);
                    let fast = revolution(profile, l, wall, true);
                    let slow = two_point_reference(profile, l, wall, 1 << 14);
                    let pairs = [
                        (fast.mass, slow.mass),
                        (fast.x_c, slow.x_c),
                        (fast.axial, slow.axial),
                        (fast.transverse_c, slow.transverse_c),
                    ];
                    for (a, b) in pairs {
                        let e = (a / b - 1.0).abs();
                        worst = worst.max(e);
                        assert!(e < 1e-12, "{shape:?} {wall:?} L {l} R {r}: {a} vs {b} ({e:e})");
                    }
                }
            }
        }
        eprintln!("worst relative difference {worst:e}");
    }

    /// Two walls in closed form. A thick cone r = s x (s = R/L) has the inner radius
    /// s (x − x*) beyond x* = t √(1 + s²)/s and is solid before it, so its moments are
    /// polynomial integrals with a kink at x* (which the rule takes as a panel end):
    /// m/π = s² (L³ − D³)/3 with D = L − x*, ∫λx/π = s² (L⁴/4 − D⁴/4 − x* D³/3),
    /// ∫λx²/π = s² (L⁵/5 − D⁵/5 − x* D⁴/2 − x*² D³/3) and ∫(r⁴ − rᵢ⁴) = s⁴ (L⁵ − D⁵)/5.
    /// A hemispherical shell (the elliptical nose with L = R, whose slope is infinite at the
    /// tip) has area 2πR², its centroid R/2 from the tip, axial inertia 2/3 m R² and, about
    /// its centroid, 2/3 m R² − m (R/2)² = 5/12 m R² (Archimedes; a spherical shell's 2/3 m R²
    /// about every axis through its centre). The cone's integrands are polynomials of degree
    /// at most 14 in u, integrated exactly; the shell's are smooth on u; 1e-13 covers rounding.
    #[test]
    fn analytic_thick_cone_and_hemispherical_shell_match_closed_forms() {
        let (l, r, t): (f64, f64, f64) = (0.5, 0.049, 0.004);
        let s = r / l;
        let xs = t * (1.0 + s * s).sqrt() / s;
        let d = l - xs;
        let m = PI * s * s * (l.powi(3) - d.powi(3)) / 3.0;
        let m1 = PI * s * s * (l.powi(4) / 4.0 - d.powi(4) / 4.0 - xs * d.powi(3) / 3.0);
        let m2 = PI * s * s * (l.powi(5) / 5.0 - d.powi(5) / 5.0 - xs * d.powi(4) / 2.0 - xs * xs * d.powi(3) / 3.0);
        let j4 = s.powi(4) * (l.powi(5) - d.powi(5)) / 5.0;
        let x_c = m1 / m;
        let cone = revolution(|x| nose_radius_and_slope(NoseShape::Conical, l, r, x), l, Wall::Thick(t), true);
        let rel = |a: f64, b: f64| (a / b - 1.0).abs();
        let errors = [
            rel(cone.mass, m),
            rel(cone.x_c, x_c),
            rel(cone.axial, PI * j4 / 2.0),
            rel(cone.transverse_c, PI * j4 / 4.0 + m2 - m * x_c * x_c),
        ];
        eprintln!("thick cone: {errors:?}");
        assert!(errors.iter().all(|&e| e < 1e-13), "thick cone {errors:?}");

        let shell = revolution(|x| nose_radius_and_slope(NoseShape::Elliptical, r, r, x), r, Wall::Surface, true);
        let area = 2.0 * PI * r * r;
        let errors = [
            rel(shell.mass, area),
            rel(shell.x_c, r / 2.0),
            rel(shell.axial, 2.0 / 3.0 * area * r * r),
            rel(shell.transverse_c, 5.0 / 12.0 * area * r * r),
        ];
        eprintln!("hemispherical shell: {errors:?}");
        assert!(errors.iter().all(|&e| e < 1e-13), "shell {errors:?}");
    }
}
