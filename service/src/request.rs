//! Request bodies that the server and the CLI share: where the flight comes from (a whole
//! `Flight`, or an embedded example with JSON Pointer overrides), the output options, the
//! service's per-flight limits, and the parsing that tells malformed JSON (400) from invalid
//! values (422), naming the field path either way.

use std::collections::BTreeMap;

use hpr_engine::sim::Simulation;
use serde::de::{MapAccess, Visitor};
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

/// At most `max` characters of `s`, control characters escaped (`\n`, `\u{1b}`), and "…" with
/// the length left out when cut: what a client sent is echoed in errors and logs only so.
pub fn clip(s: &str, max: usize) -> String {
    let mut out = String::with_capacity(s.len().min(4 * max));
    for (n, c) in s.chars().enumerate() {
        if n == max {
            out.push_str(&format!("…({} more bytes)", s.len() - s.char_indices().nth(n).map_or(s.len(), |x| x.0)));
            return out;
        }
        if c.is_control() {
            out.extend(c.escape_default());
        } else {
            out.push(c);
        }
    }
    out
}

/// serde's words for the shapes it expected, in words a client's author knows: no Rust type
/// names in a reason.
fn plain_reason(reason: &str) -> String {
    let mut out = String::with_capacity(reason.len());
    let mut rest = reason;
    // Names of the wire's types are in CamelCase after one of serde's kind words.
    const KINDS: [(&str, &str); 6] = [
        ("untagged enum ", "one of the forms the API's schema gives for it"),
        ("struct variant ", "an object"),
        ("tuple variant ", "an array"),
        ("newtype struct ", "a value"),
        ("struct ", "an object"),
        ("enum ", "one of the names the API's schema lists"),
    ];
    'scan: while !rest.is_empty() {
        for (kind, plain) in KINDS {
            if let Some(after) = rest.strip_prefix(kind) {
                let name_len =
                    after.find(|c: char| !(c.is_alphanumeric() || c == '_' || c == ':')).unwrap_or(after.len());
                if after.starts_with(|c: char| c.is_ascii_uppercase()) {
                    out.push_str(plain);
                    rest = &after[name_len..];
                    // "with 6 elements" describes the positional form, which is refused anyway.
                    if let Some(r) = rest.strip_prefix(" with ") {
                        let end = r.find(" element").map(|i| i + " element".len()).unwrap_or(0);
                        let r = &r[end..];
                        rest = r.strip_prefix('s').unwrap_or(r);
                    }
                    continue 'scan;
                }
            }
        }
        let c = rest.chars().next().expect("not empty");
        out.push(c);
        rest = &rest[c.len_utf8()..];
    }
    // Number types.
    let words: Vec<String> = out
        .split(' ')
        .map(|w| {
            let (core, tail) = w.split_at(w.find([',', ';', ')']).unwrap_or(w.len()));
            let plain = match core {
                "u8" | "u16" | "u32" | "u64" | "usize" => "a whole number, 0 or more",
                "i8" | "i16" | "i32" | "i64" | "isize" => "a whole number",
                "f32" | "f64" => "a number",
                _ => return w.to_string(),
            };
            format!("{plain}{tail}")
        })
        .collect();
    words.join(" ")
}

/// Where the parsed request has an object but the body gave an array (serde takes a struct's
/// fields by position from an array): the path of the first such place. Positional bodies are
/// refused, since their meaning changes whenever a field is added.
fn positional(body: &Value, parsed: &Value, path: &str) -> Option<String> {
    match (body, parsed) {
        (Value::Array(_), Value::Object(_)) => Some(path.to_string()),
        (Value::Object(b), Value::Object(p)) => b.iter().find_map(|(k, bv)| {
            let sub = if path.is_empty() { k.clone() } else { format!("{path}.{k}") };
            p.get(k).and_then(|pv| positional(bv, pv, &sub))
        }),
        (Value::Array(b), Value::Array(p)) => {
            b.iter().zip(p).enumerate().find_map(|(i, (bv, pv))| positional(bv, pv, &format!("{path}[{i}]")))
        }
        _ => None,
    }
}

