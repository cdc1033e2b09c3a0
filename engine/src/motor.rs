//! Motors: a thrust curve, the propellant's mass, centre of mass and inertia as it burns, the
//! dry parts, the nozzle exit; the RASP `.eng` format; RocketPy's solid-motor grain model.
//!
//! Times are from ignition. Axial positions along the motor are metres forward of the nozzle
//! exit plane. Mass flow is ṁ = −F/c with c = total impulse / propellant mass, so the
//! propellant left at t is m_p0 (1 − I(t)/I_total) with I(t) the impulse delivered by t.
//!
//! The model and its sources are described in `docs/motors.md`; the choice of a constant
//! effective exhaust velocity with RocketPy's BATES grains is decision 0007.

use std::f64::consts::PI;

use crate::cursor::Cursor;

/// Errors in a motor description or a motor file.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum MotorError {
    /// A field that is out of range or inconsistent.
    #[error("{field}: {reason}")]
    Invalid {
        /// The field at fault (a path like `thrust_curve[3]`).
        field: String,
        /// Why.
        reason: String,
    },
    /// A line of a `.eng` file that does not parse.
    #[error("line {line}: {reason}")]
    Eng {
        /// 1-based line number.
        line: usize,
        /// Why.
        reason: String,
    },
}

fn invalid(field: impl Into<String>, reason: impl Into<String>) -> MotorError {
    MotorError::Invalid { field: field.into(), reason: reason.into() }
}

/// The least time between two points of a thrust curve, s: above the integrator's sliver,
/// 1e-10·(t + 1) s, for any t below 10^4 s, and a thousandth of the finest spacing in 46
/// published `.eng` curves (1 ms).
pub const MIN_KNOT_SPACING_S: f64 = 1e-6;

/// A thrust curve: thrust (N) against time from ignition (s), linear between its points, zero
/// before the first and after the last.
#[derive(Clone, Debug, PartialEq)]
pub struct ThrustCurve {
    /// Knot times, s, strictly increasing from 0.
    t_s: Vec<f64>,
    /// Thrust at each knot, N.
    f_n: Vec<f64>,
    /// Impulse delivered from ignition to each knot, N·s (the trapezoid sums, which are the
    /// exact integral of a piecewise-linear curve).
    impulse_ns: Vec<f64>,
    /// Half of each interval's slope, (F_{i+1} − F_i)/(2 (t_{i+1} − t_i)), N/s: the impulse
    /// inside an interval then needs no division (and gives the same bits as dividing there).
    half_slope: Vec<f64>,
    /// 1 / total impulse, 1/(N·s) (zero for a curve of no impulse): the fraction burnt is a
    /// product, not a division, at every mass evaluation.
    inv_total_ns: f64,
    /// What clipping the negative samples removed (decision 0015).
    clipped: Clipped,
}

/// The negative part of a measured curve, clipped away when the curve was built: how many
/// samples were below zero, and the impulse of the curve's part below zero, N·s (positive).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Clipped {
    /// Samples whose thrust was below zero.
    pub samples: usize,
    /// |∫ min(F, 0) dt| of the curve as given, N·s.
    pub impulse_ns: f64,
}

impl ThrustCurve {
    /// From (t, F) points with t strictly increasing from t ≥ 0. A curve whose first point is not
    /// at t = 0 gets a (0, 0) point first (the RASP practice).
    ///
    /// Thrust below zero (a test stand's noise around its zero at ignition and tail-off) is
    /// clipped: the curve flown is max(F(t), 0) of the linear curve through the points, with its
    /// zero crossings added as knots, so that it stays piecewise linear with a knot at every
    /// kink. The force is then RocketPy's, which flies max(thrust, 0) (`Flight.u_dot_generalized`,
    /// `net_thrust = max(thrust + pressure_thrust, 0)`); the impulse and the mass flow are of the
    /// clipped curve, where RocketPy integrates the signed one (decision 0015). [`Clipped`] says
    /// how much was removed.
    ///
    /// The (0, 0) point is what both RocketPy (`Motor.import_eng` starts its point list with
    /// `[0, 0]`) and OpenRocket (`AbstractMotorLoader.finalizeThrustCurve`) add to a RASP curve:
    /// the thrust rises linearly from ignition to the first tabulated point. A curve that does
    /// start at t = 0 is kept as given, even with a non-zero first thrust.
    pub fn new(points: Vec<(f64, f64)>) -> Result<Self, MotorError> {
        for (i, &(t, f)) in points.iter().enumerate() {
            if !t.is_finite() || !f.is_finite() {
                return Err(invalid(format!("thrust_curve[{i}]"), "time and thrust must be finite"));
            }
            if t < 0.0 {
                return Err(invalid(format!("thrust_curve[{i}]"), format!("time {t} s is negative")));
            }
            if i > 0 && t <= points[i - 1].0 {
                return Err(invalid(
                    format!("thrust_curve[{i}]"),
                    format!("time {t} s is not after the previous point's {} s", points[i - 1].0),
                ));
            }
            // Each knot is a stop time of the integrator: knots closer than it resolves would
            // leave intervals it can only step over (ode's sliver is 1e-10·(t + 1) s).
            let prev = if i > 0 { points[i - 1].0 } else { 0.0 };
            if t > prev && t - prev < MIN_KNOT_SPACING_S {
                return Err(invalid(
                    format!("thrust_curve[{i}]"),
                    format!(
                        "time {t} s is less than {MIN_KNOT_SPACING_S} s after the previous point's {prev} s: closer than the integrator resolves"
                    ),
                ));
            }
        }
        let prepend = points.first().is_some_and(|&(t, _)| t > 0.0);
        if points.len() + usize::from(prepend) < 2 {
            return Err(invalid("thrust_curve", "needs at least two points (after a (0, 0) start is added)"));
        }
        let mut given: Vec<(f64, f64)> = Vec::with_capacity(points.len() + 1);
        if prepend {
            given.push((0.0, 0.0));
        }
        given.extend(points);
        let (t_s, f_n, clipped) = clip_negative(&given);
        let n = t_s.len();
        let mut impulse_ns = Vec::with_capacity(n);
        impulse_ns.push(0.0);
        for i in 1..n {
            // Trapezoid rule: exact for a curve that is linear between knots.
            let piece = 0.5 * (f_n[i - 1] + f_n[i]) * (t_s[i] - t_s[i - 1]);
            impulse_ns.push(impulse_ns[i - 1] + piece);
        }
        let half_slope = (0..n - 1).map(|i| 0.5 * ((f_n[i + 1] - f_n[i]) / (t_s[i + 1] - t_s[i]))).collect();
        let total = impulse_ns[n - 1];
        let inv_total_ns = if total > 0.0 { 1.0 / total } else { 0.0 };
        Ok(Self { t_s, f_n, impulse_ns, half_slope, inv_total_ns, clipped })
    }

    /// What clipping the curve's negative samples removed (none for a curve without any).
    pub fn clipped(&self) -> Clipped {
        self.clipped
    }

    /// The index i of the knot interval [t_i, t_{i+1}] holding `t_s` (clamped to the first and
    /// last interval), by binary search.
    fn interval(&self, t_s: f64) -> usize {
        // The number of knots at or before t, minus one, is the left knot of t's interval.
        let k = self.t_s.partition_point(|&x| x <= t_s);
        k.saturating_sub(1).min(self.t_s.len() - 2)
    }

    /// Thrust at `t_s` after ignition.
    pub fn thrust_n(&self, t_s: f64) -> f64 {
        if !(0.0..=self.burn_time_s()).contains(&t_s) {
            return 0.0;
        }
        self.thrust_in(self.interval(t_s), t_s)
    }

    /// `thrust_n` with a flight's cursor into the knots (`crate::cursor`): the same value, the
    /// interval searched from the last one found.
    #[inline]
    pub(crate) fn thrust_n_from(&self, t_s: f64, cursor: &Cursor) -> f64 {
        if !(0.0..=self.burn_time_s()).contains(&t_s) {
            return 0.0;
        }
        // `segment` is `interval`'s clamp(#{t_k ≤ t}, 1, n − 1) − 1 (n ≥ 2 knots).
        self.thrust_in(crate::cursor::segment(&self.t_s, t_s, cursor), t_s)
    }

    /// The linear curve in knot interval `i` at `t_s`.
    #[inline]
    fn thrust_in(&self, i: usize, t_s: f64) -> f64 {
        let (t0, t1) = (self.t_s[i], self.t_s[i + 1]);
        let w = (t_s - t0) / (t1 - t0);
        self.f_n[i] + w * (self.f_n[i + 1] - self.f_n[i])
    }

    /// Impulse delivered from ignition to `t_s` (the exact integral of the linear curve), N·s.
    pub fn impulse_ns(&self, t_s: f64) -> f64 {
        if t_s <= 0.0 {
            return 0.0;
        }
        if t_s >= self.burn_time_s() {
            return self.total_impulse_ns();
        }
        if t_s.is_nan() {
            return f64::NAN;
        }
        let i = self.interval(t_s);
        let dt = t_s - self.t_s[i];
        // ∫ (F_i + slope·τ) dτ from 0 to dt.
        self.impulse_ns[i] + dt * (self.f_n[i] + self.half_slope[i] * dt)
    }

    /// Total impulse, N·s.
    pub fn total_impulse_ns(&self) -> f64 {
        self.impulse_ns[self.impulse_ns.len() - 1]
    }

