//! A site's limits: the waiver (a circle or a GeoJSON polygon on the ground), the ceiling (an
//! altitude with its datum) and keep-out areas (GeoJSON polygons, a road, a car park). A flight
//! is judged against them from its summary; a sweep counts its runs outside, above or inside
//! each, with a 95 % Wilson interval, and finds the smallest circle around the pad that holds
//! 99 % of its landings. Decision 0020.
//!
//! Polygons are tested in longitude and latitude, where GeoJSON draws their edges straight
//! (RFC 7946 §3.1.1), by the even-odd crossing rule; circles in metres on the launch frame's
//! ground plane (the distance error of the tangent plane over a few km is under a millimetre).

use std::sync::Arc;

use hpr_engine::earth::{Earth, Geodetic};
use hpr_engine::frames::{Launch, Vec3};
use serde::{Deserialize, Serialize};

use crate::output::{Fraction, KeepOutFraction, KeepOutVerdict, LimitsAggregate, Summary, Verdict};
use crate::wire::FieldError;

fn err(path: impl Into<String>, reason: impl Into<String>) -> FieldError {
    FieldError { path: path.into(), reason: reason.into() }
}

/// A GeoJSON polygon geometry (RFC 7946 §3.1.6–3.1.7): rings of [longitude, latitude]
/// positions (a third number, a height, is allowed and ignored), the first the outer boundary
/// and the others holes.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq, utoipa::ToSchema)]
#[serde(tag = "type")]
pub enum Geometry {
    /// One polygon.
    Polygon {
        /// Its rings.
        coordinates: Vec<Vec<Vec<f64>>>,
    },
    /// Several.
    MultiPolygon {
        /// Each polygon's rings.
        coordinates: Vec<Vec<Vec<Vec<f64>>>>,
    },
}

/// A keep-out area: a GeoJSON Feature with a polygon geometry (its `properties.name` names it),
/// or a bare polygon geometry.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq, utoipa::ToSchema)]
#[serde(untagged)]
pub enum KeepOutSpec {
    /// A Feature.
    Feature {
        /// Always `Feature`.
        r#type: String,
        /// `name`, optional.
        #[serde(default)]
        #[schema(value_type = Option<Object>)]
        properties: Option<serde_json::Value>,
        /// The area.
        geometry: Geometry,
    },
    /// A geometry.
    Geometry(Geometry),
}

/// The waiver's ground area.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq, utoipa::ToSchema)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum WaiverSpec {
    /// A circle.
    Circle {
        /// Radius, m.
        radius_m: f64,
        /// Its centre, [longitude, latitude] degrees (default: the pad).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        center_lon_lat_deg: Option<[f64; 2]>,
    },
    /// A GeoJSON polygon.
    Polygon(Geometry),
}

/// Where a ceiling's altitude is measured from.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq, utoipa::ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum Datum {
    /// Above the pad (ground level at the launch site).
    Agl,
    /// Above mean sea level (the site's elevation plus the height above the pad).
    Msl,
    /// Above the WGS84 ellipsoid (what a GNSS receiver reports).
    Wgs84,
}

/// The ceiling: the apogee may not go above it.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct CeilingSpec {
    /// The altitude, m (SI on the wire: 3,048 m is 10,000 ft).
    pub altitude_m: f64,
    /// What it is measured from.
    pub datum: Datum,
}

/// A site's limits, each optional.
#[derive(Clone, Debug, Default, Deserialize, Serialize, PartialEq, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct LimitsSpec {
    /// Where the rocket may land.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub waiver: Option<WaiverSpec>,
    /// How high it may go.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ceiling: Option<CeilingSpec>,
    /// Where it must not land.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub keep_out: Vec<KeepOutSpec>,
}

/// A ring of an outline: its points as [east, north] m from the pad and as [lon, lat] degrees.
pub type Ring = (Vec<[f64; 2]>, Vec<[f64; 2]>);

