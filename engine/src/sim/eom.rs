//! The equations of motion in every phase: the derivative of the 13-component state at (t, y)
//! on the pad, on the rail, in free flight and under a canopy, and the sample of everything
//! derived there (spec: Equations of motion, Aerodynamics in flight, Phases).

use crate::cursor::Cursor;
use crate::frames::{Attitude, Body, Launch, Mat3, Vec3};
use crate::ode::System;
use crate::recorder::{Phase, Sample};
use crate::vehicle::{motor_time, Vehicle};

use super::{SimError, Simulation, State, N};

/// Sum of open parachute drag areas, and whether any is open.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Chutes {
    pub(super) cd_s_m2: f64,
    /// Σ V_a of the open canopies, m³: their added mass is ρ Σ V_a.
    pub(super) added_air_m3: f64,
}

/// What the derivative depends on besides (t, y): the phase and the current interval.
pub(super) struct Ctx<'a> {
    pub(super) sim: &'a Simulation,
    pub(super) phase: Phase,
    pub(super) interval: (f64, f64),
    pub(super) burning: Vec<bool>,
    pub(super) any_burning: bool,
    pub(super) chutes: Chutes,
    /// Rail axis in L (pad and rail phases).
    pub(super) axis: Vec3<Launch>,
    /// Nose-tip position at the start (for rail travel).
    pub(super) r_o0: Vec3<Launch>,
    /// The mass properties over an interval where no motor burns (they are constant there),
    /// with the inverse of the inertia about the centre of mass.
    pub(super) fixed_mass: Option<crate::vehicle::MassProps>,
    pub(super) fixed_ic_inv: Option<nalgebra::Matrix3<f64>>,
    /// Over an interval where motors burn: the mass properties in closed form with their exact
    /// rates (`burn`), or `None` to take them by central differences.
    pub(super) burn: Option<crate::burn::BurnInterval>,
    /// The dry parts' moments, which every mass property sums the propellant onto.
    pub(super) dry: crate::vehicle::DryMoments,
    /// Under a canopy with no motor burning: the centre of mass's offset from the nose tip in
    /// L, R(q) r, constant because the attitude and the mass are (set where an interval
    /// starts, with the state at hand).
    pub(super) descent_offset: Option<Vec3<Launch>>,
    /// Each motor's nozzle gyration tensor S_k = (r_e²/4) diag(1, 1, 2) + |n|² 1 − n nᵀ about
    /// the nose tip (spec: T21), constant through the flight.
    pub(super) nozzle_gyration: Vec<Mat3<Body>>,
    /// The burning motors' nozzle exit area, m² (set with the interval): the part of the base
    /// that has no base drag under power.
    pub(super) exit_area_m2: f64,
    /// The last derivative's (t, y) and sample: the integrator's last stage is at the step's
    /// end, so the step-end sample and event probes there reuse it. Boxed and written in
    /// place: moving a sample at every evaluation cost 6% of a flight.
    pub(super) last: Option<Box<LastEval>>,
    /// Each air brake's deployment level over the current interval (constant there: its changes
    /// are stop times), and whether any is deployed.
    pub(super) brake_levels: Vec<f64>,
    pub(super) brakes_deployed: bool,
    /// The flight's cursors into the tables it reads at every evaluation (`crate::cursor`).
    pub(super) cursors: Cursors,
}

/// Where the last lookup in each of a flight's tables landed: the table atmosphere, the wind
/// table, each motor's tabulated propellant and each motor's thrust curve. Hints only: every
/// lookup gives the binary search's segment whatever they hold.
#[derive(Debug, Default)]
pub(super) struct Cursors {
    pub(super) air: Cursor,
    pub(super) wind: Cursor,
    pub(super) propellant: Vec<Cursor>,
    pub(super) thrust: Vec<Cursor>,
}

impl Cursors {
    /// Cursors for a vehicle of `motors` motors.
    pub(super) fn new(motors: usize) -> Self {
        Self {
            air: Cursor::new(),
            wind: Cursor::new(),
            propellant: vec![Cursor::new(); motors],
            thrust: vec![Cursor::new(); motors],
        }
    }
}

/// The point and the sample of the last derivative evaluation (t is NaN when they no longer
/// hold: NaN matches no time, and the box is kept for the next evaluation).
pub(super) struct LastEval {
    pub(super) t: f64,
    pub(super) y: State,
    pub(super) s: Sample,
}

/// Everything the derivative computes, kept for the sample.
pub(super) struct Eval {
    pub(super) dy: State,
    pub(super) s: Sample,
    /// On the pad and the rail: the net force along the rail, T20·z_B − μ|T20_⊥|, N.
    pub(super) rail_force_n: f64,
}

/// The total angle of attack, between z_B and the airflow at the centre of mass, rad.
#[inline]
pub(super) fn angle_of_attack(s: &Sample) -> f64 {
    if s.airspeed_m_s > 0.0 {
        (s.axial_airspeed_m_s / s.airspeed_m_s).clamp(-1.0, 1.0).acos()
    } else {
        0.0
    }
}

