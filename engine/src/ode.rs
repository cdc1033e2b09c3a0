//! Time integration: Dormand–Prince 5(4) with its dense output and adaptive step control, and
//! the classical fourth-order Runge–Kutta method at a fixed step with a cubic Hermite dense
//! output; and a bracketing root finder for events on a step's dense output.
//!
//! The simulation drives the stepper one step at a time, so that it can stop at stop times,
//! look for events inside each accepted step, and restart after an event. Each accepted step
//! comes back as a [`Step`], which carries its own continuous extension, so that events are
//! located on the dense output without further derivative calls.
//!
//! Both methods share one representation of the dense output, the form Hairer gives for
//! DOPRI5 (Hairer, Nørsett and Wanner 1993, II.6; routine `CONTD5` of `dopri5.f`):
//!
//! y(t0 + θh) = y0 + θ·(Δ + (1−θ)·(c3 + θ·(c4 + (1−θ)·c5))),   Δ = y1 − y0,
//!
//! with c3 = h·f0 − Δ and c4 = Δ − h·f1 − c3. With c5 = 0 this is exactly the cubic Hermite
//! interpolant through (y0, f0) and (y1, f1) (HNW 1993, II.6, eq. 6.7), which is what RK4 uses;
//! DP54 adds its quartic term c5 = h·Σ d_i k_i. See docs/integrator-and-events.md.
//!
//! Nothing here allocates: states are `[f64; N]` arrays on the stack.

// The Runge–Kutta stages are written as indexed loops over the components, which keeps each
// line next to the tableau row it implements.
#![allow(clippy::needless_range_loop)]
// `!(x > 0.0)` is used on purpose where a NaN must take the failing branch.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use core::cell::OnceCell;

/// The integration method and its settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Method {
    /// Classical Runge–Kutta, fourth order, at a fixed step (the last step of an interval is
    /// shortened to land on the interval's end).
    Rk4 {
        /// The step, s.
        step_s: f64,
    },
    /// Dormand–Prince 5(4), local extrapolation, with step control on the mixed error test
    /// |e_i| ≤ atol + rtol·max(|y_i|, |y_new,i|), RMS norm over the components (Hairer,
    /// Nørsett and Wanner 1993, II.4).
    DormandPrince54 {
        /// Relative tolerance.
        rtol: f64,
        /// Absolute tolerance.
        atol: f64,
    },
}

/// A system y′ = f(t, y) of `N` equations. The derivative may fail (a non-finite state, a flow
/// outside the models): the error is handed back unchanged.
pub trait System<const N: usize> {
    /// The derivative's error.
    type Error;
    /// Writes f(t, y) into `dy`.
    fn deriv(&mut self, t: f64, y: &[f64; N], dy: &mut [f64; N]) -> Result<(), Self::Error>;
    /// Writes f(t, y) into `dy` at the end of a step: the last stage, which is the next step's
    /// first (first-same-as-last). A system that keeps what it computes at a step's end (for
    /// its recorder, its event functions) does that here; by default this is `deriv`.
    fn deriv_at_end(&mut self, t: f64, y: &[f64; N], dy: &mut [f64; N]) -> Result<(), Self::Error> {
        self.deriv(t, y, dy)
    }
}

/// Why a step could not be taken.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StepError<E> {
    /// The system's derivative failed.
    #[error("derivative failed: {0}")]
    System(E),
    /// The adaptive step shrank below the smallest step that still moves `t`, 16ε·max(|t|, 1)
    /// (about 3.6e-15·max(|t|, 1) s).
    /// It is also returned when a step is asked for from `t` at or beyond `t_max`, with a
    /// step that is not a positive number, or after 400 rejected trials of one step.
    #[error("step size fell below the smallest step that moves t (t = {t_s} s)")]
    StepTooSmall {
        /// Where.
        t_s: f64,
    },
}

/// One accepted step, with what its dense output needs.
///
/// The dense output is the four coefficient vectors of Hairer's form (see the module
/// documentation) besides `y0`: Δ = y1 − y0, c3, c4 and c5 (zero for RK4). A DP54 step keeps
/// the stages they are made from and works them out on its first `eval`: most steps are only
/// read at their ends, so most never need them.
#[derive(Clone, Debug)]
pub struct Step<const N: usize> {
    /// Start time.
    pub t0: f64,
    /// End time.
    pub t1: f64,
    /// State at the start.
    pub y0: [f64; N],
    /// State at the end.
    pub y1: [f64; N],
    /// Derivative at the end (the first stage of the next step, first-same-as-last).
    pub f1: [f64; N],
    /// The step, t1 − t0, s.
    h: f64,
    // DP54's stages with a weight in its dense output (k7 is `f1`): the stepper writes them
    // here, so that an accepted step needs no copy of them.
    k1: [f64; N],
    k3: [f64; N],
    k4: [f64; N],
    k5: [f64; N],
    k6: [f64; N],
    /// The dense output's coefficients: set by the steps that build them directly (RK4, the
    /// cubic Hermite, the constant step), worked out from the stages on a DP54 step's first
    /// `eval`.
    dense: OnceCell<Dense<N>>,
}

