//! The little plotting the SVG writer needs: axes with round-numbered ticks, a panel that maps
//! data to pixels, and XML escaping. No dependency: the pictures are lines, dots and text.

use std::fmt::Write;

/// Escapes text for XML character data and attribute values (XML 1.0, §2.4).
pub fn esc(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c => out.push(c),
        }
    }
    out
}

/// A "nice" number near `x`: 1, 2 or 5 times a power of ten, rounded or the next above
/// (Heckbert 1990, "Nice numbers for graph labels", Graphics Gems I, pp. 61–63).
fn nice(x: f64, round: bool) -> f64 {
    let e = x.log10().floor();
    let p = 10f64.powf(e);
    let f = x / p;
    let n = if round {
        if f < 1.5 {
            1.0
        } else if f < 3.0 {
            2.0
        } else if f < 7.0 {
            5.0
        } else {
            10.0
        }
    } else if f <= 1.0 {
        1.0
    } else if f <= 2.0 {
        2.0
    } else if f <= 5.0 {
        5.0
    } else {
        10.0
    };
    n * p
}

/// An axis from `lo` to `hi` widened to round ticks about `n` apart (Heckbert 1990's loose
/// labelling): (lo, hi, step).
pub fn axis(lo: f64, hi: f64, n: usize) -> (f64, f64, f64) {
    let (mut lo, mut hi) = if lo.is_finite() && hi.is_finite() { (lo, hi) } else { (0.0, 1.0) };
    // A value a rounding error from zero (a height at ground contact) must not open a whole
    // tick below it.
    let tiny = 1e-6 * (hi - lo);
    if lo < 0.0 && -lo < tiny {
        lo = 0.0;
    }
    if hi > 0.0 && hi < tiny {
        hi = 0.0;
    }
    let (lo, hi) = if hi - lo > 1e-12 * (lo.abs() + hi.abs()).max(1e-300) { (lo, hi) } else { (lo - 1.0, hi + 1.0) };
    let step = nice(nice(hi - lo, false) / (n.max(2) - 1) as f64, true);
    ((lo / step).floor() * step, (hi / step).ceil() * step, step)
}

/// A tick's label with as many decimals as the step needs.
pub fn tick_label(v: f64, step: f64) -> String {
    let decimals = (-step.log10().floor()).max(0.0) as usize;
    let v = if v.abs() < step * 1e-9 { 0.0 } else { v };
    format!("{v:.decimals$}")
}

/// A plotting area: data ranges mapped onto a pixel rectangle (y up).
#[derive(Clone, Copy, Debug)]
pub struct Panel {
    /// Left, top, width and height, px.
    pub rect: (f64, f64, f64, f64),
    /// Data range on x.
    pub x: (f64, f64),
    /// Data range on y.
    pub y: (f64, f64),
}

impl Panel {
    /// The pixel x of a data x.
    pub fn px(&self, x: f64) -> f64 {
        self.rect.0 + (x - self.x.0) / (self.x.1 - self.x.0) * self.rect.2
    }
    /// The pixel y of a data y.
    pub fn py(&self, y: f64) -> f64 {
        self.rect.1 + (self.y.1 - y) / (self.y.1 - self.y.0) * self.rect.3
    }

    /// The frame, the grid at every tick and the tick labels, with the axes' titles.
    pub fn axes(&self, svg: &mut String, xstep: f64, ystep: f64, xtitle: &str, ytitle: &str) {
        let (l, t, w, h) = self.rect;
        let _ =
            write!(svg, r##"<rect x="{l:.1}" y="{t:.1}" width="{w:.1}" height="{h:.1}" fill="#fff" stroke="#888"/>"##);
        let mut k = (self.x.0 / xstep).round() as i64;
        loop {
            let v = k as f64 * xstep;
            if v > self.x.1 + xstep * 1e-9 {
                break;
            }
            let x = self.px(v);
            let _ = write!(
                svg,
                r##"<line x1="{x:.1}" y1="{t:.1}" x2="{x:.1}" y2="{:.1}" stroke="#e4e4e4"/><text x="{x:.1}" y="{:.1}" text-anchor="middle" class="tick">{}</text>"##,
                t + h,
                t + h + 14.0,
                tick_label(v, xstep)
            );
            k += 1;
        }
        let mut k = (self.y.0 / ystep).round() as i64;
        loop {
            let v = k as f64 * ystep;
            if v > self.y.1 + ystep * 1e-9 {
                break;
            }
            let y = self.py(v);
            let _ = write!(
                svg,
                r##"<line x1="{l:.1}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="#e4e4e4"/><text x="{:.1}" y="{:.1}" text-anchor="end" class="tick">{}</text>"##,
                l + w,
                l - 5.0,
                y + 4.0,
                tick_label(v, ystep)
            );
            k += 1;
        }
        let _ = write!(
            svg,
            r##"<text x="{:.1}" y="{:.1}" text-anchor="middle" class="title">{}</text><text transform="translate({:.1} {:.1}) rotate(-90)" text-anchor="middle" class="title">{}</text>"##,
            l + w / 2.0,
            t + h + 32.0,
            esc(xtitle),
            l - 48.0,
            t + h / 2.0,
            esc(ytitle)
        );
    }

    /// A polyline through the points, clipped to nothing (the ranges hold them all).
    pub fn polyline(&self, svg: &mut String, pts: impl Iterator<Item = (f64, f64)>, style: &str) {
        svg.push_str(r#"<polyline fill="none" points=""#);
        for (x, y) in pts {
            let _ = write!(svg, "{:.1},{:.1} ", self.px(x), self.py(y));
        }
        let _ = write!(svg, r#"" {style}/>"#);
    }
}

/// The SVG document's opening, with the styles the pictures share.
pub fn open(svg: &mut String, width: f64, height: f64, title: &str) {
    let _ = write!(
        svg,
        r##"<?xml version="1.0" encoding="UTF-8"?>
<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" viewBox="0 0 {width} {height}" font-family="sans-serif" font-size="12">
<title>{}</title>
<style>.tick{{fill:#555;font-size:11px}}.title{{fill:#222;font-size:13px}}.head{{fill:#111;font-size:15px;font-weight:bold}}.ev{{fill:#a33;font-size:10px}}</style>
<rect width="{width}" height="{height}" fill="#fafafa"/>
"##,
        esc(title)
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Heckbert's loose labelling: [0, 2873] with about 6 ticks spans a nice 5000, so ticks of
    /// 1000 up to 3000; [−0.13, 0.92] with 5 spans 2, ticks of 0.5.
    #[test]
    fn analytic_nice_axis() {
        assert_eq!(axis(0.0, 2873.0, 6), (0.0, 3000.0, 1000.0));
        assert_eq!(axis(-0.13, 0.92, 5), (-0.5, 1.0, 0.5));
        assert_eq!(axis(-1e-9, 3178.8, 6), (0.0, 4000.0, 1000.0));
        assert_eq!(tick_label(0.6000000000000001, 0.2), "0.6");
    }
}
