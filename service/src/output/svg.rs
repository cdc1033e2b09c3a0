//! SVG pictures. A flight: height above the pad, speed and acceleration against time, stacked,
//! with each event marked. A sweep: every landing point seen from above (north up, one scale on
//! both axes), the 1σ/2σ/3σ ellipses, the pad, and the site's limits.
//!
//! A picture is drawn when everything is in, so the writer holds what it draws: a flight's four
//! numbers a row and event (32 bytes; the server's row limit bounds them: 200,000 rows are
//! 6.4 MB), a sweep nothing beyond the landing points the aggregate already keeps (16 bytes a
//! run). Nothing is written before the end.

use std::fmt::Write;

use super::plot::{axis, esc, open, Panel};
use super::units::{factor, label};
use super::{
    AggregateLine, EventHead, EventName, FlightContext, FlightWriter, Landings, ProgressLine, Row, RunOutcome, Summary,
    SweepContext, SweepWriter, Units,
};

const WIDTH: f64 = 960.0;
const LEFT: f64 = 78.0;
const RIGHT: f64 = 24.0;

/// A flight's three plots.
pub struct FlightSvg {
    ctx: FlightContext,
    /// (t, height, speed, acceleration), SI.
    points: Vec<[f64; 4]>,
    /// (t, label) of each event.
    events: Vec<(f64, String)>,
}

impl FlightSvg {
    /// A writer for a flight.
    pub fn new(ctx: FlightContext) -> Self {
        FlightSvg { ctx, points: Vec::new(), events: Vec::new() }
    }

    fn push(&mut self, r: &Row) {
        self.points.push([r.t_s, r.height_agl_m, r.speed_m_s, r.accel_m_s2]);
    }

