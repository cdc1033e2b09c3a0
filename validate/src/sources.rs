//! The motor and drag files a case names, read as hpr reads a user's files, and checked against
//! what RocketPy flew.
//!
//! A case names its files relative to the parent of the cases directory (`data/motors/…`,
//! `data/rockets/…`, as the reference data keeps RocketPy's `data/` folder). Where a case names
//! one, the converter reads it and hands its text to the wire (`ThrustSpec::Eng`,
//! `ThrustSpec::Csv`) or its rows to the wire (`CdSpec::Table`), so that hpr's own parsers fly
//! the real files. Where a declaration is not a file (a constant, an inline table, "1.02 ×
//! power_off", a Python function), the converter falls back to the normalized field of the case
//! (`thrust_curve_as_used_by_rocketpy`, `effective_cd_sampled_from_rocketpy`) and says so in the
//! [`InputSource`] it returns.
//!
//! RocketPy changes a thrust curve in one way before flying it: a motor that declares a
//! `burn_time` ending before the file's last point has its curve cut there, the points from the
//! burn time on dropped and the thrust interpolated at the burn time added as the last point
//! (RocketPy 1.13.0 `Motor.clip_thrust`, which keeps the points strictly inside the burn and adds
//! both ends). [`cut_at_burn_time`] does the same to the file's text, so that the text on the wire
//! is the file's own lines up to the burn time, a comment saying what was cut, and the end point.
//!
//! Every file read is then checked against the normalized field, on the flight hpr built from
//! the wire (so the parsers, the (0, 0) start and the cut are all inside the check): the thrust
//! at every knot of either curve, the total impulse, and the drag at every Mach number RocketPy
//! sampled. A disagreement beyond the tolerances below is an error of the tool, naming the case
//! and the file.
//!
//! # Tolerances, and why
//!
//! The file and RocketPy's normalized field hold the same decimal numbers, which both codes parse
//! to the same nearest doubles, so the knots agree exactly. What is left is arithmetic: the one
//! interpolated end point of a cut curve (RocketPy's is 17.00000000000034 N where hpr's is
//! 17 N, 3.4e-13 N apart), the trapezoid sums of the impulse, and the linear interpolation of a
//! drag table at RocketPy's sampled Mach numbers, each a few units in the last place (1e-16 of
//! the value, 1e-12 N on a 2 kN curve). The tolerances are a thousand times that and more:
//!
//! - [`THRUST_REL_TOL`] = 1e-9 of the curve's peak thrust on the largest thrust difference
//!   (2 µN on a 2 kN motor);
//! - [`IMPULSE_REL_TOL`] = 1e-9 on the total impulse, relative;
//! - [`CD_ABS_TOL`] = 1e-12 on C_D (values near 1, so ten thousand times the rounding).
//!
//! Any real disagreement is many orders larger: a point missed, moved or misread moves the thrust
//! by at least the files' last decimal (0.01 N in Valetudo's CSV, 0.001 N in the `.eng` files);
//! an uncut tail moves the burn time, which must agree to [`BURN_TIME_TOL_S`], and the impulse
//! (NDRT 2020's uncut tail is 0.14 N·s of 4895 N·s, 3e-5); a missing (0, 0) start moves the
//! impulse by 0.05% (Calisto's first 0.055 s); a drag row misread, a column swapped or a different
//! extrapolation moves C_D by at least the tables' last decimal, 1e-3 in Valetudo's tables and
//! 1e-9 in Calisto's.

use std::path::{Path, PathBuf};

use hpr_engine::motor::{parse_eng, ThrustCurve};
use hpr_engine::sim::Simulation;
use hpr_service::wire::parse_csv_curve;
use serde::Serialize;
use serde_json::Value;

use crate::ValidateError;

