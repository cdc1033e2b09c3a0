//! KML 2.2 (OGC 07-147r2) for Google Earth: a Document in the OGC namespace whose elements come
//! in the schema's order. Heights are `absolute`, that is above sea level: the ellipsoidal
//! height less the site's geoid undulation. Colours are KML's aabbggrr.
//!
//! A flight: the pad, the track as a LineString through every row and event, a folder of the
//! events, and the apogee and landing with the summary's numbers as ExtendedData. A sweep: the
//! pad, a folder with each run's landing, a folder with each run's apogee, the ellipses as
//! polygons on the ground, and a placemark with the aggregate's numbers.
//!
//! Streams the track and the landings. Holds a flight's events (a handful), and a sweep's
//! apogee points (32 bytes a run, 3.2 MB at the server's 100,000-run limit), written after
//! the landings so that each kind is one folder.

use std::fmt::Write;

use super::plot::esc;
use super::record::{json_cell, Record};
use super::{
    AggregateLine, EventHead, FlightContext, FlightWriter, Landings, ProgressLine, Row, RunOutcome, Site, Summary,
    SweepContext, SweepWriter,
};

fn num(x: f64) -> String {
    let mut b = Vec::new();
    super::record::json_f64(&mut b, x);
    String::from_utf8(b).expect("ascii")
}

/// `lon,lat,alt` (KML's coordinate tuple, §16.9).
fn tuple(out: &mut Vec<u8>, lon: f64, lat: f64, alt: f64) {
    let _ = write!(Bytes(out), "{},{},{}", num(lon), num(lat), num(alt));
}

/// Lets `write!` append to a byte buffer.
struct Bytes<'a>(&'a mut Vec<u8>);
impl std::fmt::Write for Bytes<'_> {
    fn write_str(&mut self, s: &str) -> std::fmt::Result {
        self.0.extend_from_slice(s.as_bytes());
        Ok(())
    }
}

fn open(out: &mut Vec<u8>, name: &str, site: &Site) {
    let _ = write!(
        Bytes(out),
        r##"<?xml version="1.0" encoding="UTF-8"?>
<kml xmlns="http://www.opengis.net/kml/2.2">
<Document>
<name>{}</name>
<Style id="track"><LineStyle><color>ffbf5f1f</color><width>3</width></LineStyle></Style>
<Style id="landing"><IconStyle><color>ffbf5f1f</color><scale>0.5</scale></IconStyle></Style>
<Style id="apogee"><IconStyle><color>ff2b39c0</color><scale>0.5</scale></IconStyle></Style>
<Style id="ellipse1"><LineStyle><color>ff008ad0</color><width>2</width></LineStyle><PolyStyle><fill>0</fill></PolyStyle></Style>
<Style id="ellipse2"><LineStyle><color>ff2b39c0</color><width>2</width></LineStyle><PolyStyle><fill>0</fill></PolyStyle></Style>
<Style id="ellipse3"><LineStyle><color>ffa21f7b</color><width>2</width></LineStyle><PolyStyle><fill>0</fill></PolyStyle></Style>
<Placemark><name>pad</name><description>elevation {} m</description><Point><coordinates>"##,
        esc(name),
        num(site.elevation_m())
    );
    tuple(out, site.longitude_deg, site.latitude_deg, 0.0);
    out.extend_from_slice(b"</coordinates></Point></Placemark>\n");
}

fn close(out: &mut Vec<u8>) {
    out.extend_from_slice(b"</Document>\n</kml>\n");
}

fn error_placemark(out: &mut Vec<u8>, message: &str) {
    let _ =
        writeln!(Bytes(out), "<Placemark><name>error</name><description>{}</description></Placemark>", esc(message));
}

