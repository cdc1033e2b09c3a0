//! The integrators and the root finder against closed forms: convergence orders, tolerance
//! proportionality, dense output accuracy, landing on interval ends, failure modes and the
//! evaluation counts the stepper documents.

use hpr_engine::ode::{find_root, Method, Step, StepError, Stepper, System};

/// The logistic equation y′ = y(1 − y), whose solution through (t0, y0) is
/// y = 1/(1 + (1/y0 − 1)·e^−(t − t0)); from y(0) = 1/2, y = 1/(1 + e^−t). It is nonlinear,
/// and on it both methods reach their asymptotic error ratios at moderate steps.
struct Logistic {
    calls: u64,
}

impl Logistic {
    fn exact_from(t0: f64, y0: f64, t: f64) -> f64 {
        1.0 / (1.0 + (1.0 / y0 - 1.0) * (-(t - t0)).exp())
    }
}

impl System<1> for Logistic {
    type Error = ();
    fn deriv(&mut self, _t: f64, y: &[f64; 1], dy: &mut [f64; 1]) -> Result<(), ()> {
        self.calls += 1;
        dy[0] = y[0] * (1.0 - y[0]);
        Ok(())
    }
}

/// The harmonic oscillator x″ = −x as y = (x, v); from (1, 0) the solution is (cos t, −sin t),
/// and from any (x0, v0) at t0 it is a rotation by t − t0.
struct Oscillator {
    calls: u64,
}

impl Oscillator {
    fn exact_from(t0: f64, y0: &[f64; 2], t: f64) -> [f64; 2] {
        let (s, c) = (t - t0).sin_cos();
        [y0[0] * c + y0[1] * s, -y0[0] * s + y0[1] * c]
    }
}

impl System<2> for Oscillator {
    type Error = ();
    fn deriv(&mut self, _t: f64, y: &[f64; 2], dy: &mut [f64; 2]) -> Result<(), ()> {
        self.calls += 1;
        dy[0] = y[1];
        dy[1] = -y[0];
        Ok(())
    }
}

/// y′ = −y, y = e^−t.
struct Decay;

impl System<1> for Decay {
    type Error = ();
    fn deriv(&mut self, _t: f64, y: &[f64; 1], dy: &mut [f64; 1]) -> Result<(), ()> {
        dy[0] = -y[0];
        Ok(())
    }
}

/// The global error at t = 4 of `n` fixed steps of `method` on the logistic equation from
/// y(0) = 1/2.
fn logistic_global_error(method: Method, n: u32) -> f64 {
    let h = 4.0 / f64::from(n);
    let mut sys = Logistic { calls: 0 };
    let mut st = Stepper::<1>::new(method);
    let (mut t, mut y, mut f) = (0.0, [0.5], [0.0]);
    sys.deriv(t, &y, &mut f).unwrap();
    for k in 0..n {
        let s = st.step_fixed(&mut sys, t, &y, &f, h).unwrap();
        // The grid is k·h, not a running sum, so that round-off in t does not enter.
        t = f64::from(k + 1) * h;
        (y, f) = (s.y1, s.f1);
    }
    (y[0] - Logistic::exact_from(0.0, 0.5, t)).abs()
}

/// Runs `st` adaptively from (t0, y0) to `t_end`, returning the accepted steps.
fn run<S: System<N>, const N: usize>(
    st: &mut Stepper<N>,
    sys: &mut S,
    t0: f64,
    y0: [f64; N],
    t_end: f64,
) -> Vec<Step<N>>
where
    S::Error: std::fmt::Debug,
{
    let (mut t, mut y, mut f) = (t0, y0, [0.0; N]);
    sys.deriv(t, &y, &mut f).unwrap();
    let mut steps = Vec::new();
    while t < t_end {
        let s = st.step(sys, t, &y, &f, t_end).unwrap();
        (t, y, f) = (s.t1, s.y1, s.f1);
        steps.push(s);
        assert!(steps.len() < 1_000_000, "no progress");
    }
    steps
}

const DP_FIXED: Method = Method::DormandPrince54 { rtol: 1.0, atol: 1.0 };

