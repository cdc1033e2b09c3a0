//! An L-stable Rosenbrock method for a point mass under stiff drag: RODASP, the six-stage,
//! stiffly accurate method of order 4(3) in the RODAS form of Hairer and Wanner (1996, *Solving
//! Ordinary Differential Equations II*, 2nd ed., VI.4) with Steinebach's coefficients (1995;
//! `rodas.f`, METH = 3), adaptive, on the second-order system r′ = v, v′ = a(r, v).
//!
//! Under a canopy the velocity relaxes to the terminal velocity with a time constant τ = v_t/2g
//! of a fraction of a second, while the descent itself changes over minutes. An explicit method
//! such as Dormand–Prince 5(4) must keep |hλ| inside its stability region (h ≲ 3.3 τ), so its
//! steps are held by stability there, not by accuracy; an L-stable method is not bound by that
//! and its steps follow the accuracy the tolerance asks for (decision 0018).
//!
//! Steinebach's coefficients rather than RODAS4's: on that slowly drifting, stiff solution
//! RODAS4's embedded estimate of order 3 loses order (the Prothero–Robinson order reduction of
//! Rosenbrock methods, HW 1996, VI.7) and overstates the error fifty times, so its steps are
//! half as long for the same accuracy; RODASP is built to keep its order there
//! (`analytic_quasi_steady_drift_is_within_tolerance`).
//!
//! The method, in Hairer and Wanner's transformed form (HW 1996, VI.4, eq. 4.8; `rodas.f`):
//!
//! (1/(hγ) I − J) u_i = f(y0 + Σ_{j<i} a_ij u_j) + Σ_{j<i} (c_ij/h) u_j,   y1 = y0 + Σ m_i u_i,
//!
//! six stages, order 4 with an embedded solution of order 3 whose difference is u_6 (the
//! method is stiffly accurate: y1 = Y_6 + u_6). The Jacobian J = ∂f/∂y must be the exact one
//! for the order to hold (a Rosenbrock method's order conditions contain it: left out, the
//! 1e-3 s⁻² of ∂a/∂r cost a hundredfold in steps); the system gives it
//! ([`PointMass::accel_jacobian`]). With J = [[0, I], [A_r, A_v]], each stage's 6 × 6 system
//! reduces to the 3 × 3 system (s² I − s A_v − A_r) u_r = b_v + (s I − A_v) b_r,
//! u_v = s u_r − b_r, s = 1/(hγ).
//!
//! The step's dense output is the cubic Hermite interpolant through both ends' states and
//! derivatives ([`crate::ode::Step::hermite`]); the derivative at the end is the next step's
//! first stage, so it costs nothing extra. The error norm and the landing on `t_max` are those
//! of `ode`'s Dormand–Prince: the RMS over all `N` components of the state with the scale
//! atol + rtol·max(|y0|, |y1|), the components the point mass does not move counting as zero
//! error, so that a tolerance means the same in both methods.

use crate::ode::{min_step, sliver, Step, StepError, MAX_REJECTIONS};

/// A point mass r″ = a(t, r, v) embedded in a state of `N` components: the position in
/// components 0–2 and the velocity in 3–5; every other component stays as it is.
pub trait PointMass<const N: usize> {
    /// The acceleration's error.
    type Error;
    /// Writes the state's derivative at (t, y) into `dy`: (v, a, 0, …).
    fn deriv(&mut self, t: f64, y: &[f64; N], dy: &mut [f64; N]) -> Result<(), Self::Error>;
    /// The same at a step's end (the next step's first stage), where a system may keep what it
    /// computes for its recorder; by default `deriv`.
    fn deriv_at_end(&mut self, t: f64, y: &[f64; N], dy: &mut [f64; N]) -> Result<(), Self::Error> {
        self.deriv(t, y, dy)
    }
    /// The Jacobian blocks (∂a/∂r, ∂a/∂v) at (t, y), row-major. The method's order rests on
    /// them being exact (to about 1e-10 s⁻² here, where the descent's entries are 1e-3 s⁻²
    /// for ∂a/∂r and 1 s⁻¹ for ∂a/∂v).
    fn accel_jacobian(&mut self, t: f64, y: &[f64; N]) -> Result<(Mat3x3, Mat3x3), Self::Error>;
}

