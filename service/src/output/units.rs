//! Feet for people. A field's name carries its unit (`_m`, `_m_s`, `_m_s2`), so the imperial
//! name and factor follow from the name alone; everything else (seconds, degrees, Mach,
//! newtons, kilograms) is shown as it is.

use super::record::{json_cell, Cell, Record};
use super::Units;

/// Metres in a foot, exactly (the international foot of 1959; NIST SP 811, 2008, B.8).
pub const M_PER_FT: f64 = 0.3048;

/// A quantity's unit as its name ends: the imperial suffix and the factor from SI, or None
/// where the unit stays.
pub fn imperial(name: &str) -> Option<(String, f64)> {
    for (si, ft) in [("_m_s2", "_ft_s2"), ("_m_s", "_ft_s"), ("_m", "_ft")] {
        if let Some(stem) = name.strip_suffix(si) {
            return Some((format!("{stem}{ft}"), 1.0 / M_PER_FT));
        }
    }
    None
}

/// A length's, speed's or acceleration's unit label in `units` ("m", "ft", "m/s", ...), from
/// its SI suffix.
pub fn label(si_suffix: &str, units: Units) -> &'static str {
    match (si_suffix, units) {
        ("m", Units::Si) => "m",
        ("m", Units::Imperial) => "ft",
        ("m_s", Units::Si) => "m/s",
        ("m_s", Units::Imperial) => "ft/s",
        ("m_s2", Units::Si) => "m/s²",
        ("m_s2", Units::Imperial) => "ft/s²",
        _ => "",
    }
}

/// The factor from SI to `units` for a length, speed or acceleration.
pub fn factor(units: Units) -> f64 {
    match units {
        Units::Si => 1.0,
        Units::Imperial => 1.0 / M_PER_FT,
    }
}

fn scale(c: Cell<'_>, k: f64, buf: &mut Vec<Option<f64>>) -> Option<f64> {
    match c {
        Cell::F64(x) => Some(x * k),
        Cell::OptF64(x) => x.map(|x| x * k),
        Cell::OptF64s(xs) => {
            buf.extend(xs.iter().map(|x| x.map(|x| x * k)));
            None
        }
        Cell::F64s(xs) => {
            buf.extend(xs.iter().map(|x| Some(x * k)));
            None
        }
        _ => None,
    }
}

/// A record as a pretty JSON object in `units` (the CLI's `--format summary`): SI as serde
/// writes it, or with lengths, speeds and accelerations in feet and their names so changed.
pub fn pretty<R: Record + serde::Serialize>(r: &R, units: Units) -> String {
    if units == Units::Si {
        return serde_json::to_string_pretty(r).expect("numbers serialize");
    }
    let mut out = String::from("{\n");
    let mut first = true;
    r.cells(|i, c| {
        let name = R::FIELDS[i];
        let mut value = Vec::new();
        let shown = match imperial(name) {
            Some((ft_name, k)) => {
                let mut list = Vec::new();
                match scale(c, k, &mut list) {
                    Some(x) => json_cell(&mut value, Cell::F64(x)),
                    None if matches!(c, Cell::OptF64(None)) => json_cell(&mut value, c),
                    None => json_cell(&mut value, Cell::OptF64s(&list)),
                }
                ft_name
            }
            None => {
                json_cell(&mut value, c);
                name.to_string()
            }
        };
        if !first {
            out.push_str(",\n");
        }
        first = false;
        out.push_str(&format!("  \"{shown}\": {}", String::from_utf8(value).expect("json is utf-8")));
    });
    out.push_str("\n}");
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Names map by their unit suffix, the longest first, and 1 ft is 0.3048 m.
    #[test]
    fn regress_imperial_names_by_suffix() {
        assert_eq!(imperial("apogee_agl_m").unwrap().0, "apogee_agl_ft");
        assert_eq!(imperial("impact_speed_m_s").unwrap().0, "impact_speed_ft_s");
        assert_eq!(imperial("max_accel_m_s2").unwrap().0, "max_accel_ft_s2");
        assert!(imperial("apogee_time_s").is_none() && imperial("static_margin_cal").is_none());
        assert!((imperial("x_m").unwrap().1 * 1000.0 - 3280.839895013123).abs() < 1e-9);
    }
}