    /// Burn time: the last point's time, s.
    pub fn burn_time_s(&self) -> f64 {
        self.t_s[self.t_s.len() - 1]
    }

    /// Knot interval i's impulse delivered at its start (N·s), thrust there (N) and half the
    /// thrust's slope over it (N/s): `impulse_ns(knots_s()[i])`, `thrusts_n()[i]` and
    /// 0.5 (F_{i+1} − F_i)/(t_{i+1} − t_i) bit for bit, read from the curve's own sums
    /// (`impulse_ns` at a knot adds 0 · (…) to the same sum; the first knot is 0 s, where both
    /// give the sum's 0).
    #[inline]
    pub(crate) fn knot_interval(&self, i: usize) -> (f64, f64, f64) {
        (self.impulse_ns[i], self.f_n[i], self.half_slope[i])
    }

    /// The curve's knot times (every point), s, increasing.
    pub fn knots_s(&self) -> &[f64] {
        &self.t_s
    }

    /// The thrust at each knot, N, in the order of [`ThrustCurve::knots_s`].
    pub fn thrusts_n(&self) -> &[f64] {
        &self.f_n
    }
}

/// max(F(t), 0) of the linear curve through `points` (times increasing): each negative thrust
/// raised to zero and each sign change's zero crossing added as a knot, so that the result is
/// again linear between knots; with the samples clipped and the impulse of the part below zero.
fn clip_negative(points: &[(f64, f64)]) -> (Vec<f64>, Vec<f64>, Clipped) {
    let mut t_s = Vec::with_capacity(points.len());
    let mut f_n = Vec::with_capacity(points.len());
    let mut clipped = Clipped::default();
    for (i, &(t, f)) in points.iter().enumerate() {
        if i > 0 {
            let (t0, f0) = points[i - 1];
            let dt = t - t0;
            if f0 <= 0.0 && f <= 0.0 {
                clipped.impulse_ns -= 0.5 * (f0 + f) * dt;
            } else if f0 < 0.0 || f < 0.0 {
                // The line crosses zero at t0 + dt·f0/(f0 − f); the part below zero is the
                // triangle on that side.
                let tc = t0 + dt * (f0 / (f0 - f));
                let below = if f0 < 0.0 { (f0, tc - t0) } else { (f, t - tc) };
                clipped.impulse_ns -= 0.5 * below.0 * below.1;
                // A crossing closer to a sample than the integrator resolves is not a knot of its
                // own: the kink it leaves inside an interval that short moves the impulse by less
                // than F·1e-6 s.
                if tc - t0 >= MIN_KNOT_SPACING_S && t - tc >= MIN_KNOT_SPACING_S {
                    t_s.push(tc);
                    f_n.push(0.0);
                }
            }
        }
        if f < 0.0 {
            clipped.samples += 1;
        }
        t_s.push(t);
        f_n.push(f.max(0.0));
    }
    (t_s, f_n, clipped)
}

/// How the propellant is laid out.
#[derive(Clone, Debug, PartialEq)]
pub enum Propellant {
    /// A uniform solid cylinder of propellant (what a `.eng` file's masses support): its mass
    /// falls with the impulse, its centre stays at `cg_m`, and its inertia is a solid cylinder's
    /// of the current mass with the given length and radius.
    Lumped {
        /// Initial propellant mass, kg.
        mass_kg: f64,
        /// Its centre of mass, m forward of the nozzle exit.
        cg_m: f64,
        /// Cylinder length, m.
        length_m: f64,
        /// Cylinder radius, m.
        radius_m: f64,
    },
    /// RocketPy's `SolidMotor` grains (RocketPy 1.13.0 `SolidMotor`: BATES grains burning on
    /// the inner surface and both ends, regressing at one rate).
    Grains(Grains),
    /// The propellant's mass, centre and inertia against time, as tabulated for a hybrid or
    /// liquid motor whose propellant does not burn away in proportion to the impulse (decision
    /// 0015): the mass flow is the table's, not −F/c. Boxed, so that the enum stays the size of
    /// the other layouts and matching on it stays a tag test in the derivative's mass sums.
    Table(Box<PropellantTable>),
}

impl Propellant {
    /// The propellant's mass at ignition, kg.
    pub fn initial_mass_kg(&self) -> f64 {
        match self {
            Propellant::Lumped { mass_kg, .. } => *mass_kg,
            Propellant::Grains(g) => g.initial_mass_kg(),
            Propellant::Table(t) => t.mass_kg[0],
        }
    }

    /// Centre of the propellant's mass at ignition, m forward of the nozzle exit (fixed for a
    /// lumped or grain propellant; a table's moves, [`PropellantTable::at`]).
    pub fn cg_m(&self) -> f64 {
        match self {
            Propellant::Lumped { cg_m, .. } => *cg_m,
            Propellant::Grains(g) => g.cg_m,
            Propellant::Table(t) => t.cg_m[0],
        }
    }

    /// (transverse, axial) inertia about the propellant's own centre when `mass_kg` is left.
    fn inertia_kgm2(&self, mass_kg: f64) -> (f64, f64) {
        match self {
            Propellant::Lumped { length_m, radius_m, .. } => {
                // Solid cylinder: I_t = m(3r² + L²)/12, I_a = m r²/2 (Beer & Johnston, Vector
                // Mechanics for Engineers, table of mass moments of inertia). OpenRocket treats a
                // motor the same way (ThrustCurveMotor: Inertia.filledCylinderRotational/
                // Longitudinal of the motor's radius and length), and RocketPy's GenericMotor
                // uses this formula on its chamber (motor.py, GenericMotor.propellant_I_11/33).
                let r2 = radius_m * radius_m;
                (mass_kg * (0.25 * r2 + length_m * length_m * (1.0 / 12.0)), 0.5 * mass_kg * r2)
            }
            Propellant::Grains(g) => g.inertia_kgm2(mass_kg),
            // A table's inertia depends on the time, not the mass: `Motor::propellant_props`
            // takes it from the table and never comes here.
            Propellant::Table(_) => (0.0, 0.0),
        }
    }
}

/// The own inertia of a tabulated propellant, about its centre.
#[derive(Clone, Debug, PartialEq)]
pub enum TableInertia {
    /// (transverse, axial) at each of the table's times, kg·m², interpolated linearly.
    Given(Vec<(f64, f64)>),
    /// A uniform solid cylinder of the current mass, of this length and radius (m), as a lumped
    /// propellant (where the table gives no inertia).
    Cylinder {
        /// Length, m.
        length_m: f64,
        /// Radius, m.
        radius_m: f64,
    },
}

/// A propellant tabulated against time from ignition (decision 0015): its mass (cubic Hermite
/// between samples on the tabulated mass flow where one is given, linear otherwise), its centre
/// and its own inertia (linear). Before the first time the first row holds and after the last
/// the last, so propellant left at burnout stays aboard. Every time is a knot the flight stops
/// at, so no kink of the interpolation lies inside a step.
#[derive(Clone, Debug, PartialEq)]
pub struct PropellantTable {
    t_s: Vec<f64>,
    mass_kg: Vec<f64>,
    mdot_kg_s: Option<Vec<f64>>,
    cg_m: Vec<f64>,
    inertia: TableInertia,
}

/// The check of one column of a propellant table: its length and finite values.
fn table_column(field: &str, v: &[f64], n: usize) -> Result<(), MotorError> {
    if v.len() != n {
        return Err(invalid(field, format!("has {} entries, the times have {n}", v.len())));
    }
    match v.iter().position(|x| !x.is_finite()) {
        Some(i) => Err(invalid(format!("{field}[{i}]"), "must be finite")),
        None => Ok(()),
    }
}