/// Halving the step of a fifth-order method shrinks its global error about 2^5 = 32 times.
/// Fixed steps of DP54 (step_fixed, no error control) on the logistic equation to t = 4, at
/// 20, 40 and 80 steps (h = 0.2, 0.1, 0.05): the errors (2.3e-9 down to 2.3e-12) are far
/// above round-off (~1e-16 per step, so ~1e-14 at most) and in the asymptotic range, where the
/// next term of the error changes the ratio by O(h), a few percent (measured 31.1 and 31.8;
/// at h = 0.4 the ratio is still 28); [28, 36] allows ±12%.
#[test]
fn analytic_dp54_converges_at_fifth_order() {
    let e: Vec<f64> = [20, 40, 80].iter().map(|&n| logistic_global_error(DP_FIXED, n)).collect();
    for w in e.windows(2) {
        let ratio = w[0] / w[1];
        println!("dp54 fixed: {:.3e} -> {:.3e}, ratio {ratio:.2}", w[0], w[1]);
        assert!((28.0..36.0).contains(&ratio), "observed {ratio:.2}, expected about 32");
    }
}

/// Halving the step of RK4 shrinks its global error about 2^4 = 16 times. Same problem and
/// argument as the DP54 test, at 40, 80 and 160 steps (errors 3.2e-8 down to 1.2e-10;
/// measured 16.5 and 16.3); [14.5, 17.5] allows about ±9%.
#[test]
fn analytic_rk4_converges_at_fourth_order() {
    let m = Method::Rk4 { step_s: 0.1 };
    let e: Vec<f64> = [40, 80, 160].iter().map(|&n| logistic_global_error(m, n)).collect();
    for w in e.windows(2) {
        let ratio = w[0] / w[1];
        println!("rk4: {:.3e} -> {:.3e}, ratio {ratio:.2}", w[0], w[1]);
        assert!((14.5..17.5).contains(&ratio), "observed {ratio:.2}, expected about 16");
    }
}

/// RK4 through `step` at a fixed step_s follows the same grid, and gives the same bits, as
/// step_fixed.
#[test]
fn analytic_rk4_step_matches_fixed_grid() {
    let mut sys = Logistic { calls: 0 };
    let mut st = Stepper::<1>::new(Method::Rk4 { step_s: 0.25 });
    let steps = run(&mut st, &mut sys, 0.0, [0.5], 4.0);
    // 4 / 0.25 = 16 exactly, with t accumulated in binary fractions without round-off.
    assert_eq!(steps.len(), 16);
    let e = (steps[15].y1[0] - Logistic::exact_from(0.0, 0.5, 4.0)).abs();
    assert_eq!(e, logistic_global_error(Method::Rk4 { step_s: 0.25 }, 16));
}

/// With rtol = atol = 1e-8 over 10 periods of the oscillator, the global error is below 1e-6:
/// it is about the sum of the local errors, each held near the tolerance by the controller,
/// and DOPRI5 at these settings takes about 600 steps, so at most ~6e-6 and in practice less,
/// since the propagated fifth-order solution errs well below the estimate (measured 2.0e-7,
/// and 1.9e-9 at 1e-10, a ratio of 102). Tightening to
/// 1e-10 shrinks the error by roughly the same factor as the tolerance: with local
/// extrapolation, the error per unit step is the fifth-order one, ∝ h^5, while the controller
/// sets h^5 ∝ tol, so the global error is nearly proportional to tol. The ratio for a factor
/// 100 in tolerance is asserted in [30, 300] (a factor ~3 either way allows for the
/// controller's safety factor and the PI term).
#[test]
fn analytic_dp54_adaptive_meets_tolerance() {
    let t_end = 20.0 * std::f64::consts::PI;
    let err_at = |tol: f64| {
        let mut sys = Oscillator { calls: 0 };
        let mut st = Stepper::<2>::new(Method::DormandPrince54 { rtol: tol, atol: tol });
        let steps = run(&mut st, &mut sys, 0.0, [1.0, 0.0], t_end);
        let last = steps.last().unwrap();
        let ex = Oscillator::exact_from(0.0, &[1.0, 0.0], t_end);
        let e = (last.y1[0] - ex[0]).hypot(last.y1[1] - ex[1]);
        println!("tol {tol:e}: {} steps, {} calls, global error {e:.3e}", steps.len(), sys.calls);
        e
    };
    let e8 = err_at(1e-8);
    let e10 = err_at(1e-10);
    assert!(e8 < 1e-6, "global error {e8:.3e} at tol 1e-8");
    let ratio = e8 / e10;
    println!("tolerance proportionality: ratio {ratio:.1} for a factor 100");
    assert!((30.0..300.0).contains(&ratio), "observed {ratio:.1}");
}

