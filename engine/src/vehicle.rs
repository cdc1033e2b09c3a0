//! The vehicle as the equations of motion see it: the dry airframe, the motors at their
//! stations, the aerodynamics and the rail guides; its mass properties at a time, and their time
//! derivatives by central differences kept inside the current integration interval (spec:
//! Equations of motion, "Time derivatives of the mass properties").

use crate::aero::Aerodynamics;
use crate::cursor::Cursor;
use crate::frames::{Body, Mat3, Vec3};
use crate::mass::RigidBody;
use crate::motor::Motor;

/// Errors in the vehicle's description.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum VehicleError {
    /// A field out of range.
    #[error("{field}: {reason}")]
    Invalid {
        /// The field at fault.
        field: String,
        /// Why.
        reason: String,
    },
}

/// A motor mounted on the airframe.
#[derive(Clone, Debug, PartialEq)]
pub struct MotorMount {
    /// The motor.
    pub motor: Motor,
    /// Station of its nozzle exit plane, m aft of the nose tip; the motor points forward from it.
    pub nozzle_station_m: f64,
    /// Ignition time, s after the start of the flight.
    pub ignition_s: f64,
}

impl MotorMount {
    /// Burnout time, s after the start of the flight.
    #[inline]
    pub fn burnout_s(&self) -> f64 {
        self.ignition_s + self.motor.burn_time_s()
    }
    /// The nozzle exit n_k as a body vector from the nose tip.
    #[inline]
    pub fn nozzle(&self) -> Vec3<Body> {
        Vec3::new(0.0, 0.0, -self.nozzle_station_m)
    }
}

/// A rail guide (button or lug): its axial extent, stations aft of the nose tip.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Guide {
    /// Forward edge, m aft of the nose tip.
    pub fore_station_m: f64,
    /// Aft edge, m aft of the nose tip.
    pub aft_station_m: f64,
}

/// The whole vehicle.
#[derive(Clone, Debug, PartialEq)]
pub struct Vehicle {
    /// The airframe without motors (every dry part that is not a motor).
    pub airframe: RigidBody,
    /// The motors.
    pub motors: Vec<MotorMount>,
    /// The aerodynamics.
    pub aero: Aerodynamics,
    /// Rail guides; none means the rocket is guided until its aft end leaves the rail.
    pub guides: Vec<Guide>,
    /// Station of the body's aft end, m aft of the nose tip.
    pub aft_end_station_m: f64,
    /// How far the furthest fin set reaches past the body's aft end, m, if it does (a design
    /// warning, `stability`).
    pub fins_past_aft_end_m: Option<f64>,
    /// Lines of action off the axis, for a rocket built off true (none for one on its axis).
    pub offsets: Offsets,
}

/// Where the aerodynamic force and the thrust act off the rocket's axis: each a lateral offset
/// e = (e_x, e_y, 0) in body axes, m, from the axis the centre of mass lies on, which adds the
/// moment e × F about any point of the axis (RocketPy 1.13.0 `Rocket.add_cp_eccentricity` and
/// `add_thrust_eccentricity`; its `Flight.u_dot`: M₁ += e_y F_z, M₂ −= e_x F_z,
/// M₃ += e_x F_y − e_y F_x). `None` is an offset of zero, flown without the term.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Offsets {
    /// The aerodynamic force's line (the centres of pressure and the drag), m.
    pub aero_m: Option<Vec3<Body>>,
    /// The thrust's line, every motor's, m.
    pub thrust_m: Option<Vec3<Body>>,
}

/// Mass properties of the assembly at one time.
#[derive(Clone, Copy, Debug)]
pub struct MassProps {
    /// Mass, kg.
    pub m_kg: f64,
    /// Centre of mass r from the nose tip, body axes.
    pub r: Vec3<Body>,
    /// Inertia about the nose tip O.
    pub i_o: Mat3<Body>,
}

