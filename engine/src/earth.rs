//! The Earth: the WGS84 ellipsoid, the launch frame L at a geodetic site, normal gravity and the
//! Earth's rotation; and a flat, constant-gravity, non-rotating option for tests and for parity
//! with examples that declare g = 9.81.
//!
//! L has its origin on the launch site at ellipsoidal height `site.h_m`, axes east, north, up
//! (ellipsoid normal). Points in L are positions relative to that origin. The model page is
//! `docs/earth-and-atmosphere.md`; the choice of model is ADR 0003.
//!
//! Sources: NIMA TR8350.2 (2000), "Department of Defense World Geodetic System 1984", 3rd ed.,
//! amendment 1 (the ellipsoid, its defining and derived constants, normal gravity eqs. 4-1 and
//! 4-3); Zhu (1994), "Conversion of Earth-centered Earth-fixed coordinates to geodetic
//! coordinates", IEEE Trans. Aerospace and Electronic Systems 30(3), pp. 957–961 (Heikkinen's
//! closed-form inverse, used first); Bowring (1976), Survey Review 23(181), the iteration used
//! for reported positions and far from the site. Near the site the derivative takes the
//! near-site normal (`Earth::normal_and_height`, ADR 0003's amendment).

use crate::frames::{Launch, Vec3};
use nalgebra::{Matrix3, Vector3};

/// WGS84 semi-major axis a, metres (NIMA TR8350.2, 2000, Table 3.1, defining parameter).
pub const WGS84_A_M: f64 = 6_378_137.0;
/// WGS84 flattening f (NIMA TR8350.2, 2000, Table 3.1, defining parameter 1/f = 298.257223563).
pub const WGS84_F: f64 = 1.0 / 298.257_223_563;
/// WGS84 angular velocity of the Earth ω, rad/s (NIMA TR8350.2, 2000, Table 3.1).
pub const WGS84_OMEGA_RAD_S: f64 = 7.292_115e-5;
/// WGS84 geocentric gravitational constant GM, m³/s² (NIMA TR8350.2, 2000, Table 3.1).
pub const WGS84_GM_M3_S2: f64 = 3.986_004_418e14;
/// Normal gravity at the equator γe, m/s² (NIMA TR8350.2, 2000, Table 3.4).
pub const WGS84_GAMMA_EQUATOR_M_S2: f64 = 9.780_325_335_9;
/// Normal gravity at the poles γp, m/s² (NIMA TR8350.2, 2000, Table 3.4).
pub const WGS84_GAMMA_POLE_M_S2: f64 = 9.832_184_937_8;

/// Semi-minor axis b = a(1 − f) (NIMA TR8350.2, 2000, Table 3.3).
const B_M: f64 = WGS84_A_M * (1.0 - WGS84_F);
/// First eccentricity squared e² = f(2 − f) (NIMA TR8350.2, 2000, Table 3.3).
const E2: f64 = WGS84_F * (2.0 - WGS84_F);
/// Second eccentricity squared e'² = (a² − b²)/b² (NIMA TR8350.2, 2000, Table 3.3).
const EP2: f64 = (WGS84_A_M * WGS84_A_M - B_M * B_M) / (B_M * B_M);
/// Somigliana's constant k = bγp/(aγe) − 1 (NIMA TR8350.2, 2000, eq. 4-1 and Table 3.4).
const SOMIGLIANA_K: f64 = B_M * WGS84_GAMMA_POLE_M_S2 / (WGS84_A_M * WGS84_GAMMA_EQUATOR_M_S2) - 1.0;
/// m = ω²a²b/GM (NIMA TR8350.2, 2000, eq. 4-3 and Table 3.4).
const M_ROT: f64 = WGS84_OMEGA_RAD_S * WGS84_OMEGA_RAD_S * WGS84_A_M * WGS84_A_M * B_M / WGS84_GM_M3_S2;

/// A geodetic position on WGS84.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Geodetic {
    /// Geodetic latitude, radians.
    pub lat_rad: f64,
    /// Longitude, radians, east positive.
    pub lon_rad: f64,
    /// Height above the ellipsoid, metres.
    pub h_m: f64,
}

/// How gravity and the Earth's shape are modelled.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum EarthModel {
    /// WGS84 ellipsoid, normal gravity (Somigliana with the height correction, centrifugal term
    /// included) and, when `rotating`, the Coriolis force.
    Wgs84 {
        /// Whether the launch frame turns with the Earth (Coriolis force on).
        rotating: bool,
    },
    /// The WGS84 ellipsoid and rotation, with gravity of one magnitude along the local normal:
    /// for parity with examples that declare g = 9.81 on a rotating Earth (RocketPy applies
    /// its Coriolis terms whatever its gravity model).
    Wgs84ConstantGravity {
        /// Gravity's magnitude, m/s².
        g_m_s2: f64,
        /// Whether the launch frame turns with the Earth (Coriolis force on).
        rotating: bool,
    },
    /// Flat Earth: height is L's z plus the site height, up is L's z, gravity is constant.
    Flat {
        /// Gravity's magnitude, m/s².
        g_m_s2: f64,
    },
}

