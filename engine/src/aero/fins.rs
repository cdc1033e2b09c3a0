//! Fin sets and tube fins: the normal-force slope of one fin against Mach (subsonic Barrowman–
//! Diederich with compressibility, a transonic blend, supersonic strip theory with the tip's
//! Mach cone), its centre of pressure moving aft with Mach, the fins' roll positions and
//! interference, their roll forcing and damping, and their drag (Barrowman 1967, ch. 3 and the
//! roll chapter; Niskanen 2013, sections 3.2.2, 3.3 and 3.4; Fleeman 2001; Ribner 1947).

use super::coefficients::{base_cd, beta, rounded_leading_edge_cd, stagnation_cd};
use crate::aero::rocketpy::interference_factors;
use crate::rocket::{FinCrossSection, FinSet, PlanformAero, TubeFinSet};
use core::f64::consts::PI;

/// The top of the subsonic fin model and the bottom of the supersonic one: between them the
/// slope is blended (the same join OpenRocket uses).
pub const SUBSONIC_TOP: f64 = 0.9;
/// See [`SUBSONIC_TOP`].
pub const SUPERSONIC_BOTTOM: f64 = 1.5;

/// One fin's aerodynamic numbers, fixed for the flight.
#[derive(Clone, Debug)]
pub struct FinAero {
    /// The planform's integrals.
    pub planform: PlanformAero,
    /// The section's 2-D lift slope at zero angle, per radian (2π, a flat plate, by default).
    pub section_slope: f64,
    /// Body radius at the root, m.
    pub body_radius_m: f64,
    /// Coefficients of the quintic that carries the centre of pressure from the quarter chord
    /// at Mach 0.5 to Fleeman's value at Mach 2.
    cp_poly: [f64; 6],
}

impl FinAero {
    /// From a fin set's geometry.
    pub fn new(f: &FinSet) -> Self {
        let planform = f.planform.aero();
        let section_slope = f.section_lift_slope_per_rad.unwrap_or(2.0 * PI);
        let ar = planform.aspect_ratio();
        Self { planform, section_slope, body_radius_m: f.body_radius_m, cp_poly: cp_quintic(ar) }
    }

    /// The subsonic slope of one fin on area `a_ref` and its Mach derivative: Diederich's
    /// correlation with a section slope c_lα/β (Diederich 1951; Barrowman 1967, ch. 3;
    /// Niskanen 2013, eqs. 3.31–3.35): F_D = 2π AR/(c cos Γ_c) and
    /// (C_Nα)₁ = c F_D (A_f/A_ref) cos Γ_c/(2 + F_D √(1 + 4/F_D²)), which for c = 2π/β is
    /// 2π s²/A_ref/(1 + √(1 + (β s²/(A_f cos Γ_c))²)).
    fn subsonic(&self, a_ref: f64, mach: f64) -> f64 {
        let p = &self.planform;
        let b = (1.0 - mach * mach).max(0.0).sqrt();
        // Written in the form that stays finite at β = 0: c F_D = 2π AR/cos Γ_c does not
        // depend on β, and F_D √(1 + 4/F_D²) = √(F_D² + 4).
        let cos_g = p.cos_mid_chord_sweep;
        let c_fd = 2.0 * PI * p.aspect_ratio() / cos_g;
        let fd = c_fd * b / self.section_slope;
        c_fd * (p.area_m2 / a_ref) * cos_g / (2.0 + (fd * fd + 4.0).sqrt())
    }

    /// The supersonic slope of one fin on area `a_ref`: the flat plate's strip theory, both
    /// faces, 4/β per unit area (Ackeret 1925; the first term of Busemann's expansion that
    /// Barrowman 1967 uses per strip), less the tip chord's Mach cone, where the lift falls to
    /// half: a loss of c_t²/(4β) of area, which is linear theory's exact rectangular-wing result
    /// C_Lα = (4/β)(1 − 1/(2βA)) (Bonney 1947); the loss is held to half the fin.
    fn supersonic(&self, a_ref: f64, mach: f64) -> f64 {
        let p = &self.planform;
        let b = beta(mach);
        let loss = (p.tip_chord_m * p.tip_chord_m / (4.0 * b)).min(0.5 * p.area_m2);
        4.0 / b * (p.area_m2 - loss) / a_ref
    }

