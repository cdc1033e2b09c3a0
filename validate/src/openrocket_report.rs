//! The OpenRocket comparison's bars (issue 10), its JSON lines, a plain table and the Markdown of
//! `docs/validation-openrocket.md`.
//!
//! # The bars, and why these tolerances
//!
//! - [`CN_ALPHA_TOL`] = [`CP_TOL`] = 3 % on C_Nα and the centre of pressure at Mach ≤ 0.5 and
//!   α = 0, on every design the tool builds. Both codes start from Barrowman (1967) there; what
//!   is left is the fin correlation's form (OpenRocket's Diederich fit with its own
//!   compressibility factor, Niskanen 2013 eq. 3.44) and the interference factor, each a percent
//!   or two on a typical fin set. 3 % of the centre is about a tenth of a calibre on a rocket of
//!   ten calibres, the margin a flyer reads.
//! - [`CD_TOL`] = 10 % on the total C_D below Mach 0.8 at α = 0 (OpenRocket's C_D does not
//!   depend on α): skin friction is an empirical law on an estimated roughness (Niskanen 2013,
//!   eq. 3.81–3.83) and base drag an empirical fit (eq. 3.94); two buildups from the same
//!   sources agree to a few percent, and 10 % is the spread between drag estimates that a flyer
//!   already accepts.
//! - [`APOGEE_TOL`] = 5 % on the calm apogee of every single-stage design built: with the same
//!   masses, motor, rod and air, the apogee moves by about half the relative change of C_D for
//!   these rockets, so 10 % of drag is about 5 % of height.

use serde::Serialize;
use serde_json::json;

use crate::openrocket_compare::{CoefficientLine, DesignResult, FlightLine};

/// Relative tolerance on C_Nα, Mach ≤ 0.5, α = 0 (module doc).
pub const CN_ALPHA_TOL: f64 = 0.03;
/// Relative tolerance on the centre of pressure from the nose tip, Mach ≤ 0.5, α = 0.
pub const CP_TOL: f64 = 0.03;
/// Relative tolerance on the total C_D below Mach 0.8, α = 0.
pub const CD_TOL: f64 = 0.10;
/// Relative tolerance on the calm apogee of a single-stage design.
pub const APOGEE_TOL: f64 = 0.05;
/// The largest Mach number of the C_Nα and CP bars.
pub const LIFT_BAR_MAX_MACH: f64 = 0.5;
/// The Mach number the C_D bar stays below.
pub const CD_BAR_BELOW_MACH: f64 = 0.8;

/// What OpenRocket 23.09 computes, for reading the differences (its methods do not change with
/// hpr's).
const OPENROCKET_METHODS: &str = "What OpenRocket 23.09 computes (Niskanen 2013, ch. 3; `BarrowmanCalculator` and the \
`*Calc` classes of its aerodynamics package, read for the methods): noses and transitions C_Nα = 2 ΔA/A_ref at every \
Mach number, plus body lift growing with sin α (so its secant slope at α ≠ 0 includes it); fin sets by Diederich's \
planform correlation with β = √(1 − M²) to Mach 0.9 (eq. 3.44), Busemann's third-order strip theory from Mach 1.5, and \
a polynomial between; the fin-body interference 1 + r/(s + r); each fin at its own roll angle to the flow, \
sin² of it per fin, so that a one- or two-fin set lifts by its orientation (0 to 2 fins' worth at θ = 0) where a \
roll-averaged model gives n/2; the drag as skin friction (turbulent with a roughness limit, the fineness and \
thickness corrections), nose and fin pressure drag, base drag (0.12 + 0.13 M²) or 0.25/M on each aft step, with no \
power-on base drag.\n\n";

/// Why the normal force parts from OpenRocket's past Mach 1.5 (OpenRocket's method is fixed; the
/// numbers are in the tables above).
const PAST_MACH_ONE: &str = "From Mach 1.5 hpr's C_Nα is 20 to 80 % above OpenRocket's and its centre of pressure up to a fifth \
further aft (the component tables at Mach 2 below: the fin sets alone differ, the noses agree exactly). The sources side \
with hpr. OpenRocket takes a fin's supersonic slope as (A_fin/A_ref)(K₁ + K₂α + K₃α²) with \
K₁ = 2/β (Niskanen 2013, eqs. 3.41–3.47): Busemann's pressure coefficient of one surface inclined at α. A flat plate has \
two faces, compressed below and expanded above, whose pressure coefficients are ±K₁α + K₂α² ± K₃α³, so its normal force \
is 2K₁α + 2K₃α³: the linear term is Ackeret's 4α/β (Ackeret 1925; Liepmann and Roshko 1957, ch. 8), twice \
OpenRocket's. hpr uses the two faces with the tip's Mach-cone loss (Bonney 1947), which lands between OpenRocket's value \
and the two-dimensional one. Between Mach 0.9 and 1.5 both codes blend, so the differences there are of their joins. \
The drag agrees within a few percent to Mach 3, and so does the supersonic flight (`supersonic_sim2`, Mach 1.15): a \
calm, near-vertical flight barely uses the normal force.\n\n";

