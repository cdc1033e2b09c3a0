//! The flight's loop: stop times, phases, event functions and their location, parachutes and
//! the termination rules, driving the integrator step by step (spec: Phases, Events and
//! termination).

use core::cell::Cell;

use crate::frames::{Body, Launch, Mat3, Vec3};
use crate::ode::{self, System};
use crate::recorder::{Event, EventKind, Phase, Recorder, Sample, Termination};

use super::eom::{angle_of_attack, attitude_matrix, nozzle_gyration, Chutes, Ctx, Cursors};
use super::{Outcome, SimError, Simulation, State, Trigger, EVENT_TOL_S, N};

/// Per-parachute progress.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum ChuteState {
    Armed,
    Triggered { open_at_s: f64 },
    Open,
}

/// A point (t, y) and the centre of mass's height and rate there; empty while `t` is NaN (no
/// time equals it). The time is a cell of its own, so that a slot at another time is told
/// apart without reading its state.
pub(super) struct LightMemo {
    t: Cell<f64>,
    y: Cell<State>,
    v: Cell<(f64, f64)>,
}

impl LightMemo {
    fn empty() -> Self {
        Self { t: Cell::new(f64::NAN), y: Cell::new([0.0; N]), v: Cell::new((0.0, 0.0)) }
    }
}

/// One event function's kind, for the search in a step.
#[derive(Clone, Debug, PartialEq)]
pub(super) enum Probe {
    Liftoff,
    RailExit,
    Stall,
    Apogee,
    Ground,
    ChuteHeight(usize),
    ChuteConditions(usize),
    User(usize),
}

impl Probe {
    /// Whether the probe is a function of the centre of mass's height and its rate alone.
    pub(super) fn is_light(&self) -> bool {
        matches!(self, Probe::Apogee | Probe::Ground | Probe::ChuteHeight(_) | Probe::ChuteConditions(_))
    }
}

pub(super) struct Runner<'a> {
    pub(super) ctx: Ctx<'a>,
    pub(super) stops: Vec<f64>,
    pub(super) chutes: Vec<ChuteState>,
    pub(super) apogee_done: bool,
    pub(super) lifted_off: bool,
    pub(super) next_row_s: f64,
    pub(super) steps: u64,
    /// The buffer of `probes_into`.
    pub(super) probe_buf: Vec<Probe>,
    /// The last two (t, y) whose centre-of-mass height and rate the event probes asked for,
    /// and which of the two was asked last: a step's probes ask at its start and its end, and
    /// its end is the next step's start.
    pub(super) light_memo: [LightMemo; 2],
    pub(super) light_recent: Cell<usize>,
    /// The derivative evaluations the flight makes outside the integrators: the pad's liftoff
    /// margins, the derivative at each interval's start (f0, the right-hand limit after a stop
    /// or an event), and the samples its events, its step ends and its user event functions
    /// evaluate afresh. Rows are not counted: their number is the caller's choice.
    pub(super) evaluations: Cell<u64>,
}

impl<'a> Runner<'a> {
    pub(super) fn new(sim: &'a Simulation) -> Self {
        let mut stops: Vec<f64> = Vec::new();
        for mm in &sim.vehicle.motors {
            for &k in mm.motor.curve.knots_s() {
                stops.push(mm.ignition_s + k);
            }
            // A tabulated propellant's rows are kinks of its mass properties.
            for &k in mm.motor.propellant_knots_s() {
                stops.push(mm.ignition_s + k);
            }
            stops.push(mm.ignition_s);
            stops.push(mm.burnout_s());
        }
        // The ticks where an air brake's level changes.
        for b in &sim.air_brakes {
            stops.extend(b.change_times_s());
        }
        for p in &sim.parachutes {
            if let Trigger::Time(t) = p.trigger {
                stops.push(t + p.lag_s);
            }
        }
        stops.push(sim.settings.time_cap_s);
        stops.retain(|t| *t > 0.0 && *t <= sim.settings.time_cap_s);
        stops.sort_by(|a, b| a.partial_cmp(b).unwrap());
        stops.dedup();
        let n = sim.vehicle.motors.len();
        let ctx = Ctx {
            sim,
            phase: Phase::Pad,
            interval: (0.0, 0.0),
            burning: vec![false; n],
            any_burning: false,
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
            cursors: Cursors::new(n),
        };
        Self {
            ctx,
            stops,
            chutes: vec![ChuteState::Armed; sim.parachutes.len()],
            apogee_done: false,
            lifted_off: false,
            next_row_s: 0.0,
            steps: 0,
            probe_buf: Vec::new(),
            light_memo: [LightMemo::empty(), LightMemo::empty()],
            light_recent: Cell::new(0),
            evaluations: Cell::new(0),
        }
    }

