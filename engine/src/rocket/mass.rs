//! The airframe's mass properties: bodies of revolution by slices, fin sets from their
//! planforms, guides and point masses as points, assembled with the parallel-axis term
//! (docs/rocket-and-aerodynamics.md, ADR 0008).

use super::nose::nose_radius_and_slope;
use super::{Component, FinSet, PartMass, Placed};
use crate::frames::{Body, Mat3, Vec3};
use crate::mass::RigidBody;
use core::f64::consts::PI;
use nalgebra::{Matrix3, Vector3};

/// A solid nose cone's volume, m³, by the slices' quadrature.
pub(super) fn solid_volume(shape: super::NoseShape, length: f64, base_radius: f64) -> f64 {
    revolution(|x| nose_radius_and_slope(shape, length, base_radius, x), length, Wall::Solid, true).mass
}

/// How a body of revolution's mass is spread.
#[derive(Clone, Copy, Debug)]
pub(super) enum Wall {
    /// Solid, unit density.
    Solid,
    /// A shell of this thickness along the outer surface's normal, unit density.
    Thick(f64),
    /// A thin surface of unit areal density.
    Surface,
}

/// A distribution's moments along its length x from the forward end (per unit density).
pub(super) struct AxialMoments {
    pub(super) mass: f64,
    pub(super) x_c: f64,
    pub(super) axial: f64,
    pub(super) transverse_c: f64,
}