/// Mass properties with their time derivatives, as the equations of motion use them.
#[derive(Clone, Copy, Debug)]
pub struct MassState {
    /// The properties at t.
    pub p: MassProps,
    /// ṁ, kg/s.
    pub mdot: f64,
    /// r′, m/s.
    pub r_dot: Vec3<Body>,
    /// r″, m/s².
    pub r_ddot: Vec3<Body>,
    /// I_O′, kg·m²/s.
    pub i_o_dot: Mat3<Body>,
}

/// The dry parts' mass (kg), first moment about the nose tip (kg·m, body axes) and inertia
/// about the nose tip.
pub(crate) type DryMoments = (f64, Vec3<Body>, Mat3<Body>);

/// Adds a propellant of mass `p_kg` centred on the axis at c = (0, 0, z), with its own inertia
/// (it, ia) about its centre: its Steiner term m(|c|² 1 − c cᵀ) is diag(m z², m z², 0), added in
/// the order the full tensors would add it (the same bits, without the products of zeros).
#[inline]
pub(crate) fn add_on_axis(
    m: &mut f64,
    first: &mut Vec3<Body>,
    diag: &mut [f64; 3],
    p_kg: f64,
    z: f64,
    (it, ia): (f64, f64),
) {
    *m += p_kg;
    *first += Vec3::new(0.0, 0.0, z) * p_kg;
    let st = z * z * p_kg;
    diag[0] = (diag[0] + it) + st;
    diag[1] = (diag[1] + it) + st;
    diag[2] = (diag[2] + ia) + 0.0;
}

/// What changes in the assembly's mass properties as the propellant burns: the mass, the first
/// moment about the nose tip and the diagonal of the inertia about it.
#[derive(Clone, Copy)]
struct Sums {
    m: f64,
    first: Vec3<Body>,
    diag: [f64; 3],
}

/// The mass properties from the dry parts and a time's sums: the dry inertia with its diagonal
/// replaced.
#[inline]
fn props_from(dry: &DryMoments, s: &Sums) -> MassProps {
    let mut i_o = dry.2;
    for (j, d) in s.diag.iter().enumerate() {
        i_o.m[(j, j)] = *d;
    }
    MassProps { m_kg: s.m, r: s.first * (1.0 / s.m), i_o }
}

/// Half-width of the central differences, s (spec: 1e-4 s).
pub const DIFF_HALF_WIDTH_S: f64 = 1e-4;
/// Intervals shorter than this get zero rates: differences would be rounding noise (spec).
pub const MIN_DIFF_INTERVAL_S: f64 = 2e-5;

impl Vehicle {
    /// Checks the numbers the equations rely on.
    pub fn validate(&self) -> Result<(), VehicleError> {
        let bad = |field: String, reason: &str| Err(VehicleError::Invalid { field, reason: reason.into() });
        let a = &self.airframe;
        if !(a.mass_kg > 0.0 && a.mass_kg.is_finite()) {
            return bad("airframe.mass_kg".into(), "must be positive and finite");
        }
        if !a.cg_station_m.is_finite() || a.inertia_cg.m.iter().any(|v| !v.is_finite()) {
            return bad("airframe".into(), "centre of mass and inertia must be finite");
        }
        if (0..3).any(|i| a.inertia_cg.m[(i, i)] <= 0.0) {
            return bad("airframe.inertia".into(), "principal moments must be positive");
        }
        for (k, mm) in self.motors.iter().enumerate() {
            if let Err(e) = mm.motor.validate() {
                return bad(format!("motors[{k}]"), &e.to_string());
            }
            if !mm.nozzle_station_m.is_finite() {
                return bad(format!("motors[{k}].nozzle_station_m"), "must be finite");
            }
            if !(mm.ignition_s >= 0.0 && mm.ignition_s.is_finite()) {
                return bad(format!("motors[{k}].ignition_s"), "must be finite and not negative");
            }
        }
        for (k, g) in self.guides.iter().enumerate() {
            if !(g.fore_station_m.is_finite() && g.aft_station_m >= g.fore_station_m) {
                return bad(format!("guides[{k}]"), "aft edge must be at or aft of the fore edge");
            }
        }
        if let Err(e) = self.aero.validate() {
            return bad("aero".into(), &e.to_string());
        }
        // An offset is a build error of millimetres; one past the body is a unit or sign slip.
        let radius = (self.aero.reference_area_m2 / core::f64::consts::PI).sqrt();
        for (field, e) in [("offsets.aero_m", self.offsets.aero_m), ("offsets.thrust_m", self.offsets.thrust_m)] {
            if let Some(e) = e {
                if !(e.x().is_finite() && e.y().is_finite() && e.z() == 0.0) {
                    return bad(field.into(), "must be finite and across the axis");
                }
                if e.norm() > radius {
                    return bad(
                        field.into(),
                        &format!("{} m from the axis is outside the body (radius {radius} m)", e.norm()),
                    );
                }
            }
        }
        Ok(())
    }

