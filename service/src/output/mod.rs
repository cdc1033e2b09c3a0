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

mod csv;
mod geojson;
mod kml;
pub mod model;
mod ndjson;
mod plot;
pub mod record;
mod svg;
pub mod sweep;
pub mod units;

pub use model::{EventDetail, EventHead, EventName, Phase, Row, Summary, Termination};
pub use ndjson::error_line as ndjson_error_line;
pub use record::{FieldMask, Record};
pub use sweep::{
    AggregateLine, Ellipse, Failed, Fraction, KeepOutFraction, KeepOutVerdict, Landing, LimitsAggregate, ProgressLine,
    RunFailure, RunOutcome, Stats, Verdict,
};

use std::sync::Arc;

use serde::{Deserialize, Serialize};

use crate::limits::Zones;

/// How a flight or a sweep is written.
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq, utoipa::ToSchema, clap::ValueEnum)]
#[serde(rename_all = "snake_case")]
pub enum Format {
    /// Newline-delimited JSON, a line per event, row, run, progress step and summary.
    #[default]
    Ndjson,
    /// Comma-separated values (RFC 4180) with a header: a flight's rows and events, or one line
    /// per run of a sweep.
    Csv,
    /// A GeoJSON FeatureCollection (RFC 7946): the pad, the track or each run's landing and
    /// apogee, the landing ellipses and the site's limits.
    Geojson,
    /// KML 2.2 for Google Earth: the same as GeoJSON, heights absolute (above sea level).
    Kml,
    /// An SVG picture: height, speed and acceleration against time for a flight; the landing
    /// scatter with its ellipses for a sweep.
    Svg,
}

impl Format {
    /// The registered media type of the format.
    pub fn content_type(self) -> &'static str {
        match self {
            // Not IANA-registered; the de facto type of the NDJSON specification (ndjson.org).
            Format::Ndjson => "application/x-ndjson",
            // RFC 4180 §3 (text/csv, with the header line present).
            Format::Csv => "text/csv; charset=utf-8; header=present",
            // RFC 7946 §12.
            Format::Geojson => "application/geo+json",
            // IANA media types: registered by Google for KML 2.2 (OGC 07-147r2).
            Format::Kml => "application/vnd.google-earth.kml+xml",
            // SVG 1.1, Appendix P (image/svg+xml, registered with IANA).
            Format::Svg => "image/svg+xml",
        }
    }

    /// The file name extension of the format.
    pub fn extension(self) -> &'static str {
        match self {
            Format::Ndjson => "ndjson",
            Format::Csv => "csv",
            Format::Geojson => "geojson",
            Format::Kml => "kml",
            Format::Svg => "svg",
        }
    }

    /// The writer of a flight in this format; with limits in the context, its summary comes
    /// with the flight's verdict.
    pub fn flight_writer(self, ctx: FlightContext) -> Box<dyn FlightWriter> {
        let zones = ctx.zones.clone();
        let inner: Box<dyn FlightWriter> = match self {
            Format::Ndjson => Box::new(ndjson::Ndjson::flight(ctx)),
            Format::Csv => Box::new(csv::Csv::flight(ctx)),
            Format::Geojson => Box::new(geojson::GeoJson::flight(ctx)),
            Format::Kml => Box::new(kml::Kml::flight(ctx)),
            Format::Svg => Box::new(svg::FlightSvg::new(ctx)),
        };
        match zones {
            Some(zones) => Box::new(Judged { inner, zones }),
            None => inner,
        }
    }

    /// The writer of a sweep in this format.
    pub fn sweep_writer(self, ctx: SweepContext) -> Box<dyn SweepWriter> {
        match self {
            Format::Ndjson => Box::new(ndjson::Ndjson::sweep()),
            Format::Csv => Box::new(csv::Csv::sweep(ctx)),
            Format::Geojson => Box::new(geojson::GeoJson::sweep(ctx)),
            Format::Kml => Box::new(kml::Kml::sweep(ctx)),
            Format::Svg => Box::new(svg::SweepSvg::new(ctx)),
        }
    }
}

/// The units numbers are shown in to people: SI on the wire always; the CLI's summary and the
/// SVG plots may show feet (US waivers are in feet).
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq, utoipa::ToSchema, clap::ValueEnum)]
#[serde(rename_all = "snake_case")]
pub enum Units {
    /// Metres, m/s, m/s².
    #[default]
    Si,
    /// Feet, ft/s, ft/s² (1 ft = 0.3048 m exactly).
    Imperial,
}

