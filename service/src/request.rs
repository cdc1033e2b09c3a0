//! Request bodies that the server and the CLI share: where the flight comes from (a whole
//! `Flight`, or an embedded example with JSON Pointer overrides), the output options, the
//! service's per-flight limits, and the parsing that tells malformed JSON (400) from invalid
//! values (422), naming the field path either way.

use std::collections::BTreeMap;

use hpr_engine::sim::Simulation;
use serde::{Deserialize, Serialize};
use serde_json::Value;

use crate::examples;
use crate::output::{FieldMask, FlightContext, Format, Record, Row, Units};
use crate::wire::{FieldError, Flight};

/// Why a request body was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum RequestError {
    /// The body is not JSON (HTTP 400).
    #[error("malformed json at line {line} column {column}: {reason}")]
    Malformed {
        /// Line of the fault, from 1.
        line: usize,
        /// Column of the fault, from 1.
        column: usize,
        /// What the parser found.
        reason: String,
    },
    /// The body is JSON but a value is wrong (HTTP 422).
    #[error(transparent)]
    Invalid(#[from] FieldError),
}

fn err(path: impl Into<String>, reason: impl Into<String>) -> FieldError {
    FieldError { path: path.into(), reason: reason.into() }
}

/// Parses a request body, naming the path of a field of the wrong shape.
pub fn parse_body<T: serde::de::DeserializeOwned>(body: &[u8]) -> Result<T, RequestError> {
    let classify = |path: String, inner: serde_json::Error| {
        // serde's message ends with " at line L column C": the path and the fields say where.
        let msg = inner.to_string();
        let reason = msg.rsplit_once(" at line ").map_or(msg.as_str(), |x| x.0).to_string();
        match inner.classify() {
            serde_json::error::Category::Data => {
                RequestError::Invalid(err(if path == "." { String::new() } else { path }, reason))
            }
            _ => RequestError::Malformed { line: inner.line(), column: inner.column(), reason },
        }
    };
    // Syntax first, so that a body that is not JSON at all is a 400 whatever its first values.
    serde_json::from_slice::<serde::de::IgnoredAny>(body).map_err(|e| classify(String::new(), e))?;
    let mut de = serde_json::Deserializer::from_slice(body);
    let value = serde_path_to_error::deserialize::<_, T>(&mut de).map_err(|e| {
        let path = e.path().to_string();
        classify(path, e.into_inner())
    })?;
    de.end().map_err(|e| classify(String::new(), e))?;
    Ok(value)
}

/// The service's limits on one flight; a flight asking for more is held to them.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct FlightLimits {
    /// Most rows one flight may stream.
    pub max_rows: u64,
    /// Most integrator steps of one flight.
    pub max_steps: u64,
    /// Longest simulated time of one flight, s.
    pub max_time_s: f64,
}

impl Default for FlightLimits {
    fn default() -> Self {
        Self { max_rows: 1_000_000, max_steps: 1_000_000, max_time_s: 3600.0 }
    }
}

impl FlightLimits {
    /// Holds a simulation to the limits: its step and time caps become at most these.
    pub fn apply(&self, sim: &mut Simulation) {
        sim.settings.max_steps = sim.settings.max_steps.min(self.max_steps);
        sim.settings.time_cap_s = sim.settings.time_cap_s.min(self.max_time_s);
    }
}

fn default_rows_every() -> f64 {
    0.1
}

/// What a flight's stream carries.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct FlightOutput {
    /// Seconds between rows; 0 for none. Default 0.1, as `hpr fly`.
    #[serde(default = "default_rows_every")]
    pub rows_every_s: f64,
    /// Which fields a row line keeps (all when absent; `type` always). Event lines and the
    /// summary keep all theirs.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fields: Option<Vec<String>>,
    /// How the flight is written (default `ndjson`).
    #[serde(default)]
    pub format: Format,
    /// Units of the `svg` plots (`si` or `imperial`); numbers on the wire stay SI.
    #[serde(default)]
    pub units: Units,
}

impl Default for FlightOutput {
    fn default() -> Self {
        Self { rows_every_s: default_rows_every(), fields: None, format: Format::default(), units: Units::default() }
    }
}

impl FlightOutput {
    fn check(&self, path: &str) -> Result<(), FieldError> {
        if !(self.rows_every_s >= 0.0 && self.rows_every_s.is_finite()) {
            return Err(err(format!("{path}.rows_every_s"), "must be a finite number of seconds, 0 for none"));
        }
        self.mask(path)?;
        if self.units != Units::Si && self.format != Format::Svg {
            return Err(err(
                format!("{path}.units"),
                "imperial units are for the svg plots; numbers on the wire stay SI",
            ));
        }
        Ok(())
    }

    /// The row fields to write.
    pub fn mask(&self, path: &str) -> Result<FieldMask, FieldError> {
        match &self.fields {
            None => Ok(FieldMask::ALL),
            Some(fields) => FieldMask::of::<Row>(fields).map_err(|i| {
                err(
                    format!("{path}.fields[{i}]"),
                    format!("no row field {:?}; the fields are {}", fields[i], Row::FIELDS.join(", ")),
                )
            }),
        }
    }

    /// The row interval for the engine: None for no rows.
    pub fn rows(&self) -> Option<f64> {
        (self.rows_every_s > 0.0).then_some(self.rows_every_s)
    }
}