/// A 3 × 3 matrix, row-major: a block of the point mass's Jacobian.
pub type Mat3x3 = [[f64; 3]; 3];

// RODASP: G. Steinebach (1995), "Order-reduction of ROW-methods for DAEs and method of lines
// applications", Preprint 1741, TH Darmstadt, as given in Hairer's `rodas.f` (METH = 3,
// "coefficients for RODAS with order 4 for linear parabolic problems"), in the transformed
// form: GAMMA, the stage matrix A (a_ij), the matrix C (c_ij); the solution weights are
// (a_51, …, a_54, 1, 1) (stiffly accurate). The nodes α_i are not needed: the system is
// autonomous (a point mass under gravity, drag and wind depends on t only through what the
// stop times cut).
const GAMMA: f64 = 0.25;
const A21: f64 = 3.0;
const A31: f64 = 1.831036793486759;
const A32: f64 = 0.4955183967433795;
const A41: f64 = 2.304376582692669;
const A42: f64 = -0.05249275245743001;
const A43: f64 = -1.176798761832782;
const A51: f64 = -7.170454962423024;
const A52: f64 = -4.741636671481785;
const A53: f64 = -16.31002631330971;
const A54: f64 = -1.062004044111401;
const C21: f64 = -12.0;
const C31: f64 = -8.791795173947035;
const C32: f64 = -2.207865586973518;
const C41: f64 = 10.81793056857153;
const C42: f64 = 6.780270611428266;
const C43: f64 = 19.5348594464241;
const C51: f64 = 34.19095006749676;
const C52: f64 = 15.49671153725963;
const C53: f64 = 54.7476087596413;
const C54: f64 = 14.16005392148534;
const C61: f64 = 34.62605830930532;
const C62: f64 = 15.30084976114473;
const C63: f64 = 56.99955578662667;
const C64: f64 = 18.40807009793095;
const C65: f64 = -5.714285714285717;

// Step-size control for the embedded order 3 (the error estimate is O(h⁴)): the classical
// h·min(6, max(0.2, 0.9·err^(−1/4))), the growth limits of `rodas.f` (FAC1 = 5, FAC2 = 1/6 on
// the inverse), no growth right after a rejection (HNW 1993, II.4).
const SAFETY: f64 = 0.9;
const FAC_MIN: f64 = 0.2;
const FAC_MAX: f64 = 6.0;
/// What a Jacobian costs, counted in derivative evaluations: the system's blocks take one
/// evaluation's Earth and air and a few more of gravity and the air (`sim::descent`).
const JACOBIAN_EVALUATIONS: u64 = 2;

/// Carries the step size of the Rosenbrock method from one step to the next.
#[derive(Clone, Debug)]
pub struct Stepper<const N: usize> {
    rtol: f64,
    atol: f64,
    h_next: Option<f64>,
    evaluations: u64,
}

type M3 = Mat3x3;

#[inline]
fn mat_vec(m: &M3, v: &[f64; 3]) -> [f64; 3] {
    [
        m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2],
        m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2],
        m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2],
    ]
}

/// The inverse of a 3 × 3 matrix by its cofactors, or `None` when it is singular.
fn inverse(m: &M3) -> Option<M3> {
    let c00 = m[1][1] * m[2][2] - m[1][2] * m[2][1];
    let c01 = m[1][2] * m[2][0] - m[1][0] * m[2][2];
    let c02 = m[1][0] * m[2][1] - m[1][1] * m[2][0];
    let det = m[0][0] * c00 + m[0][1] * c01 + m[0][2] * c02;
    if !(det.abs() > 0.0) || !det.is_finite() {
        return None;
    }
    let k = 1.0 / det;
    Some([
        [c00 * k, (m[0][2] * m[2][1] - m[0][1] * m[2][2]) * k, (m[0][1] * m[1][2] - m[0][2] * m[1][1]) * k],
        [c01 * k, (m[0][0] * m[2][2] - m[0][2] * m[2][0]) * k, (m[0][2] * m[1][0] - m[0][0] * m[1][2]) * k],
        [c02 * k, (m[0][1] * m[2][0] - m[0][0] * m[2][1]) * k, (m[0][0] * m[1][1] - m[0][1] * m[1][0]) * k],
    ])
}