    fn draw(&self, out: &mut Vec<u8>, headline: &str, error: Option<&str>) {
        let units = self.ctx.units;
        let k = factor(units);
        let (top, panel_h, gap) = (64.0, 220.0, 62.0);
        let height = top + 3.0 * (panel_h + gap);
        let mut svg = String::with_capacity(64 * self.points.len() + 4096);
        open(&mut svg, WIDTH, height, "hpr flight");
        let _ = write!(svg, r#"<text x="{LEFT}" y="24" class="head">{}</text>"#, esc(headline));
        if let Some(e) = error {
            let _ = write!(svg, r##"<text x="{LEFT}" y="44" fill="#b00">error: {}</text>"##, esc(e));
        }
        let t_max = self.points.iter().map(|p| p[0]).fold(0.0, f64::max);
        let (x0, x1, xstep) = axis(0.0, t_max.max(1e-3), 10);
        let series = [
            (1, "height above the pad", "m", "#1f5fbf"),
            (2, "speed", "m_s", "#2a8a3a"),
            (3, "acceleration", "m_s2", "#b35a00"),
        ];
        for (row, (col, what, unit, colour)) in series.iter().enumerate() {
            let t = top + row as f64 * (panel_h + gap);
            let (lo, hi) = self
                .points
                .iter()
                .map(|p| p[*col] * k)
                .fold((0.0f64, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)));
            let (y0, y1, ystep) = axis(lo, if hi.is_finite() { hi } else { 1.0 }, 6);
            let panel = Panel { rect: (LEFT, t, WIDTH - LEFT - RIGHT, panel_h), x: (x0, x1), y: (y0, y1) };
            panel.axes(&mut svg, xstep, ystep, "time, s", &format!("{what}, {}", label(unit, units)));
            // Labels closer than a line's height step right, so that a burst of events (liftoff,
            // rail exit, burnout) stays readable.
            let mut last_label = f64::NEG_INFINITY;
            for (te, name) in &self.events {
                let x = panel.px(*te);
                let lx = (x - 3.0).max(last_label + 11.0);
                last_label = lx;
                let _ = write!(
                    svg,
                    r##"<line x1="{x:.1}" y1="{t:.1}" x2="{x:.1}" y2="{:.1}" stroke="#c44" stroke-dasharray="3 3"/>"##,
                    t + panel_h
                );
                if row == 0 {
                    let _ = write!(
                        svg,
                        r#"<text transform="translate({lx:.1} {:.1}) rotate(-90)" class="ev">{}</text>"#,
                        t + panel_h - 4.0,
                        esc(name)
                    );
                }
            }
            panel.polyline(
                &mut svg,
                self.points.iter().map(|p| (p[0], p[*col] * k)),
                &format!(r#"stroke="{colour}" stroke-width="1.6" class="series""#),
            );
        }
        svg.push_str("</svg>\n");
        out.extend_from_slice(svg.as_bytes());
    }
}

fn event_label(head: &EventHead, parachutes: &[String]) -> String {
    match (&head.event, &head.detail) {
        (EventName::ParachuteOpen, Some(super::EventDetail::Parachute { parachute })) => {
            format!("{} open", parachutes.get(*parachute).map_or("parachute", String::as_str))
        }
        (EventName::User, Some(super::EventDetail::User { name })) => name.clone(),
        (e, _) => e.name().replace('_', " "),
    }
}

fn length(x: Option<f64>, units: Units) -> String {
    match x {
        Some(x) => format!("{:.0} {}", x * factor(units), label("m", units)),
        None => "none".into(),
    }
}

impl FlightWriter for FlightSvg {
    fn event(&mut self, _out: &mut Vec<u8>, head: &EventHead, row: &Row) {
        self.push(row);
        // Triggers come with their opening a lag later: the opening is the one worth marking.
        if head.event != EventName::ParachuteTrigger {
            self.events.push((row.t_s, event_label(head, &self.ctx.parachutes)));
        }
    }
    fn row(&mut self, _out: &mut Vec<u8>, row: &Row) {
        self.push(row);
    }
    fn summary(&mut self, out: &mut Vec<u8>, s: &Summary, verdict: Option<&super::Verdict>) {
        let u = self.ctx.units;
        let judged = match verdict {
            Some(v) if v.stayed_inside => "; stayed inside the limits",
            Some(_) => "; NOT inside the limits",
            None => "",
        };
        let headline = format!(
            "apogee {} above the pad at {:.1} s; max speed {:.0} {}; landed {} from the pad ({}){judged}",
            length(s.apogee_agl_m, u),
            s.apogee_time_s.unwrap_or(f64::NAN),
            s.max_speed_m_s * factor(u),
            label("m_s", u),
            length(s.landing_east_m.zip(s.landing_north_m).map(|(e, n)| e.hypot(n)), u),
            s.termination.name()
        );
        self.draw(out, &headline, None);
    }
    fn error(&mut self, out: &mut Vec<u8>, message: &str) {
        self.draw(out, "the flight did not finish", Some(message));
    }
}

/// A sweep's landing scatter.
pub struct SweepSvg {
    ctx: SweepContext,
}

impl SweepSvg {
    /// A writer for a sweep.
    pub fn new(ctx: SweepContext) -> Self {
        SweepSvg { ctx }
    }

    fn draw(&self, out: &mut Vec<u8>, a: Option<&AggregateLine>, landings: Landings<'_>, error: Option<&str>) {
        let units = self.ctx.units;
        let k = factor(units);
        let side = 760.0;
        let (top, left) = (70.0, LEFT);
        let height = top + side + 56.0;
        let width = left + side + 220.0;
        let mut svg = String::with_capacity(48 * landings.east_m.len() + 8192);
        open(&mut svg, width, height, "hpr sweep: landing points");
        // Everything drawn, in metres from the pad: the pad, the points and the ellipses' outlines.
        let mut e_lo = 0.0f64;
        let mut e_hi = 0.0f64;
        let mut n_lo = 0.0f64;
        let mut n_hi = 0.0f64;
        let mut grow = |e: f64, n: f64| {
            e_lo = e_lo.min(e);
            e_hi = e_hi.max(e);
            n_lo = n_lo.min(n);
            n_hi = n_hi.max(n);
        };
        for (e, n) in landings.east_m.iter().zip(landings.north_m) {
            grow(*e, *n);
        }
        let ellipses = a.map_or(&[][..], |a| &a.landing.ellipses[..]);
        for el in ellipses {
            for p in &el.east_north_m {
                grow(p[0], p[1]);
            }
        }
        // The limits' outlines, and the 99 % circle, as rings of [east, north].
        let mut limits: Vec<(&str, Vec<[f64; 2]>)> = Vec::new();
        if let Some((_, o)) = &self.ctx.zones {
            limits.extend(o.waiver.iter().map(|r| ("waiver", r.0.clone())));
            for (_, rs) in &o.keep_out {
                limits.extend(rs.iter().map(|r| ("keep_out", r.0.clone())));
            }
        }
        let circle99 = a.and_then(|a| a.landing.pad_circle_99_m);
        if let Some(r) = circle99 {
            let ring = (0..=72)
                .map(|k| {
                    let t = 2.0 * core::f64::consts::PI * k as f64 / 72.0;
                    [r * t.cos(), r * t.sin()]
                })
                .collect();
            limits.push(("circle99", ring));
        }
        for (_, ring) in &limits {
            for p in ring {
                grow(p[0], p[1]);
            }
        }
        // One scale on both axes, so that the ground is not stretched: a square around it all.
        let half = 0.55 * (e_hi - e_lo).max(n_hi - n_lo).max(10.0);
        let (ce, cn) = (0.5 * (e_lo + e_hi), 0.5 * (n_lo + n_hi));
        let (x0, x1, step) = axis((ce - half) * k, (ce + half) * k, 8);
        let span = x1 - x0;
        let (y0, _, _) = axis((cn - half) * k, (cn + half) * k, 8);
        let y1 = y0 + span;
        let panel = Panel { rect: (left, top, side, side), x: (x0, x1), y: (y0, y1) };
        let u = label("m", units);
        panel.axes(&mut svg, step, step, &format!("east of the pad, {u}"), &format!("north of the pad, {u}"));
        let headline = match a {
            Some(a) => format!(
                "{} runs, {} landed; apogee {:.0} ± {:.0} {u} above the pad",
                a.runs,
                a.landing.count,
                a.apogee_agl_m.mean.unwrap_or(f64::NAN) * k,
                a.apogee_agl_m.std.unwrap_or(0.0) * k
            ),
            None => format!("{} landings before the sweep stopped", landings.east_m.len()),
        };
        let _ = write!(svg, r#"<text x="{left}" y="26" class="head">{}</text>"#, esc(&headline));
        if let Some(e) = error {
            let _ = write!(svg, r##"<text x="{left}" y="48" fill="#b00">error: {}</text>"##, esc(e));
        }
        svg.push_str(r##"<g class="landings" fill="#1f5fbf" fill-opacity="0.45">"##);
        for (e, n) in landings.east_m.iter().zip(landings.north_m) {
            let _ = write!(svg, r#"<circle cx="{:.1}" cy="{:.1}" r="2.2"/>"#, panel.px(e * k), panel.py(n * k));
        }
        svg.push_str("</g>");
        let colours = ["#d08a00", "#c0392b", "#7b1fa2"];
        for (el, colour) in ellipses.iter().zip(colours) {
            svg.push_str(r#"<polygon class="ellipse" fill="none" points=""#);
            for p in &el.east_north_m {
                let _ = write!(svg, "{:.1},{:.1} ", panel.px(p[0] * k), panel.py(p[1] * k));
            }
            let _ = write!(svg, r#"" stroke="{colour}" stroke-width="1.8"/>"#);
        }
        for (kind, ring) in &limits {
            let style = match *kind {
                "waiver" => r##"stroke="#2a8a3a" stroke-width="2.4" fill="none""##,
                "keep_out" => r##"stroke="#b00" stroke-width="1.8" fill="#b00" fill-opacity="0.12""##,
                _ => r##"stroke="#555" stroke-width="1.2" stroke-dasharray="6 4" fill="none""##,
            };
            let _ = write!(svg, r#"<polygon class="{kind}" {style} points=""#);
            for p in ring {
                let _ = write!(svg, "{:.1},{:.1} ", panel.px(p[0] * k), panel.py(p[1] * k));
            }
            svg.push_str(r#""/>"#);
        }
        let (px, py) = (panel.px(0.0), panel.py(0.0));
        let _ = write!(
            svg,
            r##"<path class="pad" d="M{:.1} {py:.1}h14M{px:.1} {:.1}v14" stroke="#111" stroke-width="2.5"/><text x="{:.1}" y="{:.1}">pad</text>"##,
            px - 7.0,
            py - 7.0,
            px + 9.0,
            py - 9.0
        );
        // The legend, right of the plot.
        let lx = left + side + 20.0;
        let mut ly = top + 10.0;
        let _ = write!(
            svg,
            r##"<circle cx="{:.1}" cy="{:.1}" r="3" fill="#1f5fbf"/><text x="{:.1}" y="{:.1}">landing</text>"##,
            lx + 6.0,
            ly,
            lx + 18.0,
            ly + 4.0
        );
        for (el, colour) in ellipses.iter().zip(colours) {
            ly += 22.0;
            let _ = write!(
                svg,
                r#"<line x1="{lx:.1}" y1="{ly:.1}" x2="{:.1}" y2="{ly:.1}" stroke="{colour}" stroke-width="2"/><text x="{:.1}" y="{:.1}">{}σ ({:.1} %): {:.0} × {:.0} {u}</text>"#,
                lx + 12.0,
                lx + 18.0,
                ly + 4.0,
                el.sigma,
                100.0 * el.probability,
                el.semi_major_m * k,
                el.semi_minor_m * k
            );
        }
        if let Some(r) = circle99 {
            ly += 22.0;
            let _ = write!(
                svg,
                r##"<line x1="{lx:.1}" y1="{ly:.1}" x2="{:.1}" y2="{ly:.1}" stroke="#555" stroke-dasharray="6 4"/><text x="{:.1}" y="{:.1}">99 % within {:.0} {u}</text>"##,
                lx + 12.0,
                lx + 18.0,
                ly + 4.0,
                r * k
            );
        }
        if let Some(l) = a.and_then(|a| a.limits.as_ref()) {
            let pct = |f: &super::Fraction| {
                let [lo, hi] = f.wilson_95.unwrap_or([f64::NAN; 2]);
                format!("{:.1} % ({:.1}–{:.1})", 100.0 * f.fraction.unwrap_or(f64::NAN), 100.0 * lo, 100.0 * hi)
            };
            if let Some(f) = &l.outside_waiver {
                ly += 22.0;
                let _ =
                    write!(svg, r##"<text x="{lx:.1}" y="{ly:.1}" fill="#2a8a3a">outside waiver: {}</text>"##, pct(f));
            }
            if let Some(f) = &l.above_ceiling {
                ly += 18.0;
                let _ = write!(svg, r#"<text x="{lx:.1}" y="{ly:.1}">above ceiling: {}</text>"#, pct(f));
            }
            for kf in &l.keep_out {
                ly += 18.0;
                let _ = write!(
                    svg,
                    r##"<text x="{lx:.1}" y="{ly:.1}" fill="#b00">in {}: {}</text>"##,
                    esc(&kf.name),
                    pct(&kf.inside)
                );
            }
        }
        ly += 34.0;
        let _ = write!(svg, r#"<text x="{lx:.1}" y="{ly:.1}">north up; SI on the wire,</text>"#);
        let _ = write!(svg, r#"<text x="{lx:.1}" y="{:.1}">drawn in {u}</text>"#, ly + 16.0);
        svg.push_str("</svg>\n");
        out.extend_from_slice(svg.as_bytes());
    }
}

impl SweepWriter for SweepSvg {
    fn run(&mut self, _out: &mut Vec<u8>, _run: &RunOutcome) {}
    fn progress(&mut self, _out: &mut Vec<u8>, _progress: &ProgressLine) {}
    fn aggregate(&mut self, out: &mut Vec<u8>, aggregate: &AggregateLine, landings: Landings<'_>) {
        self.draw(out, Some(aggregate), landings, None);
    }
    fn error(&mut self, out: &mut Vec<u8>, message: &str) {
        self.draw(out, None, Landings { east_m: &[], north_m: &[] }, Some(message));
    }
}