/// (hpr − OpenRocket)/|OpenRocket|.
pub fn rel(hpr: Option<f64>, openrocket: Option<f64>) -> Option<f64> {
    match (hpr, openrocket) {
        (Some(h), Some(o)) if o != 0.0 => Some((h - o) / o.abs()),
        _ => None,
    }
}

/// One bar on one design: the worst difference over the rows it covers.
#[derive(Clone, Debug, Serialize)]
pub struct Bar {
    /// `cn_alpha`, `cp`, `cd_total`, `apogee`.
    pub bar: &'static str,
    /// The design.
    pub design: String,
    /// The worst relative difference (hpr − OpenRocket)/OpenRocket; `None` where hpr gives no
    /// value (which fails the bar).
    pub worst_rel: Option<f64>,
    /// Where the worst is (`Mach 0.30`), or why there is none.
    pub at: String,
    /// The tolerance.
    pub tolerance: f64,
}

impl Bar {
    /// Whether the bar holds.
    pub fn holds(&self) -> bool {
        self.worst_rel.is_some_and(|w| w.abs() <= self.tolerance)
    }
}

fn worst<'a>(
    lines: impl Iterator<Item = &'a CoefficientLine>,
    pick: impl Fn(&crate::openrocket_compare::Coeffs) -> Option<f64>,
) -> (Option<f64>, String) {
    let mut out: (Option<f64>, String) = (None, "hpr gives no value".into());
    let mut missing = false;
    for l in lines {
        match rel(pick(&l.hpr), pick(&l.openrocket)) {
            Some(r) if out.0.is_none_or(|w| r.abs() > w.abs()) => out = (Some(r), format!("Mach {:.2}", l.mach)),
            Some(_) => {}
            None => missing = true,
        }
    }
    if missing {
        return (None, "hpr gives no value at some rows".into());
    }
    out
}

/// Every bar of every design the tool built (unbuilt designs are listed, not scored).
pub fn bars(all: &[DesignResult]) -> Vec<Bar> {
    let mut out = Vec::new();
    for d in all.iter().filter(|d| d.unsupported.is_none()) {
        let lift = || d.coefficients.iter().filter(|l| l.aoa_deg == 0.0 && l.mach <= LIFT_BAR_MAX_MACH);
        let (w, at) = worst(lift(), |c| c.cn_alpha_per_rad);
        out.push(Bar { bar: "cn_alpha", design: d.design.clone(), worst_rel: w, at, tolerance: CN_ALPHA_TOL });
        let (w, at) = worst(lift(), |c| c.cp_x_m);
        out.push(Bar { bar: "cp", design: d.design.clone(), worst_rel: w, at, tolerance: CP_TOL });
        let drag = d.coefficients.iter().filter(|l| l.aoa_deg == 0.0 && l.mach < CD_BAR_BELOW_MACH);
        let (w, at) = worst(drag, |c| c.cd_total);
        out.push(Bar { bar: "cd_total", design: d.design.clone(), worst_rel: w, at, tolerance: CD_TOL });
        if d.stage_count == 1 {
            let calm = d.flights.iter().find(|f| f.flight == "calm");
            let (w, at) = match calm {
                Some(f) => (rel(f.hpr.apogee_m, f.openrocket.apogee_m), "calm".to_string()),
                None => (
                    None,
                    d.flight_errors
                        .iter()
                        .find(|e| e.flight == "calm")
                        .map_or("no calm flight".into(), |e| format!("not flown: {}", e.error)),
                ),
            };
            out.push(Bar { bar: "apogee", design: d.design.clone(), worst_rel: w, at, tolerance: APOGEE_TOL });
        }
    }
    out
}

