//! Fin planforms' integrals: the area moments the mass properties take, and the spanwise
//! integrals the aerodynamics take (the mean aerodynamic chord and its position, the average
//! sweep angles and the chord's moments; Niskanen 2013, section 3.2.2, eqs. 3.24–3.26).
//!
//! Coordinates are one fin's: x aft of the root's leading edge, y outward from the root.

use super::FinPlanform;
use core::f64::consts::PI;

/// One fin's area moments: ∫dA, ∫x dA, ∫y dA, ∫x² dA, ∫y² dA, ∫xy dA.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AreaMoments {
    /// Area, m².
    pub area: f64,
    /// ∫x dA, m³.
    pub x: f64,
    /// ∫y dA, m³.
    pub y: f64,
    /// ∫x² dA, m⁴.
    pub xx: f64,
    /// ∫y² dA, m⁴.
    pub yy: f64,
    /// ∫xy dA, m⁴.
    pub xy: f64,
}

/// A planform's spanwise integrals for the aerodynamics. For a free-form fin whose chord at
/// some y is broken into pieces, the chord from the leading to the trailing edge is used for
/// the mean aerodynamic chord and the sweeps, and the true (summed) chord for the area and the
/// chord's moments (Niskanen 2013, section 3.2.2, jagged fins).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlanformAero {
    /// Span s, m.
    pub span_m: f64,
    /// One side's true area, m².
    pub area_m2: f64,
    /// The mean aerodynamic chord c̄ = ∫c² dy / ∫c dy, m (eq. 3.24).
    pub mac_length_m: f64,
    /// Its leading edge, x_MAC,LE = ∫x_LE c dy / ∫c dy, m aft of the root's leading edge (eq. 3.26).
    pub mac_le_m: f64,
    /// Its spanwise position y_MAC = ∫y c dy / ∫c dy, m from the root (eq. 3.25).
    pub mac_y_m: f64,
    /// The mid-chord line's cosine of sweep, averaged along the span (Niskanen 2013, section 3.2.2).
    pub cos_mid_chord_sweep: f64,
    /// The leading edge's cosine of sweep, averaged along the span.
    pub cos_le_sweep: f64,
    /// ∫c yᵏ dy for k = 0, 1, 2 with the true chord, m², m³, m⁴: the roll integrals
    /// ∫c (r + y)² dy follow for any body radius r.
    pub chord_moments: [f64; 3],
    /// The chord at the tip, m (zero for a pointed tip).
    pub tip_chord_m: f64,
    /// The root chord, m.
    pub root_chord_m: f64,
}

impl PlanformAero {
    /// ∫c (r + y)² dy over the span, m⁴, for a body radius r: the roll damping's integral.
    pub fn roll_integral_m4(&self, body_radius_m: f64) -> f64 {
        let r = body_radius_m;
        let [c0, c1, c2] = self.chord_moments;
        r * r * c0 + 2.0 * r * c1 + c2
    }
    /// The aspect ratio 2s²/A_f of a pair of fins (Niskanen 2013, eq. 3.32).
    pub fn aspect_ratio(&self) -> f64 {
        2.0 * self.span_m * self.span_m / self.area_m2
    }
}

/// The ten-point Gauss–Legendre rule on [0, 1] (Abramowitz & Stegun 1964, table 25.4).
fn gauss_01<F: Fn(f64) -> f64>(f: F) -> f64 {
    const NODES: [(f64, f64); 5] = [
        (0.148_874_338_981_631_22, 0.295_524_224_714_752_87),
        (0.433_395_394_129_247_2, 0.269_266_719_309_996_35),
        (0.679_409_568_299_024_4, 0.219_086_362_515_982_04),
        (0.865_063_366_688_984_5, 0.149_451_349_150_580_6),
        (0.973_906_528_517_171_7, 0.066_671_344_308_688_14),
    ];
    NODES.iter().map(|&(x, w)| 0.5 * w * (f(0.5 * (1.0 - x)) + f(0.5 * (1.0 + x)))).sum()
}