/// A record's fields as ExtendedData (each a Data element whose value is the JSON text).
fn extended_data<R: Record>(out: &mut Vec<u8>, r: &R) {
    out.extend_from_slice(b"<ExtendedData>");
    r.cells(|i, c| {
        let mut v = Vec::new();
        json_cell(&mut v, c);
        let _ = write!(
            Bytes(out),
            r#"<Data name="{}"><value>{}</value></Data>"#,
            R::FIELDS[i],
            esc(std::str::from_utf8(&v).expect("json is utf-8").trim_matches('"'))
        );
    });
    out.extend_from_slice(b"</ExtendedData>");
}

fn placemark_point(
    out: &mut Vec<u8>,
    name: &str,
    description: &str,
    style: Option<&str>,
    pos: (f64, f64, f64),
    absolute: bool,
) {
    let _ = write!(Bytes(out), "<Placemark><name>{}</name>", esc(name));
    if !description.is_empty() {
        let _ = write!(Bytes(out), "<description>{}</description>", esc(description));
    }
    if let Some(s) = style {
        let _ = write!(Bytes(out), "<styleUrl>#{s}</styleUrl>");
    }
    out.extend_from_slice(b"<Point>");
    if absolute {
        out.extend_from_slice(b"<altitudeMode>absolute</altitudeMode>");
    }
    out.extend_from_slice(b"<coordinates>");
    tuple(out, pos.0, pos.1, pos.2);
    out.extend_from_slice(b"</coordinates></Point></Placemark>\n");
}

/// The KML writer (flight or sweep).
pub struct Kml {
    site: Site,
    parachutes: Vec<String>,
    opened: bool,
    /// As in the GeoJSON writer: the first track position until a second comes.
    pending: Option<Vec<u8>>,
    track_open: bool,
    events: Vec<(String, f64, (f64, f64, f64))>,
    landings_open: bool,
    apogees: Vec<(u64, [f64; 3])>,
    zones: Option<(std::sync::Arc<crate::limits::Zones>, super::Outlines)>,
    earth: Option<hpr_engine::earth::Earth>,
}

impl Kml {
    /// A flight's writer.
    pub fn flight(ctx: FlightContext) -> Self {
        Self::new(ctx.site, ctx.parachutes)
    }
    /// A sweep's writer.
    pub fn sweep(ctx: SweepContext) -> Self {
        Kml { zones: ctx.zones, earth: ctx.earth, ..Self::new(ctx.site, Vec::new()) }
    }
    fn new(site: Site, parachutes: Vec<String>) -> Self {
        Kml {
            site,
            parachutes,
            opened: false,
            pending: None,
            track_open: false,
            events: Vec::new(),
            landings_open: false,
            apogees: Vec::new(),
            zones: None,
            earth: None,
        }
    }

    fn ensure_open(&mut self, out: &mut Vec<u8>, name: &str) {
        if !self.opened {
            self.opened = true;
            open(out, name, &self.site);
        }
    }

    /// Height above sea level of a height above the pad.
    fn alt(&self, agl_m: f64) -> f64 {
        agl_m + self.site.elevation_m()
    }

    fn track_point(&mut self, out: &mut Vec<u8>, r: &Row) {
        self.ensure_open(out, "hpr flight");
        let mut p = Vec::with_capacity(64);
        tuple(&mut p, r.longitude_deg, r.latitude_deg, self.alt(r.height_agl_m));
        match self.pending.take() {
            None => self.pending = Some(p),
            Some(first) if !self.track_open => {
                self.track_open = true;
                out.extend_from_slice(
                    b"<Placemark><name>track</name><styleUrl>#track</styleUrl><LineString><altitudeMode>absolute</altitudeMode><coordinates>\n",
                );
                out.extend_from_slice(&first);
                out.push(b'\n');
                out.extend_from_slice(&p);
                out.push(b'\n');
                self.pending = Some(Vec::new());
            }
            Some(_) => {
                out.extend_from_slice(&p);
                out.push(b'\n');
                self.pending = Some(Vec::new());
            }
        }
    }