/// Each motor's nozzle gyration tensor S_k = (r_e²/4) diag(1, 1, 2) + |n|² 1 − n nᵀ about the
/// nose tip (spec: T21).
pub(super) fn nozzle_gyration(veh: &Vehicle) -> Vec<Mat3<Body>> {
    veh.motors
        .iter()
        .map(|mm| {
            let re2 = mm.motor.nozzle_exit_radius_m.powi(2);
            Mat3::diag(0.25 * re2, 0.25 * re2, 0.5 * re2) + Mat3::steiner(1.0, &mm.nozzle())
        })
        .collect()
}

/// The state's attitude as the matrix turning body axes into L, from the quaternion of any
/// length (the same rotation as the normalized one's, spec: State).
#[inline]
pub(super) fn attitude_matrix(y: &State) -> crate::frames::RotMatrix<Body, Launch> {
    crate::frames::RotMatrix::from_wxyz(y[6], y[7], y[8], y[9])
}

/// The state's attitude, normalized (spec: State): by one square root and one division.
#[inline]
pub(super) fn quat_of(y: &State) -> Attitude {
    let k = 1.0 / (y[6] * y[6] + y[7] * y[7] + y[8] * y[8] + y[9] * y[9]).sqrt();
    Attitude::from_unit(nalgebra::UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(
        y[6] * k,
        y[7] * k,
        y[8] * k,
        y[9] * k,
    )))
}

/// q̇ = ½ q ⊗ (0, ω) for the normalized q, as (w, x, y, z) (spec: Equations of motion).
/// Written out in nalgebra's order of the Hamilton product, the products with ω's zero scalar
/// part included: the same bits as `q * Quaternion::new(0, ω) * 0.5` (dropping
/// them could flip the sign of an exact zero), without the call nalgebra's product was.
#[inline(always)]
fn attitude_rate(q: &nalgebra::Quaternion<f64>, w: &Vec3<Body>) -> [f64; 4] {
    let (qw, qx, qy, qz) = (q.w, q.i, q.j, q.k);
    let (wx, wy, wz) = (w.x(), w.y(), w.z());
    [
        (qw * 0.0 - qx * wx - qy * wy - qz * wz) * 0.5,
        (qw * wx + qx * 0.0 + qy * wz - qz * wy) * 0.5,
        (qw * wy - qx * wz + qy * 0.0 + qz * wx) * 0.5,
        (qw * wz + qx * wy - qy * wx + qz * 0.0) * 0.5,
    ]
}

/// Whether every component is finite, by one test: x − x is 0 for a finite x and NaN for an
/// infinity or a NaN, so the sum of the differences is 0 exactly when all are finite (a test
/// and a branch for each component were 3% of a derivative; 0·x in place of x − x measured
/// 0.1% slower).
#[inline(always)]
#[allow(clippy::eq_op, reason = "x − x is the finiteness test")]
fn all_finite(v: &State) -> bool {
    v.iter().fold(0.0, |acc, &x| acc + (x - x)) == 0.0
}

/// A force term's contribution: a force in body axes and its moment about the nose tip O.
#[derive(Clone, Copy, Debug)]
struct Wrench {
    force: Vec3<Body>,
    moment: Vec3<Body>,
}

/// The weight: normal gravity and the Coriolis force −2m Ω×v at the centre of mass (spec: W),
/// in L and in body axes.
#[inline]
fn weight(g: Vec3<Launch>, omega_e: Vec3<Launch>, m: f64, v_cm: Vec3<Launch>) -> Vec3<Launch> {
    g * m - omega_e.cross(&v_cm) * (2.0 * m)
}

/// The point mass's acceleration under the open canopies: (W + D)/m, or with their added mass
/// m_a = ρ V_a in the inertia alone, (m g + D)/(m + m_a) − 2 Ω × v (RocketPy 1.13.0
/// `Flight.u_dot_parachute`; ADR 0010 amendment). Without added mass the arithmetic is the one
/// before it existed, bit for bit.
#[inline]
fn descent_accel(
    g: Vec3<Launch>,
    omega_e: Vec3<Launch>,
    m: f64,
    v_cm: Vec3<Launch>,
    drag: Vec3<Launch>,
    rho: f64,
    added_air_m3: f64,
) -> Vec3<Launch> {
    if added_air_m3 > 0.0 {
        (g * m + drag) * (1.0 / (m + rho * added_air_m3)) - omega_e.cross(&v_cm) * 2.0
    } else {
        (weight(g, omega_e, m, v_cm) + drag) * (1.0 / m)
    }
}

/// The motors' terms of the equations (spec: T03, T04, the thrust moment M_T and the jet's
/// Σ ṁ_k S_k), summed over the burning motors.
struct Propulsion {
    thrust_n: f64,
    t03: Vec3<Body>,
    t04: Vec3<Body>,
    thrust_moment: Vec3<Body>,
    jet: Mat3<Body>,
}

