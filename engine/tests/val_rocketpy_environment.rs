//! The Earth and the air at the pad against RocketPy 1.13.0's own values for its example sites
//! (`rocketpy/cases/*_inputs.json`, `environments.<variant>`: gravity at the pad and 3000 m
//! above it, the ISA at the pad, the Earth's rotation vector).
//!
//! RocketPy and hpr use the same physics here: WGS84 normal gravity with the second-order
//! height correction (NIMA TR8350.2 eqs. 4-1 and 4-3; RocketPy's `somigliana_gravity`), and the
//! standard atmosphere's layers with the barometric formula in geopotential height. The numbers
//! differ because RocketPy samples each profile and interpolates it: gravity and pressure at 100
//! points from 0 to 80 km joined by a natural cubic spline, temperature linearly between the
//! layer bases in geometric height, and the speed of sound and viscosity linearly between their
//! values at those bases. The last test rebuilds RocketPy's sampled functions from those facts
//! and reproduces its numbers to rounding, which is the evidence for the tolerances of the
//! others. `docs/earth-and-atmosphere.md` explains each difference.
//!
//! Elevations are RocketPy's heights above sea level; with no geoid model the comparison takes
//! them as ellipsoidal heights with N = 0, as RocketPy's gravity formula does.

use hpr_engine::atmosphere::{Air, Atmosphere};
use hpr_engine::earth::{Earth, EarthModel, Geodetic};
use hpr_engine::frames::{Launch, Vec3};
use serde_json::Value;
use std::path::PathBuf;

fn reference_dir() -> PathBuf {
    let dir = std::env::var("HPR_REFERENCE_DIR")
        .unwrap_or_else(|_| concat!(env!("CARGO_MANIFEST_DIR"), "/../../shared/reference").to_string());
    PathBuf::from(dir)
}

/// Every (case, variant, environment) of the RocketPy reference inputs.
fn environments() -> Vec<(String, Value)> {
    let dir = reference_dir().join("rocketpy/cases");
    let entries = std::fs::read_dir(&dir).unwrap_or_else(|e| {
        panic!("reference data missing: cannot read {} ({e}); set HPR_REFERENCE_DIR", dir.display())
    });
    let mut paths: Vec<PathBuf> = entries
        .map(|e| e.expect("directory entry").path())
        .filter(|p| p.file_name().and_then(|n| n.to_str()).is_some_and(|n| n.ends_with("_inputs.json")))
        .collect();
    paths.sort();
    assert!(!paths.is_empty(), "no *_inputs.json in {}", dir.display());
    let mut out = Vec::new();
    for p in paths {
        let text = std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("cannot read {}: {e}", p.display()));
        let json: Value = serde_json::from_str(&text).unwrap_or_else(|e| panic!("{} is not JSON: {e}", p.display()));
        let case = p.file_name().unwrap().to_string_lossy().replace("_inputs.json", "");
        let envs = json["environments"].as_object().unwrap_or_else(|| panic!("{case}: no environments"));
        for (variant, env) in envs {
            out.push((format!("{case}/{variant}"), env.clone()));
        }
    }
    out
}

fn num(v: &Value, key: &str) -> f64 {
    v[key].as_f64().unwrap_or_else(|| panic!("missing number {key}"))
}

fn site_of(env: &Value) -> Geodetic {
    Geodetic {
        lat_rad: num(env, "latitude_deg").to_radians(),
        lon_rad: num(env, "longitude_deg").to_radians(),
        h_m: num(env, "elevation_m"),
    }
}

fn is_somigliana(env: &Value) -> bool {
    env["gravity_model"].as_str().expect("gravity_model").starts_with("Somigliana")
}

const UP_3000_M: Vec3<Launch> = Vec3::new(0.0, 0.0, 3000.0);