/// Errors in the description of the Earth or of the launch site.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum EarthError {
    /// A latitude outside ±90°, a non-finite number, or a non-positive gravity.
    #[error("{field}: {reason}")]
    Invalid {
        /// The field at fault.
        field: &'static str,
        /// Why.
        reason: &'static str,
    },
}

/// What the flight needs of the Earth at one point, from a single geodetic conversion.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LocalEarth {
    /// Ellipsoidal height h, metres.
    pub h_m: f64,
    /// The ellipsoid's outward unit normal, in L's axes.
    pub up: Vec3<Launch>,
    /// Normal gravity (centrifugal term included), in L's axes, m/s².
    pub gravity: Vec3<Launch>,
}

/// The Earth as the flight sees it from its launch site.
#[derive(Clone, Debug)]
pub struct Earth {
    site: Geodetic,
    geoid_undulation_m: f64,
    model: EarthModel,
    /// The site's Earth-centred, Earth-fixed position, metres.
    origin_ecef_m: Vector3<f64>,
    /// Rows are L's east, north and up axes in ECEF: it turns ECEF vectors into L.
    ecef_to_launch: Matrix3<f64>,
    /// Earth's rotation in L's axes (zero when not rotating or flat).
    rotation_rad_s: Vec3<Launch>,
    /// Metres of latitude and of longitude per radian at the site, for the flat model's map.
    flat_m_per_rad: (f64, f64),
    /// The site's prime-vertical radius N₀ and N₀(1 − e²), m, and 1/(2(N₀ + h₀)), 1/m: the
    /// constants of the near-site normal (`Earth::near_site`).
    near: (f64, f64, f64),
}

/// The near-site normal is used within this horizontal distance of the site, m…
const NEAR_SITE_RADIUS_M: f64 = 100_000.0;
/// …and within this height of the site's, m; beyond either, Bowring's iteration.
const NEAR_SITE_HEIGHT_M: f64 = 50_000.0;

/// The ECEF position of a geodetic point (NIMA TR8350.2, 2000, eq. 4-14; N is the radius of
/// curvature in the prime vertical).
fn geodetic_to_ecef(g: &Geodetic) -> Vector3<f64> {
    let (sl, cl) = g.lat_rad.sin_cos();
    let (so, co) = g.lon_rad.sin_cos();
    let n_m = WGS84_A_M / (1.0 - E2 * sl * sl).sqrt();
    Vector3::new((n_m + g.h_m) * cl * co, (n_m + g.h_m) * cl * so, (n_m * (1.0 - E2) + g.h_m) * sl)
}

/// Geodetic latitude (as its sine and cosine) and ellipsoidal height of an ECEF point by
/// Bowring's method from the point's own parametric latitude (Bowring 1976, "Transformation
/// from spatial to geographical coordinates", Survey Review 23(181), 323–327):
/// tan φ = (z + e'² b sin³u)/(p − e² a cos³u), starting from tan u = a z/(b p), then, for each
/// further iteration, tan u = (b/a) tan φ; then h = p cos φ + z sin φ − a W with
/// W = √(1 − e² sin²φ) (the projection onto the normal, e.g. Torge 2001, Geodesy, §4.1).
///
/// That h is stationary in φ at the true latitude (∂h/∂φ = −p sin φ + z cos φ + a e² sin φ cos φ/W
/// vanishes there), so a latitude error δφ moves h by only about R δφ²/2. Measured on 10⁵
/// random points against a round trip through the ellipsoid (docs/earth-and-atmosphere.md):
/// one iteration puts the latitude within 1.3e-11 rad below 100 km (9e-10 rad below 1000 km)
/// and the height within rounding (4e-9 m) everywhere; two iterations put the latitude within
/// rounding (3e-16 rad) too. No cube root: Heikkinen's closed form (Zhu 1994) made a sweep 11%
/// slower. Returns (sin φ, cos φ, h, p, W), p the distance from the polar axis; on the axis
/// cos φ = 0.
#[inline]
fn ecef_to_lat_h<const ITERATIONS: usize>(r: &Vector3<f64>) -> (f64, f64, f64, f64, f64) {
    let (x, y, z) = (r.x, r.y, r.z);
    let p = (x * x + y * y).sqrt();
    // cos u and sin u from the legs b p and a z, so the polar axis (p = 0) needs no case.
    let (mut leg_c, mut leg_s) = (B_M * p, WGS84_A_M * z);
    let (mut num, mut den) = (0.0, 0.0);
    for _ in 0..ITERATIONS {
        let k = 1.0 / (leg_c * leg_c + leg_s * leg_s).sqrt();
        let (cu, su) = (leg_c * k, leg_s * k);
        num = z + EP2 * B_M * su * su * su;
        den = p - E2 * WGS84_A_M * cu * cu * cu;
        // The next iteration's tan u = (b/a) tan φ: its legs are a·den and b·num.
        (leg_c, leg_s) = (WGS84_A_M * den, B_M * num);
    }
    let k = 1.0 / (num * num + den * den).sqrt();
    let (sl, cl) = (num * k, den * k);
    let w = (1.0 - E2 * sl * sl).sqrt();
    let h = p * cl + z * sl - WGS84_A_M * w;
    (sl, cl, h, p, w)
}