impl FinPlanform {
    /// One fin's area moments, exactly: closed forms for the trapezoid and the ellipse, and
    /// Green's theorem on the closed outline for a free-form fin (the polygon's moments, e.g.
    /// Steger 1996, "On the calculation of arbitrary moments of polygons").
    pub fn area_moments(&self) -> AreaMoments {
        match self {
            FinPlanform::Trapezoidal { root_chord_m: a, tip_chord_m: b, span_m: s, sweep_m: m } => {
                polygon_moments(&[[0.0, 0.0], [*m, *s], [m + b, *s], [*a, 0.0]])
            }
            FinPlanform::Elliptical { root_chord_m: c, span_m: s } => {
                // The chord c √(1 − t²) at y = s t, centred on x = c/2: ∫c dy = πcs/4,
                // ∫y c dy = cs²/3, ∫y² c dy = πcs³/16, and ∫(x² over the chord) dy adds
                // ∫c³/12 dy = πc³s/64 to the centre's (c/2)² A.
                let area = PI * c * s / 4.0;
                let xm = c / 2.0;
                AreaMoments {
                    area,
                    x: xm * area,
                    y: c * s * s / 3.0,
                    xx: xm * xm * area + PI * c * c * c * s / 64.0,
                    yy: PI * c * s * s * s / 16.0,
                    xy: xm * c * s * s / 3.0,
                }
            }
            FinPlanform::FreeForm { points_m } => polygon_moments(points_m),
        }
    }

    /// The spanwise integrals the aerodynamics takes (Niskanen 2013, section 3.2.2).
    pub fn aero(&self) -> PlanformAero {
        match self {
            FinPlanform::Trapezoidal { root_chord_m: a, tip_chord_m: b, span_m: s, sweep_m: m } => {
                let (a, b, s, m) = (*a, *b, *s, *m);
                // Closed forms of eqs. 3.24–3.26 for a trapezoid (Barrowman 1967, ch. 3).
                let area = (a + b) * s / 2.0;
                let mac_y = s * (a + 2.0 * b) / (3.0 * (a + b));
                PlanformAero {
                    span_m: s,
                    area_m2: area,
                    mac_length_m: 2.0 / 3.0 * (a * a + a * b + b * b) / (a + b),
                    mac_le_m: m * mac_y / s,
                    mac_y_m: mac_y,
                    cos_mid_chord_sweep: ((m + 0.5 * b - 0.5 * a) / s).atan().cos(),
                    cos_le_sweep: (m / s).atan().cos(),
                    // ∫(a + (b − a) y/s) yᵏ dy.
                    chord_moments: [area, s * s * (a + 2.0 * b) / 6.0, s * s * s * (a + 3.0 * b) / 12.0],
                    tip_chord_m: b,
                    root_chord_m: a,
                }
            }
            FinPlanform::Elliptical { root_chord_m: c, span_m: s } => {
                let (c, s) = (*c, *s);
                let area = PI * c * s / 4.0;
                // c̄ = ∫c² dy/A = (2/3) c² s/A = 8c/3π; y_MAC = 4s/3π; the leading edge
                // x_LE = (c − c(y))/2 gives x_MAC,LE = c/2 − c̄/2. The mid-chord line is
                // straight; the leading edge's sweep cosine 1/√(1 + x_LE′²), averaged on
                // y = s sin θ, is ∫₀^{π/2} cos²θ/√(cos²θ + (c/2s)² sin²θ) dθ / 1.
                let mac = 8.0 * c / (3.0 * PI);
                let kk = (c / (2.0 * s)).powi(2);
                let cos_le = 0.5
                    * PI
                    * gauss_01(|u| {
                        let th = 0.5 * PI * u;
                        let (sn, cs) = th.sin_cos();
                        cs * cs / (cs * cs + kk * sn * sn).sqrt()
                    });
                PlanformAero {
                    span_m: s,
                    area_m2: area,
                    mac_length_m: mac,
                    mac_le_m: c / 2.0 - mac / 2.0,
                    mac_y_m: 4.0 * s / (3.0 * PI),
                    cos_mid_chord_sweep: 1.0,
                    cos_le_sweep: cos_le,
                    chord_moments: [area, c * s * s / 3.0, PI * c * s * s * s / 16.0],
                    tip_chord_m: 0.0,
                    root_chord_m: c,
                }
            }
            FinPlanform::FreeForm { points_m } => free_form_aero(points_m),
        }
    }
}

/// A closed polygon's area moments by Green's theorem, the outline closed from the last point
/// back to the first; either orientation.
fn polygon_moments(p: &[[f64; 2]]) -> AreaMoments {
    let n = p.len();
    let mut m = AreaMoments { area: 0.0, x: 0.0, y: 0.0, xx: 0.0, yy: 0.0, xy: 0.0 };
    for i in 0..n {
        let ([x0, y0], [x1, y1]) = (p[i], p[(i + 1) % n]);
        let c = x0 * y1 - x1 * y0;
        m.area += c / 2.0;
        m.x += (x0 + x1) * c / 6.0;
        m.y += (y0 + y1) * c / 6.0;
        m.xx += (x0 * x0 + x0 * x1 + x1 * x1) * c / 12.0;
        m.yy += (y0 * y0 + y0 * y1 + y1 * y1) * c / 12.0;
        m.xy += (x0 * y1 + 2.0 * x0 * y0 + 2.0 * x1 * y1 + x1 * y0) * c / 24.0;
    }
    if m.area < 0.0 {
        m = AreaMoments { area: -m.area, x: -m.x, y: -m.y, xx: -m.xx, yy: -m.yy, xy: -m.xy };
    }
    m
}

