//! Air brakes: a drag device whose drag coefficient is a table against its deployment level and
//! the Mach number, replacing the rocket's own drag or adding to it while it is deployed, and
//! deployed by an open-loop schedule of level against time that a controller samples at its rate
//! (decision 0016, `docs/air-brakes.md`).
//!
//! The controller holds each sample until the next, so the level is piecewise constant: every
//! tick where it changes is a stop time of the flight (no kink inside a step), and the level is
//! constant over each integration interval. The axial force of a deployed brake is
//! −½ρ V A_b C_D(level, M) u_z, the rocket's axial drag law (ADR 0002) on the brake's own area
//! and coefficient (RocketPy 1.13.0 `Flight.u_dot_generalized`: `air_brakes_force =
//! -0.5 * rho * V² * reference_area * cd`, replacing the rocket's `R3` when
//! `override_rocket_drag`, added to it otherwise, only while `deployment_level > 0`).

/// Errors in an air brake's description.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum BrakeError {
    /// A field out of range or inconsistent.
    #[error("{field}: {reason}")]
    Invalid {
        /// The field at fault.
        field: String,
        /// Why.
        reason: String,
    },
}

fn invalid(field: impl Into<String>, reason: impl Into<String>) -> BrakeError {
    BrakeError::Invalid { field: field.into(), reason: reason.into() }
}

/// How a deployed brake's drag combines with the rocket's.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BrakeMode {
    /// The brake's C_D·A replaces the rocket's while deployed (the table then holds the drag of
    /// the whole rocket with its brakes out, as RocketPy's `override_rocket_drag`).
    Replace,
    /// The brake's C_D·A adds to the rocket's.
    Add,
}

/// How the drag table is read between its points.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BrakeInterpolation {
    /// Bilinear in the level × Mach grid, held constant beyond its edges: it reproduces the
    /// table at its own points.
    Bilinear,
    /// Shepard's inverse-distance weighting over every point of the table, weights d⁻³ in the
    /// (level, Mach) plane, the same weighting beyond the edges: RocketPy 1.13.0's default for a
    /// two-input `Function` (`ShepardNDPolation`, natural extrapolation), for a table that came
    /// from RocketPy and should fly as RocketPy flies it (decision 0016).
    Shepard,
}

/// Most controller ticks a schedule may span (a 100 Hz controller over about three hours): a
/// bound on the work and memory of precomputing the levels.
pub const MAX_TICKS: usize = 1_000_000;

/// One air brake: its drag table, its area and mode, and the levels its controller applies.
#[derive(Clone, Debug, PartialEq)]
pub struct AirBrakes {
    /// Name.
    pub name: String,
    /// Deployment levels of the table's rows, increasing.
    levels: Vec<f64>,
    /// Mach numbers of the table's columns, increasing.
    machs: Vec<f64>,
    /// C_D at (level i, Mach j), row-major.
    cd: Vec<f64>,
    /// Reference area of the coefficients, m².
    pub reference_area_m2: f64,
    /// Replace or add.
    pub mode: BrakeMode,
    /// How `cd` is read between its points.
    pub interpolation: BrakeInterpolation,
    /// The table's points, level by level: what Shepard's sum runs over.
    points: Points,
    /// (time s, level) at each controller tick where the applied level changes, increasing in
    /// time; the level is 0 before the first.
    steps: Vec<(f64, f64)>,
}

/// Checks that `v` is finite and strictly increasing, with at least one entry.
fn increasing(field: &str, v: &[f64]) -> Result<(), BrakeError> {
    if v.is_empty() {
        return Err(invalid(field, "needs at least one value"));
    }
    for (i, &x) in v.iter().enumerate() {
        if !x.is_finite() {
            return Err(invalid(format!("{field}[{i}]"), "must be finite"));
        }
        if i > 0 && x <= v[i - 1] {
            return Err(invalid(format!("{field}[{i}]"), "must increase"));
        }
    }
    Ok(())
}

