//! The airframe's tests: mass properties against hand integrals and closed forms, nose profiles,
//! and the checks' errors.

use super::mass::*;
use super::nose::*;
use super::*;
use nalgebra::{Matrix3, Vector3};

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
    FinSet::trapezoidal(4, A, B, S, M, T_FIN, 0.0, R, None, mass)
}

fn test_rocket(mass_override: Option<MassOverride>) -> Airframe {
    let nose = NoseCone {
        shape: NoseShape::VonKarman,
        length_m: L_NOSE,
        base_radius_m: R,
        surface: Surface::default(),
        mass: PartMass::Material { density_kg_m3: RHO_NOSE, wall_thickness_m: None },
    };
    let tube = BodyTube {
        length_m: L_TUBE,
        radius_m: R,
        surface: Surface::default(),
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
    let it =
        it_nose + it_tube + it_fins + steiner(m_nose, xc_nose) + steiner(m_tube, xc_tube) + steiner(m_fins, xc_fins);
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
    let rb = revolution_part(0.5, |_| (R, 0.0), L_TUBE, &PartMass::Given { mass_kg: 2.0, cg_from_fore_m: None }, false);
    assert!((rb.mass_kg - 2.0).abs() < 1e-14);
    assert!((rb.cg_station_m - (0.5 + L_TUBE / 2.0)).abs() < 1e-12);
    assert!((rb.inertia_cg.m[(2, 2)] - 2.0 * R * R).abs() < 1e-12);
    assert!((rb.inertia_cg.m[(0, 0)] - 2.0 * (R * R / 2.0 + L_TUBE * L_TUBE / 12.0)).abs() < 1e-12);
    let moved =
        revolution_part(0.5, |_| (R, 0.0), L_TUBE, &PartMass::Given { mass_kg: 2.0, cg_from_fore_m: Some(0.1) }, false);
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

/// Bad fields are refused with their path.
#[test]
fn regress_errors_name_the_field() {
    let mut f = fins(PartMass::Given { mass_kg: 0.1, cg_from_fore_m: None });
    if let FinPlanform::Trapezoidal { span_m, .. } = &mut f.planform {
        *span_m = 0.0;
    }
    let tube = BodyTube {
        length_m: 1.0,
        radius_m: R,
        surface: Surface::default(),
        mass: PartMass::Given { mass_kg: 1.0, cg_from_fore_m: None },
    };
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
    let err =
        Airframe::new(vec![Placed { station_m: 0.0, component: Component::BodyTube(tube) }], Some(bad)).unwrap_err();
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
fn two_point_reference<F: Fn(f64) -> (f64, f64)>(profile: F, length: f64, wall: Wall, panels: usize) -> AxialMoments {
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

/// OpenRocket's ogive series at κ = 1 is the tangent ogive (Niskanen 2013, appendix A.2): the
/// same profile and slope to rounding (the series' √(ρ² − (L − x)²) − y₀ and the tangent
/// ogive's √(…) + R − ρ differ in their last digits), for a slender and a stubby cone
/// (L < R takes the L = R circle compressed, as OpenRocket does, so it is checked apart).
#[test]
fn analytic_ogive_series_at_one_is_the_tangent_ogive() {
    for (l, r) in [(0.61, 0.1015), (0.3, 0.05)] {
        for i in 1..40 {
            let x = l * f64::from(i) / 40.0;
            let (a, sa) = nose_radius_and_slope(NoseShape::OgiveSeries { k: 1.0 }, l, r, x);
            let (b, sb) = nose_radius_and_slope(NoseShape::Ogive, l, r, x);
            assert!((a - b).abs() < 1e-12 * r, "L {l} x {x}: {a} vs {b}");
            assert!((sa - sb).abs() < 1e-10 * sb.abs().max(r / l), "L {l} x {x}: slope {sa} vs {sb}");
        }
    }
    // A stubby secant ogive still runs from the tip to the base radius.
    let (l, r) = (0.04, 0.05);
    let shape = NoseShape::OgiveSeries { k: 0.7 };
    assert!(radius_at(shape, l, r, 0.0).abs() < 1e-15 && (radius_at(shape, l, r, l) - r).abs() < 1e-12);
}

/// A secant ogive's volume (the quadrature of the mass properties) against Simpson's rule on
/// 20,000 panels of π r(x)², whose error h⁴ r⁗/180 is below 1e-12 relative; 1e-10 is the bound.
#[test]
fn analytic_secant_ogive_volume_matches_simpson() {
    let (l, r) = (0.5, 0.06);
    for k in [0.2, 0.5, 0.9] {
        let shape = NoseShape::OgiveSeries { k };
        let n = 20_000;
        let h = l / f64::from(n);
        let f = |x: f64| PI * radius_at(shape, l, r, x).powi(2);
        let simpson: f64 = (0..n)
            .map(|i| {
                let a = f64::from(i) * h;
                h / 6.0 * (f(a) + 4.0 * f(a + h / 2.0) + f(a + h))
            })
            .sum();
        let ours = nose_volume_fraction(shape, l, r) * PI * r * r * l;
        assert!((ours / simpson - 1.0).abs() < 1e-10, "κ {k}: {ours} vs {simpson}");
    }
}

/// A shaped transition and the same one turned round have the same mass and inertias, and
/// centroids mirrored about the middle; its volume is Simpson's on π r(x)². The von Kármán
/// profile goes as x^(3/4) from its tip, where Simpson's rule converges only as h^1.75 (about
/// 1e-9 relative at h = 1e-5 m; the graded quadrature is exact there to rounding): 2e-9.
#[test]
fn analytic_shaped_transition_mirrors_and_matches_simpson() {
    let mass = PartMass::Material { density_kg_m3: 1000.0, wall_thickness_m: Some(0.002) };
    let mk = |fore: f64, aft: f64| Transition {
        length_m: 0.2,
        fore_radius_m: fore,
        aft_radius_m: aft,
        shape: NoseShape::Haack { c: 0.0 },
        surface: Surface::default(),
        mass,
    };
    let (grow, shrink) = (mk(0.03, 0.05), mk(0.05, 0.03));
    let a = part_mass_properties(&Placed { station_m: 1.0, component: Component::Transition(grow) });
    let b = part_mass_properties(&Placed { station_m: 1.0, component: Component::Transition(shrink) });
    assert!((a.mass_kg / b.mass_kg - 1.0).abs() < 1e-14);
    assert!(((a.cg_station_m - 1.1) + (b.cg_station_m - 1.1)).abs() < 1e-14);
    assert!((a.inertia_cg.m[(0, 0)] / b.inertia_cg.m[(0, 0)] - 1.0).abs() < 1e-14);
    // The growing one's profile: 0.03 plus von Kármán of base 0.02 from its fore end.
    let n = 20_000;
    let h = 0.2 / f64::from(n);
    let f = |x: f64| PI * (0.03 + radius_at(NoseShape::VonKarman, 0.2, 0.02, x)).powi(2);
    let simpson: f64 = (0..n)
        .map(|i| {
            let x = f64::from(i) * h;
            h / 6.0 * (f(x) + 4.0 * f(x + h / 2.0) + f(x + h))
        })
        .sum();
    assert!((grow.volume_m3() / simpson - 1.0).abs() < 2e-9, "{} vs {simpson}", grow.volume_m3());
    assert!((shrink.volume_m3() / simpson - 1.0).abs() < 2e-9);
}

/// A tube fin set's inertia about the rocket's axis is n [m₁ (r_o² + r_i²)/2 + m₁ d²] with
/// d = r_body + r_o, and across it, for n ≥ 3 evenly spaced, n [m₁ (3(r_o² + r_i²) + L²)/12
/// + m₁ d²/2] (the parallel-axis term averaged round the axis); to rounding.
#[test]
fn analytic_tube_fin_inertia_matches_closed_form() {
    let t = TubeFinSet {
        count: 6,
        length_m: 0.1,
        outer_radius_m: 0.02,
        inner_radius_m: 0.019,
        body_radius_m: 0.03,
        roll_rad: 0.3,
        surface: Surface::default(),
        mass: PartMass::Given { mass_kg: 0.06, cg_from_fore_m: None },
    };
    let rb = part_mass_properties(&Placed { station_m: 2.0, component: Component::TubeFinSet(t) });
    let (m1, d, q) = (0.01, 0.05, 0.02f64.powi(2) + 0.019f64.powi(2));
    let axial = 6.0 * (m1 * q / 2.0 + m1 * d * d);
    let across = 6.0 * (m1 * (3.0 * q + 0.01) / 12.0 + m1 * d * d / 2.0);
    assert!((rb.inertia_cg.m[(2, 2)] / axial - 1.0).abs() < 1e-13, "{} vs {axial}", rb.inertia_cg.m[(2, 2)]);
    assert!((rb.inertia_cg.m[(0, 0)] / across - 1.0).abs() < 1e-13);
    assert!((rb.inertia_cg.m[(1, 1)] / across - 1.0).abs() < 1e-13);
    assert!(rb.inertia_cg.m[(0, 1)].abs() < 1e-15 && (rb.cg_station_m - 2.05).abs() < 1e-15);
}

/// A free-form outline drawn as the trapezoid gives the trapezoid's mass properties: Green's
/// theorem and the three-point rule are both exact on it, so they agree to rounding (1e-13).
#[test]
fn analytic_free_form_fin_mass_matches_the_trapezoid() {
    let mass = PartMass::Material { density_kg_m3: RHO_FIN, wall_thickness_m: None };
    let trap = fins(mass);
    let mut free = trap.clone();
    free.planform = FinPlanform::FreeForm { points_m: vec![[0.0, 0.0], [M, S], [M + B, S], [A, 0.0]] };
    let a = part_mass_properties(&Placed { station_m: 1.0, component: Component::FinSet(trap) });
    let b = part_mass_properties(&Placed { station_m: 1.0, component: Component::FinSet(free) });
    assert!((a.mass_kg / b.mass_kg - 1.0).abs() < 1e-13);
    assert!((a.cg_station_m - b.cg_station_m).abs() < 1e-13);
    for i in 0..3 {
        assert!((a.inertia_cg.m[(i, i)] / b.inertia_cg.m[(i, i)] - 1.0).abs() < 1e-13, "axis {i}");
    }
}

/// A free-form outline that crosses itself, or does not start at the root's leading edge, is
/// refused with the field's path.
#[test]
fn regress_free_form_outline_errors_name_the_field() {
    let tube = BodyTube {
        length_m: 1.0,
        radius_m: R,
        surface: Surface::default(),
        mass: PartMass::Given { mass_kg: 1.0, cg_from_fore_m: None },
    };
    let with = |points: Vec<[f64; 2]>| {
        let mut f = fins(PartMass::Given { mass_kg: 0.1, cg_from_fore_m: None });
        f.planform = FinPlanform::FreeForm { points_m: points };
        Airframe::new(
            vec![
                Placed { station_m: 0.0, component: Component::BodyTube(tube) },
                Placed { station_m: 0.8, component: Component::FinSet(f) },
            ],
            None,
        )
        .map(|_| ())
        .map_err(|e| e.to_string())
    };
    let bow = with(vec![[0.0, 0.0], [0.1, 0.1], [0.0, 0.1], [0.1, 0.0]]).unwrap_err();
    assert!(bow.starts_with("components[1].points_m: the outline crosses itself"), "{bow}");
    let off = with(vec![[0.01, 0.0], [0.05, 0.1], [0.1, 0.0]]).unwrap_err();
    assert_eq!(off, "components[1].points_m[0]: must be the root's leading edge, [0, 0]");
    assert!(with(vec![[0.0, 0.0], [0.05, 0.1], [0.1, 0.0]]).is_ok());
}