/// Body of `POST /flights`: a whole flight, or an embedded example with overrides.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct FlightRequest {
    /// The flight (give this or `example`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub flight: Option<Flight>,
    /// The name of an embedded example (see `GET /examples`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub example: Option<String>,
    /// Values to set in the flight, by JSON Pointer (RFC 6901), e.g.
    /// `{"/launch/inclination_deg": 85}`.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    #[schema(value_type = Object)]
    pub overrides: BTreeMap<String, Value>,
    /// What the stream carries.
    #[serde(default)]
    pub output: FlightOutput,
}

/// A flight request checked and built, ready to fly.
#[derive(Clone)]
pub struct CheckedFlight {
    /// The engine's simulation, held to the limits.
    pub sim: Simulation,
    /// Row interval, s (None: no rows).
    pub rows_every_s: Option<f64>,
    /// The row fields to write.
    pub mask: FieldMask,
    /// The format.
    pub format: Format,
    /// Units of the plots.
    pub units: Units,
    /// Most rows.
    pub max_rows: u64,
}

impl CheckedFlight {
    /// What the flight's writer is told before it starts.
    pub fn context(&self) -> FlightContext {
        FlightContext { mask: self.mask, units: self.units, ..FlightContext::of(&self.sim) }
    }
}

/// Sets `value` at `pointer` in `doc`: replaces an existing value, or adds a key to an
/// existing object.
pub fn set_pointer(doc: &mut Value, pointer: &str, value: Value) -> Result<(), String> {
    if !pointer.starts_with('/') {
        return Err("must be a JSON Pointer starting with /".into());
    }
    if let Some(slot) = doc.pointer_mut(pointer) {
        *slot = value;
        return Ok(());
    }
    let (parent, last) = pointer.rsplit_once('/').expect("starts with /");
    let key = last.replace("~1", "/").replace("~0", "~");
    match doc.pointer_mut(parent) {
        Some(Value::Object(map)) => {
            map.insert(key, value);
            Ok(())
        }
        _ => Err("no such field in the flight".into()),
    }
}

/// The flight a request names: `flight`, or `example` with `overrides` applied.
pub fn resolve_flight(
    flight: Option<&Flight>,
    example: Option<&str>,
    overrides: &BTreeMap<String, Value>,
) -> Result<Flight, FieldError> {
    let base = match (flight, example) {
        (Some(f), None) => f.clone(),
        (None, Some(name)) => examples::flight(name).ok_or_else(|| {
            err(
                "example",
                format!(
                    "no example named {name:?}; the examples are {}",
                    examples::names().collect::<Vec<_>>().join(", ")
                ),
            )
        })?,
        (Some(_), Some(_)) => return Err(err("example", "give either flight or example, not both")),
        (None, None) => return Err(err("flight", "give a flight or the name of an example")),
    };
    if overrides.is_empty() {
        return Ok(base);
    }
    let mut doc = serde_json::to_value(&base).expect("a flight serializes");
    for (pointer, value) in overrides {
        set_pointer(&mut doc, pointer, value.clone()).map_err(|reason| err(format!("overrides.{pointer}"), reason))?;
    }
    flight_from_value(doc)
}

/// Deserializes a flight document, naming the path of a wrong field under `flight.`.
pub fn flight_from_value(doc: Value) -> Result<Flight, FieldError> {
    serde_path_to_error::deserialize::<_, Flight>(doc).map_err(|e| {
        let path = e.path().to_string();
        err(if path == "." { "flight".to_string() } else { format!("flight.{path}") }, e.into_inner().to_string())
    })
}

/// Builds a flight, naming the path under `flight.`.
pub fn build_flight(flight: &Flight, limits: &FlightLimits) -> Result<Simulation, FieldError> {
    build_flight_with_tolerance(flight, limits, crate::wire::FLIGHT_TOLERANCE)
}

/// `build_flight` with `default_tolerance` where the flight's settings give none.
pub fn build_flight_with_tolerance(
    flight: &Flight,
    limits: &FlightLimits,
    default_tolerance: f64,
) -> Result<Simulation, FieldError> {
    let mut sim =
        flight.build_with_tolerance(default_tolerance).map_err(|e| err(format!("flight.{}", e.path), e.reason))?;
    limits.apply(&mut sim);
    Ok(sim)
}

impl FlightRequest {
    /// Checks the request and builds its flight.
    pub fn check(&self, limits: &FlightLimits) -> Result<CheckedFlight, FieldError> {
        self.output.check("output")?;
        let flight = resolve_flight(self.flight.as_ref(), self.example.as_deref(), &self.overrides)?;
        let sim = build_flight(&flight, limits)?;
        Ok(CheckedFlight {
            sim,
            rows_every_s: self.output.rows(),
            mask: self.output.mask("output")?,
            format: self.output.format,
            units: self.output.units,
            max_rows: limits.max_rows,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Malformed JSON and a wrong value are told apart, the latter with its path.
    #[test]
    fn regress_parse_body_classifies() {
        assert!(matches!(parse_body::<FlightRequest>(b"{\"example\": "), Err(RequestError::Malformed { .. })));
        match parse_body::<FlightRequest>(br#"{"example": "hpr54-j", "output": {"rows_every_s": "x"}}"#) {
            Err(RequestError::Invalid(e)) => assert_eq!(e.path, "output.rows_every_s"),
            other => panic!("{other:?}"),
        }
    }
}
