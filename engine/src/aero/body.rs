//! Bodies of revolution (nose cones, tubes, transitions): their profile integrals, Barrowman's
//! normal force with Galejs's body lift, and the pressure drag of noses, shoulders and
//! boattails from subsonic to supersonic speeds (Barrowman 1967, ch. 3; Galejs 1999; Niskanen
//! 2013, sections 3.2.1 and 3.4.2, appendix B; Stoney 1961).

use super::coefficients::{base_cd, interpolate, stagnation_cd, GAMMA};
use crate::rocket::{self, NoseShape};
use core::f64::consts::PI;

/// Galejs's body-lift coefficient K in C_N = K (A_plan/A_ref) sin²α (Galejs 1999, as
/// Niskanen 2013, eq. 3.26 takes it).
pub const BODY_LIFT_K: f64 = 1.1;

/// A body component's profile: radius and slope against x from its forward end.
#[derive(Clone, Copy, Debug)]
pub(super) struct Profile {
    /// Length, m.
    pub length_m: f64,
    /// Forward and aft radii, m.
    pub fore_radius_m: f64,
    pub aft_radius_m: f64,
    /// The nose shape that runs from the smaller end, and the base radius it spans; None for a
    /// tube.
    shape: Option<(NoseShape, f64)>,
}

impl Profile {
    /// The profile of a body component; None for the others.
    pub fn of(c: &rocket::Component) -> Option<Self> {
        use rocket::Component as C;
        Some(match c {
            C::NoseCone(n) => Self {
                length_m: n.length_m,
                fore_radius_m: 0.0,
                aft_radius_m: n.base_radius_m,
                shape: Some((n.shape, n.base_radius_m)),
            },
            C::BodyTube(t) => {
                Self { length_m: t.length_m, fore_radius_m: t.radius_m, aft_radius_m: t.radius_m, shape: None }
            }
            C::Transition(t) => Self {
                length_m: t.length_m,
                fore_radius_m: t.fore_radius_m,
                aft_radius_m: t.aft_radius_m,
                shape: (t.fore_radius_m != t.aft_radius_m).then(|| (t.shape, (t.aft_radius_m - t.fore_radius_m).abs())),
            },
            _ => return None,
        })
    }

    /// Whether the radius grows aft (a nose or a shoulder).
    fn growing(&self) -> bool {
        self.aft_radius_m > self.fore_radius_m
    }

    /// The radius and slope dr/dx at x from the forward end, 0 < x < L.
    pub fn radius_and_slope(&self, x: f64) -> (f64, f64) {
        let Some((shape, delta)) = self.shape else { return (self.fore_radius_m, 0.0) };
        let small = self.fore_radius_m.min(self.aft_radius_m);
        let l = self.length_m;
        let xi = if self.growing() { x } else { l - x };
        let (r, s) = rocket::nose_radius_and_slope(shape, l, delta, xi.clamp(0.0, l));
        (small + r, if self.growing() { s } else { -s })
    }

    /// ∫ f(x, r, r′) dx over the length, on x = L u² from the forward end and x = L (1 − u²)
    /// from the aft end joined at the middle, so the root-type singularities of the tips'
    /// slopes leave smooth integrands; 10-point Gauss–Legendre on 8 panels of u each side.
    fn integrate<F: Fn(f64, f64, f64) -> f64>(&self, f: F) -> f64 {
        const NODES: [(f64, f64); 5] = [
            (0.148_874_338_981_631_22, 0.295_524_224_714_752_87),
            (0.433_395_394_129_247_2, 0.269_266_719_309_996_35),
            (0.679_409_568_299_024_4, 0.219_086_362_515_982_04),
            (0.865_063_366_688_984_5, 0.149_451_349_150_580_6),
            (0.973_906_528_517_171_7, 0.066_671_344_308_688_14),
        ];
        const PANELS: usize = 8;
        let l = self.length_m;
        let umax = core::f64::consts::FRAC_1_SQRT_2; // x = L/2 at u = 1/√2 on either side
        let mut sum = 0.0;
        for side in [false, true] {
            for p in 0..PANELS {
                let (a, b) = (umax * p as f64 / PANELS as f64, umax * (p + 1) as f64 / PANELS as f64);
                let (mid, half) = (0.5 * (a + b), 0.5 * (b - a));
                for (node, w) in NODES {
                    for u in [mid - half * node, mid + half * node] {
                        let x = if side { l * (1.0 - u * u) } else { l * u * u };
                        let (r, s) = self.radius_and_slope(x);
                        sum += w * half * 2.0 * l * u * f(x, r, s);
                    }
                }
            }
        }
        sum
    }

