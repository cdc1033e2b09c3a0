//! The NDJSON stream of one flight: `{"type":"event",...}` lines as the flight reaches them,
//! `{"type":"row",...}` lines at the requested interval, and a last `{"type":"summary",...}`.
//! `hpr fly` and `POST /flights` both write through here, so they give the same bytes.

use std::io::Write;

use hpr_engine::recorder::{Event, EventKind, Recorder, RecorderStop, Sample};
use hpr_engine::sim::{SimError, Simulation};
use hpr_engine::summary::{Summary, SummaryRecorder};
use serde::Serialize;

/// A row or event's numbers, SI, positions of the centre of mass from the pad in L (east,
/// north, up).
#[derive(Serialize)]
struct SampleOut {
    t_s: f64,
    phase: &'static str,
    east_m: f64,
    north_m: f64,
    up_m: f64,
    height_agl_m: f64,
    latitude_deg: f64,
    longitude_deg: f64,
    v_east_m_s: f64,
    v_north_m_s: f64,
    v_up_m_s: f64,
    speed_m_s: f64,
    q_wxyz: [f64; 4],
    omega_rad_s: [f64; 3],
    alpha_deg: f64,
    mach: f64,
    q_pa: f64,
    thrust_n: f64,
    mass_kg: f64,
    cg_station_m: f64,
    aero_force_body_n: [f64; 3],
}

fn sample_out(s: &Sample, site_h_m: f64) -> SampleOut {
    SampleOut {
        t_s: s.t_s,
        phase: s.phase.name(),
        east_m: s.r_cm.x(),
        north_m: s.r_cm.y(),
        up_m: s.r_cm.z(),
        height_agl_m: s.h_cm_m - site_h_m,
        latitude_deg: s.lat_lon_deg.0,
        longitude_deg: s.lat_lon_deg.1,
        v_east_m_s: s.v_cm.x(),
        v_north_m_s: s.v_cm.y(),
        v_up_m_s: s.v_cm.z(),
        speed_m_s: s.v_cm.norm(),
        q_wxyz: s.q_wxyz,
        omega_rad_s: [s.omega.x(), s.omega.y(), s.omega.z()],
        alpha_deg: s.alpha_rad.to_degrees(),
        mach: s.mach,
        q_pa: s.q_pa,
        thrust_n: s.thrust_n,
        mass_kg: s.mass_kg,
        cg_station_m: s.cg_station_m,
        aero_force_body_n: [s.aero_force.x(), s.aero_force.y(), s.aero_force.z()],
    }
}

#[derive(Serialize)]
struct EventLine<'a> {
    r#type: &'static str,
    event: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    detail: Option<serde_json::Value>,
    #[serde(flatten)]
    sample: SampleOut,
    #[serde(skip)]
    _p: core::marker::PhantomData<&'a ()>,
}

#[derive(Serialize)]
struct RowLine {
    r#type: &'static str,
    #[serde(flatten)]
    sample: SampleOut,
}

/// The summary line.
#[derive(Serialize)]
pub struct SummaryLine<'a> {
    r#type: &'static str,
    #[serde(flatten)]
    summary: &'a Summary,
}

/// The line for an error after the stream has started.
#[derive(Serialize)]
pub struct ErrorLine<'a> {
    r#type: &'static str,
    /// What failed.
    pub message: &'a str,
}

/// Encodes one event as a JSON line (without the newline).
pub fn event_line(e: &Event, site_h_m: f64) -> String {
    let detail = match &e.kind {
        EventKind::Burnout { motor } => Some(serde_json::json!({ "motor": motor })),
        EventKind::ParachuteTrigger { index } | EventKind::ParachuteOpen { index } => {
            Some(serde_json::json!({ "parachute": index }))
        }
        EventKind::User { name } => Some(serde_json::json!({ "name": name })),
        _ => None,
    };
    serde_json::to_string(&EventLine {
        r#type: "event",
        event: e.kind.name(),
        detail,
        sample: sample_out(&e.sample, site_h_m),
        _p: Default::default(),
    })
    .expect("numbers serialize")
}

/// Encodes one row.
pub fn row_line(s: &Sample, site_h_m: f64) -> String {
    serde_json::to_string(&RowLine { r#type: "row", sample: sample_out(s, site_h_m) }).expect("numbers serialize")
}

/// Encodes the summary.
pub fn summary_line(s: &Summary) -> String {
    serde_json::to_string(&SummaryLine { r#type: "summary", summary: s }).expect("numbers serialize")
}

/// Encodes an error line.
pub fn error_line(message: &str) -> String {
    serde_json::to_string(&ErrorLine { r#type: "error", message }).expect("strings serialize")
}

/// Writes each event and row as a line to a sink; a sink error stops the flight.
pub struct LineRecorder<F: FnMut(String) -> Result<(), String>> {
    sink: F,
    site_h_m: f64,
    max_rows: u64,
    rows: u64,
}

impl<F: FnMut(String) -> Result<(), String>> LineRecorder<F> {
    /// Lines go to `sink`; at most `max_rows` rows.
    pub fn new(sim: &Simulation, max_rows: u64, sink: F) -> Self {
        Self { sink, site_h_m: sim.env.earth.site().h_m, max_rows, rows: 0 }
    }
}

impl<F: FnMut(String) -> Result<(), String>> Recorder for LineRecorder<F> {
    fn row(&mut self, s: &Sample) -> Result<(), RecorderStop> {
        self.rows += 1;
        if self.rows > self.max_rows {
            return Err(RecorderStop { reason: format!("more than {} rows: raise the row interval", self.max_rows) });
        }
        (self.sink)(row_line(s, self.site_h_m)).map_err(|reason| RecorderStop { reason })
    }
    fn event(&mut self, e: &Event) -> Result<(), RecorderStop> {
        (self.sink)(event_line(e, self.site_h_m)).map_err(|reason| RecorderStop { reason })
    }
}

/// Flies `sim` (rows every `rows_every_s`, none for None) and returns its summary, sending the
/// event and row lines to `sink` as they come; the summary line is the caller's to write.
pub fn fly<F: FnMut(String) -> Result<(), String>>(
    sim: &Simulation,
    rows_every_s: Option<f64>,
    max_rows: u64,
    sink: F,
) -> Result<Summary, SimError> {
    let mut sim = sim.clone();
    sim.settings.rows_every_s = rows_every_s;
    let mut lines = LineRecorder::new(&sim, max_rows, sink);
    let mut rec = SummaryRecorder::new(&sim, &mut lines);
    let out = sim.run(&mut rec)?;
    Ok(rec.finish(&sim, &out))
}

/// Flies `sim` writing the whole NDJSON stream, summary last, to `out`.
pub fn fly_ndjson<W: Write>(
    sim: &Simulation,
    rows_every_s: Option<f64>,
    max_rows: u64,
    out: &mut W,
) -> Result<Summary, SimError> {
    let summary = fly(sim, rows_every_s, max_rows, |line| {
        out.write_all(line.as_bytes()).and_then(|_| out.write_all(b"\n")).map_err(|e| format!("output: {e}"))
    })?;
    writeln!(out, "{}", summary_line(&summary)).ok();
    Ok(summary)
}
