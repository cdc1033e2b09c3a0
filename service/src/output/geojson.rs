//! GeoJSON (RFC 7946): one FeatureCollection on WGS84, positions [longitude, latitude, height]
//! with the height above the ellipsoid (§4), polygons closed and counterclockwise (§3.1.6).
//! Each feature says what it is in `properties.kind`.
//!
//! A flight: the pad; the track, a LineString through every row and event in time order;
//! each event as a point; the apogee and landing points; and a feature with no geometry that
//! carries the summary. A sweep: the pad; each run's landing (with its index, its draws and a
//! few of its numbers) and apogee as points; the 1σ/2σ/3σ ellipses as polygons; and the
//! aggregate in a member `aggregate` of the collection (a foreign member, §6.1). A stream
//! that fails closes the collection with a member `error`.
//!
//! Streams: rows, events and runs are written as they come. A flight's events (a handful)
//! wait for the end of the track, which must be one feature; a sweep holds nothing.

use super::record::{json_f64, json_members, FieldMask};
use super::{
    AggregateLine, EventHead, FlightContext, FlightWriter, Landings, ProgressLine, Row, RunOutcome, Site, Summary,
    SweepContext, SweepWriter,
};

fn json<T: serde::Serialize + ?Sized>(out: &mut Vec<u8>, v: &T) {
    serde_json::to_writer(&mut *out, v).expect("writing to memory cannot fail");
}

/// Appends `[lon,lat]` or `[lon,lat,h]`.
fn position(out: &mut Vec<u8>, lon: f64, lat: f64, h: Option<f64>) {
    out.push(b'[');
    json_f64(out, lon);
    out.push(b',');
    json_f64(out, lat);
    if let Some(h) = h {
        out.push(b',');
        json_f64(out, h);
    }
    out.push(b']');
}