    fn end_track(&mut self, out: &mut Vec<u8>) {
        self.ensure_open(out, "hpr flight");
        if self.track_open {
            self.track_open = false;
            out.extend_from_slice(b"</coordinates></LineString></Placemark>\n");
        }
        if !self.events.is_empty() {
            out.extend_from_slice(b"<Folder><name>events</name>\n");
            for (name, t, pos) in std::mem::take(&mut self.events) {
                placemark_point(out, &name, &format!("t = {t:.3} s"), None, pos, true);
            }
            out.extend_from_slice(b"</Folder>\n");
        }
    }

    fn end_landings(&mut self, out: &mut Vec<u8>) {
        self.ensure_open(out, "hpr sweep");
        if self.landings_open {
            self.landings_open = false;
            out.extend_from_slice(b"</Folder>\n");
        }
    }
}

impl FlightWriter for Kml {
    fn event(&mut self, out: &mut Vec<u8>, head: &EventHead, row: &Row) {
        self.track_point(out, row);
        let name = match &head.detail {
            Some(super::EventDetail::Parachute { parachute }) => {
                format!("{} {}", head.event.name(), self.parachutes.get(*parachute).map_or("parachute", String::as_str))
            }
            Some(super::EventDetail::User { name }) => format!("user: {name}"),
            _ => head.event.name().to_string(),
        };
        let pos = (row.longitude_deg, row.latitude_deg, self.alt(row.height_agl_m));
        self.events.push((name, row.t_s, pos));
    }
    fn row(&mut self, out: &mut Vec<u8>, row: &Row) {
        self.track_point(out, row);
    }
    fn summary(&mut self, out: &mut Vec<u8>, s: &Summary, verdict: Option<&super::Verdict>) {
        self.end_track(out);
        if let (Some(lat), Some(lon), Some(h)) = (s.apogee_latitude_deg, s.apogee_longitude_deg, s.apogee_agl_m) {
            let d = format!("{h:.1} m above the pad at {:.2} s", s.apogee_time_s.unwrap_or(f64::NAN));
            placemark_point(out, "apogee", &d, Some("apogee"), (lon, lat, self.alt(h)), true);
        }
        let verdict = match verdict {
            Some(v) if v.stayed_inside => "; stayed inside the site's limits",
            Some(_) => "; NOT inside the site's limits",
            None => "",
        };
        let _ = write!(
            Bytes(out),
            "<Placemark><name>landing</name><description>{}{verdict}</description>",
            s.termination.name()
        );
        extended_data(out, s);
        if let (Some(lat), Some(lon)) = (s.landing_latitude_deg, s.landing_longitude_deg) {
            out.extend_from_slice(b"<Point><coordinates>");
            tuple(out, lon, lat, 0.0);
            out.extend_from_slice(b"</coordinates></Point>");
        }
        out.extend_from_slice(b"</Placemark>\n");
        close(out);
    }
    fn error(&mut self, out: &mut Vec<u8>, message: &str) {
        self.end_track(out);
        error_placemark(out, message);
        close(out);
    }
}

