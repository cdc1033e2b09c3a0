//! The normal force and roll of Barrowman's components with RocketPy 1.13.0's conventions
//! (Diederich's fin correlation with RocketPy's β, no body lift), so that a comparison with
//! RocketPy flies the same slopes (ADR 0009, docs/rocket-and-aerodynamics.md).

use super::{LiftSurface, MachTable, Roll};
use crate::rocket::{nose_cp_from_tip_m, Airframe, Component, FinPlanform, FinSet, NoseShape, Transition};
use core::f64::consts::PI;

/// The highest Mach number the fin sets' lift tables are sampled to; beyond it a table holds
/// its last value. The engine's aerodynamic models stop at Mach 5 (spec: Aerodynamics in flight).
pub const LIFT_TABLE_MAX_MACH: f64 = 5.0;

impl Airframe {
    /// The normal-force components on `reference_area_m2`: one per nose cone, per transition
    /// whose radii differ and per fin set; tubes carry none (body lift is not modeled).
    pub fn lift_surfaces(&self, reference_area_m2: f64) -> Vec<LiftSurface> {
        let a_ref = reference_area_m2;
        let mut out = Vec::new();
        for (i, p) in self.components().iter().enumerate() {
            match &p.component {
                Component::NoseCone(n) => out.push(LiftSurface::slope(
                    format!("nose cone (components[{i}])"),
                    // CNα = 2 A_base/A_ref (Barrowman 1967, ch. 3; Niskanen 2013, ch. 3).
                    MachTable::constant(2.0 * PI * n.base_radius_m.powi(2) / a_ref),
                    p.station_m + rocketpy_nose_cp_from_tip_m(n.shape, n.length_m, n.base_radius_m),
                )),
                Component::Transition(t) if t.fore_radius_m != t.aft_radius_m => {
                    out.push(LiftSurface::slope(
                        format!("transition (components[{i}])"),
                        // CNα = 2 (A_aft − A_fore)/A_ref (Barrowman 1967, ch. 3; Niskanen 2013,
                        // ch. 3).
                        MachTable::constant(2.0 * PI * (t.aft_radius_m.powi(2) - t.fore_radius_m.powi(2)) / a_ref),
                        p.station_m + transition_cp_from_fore_m(t),
                    ))
                }
                Component::FinSet(f) => out.push(LiftSurface::slope(
                    format!("fin set (components[{i}])"),
                    fin_lift_table(f, a_ref),
                    p.station_m + fin_cp_from_root_le_m(f),
                )),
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
        for p in self.components() {
            if let Component::FinSet(f) = &p.component {
                let g = FinGeometry::of(f);
                let n = f64::from(f.count);
                let cna1 = fin_single_cn_alpha(f, &g, a, mach);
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

/// RocketPy 1.13.0's nose centre of pressure, k L aft of the tip with its `NoseCone.kind`'s k:
/// Barrowman's L − V/A_base for every profile it names but two, where its k is a constant of its
/// own: 0.563 for the LV-Haack (the profile's volume fraction 9/16; Barrowman's centre is 7/16 L)
/// and 0.5 for its "parabolic", the full parabola (Barrowman's 7/15 L). This model flies
/// RocketPy's, so that a comparison's nose lifts where RocketPy's does; the computed model keeps
/// Barrowman's (ADR 0009, 2026-12-22 amendment).
pub fn rocketpy_nose_cp_from_tip_m(shape: NoseShape, length: f64, base_radius: f64) -> f64 {
    match shape {
        NoseShape::Haack { c } if c == 1.0 / 3.0 => 0.563 * length,
        NoseShape::Parabolic { k: 1.0 } => 0.5 * length,
        _ => nose_cp_from_tip_m(shape, length, base_radius),
    }
}

/// The centre of pressure of lift surfaces at Mach `mach`: Σ CNα s / Σ CNα, m aft of the nose
/// tip (Barrowman 1967, ch. 3); `None` when the slopes sum to zero.
pub fn cp_station_m(surfaces: &[LiftSurface], mach: f64) -> Option<f64> {
    let (sum, moment) = surfaces
        .iter()
        .fold((0.0, 0.0), |(s, m), l| (s + l.cn_alpha.at(mach), m + l.cn_alpha.at(mach) * l.station_m.at(mach)));
    (sum != 0.0 && sum.is_finite()).then(|| moment / sum)
}

/// A transition's centre of pressure from its forward end. For a conical one,
/// X = (L/3) [1 + (1 − r)/(1 − r²)] with r = d_fore/d_aft (Barrowman 1967, ch. 3), written
/// (L/3) [1 + 1/(1 + r)], which is the same for r ≠ 1 and finite at r = 1; for another
/// profile Barrowman's general X = (L A_aft − V)/(A_aft − A_fore) with its volume V
/// (Barrowman 1967, ch. 3; Niskanen 2013, eq. 3.28).
pub(crate) fn transition_cp_from_fore_m(t: &Transition) -> f64 {
    if t.shape == NoseShape::Conical {
        let r = t.fore_radius_m / t.aft_radius_m;
        return t.length_m / 3.0 * (1.0 + 1.0 / (1.0 + r));
    }
    let (a0, a1) = (PI * t.fore_radius_m.powi(2), PI * t.aft_radius_m.powi(2));
    (t.length_m * a1 - t.volume_m3()) / (a1 - a0)
}

/// A fin set's centre of pressure from the root chord's leading edge: the quarter of the mean
/// aerodynamic chord, x_MAC,LE + c̄/4 (Niskanen 2013, section 3.2.2). For a trapezoid this is
/// X_f = m (a + 2b)/(3(a + b)) + (a + b − ab/(a + b))/6 (Barrowman 1967, ch. 3), written so;
/// RocketPy 1.13.0 uses the same, at every Mach number.
fn fin_cp_from_root_le_m(f: &FinSet) -> f64 {
    match f.planform {
        FinPlanform::Trapezoidal { root_chord_m: a, tip_chord_m: b, sweep_m: m, .. } => {
            m * (a + 2.0 * b) / (3.0 * (a + b)) + (a + b - a * b / (a + b)) / 6.0
        }
        _ => {
            let p = f.planform.aero();
            p.mac_le_m + 0.25 * p.mac_length_m
        }
    }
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
        let r = f.body_radius_m;
        // The planform's numbers: in closed form for a trapezoid, as RocketPy writes them, and
        // from the planform's integrals otherwise (Niskanen 2013, section 3.2.2).
        let (area, aspect_ratio, cos_mid, y_mac, roll_constant, s, lambda) = match f.planform {
            FinPlanform::Trapezoidal { root_chord_m: a, tip_chord_m: b, span_m: s, sweep_m: m } => {
                let area = (a + b) * s / 2.0;
                let mid_chord_sweep_rad = ((m + 0.5 * b - 0.5 * a) / s).atan();
                (
                    area,
                    2.0 * s * s / area,
                    mid_chord_sweep_rad.cos(),
                    s / 3.0 * (a + 2.0 * b) / (a + b),
                    // ∫_0^s (a + (b − a)η/s)(r + η)² dη, integrated by hand.
                    ((a + 3.0 * b) * s.powi(3) + 4.0 * (a + 2.0 * b) * r * s * s + 6.0 * (a + b) * s * r * r) / 12.0,
                    s,
                    b / a,
                )
            }
            _ => {
                let p = f.planform.aero();
                (
                    p.area_m2,
                    p.aspect_ratio(),
                    p.cos_mid_chord_sweep,
                    p.mac_y_m,
                    p.roll_integral_m4(r),
                    p.span_m,
                    p.tip_chord_m / p.root_chord_m,
                )
            }
        };
        let tau = (s + r) / r;
        let (k_lift, k_roll_forcing, k_roll_damping) = interference_factors(tau, lambda);
        Self {
            area_m2: area,
            aspect_ratio,
            cos_mid_chord_sweep: cos_mid,
            y_mac,
            roll_constant_m4: roll_constant,
            k_lift,
            k_roll_forcing,
            k_roll_damping,
        }
    }
}

/// Fin–body interference factors of Barrowman 1967 (ch. 3 for lift, the roll chapter for roll
/// forcing and damping, from the slender-body theory of Adams & Dugan 1952, NACA Report 1088),
/// in terms of τ = (s + r)/r and the taper λ = b/a, as restated in RocketPy 1.13.0's technical
/// documentation (roll equations): (K, K_f, K_d).
pub fn interference_factors(tau: f64, lambda: f64) -> (f64, f64, f64) {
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
    (k_lift, k_roll_forcing, k_roll_damping)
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rocket::{BodyTube, PartMass, Placed};

    const R: f64 = 0.05;
    const A: f64 = 0.12;
    const B: f64 = 0.06;
    const S: f64 = 0.1;
    const M: f64 = 0.06;
    const T_FIN: f64 = 0.003;

    /// RocketPy's nose centres of pressure: its two constants of its own (LV-Haack 0.563 L, the
    /// full parabola 0.5 L) where Barrowman's differ (7/16, 7/15), Barrowman's where they agree
    /// (von Kármán 1/2, cone 2/3, power series 2n/(2n + 1)), to rounding.
    #[test]
    fn analytic_rocketpy_nose_centres_of_pressure() {
        let cp = |shape| rocketpy_nose_cp_from_tip_m(shape, 2.0, 0.1) / 2.0;
        assert_eq!(cp(NoseShape::Haack { c: 1.0 / 3.0 }), 0.563);
        assert_eq!(cp(NoseShape::Parabolic { k: 1.0 }), 0.5);
        for (shape, k) in [
            (NoseShape::VonKarman, 0.5),
            (NoseShape::Conical, 2.0 / 3.0),
            (NoseShape::PowerSeries { n: 0.7 }, 1.4 / 2.4),
            (NoseShape::Parabolic { k: 0.5 }, 1.0 - (4.0 / 3.0 - 0.5 + 0.05) / 2.25),
        ] {
            assert!((cp(shape) - k).abs() < 1e-15, "{shape:?}: {} against {k}", cp(shape));
        }
    }

    fn fins(mass: PartMass) -> FinSet {
        FinSet::trapezoidal(4, A, B, S, M, T_FIN, 0.0, R, None, mass)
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
        let mut g = f.clone();
        g.cant_rad = -0.02;
        let make = |f: FinSet| {
            Airframe::new(
                vec![
                    Placed {
                        station_m: 0.0,
                        component: Component::BodyTube(BodyTube {
                            length_m: 1.0,
                            radius_m: R,
                            surface: Default::default(),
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
}