fn point(out: &mut Vec<u8>, lon: f64, lat: f64, h: Option<f64>) {
    out.extend_from_slice(br#""geometry":{"type":"Point","coordinates":"#);
    position(out, lon, lat, h);
    out.extend_from_slice(b"}}");
}

fn open(out: &mut Vec<u8>, site: &Site) {
    out.extend_from_slice(br#"{"type":"FeatureCollection","features":["#);
    out.extend_from_slice(b"\n");
    out.extend_from_slice(br#"{"type":"Feature","properties":{"kind":"pad","elevation_m":"#);
    json_f64(out, site.elevation_m());
    out.extend_from_slice(b"},");
    point(out, site.longitude_deg, site.latitude_deg, Some(site.ellipsoidal_height_m));
}

/// Writes an `error` member and closes the collection.
fn close_with_error(out: &mut Vec<u8>, message: &str) {
    out.extend_from_slice(b"\n],\"error\":");
    json(out, message);
    out.extend_from_slice(b"}\n");
}

/// A Polygon feature of the rings' [lon, lat] outlines (none: nothing written).
fn polygon_feature(out: &mut Vec<u8>, props: &str, rings: &[crate::limits::Ring]) {
    if rings.is_empty() {
        return;
    }
    out.extend_from_slice(b",\n{\"type\":\"Feature\",\"properties\":{");
    out.extend_from_slice(props.as_bytes());
    out.extend_from_slice(br#"},"geometry":{"type":"Polygon","coordinates":["#);
    for (k, (_, ll)) in rings.iter().enumerate() {
        if k > 0 {
            out.push(b',');
        }
        out.push(b'[');
        for (j, p) in ll.iter().enumerate() {
            if j > 0 {
                out.push(b',');
            }
            position(out, p[0], p[1], None);
        }
        out.push(b']');
    }
    out.extend_from_slice(b"]}}");
}

/// A circle of `radius_m` around the pad as a closed counterclockwise ring of [lon, lat].
fn circle_ring(earth: &Option<hpr_engine::earth::Earth>, radius_m: f64) -> Vec<[f64; 2]> {
    let Some(earth) = earth else { return Vec::new() };
    let area = crate::limits::Area::Circle { center_en_m: [0.0, 0.0], radius_m };
    area.outline(earth).remove(0).1
}

/// The GeoJSON writer (flight or sweep).
pub struct GeoJson {
    site: Site,
    zones: Option<(std::sync::Arc<crate::limits::Zones>, super::Outlines)>,
    earth_site: Option<hpr_engine::earth::Earth>,
    opened: bool,
    /// A flight's track: None before the first position; the first position's bytes while it
    /// is the only one (a LineString needs two); then empty, the feature open.
    pending: Option<Vec<u8>>,
    track_open: bool,
    /// A flight's events, written after the track.
    events: Vec<(EventHead, [f64; 4])>,
}

impl GeoJson {
    /// A flight's writer.
    pub fn flight(ctx: FlightContext) -> Self {
        Self::new(ctx.site, None, None)
    }
    /// A sweep's writer.
    pub fn sweep(ctx: SweepContext) -> Self {
        Self::new(ctx.site, ctx.zones, ctx.earth)
    }
    fn new(
        site: Site,
        zones: Option<(std::sync::Arc<crate::limits::Zones>, super::Outlines)>,
        earth_site: Option<hpr_engine::earth::Earth>,
    ) -> Self {
        GeoJson { site, zones, earth_site, opened: false, pending: None, track_open: false, events: Vec::new() }
    }

    fn ensure_open(&mut self, out: &mut Vec<u8>) {
        if !self.opened {
            self.opened = true;
            open(out, &self.site);
        }
    }

    fn track_point(&mut self, out: &mut Vec<u8>, r: &Row) {
        self.ensure_open(out);
        let mut p = Vec::with_capacity(64);
        position(&mut p, r.longitude_deg, r.latitude_deg, Some(r.height_agl_m + self.site.ellipsoidal_height_m));
        match self.pending.take() {
            None => self.pending = Some(p),
            Some(first) if !self.track_open => {
                self.track_open = true;
                out.extend_from_slice(b",\n");
                out.extend_from_slice(
                    br#"{"type":"Feature","properties":{"kind":"track"},"geometry":{"type":"LineString","coordinates":["#,
                );
                out.extend_from_slice(&first);
                out.push(b',');
                out.extend_from_slice(&p);
                self.pending = Some(Vec::new());
            }
            Some(_) => {
                out.push(b',');
                out.extend_from_slice(&p);
                self.pending = Some(Vec::new());
            }
        }
    }

    /// Closes the track and writes the events after it.
    fn end_track(&mut self, out: &mut Vec<u8>) {
        self.ensure_open(out);
        if self.track_open {
            self.track_open = false;
            out.extend_from_slice(b"]}}");
        }
        for (head, [lon, lat, h, t]) in std::mem::take(&mut self.events) {
            out.extend_from_slice(b",\n");
            out.extend_from_slice(br#"{"type":"Feature","properties":{"kind":"event","event":""#);
            out.extend_from_slice(head.event.name().as_bytes());
            out.push(b'"');
            if let Some(d) = &head.detail {
                out.extend_from_slice(br#","detail":"#);
                json(out, d);
            }
            out.extend_from_slice(br#","t_s":"#);
            json_f64(out, t);
            out.extend_from_slice(b"},");
            point(out, lon, lat, Some(h));
        }
    }
}

impl FlightWriter for GeoJson {
    fn event(&mut self, out: &mut Vec<u8>, head: &EventHead, row: &Row) {
        self.track_point(out, row);
        let h = row.height_agl_m + self.site.ellipsoidal_height_m;
        self.events.push((head.clone(), [row.longitude_deg, row.latitude_deg, h, row.t_s]));
    }
    fn row(&mut self, out: &mut Vec<u8>, row: &Row) {
        self.track_point(out, row);
    }
    fn summary(&mut self, out: &mut Vec<u8>, s: &Summary, verdict: Option<&super::Verdict>) {
        self.end_track(out);
        let h0 = self.site.ellipsoidal_height_m;
        if let (Some(lat), Some(lon), Some(h)) = (s.apogee_latitude_deg, s.apogee_longitude_deg, s.apogee_agl_m) {
            out.extend_from_slice(b",\n");
            out.extend_from_slice(br#"{"type":"Feature","properties":{"kind":"apogee","apogee_agl_m":"#);
            json_f64(out, h);
            out.extend_from_slice(b"},");
            point(out, lon, lat, Some(h + h0));
        }
        if let (Some(lat), Some(lon)) = (s.landing_latitude_deg, s.landing_longitude_deg) {
            out.extend_from_slice(b",\n");
            out.extend_from_slice(br#"{"type":"Feature","properties":{"kind":"landing","impact_speed_m_s":"#);
            json(out, &s.impact_speed_m_s);
            out.extend_from_slice(b"},");
            point(out, lon, lat, Some(h0));
        }
        out.extend_from_slice(b",\n");
        out.extend_from_slice(br#"{"type":"Feature","properties":{"kind":"summary""#);
        json_members(out, s, FieldMask::ALL, false);
        if let Some(v) = verdict {
            out.extend_from_slice(br#","limits":"#);
            json(out, v);
        }
        out.extend_from_slice(b"},\"geometry\":null}\n]}\n");
    }
    fn error(&mut self, out: &mut Vec<u8>, message: &str) {
        self.end_track(out);
        close_with_error(out, message);
    }
}

impl SweepWriter for GeoJson {
    fn run(&mut self, out: &mut Vec<u8>, run: &RunOutcome) {
        self.ensure_open(out);
        let Ok(s) = &run.result else { return };
        let h0 = self.site.ellipsoidal_height_m;
        if let (Some(lat), Some(lon)) = (s.landing_latitude_deg, s.landing_longitude_deg) {
            out.extend_from_slice(b",\n");
            out.extend_from_slice(br#"{"type":"Feature","properties":{"kind":"landing","run":"#);
            json(out, &run.index);
            out.extend_from_slice(br#","east_m":"#);
            json(out, &s.landing_east_m);
            out.extend_from_slice(br#","north_m":"#);
            json(out, &s.landing_north_m);
            out.extend_from_slice(br#","impact_speed_m_s":"#);
            json(out, &s.impact_speed_m_s);
            out.extend_from_slice(br#","apogee_agl_m":"#);
            json(out, &s.apogee_agl_m);
            out.extend_from_slice(br#","sampled":"#);
            json(out, &run.sampled);
            if let Some(v) = &run.verdict {
                out.extend_from_slice(br#","limits":"#);
                json(out, v);
            }
            out.extend_from_slice(b"},");
            point(out, lon, lat, Some(h0));
        }
        if let (Some(lat), Some(lon), Some(h)) = (s.apogee_latitude_deg, s.apogee_longitude_deg, s.apogee_agl_m) {
            out.extend_from_slice(b",\n");
            out.extend_from_slice(br#"{"type":"Feature","properties":{"kind":"apogee","run":"#);
            json(out, &run.index);
            out.extend_from_slice(br#","apogee_agl_m":"#);
            json_f64(out, h);
            out.extend_from_slice(b"},");
            point(out, lon, lat, Some(h + h0));
        }
    }
    fn progress(&mut self, _out: &mut Vec<u8>, _progress: &ProgressLine) {}
    fn aggregate(&mut self, out: &mut Vec<u8>, a: &AggregateLine, _landings: Landings<'_>) {
        self.ensure_open(out);
        for el in &a.landing.ellipses {
            out.extend_from_slice(b",\n");
            out.extend_from_slice(br#"{"type":"Feature","properties":{"kind":"ellipse","sigma":"#);
            json(out, &el.sigma);
            out.extend_from_slice(br#","probability":"#);
            json_f64(out, el.probability);
            out.extend_from_slice(br#","semi_major_m":"#);
            json_f64(out, el.semi_major_m);
            out.extend_from_slice(br#","semi_minor_m":"#);
            json_f64(out, el.semi_minor_m);
            out.extend_from_slice(br#","major_axis_bearing_deg":"#);
            json_f64(out, el.major_axis_bearing_deg);
            out.extend_from_slice(br#"},"geometry":{"type":"Polygon","coordinates":[["#);
            for (k, p) in el.lon_lat_deg.iter().enumerate() {
                if k > 0 {
                    out.push(b',');
                }
                position(out, p[0], p[1], None);
            }
            out.extend_from_slice(b"]]}}");
        }
        if let Some((_, outlines)) = &self.zones {
            polygon_feature(out, r#""kind":"waiver""#, &outlines.waiver);
            for (name, rings) in &outlines.keep_out {
                let mut props = br#""kind":"keep_out","name":"#.to_vec();
                json(&mut props, name);
                polygon_feature(out, std::str::from_utf8(&props).expect("json is utf-8"), rings);
            }
        }
        if let Some(r) = a.landing.pad_circle_99_m {
            let ring = circle_ring(&self.earth_site, r);
            let mut props = br#""kind":"pad_circle_99","radius_m":"#.to_vec();
            json_f64(&mut props, r);
            polygon_feature(out, std::str::from_utf8(&props).expect("json is utf-8"), &[(Vec::new(), ring)]);
        }
        out.extend_from_slice(b"\n],\"aggregate\":");
        json(out, a);
        out.extend_from_slice(b"}\n");
    }
    fn error(&mut self, out: &mut Vec<u8>, message: &str) {
        self.ensure_open(out);
        close_with_error(out, message);
    }
}