/// The free-form outline's spanwise integrals. Between consecutive vertex heights the outline
/// crosses each horizontal line on the same edges, so the leading edge, the trailing edge and
/// the true chord are linear in y there: Simpson's rule on each such band integrates every
/// product needed (of degree three at most) exactly.
fn free_form_aero(p: &[[f64; 2]]) -> PlanformAero {
    let n = p.len();
    let mut ys: Vec<f64> = p.iter().map(|q| q[1]).collect();
    ys.sort_by(f64::total_cmp);
    ys.dedup();
    let span = ys.last().copied().unwrap_or(0.0);
    // The crossings of the line at height y by the edges spanning the band [ya, yb].
    let chords = |y: f64, ya: f64, yb: f64| -> (f64, f64, f64) {
        let mut xs: Vec<f64> = Vec::with_capacity(8);
        for i in 0..n {
            let ([x0, y0], [x1, y1]) = (p[i], p[(i + 1) % n]);
            if y0.min(y1) <= ya && y0.max(y1) >= yb && y0 != y1 {
                xs.push(x0 + (y - y0) * (x1 - x0) / (y1 - y0));
            }
        }
        xs.sort_by(f64::total_cmp);
        let (le, te) = (xs.first().copied().unwrap_or(0.0), xs.last().copied().unwrap_or(0.0));
        let true_chord: f64 = xs.chunks(2).map(|w| if w.len() == 2 { w[1] - w[0] } else { 0.0 }).sum();
        (le, te, true_chord)
    };
    let (mut a_le_te, mut c2, mut yc, mut lec) = (0.0, 0.0, 0.0, 0.0);
    let mut cm = [0.0; 3];
    let (mut cos_mid, mut cos_le) = (0.0, 0.0);
    let mut tip = 0.0;
    for w in ys.windows(2) {
        let (ya, yb) = (w[0], w[1]);
        let h = yb - ya;
        let ym = 0.5 * (ya + yb);
        let at = [chords(ya, ya, yb), chords(ym, ya, yb), chords(yb, ya, yb)];
        let simpson = |f: &dyn Fn(usize, f64) -> f64| h / 6.0 * (f(0, ya) + 4.0 * f(1, ym) + f(2, yb));
        a_le_te += simpson(&|i, _| at[i].1 - at[i].0);
        c2 += simpson(&|i, _| (at[i].1 - at[i].0).powi(2));
        yc += simpson(&|i, y| y * (at[i].1 - at[i].0));
        lec += simpson(&|i, _| at[i].0 * (at[i].1 - at[i].0));
        for (k, c) in cm.iter_mut().enumerate() {
            *c += simpson(&|i, y| at[i].2 * y.powi(k as i32));
        }
        let mid_slope = (0.5 * (at[2].0 + at[2].1) - 0.5 * (at[0].0 + at[0].1)) / h;
        cos_mid += h / (1.0 + mid_slope * mid_slope).sqrt();
        let le_slope = (at[2].0 - at[0].0) / h;
        cos_le += h / (1.0 + le_slope * le_slope).sqrt();
        tip = at[2].1 - at[2].0;
    }
    let area = polygon_moments(p).area;
    PlanformAero {
        span_m: span,
        area_m2: area,
        mac_length_m: c2 / a_le_te,
        mac_le_m: lec / a_le_te,
        mac_y_m: yc / a_le_te,
        cos_mid_chord_sweep: cos_mid / span,
        cos_le_sweep: cos_le / span,
        chord_moments: cm,
        tip_chord_m: tip,
        root_chord_m: p.last().map_or(0.0, |q| q[0]),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn trapezoid_points(a: f64, b: f64, s: f64, m: f64) -> Vec<[f64; 2]> {
        vec![[0.0, 0.0], [m, s], [m + b, s], [a, 0.0]]
    }

    /// A free-form outline drawn as a trapezoid gives the trapezoid's closed forms, to
    /// rounding: the bands' Simpson sums are exact on linear chords.
    #[test]
    fn analytic_free_form_trapezoid_matches_closed_forms() {
        for (a, b, s, m) in [(0.12, 0.06, 0.1, 0.06), (0.3, 0.0, 0.15, 0.3), (0.2, 0.2, 0.1, -0.05)] {
            let t = FinPlanform::Trapezoidal { root_chord_m: a, tip_chord_m: b, span_m: s, sweep_m: m }.aero();
            let f = FinPlanform::FreeForm { points_m: trapezoid_points(a, b, s, m) }.aero();
            let pairs = [
                (t.area_m2, f.area_m2),
                (t.mac_length_m, f.mac_length_m),
                (t.mac_le_m, f.mac_le_m),
                (t.mac_y_m, f.mac_y_m),
                (t.cos_mid_chord_sweep, f.cos_mid_chord_sweep),
                (t.cos_le_sweep, f.cos_le_sweep),
                (t.chord_moments[0], f.chord_moments[0]),
                (t.chord_moments[1], f.chord_moments[1]),
                (t.chord_moments[2], f.chord_moments[2]),
                (t.tip_chord_m, f.tip_chord_m),
            ];
            for (i, (x, y)) in pairs.iter().enumerate() {
                assert!((x - y).abs() <= 1e-14 * x.abs().max(1e-3), "{a} {b} {s} {m}: item {i}: {x} vs {y}");
            }
        }
    }

    /// The ellipse's closed forms against a free-form outline of 400 points on it: the polygon
    /// inscribed with n sides loses area as (π/n)²/6 relative, 1e-5 here, so 3e-5 is the bound
    /// for every integral (the sweep cosine's average converges as 1/n at the tip, 1e-3).
    #[test]
    fn analytic_elliptical_matches_a_fine_polygon() {
        let (c, s) = (0.15, 0.08);
        let n = 400;
        let mut pts = Vec::new();
        for i in 0..=n {
            let th = PI * f64::from(i) / f64::from(n);
            pts.push([c / 2.0 * (1.0 - th.cos()), s * th.sin()]);
        }
        pts[n as usize] = [c, 0.0];
        pts[0] = [0.0, 0.0];
        let e = FinPlanform::Elliptical { root_chord_m: c, span_m: s };
        let (ea, fa) = (e.aero(), FinPlanform::FreeForm { points_m: pts.clone() }.aero());
        let rel = |x: f64, y: f64| (x / y - 1.0).abs();
        assert!(rel(fa.area_m2, ea.area_m2) < 3e-5, "{} {}", fa.area_m2, ea.area_m2);
        assert!(rel(fa.mac_length_m, ea.mac_length_m) < 3e-5);
        assert!(rel(fa.mac_y_m, ea.mac_y_m) < 3e-5);
        assert!(rel(fa.mac_le_m, ea.mac_le_m) < 3e-4);
        assert!(rel(fa.chord_moments[2], ea.chord_moments[2]) < 3e-5);
        assert!(rel(fa.cos_le_sweep, ea.cos_le_sweep) < 1e-3, "{} {}", fa.cos_le_sweep, ea.cos_le_sweep);
        let (em, fm) = (e.area_moments(), polygon_moments(&pts));
        for (x, y) in [(em.area, fm.area), (em.x, fm.x), (em.y, fm.y), (em.xx, fm.xx), (em.yy, fm.yy), (em.xy, fm.xy)] {
            assert!(rel(y, x) < 3e-5, "{x} vs {y}");
        }
    }

    /// A jagged fin (two lobes joined at the root) has the true area of its two lobes, and its
    /// mean aerodynamic chord spans the gap between them (Niskanen 2013, section 3.2.2): for
    /// two 0.05 × 0.1 rectangles 0.1 apart on a 0.2 root, c̄ = 0.2 and A = 0.01, exactly.
    #[test]
    fn analytic_jagged_fin_uses_the_leading_to_trailing_chord() {
        let pts = vec![
            [0.0, 0.0],
            [0.0, 0.1],
            [0.05, 0.1],
            [0.05, 0.001],
            [0.15, 0.001],
            [0.15, 0.1],
            [0.2, 0.1],
            [0.2, 0.0],
        ];
        let a = FinPlanform::FreeForm { points_m: pts }.aero();
        assert!((a.area_m2 - (0.01 + 0.1 * 0.001)).abs() < 1e-15, "{}", a.area_m2);
        assert!((a.mac_length_m - 0.2).abs() < 1e-14, "{}", a.mac_length_m);
        assert!((a.chord_moments[0] - a.area_m2).abs() < 1e-15);
    }
}