/// Normal gravity at the pad and 3000 m above it agrees with RocketPy's Somigliana gravity to
/// 6.5e-8 m/s². The formula is the same; RocketPy samples it every 80 km/99 = 808.1 m from 0 m
/// and joins the samples by a natural cubic spline, whose zero second derivative at 0 m is
/// wrong by the formula's 6γ/a² = 1.44e-12 s⁻²m⁻¹. In the first interval that error bends the
/// spline by at most 0.0642·Δ²·6γ/a² = 6.0e-8 m/s² (the maximum of t(1 − t)(2 − t)/6, t in
/// [0, 1]), and less beyond it; RocketPy's constants (k, e², m to 13 digits) add under 1e-10.
/// The examples that declare a constant 9.81 m/s² are flown with the flat model and match
/// exactly.
#[test]
fn val_rocketpy_pad_gravity() {
    let mut worst: f64 = 0.0;
    let mut n = 0;
    for (name, env) in environments() {
        let site = site_of(&env);
        let (g0_ref, g3_ref) = (num(&env, "gravity_at_ground_m_s2"), num(&env, "gravity_at_ground_plus_3000m_m_s2"));
        if is_somigliana(&env) {
            let e = Earth::new(site, 0.0, EarthModel::Wgs84 { rotating: true }).unwrap();
            let d0 = e.gravity(&Vec3::zeros()).norm() - g0_ref;
            let d3 = e.gravity(&UP_3000_M).norm() - g3_ref;
            eprintln!("{name}: gravity hpr − RocketPy at pad {d0:+.3e}, at +3000 m {d3:+.3e} m/s²");
            assert!(d0.abs() < 6.5e-8 && d3.abs() < 6.5e-8, "{name}: {d0:e} {d3:e}");
            worst = worst.max(d0.abs()).max(d3.abs());
            n += 1;
        } else {
            // A declared constant: the flat model reproduces it, and WGS84 normal gravity would
            // differ by the local departure from 9.81 (reported, not asserted).
            assert_eq!(g0_ref, g3_ref, "{name}: a constant gravity should not vary");
            let flat = Earth::new(site, 0.0, EarthModel::Flat { g_m_s2: g0_ref }).unwrap();
            assert_eq!(flat.gravity(&Vec3::zeros()).z(), -g0_ref);
            assert_eq!(flat.gravity(&UP_3000_M).z(), -g3_ref);
            let wgs = Earth::new(site, 0.0, EarthModel::Wgs84 { rotating: true }).unwrap();
            let d = wgs.gravity(&Vec3::zeros()).norm() - g0_ref;
            eprintln!("{name}: declared constant {g0_ref} m/s²; WGS84 normal gravity there differs by {d:+.5} m/s²");
        }
    }
    assert!(n >= 6, "expected Somigliana cases, found {n}");
    eprintln!("worst gravity difference {worst:.3e} m/s²");
}

/// The Earth's rotation in L agrees with RocketPy's to 1e-8 relative: the direction is the same
/// (0, cos φ, sin φ), and RocketPy's rate is 2π/86164.1 s = 7.29211505e-5 rad/s, 7.4e-9 above
/// WGS84's defining 7.292115e-5 rad/s.
#[test]
fn val_rocketpy_earth_rotation() {
    for (name, env) in environments() {
        let e = Earth::new(site_of(&env), 0.0, EarthModel::Wgs84 { rotating: true }).unwrap();
        let w = e.rotation();
        let r = &env["earth_rotation_vector_flight_frame_rad_s"];
        let w_ref = Vec3::<Launch>::new(r[0].as_f64().unwrap(), r[1].as_f64().unwrap(), r[2].as_f64().unwrap());
        let rel = (w - w_ref).norm() / w_ref.norm();
        assert!(rel < 1e-8, "{name}: {rel:e}");
        eprintln!("{name}: rotation vector relative difference {rel:.2e}");
    }
}

fn rel(a: f64, b: f64) -> f64 {
    a / b - 1.0
}

/// The US Standard Atmosphere 1976 at the pad against RocketPy's ISA. Tolerances, each the
/// bound of RocketPy's sampling in the troposphere, where every example site is:
/// - pressure 6.5e-4: RocketPy's natural cubic spline through samples every 808.1 m has zero
///   curvature at 0 m where p'' = p (g₀/RT)² ≈ 1.43e-3 Pa/m², which bends the first interval
///   by at most 0.0642·Δ²·p'' ≈ 60 Pa, 6.0e-4 of the pressure there, less further up; its
///   geopotential radius (6378.1 km against 6356.766 km) moves the pad by under 1e-7;
/// - temperature 1.2e-4: RocketPy is linear in geometric height between the layer bases, the
///   standard in geopotential height; over the troposphere they part by at most
///   L·(z_b/2)²/r ≈ 0.0065·5510²/6.37e6 ≈ 0.031 K, 1.2e-4 of 252 K;
/// - density 8e-4: the sum of the two;
/// - speed of sound 3.5e-3 and viscosity 3e-3: RocketPy interpolates them linearly between
///   their values at the layer bases; for a power Tⁿ of a temperature falling 71.5 K across the
///   troposphere the chord sags by at most n(1 − n)/8 · (ΔT/T)² (n = 1/2 for the speed of
///   sound, 3.4e-3; n ≈ 0.76 for Sutherland's law, 2.5e-3), plus n times the temperature's.
#[test]
fn val_rocketpy_pad_isa() {
    let mut worst = [0.0f64; 5];
    for (name, env) in environments() {
        let h = num(&env, "elevation_m");
        assert!(h < 11_000.0, "{name}: the tolerances are argued for the troposphere");
        let r = &env["isa_at_ground"];
        let a: Air = Atmosphere::Isa1976.air(h).unwrap();
        let d = [
            rel(a.pressure_pa, num(r, "pressure_Pa")),
            rel(a.temperature_k, num(r, "temperature_K")),
            rel(a.density_kg_m3, num(r, "density_kg_m3")),
            rel(a.speed_of_sound_m_s, num(r, "speed_of_sound_m_s")),
            rel(a.dynamic_viscosity_pa_s, num(r, "dynamic_viscosity_Pa_s")),
        ];
        eprintln!(
            "{name} ({h} m): hpr/RocketPy − 1: p {:+.2e}, T {:+.2e}, rho {:+.2e}, a {:+.2e}, mu {:+.2e}",
            d[0], d[1], d[2], d[3], d[4]
        );
        let tol = [6.5e-4, 1.2e-4, 8e-4, 3.5e-3, 3e-3];
        for i in 0..5 {
            assert!(d[i].abs() < tol[i], "{name}: quantity {i} differs by {:e}", d[i]);
            worst[i] = worst[i].max(d[i].abs());
        }
    }
    eprintln!(
        "worst |hpr/RocketPy − 1|: p {:.2e}, T {:.2e}, rho {:.2e}, a {:.2e}, mu {:.2e}",
        worst[0], worst[1], worst[2], worst[3], worst[4]
    );
}