/// Largest thrust difference allowed between the curve hpr flies from a file and RocketPy's
/// curve as used, relative to the peak thrust (module doc).
pub const THRUST_REL_TOL: f64 = 1e-9;
/// Largest relative total-impulse difference allowed between the two (module doc).
pub const IMPULSE_REL_TOL: f64 = 1e-9;
/// Largest C_D difference allowed between the drag hpr flies from a file and RocketPy's sampled
/// table, at every sampled Mach number (module doc).
pub const CD_ABS_TOL: f64 = 1e-12;
/// Largest difference allowed between the burn times (the last knots) of the two curves, s: both
/// are the same decimal number read or the declared burn time, so they agree exactly, and this
/// allows the last place of a few seconds.
pub const BURN_TIME_TOL_S: f64 = 1e-12;

/// Where one input of a converted flight came from, and how it compares with what RocketPy flew.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct InputSource {
    /// Which input: `thrust`, `power_off_drag`, `power_on_drag`, or `parachutes` (one left out).
    pub input: &'static str,
    /// The file read, as the case names it (relative to the cases directory's parent); `None`
    /// when the normalized field was flown instead.
    pub file: Option<String>,
    /// What was done: read as it is, cut at the burn time, or why the normalized field was
    /// flown instead.
    pub note: String,
    /// The comparison with the normalized field, when a file was read.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub check: Option<CrossCheck>,
}

/// The curve hpr built from a file beside RocketPy's normalized field.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CrossCheck {
    /// How many points were compared (the knots of both thrust curves, or RocketPy's sampled
    /// Mach numbers).
    pub points: usize,
    /// Largest |hpr − RocketPy| over them: N for thrust, C_D for drag.
    pub max_abs_diff: f64,
    /// Where it is: the time (s) or the Mach number.
    pub at: f64,
    /// The allowed largest difference, in the same unit.
    pub tolerance: f64,
    /// Thrust only: hpr's burn time (its curve's last knot) less RocketPy's, s. Both curves are
    /// zero after their last knot, so a different end is a difference the knots alone miss.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub burn_time_diff_s: Option<f64>,
    /// Thrust only: (hpr's total impulse − that of RocketPy's curve as used) / the latter.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub impulse_rel_diff: Option<f64>,
    /// Thrust only: (hpr's total impulse − RocketPy's reported `total_impulse_Ns`) / the latter,
    /// reported beside the check.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub impulse_rel_diff_reported: Option<f64>,
}

/// A file's bytes as text, each byte the character of its ISO-8859-1 code point (the RASP
/// format's encoding; it is ASCII for every file here).
pub fn latin1(bytes: &[u8]) -> String {
    bytes.iter().map(|&b| char::from(b)).collect()
}

/// Reads a file that `case` names, relative to `data_root` (the cases directory's parent).
pub fn read_named(case: &str, data_root: &Path, rel: &str) -> Result<(PathBuf, Vec<u8>), ValidateError> {
    let path = data_root.join(rel);
    let bytes = std::fs::read(&path).map_err(|e| ValidateError::Read {
        path: path.display().to_string(),
        reason: format!("cannot read {rel:?}, named by case {case}: {e}"),
    })?;
    Ok((path, bytes))
}

/// The kind of a thrust file, from its extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ThrustFile {
    /// A RASP `.eng` file.
    Eng,
    /// A two-column CSV of time (s) and thrust (N).
    Csv,
}

impl ThrustFile {
    /// The kind of `name`, if hpr reads it.
    pub fn of(name: &str) -> Option<Self> {
        let lower = name.to_ascii_lowercase();
        if lower.ends_with(".eng") {
            Some(ThrustFile::Eng)
        } else if lower.ends_with(".csv") {
            Some(ThrustFile::Csv)
        } else {
            None
        }
    }

