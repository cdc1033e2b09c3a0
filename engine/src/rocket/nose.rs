//! Nose-cone profiles, their slopes and volumes (Crowell 1996; Niskanen 2013, ch. 3), and the
//! Barrowman centre of pressure they imply.

use core::f64::consts::PI;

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
    /// OpenRocket's ogive family: an arc whose radius of curvature is the tangent ogive's over
    /// `k` in [0, 1] (1 the tangent ogive, towards 0 a cone: secant ogives between; Niskanen
    /// 2013, appendix A.2).
    OgiveSeries {
        /// κ = ρ_tangent/ρ.
        k: f64,
    },
}

/// The ogive series' circle (Niskanen 2013, appendix A.2): for κ > 0 the radius of curvature
/// ρ² = (L² + R²)((2 − κ)²L² + κ²R²)/(4κ²R²), the centre L/κ along the axis from the tip and
/// y₀ = √(ρ² − (L/κ)²) below it; returns (ρ, L/κ, y₀, the length scale). The formula needs
/// L ≥ R: a shorter cone takes the profile of L = R compressed along the axis, as OpenRocket
/// does.
fn ogive_series_circle(k: f64, length: f64, base_radius: f64) -> (f64, f64, f64, f64) {
    let (l, r) = (length.max(base_radius), base_radius);
    let rho2 = (l * l + r * r) * ((2.0 - k) * (2.0 - k) * l * l + k * k * r * r) / (4.0 * k * k * r * r);
    let x0 = l / k;
    (rho2.sqrt(), x0, (rho2 - x0 * x0).max(0.0).sqrt(), l / length)
}

/// Below this κ the ogive series is taken as the cone it tends to: the circle's radius grows
/// as 1/κ and its difference of square roots loses every digit.
const OGIVE_SERIES_MIN_K: f64 = 1e-3;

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
        NoseShape::OgiveSeries { k } if k < OGIVE_SERIES_MIN_K => r * u,
        NoseShape::OgiveSeries { k } => {
            let (rho, x0, y0, scale) = ogive_series_circle(k, l, r);
            let t = x0 - x * scale;
            (rho * rho - t * t).max(0.0).sqrt() - y0
        }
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
pub(crate) fn nose_radius_and_slope(shape: NoseShape, length: f64, base_radius: f64, x: f64) -> (f64, f64) {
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
        NoseShape::OgiveSeries { k } if k < OGIVE_SERIES_MIN_K => (r * u, r / l),
        // r = √(ρ² − (x₀ − σx)²) − y₀ with σ the length scale, so r′ = σ (x₀ − σx)/√(…).
        NoseShape::OgiveSeries { k } => {
            let (rho, x0, y0, scale) = ogive_series_circle(k, l, r);
            let t = x0 - x * scale;
            let w = (rho * rho - t * t).max(0.0).sqrt();
            (w - y0, scale * t / w)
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
        // No closed form is kept for the secant ogives: the profile's integral, by the mass
        // properties' quadrature (to rounding, `analytic_nose_volumes_match_their_profiles`).
        NoseShape::OgiveSeries { .. } => super::mass::solid_volume(shape, l, r) / (PI * r * r * l),
    }
}

/// The nose cone's centre of pressure, m aft of its tip: X = L − V/A_base (Barrowman 1967,
/// ch. 3; Niskanen 2013, ch. 3). For the shapes RocketPy 1.13.0 names this is its `k L`
/// except the parabolic (RocketPy 0.5 L, Barrowman 7/15 L for K′ = 1) and LV-Haack (RocketPy
/// 0.563 L, Barrowman 7/16 L), where this follows Barrowman (the RocketPy normal-force model
/// takes RocketPy's: `aero::rocketpy::rocketpy_nose_cp_from_tip_m`).
pub fn nose_cp_from_tip_m(shape: NoseShape, length: f64, base_radius: f64) -> f64 {
    length * (1.0 - nose_volume_fraction(shape, length, base_radius))
}
