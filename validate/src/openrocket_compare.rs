//! hpr beside OpenRocket 23.09 on OpenRocket's own example designs: each design's coefficients
//! at every row of its table (the same Mach number, angle of attack and sea-level air), and its
//! calm flight, measured as OpenRocket measures it.
//!
//! - **Coefficients.** hpr's come from `Airframe::coefficients` on the converted airframe, in
//!   the air of the table (`atmosphere`: OpenRocket's speed of sound and viscosity). OpenRocket's
//!   C_Nα, C_D and its split are the row's `totals`; its centre of pressure is
//!   `cp_x_m_weighted_sum` (Σ CNα_i x_i / Σ CNα_i, which equals `totals.cp_x_m` except where
//!   OpenRocket's running average drops a couple: aero/README.md, "Known OpenRocket quirk").
//! - **Flights.** `calm` flies the design on hpr's own aerodynamics; `calm_openrocket_drag` flies
//!   the same rocket on OpenRocket's C_D against Mach (its table at α = 0) with hpr's normal force,
//!   which separates the flight (masses, motor, rod, air) from the drag. Heights are the centre of
//!   dry mass's rise from the pad (OpenRocket's altitude starts at 0 on the pad); the largest
//!   speed and the time are taken up to apogee. OpenRocket 23.09 has no power-on base drag, so
//!   hpr keeps the whole base under power too (`full_base_drag_under_power`).
//! - The built rocket's launch mass and centre of mass are put beside OpenRocket's
//!   (`configuration.launch_mass_kg`, `launch_cg_x_m`), so that a difference in flight is not one
//!   of mass models.

use hpr_engine::aero::report::ReportAir;
use hpr_engine::aero::{Aerodynamics, LiftKind};
use hpr_engine::frames::{Body, Vec3};
use hpr_engine::recorder::{Event, EventKind, Phase, Recorder, RecorderStop, Sample};
use hpr_engine::sim::Simulation;
use hpr_service::wire::{AeroSpec, Flight};
use serde::Serialize;
use serde_json::Value;

use crate::openrocket::{flight_record, BuiltRocket, Design, MotorIndex, ReferenceDir};
use crate::ValidateError;

/// One side's coefficients in a row; `None` where that code gives none.
#[derive(Clone, Debug, Default, Serialize, PartialEq)]
pub struct Coeffs {
    /// Normal-force slope (secant C_N/α at α ≠ 0), per rad.
    pub cn_alpha_per_rad: Option<f64>,
    /// Centre of pressure, m aft of the nose tip.
    pub cp_x_m: Option<f64>,
    /// Total drag.
    pub cd_total: Option<f64>,
    /// Skin friction.
    pub cd_friction: Option<f64>,
    /// Pressure drag.
    pub cd_pressure: Option<f64>,
    /// Base drag.
    pub cd_base: Option<f64>,
}

/// A row of a design's table, both codes.
#[derive(Clone, Debug, Serialize)]
pub struct CoefficientLine {
    /// The design.
    pub design: String,
    /// Mach number.
    pub mach: f64,
    /// Angle of attack, degrees.
    pub aoa_deg: f64,
    /// hpr.
    pub hpr: Coeffs,
    /// OpenRocket.
    pub openrocket: Coeffs,
}

/// One component's share at a row, both codes (the report's breakdown).
#[derive(Clone, Debug, Serialize)]
pub struct ComponentLine {
    /// OpenRocket's component name.
    pub name: String,
    /// OpenRocket's kind.
    pub kind: String,
    /// hpr.
    pub hpr: Coeffs,
    /// OpenRocket (drag on all instances; C_Nα and CP as OpenRocket sums them; CP `None` where
    /// its C_Nα is 0, where OpenRocket's CP is an artefact).
    pub openrocket: Coeffs,
}

/// What a flight measured.
#[derive(Clone, Debug, Default, Serialize, PartialEq)]
pub struct FlightMetrics {
    /// Apogee above the pad, m.
    pub apogee_m: Option<f64>,
    /// Largest speed up to apogee, m/s.
    pub max_speed_m_s: Option<f64>,
    /// Time of apogee from launch, s.
    pub time_to_apogee_s: Option<f64>,
}