/// A ground area, checked: polygons in [lon, lat] (each a list of rings), or a circle in L.
#[derive(Clone, Debug)]
pub enum Area {
    /// Polygons, each outer ring then holes, closed.
    Polygons(Vec<Vec<Vec<[f64; 2]>>>),
    /// A circle: centre east and north of the pad, m, and radius, m.
    Circle {
        /// Centre, m.
        center_en_m: [f64; 2],
        /// Radius, m.
        radius_m: f64,
    },
}

/// The even-odd rule: a point is inside a ring when a ray from it crosses the ring's edges an
/// odd number of times (Shimrat 1962, "Algorithm 112: Position of point relative to polygon",
/// CACM 5(8); the half-open test on y counts a vertex on the ray once).
fn in_ring(p: [f64; 2], ring: &[[f64; 2]]) -> bool {
    let mut inside = false;
    for w in ring.windows(2) {
        let (a, b) = (w[0], w[1]);
        if (a[1] > p[1]) != (b[1] > p[1]) {
            let x = a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0]);
            if p[0] < x {
                inside = !inside;
            }
        }
    }
    inside
}

impl Area {
    /// Whether a landing (its [lon, lat] and east/north from the pad) is inside.
    pub fn contains(&self, lon_lat: [f64; 2], en: [f64; 2]) -> bool {
        match self {
            Area::Circle { center_en_m, radius_m } => {
                (en[0] - center_en_m[0]).hypot(en[1] - center_en_m[1]) <= *radius_m
            }
            Area::Polygons(ps) => ps
                .iter()
                .any(|rings| in_ring(lon_lat, &rings[0]) && !rings[1..].iter().any(|hole| in_ring(lon_lat, hole))),
        }
    }

    /// The outline's rings as [east, north] m and [lon, lat] degrees (a circle as 72 sides,
    /// counterclockwise), for the pictures and the maps.
    pub fn outline(&self, earth: &Earth) -> Vec<Ring> {
        let h = earth.site().h_m;
        let to_ll = |e: f64, n: f64| {
            let g = earth.geodetic(&Vec3::<Launch>::new(e, n, 0.0));
            [g.lon_rad.to_degrees(), g.lat_rad.to_degrees()]
        };
        match self {
            Area::Circle { center_en_m, radius_m } => {
                let en: Vec<[f64; 2]> = (0..=72)
                    .map(|k| {
                        let a = 2.0 * core::f64::consts::PI * (k % 72) as f64 / 72.0;
                        [center_en_m[0] + radius_m * a.cos(), center_en_m[1] + radius_m * a.sin()]
                    })
                    .collect();
                let ll = en.iter().map(|p| to_ll(p[0], p[1])).collect();
                vec![(en, ll)]
            }
            Area::Polygons(ps) => ps
                .iter()
                .flatten()
                .map(|ring| {
                    let en = ring
                        .iter()
                        .map(|p| {
                            let g = Geodetic { lat_rad: p[1].to_radians(), lon_rad: p[0].to_radians(), h_m: h };
                            let l = earth.to_launch(&g);
                            [l.x(), l.y()]
                        })
                        .collect();
                    (en, ring.clone())
                })
                .collect(),
        }
    }
}