    /// The planform (projected side) area ∫2r dx, m², and its centroid from the forward end, m.
    pub fn planform(&self) -> (f64, f64) {
        if self.shape.is_none() {
            return (2.0 * self.fore_radius_m * self.length_m, self.length_m / 2.0);
        }
        let area = self.integrate(|_, r, _| 2.0 * r);
        let moment = self.integrate(|x, r, _| 2.0 * r * x);
        (area, moment / area)
    }

    /// The wetted area ∫2πr √(1 + r′²) dx, m².
    pub fn wetted_area_m2(&self) -> f64 {
        if self.shape.is_none() {
            return 2.0 * PI * self.fore_radius_m * self.length_m;
        }
        self.integrate(|_, r, s| 2.0 * PI * r * (1.0 + s * s).sqrt())
    }

    /// The joint angle's sine at the large end, from the radius 1 % of the length short of it
    /// (Niskanen 2013, eq. 3.86's φ, taken as OpenRocket takes it).
    pub fn joint_sine(&self) -> f64 {
        let Some((_, delta)) = self.shape else { return 0.0 };
        let l = self.length_m;
        let x = if self.growing() { 0.99 * l } else { 0.01 * l };
        let big = self.fore_radius_m.max(self.aft_radius_m);
        let dr = big - self.radius_and_slope(x).0;
        let _ = delta;
        dr / dr.hypot(0.01 * l)
    }
}

/// A body component's normal-force slope 2 (A_aft − A_fore)/A_ref per radian and its centre of
/// pressure from the forward end, (L A_aft − V)/(A_aft − A_fore) (Barrowman 1967, ch. 3;
/// Niskanen 2013, eqs. 3.17 and 3.28); None for a tube, which has no slope.
pub fn slope_and_cp(c: &rocket::Component, reference_area_m2: f64) -> Option<(f64, f64)> {
    use rocket::Component as C;
    match c {
        C::NoseCone(n) => Some((
            2.0 * PI * n.base_radius_m * n.base_radius_m / reference_area_m2,
            rocket::nose_cp_from_tip_m(n.shape, n.length_m, n.base_radius_m),
        )),
        C::Transition(t) if t.fore_radius_m != t.aft_radius_m => {
            let (a0, a1) = (PI * t.fore_radius_m.powi(2), PI * t.aft_radius_m.powi(2));
            Some((2.0 * (a1 - a0) / reference_area_m2, crate::aero::rocketpy::transition_cp_from_fore_m(t)))
        }
        _ => None,
    }
}

/// Stoney's pressure drag curves of nose cones of fineness 3 against Mach (Stoney 1961, NASA
/// TR R-100, p. 16, as Niskanen 2013, appendix B.3 takes them): (Mach, C_D on the frontal area).
mod stoney {
    pub const ELLIPSOID: [(f64, f64); 7] =
        [(1.2, 0.110), (1.25, 0.128), (1.3, 0.140), (1.4, 0.148), (1.6, 0.152), (2.0, 0.159), (2.4, 0.162)];
    pub const POWER_QUARTER: [(f64, f64); 9] = [
        (1.2, 0.140),
        (1.3, 0.156),
        (1.4, 0.169),
        (1.6, 0.192),
        (1.8, 0.206),
        (2.2, 0.227),
        (2.6, 0.241),
        (3.0, 0.249),
        (3.6, 0.252),
    ];
    pub const POWER_HALF: [(f64, f64); 9] = [
        (0.925, 0.0),
        (0.95, 0.014),
        (1.0, 0.050),
        (1.05, 0.060),
        (1.1, 0.059),
        (1.2, 0.081),
        (1.3, 0.084),
        (1.7, 0.085),
        (2.0, 0.078),
    ];
    pub const POWER_THREE_QUARTERS: [(f64, f64); 10] = [
        (0.8, 0.0),
        (0.9, 0.015),
        (1.0, 0.078),
        (1.06, 0.121),
        (1.2, 0.110),
        (1.4, 0.098),
        (1.6, 0.090),
        (2.0, 0.084),
        (2.8, 0.078),
        (3.4, 0.074),
    ];
    pub const VON_KARMAN: [(f64, f64); 10] = [
        (0.9, 0.0),
        (0.95, 0.010),
        (1.0, 0.027),
        (1.05, 0.055),
        (1.1, 0.070),
        (1.2, 0.081),
        (1.4, 0.095),
        (1.6, 0.097),
        (2.0, 0.091),
        (3.0, 0.083),
    ];
    pub const LV_HAACK: [(f64, f64); 9] = [
        (0.9, 0.0),
        (0.95, 0.010),
        (1.0, 0.024),
        (1.05, 0.066),
        (1.1, 0.084),
        (1.2, 0.100),
        (1.4, 0.114),
        (1.6, 0.117),
        (2.0, 0.113),
    ];
    pub const PARABOLIC: [(f64, f64); 8] = [
        (0.95, 0.0),
        (0.975, 0.016),
        (1.0, 0.041),
        (1.05, 0.092),
        (1.1, 0.109),
        (1.2, 0.119),
        (1.4, 0.113),
        (1.7, 0.108),
    ];
    pub const PARABOLIC_HALF: [(f64, f64); 9] = [
        (0.8, 0.0),
        (0.9, 0.016),
        (0.95, 0.042),
        (1.0, 0.100),
        (1.05, 0.126),
        (1.1, 0.125),
        (1.3, 0.100),
        (1.5, 0.090),
        (1.8, 0.088),
    ];
    pub const PARABOLIC_THREE_QUARTERS: [(f64, f64); 8] = [
        (0.9, 0.0),
        (0.95, 0.023),
        (1.0, 0.073),
        (1.05, 0.098),
        (1.1, 0.107),
        (1.2, 0.106),
        (1.4, 0.089),
        (1.7, 0.082),
    ];
}

