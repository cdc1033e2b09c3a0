//! The empirical and theoretical coefficients the component buildup is made of, each a function
//! of the Mach number (and the Reynolds number for the skin friction): stagnation and base
//! pressure, skin friction with its roughness limit and compressibility, fin leading-edge drag,
//! and the growth of the axial drag with the angle of attack. Sources beside each function; the
//! Mach ranges are in docs/aerodynamics.md.

use core::f64::consts::PI;

/// The ratio of specific heats of air.
pub const GAMMA: f64 = 1.4;

/// The Prandtl–Glauert parameter β = √|M² − 1| (Niskanen 2013, eq. 3.1), kept off zero near
/// Mach 1 where no formula that divides by it is used.
#[inline]
pub fn beta(mach: f64) -> f64 {
    (mach * mach - 1.0).abs().sqrt().max(1e-6)
}

/// The pressure drag coefficient of a blunt face on its frontal area: 0.85 q_stag/q, with
/// q_stag/q = 1 + M²/4 + M⁴/40 below Mach 1 and 1.84 − 0.76/M² + 0.166/M⁴ + 0.035/M⁶ above
/// (Hoerner 1965, pp. 15-2 and 16-3; Niskanen 2013, eq. B.1–B.2).
#[inline]
pub fn stagnation_cd(mach: f64) -> f64 {
    let m2 = mach * mach;
    let q = if mach <= 1.0 {
        1.0 + m2 / 4.0 + m2 * m2 / 40.0
    } else {
        1.84 - 0.76 / m2 + 0.166 / (m2 * m2) + 0.035 / (m2 * m2 * m2)
    };
    0.85 * q
}

/// The base drag coefficient on the base's area: 0.12 + 0.13 M² below Mach 1, 0.25/M above
/// (Fleeman 2001, p. 23; Niskanen 2013, eq. 3.94).
#[inline]
pub fn base_cd(mach: f64) -> f64 {
    if mach <= 1.0 {
        0.12 + 0.13 * mach * mach
    } else {
        0.25 / mach
    }
}

/// A rounded leading edge's pressure drag on its frontal area, for flow normal to the edge:
/// (1 − M²)^−0.417 − 1 below Mach 0.9, 1 − 1.785 (M − 0.9) to Mach 1, and
/// 1.214 − 0.502/M² + 0.1095/M⁴ above (Barrowman 1967, pp. 48–57; Niskanen 2013, eq. 3.89).
#[inline]
pub fn rounded_leading_edge_cd(mach: f64) -> f64 {
    if mach < 0.9 {
        (1.0 - mach * mach).powf(-0.417) - 1.0
    } else if mach < 1.0 {
        1.0 - 1.785 * (mach - 0.9)
    } else {
        let m2 = mach * mach;
        1.214 - 0.502 / m2 + 0.1095 / (m2 * m2)
    }
}

/// Blends two values across [0.9, 1.1] linearly in the Mach number, as the compressibility
/// corrections of the skin friction are joined through Mach 1 (Niskanen 2013, section 3.4.1).
#[inline]
fn join_through_mach_one(mach: f64, below: f64, above: f64) -> f64 {
    if mach < 0.9 {
        below
    } else if mach < 1.1 {
        above * (mach - 0.9) / 0.2 + below * (1.1 - mach) / 0.2
    } else {
        above
    }
}

/// The compressibility correction of a turbulent skin friction coefficient: 1 − 0.1 M²
/// subsonic, 1/(1 + 0.15 M²)^0.58 supersonic, joined linearly over Mach 0.9–1.1 (Niskanen 2013,
/// eqs. 3.84–3.85).
#[inline]
pub fn turbulent_compressibility(mach: f64) -> f64 {
    let m2 = mach * mach;
    join_through_mach_one(mach, 1.0 - 0.1 * m2, 1.0 / (1.0 + 0.15 * m2).powf(0.58))
}

/// The compressibility correction of a roughness-limited skin friction coefficient: 1 − 0.1 M²
/// subsonic, 1/(1 + 0.18 M²) supersonic, joined linearly over Mach 0.9–1.1 (Niskanen 2013,
/// eqs. 3.84 and 3.86).
#[inline]
pub fn roughness_compressibility(mach: f64) -> f64 {
    // The join uses the end values (at 0.9 and 1.1), not the formulas at the Mach number.
    if mach < 0.9 {
        1.0 - 0.1 * mach * mach
    } else if mach > 1.1 {
        1.0 / (1.0 + 0.18 * mach * mach)
    } else {
        let (lo, hi) = (1.0 - 0.1 * 0.81, 1.0 / (1.0 + 0.18 * 1.21));
        hi * (mach - 0.9) / 0.2 + lo * (1.1 - mach) / 0.2
    }
}