    /// The interval [ta, tb] of stop times around t (t in [ta, tb)), and the next stop.
    pub(super) fn set_interval(&mut self, t: f64) {
        let i = self.stops.partition_point(|&s| s <= t);
        let ta = if i == 0 { 0.0 } else { self.stops[i - 1] };
        let mut tb = self.stops.get(i).copied().unwrap_or(self.ctx.sim.settings.time_cap_s);
        for c in &self.chutes {
            if let ChuteState::Triggered { open_at_s } = c {
                if *open_at_s > t && *open_at_s < tb {
                    tb = *open_at_s;
                }
            }
        }
        let ta = ta.min(t);
        self.ctx.interval = (ta, tb);
        let veh = &self.ctx.sim.vehicle;
        for (k, mm) in veh.motors.iter().enumerate() {
            self.ctx.burning[k] = mm.ignition_s <= ta && tb <= mm.burnout_s();
        }
        self.ctx.any_burning = self.ctx.burning.iter().any(|b| *b);
        for (l, b) in self.ctx.brake_levels.iter_mut().zip(&self.ctx.sim.air_brakes) {
            *l = b.level_at(ta);
        }
        self.ctx.brakes_deployed = self.ctx.brake_levels.iter().any(|&l| l > 0.0);
        self.ctx.exit_area_m2 = veh
            .motors
            .iter()
            .zip(&self.ctx.burning)
            .filter(|(_, b)| **b)
            .map(|(mm, _)| core::f64::consts::PI * mm.motor.nozzle_exit_radius_m.powi(2))
            .sum();
        self.ctx.fixed_mass =
            if self.ctx.any_burning { None } else { Some(veh.mass_props_on(&self.ctx.dry, ta, &self.ctx.burning)) };
        self.ctx.fixed_ic_inv = self.ctx.fixed_mass.and_then(|p| (p.i_o - Mat3::steiner(p.m_kg, &p.r)).m.try_inverse());
        // The closed form is updated in place: what no interval changes is kept from the one
        // before, and the result is a fresh one's (`BurnInterval::update`).
        if self.ctx.any_burning {
            crate::burn::BurnInterval::update(&mut self.ctx.burn, veh, &self.ctx.dry, (ta, tb), &self.ctx.burning);
        } else {
            self.ctx.burn = None;
        }
        self.ctx.forget_last();
        self.ctx.descent_offset = None;
    }

    /// One more derivative evaluation outside the integrators (`evaluations`).
    #[inline]
    fn count_evaluation(&self) {
        self.evaluations.set(self.evaluations.get() + 1);
    }

    /// The sample at (t, y), with its latitude and longitude; an evaluation it makes is counted.
    pub(super) fn sample(&self, t: f64, y: &State) -> Result<Sample, SimError> {
        self.sample_counted(t, y, true)
    }

    /// The sample of a row at (t, y): `sample`, its evaluation not counted.
    fn row_sample(&self, t: f64, y: &State) -> Result<Sample, SimError> {
        self.sample_counted(t, y, false)
    }

    fn sample_counted(&self, t: f64, y: &State, counted: bool) -> Result<Sample, SimError> {
        let mut s = self.bare_sample_counted(t, y, counted)?;
        let g = self.ctx.sim.env.earth.geodetic(&s.r_cm);
        s.lat_lon_deg = (g.lat_rad.to_degrees(), g.lon_rad.to_degrees());
        Ok(s)
    }

    /// The sample at (t, y) without latitude and longitude (NaN), reusing the last derivative's
    /// when it was taken at the same point; an evaluation it makes is counted.
    pub(super) fn bare_sample(&self, t: f64, y: &State) -> Result<Sample, SimError> {
        self.bare_sample_counted(t, y, true)
    }

    fn bare_sample_counted(&self, t: f64, y: &State, counted: bool) -> Result<Sample, SimError> {
        let mut s = match self.ctx.cached(t, y) {
            Some(s) => *s,
            None => {
                if counted {
                    self.count_evaluation();
                }
                self.ctx.eval(t, y)?.s
            }
        };
        s.alpha_rad = angle_of_attack(&s);
        Ok(s)
    }

