//! The integrators of a flight: Dormand–Prince 5(4) (or RK4) for the rigid body, and under the
//! canopies, where the point-mass descent is stiff, the L-stable Rosenbrock method RODASP at
//! the same tolerance (`rodas`; decision 0018).

use crate::frames::{Launch, Vec3};
use crate::ode::{Method, Step, StepError, Stepper, System};
use crate::recorder::Phase;
use crate::rodas;

use super::eom::Ctx;
use super::{FlightSettings, SimError, State, N};

/// Dormand–Prince 5(4)'s stability interval on the negative real axis ends near hλ = −3.3
/// (HNW 1993, II.4; dopri5.f's stiffness test uses 3.25). Once its proposed step reaches
/// `TO_STIFF`/λ the canopy's transient is over (it relaxes with e^(−λt)) and RODASP is tried.
const TO_STIFF: f64 = 1.0;
/// RODASP costs 8 evaluations a step (five stages, the end, the Jacobian's two) against
/// Dormand–Prince's 6: it keeps the descent while its steps are at least this many times the
/// explicit method's at the hand-over, and hands back otherwise.
const KEEP_STIFF: f64 = 1.5;
/// Explicit steps after a hand-back before RODASP is tried again, doubled at each hand-back, so
/// that a descent whose accuracy holds both methods to similar steps rarely switches.
const COOL_DOWN_STEPS: u32 = 16;

/// The steppers a flight drives, and which one takes each step.
pub(super) struct Integrators {
    explicit: Stepper<N>,
    /// RODASP for the descent under canopies when the method is Dormand–Prince and the settings
    /// keep the stiff descent (`FlightSettings::stiff_descent`).
    stiff: Option<rodas::Stepper<N>>,
    /// The explicit method's step when the stiff one took over, s (`None`: explicit now).
    handed_at_s: Option<f64>,
    /// Explicit steps left before the stiff method may take over again, and the next wait.
    cool_down: u32,
    next_cool_down: u32,
}

impl Integrators {
    pub(super) fn new(settings: &FlightSettings) -> Self {
        let stiff = match settings.method {
            Method::DormandPrince54 { rtol, atol } if settings.stiff_descent => Some(rodas::Stepper::new(rtol, atol)),
            _ => None,
        };
        Self {
            explicit: Stepper::new(settings.method),
            stiff,
            handed_at_s: None,
            cool_down: 0,
            next_cool_down: COOL_DOWN_STEPS,
        }
    }

    /// Forgets both step histories (the equations changed).
    pub(super) fn restart(&mut self) {
        self.explicit.restart();
        if let Some(s) = &mut self.stiff {
            s.restart();
        }
        self.handed_at_s = None;
        self.cool_down = 0;
        self.next_cool_down = COOL_DOWN_STEPS;
    }

    /// Derivative evaluations of both.
    pub(super) fn evaluations(&self) -> u64 {
        self.explicit.evaluations() + self.stiff.as_ref().map_or(0, rodas::Stepper::evaluations)
    }

    /// One accepted step from (t, y) toward `t_max` into `out`: the Rosenbrock method in the
    /// point-mass descent with no motor burning (the attitude and the centre of mass frozen,
    /// `Ctx::descent_offset`), the explicit method everywhere else.
    pub(super) fn step_into(
        &mut self,
        ctx: &mut Ctx<'_>,
        t: f64,
        y: &State,
        f0: &State,
        t_max: f64,
        out: &mut Step<N>,
    ) -> Result<(), SimError> {
        let r = match (&mut self.stiff, ctx.phase, ctx.descent_offset) {
            (Some(s), Phase::Descent, Some(_)) => {
                // The descent's stiffness λ = ρ C_D S |u|/m, the largest eigenvalue of −∂a/∂v,
                // from the sample of f0 (the last stage of the step before, or the cut's).
                let lambda = ctx.cached(t, y).map_or(0.0, |s| {
                    if s.airspeed_m_s > 0.0 {
                        2.0 * s.q_pa * ctx.chutes.cd_s_m2 / (s.airspeed_m_s * s.mass_kg)
                    } else {
                        0.0
                    }
                });
                match self.handed_at_s {
                    Some(h_explicit) => {
                        let h = s.next_step_s().unwrap_or(0.0);
                        if h < KEEP_STIFF * h_explicit {
                            self.handed_at_s = None;
                            self.cool_down = self.next_cool_down;
                            self.next_cool_down = self.next_cool_down.saturating_mul(2);
                            self.explicit.propose_step_s(h.min(3.0 / lambda));
                        }
                    }
                    None if self.cool_down > 0 => self.cool_down -= 1,
                    None => {
                        if let Some(h) = self.explicit.next_step_s() {
                            if h * lambda >= TO_STIFF {
                                self.handed_at_s = Some(h);
                                s.propose_step_s(h);
                            }
                        }
                    }
                }
                if self.handed_at_s.is_some() {
                    s.step_into(ctx, t, y, f0, t_max, out)
                } else {
                    self.explicit.step_into(ctx, t, y, f0, t_max, out)
                }
            }
            _ => self.explicit.step_into(ctx, t, y, f0, t_max, out),
        };
        r.map_err(|e| match e {
            StepError::System(e) => e,
            StepError::StepTooSmall { t_s } => SimError::StepTooSmall { t_s },
        })
    }
}