/// Normal gravity's magnitude at geodetic latitude φ (given as sin² φ) and ellipsoidal height h:
/// Somigliana's closed formula on the ellipsoid (NIMA TR8350.2, 2000, eq. 4-1) times the
/// second-order height correction (NIMA TR8350.2, 2000, eq. 4-3).
#[inline]
fn normal_gravity_m_s2(sin2_lat: f64, w: f64, h_m: f64) -> f64 {
    // w = √(1 − e² sin²φ), which the caller has at hand.
    let gamma0 = WGS84_GAMMA_EQUATOR_M_S2 * (1.0 + SOMIGLIANA_K * sin2_lat) / w;
    let a = WGS84_A_M;
    gamma0 * (1.0 - 2.0 / a * (1.0 + WGS84_F + M_ROT - 2.0 * WGS84_F * sin2_lat) * h_m + 3.0 * h_m * h_m / (a * a))
}

/// Normal gravity's magnitude on WGS84 at geodetic latitude `lat_rad` and ellipsoidal height
/// `h_m` (NIMA TR8350.2, 2000, eqs. 4-1 and 4-3), m/s².
pub fn wgs84_normal_gravity_m_s2(lat_rad: f64, h_m: f64) -> f64 {
    let s = lat_rad.sin();
    normal_gravity_m_s2(s * s, (1.0 - E2 * s * s).sqrt(), h_m)
}

fn finite(x: f64, field: &'static str) -> Result<(), EarthError> {
    if x.is_finite() {
        Ok(())
    } else {
        Err(EarthError::Invalid { field, reason: "must be a finite number" })
    }
}

impl Earth {
    /// An Earth of `model` with the launch frame's origin at `site`, and the geoid undulation
    /// `geoid_undulation_m` (the height of sea level above the ellipsoid there).
    pub fn new(site: Geodetic, geoid_undulation_m: f64, model: EarthModel) -> Result<Self, EarthError> {
        finite(site.lat_rad, "site.lat_rad")?;
        finite(site.lon_rad, "site.lon_rad")?;
        finite(site.h_m, "site.h_m")?;
        finite(geoid_undulation_m, "geoid_undulation_m")?;
        if site.lat_rad.abs() > core::f64::consts::FRAC_PI_2 {
            return Err(EarthError::Invalid { field: "site.lat_rad", reason: "must be within ±90°" });
        }
        if let EarthModel::Flat { g_m_s2 } | EarthModel::Wgs84ConstantGravity { g_m_s2, .. } = model {
            finite(g_m_s2, "model.g_m_s2")?;
            // Zero gravity is allowed: analytic tests fly without it.
            if g_m_s2 < 0.0 {
                return Err(EarthError::Invalid { field: "model.g_m_s2", reason: "must not be negative" });
            }
        }
        let (sl, cl) = site.lat_rad.sin_cos();
        let (so, co) = site.lon_rad.sin_cos();
        // L's axes in ECEF (the local east-north-up frame, e.g. NIMA TR8350.2 fig. 2.1 axes).
        let ecef_to_launch = Matrix3::new(
            -so,
            co,
            0.0, //
            -sl * co,
            -sl * so,
            cl, //
            cl * co,
            cl * so,
            sl,
        );
        let rotation_rad_s = match model {
            // The Earth's spin axis is ECEF's z, which in local axes is (0, cos φ₀, sin φ₀).
            EarthModel::Wgs84 { rotating: true } | EarthModel::Wgs84ConstantGravity { rotating: true, .. } => {
                Vec3::new(0.0, WGS84_OMEGA_RAD_S * cl, WGS84_OMEGA_RAD_S * sl)
            }
            _ => Vec3::zeros(),
        };
        // Meridian radius M and prime-vertical radius N at the site (Torge 2001, Geodesy, eqs.
        // 4.15–4.16), used only by the flat model's small-displacement map.
        let w2 = 1.0 - E2 * sl * sl;
        let m_m = WGS84_A_M * (1.0 - E2) / (w2 * w2.sqrt());
        let n_m = WGS84_A_M / w2.sqrt();
        Ok(Self {
            site,
            geoid_undulation_m,
            model,
            origin_ecef_m: geodetic_to_ecef(&site),
            ecef_to_launch,
            rotation_rad_s,
            flat_m_per_rad: (m_m + site.h_m, (n_m + site.h_m) * cl),
            near: (n_m, n_m * (1.0 - E2), 0.5 / (n_m + site.h_m)),
        })
    }
    /// The launch site.
    pub fn site(&self) -> Geodetic {
        self.site
    }
    /// The model of the Earth.
    pub fn model(&self) -> EarthModel {
        self.model
    }
    /// The geoid undulation N at the site, metres (heights above sea level are h − N).
    pub fn geoid_undulation_m(&self) -> f64 {
        self.geoid_undulation_m
    }
    /// The ECEF position of a point of L, metres.
    #[inline]
    pub fn ecef_m(&self, p: &Vec3<Launch>) -> Vector3<f64> {
        self.origin_ecef_m + self.ecef_to_launch.transpose() * p.v
    }
    /// Ellipsoidal height of a point of L.
    pub fn height_m(&self, p: &Vec3<Launch>) -> f64 {
        match self.model {
            EarthModel::Flat { .. } => self.site.h_m + p.z(),
            EarthModel::Wgs84 { .. } | EarthModel::Wgs84ConstantGravity { .. } => self.normal_and_height(p).1,
        }
    }