    /// The sample at a step's end (t, y), as `bare_sample` gives it, left in the derivative's
    /// cache and lent from there (a step's end is nearly always the integrator's last stage).
    pub(super) fn step_sample(&mut self, t: f64, y: &State) -> Result<&Sample, SimError> {
        if self.ctx.cached(t, y).is_none() {
            let mut dy = [0.0; N];
            self.count_evaluation();
            self.ctx.deriv_at_end(t, y, &mut dy)?;
        }
        let last = self.ctx.last.as_mut().expect("the derivative at (t, y) is cached");
        last.s.alpha_rad = angle_of_attack(&last.s);
        Ok(&last.s)
    }

    pub(super) fn emit(&mut self, rec: &mut dyn Recorder, kind: EventKind, t: f64, y: &State) -> Result<(), SimError> {
        let sample = self.sample(t, y)?;
        // Parachutes that wait on this event start their delay now.
        let chutes = &self.ctx.sim.parachutes;
        for (i, c) in chutes.iter().enumerate() {
            if let Trigger::AfterEvent { event, delay_s } = &c.trigger {
                if event == kind.name() && self.chutes[i] == ChuteState::Armed {
                    self.chutes[i] = ChuteState::Triggered { open_at_s: t + delay_s + c.lag_s };
                }
            }
        }
        rec.event(&Event { kind, sample }).map_err(|stop| SimError::Recorder { t_s: t, stop })
    }

    /// The pad's force margin at (t, y) (`Ctx::pad_margin`), counted as a derivative evaluation.
    pub(super) fn pad_margin(&self, t: f64, y: &State) -> Result<f64, SimError> {
        self.count_evaluation();
        self.ctx.pad_margin(t, y)
    }

    /// Value of an event function at (t, y).
    pub(super) fn probe(&self, p: &Probe, t: f64, y: &State) -> Result<f64, SimError> {
        let sim = self.ctx.sim;
        Ok(match p {
            Probe::Liftoff => self.pad_margin(t, y)?,
            Probe::RailExit => {
                let r_o = Vec3::<Launch>::new(y[0], y[1], y[2]);
                (r_o - self.ctx.r_o0).dot(&self.ctx.axis) - sim.rail_exit_travel_m()
            }
            // Speed along the rail, falling through zero: negated so every probe fires rising.
            Probe::Stall => -Vec3::<Launch>::new(y[3], y[4], y[5]).dot(&self.ctx.axis),
            Probe::Apogee | Probe::Ground | Probe::ChuteHeight(_) | Probe::ChuteConditions(_) => {
                self.light_probe(p, self.light(t, y))
            }
            Probe::User(i) => {
                let s = self.bare_sample(t, y)?;
                (sim.user_events[*i].f)(&s)
            }
        })
    }

    /// The value of a probe that watches the centre of mass's height (`Probe::is_light`) from
    /// that height and its rate.
    pub(super) fn light_probe(&self, p: &Probe, (h, rate): (f64, f64)) -> f64 {
        let sim = self.ctx.sim;
        match p {
            Probe::Apogee => -rate,
            Probe::Ground => sim.env.earth.site().h_m - h,
            Probe::ChuteHeight(i) => {
                let Trigger::HeightOnDescent(above) = sim.parachutes[*i].trigger else { unreachable!() };
                sim.env.earth.site().h_m + above - h
            }
            // Every condition holds when the smallest of their margins is at or above zero.
            Probe::ChuteConditions(i) => {
                let Trigger::Conditions {
                    vertical_speed_below_m_s,
                    height_above_m,
                    pressure_above_pa,
                    pressure_below_pa,
                } = sim.parachutes[*i].trigger
                else {
                    unreachable!()
                };
                let speed = vertical_speed_below_m_s.map_or(f64::INFINITY, |v| v - rate);
                let height = height_above_m.map_or(f64::INFINITY, |above| h - (sim.env.earth.site().h_m + above));
                let mut margin = speed.min(height);
                if pressure_above_pa.is_some() || pressure_below_pa.is_some() {
                    // The air at the centre of mass's height above sea level; outside the
                    // atmosphere's range the derivative fails there too, and no condition holds.
                    let p = sim
                        .env
                        .atmosphere
                        .air(h - sim.env.earth.geoid_undulation_m())
                        .map_or(f64::NAN, |a| a.pressure_pa);
                    let above = pressure_above_pa.map_or(f64::INFINITY, |x| p - x);
                    let below = pressure_below_pa.map_or(f64::INFINITY, |x| x - p);
                    // NaN (no air) is below every margin: min would drop it.
                    margin = if p.is_nan() { f64::NAN } else { margin.min(above).min(below) };
                }
                margin
            }
            _ => unreachable!("not a height probe"),
        }
    }