impl PropellantTable {
    /// A table from times from ignition (s, at least two, strictly increasing from ≥ 0), the
    /// propellant's mass at each (kg, ≥ 0, never increasing), optionally its mass flow (kg/s,
    /// ≤ 0), its centre (m forward of the nozzle exit) and its inertia.
    ///
    /// A given mass flow must keep the Hermite cubic monotone between samples (Fritsch &
    /// Carlson 1980, "Monotone piecewise cubic interpolation", SIAM J. Numer. Anal. 17(2),
    /// the sufficient condition α² + β² ≤ 9 on the slopes over the secant), so the mass never
    /// rises between samples.
    pub fn new(
        t_s: Vec<f64>,
        mass_kg: Vec<f64>,
        mdot_kg_s: Option<Vec<f64>>,
        cg_m: Vec<f64>,
        inertia: TableInertia,
    ) -> Result<Self, MotorError> {
        let n = t_s.len();
        if n < 2 {
            return Err(invalid("propellant.table.t_s", format!("needs at least two times, has {n}")));
        }
        for (i, &t) in t_s.iter().enumerate() {
            if !(t.is_finite() && t >= 0.0) {
                return Err(invalid(format!("propellant.table.t_s[{i}]"), "must be finite and not negative"));
            }
            if i > 0 && t <= t_s[i - 1] {
                return Err(invalid(format!("propellant.table.t_s[{i}]"), "times must increase"));
            }
            // Each time is a stop of the integrator, as a thrust curve's knots are.
            if i > 0 && t - t_s[i - 1] < MIN_KNOT_SPACING_S {
                return Err(invalid(
                    format!("propellant.table.t_s[{i}]"),
                    format!("less than {MIN_KNOT_SPACING_S} s after the time before it: closer than the integrator resolves"),
                ));
            }
        }
        table_column("propellant.table.mass_kg", &mass_kg, n)?;
        table_column("propellant.table.cg_m", &cg_m, n)?;
        for (i, &m) in mass_kg.iter().enumerate() {
            if m < 0.0 {
                return Err(invalid(format!("propellant.table.mass_kg[{i}]"), "must not be negative"));
            }
            if i > 0 && m > mass_kg[i - 1] {
                return Err(invalid(
                    format!("propellant.table.mass_kg[{i}]"),
                    format!("{m} kg is more than the {} kg before it: a motor only loses mass", mass_kg[i - 1]),
                ));
            }
        }
        if !(mass_kg[0] > 0.0) {
            return Err(invalid("propellant.table.mass_kg[0]", "the propellant at ignition must be positive"));
        }
        if let Some(md) = &mdot_kg_s {
            table_column("propellant.table.mass_flow_kg_s", md, n)?;
            if let Some(i) = md.iter().position(|&x| x > 0.0) {
                return Err(invalid(format!("propellant.table.mass_flow_kg_s[{i}]"), "must not be positive"));
            }
            if let Err((i, why)) = flows_fit_masses(&t_s, &mass_kg, md) {
                return Err(invalid(format!("propellant.table.mass_flow_kg_s[{i}]"), why));
            }
        }
        match &inertia {
            TableInertia::Given(v) => {
                if v.len() != n {
                    return Err(invalid(
                        "propellant.table.inertia_kg_m2",
                        format!("has {} entries, the times have {n}", v.len()),
                    ));
                }
                if let Some(i) = v.iter().position(|&(a, b)| !(a >= 0.0 && b >= 0.0 && a.is_finite() && b.is_finite()))
                {
                    return Err(invalid(
                        format!("propellant.table.inertia_kg_m2[{i}]"),
                        "must be finite and not negative",
                    ));
                }
            }
            TableInertia::Cylinder { length_m, radius_m } => {
                check_non_negative("propellant.table.length_m", *length_m)?;
                check_non_negative("propellant.table.radius_m", *radius_m)?;
            }
        }
        Ok(Self { t_s, mass_kg, mdot_kg_s, cg_m, inertia })
    }

    /// The table's times, s from ignition (the knots a flight stops at).
    pub fn times_s(&self) -> &[f64] {
        &self.t_s
    }

    /// The propellant's mass (kg), mass flow (kg/s), centre (m forward of the nozzle exit) and
    /// (transverse, axial) inertia about that centre at `t_s` after ignition.
    pub fn at(&self, t_s: f64) -> (f64, f64, f64, (f64, f64)) {
        self.eval::<true>(t_s, &Cursor::new())
    }

    /// `at` without the mass flow, its row searched from a flight's cursor (`crate::cursor`):
    /// the same mass, centre and inertia, for the mass properties' sums.
    #[inline]
    pub(crate) fn props_from(&self, t_s: f64, cursor: &Cursor) -> (f64, f64, (f64, f64)) {
        let (m, _, cg, inertia) = self.eval::<false>(t_s, cursor);
        (m, cg, inertia)
    }

    /// `at`, with the mass flow when `FLOW` (zero otherwise), the row from `cursor`'s hint.
    #[inline(always)]
    fn eval<const FLOW: bool>(&self, t_s: f64, cursor: &Cursor) -> (f64, f64, f64, (f64, f64)) {
        let n = self.t_s.len();
        let last = n - 1;
        if t_s.is_nan() || t_s < self.t_s[0] || t_s > self.t_s[last] {
            let i = if t_s.is_nan() || t_s < self.t_s[0] { 0 } else { last };
            let m = self.mass_kg[i];
            return (m, 0.0, self.cg_m[i], self.inertia_row(i, i, 0.0, m));
        }
        // t ≥ t_0 here, so this is (#{t_i ≤ t} − 1) clamped to the last row but one.
        let i = crate::cursor::segment(&self.t_s, t_s, cursor);
        let h = self.t_s[i + 1] - self.t_s[i];
        let s = (t_s - self.t_s[i]) / h;
        let (m0, m1) = (self.mass_kg[i], self.mass_kg[i + 1]);
        let (m, mdot) = match &self.mdot_kg_s {
            // The cubic Hermite basis on [0, 1] (e.g. de Boor 1978, A Practical Guide to
            // Splines, ch. IV): m = h00 m0 + h10 h ṁ0 + h01 m1 + h11 h ṁ1, and its derivative.
            Some(md) => {
                let (d0, d1) = (md[i], md[i + 1]);
                let s2 = s * s;
                let m = hermite(s, h, (m0, d0), (m1, d1));
                let dm = if FLOW {
                    ((6.0 * s2 - 6.0 * s) * m0 + (-6.0 * s2 + 6.0 * s) * m1) / h
                        + (3.0 * s2 - 4.0 * s + 1.0) * d0
                        + (3.0 * s2 - 2.0 * s) * d1
                } else {
                    0.0
                };
                (m.max(0.0), dm)
            }
            None => (m0 + s * (m1 - m0), if FLOW { (m1 - m0) / h } else { 0.0 }),
        };
        let cg = self.cg_m[i] + s * (self.cg_m[i + 1] - self.cg_m[i]);
        (m, mdot, cg, self.inertia_row(i, i + 1, s, m))
    }

    /// The row interval holding motor time `t_s` (the first row alone before the table, the
    /// last after it), for the closed form over a stop-time interval (`burn`, decision 0038):
    /// every row is a stop time, so one segment holds a whole interval.
    pub(crate) fn segment_at(&self, t_s: f64) -> TableSegment {
        let last = self.t_s.len() - 1;
        let (i, j) = if t_s.is_nan() || t_s < self.t_s[0] {
            (0, 0)
        } else if t_s > self.t_s[last] {
            (last, last)
        } else {
            let i = crate::cursor::segment(&self.t_s, t_s, &Cursor::new());
            (i, i + 1)
        };
        let flow = match (&self.mdot_kg_s, i == j) {
            (Some(md), false) => Some((md[i], md[j])),
            _ => None,
        };
        let inertia = match &self.inertia {
            TableInertia::Given(v) => SegmentInertia::Given(v[i], v[j]),
            TableInertia::Cylinder { length_m, radius_m } => {
                SegmentInertia::Cylinder { r2: radius_m * radius_m, length_m: *length_m }
            }
        };
        TableSegment {
            constant: i == j,
            t0_s: self.t_s[i],
            h_s: self.t_s[j] - self.t_s[i],
            mass_kg: (self.mass_kg[i], self.mass_kg[j]),
            flow,
            cg_m: (self.cg_m[i], self.cg_m[j]),
            inertia,
        }
    }

    /// The inertia between rows i and j at fraction s, for the mass m.
    fn inertia_row(&self, i: usize, j: usize, s: f64, m: f64) -> (f64, f64) {
        match &self.inertia {
            TableInertia::Given(v) => (v[i].0 + s * (v[j].0 - v[i].0), v[i].1 + s * (v[j].1 - v[i].1)),
            // Solid cylinder (Beer & Johnston), as `Propellant::Lumped`.
            TableInertia::Cylinder { length_m, radius_m } => {
                let r2 = radius_m * radius_m;
                (m * (0.25 * r2 + length_m * length_m * (1.0 / 12.0)), 0.5 * m * r2)
            }
        }
    }
}

/// A tabulated propellant's own inertia over one row interval (`TableSegment`).
#[derive(Clone, Copy, Debug)]
pub(crate) enum SegmentInertia {
    /// The (transverse, axial) rows at both ends, interpolated linearly.
    Given((f64, f64), (f64, f64)),
    /// A solid cylinder of the current mass: radius squared and length, m², m.
    Cylinder { r2: f64, length_m: f64 },
}

/// One row interval of a `PropellantTable`, with what its interpolation is as a function of the
/// time: the mass (Hermite cubic or linear), the centre and the inertia (linear) and their exact
/// time derivatives (decision 0038), the values by `PropellantTable::at`'s arithmetic.
#[derive(Clone, Copy, Debug)]
pub(crate) struct TableSegment {
    /// Before the first row or after the last: that row's values, no rates.
    constant: bool,
    /// The row interval's start (motor time) and width, s.
    t0_s: f64,
    h_s: f64,
    mass_kg: (f64, f64),
    /// The tabulated mass flow at both ends, kg/s, where the table gives one.
    flow: Option<(f64, f64)>,
    cg_m: (f64, f64),
    inertia: SegmentInertia,
}

/// A tabulated propellant's state at one time with its exact rates (`TableSegment::at`).
#[derive(Clone, Copy, Debug)]
pub(crate) struct TableState {
    /// Mass (kg) and its first and second time derivatives.
    pub(crate) m: (f64, f64, f64),
    /// Centre (m forward of the nozzle exit) and its rate (the second is zero: linear).
    pub(crate) cg: (f64, f64),
    /// (transverse, axial) own inertia, kg·m², and their rates.
    pub(crate) inertia: (f64, f64),
    pub(crate) inertia_dot: (f64, f64),
}

