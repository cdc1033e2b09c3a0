//! Motors on the wire: a thrust curve (inline points, a RASP `.eng` file's text, CSV text or
//! hpr's parametric curve), the masses and the propellant's layout (a lumped cylinder, BATES
//! grains, or a table of mass, centre and inertia against time for hybrid and liquid motors),
//! checked into the engine's `MotorMount`. Thrust below zero in a measured curve is clipped
//! (`ThrustCurve::new`, decision 0015).

use hpr_engine::motor::{self, Grains, Motor, Propellant, PropellantTable, TableInertia, ThrustCurve};
use hpr_engine::vehicle::MotorMount;
use serde::{Deserialize, Serialize};

use super::{err, finite, non_negative, positive, FieldError};

/// A motor at its station.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct MotorSpec {
    /// Station of the nozzle exit, m aft of the nose tip.
    pub nozzle_station_m: f64,
    /// Ignition time, s.
    #[serde(default)]
    pub ignition_s: f64,
    /// The thrust curve.
    pub thrust: ThrustSpec,
    /// Propellant mass, kg (default: the `.eng` file's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub propellant_mass_kg: Option<f64>,
    /// Dry mass, kg (default: the `.eng` file's total less propellant).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dry_mass_kg: Option<f64>,
    /// Centre of dry mass, m forward of the nozzle exit (default: half the motor's length).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dry_cg_m: Option<f64>,
    /// Dry inertia about the centre of dry mass: [transverse, axial], kg·m² (default: a solid
    /// cylinder of the motor's size).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dry_inertia_kg_m2: Option<[f64; 2]>,
    /// Motor length, m (default: the `.eng` file's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub length_m: Option<f64>,
    /// Motor diameter, m (default: the `.eng` file's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub diameter_m: Option<f64>,
    /// Propellant centre, m forward of the nozzle exit (lumped propellant; default mid-length).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub propellant_cg_m: Option<f64>,
    /// RocketPy `SolidMotor` grains; without them (and without a table) the propellant is a
    /// lumped cylinder.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub grains: Option<GrainsSpec>,
    /// The propellant's mass, centre and inertia against time (a hybrid or liquid motor, whose
    /// propellant does not burn away in proportion to the impulse); instead of
    /// `propellant_mass_kg`, `propellant_cg_m` and `grains`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub propellant_table: Option<PropellantTableSpec>,
    /// Nozzle exit radius, m.
    #[serde(default)]
    pub nozzle_exit_radius_m: f64,
    /// The pressure the curve was measured at, Pa (thrust is corrected to ambient pressure).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reference_pressure_pa: Option<f64>,
    /// Scales the curve's thrust so that its total impulse is this, N·s (default: the curve's
    /// own). Thrust-scaled: the burn time and the propellant stay, so the effective exhaust
    /// velocity changes with it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub total_impulse_ns: Option<f64>,
    /// A multiplier on the thrust at every point of the curve, after `total_impulse_ns`
    /// (default 1): the impulse scales with it, thrust-scaled as above. A sweep disperses a real
    /// curve's impulse coherently by dispersing this one factor.
    #[serde(default = "one", skip_serializing_if = "is_one")]
    pub thrust_factor: f64,
}

fn is_one(v: &f64) -> bool {
    *v == 1.0
}

/// Grain data (RocketPy `SolidMotor`).
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct GrainsSpec {
    /// Grain count.
    pub count: u32,
    /// Density, kg/m³.
    pub density_kg_m3: f64,
    /// Outer radius, m.
    pub outer_radius_m: f64,
    /// Initial inner radius, m.
    pub initial_inner_radius_m: f64,
    /// Initial height, m.
    pub initial_height_m: f64,
    /// Separation, m.
    pub separation_m: f64,
    /// Centre of the grain stack, m forward of the nozzle exit.
    pub cg_m: f64,
}

/// A propellant tabulated against time from ignition: mass (cubic Hermite on the mass flow
/// where it is given, linear otherwise), centre and inertia (linear), the first row held before
/// its time and the last after. Every time is a stop of the flight.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct PropellantTableSpec {
    /// Times from ignition, s, increasing; the last at or before burnout.
    pub t_s: Vec<f64>,
    /// Propellant mass at each time, kg, never increasing.
    pub mass_kg: Vec<f64>,
    /// Its mass flow at each time, kg/s (≤ 0): the mass is then the cubic Hermite through the
    /// masses with these slopes, which must keep it falling between samples.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass_flow_kg_s: Option<Vec<f64>>,
    /// Centre of the propellant's mass at each time, m forward of the nozzle exit.
    pub cg_m: Vec<f64>,
    /// Its [transverse, axial] inertia about its own centre at each time, kg·m² (default: a
    /// solid cylinder of the motor's `length_m` and `diameter_m`, which must then be given).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inertia_kg_m2: Option<Vec<[f64; 2]>>,
}