/// Parses a request body, naming the path of a field of the wrong shape. The body must be a
/// JSON object whose objects are objects (no positional arrays); a missing field is named in
/// the path; the reasons name JSON shapes, not Rust types.
pub fn parse_body<T: serde::de::DeserializeOwned + Serialize>(body: &[u8]) -> Result<T, RequestError> {
    let classify = |path: String, inner: serde_json::Error| {
        // serde's message ends with " at line L column C": the path and the fields say where.
        let msg = inner.to_string();
        let reason = msg.rsplit_once(" at line ").map_or(msg.as_str(), |x| x.0).to_string();
        let reason = clip(&plain_reason(&reason), 400);
        match inner.classify() {
            serde_json::error::Category::Data => {
                let mut path = if path == "." { String::new() } else { path };
                // "missing field `motors`" at `flight` is the field `flight.motors`.
                if let Some(name) = reason.strip_prefix("missing field `").and_then(|r| r.split('`').next()) {
                    path = if path.is_empty() { name.to_string() } else { format!("{path}.{name}") };
                }
                RequestError::Invalid(err(clip(&path, 200), reason))
            }
            _ => RequestError::Malformed { line: inner.line(), column: inner.column(), reason },
        }
    };
    // Syntax first, so that a body that is not JSON at all is a 400 whatever its first values.
    let doc: Value = serde_json::from_slice(body).map_err(|e| classify(String::new(), e))?;
    if !doc.is_object() {
        return Err(RequestError::Invalid(err("", "the body must be a JSON object")));
    }
    let mut de = serde_json::Deserializer::from_slice(body);
    let value = serde_path_to_error::deserialize::<_, T>(&mut de).map_err(|e| {
        let path = e.path().to_string();
        classify(path, e.into_inner())
    })?;
    de.end().map_err(|e| classify(String::new(), e))?;
    let parsed = serde_json::to_value(&value).expect("a parsed request serializes");
    if let Some(path) = positional(&doc, &parsed, "") {
        return Err(RequestError::Invalid(err(path, "must be a JSON object (fields by name), not an array")));
    }
    Ok(value)
}

/// Deserializes a map whose keys must be unique (JSON allows a key twice; serde would keep the
/// last silently): a duplicate override or dispersion pointer is an error.
pub fn unique_keys<'de, D, V>(d: D) -> Result<BTreeMap<String, V>, D::Error>
where
    D: serde::Deserializer<'de>,
    V: Deserialize<'de>,
{
    struct Unique<V>(core::marker::PhantomData<V>);
    impl<'de, V: Deserialize<'de>> Visitor<'de> for Unique<V> {
        type Value = BTreeMap<String, V>;
        fn expecting(&self, f: &mut core::fmt::Formatter) -> core::fmt::Result {
            f.write_str("an object of JSON Pointers")
        }
        fn visit_map<M: MapAccess<'de>>(self, mut m: M) -> Result<Self::Value, M::Error> {
            let mut out = BTreeMap::new();
            while let Some(k) = m.next_key::<String>()? {
                let v = m.next_value::<V>()?;
                if out.insert(k.clone(), v).is_some() {
                    return Err(serde::de::Error::custom(format!("the pointer {} is given twice", clip(&k, 100))));
                }
            }
            Ok(out)
        }
    }
    d.deserialize_map(Unique(core::marker::PhantomData))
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
        let dt = self.rows_every_s;
        if !(dt == 0.0 || (dt >= hpr_engine::sim::MIN_ROW_INTERVAL_S && dt.is_finite())) {
            return Err(err(
                format!("{path}.rows_every_s"),
                "must be 0 (no rows) or a finite number of seconds, at least 1e-6",
            ));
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
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty", deserialize_with = "unique_keys")]
    #[schema(value_type = Object)]
    pub overrides: BTreeMap<String, Value>,
    /// What the stream carries.
    #[serde(default)]
    pub output: FlightOutput,
    /// The site's limits (a waiver, a ceiling, keep-out areas): the summary says whether the
    /// flight stayed inside them.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub limits: Option<crate::limits::LimitsSpec>,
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
    /// The site's limits.
    pub zones: Option<std::sync::Arc<crate::limits::Zones>>,
    /// Most rows.
    pub max_rows: u64,
}

impl CheckedFlight {
    /// What the flight's writer is told before it starts.
    pub fn context(&self) -> FlightContext {
        FlightContext { mask: self.mask, units: self.units, zones: self.zones.clone(), ..FlightContext::of(&self.sim) }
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
                    "no example named \"{}\"; the examples are {}",
                    clip(name, 64),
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
        set_pointer(&mut doc, pointer, value.clone())
            .map_err(|reason| err(format!("overrides.{}", clip(pointer, 100)), reason))?;
    }
    flight_from_value(doc)
}

/// Deserializes a flight document, naming the path of a wrong field under `flight.`.
pub fn flight_from_value(doc: Value) -> Result<Flight, FieldError> {
    // A sweep deserializes every run's document: the path tracking doubles that cost, so it
    // runs only to name the field of a document that failed without it.
    if let Ok(flight) = Flight::deserialize(&doc) {
        return Ok(flight);
    }
    serde_path_to_error::deserialize::<_, Flight>(doc).map_err(|e| {
        let path = e.path().to_string();
        let reason = clip(&plain_reason(&e.into_inner().to_string()), 400);
        err(if path == "." { "flight".to_string() } else { format!("flight.{path}") }, reason)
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
        let zones = self.limits.as_ref().map(|l| l.check("limits", &sim.env.earth)).transpose()?;
        Ok(CheckedFlight {
            sim,
            rows_every_s: self.output.rows(),
            mask: self.output.mask("output")?,
            format: self.output.format,
            units: self.output.units,
            zones,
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