/// The roughness-limited skin friction coefficient 0.032 (ε/L)^0.2 for a roughness height ε on
/// a body of length L, before compressibility (Niskanen 2013, eq. 3.83, after Hoerner 1965).
#[inline]
pub fn roughness_limited_cf(roughness_m: f64, length_m: f64) -> f64 {
    0.032 * (roughness_m / length_m).powf(0.2)
}

/// The fully turbulent skin friction coefficient of a smooth plate at Reynolds number `re`,
/// 1/(1.50 ln Re − 5.6)², held at its Re = 10⁴ value 1.48·10⁻² below (Niskanen 2013, eqs. 3.81
/// and 3.87), before compressibility.
#[inline]
pub fn turbulent_cf(re: f64) -> f64 {
    if re < 1e4 {
        1.48e-2
    } else {
        let d = 1.50 * re.ln() - 5.6;
        1.0 / (d * d)
    }
}

/// A perfectly finished plate's skin friction with its compressibility correction: laminar
/// 1.328/√Re below Re 5.39·10⁵, transitional 1/(1.50 ln Re − 5.6)² − 1700/Re above, held at
/// 1.33·10⁻² below Re 10⁴; the compressibility correction grows in with the turbulent part of
/// the boundary layer between Re 10⁶ and 3·10⁶ (Barrowman 1967, pp. 43–47; Niskanen 2009,
/// section 3.4.1, OpenRocket's perfect-finish option).
pub fn perfect_finish_cf(re: f64, mach: f64) -> f64 {
    let cf = if re < 1e4 {
        1.33e-2
    } else if re < 5.39e5 {
        1.328 / re.sqrt()
    } else {
        let d = 1.50 * re.ln() - 5.6;
        1.0 / (d * d) - 1700.0 / re
    };
    let turbulent_share = ((re - 1e6) / 2e6).clamp(0.0, 1.0);
    let m2 = mach * mach;
    let below = 1.0 - 0.1 * m2 * turbulent_share;
    let above = 1.0 + (1.0 / (1.0 + 0.045 * m2).powf(0.25) - 1.0) * turbulent_share;
    // The subsonic factor applies below Mach 1.1 and the supersonic one above 0.9.
    let below = if mach < 1.1 { below } else { 1.0 };
    let above = if mach > 0.9 { above } else { 1.0 };
    cf * join_through_mach_one(mach, below, above)
}

/// The 17° at which the axial drag's growth with the angle of attack peaks, rad.
const ALPHA_PEAK_RAD: f64 = 17.0 * PI / 180.0;

/// The axial drag's multiplier at angle of attack α in [0, π/2]: 1 at 0, rising to 1.3 at 17°
/// with zero slope at both ends (a cubic), then falling to 0 at 90° with zero slope at 17° and
/// zero slope and curvature at 90° (a quartic): the curves of Niskanen 2013, section 3.4.6
/// (axial drag at angle of attack, after Galejs), written here from those conditions.
#[inline]
pub fn axial_drag_growth(alpha_rad: f64) -> f64 {
    if alpha_rad < ALPHA_PEAK_RAD {
        let t = alpha_rad / ALPHA_PEAK_RAD;
        1.0 + 0.3 * t * t * (3.0 - 2.0 * t)
    } else {
        // u = 1 − τ, τ the position in [17°, 90°]: h(u) = 4u³ − 3u⁴ meets h(0) = h′(0) = h″(0)
        // = 0 at 90° and h(1) = 1, h′(1) = 0 at 17°.
        let u = ((PI / 2.0 - alpha_rad) / (PI / 2.0 - ALPHA_PEAK_RAD)).clamp(0.0, 1.0);
        1.3 * u * u * u * (4.0 - 3.0 * u)
    }
}