impl Ctx<'_> {
    /// The motors' terms at t, with the mass state `ms` and each burning motor's (ṁ_k, m̈_k)
    /// in `rates` (spec: T03, T04; Measured thrust curves and the internal-momentum terms).
    #[inline]
    fn propulsion(
        &self,
        t: f64,
        ms: &crate::vehicle::MassState,
        rates: &[(f64, f64); 4],
        pressure_pa: f64,
    ) -> Propulsion {
        let veh = &self.sim.vehicle;
        let (m, r) = (ms.p.m_kg, ms.p.r);
        let mut thrust = 0.0;
        let mut sum_mdot_nr = Vec3::<Body>::zeros();
        let mut sum_mddot_nr = Vec3::<Body>::zeros();
        let mut sum_mdot_s = Mat3::<Body>::zeros();
        let mut m_t = Vec3::<Body>::zeros();
        // With no motor burning every one of these terms is zero (the mass properties are
        // fixed): the loop and the sums below are skipped.
        let motors: &[crate::vehicle::MotorMount] = if self.any_burning { &veh.motors } else { &[] };
        for (k, mm) in motors.iter().enumerate() {
            if !self.burning[k] {
                continue;
            }
            let tk = mm.motor.thrust_while_burning_n(motor_time(mm, t, true), pressure_pa, &self.cursors.thrust[k]);
            thrust += tk;
            let n = mm.nozzle();
            m_t += n.cross(&Vec3::new(0.0, 0.0, tk));
            // Kept whenever the motor burns, even where ṁ is zero (the thrust's end at burnout):
            // m̈ is not, and dropping its term there put a jump into the last stage of the step
            // that ends at burnout (decision 0030).
            let (mdot_k, mddot_k) = match rates.get(k) {
                Some(r) => *r,
                None => veh.motor_rates(k, t, self.interval, true),
            };
            let nr = n - r;
            sum_mdot_nr += nr * mdot_k;
            sum_mddot_nr += nr * mddot_k;
            sum_mdot_s = sum_mdot_s + self.nozzle_gyration[k] * mdot_k;
        }
        let thrust_b = Vec3::<Body>::new(0.0, 0.0, thrust);
        if let Some(e) = veh.offsets.thrust_m {
            m_t += e.cross(&thrust_b);
        }
        Propulsion {
            thrust_n: thrust,
            t03: sum_mdot_nr * 2.0 - ms.r_dot * (2.0 * m),
            t04: thrust_b - ms.r_ddot * m - ms.r_dot * (2.0 * ms.mdot) + sum_mddot_nr,
            thrust_moment: m_t,
            jet: sum_mdot_s,
        }
    }

    /// The aerodynamic force and moment about O (spec: Aerodynamics in flight), from the one
    /// loads call of `aero`, at the flow of the nose tip and the centre of mass.
    #[inline]
    #[allow(clippy::too_many_arguments)]
    fn aerodynamics(
        &self,
        t: f64,
        v_o_air: Vec3<Body>,
        v_air_b: Vec3<Body>,
        w: Vec3<Body>,
        speed: f64,
        mach: f64,
        air: &crate::atmosphere::Air,
    ) -> Result<Wrench, SimError> {
        let aero = &self.sim.vehicle.aero;
        if aero.out_of_range(mach) {
            return Err(SimError::Aero { mach, t_s: t });
        }
        let full_base = self.sim.settings.full_base_drag_under_power;
        let flow = crate::aero::Flow {
            v_o_air,
            v_cm_air: v_air_b,
            omega: w,
            speed_m_s: speed,
            mach,
            rho_kg_m3: air.density_kg_m3,
            viscosity_pa_s: air.dynamic_viscosity_pa_s,
            powered: self.any_burning && !full_base,
            exit_area_m2: if full_base { 0.0 } else { self.exit_area_m2 },
        };
        let l = if self.brakes_deployed {
            // Deployed air brakes replace or add to the rocket's drag area (crate::brakes).
            let brakes = |cd_a: f64| crate::brakes::drag_area_m2(&self.sim.air_brakes, &self.brake_levels, mach, cd_a);
            aero.loads_with(&flow, Some(&brakes))
        } else {
            aero.loads(&flow)
        };
        let moment = match self.sim.vehicle.offsets.aero_m {
            Some(e) => l.moment + e.cross(&l.force),
            None => l.moment,
        };
        Ok(Wrench { force: l.force, moment })
    }

    /// The derivative and the sample at (t, y).
    pub(super) fn eval(&self, t: f64, y: &State) -> Result<Eval, SimError> {
        let mut dy = [0.0; N];
        let mut s = Sample::default();
        let rail_force_n = self.eval_into::<true>(t, y, &mut dy, &mut s)?;
        Ok(Eval { dy, s, rail_force_n })
    }

    /// The derivative at (t, y) into `dy_out` (which holds no derivative after an error) and,
    /// with `SAMPLE`, the sample into `s_out`; returns the net force along the rail on the pad
    /// and the rail (T20·z_B − μ|T20_⊥|, N), zero otherwise. The inner stages of a step need no sample: without it the compiler drops
    /// what only the sample uses.
    ///
    /// The equations are the sum of their force terms (spec: T20, T21): the weight, the
    /// aerodynamic loads (or, under a canopy, the canopy's drag) and the motors' terms, then the
    /// rigid body's rotation terms, in each phase's constraint.
    #[inline]
    pub(super) fn eval_into<const SAMPLE: bool>(
        &self,
        t: f64,
        y: &State,
        dy_out: &mut State,
        s_out: &mut Sample,
    ) -> Result<f64, SimError> {
        #[cfg(test)]
        super::DERIVATIVE_CALLS.with(|c| c.set(c.get() + 1));
        let sim = self.sim;
        let veh = &sim.vehicle;
        let earth = &sim.env.earth;
        let r_o = Vec3::<Launch>::new(y[0], y[1], y[2]);
        let v_o = Vec3::<Launch>::new(y[3], y[4], y[5]);
        if let (false, Some(offset)) = (SAMPLE, self.descent_offset) {
            // A step's inner stages under a canopy need the point mass's acceleration alone:
            // the same arithmetic as below, without what only the sample or the body uses.
            let m = self.fixed_mass.map_or(f64::NAN, |p| p.m_kg);
            let local = earth.local(&(r_o + offset));
            let h_asl = local.h_m - earth.geoid_undulation_m();
            let (air, _) = sim
                .env
                .atmosphere
                .air_for_flight::<false>(h_asl, &self.cursors.air)
                .map_err(|source| SimError::Atmosphere { t_s: t, source })?;
            let wind = sim.env.wind.at_from(h_asl, &self.cursors.wind);
            let v_rel = v_o - wind;
            let drag = v_rel * (-0.5 * air.density_kg_m3 * self.chutes.cd_s_m2 * v_rel.norm());
            let a = descent_accel(
                local.gravity,
                earth.rotation(),
                m,
                v_o,
                drag,
                air.density_kg_m3,
                self.chutes.added_air_m3,
            );
            *dy_out = [y[3], y[4], y[5], a.x(), a.y(), a.z(), 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
            if !all_finite(dy_out) {
                return Err(SimError::NonFinite { t_s: t, stage: "derivative" });
            }
            return Ok(0.0);
        }
        let rot = quat_of(y);
        // Body → L as a matrix, and L → body by its transpose.
        let rm = attitude_matrix(y);
        let free = self.phase == Phase::Free;
        let w = if free { Vec3::<Body>::new(y[10], y[11], y[12]) } else { Vec3::zeros() };

        // Each burning motor's (ṁ_k, m̈_k), from the mass properties' own differences.
        let mut rates = [(0.0, 0.0); 4];
        let ms = match &self.fixed_mass {
            Some(p) => crate::vehicle::MassState {
                p: *p,
                mdot: 0.0,
                r_dot: Vec3::zeros(),
                r_ddot: Vec3::zeros(),
                i_o_dot: Mat3::zeros(),
            },
            None => match &self.burn {
                Some(b) => b.mass_state(t, &mut rates),
                None => veh.mass_state_from(
                    &self.dry,
                    t,
                    self.interval,
                    &self.burning,
                    self.any_burning,
                    &mut rates,
                    &self.cursors.propellant,
                ),
            },
        };
        let m = ms.p.m_kg;
        let r = ms.p.r;
        let p_cm = r_o + rm.apply(&r);
        let local = earth.local(&p_cm);
        let h = local.h_m;
        let h_asl = h - earth.geoid_undulation_m();
        // The viscosity only for the computed drag's Reynolds number (`Aerodynamics::loads`).
        let atmosphere = &sim.env.atmosphere;
        let (air, inv_sound) = if matches!(veh.aero.drag, crate::aero::Drag::Computed(_)) {
            atmosphere.air_for_flight::<true>(h_asl, &self.cursors.air)
        } else {
            atmosphere.air_for_flight::<false>(h_asl, &self.cursors.air)
        }
        .map_err(|source| SimError::Atmosphere { t_s: t, source })?;
        let wind = sim.env.wind.at_from(h_asl, &self.cursors.wind);
        // Off free flight ω = 0 and the centre of mass moves with the nose tip.
        let v_cm = if free { v_o + rm.apply(&w.cross(&r)) } else { v_o };
        let v_air_b = rm.apply_inverse(&(v_cm - wind));
        let speed = v_air_b.norm();
        let mach = speed * inv_sound;
        let rho = air.density_kg_m3;
        let q_pa = 0.5 * rho * speed * speed;

        // The weight at the centre of mass.
        let w_l = weight(local.gravity, earth.rotation(), m, v_cm);
        let w_b = rm.apply_inverse(&w_l);

        // Written in place (a copy of the array cost ~1% of a sweep).
        let dy = &mut *dy_out;
        *dy = [0.0; N];
        let aero_b: Vec3<Body>;
        let mut thrust = 0.0;
        let mut a_o_l = Vec3::<Launch>::zeros();
        let mut omega_dot = Vec3::<Body>::zeros();
        let mut rail_force_n = 0.0;

        if self.phase == Phase::Descent {
            // Point-mass descent under the open canopies: −½ρ C_D S |v_rel| v_rel
            // (RocketPy 1.13.0, Flight.u_dot_parachute, without its added mass; ADR 0010).
            let v_rel = v_cm - wind;
            let drag = v_rel * (-0.5 * rho * self.chutes.cd_s_m2 * v_rel.norm());
            let a = descent_accel(local.gravity, earth.rotation(), m, v_cm, drag, rho, self.chutes.added_air_m3);
            aero_b = rm.apply_inverse(&drag);
            a_o_l = a;
            dy[0] = y[3];
            dy[1] = y[4];
            dy[2] = y[5];
            dy[3] = a.x();
            dy[4] = a.y();
            dy[5] = a.z();
        } else {
            let v_o_air = rm.apply_inverse(&(v_o - wind));
            let aero = self.aerodynamics(t, v_o_air, v_air_b, w, speed, mach, &air)?;
            aero_b = aero.force;
            let moment_b = aero.moment;
            match self.phase {
                Phase::Free => {
                    let mr = r * m;
                    let i_o = ms.p.i_o;
                    // In a coast every motor term is zero: the motors are not looked at.
                    let (t20, t21) = if self.any_burning {
                        let prop = self.propulsion(t, &ms, &rates, air.pressure_pa);
                        thrust = prop.thrust_n;
                        (
                            -w.cross(&w.cross(&mr)) + w.cross(&prop.t03) + prop.t04 + w_b + aero_b,
                            -w.cross(&i_o.apply(&w))
                                + (prop.jet - ms.i_o_dot).apply(&w)
                                + r.cross(&w_b)
                                + moment_b
                                + prop.thrust_moment,
                        )
                    } else {
                        // T03, T04, the mass-flow terms and the thrust moment are zero.
                        (-w.cross(&w.cross(&mr)) + w_b + aero_b, -w.cross(&i_o.apply(&w)) + r.cross(&w_b) + moment_b)
                    };
                    let rhs = t21 - r.cross(&t20);
                    let wd = match &self.fixed_ic_inv {
                        Some(inv) => inv * rhs.v,
                        None => {
                            let i_c = i_o - Mat3::steiner(m, &r);
                            i_c.m
                                .try_inverse()
                                .map(|inv| inv * rhs.v)
                                .ok_or(SimError::NonFinite { t_s: t, stage: "inertia" })?
                        }
                    };
                    omega_dot = Vec3::from_raw(wd);
                    let a_o_b = t20 * (1.0 / m) - omega_dot.cross(&r);
                    a_o_l = rm.apply(&a_o_b);
                    [dy[6], dy[7], dy[8], dy[9]] = attitude_rate(rot.q.quaternion(), &w);
                    dy[10] = omega_dot.x();
                    dy[11] = omega_dot.y();
                    dy[12] = omega_dot.z();
                }
                Phase::Rail | Phase::Pad => {
                    // With ω = 0, T20 = T04 + W + A; the rail takes the part across the axis
                    // and Coulomb friction μ|T20_⊥| opposes the motion (spec: Phases).
                    let prop = self.propulsion(t, &ms, &rates, air.pressure_pa);
                    thrust = prop.thrust_n;
                    let t20 = prop.t04 + w_b + aero_b;
                    let along = t20.z();
                    let across = (t20.x() * t20.x() + t20.y() * t20.y()).sqrt();
                    rail_force_n = along - sim.rail.friction * across;
                    let a = rail_force_n / m;
                    if self.phase == Phase::Rail {
                        a_o_l = self.axis * a;
                    }
                }
                Phase::Descent => unreachable!(),
            }
            if self.phase != Phase::Pad {
                dy[0] = y[3];
                dy[1] = y[4];
                dy[2] = y[5];
                dy[3] = a_o_l.x();
                dy[4] = a_o_l.y();
                dy[5] = a_o_l.z();
            }
        }

        if !all_finite(dy) {
            return Err(SimError::NonFinite { t_s: t, stage: "derivative" });
        }
        if !SAMPLE {
            return Ok(rail_force_n);
        }
        let up = local.up;
        *s_out = Sample {
            t_s: t,
            phase: self.phase,
            r_o,
            v_o,
            q_wxyz: rot.wxyz(),
            omega: w,
            r_cm: p_cm,
            v_cm,
            a_o: a_o_l,
            omega_dot,
            h_cm_m: h,
            h_cm_rate_m_s: up.dot(&v_cm),
            lat_lon_deg: (f64::NAN, f64::NAN),
            airspeed_m_s: speed,
            mach,
            q_pa,
            // Filled in by `Runner::bare_sample` for the samples that are kept: the arccosine
            // cost 5% of a flight when taken at every evaluation.
            alpha_rad: f64::NAN,
            axial_airspeed_m_s: v_air_b.z(),
            thrust_n: thrust,
            mass_kg: m,
            cg_station_m: -r.z(),
            aero_force: aero_b,
            weight: w_b,
            rail_travel_m: (r_o - self.r_o0).dot(&self.axis),
        };
        Ok(rail_force_n)
    }

    /// Forgets the last derivative's point, when the equations change under it (a new interval,
    /// a canopy opening).
    pub(super) fn forget_last(&mut self) {
        if let Some(l) = &mut self.last {
            l.t = f64::NAN;
        }
    }

    /// The last derivative's sample, when it was taken at (t, y).
    #[inline]
    pub(super) fn cached(&self, t: f64, y: &State) -> Option<&Sample> {
        match &self.last {
            Some(l) if l.t == t && l.y == *y => Some(&l.s),
            _ => None,
        }
    }

    /// The pad's force margin along the rail: T20·z_B − μ|T20_⊥| with ω = 0 (spec: Pad).
    pub(super) fn pad_margin(&self, t: f64, y: &State) -> Result<f64, SimError> {
        Ok(self.eval(t, y)?.rail_force_n)
    }
}