/// The dense output of DOPRI5 is of order 4: its local error, against the exact solution
/// through the step's start, is O(h^5), so halving h shrinks it about 32 times. Measured on
/// one logistic step from t0 = 1.2 at h = 0.1 and 0.05, as the largest error over θ = k/16
/// (measured 33.8; 35.6 one halving earlier, 33.0 one later); [28, 36] allows for the O(h)
/// correction and for the worst θ shifting between sizes.
#[test]
fn analytic_dense_output_is_fourth_order() {
    let dense_err = |h: f64| {
        let mut sys = Logistic { calls: 0 };
        let mut st = Stepper::<1>::new(DP_FIXED);
        let (t0, y0) = (1.2, [Logistic::exact_from(0.0, 0.5, 1.2)]);
        let mut f0 = [0.0];
        sys.deriv(t0, &y0, &mut f0).unwrap();
        let s = st.step_fixed(&mut sys, t0, &y0, &f0, h).unwrap();
        (1..16)
            .map(|k| {
                let t = t0 + h * f64::from(k) / 16.0;
                (s.eval_component(0, t) - Logistic::exact_from(t0, y0[0], t)).abs()
            })
            .fold(0.0, f64::max)
    };
    let (a, b) = (dense_err(0.1), dense_err(0.05));
    let ratio = a / b;
    println!("dense local error {a:.3e} -> {b:.3e}, ratio {ratio:.2}");
    assert!((28.0..36.0).contains(&ratio), "observed {ratio:.2}, expected about 32");
}

/// Between steps of an adaptive run, the dense output is about as accurate as the steps: its
/// local error (against the exact solution through each step's start) stays within a small
/// multiple of the tolerance the controller holds each step's error estimate to. The
/// embedded estimate and the dense output are both fourth-order quantities on the same
/// stages, so their errors are of one size; the bound of 5 × tol is that argument with
/// room for the error constants, which differ (measured 3.3e-9 = 0.33 tol, against 3.2e-10
/// at the steps' ends).
#[test]
fn analytic_dense_output_within_step_error_in_adaptive_run() {
    let tol = 1e-8;
    let mut sys = Oscillator { calls: 0 };
    let mut st = Stepper::<2>::new(Method::DormandPrince54 { rtol: tol, atol: tol });
    let steps = run(&mut st, &mut sys, 0.0, [1.0, 0.0], 20.0);
    let mut worst_dense: f64 = 0.0;
    let mut worst_end: f64 = 0.0;
    for s in &steps {
        for k in 1..8 {
            let t = s.t0 + (s.t1 - s.t0) * f64::from(k) / 8.0;
            let y = s.eval(t);
            let ex = Oscillator::exact_from(s.t0, &s.y0, t);
            worst_dense = worst_dense.max((y[0] - ex[0]).abs().max((y[1] - ex[1]).abs()));
        }
        let ex = Oscillator::exact_from(s.t0, &s.y0, s.t1);
        worst_end = worst_end.max((s.y1[0] - ex[0]).abs().max((s.y1[1] - ex[1]).abs()));
    }
    println!("worst local error: dense {worst_dense:.3e}, at step ends {worst_end:.3e}");
    // The scale of each component is atol + rtol·|y| ≤ 2·tol for |y| ≤ 1.
    assert!(worst_dense < 5.0 * tol, "dense local error {worst_dense:.3e}");
}