impl TableSegment {
    /// The state at motor time `t_s` in this segment. The mass, centre and inertia are
    /// `PropellantTable::at`'s arithmetic on the same rows; the rates are the derivatives of
    /// the same polynomials in s = (t − t_i)/h: d/dt = (1/h) d/ds.
    #[inline]
    pub(crate) fn at(&self, t_s: f64, rates: bool) -> TableState {
        let (m0, m1) = self.mass_kg;
        let (c0, c1) = self.cg_m;
        if self.constant {
            let inertia = match self.inertia {
                SegmentInertia::Given(a, _) => a,
                SegmentInertia::Cylinder { r2, length_m } => {
                    (m0 * (0.25 * r2 + length_m * length_m * (1.0 / 12.0)), 0.5 * m0 * r2)
                }
            };
            return TableState { m: (m0, 0.0, 0.0), cg: (c0, 0.0), inertia, inertia_dot: (0.0, 0.0) };
        }
        let h = self.h_s;
        let s = (t_s - self.t0_s) / h;
        let (m, dm, ddm) = match self.flow {
            // The cubic Hermite basis on [0, 1] (de Boor 1978, ch. IV) and its first and
            // second derivatives in s.
            Some((d0, d1)) => {
                let s2 = s * s;
                let m = hermite(s, h, (m0, d0), (m1, d1));
                if rates {
                    let dm = ((6.0 * s2 - 6.0 * s) * (m0 - m1)) / h
                        + (3.0 * s2 - 4.0 * s + 1.0) * d0
                        + (3.0 * s2 - 2.0 * s) * d1;
                    let ddm =
                        ((12.0 * s - 6.0) * (m0 - m1)) / (h * h) + ((6.0 * s - 4.0) * d0 + (6.0 * s - 2.0) * d1) / h;
                    (m.max(0.0), dm, ddm)
                } else {
                    (m.max(0.0), 0.0, 0.0)
                }
            }
            None => (m0 + s * (m1 - m0), (m1 - m0) / h, 0.0),
        };
        let cg = (c0 + s * (c1 - c0), (c1 - c0) / h);
        let (inertia, inertia_dot) = match self.inertia {
            SegmentInertia::Given(a, b) => {
                ((a.0 + s * (b.0 - a.0), a.1 + s * (b.1 - a.1)), ((b.0 - a.0) / h, (b.1 - a.1) / h))
            }
            SegmentInertia::Cylinder { r2, length_m } => {
                let per_kg = 0.25 * r2 + length_m * length_m * (1.0 / 12.0);
                ((m * per_kg, 0.5 * m * r2), (dm * per_kg, 0.5 * dm * r2))
            }
        };
        TableState { m: (m, dm, ddm), cg, inertia, inertia_dot }
    }
}

/// BATES grain geometry (RocketPy `SolidMotor` inputs).
#[derive(Clone, Debug, PartialEq)]
pub struct Grains {
    /// Number of grains.
    pub count: u32,
    /// Propellant density, kg/m³.
    pub density_kg_m3: f64,
    /// Outer radius, m.
    pub outer_radius_m: f64,
    /// Initial inner (core) radius, m.
    pub initial_inner_radius_m: f64,
    /// Initial height of one grain, m.
    pub initial_height_m: f64,
    /// Gap between grains, m.
    pub separation_m: f64,
    /// Centre of mass of the grain stack, m forward of the nozzle exit.
    pub cg_m: f64,
}

/// Newton iterations allowed when solving a grain's core radius; the safeguarded iteration
/// converges in well under ten on every reference motor, so this only bounds a pathological case.
const GRAIN_SOLVE_MAX_ITER: usize = 60;

impl Grains {
    /// Mass of the whole stack at ignition: N ρ π (r_o² − r_i0²) h0, kg (RocketPy 1.13.0
    /// `SolidMotor.grain_initial_mass` times `grain_number`).
    pub fn initial_mass_kg(&self) -> f64 {
        f64::from(self.count) * self.density_kg_m3 * self.grain_volume_m3(self.initial_inner_radius_m)
    }

    /// The volume of one grain whose core has regressed to radius `r_m`, with the height that
    /// goes with it, m³.
    fn grain_volume_m3(&self, r_m: f64) -> f64 {
        let r_o = self.outer_radius_m;
        PI * (r_o * r_o - r_m * r_m) * self.height_at(r_m)
    }

    /// Grain height once the core has regressed to `r_m`. Both ends burn at the same rate as the
    /// core, so dh/dt = −2 dr_i/dt (RocketPy 1.13.0 `SolidMotor.evaluate_geometry`,
    /// `grain_height_derivative = -2 * grain_inner_radius_derivative`), which integrates to
    /// h = h0 − 2 (r_i − r_i0).
    fn height_at(&self, r_m: f64) -> f64 {
        self.initial_height_m - 2.0 * (r_m - self.initial_inner_radius_m)
    }

    /// The core radius at burnout: the web is gone (r_i = r_o) or the ends have met (h = 0),
    /// whichever comes first (RocketPy's `terminate_burn` event, (r_o − r_i)·h = 0).
    fn burnout_inner_radius_m(&self) -> f64 {
        self.outer_radius_m.min(self.initial_inner_radius_m + 0.5 * self.initial_height_m)
    }

    /// The core radius and grain height, m, when `mass_kg` of the stack is left.
    ///
    /// RocketPy integrates dr_i/dt = −(dV/dt)/A_b with A_b = 2π(r_o² − r_i² + r_i h) the burning
    /// area of one grain and dh/dt = −2 dr_i/dt (RocketPy 1.13.0 `SolidMotor.evaluate_geometry`,
    /// LSODA). That ODE is exactly dV/dt of V = π(r_o² − r_i²) h along h = h0 − 2(r_i − r_i0),
    /// so its solution is the root of the cubic π(r_o² − r²)(h0 − 2(r − r_i0)) = m/(Nρ). The
    /// volume falls strictly with r (dV/dr = −A_b < 0 until burnout), so the root is unique on
    /// [r_i0, r_burnout]; it is found here by Newton's method kept inside a shrinking bracket.
    pub fn inner_radius_and_height_m(&self, mass_kg: f64) -> (f64, f64) {
        let r0 = self.initial_inner_radius_m;
        let r_end = self.burnout_inner_radius_m();
        let v0 = self.grain_volume_m3(r0);
        let v = mass_kg / (f64::from(self.count) * self.density_kg_m3);
        if v.is_nan() || v >= v0 {
            return (r0, self.initial_height_m);
        }
        if v <= 0.0 {
            return (r_end, self.height_at(r_end).max(0.0));
        }
        let r = self.solve_inner_radius_m(v, v0, r0, r_end).0;
        (r, self.height_at(r))
    }

    /// The root r of V(r) = `v` on [`r0`, `r_end`] where V(r0) = `v0` > v > 0 = V(r_end), and
    /// the number of Newton steps taken.
    fn solve_inner_radius_m(&self, v: f64, v0: f64, r0: f64, r_end: f64) -> (f64, usize) {
        let r_o2 = self.outer_radius_m * self.outer_radius_m;
        // f(r) = V(r) − v is positive at r0 and negative at r_end.
        let (mut lo, mut hi) = (r0, r_end);
        // Start where the burnt fraction of the web would put the core if the volume fell
        // linearly with the radius; Newton corrects the curvature in a few steps.
        let mut r = r0 + (r_end - r0) * (1.0 - v / v0);
        let tol = 1e-15 * self.outer_radius_m.max(1e-300);
        let mut steps = 0;
        for _ in 0..GRAIN_SOLVE_MAX_ITER {
            steps += 1;
            let h = self.height_at(r);
            let f = PI * (r_o2 - r * r) * h - v;
            if f > 0.0 {
                lo = r;
            } else {
                hi = r;
            }
            // dV/dr = −A_b, the burning area of one grain.
            let dfdr = -2.0 * PI * (r_o2 - r * r + r * h);
            let newton = if dfdr < 0.0 { -f / dfdr } else { f64::NAN };
            if newton.abs() <= tol {
                // Converged: the last correction is below a femtometre-scale fraction of r_o.
                r += newton;
                break;
            }
            // A step that would leave the bracket is replaced by bisection, so the iteration
            // cannot diverge where the cubic's curvature changes sign.
            let next = r + newton;
            r = if next > lo && next < hi { next } else { 0.5 * (lo + hi) };
            if hi - lo <= tol {
                break;
            }
        }
        (r, steps)
    }

    /// (transverse, axial) inertia of the stack about its own centre when `mass_kg` is left.
    fn inertia_kgm2(&self, mass_kg: f64) -> (f64, f64) {
        if mass_kg.is_nan() || mass_kg <= 0.0 {
            return (0.0, 0.0);
        }
        let (r_i, h) = self.inner_radius_and_height_m(mass_kg);
        let n = f64::from(self.count);
        let r_sum2 = self.outer_radius_m * self.outer_radius_m + r_i * r_i;
        // Each grain is a hollow cylinder: I_t = m_g[(r_o² + r_i²)/4 + h²/12],
        // I_a = m_g(r_o² + r_i²)/2 (Beer & Johnston, thick-walled tube; RocketPy 1.13.0
        // SolidMotor.propellant_I_11/33).
        let own_transverse = mass_kg * (r_sum2 / 4.0 + h * h / 12.0);
        // Parallel-axis (Steiner) terms: the grain centres do not move as the grains burn from
        // both ends, so they stay spaced by the initial height plus the gap, symmetric about the
        // stack's centre (RocketPy 1.13.0 SolidMotor.propellant_I_11 uses grain_initial_height
        // + grain_separation). Σ_k d_k² over k = 0..N−1 with d_k = (k − (N−1)/2)·p is
        // p² N (N² − 1)/12, and each term carries the grain mass m/N.
        let pitch = self.initial_height_m + self.separation_m;
        let steiner = mass_kg * pitch * pitch * (n * n - 1.0) / 12.0;
        (own_transverse + steiner, 0.5 * mass_kg * r_sum2)
    }
}