    /// The ellipsoid's unit normal in ECEF, the ellipsoidal height and W = √(1 − e² sin²φ) at
    /// a point of L: near the site from the near-site normal, elsewhere by one Bowring
    /// iteration (`ecef_to_lat_h`).
    ///
    /// Near the site. The height is the largest signed distance from the point r to a plane
    /// supporting the ellipsoid, h = max over unit m of (r·m − a √(1 − e² m_z²)), whose
    /// maximum is at the normal (the distance to a convex body as the maximum over its support
    /// function; the support function of the ellipsoid is a √(m_x² + m_y² + (1 − e²) m_z²)).
    /// So a unit vector δ rad off the normal gives h short by only about R δ²/2. A point at
    /// height h over latitude φ has r = ((N + h) cos φ cos λ, (N + h) cos φ sin λ,
    /// (N(1 − e²) + h) sin φ) (NIMA TR8350.2, 2000, eq. 4-14), so the normal is along
    /// (X, Y, κ Z) with κ = (N + h)/(N(1 − e²) + h). κ hardly depends on the latitude near the
    /// site (∂κ/∂N = e² h/(N(1 − e²) + h)², 3e-10 over 100 km at h = 5 km), so it is taken
    /// with the site's N₀ and a height h̃ = h₀ + z + (x² + y²)/(2(N₀ + h₀)) good to metres,
    /// which moves κ by 1e-9 a metre. Measured on 2·10⁴ random sites and points against the
    /// exact normal (docs/earth-and-atmosphere.md): within 10 km and 10 km up the normal is
    /// within 3.5e-11 rad, within 100 km and 50 km up within 3.2e-9 rad, and the height is
    /// exact to rounding (4e-9 m) in both. It needs two square roots and two divisions against
    /// Bowring's four and four, and they run in a shorter chain: the derivative's height, on
    /// the critical path of every evaluation, costs about half.
    #[inline]
    fn normal_and_height(&self, p: &Vec3<Launch>) -> (Vector3<f64>, f64, f64) {
        let r = self.ecef_m(p);
        let (n0, n0_polar, inv_2r) = self.near;
        let d2 = p.x() * p.x() + p.y() * p.y();
        let h_guess = self.site.h_m + p.z() + d2 * inv_2r;
        if d2 < NEAR_SITE_RADIUS_M * NEAR_SITE_RADIUS_M && (h_guess - self.site.h_m).abs() < NEAR_SITE_HEIGHT_M {
            let kappa = (n0 + h_guess) / (n0_polar + h_guess);
            let m = Vector3::new(r.x, r.y, r.z * kappa);
            // With s = |m|², r·n − a W = (r·m − a √(s − e² m_z²))/√s: the two roots are
            // independent and one division ends the chain.
            let s2 = m.norm_squared();
            let (len, w_len) = (s2.sqrt(), (s2 - E2 * m.z * m.z).sqrt());
            let inv = 1.0 / len;
            ((m * inv), (r.dot(&m) - WGS84_A_M * w_len) * inv, w_len * inv)
        } else {
            let (sl, cl, h_m, p_m, w) = ecef_to_lat_h::<1>(&r);
            // cos λ and sin λ from the equatorial legs; on the polar axis any longitude gives
            // the same normal, so take λ = 0.
            let (co, so) = if p_m > 0.0 {
                let k = 1.0 / p_m;
                (r.x * k, r.y * k)
            } else {
                (1.0, 0.0)
            };
            (Vector3::new(cl * co, cl * so, sl), h_m, w)
        }
    }
    /// Height above sea level, h − N, for the atmosphere and the wind.
    pub fn height_asl_m(&self, p: &Vec3<Launch>) -> f64 {
        self.height_m(p) - self.geoid_undulation_m()
    }
    /// The ellipsoid's outward unit normal at a point of L, in L's axes.
    pub fn up(&self, p: &Vec3<Launch>) -> Vec3<Launch> {
        self.local(p).up
    }
    /// Gravity (gravitation plus the centrifugal acceleration of the rotating Earth) at a point
    /// of L, in L's axes, m/s².
    pub fn gravity(&self, p: &Vec3<Launch>) -> Vec3<Launch> {
        self.local(p).gravity
    }
    /// Height, up and gravity at a point of L from one geodetic conversion: the flight's
    /// derivative should call this rather than the three methods apart.
    #[inline]
    pub fn local(&self, p: &Vec3<Launch>) -> LocalEarth {
        match self.model {
            EarthModel::Flat { g_m_s2 } => LocalEarth {
                h_m: self.site.h_m + p.z(),
                up: Vec3::new(0.0, 0.0, 1.0),
                gravity: Vec3::new(0.0, 0.0, -g_m_s2),
            },
            EarthModel::Wgs84 { .. } | EarthModel::Wgs84ConstantGravity { .. } => {
                let (n, h_m, w) = self.normal_and_height(p);
                let up = Vec3::from_raw(self.ecef_to_launch * n);
                // Normal gravity is taken along the normal; its small horizontal part above the
                // ellipsoid (about 8e-9 h sin 2φ m/s², Groves 2013 eq. 2.140) is neglected.
                let g = match self.model {
                    EarthModel::Wgs84ConstantGravity { g_m_s2, .. } => g_m_s2,
                    _ => normal_gravity_m_s2(n.z * n.z, w, h_m),
                };
                LocalEarth { h_m, up, gravity: up * -g }
            }
        }
    }
    /// The Earth's rotation vector in L's axes, rad/s (zero when not rotating or flat).
    pub fn rotation(&self) -> Vec3<Launch> {
        self.rotation_rad_s
    }
    /// The geodetic position of a point of L. With the flat model this is a small-displacement
    /// map: latitude and longitude move by y/(M + h₀) and x/((N + h₀) cos φ₀), and h = h₀ + z.
    pub fn geodetic(&self, p: &Vec3<Launch>) -> Geodetic {
        match self.model {
            EarthModel::Flat { .. } => {
                let (m_lat, m_lon) = self.flat_m_per_rad;
                // At a pole east has no meaning; the longitude stays the site's.
                let dlon = if m_lon.abs() > 1e-6 { p.x() / m_lon } else { 0.0 };
                Geodetic {
                    lat_rad: (self.site.lat_rad + p.y() / m_lat)
                        .clamp(-core::f64::consts::FRAC_PI_2, core::f64::consts::FRAC_PI_2),
                    lon_rad: self.site.lon_rad + dlon,
                    h_m: self.site.h_m + p.z(),
                }
            }
            EarthModel::Wgs84 { .. } | EarthModel::Wgs84ConstantGravity { .. } => {
                let r = self.ecef_m(p);
                // Two iterations: the reported latitude exact to rounding at any height.
                let (sl, cl, h_m, _, _) = ecef_to_lat_h::<2>(&r);
                Geodetic { lat_rad: sl.atan2(cl), lon_rad: r.y.atan2(r.x), h_m }
            }
        }
    }
    /// The point of L at a geodetic position (the inverse of [`Earth::geodetic`] for WGS84;
    /// for the flat model, the inverse of its small-displacement map).
    pub fn to_launch(&self, g: &Geodetic) -> Vec3<Launch> {
        match self.model {
            EarthModel::Flat { .. } => {
                let (m_lat, m_lon) = self.flat_m_per_rad;
                Vec3::new(
                    (g.lon_rad - self.site.lon_rad) * m_lon,
                    (g.lat_rad - self.site.lat_rad) * m_lat,
                    g.h_m - self.site.h_m,
                )
            }
            EarthModel::Wgs84 { .. } | EarthModel::Wgs84ConstantGravity { .. } => {
                Vec3::from_raw(self.ecef_to_launch * (geodetic_to_ecef(g) - self.origin_ecef_m))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn site(lat_deg: f64, lon_deg: f64, h_m: f64) -> Geodetic {
        Geodetic { lat_rad: lat_deg.to_radians(), lon_rad: lon_deg.to_radians(), h_m }
    }

    fn wgs(s: Geodetic) -> Earth {
        Earth::new(s, 0.0, EarthModel::Wgs84 { rotating: true }).unwrap()
    }

    /// Sites at many latitudes, points from the pad to 100 km up and 50 km aside.
    fn cases() -> Vec<(Geodetic, Geodetic)> {
        let mut v = Vec::new();
        for &lat in &[-89.9, -60.0, -23.363611, 0.0, 0.001, 32.990254, 45.0, 70.0, 89.99] {
            let s = site(lat, -106.97, 1400.0);
            for &(dlat, dlon, h) in &[
                (0.0, 0.0, 1400.0),
                (0.01, -0.02, 0.0),
                (-0.3, 0.4, 30_000.0),
                (0.05, 0.05, 100_000.0),
                (0.0, 0.0, -400.0),
            ] {
                let lat_p = (lat + dlat).clamp(-89.999, 89.999);
                v.push((s, site(lat_p, -106.97 + dlon, h)));
            }
        }
        v
    }

    /// Geodetic → L → geodetic returns the point. The tolerance: ECEF coordinates near the
    /// surface are about 6.4e6 m, whose unit in the last place is 9.3e-10 m, and the round trip
    /// rounds each coordinate a few times, so 4e-9 m (four ulps) in height and along the
    /// surface is the floor of double precision.
    #[test]
    fn analytic_geodetic_round_trip_through_launch_frame() {
        let mut worst_h: f64 = 0.0;
        let mut worst_ang: f64 = 0.0;
        for (s, g) in cases() {
            let e = wgs(s);
            let back = e.geodetic(&e.to_launch(&g));
            worst_h = worst_h.max((back.h_m - g.h_m).abs());
            worst_ang = worst_ang.max((back.lat_rad - g.lat_rad).abs());
            // Longitude error in metres along the parallel.
            let dlon = (back.lon_rad - g.lon_rad).abs() * g.lat_rad.cos();
            worst_ang = worst_ang.max(dlon);
        }
        assert!(worst_h < 4e-9, "worst height error {worst_h:e} m");
        assert!(worst_ang * WGS84_A_M < 4e-9, "worst horizontal error {:e} m", worst_ang * WGS84_A_M);
    }

    /// The derivative's normal and height (near the site the near-site normal, elsewhere one
    /// Bowring iteration) against the reported position's two iterations, exact to rounding.
    /// The heights agree to rounding (4e-9 m, as above): the height is stationary in the
    /// normal. The normals: the near-site one within 3.2e-9 rad within 100 km and 50 km up
    /// (the worst of 2·10⁴ random points, `normal_and_height`), so 4e-9 rad; one Bowring
    /// iteration within 1.3e-11 rad below 100 km. A slip in κ (say N for N(1 − e²)) would show
    /// as 1e-3 rad.
    #[test]
    fn analytic_derivative_normal_and_height_against_the_exact() {
        let mut worst_turn: f64 = 0.0;
        for (s, g) in cases() {
            let e = wgs(s);
            let p = e.to_launch(&g);
            let exact = e.geodetic(&p);
            assert!((e.height_m(&p) - exact.h_m).abs() < 4e-9, "height {} vs {}", e.height_m(&p), exact.h_m);
            let (sl, cl) = exact.lat_rad.sin_cos();
            let (so, co) = exact.lon_rad.sin_cos();
            let n = Vec3::<Launch>::from_raw(e.ecef_to_launch * Vector3::new(cl * co, cl * so, sl));
            let up = e.up(&p);
            worst_turn = worst_turn.max(up.cross(&n).norm());
            // Points on the site's normal, up to 30 km: the near-site normal is exact there
            // (κ's height is the true one), so to rounding of the rows (a few 1e-16).
            for d in [0.0, 3000.0, 30_000.0] {
                let q = Vec3::<Launch>::new(0.0, 0.0, d);
                let uq = e.up(&q);
                assert!(uq.x().hypot(uq.y()) < 4e-15, "on the normal at {d} m: {uq:?}");
            }
        }
        assert!(worst_turn < 4e-9, "the normal turned by {worst_turn:e} rad");
    }

    /// The site itself is L's origin: height h₀, geodetic position the site's.
    #[test]
    fn analytic_origin_is_the_site() {
        for (s, _) in cases() {
            let e = wgs(s);
            let o = Vec3::zeros();
            assert!((e.height_m(&o) - s.h_m).abs() < 4e-9); // four ulps of ECEF, as above
                                                            // At the site the near-site normal's κ is the exact one, so only the rows' rounding
                                                            // is left (a few 1e-16; 2.2e-16 measured): 1e-15.
            let up = e.up(&o);
            assert!(
                (up.z() - 1.0).abs() < 1e-15 && up.x().abs() < 1e-15 && up.y().abs() < 1e-15,
                "{:?} at {:?}",
                up,
                s
            );
        }
    }

    /// Moving d metres along the site's normal raises the ellipsoidal height by exactly d (the
    /// normal at a point crosses the ellipsoid's parallel surfaces at right angles), and the
    /// normal at the new point is the same. Tolerance: the ECEF coordinates are rounded to
    /// 9.3e-10 m (their ulp near 6.4e6 m) where the point is built and again inside the
    /// closed-form inverse, and these add up to a few ulps (2.1e-9 m measured over these cases),
    /// so 4e-9 m; no formula working in absolute ECEF coordinates in double precision can
    /// promise 1e-9 m.
    #[test]
    fn analytic_height_along_the_normal() {
        let mut worst: f64 = 0.0;
        for (s, _) in cases() {
            let e = wgs(s);
            for &d in &[0.0, 1.0, 100.0, 3000.0, 30_000.0, 100_000.0, -500.0] {
                let p = Vec3::new(0.0, 0.0, d);
                worst = worst.max((e.height_m(&p) - (s.h_m + d)).abs());
                let up = e.up(&p);
                assert!((up.z() - 1.0).abs() < 1e-14, "normal turned by {}", up.x().hypot(up.y()));
            }
        }
        assert!(worst < 4e-9, "worst {worst:e} m");
    }

    /// Somigliana's formula reproduces WGS84's defining normal gravity at the equator and the
    /// poles (NIMA TR8350.2 Table 3.4), to 1e-9 m/s²: these are identities of the formula, up to
    /// a few ulps of 9.8 (1.8e-15).
    #[test]
    fn analytic_normal_gravity_at_equator_and_poles() {
        assert!((wgs84_normal_gravity_m_s2(0.0, 0.0) - 9.780_325_335_9).abs() < 1e-9);
        assert!((wgs84_normal_gravity_m_s2(core::f64::consts::FRAC_PI_2, 0.0) - 9.832_184_937_8).abs() < 1e-9);
        assert!((wgs84_normal_gravity_m_s2(-core::f64::consts::FRAC_PI_2, 0.0) - 9.832_184_937_8).abs() < 1e-9);
        // Through the Earth type at sites on the equator and at the pole.
        let e = wgs(site(0.0, 10.0, 0.0));
        let g = e.gravity(&Vec3::zeros());
        assert!((g.z() + 9.780_325_335_9).abs() < 1e-9 && g.x().abs() < 1e-12 && g.y().abs() < 1e-12);
        let e = wgs(site(90.0, 0.0, 0.0));
        assert!((e.gravity(&Vec3::zeros()).z() + 9.832_184_937_8).abs() < 1e-9);
    }

    /// The height correction's first-order term is the free-air gradient −3.086e-6 s⁻² at 45°
    /// (Hofmann-Wellenhof & Moritz 2006, Physical Geodesy, eq. 2-124: ∂γ/∂h ≈ −0.3086 mGal/m).
    /// Tolerance 0.5% covers the gradient's variation from its 45° value quoted to 4 digits.
    #[test]
    fn analytic_free_air_gradient() {
        let lat = 45f64.to_radians();
        let grad = (wgs84_normal_gravity_m_s2(lat, 1.0) - wgs84_normal_gravity_m_s2(lat, -1.0)) / 2.0;
        assert!((grad / -3.086e-6 - 1.0).abs() < 5e-3, "gradient {grad:e}");
    }

    /// The rotation vector has the Earth's rate as its length, no east component, and leans
    /// north by the latitude.
    #[test]
    fn analytic_rotation_vector() {
        let e = wgs(site(32.990254, -106.974998, 1400.0));
        let w = e.rotation();
        assert!((w.norm() - WGS84_OMEGA_RAD_S).abs() < 1e-19); // a few ulps of 7.3e-5 (1.4e-20 each)
        assert_eq!(w.x(), 0.0);
        assert!((w.z().atan2(w.y()) - 32.990254f64.to_radians()).abs() < 1e-15);
        let still =
            Earth::new(site(32.990254, -106.974998, 1400.0), 0.0, EarthModel::Wgs84 { rotating: false }).unwrap();
        assert_eq!(still.rotation(), Vec3::zeros());
        // Non-rotating WGS84 keeps the same normal gravity.
        assert_eq!(still.gravity(&Vec3::new(10.0, 20.0, 300.0)), e.gravity(&Vec3::new(10.0, 20.0, 300.0)));
    }

    /// Gravity points along −up, and up is a unit vector, everywhere.
    #[test]
    fn analytic_gravity_along_minus_up() {
        for (s, g) in cases() {
            let e = wgs(s);
            let p = e.to_launch(&g);
            let l = e.local(&p);
            assert!((l.up.norm() - 1.0).abs() < 1e-15);
            // Normal gravity changes with latitude by at most γ_e (k + e²/2)·sin 2φ ≈ 0.052
            // m/s² a radian (Somigliana, NIMA TR8350.2 eq. 4-1), so the near-site normal's
            // latitude, within 4e-9 rad (`normal_and_height`), moves it by 2e-10 m/s²: 3e-10.
            let expect = wgs84_normal_gravity_m_s2(g.lat_rad, g.h_m);
            assert!((l.gravity.norm() - expect).abs() < 3e-10, "{} vs {}", l.gravity.norm(), expect);
            assert!((l.gravity + l.up * expect).norm() < 3e-10);
            assert_eq!(l.h_m, e.height_m(&p));
        }
    }

    /// On the equator, which is a circle of radius a, a point 10 km east of the site along L's
    /// x axis sees the normal turned east by atan(10 km / a) exactly. Tolerance: a few ulps of
    /// the ECEF coordinates (9.3e-10 m) over a, about 1e-15 rad.
    #[test]
    fn analytic_normal_turns_with_distance() {
        let e = wgs(site(0.0, 0.0, 0.0));
        let up = e.up(&Vec3::new(10_000.0, 0.0, 0.0));
        let expect = (10_000.0f64 / WGS84_A_M).atan();
        assert!((up.x().atan2(up.z()) - expect).abs() < 1e-15, "{} vs {}", up.x().atan2(up.z()), expect);
        assert!(up.y().abs() < 1e-15);
    }

    /// The flat model: height is h₀ + z, up is z, gravity constant, no rotation; and its map
    /// to latitude and longitude agrees with WGS84's to first order in the displacement. The
    /// tolerance is the largest neglected second-order term: 700 m south at 45° widens the
    /// parallel's degree, shifting the longitude of a point 700 m east by
    /// x·y·tan φ/(N² cos φ) ≈ 1.7e-8 rad; 3e-8 rad bounds it.
    #[test]
    fn analytic_flat_model() {
        let s = site(45.0, 10.0, 200.0);
        let e = Earth::new(s, 30.0, EarthModel::Flat { g_m_s2: 9.81 }).unwrap();
        let p = Vec3::new(700.0, -700.0, 1234.5);
        assert_eq!(e.height_m(&p), 1434.5);
        assert_eq!(e.height_asl_m(&p), 1404.5);
        assert_eq!(e.up(&p), Vec3::new(0.0, 0.0, 1.0));
        assert_eq!(e.gravity(&p), Vec3::new(0.0, 0.0, -9.81));
        assert_eq!(e.rotation(), Vec3::zeros());
        let g = e.geodetic(&p);
        let w = wgs(s).geodetic(&Vec3::new(700.0, -700.0, 0.0));
        let (dlat, dlon) = ((g.lat_rad - w.lat_rad).abs(), (g.lon_rad - w.lon_rad).abs());
        assert!(dlat < 3e-8 && dlon < 3e-8, "{dlat:e} {dlon:e}");
        let q = e.to_launch(&g);
        assert!((q - p).norm() < 1e-9);
    }

    /// Bad sites are refused with the field named.
    #[test]
    fn regress_invalid_sites_name_the_field() {
        let bad = |s: Geodetic, n: f64, m: EarthModel| match Earth::new(s, n, m) {
            Err(EarthError::Invalid { field, .. }) => field,
            Ok(_) => "accepted",
        };
        let w = EarthModel::Wgs84 { rotating: true };
        assert_eq!(bad(site(91.0, 0.0, 0.0), 0.0, w), "site.lat_rad");
        assert_eq!(bad(site(f64::NAN, 0.0, 0.0), 0.0, w), "site.lat_rad");
        assert_eq!(bad(site(0.0, f64::INFINITY, 0.0), 0.0, w), "site.lon_rad");
        assert_eq!(bad(site(0.0, 0.0, f64::NAN), 0.0, w), "site.h_m");
        assert_eq!(bad(site(0.0, 0.0, 0.0), f64::NAN, w), "geoid_undulation_m");
        assert_eq!(bad(site(0.0, 0.0, 0.0), 0.0, EarthModel::Flat { g_m_s2: -1.0 }), "model.g_m_s2");
        assert_eq!(bad(site(0.0, 0.0, 0.0), 0.0, EarthModel::Flat { g_m_s2: f64::NAN }), "model.g_m_s2");
        assert_eq!(bad(site(90.0, 0.0, 0.0), 0.0, w), "accepted");
        let msg = Earth::new(site(-95.0, 0.0, 0.0), 0.0, w).unwrap_err().to_string();
        assert_eq!(msg, "site.lat_rad: must be within ±90°");
    }
}