/// The cubic Hermite interpolant of an RK4 step of y′ = −y at its midpoint. Hermite
/// interpolation of exact data errs there by y⁗(ξ)·(h/2)^4/4! = h^4/384·e^−ξ (the Hermite
/// interpolation error, y⁗(ξ)·(t − t0)²(t − t1)²/4!); RK4's own local error, h^5/120, moves the midpoint by about half of
/// that, h^5/240, which at h = 0.02 is 1.3e-11 against 4.2e-10: the measured error is asserted
/// equal to −h^4/384·e^(−h/2) + h^5/240 to 0.1%: taking ξ = h/2 leaves relative terms of
/// O(h²) = 4e-4 (measured 4.8e-5).
#[test]
fn analytic_rk4_hermite_dense_output_matches() {
    let h = 0.02;
    let mut st = Stepper::<1>::new(Method::Rk4 { step_s: h });
    let s = st.step(&mut Decay, 0.0, &[1.0], &[-1.0], 1.0).unwrap();
    assert_eq!(s.t1, h);
    let mid = s.eval_component(0, 0.5 * h);
    let err = mid - (-0.5 * h).exp();
    let predicted = -h.powi(4) / 384.0 * (-0.5 * h).exp() + h.powi(5) / 240.0;
    let rel = (err - predicted).abs() / predicted.abs();
    println!("hermite midpoint error {err:.4e}, predicted {predicted:.4e}, rel {rel:.2e}");
    assert!(rel < 1e-3, "relative difference {rel:.3e}");
}

/// Steps never pass t_max and land on it bit for bit, for both methods and for interval ends
/// that are not binary fractions.
#[test]
fn analytic_steps_land_exactly_on_t_max() {
    let stops = [0.1 + 0.2, 1.0 / 3.0, 0.7, 1.0 + 1e-12, 2.0_f64.sqrt()];
    for m in [Method::Rk4 { step_s: 0.013 }, Method::DormandPrince54 { rtol: 1e-9, atol: 1e-9 }] {
        let mut st = Stepper::<1>::new(m);
        let (mut t, mut y, mut f) = (0.0, [1.0], [-1.0]);
        for &stop in &stops {
            loop {
                let s = st.step(&mut Decay, t, &y, &f, stop).unwrap();
                assert!(s.t1 <= stop, "{m:?}: step to {} passed {stop}", s.t1);
                (t, y, f) = (s.t1, s.y1, s.f1);
                if t == stop {
                    break;
                }
            }
            // Exact equality is the contract: the caller compares t1 with its stop time.
            assert_eq!(t.to_bits(), stop.to_bits());
        }
    }
    // A stop within 1e-12 of the previous one (a sliver) is reached in one step.
    let mut st = Stepper::<1>::new(Method::Rk4 { step_s: 0.1 });
    let s = st.step(&mut Decay, 1.0, &[1.0], &[-1.0], 1.0 + 1e-12).unwrap();
    assert_eq!(s.t1, 1.0 + 1e-12);
}

/// After a step is shortened to land on a stop time, the next step starts from the size
/// proposed before the shortening, not from a size scaled from the short step. A stop 1e-7
/// after the current time forces a landing step of 1e-7; the next step is asserted at least
/// half the step before it (the controller alone would allow at most 10 × 1e-7).
#[test]
fn analytic_landing_keeps_unclipped_proposal() {
    let mut st = Stepper::<1>::new(Method::DormandPrince54 { rtol: 1e-8, atol: 1e-8 });
    let (mut t, mut y, mut f) = (0.0, [1.0], [-1.0]);
    let mut last_h = 0.0;
    for _ in 0..10 {
        let s = st.step(&mut Decay, t, &y, &f, 10.0).unwrap();
        last_h = s.t1 - s.t0;
        (t, y, f) = (s.t1, s.y1, s.f1);
    }
    let stop = t + 1e-7;
    let s = st.step(&mut Decay, t, &y, &f, stop).unwrap();
    assert_eq!(s.t1, stop);
    let s2 = st.step(&mut Decay, s.t1, &s.y1, &s.f1, 10.0).unwrap();
    let h2 = s2.t1 - s2.t0;
    println!("step before the stop {last_h:.3e}, step after {h2:.3e}");
    assert!(h2 >= 0.5 * last_h, "step after landing {h2:.3e} vs before {last_h:.3e}");
}

