//! A sweep's records: each run's outcome, the progress steps and the aggregate, as every
//! format reads them.

use std::collections::BTreeMap;

use serde::Serialize;

use super::Summary;

/// Why a run failed.
#[derive(Clone, Debug, PartialEq, Serialize, utoipa::ToSchema)]
pub struct RunFailure {
    /// A short name of the cause, the key of the aggregate's `failed.by_cause`.
    pub cause: &'static str,
    /// What went wrong.
    pub message: String,
}

/// One run's result.
#[derive(Clone, Debug)]
pub struct RunOutcome {
    /// Index.
    pub index: u64,
    /// Dispersion key → the value the run used (for `wind.*`, the draw as applied).
    pub sampled: BTreeMap<String, f64>,
    /// The summary or the failure.
    pub result: Result<Summary, RunFailure>,
    /// The run against the site's limits, when the sweep gives them and the run flew.
    pub verdict: Option<Verdict>,
}

/// A flight against the site's limits (`limits` of the request). Unknown (null) where the
/// flight did not land (waiver, keep-outs) or reach an apogee (ceiling).
#[derive(Clone, Debug, PartialEq, Serialize, utoipa::ToSchema)]
pub struct Verdict {
    /// It landed, inside the waiver (if one is given), below the ceiling (if one is given) and
    /// in no keep-out area.
    pub stayed_inside: bool,
    /// Landed inside the waiver.
    pub inside_waiver: Option<bool>,
    /// The apogee went above the ceiling.
    pub above_ceiling: Option<bool>,
    /// Each keep-out area, in the request's order.
    pub keep_out: Vec<KeepOutVerdict>,
}

/// A flight against one keep-out area.
#[derive(Clone, Debug, PartialEq, Serialize, utoipa::ToSchema)]
pub struct KeepOutVerdict {
    /// The area's name.
    pub name: String,
    /// Landed inside it.
    pub inside: Option<bool>,
}

/// A fraction of runs, with its 95 % Wilson interval.
#[derive(Clone, Debug, PartialEq, Serialize, utoipa::ToSchema)]
pub struct Fraction {
    /// Runs counted.
    pub count: u64,
    /// Out of these (the runs that landed, or that reached an apogee for the ceiling).
    pub of: u64,
    /// count / of.
    pub fraction: Option<f64>,
    /// The 95 % Wilson score interval of the fraction, [low, high].
    pub wilson_95: Option<[f64; 2]>,
}

/// The runs inside one keep-out area.
#[derive(Clone, Debug, PartialEq, Serialize, utoipa::ToSchema)]
pub struct KeepOutFraction {
    /// The area's name.
    pub name: String,
    /// Runs that landed inside it, of those that landed.
    pub inside: Fraction,
}

/// A sweep against the site's limits.
#[derive(Clone, Debug, PartialEq, Serialize, utoipa::ToSchema)]
pub struct LimitsAggregate {
    /// Runs that landed outside the waiver.
    pub outside_waiver: Option<Fraction>,
    /// Runs whose apogee went above the ceiling.
    pub above_ceiling: Option<Fraction>,
    /// The ceiling as a height above the pad, m.
    pub ceiling_agl_m: Option<f64>,
    /// Runs that landed inside each keep-out area.
    pub keep_out: Vec<KeepOutFraction>,
}

/// A progress line.
#[derive(Serialize, utoipa::ToSchema)]
pub struct ProgressLine {
    /// Always `progress`.
    pub r#type: &'static str,
    /// Runs done.
    pub done: u64,
    /// Runs in the sweep.
    pub total: u64,
    /// Runs failed so far.
    pub failed: u64,
}

/// Statistics of one quantity over the runs that have it.
#[derive(Serialize, Debug, Clone, PartialEq, utoipa::ToSchema)]
pub struct Stats {
    /// Runs with a value.
    pub count: u64,
    /// Mean.
    pub mean: Option<f64>,
    /// Sample standard deviation (n − 1).
    pub std: Option<f64>,
    /// Smallest.
    pub min: Option<f64>,
    /// Largest.
    pub max: Option<f64>,
    /// Percentiles p1, p5, p10, p25, p50, p75, p90, p95, p99 (Hyndman and Fan 1996, type 7).
    #[schema(value_type = Object)]
    pub percentiles: BTreeMap<String, Option<f64>>,
}

/// One k-sigma landing ellipse.
#[derive(Serialize, Debug, Clone, PartialEq, utoipa::ToSchema)]
pub struct Ellipse {
    /// k.
    pub sigma: u32,
    /// The probability a 2-D normal landing falls inside: 1 − exp(−k²/2).
    pub probability: f64,
    /// Semi-major axis, m.
    pub semi_major_m: f64,
    /// Semi-minor axis, m.
    pub semi_minor_m: f64,
    /// Bearing of the major axis, degrees clockwise from north, in [0, 180).
    pub major_axis_bearing_deg: f64,
    /// The ellipse as a closed polygon of [east, north] points from the pad, m.
    pub east_north_m: Vec<[f64; 2]>,
    /// The same polygon as [latitude, longitude], degrees (heights ignored).
    pub lat_lon_deg: Vec<[f64; 2]>,
    /// The same polygon as [longitude, latitude], degrees, the order of GeoJSON and KML.
    pub lon_lat_deg: Vec<[f64; 2]>,
}

/// The landing points' statistics.
#[derive(Serialize, Debug, Clone, PartialEq, utoipa::ToSchema)]
pub struct Landing {
    /// Runs that landed.
    pub count: u64,
    /// East of the pad, m.
    pub east_m: Stats,
    /// North of the pad, m.
    pub north_m: Stats,
    /// Sample covariance of (east, north), m²: [[ee, en], [en, nn]].
    pub covariance_m2: Option<[[f64; 2]; 2]>,
    /// The 1σ, 2σ and 3σ ellipses (none with fewer than two landings).
    pub ellipses: Vec<Ellipse>,
    /// The radius of the smallest circle around the pad that holds 99 % of the landings, m.
    pub pad_circle_99_m: Option<f64>,
}

/// Failed runs.
#[derive(Serialize, Debug, Clone, PartialEq, utoipa::ToSchema)]
pub struct Failed {
    /// All failed runs.
    pub total: u64,
    /// By cause.
    #[schema(value_type = Object)]
    pub by_cause: BTreeMap<String, u64>,
}

/// The last line of a sweep.
#[derive(Serialize, Debug, Clone, PartialEq, utoipa::ToSchema)]
pub struct AggregateLine {
    /// Always `aggregate`.
    pub r#type: &'static str,
    /// Runs.
    pub runs: u64,
    /// Runs with a summary.
    pub succeeded: u64,
    /// Runs that failed.
    pub failed: Failed,
    /// Successful runs by termination.
    #[schema(value_type = Object)]
    pub terminations: BTreeMap<String, u64>,
    /// Apogee above the pad, m.
    pub apogee_agl_m: Stats,
    /// Landing points.
    pub landing: Landing,
    /// The runs' integration tolerance (rtol = atol; `SWEEP_TOLERANCE`, 1e-6, unless the
    /// flight's settings give one); absent for RK4.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tolerance: Option<f64>,
    /// The runs against the site's limits, when the request gives them.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub limits: Option<LimitsAggregate>,
}
