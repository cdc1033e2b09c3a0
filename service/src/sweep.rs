//! Monte Carlo sweeps: one flight flown `runs` times with some of its numbers perturbed, and
//! the statistics of the apogees and landing points.
//!
//! The one invariant: the bytes of a sweep's output depend only on the request. Run `i` draws
//! its perturbations from its own generator, ChaCha8 keyed by the seed with `i` as the stream
//! number (Bernstein 2008, "ChaCha, a variant of Salsa20": 2^64 streams of 2^64 blocks a key),
//! so a run's inputs do not depend on which thread flies it, in what order, or in which batch.
//! Runs are flown in index-ordered batches and their lines written in index order; the
//! aggregate is summed sequentially in index order, so its floating-point sums are the same
//! for any number of threads. Progress lines come every `progress_every` runs, counted, not
//! timed (a timed line would move with the machine's speed). See
//! docs/decisions/0013-sweep-determinism.md.

use std::collections::BTreeMap;
use std::sync::Arc;
use std::time::{Duration, Instant};

use hpr_engine::earth::Earth;
use hpr_engine::frames::{Launch, Vec3};
use hpr_engine::recorder::{Recorder, RecorderStop, Sample};
use hpr_engine::sim::{SimError, Simulation};
use hpr_engine::summary::SummaryRecorder;
use rand_chacha::ChaCha8Rng;
use rand_core::{Rng, SeedableRng};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use serde_json::Value;

use crate::limits::{pad_circle_m, LimitsSpec, Tally, Zones};
pub use crate::output::{AggregateLine, Ellipse, Failed, Landing, ProgressLine, RunFailure, RunOutcome, Stats};
use crate::output::{Format, Landings, Outlines, Site, Summary, SweepContext, SweepWriter, Units};
use crate::request::{build_flight_with_tolerance, flight_from_value, resolve_flight, FlightLimits};
use crate::wire::{FieldError, Flight, SWEEP_TOLERANCE};

fn err(path: impl Into<String>, reason: impl Into<String>) -> FieldError {
    FieldError { path: path.into(), reason: reason.into() }
}

fn default_progress_every() -> u64 {
    100
}

/// What a sweep's stream carries.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct SweepOutput {
    /// A progress line after every this many runs (and after the last). Default 100.
    #[serde(default = "default_progress_every")]
    pub progress_every: u64,
    /// How the sweep is written (default `ndjson`).
    #[serde(default)]
    pub format: Format,
    /// Units of the `svg` picture (`si` or `imperial`); numbers on the wire stay SI.
    #[serde(default)]
    pub units: Units,
}

impl Default for SweepOutput {
    fn default() -> Self {
        Self { progress_every: default_progress_every(), format: Format::default(), units: Units::default() }
    }
}

/// A normal distribution, truncated to [min, max] when either is given (drawn by inverting
/// the truncated CDF, so that no impossible value is ever drawn and no draw is thrown away).
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct NormalSpec {
    /// Mean (default 0).
    #[serde(default)]
    pub mean: f64,
    /// Standard deviation, >= 0.
    pub std: f64,
    /// The smallest draw (default none).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub min: Option<f64>,
    /// The largest draw (default none).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max: Option<f64>,
}

/// A uniform distribution on [low, high].
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct UniformSpec {
    /// Lower bound.
    pub low: f64,
    /// Upper bound, >= low.
    pub high: f64,
}

/// A triangular distribution.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct TriangularSpec {
    /// Lower bound.
    pub low: f64,
    /// Most likely value, within [low, high].
    pub mode: f64,
    /// Upper bound.
    pub high: f64,
}

/// How a draw `d` changes a field's value `x`.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq, Default, utoipa::ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum Scale {
    /// x + d.
    #[default]
    Absolute,
    /// x·(1 + d).
    Relative,
    /// d replaces x.
    Value,
}

/// One perturbation: exactly one of `normal`, `uniform`, `triangular`, `choices`, and a scale.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct Perturbation {
    /// Normal draws.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub normal: Option<NormalSpec>,
    /// Uniform draws.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub uniform: Option<UniformSpec>,
    /// Triangular draws.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub triangular: Option<TriangularSpec>,
    /// One of these values, each equally likely.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub choices: Option<Vec<f64>>,
    /// How the draw changes the value (default `absolute`; with `choices` use `value` to set
    /// the field to the chosen value).
    #[serde(default)]
    pub scale: Scale,
}

/// Body of `POST /sweeps` and the file `hpr sweep` reads.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct SweepRequest {
    /// The flight (give this or `example`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub flight: Option<Flight>,
    /// The name of an embedded example.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub example: Option<String>,
    /// Values to set in the flight before the sweep, by JSON Pointer.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty", deserialize_with = "crate::request::unique_keys")]
    #[schema(value_type = Object)]
    pub overrides: BTreeMap<String, Value>,
    /// How many runs.
    pub runs: u64,
    /// The seed: with the run index, it fixes each run's draws.
    pub seed: u64,
    /// What to perturb: a JSON Pointer into the flight (`/rocket/components/4/mass_kg`), or
    /// `launch.inclination_deg`, `launch.heading_deg`, `wind.east_m_s`, `wind.north_m_s` (the
    /// wind ones apply to the wind at every height, constant or table).
    #[serde(default, deserialize_with = "crate::request::unique_keys")]
    pub dispersion: BTreeMap<String, Perturbation>,
    /// What the stream carries.
    #[serde(default)]
    pub output: SweepOutput,
    /// The site's limits: a waiver, a ceiling, keep-out areas. The aggregate counts the runs
    /// outside, above or inside each.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub limits: Option<LimitsSpec>,
}