/// A motor's mass and inertia from its own centre of mass at one time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PropellantState {
    /// Propellant mass, kg.
    pub mass_kg: f64,
    /// Mass flow, kg/s (≤ 0).
    pub mdot_kg_s: f64,
    /// Centre of mass of the propellant, m forward of the nozzle exit.
    pub cg_m: f64,
    /// Transverse moment of inertia about the propellant's own centre of mass, kg·m².
    pub inertia_transverse_kgm2: f64,
    /// Axial moment of inertia, kg·m².
    pub inertia_axial_kgm2: f64,
}

/// A motor.
#[derive(Clone, Debug, PartialEq)]
pub struct Motor {
    /// Thrust curve.
    pub curve: ThrustCurve,
    /// Propellant.
    pub propellant: Propellant,
    /// Dry mass (case, nozzle, closures), kg.
    pub dry_mass_kg: f64,
    /// Centre of dry mass, m forward of the nozzle exit.
    pub dry_cg_m: f64,
    /// Dry inertia about the centre of dry mass: (transverse, axial), kg·m².
    pub dry_inertia_kgm2: (f64, f64),
    /// Nozzle exit radius, m (0 when not given).
    pub nozzle_exit_radius_m: f64,
    /// The pressure the curve was measured at, Pa, when the motor declares one; thrust is then
    /// corrected by (p_ref − p_ambient)·A_exit (RocketPy `Motor.reference_pressure`).
    pub reference_pressure_pa: Option<f64>,
}

fn check_finite(field: &str, v: f64) -> Result<(), MotorError> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(invalid(field, format!("must be finite, got {v}")))
    }
}

fn check_non_negative(field: &str, v: f64) -> Result<(), MotorError> {
    check_finite(field, v)?;
    if v >= 0.0 {
        Ok(())
    } else {
        Err(invalid(field, format!("must not be negative, got {v}")))
    }
}

fn check_positive(field: &str, v: f64) -> Result<(), MotorError> {
    check_finite(field, v)?;
    if v > 0.0 {
        Ok(())
    } else {
        Err(invalid(field, format!("must be positive, got {v}")))
    }
}

impl Motor {
    /// Checks a motor: positive masses and sizes, a propellant mass that the grains agree with.
    pub fn validate(&self) -> Result<(), MotorError> {
        let impulse = self.curve.total_impulse_ns();
        if !(impulse > 0.0 && impulse.is_finite()) {
            return Err(invalid("curve", format!("total impulse must be positive, got {impulse} N·s")));
        }
        check_non_negative("dry_mass_kg", self.dry_mass_kg)?;
        check_finite("dry_cg_m", self.dry_cg_m)?;
        check_non_negative("dry_inertia_kgm2.0", self.dry_inertia_kgm2.0)?;
        check_non_negative("dry_inertia_kgm2.1", self.dry_inertia_kgm2.1)?;
        check_non_negative("nozzle_exit_radius_m", self.nozzle_exit_radius_m)?;
        if let Some(p) = self.reference_pressure_pa {
            check_non_negative("reference_pressure_pa", p)?;
        }
        match &self.propellant {
            Propellant::Lumped { mass_kg, cg_m, length_m, radius_m } => {
                check_positive("propellant.mass_kg", *mass_kg)?;
                check_finite("propellant.cg_m", *cg_m)?;
                check_non_negative("propellant.length_m", *length_m)?;
                check_non_negative("propellant.radius_m", *radius_m)?;
            }
            Propellant::Grains(g) => {
                if g.count == 0 {
                    return Err(invalid("propellant.grains.count", "must be at least 1"));
                }
                check_positive("propellant.grains.density_kg_m3", g.density_kg_m3)?;
                check_positive("propellant.grains.outer_radius_m", g.outer_radius_m)?;
                check_non_negative("propellant.grains.initial_inner_radius_m", g.initial_inner_radius_m)?;
                if g.initial_inner_radius_m >= g.outer_radius_m {
                    return Err(invalid(
                        "propellant.grains.initial_inner_radius_m",
                        format!(
                            "must be less than the outer radius {} m, got {} m",
                            g.outer_radius_m, g.initial_inner_radius_m
                        ),
                    ));
                }
                check_positive("propellant.grains.initial_height_m", g.initial_height_m)?;
                check_non_negative("propellant.grains.separation_m", g.separation_m)?;
                check_finite("propellant.grains.cg_m", g.cg_m)?;
                // The positive checks above make the mass positive, but an extreme density or
                // size could still overflow it.
                check_positive("propellant.grains", g.initial_mass_kg())?;
            }
            // Checked when it was built (`PropellantTable::new`), but for its end: mass changes
            // after burnout would not be flown (the mass properties are fixed once every motor
            // has burnt out).
            Propellant::Table(t) => {
                let end = t.times_s()[t.times_s().len() - 1];
                if end > self.burn_time_s() * (1.0 + 1e-12) {
                    return Err(invalid(
                        "propellant.table.t_s",
                        format!("runs to {end} s, past the thrust curve's burnout at {} s", self.burn_time_s()),
                    ));
                }
            }
        }
        Ok(())
    }

    /// The times the motor's interpolation has a kink at, s after ignition, beyond the thrust
    /// curve's knots: a tabulated propellant's rows (the flight stops at each).
    pub fn propellant_knots_s(&self) -> &[f64] {
        match &self.propellant {
            Propellant::Table(t) => t.times_s(),
            _ => &[],
        }
    }

    /// Burnout: the end of the thrust curve, s after ignition.
    pub fn burn_time_s(&self) -> f64 {
        self.curve.burn_time_s()
    }

    /// The effective exhaust velocity c = I_total / m_p0, m/s (RocketPy 1.13.0
    /// `SolidMotor.exhaust_velocity`, constant over the burn).
    pub fn exhaust_velocity_m_s(&self) -> f64 {
        self.curve.total_impulse_ns() / self.propellant.initial_mass_kg()
    }

    /// Nozzle exit area π r_e², m².
    pub fn nozzle_exit_area_m2(&self) -> f64 {
        PI * self.nozzle_exit_radius_m * self.nozzle_exit_radius_m
    }

    /// Thrust at `t_s` after ignition corrected to the ambient pressure `p_pa`.
    ///
    /// While the motor burns (0 < t < t_burn) and it declares a reference pressure, the thrust
    /// is F(t) + (p_ref − p)·A_e, floored at zero; otherwise it is F(t). This is RocketPy 1.13.0's
    /// net thrust: `Motor.pressure_thrust` returns (reference_pressure − pressure)·nozzle_area,
    /// and `Flight.u_dot_generalized` applies max(thrust + pressure_thrust, 0) only for
    /// burn_start_time < t < burn_out_time. The term is the pressure part of the thrust equation
    /// F = ṁ v_e + (p_e − p_a) A_e (Sutton & Biblarz, Rocket Propulsion Elements, 8th ed.,
    /// eq. 2-14) moved from p_ref to the ambient pressure.
    pub fn thrust_at_pressure_n(&self, t_s: f64, p_pa: f64) -> f64 {
        let f = self.curve.thrust_n(t_s);
        match self.reference_pressure_pa {
            Some(p_ref) if t_s > 0.0 && t_s < self.burn_time_s() => {
                (f + (p_ref - p_pa) * self.nozzle_exit_area_m2()).max(0.0)
            }
            _ => f,
        }
    }

    /// Thrust at `t_s` in [0, burn time] of a motor known to burn over the current interval:
    /// the one-sided limit inside the burn at either end, pressure correction included (spec:
    /// "Motors at the ends of an interval"), so the last stage of the step that ends at burnout
    /// sees the burning motor.
    /// `cursor` is the flight's into the thrust curve's knots (`crate::cursor`).
    pub fn thrust_while_burning_n(&self, t_s: f64, p_pa: f64, cursor: &Cursor) -> f64 {
        let f = self.curve.thrust_n_from(t_s.clamp(0.0, self.burn_time_s()), cursor);
        match self.reference_pressure_pa {
            Some(p_ref) => (f + (p_ref - p_pa) * self.nozzle_exit_area_m2()).max(0.0),
            None => f,
        }
    }

    /// The propellant at `t_s` after ignition.
    pub fn propellant_at(&self, t_s: f64) -> PropellantState {
        if let Propellant::Table(table) = &self.propellant {
            let (mass_kg, mdot, cg_m, (it, ia)) = table.at(t_s);
            // The table's flow while the motor burns; none outside the burn, as for −F/c.
            let mdot_kg_s = if t_s > 0.0 && t_s < self.burn_time_s() { mdot } else { 0.0 };
            return PropellantState { mass_kg, mdot_kg_s, cg_m, inertia_transverse_kgm2: it, inertia_axial_kgm2: ia };
        }
        let m0 = self.propellant.initial_mass_kg();
        let mass_kg = self.propellant_mass_kg(t_s);
        let mdot_kg_s = if t_s > 0.0 && t_s < self.burn_time_s() {
            -self.curve.thrust_n(t_s) * m0 / self.curve.total_impulse_ns()
        } else {
            0.0
        };
        let (inertia_transverse_kgm2, inertia_axial_kgm2) = self.propellant.inertia_kgm2(mass_kg);
        PropellantState {
            mass_kg,
            mdot_kg_s,
            cg_m: self.propellant.cg_m(),
            inertia_transverse_kgm2,
            inertia_axial_kgm2,
        }
    }