    /// The (t, F) points of the text, by hpr's own parser, and the curve hpr makes of them (with
    /// its (0, 0) start where the first point is later).
    pub fn curve(self, text: &str) -> Result<ThrustCurve, String> {
        match self {
            ThrustFile::Eng => {
                let motors = parse_eng(text.as_bytes()).map_err(|e| e.to_string())?;
                // RocketPy's `Motor.import_eng` reads one motor a file (every line after the first
                // header is a point), so a second motor has no RocketPy meaning.
                match motors.len() {
                    1 => Ok(motors.into_iter().next().map(|m| m.curve).ok_or("no motor in the file")?),
                    n => Err(format!("{n} motors in the file; RocketPy reads one")),
                }
            }
            ThrustFile::Csv => ThrustCurve::new(parse_csv_curve(text)?).map_err(|e| e.to_string()),
        }
    }

    /// The time of a data line, if the line is one (as hpr's parsers read lines: `.eng` two
    /// numbers after removing a `;` comment; CSV two numbers in the first two fields).
    fn data_time(self, line: &str) -> Option<f64> {
        match self {
            ThrustFile::Eng => {
                let content = line.split(';').next().unwrap_or("");
                let tokens: Vec<&str> = content.split_whitespace().collect();
                match tokens.as_slice() {
                    [t, f] if f.parse::<f64>().is_ok() => t.parse().ok(),
                    _ => None,
                }
            }
            ThrustFile::Csv => {
                let l = line.trim();
                if l.is_empty() || l.starts_with('#') {
                    return None;
                }
                let mut it = l.split([',', ';', '\t']).map(str::trim);
                let (t, f) = (it.next()?, it.next()?);
                f.parse::<f64>().ok()?;
                t.parse().ok()
            }
        }
    }
}

/// The text of a thrust file cut at `t_end_s` as RocketPy's `Motor.clip_thrust` cuts a curve:
/// every data line at or after the burn time dropped, and a comment and the point
/// (`t_end_s`, `f_end_n`) put after the last data line kept. Every other line is kept as it is.
pub fn cut_at_burn_time(kind: ThrustFile, text: &str, t_end_s: f64, f_end_n: f64) -> String {
    let lines: Vec<&str> = text.split_inclusive('\n').collect();
    let last_kept = lines.iter().rposition(|l| kind.data_time(l).is_some_and(|t| t < t_end_s));
    let (comment, point) = match kind {
        ThrustFile::Eng => (';', format!("{t_end_s} {f_end_n}")),
        ThrustFile::Csv => ('#', format!("{t_end_s},{f_end_n}")),
    };
    let added = format!(
        "{comment} hpr-validate: cut at the motor's declared burn_time {t_end_s} s as RocketPy cuts it (Motor.clip_thrust); later points dropped\n{point}\n"
    );
    let mut out = String::with_capacity(text.len() + added.len());
    if last_kept.is_none() {
        out += &added;
    }
    for (i, l) in lines.iter().enumerate() {
        if kind.data_time(l).is_some_and(|t| t >= t_end_s) {
            continue;
        }
        out += l;
        if Some(i) == last_kept {
            if !l.ends_with('\n') {
                out.push('\n');
            }
            out += &added;
        }
    }
    out
}

/// The burn time a motor declares, as RocketPy reads it (`tuple_handler`: a number t is (0, t),
/// a pair is (start, end)); `None` when it declares none.
pub fn declared_burn_time(v: &Value) -> Option<(f64, f64)> {
    match v {
        Value::Number(n) => Some((0.0, n.as_f64()?)),
        Value::Array(a) if a.len() == 2 => Some((a[0].as_f64()?, a[1].as_f64()?)),
        _ => None,
    }
}

/// Whether a drag declaration is a file hpr reads (a path ending in `.csv` or `.txt`).
pub fn is_drag_file(v: &Value) -> Option<&str> {
    let s = v.as_str()?;
    let lower = s.to_ascii_lowercase();
    (lower.ends_with(".csv") || lower.ends_with(".txt")).then_some(s)
}

/// The (Mach, C_D) rows of a drag file, by hpr's two-column CSV parser (a non-numeric first line
/// is a header), in the file's order.
pub fn drag_rows(text: &str) -> Result<Vec<(f64, f64)>, String> {
    parse_csv_curve(text)
}