fn rings(path: &str, g: &Geometry) -> Result<Vec<Vec<Vec<[f64; 2]>>>, FieldError> {
    let polys: Vec<&Vec<Vec<Vec<f64>>>> = match g {
        Geometry::Polygon { coordinates } => vec![coordinates],
        Geometry::MultiPolygon { coordinates } => coordinates.iter().collect(),
    };
    let mut out = Vec::new();
    for (i, poly) in polys.iter().enumerate() {
        if poly.is_empty() {
            return Err(err(format!("{path}.coordinates[{i}]"), "a polygon needs an outer ring"));
        }
        let mut rs = Vec::new();
        for (j, ring) in poly.iter().enumerate() {
            let p = format!("{path}.coordinates[{i}][{j}]");
            let mut pts = Vec::new();
            for (k, pos) in ring.iter().enumerate() {
                if !(pos.len() == 2 || pos.len() == 3) || !pos.iter().all(|x| x.is_finite()) {
                    return Err(err(format!("{p}[{k}]"), "a position is [longitude, latitude] or with a height"));
                }
                if pos[1].abs() > 90.0 || pos[0].abs() > 180.0 {
                    return Err(err(format!("{p}[{k}]"), "longitude first, then latitude (RFC 7946): out of range"));
                }
                pts.push([pos[0], pos[1]]);
            }
            if pts.len() < 4 || pts[0] != pts[pts.len() - 1] {
                return Err(err(p, "a linear ring has four or more positions, the last the first (RFC 7946 §3.1.6)"));
            }
            rs.push(pts);
        }
        out.push(rs);
    }
    Ok(out)
}

/// A site's limits, checked against the flight's Earth.
#[derive(Clone, Debug)]
pub struct Zones {
    /// The waiver.
    pub waiver: Option<Area>,
    /// The ceiling as a height above the pad, m, and as given.
    pub ceiling: Option<(f64, CeilingSpec)>,
    /// Keep-out areas and their names.
    pub keep_out: Vec<(String, Area)>,
}

impl LimitsSpec {
    /// Checks the limits at `path` against the flight's `earth`.
    pub fn check(&self, path: &str, earth: &Earth) -> Result<Arc<Zones>, FieldError> {
        let waiver = match &self.waiver {
            None => None,
            Some(WaiverSpec::Circle { radius_m, center_lon_lat_deg }) => {
                if !(*radius_m > 0.0 && radius_m.is_finite()) {
                    return Err(err(format!("{path}.waiver.circle.radius_m"), "must be > 0 and finite"));
                }
                let center_en_m = match center_lon_lat_deg {
                    None => [0.0, 0.0],
                    Some([lon, lat]) => {
                        if !(lat.abs() <= 90.0 && lon.abs() <= 180.0) {
                            return Err(err(
                                format!("{path}.waiver.circle.center_lon_lat_deg"),
                                "longitude, then latitude, in range",
                            ));
                        }
                        let g =
                            Geodetic { lat_rad: lat.to_radians(), lon_rad: lon.to_radians(), h_m: earth.site().h_m };
                        let l = earth.to_launch(&g);
                        [l.x(), l.y()]
                    }
                };
                Some(Area::Circle { center_en_m, radius_m: *radius_m })
            }
            Some(WaiverSpec::Polygon(g)) => Some(Area::Polygons(rings(&format!("{path}.waiver.polygon"), g)?)),
        };
        let ceiling = match &self.ceiling {
            None => None,
            Some(c) => {
                if !c.altitude_m.is_finite() {
                    return Err(err(format!("{path}.ceiling.altitude_m"), "must be finite"));
                }
                let site = earth.site();
                let agl = match c.datum {
                    Datum::Agl => c.altitude_m,
                    Datum::Msl => c.altitude_m - (site.h_m - earth.geoid_undulation_m()),
                    Datum::Wgs84 => c.altitude_m - site.h_m,
                };
                Some((agl, c.clone()))
            }
        };
        let mut keep_out = Vec::new();
        for (i, k) in self.keep_out.iter().enumerate() {
            let p = format!("{path}.keep_out[{i}]");
            let (name, g) = match k {
                KeepOutSpec::Feature { r#type, properties, geometry } => {
                    if r#type != "Feature" {
                        return Err(err(format!("{p}.type"), "must be Feature (or give a Polygon geometry)"));
                    }
                    let name = properties.as_ref().and_then(|v| v.get("name")).and_then(|v| v.as_str());
                    (name.map_or_else(|| format!("keep-out {i}"), str::to_string), geometry)
                }
                KeepOutSpec::Geometry(g) => (format!("keep-out {i}"), g),
            };
            keep_out.push((name, Area::Polygons(rings(&format!("{p}.geometry"), g)?)));
        }
        Ok(Arc::new(Zones { waiver, ceiling, keep_out }))
    }
}