/// The drag coefficient of a circular cylinder in crossflow at Mach `mach`, transcribed from
/// Gowen & Perkins 1953 (NACA TN 2960, fig. 7) as OpenRocket takes it for rail buttons:
/// linear between the points, constant beyond.
pub fn cylinder_crossflow_cd(mach: f64) -> f64 {
    const M: [f64; 12] = [0.0, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 1.0, 1.6, 2.0, 2.8, 100.0];
    const CD: [f64; 12] = [1.2, 1.22, 1.25, 1.3, 1.4, 1.5, 1.6, 2.1, 1.5, 1.45, 1.33, 1.33];
    interpolate(&M, &CD, mach)
}

/// Linear interpolation on increasing `x`, constant beyond the ends.
pub fn interpolate(x: &[f64], y: &[f64], at: f64) -> f64 {
    if at <= x[0] {
        return y[0];
    }
    let n = x.len();
    if at >= x[n - 1] {
        return y[n - 1];
    }
    let i = x.partition_point(|&v| v <= at) - 1;
    y[i] + (at - x[i]) * (y[i + 1] - y[i]) / (x[i + 1] - x[i])
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The turbulent law 1/(1.50 ln Re − 5.6)² against the flat-plate laws it approximates:
    /// Prandtl–Schlichting's 0.455/(log₁₀ Re)^2.58 for a smooth turbulent plate (Schlichting
    /// 1979, eq. 21.16) within 6 % from Re 10⁵ to 10⁸ (measured 3.4 % at worst), and the
    /// laminar Blasius 1.328/√Re exactly below the transition of the perfect finish.
    #[test]
    fn analytic_skin_friction_matches_flat_plate_laws() {
        let mut worst: f64 = 0.0;
        for k in 0..=30 {
            let re = 10f64.powf(5.0 + 0.1 * f64::from(k));
            let schlichting = 0.455 / re.log10().powf(2.58);
            let e = turbulent_cf(re) / schlichting - 1.0;
            worst = worst.max(e.abs());
            assert!(e.abs() < 0.06, "Re {re:e}: {} vs {schlichting}", turbulent_cf(re));
        }
        eprintln!("worst against Prandtl–Schlichting: {worst:.4}");
        for re in [2e4, 1e5, 5e5] {
            assert!((perfect_finish_cf(re, 0.0) - 1.328 / f64::sqrt(re)).abs() < 1e-15);
        }
        // Incompressible at Mach 0, and the roughness limit at its definition.
        assert_eq!(turbulent_compressibility(0.0), 1.0);
        assert!((roughness_limited_cf(60e-6, 1.0) - 0.032 * (60e-6f64).powf(0.2)).abs() < 1e-18);
    }

    /// Every coefficient is continuous through the joins of its Mach ranges: to 1e-9 across a
    /// step of 1e-12 in the Mach number (each formula's own slope moves it by less), but for two
    /// published fits that meet only to their printed digits, Hoerner's stagnation pressure at
    /// Mach 1 (1.08375 and 1.08885, 0.47 %) and Barrowman's rounded leading edge at Mach 0.9
    /// (0.99876 and 1, 0.12 %): the flight's tables, linear between grid points 0.01 apart,
    /// carry those across as ramps.
    #[test]
    fn analytic_coefficients_are_continuous_across_their_joins() {
        type Join<'a> = (&'a str, fn(f64) -> f64, &'a [f64], f64);
        let fns: [Join; 6] = [
            ("stagnation", stagnation_cd, &[1.0], 0.0048),
            ("base", base_cd, &[1.0], 1e-9),
            ("turbulent compressibility", turbulent_compressibility, &[0.9, 1.1], 1e-9),
            ("roughness compressibility", roughness_compressibility, &[0.9, 1.1], 1e-9),
            ("rounded leading edge", rounded_leading_edge_cd, &[0.9, 1.0], 0.0013),
            ("axial growth", axial_drag_growth, &[ALPHA_PEAK_RAD], 1e-9),
        ];
        for (name, f, joins, tol) in fns {
            for &j in joins {
                let (a, b) = (f(j - 1e-12), f(j + 1e-12));
                assert!((a - b).abs() <= tol * a.abs().max(1.0), "{name} at {j}: {a} vs {b}");
            }
        }
        assert!((axial_drag_growth(0.0) - 1.0).abs() < 1e-15 && axial_drag_growth(PI / 2.0).abs() < 1e-15);
        assert!((axial_drag_growth(ALPHA_PEAK_RAD) - 1.3).abs() < 1e-15);
    }
}