/// The service's limits on a sweep.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SweepLimits {
    /// Most runs in one sweep.
    pub max_runs: u64,
    /// Limits on each run's flight.
    pub flight: FlightLimits,
}

#[derive(Clone, Debug)]
enum Dist {
    Normal {
        mean: f64,
        std: f64,
    },
    /// A normal truncated to [lo, hi] (standardized: α, β), with Φ(α) and Φ(β) of its mirror
    /// image when `mirror` (both bounds above the mean: the lower tail keeps the precision).
    TruncNormal {
        mean: f64,
        std: f64,
        alpha: f64,
        beta: f64,
        p_alpha: f64,
        p_beta: f64,
        mirror: bool,
    },
    Uniform {
        low: f64,
        high: f64,
    },
    Triangular {
        low: f64,
        mode: f64,
        high: f64,
    },
    Choices(Vec<f64>),
}

#[derive(Clone, Debug)]
enum Target {
    Pointer(String),
    WindEast,
    WindNorth,
    /// One factor on the whole wind, constant or profile, its nominal value 1.
    WindFactor,
    /// One turn of the whole wind, degrees clockwise, its nominal value 0.
    WindTurn,
    /// The rail's tilt from vertical in the plane of its heading, degrees; through vertical it
    /// leans the other way.
    Tilt,
}

#[derive(Clone, Debug)]
struct Param {
    key: String,
    target: Target,
    dist: Dist,
    scale: Scale,
}

/// A checked sweep, ready to fly.
#[derive(Clone)]
pub struct SweepPlan {
    base_doc: Value,
    base: Simulation,
    params: Vec<Param>,
    /// Runs.
    pub runs: u64,
    seed: u64,
    progress_every: u64,
    format: Format,
    units: Units,
    limits: FlightLimits,
    zones: Option<Arc<Zones>>,
}

fn finite(path: &str, v: f64) -> Result<f64, FieldError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(err(path, "must be finite"))
    }
}

impl Perturbation {
    fn dist(&self, path: &str) -> Result<Dist, FieldError> {
        let given = [self.normal.is_some(), self.uniform.is_some(), self.triangular.is_some(), self.choices.is_some()];
        if given.iter().filter(|g| **g).count() != 1 {
            return Err(err(path, "give exactly one of normal, uniform, triangular, choices"));
        }
        if let Some(n) = &self.normal {
            let std = finite(&format!("{path}.normal.std"), n.std)?;
            if std < 0.0 {
                return Err(err(format!("{path}.normal.std"), "must be >= 0"));
            }
            let mean = finite(&format!("{path}.normal.mean"), n.mean)?;
            if n.min.is_none() && n.max.is_none() {
                return Ok(Dist::Normal { mean, std });
            }
            let lo = n.min.map(|v| finite(&format!("{path}.normal.min"), v)).transpose()?.unwrap_or(f64::NEG_INFINITY);
            let hi = n.max.map(|v| finite(&format!("{path}.normal.max"), v)).transpose()?.unwrap_or(f64::INFINITY);
            if !(lo < hi) {
                return Err(err(format!("{path}.normal.max"), "must be above min"));
            }
            if std == 0.0 {
                if !(lo..=hi).contains(&mean) {
                    return Err(err(format!("{path}.normal.mean"), "with std 0, must be within [min, max]"));
                }
                return Ok(Dist::Normal { mean, std });
            }
            let (alpha, beta) = ((lo - mean) / std, (hi - mean) / std);
            let mirror = alpha > 0.0;
            let (a, b) = if mirror { (-beta, -alpha) } else { (alpha, beta) };
            let (p_alpha, p_beta) = (phi(a), phi(b));
            // Below this the interval is in so far a tail that its draws would be rounding.
            if !(p_beta - p_alpha > 1e-12 * p_beta) || p_beta == 0.0 {
                return Err(err(format!("{path}.normal"), "[min, max] holds almost none of this normal's probability"));
            }
            return Ok(Dist::TruncNormal { mean, std, alpha: a, beta: b, p_alpha, p_beta, mirror });
        }
        if let Some(u) = &self.uniform {
            let (low, high) =
                (finite(&format!("{path}.uniform.low"), u.low)?, finite(&format!("{path}.uniform.high"), u.high)?);
            if high < low {
                return Err(err(format!("{path}.uniform.high"), "must be >= low"));
            }
            return Ok(Dist::Uniform { low, high });
        }
        if let Some(t) = &self.triangular {
            let p = format!("{path}.triangular");
            let (low, mode, high) = (
                finite(&format!("{p}.low"), t.low)?,
                finite(&format!("{p}.mode"), t.mode)?,
                finite(&format!("{p}.high"), t.high)?,
            );
            if !(low <= mode && mode <= high) {
                return Err(err(format!("{p}.mode"), "must be within [low, high]"));
            }
            return Ok(Dist::Triangular { low, mode, high });
        }
        let c = self.choices.as_ref().expect("one is given");
        if c.is_empty() {
            return Err(err(format!("{path}.choices"), "must not be empty"));
        }
        for (i, v) in c.iter().enumerate() {
            finite(&format!("{path}.choices[{i}]"), *v)?;
        }
        Ok(Dist::Choices(c.clone()))
    }
}