/// A pressure-drag curve on the frontal area against Mach, linear between points, constant
/// beyond them.
#[derive(Clone, Debug)]
struct Curve(Vec<(f64, f64)>);

impl Curve {
    fn of(points: &[(f64, f64)]) -> Self {
        Self(points.to_vec())
    }
    fn at(&self, m: f64) -> f64 {
        let (x, y): (Vec<f64>, Vec<f64>) = self.0.iter().copied().unzip();
        interpolate(&x, &y, m)
    }
    /// The blunt cylinder's curve (Niskanen 2013, appendix B.1), every 0.05 to Mach 3.
    fn blunt() -> Self {
        Self((0..60).map(|i| (0.05 * f64::from(i), stagnation_cd(0.05 * f64::from(i)))).collect())
    }
    /// p·b + (1 − p)·a on the union of their points.
    fn blend(a: &Curve, b: &Curve, p: f64) -> Self {
        let mut xs: Vec<f64> = a.0.iter().chain(b.0.iter()).map(|q| q.0).collect();
        xs.sort_by(f64::total_cmp);
        xs.dedup();
        Self(xs.into_iter().map(|m| (m, p * b.at(m) + (1.0 - p) * a.at(m))).collect())
    }
    /// A fineness-3 curve carried to fineness f: C₀ (C₃/C₀)^log₄(f + 1), C₀ the blunt
    /// cylinder's (Niskanen 2013, eq. B.8).
    fn to_fineness(&self, f: f64) -> Self {
        let e = (f + 1.0).ln() / 4f64.ln();
        Self(self.0.iter().map(|&(m, c3)| (m, stagnation_cd(m) * (c3 / stagnation_cd(m)).powf(e))).collect())
    }
}

/// The conical and ogive noses' curve: at and above Mach 1.3 Hoerner's cone
/// 2.1 sin²ε + 0.5 sin ε/√(M² − 1); between Mach 1 and 1.3 the cubic through C_D = sin ε at
/// Mach 1 with slope 4/(γ + 1) (1 − C_D/2) there, and the supersonic value and slope at 1.3
/// (Hoerner 1965, pp. 16-18 to 16-20; Niskanen 2013, eqs. B.3–B.5), held beyond Mach 4; times the
/// ogive's shape factor 0.72 (κ − 1/2)² + 0.82 (Niskanen 2013, appendix B.4). The sine is the
/// joint's.
fn ogive_curve(kappa: f64, sin_e: f64) -> Curve {
    let mul = 0.72 * (kappa - 0.5).powi(2) + 0.82;
    let sup = |m: f64| 2.1 * sin_e * sin_e + 0.5 * sin_e / (m * m - 1.0).sqrt();
    let sup_slope = |m: f64| -0.5 * sin_e * m / (m * m - 1.0).powf(1.5);
    let (y0, d0) = (sin_e, 4.0 / (GAMMA + 1.0) * (1.0 - 0.5 * sin_e));
    let (y1, d1) = (sup(1.3), sup_slope(1.3));
    let h = 0.3;
    let hermite = |m: f64| {
        let t = (m - 1.0) / h;
        let (t2, t3) = (t * t, t * t * t);
        (2.0 * t3 - 3.0 * t2 + 1.0) * y0
            + (t3 - 2.0 * t2 + t) * h * d0
            + (-2.0 * t3 + 3.0 * t2) * y1
            + (t3 - t2) * h * d1
    };
    let mut pts: Vec<(f64, f64)> = (0..=15).map(|i| 1.0 + 0.02 * f64::from(i)).map(|m| (m, mul * hermite(m))).collect();
    pts.extend((66..200).map(|i| 0.02 * f64::from(i)).map(|m| (m, mul * sup(m))));
    Curve(pts)
}