/// The coefficient vectors of Hairer's form of a step's dense output (module documentation).
#[derive(Clone, Debug)]
struct Dense<const N: usize> {
    /// y1 − y0.
    dy: [f64; N],
    /// h·f0 − Δ.
    c3: [f64; N],
    /// Δ − h·f1 − c3.
    c4: [f64; N],
    /// DP54's quartic term h·Σ d_i k_i; zero for the cubic Hermite of RK4.
    c5: [f64; N],
}

impl<const N: usize> Dense<N> {
    /// The cubic Hermite coefficients through (y0, f0) and (y1, f1) over a step of `h`, with no
    /// quartic term.
    fn hermite(h: f64, y0: &[f64; N], y1: &[f64; N], f0: &[f64; N], f1: &[f64; N]) -> Self {
        let z = [0.0; N];
        let mut d = Self { dy: z, c3: z, c4: z, c5: z };
        for i in 0..N {
            let dy = y1[i] - y0[i];
            let c3 = h * f0[i] - dy;
            d.dy[i] = dy;
            d.c3[i] = c3;
            d.c4[i] = dy - h * f1[i] - c3;
        }
        d
    }
}

impl<const N: usize> Step<N> {
    /// A step from 0 to 0 that stays at zero: a place for [`Stepper::step_into`] to write to.
    pub fn empty() -> Self {
        let z = [0.0; N];
        Self {
            t0: 0.0,
            t1: 0.0,
            y0: z,
            y1: z,
            f1: z,
            h: 0.0,
            k1: z,
            k3: z,
            k4: z,
            k5: z,
            k6: z,
            dense: OnceCell::from(Dense { dy: z, c3: z, c4: z, c5: z }),
        }
    }

    /// A step from `t0` to `t1` over which the state stays `y` and its derivative is zero: the
    /// pad, where nothing moves until liftoff, needs no integration.
    pub fn constant(t0: f64, t1: f64, y: &[f64; N]) -> Self {
        let mut s = Self::empty();
        s.t0 = t0;
        s.t1 = t1;
        s.h = t1 - t0;
        s.y0 = *y;
        s.y1 = *y;
        s
    }

    /// The cubic Hermite step through (t0, y0, f0) and (t1, y1, f1) (HNW 1993, II.6, eq. 6.7):
    /// the dense output of a method that gives no continuous extension of its own.
    pub fn hermite(t0: f64, t1: f64, y0: &[f64; N], y1: &[f64; N], f0: &[f64; N], f1: &[f64; N]) -> Self {
        let mut s = Self::empty();
        let h = t1 - t0;
        s.dense = OnceCell::from(Dense::hermite(h, y0, y1, f0, f1));
        s.t0 = t0;
        s.t1 = t1;
        s.h = h;
        s.y0 = *y0;
        s.y1 = *y1;
        s.f1 = *f1;
        s
    }

    /// The dense output's coefficients, worked out from a DP54 step's stages the first time
    /// (dopri5.f, DOPRI5/CONTD5).
    #[inline]
    fn dense(&self) -> &Dense<N> {
        self.dense.get_or_init(|| {
            let h = self.h;
            let mut d = Dense::hermite(h, &self.y0, &self.y1, &self.k1, &self.f1);
            for i in 0..N {
                d.c5[i] = h
                    * (D1 * self.k1[i]
                        + D3 * self.k3[i]
                        + D4 * self.k4[i]
                        + D5 * self.k5[i]
                        + D6 * self.k6[i]
                        + D7 * self.f1[i]);
            }
            d
        })
    }

    /// The dense output at `t` in [t0, t1]: DP54's fourth-order continuous extension, or RK4's
    /// cubic Hermite interpolant from y0, y1 and the derivatives at both ends. At t0 and t1 it
    /// returns y0 and y1 bit for bit; outside [t0, t1] it extrapolates the polynomial.
    pub fn eval(&self, t: f64) -> [f64; N] {
        // The end points are returned exactly, so that a state recorded at an event placed on
        // a step's end is the state the next step starts from.
        if t == self.t1 {
            return self.y1;
        }
        if t == self.t0 {
            return self.y0;
        }
        let theta = (t - self.t0) / self.h;
        let d = self.dense();
        let mut out = [0.0; N];
        for (i, o) in out.iter_mut().enumerate() {
            *o = self.poly(d, i, theta);
        }
        out
    }