impl System<N> for Ctx<'_> {
    type Error = SimError;
    fn deriv(&mut self, t: f64, y: &State, dy: &mut State) -> Result<(), SimError> {
        let mut unused = Sample::default();
        self.eval_into::<false>(t, y, dy, &mut unused).map(|_| ())
    }
    /// At a step's end the sample is kept: the step's end sample and the event probes there
    /// reuse it.
    fn deriv_at_end(&mut self, t: f64, y: &State, dy: &mut State) -> Result<(), SimError> {
        let mut last = match self.last.take() {
            Some(b) => b,
            None => Box::new(LastEval { t: f64::NAN, y: [f64::NAN; N], s: Sample::default() }),
        };
        last.t = f64::NAN;
        let r = self.eval_into::<true>(t, y, dy, &mut last.s);
        if r.is_ok() {
            last.t = t;
            last.y = *y;
        }
        self.last = Some(last);
        r.map(|_| ())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::atmosphere::{Atmosphere, Wind};
    use crate::earth::Earth;
    use crate::fixtures::{self, flat_env, no_aero, uniform_air, vehicle};
    use crate::sim::Environment;

    fn ctx(sim: &Simulation, phase: Phase, interval: (f64, f64)) -> Ctx<'_> {
        let burning: Vec<bool> =
            sim.vehicle.motors.iter().map(|m| m.ignition_s <= interval.0 && interval.1 <= m.burnout_s()).collect();
        let any_burning = burning.iter().any(|b| *b);
        Ctx {
            sim,
            phase,
            interval,
            burning,
            any_burning,
            chutes: Chutes::default(),
            axis: sim.rail_axis(),
            r_o0: Vec3::zeros(),
            fixed_mass: None,
            fixed_ic_inv: None,
            burn: None,
            dry: sim.vehicle.dry_moments(),
            descent_offset: None,
            nozzle_gyration: nozzle_gyration(&sim.vehicle),
            exit_area_m2: 0.0,
            last: None,
            brake_levels: vec![0.0; sim.air_brakes.len()],
            brakes_deployed: false,
            cursors: Cursors::new(sim.vehicle.motors.len()),
        }
    }

    fn vacuum_sim(g: f64) -> Simulation {
        let env = flat_env(g, uniform_air(101_325.0, 288.15), Wind::CALM);
        Simulation::new(vehicle(no_aero(), true), env, fixtures::rail())
    }

    /// For an axisymmetric rocket turning slowly about a transverse axis, the flight equations
    /// reduce to the classical jet damping about the centre of mass,
    /// I_c ω̇ = [ṁ (r_e²/4 + l²) − İ_c] ω, l from the centre of mass to the nozzle exit
    /// (spec: "The classical limit"; Thomson 1986, Introduction to Space Dynamics, §7.9). The
    /// only difference is the rounding of central differences of smooth mass properties
    /// (h = 1e-4 s, error h² İ‴/6), far below 1e-6 relative.
    #[test]
    fn jet_damping_matches_the_classical_form() {
        let sim = vacuum_sim(0.0);
        let c = ctx(&sim, Phase::Free, (0.5, 2.5));
        let t = 1.3;
        let w = 1e-3;
        let att = Attitude::from_rail(core::f64::consts::FRAC_PI_2, 0.0).wxyz();
        let y = [0.0, 0.0, 100.0, 0.0, 0.0, 50.0, att[0], att[1], att[2], att[3], w, 0.0, 0.0];
        let e = c.eval(t, &y).unwrap();
        let wdot = e.dy[10];

        let veh = &sim.vehicle;
        let mm = &veh.motors[0];
        let ic = |t: f64| {
            let p = veh.mass_props(t, &[true]);
            (p.i_o - Mat3::steiner(p.m_kg, &p.r)).m[(0, 0)]
        };
        let h = 1e-4;
        let ic_dot = (ic(t + h) - ic(t - h)) / (2.0 * h);
        let mdot = -mm.motor.curve.thrust_n(t) / mm.motor.exhaust_velocity_m_s();
        let p = veh.mass_props(t, &[true]);
        let l = (mm.nozzle() - p.r).norm();
        let re = mm.motor.nozzle_exit_radius_m;
        let expected = (mdot * (0.25 * re * re + l * l) - ic_dot) * w / ic(t);
        assert!(((wdot - expected) / expected).abs() < 1e-6, "ω̇ {wdot:e}, classical {expected:e}");
        // The jet damps more than the falling inertia undamps: the rate decays.
        assert!(wdot < 0.0);
    }

    /// An offset line of action adds e × F to the moment and nothing else: at a burning,
    /// tumbling, sideslipping state, the offsets change I_c ω̇ by exactly e_t × T ẑ + e_a × F_a
    /// (T the thrust, F_a the aerodynamic force the sample reports) and leave the other rates
    /// as they were, bit for bit. I_c is the sample's; the tolerance is the rounding of the
    /// inverse and its product, 1e-12 of the moment.
    #[test]
    fn analytic_offsets_add_their_moments() {
        let env = flat_env(9.81, uniform_air(101_325.0, 288.15), Wind::Constant(Vec3::new(4.0, -2.0, 0.0)));
        let mut sim = Simulation::new(vehicle(fixtures::test_aero(), true), env, fixtures::rail());
        let t = 1.3;
        let att = Attitude::from_rail(1.3, 0.4).wxyz();
        let y = [10.0, 20.0, 300.0, 8.0, -3.0, 120.0, att[0], att[1], att[2], att[3], 0.3, -0.2, 0.5];
        let plain = ctx(&sim, Phase::Free, (0.5, 2.5)).eval(t, &y).unwrap();
        let (e_t, e_a) = (Vec3::<Body>::new(0.004, -0.007, 0.0), Vec3::<Body>::new(-0.011, 0.006, 0.0));
        sim.vehicle.offsets = crate::vehicle::Offsets { aero_m: Some(e_a), thrust_m: Some(e_t) };
        let off = ctx(&sim, Phase::Free, (0.5, 2.5)).eval(t, &y).unwrap();
        let bits = |dy: &[f64; N]| [0, 1, 2, 6, 7, 8, 9].map(|k| dy[k].to_bits());
        assert_eq!(bits(&plain.dy), bits(&off.dy), "positions' and attitude's rates");
        let p = sim.vehicle.mass_props(t, &[true]);
        let i_c = p.i_o - Mat3::steiner(p.m_kg, &p.r);
        let d = Vec3::<Body>::new(off.dy[10] - plain.dy[10], off.dy[11] - plain.dy[11], off.dy[12] - plain.dy[12]);
        let got = i_c.apply(&d);
        let thrust = Vec3::<Body>::new(0.0, 0.0, plain.s.thrust_n);
        let expected = e_t.cross(&thrust) + e_a.cross(&plain.s.aero_force);
        assert!(plain.s.thrust_n > 100.0 && plain.s.aero_force.norm() > 10.0, "a state with both forces");
        assert!((got - expected).norm() < 1e-12 * expected.norm().max(1.0), "I_c Δω̇ {got:?}, e × F {expected:?}");
        // The centre of mass's acceleration is unchanged: the nose tip's changes by −Δω̇ × r.
        let da = Vec3::<Launch>::new(off.dy[3] - plain.dy[3], off.dy[4] - plain.dy[4], off.dy[5] - plain.dy[5]);
        let da_expected = attitude_matrix(&y).apply(&(-d.cross(&p.r)));
        assert!((da - da_expected).norm() < 1e-9 * da_expected.norm(), "Δa_O {da:?}, −Δω̇ × r {da_expected:?}");
    }

    /// The mass rate from the central differences equals the motor's −F/c to 1e-6 relative, in
    /// the middle of an interval and where the stencil is clipped by the interval's end (the
    /// mass is quadratic in t on a linear thrust segment, so the differences are exact but for
    /// rounding, ~1e-12 kg / 1e-4 s).
    #[test]
    fn mass_rate_equals_minus_thrust_over_exhaust_velocity() {
        let sim = vacuum_sim(9.81);
        let veh = &sim.vehicle;
        let c = veh.motors[0].motor.exhaust_velocity_m_s();
        for (t, interval) in
            [(1.0, (0.5, 2.5)), (0.5 - 5e-5, (0.05, 0.5)), (0.5, (0.05, 0.5)), (0.05 + 1e-6, (0.05, 0.5))]
        {
            let ms = veh.mass_state(t, interval, &[true], true);
            let expected = -veh.motors[0].motor.curve.thrust_n(t) / c;
            assert!(((ms.mdot - expected) / expected).abs() < 1e-6, "t = {t}: ṁ {} vs −F/c {expected}", ms.mdot);
        }
        let (mk, _) = veh.motor_rates(0, 0.5, (0.05, 0.5), true);
        assert!(((mk + veh.motors[0].motor.curve.thrust_n(0.5) / c) / mk).abs() < 1e-6);
    }

    /// Under a canopy, the inner stages' short path (the frozen attitude's offset, no sample)
    /// gives the general path's derivative bit for bit, on a WGS84 Earth with wind, at a tilted
    /// attitude and a few states.
    #[test]
    fn regress_descent_short_path_is_the_general_one() {
        let site = crate::earth::Geodetic { lat_rad: 0.57, lon_rad: -1.86, h_m: 1400.0 };
        let earth = Earth::new(site, 0.0, crate::earth::EarthModel::Wgs84 { rotating: true }).unwrap();
        let env =
            Environment { earth, atmosphere: Atmosphere::Isa1976, wind: Wind::Constant(Vec3::new(3.0, -1.5, 0.0)) };
        let sim = Simulation::new(vehicle(no_aero(), true), env, fixtures::rail());
        let mut c = ctx(&sim, Phase::Descent, (10.0, 20.0));
        c.chutes.cd_s_m2 = 1.3;
        c.fixed_mass = Some(sim.vehicle.mass_props(15.0, &[false]));
        let q = Attitude::from_rail(1.2, 0.4).wxyz();
        for added in [0.0, 0.8] {
            c.chutes.added_air_m3 = added;
            for (i, (pos, vel)) in
                [([10.0, -20.0, 800.0], [3.0, 1.0, -12.0]), ([-400.0, 900.0, 50.0], [0.5, -2.0, -5.5])]
                    .into_iter()
                    .enumerate()
            {
                let y = [pos[0], pos[1], pos[2], vel[0], vel[1], vel[2], q[0], q[1], q[2], q[3], 0.0, 0.0, 0.0];
                let (mut general, mut short) = ([0.0; N], [0.0; N]);
                c.descent_offset = None;
                c.deriv(15.0, &y, &mut general).unwrap();
                c.descent_offset = Some(attitude_matrix(&y).apply(&c.fixed_mass.unwrap().r));
                c.deriv(15.0, &y, &mut short).unwrap();
                assert_eq!(general.map(f64::to_bits), short.map(f64::to_bits), "V_a {added}, state {i}");
            }
        }
    }

    /// The descent's Jacobian, with the canopies' added mass, is the derivative's own: each
    /// column of ∂a/∂v and ∂a/∂r against central differences of the acceleration (δ = 1e-3 m/s
    /// and 1 m; their truncation, δ² |a‴|/6, is below 1e-9 of the entries), on a WGS84 Earth in
    /// a wind that changes with height, to 1e-6 of the largest entry.
    #[test]
    fn regress_descent_jacobian_with_added_mass_is_the_derivatives() {
        use crate::rodas::PointMass;
        let site = crate::earth::Geodetic { lat_rad: 0.57, lon_rad: -1.86, h_m: 1400.0 };
        let earth = Earth::new(site, 0.0, crate::earth::EarthModel::Wgs84 { rotating: true }).unwrap();
        let wind = Wind::Table(
            crate::atmosphere::WindTable::new(vec![0.0, 5000.0], vec![1.0, 12.0], vec![0.0, -4.0]).unwrap(),
        );
        let env = Environment { earth, atmosphere: Atmosphere::Isa1976, wind };
        let sim = Simulation::new(vehicle(no_aero(), true), env, fixtures::rail());
        let mut c = ctx(&sim, Phase::Descent, (10.0, 20.0));
        c.chutes.cd_s_m2 = 1.3;
        c.chutes.added_air_m3 = 0.8;
        c.fixed_mass = Some(sim.vehicle.mass_props(15.0, &[false]));
        let q = Attitude::from_rail(1.2, 0.4).wxyz();
        let y = [10.0, -20.0, 800.0, 3.0, 1.0, -12.0, q[0], q[1], q[2], q[3], 0.0, 0.0, 0.0];
        c.descent_offset = Some(attitude_matrix(&y).apply(&c.fixed_mass.unwrap().r));
        let (a_r, a_v) = c.accel_jacobian(15.0, &y).unwrap();
        let accel = |c: &mut Ctx<'_>, y: &State| {
            let mut dy = [0.0; N];
            System::deriv(c, 15.0, y, &mut dy).unwrap();
            [dy[3], dy[4], dy[5]]
        };
        let scale = a_r.iter().chain(a_v.iter()).flatten().fold(0.0f64, |m, v| m.max(v.abs()));
        for (jac, base, delta) in [(&a_r, 0, 1.0), (&a_v, 3, 1e-3)] {
            for j in 0..3 {
                let (mut up, mut down) = (y, y);
                up[base + j] += delta;
                down[base + j] -= delta;
                let (au, ad) = (accel(&mut c, &up), accel(&mut c, &down));
                for i in 0..3 {
                    let fd = (au[i] - ad[i]) / (2.0 * delta);
                    assert!((jac[i][j] - fd).abs() < 1e-6 * scale, "∂a{i}/∂y{}: {} vs {fd}", base + j, jac[i][j]);
                }
            }
        }
    }

    /// The per-motor rates the mass state hands the derivative are `motor_rates`' own, bit for
    /// bit: in the middle of an interval, where the stencil is clipped by either end, on an
    /// interval too short for differences, and with the motor not burning (zero).
    #[test]
    fn regress_shared_stencil_gives_motor_rates_exactly() {
        let sim = vacuum_sim(9.81);
        let veh = &sim.vehicle;
        let dry = veh.dry_moments();
        for (t, interval, burning) in [
            (1.0, (0.5, 2.5), true),
            (0.5 - 5e-5, (0.05, 0.5), true),
            (0.05 + 1e-6, (0.05, 0.5), true),
            (0.3, (0.3, 0.3 + 1e-5), true),
            (1.0, (0.5, 2.5), false),
        ] {
            let mut rates = [(f64::NAN, f64::NAN); 4];
            veh.mass_state_from(&dry, t, interval, &[burning], burning, &mut rates, &[]);
            let (a, b) = if burning { veh.motor_rates(0, t, interval, true) } else { (0.0, 0.0) };
            assert_eq!(
                (rates[0].0.to_bits(), rates[0].1.to_bits()),
                (a.to_bits(), b.to_bits()),
                "t = {t}, interval {interval:?}"
            );
        }
    }

    /// On the rail at 60°, Coulomb friction μ = 0.3 on the reaction m g cos E removes exactly
    /// μ g cos E from the acceleration along the rail (no air force: the reaction is the weight's
    /// part across the rail alone).
    #[test]
    fn rail_friction_removes_mu_g_cos_e() {
        let mut sim = vacuum_sim(9.81);
        sim.rail.elevation_rad = 60f64.to_radians();
        let mut y = sim.pad_state();
        y[3] = 1.0;
        let a0 = ctx(&sim, Phase::Rail, (0.5, 2.5)).eval(1.0, &y).unwrap().s.a_o.dot(&sim.rail_axis());
        sim.rail.friction = 0.3;
        let a1 = ctx(&sim, Phase::Rail, (0.5, 2.5)).eval(1.0, &y).unwrap().s.a_o.dot(&sim.rail_axis());
        let expected = 0.3 * 9.81 * 60f64.to_radians().cos();
        assert!((a0 - a1 - expected).abs() < 1e-12, "friction took {} m/s², expected {expected}", a0 - a1);
    }
}