// --- RocketPy 1.13.0's sampled profiles, rebuilt from the facts of its environment code ---
// (its constants and how it samples; written here anew, only to explain the differences).

/// A natural cubic spline through (xs, ys): the second derivatives from the tridiagonal system
/// with zero end curvature (de Boor 1978, A Practical Guide to Splines, ch. IV).
struct NaturalSpline {
    xs: Vec<f64>,
    ys: Vec<f64>,
    m: Vec<f64>,
}

impl NaturalSpline {
    fn new(xs: Vec<f64>, ys: Vec<f64>) -> Self {
        let n = xs.len();
        let (mut diag, mut rhs, mut upper) = (vec![1.0; n], vec![0.0; n], vec![0.0; n]);
        let mut lower = vec![0.0; n];
        for i in 1..n - 1 {
            let (h0, h1) = (xs[i] - xs[i - 1], xs[i + 1] - xs[i]);
            lower[i] = h0;
            diag[i] = 2.0 * (h0 + h1);
            upper[i] = h1;
            rhs[i] = 6.0 * ((ys[i + 1] - ys[i]) / h1 - (ys[i] - ys[i - 1]) / h0);
        }
        for i in 1..n {
            let w = lower[i] / diag[i - 1];
            diag[i] -= w * upper[i - 1];
            rhs[i] -= w * rhs[i - 1];
        }
        let mut m = vec![0.0; n];
        m[n - 1] = rhs[n - 1] / diag[n - 1];
        for i in (0..n - 1).rev() {
            m[i] = (rhs[i] - upper[i] * m[i + 1]) / diag[i];
        }
        Self { xs, ys, m }
    }
    fn at(&self, x: f64) -> f64 {
        let i = self.xs.partition_point(|&v| v <= x).clamp(1, self.xs.len() - 1) - 1;
        let h = self.xs[i + 1] - self.xs[i];
        let (p, q) = ((self.xs[i + 1] - x) / h, (x - self.xs[i]) / h);
        p * self.ys[i]
            + q * self.ys[i + 1]
            + ((p * p * p - p) * self.m[i] + (q * q * q - q) * self.m[i + 1]) * h * h / 6.0
    }
}

/// RocketPy's sample grid: 100 points from 0 to 80 km (its default maximum expected height and
/// its ISA pressure grid).
fn rocketpy_grid() -> Vec<f64> {
    (0..100).map(|i| 80_000.0 * i as f64 / 99.0).collect()
}

/// RocketPy's Somigliana gravity, with the constants as its code gives them.
fn rocketpy_somigliana(lat_deg: f64, h: f64) -> f64 {
    let (a, f, m, g_e, k, e2) = (
        6_378_137.0,
        1.0 / 298.257_223_563,
        3.449_786_506_841e-3,
        9.780_325_335_9,
        1.931_852_652_458e-3,
        6.694_379_990_141e-3,
    );
    let s2 = lat_deg.to_radians().sin().powi(2);
    (1.0 - h * 2.0 / a * (1.0 + f + m - 2.0 * f * s2) + 3.0 * h * h / (a * a)) * g_e * (1.0 + k * s2)
        / (1.0 - e2 * s2).sqrt()
}