/// The interval [i, i+1] of increasing `xs` holding `x` and the fraction along it, clamped to the
/// table's ends (constant beyond them); a one-entry axis is (0, 0).
#[inline]
fn bracket(xs: &[f64], x: f64) -> (usize, usize, f64) {
    let n = xs.len();
    if n == 1 || x <= xs[0] || x.is_nan() {
        return (0, 0, 0.0);
    }
    if x >= xs[n - 1] {
        return (n - 1, n - 1, 0.0);
    }
    let i = xs.partition_point(|&v| v <= x) - 1;
    (i, i + 1, (x - xs[i]) / (xs[i + 1] - xs[i]))
}

impl AirBrakes {
    /// An air brake from its drag table (`levels` × `machs`, `cd_rows[i][j]` at level i and Mach
    /// j), its reference area, its mode, and its schedule: (time s, level) points interpolated
    /// linearly and held beyond the ends, sampled by a controller at `rate_hz` from t = 0, each
    /// sample held until the next (a zero-order hold). With `clamp` the samples are clamped to
    /// [0, 1]; without it a level outside [0, 1] is an error.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        name: String,
        levels: Vec<f64>,
        machs: Vec<f64>,
        cd_rows: Vec<Vec<f64>>,
        reference_area_m2: f64,
        mode: BrakeMode,
        schedule: &[(f64, f64)],
        rate_hz: f64,
        clamp: bool,
    ) -> Result<Self, BrakeError> {
        increasing("levels", &levels)?;
        increasing("mach", &machs)?;
        if cd_rows.len() != levels.len() {
            return Err(invalid("cd", format!("has {} rows, one per level needs {}", cd_rows.len(), levels.len())));
        }
        let mut cd = Vec::with_capacity(levels.len() * machs.len());
        for (i, row) in cd_rows.iter().enumerate() {
            if row.len() != machs.len() {
                return Err(invalid(
                    format!("cd[{i}]"),
                    format!("has {} values, one per Mach needs {}", row.len(), machs.len()),
                ));
            }
            for (j, &c) in row.iter().enumerate() {
                if !(c.is_finite() && c >= 0.0) {
                    return Err(invalid(format!("cd[{i}][{j}]"), "must be finite and not negative"));
                }
                cd.push(c);
            }
        }
        if !(reference_area_m2 > 0.0 && reference_area_m2.is_finite()) {
            return Err(invalid("reference_area_m2", "must be positive and finite"));
        }
        if !(rate_hz > 0.0 && rate_hz.is_finite()) {
            return Err(invalid("controller_rate_hz", "must be positive and finite"));
        }
        // Each tick that changes the level is a stop of the integrator, as a thrust curve's knots
        // are: no closer than `motor::MIN_KNOT_SPACING_S`.
        if rate_hz * crate::motor::MIN_KNOT_SPACING_S > 1.0 {
            return Err(invalid(
                "controller_rate_hz",
                format!(
                    "must be at most {} Hz: its ticks would be closer than the integrator resolves",
                    1.0 / crate::motor::MIN_KNOT_SPACING_S
                ),
            ));
        }
        if schedule.is_empty() {
            return Err(invalid("schedule", "needs at least one point"));
        }
        for (k, &(t, l)) in schedule.iter().enumerate() {
            if !(t.is_finite() && t >= 0.0 && l.is_finite()) {
                return Err(invalid(format!("schedule[{k}]"), "time must be finite and not negative, level finite"));
            }
            if k > 0 && t <= schedule[k - 1].0 {
                return Err(invalid(format!("schedule[{k}]"), "times must increase"));
            }
            if !clamp && !(0.0..=1.0).contains(&l) {
                return Err(invalid(format!("schedule[{k}]"), format!("level {l} is outside [0, 1] and clamp is off")));
            }
        }
        // Ticks up to the first at or after the schedule's last point: the level is constant
        // from there on.
        let last_t = schedule[schedule.len() - 1].0;
        let ticks = (last_t * rate_hz).ceil() + 1.0;
        if !(ticks <= MAX_TICKS as f64) {
            return Err(invalid(
                "controller_rate_hz",
                format!("the schedule spans {ticks} ticks of the controller; at most {MAX_TICKS}"),
            ));
        }
        let times: Vec<f64> = schedule.iter().map(|p| p.0).collect();
        let mut steps = Vec::new();
        let mut current = 0.0;
        for k in 0..ticks as usize {
            let t = k as f64 / rate_hz;
            let (i, j, s) = bracket(&times, t);
            let raw = schedule[i].1 + s * (schedule[j].1 - schedule[i].1);
            let level = raw.clamp(0.0, 1.0);
            if level != current {
                steps.push((t, level));
                current = level;
            }
        }
        let points = Points::new(&levels, &machs, &cd);
        Ok(Self {
            name,
            levels,
            machs,
            cd,
            reference_area_m2,
            mode,
            interpolation: BrakeInterpolation::Bilinear,
            points,
            steps,
        })
    }

    /// The deployment level the controller applies at `t_s` (0 before its first change).
    #[inline]
    pub fn level_at(&self, t_s: f64) -> f64 {
        let k = self.steps.partition_point(|&(t, _)| t <= t_s);
        if k == 0 {
            0.0
        } else {
            self.steps[k - 1].1
        }
    }

    /// The times the applied level changes, s: stop times of the flight.
    pub fn change_times_s(&self) -> impl Iterator<Item = f64> + '_ {
        self.steps.iter().map(|s| s.0)
    }

    /// The same brake read by `interpolation`.
    pub fn with_interpolation(mut self, interpolation: BrakeInterpolation) -> Self {
        self.interpolation = interpolation;
        self
    }

    /// C_D at a deployment level and Mach number, by the brake's interpolation.
    #[inline]
    pub fn cd(&self, level: f64, mach: f64) -> f64 {
        match self.interpolation {
            BrakeInterpolation::Bilinear => self.bilinear(level, mach),
            BrakeInterpolation::Shepard => self.shepard(level, mach),
        }
    }

    /// Bilinear in the table, constant beyond its edges.
    #[inline]
    fn bilinear(&self, level: f64, mach: f64) -> f64 {
        let n = self.machs.len();
        let (i0, i1, u) = bracket(&self.levels, level);
        let (j0, j1, v) = bracket(&self.machs, mach);
        let at = |i: usize, j: usize| self.cd[i * n + j];
        let lo = at(i0, j0) + v * (at(i0, j1) - at(i0, j0));
        let hi = at(i1, j0) + v * (at(i1, j1) - at(i1, j0));
        lo + u * (hi - lo)
    }

    /// Shepard's weighting (Shepard 1968, power 3 on the distance): Σ wᵢ cᵢ / Σ wᵢ with
    /// wᵢ = dᵢ⁻³ over every point of the table, and the point's own value where the query falls on
    /// one (RocketPy 1.13.0 `ShepardNDPolation.evaluate`: `distances_sq ** (-1.5)`, an exact match
    /// returning its value). Every point weighs in, so it costs the table's size per call. The
    /// sums run in `LANES` fixed lanes without a branch (`shepard_sums`); a weight that is
    /// infinite (a query on a point, or within about 1e-103 of one) is caught after them.
    fn shepard(&self, level: f64, mach: f64) -> f64 {
        let p = &self.points;
        let (num, den) = shepard_sums(level, mach, p);
        let den_s = (den[0] + den[1]) + (den[2] + den[3]);
        if den_s.is_finite() {
            return ((num[0] + num[1]) + (num[2] + num[3])) / den_s;
        }
        // On a point, or so near one that its weight overflows: the nearest point's value.
        let d2 = |k: usize| (level - p.levels[k]) * (level - p.levels[k]) + (mach - p.machs[k]) * (mach - p.machs[k]);
        (0..p.cd.len()).fold((f64::INFINITY, 0.0), |best, k| if d2(k) < best.0 { (d2(k), p.cd[k]) } else { best }).1
    }
}