/// y′ = y² from y(0) = 1 is 1/(1 − t), which blows up at t = 1. The adaptive stepper cannot
/// pass the pole: its steps shrink until they fall below the smallest step that moves t,
/// and it returns StepTooSmall there, rather than hanging or accepting a non-finite state.
/// The steps near the pole scale as (1 − t)·tol^(1/5), so they fall below the smallest step,
/// 16ε ≈ 3.6e-15, only within ~1e-13 of the numerical pole; that pole is displaced from t = 1
/// by the error accumulated in 1/y (1/y = 1 − t exactly, and its error is of the order of the
/// tolerance, 1e-8; measured 1.1e-9 past 1). The assertion, |t_s − 1| < 1e-6, keeps a factor
/// 100 over that.
#[test]
fn analytic_step_too_small_at_a_pole() {
    struct Blowup;
    impl System<1> for Blowup {
        type Error = ();
        fn deriv(&mut self, _t: f64, y: &[f64; 1], dy: &mut [f64; 1]) -> Result<(), ()> {
            dy[0] = y[0] * y[0];
            Ok(())
        }
    }
    let mut st = Stepper::<1>::new(Method::DormandPrince54 { rtol: 1e-8, atol: 1e-8 });
    let (mut t, mut y, mut f) = (0.0, [1.0], [1.0]);
    let mut n = 0;
    let t_s = loop {
        match st.step(&mut Blowup, t, &y, &f, 2.0) {
            Ok(s) => {
                assert!(s.y1[0].is_finite(), "accepted a non-finite state at {}", s.t1);
                (t, y, f) = (s.t1, s.y1, s.f1);
            }
            Err(StepError::StepTooSmall { t_s }) => break t_s,
            Err(e) => panic!("unexpected {e:?}"),
        }
        n += 1;
        assert!(n < 100_000, "no StepTooSmall after {n} steps");
    };
    println!("StepTooSmall at t = {t_s} after {n} steps, {} evaluations", st.evaluations());
    assert!((t_s - 1.0).abs() < 1e-6, "t_s = {t_s}");
}

/// A derivative's error comes back unchanged as StepError::System, from the first step whose
/// stages reach past t = 0.5, and the steps before it end at or before 0.5.
#[test]
fn analytic_system_error_propagates() {
    struct FailsLate;
    impl System<1> for FailsLate {
        type Error = f64;
        fn deriv(&mut self, t: f64, y: &[f64; 1], dy: &mut [f64; 1]) -> Result<(), f64> {
            if t > 0.5 {
                return Err(t);
            }
            dy[0] = -y[0];
            Ok(())
        }
    }
    for m in [Method::Rk4 { step_s: 0.03 }, Method::DormandPrince54 { rtol: 1e-8, atol: 1e-8 }] {
        let mut st = Stepper::<1>::new(m);
        let (mut t, mut y, mut f) = (0.0, [1.0], [-1.0]);
        let failed_at = loop {
            match st.step(&mut FailsLate, t, &y, &f, 1.0) {
                Ok(s) => (t, y, f) = (s.t1, s.y1, s.f1),
                Err(StepError::System(at)) => break at,
                Err(e) => panic!("{m:?}: unexpected {e:?}"),
            }
        };
        assert!(t <= 0.5 && failed_at > 0.5, "{m:?}: at t = {t}, failed at {failed_at}");
    }
}