/// The JSON lines: per design, Mach and α; per flight; a line per design the tool cannot build,
/// per flight it cannot fly, and the launch mass check.
pub fn json_lines(all: &[DesignResult]) -> Result<Vec<String>, serde_json::Error> {
    let mut out = Vec::new();
    for d in all {
        if let Some(why) = &d.unsupported {
            out.push(serde_json::to_string(&json!({ "design": d.design, "unsupported": why }))?);
            continue;
        }
        for l in &d.coefficients {
            out.push(serde_json::to_string(l)?);
        }
        for f in &d.flights {
            out.push(serde_json::to_string(f)?);
        }
        for e in &d.flight_errors {
            out.push(serde_json::to_string(e)?);
        }
        if let Some(m) = &d.mass {
            out.push(serde_json::to_string(&json!({ "design": d.design, "launch": m }))?);
        }
    }
    Ok(out)
}

fn pct(r: Option<f64>) -> String {
    r.map_or("—".into(), |r| format!("{:+.1} %", 100.0 * r))
}

fn num(v: Option<f64>, digits: usize) -> String {
    v.map_or("—".into(), |v| format!("{v:.digits$}"))
}

fn row_at(d: &DesignResult, mach: f64, aoa: f64) -> Option<&CoefficientLine> {
    d.coefficients.iter().find(|l| l.mach == mach && l.aoa_deg == aoa)
}

fn flight<'a>(d: &'a DesignResult, name: &str) -> Option<&'a FlightLine> {
    d.flights.iter().find(|f| f.flight == name)
}

/// A plain table: a line per design.
pub fn table(all: &[DesignResult]) -> String {
    let mut s = String::new();
    for d in all {
        if let Some(why) = &d.unsupported {
            s += &format!("{:<42} NOT BUILT: {why}\n", d.design);
            continue;
        }
        let r = row_at(d, 0.3, 0.0);
        let c = |f: &dyn Fn(&crate::openrocket_compare::Coeffs) -> Option<f64>| {
            r.map_or("—".into(), |r| {
                format!(
                    "{} vs {} ({})",
                    num(f(&r.hpr), 4),
                    num(f(&r.openrocket), 4),
                    pct(rel(f(&r.hpr), f(&r.openrocket)))
                )
            })
        };
        s += &format!(
            "{:<42} M0.3: CNa {}  CP {}  CD {}\n",
            d.design,
            c(&|x| x.cn_alpha_per_rad),
            c(&|x| x.cp_x_m),
            c(&|x| x.cd_total)
        );
        for f in &d.flights {
            s += &format!(
                "{:<42}   {}: apogee {} vs {} m ({})\n",
                "",
                f.flight,
                num(f.hpr.apogee_m, 1),
                num(f.openrocket.apogee_m, 1),
                pct(rel(f.hpr.apogee_m, f.openrocket.apogee_m))
            );
        }
        for e in &d.flight_errors {
            s += &format!("{:<42}   {}: NOT FLOWN: {}\n", "", e.flight, e.error);
        }
    }
    let b = bars(all);
    let held = b.iter().filter(|b| b.holds()).count();
    s += &format!("bars: {held} of {} hold\n", b.len());
    s
}