/// The ten-point Gauss–Legendre rule on [−1, 1]: the positive half of its symmetric nodes with
/// their weights (Abramowitz & Stegun 1964, table 25.4, to the nearest double). It integrates
/// polynomials of degree 19 exactly (`analytic_gauss_legendre_table_is_exact_to_degree_19`).
pub(super) const GAUSS_LEGENDRE_10: [(f64, f64); 5] = [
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
pub(super) fn revolution<F: Fn(f64) -> (f64, f64)>(profile: F, length: f64, wall: Wall, graded: bool) -> AxialMoments {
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
pub(super) fn slice(wall: Wall, ro: f64, slope: f64) -> (f64, f64, f64) {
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
pub(super) struct SliceSums {
    m0: f64,
    m1: f64,
    m2: f64,
    ja: f64,
    jt: f64,
}

impl SliceSums {
    /// Adds a slice at `x` with quadrature weight `w` (dx/du included).
    pub(super) fn add(&mut self, w: f64, x: f64, (lambda, mu_a, mu_t): (f64, f64, f64)) {
        self.m0 += w * lambda;
        self.m1 += w * lambda * x;
        self.m2 += w * lambda * x * x;
        self.ja += w * mu_a;
        self.jt += w * mu_t;
    }

    /// The moments, the transverse inertia carried to the centroid (parallel-axis theorem).
    pub(super) fn moments(&self, length: f64) -> AxialMoments {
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
pub(super) fn wall_opening<G: Fn(f64) -> f64>(gap: G, cuts: &[f64]) -> Option<f64> {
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
pub(super) fn revolution_part<F: Fn(f64) -> (f64, f64)>(
    station_m: f64,
    profile: F,
    length: f64,
    mass: &PartMass,
    graded: bool,
) -> RigidBody {
    revolution_part_mirrored(station_m, profile, length, mass, graded, false)
}

/// `revolution_part` with the profile given from the aft end when `mirrored` (a shrinking
/// transition's tip is at its aft end): the centroid is mirrored, the inertias are not changed.
fn revolution_part_mirrored<F: Fn(f64) -> (f64, f64)>(
    station_m: f64,
    profile: F,
    length: f64,
    mass: &PartMass,
    graded: bool,
    mirrored: bool,
) -> RigidBody {
    let (wall, density, given) = match *mass {
        PartMass::Given { mass_kg, cg_from_fore_m } => (Wall::Surface, None, Some((mass_kg, cg_from_fore_m))),
        PartMass::Material { density_kg_m3, wall_thickness_m } => {
            (wall_thickness_m.map_or(Wall::Solid, Wall::Thick), Some(density_kg_m3), None)
        }
    };
    let mut am = revolution(profile, length, wall, graded);
    if mirrored {
        am.x_c = length - am.x_c;
    }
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

/// A shaped transition's solid volume, m³.
pub(super) fn shaped_transition_volume(t: &super::Transition) -> f64 {
    let (small, big) = (t.fore_radius_m.min(t.aft_radius_m), t.fore_radius_m.max(t.aft_radius_m));
    let profile = |xi: f64| {
        let (r, slope) = nose_radius_and_slope(t.shape, t.length_m, big - small, xi);
        (small + r, slope)
    };
    revolution(profile, t.length_m, Wall::Solid, true).mass
}

/// A shaped transition's rigid body: its profile is the nose shape of base |r_aft − r_fore|
/// standing on the smaller radius, its tip at the smaller end (Niskanen 2013, appendix A,
/// unclipped transitions), integrated from that end on the nose cone's graded panels.
fn shaped_transition_part(station_m: f64, t: &super::Transition) -> RigidBody {
    let (small, big) = (t.fore_radius_m.min(t.aft_radius_m), t.fore_radius_m.max(t.aft_radius_m));
    let delta = big - small;
    let profile = |xi: f64| {
        let (r, slope) = nose_radius_and_slope(t.shape, t.length_m, delta, xi);
        (small + r, slope)
    };
    revolution_part_mirrored(station_m, profile, t.length_m, &t.mass, true, t.aft_radius_m < t.fore_radius_m)
}

/// A fin set's rigid body: n flat plates, the planform's moments by a three-point
/// Gauss–Legendre rule across the span (exact: the integrands are cubic in the span
/// coordinate), plate thickness neglected in the inertia. The inertia is about the point on
/// the axis at the set's axial centroid, which is its centre of mass for n ≥ 2.
pub(super) fn fin_part(station_m: f64, f: &FinSet) -> RigidBody {
    let r = f.body_radius_m;
    let n = f.count as usize;
    // Planform moments of one fin, unit areal density: η across the span from the root, ρ = r + η
    // from the axis, ξ aft of the root's leading edge; the chord runs from ξ_le to ξ_te.
    let (mut area, mut i_rho, mut i_rho2, mut i_xi, mut i_xi2, mut i_rho_xi) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    match &f.planform {
        super::FinPlanform::Trapezoidal { root_chord_m: a, tip_chord_m: b, span_m: s, sweep_m: m } => {
            let (a, b, s, m) = (*a, *b, *s, *m);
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
        }
        // The other outlines from their exact area moments, with ρ = r + y.
        other => {
            let am = other.area_moments();
            area = am.area;
            i_rho = r * am.area + am.y;
            i_rho2 = r * r * am.area + 2.0 * r * am.y + am.yy;
            i_xi = am.x;
            i_xi2 = am.xx;
            i_rho_xi = r * am.x + am.xy;
        }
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
        let phi = f.roll_rad + 2.0 * PI * k as f64 / n as f64;
        let e_r = Vector3::new(phi.cos(), phi.sin(), 0.0);
        second += e_r * e_r.transpose() * i_rho2
            + e_z * e_z.transpose() * j_zz
            + (e_r * e_z.transpose() + e_z * e_r.transpose()) * j_rz;
    }
    let inertia = (Matrix3::identity() * second.trace() - second) * density;
    RigidBody { mass_kg, cg_station_m: station_m + xi_cg, inertia_cg: Mat3::from_raw(inertia) }
}

/// A tube fin set's rigid body: n annular tubes of length L, each on its own axis at
/// r_body + r_o from the rocket's, with an annulus's m (r_o² + r_i²)/2 about that axis and
/// m (3 (r_o² + r_i²) + L²)/12 across it, carried to the rocket's axis by the parallel-axis term.
fn tube_fin_part(station_m: f64, t: &super::TubeFinSet) -> RigidBody {
    let n = t.count as usize;
    let (ro, ri, l) = (t.outer_radius_m, t.inner_radius_m, t.length_m);
    let volume = PI * (ro * ro - ri * ri) * l * n as f64;
    let (mass_kg, x_cg) = match t.mass {
        PartMass::Material { density_kg_m3, .. } => (density_kg_m3 * volume, l / 2.0),
        PartMass::Given { mass_kg, cg_from_fore_m } => (mass_kg, cg_from_fore_m.unwrap_or(l / 2.0)),
    };
    let m1 = mass_kg / n as f64;
    let (axial, transverse) = (m1 * (ro * ro + ri * ri) / 2.0, m1 * (3.0 * (ro * ro + ri * ri) + l * l) / 12.0);
    let d = t.body_radius_m + ro;
    let mut inertia = Mat3::<Body>::zeros();
    for k in 0..n {
        let phi = t.roll_rad + 2.0 * PI * k as f64 / n as f64;
        let offset = Vec3::<Body>::new(d * phi.cos(), d * phi.sin(), 0.0);
        inertia = inertia + Mat3::diag(transverse, transverse, axial) + Mat3::steiner(m1, &offset);
    }
    RigidBody { mass_kg, cg_station_m: station_m + x_cg, inertia_cg: inertia }
}

pub(super) fn point_part(station_m: f64, mass_kg: f64) -> RigidBody {
    RigidBody { mass_kg, cg_station_m: station_m, inertia_cg: Mat3::zeros() }
}

pub(super) fn part_mass_properties(p: &Placed) -> RigidBody {
    let s = p.station_m;
    match &p.component {
        Component::NoseCone(n) => revolution_part(
            s,
            |x| nose_radius_and_slope(n.shape, n.length_m, n.base_radius_m, x),
            n.length_m,
            &n.mass,
            true,
        ),
        Component::BodyTube(t) => revolution_part(s, |_| (t.radius_m, 0.0), t.length_m, &t.mass, false),
        Component::Transition(t) if t.shape != super::NoseShape::Conical => shaped_transition_part(s, t),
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
        Component::FinSet(f) => fin_part(s, f),
        Component::TubeFinSet(t) => tube_fin_part(s, t),
        // Guides sit on the body's surface; their offset from the axis is neglected (a 10 g
        // button 7 cm off the axis adds 5e-5 kg·m²), so they are points at their middle.
        Component::RailButton(b) => point_part(s + b.outer_diameter_m / 2.0, b.mass_kg),
        Component::LaunchLug(l) => point_part(s + l.length_m / 2.0, l.mass_kg),
        Component::PointMass(m) => point_part(s, m.mass_kg),
    }
}

/// Parts assembled: total mass, mass-weighted centre and each inertia carried to it with the
/// parallel-axis (Steiner) term m (|d|² 1 − d dᵀ).
pub(super) fn assemble(parts: &[RigidBody]) -> RigidBody {
    let mass: f64 = parts.iter().map(|p| p.mass_kg).sum();
    let cg = if mass > 0.0 { parts.iter().map(|p| p.mass_kg * p.cg_station_m).sum::<f64>() / mass } else { 0.0 };
    let inertia = parts.iter().fold(Mat3::zeros(), |acc, p| {
        let d = Vec3::<Body>::new(0.0, 0.0, -(p.cg_station_m - cg));
        acc + p.inertia_cg + Mat3::steiner(p.mass_kg, &d)
    });
    RigidBody { mass_kg: mass, cg_station_m: cg, inertia_cg: inertia }
}