/// The linear system of one step: (1/(hγ) I − J) u = b, reduced to the 3 × 3 system for u_r.
struct Solver {
    s: f64,
    a_v: M3,
    m_inv: M3,
}

impl Solver {
    fn new(h: f64, a_r: &M3, a_v: &M3) -> Option<Self> {
        let s = 1.0 / (h * GAMMA);
        let mut m = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                m[i][j] = -s * a_v[i][j] - a_r[i][j];
            }
            m[i][i] += s * s;
        }
        Some(Self { s, a_v: *a_v, m_inv: inverse(&m)? })
    }

    /// u from b = (b_r, b_v): (s² I − s A_v − A_r) u_r = b_v + (s I − A_v) b_r, u_v = s u_r − b_r.
    #[inline]
    fn solve(&self, b_r: &[f64; 3], b_v: &[f64; 3]) -> ([f64; 3], [f64; 3]) {
        let av_br = mat_vec(&self.a_v, b_r);
        let rhs = [
            b_v[0] + self.s * b_r[0] - av_br[0],
            b_v[1] + self.s * b_r[1] - av_br[1],
            b_v[2] + self.s * b_r[2] - av_br[2],
        ];
        let u_r = mat_vec(&self.m_inv, &rhs);
        let u_v = [self.s * u_r[0] - b_r[0], self.s * u_r[1] - b_r[1], self.s * u_r[2] - b_r[2]];
        (u_r, u_v)
    }
}

/// A stage increment u = (u_r, u_v).
type U = ([f64; 3], [f64; 3]);

impl<const N: usize> Stepper<N> {
    /// A stepper at rtol and atol; the first step is chosen by Hairer's starting-step algorithm.
    pub fn new(rtol: f64, atol: f64) -> Self {
        Self { rtol, atol, h_next: None, evaluations: 0 }
    }

    /// Forgets the step history (the equations changed), keeping the count of evaluations.
    pub fn restart(&mut self) {
        self.h_next = None;
    }

    /// The next step the controller proposes (`None` after `new` and `restart`), s.
    pub fn next_step_s(&self) -> Option<f64> {
        self.h_next
    }

    /// Proposes the next step, s: a caller handing over from another method gives it its step.
    pub fn propose_step_s(&mut self, h_s: f64) {
        self.h_next = (h_s > 0.0 && h_s.is_finite()).then_some(h_s);
    }

    /// Derivative evaluations so far: five per trial step, one at each accepted step's end
    /// (the next step's first stage), two for the Jacobian per step, and one for the starting
    /// step after `new` or `restart`.
    pub fn evaluations(&self) -> u64 {
        self.evaluations
    }

    fn call<S: PointMass<N>>(&mut self, sys: &mut S, t: f64, y: &[f64; N]) -> Result<[f64; N], StepError<S::Error>> {
        self.evaluations += 1;
        let mut dy = [0.0; N];
        sys.deriv(t, y, &mut dy).map_err(StepError::System)?;
        Ok(dy)
    }