    /// The last burnout, s (0 with no motors).
    pub fn last_burnout_s(&self) -> f64 {
        self.motors.iter().map(MotorMount::burnout_s).fold(0.0, f64::max)
    }

    /// Station of the vehicle's aft end: the body's aft end or the aft-most nozzle exit.
    pub fn aft_station_m(&self) -> f64 {
        self.motors.iter().map(|m| m.nozzle_station_m).fold(self.aft_end_station_m, f64::max)
    }

    /// Station of the aft edge of the aft-most guide, or the aft end with no guides.
    pub fn last_guide_station_m(&self) -> f64 {
        if self.guides.is_empty() {
            self.aft_station_m()
        } else {
            self.guides.iter().map(|g| g.aft_station_m).fold(f64::NEG_INFINITY, f64::max)
        }
    }

    /// The dry vehicle (airframe and every motor's dry parts) as one rigid body: the centre of
    /// dry mass is the point RocketPy reports its speeds and accelerations at.
    pub fn dry(&self) -> RigidBody {
        let (m, first, i_o) = self.dry_moments();
        let r = first / m;
        RigidBody { mass_kg: m, cg_station_m: -r.z(), inertia_cg: i_o - Mat3::steiner(m, &r) }
    }

    /// The dry parts' mass, first moment about O and inertia about O: the airframe and every
    /// motor's case, at the motor's station. A flight computes them once (`DryMoments`).
    pub(crate) fn dry_moments(&self) -> DryMoments {
        let a = &self.airframe;
        let mut m = a.mass_kg;
        let mut first = a.cg() * a.mass_kg;
        let mut i_o = a.inertia_o();
        for mm in &self.motors {
            let mo = &mm.motor;
            let c = Vec3::new(0.0, 0.0, -mm.nozzle_station_m + mo.dry_cg_m);
            m += mo.dry_mass_kg;
            first += c * mo.dry_mass_kg;
            i_o = i_o + cyl_inertia(mo.dry_inertia_kgm2) + Mat3::steiner(mo.dry_mass_kg, &c);
        }
        (m, first, i_o)
    }

    /// Mass properties at time `t_s`. `burning[k]` says whether motor k burns in the current
    /// interval: a burning motor is evaluated at its one-sided limit inside the burn, t clamped
    /// to [ignition, burnout] (spec: "Motors at the ends of an interval").
    pub fn mass_props(&self, t_s: f64, burning: &[bool]) -> MassProps {
        self.mass_props_on(&self.dry_moments(), t_s, burning)
    }

    /// `mass_props` on the dry parts' moments computed once.
    pub(crate) fn mass_props_on(&self, dry: &DryMoments, t_s: f64, burning: &[bool]) -> MassProps {
        props_from(dry, &self.sums_keeping(dry, t_s, burning, &mut [], &[]))
    }

