//! CSV (RFC 4180: a header line, CRLF line ends, fields quoted only where they must be). A
//! flight: one line per row and per event in time order, the first column `event` (empty for
//! a row), then the row's fields (a vector's components as `name[i]`). A sweep: one line per
//! run in index order, `index`, one column per dispersion key (named by the key), the summary's
//! fields, then `error_cause` and `error_message` for a run that failed. Numbers are written as
//! the JSON formats write them (the shortest text that reads back to the same double); an
//! absent value is an empty field. A stream that fails after it started ends with a line
//! `# error: ...`. Streams everything, holds nothing.

use super::record::{json_f64, Cell, FieldMask, Record};
use super::{
    AggregateLine, EventHead, FlightContext, FlightWriter, Landings, ProgressLine, Row, RunOutcome, Summary,
    SweepContext, SweepWriter,
};

const EOL: &[u8] = b"\r\n";

/// Appends a field, quoted if it holds a comma, a quote or a line break (RFC 4180, §2.6–2.7).
fn text_field(out: &mut Vec<u8>, s: &str) {
    if s.contains([',', '"', '\r', '\n']) {
        out.push(b'"');
        out.extend_from_slice(s.replace('"', "\"\"").as_bytes());
        out.push(b'"');
    } else {
        out.extend_from_slice(s.as_bytes());
    }
}

fn number(out: &mut Vec<u8>, x: f64) {
    if x.is_finite() {
        json_f64(out, x);
    }
}

/// Appends a cell's fields, each after a comma.
fn cell_fields(out: &mut Vec<u8>, c: Cell<'_>) {
    match c {
        Cell::F64(x) => {
            out.push(b',');
            number(out, x);
        }
        Cell::OptF64(x) => {
            out.push(b',');
            if let Some(x) = x {
                number(out, x);
            }
        }
        Cell::U64(n) => {
            out.push(b',');
            out.extend_from_slice(n.to_string().as_bytes());
        }
        Cell::Name(s) => {
            out.push(b',');
            out.extend_from_slice(s.as_bytes());
        }
        Cell::F64s(xs) => {
            for x in xs {
                out.push(b',');
                number(out, *x);
            }
        }
        Cell::OptF64s(xs) => {
            for x in xs {
                out.push(b',');
                if let Some(x) = x {
                    number(out, *x);
                }
            }
        }
    }
}

/// Appends the header's column names of a record's kept fields, each after a comma, a
/// vector's components as `name[i]`; `proto` gives the vectors' lengths.
fn header_fields<R: Record>(out: &mut Vec<u8>, proto: &R, mask: FieldMask) {
    proto.cells(|i, c| {
        if !mask.has(i) {
            return;
        }
        let name = R::FIELDS[i];
        let n = match c {
            Cell::F64s(xs) => Some(xs.len()),
            Cell::OptF64s(xs) => Some(xs.len()),
            _ => None,
        };
        match n {
            None => {
                out.push(b',');
                out.extend_from_slice(name.as_bytes());
            }
            Some(n) => {
                for k in 0..n {
                    out.push(b',');
                    out.extend_from_slice(format!("{name}[{k}]").as_bytes());
                }
            }
        }
    });
}

fn record_fields<R: Record>(out: &mut Vec<u8>, r: &R, mask: FieldMask) {
    r.cells(|i, c| {
        if mask.has(i) {
            cell_fields(out, c);
        }
    });
}

/// The CSV writer (flight or sweep).
pub struct Csv {
    mask: FieldMask,
    header: bool,
    sweep: Option<SweepContext>,
}

impl Csv {
    /// A flight's writer.
    pub fn flight(ctx: FlightContext) -> Self {
        Csv { mask: ctx.mask, header: false, sweep: None }
    }
    /// A sweep's writer.
    pub fn sweep(ctx: SweepContext) -> Self {
        Csv { mask: FieldMask::ALL, header: false, sweep: Some(ctx) }
    }

    fn flight_header(&mut self, out: &mut Vec<u8>, row: &Row) {
        if !self.header {
            self.header = true;
            out.extend_from_slice(b"event");
            header_fields(out, row, self.mask);
            out.extend_from_slice(EOL);
        }
    }

    fn sweep_header(&mut self, out: &mut Vec<u8>) {
        if self.header {
            return;
        }
        self.header = true;
        let ctx = self.sweep.as_ref().expect("a sweep's writer");
        out.extend_from_slice(b"index");
        for k in &ctx.keys {
            out.push(b',');
            text_field(out, k);
        }
        header_fields(out, &Summary::prototype(ctx.parachutes), FieldMask::ALL);
        out.extend_from_slice(b",error_cause,error_message");
        out.extend_from_slice(EOL);
    }
}

fn error_tail(out: &mut Vec<u8>, message: &str) {
    out.extend_from_slice(b"# error: ");
    out.extend_from_slice(message.replace(['\r', '\n'], " ").as_bytes());
    out.extend_from_slice(EOL);
}

impl FlightWriter for Csv {
    fn event(&mut self, out: &mut Vec<u8>, head: &EventHead, row: &Row) {
        self.flight_header(out, row);
        out.extend_from_slice(head.event.name().as_bytes());
        record_fields(out, row, self.mask);
        out.extend_from_slice(EOL);
    }
    fn row(&mut self, out: &mut Vec<u8>, row: &Row) {
        self.flight_header(out, row);
        record_fields(out, row, self.mask);
        out.extend_from_slice(EOL);
    }
    fn summary(&mut self, _out: &mut Vec<u8>, _summary: &Summary, _verdict: Option<&super::Verdict>) {}
    fn error(&mut self, out: &mut Vec<u8>, message: &str) {
        error_tail(out, message);
    }
}

impl SweepWriter for Csv {
    fn run(&mut self, out: &mut Vec<u8>, run: &RunOutcome) {
        self.sweep_header(out);
        let ctx = self.sweep.as_ref().expect("a sweep's writer");
        out.extend_from_slice(run.index.to_string().as_bytes());
        for k in &ctx.keys {
            out.push(b',');
            if let Some(v) = run.sampled.get(k) {
                number(out, *v);
            }
        }
        match &run.result {
            Ok(s) => {
                record_fields(out, s, FieldMask::ALL);
                out.extend_from_slice(b",,");
            }
            Err(e) => {
                let blank = Summary::prototype(ctx.parachutes);
                blank.cells(|_, c| {
                    let n = match c {
                        Cell::F64s(xs) => xs.len(),
                        Cell::OptF64s(xs) => xs.len(),
                        _ => 1,
                    };
                    out.extend(std::iter::repeat_n(b',', n));
                });
                out.push(b',');
                out.extend_from_slice(e.cause.as_bytes());
                out.push(b',');
                text_field(out, &e.message);
            }
        }
        out.extend_from_slice(EOL);
    }
    fn progress(&mut self, _out: &mut Vec<u8>, _progress: &ProgressLine) {}
    fn aggregate(&mut self, out: &mut Vec<u8>, _aggregate: &AggregateLine, _landings: Landings<'_>) {
        self.sweep_header(out);
    }
    fn error(&mut self, out: &mut Vec<u8>, message: &str) {
        self.sweep_header(out);
        error_tail(out, message);
    }
}
