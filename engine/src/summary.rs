//! The whole-flight summary `hpr fly` prints last: a recorder that watches every accepted step
//! and every event, and passes them on to another recorder.
//!
//! Heights are of the centre of mass above the launch site's ellipsoidal height; speeds and
//! accelerations are those of the centre of dry mass (the body point where the centre of mass
//! ends up at burnout, as RocketPy reports them), taken at the ends of the accepted steps and at
//! events; accelerations are kinematic (gravity's pull included, not an accelerometer's specific
//! force). The largest speed is also looked for between two consecutive step ends where it peaks
//! (its rate falls through zero): on the cubic Hermite interpolant of their speeds and rates,
//! whose error is h⁴/384 · max|v⁗| (de Boor 1978, ch. IV), so that it does not depend on where
//! the steps happen to end.

use crate::frames::{Body, Launch, Vec3};
use crate::recorder::{Event, EventKind, Phase, Recorder, RecorderStop, Sample, Termination};
use crate::sim::{Outcome, Simulation};

/// The numbers of a whole flight.
#[derive(Clone, Debug, PartialEq)]
pub struct Summary {
    /// How it ended (until [`SummaryRecorder::finish`], `GroundHit`).
    pub termination: Termination,
    /// Apogee of the centre of mass above the launch site, m.
    pub apogee_agl_m: Option<f64>,
    /// Time of apogee, s.
    pub apogee_time_s: Option<f64>,
    /// East of the pad at apogee, m.
    pub apogee_east_m: Option<f64>,
    /// North of the pad at apogee, m.
    pub apogee_north_m: Option<f64>,
    /// Largest speed of the centre of dry mass, m/s: at the step ends and events, and between
    /// two step ends where it peaks, on their cubic (module documentation).
    pub max_speed_m_s: f64,
    /// Largest Mach number.
    pub max_mach: f64,
    /// Largest acceleration of the centre of dry mass, m/s².
    pub max_accel_m_s2: f64,
    /// Largest acceleration while a motor burns, m/s².
    pub max_accel_powered_m_s2: f64,
    /// Rail exit time, s.
    pub rail_exit_time_s: Option<f64>,
    /// Speed at rail exit, m/s.
    pub rail_exit_speed_m_s: Option<f64>,
    /// Last burnout, s.
    pub burnout_time_s: Option<f64>,
    /// Time of ground contact, s.
    pub impact_time_s: Option<f64>,
    /// Speed at ground contact, m/s.
    pub impact_speed_m_s: Option<f64>,
    /// East of the pad at landing, m.
    pub landing_east_m: Option<f64>,
    /// North of the pad at landing, m.
    pub landing_north_m: Option<f64>,
    /// Static margin at liftoff, calibres (centre of pressure aft of the centre of mass).
    pub static_margin_cal: Option<f64>,
    /// Accepted steps.
    pub steps: u64,
    /// Derivative evaluations.
    pub evaluations: u64,
    /// Geodetic latitude and longitude of the centre of mass at apogee, degrees.
    pub apogee_lat_lon_deg: Option<(f64, f64)>,
    /// Geodetic latitude and longitude of the centre of mass at ground contact, degrees.
    pub landing_lat_lon_deg: Option<(f64, f64)>,
    /// The rate at which the centre of mass's height falls at ground contact, m/s (positive
    /// down): the vertical part of the impact.
    pub impact_vertical_speed_m_s: Option<f64>,
    /// For each parachute (in the flight's order), the rate at which the centre of mass's
    /// height falls at the end of the stage it was the last to open (when the next one opens,
    /// or at ground contact), m/s; none if it never opened or another opened at the same time.
    pub descent_rate_m_s: Vec<Option<f64>>,
    /// Mass at liftoff, kg (the stability report, `crate::stability`).
    pub liftoff_mass_kg: Option<f64>,
    /// Average thrust of the motors lit at the start over the liftoff weight.
    pub thrust_to_weight: Option<f64>,
    /// Centre of mass at liftoff, m aft of the nose tip.
    pub cg_liftoff_station_m: Option<f64>,
    /// Centre of mass after the last burnout, m aft of the nose tip.
    pub cg_burnout_station_m: Option<f64>,
    /// The Mach numbers of the stability report (`stability::STABILITY_MACH`).
    pub stability_mach: Vec<Option<f64>>,
    /// The centre of pressure at each of `stability_mach`, m aft of the nose tip.
    pub cp_station_m: Vec<Option<f64>>,
    /// The static margin at liftoff at each of `stability_mach`, calibres.
    pub static_margin_liftoff_cal: Vec<Option<f64>>,
    /// The static margin after burnout at each of `stability_mach`, calibres.
    pub static_margin_burnout_cal: Vec<Option<f64>>,
}