impl SweepRequest {
    /// Checks the request: the limits, the flight (it must build unperturbed), and that every
    /// dispersion key names a number of the flight.
    pub fn check(&self, limits: &SweepLimits) -> Result<SweepPlan, FieldError> {
        if self.runs == 0 || self.runs > limits.max_runs {
            return Err(err("runs", format!("must be between 1 and {} (the server's limit)", limits.max_runs)));
        }
        if self.output.progress_every == 0 {
            return Err(err("output.progress_every", "must be at least 1"));
        }
        if self.output.units != Units::Si && self.output.format != Format::Svg {
            return Err(err("output.units", "imperial units are for the svg picture; numbers on the wire stay SI"));
        }
        let flight = resolve_flight(self.flight.as_ref(), self.example.as_deref(), &self.overrides)?;
        let base = build_flight_with_tolerance(&flight, &limits.flight, SWEEP_TOLERANCE)?;
        let mut base_doc = serde_json::to_value(&flight).expect("a flight serializes");
        let mut params = Vec::new();
        for (key, p) in &self.dispersion {
            let path = format!("dispersion.{key}");
            let target = match key.as_str() {
                "launch.inclination_deg" => Target::Pointer("/launch/inclination_deg".into()),
                "launch.heading_deg" => Target::Pointer("/launch/heading_deg".into()),
                "wind.east_m_s" => Target::WindEast,
                "wind.north_m_s" => Target::WindNorth,
                "wind.factor" => Target::WindFactor,
                "wind.turn_deg" => Target::WindTurn,
                "launch.tilt_deg" => Target::Tilt,
                "wind.speed_m_s" | "wind.from_deg" => {
                    if base_doc.pointer("/environment/wind/from").is_none() {
                        return Err(err(path, "needs the flight's wind given as `from` (a speed and a direction)"));
                    }
                    Target::Pointer(format!("/environment/wind/from/{}", &key["wind.".len()..]))
                }
                k if k.starts_with('/') => Target::Pointer(k.to_string()),
                _ => {
                    return Err(err(
                        path,
                        "must be a JSON Pointer into the flight (/...) or one of launch.inclination_deg, launch.heading_deg, launch.tilt_deg, wind.east_m_s, wind.north_m_s, wind.speed_m_s, wind.from_deg, wind.factor, wind.turn_deg",
                    ))
                }
            };
            // A flight that starts free does not fly its rail: dispersing the rail would change
            // nothing, so it is refused rather than reported as a spread of zero.
            let on_rail = match &target {
                Target::Tilt => true,
                Target::Pointer(ptr) => ptr.starts_with("/launch/") && !ptr.starts_with("/launch/free_start"),
                _ => false,
            };
            if on_rail && flight.launch.free_start.is_some() {
                return Err(err(path, "the flight starts free (launch.free_start): its rail is not flown"));
            }
            if let Target::Pointer(ptr) = &target {
                if base_doc.pointer(ptr).is_none() {
                    with_default_factor(&mut base_doc, &flight, ptr).map_err(|reason| err(&path, reason))?;
                }
                if !base_doc.pointer(ptr).is_some_and(Value::is_number) {
                    return Err(err(path, "there is no number at this path in the flight"));
                }
            }
            params.push(Param { key: key.clone(), target, dist: p.dist(&path)?, scale: p.scale });
        }
        Ok(SweepPlan {
            base_doc,
            params,
            runs: self.runs,
            seed: self.seed,
            progress_every: self.output.progress_every,
            format: self.output.format,
            units: self.output.units,
            limits: limits.flight,
            zones: self.limits.as_ref().map(|l| l.check("limits", &base.env.earth)).transpose()?,
            base,
        })
    }
}

/// A factor the flight leaves at its default (`drag_factor`, `thrust_factor`, ... are not
/// serialized at 1) is written into the document as 1, so that a dispersion can scale it; the
/// document must still read back as the same flight, which proves the default and the name.
fn with_default_factor(doc: &mut Value, flight: &Flight, ptr: &str) -> Result<(), String> {
    let (parent, key) = ptr.rsplit_once('/').expect("a pointer starts with /");
    if !key.ends_with("factor") || !doc.pointer(parent).is_some_and(Value::is_object) {
        return Err("there is no number at this path in the flight".into());
    }
    let mut probe = doc.clone();
    probe.pointer_mut(parent).and_then(Value::as_object_mut).expect("an object").insert(key.into(), Value::from(1.0));
    match flight_from_value(probe.clone()) {
        Ok(f) if f == *flight => {
            *doc = probe;
            Ok(())
        }
        _ => Err("there is no factor of that name here (or its default is not 1)".into()),
    }
}

/// The generator of run `index`: ChaCha8 with the seed's little-endian bytes as the first 8
/// bytes of the key (the rest zero) and the run index as the stream number.
pub fn run_rng(seed: u64, index: u64) -> ChaCha8Rng {
    let mut key = [0u8; 32];
    key[..8].copy_from_slice(&seed.to_le_bytes());
    let mut rng = ChaCha8Rng::from_seed(key);
    rng.set_stream(index);
    rng
}