/// A flight, both codes.
#[derive(Clone, Debug, Serialize)]
pub struct FlightLine {
    /// The design.
    pub design: String,
    /// `calm`, `calm_openrocket_drag`, `supersonic`, …
    pub flight: String,
    /// hpr.
    pub hpr: FlightMetrics,
    /// OpenRocket.
    pub openrocket: FlightMetrics,
    /// OpenRocket's largest Mach number.
    pub openrocket_max_mach: Option<f64>,
    /// hpr's largest Mach number up to apogee.
    pub hpr_max_mach: Option<f64>,
}

/// A flight that could not be flown.
#[derive(Clone, Debug, Serialize)]
pub struct FlightError {
    /// The design.
    pub design: String,
    /// The flight.
    pub flight: String,
    /// Why.
    pub error: String,
}

/// The built rocket's launch mass and centre against OpenRocket's.
#[derive(Clone, Debug, Serialize)]
pub struct MassCheck {
    /// hpr's launch mass (airframe and motors at ignition), kg.
    pub hpr_launch_mass_kg: f64,
    /// OpenRocket's `configuration.launch_mass_kg`.
    pub openrocket_launch_mass_kg: f64,
    /// hpr's launch centre of mass, m aft of the nose tip.
    pub hpr_launch_cg_x_m: f64,
    /// OpenRocket's `configuration.launch_cg_x_m`.
    pub openrocket_launch_cg_x_m: f64,
    /// OpenRocket's own flight at its first recorded time (`flights/timeseries/…calm.csv`): the
    /// time, s, mass, kg, and centre of mass, m. `MassCalculator.calculateLaunch` and the
    /// simulation do not always agree on the motor's place (see the report).
    pub openrocket_flight_first_row: Option<(f64, f64, f64)>,
}

/// The components at one Mach number (α = 0).
pub type Breakdown = (f64, Vec<ComponentLine>);

/// Everything found for one design.
#[derive(Clone, Debug, Serialize)]
pub struct DesignResult {
    /// The design.
    pub design: String,
    /// Stages, from the geometry (`stage_count`).
    pub stage_count: u64,
    /// Why the tool cannot build it, when it cannot.
    pub unsupported: Option<String>,
    /// Its table, row by row.
    pub coefficients: Vec<CoefficientLine>,
    /// Per component at the breakdown rows (each Mach of [`BREAKDOWN_MACH`], α = 0).
    pub components: Vec<Breakdown>,
    /// The flights flown.
    pub flights: Vec<FlightLine>,
    /// The flights that could not be.
    pub flight_errors: Vec<FlightError>,
    /// The launch mass check, when a flight was built.
    pub mass: Option<MassCheck>,
}

/// The Mach numbers of the per-component breakdown (α = 0): subsonic and supersonic, both in
/// every design's table.
pub const BREAKDOWN_MACH: [f64; 2] = [0.3, 2.0];

fn opt(v: &Value) -> Option<f64> {
    v.as_f64()
}

/// OpenRocket's side of a row.
fn openrocket_coeffs(row: &Value) -> Coeffs {
    let t = &row["totals"];
    Coeffs {
        cn_alpha_per_rad: opt(&t["cn_alpha_per_rad"]),
        cp_x_m: opt(&row["cp_x_m_weighted_sum"]).or_else(|| opt(&t["cp_x_m"])),
        cd_total: opt(&t["cd_total"]),
        cd_friction: opt(&t["cd_friction"]),
        cd_pressure: opt(&t["cd_pressure"]),
        cd_base: opt(&t["cd_base"]),
    }
}