    /// One fin's normal-force slope on area `a_ref` at Mach `mach`, per radian: subsonic to
    /// Mach 0.9, supersonic from 1.5, and between them the quartic that meets both values and
    /// slopes with no curvature at 0.9 (the transonic join, OpenRocket's; Niskanen 2013,
    /// section 3.2.2).
    pub fn cn_alpha_1(&self, a_ref: f64, mach: f64) -> f64 {
        if mach <= SUBSONIC_TOP {
            return self.subsonic(a_ref, mach);
        }
        if mach >= SUPERSONIC_BOTTOM {
            return self.supersonic(a_ref, mach);
        }
        let h = 1e-4;
        let (m0, m1) = (SUBSONIC_TOP, SUPERSONIC_BOTTOM);
        let (y0, y1) = (self.subsonic(a_ref, m0), self.supersonic(a_ref, m1));
        let d0 = (self.subsonic(a_ref, m0) - self.subsonic(a_ref, m0 - h)) / h;
        let d1 = (self.supersonic(a_ref, m1 + h) - self.supersonic(a_ref, m1)) / h;
        quartic_join(mach, m0, m1, y0, d0, y1, d1)
    }

    /// The centre of pressure as a fraction of the mean aerodynamic chord from its leading edge:
    /// the quarter chord to Mach 0.5; Fleeman's (AR β − 0.67)/(2 AR β − 1) from Mach 2 (Fleeman
    /// 2001, p. 33), held within [1/4, 1/2], the flat plate's supersonic half chord; between them
    /// the quintic with p(0.5) = 1/4, p′(0.5) = 0 and the value, slope and zero second and third
    /// derivatives of Fleeman's at 2 (Niskanen 2013, eqs. 3.37–3.38).
    pub fn cp_fraction(&self, mach: f64) -> f64 {
        if mach <= 0.5 {
            0.25
        } else if mach >= 2.0 {
            fleeman(self.planform.aspect_ratio(), mach)
        } else {
            let c = &self.cp_poly;
            let mut x = 1.0;
            let mut v = 0.0;
            for k in c {
                v += k * x;
                x *= mach;
            }
            v.clamp(0.25, 0.5)
        }
    }

    /// The centre of pressure from the root's leading edge at Mach `mach`, m.
    pub fn cp_from_root_le_m(&self, mach: f64) -> f64 {
        self.planform.mac_le_m + self.cp_fraction(mach) * self.planform.mac_length_m
    }
}

/// Fleeman's supersonic chordwise centre of pressure, held within [1/4, 1/2].
fn fleeman(ar: f64, mach: f64) -> f64 {
    let arb = ar * (mach * mach - 1.0).sqrt();
    let v = (arb - 0.67) / (2.0 * arb - 1.0);
    if v.is_finite() {
        v.clamp(0.25, 0.5)
    } else {
        0.5
    }
}

/// The quintic of `FinAero::cp_fraction`, solved from its six conditions.
fn cp_quintic(ar: f64) -> [f64; 6] {
    let h = 1e-4;
    let f = |m: f64| fleeman(ar, m);
    let (f2, d2) = (f(2.0), (f(2.0 + h) - f(2.0 - h)) / (2.0 * h));
    // Rows: p(0.5), p′(0.5), p(2), p′(2), p″(2), p‴(2), on the monomials 1, x, …, x⁵.
    let row = |x: f64, d: usize| -> [f64; 6] {
        let mut r = [0.0; 6];
        for (k, v) in r.iter_mut().enumerate() {
            if k >= d {
                let mut c = 1.0;
                for j in 0..d {
                    c *= (k - j) as f64;
                }
                *v = c * x.powi((k - d) as i32);
            }
        }
        r
    };
    let a = [row(0.5, 0), row(0.5, 1), row(2.0, 0), row(2.0, 1), row(2.0, 2), row(2.0, 3)];
    let b = [0.25, 0.0, f2, d2, 0.0, 0.0];
    let m = nalgebra::Matrix6::from_fn(|i, j| a[i][j]);
    let v = nalgebra::Vector6::from_row_slice(&b);
    let x = m.lu().solve(&v).unwrap_or_else(|| nalgebra::Vector6::from_row_slice(&[0.25, 0.0, 0.0, 0.0, 0.0, 0.0]));
    [x[0], x[1], x[2], x[3], x[4], x[5]]
}