/// A uniform draw on [0, 1) from the top 53 bits of a 64-bit word (every double of the form
/// k·2^-53, Vigna's recommendation on prng.di.unimi.it, "Generating uniform doubles").
fn unit(rng: &mut ChaCha8Rng) -> f64 {
    (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

impl Dist {
    fn draw(&self, rng: &mut ChaCha8Rng) -> f64 {
        match self {
            Dist::Normal { mean, std } => {
                // Box and Muller (1958), "A note on the generation of random normal deviates",
                // Ann. Math. Statist. 29(2): z = sqrt(-2 ln u1) cos(2π u2), u1 in (0, 1].
                let u1 = 1.0 - unit(rng);
                let u2 = unit(rng);
                mean + std * (-2.0 * u1.ln()).sqrt() * (2.0 * core::f64::consts::PI * u2).cos()
            }
            Dist::TruncNormal { mean, std, alpha, beta, p_alpha, p_beta, mirror } => {
                // The inverse of the truncated CDF, (Φ(x) − Φ(α)) / (Φ(β) − Φ(α)) = u, by
                // bisection on Φ (monotone, so it cannot fail): one word a draw, as the other
                // distributions, and exact to the last bits of x (Johnson, Kotz and Balakrishnan
                // 1994, "Continuous Univariate Distributions" vol. 1, §10.1, for the truncated
                // normal; the mirror keeps both bounds in the lower tail, where Φ is accurate).
                let u = unit(rng);
                let target = p_alpha + u * (p_beta - p_alpha);
                let (mut lo, mut hi) = (alpha.max(-40.0), beta.min(40.0));
                for _ in 0..200 {
                    let mid = 0.5 * (lo + hi);
                    if mid <= lo || mid >= hi {
                        break;
                    }
                    if phi(mid) < target {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                let z = 0.5 * (lo + hi);
                mean + std * if *mirror { -z } else { z }
            }
            Dist::Uniform { low, high } => low + (high - low) * unit(rng),
            Dist::Triangular { low, mode, high } => {
                // Inverse of the triangular CDF (Kotz and van Dorp 2004, "Beyond Beta", eq. 1.4).
                let u = unit(rng);
                let w = high - low;
                if w == 0.0 {
                    return *low;
                }
                let f = (mode - low) / w;
                if u < f {
                    low + (u * w * (mode - low)).sqrt()
                } else {
                    high - ((1.0 - u) * w * (high - mode)).sqrt()
                }
            }
            Dist::Choices(c) => {
                // Lemire (2019), "Fast random integer generation in an interval", ACM TOMACS
                // 29(1): the high word of a 64×64-bit product maps a word onto [0, n).
                let k = ((rng.next_u64() as u128 * c.len() as u128) >> 64) as usize;
                c[k]
            }
        }
    }
}

/// The standard normal CDF, Φ(x) = erfc(−x/√2)/2 (Abramowitz and Stegun 1964, 26.2.29), with
/// musl's erfc (libm), accurate in both tails.
fn phi(x: f64) -> f64 {
    0.5 * libm::erfc(-x * core::f64::consts::FRAC_1_SQRT_2)
}

fn scaled(x: f64, d: f64, scale: Scale) -> f64 {
    match scale {
        Scale::Absolute => x + d,
        Scale::Relative => x * (1.0 + d),
        Scale::Value => d,
    }
}

/// Stops a flight at its next step once `cancel` says so.
struct Watch<'a> {
    cancel: &'a (dyn Fn() -> bool + Sync),
}

impl Recorder for Watch<'_> {
    fn step(&mut self, _s: &Sample) -> Result<(), RecorderStop> {
        if (self.cancel)() {
            Err(RecorderStop { reason: "the sweep was stopped".into() })
        } else {
            Ok(())
        }
    }
}

fn cause_of(e: &SimError) -> &'static str {
    match e {
        SimError::Input { .. } => "invalid_input",
        SimError::Vehicle(_) => "vehicle",
        SimError::Aero { .. } => "aero_out_of_range",
        SimError::Atmosphere { .. } => "atmosphere_out_of_range",
        SimError::NonFinite { .. } => "non_finite",
        SimError::StepTooSmall { .. } => "step_too_small",
        SimError::Recorder { .. } => "stopped",
        _ => "simulation",
    }
}

fn set_wind(doc: &mut Value, east: bool, d: f64, scale: Scale) {
    let key = if east { "east_m_s" } else { "north_m_s" };
    let Some(wind) = doc.pointer_mut("/environment/wind") else { return };
    let leaf = match wind {
        Value::Object(m) => m.values_mut().next(),
        _ => None,
    };
    match leaf.and_then(|w| w.get_mut(key)) {
        Some(Value::Array(xs)) => {
            for x in xs {
                if let Some(v) = x.as_f64() {
                    *x = Value::from(scaled(v, d, scale));
                }
            }
        }
        Some(x) => {
            if let Some(v) = x.as_f64() {
                *x = Value::from(scaled(v, d, scale));
            }
        }
        None => {}
    }
}

/// Scales the whole wind by `factor` and turns it clockwise by `turn_deg`: a constant's and
/// every table row's (east, north), or a `from` wind's speed and bearing. A bearing β turned by
/// δ: (s sin β, s cos β) → (e cos δ + n sin δ, n cos δ − e sin δ).
fn transform_wind(doc: &mut Value, factor: f64, turn_deg: f64) {
    let Some(Value::Object(wind)) = doc.pointer_mut("/environment/wind") else { return };
    let Some((kind, body)) = wind.iter_mut().next() else { return };
    if kind == "from" {
        if let Some(v) = body.get_mut("speed_m_s") {
            *v = Value::from(v.as_f64().unwrap_or(0.0) * factor);
        }
        if let Some(v) = body.get_mut("from_deg") {
            *v = Value::from(v.as_f64().unwrap_or(0.0) + turn_deg);
        }
        return;
    }
    let (sd, cd) = turn_deg.to_radians().sin_cos();
    let turn = |e: f64, n: f64| (factor * (e * cd + n * sd), factor * (n * cd - e * sd));
    let as_list = |v: Option<&Value>| -> Vec<f64> {
        match v {
            Some(Value::Array(xs)) => xs.iter().map(|x| x.as_f64().unwrap_or(0.0)).collect(),
            Some(x) => vec![x.as_f64().unwrap_or(0.0)],
            None => Vec::new(),
        }
    };
    let (east, north) = (as_list(body.get("east_m_s")), as_list(body.get("north_m_s")));
    let turned: Vec<(f64, f64)> = east.iter().zip(&north).map(|(e, n)| turn(*e, *n)).collect();
    let scalar = !body.get("east_m_s").is_some_and(Value::is_array);
    let put = |xs: Vec<f64>| if scalar { Value::from(xs[0]) } else { Value::from(xs) };
    if !turned.is_empty() {
        body["east_m_s"] = put(turned.iter().map(|p| p.0).collect());
        body["north_m_s"] = put(turned.iter().map(|p| p.1).collect());
    }
}

/// Sets the rail's tilt from vertical, degrees, in the vertical plane of its heading: a
/// negative tilt leans it the other way (the heading turns by 180°), so a draw through
/// vertical is a rail leaning a little the other way, not an impossible inclination. A tilt of
/// 90° or more is a rail at or below the horizon, which the flight's own check refuses.
fn set_tilt(doc: &mut Value, tilt_deg: f64) {
    if let Some(v) = doc.pointer_mut("/launch/inclination_deg") {
        *v = Value::from(90.0 - tilt_deg.abs());
    }
    if tilt_deg < 0.0 {
        match doc.pointer_mut("/launch/heading_deg") {
            Some(h) => *h = Value::from((h.as_f64().unwrap_or(0.0) + 180.0).rem_euclid(360.0)),
            None => {
                if let Some(Value::Object(l)) = doc.pointer_mut("/launch") {
                    l.insert("heading_deg".into(), Value::from(180.0));
                }
            }
        }
    }
}

impl SweepPlan {
    /// The format the request asked for.
    pub fn format(&self) -> Format {
        self.format
    }

    /// The same plan written in another format and units (the CLI's `--format`, `--units`).
    pub fn with_format(mut self, format: Format, units: Units) -> Self {
        self.format = format;
        self.units = units;
        self
    }

    /// The writer of this sweep's format.
    pub fn writer(&self) -> Box<dyn SweepWriter> {
        self.format.sweep_writer(SweepContext {
            units: self.units,
            site: Site::of(&self.base.env.earth),
            keys: self.params.iter().map(|p| p.key.clone()).collect(),
            parachutes: self.base.parachutes.len(),
            zones: self.zones.as_ref().map(|z| (z.clone(), Outlines::of(z, &self.base.env.earth))),
            earth: Some(self.base.env.earth.clone()),
        })
    }

    /// The unperturbed simulation.
    pub fn base(&self) -> &Simulation {
        &self.base
    }

    /// Draws run `index`'s perturbations and flies it (summary only).
    pub fn run(&self, index: u64, cancel: &(dyn Fn() -> bool + Sync)) -> RunOutcome {
        let mut rng = run_rng(self.seed, index);
        let mut sampled = BTreeMap::new();
        if self.params.is_empty() {
            return self.outcome(index, sampled, self.fly(&self.base, cancel));
        }
        let mut doc = self.base_doc.clone();
        for p in &self.params {
            let d = p.dist.draw(&mut rng);
            match &p.target {
                Target::Pointer(ptr) => {
                    let slot = doc.pointer_mut(ptr).expect("checked to be a number");
                    let x = slot.as_f64().unwrap_or(0.0);
                    let mut v = scaled(x, d, p.scale);
                    // An integer field (a fin count) takes the nearest integer.
                    if slot.is_u64() || slot.is_i64() {
                        v = v.round();
                        *slot = if v >= 0.0 { Value::from(v as u64) } else { Value::from(v as i64) };
                    } else {
                        *slot = Value::from(v);
                    }
                    sampled.insert(p.key.clone(), v);
                }
                Target::WindEast | Target::WindNorth => {
                    set_wind(&mut doc, matches!(p.target, Target::WindEast), d, p.scale);
                    sampled.insert(p.key.clone(), d);
                }
                Target::WindFactor => {
                    let f = scaled(1.0, d, p.scale);
                    transform_wind(&mut doc, f, 0.0);
                    sampled.insert(p.key.clone(), f);
                }
                Target::WindTurn => {
                    let t = scaled(0.0, d, p.scale);
                    transform_wind(&mut doc, 1.0, t);
                    sampled.insert(p.key.clone(), t);
                }
                Target::Tilt => {
                    let incl = doc.pointer("/launch/inclination_deg").and_then(Value::as_f64).unwrap_or(90.0);
                    let tilt = scaled(90.0 - incl, d, p.scale);
                    set_tilt(&mut doc, tilt);
                    sampled.insert(p.key.clone(), tilt);
                }
            }
        }
        let built = flight_from_value(doc).and_then(|f| build_flight_with_tolerance(&f, &self.limits, SWEEP_TOLERANCE));
        let result = match built {
            Ok(sim) => self.fly(&sim, cancel),
            Err(e) => Err(RunFailure { cause: "invalid_flight", message: e.to_string() }),
        };
        self.outcome(index, sampled, result)
    }

    fn outcome(&self, index: u64, sampled: BTreeMap<String, f64>, result: Result<Summary, RunFailure>) -> RunOutcome {
        let verdict = match (&self.zones, &result) {
            (Some(z), Ok(s)) => Some(z.verdict(s)),
            _ => None,
        };
        RunOutcome { index, sampled, result, verdict }
    }

    fn fly(&self, sim: &Simulation, cancel: &(dyn Fn() -> bool + Sync)) -> Result<Summary, RunFailure> {
        let mut watch = Watch { cancel };
        let mut rec = SummaryRecorder::new(sim, &mut watch);
        match sim.run(&mut rec) {
            Ok(out) => Ok(Summary::from(&rec.finish(sim, &out))),
            Err(e) => Err(RunFailure { cause: cause_of(&e), message: e.to_string() }),
        }
    }
}

const PERCENTILES: &[(&str, f64)] = &[
    ("p01", 0.01),
    ("p05", 0.05),
    ("p10", 0.10),
    ("p25", 0.25),
    ("p50", 0.50),
    ("p75", 0.75),
    ("p90", 0.90),
    ("p95", 0.95),
    ("p99", 0.99),
];

/// Mean, standard deviation and percentiles; sums in the order given.
pub fn stats(xs: &[f64]) -> Stats {
    let n = xs.len();
    let mut percentiles = BTreeMap::new();
    if n == 0 {
        for (name, _) in PERCENTILES {
            percentiles.insert(name.to_string(), None);
        }
        return Stats { count: 0, mean: None, std: None, min: None, max: None, percentiles };
    }
    let mean = xs.iter().sum::<f64>() / n as f64;
    // Two passes, the sum of squared deviations second (Chan, Golub and LeVeque 1983,
    // "Algorithms for computing the sample variance", Am. Stat. 37(3)).
    let std = (n > 1).then(|| (xs.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / (n - 1) as f64).sqrt());
    let mut sorted = xs.to_vec();
    sorted.sort_by(f64::total_cmp);
    for (name, p) in PERCENTILES {
        // Hyndman and Fan (1996), "Sample quantiles in statistical packages", Am. Stat. 50(4),
        // definition 7: h = (n − 1)p, linear between the order statistics around h.
        let h = (n - 1) as f64 * p;
        let lo = h.floor() as usize;
        let hi = (lo + 1).min(n - 1);
        percentiles.insert(name.to_string(), Some(sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo])));
    }
    Stats { count: n as u64, mean: Some(mean), std, min: Some(sorted[0]), max: Some(sorted[n - 1]), percentiles }
}