    /// One accepted step from (t, y), whose derivative is `f0`, ending no later than `t_max`
    /// and landing on it exactly when it would pass it, into `out` with its Hermite dense
    /// output. Rejected trials are retried inside, at most 400 of them.
    pub fn step_into<S: PointMass<N>>(
        &mut self,
        sys: &mut S,
        t: f64,
        y: &[f64; N],
        f0: &[f64; N],
        t_max: f64,
        out: &mut Step<N>,
    ) -> Result<(), StepError<S::Error>> {
        let span = t_max - t;
        if !(span > 0.0) || N < 6 {
            return Err(StepError::StepTooSmall { t_s: t });
        }
        let mut h = match self.h_next {
            Some(h) => h,
            None => self.initial_step(sys, t, y, f0, span)?,
        };
        let (a_r, a_v) = self.jacobian(sys, t, y)?;
        let mut rejected = false;
        let mut rejections = 0u32;
        loop {
            let (h_try, t1) = if t + h > t_max - sliver(t) { (t_max - t, t_max) } else { (h, t + h) };
            let landing = t1 == t_max;
            if !landing && !(h_try >= min_step(t)) {
                return Err(StepError::StepTooSmall { t_s: t });
            }
            let Some(solver) = Solver::new(h_try, &a_r, &a_v) else {
                return Err(StepError::StepTooSmall { t_s: t });
            };
            let (y1, err_u) = self.stages(sys, t, y, f0, h_try, &solver)?;
            let err = self.error_norm(y, &y1, &err_u);
            if err <= 1.0 {
                let fac = if err > 0.0 { SAFETY * err.powf(-0.25) } else { FAC_MAX };
                let mut h_new = h_try * fac.clamp(FAC_MIN, FAC_MAX);
                if rejected {
                    h_new = h_new.min(h_try);
                } else if h_try < h {
                    // Shortened to land on t_max: the proposal it replaced still holds.
                    h_new = h_new.max(h);
                }
                self.h_next = Some(h_new);
                self.evaluations += 1;
                let mut f1 = [0.0; N];
                sys.deriv_at_end(t1, &y1, &mut f1).map_err(StepError::System)?;
                *out = Step::hermite(t, t1, y, &y1, f0, &f1);
                return Ok(());
            }
            rejected = true;
            rejections += 1;
            if rejections > MAX_REJECTIONS {
                return Err(StepError::StepTooSmall { t_s: t });
            }
            let fac = if err.is_finite() { (SAFETY * err.powf(-0.25)).max(FAC_MIN) } else { FAC_MIN };
            h = h_try * fac.min(1.0);
        }
    }

    /// The Jacobian blocks at (t, y), counted as `JACOBIAN_EVALUATIONS`.
    fn jacobian<S: PointMass<N>>(
        &mut self,
        sys: &mut S,
        t: f64,
        y: &[f64; N],
    ) -> Result<(M3, M3), StepError<S::Error>> {
        self.evaluations += JACOBIAN_EVALUATIONS;
        sys.accel_jacobian(t, y).map_err(StepError::System)
    }

    /// The six stages of a step of `h`: the fourth-order solution and the error increment u_6.
    fn stages<S: PointMass<N>>(
        &mut self,
        sys: &mut S,
        t: f64,
        y: &[f64; N],
        f0: &[f64; N],
        h: f64,
        solver: &Solver,
    ) -> Result<([f64; N], U), StepError<S::Error>> {
        let inv_h = 1.0 / h;
        // The stage state y0 + Σ a_ij u_j, in the point mass's six components.
        let at = |w: &[(f64, &U)]| -> [f64; N] {
            let mut ys = *y;
            for (a, u) in w {
                for i in 0..3 {
                    ys[i] += a * u.0[i];
                    ys[3 + i] += a * u.1[i];
                }
            }
            ys
        };
        // The right-hand side f(Y_i) + Σ (c_ij/h) u_j, split into its r and v parts.
        let rhs = |f: &[f64; N], w: &[(f64, &U)]| -> ([f64; 3], [f64; 3]) {
            let (mut b_r, mut b_v) = ([f[0], f[1], f[2]], [f[3], f[4], f[5]]);
            for (c, u) in w {
                let k = c * inv_h;
                for i in 0..3 {
                    b_r[i] += k * u.0[i];
                    b_v[i] += k * u.1[i];
                }
            }
            (b_r, b_v)
        };
        let solve = |b: ([f64; 3], [f64; 3])| solver.solve(&b.0, &b.1);
        let u1 = solve(rhs(f0, &[]));
        let f2 = self.call(sys, t, &at(&[(A21, &u1)]))?;
        let u2 = solve(rhs(&f2, &[(C21, &u1)]));
        let f3 = self.call(sys, t, &at(&[(A31, &u1), (A32, &u2)]))?;
        let u3 = solve(rhs(&f3, &[(C31, &u1), (C32, &u2)]));
        let f4 = self.call(sys, t, &at(&[(A41, &u1), (A42, &u2), (A43, &u3)]))?;
        let u4 = solve(rhs(&f4, &[(C41, &u1), (C42, &u2), (C43, &u3)]));
        let y5 = at(&[(A51, &u1), (A52, &u2), (A53, &u3), (A54, &u4)]);
        let f5 = self.call(sys, t, &y5)?;
        let u5 = solve(rhs(&f5, &[(C51, &u1), (C52, &u2), (C53, &u3), (C54, &u4)]));
        // Stiffly accurate: the sixth stage is at the embedded solution Y_6 = Y_5 + u_5, and
        // the solution is Y_6 + u_6.
        let mut y6 = y5;
        for i in 0..3 {
            y6[i] += u5.0[i];
            y6[3 + i] += u5.1[i];
        }
        let f6 = self.call(sys, t, &y6)?;
        let u6 = solve(rhs(&f6, &[(C61, &u1), (C62, &u2), (C63, &u3), (C64, &u4), (C65, &u5)]));
        let mut y1 = y6;
        for i in 0..3 {
            y1[i] += u6.0[i];
            y1[3 + i] += u6.1[i];
        }
        Ok((y1, u6))
    }