/// Rows as RocketPy's `Function` holds them: sorted by their first column (`Function.set_source`
/// argsorts a 1-D table), with rows repeating the previous first value dropped (an exact repeat
/// changes nothing; a repeated Mach number or time with another value keeps its first row, where
/// RocketPy's linear interpolation would jump), so that hpr's tables, which need a strictly
/// increasing column, can hold them; and the note saying what was done ("read" when nothing).
pub fn sorted_rows(mut rows: Vec<(f64, f64)>) -> (Vec<(f64, f64)>, String) {
    let unsorted = rows.windows(2).filter(|w| w[1].0 < w[0].0).count();
    // A stable sort: rows of one value keep the file's order.
    rows.sort_by(|a, b| a.0.total_cmp(&b.0));
    let (mut repeats, mut conflicting) = (0, 0);
    let mut out: Vec<(f64, f64)> = Vec::with_capacity(rows.len());
    for r in rows {
        match out.last() {
            Some(&(x, y)) if x == r.0 => {
                repeats += 1;
                if y != r.1 {
                    conflicting += 1;
                }
            }
            _ => out.push(r),
        }
    }
    let mut done = Vec::new();
    if unsorted > 0 {
        done.push(format!("sorted ({unsorted} rows out of order), as RocketPy sorts it"));
    }
    if repeats > 0 {
        done.push(format!(
            "{repeats} rows repeating the row before's first value dropped ({conflicting} of them with another value)"
        ));
    }
    let note = if done.is_empty() { "read".to_string() } else { format!("read; {}", done.join("; ")) };
    (out, note)
}

/// A short description of a declaration that is not a file, for the note of a fallback.
pub fn describe(v: &Value) -> String {
    match v {
        Value::Null => "nothing".into(),
        Value::Number(n) => format!("the constant {n}"),
        Value::String(s) => format!("{s:?}"),
        Value::Array(_) => "an inline table".into(),
        Value::Object(o) => format!("an object ({})", o.keys().cloned().collect::<Vec<_>>().join(", ")),
        Value::Bool(b) => format!("{b}"),
    }
}

/// The thrust of the motor hpr built beside RocketPy's curve as used (`points`, s and N) and its
/// reported total impulse. The knots of both curves are compared: thrust is linear between knots
/// in both codes, so the largest difference of two such curves over their common burn is at one
/// of them; the burn times (where each drops to zero) are compared apart.
pub fn check_thrust(
    built: &ThrustCurve,
    points: &[(f64, f64)],
    reported_impulse_ns: Option<f64>,
) -> Result<CrossCheck, String> {
    // RocketPy's curve keeps a repeated point of its file (Defiance's 1.015 s); as a function it is
    // the curve without the repeat.
    let theirs =
        ThrustCurve::new(sorted_rows(points.to_vec()).0).map_err(|e| format!("RocketPy's curve as used: {e}"))?;
    let mut knots: Vec<f64> = built.knots_s().iter().chain(theirs.knots_s()).copied().collect();
    knots.sort_by(f64::total_cmp);
    knots.dedup();
    let (mut worst, mut at) = (0.0_f64, 0.0);
    for &t in &knots {
        let d = (built.thrust_n(t) - theirs.thrust_n(t)).abs();
        if d > worst || d.is_nan() {
            (worst, at) = (d, t);
        }
    }
    let peak = theirs.thrusts_n().iter().copied().fold(0.0, f64::max);
    let rel = |a: f64, b: f64| (a - b) / b;
    Ok(CrossCheck {
        points: knots.len(),
        max_abs_diff: worst,
        at,
        tolerance: THRUST_REL_TOL * peak,
        burn_time_diff_s: Some(built.burn_time_s() - theirs.burn_time_s()),
        impulse_rel_diff: Some(rel(built.total_impulse_ns(), theirs.total_impulse_ns())),
        impulse_rel_diff_reported: reported_impulse_ns.map(|i| rel(built.total_impulse_ns(), i)),
    })
}

/// Whether |x| is within `tol`; a NaN is not.
fn within(x: f64, tol: f64) -> bool {
    x.abs() <= tol
}