    /// One component of the dense output at `t` (cheaper than `eval` for event functions).
    /// Panics if `i >= N`, like any out-of-range index.
    #[inline]
    pub fn eval_component(&self, i: usize, t: f64) -> f64 {
        if t == self.t1 {
            return self.y1[i];
        }
        if t == self.t0 {
            return self.y0[i];
        }
        self.poly(self.dense(), i, (t - self.t0) / self.h)
    }

    /// Hairer's nested form of the continuous extension (HNW 1993, II.6; dopri5.f, CONTD5).
    #[inline(always)]
    fn poly(&self, d: &Dense<N>, i: usize, theta: f64) -> f64 {
        let theta1 = 1.0 - theta;
        self.y0[i] + theta * (d.dy[i] + theta1 * (d.c3[i] + theta * (d.c4[i] + theta1 * d.c5[i])))
    }
}

// Dormand and Prince (1980), Table 2, as printed in Hairer, Nørsett and Wanner (1993),
// Table II.5.2 ("DOPRI5"). The nodes c_i, the matrix a_ij, the fifth-order weights b_i (which
// equal the last row a_7j, so the last stage is the next step's first: FSAL), the error
// weights e_i = b_i − b̂_i against the embedded fourth-order weights b̂_i, and the dense output
// weights d_i of Hairer's dopri5.f (HNW 1993, II.6; Shampine 1986).
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const B1: f64 = 35.0 / 384.0;
const B3: f64 = 500.0 / 1113.0;
const B4: f64 = 125.0 / 192.0;
const B5: f64 = -2187.0 / 6784.0;
const B6: f64 = 11.0 / 84.0;
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

// Step-size control (HNW 1993, II.4, eq. 4.13, stabilised as a PI controller after Gustafsson
// 1991 in Hairer and Wanner 1996, IV.2, eq. 2.43c, with the constants of dopri5.f):
// h_new = h·min(FAC_MAX, max(FAC_MIN, SAFETY·err^−ALPHA·err_old^BETA)), with ALPHA = 1/5 − 0.75·BETA. BETA = 0.04 is dopri5.f's default; it damps the oscillation of the
// step size that the pure controller (BETA = 0) shows on the stability boundary.
const SAFETY: f64 = 0.9;
const FAC_MIN: f64 = 0.2;
const FAC_MAX: f64 = 10.0;
const BETA: f64 = 0.04;
const ALPHA: f64 = 0.2 - 0.75 * BETA;
/// dopri5.f starts err_old at 1e-4 and never lets it fall below that, so that one very
/// accurate step does not inflate the next step's growth.
const ERR_OLD_MIN: f64 = 1e-4;

/// Rejected trials of one step before it fails with `StepTooSmall`. A rejection shrinks the
/// step by at least SAFETY = 0.9 (err > 1), so 400 of them span 0.9^400 ≈ 5e-19: more than any
/// step from a 3600 s interval down to the smallest step, which ends it first; this bound holds
/// even where that one cannot.
pub(crate) const MAX_REJECTIONS: u32 = 400;

/// The smallest step allowed at `t`: 16 units in the last place of max(|t|, 1). A smaller step
/// would leave t + h equal to t, or nearly so, and stall the integration.
#[inline]
pub(crate) fn min_step(t: f64) -> f64 {
    16.0 * f64::EPSILON * t.abs().max(1.0)
}

/// A step is stretched to land on the interval's end when it would otherwise stop short of it
/// by less than this, so that no sliver of an interval is left for a later, tiny step.
#[inline]
pub(crate) fn sliver(t: f64) -> f64 {
    1e-10 * (t.abs() + 1.0)
}

/// Carries the step size from one step to the next.
#[derive(Clone, Debug)]
pub struct Stepper<const N: usize> {
    method: Method,
    /// The next adaptive step to try, unclipped by any interval end; `None` after `new` and
    /// `restart`, when the starting-step algorithm chooses it.
    h_next: Option<f64>,
    /// The error norm of the last accepted step (at least ERR_OLD_MIN), for the PI controller.
    err_old: f64,
    evaluations: u64,
}

impl<const N: usize> Stepper<N> {
    /// A stepper for `method`. The first adaptive step is chosen by Hairer's starting-step
    /// algorithm on the first call of `step` after `new` or `restart`.
    pub fn new(method: Method) -> Self {
        Self { method, h_next: None, err_old: ERR_OLD_MIN, evaluations: 0 }
    }

    /// The method and settings this stepper was made with.
    pub fn method(&self) -> Method {
        self.method
    }

    /// Forgets the step history (after an event changes the equations), so the next step
    /// chooses its size afresh; the settings are kept. The evaluation count is kept too.
    pub fn restart(&mut self) {
        self.h_next = None;
        self.err_old = ERR_OLD_MIN;
    }