/// hpr's coefficients at every row of the design's table.
fn coefficient_lines(
    design: &Design,
    rocket: &BuiltRocket,
) -> Result<(Vec<CoefficientLine>, Vec<Breakdown>), ValidateError> {
    let (airframe, aero) =
        rocket.spec.build().map_err(|e| ValidateError::Build { reason: format!("{}: {e}", design.name) })?;
    // The table's air: OpenRocket's ISA sea level (its speed of sound, density and viscosity).
    let rho = design.num_at("/atmosphere/density_kgpm3")?;
    let air = ReportAir {
        density_kg_m3: rho,
        viscosity_pa_s: rho * design.num_at("/atmosphere/kinematic_viscosity_m2ps")?,
        sound_speed_m_s: design.num_at("/atmosphere/speed_of_sound_mps")?,
    };
    let cg = airframe.mass_properties().cg_station_m;
    let rows = design.doc["table"].as_array().ok_or_else(|| ValidateError::Field {
        case: design.name.clone(),
        field: "table".into(),
        reason: "missing".into(),
    })?;
    let mut lines = Vec::new();
    let mut components = Vec::new();
    for (i, row) in rows.iter().enumerate() {
        let (Some(mach), Some(aoa)) = (row["mach"].as_f64(), row["aoa_deg"].as_f64()) else {
            return Err(ValidateError::Field {
                case: design.name.clone(),
                field: format!("table[{i}]"),
                reason: "mach or aoa_deg missing".into(),
            });
        };
        let c = aero.coefficients(mach, aoa.to_radians(), cg, &air);
        lines.push(CoefficientLine {
            design: design.name.clone(),
            mach,
            aoa_deg: aoa,
            hpr: Coeffs {
                cn_alpha_per_rad: Some(c.cn_alpha_per_rad),
                cp_x_m: c.cp_station_m,
                cd_total: Some(c.cd_total),
                cd_friction: c.cd_friction,
                cd_pressure: c.cd_pressure,
                cd_base: c.cd_base,
            },
            openrocket: openrocket_coeffs(row),
        });
        if BREAKDOWN_MACH.contains(&mach) && aoa == 0.0 {
            components.push((mach, component_lines(rocket, row, &aero, mach)));
        }
    }
    Ok((lines, components))
}

/// The normal-force slopes of hpr's components at `mach`, α = 0, with the component index
/// each lift surface names (`fin set (components[3])`) and its station. A one- or two-fin set
/// lifts across its own plane only: its slope in the x–z plane of the coefficient table is the
/// slope times the xx term of its roll-position matrix. Body lift has no slope at α = 0.
fn surface_slopes(aero: &Aerodynamics, mach: f64) -> Vec<(usize, f64, f64)> {
    let lift = &aero.lift;
    (0..lift.names().len())
        .filter_map(|k| {
            let (c, x) = lift.surface_at(k, mach);
            let c = match lift.kinds()[k] {
                LiftKind::Slope => c,
                LiftKind::Directional([xx, _, _]) => c * xx,
                LiftKind::BodyLift => return None,
            };
            let i = lift.names()[k].rsplit_once("components[")?.1.split(']').next()?.parse().ok()?;
            Some((i, c, x))
        })
        .collect()
}

/// The per-component breakdown: OpenRocket's non-assembly components, each beside the hpr
/// components built from it (normal force summed; hpr's drag is not split by component).
fn component_lines(rocket: &BuiltRocket, row: &Value, aero: &Aerodynamics, mach: f64) -> Vec<ComponentLine> {
    let slopes = surface_slopes(aero, mach);
    let mut out = Vec::new();
    for comp in row["components"].as_array().map(Vec::as_slice).unwrap_or(&[]) {
        if comp["assembly"].as_bool() == Some(true) {
            continue;
        }
        let name = comp["name"].as_str().unwrap_or_default().to_string();
        let ours: Vec<_> = slopes.iter().filter(|(i, _, _)| rocket.origin.get(*i) == Some(&name)).collect();
        let cna = (!ours.is_empty()).then(|| ours.iter().map(|s| s.1).sum::<f64>());
        let moment = (!ours.is_empty()).then(|| ours.iter().map(|s| s.1 * s.2).sum::<f64>());
        let or_cna = opt(&comp["cn_alpha_per_rad"]);
        out.push(ComponentLine {
            name,
            kind: comp["kind"].as_str().unwrap_or_default().to_string(),
            hpr: Coeffs {
                cn_alpha_per_rad: cna.or(Some(0.0)),
                cp_x_m: match (cna, moment) {
                    (Some(n), Some(m)) if n != 0.0 => Some(m / n),
                    _ => None,
                },
                cd_total: None,
                cd_friction: None,
                cd_pressure: None,
                cd_base: None,
            },
            openrocket: Coeffs {
                cn_alpha_per_rad: or_cna,
                cp_x_m: or_cna.filter(|v| *v != 0.0).and(opt(&comp["cp_x_m"])),
                cd_total: opt(&comp["cd_per_instance"]).zip(opt(&comp["active_instances"])).map(|(a, b)| a * b),
                cd_friction: opt(&comp["cd_friction_all_instances"]),
                cd_pressure: opt(&comp["cd_pressure_all_instances"]),
                cd_base: opt(&comp["cd_base_all_instances"]),
            },
        });
    }
    out
}