/// Accumulates the runs in index order, keeping only the few numbers the statistics need.
#[derive(Default)]
pub struct Aggregator {
    tally: Tally,
    apogee: Vec<f64>,
    east: Vec<f64>,
    north: Vec<f64>,
    failed: BTreeMap<String, u64>,
    terminations: BTreeMap<String, u64>,
    done: u64,
    failed_total: u64,
}

impl Aggregator {
    /// Adds the next run.
    pub fn push(&mut self, r: &RunOutcome) {
        self.done += 1;
        if let Some(v) = &r.verdict {
            self.tally.push(v);
        }
        match &r.result {
            Ok(s) => {
                *self.terminations.entry(s.termination.name().to_string()).or_default() += 1;
                if let Some(a) = s.apogee_agl_m {
                    self.apogee.push(a);
                }
                if let (Some(e), Some(n)) = (s.landing_east_m, s.landing_north_m) {
                    self.east.push(e);
                    self.north.push(n);
                }
            }
            Err(f) => {
                self.failed_total += 1;
                *self.failed.entry(f.cause.to_string()).or_default() += 1;
            }
        }
    }

    /// The aggregate line's contents.
    pub fn finish(&self, earth: &Earth) -> AggregateLine {
        let n = self.east.len();
        let (mut covariance, mut ellipses) = (None, Vec::new());
        if n >= 2 {
            let me = self.east.iter().sum::<f64>() / n as f64;
            let mn = self.north.iter().sum::<f64>() / n as f64;
            let (mut ee, mut en, mut nn) = (0.0, 0.0, 0.0);
            for (e, no) in self.east.iter().zip(&self.north) {
                ee += (e - me) * (e - me);
                en += (e - me) * (no - mn);
                nn += (no - mn) * (no - mn);
            }
            let d = (n - 1) as f64;
            let (a, b, c) = (ee / d, en / d, nn / d);
            covariance = Some([[a, b], [b, c]]);
            // Eigenvalues and the major axis's angle of a symmetric 2×2 matrix in closed form
            // (Strang 2016, "Introduction to Linear Algebra", 5th ed., §6.1): λ = (a+c)/2 ±
            // sqrt(((a−c)/2)² + b²), θ = atan2(2b, a − c)/2 from east.
            let r = (0.25 * (a - c) * (a - c) + b * b).sqrt();
            let (l1, l2) = ((0.5 * (a + c) + r).max(0.0), (0.5 * (a + c) - r).max(0.0));
            let theta = 0.5 * (2.0 * b).atan2(a - c);
            let (ct, st) = (theta.cos(), theta.sin());
            for k in 1..=3u32 {
                let kf = k as f64;
                let (sa, sb) = (kf * l1.sqrt(), kf * l2.sqrt());
                let mut en_pts = Vec::with_capacity(37);
                let mut ll_pts = Vec::with_capacity(37);
                let mut lonlat_pts = Vec::with_capacity(37);
                for j in 0..=36 {
                    let phi = 2.0 * core::f64::consts::PI * (j % 36) as f64 / 36.0;
                    let (u, v) = (sa * phi.cos(), sb * phi.sin());
                    let (e, no) = (me + u * ct - v * st, mn + u * st + v * ct);
                    en_pts.push([e, no]);
                    let g = earth.geodetic(&Vec3::<Launch>::new(e, no, 0.0));
                    ll_pts.push([g.lat_rad.to_degrees(), g.lon_rad.to_degrees()]);
                    lonlat_pts.push([g.lon_rad.to_degrees(), g.lat_rad.to_degrees()]);
                }
                let bearing = (90.0 - theta.to_degrees()).rem_euclid(180.0);
                ellipses.push(Ellipse {
                    sigma: k,
                    // The squared Mahalanobis distance of a 2-D normal is chi-square with two
                    // degrees of freedom, P(d² <= k²) = 1 − exp(−k²/2) (Johnson and Wichern
                    // 2007, "Applied Multivariate Statistical Analysis", 6th ed., Result 4.7).
                    probability: 1.0 - (-0.5 * kf * kf).exp(),
                    semi_major_m: sa,
                    semi_minor_m: sb,
                    major_axis_bearing_deg: bearing,
                    east_north_m: en_pts,
                    lat_lon_deg: ll_pts,
                    lon_lat_deg: lonlat_pts,
                });
            }
        }
        AggregateLine {
            r#type: "aggregate",
            runs: self.done,
            succeeded: self.done - self.failed_total,
            failed: Failed { total: self.failed_total, by_cause: self.failed.clone() },
            terminations: self.terminations.clone(),
            apogee_agl_m: stats(&self.apogee),
            landing: Landing {
                count: n as u64,
                east_m: stats(&self.east),
                north_m: stats(&self.north),
                covariance_m2: covariance,
                ellipses,
                pad_circle_99_m: pad_circle_m(&self.east, &self.north, 99),
            },
            tolerance: None,
            limits: None,
        }
    }
}

