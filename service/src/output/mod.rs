//! The output model: what a flight and a sweep report, and the formats they are written in.
//!
//! One set of records ([`Row`], [`EventHead`], [`Summary`], and a sweep's [`RunOutcome`],
//! [`ProgressLine`] and [`AggregateLine`]) derives both serde and the OpenAPI schema; each
//! format is a writer behind one seam, [`FlightWriter`] for a flight and [`SweepWriter`] for a
//! sweep, fed the records in order by `stream` and `sweep`. A new format is one more file here
//! with those two impls, and a variant of [`Format`].
//!
//! Writers append bytes to a buffer that the caller hands on (to stdout, or to the response
//! body's channel) after every call, so a format that can stream does, and one that cannot
//! holds only what it must (see each writer's doc).

pub mod model;
mod ndjson;
pub mod record;
pub mod sweep;

pub use model::{EventDetail, EventHead, EventName, Phase, Row, Summary, Termination};
pub use ndjson::error_line as ndjson_error_line;
pub use record::{FieldMask, Record};
pub use sweep::{AggregateLine, Ellipse, Failed, Landing, ProgressLine, RunFailure, RunOutcome, Stats};

use serde::{Deserialize, Serialize};

/// How a flight or a sweep is written.
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq, utoipa::ToSchema, clap::ValueEnum)]
#[serde(rename_all = "snake_case")]
pub enum Format {
    /// Newline-delimited JSON, a line per event, row, run, progress step and summary.
    #[default]
    Ndjson,
}

impl Format {
    /// The registered media type of the format.
    pub fn content_type(self) -> &'static str {
        match self {
            // Not IANA-registered; the de facto type of the NDJSON specification (ndjson.org).
            Format::Ndjson => "application/x-ndjson",
        }
    }

    /// The writer of a flight in this format.
    pub fn flight_writer(self, ctx: FlightContext) -> Box<dyn FlightWriter> {
        match self {
            Format::Ndjson => Box::new(ndjson::Ndjson::flight(ctx)),
        }
    }

    /// The writer of a sweep in this format.
    pub fn sweep_writer(self) -> Box<dyn SweepWriter> {
        match self {
            Format::Ndjson => Box::new(ndjson::Ndjson::sweep()),
        }
    }
}

/// What a flight's writer knows before the flight starts.
#[derive(Clone, Debug)]
pub struct FlightContext {
    /// The row fields to write (formats that write rows).
    pub mask: FieldMask,
}

/// Writes a flight: events and rows in time order, then the summary or an error.
pub trait FlightWriter: Send {
    /// An event and the sample at its time.
    fn event(&mut self, out: &mut Vec<u8>, head: &EventHead, row: &Row);
    /// A row at the requested interval.
    fn row(&mut self, out: &mut Vec<u8>, row: &Row);
    /// The end of a flight that ran.
    fn summary(&mut self, out: &mut Vec<u8>, summary: &Summary);
    /// The end of a stream that failed after it started.
    fn error(&mut self, out: &mut Vec<u8>, message: &str);
}

/// Writes a sweep: runs in index order with progress where it falls, then the aggregate or an
/// error.
pub trait SweepWriter: Send {
    /// A run.
    fn run(&mut self, out: &mut Vec<u8>, run: &RunOutcome);
    /// A progress step.
    fn progress(&mut self, out: &mut Vec<u8>, progress: &ProgressLine);
    /// The end of a sweep that ran.
    fn aggregate(&mut self, out: &mut Vec<u8>, aggregate: &AggregateLine);
    /// The end of a stream that failed after it started.
    fn error(&mut self, out: &mut Vec<u8>, message: &str);
}

#[cfg(test)]
mod tests {
    use super::*;
    use hpr_engine::recorder::Memory;

    fn flown() -> (Memory, f64) {
        let mut sim = crate::examples::flight("hpr54-j").unwrap().build().unwrap();
        sim.settings.rows_every_s = Some(1.0);
        let mut mem = Memory::default();
        sim.run(&mut mem).unwrap();
        (mem, sim.env.earth.site().h_m)
    }

    /// The NDJSON writer and serde's derive, which the OpenAPI schema describes, give the same
    /// bytes for every row and event of a flight: the schema is the output.
    #[test]
    fn regress_ndjson_writer_is_the_derived_serialization() {
        #[derive(Serialize)]
        struct Tagged<'a, T: Serialize> {
            r#type: &'static str,
            #[serde(flatten)]
            inner: &'a T,
        }
        #[derive(Serialize)]
        struct Event<'a> {
            #[serde(flatten)]
            head: &'a EventHead,
            #[serde(flatten)]
            row: &'a Row,
        }
        let (mem, site_h) = flown();
        let mut w = ndjson::Ndjson::flight(FlightContext { mask: FieldMask::ALL });
        for s in &mem.rows {
            let row = Row::of(s, site_h);
            let mut out = Vec::new();
            w.row(&mut out, &row);
            let derived = serde_json::to_string(&Tagged { r#type: "row", inner: &row }).unwrap() + "\n";
            assert_eq!(String::from_utf8(out).unwrap(), derived);
        }
        assert!(mem.events.len() >= 5);
        for e in &mem.events {
            let (head, row) = (EventHead::of(&e.kind), Row::of(&e.sample, site_h));
            let mut out = Vec::new();
            w.event(&mut out, &head, &row);
            let ev = Event { head: &head, row: &row };
            let derived = serde_json::to_string(&Tagged { r#type: "event", inner: &ev }).unwrap() + "\n";
            assert_eq!(String::from_utf8(out).unwrap(), derived);
        }
        let sim = crate::examples::flight("hpr54-j").unwrap().build().unwrap();
        let summary = crate::stream::summary(&sim).unwrap();
        let mut out = Vec::new();
        w.summary(&mut out, &summary);
        let derived = serde_json::to_string(&Tagged { r#type: "summary", inner: &summary }).unwrap() + "\n";
        assert_eq!(String::from_utf8(out).unwrap(), derived);
    }

    /// A mask keeps `type` and the named fields, in the row's order whatever the order asked,
    /// with each value's text as the whole row writes it.
    #[test]
    fn regress_mask_keeps_fields_in_row_order() {
        let (mem, site_h) = flown();
        let row = Row::of(&mem.rows[3], site_h);
        let mask = FieldMask::of::<Row>(&["mach".to_string(), "t_s".to_string(), "q_wxyz".to_string()]).unwrap();
        let mut w = ndjson::Ndjson::flight(FlightContext { mask });
        let mut out = Vec::new();
        w.row(&mut out, &row);
        let expect = format!(
            r#"{{"type":"row","t_s":{},"q_wxyz":{},"mach":{}}}"#,
            serde_json::to_string(&row.t_s).unwrap(),
            serde_json::to_string(&row.q_wxyz).unwrap(),
            serde_json::to_string(&row.mach).unwrap()
        ) + "\n";
        assert_eq!(String::from_utf8(out).unwrap(), expect);
        assert_eq!(FieldMask::of::<Row>(&["t_s".into(), "nope".into()]), Err(1));
    }

    /// `Row::FIELDS` lists serde's keys, in order.
    #[test]
    fn regress_fields_are_the_serialized_keys() {
        let (mem, site_h) = flown();
        let v = serde_json::to_string(&Row::of(&mem.rows[0], site_h)).unwrap();
        let keys: Vec<String> = v
            .trim_matches(['{', '}'])
            .split(',')
            .filter_map(|kv| kv.strip_prefix('"').and_then(|k| k.split_once("\":")).map(|(k, _)| k.to_string()))
            .collect();
        assert_eq!(keys, Row::FIELDS);
    }
}