    /// Height of the centre of mass and its rate, without the full derivative.
    pub(super) fn light(&self, t: f64, y: &State) -> (f64, f64) {
        for (i, slot) in self.light_memo.iter().enumerate() {
            if slot.t.get() == t && slot.y.get() == *y {
                self.light_recent.set(i);
                return slot.v.get();
            }
        }
        let v = match self.ctx.cached(t, y) {
            Some(s) => (s.h_cm_m, s.h_cm_rate_m_s),
            None => self.light_uncached(t, y),
        };
        // Into the slot asked for less recently.
        let i = 1 - self.light_recent.get();
        let slot = &self.light_memo[i];
        slot.t.set(t);
        slot.y.set(*y);
        slot.v.set(v);
        self.light_recent.set(i);
        v
    }

    pub(super) fn light_uncached(&self, t: f64, y: &State) -> (f64, f64) {
        let sim = self.ctx.sim;
        let r = match (&self.ctx.fixed_mass, &self.ctx.burn) {
            (Some(p), _) => p.r,
            (None, Some(b)) => b.mass_props(t).r,
            (None, None) => sim.vehicle.mass_props_on(&self.ctx.dry, t, &self.ctx.burning).r,
        };
        let w = if self.ctx.phase == Phase::Free { Vec3::<Body>::new(y[10], y[11], y[12]) } else { Vec3::zeros() };
        // The same arithmetic as the derivative's, so that both give the same bits.
        let rm = attitude_matrix(y);
        let p = Vec3::<Launch>::new(y[0], y[1], y[2]) + rm.apply(&r);
        let v_o = Vec3::<Launch>::new(y[3], y[4], y[5]);
        let v = if self.ctx.phase == Phase::Free { v_o + rm.apply(&w.cross(&r)) } else { v_o };
        let local = sim.env.earth.local(&p);
        (local.h_m, local.up.dot(&v))
    }

    /// Whether an event cuts the step: it changes the equations, or it triggers a parachute
    /// whose opening must become a stop time.
    pub(super) fn cuts(&self, p: &Probe) -> bool {
        let chutes = &self.ctx.sim.parachutes;
        match p {
            Probe::Liftoff
            | Probe::RailExit
            | Probe::Stall
            | Probe::Ground
            | Probe::ChuteHeight(_)
            | Probe::ChuteConditions(_) => true,
            Probe::Apogee => chutes.iter().any(|c| {
                c.trigger == Trigger::Apogee
                    || matches!(&c.trigger, Trigger::AfterEvent { event, .. } if event == "apogee")
            }),
            Probe::User(i) => {
                let name = &self.ctx.sim.user_events[*i].name;
                chutes.iter().any(|c| {
                    matches!(&c.trigger, Trigger::UserEvent(n) if n == name)
                        || matches!(&c.trigger, Trigger::AfterEvent { event, .. } if event == "user")
                })
            }
        }
    }

    /// The event functions watched in the current phase, into `v` (a buffer kept from step to
    /// step: allocating it every step cost 2% of a flight).
    pub(super) fn probes_into(&self, v: &mut Vec<Probe>) {
        let sim = self.ctx.sim;
        v.clear();
        match self.ctx.phase {
            Phase::Pad => v.push(Probe::Liftoff),
            Phase::Rail => {
                v.push(Probe::RailExit);
                v.push(Probe::Stall);
                for i in 0..sim.user_events.len() {
                    v.push(Probe::User(i));
                }
            }
            Phase::Free | Phase::Descent => {
                if !self.apogee_done {
                    v.push(Probe::Apogee);
                }
                v.push(Probe::Ground);
                for (i, p) in sim.parachutes.iter().enumerate() {
                    if matches!(p.trigger, Trigger::HeightOnDescent(_))
                        && self.chutes[i] == ChuteState::Armed
                        && self.apogee_done
                    {
                        v.push(Probe::ChuteHeight(i));
                    }
                    if matches!(p.trigger, Trigger::Conditions { .. }) && self.chutes[i] == ChuteState::Armed {
                        v.push(Probe::ChuteConditions(i));
                    }
                }
                for i in 0..sim.user_events.len() {
                    v.push(Probe::User(i));
                }
            }
        }
    }

