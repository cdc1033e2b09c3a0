//! Request bodies that the server and the CLI share: where the flight comes from (a whole
//! `Flight`, or an embedded example with JSON Pointer overrides), the output options, the
//! service's per-flight limits, and the parsing that tells malformed JSON (400) from invalid
//! values (422), naming the field path either way.

use std::collections::BTreeMap;

use hpr_engine::sim::Simulation;
use serde::de::{MapAccess, Visitor};
use serde::{Deserialize, Serialize};
use serde_json::value::RawValue;
use serde_json::Value;

use crate::examples;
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

/// The fields a row line carries, in order (after `"type"`).
pub const ROW_FIELDS: &[&str] = &[
    "t_s",
    "phase",
    "east_m",
    "north_m",
    "up_m",
    "height_agl_m",
    "latitude_deg",
    "longitude_deg",
    "v_east_m_s",
    "v_north_m_s",
    "v_up_m_s",
    "speed_m_s",
    "q_wxyz",
    "omega_rad_s",
    "alpha_deg",
    "mach",
    "q_pa",
    "thrust_n",
    "mass_kg",
    "cg_station_m",
    "aero_force_body_n",
];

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
}

impl Default for FlightOutput {
    fn default() -> Self {
        Self { rows_every_s: default_rows_every(), fields: None }
    }
}

impl FlightOutput {
    fn check(&self, path: &str) -> Result<(), FieldError> {
        if !(self.rows_every_s >= 0.0 && self.rows_every_s.is_finite()) {
            return Err(err(format!("{path}.rows_every_s"), "must be a finite number of seconds, 0 for none"));
        }
        if let Some(fields) = &self.fields {
            for (i, f) in fields.iter().enumerate() {
                if !ROW_FIELDS.contains(&f.as_str()) {
                    return Err(err(
                        format!("{path}.fields[{i}]"),
                        format!("no row field {f:?}; the fields are {}", ROW_FIELDS.join(", ")),
                    ));
                }
            }
        }
        Ok(())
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
    /// Row fields to keep (None: all).
    pub fields: Option<Vec<String>>,
    /// Most rows.
    pub max_rows: u64,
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
            fields: self.output.fields.clone(),
            max_rows: limits.max_rows,
        })
    }
}

/// The keys and raw values of a JSON object, in their order.
struct OrderedObject<'a>(Vec<(String, &'a RawValue)>);

impl<'de: 'a, 'a> Deserialize<'de> for OrderedObject<'a> {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V<'a>(core::marker::PhantomData<&'a ()>);
        impl<'de: 'a, 'a> Visitor<'de> for V<'a> {
            type Value = OrderedObject<'a>;
            fn expecting(&self, f: &mut core::fmt::Formatter) -> core::fmt::Result {
                f.write_str("a JSON object")
            }
            fn visit_map<M: MapAccess<'de>>(self, mut m: M) -> Result<Self::Value, M::Error> {
                let mut out = Vec::new();
                while let Some((k, v)) = m.next_entry::<String, &'de RawValue>()? {
                    out.push((k, v));
                }
                Ok(OrderedObject(out))
            }
        }
        d.deserialize_map(V(Default::default()))
    }
}

/// Keeps only `type` and the listed fields of a row line, in the line's order and with the
/// numbers' text untouched; other lines pass as they are.
pub fn filter_row(line: String, fields: Option<&[String]>) -> String {
    let Some(fields) = fields else { return line };
    if !line.starts_with(r#"{"type":"row""#) {
        return line;
    }
    let Ok(obj) = serde_json::from_str::<OrderedObject>(&line) else { return line };
    let mut out = String::with_capacity(line.len());
    out.push('{');
    let mut first = true;
    for (k, v) in &obj.0 {
        if k == "type" || fields.iter().any(|f| f == k) {
            if !first {
                out.push(',');
            }
            first = false;
            out.push_str(&serde_json::to_string(k).expect("strings serialize"));
            out.push(':');
            out.push_str(v.get());
        }
    }
    out.push('}');
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A row filtered to two fields keeps `type` and those, in the line's order.
    #[test]
    fn regress_filter_row_keeps_order_and_text() {
        let line = r#"{"type":"row","t_s":0.1,"phase":"rail","mach":1.0000000000000002}"#.to_string();
        let f = vec!["mach".to_string(), "t_s".to_string()];
        assert_eq!(filter_row(line, Some(&f)), r#"{"type":"row","t_s":0.1,"mach":1.0000000000000002}"#);
    }

    /// The listed row fields are those a real row carries, in its order.
    #[test]
    fn regress_row_fields_match_a_row() {
        let sim = examples::flight("hpr54-j").unwrap().build().unwrap();
        let mut first = None;
        let _ = crate::stream::fly(&sim, Some(1.0), 10, |l| {
            if first.is_none() && l.starts_with(r#"{"type":"row""#) {
                first = Some(l);
            }
            Ok(())
        });
        let line = first.expect("a row");
        let obj: OrderedObject = serde_json::from_str(&line).unwrap();
        let keys: Vec<&str> = obj.0.iter().map(|(k, _)| k.as_str()).skip(1).collect();
        assert_eq!(keys, ROW_FIELDS);
    }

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