/// A thrust curve.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq, utoipa::ToSchema)]
#[serde(deny_unknown_fields, rename_all = "snake_case")]
pub enum ThrustSpec {
    /// Inline [[t, F], …] points, s and N.
    Points(Vec<[f64; 2]>),
    /// The text of a RASP `.eng` file, and which motor of it (default the first).
    Eng {
        /// File text.
        text: String,
        /// Designation to pick.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        designation: Option<String>,
    },
    /// Two-column CSV text: time (s), thrust (N); a non-numeric first line is a header.
    Csv(String),
    /// hpr's own parametric curve: a 5% rise, a linear burn from `start` to `end` of the
    /// average thrust, and a 5% tail-off, scaled to the total impulse.
    Parametric {
        /// Total impulse, N·s.
        total_impulse_ns: f64,
        /// Burn time, s.
        burn_time_s: f64,
        /// Thrust at the start of the burn over the average (1 neutral, >1 regressive).
        #[serde(default = "one")]
        start_over_average: f64,
    },
}

fn one() -> f64 {
    1.0
}

/// The curve with its thrust scaled to `total_impulse_ns` (if given), then by `factor`: every
/// thrust value times one number, so the curve's shape and burn time stay and its trapezoid
/// impulse, linear in the thrust values, scales by exactly that number.
fn scale_thrust(
    mut points: Vec<(f64, f64)>,
    total_impulse_ns: Option<f64>,
    factor: f64,
    path: &str,
) -> Result<Vec<(f64, f64)>, FieldError> {
    let mut k = positive(&format!("{path}.thrust_factor"), factor)?;
    if let Some(total) = total_impulse_ns {
        let total = positive(&format!("{path}.total_impulse_ns"), total)?;
        let mut impulse = 0.0;
        let mut prev = (0.0, 0.0);
        for &(t, f) in &points {
            impulse += 0.5 * (prev.1 + f) * (t - prev.0);
            prev = (t, f);
        }
        if !(impulse > 0.0 && impulse.is_finite()) {
            return Err(err(format!("{path}.total_impulse_ns"), "the curve has no impulse to scale"));
        }
        k *= total / impulse;
    }
    if k != 1.0 {
        for p in &mut points {
            p.1 *= k;
        }
    }
    Ok(points)
}

fn motor_err(prefix: &str, e: motor::MotorError) -> FieldError {
    match e {
        motor::MotorError::Invalid { field, reason } => err(format!("{prefix}.{field}"), reason),
        motor::MotorError::Eng { line, reason } => {
            err(format!("{prefix}.thrust.eng.text"), format!("line {line}: {reason}"))
        }
        #[allow(unreachable_patterns)]
        other => err(prefix, other.to_string()),
    }
}

/// A table's error on the wire's names: `propellant.table.x[i]` is `propellant_table.x[i]`, and
/// the engine's `mass_flow_kg_s` is the wire's too.
fn table_err(prefix: &str, e: motor::MotorError) -> FieldError {
    match e {
        motor::MotorError::Invalid { field, reason } => {
            err(format!("{prefix}.{}", field.replacen("propellant.table.", "propellant_table.", 1)), reason)
        }
        other => motor_err(prefix, other),
    }
}

/// Parses two-column CSV text of (t, F).
pub fn parse_csv_curve(text: &str) -> Result<Vec<(f64, f64)>, String> {
    let mut pts = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let mut it = line.split([',', ';', '\t']).map(str::trim);
        let (a, b) = (it.next().unwrap_or(""), it.next().unwrap_or(""));
        match (a.parse::<f64>(), b.parse::<f64>()) {
            (Ok(t), Ok(f)) => pts.push((t, f)),
            _ if i == 0 && pts.is_empty() => continue, // a header line
            _ => return Err(format!("line {}: expected two numbers, got {line:?}", i + 1)),
        }
    }
    Ok(pts)
}