/// Lanes of Shepard's sums.
const LANES: usize = 4;

/// Shepard's numerator and denominator, lane by lane: lane q sums the points q, q + 4, q + 8, …
/// On x86-64, two lanes to an SSE2 instruction (part of the architecture's baseline): the square
/// roots and divisions are the sum's cost, and the compiler does not pair them itself. IEEE 754
/// rounds each lane's operations as the scalar ones, so both forms give the same bits.
#[cfg(target_arch = "x86_64")]
fn shepard_sums(level: f64, mach: f64, p: &Points) -> ([f64; LANES], [f64; LANES]) {
    use core::arch::x86_64::{
        _mm_add_pd, _mm_div_pd, _mm_mul_pd, _mm_set1_pd, _mm_set_pd, _mm_sqrt_pd, _mm_storeu_pd, _mm_sub_pd,
    };
    // SAFETY: SSE2 is in every x86-64 processor (the target's baseline), so its intrinsics
    // run anywhere this compiles; each store writes two f64 to a two-f64 slice (unaligned).
    unsafe {
        let (lq, mq, one) = (_mm_set1_pd(level), _mm_set1_pd(mach), _mm_set1_pd(1.0));
        let (mut num, mut den) = ([_mm_set1_pd(0.0); 2], [_mm_set1_pd(0.0); 2]);
        for ((l, m), c) in p.levels.chunks_exact(LANES).zip(p.machs.chunks_exact(LANES)).zip(p.cd.chunks_exact(LANES)) {
            for h in 0..2 {
                let (a, b) = (2 * h, 2 * h + 1);
                let dl = _mm_sub_pd(lq, _mm_set_pd(l[b], l[a]));
                let dm = _mm_sub_pd(mq, _mm_set_pd(m[b], m[a]));
                let d2 = _mm_add_pd(_mm_mul_pd(dl, dl), _mm_mul_pd(dm, dm));
                let w = _mm_div_pd(one, _mm_mul_pd(d2, _mm_sqrt_pd(d2)));
                num[h] = _mm_add_pd(num[h], _mm_mul_pd(w, _mm_set_pd(c[b], c[a])));
                den[h] = _mm_add_pd(den[h], w);
            }
        }
        let (mut n, mut d) = ([0.0; LANES], [0.0; LANES]);
        for h in 0..2 {
            let (nh, dh): (&mut [f64; 2], &mut [f64; 2]) = (
                (&mut n[2 * h..2 * h + 2]).try_into().expect("two"),
                (&mut d[2 * h..2 * h + 2]).try_into().expect("two"),
            );
            _mm_storeu_pd(nh.as_mut_ptr(), num[h]);
            _mm_storeu_pd(dh.as_mut_ptr(), den[h]);
        }
        (n, d)
    }
}