/// RocketPy's standard-atmosphere layers: base geopotential heights, temperatures, lapse rates
/// and base pressures rounded to 6 digits, from −2 km to 80 km, with its Earth radius of
/// 6378.1 km for the geopotential height, R = 287.05287 J/(kg K) and g = 9.80665 m/s².
const RP_H: [f64; 9] = [-2e3, 0.0, 11e3, 20e3, 32e3, 47e3, 51e3, 71e3, 80e3];
const RP_T: [f64; 9] = [301.15, 288.15, 216.65, 216.65, 228.65, 270.65, 270.65, 214.65, 196.65];
const RP_L: [f64; 9] = [-6.5e-3, -6.5e-3, 0.0, 1e-3, 2.8e-3, 0.0, -2.8e-3, -2e-3, 0.0];
const RP_P: [f64; 9] =
    [1.27774e5, 1.01325e5, 2.26320e4, 5.47487e3, 8.680164e2, 1.10906e2, 6.69384e1, 3.95639e0, 8.86272e-2];
const RP_RADIUS_M: f64 = 6.3781e6;
const RP_R: f64 = 287.052_87;
const RP_G: f64 = 9.806_65;

fn rocketpy_isa_pressure(z: f64) -> f64 {
    let h = RP_RADIUS_M * z / (RP_RADIUS_M + z);
    let b = RP_H.partition_point(|&v| v <= h).clamp(1, RP_H.len()) - 1;
    let dh = h - RP_H[b];
    if RP_L[b] != 0.0 {
        RP_P[b] * (1.0 + RP_L[b] / RP_T[b] * dh).powf(-RP_G / (RP_L[b] * RP_R))
    } else {
        RP_P[b] * (-dh * RP_G / (RP_R * RP_T[b])).exp()
    }
}

/// Linear interpolation of `ys` at the layer bases converted to geometric height.
fn rocketpy_linear_in_layers(z: f64, ys: &[f64; 9]) -> f64 {
    let zs: Vec<f64> = RP_H.iter().map(|&h| h * RP_RADIUS_M / (RP_RADIUS_M - h)).collect();
    let i = zs.partition_point(|&v| v <= z).clamp(1, zs.len() - 1) - 1;
    ys[i] + (z - zs[i]) / (zs[i + 1] - zs[i]) * (ys[i + 1] - ys[i])
}

/// Rebuilding RocketPy's sampled gravity, pressure, temperature, speed of sound and viscosity
/// from the facts above reproduces every one of its pad values to 1e-12 relative (a few
/// thousand ulps of headroom over the spline's rounding), so the differences measured by the
/// tests above are RocketPy's sampling and rounded constants, not a different model.
#[test]
fn val_rocketpy_differences_are_its_sampling() {
    let grid = rocketpy_grid();
    let pressure = NaturalSpline::new(grid.clone(), grid.iter().map(|&z| rocketpy_isa_pressure(z)).collect());
    let sound: [f64; 9] = RP_T.map(|t| (1.4 * RP_R * t).sqrt());
    let viscosity: [f64; 9] = RP_T.map(|t| 1.458e-6 * t.powf(1.5) / (t + 110.4));
    let mut worst: f64 = 0.0;
    for (name, env) in environments() {
        let h = num(&env, "elevation_m");
        if is_somigliana(&env) {
            let lat = num(&env, "latitude_deg");
            let g = NaturalSpline::new(grid.clone(), grid.iter().map(|&z| rocketpy_somigliana(lat, z)).collect());
            for (z, key) in [(h, "gravity_at_ground_m_s2"), (h + 3000.0, "gravity_at_ground_plus_3000m_m_s2")] {
                let d = rel(g.at(z), num(&env, key)).abs();
                assert!(d < 1e-12, "{name}: {key} rebuilt to {d:e}");
                worst = worst.max(d);
            }
        }
        let r = &env["isa_at_ground"];
        let p = pressure.at(h);
        let t = rocketpy_linear_in_layers(h, &RP_T);
        let rebuilt = [
            (p, "pressure_Pa"),
            (t, "temperature_K"),
            (p / (RP_R * t), "density_kg_m3"),
            (rocketpy_linear_in_layers(h, &sound), "speed_of_sound_m_s"),
            (rocketpy_linear_in_layers(h, &viscosity), "dynamic_viscosity_Pa_s"),
        ];
        for (v, key) in rebuilt {
            let d = rel(v, num(r, key)).abs();
            assert!(d < 1e-12, "{name}: {key} rebuilt to {d:e}");
            worst = worst.max(d);
        }
    }
    eprintln!("RocketPy's sampled profiles rebuilt to {worst:.1e} relative");
}