impl Summary {
    /// A summary of nothing yet: no events, zero maxima.
    fn empty() -> Self {
        Summary {
            termination: Termination::GroundHit,
            apogee_agl_m: None,
            apogee_time_s: None,
            apogee_east_m: None,
            apogee_north_m: None,
            max_speed_m_s: 0.0,
            max_mach: 0.0,
            max_accel_m_s2: 0.0,
            max_accel_powered_m_s2: 0.0,
            rail_exit_time_s: None,
            rail_exit_speed_m_s: None,
            burnout_time_s: None,
            impact_time_s: None,
            impact_speed_m_s: None,
            landing_east_m: None,
            landing_north_m: None,
            static_margin_cal: None,
            steps: 0,
            evaluations: 0,
            apogee_lat_lon_deg: None,
            landing_lat_lon_deg: None,
            impact_vertical_speed_m_s: None,
            descent_rate_m_s: Vec::new(),
            liftoff_mass_kg: None,
            thrust_to_weight: None,
            cg_liftoff_station_m: None,
            cg_burnout_station_m: None,
            stability_mach: Vec::new(),
            cp_station_m: Vec::new(),
            static_margin_liftoff_cal: Vec::new(),
            static_margin_burnout_cal: Vec::new(),
        }
    }
}

/// Watches a flight and builds its [`Summary`], passing everything on to `inner`.
pub struct SummaryRecorder<'a> {
    inner: &'a mut dyn Recorder,
    dry_cg: Vec3<Body>,
    site_h_m: f64,
    powered: (f64, f64),
    /// The last step end's time, speed, rate of speed and phase, while no event has come since.
    prev: Option<(f64, f64, f64, Phase)>,
    /// The parachute opened last, and the time it opened.
    last_open: Option<(usize, f64)>,
    /// The summary so far.
    pub summary: Summary,
}

/// The largest value of the cubic Hermite interpolant on [t0, t1] of a speed with values v0, v1
/// and rates r0 > 0 > r1 at the ends: its rate, a quadratic in θ = (t − t0)/(t1 − t0), goes from
/// h·r0 > 0 to h·r1 < 0, so it has one root in (0, 1), found here by bisection.
fn hermite_peak(t0: f64, v0: f64, r0: f64, t1: f64, v1: f64, r1: f64) -> f64 {
    let h = t1 - t0;
    let (m0, m1) = (h * r0, h * r1);
    // dp/dθ = a θ² + b θ + m0 for p(θ) = (2θ³ − 3θ² + 1) v0 + (θ³ − 2θ² + θ) m0
    // + (−2θ³ + 3θ²) v1 + (θ³ − θ²) m1.
    let a = 6.0 * (v0 - v1) + 3.0 * (m0 + m1);
    let b = -6.0 * (v0 - v1) - 4.0 * m0 - 2.0 * m1;
    let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
    // 60 halvings leave an interval of 1e-18: below the spacing of f64 near the root.
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if (a * mid + b) * mid + m0 > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let th = 0.5 * (lo + hi);
    let th2 = th * th;
    let th3 = th2 * th;
    (2.0 * th3 - 3.0 * th2 + 1.0) * v0 + (th3 - 2.0 * th2 + th) * m0 + (-2.0 * th3 + 3.0 * th2) * v1 + (th3 - th2) * m1
}

impl<'a> SummaryRecorder<'a> {
    /// A summary recorder for `sim`, passing on to `inner`.
    pub fn new(sim: &Simulation, inner: &'a mut dyn Recorder) -> Self {
        let dry = sim.vehicle.dry();
        let first_ignition = sim.vehicle.motors.iter().map(|m| m.ignition_s).fold(f64::INFINITY, f64::min);
        Self {
            inner,
            dry_cg: dry.cg(),
            site_h_m: sim.env.earth.site().h_m,
            powered: (first_ignition, sim.vehicle.last_burnout_s()),
            prev: None,
            last_open: None,
            summary: Summary { descent_rate_m_s: vec![None; sim.parachutes.len()], ..Summary::empty() },
        }
    }

    /// Takes the maxima at a step end or an event into account; returns the speed, velocity
    /// and acceleration of the centre of dry mass there, which a step end's peak search uses
    /// too (worked out once: they are most of a step end's cost here).
    fn watch(&mut self, s: &Sample) -> (f64, Vec3<Launch>, Vec3<Launch>) {
        let (v, a) = s.velocity_and_acceleration_of(&self.dry_cg);
        let speed = v.norm();
        let accel = if s.phase == Phase::Pad { 0.0 } else { a.norm() };
        let m = &mut self.summary;
        m.max_speed_m_s = m.max_speed_m_s.max(speed);
        m.max_mach = m.max_mach.max(s.mach);
        m.max_accel_m_s2 = m.max_accel_m_s2.max(accel);
        if s.t_s >= self.powered.0 && s.t_s <= self.powered.1 {
            m.max_accel_powered_m_s2 = m.max_accel_powered_m_s2.max(accel);
        }
        (speed, v, a)
    }