    /// Opens every parachute due at or before `t` (time triggers reaching their time, triggered
    /// ones at the end of their lag, and those waiting on another's opening with no delay), and
    /// in free flight hands the flight to the point-mass descent. Returns whether any opened.
    pub(super) fn open_due(&mut self, rec: &mut dyn Recorder, t: f64, y: &mut State) -> Result<bool, SimError> {
        let sim = self.ctx.sim;
        let mut opened = false;
        loop {
            let mut more = false;
            for i in 0..sim.parachutes.len() {
                if let Trigger::Time(tt) = sim.parachutes[i].trigger {
                    if self.chutes[i] == ChuteState::Armed && tt + sim.parachutes[i].lag_s <= t {
                        self.chutes[i] = ChuteState::Triggered { open_at_s: t };
                    }
                }
                let ChuteState::Triggered { open_at_s } = self.chutes[i] else { continue };
                if open_at_s > t {
                    continue;
                }
                self.chutes[i] = ChuteState::Open;
                self.ctx.chutes.cd_s_m2 += sim.parachutes[i].cd_s_m2;
                self.ctx.chutes.added_air_m3 += sim.parachutes[i].added_air_m3;
                if self.ctx.phase == Phase::Free {
                    // The centre of mass carries on as a point mass; the body stops turning and
                    // moves rigidly with it. Done before the event, so that the opening's sample
                    // is of the open canopy.
                    let s = self.sample(t, y)?;
                    y[3] = s.v_cm.x();
                    y[4] = s.v_cm.y();
                    y[5] = s.v_cm.z();
                    y[10] = 0.0;
                    y[11] = 0.0;
                    y[12] = 0.0;
                    self.ctx.phase = Phase::Descent;
                }
                // The equations changed at (t, y): the derivative cached there (the step's
                // last stage, without this canopy) no longer holds. The opening's sample then
                // carries the canopy's drag: with an instant opening, the largest deceleration
                // of the descent, whatever the step.
                self.ctx.forget_last();
                self.emit(rec, EventKind::ParachuteOpen { index: i }, t, y)?;
                opened = true;
                more = true;
                for j in 0..sim.parachutes.len() {
                    if let Trigger::AfterParachute { index, delay_s } = sim.parachutes[j].trigger {
                        if index == i && self.chutes[j] == ChuteState::Armed {
                            self.chutes[j] = ChuteState::Triggered { open_at_s: t + delay_s + sim.parachutes[j].lag_s };
                            self.emit(rec, EventKind::ParachuteTrigger { index: j }, t, y)?;
                        }
                    }
                }
            }
            if !more {
                break;
            }
        }
        Ok(opened)
    }

    /// Sends the rows due at or before `limit` inside `step`.
    pub(super) fn rows_until(
        &mut self,
        rec: &mut dyn Recorder,
        step: &ode::Step<N>,
        limit: f64,
    ) -> Result<(), SimError> {
        if let Some(dt) = self.ctx.sim.settings.rows_every_s {
            while self.next_row_s <= limit {
                let yy = step.eval(self.next_row_s);
                let s = self.row_sample(self.next_row_s, &yy)?;
                rec.row(&s).map_err(|stop| SimError::Recorder { t_s: self.next_row_s, stop })?;
                self.next_row_s += dt;
            }
        }
        Ok(())
    }

    /// Triggers every armed condition trigger that holds at (t, y) in free flight or under a
    /// canopy, opens those due now and resets the interval; whether a canopy opened.
    pub(super) fn trigger_holding_conditions(
        &mut self,
        rec: &mut dyn Recorder,
        t: f64,
        y: &mut State,
    ) -> Result<bool, SimError> {
        let sim = self.ctx.sim;
        if !matches!(self.ctx.phase, Phase::Free | Phase::Descent) {
            return Ok(false);
        }
        let mut any = false;
        for i in 0..sim.parachutes.len() {
            if self.chutes[i] == ChuteState::Armed && matches!(sim.parachutes[i].trigger, Trigger::Conditions { .. }) {
                let p = Probe::ChuteConditions(i);
                if self.light_probe(&p, self.light(t, y)) >= 0.0 {
                    self.trigger(i, t, rec, y)?;
                    any = true;
                }
            }
        }
        if !any {
            return Ok(false);
        }
        let opened = self.open_due(rec, t, y)?;
        self.set_interval(t);
        Ok(opened)
    }

    pub(super) fn trigger(&mut self, i: usize, t: f64, rec: &mut dyn Recorder, y: &State) -> Result<(), SimError> {
        if self.chutes[i] != ChuteState::Armed {
            return Ok(());
        }
        let lag = self.ctx.sim.parachutes[i].lag_s;
        self.chutes[i] = ChuteState::Triggered { open_at_s: t + lag };
        self.emit(rec, EventKind::ParachuteTrigger { index: i }, t, y)
    }