/// Shepard's numerator and denominator, lane by lane, as the x86-64 form sums them.
#[cfg(any(test, not(target_arch = "x86_64")))]
fn shepard_sums_scalar(level: f64, mach: f64, p: &Points) -> ([f64; LANES], [f64; LANES]) {
    let (mut num, mut den) = ([0.0; LANES], [0.0; LANES]);
    for ((l, m), c) in p.levels.chunks_exact(LANES).zip(p.machs.chunks_exact(LANES)).zip(p.cd.chunks_exact(LANES)) {
        for q in 0..LANES {
            let (dl, dm) = (level - l[q], mach - m[q]);
            let d2 = dl * dl + dm * dm;
            let w = 1.0 / (d2 * d2.sqrt());
            num[q] += w * c[q];
            den[q] += w;
        }
    }
    (num, den)
}

#[cfg(not(target_arch = "x86_64"))]
use shepard_sums_scalar as shepard_sums;

/// A table's points for Shepard's sum, as three columns padded to a multiple of `LANES` with
/// points at an infinite level, whose weight is exactly 0 and which so add nothing.
#[derive(Clone, Debug, PartialEq)]
struct Points {
    levels: Vec<f64>,
    machs: Vec<f64>,
    cd: Vec<f64>,
}

impl Points {
    fn new(levels: &[f64], machs: &[f64], cd: &[f64]) -> Self {
        let n = cd.len().div_ceil(LANES) * LANES;
        let mut p = Points { levels: Vec::with_capacity(n), machs: Vec::with_capacity(n), cd: Vec::with_capacity(n) };
        for (k, &c) in cd.iter().enumerate() {
            p.levels.push(levels[k / machs.len()]);
            p.machs.push(machs[k % machs.len()]);
            p.cd.push(c);
        }
        while p.cd.len() < n {
            p.levels.push(f64::INFINITY);
            p.machs.push(0.0);
            p.cd.push(0.0);
        }
        p
    }
}

/// The axial force −½ρ (C_D A) V u_z, N (ADR 0002's law on the braked drag area).
#[inline]
pub fn axial_force_n(rho_kg_m3: f64, cd_area_m2: f64, speed_m_s: f64, axial_airspeed_m_s: f64) -> f64 {
    -0.5 * rho_kg_m3 * cd_area_m2 * speed_m_s * axial_airspeed_m_s
}