    /// The next adaptive step the controller proposes (`None` after `new` and `restart`), s.
    pub fn next_step_s(&self) -> Option<f64> {
        self.h_next
    }

    /// Proposes the next adaptive step, s, with a fresh error history: a caller handing the
    /// integration over from another method gives it that method's step.
    pub fn propose_step_s(&mut self, h_s: f64) {
        self.h_next = (h_s > 0.0 && h_s.is_finite()).then_some(h_s);
        self.err_old = ERR_OLD_MIN;
    }

    /// Takes one accepted step from (t, y), whose derivative is `f0`, ending no later than
    /// `t_max` (landing on it exactly when the step would pass it). Rejected trial steps are
    /// retried inside, each shorter than the last, at most 400 times before `StepTooSmall`;
    /// `evaluations` counts the derivative calls made.
    ///
    /// A step that would stop short of `t_max` by less than about 1e-10·(|t| + 1) is stretched
    /// to land on `t_max` too. Landing sets `t1 = t_max` bit for bit. When the step was
    /// shortened to land, the step size proposed before the shortening is kept for the next
    /// step, so that the next interval does not begin with a needlessly small step.
    pub fn step<S: System<N>>(
        &mut self,
        sys: &mut S,
        t: f64,
        y: &[f64; N],
        f0: &[f64; N],
        t_max: f64,
    ) -> Result<Step<N>, StepError<S::Error>> {
        let mut out = Step::empty();
        self.step_into(sys, t, y, f0, t_max, &mut out)?;
        Ok(out)
    }

    /// [`Stepper::step`] into `out`, which is overwritten when the step succeeds and left
    /// unspecified when it fails (the step is some 1,300 bytes: a flight's loop keeps one and
    /// saves copying it at every step; DP54 writes its stages there as it goes).
    pub fn step_into<S: System<N>>(
        &mut self,
        sys: &mut S,
        t: f64,
        y: &[f64; N],
        f0: &[f64; N],
        t_max: f64,
        out: &mut Step<N>,
    ) -> Result<(), StepError<S::Error>> {
        let span = t_max - t;
        // `!(span > 0)` also catches NaN, so that a bad call fails instead of looping.
        if !(span > 0.0) {
            return Err(StepError::StepTooSmall { t_s: t });
        }
        match self.method {
            Method::Rk4 { step_s } => {
                if !(step_s >= min_step(t)) {
                    return Err(StepError::StepTooSmall { t_s: t });
                }
                let (h, t1) = clip(t, step_s, t_max);
                *out = self.rk4(sys, t, y, f0, h, t1)?;
                Ok(())
            }
            Method::DormandPrince54 { rtol, atol } => self.dp54_adaptive(sys, t, y, f0, t_max, rtol, atol, out),
        }
    }

    /// Takes one step of exactly `h` from (t, y), whose derivative is `f0`, with the stepper's
    /// method and no error control: a DP54 step is neither rejected nor used to choose the next
    /// step, and the stepper's step-size history is left alone. It is meant for verification
    /// (the convergence order of the methods) and for integrating on a grid of one's own.
    /// `evaluations` counts its derivative calls: 6 for DP54, 4 for RK4. A step `h` below the
    /// smallest step that moves `t` (or not a number) gives `StepTooSmall`.
    pub fn step_fixed<S: System<N>>(
        &mut self,
        sys: &mut S,
        t: f64,
        y: &[f64; N],
        f0: &[f64; N],
        h: f64,
    ) -> Result<Step<N>, StepError<S::Error>> {
        if !(h >= min_step(t)) || !h.is_finite() {
            return Err(StepError::StepTooSmall { t_s: t });
        }
        match self.method {
            Method::Rk4 { .. } => self.rk4(sys, t, y, f0, h, t + h),
            Method::DormandPrince54 { .. } => {
                let mut out = Step::empty();
                out.k1 = *f0;
                self.dp54_stages(sys, t, y, h, t + h, &mut out)?;
                out.accept(t, t + h, h, y);
                Ok(out)
            }
        }
    }

    /// Derivative evaluations so far. DP54: 6 per trial step, accepted or rejected (the first
    /// stage is the previous step's last, first-same-as-last), plus 1 for the starting-step
    /// algorithm on the first step after `new` or `restart`. RK4: 4 per step (3 stages, and the
    /// derivative at the end that is the next step's first stage). The caller's evaluation of
    /// the initial `f0` is not counted.
    pub fn evaluations(&self) -> u64 {
        self.evaluations
    }

    /// Calls the system's derivative, counting it.
    #[inline(always)]
    fn call<S: System<N>>(
        &mut self,
        sys: &mut S,
        t: f64,
        y: &[f64; N],
        dy: &mut [f64; N],
    ) -> Result<(), StepError<S::Error>> {
        self.call_as::<S, false>(sys, t, y, dy)
    }