/// A nose's (or a shoulder's) pressure drag on its frontal area against Mach, from its shape,
/// fineness f = L/(2ΔR) and joint sine (Niskanen 2013, section 3.4.2 and appendix B): the
/// transonic and supersonic curve of its shape, and below it a·M^b + 0.8 sin²φ fitted to the
/// curve's value and slope at its first point (eq. 3.87), or that first value held when the
/// fit has no room (the curve starts within 0.01 of 0.8 sin²φ, or flat).
pub struct NosePressure {
    curve: Curve,
    /// (a, b, cd₀) of the subsonic fit, and the Mach number it reaches.
    fit: Option<(f64, f64, f64)>,
    start: f64,
}

impl NosePressure {
    /// The drag model of a nose of `shape` with fineness `fineness` and joint sine `sin_phi`.
    pub fn new(shape: NoseShape, fineness: f64, sin_phi: f64) -> Self {
        let cone3 = || ogive_curve(0.0, 1.0 / (1.0 + 4.0 * 9.0f64).sqrt());
        let data = |c: &[(f64, f64)]| Curve::of(c);
        use stoney::*;
        // The ogive family's curves are for the nose itself; the others are fineness-3 data,
        // blended between the shapes that bracket the parameter, then carried to the fineness.
        let curve = match shape {
            NoseShape::Conical => ogive_curve(0.0, sin_phi),
            NoseShape::Ogive => ogive_curve(1.0, sin_phi),
            NoseShape::OgiveSeries { k } => ogive_curve(k, sin_phi),
            other => {
                let c3 = match other {
                    NoseShape::Elliptical => data(&ELLIPSOID),
                    NoseShape::PowerSeries { n } if n <= 0.25 => {
                        Curve::blend(&Curve::blunt(), &data(&POWER_QUARTER), n * 4.0)
                    }
                    NoseShape::PowerSeries { n } if n <= 0.5 => {
                        Curve::blend(&data(&POWER_QUARTER), &data(&POWER_HALF), (n - 0.25) * 4.0)
                    }
                    NoseShape::PowerSeries { n } if n <= 0.75 => {
                        Curve::blend(&data(&POWER_HALF), &data(&POWER_THREE_QUARTERS), (n - 0.5) * 4.0)
                    }
                    NoseShape::PowerSeries { n } => {
                        Curve::blend(&data(&POWER_THREE_QUARTERS), &cone3(), (n - 0.75) * 4.0)
                    }
                    NoseShape::Parabolic { k } if k <= 0.5 => Curve::blend(&cone3(), &data(&PARABOLIC_HALF), k * 2.0),
                    NoseShape::Parabolic { k } if k <= 0.75 => {
                        Curve::blend(&data(&PARABOLIC_HALF), &data(&PARABOLIC_THREE_QUARTERS), (k - 0.5) * 4.0)
                    }
                    NoseShape::Parabolic { k } => {
                        Curve::blend(&data(&PARABOLIC_THREE_QUARTERS), &data(&PARABOLIC), (k - 0.75) * 4.0)
                    }
                    NoseShape::VonKarman => data(&VON_KARMAN),
                    // Stoney has data to C = 1/3 (LV-Haack); beyond it the LV-Haack's is kept.
                    NoseShape::Haack { c } => Curve::blend(&data(&VON_KARMAN), &data(&LV_HAACK), (3.0 * c).min(1.0)),
                    _ => unreachable!("the ogive family is handled above"),
                };
                c3.to_fineness(fineness)
            }
        };
        let start = curve.0[0].0;
        let first = curve.at(start);
        let cd0 = 0.8 * sin_phi * sin_phi;
        let slope = (curve.at(start + 0.01) - first) / 0.01;
        let fit = if first < 0.001 || cd0 >= first - 0.01 || slope <= 0.01 {
            None
        } else {
            let b = start * slope / (first - cd0);
            Some(((first - cd0) / start.powf(b), b, cd0))
        };
        Self { curve, fit, start }
    }