impl rodas::PointMass<N> for Ctx<'_> {
    type Error = SimError;

    fn deriv(&mut self, t: f64, y: &State, dy: &mut State) -> Result<(), SimError> {
        System::deriv(self, t, y, dy)
    }

    fn deriv_at_end(&mut self, t: f64, y: &State, dy: &mut State) -> Result<(), SimError> {
        System::deriv_at_end(self, t, y, dy)
    }

    /// The Jacobian of the descent's a = g(p) − 2Ω × v − (½ρ(h) C_D S/m) |u| u, u = v − w(h)
    /// (ADR 0010), at the centre of mass p = r_O + offset and its height h above sea level; with
    /// the canopies' added mass m_a = ρ(h) V_a, m becomes m + m_a and g(p) m g(p)/(m + m_a):
    ///
    /// - ∂a/∂v = −2[Ω]× − (½ρ C_D S/m)(|u| I + u uᵀ/|u|), in closed form;
    /// - ∂a/∂r = ∂g/∂p + (∂a/∂h) n̂ᵀ, the gradient of the ellipsoidal height being the ellipsoid
    ///   normal n̂. ∂a/∂h (the air's density and the wind changing with height) by a central
    ///   difference of ±1 m in h, whose truncation (δ²/6)|∂³a/∂h³| ≈ g/(6 H_s³) ≈ 3e-12 s⁻² is
    ///   far below the entries' 1e-3 s⁻²; gravity's gradient (3e-6 s⁻²) by forward differences
    ///   of 100 m, whose truncation δ/2 · 3g/R² ≈ 4e-11 s⁻² is below what the method's order
    ///   needs at the descent's steps (`rodas`).
    fn accel_jacobian(&mut self, t: f64, y: &State) -> Result<(rodas::Mat3x3, rodas::Mat3x3), SimError> {
        const DH_M: f64 = 1.0;
        const DG_M: f64 = 100.0;
        let sim = self.sim;
        let earth = &sim.env.earth;
        let offset = self.descent_offset.unwrap_or_else(Vec3::zeros);
        let m = self.fixed_mass.map_or(f64::NAN, |p| p.m_kg);
        let p_cm = Vec3::<Launch>::new(y[0], y[1], y[2]) + offset;
        let v = Vec3::<Launch>::new(y[3], y[4], y[5]);
        let local = earth.local(&p_cm);
        let h_asl = local.h_m - earth.geoid_undulation_m();
        let cds = self.chutes.cd_s_m2;
        let added = self.chutes.added_air_m3;
        // The drag acceleration at height h (the same arithmetic as the derivative's), and the
        // air's density there. With added mass, the whole (m g + D)/(m + ρ V_a) at h, gravity
        // held at p's: the air's density changes both the drag and the inertia.
        let drag = |h: f64| -> Result<(Vec3<Launch>, f64), SimError> {
            let (air, _) = sim
                .env
                .atmosphere
                .air_for_flight::<false>(h, &self.cursors.air)
                .map_err(|source| SimError::Atmosphere { t_s: t, source })?;
            let u = v - sim.env.wind.at_from(h, &self.cursors.wind);
            let rho = air.density_kg_m3;
            if added > 0.0 {
                let d = u * (-0.5 * rho * cds * u.norm());
                Ok(((local.gravity * m + d) * (1.0 / (m + rho * added)), rho))
            } else {
                Ok((u * (-0.5 * rho * cds * u.norm() / m), rho))
            }
        };
        let (_, rho) = drag(h_asl)?;
        let a_h = (drag(h_asl + DH_M)?.0 - drag(h_asl - DH_M)?.0) * (0.5 / DH_M);
        // The share of the weight in the acceleration: exactly 1 without added mass (m + 0 = m),
        // so the products below keep their bits then.
        let weight_share = m / (m + rho * added);
        let up = local.up;
        let mut a_r = [[0.0; 3]; 3];
        for j in 0..3 {
            let mut e = [0.0; 3];
            e[j] = DG_M;
            let g1 = earth.local(&(p_cm + Vec3::new(e[0], e[1], e[2]))).gravity;
            let dg = (g1 - local.gravity) * (1.0 / DG_M);
            let dg = dg * weight_share;
            let (dg, a_h, up) = ([dg.x(), dg.y(), dg.z()], [a_h.x(), a_h.y(), a_h.z()], [up.x(), up.y(), up.z()]);
            for i in 0..3 {
                a_r[i][j] = dg[i] + a_h[i] * up[j];
            }
        }
        let u = v - sim.env.wind.at_from(h_asl, &self.cursors.wind);
        let s = u.norm();
        let k = 0.5 * rho * cds / (m + rho * added);
        let w = earth.rotation();
        let (u, w) = ([u.x(), u.y(), u.z()], [w.x(), w.y(), w.z()]);
        // [Ω]× v = Ω × v.
        let cross = [[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]];
        let mut a_v = [[0.0; 3]; 3];
        for a in 0..3 {
            for b in 0..3 {
                let uu = if s > 0.0 { u[a] * u[b] / s } else { 0.0 };
                a_v[a][b] = -2.0 * cross[a][b] - k * (if a == b { s } else { 0.0 } + uu);
            }
        }
        if a_r.iter().chain(a_v.iter()).flatten().all(|v| v.is_finite()) {
            Ok((a_r, a_v))
        } else {
            Err(SimError::NonFinite { t_s: t, stage: "descent jacobian" })
        }
    }
}