/// The launch site, where the writers put the pad and from which they place everything else.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Site {
    /// Geodetic latitude (WGS84), degrees.
    pub latitude_deg: f64,
    /// Longitude, degrees east.
    pub longitude_deg: f64,
    /// Height above the WGS84 ellipsoid, m.
    pub ellipsoidal_height_m: f64,
    /// Height of sea level (the geoid) above the ellipsoid, m.
    pub geoid_undulation_m: f64,
}

impl Site {
    /// The site of an Earth.
    pub fn of(earth: &hpr_engine::earth::Earth) -> Self {
        let g = earth.site();
        Site {
            latitude_deg: g.lat_rad.to_degrees(),
            longitude_deg: g.lon_rad.to_degrees(),
            ellipsoidal_height_m: g.h_m,
            geoid_undulation_m: earth.geoid_undulation_m(),
        }
    }
    /// The pad's height above sea level, m.
    pub fn elevation_m(&self) -> f64 {
        self.ellipsoidal_height_m - self.geoid_undulation_m
    }
}

/// Hands the flight's verdict against the site's limits to the format's writer with the
/// summary.
struct Judged {
    inner: Box<dyn FlightWriter>,
    zones: Arc<Zones>,
}

impl FlightWriter for Judged {
    fn event(&mut self, out: &mut Vec<u8>, head: &EventHead, row: &Row) {
        self.inner.event(out, head, row)
    }
    fn row(&mut self, out: &mut Vec<u8>, row: &Row) {
        self.inner.row(out, row)
    }
    fn summary(&mut self, out: &mut Vec<u8>, summary: &Summary, _verdict: Option<&Verdict>) {
        let v = self.zones.verdict(summary);
        self.inner.summary(out, summary, Some(&v))
    }
    fn error(&mut self, out: &mut Vec<u8>, message: &str) {
        self.inner.error(out, message)
    }
}

/// What a flight's writer knows before the flight starts.
#[derive(Clone, Debug)]
pub struct FlightContext {
    /// The row fields to write (formats that write rows).
    pub mask: FieldMask,
    /// Units of the plots.
    pub units: Units,
    /// The launch site.
    pub site: Site,
    /// The parachutes' names, in the flight's order.
    pub parachutes: Vec<String>,
    /// The site's limits, if the request gives them.
    pub zones: Option<Arc<Zones>>,
}

impl FlightContext {
    /// The context of a simulation, every row field, SI.
    pub fn of(sim: &hpr_engine::sim::Simulation) -> Self {
        FlightContext {
            mask: FieldMask::ALL,
            units: Units::Si,
            site: Site::of(&sim.env.earth),
            parachutes: sim.parachutes.iter().map(|p| p.name.clone()).collect(),
            zones: None,
        }
    }
}

/// What a sweep's writer knows before the first run.
#[derive(Clone, Debug)]
pub struct SweepContext {
    /// Units of the plots.
    pub units: Units,
    /// The launch site.
    pub site: Site,
    /// The dispersion's keys, in the order of each run's `sampled`.
    pub keys: Vec<String>,
    /// How many parachutes each run's flight has.
    pub parachutes: usize,
    /// The site's limits and their outlines ([east, north] m and [lon, lat] degrees per ring),
    /// if the request gives them.
    pub zones: Option<(Arc<Zones>, Outlines)>,
    /// The flight's Earth, to draw circles around the pad on the maps.
    pub earth: Option<hpr_engine::earth::Earth>,
}

/// The outlines of a site's limits, for the maps and the picture: each ring as [east, north]
/// metres and [lon, lat] degrees.
#[derive(Clone, Debug, Default)]
pub struct Outlines {
    /// The waiver's rings.
    pub waiver: Vec<crate::limits::Ring>,
    /// Each keep-out area's name and rings.
    pub keep_out: Vec<(String, Vec<crate::limits::Ring>)>,
}

impl Outlines {
    /// The outlines of `zones` on `earth`.
    pub fn of(zones: &Zones, earth: &hpr_engine::earth::Earth) -> Self {
        Outlines {
            waiver: zones.waiver.as_ref().map(|w| w.outline(earth)).unwrap_or_default(),
            keep_out: zones.keep_out.iter().map(|(n, a)| (n.clone(), a.outline(earth))).collect(),
        }
    }
}

/// The landing points of a sweep's runs that landed, in index order, m from the pad: what the
/// formats that draw every landing at the end (SVG) hold, and all they hold.
#[derive(Clone, Copy, Debug)]
pub struct Landings<'a> {
    /// East of the pad, m.
    pub east_m: &'a [f64],
    /// North of the pad, m.
    pub north_m: &'a [f64],
}