/// The evaluation count is what Stepper::evaluations documents, checked against the system's
/// own count of its calls: RK4 4 per step; DP54 fixed steps 6 per step; adaptive DP54 6 per
/// trial plus 1 for the starting step after new and after restart.
#[test]
fn analytic_evaluation_counts() {
    let mut sys = Logistic { calls: 0 };
    let mut st = Stepper::<1>::new(Method::Rk4 { step_s: 0.1 });
    let steps = run(&mut st, &mut sys, 0.0, [0.5], 1.0);
    // run() makes one call of its own for the initial derivative, which is not the stepper's.
    assert_eq!(st.evaluations(), 4 * steps.len() as u64);
    assert_eq!(sys.calls, st.evaluations() + 1);

    let mut sys = Logistic { calls: 0 };
    let mut st = Stepper::<1>::new(DP_FIXED);
    let f0 = [0.0];
    for k in 0..5 {
        st.step_fixed(&mut sys, f64::from(k) * 0.1, &[1.0], &f0, 0.1).unwrap();
    }
    assert_eq!(st.evaluations(), 30);
    assert_eq!(sys.calls, 30);

    let mut sys = Oscillator { calls: 0 };
    let mut st = Stepper::<2>::new(Method::DormandPrince54 { rtol: 1e-8, atol: 1e-8 });
    let steps = run(&mut st, &mut sys, 0.0, [1.0, 0.0], 5.0);
    let first = st.evaluations();
    assert_eq!(sys.calls, first + 1);
    assert_eq!((first - 1) % 6, 0, "{first} evaluations");
    let trials = (first - 1) / 6;
    assert!(trials >= steps.len() as u64);
    st.restart();
    let more = run(&mut st, &mut sys, 5.0, steps.last().unwrap().y1, 6.0);
    let second = st.evaluations() - first;
    assert_eq!((second - 1) % 6, 0, "{second} evaluations after restart");
    println!(
        "dp54: {} accepted of {trials} trials, {first} evaluations; after restart {} steps",
        steps.len(),
        more.len()
    );

    // A jump in the forcing at t = 1 makes the step that crosses it fail the error test:
    // rejected trials are counted too, 6 each.
    struct Jump {
        calls: u64,
    }
    impl System<1> for Jump {
        type Error = ();
        fn deriv(&mut self, t: f64, _y: &[f64; 1], dy: &mut [f64; 1]) -> Result<(), ()> {
            self.calls += 1;
            dy[0] = if t < 1.0 { 0.0 } else { 1.0 };
            Ok(())
        }
    }
    let mut sys = Jump { calls: 0 };
    let mut st = Stepper::<1>::new(Method::DormandPrince54 { rtol: 1e-8, atol: 1e-8 });
    let steps = run(&mut st, &mut sys, 0.0, [0.0], 2.0);
    let n = st.evaluations();
    assert_eq!(sys.calls, n + 1);
    assert_eq!((n - 1) % 6, 0, "{n} evaluations");
    let trials = (n - 1) / 6;
    println!("jump: {} accepted of {trials} trials", steps.len());
    assert!(trials > steps.len() as u64, "no rejection at the jump");
    // The error the jump leaves (y = max(0, t − 1) exactly) is printed, not asserted: an
    // embedded estimate is not reliable across a discontinuity, which is why the simulation
    // makes every thrust-curve knot a stop time (docs/integrator-and-events.md).
    let e = (steps.last().unwrap().y1[0] - 1.0).abs();
    println!("jump: error at t = 2 is {e:.3e} with rtol = atol = 1e-8");
}

/// Brent's method finds √2 as the root of x² − 2 in [1, 2] to 1e-12 and returns the end of
/// the final bracket where f has the sign of f(b): x² − 2 ≥ 0.
#[test]
fn analytic_find_root_sqrt2() {
    let mut calls = 0;
    let x = find_root(
        |x| {
            calls += 1;
            x * x - 2.0
        },
        1.0,
        2.0,
        -1.0,
        2.0,
        1e-12,
    );
    println!("root {x:.17}, {calls} evaluations");
    assert!((x - 2.0_f64.sqrt()).abs() <= 1e-12, "x = {x}");
    assert!(x * x - 2.0 >= 0.0, "x = {x} is on the near side");
    // Brent's method converges superlinearly on a smooth root: far fewer than the 40
    // bisections 1e-12 would need.
    assert!(calls < 15, "{calls} evaluations");

    // With the sign change the other way, and with the bracket given from the right, the
    // result is still on the side of f(b).
    let x = find_root(|x| 2.0 - x * x, 1.0, 2.0, 1.0, -2.0, 1e-12);
    assert!(2.0 - x * x <= 0.0 && (x - 2.0_f64.sqrt()).abs() <= 1e-12);
    let x = find_root(|x| x * x - 2.0, 2.0, 1.0, 2.0, -1.0, 1e-12);
    assert!(x * x - 2.0 <= 0.0 && (x - 2.0_f64.sqrt()).abs() <= 1e-12);
}