/// Why a sweep stopped before its aggregate.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SweepStop {
    /// The cancellation flag was raised (client gone, shutdown).
    #[error("the sweep was cancelled after {done} runs")]
    Cancelled {
        /// Runs whose lines went out.
        done: u64,
    },
    /// The sink refused a chunk.
    #[error("output: {reason}")]
    Sink {
        /// Why.
        reason: String,
    },
}

/// Hooks the server uses to count flights; the CLI passes [`NoHooks`].
pub trait RunHooks: Sync {
    /// A run starts on a worker.
    fn started(&self) {}
    /// A run ended after `elapsed`.
    fn finished(&self, _elapsed: Duration) {}
}

/// No hooks.
pub struct NoHooks;
impl RunHooks for NoHooks {}

/// Flies the sweep on `pool` in index-ordered batches of `batch` runs, writing each batch's
/// runs (with progress where it falls) through `writer` and giving `sink` the bytes with the
/// number of runs done, then the aggregate. A sweep cancelled or refused by its sink ends with
/// the writer's error, best effort. Returns the aggregate.
pub fn run_sweep(
    plan: &SweepPlan,
    pool: &rayon::ThreadPool,
    batch: u64,
    cancel: &(dyn Fn() -> bool + Sync),
    hooks: &dyn RunHooks,
    writer: &mut dyn SweepWriter,
    mut sink: impl FnMut(Vec<u8>, u64) -> Result<(), String>,
) -> Result<AggregateLine, SweepStop> {
    let result = fly_batches(plan, pool, batch, cancel, hooks, writer, &mut sink);
    if let Err(e) = &result {
        let mut tail = Vec::new();
        writer.error(&mut tail, &format!("sweep failed: {e}"));
        let done = match e {
            SweepStop::Cancelled { done } => *done,
            SweepStop::Sink { .. } => 0,
        };
        let _ = sink(tail, done);
    }
    result
}