/// The Markdown of `docs/validation-openrocket.md`.
pub fn markdown(all: &[DesignResult]) -> String {
    let mut s = String::new();
    s += "# hpr against OpenRocket 23.09\n\n";
    s += "Generated by `cargo run --release -p hpr-validate -- openrocket --cases ../shared/reference/openrocket --markdown`; \
do not edit by hand. The converter and the tolerances are documented in `validate/src/openrocket.rs`, \
`validate/src/openrocket_compare.rs` and `validate/src/openrocket_report.rs`. The reference data is OpenRocket 23.09 \
(its `BarrowmanCalculator` at ISA sea level, and its own flights) on its example designs \
(`openrocket/README.md` and `openrocket/aero/README.md` of the reference folder).\n\n";
    s += "Differences are (hpr − OpenRocket)/OpenRocket. OpenRocket's centre of pressure is `cp_x_m_weighted_sum`. \
A \"—\" is a value hpr does not compute yet.\n\n";

    // The bars.
    let b = bars(all);
    s += "## The bars (issue 10)\n\n";
    s += "| Bar | Tolerance | Design | Worst difference | Where | Verdict |\n|---|---|---|---|---|---|\n";
    for x in &b {
        let name = match x.bar {
            "cn_alpha" => "C_Nα, Mach ≤ 0.5, α = 0",
            "cp" => "CP, Mach ≤ 0.5, α = 0",
            "cd_total" => "C_D, Mach < 0.8, α = 0",
            _ => "calm apogee",
        };
        s += &format!(
            "| {name} | {:.0} % | {} | {} | {} | {} |\n",
            100.0 * x.tolerance,
            x.design,
            pct(x.worst_rel),
            x.at.replace('|', "/"),
            if x.holds() { "holds" } else { "FAILS" }
        );
    }
    let held = b.iter().filter(|b| b.holds()).count();
    s += &format!("\n{held} of {} bars hold.\n\n", b.len());

    // Where the normal force differs most, component by component.
    s += "### The largest component difference in C_Nα, per design\n\n";
    for d in all.iter().filter(|d| d.unsupported.is_none()) {
        for (mach, comps) in &d.components {
            let worst = comps
                .iter()
                .filter_map(|c| Some((c, c.hpr.cn_alpha_per_rad? - c.openrocket.cn_alpha_per_rad?)))
                .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()));
            if let Some((c, diff)) = worst.filter(|w| w.1.abs() > 1e-3) {
                s += &format!(
                    "- {} at Mach {mach}: {} ({}), hpr {} against {} ({diff:+.3} on A_ref)\n",
                    d.design,
                    c.name,
                    c.kind,
                    num(c.hpr.cn_alpha_per_rad, 3),
                    num(c.openrocket.cn_alpha_per_rad, 3)
                );
            }
        }
    }
    s += "\n";
    s += OPENROCKET_METHODS;

    // Not built.
    let unbuilt: Vec<&DesignResult> = all.iter().filter(|d| d.unsupported.is_some()).collect();
    s += "## Designs the tool cannot build yet\n\n";
    if unbuilt.is_empty() {
        s += "None.\n\n";
    } else {
        for d in unbuilt {
            s += &format!("- **{}**: {}\n", d.design, d.unsupported.as_deref().unwrap_or_default());
        }
        s += "\n";
    }

    // Per design at Mach 0.3.
    s += "## Each design at Mach 0.3, α = 0, and its calm flight\n\n";
    s += "| Design | C_Nα hpr / OR | CP hpr / OR, m | C_D hpr / OR | Calm apogee hpr / OR, m | On OR's C_D, m | Launch mass, CG hpr − OR |\n|---|---|---|---|---|---|---|\n";
    for d in all.iter().filter(|d| d.unsupported.is_none()) {
        let r = row_at(d, 0.3, 0.0);
        let pair = |f: &dyn Fn(&crate::openrocket_compare::Coeffs) -> Option<f64>, digits: usize| {
            r.map_or("—".into(), |r| {
                format!(
                    "{} / {} ({})",
                    num(f(&r.hpr), digits),
                    num(f(&r.openrocket), digits),
                    pct(rel(f(&r.hpr), f(&r.openrocket)))
                )
            })
        };
        let ap = |name: &str| {
            flight(d, name).map_or_else(
                || "not flown".to_string(),
                |f| {
                    format!(
                        "{} / {} ({})",
                        num(f.hpr.apogee_m, 1),
                        num(f.openrocket.apogee_m, 1),
                        pct(rel(f.hpr.apogee_m, f.openrocket.apogee_m))
                    )
                },
            )
        };
        let mass = d.mass.as_ref().map_or("—".into(), |m| {
            let flown = m.openrocket_flight_first_row.map_or(String::new(), |(t, _, cg)| {
                format!(" (OR's flight at {t} s: {:+.2} mm)", 1e3 * (m.hpr_launch_cg_x_m - cg))
            });
            format!(
                "{:+.1e} kg, {:+.2} mm{flown}",
                m.hpr_launch_mass_kg - m.openrocket_launch_mass_kg,
                1e3 * (m.hpr_launch_cg_x_m - m.openrocket_launch_cg_x_m)
            )
        });
        s += &format!(
            "| {} | {} | {} | {} | {} | {} | {} |\n",
            d.design,
            pair(&|c| c.cn_alpha_per_rad, 3),
            pair(&|c| c.cp_x_m, 4),
            pair(&|c| c.cd_total, 3),
            ap("calm"),
            ap("calm_openrocket_drag"),
            mass
        );
    }
    s +=
        "\n\"On OR's C_D\" flies the same rocket on OpenRocket's own C_D against Mach (its table at α = 0) with hpr's \
normal force: it separates the flight (masses, motor, rod, air, integration) from the drag.\n\n";
    let errors: Vec<_> = all.iter().flat_map(|d| d.flight_errors.iter()).collect();
    if !errors.is_empty() {
        s += "Flights not flown:\n\n";
        for e in errors {
            s += &format!("- {} `{}`: {}\n", e.design, e.flight, e.error);
        }
        s += "\n";
    }

    // Flights in full.
    s += "## Flights\n\n| Design | Flight | Apogee hpr / OR, m | Max speed hpr / OR, m/s | Time to apogee hpr / OR, s | Max Mach hpr / OR |\n|---|---|---|---|---|---|\n";
    for d in all {
        for f in &d.flights {
            s += &format!(
                "| {} | `{}` | {} / {} ({}) | {} / {} ({}) | {} / {} ({}) | {} / {} |\n",
                d.design,
                f.flight,
                num(f.hpr.apogee_m, 1),
                num(f.openrocket.apogee_m, 1),
                pct(rel(f.hpr.apogee_m, f.openrocket.apogee_m)),
                num(f.hpr.max_speed_m_s, 1),
                num(f.openrocket.max_speed_m_s, 1),
                pct(rel(f.hpr.max_speed_m_s, f.openrocket.max_speed_m_s)),
                num(f.hpr.time_to_apogee_s, 2),
                num(f.openrocket.time_to_apogee_s, 2),
                pct(rel(f.hpr.time_to_apogee_s, f.openrocket.time_to_apogee_s)),
                num(f.hpr_max_mach, 3),
                num(f.openrocket_max_mach, 3),
            );
        }
    }
    s += "\n";

    // Past Mach 1.
    s += "## Past Mach 1\n\n| Design | Mach | C_Nα hpr / OR | CP hpr / OR, m | C_D hpr / OR |\n|---|---|---|---|---|\n";
    for d in all.iter().filter(|d| d.unsupported.is_none()) {
        for mach in [1.1, 1.5, 2.0, 3.0] {
            if let Some(r) = row_at(d, mach, 0.0) {
                s += &format!(
                    "| {} | {mach} | {} / {} ({}) | {} / {} ({}) | {} / {} ({}) |\n",
                    d.design,
                    num(r.hpr.cn_alpha_per_rad, 3),
                    num(r.openrocket.cn_alpha_per_rad, 3),
                    pct(rel(r.hpr.cn_alpha_per_rad, r.openrocket.cn_alpha_per_rad)),
                    num(r.hpr.cp_x_m, 4),
                    num(r.openrocket.cp_x_m, 4),
                    pct(rel(r.hpr.cp_x_m, r.openrocket.cp_x_m)),
                    num(r.hpr.cd_total, 3),
                    num(r.openrocket.cd_total, 3),
                    pct(rel(r.hpr.cd_total, r.openrocket.cd_total)),
                );
            }
        }
    }
    s += "\n";
    s += PAST_MACH_ONE;

    // The component breakdown.
    s += "## Component by component\n\n";
    s += "OpenRocket's components from its force analysis (drag on all instances); hpr's summed over the components \
built from each. OpenRocket's CP of a component whose C_Nα is 0 is an artefact and left out.\n\n";
    for d in all.iter().filter(|d| d.unsupported.is_none()) {
        for (mach, comps) in &d.components {
            s += &format!("### {}, Mach {mach}, α = 0\n\n", d.design);
            s += "| Component | Kind | C_Nα hpr / OR | CP hpr / OR, m | C_D friction hpr / OR | pressure hpr / OR | base hpr / OR |\n|---|---|---|---|---|---|---|\n";
            for c in comps {
                s += &format!(
                    "| {} | {} | {} / {} | {} / {} | {} / {} | {} / {} | {} / {} |\n",
                    c.name.replace('|', "/"),
                    c.kind,
                    num(c.hpr.cn_alpha_per_rad, 4),
                    num(c.openrocket.cn_alpha_per_rad, 4),
                    num(c.hpr.cp_x_m, 4),
                    num(c.openrocket.cp_x_m, 4),
                    num(c.hpr.cd_friction, 4),
                    num(c.openrocket.cd_friction, 4),
                    num(c.hpr.cd_pressure, 4),
                    num(c.openrocket.cd_pressure, 4),
                    num(c.hpr.cd_base, 4),
                    num(c.openrocket.cd_base, 4),
                );
            }
            s += "\n";
        }
    }
    s
}