    /// The propellant's mass left at `t_s` after ignition, kg: `propellant_at(t_s).mass_kg`
    /// without the flow rate and the inertia, for the mass properties' differences.
    #[inline]
    pub fn propellant_mass_kg(&self, t_s: f64) -> f64 {
        match &self.propellant {
            Propellant::Table(table) => table.at(t_s).0,
            _ => self.burnt_down_kg(t_s),
        }
    }

    /// The propellant left at `t_s` of a propellant that burns away with the impulse (lumped or
    /// grains).
    #[inline]
    fn burnt_down_kg(&self, t_s: f64) -> f64 {
        let m0 = self.propellant.initial_mass_kg();
        if t_s <= 0.0 {
            m0
        } else if t_s >= self.burn_time_s() {
            0.0
        } else {
            // Constant effective exhaust velocity c = I_total/m_p0, so ṁ = −F/c and the mass
            // left is m_p0(1 − I(t)/I_total) (RocketPy 1.13.0 Motor.total_mass_flow_rate:
            // thrust / −(total_impulse / propellant_initial_mass); OpenRocket
            // AbstractMotorLoader.calculateMass, mass change proportional to impulse).
            let burnt = self.curve.impulse_ns(t_s) * self.curve.inv_total_ns;
            (m0 * (1.0 - burnt)).max(0.0)
        }
    }

    /// The propellant's mass, centre (m forward of the nozzle exit) and (transverse, axial)
    /// inertia about that centre at `t_s` after ignition: `propellant_at` without the flow.
    #[inline]
    pub(crate) fn propellant_props(&self, t_s: f64) -> (f64, f64, (f64, f64)) {
        self.propellant_props_from(t_s, &Cursor::new())
    }

    /// `propellant_props` with a flight's cursor into a tabulated propellant (`crate::cursor`):
    /// the same values.
    #[inline]
    pub(crate) fn propellant_props_from(&self, t_s: f64, cursor: &Cursor) -> (f64, f64, (f64, f64)) {
        match &self.propellant {
            Propellant::Table(table) => table.props_from(t_s, cursor),
            p => {
                let mass_kg = self.burnt_down_kg(t_s);
                (mass_kg, p.cg_m(), p.inertia_kgm2(mass_kg))
            }
        }
    }
}

/// One motor of a RASP `.eng` file.
#[derive(Clone, Debug, PartialEq)]
pub struct EngMotor {
    /// Designation (first header field).
    pub designation: String,
    /// Diameter, m (the file gives mm).
    pub diameter_m: f64,
    /// Length, m (the file gives mm).
    pub length_m: f64,
    /// Delays field, as written.
    pub delays: String,
    /// Propellant mass, kg.
    pub propellant_mass_kg: f64,
    /// Total (loaded) mass, kg.
    pub total_mass_kg: f64,
    /// Manufacturer.
    pub manufacturer: String,
    /// Thrust curve.
    pub curve: ThrustCurve,
}

/// A motor whose header has been read and whose points are being collected.
struct EngBuilder {
    header_line: usize,
    designation: String,
    diameter_m: f64,
    length_m: f64,
    delays: String,
    propellant_mass_kg: f64,
    total_mass_kg: f64,
    manufacturer: String,
    points: Vec<(f64, f64)>,
}

impl EngBuilder {
    fn finish(self) -> Result<EngMotor, MotorError> {
        let curve = ThrustCurve::new(self.points).map_err(|e| MotorError::Eng {
            line: self.header_line,
            reason: format!("motor {}: {e}", self.designation),
        })?;
        Ok(EngMotor {
            designation: self.designation,
            diameter_m: self.diameter_m,
            length_m: self.length_m,
            delays: self.delays,
            propellant_mass_kg: self.propellant_mass_kg,
            total_mass_kg: self.total_mass_kg,
            manufacturer: self.manufacturer,
            curve,
        })
    }
}

fn eng_number(token: &str, what: &str, line: usize) -> Result<f64, MotorError> {
    match token.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(MotorError::Eng { line, reason: format!("{what} `{token}` is not a finite number") }),
    }
}

fn eng_header(tokens: &[&str], line: usize) -> Result<EngBuilder, MotorError> {
    let non_negative = |i: usize, what: &str| -> Result<f64, MotorError> {
        let v = eng_number(tokens[i], what, line)?;
        if v < 0.0 {
            return Err(MotorError::Eng { line, reason: format!("{what} {v} is negative") });
        }
        Ok(v)
    };
    let diameter_mm = non_negative(1, "diameter (mm)")?;
    let length_mm = non_negative(2, "length (mm)")?;
    let propellant_mass_kg = non_negative(4, "propellant mass (kg)")?;
    let total_mass_kg = non_negative(5, "total mass (kg)")?;
    if propellant_mass_kg > total_mass_kg {
        // OpenRocket's RASPMotorLoader rejects this too: the dry mass would be negative.
        return Err(MotorError::Eng {
            line,
            reason: format!("propellant mass {propellant_mass_kg} kg exceeds the total mass {total_mass_kg} kg"),
        });
    }
    Ok(EngBuilder {
        header_line: line,
        designation: tokens[0].to_owned(),
        diameter_m: diameter_mm / 1000.0,
        length_m: length_mm / 1000.0,
        delays: tokens[3].to_owned(),
        propellant_mass_kg,
        total_mass_kg,
        // A manufacturer written with spaces keeps them (single-spaced).
        manufacturer: tokens[6..].join(" "),
        points: Vec::new(),
    })
}

/// Parses the text of a RASP `.eng` file (ISO-8859-1 bytes, CRLF or LF, `;` comments, one or
/// more motors, each a 7-field header and then `time thrust` lines).
///
/// A line of exactly two numbers is a data point; a line of seven or more fields is a header and
/// starts the next motor (a manufacturer name with spaces is joined back). Conventionally a
/// motor's last point has zero thrust, but the motor ends only at the next header or at the end
/// of the file, so points after a zero in mid-curve stay on the curve. Two harmless defects
/// that OpenRocket also tolerates (`AbstractMotorLoader.finalizeThrustCurve`) are repaired: a
/// zero-thrust point at t = 0 followed by a second point at t = 0 is dropped, and an exact
/// repeat of the previous point is dropped. Any other time that does not increase is an error.
pub fn parse_eng(bytes: &[u8]) -> Result<Vec<EngMotor>, MotorError> {
    // ISO-8859-1 maps each byte to the Unicode code point of the same value.
    let text: String = bytes.iter().map(|&b| char::from(b)).collect();
    let mut motors = Vec::new();
    let mut current: Option<EngBuilder> = None;
    let mut last_line = 0;
    for (index, raw) in text.split('\n').enumerate() {
        let line = index + 1;
        last_line = line;
        let content = raw.strip_suffix('\r').unwrap_or(raw);
        let content = match content.find(';') {
            Some(at) => &content[..at],
            None => content,
        };
        let tokens: Vec<&str> = content.split_whitespace().collect();
        match tokens.len() {
            0 => continue,
            2 => {
                let Some(motor) = current.as_mut() else {
                    return Err(MotorError::Eng {
                        line,
                        reason: "a data point comes before any motor header".to_owned(),
                    });
                };
                let t = eng_number(tokens[0], "time (s)", line)?;
                let f = eng_number(tokens[1], "thrust (N)", line)?;
                if t < 0.0 {
                    return Err(MotorError::Eng { line, reason: format!("time {t} s is negative") });
                }
                match motor.points.last().copied() {
                    Some((t_prev, f_prev)) if t <= t_prev => {
                        if t == t_prev && f == f_prev {
                            continue;
                        }
                        if t == 0.0 && t_prev == 0.0 && f_prev == 0.0 && motor.points.len() == 1 {
                            motor.points[0] = (t, f);
                            continue;
                        }
                        return Err(MotorError::Eng {
                            line,
                            reason: format!("time {t} s is not after the previous point's {t_prev} s"),
                        });
                    }
                    _ => motor.points.push((t, f)),
                }
            }
            n if n >= 7 => {
                if let Some(done) = current.take() {
                    motors.push(done.finish()?);
                }
                current = Some(eng_header(&tokens, line)?);
            }
            n => {
                return Err(MotorError::Eng {
                    line,
                    reason: format!("expected a 7-field motor header or a `time thrust` pair, found {n} fields"),
                });
            }
        }
    }
    if let Some(done) = current.take() {
        motors.push(done.finish()?);
    }
    if motors.is_empty() {
        return Err(MotorError::Eng { line: last_line.max(1), reason: "no motor header in the file".to_owned() });
    }
    Ok(motors)
}

/// The cubic Hermite interpolant on a row of width `h` at s in [0, 1], from the values and
/// slopes at its ends: h00 m0 + h10 h ṁ0 + h01 m1 + h11 h ṁ1 (de Boor 1978, A Practical Guide
/// to Splines, ch. IV).
#[inline]
fn hermite(s: f64, h: f64, (m0, d0): (f64, f64), (m1, d1): (f64, f64)) -> f64 {
    let s2 = s * s;
    let s3 = s2 * s;
    (2.0 * s3 - 3.0 * s2 + 1.0) * m0 + (s3 - 2.0 * s2 + s) * h * d0 + (-2.0 * s3 + 3.0 * s2) * m1 + (s3 - s2) * h * d1
}

