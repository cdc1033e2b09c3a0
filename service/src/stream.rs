//! A flight's output as it flies: each event and row goes to the format's writer as the flight
//! reaches it, and the writer's bytes go to a sink at once; the summary (or an error) ends the
//! stream. `hpr fly` and `POST /flights` both write through here, so they give the same bytes.

use std::io::Write;

use hpr_engine::frames::{Body, Vec3};
use hpr_engine::recorder::{Event, Recorder, RecorderStop, Sample};
use hpr_engine::sim::{SimError, Simulation};
use hpr_engine::summary::SummaryRecorder;

use crate::output::{EventHead, FlightWriter, Row, Summary};

/// Hands each event and row to a writer, and the writer's bytes to a sink; a sink error stops
/// the flight.
struct Lines<'w, F: FnMut(Vec<u8>) -> Result<(), String>> {
    writer: &'w mut dyn FlightWriter,
    cancel: &'w dyn Fn() -> Option<String>,
    sink: F,
    site_h_m: f64,
    dry_cg: Vec3<Body>,
    max_rows: u64,
    rows: u64,
    buf: Vec<u8>,
}

impl<F: FnMut(Vec<u8>) -> Result<(), String>> Lines<'_, F> {
    fn flush(&mut self) -> Result<(), RecorderStop> {
        if self.buf.is_empty() {
            return Ok(());
        }
        let chunk = std::mem::take(&mut self.buf);
        (self.sink)(chunk).map_err(|reason| RecorderStop { reason })
    }
}

impl<F: FnMut(Vec<u8>) -> Result<(), String>> Lines<'_, F> {
    fn watch(&self) -> Result<(), RecorderStop> {
        match (self.cancel)() {
            Some(reason) => Err(RecorderStop { reason }),
            None => Ok(()),
        }
    }
}

impl<F: FnMut(Vec<u8>) -> Result<(), String>> Recorder for Lines<'_, F> {
    fn step(&mut self, _s: &Sample) -> Result<(), RecorderStop> {
        self.watch()
    }
    fn row(&mut self, s: &Sample) -> Result<(), RecorderStop> {
        self.watch()?;
        self.rows += 1;
        if self.rows > self.max_rows {
            return Err(RecorderStop { reason: format!("more than {} rows: raise the row interval", self.max_rows) });
        }
        self.writer.row(&mut self.buf, &Row::of(s, self.site_h_m, &self.dry_cg));
        self.flush()
    }
    fn event(&mut self, e: &Event) -> Result<(), RecorderStop> {
        self.watch()?;
        self.writer.event(&mut self.buf, &EventHead::of(&e.kind), &Row::of(&e.sample, self.site_h_m, &self.dry_cg));
        // A slow exit from the rail is warned of after the event (the summary's speed: the
        // centre of dry mass's).
        if e.kind == hpr_engine::recorder::EventKind::RailExit {
            if let Some(w) = hpr_engine::stability::rail_exit_warning(e.sample.velocity_of(&self.dry_cg).norm()) {
                self.writer.warning(&mut self.buf, &w);
            }
        }
        self.flush()
    }
}

/// Flies `sim` (rows every `rows_every_s`, none for None, at most `max_rows`), writing its
/// events and rows through `writer` to `sink` as they come, then the summary, or on failure
/// (`cancel` giving a reason at a step, a row or an event, or the sink refusing) an error
/// that carries the reason. Returns the summary.
pub fn fly<F: FnMut(Vec<u8>) -> Result<(), String>>(
    sim: &Simulation,
    rows_every_s: Option<f64>,
    max_rows: u64,
    writer: &mut dyn FlightWriter,
    cancel: &dyn Fn() -> Option<String>,
    sink: F,
) -> Result<Summary, SimError> {
    let mut sim = sim.clone();
    sim.settings.rows_every_s = rows_every_s;
    let mut lines = Lines {
        writer,
        cancel,
        sink,
        site_h_m: sim.env.earth.site().h_m,
        dry_cg: sim.vehicle.dry().cg(),
        max_rows,
        rows: 0,
        buf: Vec::new(),
    };
    // The design's warnings go out before the flight's first line.
    for w in sim.design_warnings() {
        lines.writer.warning(&mut lines.buf, &w);
    }
    let result = {
        let mut rec = SummaryRecorder::new(&sim, &mut lines);
        sim.run(&mut rec).map(|out| Summary::from(&rec.finish(&sim, &out)))
    };
    match &result {
        Ok(s) => lines.writer.summary(&mut lines.buf, s, None),
        Err(e) => lines.writer.error(&mut lines.buf, &format!("flight failed: {e}")),
    }
    // The end goes out even after a failure; a sink that has failed fails again, harmlessly.
    let _ = lines.flush();
    result
}

/// Flies `sim` writing its whole output through `writer` to `out`.
pub fn fly_to<W: Write>(
    sim: &Simulation,
    rows_every_s: Option<f64>,
    max_rows: u64,
    writer: &mut dyn FlightWriter,
    out: &mut W,
) -> Result<Summary, SimError> {
    fly(sim, rows_every_s, max_rows, writer, &|| None, |chunk| {
        out.write_all(&chunk).map_err(|e| format!("output: {e}"))
    })
}

/// The flight's summary alone (no rows, nothing written).
pub fn summary(sim: &Simulation) -> Result<Summary, SimError> {
    let mut sim = sim.clone();
    sim.settings.rows_every_s = None;
    let mut discard = hpr_engine::recorder::Discard;
    let mut rec = SummaryRecorder::new(&sim, &mut discard);
    let out = sim.run(&mut rec)?;
    Ok(Summary::from(&rec.finish(&sim, &out)))
}

/// The NDJSON line that ends a stream after a failure (without the newline), for callers that
/// end a stream outside a writer (the server's shutdown).
pub fn error_line(message: &str) -> String {
    let mut out = Vec::new();
    crate::output::ndjson_error_line(&mut out, message);
    out.pop();
    String::from_utf8(out).expect("json is utf-8")
}