impl Zones {
    /// A flight's verdict from its summary: inside the waiver, above the ceiling, inside each
    /// keep-out area (unknown where the flight did not land or reach an apogee).
    pub fn verdict(&self, s: &Summary) -> Verdict {
        let landing = match (s.landing_longitude_deg, s.landing_latitude_deg, s.landing_east_m, s.landing_north_m) {
            (Some(lon), Some(lat), Some(e), Some(n)) => Some(([lon, lat], [e, n])),
            _ => None,
        };
        let inside_waiver = self.waiver.as_ref().and_then(|w| landing.map(|(ll, en)| w.contains(ll, en)));
        let above_ceiling = self.ceiling.as_ref().and_then(|(agl, _)| s.apogee_agl_m.map(|a| a > *agl));
        let keep_out = self
            .keep_out
            .iter()
            .map(|(name, a)| KeepOutVerdict { name: name.clone(), inside: landing.map(|(ll, en)| a.contains(ll, en)) })
            .collect::<Vec<_>>();
        let stayed_inside = inside_waiver.unwrap_or(true)
            && !above_ceiling.unwrap_or(false)
            && keep_out.iter().all(|k| k.inside == Some(false))
            && landing.is_some();
        Verdict { stayed_inside, inside_waiver, above_ceiling, keep_out }
    }
}

/// The 95 % Wilson score interval of a binomial proportion k/n (Wilson 1927, "Probable
/// inference, the law of succession, and statistical inference", JASA 22(158), 209–212;
/// recommended over the Wald interval by Brown, Cai and DasGupta 2001, Stat. Sci. 16(2)):
/// (p̂ + z²/2n ± z √(p̂(1 − p̂)/n + z²/4n²)) / (1 + z²/n), z = Φ⁻¹(0.975). At k = 0 it is
/// [0, z²/(n + z²)], at k = n [n/(n + z²), 1].
pub fn wilson_95(k: u64, n: u64) -> Option<[f64; 2]> {
    if n == 0 {
        return None;
    }
    const Z: f64 = 1.959_963_984_540_054;
    let (kf, nf) = (k as f64, n as f64);
    let p = kf / nf;
    let z2 = Z * Z;
    let centre = p + z2 / (2.0 * nf);
    let half = Z * (p * (1.0 - p) / nf + z2 / (4.0 * nf * nf)).sqrt();
    let d = 1.0 + z2 / nf;
    // At the ends the closed forms, which the general expression reaches only to rounding.
    let lo = if k == 0 {
        0.0
    } else if k == n {
        nf / (nf + z2)
    } else {
        ((centre - half) / d).max(0.0)
    };
    let hi = if k == n {
        1.0
    } else if k == 0 {
        z2 / (nf + z2)
    } else {
        ((centre + half) / d).min(1.0)
    };
    Some([lo, hi])
}

fn fraction(count: u64, of: u64) -> Fraction {
    Fraction { count, of, fraction: (of > 0).then(|| count as f64 / of as f64), wilson_95: wilson_95(count, of) }
}

/// Counts a sweep's verdicts in index order.
#[derive(Clone, Debug, Default)]
pub struct Tally {
    landed: u64,
    outside: u64,
    apogees: u64,
    above: u64,
    keep_out: Vec<u64>,
}

impl Tally {
    /// Adds a run's verdict.
    pub fn push(&mut self, v: &Verdict) {
        if let Some(inside) = v.inside_waiver {
            self.landed += 1;
            self.outside += u64::from(!inside);
        }
        if let Some(above) = v.above_ceiling {
            self.apogees += 1;
            self.above += u64::from(above);
        }
        self.keep_out.resize(v.keep_out.len(), 0);
        for (c, k) in self.keep_out.iter_mut().zip(&v.keep_out) {
            *c += u64::from(k.inside == Some(true));
        }
    }