impl CrossCheck {
    /// Why the check fails, if it does.
    pub fn failure(&self) -> Option<String> {
        if !within(self.max_abs_diff, self.tolerance) {
            return Some(format!(
                "differs from RocketPy's by {:e} at {} (tolerance {:e})",
                self.max_abs_diff, self.at, self.tolerance
            ));
        }
        if let Some(d) = self.burn_time_diff_s.filter(|&d| !within(d, BURN_TIME_TOL_S)) {
            return Some(format!("burn time differs from RocketPy's by {d:e} s (tolerance {BURN_TIME_TOL_S:e} s)"));
        }
        match self.impulse_rel_diff {
            Some(d) if !within(d, IMPULSE_REL_TOL) => Some(format!(
                "total impulse differs from RocketPy's curve as used by {d:e} relative (tolerance {IMPULSE_REL_TOL:e})"
            )),
            _ => None,
        }
    }
}

/// The drag hpr built, power off or on, beside RocketPy's sampled table (`mach`, `cd`).
pub fn check_drag(sim: &Simulation, power_on: bool, mach: &[f64], cd: &[f64]) -> CrossCheck {
    // A computed drag has no table to compare: every point differs by NaN.
    let table = sim.vehicle.aero.drag.table(power_on);
    let (mut worst, mut at) = (0.0_f64, 0.0);
    for (&m, &c) in mach.iter().zip(cd) {
        let d = table.map_or(f64::NAN, |t| (t.at(m) - c).abs());
        if d > worst || d.is_nan() {
            (worst, at) = (d, m);
        }
    }
    CrossCheck {
        points: mach.len(),
        max_abs_diff: worst,
        at,
        tolerance: CD_ABS_TOL,
        burn_time_diff_s: None,
        impulse_rel_diff: None,
        impulse_rel_diff_reported: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Cutting a RASP text between two points keeps the earlier lines as they are and ends on
    /// the interpolated point, as RocketPy's `clip_thrust` does; hpr's parser reads the result.
    #[test]
    fn analytic_cut_eng_interpolates_end_point() {
        let text = "; test\nX1 75 621 0 2.475 4.323 T\n0.02 100\n3.35 100\n3.45 0\n";
        let full = ThrustFile::Eng.curve(text).expect("parses");
        let f_end = full.thrust_n(3.433);
        // 100 N falling linearly to 0 over 0.1 s: 100·(3.45 − 3.433)/0.1 = 17 N, to the rounding
        // of three operations on numbers of order 100 (1e-12).
        assert!((f_end - 17.0).abs() < 1e-12, "{f_end}");
        let cut = cut_at_burn_time(ThrustFile::Eng, text, 3.433, f_end);
        assert!(cut.starts_with("; test\nX1 75 621 0 2.475 4.323 T\n0.02 100\n3.35 100\n; hpr-validate"), "{cut}");
        assert!(!cut.contains("3.45 0"), "{cut}");
        let curve = ThrustFile::Eng.curve(&cut).expect("the cut text parses");
        // The knots: (0, 0) added, the two kept, the end point; the last is exactly the values
        // written (Rust prints the shortest text that reads back to the same double).
        assert_eq!(curve.knots_s(), &[0.0, 0.02, 3.35, 3.433]);
        assert_eq!(curve.thrusts_n()[3], f_end);
    }

    /// A CSV without a trailing newline is cut the same way, the end point on its own line.
    #[test]
    fn analytic_cut_csv_without_final_newline() {
        let text = "t,F\n0,10\n1,20\n2,0";
        let cut = cut_at_burn_time(ThrustFile::Csv, text, 1.5, 10.0);
        let curve = ThrustFile::Csv.curve(&cut).expect("the cut text parses");
        // Exactly the kept points and the end point: no arithmetic is involved.
        assert_eq!(curve.knots_s(), &[0.0, 1.0, 1.5]);
        assert_eq!(curve.thrusts_n(), &[10.0, 20.0, 10.0]);
    }
}