    /// The assembly's mass, first moment and inertia diagonal at `t_s` (all the propellant
    /// changes: it sits on the axis), writing each motor's propellant mass into
    /// `propellant_kg` as far as it reaches; motor k's tabulated propellant, if any, is read from
    /// `cursors[k]` where there is one (the same values).
    fn sums_keeping(
        &self,
        dry: &DryMoments,
        t_s: f64,
        burning: &[bool],
        propellant_kg: &mut [f64],
        cursors: &[Cursor],
    ) -> Sums {
        let (mut m, mut first, i_o) = (dry.0, dry.1, &dry.2.m);
        let mut diag = [i_o[(0, 0)], i_o[(1, 1)], i_o[(2, 2)]];
        for (k, mm) in self.motors.iter().enumerate() {
            let s = mm.nozzle_station_m;
            // Propellant, at its one-sided limit while burning.
            let t_rel = motor_time(mm, t_s, burning.get(k).copied().unwrap_or(false));
            let (p_kg, cg_m, (it, ia)) = match cursors.get(k) {
                Some(c) => mm.motor.propellant_props_from(t_rel, c),
                None => mm.motor.propellant_props(t_rel),
            };
            if let Some(slot) = propellant_kg.get_mut(k) {
                *slot = p_kg;
            }
            if p_kg > 0.0 {
                add_on_axis(&mut m, &mut first, &mut diag, p_kg, -s + cg_m, (it, ia));
            }
        }
        Sums { m, first, diag }
    }

    /// Propellant mass of motor k at `t_s` (one-sided while burning).
    #[inline]
    pub fn motor_mass_kg(&self, k: usize, t_s: f64, burning: bool) -> f64 {
        let mm = &self.motors[k];
        mm.motor.propellant_mass_kg(motor_time(mm, t_s, burning))
    }

    /// Mass properties and their rates at `t_s`, inside the integration interval
    /// [`ta`, `tb`]. Central differences with half-width 1e-4 s whose stencil stays inside the
    /// interval: near an end the derivative is taken at the nearest valid centre and extended
    /// linearly; on intervals shorter than 2e-5 s, and once every motor has burnt out, the rates
    /// are zero (spec: Equations of motion).
    pub fn mass_state(&self, t_s: f64, interval: (f64, f64), burning: &[bool], any_burning: bool) -> MassState {
        self.mass_state_from(&self.dry_moments(), t_s, interval, burning, any_burning, &mut [], &[])
    }