    /// The fractions, over the runs that landed (waiver, keep-outs) or reached an apogee
    /// (ceiling).
    pub fn finish(&self, zones: &Zones, landed: u64) -> LimitsAggregate {
        LimitsAggregate {
            outside_waiver: zones.waiver.as_ref().map(|_| fraction(self.outside, self.landed)),
            above_ceiling: zones.ceiling.as_ref().map(|_| fraction(self.above, self.apogees)),
            ceiling_agl_m: zones.ceiling.as_ref().map(|c| c.0),
            keep_out: zones
                .keep_out
                .iter()
                .enumerate()
                .map(|(i, (name, _))| KeepOutFraction {
                    name: name.clone(),
                    inside: fraction(self.keep_out.get(i).copied().unwrap_or(0), landed),
                })
                .collect(),
        }
    }
}

/// The smallest circle around the pad that holds at least a fraction `q` of the landings: the
/// ⌈q n⌉-th smallest distance from the pad (the empirical quantile that inverts the empirical
/// distribution function, Hyndman and Fan 1996, definition 1), so that at least q n landings
/// lie on or inside it and no smaller pad-centred circle holds as many.
pub fn pad_circle_m(east: &[f64], north: &[f64], percent: u64) -> Option<f64> {
    let n = east.len() as u64;
    if n == 0 {
        return None;
    }
    let mut d: Vec<f64> = east.iter().zip(north).map(|(e, n)| e.hypot(*n)).collect();
    d.sort_by(f64::total_cmp);
    let k = (percent * n).div_ceil(100).max(1);
    Some(d[(k - 1) as usize])
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Wilson's interval against its closed form at the ends and a textbook case: 0 of 100 is
    /// [0, z²/(100 + z²)] = [0, 0.03699]; 100 of 100 its mirror; 10 of 100 is [0.0552, 0.1744]
    /// (Brown, Cai and DasGupta 2001, the Wilson interval for n = 100, x = 10, to 4 digits).
    #[test]
    fn analytic_wilson_interval() {
        let z2 = 1.959_963_984_540_054f64.powi(2);
        assert_eq!(wilson_95(0, 100), Some([0.0, z2 / (100.0 + z2)]));
        let [lo, hi] = wilson_95(100, 100).unwrap();
        assert!((lo - 100.0 / (100.0 + z2)).abs() < 1e-15 && hi == 1.0);
        let [lo, hi] = wilson_95(10, 100).unwrap();
        assert!((lo - 0.0552).abs() < 5e-5 && (hi - 0.1744).abs() < 5e-5, "[{lo}, {hi}]");
        assert_eq!(wilson_95(3, 0), None);
    }

    /// The square [0,1]² with a hole [0.4,0.6]²: inside, in the hole, outside, and a point on
    /// the ray through a vertex counted once.
    #[test]
    fn analytic_even_odd_with_a_hole() {
        let outer = vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.0, 0.0]];
        let hole = vec![[0.4, 0.4], [0.6, 0.4], [0.6, 0.6], [0.4, 0.6], [0.4, 0.4]];
        let a = Area::Polygons(vec![vec![outer, hole]]);
        assert!(a.contains([0.2, 0.5], [0.0; 2]));
        assert!(!a.contains([0.5, 0.5], [0.0; 2]));
        assert!(!a.contains([1.5, 0.5], [0.0; 2]));
        assert!(a.contains([0.2, 0.0 + 1e-12], [0.0; 2]));
    }

    /// The 99 % circle of 1..=100 m is 99 m (the 99th distance); of 1..=150, ⌈148.5⌉ = 149.
    #[test]
    fn analytic_pad_circle_order_statistic() {
        let e: Vec<f64> = (1..=100).map(f64::from).collect();
        assert_eq!(pad_circle_m(&e, &vec![0.0; 100], 99), Some(99.0));
        let e: Vec<f64> = (1..=150).map(f64::from).collect();
        assert_eq!(pad_circle_m(&e, &vec![0.0; 150], 99), Some(149.0));
    }
}