fn fly_batches(
    plan: &SweepPlan,
    pool: &rayon::ThreadPool,
    batch: u64,
    cancel: &(dyn Fn() -> bool + Sync),
    hooks: &dyn RunHooks,
    writer: &mut dyn SweepWriter,
    sink: &mut impl FnMut(Vec<u8>, u64) -> Result<(), String>,
) -> Result<AggregateLine, SweepStop> {
    let batch = batch.max(1);
    let mut agg = Aggregator::default();
    let mut lo = 0;
    while lo < plan.runs {
        let hi = (lo + batch).min(plan.runs);
        let outcomes: Vec<RunOutcome> = pool.install(|| {
            (lo..hi)
                .into_par_iter()
                .map(|i| {
                    hooks.started();
                    let t0 = Instant::now();
                    let r = plan.run(i, cancel);
                    hooks.finished(t0.elapsed());
                    r
                })
                .collect()
        });
        if cancel() {
            return Err(SweepStop::Cancelled { done: lo });
        }
        let mut chunk = Vec::with_capacity(outcomes.len() * 700);
        for r in &outcomes {
            agg.push(r);
            writer.run(&mut chunk, r);
            let done = r.index + 1;
            if done % plan.progress_every == 0 || done == plan.runs {
                let p = ProgressLine { r#type: "progress", done, total: plan.runs, failed: agg.failed_total };
                writer.progress(&mut chunk, &p);
            }
        }
        sink(chunk, hi).map_err(|reason| SweepStop::Sink { reason })?;
        lo = hi;
    }
    let mut line = agg.finish(&plan.base.env.earth);
    line.limits = plan.zones.as_ref().map(|z| agg.tally.finish(z, line.landing.count));
    line.tolerance = match plan.base.settings.method {
        hpr_engine::ode::Method::DormandPrince54 { rtol, .. } => Some(rtol),
        _ => None,
    };
    let mut tail = Vec::new();
    writer.aggregate(&mut tail, &line, Landings { east_m: &agg.east, north_m: &agg.north });
    sink(tail, plan.runs).map_err(|reason| SweepStop::Sink { reason })?;
    Ok(line)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The generator of a run depends on (seed, index) only: drawing run 7 alone or after
    /// runs 0..7 gives the same words.
    #[test]
    fn regress_run_rng_is_per_index() {
        let mut a = run_rng(42, 7);
        let _ = run_rng(42, 6).next_u64();
        let mut b = run_rng(42, 7);
        assert_eq!(a.next_u64(), b.next_u64());
        assert_ne!(run_rng(42, 7).next_u64(), run_rng(42, 8).next_u64());
    }

    /// Box–Muller draws have mean 0 and variance 1: over 20,000 draws the standard errors are
    /// 1/sqrt(20000) ≈ 0.007 for the mean and sqrt(2/20000) = 0.01 for the variance; 4 standard
    /// errors bound them.
    #[test]
    fn analytic_normal_draws_have_unit_variance() {
        let d = Dist::Normal { mean: 0.0, std: 1.0 };
        let xs: Vec<f64> = (0..20_000).map(|i| d.draw(&mut run_rng(1, i))).collect();
        let s = stats(&xs);
        assert!(s.mean.unwrap().abs() < 0.03, "mean {}", s.mean.unwrap());
        assert!((s.std.unwrap().powi(2) - 1.0).abs() < 0.04, "variance {}", s.std.unwrap().powi(2));
    }

    /// Truncated normal draws stay in their bounds and have the truncated normal's mean and
    /// variance (Johnson, Kotz and Balakrishnan 1994, §10.1: mean (φ(α) − φ(β))/Z, variance
    /// 1 + (αφ(α) − βφ(β))/Z − mean², Z = Φ(β) − Φ(α)), within 4 standard errors over 20,000
    /// draws: on [−1, 2], and on [1.5, ∞) (the mirrored upper tail).
    #[test]
    fn analytic_truncated_normal_moments() {
        let pdf = |x: f64| (-0.5 * x * x).exp() / (2.0 * core::f64::consts::PI).sqrt();
        for (lo, hi) in [(-1.0, 2.0), (1.5, f64::INFINITY)] {
            let spec = Perturbation {
                normal: Some(NormalSpec { mean: 0.0, std: 1.0, min: Some(lo), max: hi.is_finite().then_some(hi) }),
                uniform: None,
                triangular: None,
                choices: None,
                scale: Scale::Absolute,
            };
            let d = spec.dist("x").unwrap();
            let xs: Vec<f64> = (0..20_000).map(|i| d.draw(&mut run_rng(9, i))).collect();
            assert!(xs.iter().all(|x| (lo..=hi).contains(x)));
            let z = phi(hi) - phi(lo);
            let (pa, pb) = (pdf(lo), if hi.is_finite() { pdf(hi) } else { 0.0 });
            let mean = (pa - pb) / z;
            let bphi = if hi.is_finite() { hi * pb } else { 0.0 };
            let var = 1.0 + (lo * pa - bphi) / z - mean * mean;
            let s = stats(&xs);
            let se = (var / 20_000.0).sqrt();
            assert!((s.mean.unwrap() - mean).abs() < 4.0 * se, "[{lo}, {hi}]: mean {} against {mean}", s.mean.unwrap());
            let v = s.std.unwrap().powi(2);
            assert!((v / var - 1.0).abs() < 0.05, "[{lo}, {hi}]: variance {v} against {var}");
        }
    }

    /// A wind turned 90° clockwise: blowing east (3, 0) turns to blowing south (0, −3); a
    /// factor scales both components; a `from` wind's speed and bearing move instead; a wind
    /// from 270° blows towards the east.
    #[test]
    fn analytic_wind_turn_and_factor() {
        let mut doc = serde_json::json!({"environment": {"wind": {"constant": {"east_m_s": 3.0, "north_m_s": 0.0}}}});
        transform_wind(&mut doc, 2.0, 90.0);
        let w = &doc["environment"]["wind"]["constant"];
        assert!(
            w["east_m_s"].as_f64().unwrap().abs() < 1e-15 && (w["north_m_s"].as_f64().unwrap() + 6.0).abs() < 1e-15,
            "{w}"
        );
        let mut doc = serde_json::json!({"environment": {"wind": {"from": {"speed_m_s": 5.0, "from_deg": 270.0}}}});
        transform_wind(&mut doc, 1.1, -10.0);
        assert_eq!(doc["environment"]["wind"]["from"], serde_json::json!({"speed_m_s": 5.5, "from_deg": 260.0}));
        let (e, n) = crate::wire::from_bearing(5.0, 270.0);
        assert!((e - 5.0).abs() < 1e-14 && n.abs() < 1e-14);
    }

    /// The type-7 median of 1..=4 is 2.5, its p25 1.75 (h = 3·0.25 = 0.75).
    #[test]
    fn analytic_percentiles_type7() {
        let s = stats(&[4.0, 1.0, 3.0, 2.0]);
        assert_eq!(s.percentiles["p50"], Some(2.5));
        assert_eq!(s.percentiles["p25"], Some(1.75));
        assert!((s.std.unwrap() - (5.0f64 / 3.0).sqrt()).abs() < 1e-15);
    }
}