/// A zero at either end is returned as that end, without evaluating f.
#[test]
fn analytic_find_root_zero_at_ends() {
    let never = |_: f64| -> f64 { panic!("f must not be called") };
    assert_eq!(find_root(never, 0.5, 1.0, 0.0, 3.0, 1e-9), 0.5);
    assert_eq!(find_root(never, 0.5, 1.0, -3.0, 0.0, 1e-9), 1.0);
}

/// On a discontinuous sign change (a step at t = 0.3) there is no root to converge to, only
/// the jump: the finder ends with a bracket no wider than tol around it and returns the far
/// side, t ≥ 0.3, within tol of the jump, in a bounded number of evaluations (bisection would
/// need log2(1/1e-9) = 30; Brent's safeguard costs at most a few times that).
#[test]
fn analytic_find_root_discontinuous() {
    let tol = 1e-9;
    let mut calls = 0;
    let x = find_root(
        |t| {
            calls += 1;
            if t < 0.3 {
                -1.0
            } else {
                1.0
            }
        },
        0.0,
        1.0,
        -1.0,
        1.0,
        tol,
    );
    println!("jump located at {x:.12}, {calls} evaluations");
    assert!(x >= 0.3 && x - 0.3 <= tol, "x = {x}");
    assert!(calls <= 150, "{calls} evaluations");
}

/// A very flat root (x^9) and a root at an end's neighbour in floating point both terminate,
/// with the result on the far side.
#[test]
fn analytic_find_root_flat_and_tight() {
    let x = find_root(|x: f64| x.powi(9), -1.0, 3.0, -1.0, 3f64.powi(9), 1e-10);
    assert!(x.powi(9) >= 0.0 && x.abs() <= 1e-10, "x = {x}");
    let b = 1.0 + f64::EPSILON;
    let x = find_root(|x| x - 1.0 - 0.5 * f64::EPSILON, 1.0, b, -0.5 * f64::EPSILON, 0.5 * f64::EPSILON, 0.0);
    assert_eq!(x, b);
}

/// Issue 11, defect 1: an interval shorter than the stepper's sliver (1e-10·(|t| + 1)) whose
/// one landing step is rejected used to be retried at the same size for ever, since the
/// shrunk step was stretched back onto the interval's end. On y′ = K·y with K = 1e20 the
/// error of a step of 5e-14 s is about (K h)^5 ≫ 1, and of any step above the smallest,
/// 3.6e-15 s (K h ≥ 3.6e5): each trial must now be shorter than the last, so the stepper ends in
/// StepTooSmall at t = 0 after a few dozen trials (each at most 0.9 of the last), not never.
/// The step runs on a thread and the test waits at most 20 s for it, so that the old hang
/// fails the test instead of stalling it.
#[test]
fn regress_issue_11_rejected_landing_step_ends() {
    struct Stiff;
    impl System<1> for Stiff {
        type Error = ();
        fn deriv(&mut self, _t: f64, y: &[f64; 1], dy: &mut [f64; 1]) -> Result<(), ()> {
            dy[0] = 1e20 * y[0];
            Ok(())
        }
    }
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let mut st = Stepper::<1>::new(Method::DormandPrince54 { rtol: 1e-8, atol: 1e-8 });
        let r = st.step(&mut Stiff, 0.0, &[1.0], &[1e20], 5e-14);
        let _ = tx.send((r.map(|s| s.t1), st.evaluations()));
    });
    let (r, evaluations) = rx.recv_timeout(std::time::Duration::from_secs(20)).expect("the step ended within 20 s");
    println!("{r:?} after {evaluations} evaluations");
    assert_eq!(r, Err(StepError::StepTooSmall { t_s: 0.0 }));
    // At most 400 rejected trials of 6 evaluations, and the starting step's one.
    assert!(evaluations <= 6 * 401 + 1, "{evaluations} evaluations");
}