    /// Completes the summary with the outcome.
    pub fn finish(mut self, sim: &Simulation, out: &Outcome) -> Summary {
        self.summary.termination = out.termination;
        self.summary.steps = out.steps;
        self.summary.evaluations = out.evaluations;
        if out.termination != Termination::GroundHit {
            self.summary.impact_time_s = None;
        }
        self.summary.static_margin_cal = static_margin_cal(sim, 0.0);
        let r = sim.stability();
        let m = &mut self.summary;
        m.liftoff_mass_kg = Some(r.liftoff_mass_kg);
        m.thrust_to_weight = r.thrust_to_weight;
        m.cg_liftoff_station_m = Some(r.cg_liftoff_station_m);
        m.cg_burnout_station_m = Some(r.cg_burnout_station_m);
        m.stability_mach = crate::stability::STABILITY_MACH.iter().map(|&x| Some(x)).collect();
        m.cp_station_m = r.cp_station_m;
        m.static_margin_liftoff_cal = r.static_margin_liftoff_cal;
        m.static_margin_burnout_cal = r.static_margin_burnout_cal;
        self.summary
    }
}

/// The static margin at time `t_s` at Mach 0: (x_cp − x_cg)/d from the normal force.
pub fn static_margin_cal(sim: &Simulation, t_s: f64) -> Option<f64> {
    let burning: Vec<bool> = sim.vehicle.motors.iter().map(|m| t_s >= m.ignition_s && t_s < m.burnout_s()).collect();
    let cg = -sim.vehicle.mass_props(t_s, &burning).r.z();
    sim.vehicle.aero.static_margin_cal(0.0, cg)
}

impl Recorder for SummaryRecorder<'_> {
    fn row(&mut self, s: &Sample) -> Result<(), RecorderStop> {
        self.inner.row(s)
    }
    fn step(&mut self, s: &Sample) -> Result<(), RecorderStop> {
        let (speed, v, a) = self.watch(s);
        let rate = if speed > 0.0 { v.dot(&a) / speed } else { 0.0 };
        // A peak of the speed inside the last step: refine it on the step ends' cubic. Only
        // within one phase and with no event since the last step end, where the equations and
        // the rates at both ends belong to one smooth piece of the flight.
        if let Some((t0, v0, r0, phase)) = self.prev {
            if phase == s.phase && r0 > 0.0 && rate < 0.0 && s.t_s > t0 {
                let peak = hermite_peak(t0, v0, r0, s.t_s, speed, rate);
                self.summary.max_speed_m_s = self.summary.max_speed_m_s.max(peak);
            }
        }
        self.prev = Some((s.t_s, speed, rate, s.phase));
        self.inner.step(s)
    }
    fn event(&mut self, e: &Event) -> Result<(), RecorderStop> {
        let s = &e.sample;
        self.watch(s);
        self.prev = None;
        let m = &mut self.summary;
        match e.kind {
            EventKind::Apogee => {
                m.apogee_agl_m = Some(s.h_cm_m - self.site_h_m);
                m.apogee_time_s = Some(s.t_s);
                m.apogee_east_m = Some(s.r_cm.x());
                m.apogee_north_m = Some(s.r_cm.y());
                m.apogee_lat_lon_deg = Some(s.lat_lon_deg);
            }
            EventKind::RailExit => {
                m.rail_exit_time_s = Some(s.t_s);
                m.rail_exit_speed_m_s = Some(s.velocity_of(&self.dry_cg).norm());
            }
            EventKind::Burnout { .. } => m.burnout_time_s = Some(m.burnout_time_s.unwrap_or(0.0).max(s.t_s)),
            EventKind::GroundHit => {
                m.impact_time_s = Some(s.t_s);
                m.impact_speed_m_s = Some(s.velocity_of(&self.dry_cg).norm());
                m.landing_east_m = Some(s.r_cm.x());
                m.landing_north_m = Some(s.r_cm.y());
                m.landing_lat_lon_deg = Some(s.lat_lon_deg);
                m.impact_vertical_speed_m_s = Some(-s.h_cm_rate_m_s);
                if let Some((k, _)) = self.last_open {
                    m.descent_rate_m_s[k] = Some(-s.h_cm_rate_m_s);
                }
            }
            EventKind::ParachuteOpen { index } => {
                // The stage under the canopy that opened before ends now; two opening at one
                // instant leave the earlier one no stage of its own.
                if let Some((k, t_open)) = self.last_open {
                    if t_open < s.t_s {
                        m.descent_rate_m_s[k] = Some(-s.h_cm_rate_m_s);
                    }
                }
                if index < m.descent_rate_m_s.len() {
                    self.last_open = Some((index, s.t_s));
                }
            }
            _ => {}
        }
        self.inner.event(e)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A cubic Hermite interpolant reproduces any cubic, so on a quadratic speed its peak is
    /// the quadratic's: v = 10 − (t − 0.3)² on [0, 1], to rounding.
    #[test]
    fn analytic_hermite_peak_of_a_quadratic() {
        let v = |t: f64| 10.0 - (t - 0.3) * (t - 0.3);
        let r = |t: f64| -2.0 * (t - 0.3);
        let p = hermite_peak(0.0, v(0.0), r(0.0), 1.0, v(1.0), r(1.0));
        assert!((p - 10.0).abs() < 1e-14, "{p}");
    }
}