    /// C_D on the frontal area at Mach `m`.
    pub fn at(&self, m: f64) -> f64 {
        match self.fit {
            Some((a, b, cd0)) if m < self.start => a * m.powf(b) + cd0,
            _ => self.curve.at(m),
        }
    }
}

/// A boattail's pressure drag on its frontal area: the base drag when it is shorter than its
/// diameter change, none when three times longer, linear between in γ = L/(d_fore − d_aft)
/// (Niskanen 2013, eq. 3.88, after Hoerner's wedges).
pub fn boattail_cd(mach: f64, gamma: f64) -> f64 {
    let k = if gamma <= 1.0 {
        1.0
    } else if gamma >= 3.0 {
        0.0
    } else {
        (3.0 - gamma) / 2.0
    };
    base_cd(mach) * k
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A nose's planform and wetted area by the profile's quadrature against closed forms: a
    /// cone's R L with centroid 2L/3 and πR√(R² + L²); an elliptical nose's πRL/2 with centroid
    /// L − 4L/3π (the half ellipse's), and a hemisphere's 2πR² (L = R). The substitution leaves
    /// smooth integrands, so 1e-9 relative is the bound.
    #[test]
    fn analytic_profile_integrals_match_closed_forms() {
        let cone =
            Profile { length_m: 0.3, fore_radius_m: 0.0, aft_radius_m: 0.05, shape: Some((NoseShape::Conical, 0.05)) };
        let (a, x) = cone.planform();
        assert!((a / (0.05 * 0.3) - 1.0).abs() < 1e-12 && (x / 0.2 - 1.0).abs() < 1e-12, "{a} {x}");
        let wet = cone.wetted_area_m2();
        assert!((wet / (PI * 0.05 * (0.05f64.hypot(0.3))) - 1.0).abs() < 1e-12);
        let (l, r) = (0.2, 0.05);
        let ell = Profile { length_m: l, fore_radius_m: 0.0, aft_radius_m: r, shape: Some((NoseShape::Elliptical, r)) };
        let (a, x) = ell.planform();
        assert!((a / (PI * r * l / 2.0) - 1.0).abs() < 1e-9, "{a}");
        assert!((x / (l - 4.0 * l / (3.0 * PI)) - 1.0).abs() < 1e-9, "{x}");
        let hemi =
            Profile { length_m: r, fore_radius_m: 0.0, aft_radius_m: r, shape: Some((NoseShape::Elliptical, r)) };
        assert!((hemi.wetted_area_m2() / (2.0 * PI * r * r) - 1.0).abs() < 1e-9, "{}", hemi.wetted_area_m2());
    }

    /// The cone's curve is Hoerner's formula at and above Mach 1.3, sin ε at Mach 1, and below
    /// Mach 1 the subsonic fit starts from 0.8 sin²ε at Mach 0 (Niskanen 2013, appendix B.2).
    #[test]
    fn analytic_cone_pressure_drag_meets_its_conditions() {
        let f: f64 = 3.0;
        let sin_e = 1.0 / (1.0 + 4.0 * f * f).sqrt();
        let p = NosePressure::new(NoseShape::Conical, f, sin_e);
        for m in [1.4, 2.0, 3.0] {
            let hoerner = 2.1 * sin_e * sin_e + 0.5 * sin_e / (m * m - 1.0f64).sqrt();
            assert!((p.at(m) / hoerner - 1.0).abs() < 1e-3, "M {m}: {} vs {hoerner}", p.at(m));
        }
        assert!((p.at(1.0) - sin_e).abs() < 1e-12);
        assert!((p.at(0.0) - 0.8 * sin_e * sin_e).abs() < 1e-12);
        // Non-decreasing through the subsonic fit.
        let mut last = 0.0;
        for i in 0..=100 {
            let v = p.at(f64::from(i) / 100.0);
            assert!(v >= last - 1e-15, "falls at Mach {}", f64::from(i) / 100.0);
            last = v;
        }
    }
}