/// The quartic on [m0, m1] with value y0, slope d0 and zero curvature at m0, and value y1 and
/// slope d1 at m1.
fn quartic_join(m: f64, m0: f64, m1: f64, y0: f64, d0: f64, y1: f64, d1: f64) -> f64 {
    let h = m1 - m0;
    let t = (m - m0) / h;
    // p(t) = y0 + d0 h t + a t³ + b t⁴ with p(1) = y1, p′(1) = d1 h.
    let r1 = y1 - y0 - d0 * h;
    let r2 = d1 * h - d0 * h;
    // a + b = r1, 3a + 4b = r2.
    let b = r2 - 3.0 * r1;
    let a = r1 - b;
    y0 + d0 * h * t + a * t * t * t + b * t * t * t * t
}

/// The fin–fin interference on the normal force of `n_total` parallel fins sharing a stretch
/// of body (MIL-HDBK-762, p. 5-24, as Niskanen 2013, eq. 3.39 takes it): none to four fins,
/// then 0.948, 0.913, 0.854 and 0.81 for five to eight, 0.75 beyond.
pub fn fin_count_interference(n_total: u32) -> f64 {
    match n_total {
        0..=4 => 1.0,
        5 => 0.948,
        6 => 0.913,
        7 => 0.854,
        8 => 0.81,
        _ => 0.75,
    }
}

/// The roll-position matrix of a fin set: Σ n_k n_kᵀ over its fins' normals n_k =
/// (−sin φ_k, cos φ_k), normalised by n/2 so that it is the identity for three or more evenly
/// spaced fins (Niskanen 2013, eq. 3.39's Σ sin²Λ_k = N/2). For one or two fins it is not
/// isotropic: a two-fin set lifts only across its own plane. Returned as (xx, xy, yy), or
/// None when the identity (taken exactly, with no rounding left over).
pub fn roll_position_matrix(count: u32, roll_rad: f64) -> Option<[f64; 3]> {
    if count >= 3 {
        return None;
    }
    let mut m = [0.0; 3];
    for k in 0..count {
        let phi = roll_rad + 2.0 * PI * f64::from(k) / f64::from(count);
        let (s, c) = phi.sin_cos();
        m[0] += s * s;
        m[1] += -s * c;
        m[2] += c * c;
    }
    let norm = 2.0 / f64::from(count);
    Some([m[0] * norm, m[1] * norm, m[2] * norm])
}

/// Roll forcing C_l0 and damping C_lp of a fin set at Mach `mach`, on the reference area and
/// length: each canted fin's normal force q A (C_Nα)₁ δ at the mean aerodynamic chord with
/// Barrowman's roll-forcing interference K_f; the damping by strip theory with the fin's own
/// slope per unit area and the roll-damping interference K_d, C_lp = −2 K_d n (C_Nα)₁ cos δ
/// ∫c ρ² dρ/(A_f d²) (Barrowman 1967, the roll chapter, after Adams & Dugan 1952; ADR 0021 on
/// why not OpenRocket's).
pub fn fin_roll(f: &FinSet, fa: &FinAero, a_ref: f64, d_ref: f64, mach: f64) -> (f64, f64) {
    let p = &fa.planform;
    let r = f.body_radius_m;
    let tau = (p.span_m + r) / r;
    let (_, k_f, k_d) = interference_factors(tau, p.tip_chord_m / p.root_chord_m);
    let n = f64::from(f.count);
    let cna1 = fa.cn_alpha_1(a_ref, mach);
    let c_l0 = k_f * n * cna1 * f.cant_rad * (p.mac_y_m + r) / d_ref;
    let c_lp = -2.0 * k_d * n * cna1 * f.cant_rad.cos() * p.roll_integral_m4(r) / (p.area_m2 * d_ref * d_ref);
    (c_l0, c_lp)
}