impl SweepWriter for Kml {
    fn run(&mut self, out: &mut Vec<u8>, run: &RunOutcome) {
        self.ensure_open(out, "hpr sweep");
        let Ok(s) = &run.result else { return };
        if let (Some(lat), Some(lon)) = (s.landing_latitude_deg, s.landing_longitude_deg) {
            if !self.landings_open {
                self.landings_open = true;
                out.extend_from_slice(b"<Folder><name>landings</name>\n");
            }
            let d = format!("apogee {:.1} m", s.apogee_agl_m.unwrap_or(f64::NAN));
            placemark_point(out, &format!("run {}", run.index), &d, Some("landing"), (lon, lat, 0.0), false);
        }
        if let (Some(lat), Some(lon), Some(h)) = (s.apogee_latitude_deg, s.apogee_longitude_deg, s.apogee_agl_m) {
            self.apogees.push((run.index, [lon, lat, self.alt(h)]));
        }
    }
    fn progress(&mut self, _out: &mut Vec<u8>, _progress: &ProgressLine) {}
    fn aggregate(&mut self, out: &mut Vec<u8>, a: &AggregateLine, _landings: Landings<'_>) {
        self.end_landings(out);
        if !self.apogees.is_empty() {
            out.extend_from_slice(b"<Folder><name>apogees</name><visibility>0</visibility>\n");
            for (i, [lon, lat, alt]) in std::mem::take(&mut self.apogees) {
                placemark_point(out, &format!("run {i}"), "", Some("apogee"), (lon, lat, alt), true);
            }
            out.extend_from_slice(b"</Folder>\n");
        }
        if !a.landing.ellipses.is_empty() {
            out.extend_from_slice(b"<Folder><name>landing ellipses</name>\n");
            for el in &a.landing.ellipses {
                let _ = writeln!(
                    Bytes(out),
                    "<Placemark><name>{}σ ({:.1} %)</name><description>semi-axes {:.1} m × {:.1} m, major axis {:.1}° from north</description><styleUrl>#ellipse{}</styleUrl><Polygon><tessellate>1</tessellate><outerBoundaryIs><LinearRing><coordinates>",
                    el.sigma,
                    100.0 * el.probability,
                    el.semi_major_m,
                    el.semi_minor_m,
                    el.major_axis_bearing_deg,
                    el.sigma.clamp(1, 3)
                );
                for p in &el.lon_lat_deg {
                    tuple(out, p[0], p[1], 0.0);
                    out.push(b'\n');
                }
                out.extend_from_slice(b"</coordinates></LinearRing></outerBoundaryIs></Polygon></Placemark>\n");
            }
            out.extend_from_slice(b"</Folder>\n");
        }
        let mut rings: Vec<(String, Vec<[f64; 2]>)> = Vec::new();
        if let Some((_, o)) = &self.zones {
            rings.extend(o.waiver.iter().map(|r| ("waiver".to_string(), r.1.clone())));
            for (name, rs) in &o.keep_out {
                rings.extend(rs.iter().map(|r| (format!("keep-out: {name}"), r.1.clone())));
            }
        }
        if let (Some(r), Some(earth)) = (a.landing.pad_circle_99_m, &self.earth) {
            let area = crate::limits::Area::Circle { center_en_m: [0.0, 0.0], radius_m: r };
            rings.push((format!("99 % of landings within {r:.0} m of the pad"), area.outline(earth).remove(0).1));
        }
        if !rings.is_empty() {
            out.extend_from_slice(b"<Folder><name>limits</name>\n");
            for (name, ring) in rings {
                let _ = write!(
                    Bytes(out),
                    "<Placemark><name>{}</name><styleUrl>#ellipse2</styleUrl><LineString><tessellate>1</tessellate><coordinates>",
                    esc(&name)
                );
                for p in &ring {
                    tuple(out, p[0], p[1], 0.0);
                    out.push(b' ');
                }
                out.extend_from_slice(b"</coordinates></LineString></Placemark>\n");
            }
            out.extend_from_slice(b"</Folder>\n");
        }
        let d = format!(
            "{} runs, {} landed, {} failed; apogee {:.1} ± {:.1} m above the pad",
            a.runs,
            a.landing.count,
            a.failed.total,
            a.apogee_agl_m.mean.unwrap_or(f64::NAN),
            a.apogee_agl_m.std.unwrap_or(f64::NAN)
        );
        let _ =
            writeln!(Bytes(out), "<Placemark><name>summary</name><description>{}</description></Placemark>", esc(&d));
        close(out);
    }
    fn error(&mut self, out: &mut Vec<u8>, message: &str) {
        self.end_landings(out);
        error_placemark(out, message);
        close(out);
    }
}
