//! NDJSON: one JSON object a line, each with its `type`. A flight's `event` and `row` lines go
//! out as the flight reaches them and its `summary` comes last; a sweep's `run` lines in index
//! order with `progress` lines where they fall, and its `aggregate` last. Streams everything,
//! holds nothing.

use super::record::{json_members, FieldMask};
use super::{
    AggregateLine, EventHead, FlightContext, FlightWriter, Landings, ProgressLine, Row, RunOutcome, Summary,
    SweepWriter,
};

/// The NDJSON writer (flight or sweep).
pub struct Ndjson {
    mask: FieldMask,
}

impl Ndjson {
    /// A flight's writer.
    pub fn flight(ctx: FlightContext) -> Self {
        Ndjson { mask: ctx.mask }
    }
    /// A sweep's writer.
    pub fn sweep() -> Self {
        Ndjson { mask: FieldMask::ALL }
    }
}

fn json<T: serde::Serialize + ?Sized>(out: &mut Vec<u8>, v: &T) {
    serde_json::to_writer(&mut *out, v).expect("writing to memory cannot fail");
}

/// The line that ends a stream that failed after it started.
pub fn error_line(out: &mut Vec<u8>, message: &str) {
    out.extend_from_slice(br#"{"type":"error","message":"#);
    json(out, message);
    out.extend_from_slice(b"}\n");
}

impl FlightWriter for Ndjson {
    fn event(&mut self, out: &mut Vec<u8>, head: &EventHead, row: &Row) {
        out.extend_from_slice(br#"{"type":"event","event":""#);
        out.extend_from_slice(head.event.name().as_bytes());
        out.push(b'"');
        if let Some(d) = &head.detail {
            out.extend_from_slice(br#","detail":"#);
            json(out, d);
        }
        // An event's sample keeps every field: the mask is the rows'.
        json_members(out, row, FieldMask::ALL, false);
        out.extend_from_slice(b"}\n");
    }

    fn row(&mut self, out: &mut Vec<u8>, row: &Row) {
        out.extend_from_slice(br#"{"type":"row""#);
        json_members(out, row, self.mask, false);
        out.extend_from_slice(b"}\n");
    }

    fn summary(&mut self, out: &mut Vec<u8>, summary: &Summary, verdict: Option<&super::Verdict>) {
        out.extend_from_slice(br#"{"type":"summary""#);
        json_members(out, summary, FieldMask::ALL, false);
        if let Some(v) = verdict {
            out.extend_from_slice(br#","limits":"#);
            json(out, v);
        }
        out.extend_from_slice(b"}\n");
    }

    fn error(&mut self, out: &mut Vec<u8>, message: &str) {
        error_line(out, message);
    }

    fn warning(&mut self, out: &mut Vec<u8>, warning: &hpr_engine::stability::Warning) {
        #[derive(serde::Serialize)]
        struct Line {
            r#type: &'static str,
            #[serde(flatten)]
            warning: crate::aero::WarningLine,
        }
        json(out, &Line { r#type: "warning", warning: warning.into() });
        out.push(b'\n');
    }
}

impl SweepWriter for Ndjson {
    fn run(&mut self, out: &mut Vec<u8>, run: &RunOutcome) {
        out.extend_from_slice(br#"{"type":"run","index":"#);
        json(out, &run.index);
        out.extend_from_slice(br#","sampled":"#);
        json(out, &run.sampled);
        match &run.result {
            Ok(s) => {
                out.extend_from_slice(br#","summary":{"#);
                json_members(out, s, FieldMask::ALL, true);
                out.push(b'}');
            }
            Err(e) => {
                out.extend_from_slice(br#","error":"#);
                json(out, e);
            }
        }
        if let Some(v) = &run.verdict {
            out.extend_from_slice(br#","limits":"#);
            json(out, v);
        }
        out.extend_from_slice(b"}\n");
    }

    fn progress(&mut self, out: &mut Vec<u8>, progress: &ProgressLine) {
        json(out, progress);
        out.push(b'\n');
    }

    fn aggregate(&mut self, out: &mut Vec<u8>, aggregate: &AggregateLine, _landings: Landings<'_>) {
        json(out, aggregate);
        out.push(b'\n');
    }

    fn error(&mut self, out: &mut Vec<u8>, message: &str) {
        error_line(out, message);
    }
}