/// hpr's parametric curve (see [`ThrustSpec::Parametric`]).
pub fn parametric_curve(total_impulse_ns: f64, burn_time_s: f64, start_over_average: f64) -> Vec<(f64, f64)> {
    // Shape on unit time and unit average: rise over 5%, linear from s to 2 − s over the
    // middle, tail-off over the last 5%; then scaled so the integral is the total impulse.
    let s = start_over_average;
    let e = 2.0 - s;
    let shape = [(0.0, 0.0), (0.05, s), (0.95, e), (1.0, 0.0)];
    let area: f64 = shape.windows(2).map(|w| 0.5 * (w[0].1 + w[1].1) * (w[1].0 - w[0].0)).sum();
    let k = total_impulse_ns / (area * burn_time_s);
    shape.iter().map(|(t, f)| (t * burn_time_s, f * k)).collect()
}

impl MotorSpec {
    pub(super) fn to_engine(&self, path: &str) -> Result<MotorMount, FieldError> {
        let p = |f: &str| format!("{path}.{f}");
        let mut eng_dims: Option<(f64, f64, f64, f64)> = None; // (diameter, length, propellant, total)
        let points: Vec<(f64, f64)> = match &self.thrust {
            ThrustSpec::Points(v) => v.iter().map(|r| (r[0], r[1])).collect(),
            ThrustSpec::Csv(text) => parse_csv_curve(text).map_err(|e| err(p("thrust.csv"), e))?,
            ThrustSpec::Eng { text, designation } => {
                // The file's bytes are ISO-8859-1; JSON carried them as characters, so each
                // character below U+0100 is its byte again.
                let bytes: Vec<u8> =
                    text.chars().map(|c| if (c as u32) < 0x100 { c as u32 as u8 } else { b'?' }).collect();
                let motors = motor::parse_eng(&bytes).map_err(|e| motor_err(path, e))?;
                let m = match designation {
                    Some(d) => motors
                        .into_iter()
                        .find(|m| &m.designation == d)
                        .ok_or_else(|| err(p("thrust.eng.designation"), "no motor of that designation in the file"))?,
                    None => {
                        motors.into_iter().next().ok_or_else(|| err(p("thrust.eng.text"), "no motor in the file"))?
                    }
                };
                eng_dims = Some((m.diameter_m, m.length_m, m.propellant_mass_kg, m.total_mass_kg));
                m.curve.knots_s().iter().copied().zip(m.curve.thrusts_n().iter().copied()).collect()
            }
            ThrustSpec::Parametric { total_impulse_ns, burn_time_s, start_over_average } => {
                positive(&p("thrust.parametric.total_impulse_ns"), *total_impulse_ns)?;
                positive(&p("thrust.parametric.burn_time_s"), *burn_time_s)?;
                // The curve's first knot is at 5% of the burn; knots must be a resolvable
                // interval apart (motor::MIN_KNOT_SPACING_S).
                let shortest = 20.0 * hpr_engine::motor::MIN_KNOT_SPACING_S;
                if *burn_time_s < shortest {
                    return Err(err(
                        p("thrust.parametric.burn_time_s"),
                        format!("must be at least {shortest} s: the curve's knots would be closer than the integrator resolves"),
                    ));
                }
                if !(*start_over_average > 0.0 && *start_over_average < 2.0) {
                    return Err(err(p("thrust.parametric.start_over_average"), "must be between 0 and 2"));
                }
                parametric_curve(*total_impulse_ns, *burn_time_s, *start_over_average)
            }
        };
        let points = scale_thrust(points, self.total_impulse_ns, self.thrust_factor, path)?;
        let curve = ThrustCurve::new(points).map_err(|e| match e {
            motor::MotorError::Invalid { field, reason } => err(format!("{path}.thrust.{field}"), reason),
            other => motor_err(path, other),
        })?;
        if self.propellant_table.is_some() {
            for (given, field) in [
                (self.propellant_mass_kg.is_some(), "propellant_mass_kg"),
                (self.propellant_cg_m.is_some(), "propellant_cg_m"),
                (self.grains.is_some(), "grains"),
            ] {
                if given {
                    return Err(err(p(field), "not with propellant_table, which gives the propellant"));
                }
            }
        }
        let prop_mass = match (self.propellant_mass_kg, eng_dims, &self.grains) {
            (None, None, None) if self.propellant_table.is_some() => f64::NAN, // from the table below
            (Some(m), _, _) => positive(&p("propellant_mass_kg"), m)?,
            (None, Some((_, _, m, _)), _) => m,
            (None, None, Some(_)) => f64::NAN, // from the grains below
            (None, None, None) => return Err(err(p("propellant_mass_kg"), "required without a .eng file or grains")),
        };
        let length = match (self.length_m, eng_dims) {
            (Some(l), _) => positive(&p("length_m"), l)?,
            (None, Some((_, l, _, _))) => l,
            (None, None) => f64::NAN,
        };
        let diameter = match (self.diameter_m, eng_dims) {
            (Some(d), _) => positive(&p("diameter_m"), d)?,
            (None, Some((d, _, _, _))) => d,
            (None, None) => f64::NAN,
        };
        let dry_mass = match (self.dry_mass_kg, eng_dims) {
            (Some(m), _) => non_negative(&p("dry_mass_kg"), m)?,
            (None, Some((_, _, mp, mt))) => mt - mp,
            (None, None) => return Err(err(p("dry_mass_kg"), "required without a .eng file")),
        };
        let need_size = |what: &str| err(p(what), "required without a .eng file (or give length_m and diameter_m)");
        let dry_cg = match self.dry_cg_m {
            Some(c) => finite(&p("dry_cg_m"), c)?,
            None if length.is_finite() => 0.5 * length,
            None => return Err(need_size("dry_cg_m")),
        };
        let dry_inertia = match self.dry_inertia_kg_m2 {
            Some([t, a]) => {
                (non_negative(&p("dry_inertia_kg_m2[0]"), t)?, non_negative(&p("dry_inertia_kg_m2[1]"), a)?)
            }
            None if length.is_finite() && diameter.is_finite() => {
                // A solid cylinder of the motor's size (Lumped: the same convention as the propellant).
                let r = 0.5 * diameter;
                (dry_mass * (3.0 * r * r + length * length) / 12.0, 0.5 * dry_mass * r * r)
            }
            None => return Err(need_size("dry_inertia_kg_m2")),
        };
        let propellant = match (&self.grains, &self.propellant_table) {
            (_, Some(tab)) => {
                let inertia = match &tab.inertia_kg_m2 {
                    Some(v) => TableInertia::Given(v.iter().map(|r| (r[0], r[1])).collect()),
                    None if length.is_finite() && diameter.is_finite() => {
                        TableInertia::Cylinder { length_m: length, radius_m: 0.5 * diameter }
                    }
                    None => {
                        return Err(err(
                            p("propellant_table.inertia_kg_m2"),
                            "required without the motor's length_m and diameter_m",
                        ))
                    }
                };
                Propellant::Table(Box::new(
                    PropellantTable::new(
                        tab.t_s.clone(),
                        tab.mass_kg.clone(),
                        tab.mass_flow_kg_s.clone(),
                        tab.cg_m.clone(),
                        inertia,
                    )
                    .map_err(|e| table_err(path, e))?,
                ))
            }
            (Some(g), None) => Propellant::Grains(Grains {
                count: g.count,
                density_kg_m3: g.density_kg_m3,
                outer_radius_m: g.outer_radius_m,
                initial_inner_radius_m: g.initial_inner_radius_m,
                initial_height_m: g.initial_height_m,
                separation_m: g.separation_m,
                cg_m: g.cg_m,
            }),
            (None, None) => {
                if !(length.is_finite() && diameter.is_finite()) {
                    return Err(need_size("length_m"));
                }
                Propellant::Lumped {
                    mass_kg: prop_mass,
                    cg_m: self
                        .propellant_cg_m
                        .map(|c| finite(&p("propellant_cg_m"), c))
                        .transpose()?
                        .unwrap_or(0.5 * length),
                    length_m: length,
                    radius_m: 0.5 * diameter,
                }
            }
        };
        let motor = Motor {
            curve,
            propellant,
            dry_mass_kg: dry_mass,
            dry_cg_m: dry_cg,
            dry_inertia_kgm2: dry_inertia,
            nozzle_exit_radius_m: non_negative(&p("nozzle_exit_radius_m"), self.nozzle_exit_radius_m)?,
            reference_pressure_pa: self
                .reference_pressure_pa
                .map(|v| positive(&p("reference_pressure_pa"), v))
                .transpose()?,
        };
        motor.validate().map_err(|e| motor_err(path, e))?;
        Ok(MotorMount {
            motor,
            nozzle_station_m: finite(&p("nozzle_station_m"), self.nozzle_station_m)?,
            ignition_s: non_negative(&p("ignition_s"), self.ignition_s)?,
        })
    }
}