/// A fin set's pressure drag on the reference area at Mach `mach`: the leading edge's (a
/// rounded edge's, or a square one's stagnation pressure) times cos²Γ_LE, and the trailing
/// edge's base drag (all of it for a square edge, half for a rounded one, none for an airfoil),
/// on the frontal area n t s (Barrowman 1967, pp. 48–57; Niskanen 2013, eqs. 3.89–3.92).
pub fn fin_pressure_cd(f: &FinSet, fa: &FinAero, a_ref: f64, mach: f64) -> f64 {
    let le = match f.cross_section {
        FinCrossSection::Square => stagnation_cd(mach),
        FinCrossSection::Rounded | FinCrossSection::Airfoil => rounded_leading_edge_cd(mach),
    } * fa.planform.cos_le_sweep.powi(2);
    let te = match f.cross_section {
        FinCrossSection::Square => base_cd(mach),
        FinCrossSection::Rounded => base_cd(mach) / 2.0,
        FinCrossSection::Airfoil => 0.0,
    };
    (le + te) * f64::from(f.count) * f.thickness_m * fa.planform.span_m / a_ref
}

/// A fin set's wetted area with the thickness correction, both faces of every fin:
/// 2 n A_f (1 + 2t/c̄) (Niskanen 2013, eq. 3.80's fin term), m².
pub fn fin_wetted_area_m2(f: &FinSet, fa: &FinAero) -> f64 {
    let p = &fa.planform;
    2.0 * f64::from(f.count) * p.area_m2 * (1.0 + 2.0 * f.thickness_m / p.mac_length_m)
}

/// Tube fins' numbers: the ring airfoil's slope per tube, the tubes' wetted area, and the
/// interstice each tube leaves against the body.
#[derive(Clone, Copy, Debug)]
pub struct TubeFinAero {
    /// One tube's normal-force slope times A_ref, m² per radian: Ribner's ring airfoil
    /// 2π² r_i c A′/(1 + A′) with A′ = 2A/π and A = 2 r_i/c (Ribner 1947, eq. 5; as
    /// OpenRocket's tube fins take it).
    pub cna_area_m2: f64,
    /// The outer surfaces' wetted area, less the strip of body they hide, all tubes, m².
    pub wetted_area_m2: f64,
    /// The frontal area of the tubes' walls and of the interstices they leave, all tubes, m².
    pub wall_area_m2: f64,
    /// The interstices' frontal area, all tubes, m².
    pub interstice_area_m2: f64,
    /// The distance of each tube's axis from the rocket's, m.
    pub arm_m: f64,
}