/// The axial drag area C_D·A (m²) the rocket flies at Mach `mach` with the brakes at `levels`
/// (one per brake), given the rocket's own `rocket_m2`: each deployed brake, in order, replaces
/// or adds to what is there (RocketPy 1.13.0's order of the same loop). Out of line, and marked
/// cold: most flights have no brakes, and the derivative's hot path should not carry their code.
#[cold]
#[inline(never)]
pub fn drag_area_m2(brakes: &[AirBrakes], levels: &[f64], mach: f64, rocket_m2: f64) -> f64 {
    let mut a = rocket_m2;
    for (b, &l) in brakes.iter().zip(levels) {
        if l > 0.0 {
            let own = b.reference_area_m2 * b.cd(l, mach);
            a = match b.mode {
                BrakeMode::Replace => own,
                BrakeMode::Add => a + own,
            };
        }
    }
    a
}

#[cfg(test)]
mod tests {
    use super::*;

    fn brake(schedule: &[(f64, f64)], rate: f64) -> AirBrakes {
        AirBrakes::new(
            "b".into(),
            vec![0.0, 1.0],
            vec![0.5, 1.0],
            vec![vec![0.4, 0.6], vec![1.0, 1.4]],
            0.01,
            BrakeMode::Add,
            schedule,
            rate,
            true,
        )
        .unwrap()
    }

    /// Bilinear interpolation gives the corners exactly and their mean at the centre, and holds
    /// the edges beyond the table.
    #[test]
    fn analytic_bilinear_table_and_edges() {
        let b = brake(&[(0.0, 0.0)], 10.0);
        assert_eq!(b.cd(0.0, 0.5), 0.4);
        assert_eq!(b.cd(1.0, 1.0), 1.4);
        // Centre: the mean of the four corners, (0.4 + 0.6 + 1.0 + 1.4)/4 = 0.85, to rounding.
        assert!((b.cd(0.5, 0.75) - 0.85).abs() < 1e-15);
        // Held beyond the Mach range and the level range.
        assert_eq!(b.cd(0.0, 0.1), 0.4);
        assert_eq!(b.cd(1.0, 3.0), 1.4);
        assert_eq!(b.cd(2.0, 1.0), 1.4);
    }

    /// Shepard's weighting on the same 2 × 2 table: each corner exactly, the corners' mean at
    /// the centre (equal distances), and off-centre the weighted mean worked by hand.
    #[test]
    fn analytic_shepard_weights() {
        let b = brake(&[(0.0, 0.0)], 10.0).with_interpolation(BrakeInterpolation::Shepard);
        assert_eq!(b.cd(0.0, 0.5), 0.4);
        assert_eq!(b.cd(1.0, 1.0), 1.4);
        assert!((b.cd(0.5, 0.75) - 0.85).abs() < 1e-15);
        // At (0.25, 0.5): d = 0.25, √0.3125, 0.75, √0.8125 to the corners 0.4, 0.6, 1.0, 1.4;
        // w = d⁻³ = 64, 5.72433, 2.37037, 1.36542; Σwc/Σw = 0.453533 (bilinear: 0.55). The
        // tolerance is the six figures the hand sum carries.
        assert!((b.cd(0.25, 0.5) - 0.453533).abs() < 1e-6, "{}", b.cd(0.25, 0.5));
        // Beyond the table the same weights extrapolate: at level 2, Mach 0.5 (d = 2, √4.25, 1,
        // √1.25 to the corners) the mean is 1.08470, drawn above the edge's 1.0 by the corner 1.4, where
        // bilinear holds 1.0.
        assert!((b.cd(2.0, 0.5) - 1.084701).abs() < 1e-6, "{}", b.cd(2.0, 0.5));
        // A query a hair from a point (d⁻³ overflows) is that point's value, not NaN.
        assert_eq!(b.cd(1e-110, 0.5), 0.4);
    }