    pub(super) fn run(mut self, rec: &mut dyn Recorder) -> Result<Outcome, SimError> {
        let sim = self.ctx.sim;
        let (mut t, mut y) = match &sim.free_start {
            Some(fs) => {
                let q = fs.attitude.wxyz();
                self.ctx.phase = Phase::Free;
                self.lifted_off = true;
                (
                    fs.t_s,
                    [
                        fs.r_o.x(),
                        fs.r_o.y(),
                        fs.r_o.z(),
                        fs.v_o.x(),
                        fs.v_o.y(),
                        fs.v_o.z(),
                        q[0],
                        q[1],
                        q[2],
                        q[3],
                        fs.omega.x(),
                        fs.omega.y(),
                        fs.omega.z(),
                    ],
                )
            }
            None => (0.0, sim.pad_state()),
        };
        self.ctx.r_o0 = Vec3::new(y[0], y[1], y[2]);
        let rows_every = sim.settings.rows_every_s;
        self.next_row_s = t;
        let mut stepper = super::descent::Integrators::new(&sim.settings);
        let last_burnout = sim.vehicle.last_burnout_s();
        self.set_interval(t);
        let mut f0 = [0.0; N];
        let mut fresh = true;
        let mut last_sample = self.sample(t, &y)?;
        // A free start's first state is part of its solution, and often its fastest (a stage
        // coasting up): the statistics over the step ends see it. From the pad it is at rest,
        // and flights from there report as before.
        if sim.free_start.is_some() {
            rec.step(&last_sample).map_err(|stop| SimError::Recorder { t_s: t, stop })?;
        }
        // The step the loop writes into, boxed so that the flight's frame stays small.
        let mut step = Box::new(ode::Step::<N>::empty());
        // The centre of mass's height and rate at the last step's end, when the next step starts
        // there untouched: no event was looked for in it (so no other point was asked about
        // since) and no stop time or cut came (so the state and the equations are the same).
        let mut light_at_end: Option<(f64, f64)> = None;

        let termination = 'flight: loop {
            if fresh {
                self.set_interval(t);
                // Liftoff is also checked at an interval's start, for a thrust that jumps at a
                // knot (spec: Liftoff and stall).
                if self.ctx.phase == Phase::Pad && t >= 0.0 && self.pad_margin(t, &y)? > 0.0 {
                    self.emit(rec, EventKind::Liftoff, t, &y)?;
                    self.ctx.phase = Phase::Rail;
                    self.lifted_off = true;
                    stepper.restart();
                }
                // A rail shorter than the distance from the last guide to the aft end guides
                // nothing: the rocket is free as soon as it moves.
                if self.ctx.phase == Phase::Rail && self.probe(&Probe::RailExit, t, &y)? >= 0.0 {
                    self.emit(rec, EventKind::RailExit, t, &y)?;
                    self.ctx.phase = if self.ctx.chutes.cd_s_m2 > 0.0 { Phase::Descent } else { Phase::Free };
                    stepper.restart();
                }
                if self.ctx.phase == Phase::Pad && t >= last_burnout {
                    break 'flight if self.lifted_off { Termination::StalledOnRail } else { Termination::NoLiftoff };
                }
                // A condition trigger that already holds when free flight begins fires there:
                // the event search only sees conditions that come to hold inside a step.
                if self.trigger_holding_conditions(rec, t, &mut y)? {
                    stepper.restart();
                }
                // Under a canopy the attitude is frozen and, with no motor burning, so is the
                // centre of mass in the body: its offset from the nose tip holds until the
                // next interval.
                self.ctx.descent_offset = match (self.ctx.phase, &self.ctx.fixed_mass) {
                    (Phase::Descent, Some(p)) => Some(attitude_matrix(&y).apply(&p.r)),
                    _ => None,
                };
                // The right-hand limit at the interval's start: set_interval forgot the cache.
                self.count_evaluation();
                self.ctx.deriv_at_end(t, &y, &mut f0)?;
                fresh = false;
            }
            // Rows due at or before t (the start, or after an event cut).
            if let Some(dt) = rows_every {
                while self.next_row_s <= t {
                    let s = self.row_sample(self.next_row_s.min(t), &y)?;
                    rec.row(&s).map_err(|stop| SimError::Recorder { t_s: t, stop })?;
                    self.next_row_s += dt;
                }
            }
            if self.steps >= sim.settings.max_steps {
                break 'flight Termination::StepLimit;
            }
            let tb = self.ctx.interval.1;
            if self.ctx.phase == Phase::Pad {
                // Nothing moves on the pad (spec: Pad): the interval needs no integration, only
                // the liftoff margin at its end and, where it turns positive, its root.
                *step = ode::Step::constant(t, tb, &y);
            } else {
                stepper.step_into(&mut self.ctx, t, &y, &f0, tb, &mut step)?;
            }
            let step = &*step;
            self.steps += 1;

            // Events inside the step: the earliest phase change cuts it; the others before it
            // are reported in time order.
            let mut probes = core::mem::take(&mut self.probe_buf);
            self.probes_into(&mut probes);
            let mut found: Vec<(f64, Probe)> = Vec::new();
            // The centre of mass's height and rate at both ends, once for all the probes that
            // watch them.
            let carried = light_at_end.take();
            let lit = if probes.iter().any(Probe::is_light) {
                let l0 = match carried {
                    Some(l) => l,
                    None => self.light(step.t0, &step.y0),
                };
                Some((l0, self.light(step.t1, &step.y1)))
            } else {
                None
            };
            for p in probes.drain(..) {
                let (g0, g1) = match lit {
                    Some((l0, l1)) if p.is_light() => (self.light_probe(&p, l0), self.light_probe(&p, l1)),
                    _ => (self.probe(&p, step.t0, &step.y0)?, self.probe(&p, step.t1, &step.y1)?),
                };
                // An event fires when its function rises through zero: from below zero to at or
                // above it.
                if g0 < 0.0 && g1 >= 0.0 {
                    let mut err = None;
                    let te = ode::find_root(
                        |tt| {
                            let yy = step.eval(tt);
                            match self.probe(&p, tt, &yy) {
                                Ok(v) => v,
                                Err(e) => {
                                    err.get_or_insert(e);
                                    0.0
                                }
                            }
                        },
                        step.t0,
                        step.t1,
                        g0,
                        g1,
                        EVENT_TOL_S,
                    );
                    if let Some(e) = err {
                        return Err(e);
                    }
                    found.push((te, p));
                }
            }
            self.probe_buf = probes;
            found.sort_by(|a, b| a.0.partial_cmp(&b.0).unwrap());
            let cut = found.iter().find(|(_, p)| self.cuts(p)).map(|c| c.0);
            let t_end = cut.unwrap_or(step.t1);
            if found.is_empty() && t_end < tb {
                light_at_end = lit.map(|(_, l1)| l1);
            }
            let y_end = if cut.is_some() { step.eval(t_end) } else { step.y1 };

            t = t_end;
            y = y_end;
            f0 = step.f1;

            // The events up to the cut, in time order, each after the rows due before it; the
            // rows come from the dense output.
            let mut phase_changed = false;
            for (te, p) in found.iter().filter(|(te, _)| *te <= t_end) {
                self.rows_until(rec, step, *te)?;
                let mut ye = if *te == t_end { y } else { step.eval(*te) };
                match p {
                    Probe::Apogee => {
                        self.apogee_done = true;
                        self.emit(rec, EventKind::Apogee, *te, &ye)?;
                        if sim.settings.stop_at == super::StopAt::Apogee {
                            last_sample = self.sample(*te, &ye)?;
                            break 'flight Termination::Apogee;
                        }
                        for i in 0..sim.parachutes.len() {
                            if sim.parachutes[i].trigger == Trigger::Apogee {
                                self.trigger(i, *te, rec, &ye)?;
                            }
                        }
                    }
                    Probe::ChuteHeight(i) | Probe::ChuteConditions(i) => self.trigger(*i, *te, rec, &ye)?,
                    Probe::User(i) => {
                        let name = &sim.user_events[*i].name;
                        self.emit(rec, EventKind::User { name: name.clone() }, *te, &ye)?;
                        for j in 0..sim.parachutes.len() {
                            if matches!(&sim.parachutes[j].trigger, Trigger::UserEvent(n) if n == name) {
                                self.trigger(j, *te, rec, &ye)?;
                            }
                        }
                    }
                    Probe::Liftoff => {
                        self.emit(rec, EventKind::Liftoff, *te, &ye)?;
                        self.ctx.phase = Phase::Rail;
                        self.lifted_off = true;
                        phase_changed = true;
                    }
                    Probe::RailExit => {
                        self.emit(rec, EventKind::RailExit, *te, &ye)?;
                        y[10] = 0.0;
                        y[11] = 0.0;
                        y[12] = 0.0;
                        // A canopy already open on the rail takes over at once.
                        self.ctx.phase = if self.ctx.chutes.cd_s_m2 > 0.0 { Phase::Descent } else { Phase::Free };
                        phase_changed = true;
                    }
                    Probe::Stall => {
                        // Back to the pad, at rest where it stopped (spec: Rail).
                        y[3] = 0.0;
                        y[4] = 0.0;
                        y[5] = 0.0;
                        if *te >= last_burnout {
                            break 'flight Termination::StalledOnRail;
                        }
                        ye = y;
                        self.emit(rec, EventKind::Stall, *te, &ye)?;
                        self.ctx.phase = Phase::Pad;
                        phase_changed = true;
                    }
                    Probe::Ground => {
                        self.emit(rec, EventKind::GroundHit, *te, &ye)?;
                        last_sample = self.sample(*te, &ye)?;
                        break 'flight Termination::GroundHit;
                    }
                }
            }
            self.rows_until(rec, step, t_end)?;
            let step_sample = self.step_sample(t_end, &y)?;
            rec.step(step_sample).map_err(|stop| SimError::Recorder { t_s: t_end, stop })?;
            last_sample = *step_sample;
            if cut.is_some() {
                // A canopy triggered here with no lag opens now.
                if self.open_due(rec, t, &mut y)? {
                    phase_changed = true;
                }
                if phase_changed {
                    stepper.restart();
                }
                fresh = true;
            }

            // At a stop time: burnouts, parachute openings, the cap, and the pad's end.
            if t >= tb {
                for (k, mm) in sim.vehicle.motors.iter().enumerate() {
                    if mm.burnout_s() == t {
                        self.emit(rec, EventKind::Burnout { motor: k }, t, &y)?;
                    }
                }
                if self.open_due(rec, t, &mut y)? {
                    stepper.restart();
                }
                if t >= sim.settings.time_cap_s {
                    break 'flight Termination::TimeCap;
                }
                if self.ctx.phase == Phase::Pad && t >= last_burnout {
                    break 'flight if self.lifted_off { Termination::StalledOnRail } else { Termination::NoLiftoff };
                }
                fresh = true;
            }
        };
        let evaluations = stepper.evaluations() + self.evaluations.get();
        Ok(Outcome { termination, last: last_sample, steps: self.steps, evaluations })
    }
}