    /// Calls the system's derivative, at a step's end (`System::deriv_at_end`) when `AT_END`,
    /// counting it.
    #[inline(always)]
    fn call_as<S: System<N>, const AT_END: bool>(
        &mut self,
        sys: &mut S,
        t: f64,
        y: &[f64; N],
        dy: &mut [f64; N],
    ) -> Result<(), StepError<S::Error>> {
        self.evaluations += 1;
        let r = if AT_END { sys.deriv_at_end(t, y, dy) } else { sys.deriv(t, y, dy) };
        r.map_err(StepError::System)
    }

    /// One classical RK4 step (Kutta 1901; HNW 1993, Table II.1.2, left), with the derivative
    /// at the end computed for the Hermite dense output and the next step.
    fn rk4<S: System<N>>(
        &mut self,
        sys: &mut S,
        t: f64,
        y: &[f64; N],
        f0: &[f64; N],
        h: f64,
        t1: f64,
    ) -> Result<Step<N>, StepError<S::Error>> {
        let half = 0.5 * h;
        let tm = t + half;
        let mut ys = [0.0; N];
        let mut k2 = [0.0; N];
        let mut k3 = [0.0; N];
        let mut k4 = [0.0; N];
        for i in 0..N {
            ys[i] = y[i] + half * f0[i];
        }
        self.call(sys, tm, &ys, &mut k2)?;
        for i in 0..N {
            ys[i] = y[i] + half * k2[i];
        }
        self.call(sys, tm, &ys, &mut k3)?;
        for i in 0..N {
            ys[i] = y[i] + h * k3[i];
        }
        self.call(sys, t1, &ys, &mut k4)?;
        let h6 = h / 6.0;
        let mut y1 = [0.0; N];
        for i in 0..N {
            y1[i] = y[i] + h6 * (f0[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
        }
        let mut f1 = [0.0; N];
        self.call_as::<S, true>(sys, t1, &y1, &mut f1)?;
        // The cubic Hermite interpolant in Hairer's form with no quartic term (module docs).
        Ok(Step::hermite(t, t1, y, &y1, f0, &f1))
    }

    /// Adaptive DP54: trial steps until one passes the error test.
    #[allow(clippy::too_many_arguments)]
    fn dp54_adaptive<S: System<N>>(
        &mut self,
        sys: &mut S,
        t: f64,
        y: &[f64; N],
        f0: &[f64; N],
        t_max: f64,
        rtol: f64,
        atol: f64,
        out: &mut Step<N>,
    ) -> Result<(), StepError<S::Error>> {
        let span = t_max - t;
        let mut h = match self.h_next {
            Some(h) => h,
            None => self.initial_step(sys, t, y, f0, span, rtol, atol)?,
        };
        // The stages are written into `out` (first-same-as-last: k1 is f0).
        out.k1 = *f0;
        let mut rejected = false;
        let mut rejections = 0u32;
        let mut last_try = f64::INFINITY;
        loop {
            let (mut h_try, mut t1) = clip(t, h, t_max);
            if h_try >= last_try {
                // The stretch onto t_max gave back the size just rejected (an interval shorter
                // than the sliver): try the shrunk step as it is, so each trial is shorter.
                (h_try, t1) = (h, t + h);
            }
            last_try = h_try;
            let landing = t1 == t_max;
            // A landing step may be as short as the remaining interval; any other step must
            // still move t. `!(h >= ..)` also stops a NaN step.
            if !landing && !(h_try >= min_step(t)) {
                return Err(StepError::StepTooSmall { t_s: t });
            }
            self.dp54_stages(sys, t, y, h_try, t1, out)?;
            let err = out.error_norm(h_try, y, rtol, atol);
            if err <= 1.0 {
                // Accepted: the PI controller proposes the next step (Hairer and Wanner 1996,
                // IV.2, eq. 2.43c); err = 0 gives the maximum growth, err^−ALPHA being infinite.
                let fac = SAFETY * err.powf(-ALPHA) * self.err_old.powf(BETA);
                let mut h_new = h_try * fac.clamp(FAC_MIN, FAC_MAX);
                if rejected {
                    // No growth right after a rejection (HNW 1993, II.4, p. 168).
                    h_new = h_new.min(h_try);
                } else if h_try < h {
                    // The step was shortened to land on t_max: the proposal it replaced is
                    // still a valid estimate of the step the solution allows.
                    h_new = h_new.max(h);
                }
                self.err_old = err.max(ERR_OLD_MIN);
                self.h_next = Some(h_new);
                out.accept(t, t1, h_try, y);
                return Ok(());
            }
            // Rejected (or a non-finite error, which `err <= 1` also rejects): shrink by the
            // same formula without the PI term, at most by FAC_MIN (dopri5.f).
            rejected = true;
            rejections += 1;
            if rejections > MAX_REJECTIONS {
                return Err(StepError::StepTooSmall { t_s: t });
            }
            let fac = if err.is_finite() { (SAFETY * err.powf(-ALPHA)).max(FAC_MIN) } else { FAC_MIN };
            h = h_try * fac.min(1.0);
        }
    }

    /// The six new stages of a DP54 step of `h` from (t, y) into `k` (its k1 is f0, set by the
    /// caller), with the fifth-order solution at `t1` = t + h in `k.y1` and its derivative k7
    /// (FSAL) in `k.f1`.
    #[inline]
    fn dp54_stages<S: System<N>>(
        &mut self,
        sys: &mut S,
        t: f64,
        y: &[f64; N],
        h: f64,
        t1: f64,
        k: &mut Step<N>,
    ) -> Result<(), StepError<S::Error>> {
        let mut ys = [0.0; N];
        // k2 has no weight in the solution nor in the dense output: it stays here.
        let mut k2 = [0.0; N];
        for i in 0..N {
            ys[i] = y[i] + h * (A21 * k.k1[i]);
        }
        self.call(sys, t + C2 * h, &ys, &mut k2)?;
        for i in 0..N {
            ys[i] = y[i] + h * (A31 * k.k1[i] + A32 * k2[i]);
        }
        self.call(sys, t + C3 * h, &ys, &mut k.k3)?;
        for i in 0..N {
            ys[i] = y[i] + h * (A41 * k.k1[i] + A42 * k2[i] + A43 * k.k3[i]);
        }
        self.call(sys, t + C4 * h, &ys, &mut k.k4)?;
        for i in 0..N {
            ys[i] = y[i] + h * (A51 * k.k1[i] + A52 * k2[i] + A53 * k.k3[i] + A54 * k.k4[i]);
        }
        self.call(sys, t + C5 * h, &ys, &mut k.k5)?;
        for i in 0..N {
            ys[i] = y[i] + h * (A61 * k.k1[i] + A62 * k2[i] + A63 * k.k3[i] + A64 * k.k4[i] + A65 * k.k5[i]);
        }
        // c6 = 1: the sixth stage is at the step's end, t1 exactly when landing on t_max.
        self.call(sys, t1, &ys, &mut k.k6)?;
        // Local extrapolation: the fifth-order solution is propagated (HNW 1993, II.5).
        for i in 0..N {
            k.y1[i] = y[i] + h * (B1 * k.k1[i] + B3 * k.k3[i] + B4 * k.k4[i] + B5 * k.k5[i] + B6 * k.k6[i]);
        }
        self.call_as::<S, true>(sys, t1, &k.y1, &mut k.f1)?;
        Ok(())
    }

    /// Hairer's starting step size (HNW 1993, II.4, "Starting Step Size", steps a–f; dopri5.f,
    /// HINIT), bounded by the remaining interval. Costs one derivative evaluation.
    #[allow(clippy::too_many_arguments)]
    fn initial_step<S: System<N>>(
        &mut self,
        sys: &mut S,
        t: f64,
        y: &[f64; N],
        f0: &[f64; N],
        span: f64,
        rtol: f64,
        atol: f64,
    ) -> Result<f64, StepError<S::Error>> {
        // (a) d0 = ‖y0‖, d1 = ‖f0‖ in the norm (4.11), with the scale of y0 alone.
        let (mut d0, mut d1) = (0.0, 0.0);
        for i in 0..N {
            let sk = atol + rtol * y[i].abs();
            d0 += scaled(y[i], sk).powi(2);
            d1 += scaled(f0[i], sk).powi(2);
        }
        let n = N.max(1) as f64;
        let (d0, d1) = ((d0 / n).sqrt(), (d1 / n).sqrt());
        // (b) A first guess: the step in which an Euler step changes y by 1% of its size.
        let mut h0 = if d0 < 1e-5 || d1 < 1e-5 { 1e-6 } else { 0.01 * d0 / d1 };
        h0 = h0.min(span);
        // (c) An explicit Euler step, and (d) an estimate of the second derivative from it.
        let mut y1 = [0.0; N];
        for i in 0..N {
            y1[i] = y[i] + h0 * f0[i];
        }
        let mut f1 = [0.0; N];
        self.call(sys, t + h0, &y1, &mut f1)?;
        let mut d2 = 0.0;
        for i in 0..N {
            let sk = atol + rtol * y[i].abs();
            d2 += scaled(f1[i] - f0[i], sk).powi(2);
        }
        let d2 = (d2 / n).sqrt() / h0;
        // (e) h1 with h1^(p+1)·max(d1, d2) = 0.01, p + 1 = 5 for the fourth-order error
        // estimate; (f) at most 100·h0.
        let dmax = d1.max(d2);
        let h1 = if dmax <= 1e-15 { (h0 * 1e-3).max(1e-6) } else { (0.01 / dmax).powf(0.2) };
        let h = (100.0 * h0).min(h1).min(span);
        // A non-finite derivative gives a NaN here; fall back to the first guess, so that the
        // error test, not this estimate, is what rejects the step.
        Ok(if h.is_finite() && h > 0.0 { h } else { h0 })
    }
}

/// x / sk, taken as zero when x is zero, so that a component that is exactly zero with
/// atol = 0 (a scale of zero) does not turn the norm into NaN and reject every step.
#[inline(always)]
fn scaled(x: f64, sk: f64) -> f64 {
    if x == 0.0 {
        0.0
    } else {
        x / sk
    }
}

/// The step from t toward t_max: `h` when it stops short of t_max by more than a sliver,
/// otherwise the remaining interval, landing on t_max exactly.
#[inline]
fn clip(t: f64, h: f64, t_max: f64) -> (f64, f64) {
    if t + h > t_max - sliver(t) {
        (t_max - t, t_max)
    } else {
        (h, t + h)
    }
}

/// The parts of an accepted or trial DP54 step that live in its [`Step`].
impl<const N: usize> Step<N> {
    /// The RMS norm of the embedded error estimate e = h·Σ e_i k_i, each component scaled by
    /// atol + rtol·max(|y0_i|, |y1_i|) (HNW 1993, II.4, eq. 4.11).
    #[inline]
    fn error_norm(&self, h: f64, y0: &[f64; N], rtol: f64, atol: f64) -> f64 {
        let mut sum = 0.0;
        for i in 0..N {
            let e = h
                * (E1 * self.k1[i]
                    + E3 * self.k3[i]
                    + E4 * self.k4[i]
                    + E5 * self.k5[i]
                    + E6 * self.k6[i]
                    + E7 * self.f1[i]);
            let q = scaled(e, atol + rtol * y0[i].abs().max(self.y1[i].abs()));
            sum += q * q;
        }
        (sum / N.max(1) as f64).sqrt()
    }

    /// Makes the trial step of `h` from (t0, y0) whose stages are here the accepted step to
    /// `t1`; its dense output is worked out when first asked for.
    #[inline]
    fn accept(&mut self, t0: f64, t1: f64, h: f64, y0: &[f64; N]) {
        self.t0 = t0;
        self.t1 = t1;
        self.y0 = *y0;
        self.h = h;
        self.dense = OnceCell::new();
    }
}

/// Iterations of Brent's method before the root finder falls back to plain bisection.
const BRENT_MAX_ITER: usize = 100;
/// Bisection halves the bracket each time; 2200 halvings reach the spacing of f64 from any
/// finite bracket, so this bound is never the one that stops it.
const BISECT_MAX_ITER: usize = 2200;

/// A root of `f` in [a, b], where f(a) and f(b) differ in sign (or one is zero), to within
/// `tol_s` in t, by Brent's method (Brent 1973, ch. 4). Returns the bracket's end on the far
/// side of the sign change, so that an event is located at or just after its root.
///
/// Precisely: it returns `a` if `fa == 0`, else `b` if `fb == 0`; otherwise a point x of the
/// final bracket where f(x) is zero or has the sign of `fb`, the bracket being no wider than
/// max(tol_s, 4ε|x|). If `fa` and `fb` have the same sign (or either is NaN) it returns `b`.
/// Brent's iteration is capped at 100 steps, after which bisection finishes the bracket, so it
/// always ends.
pub fn find_root(mut f: impl FnMut(f64) -> f64, a: f64, b: f64, fa: f64, fb: f64, tol_s: f64) -> f64 {
    if fa == 0.0 {
        return a;
    }
    if fb == 0.0 {
        return b;
    }
    if !((fa < 0.0 && fb > 0.0) || (fa > 0.0 && fb < 0.0)) {
        return b;
    }
    let far_positive = fb > 0.0;
    // Brent's zeroin (Brent 1973, ch. 4, section 4.2): b is the best estimate, c the other end
    // of the bracket (f(b) and f(c) of opposite signs), a the previous b.
    let (mut a, mut fa, mut b, mut fb) = (a, fa, b, fb);
    let (mut c, mut fc) = (a, fa);
    let mut d = b - a;
    let mut e = d;
    let half_tol = 0.5 * tol_s.max(0.0);
    let mut converged = false;
    for iter in 0..=BRENT_MAX_ITER {
        if (fb > 0.0) == (fc > 0.0) {
            // The new b is on c's side: the bracket's other end is the previous b.
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            // Keep the smaller residual at b.
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol1 = half_tol.max(2.0 * f64::EPSILON * b.abs());
        let m = 0.5 * (c - b);
        if m.abs() <= tol1 || fb == 0.0 {
            converged = true;
            break;
        }
        if iter == BRENT_MAX_ITER {
            break;
        }
        if e.abs() >= tol1 && fa.abs() > fb.abs() {
            // Interpolate: the secant when only two points are distinct, inverse quadratic
            // interpolation otherwise (Brent 1973, ch. 4, eqs. 3.1-3.2).
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                p = 2.0 * m * s;
                q = 1.0 - s;
            } else {
                let qa = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * m * qa * (qa - r) - (b - a) * (r - 1.0));
                q = (qa - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            // Accept the interpolated point only if it falls well inside the bracket and the
            // steps are shrinking fast enough; otherwise bisect (Brent's safeguard).
            if 2.0 * p < (3.0 * m * q - (tol1 * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = m;
            }
        } else {
            d = m;
            e = m;
        }
        a = b;
        fa = fb;
        // Never step by less than tol1, so that the bracket keeps shrinking.
        b += if d.abs() > tol1 { d } else { tol1.copysign(m) };
        fb = f(b);
    }
    if !converged {
        // Brent's guarantee is in the bracket's width, not in an iteration count; bisection
        // from here reaches the tolerance in at most log2(width / tol) halvings.
        for _ in 0..BISECT_MAX_ITER {
            let tol1 = half_tol.max(2.0 * f64::EPSILON * b.abs());
            let mid = b + 0.5 * (c - b);
            if (0.5 * (c - b)).abs() <= tol1 || mid == b || mid == c || fb == 0.0 {
                break;
            }
            let fm = f(mid);
            if (fm > 0.0) == (fb > 0.0) {
                b = mid;
                fb = fm;
            } else {
                c = b;
                b = mid;
                fb = fm;
            }
        }
    }
    if fb == 0.0 || (fb > 0.0) == far_positive {
        b
    } else {
        c
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// y′ = −y.
    struct Decay;
    impl System<1> for Decay {
        type Error = ();
        fn deriv(&mut self, _t: f64, y: &[f64; 1], dy: &mut [f64; 1]) -> Result<(), ()> {
            dy[0] = -y[0];
            Ok(())
        }
    }

    /// Hairer's form with c5 = 0 is the cubic Hermite interpolant: its ends and end slopes
    /// match (y0, f0) and (y1, f1). The slopes are checked by central differences of step
    /// 1e-6 in θ, whose truncation error (~1e-12·|p‴|) and round-off (~1e-16/1e-6 = 1e-10)
    /// bound the tolerance of 1e-8.
    #[test]
    fn analytic_hermite_form_matches_end_values_and_slopes() {
        let mut st = Stepper::<1>::new(Method::Rk4 { step_s: 0.3 });
        let s = st.step(&mut Decay, 0.0, &[1.0], &[-1.0], 10.0).unwrap();
        let h = s.t1 - s.t0;
        let d = 1e-6 * h;
        let slope0 = (s.eval_component(0, s.t0 + d) - s.eval_component(0, s.t0 - d)) / (2.0 * d);
        let slope1 = (s.eval_component(0, s.t1 + d) - s.eval_component(0, s.t1 - d)) / (2.0 * d);
        assert!((slope0 - -1.0).abs() < 1e-8, "slope at t0 {slope0}");
        assert!((slope1 - s.f1[0]).abs() < 1e-8, "slope at t1 {slope1} vs {}", s.f1[0]);
        assert_eq!(s.eval(s.t1), s.y1);
        assert_eq!(s.eval(s.t0), s.y0);
    }

    /// The error test of a DP54 step is the RMS norm: two equal components of a decoupled
    /// system give the same norm as one, so the same steps.
    #[test]
    fn analytic_error_norm_is_rms() {
        struct Decay2;
        impl System<2> for Decay2 {
            type Error = ();
            fn deriv(&mut self, _t: f64, y: &[f64; 2], dy: &mut [f64; 2]) -> Result<(), ()> {
                dy[0] = -y[0];
                dy[1] = -y[1];
                Ok(())
            }
        }
        let m = Method::DormandPrince54 { rtol: 1e-6, atol: 1e-6 };
        let mut s1 = Stepper::<1>::new(m);
        let mut s2 = Stepper::<2>::new(m);
        let a = s1.step(&mut Decay, 0.0, &[1.0], &[-1.0], 5.0).unwrap();
        let b = s2.step(&mut Decay2, 0.0, &[1.0, 1.0], &[-1.0, -1.0], 5.0).unwrap();
        // Same arithmetic on each component: bit-equal steps are expected.
        assert_eq!(a.t1, b.t1);
        assert_eq!(a.y1[0], b.y1[1]);
    }
}