    /// The RMS over all N components of u_6 / (atol + rtol·max(|y0|, |y1|)); the components
    /// the point mass does not move have no error.
    fn error_norm(&self, y0: &[f64; N], y1: &[f64; N], e: &U) -> f64 {
        let mut sum = 0.0;
        for i in 0..6 {
            let ei = if i < 3 { e.0[i] } else { e.1[i - 3] };
            let sk = self.atol + self.rtol * y0[i].abs().max(y1[i].abs());
            if ei != 0.0 {
                let q = ei / sk;
                sum += q * q;
            }
        }
        (sum / N as f64).sqrt()
    }

    /// Hairer's starting step (HNW 1993, II.4; `dopri5.f`, HINIT) for an error of order 4.
    fn initial_step<S: PointMass<N>>(
        &mut self,
        sys: &mut S,
        t: f64,
        y: &[f64; N],
        f0: &[f64; N],
        span: f64,
    ) -> Result<f64, StepError<S::Error>> {
        let n = N as f64;
        let (mut d0, mut d1) = (0.0, 0.0);
        for i in 0..N {
            let sk = self.atol + self.rtol * y[i].abs();
            d0 += (y[i] / sk).powi(2);
            d1 += (f0[i] / sk).powi(2);
        }
        let (d0, d1) = ((d0 / n).sqrt(), (d1 / n).sqrt());
        let h0 = if d0 < 1e-5 || d1 < 1e-5 { 1e-6 } else { 0.01 * d0 / d1 }.min(span);
        let mut y1 = *y;
        for i in 0..N {
            y1[i] += h0 * f0[i];
        }
        let f1 = self.call(sys, t + h0, &y1)?;
        let mut d2 = 0.0;
        for i in 0..N {
            let sk = self.atol + self.rtol * y[i].abs();
            d2 += ((f1[i] - f0[i]) / sk).powi(2);
        }
        let d2 = (d2 / n).sqrt() / h0;
        let dmax = d1.max(d2);
        let h1 = if dmax <= 1e-15 { (h0 * 1e-3).max(1e-6) } else { (0.01 / dmax).powf(0.25) };
        let h = (100.0 * h0).min(h1).min(span);
        Ok(if h.is_finite() && h > 0.0 { h } else { h0 })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A body falling through uniform air with quadratic drag, v′ = −g − k|v|v, from rest: the
    /// closed form is v = −v_t tanh(g t/v_t), z = z0 − (v_t²/g) ln cosh(g t/v_t), v_t = √(g/k)
    /// (e.g. Marion and Thornton, Classical Dynamics, §2.4).
    struct Fall {
        k: f64,
    }
    const G: f64 = 9.81;
    impl PointMass<13> for Fall {
        type Error = ();
        fn deriv(&mut self, _t: f64, y: &[f64; 13], dy: &mut [f64; 13]) -> Result<(), ()> {
            let v = [y[3], y[4], y[5]];
            let s = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            *dy = [0.0; 13];
            dy[..3].copy_from_slice(&v);
            dy[3] = -self.k * s * v[0];
            dy[4] = -self.k * s * v[1];
            dy[5] = -G - self.k * s * v[2];
            Ok(())
        }
        fn accel_jacobian(&mut self, _t: f64, y: &[f64; 13]) -> Result<(M3, M3), ()> {
            let v = [y[3], y[4], y[5]];
            let s = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            let mut j = [[0.0; 3]; 3];
            for a in 0..3 {
                for b in 0..3 {
                    j[a][b] = -self.k * (if a == b { s } else { 0.0 } + if s > 0.0 { v[a] * v[b] / s } else { 0.0 });
                }
            }
            Ok(([[0.0; 3]; 3], j))
        }
    }

    fn fall_exact(k: f64, t: f64) -> (f64, f64) {
        let vt = (G / k).sqrt();
        let x = G * t / vt;
        (1000.0 - vt * vt / G * x.cosh().ln(), -vt * x.tanh())
    }

    fn fly(k: f64, tol: f64, t_end: f64) -> ([f64; 13], u64, u64) {
        let mut sys = Fall { k };
        let mut st = Stepper::<13>::new(tol, tol);
        let mut y = [0.0; 13];
        y[2] = 1000.0;
        y[6] = 1.0;
        let mut f = [0.0; 13];
        sys.deriv(0.0, &y, &mut f).unwrap();
        let (mut t, mut steps) = (0.0, 0);
        let mut out = Step::empty();
        while t < t_end {
            st.step_into(&mut sys, t, &y, &f, t_end, &mut out).unwrap();
            t = out.t1;
            y = out.y1;
            f = out.f1;
            steps += 1;
        }
        (y, steps, st.evaluations())
    }

    /// Falling from rest under a drag of time constant τ = v_t/2g = 0.8 s for 120 s: the height
    /// and speed follow the closed form within the tolerance's scale 1e-8 (1 + |y|) (measured
    /// 1.0e-8 m of 6e-6 m and 1.8e-11 m/s), in 104 steps, most of them in the transient from rest.
    /// Steps of an explicit method would be held below 3.3 τ once the speed settles.
    #[test]
    fn analytic_stiff_fall_follows_the_closed_form() {
        let k = 0.04; // v_t = 15.7 m/s, τ = 0.8 s
        let (y, steps, evals) = fly(k, 1e-8, 120.0);
        let (z, v) = fall_exact(k, 120.0);
        assert!((y[2] - z).abs() < 1e-8 * (1.0 + z.abs()), "z {} vs {z}", y[2]);
        assert!((y[5] - v).abs() < 1e-8 * (1.0 + v.abs()), "v {} vs {v}", y[5]);
        assert!(steps < 120, "{steps} steps, {evals} evaluations");
    }

    /// The global error at fixed steps falls with the fourth power of the step: halving it
    /// shrinks the error about 16 times (RODASP is of order 4). Over 2 s of the fall's
    /// transient from 5 m/s down (not from rest: |v|v is not smooth at v = 0), h = 0.05 →
    /// 0.025 → 0.0125 s, against the closed form started at the time that speed is reached.
    #[test]
    fn analytic_rodasp_converges_at_fourth_order() {
        let k = 0.04;
        let err = |h: f64| {
            let mut sys = Fall { k };
            let mut st = Stepper::<13>::new(1.0, 1.0);
            let vt = (G / k).sqrt();
            // The closed form's time at which the speed is 5 m/s.
            let t0 = vt / G * (5.0 / vt).atanh();
            let mut y = [0.0; 13];
            (y[2], y[5]) = fall_exact(k, t0);
            let mut f = [0.0; 13];
            sys.deriv(0.0, &y, &mut f).unwrap();
            let n = (2.0 / h).round() as usize;
            for i in 0..n {
                let t = i as f64 * h;
                let (a_r, a_v) = st.jacobian(&mut sys, t, &y).unwrap();
                let solver = Solver::new(h, &a_r, &a_v).unwrap();
                y = st.stages(&mut sys, t, &y, &f, h, &solver).unwrap().0;
                sys.deriv(t + h, &y, &mut f).unwrap();
            }
            (y[5] - fall_exact(k, t0 + 2.0).1).abs()
        };
        let (e1, e2, e3) = (err(0.05), err(0.025), err(0.0125));
        let (r1, r2) = (e1 / e2, e2 / e3);
        // Measured 17.1 and 16.6 (and 23.3, 19.9, 18.1 from h = 0.4 down): the ratio falls
        // toward 16 as the fifth-order term fades; a wrong coefficient would leave order 3 or
        // less (a ratio of 8 or below).
        assert!(
            (15.0..18.5).contains(&r1) && (15.0..18.5).contains(&r2),
            "ratios {r1:.2}, {r2:.2} ({e1:e}, {e2:e}, {e3:e})"
        );
    }

    /// A canopy's quasi-steady descent through an exponential atmosphere (scale height 8 km,
    /// v_t = 18–20 m/s): the speed drifts with the density while any deviation from it relaxes
    /// in 0.5 s, the case where Rosenbrock methods lose order. Over 100 s at 1e-8 the height and
    /// speed stay within the tolerance's scale of a 1e-12 run (measured 5.6e-8 m against
    /// 1.1e-5 m and 8.5e-8 m/s against 1.9e-7 m/s), in under 130 steps (measured 118; RODAS4's
    /// coefficients took 139, with errors of 4e-9: its estimate was fifty times too high).
    #[test]
    fn analytic_quasi_steady_drift_is_within_tolerance() {
        struct Drift;
        const K: f64 = 0.03;
        const H_S: f64 = 8000.0;
        impl PointMass<13> for Drift {
            type Error = ();
            fn deriv(&mut self, _t: f64, y: &[f64; 13], dy: &mut [f64; 13]) -> Result<(), ()> {
                let v = [y[3], y[4], y[5]];
                let s = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
                let k = K * (-(y[2] - 1000.0) / H_S).exp();
                *dy = [0.0; 13];
                dy[..3].copy_from_slice(&v);
                dy[3] = -k * s * v[0];
                dy[4] = -k * s * v[1];
                dy[5] = -G - k * s * v[2];
                Ok(())
            }
            fn accel_jacobian(&mut self, _t: f64, y: &[f64; 13]) -> Result<(M3, M3), ()> {
                let v = [y[3], y[4], y[5]];
                let s = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
                let k = K * (-(y[2] - 1000.0) / H_S).exp();
                let (mut a_r, mut a_v) = ([[0.0; 3]; 3], [[0.0; 3]; 3]);
                for a in 0..3 {
                    for b in 0..3 {
                        a_v[a][b] = -k * (if a == b { s } else { 0.0 } + v[a] * v[b] / s);
                    }
                    // ∂(−k(z)|v|v)/∂z with k′ = −k/H_s.
                    a_r[a][2] = k / H_S * s * v[a];
                }
                Ok((a_r, a_v))
            }
        }
        let fly = |tol: f64| {
            let mut st = Stepper::<13>::new(tol, tol);
            let mut y = [0.0; 13];
            y[2] = 3000.0;
            y[4] = 3.0;
            y[5] = -(G / (K * (-2000.0f64 / H_S).exp())).sqrt();
            let mut f = [0.0; 13];
            Drift.deriv(0.0, &y, &mut f).unwrap();
            let (mut t, mut steps) = (0.0, 0);
            let mut out = Step::empty();
            while t < 100.0 {
                st.step_into(&mut Drift, t, &y, &f, 100.0, &mut out).unwrap();
                (t, y, f) = (out.t1, out.y1, out.f1);
                steps += 1;
            }
            (y, steps)
        };
        let ((y, steps), (y_ref, _)) = (fly(1e-8), fly(1e-12));
        let (dz, dv) = ((y[2] - y_ref[2]).abs(), (y[5] - y_ref[5]).abs());
        assert!(dz < 1e-8 * (1.0 + y_ref[2].abs()) && dv < 1e-8 * (1.0 + y_ref[5].abs()), "Δz {dz:e} m, Δv {dv:e} m/s");
        assert!(steps < 130, "{steps} steps");
    }
}