/// Whether a propellant table's mass flows fit its masses: on each interval the two end flows,
/// over the masses' secant, must lie within the disc of radius 3 (a zero secant needs zero
/// flows), or the Hermite mass between the samples would rise (Fritsch and Carlson 1980; ADR
/// 0015). The first interval
/// where they do not, and why.
pub fn flows_fit_masses(t_s: &[f64], mass_kg: &[f64], mdot_kg_s: &[f64]) -> Result<(), (usize, String)> {
    let md = mdot_kg_s;
    for i in 0..t_s.len().min(mass_kg.len()).min(md.len()).saturating_sub(1) {
        let secant = (mass_kg[i + 1] - mass_kg[i]) / (t_s[i + 1] - t_s[i]);
        let ok = if secant == 0.0 {
            md[i] == 0.0 && md[i + 1] == 0.0
        } else {
            let (a, b) = (md[i] / secant, md[i + 1] / secant);
            a * a + b * b <= 9.0
        };
        if !ok {
            return Err((
                i,
                format!(
                    "{} and {} kg/s do not fit the masses' fall of {secant} kg/s between t = {} and {} s (the mass would rise between samples)",
                    md[i], md[i + 1], t_s[i], t_s[i + 1]
                ),
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn triangle() -> ThrustCurve {
        // Rises to 100 N at 1 s, falls to 0 at 3 s: impulse 150 N·s.
        ThrustCurve::new(vec![(1.0, 100.0), (3.0, 0.0)]).unwrap()
    }

    fn grains() -> Grains {
        Grains {
            count: 5,
            density_kg_m3: 1815.0,
            outer_radius_m: 0.033,
            initial_inner_radius_m: 0.015,
            initial_height_m: 0.12,
            separation_m: 0.005,
            cg_m: 0.397,
        }
    }

    fn motor(propellant: Propellant) -> Motor {
        Motor {
            curve: triangle(),
            propellant,
            dry_mass_kg: 1.0,
            dry_cg_m: 0.3,
            dry_inertia_kgm2: (0.1, 0.01),
            nozzle_exit_radius_m: 0.02,
            reference_pressure_pa: None,
        }
    }

    /// A curve that does not start at t = 0 gets the (0, 0) point, and its impulse is the
    /// triangle's area ½·3·100 = 150 N·s.
    #[test]
    fn analytic_curve_prepends_origin_and_integrates_triangle() {
        let c = triangle();
        assert_eq!(c.knots_s(), &[0.0, 1.0, 3.0]);
        assert!((c.total_impulse_ns() - 150.0).abs() < 1e-12, "exact sum of two triangles");
        // ∫0^0.5 100 t dt = 12.5; ∫ to 2 s = 50 + (100·1 − 25·1) = 125.
        assert!((c.impulse_ns(0.5) - 12.5).abs() < 1e-12, "closed form of the linear rise");
        assert!((c.impulse_ns(2.0) - 125.0).abs() < 1e-12, "closed form on the falling side");
        assert!((c.thrust_n(2.0) - 50.0).abs() < 1e-12, "linear interpolation midway down");
        assert_eq!(c.thrust_n(-0.1), 0.0);
        assert_eq!(c.thrust_n(3.1), 0.0);
        assert_eq!(c.impulse_ns(10.0), 150.0);
        assert_eq!(c.burn_time_s(), 3.0);
    }

    /// The thrust read through a cursor is `thrust_n`'s, bit for bit, at and around every knot,
    /// beyond both ends and at NaN, walking forwards, backwards and jumping (the cursor changes
    /// the cost of the lookup only).
    #[test]
    fn regress_thrust_through_a_cursor_is_thrust_n() {
        let c = ThrustCurve::new(vec![(0.0, 3.0), (0.2, 50.0), (0.7, 40.0), (0.7 + 1e-5, 38.0), (1.5, 0.0)]).unwrap();
        let mut ts: Vec<f64> = vec![f64::NAN, -1.0, 0.0, 1.5, 9.0];
        for &k in c.knots_s() {
            ts.extend([k, k.next_down(), k.next_up()]);
        }
        ts.extend((0..=60).map(|i| 1.6 * f64::from(i) / 60.0 - 0.05));
        let reversed: Vec<f64> = ts.iter().rev().copied().collect();
        let cursor = Cursor::new();
        for &t in ts.iter().chain(&reversed) {
            assert_eq!(c.thrust_n_from(t, &cursor).to_bits(), c.thrust_n(t).to_bits(), "t = {t}");
        }
    }

    /// The impulse is the integral of the thrust: its centred difference quotient returns the
    /// thrust to rounding (the curve is linear, so the quotient's truncation error is zero).
    #[test]
    fn analytic_impulse_derivative_is_thrust() {
        let c = ThrustCurve::new(vec![(0.0, 3.0), (0.2, 50.0), (0.7, 40.0), (1.5, 0.0)]).unwrap();
        let h = 1e-6;
        for k in 1..100 {
            let t = 1.5 * f64::from(k) / 100.0;
            if c.knots_s().iter().any(|&x| (x - t).abs() < 2.0 * h) {
                continue;
            }
            let d = (c.impulse_ns(t + h) - c.impulse_ns(t - h)) / (2.0 * h);
            // Rounding of I ~ 50 N·s at 1e-16 over 2e-6 s gives ~1e-8 N.
            assert!((d - c.thrust_n(t)).abs() < 1e-6, "t = {t}: {d} vs {}", c.thrust_n(t));
        }
    }

    #[test]
    fn regress_curve_rejects_bad_points() {
        assert!(ThrustCurve::new(vec![(0.0, 1.0)]).is_err(), "one point at 0 is no curve");
        assert!(ThrustCurve::new(vec![(0.5, 1.0)]).is_ok(), "one point after 0 gains (0, 0)");
        assert!(ThrustCurve::new(vec![]).is_err());
        assert!(ThrustCurve::new(vec![(0.0, 1.0), (0.0, 2.0)]).is_err());
        // A negative sample is clipped, not refused (decision 0015): the crossing at 1/3 s is a knot.
        let clipped = ThrustCurve::new(vec![(0.0, 1.0), (1.0, -2.0)]).unwrap();
        assert_eq!(clipped.knots_s(), &[0.0, 1.0 / 3.0, 1.0]);
        assert_eq!(clipped.thrusts_n(), &[1.0, 0.0, 0.0]);
        assert!(ThrustCurve::new(vec![(-1.0, 1.0), (1.0, 2.0)]).is_err());
        assert!(ThrustCurve::new(vec![(0.0, f64::NAN), (1.0, 2.0)]).is_err());
        let err = ThrustCurve::new(vec![(0.0, 0.0), (1.0, 2.0), (0.5, 1.0)]).unwrap_err();
        assert_eq!(err.to_string(), "thrust_curve[2]: time 0.5 s is not after the previous point's 1 s");
    }

    /// The mass left is m0(1 − I/I_total) and ṁ = −F/c with c = I_total/m0.
    #[test]
    fn analytic_lumped_mass_and_flow() {
        let m = motor(Propellant::Lumped { mass_kg: 0.3, cg_m: 0.4, length_m: 0.5, radius_m: 0.03 });
        m.validate().unwrap();
        assert!((m.exhaust_velocity_m_s() - 500.0).abs() < 1e-12, "150 N·s / 0.3 kg");
        let s = m.propellant_at(2.0);
        assert!((s.mass_kg - 0.3 * (1.0 - 125.0 / 150.0)).abs() < 1e-15);
        assert!((s.mdot_kg_s + 50.0 / 500.0).abs() < 1e-15);
        let i_t = s.mass_kg * (3.0 * 0.03f64.powi(2) + 0.25) / 12.0;
        assert!((s.inertia_transverse_kgm2 - i_t).abs() < 1e-15, "solid cylinder");
        assert!((s.inertia_axial_kgm2 - 0.5 * s.mass_kg * 0.0009).abs() < 1e-15);
        assert_eq!(m.propellant_at(-1.0).mass_kg, 0.3);
        assert_eq!(m.propellant_at(-1.0).mdot_kg_s, 0.0);
        assert_eq!(m.propellant_at(3.0).mass_kg, 0.0);
        assert_eq!(m.propellant_at(3.0).mdot_kg_s, 0.0);
    }

    /// The mass rate equals the centred difference of the mass (the model is self-consistent).
    #[test]
    fn conserve_grain_mass_rate_matches_mass_derivative() {
        let m = motor(Propellant::Grains(grains()));
        let h = 1e-6;
        for t in [0.3, 0.9, 1.7, 2.5] {
            let d = (m.propellant_at(t + h).mass_kg - m.propellant_at(t - h).mass_kg) / (2.0 * h);
            // Rounding of ~3 kg at 1e-16 over 2e-6 s: ~1e-9 kg/s.
            assert!((d - m.propellant_at(t).mdot_kg_s).abs() < 1e-7, "t = {t}");
        }
    }

    /// The grain solver inverts the volume: V(r_i, h) rebuilt from the solution matches the
    /// mass to rounding, and h = h0 − 2(r_i − r_i0) by construction.
    #[test]
    fn analytic_grain_geometry_inverts_volume() {
        let g = grains();
        let m0 = g.initial_mass_kg();
        assert!((m0 - 2.955911961392022).abs() < 1e-12, "RocketPy Calisto propellant_initial_mass");
        for k in 0..=100 {
            let m = m0 * f64::from(k) / 100.0;
            let (r, h) = g.inner_radius_and_height_m(m);
            let back = 5.0 * 1815.0 * PI * (0.033f64.powi(2) - r * r) * h;
            assert!((back - m).abs() < 1e-12 * m0, "k = {k}: {back} vs {m}");
            assert!((0.015..=0.033).contains(&r));
        }
        // A grain short enough to burn out through its ends: h0/2 < r_o − r_i0.
        let short = Grains { initial_height_m: 0.01, ..grains() };
        let (r, h) = short.inner_radius_and_height_m(0.0);
        assert!((r - 0.02).abs() < 1e-15 && h.abs() < 1e-15, "ends meet at r_i0 + h0/2");
    }

    /// Newton's method converges quadratically, so the safeguarded solve needs only a handful of
    /// steps at any burnt fraction (the cost of a propellant query in the hot path).
    #[test]
    fn analytic_grain_solve_takes_few_steps() {
        for g in [
            grains(),
            Grains { initial_height_m: 0.01, ..grains() },
            Grains { initial_inner_radius_m: 0.0, ..grains() },
        ] {
            let r0 = g.initial_inner_radius_m;
            let r_end = g.burnout_inner_radius_m();
            let v0 = g.grain_volume_m3(r0);
            let mut worst = 0;
            for k in 1..1000 {
                let v = v0 * f64::from(k) / 1000.0;
                let (r, steps) = g.solve_inner_radius_m(v, v0, r0, r_end);
                assert!((g.grain_volume_m3(r) - v).abs() < 1e-12 * v0);
                worst = worst.max(steps);
            }
            // Quadratic convergence from the linear guess: observed at most 5 steps (4 for the
            // BATES grain); 8 leaves room for other geometries without hiding a regression to
            // bisection, which would need about 50.
            assert!(worst <= 8, "worst case {worst} steps");
        }
    }

    /// Steiner sum: for 5 grains at pitch p the squared offsets sum to 10 p².
    #[test]
    fn analytic_grain_inertia_at_ignition() {
        let g = grains();
        let m = g.initial_mass_kg();
        let (it, ia) = g.inertia_kgm2(m);
        let mg = m / 5.0;
        let p: f64 = 0.125;
        let own = 5.0 * mg * ((0.033f64.powi(2) + 0.015f64.powi(2)) / 4.0 + 0.12f64.powi(2) / 12.0);
        let steiner = mg * p * p * (4.0 + 1.0 + 0.0 + 1.0 + 4.0);
        assert!((it - (own + steiner)).abs() < 1e-14, "{it} vs {}", own + steiner);
        assert!((ia - 0.5 * m * (0.033f64.powi(2) + 0.015f64.powi(2))).abs() < 1e-15);
    }

    #[test]
    fn regress_thrust_at_pressure_follows_rocketpy() {
        let mut m = motor(Propellant::Grains(grains()));
        assert_eq!(m.thrust_at_pressure_n(2.0, 50_000.0), 50.0, "no reference pressure");
        m.reference_pressure_pa = Some(101_325.0);
        let a = PI * 0.02 * 0.02;
        let f = m.thrust_at_pressure_n(2.0, 50_000.0);
        assert!((f - (50.0 + 51_325.0 * a)).abs() < 1e-12);
        assert_eq!(m.thrust_at_pressure_n(3.5, 50_000.0), 0.0, "no correction after burnout");
        assert_eq!(m.thrust_at_pressure_n(2.99999, 1e9), 0.0, "floored at zero");
    }

    #[test]
    fn regress_validate_names_the_field() {
        let mut g = grains();
        g.initial_inner_radius_m = 0.04;
        let err = motor(Propellant::Grains(g)).validate().unwrap_err();
        assert!(
            matches!(&err, MotorError::Invalid { field, .. } if field == "propellant.grains.initial_inner_radius_m")
        );
        let mut m = motor(Propellant::Grains(grains()));
        m.dry_mass_kg = -1.0;
        assert_eq!(m.validate().unwrap_err().to_string(), "dry_mass_kg: must not be negative, got -1");
        m.dry_mass_kg = 0.0;
        m.curve = ThrustCurve::new(vec![(0.0, 0.0), (1.0, 0.0)]).unwrap();
        assert!(matches!(m.validate(), Err(MotorError::Invalid { field, .. }) if field == "curve"));
        let lumped = Propellant::Lumped { mass_kg: 0.0, cg_m: 0.0, length_m: 0.1, radius_m: 0.01 };
        assert!(
            matches!(motor(lumped).validate(), Err(MotorError::Invalid { field, .. }) if field == "propellant.mass_kg")
        );
    }

    #[test]
    fn regress_parse_eng_two_motors_crlf_latin1() {
        let text = b"; a comment\r\nA8 18 70 3-5 0.0033 0.01635 Estes\r\n0.041 0.512 ; trailing\r\n0.2 9\r\n0.73 0\r\n\r\n;next\r\nB6 18 70 0-4-6 0.0062 0.0193 Est\xe9s Co\r\n0 0\r\n0 2\r\n0.5 4\r\n0.5 4\r\n0.9 0";
        let motors = parse_eng(text).unwrap();
        assert_eq!(motors.len(), 2);
        assert_eq!(motors[0].designation, "A8");
        assert_eq!(motors[0].curve.knots_s(), &[0.0, 0.041, 0.2, 0.73]);
        assert!((motors[0].diameter_m - 0.018).abs() < 1e-15);
        assert_eq!(motors[1].manufacturer, "Estés Co");
        assert_eq!(motors[1].delays, "0-4-6");
        assert_eq!(motors[1].curve.knots_s(), &[0.0, 0.5, 0.9], "duplicate t = 0 and repeats dropped");
        assert_eq!(motors[1].curve.thrusts_n()[0], 2.0);
    }

    /// A tabulated propellant read through a flight's cursor gives `at`'s mass, centre and
    /// inertia bit for bit (the mass flow left out), with and without a tabulated flow, with a
    /// given and a cylinder's inertia: along the burn forward and back, at every time, a hair
    /// either side, beyond both ends and at NaN.
    #[test]
    fn regress_cursor_propellant_is_the_fresh_lookup() {
        let t_s: Vec<f64> = (0..12).map(|i| 0.1 + 0.3 * f64::from(i) + 0.01 * f64::from(i * i)).collect();
        let mass_kg: Vec<f64> = (0..12).map(|i| 4.0 * (1.0 - f64::from(i) / 11.0).powi(2)).collect();
        let secant: Vec<f64> = (0..11).map(|i| (mass_kg[i + 1] - mass_kg[i]) / (t_s[i + 1] - t_s[i])).collect();
        let mdot: Vec<f64> = (0..12).map(|i| if i == 11 { secant[10] } else { secant[i] }).collect();
        let cg_m: Vec<f64> = (0..12).map(|i| 0.5 + 0.01 * f64::from(i)).collect();
        let given = TableInertia::Given((0..12).map(|i| (0.3 - 0.02 * f64::from(i), 0.01)).collect());
        let cyl = TableInertia::Cylinder { length_m: 0.8, radius_m: 0.05 };
        let mut times: Vec<f64> = (0..3000).map(|i| 4.5 * f64::from(i) / 2999.0 - 0.2).collect();
        times.extend(times.clone().into_iter().rev());
        times.extend(t_s.iter().flat_map(|&t| [t.next_down(), t, t.next_up()]));
        times.extend([f64::NAN, -1.0, 99.0, 1.0]);
        for (flow, inertia) in
            [(Some(mdot.clone()), given.clone()), (None, cyl.clone()), (Some(mdot), cyl), (None, given)]
        {
            let table = PropellantTable::new(t_s.clone(), mass_kg.clone(), flow, cg_m.clone(), inertia).unwrap();
            let cursor = Cursor::new();
            for &t in &times {
                let (m, _, cg, (it, ia)) = table.at(t);
                let (m2, cg2, (it2, ia2)) = table.props_from(t, &cursor);
                assert_eq!([m, cg, it, ia].map(f64::to_bits), [m2, cg2, it2, ia2].map(f64::to_bits), "t = {t}");
            }
        }
    }

    #[test]
    fn regress_parse_eng_errors_carry_line() {
        let e = parse_eng(b"A8 18 70 3-5 0.0033 0.01635 Estes\n0.1 5\n0.05 3\n").unwrap_err();
        assert_eq!(
            e,
            MotorError::Eng { line: 3, reason: "time 0.05 s is not after the previous point's 0.1 s".into() }
        );
        let e = parse_eng(b";x\n0.1 5\n").unwrap_err();
        assert!(matches!(e, MotorError::Eng { line: 2, .. }));
        let e = parse_eng(b"A8 18 70 3-5 0.0033 0.01635 Estes\n0.1 5 6\n").unwrap_err();
        assert!(matches!(e, MotorError::Eng { line: 2, .. }));
        let e = parse_eng(b"A8 18 x 3-5 0.0033 0.01635 Estes\n0.1 5\n").unwrap_err();
        assert_eq!(e.to_string(), "line 1: length (mm) `x` is not a finite number");
        let e = parse_eng(b"; only comments\n\n").unwrap_err();
        assert!(matches!(e, MotorError::Eng { .. }));
        let e = parse_eng(b"A8 18 70 3-5 0.0033 0.01635 Estes\n\n").unwrap_err();
        assert!(matches!(e, MotorError::Eng { line: 1, .. }), "a header without points: {e}");
    }
}