    /// The SSE2 sums and the scalar ones give the same bits: over a 7 × 9 table (63 points, so a
    /// padded last chunk) at 10,000 queries inside and around it.
    #[test]
    fn regress_shepard_vector_and_scalar_sums_agree_bit_for_bit() {
        let levels: Vec<f64> = (0..7).map(|i| i as f64 / 6.0).collect();
        let machs: Vec<f64> = (0..9).map(|j| 0.1 + 0.125 * j as f64).collect();
        let cd: Vec<f64> = (0..63).map(|k| 0.5 + 0.37 * ((k * 7919) % 101) as f64 / 101.0).collect();
        let p = Points::new(&levels, &machs, &cd);
        assert_eq!(p.cd.len(), 64);
        let mut x = 0.123_456_789_f64;
        for _ in 0..10_000 {
            // A fixed sequence covering level −0.2..1.2 and Mach 0..1.3.
            x = (x * 997.0 + 0.412_345_67).fract();
            let (l, m) = (-0.2 + 1.4 * x, 1.3 * (x * 7.0).fract());
            assert_eq!(shepard_sums(l, m, &p), shepard_sums_scalar(l, m, &p), "level {l}, Mach {m}");
        }
    }

    /// A ramp from 0 at 1 s to 1 at 2 s sampled at 10 Hz: the level at each tick is the ramp's,
    /// held to the next tick; clamped above 1 and 0 before the ramp.
    #[test]
    fn analytic_schedule_is_a_zero_order_hold_of_the_ramp() {
        let b = brake(&[(1.0, 0.0), (2.0, 1.0), (3.0, 1.5)], 10.0);
        assert_eq!(b.level_at(0.5), 0.0);
        assert_eq!(b.level_at(1.0), 0.0);
        // Tick 1.1 s: (1.1 − 1)/1 = 0.1, to the rounding of 11/10.
        assert!((b.level_at(1.1) - 0.1).abs() < 1e-12);
        assert!((b.level_at(1.149) - 0.1).abs() < 1e-12, "held until the next tick");
        assert!((b.level_at(1.55) - 0.5).abs() < 1e-12);
        // Above 2 s the ramp goes on to 1.5 and is clamped to 1.
        assert_eq!(b.level_at(2.5), 1.0);
        assert_eq!(b.level_at(100.0), 1.0);
        // Only the ticks where the level changes are stop times: 1.1 s to 2.0 s.
        let changes: Vec<f64> = b.change_times_s().collect();
        assert_eq!(changes.len(), 10);
        assert!((changes[0] - 1.1).abs() < 1e-12 && (changes[9] - 2.0).abs() < 1e-12);
    }

    /// Replace takes the brake's area alone; add sums; a retracted brake changes nothing.
    #[test]
    fn analytic_replace_and_add() {
        let mut b = brake(&[(0.0, 1.0)], 10.0);
        let rocket = 0.02 * 0.5;
        assert_eq!(drag_area_m2(std::slice::from_ref(&b), &[0.0], 0.5, rocket), rocket);
        assert_eq!(drag_area_m2(std::slice::from_ref(&b), &[1.0], 0.5, rocket), rocket + 0.01 * 1.0);
        b.mode = BrakeMode::Replace;
        assert_eq!(drag_area_m2(std::slice::from_ref(&b), &[1.0], 0.5, rocket), 0.01 * 1.0);
    }

    #[test]
    fn regress_bad_descriptions_name_the_field() {
        let e = AirBrakes::new(
            "b".into(),
            vec![0.0, 0.0],
            vec![0.5],
            vec![vec![0.4], vec![0.5]],
            0.01,
            BrakeMode::Add,
            &[(0.0, 0.0)],
            10.0,
            true,
        )
        .unwrap_err();
        assert_eq!(e.to_string(), "levels[1]: must increase");
        let e = AirBrakes::new(
            "b".into(),
            vec![0.0],
            vec![0.5],
            vec![vec![0.4]],
            0.01,
            BrakeMode::Add,
            &[(0.0, 1.2)],
            10.0,
            false,
        )
        .unwrap_err();
        assert!(e.to_string().starts_with("schedule[0]: level 1.2 is outside"), "{e}");
        let e = AirBrakes::new(
            "b".into(),
            vec![0.0],
            vec![0.5],
            vec![vec![0.4]],
            0.01,
            BrakeMode::Add,
            &[(0.0, 0.0), (1e9, 1.0)],
            1000.0,
            true,
        )
        .unwrap_err();
        assert!(e.to_string().starts_with("controller_rate_hz: the schedule spans"), "{e}");
    }
}