impl TubeFinAero {
    /// From the set's geometry. The interstice between a tube and the body is the kite of the
    /// two tangent lines from the body's centre less the two circular sectors inside it.
    pub fn new(t: &TubeFinSet) -> Self {
        let (rb, ro, ri, c) = (t.body_radius_m, t.outer_radius_m, t.inner_radius_m, t.length_m);
        let n = f64::from(t.count);
        let ar = 2.0 * ri / c;
        let arp = 2.0 * ar / PI;
        let d = ((rb + ro).powi(2) - ro * ro).sqrt();
        let theta1 = (ro / (ro + rb)).acos();
        let theta2 = PI / 2.0 - theta1;
        let interstice = d * ro - ro * ro * theta1 - rb * rb * theta2;
        let outer = c * 2.0 * (PI - theta1) * ro;
        let masked = c * 2.0 * theta2 * rb;
        Self {
            cna_area_m2: 2.0 * (arp / (1.0 + arp)) * PI * PI * ri * c,
            wetted_area_m2: n * (outer - masked),
            wall_area_m2: n * PI * (ro * ro - ri * ri),
            interstice_area_m2: n * interstice.max(0.0),
            arm_m: rb + ro,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rocket::{FinPlanform, PartMass};

    fn trapezoid(a: f64, b: f64, s: f64, m: f64) -> FinSet {
        FinSet::trapezoidal(
            4,
            a,
            b,
            s,
            m,
            0.003,
            0.0,
            0.05,
            None,
            PartMass::Given { mass_kg: 0.1, cg_from_fore_m: None },
        )
    }

    /// At Mach 0 the subsonic slope is Barrowman's 2π s²/A_ref/(1 + √(1 + (s²/(A_f cos Γ_c))²))
    /// (Niskanen 2013, eq. 3.35); the transonic join meets both sides' values at its ends and
    /// has no step inside; a rectangular fin's supersonic slope is linear theory's
    /// (4/β)(1 − 1/(2βA)) for one panel of aspect ratio A = s/c on a wall (Bonney 1947).
    #[test]
    fn analytic_fin_slope_limits() {
        let f = trapezoid(0.12, 0.06, 0.1, 0.06);
        let fa = FinAero::new(&f);
        let p = &fa.planform;
        let a_ref = 0.01;
        let barrowman = 2.0 * PI * p.span_m.powi(2)
            / a_ref
            / (1.0 + (1.0 + (p.span_m.powi(2) / (p.area_m2 * p.cos_mid_chord_sweep)).powi(2)).sqrt());
        assert!((fa.cn_alpha_1(a_ref, 0.0) / barrowman - 1.0).abs() < 1e-14);
        let below = fa.cn_alpha_1(a_ref, SUBSONIC_TOP - 1e-12);
        let at = fa.cn_alpha_1(a_ref, SUBSONIC_TOP + 1e-12);
        assert!((below - at).abs() < 1e-9, "{below} {at}");
        let (up, beyond) = (fa.cn_alpha_1(a_ref, SUPERSONIC_BOTTOM - 1e-12), fa.cn_alpha_1(a_ref, SUPERSONIC_BOTTOM));
        assert!((up - beyond).abs() < 1e-9, "{up} {beyond}");
        let mut last = fa.cn_alpha_1(a_ref, 0.9);
        for i in 1..=600 {
            let m = 0.9 + 0.001 * f64::from(i);
            let v = fa.cn_alpha_1(a_ref, m);
            assert!((v - last).abs() < 0.01 * v, "step at Mach {m}");
            last = v;
        }
        let rect = trapezoid(0.1, 0.1, 0.1, 0.0);
        let ra = FinAero::new(&rect);
        for m in [1.6f64, 2.0, 3.0] {
            let b = (m * m - 1.0).sqrt();
            let linear = 4.0 / b * (1.0 - 1.0 / (4.0 * b * 1.0)) * 0.01 / a_ref;
            assert!((ra.cn_alpha_1(a_ref, m) / linear - 1.0).abs() < 1e-12, "M {m}");
        }
    }

    /// The centre of pressure sits at the quarter chord to Mach 0.5, moves aft smoothly, and
    /// reaches Fleeman's value at Mach 2.
    #[test]
    fn analytic_fin_cp_moves_aft_with_mach() {
        let fa = FinAero::new(&trapezoid(0.12, 0.06, 0.1, 0.06));
        assert_eq!(fa.cp_fraction(0.3), 0.25);
        let ar = fa.planform.aspect_ratio();
        assert!((fa.cp_fraction(2.0 - 1e-9) - fleeman(ar, 2.0)).abs() < 1e-6);
        assert!((fa.cp_fraction(0.5 + 1e-9) - 0.25).abs() < 1e-6);
        let mut last = 0.25;
        for i in 0..=150 {
            let v = fa.cp_fraction(0.5 + 0.01 * f64::from(i));
            assert!(v >= last - 1e-6, "moves forward at Mach {}", 0.5 + 0.01 * f64::from(i));
            last = v;
        }
    }

    /// Three or more evenly spaced fins are isotropic whatever their roll; one fin lifts only
    /// across itself (its normal, with n/2 = 1/2 normalisation: trace 2), and two fins along
    /// x_B lift only along y_B.
    #[test]
    fn analytic_roll_position_matrix() {
        assert!(roll_position_matrix(3, 0.4).is_none() && roll_position_matrix(8, 0.0).is_none());
        let two = roll_position_matrix(2, 0.0).unwrap();
        assert!(two[0].abs() < 1e-15 && two[1].abs() < 1e-15 && (two[2] - 2.0).abs() < 1e-15);
        let one = roll_position_matrix(1, PI / 2.0).unwrap();
        assert!((one[0] - 2.0).abs() < 1e-15 && one[2].abs() < 1e-15);
        let _ = FinPlanform::Elliptical { root_chord_m: 0.1, span_m: 0.05 };
    }
}