/// Watches a flight: the centre of dry mass's rise from the pad, the largest speed and Mach up
/// to apogee, and the apogee's time.
struct Watch {
    dry: Vec3<Body>,
    earth: hpr_engine::earth::Earth,
    h0: f64,
    apogee: Option<(f64, f64)>,
    max_speed: f64,
    max_mach: f64,
}

impl Watch {
    fn see(&mut self, s: &Sample) {
        if self.apogee.is_none() && s.phase != Phase::Pad {
            self.max_speed = self.max_speed.max(s.velocity_of(&self.dry).norm());
            self.max_mach = self.max_mach.max(s.mach);
        }
    }
}

impl Recorder for Watch {
    fn step(&mut self, s: &Sample) -> Result<(), RecorderStop> {
        self.see(s);
        Ok(())
    }
    fn event(&mut self, e: &Event) -> Result<(), RecorderStop> {
        self.see(&e.sample);
        if matches!(e.kind, EventKind::Apogee) && self.apogee.is_none() {
            let h = self.earth.height_m(&e.sample.position_of(&self.dry)) - self.h0;
            self.apogee = Some((h, e.sample.t_s));
        }
        Ok(())
    }
}

/// Builds a converted flight as hpr flies it for this comparison: the whole base under power
/// (OpenRocket 23.09), and the rail lengthened so that the rocket is freed when it has travelled
/// OpenRocket's rod length (hpr frees it when its last guide leaves the rail).
pub fn simulation(flight: &Flight, rod_length_m: f64) -> Result<Simulation, ValidateError> {
    let build = |f: &Flight| {
        let mut sim = f.build().map_err(|e| ValidateError::Build { reason: e.to_string() })?;
        sim.settings.full_base_drag_under_power = true;
        Ok::<_, ValidateError>(sim)
    };
    let sim = build(flight)?;
    let extra = rod_length_m - sim.rail_exit_travel_m();
    if extra.abs() < 1e-12 {
        return Ok(sim);
    }
    let mut f = flight.clone();
    f.launch.rail_length_m += extra;
    build(&f)
}

/// Flies a simulation and measures it; with the largest Mach number up to apogee.
pub fn fly(sim: &Simulation) -> Result<(FlightMetrics, f64), ValidateError> {
    let dry = sim.vehicle.dry().cg();
    let p0 = crate::measure::dry_cg_on_pad(sim);
    let mut w = Watch {
        dry,
        earth: sim.env.earth.clone(),
        h0: sim.env.earth.height_m(&p0),
        apogee: None,
        max_speed: 0.0,
        max_mach: 0.0,
    };
    sim.run(&mut w).map_err(|e| ValidateError::Flight { reason: e.to_string() })?;
    let metrics = FlightMetrics {
        apogee_m: w.apogee.map(|a| a.0),
        max_speed_m_s: w.apogee.map(|_| w.max_speed),
        time_to_apogee_s: w.apogee.map(|a| a.1),
    };
    Ok((metrics, w.max_mach))
}

fn openrocket_metrics(record: &Value, key: &str) -> FlightMetrics {
    let r = &record[key];
    FlightMetrics {
        apogee_m: opt(&r["apogee_m"]),
        max_speed_m_s: opt(&r["max_velocity_mps"]),
        time_to_apogee_s: opt(&r["time_to_apogee_s"]),
    }
}

/// The time, mass and centre of mass of the first row of OpenRocket's calm time series.
fn first_row(reference: &std::path::Path, design: &Design, sim_index: u64) -> Option<(f64, f64, f64)> {
    let stem = design.path.file_stem()?.to_str()?;
    let path = reference.join(format!("flights/timeseries/{stem}.sim{sim_index}.calm.csv"));
    let text = std::fs::read_to_string(path).ok()?;
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next()?.split(',').collect();
    let col = |name: &str| head.iter().position(|h| h.trim() == name);
    let (t, m, cg) = (col("Time [s]")?, col("Mass [kg]")?, col("CG location [m]")?);
    let row: Vec<&str> = lines.next()?.split(',').collect();
    let at = |i: usize| row.get(i)?.trim().parse::<f64>().ok();
    Some((at(t)?, at(m)?, at(cg)?))
}