    /// `mass_state` on the dry parts' moments computed once, with a flight's cursor into each
    /// motor's tabulated propellant (`crate::cursor`; none: the table searched afresh, the same
    /// bits). `rates[k]`, for the motors it reaches, receives motor k's (ṁ_k, m̈_k) from the same
    /// differences: what `motor_rates` gives, bit for bit, without evaluating the propellant
    /// again.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn mass_state_from(
        &self,
        dry: &DryMoments,
        t_s: f64,
        interval: (f64, f64),
        burning: &[bool],
        any_burning: bool,
        rates: &mut [(f64, f64)],
        cursors: &[Cursor],
    ) -> MassState {
        const KEPT: usize = 4;
        let n_kept = self.motors.len().min(KEPT).min(rates.len());
        let (mut at_t, mut lo_kg, mut mid_kg, mut hi_kg) = ([0.0; KEPT], [0.0; KEPT], [0.0; KEPT], [0.0; KEPT]);
        let at = self.sums_keeping(dry, t_s, burning, &mut at_t[..n_kept], cursors);
        let p = props_from(dry, &at);
        for r in rates.iter_mut() {
            *r = (0.0, 0.0);
        }
        let (ta, tb) = interval;
        if !any_burning || tb - ta < MIN_DIFF_INTERVAL_S {
            return MassState { p, mdot: 0.0, r_dot: Vec3::zeros(), r_ddot: Vec3::zeros(), i_o_dot: Mat3::zeros() };
        }
        let h = DIFF_HALF_WIDTH_S.min(0.5 * (tb - ta));
        let tc = t_s.clamp(ta + h, tb - h);
        // The differences of the assembled properties: only the mass, the centre and the
        // inertia's diagonal change (the off-diagonal entries are the dry parts' at every time,
        // so their differences are exactly zero).
        let (lo, mid, hi) = if tc == t_s {
            mid_kg = at_t;
            (
                self.sums_keeping(dry, tc - h, burning, &mut lo_kg[..n_kept], cursors),
                at,
                self.sums_keeping(dry, tc + h, burning, &mut hi_kg[..n_kept], cursors),
            )
        } else {
            (
                self.sums_keeping(dry, tc - h, burning, &mut lo_kg[..n_kept], cursors),
                self.sums_keeping(dry, tc, burning, &mut mid_kg[..n_kept], cursors),
                self.sums_keeping(dry, tc + h, burning, &mut hi_kg[..n_kept], cursors),
            )
        };
        let (r_lo, r_mid, r_hi) = (lo.first * (1.0 / lo.m), mid.first * (1.0 / mid.m), hi.first * (1.0 / hi.m));
        // Each motor's rates as `motor_rates` takes them; the ones beyond the kept few by it.
        for (k, r) in rates.iter_mut().enumerate().take(self.motors.len()) {
            if !burning.get(k).copied().unwrap_or(false) {
                continue;
            }
            *r = if k < n_kept {
                let (l, c, u) = (lo_kg[k], mid_kg[k], hi_kg[k]);
                let mddot = (u - 2.0 * c + l) / (h * h);
                ((u - l) * 0.5 / h + mddot * (t_s - tc), mddot)
            } else {
                self.motor_rates(k, t_s, interval, true)
            };
        }
        let inv2h = 0.5 / h;
        let invh2 = 1.0 / (h * h);
        let dt = t_s - tc;
        let mdot_c = (hi.m - lo.m) * inv2h;
        let mddot = (hi.m - 2.0 * mid.m + lo.m) * invh2;
        let r_dot_c = (r_hi - r_lo) * inv2h;
        let r_ddot = (r_hi - r_mid * 2.0 + r_lo) * invh2;
        let i_o_dot = Mat3::diag(
            (hi.diag[0] - lo.diag[0]) * inv2h,
            (hi.diag[1] - lo.diag[1]) * inv2h,
            (hi.diag[2] - lo.diag[2]) * inv2h,
        );
        MassState { p, mdot: mdot_c + mddot * dt, r_dot: r_dot_c + r_ddot * dt, r_ddot, i_o_dot }
    }

    /// Each motor's mass rate ṁ_k and mass acceleration m̈_k at `t_s`, by the same differences.
    pub fn motor_rates(&self, k: usize, t_s: f64, interval: (f64, f64), burning: bool) -> (f64, f64) {
        let (ta, tb) = interval;
        if !burning || tb - ta < MIN_DIFF_INTERVAL_S {
            return (0.0, 0.0);
        }
        let h = DIFF_HALF_WIDTH_S.min(0.5 * (tb - ta));
        let tc = t_s.clamp(ta + h, tb - h);
        let lo = self.motor_mass_kg(k, tc - h, burning);
        let mid = self.motor_mass_kg(k, tc, burning);
        let hi = self.motor_mass_kg(k, tc + h, burning);
        let mddot = (hi - 2.0 * mid + lo) / (h * h);
        ((hi - lo) * 0.5 / h + mddot * (t_s - tc), mddot)
    }
}

/// The time into motor `mm`'s burn at flight time `t_s`: clamped into the burn while it burns
/// in the current interval, so that the interval's end sees the burning motor.
#[inline]
pub(crate) fn motor_time(mm: &MotorMount, t_s: f64, burning: bool) -> f64 {
    let t_rel = t_s - mm.ignition_s;
    if burning {
        t_rel.clamp(0.0, mm.motor.burn_time_s())
    } else {
        t_rel
    }
}

#[inline]
fn cyl_inertia((transverse, axial): (f64, f64)) -> Mat3<Body> {
    Mat3::diag(transverse, transverse, axial)
}