#[cfg(test)]
mod tests {
    use super::super::{Simulation, UserEvent, DERIVATIVE_CALLS};
    use crate::atmosphere::Wind;
    use crate::fixtures;
    use crate::ode::Method;
    use crate::recorder::{EventKind, Memory};

    /// Flies `sim` and returns its outcome's evaluations, the derivative calls counted where the
    /// equations are evaluated (`Ctx::eval_into`), and the recorder.
    fn fly_counting(sim: &Simulation) -> (u64, u64, Memory) {
        let mut rec = Memory::default();
        DERIVATIVE_CALLS.with(|c| c.set(0));
        let out = sim.run(&mut rec).expect("the test flight flies");
        (out.evaluations, DERIVATIVE_CALLS.with(|c| c.get()), rec)
    }

    /// `Outcome::evaluations` is every evaluation of the equations of motion the flight made but
    /// its rows': counted at the derivative itself, the numbers are equal, exactly, on a flight
    /// with a burn of stop times, liftoff, rail exit, a user event, apogee, a drogue and the
    /// ground, under both methods; with rows every 0.25 s the calls exceed the count by at most
    /// one a row (a row on a cached point costs nothing). The descent is explicit here, because
    /// RODASP counts its Jacobian as two evaluations of the derivative without calling it.
    #[test]
    fn analytic_evaluations_count_every_derivative_call() {
        for method in [Method::DormandPrince54 { rtol: 1e-8, atol: 1e-8 }, Method::Rk4 { step_s: 0.02 }] {
            let mut sim = fixtures::valetudo_class_flight(Wind::CALM);
            sim.settings.method = method;
            sim.settings.stiff_descent = false;
            // Fires when the sample's vertical speed falls through 20 m/s, located on the dense
            // output by evaluations of the derivative.
            sim.user_events.push(UserEvent {
                name: "slow".into(),
                f: std::sync::Arc::new(|s: &crate::recorder::Sample| 20.0 - s.h_cm_rate_m_s),
            });
            let (counted, calls, rec) = fly_counting(&sim);
            let kinds: Vec<_> = rec.events.iter().map(|e| e.kind.name()).collect();
            assert!(rec.events.iter().any(|e| matches!(e.kind, EventKind::User { .. })), "{kinds:?}");
            assert!(rec.events.iter().any(|e| matches!(e.kind, EventKind::ParachuteOpen { .. })), "{kinds:?}");
            assert_eq!(counted, calls, "{method:?}: counted {counted}, derivative called {calls} times");

            sim.settings.rows_every_s = Some(0.25);
            let (with_rows, calls, rec) = fly_counting(&sim);
            assert_eq!(with_rows, counted, "{method:?}: rows do not change the count");
            let rows = rec.rows.len() as u64;
            assert!(calls >= counted && calls <= counted + rows, "{method:?}: {calls} calls, {counted} + {rows} rows");
        }
    }
}