/// The launch mass and centre of the built flight at ignition.
fn mass_check(design: &Design, sim: &Simulation) -> Option<MassCheck> {
    let burning = vec![false; sim.vehicle.motors.len()];
    let p = sim.vehicle.mass_props(0.0, &burning);
    Some(MassCheck {
        hpr_launch_mass_kg: p.m_kg,
        openrocket_launch_mass_kg: design.num_at("/configuration/launch_mass_kg").ok()?,
        hpr_launch_cg_x_m: -p.r.z(),
        openrocket_launch_cg_x_m: design.num_at("/configuration/launch_cg_x_m").ok()?,
        openrocket_flight_first_row: None,
    })
}

/// Everything for one design file.
pub fn compare_design(
    reference: &std::path::Path,
    path: &std::path::Path,
    motors: &MotorIndex,
    flights: &[Value],
    supersonic: &[Value],
) -> Result<DesignResult, ValidateError> {
    let design = Design::load(path)?;
    let mut out = DesignResult {
        design: design.name.clone(),
        stage_count: design.doc["stage_count"].as_u64().unwrap_or(1),
        unsupported: None,
        coefficients: Vec::new(),
        components: Vec::new(),
        flights: Vec::new(),
        flight_errors: Vec::new(),
        mass: None,
    };
    let rocket = match design.rocket() {
        Ok(r) => r,
        Err(e) => {
            out.unsupported = Some(e.to_string());
            return Ok(out);
        }
    };
    match coefficient_lines(&design, &rocket) {
        Ok((lines, comps)) => {
            out.coefficients = lines;
            out.components = comps;
        }
        Err(e) => {
            out.unsupported = Some(e.to_string());
            return Ok(out);
        }
    }
    let mut plan: Vec<(String, &Value, &str, &str, bool)> = Vec::new();
    if let Some(rec) = flight_record(flights, design.file()) {
        plan.push(("calm".into(), rec, "calm_options", "calm_events", false));
        plan.push(("calm_openrocket_drag".into(), rec, "calm_options", "calm_events", true));
    } else {
        out.flight_errors.push(FlightError {
            design: design.name.clone(),
            flight: "calm".into(),
            error: format!("no record of {:?} in flights/examples_sim0.json", design.file()),
        });
    }
    for rec in supersonic.iter().filter(|r| r["file"].as_str() == Some(design.file())) {
        let tag = format!("supersonic_sim{}", rec["sim_index"].as_u64().unwrap_or(0));
        plan.push((tag.clone(), rec, "calm_options", "calm_events", false));
        plan.push((format!("{tag}_openrocket_drag"), rec, "calm_options", "calm_events", true));
    }
    for (name, rec, options, events, openrocket_drag) in plan {
        let supersonic_run = name.starts_with("supersonic");
        let result = (|| {
            let mut conv = design.flight(&rocket, motors, rec, options, events)?;
            if openrocket_drag {
                conv.flight.rocket.aerodynamics =
                    AeroSpec { power_off_drag: Some(design.openrocket_drag()?), ..conv.flight.rocket.aerodynamics };
            }
            let sim = simulation(&conv.flight, conv.rod_length_m)?;
            if !supersonic_run && out.mass.is_none() {
                out.mass = mass_check(&design, &sim).map(|mut m| {
                    m.openrocket_flight_first_row =
                        first_row(reference, &design, rec["sim_index"].as_u64().unwrap_or(0));
                    m
                });
            }
            fly(&sim)
        })();
        match result {
            Ok((hpr, mach)) => out.flights.push(FlightLine {
                design: design.name.clone(),
                flight: name,
                hpr,
                openrocket: openrocket_metrics(rec, "calm"),
                openrocket_max_mach: opt(&rec["calm"]["max_mach"]),
                hpr_max_mach: Some(mach),
            }),
            Err(e) => {
                out.flight_errors.push(FlightError { design: design.name.clone(), flight: name, error: e.to_string() })
            }
        }
    }
    Ok(out)
}

/// Every design in the reference folder, in file order. A design that cannot be read or built
/// is a result with its reason; only a missing folder or index is an error.
pub fn run_dir(dir: &std::path::Path) -> Result<Vec<DesignResult>, ValidateError> {
    let reference = ReferenceDir::new(dir)?;
    let motors = reference.motors()?;
    let flights = reference.flights()?;
    let supersonic = reference.supersonic_flights().unwrap_or_default();
    let mut out = Vec::new();
    for path in reference.design_files()? {
        out.push(compare_design(dir, &path, &motors, &flights, &supersonic)?);
    }
    Ok(out)
}