/// Writes a flight: events and rows in time order, then the summary or an error.
pub trait FlightWriter: Send {
    /// An event and the sample at its time.
    fn event(&mut self, out: &mut Vec<u8>, head: &EventHead, row: &Row);
    /// A row at the requested interval.
    fn row(&mut self, out: &mut Vec<u8>, row: &Row);
    /// The end of a flight that ran, with its verdict against the site's limits if any.
    fn summary(&mut self, out: &mut Vec<u8>, summary: &Summary, verdict: Option<&Verdict>);
    /// The end of a stream that failed after it started.
    fn error(&mut self, out: &mut Vec<u8>, message: &str);
    /// A design warning (`hpr_engine::stability`): before the first event, or after the event
    /// it is about. It does not stop the flight; a format without a place for it drops it.
    fn warning(&mut self, _out: &mut Vec<u8>, _warning: &hpr_engine::stability::Warning) {}
}

/// Writes a sweep: runs in index order with progress where it falls, then the aggregate or an
/// error.
pub trait SweepWriter: Send {
    /// A run.
    fn run(&mut self, out: &mut Vec<u8>, run: &RunOutcome);
    /// A progress step.
    fn progress(&mut self, out: &mut Vec<u8>, progress: &ProgressLine);
    /// The end of a sweep that ran, with every landing point.
    fn aggregate(&mut self, out: &mut Vec<u8>, aggregate: &AggregateLine, landings: Landings<'_>);
    /// The end of a stream that failed after it started.
    fn error(&mut self, out: &mut Vec<u8>, message: &str);
}

#[cfg(test)]
mod tests {
    use super::*;
    use hpr_engine::recorder::Memory;

    use hpr_engine::sim::Simulation;

    fn flown() -> (Memory, Simulation) {
        let mut sim = crate::examples::flight("hpr54-j").unwrap().build().unwrap();
        sim.settings.rows_every_s = Some(1.0);
        let mut mem = Memory::default();
        sim.run(&mut mem).unwrap();
        (mem, sim)
    }

    fn row(s: &hpr_engine::recorder::Sample, sim: &Simulation) -> Row {
        Row::of(s, sim.env.earth.site().h_m, &sim.vehicle.dry().cg())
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
        let (mem, sim) = flown();
        let mut w = ndjson::Ndjson::flight(FlightContext::of(&sim));
        for s in &mem.rows {
            let row = row(s, &sim);
            let mut out = Vec::new();
            w.row(&mut out, &row);
            let derived = serde_json::to_string(&Tagged { r#type: "row", inner: &row }).unwrap() + "\n";
            assert_eq!(String::from_utf8(out).unwrap(), derived);
        }
        assert!(mem.events.len() >= 5);
        for e in &mem.events {
            let (head, row) = (EventHead::of(&e.kind), row(&e.sample, &sim));
            let mut out = Vec::new();
            w.event(&mut out, &head, &row);
            let ev = Event { head: &head, row: &row };
            let derived = serde_json::to_string(&Tagged { r#type: "event", inner: &ev }).unwrap() + "\n";
            assert_eq!(String::from_utf8(out).unwrap(), derived);
        }
        let sim = crate::examples::flight("hpr54-j").unwrap().build().unwrap();
        let summary = crate::stream::summary(&sim).unwrap();
        let mut out = Vec::new();
        w.summary(&mut out, &summary, None);
        let derived = serde_json::to_string(&Tagged { r#type: "summary", inner: &summary }).unwrap() + "\n";
        assert_eq!(String::from_utf8(out).unwrap(), derived);
    }

    /// A mask keeps `type` and the named fields, in the row's order whatever the order asked,
    /// with each value's text as the whole row writes it.
    #[test]
    fn regress_mask_keeps_fields_in_row_order() {
        let (mem, sim) = flown();
        let row = row(&mem.rows[3], &sim);
        let mask = FieldMask::of::<Row>(&["mach".to_string(), "t_s".to_string(), "q_wxyz".to_string()]).unwrap();
        let mut w = ndjson::Ndjson::flight(FlightContext { mask, ..FlightContext::of(&sim) });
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
        let (mem, sim) = flown();
        let v = serde_json::to_string(&row(&mem.rows[0], &sim)).unwrap();
        let keys: Vec<String> = v
            .trim_matches(['{', '}'])
            .split(',')
            .filter_map(|kv| kv.strip_prefix('"').and_then(|k| k.split_once("\":")).map(|(k, _)| k.to_string()))
            .collect();
        assert_eq!(keys, Row::FIELDS);
    }
}
