//! A RocketPy 1.13.0 case description (`<case>_inputs.json` of the reference data) turned into
//! an hpr [`Flight`], and the few things about the case that the comparison needs beside it
//! (RocketPy's rail-exit travel, its trigger heights, where each input came from).
//!
//! The converted [`Flight`] alone reproduces the flight: `hpr fly` on its JSON (written by
//! `hpr-validate rocketpy --dump-flights DIR`) flies what the comparison flies; the comparison
//! only adds two user events to measure RocketPy's rail exit and impact.
//!
//! The case's normalized fields (reference README, "Reading an inputs file") give the surfaces
//! with their geometry and positions, the masses, the rail buttons, the parachutes, the rail and
//! the environments. The motor and drag files a case names (relative to the cases directory's
//! parent) are read and put on the wire as text or rows, so that hpr's own parsers fly them, cut
//! at the motor's declared burn time as RocketPy cuts them; a declaration that is not a file
//! falls back to the normalized field; each file read is checked against the normalized field
//! (`crate::sources`). The decision is `docs/decisions/0011-whole-flight-comparison.md`.
//!
//! Positions. RocketPy measures a rocket's positions along its user axis, `tail_to_nose`
//! (σ = +1, increasing towards the nose) or `nose_to_tail` (σ = −1), from an origin of the
//! example's choosing; the nose cone's position is its tip. A position z is therefore the
//! station s = σ (z_nose − z) aft of the nose tip. A motor measures its own positions from its
//! own origin along `nozzle_to_combustion_chamber` (κ = +1) or `combustion_chamber_to_nozzle`
//! (κ = −1), so a motor position p is κ (p − p_nozzle) forward of the nozzle exit (RocketPy
//! 1.13.0 `Motor.__init__`, the `_csys` factor).

use std::f64::consts::PI;
use std::path::{Path, PathBuf};

use hpr_service::wire::{
    AeroSpec, BodyTubeSpec, CdSpec, ComponentSpec, EnvironmentSpec, FinSetSpec, Flight, GrainsSpec, GravitySpec,
    LaunchSpec, MassOverrideSpec, MotorSpec, NormalForceSpec, NoseConeSpec, NoseShapeSpec, ParachuteSpec, PartMassSpec,
    RailButtonSpec, RocketSpec, SettingsSpec, ThrustSpec, TransitionSpec, TriggerSpec, WindSpec,
};
use serde_json::Value;

use crate::sources::{self, InputSource, ThrustFile};
use crate::ValidateError;

/// Outer diameter given to each rail button, m. RocketPy's buttons are points on the axis; hpr's
/// guides need a positive extent (`rocket.rs` refuses 0), so each button becomes a 1 mm guide
/// centred on RocketPy's position. 1 mm moves hpr's own rail-exit point by 0.5 mm, which the
/// comparison does not use (it measures RocketPy's rail exit by a user event).
pub const BUTTON_DIAMETER_M: f64 = 1e-3;

/// Which drag the flight flies: RocketPy's `drag_variants` key.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DragVariant {
    /// `a`: the drag the example ships (flown as the table RocketPy sampled).
    A,
    /// `b`: a constant C_D of 0.5, power on and off.
    B,
}

impl DragVariant {
    /// The key in `drag_variants`.
    pub fn key(self) -> &'static str {
        match self {
            DragVariant::A => "a",
            DragVariant::B => "b",
        }
    }
    /// From the key.
    pub fn from_key(k: &str) -> Option<Self> {
        match k {
            "a" => Some(DragVariant::A),
            "b" => Some(DragVariant::B),
            _ => None,
        }
    }
}

/// A converted motor, where its thrust came from, and RocketPy's curve as used (s, N).
type MotorParts = (MotorSpec, InputSource, Vec<(f64, f64)>);

/// A RocketPy case, read.
#[derive(Clone, Debug)]
pub struct Case {
    /// The case's name (`calisto`).
    pub name: String,
    /// Its `<case>_inputs.json`.
    pub inputs_path: PathBuf,
    /// The document.
    pub inputs: Value,
    /// Where the files the case names are found: the parent of the cases directory (a case names
    /// `data/motors/…` as the reference data keeps RocketPy's `data/` folder beside `cases/`).
    pub data_root: PathBuf,
}

/// One flight of a case converted for hpr.
#[derive(Clone, Debug)]
pub struct Converted {
    /// The wire description hpr flies. It carries the case's gravity (Somigliana, or NDRT 2020's
    /// constant 9.81 m/s² on the turning WGS84 Earth, as RocketPy keeps its Coriolis terms with a
    /// constant gravity: `Flight.u_dot_generalized`, `- 2 (w_earth × v)`) and the parachutes'
    /// trigger heights raised by [`Converted::trigger_lift_m`], so its JSON alone reproduces
    /// the flight.
    pub flight: Flight,
    /// Where the thrust and the drag came from (the file read, or why the normalized field was
    /// flown) and how each file compares with what RocketPy flew.
    pub inputs: Vec<InputSource>,
    /// RocketPy's `effective_1rl`: the travel along the rail at which it frees the rocket,
    /// rail length − |z_nozzle − z_upper button| (RocketPy 1.13.0 `Flight.effective_1rl`;
    /// its out-of-rail event fires when the centre of dry mass has moved that far).
    pub rail_exit_travel_m: f64,
    /// Heights of the parachutes' height triggers, m above the ground as RocketPy measures
    /// them (the centre of dry mass's rise since launch), in `flight.parachutes` order; `None`
    /// for other triggers. hpr measures its trigger heights from the site, so the flight's
    /// triggers are these plus [`Converted::trigger_lift_m`].
    pub trigger_heights_m: Vec<Option<f64>>,
    /// The centre of dry mass's height above the site on the pad, m: what the flight's height
    /// triggers add to RocketPy's.
    pub trigger_lift_m: f64,
}

impl Case {
    /// Reads `<dir>/<name>_inputs.json`.
    pub fn load(path: &Path) -> Result<Self, ValidateError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| ValidateError::Read { path: path.display().to_string(), reason: e.to_string() })?;
        let inputs: Value = serde_json::from_str(&text)
            .map_err(|e| ValidateError::Read { path: path.display().to_string(), reason: format!("not JSON: {e}") })?;
        let file = path.file_name().and_then(|n| n.to_str()).unwrap_or_default();
        let name = file.strip_suffix("_inputs.json").unwrap_or(file).to_string();
        // The directory of the inputs file, made absolute so that its parent exists for `.`.
        let dir = path.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
        let dir = std::fs::canonicalize(dir)
            .map_err(|e| ValidateError::Read { path: dir.display().to_string(), reason: e.to_string() })?;
        let data_root = dir.parent().map(Path::to_path_buf).unwrap_or(dir);
        Ok(Case { name, inputs_path: path.to_path_buf(), inputs, data_root })
    }

    fn field_err(&self, field: &str, reason: impl Into<String>) -> ValidateError {
        ValidateError::Field { case: self.name.clone(), field: field.to_string(), reason: reason.into() }
    }

    /// The number at a `/`-separated JSON pointer below the document.
    fn num_at(&self, v: &Value, pointer: &str) -> Result<f64, ValidateError> {
        v.pointer(pointer).and_then(Value::as_f64).ok_or_else(|| self.field_err(pointer, "missing or not a number"))
    }

    fn str_at<'a>(&self, v: &'a Value, pointer: &str) -> Result<&'a str, ValidateError> {
        v.pointer(pointer).and_then(Value::as_str).ok_or_else(|| self.field_err(pointer, "missing or not a string"))
    }

    /// The environment keys the case defines (`calm`, `wind5W`, …).
    pub fn environment_keys(&self) -> Vec<String> {
        self.inputs["environments"].as_object().map(|o| o.keys().cloned().collect()).unwrap_or_default()
    }

    /// Converts the case for one drag variant and one environment.
    pub fn convert(&self, drag: DragVariant, environment: &str) -> Result<Converted, ValidateError> {
        let doc = &self.inputs;
        let rocket = &doc["rocket"];
        let sigma = match self.str_at(rocket, "/coordinate_system_orientation")? {
            "tail_to_nose" => 1.0,
            "nose_to_tail" => -1.0,
            other => {
                return Err(self.field_err("rocket.coordinate_system_orientation", format!("unknown axis {other:?}")))
            }
        };
        let surfaces = rocket["aerodynamic_surfaces"]
            .as_array()
            .ok_or_else(|| self.field_err("rocket.aerodynamic_surfaces", "missing or not a list"))?;
        let z_of = |s: &Value| self.num_at(s, "/position_rocket_frame_xyz/2");
        let nose = surfaces
            .iter()
            .find(|s| s["type"] == "NoseCone")
            .ok_or_else(|| self.field_err("rocket.aerodynamic_surfaces", "no nose cone"))?;
        let z_nose = z_of(nose)?;
        let station = |z: f64| sigma * (z_nose - z);
        let radius = self.num_at(rocket, "/radius_m")?;
        let nozzle_station = station(self.num_at(rocket, "/nozzle_position_m")?);
        let massless = PartMassSpec::Given { mass_kg: 0.0, cg_from_fore_m: None };

        // The surfaces, and the body tubes that join them. RocketPy has no body tubes; hpr's are
        // massless and carry no normal force (rocket.rs: body lift is not modeled), so they only
        // give the airframe a body from the nose's base to the nozzle, where the rail guides sit.
        let mut placed: Vec<(f64, ComponentSpec)> = Vec::new();
        let mut tails: Vec<(f64, f64, f64, f64)> = Vec::new(); // station, length, fore r, aft r
        let mut nose_end = 0.0;
        for (i, s) in surfaces.iter().enumerate() {
            let at = station(z_of(s)?);
            let path = format!("/rocket/aerodynamic_surfaces/{i}");
            match s["type"].as_str() {
                Some("NoseCone") => {
                    let kind = s["kind"].as_str().unwrap_or_default().replace([' ', '_', '-'], "").to_lowercase();
                    let shape = match kind.as_str() {
                        "vonkarman" => NoseShapeSpec::VonKarman,
                        "tangent" | "ogive" | "tangentogive" => NoseShapeSpec::Ogive,
                        "conical" | "cone" => NoseShapeSpec::Conical,
                        "elliptical" => NoseShapeSpec::Elliptical,
                        "lvhaack" => NoseShapeSpec::LvHaack,
                        "parabolic" => NoseShapeSpec::Parabolic,
                        "powerseries" if s["power"].as_f64() == Some(0.5) => NoseShapeSpec::PowerHalf,
                        other => {
                            return Err(self
                                .field_err(&format!("{path}/kind"), format!("nose kind {other:?} has no hpr shape")))
                        }
                    };
                    let length = self.num_at(s, "/length")?;
                    nose_end = at + length;
                    placed.push((
                        at,
                        ComponentSpec::NoseCone(NoseConeSpec {
                            station_m: at,
                            shape,
                            length_m: length,
                            base_radius_m: self.num_at(s, "/base_radius")?,
                            mass: massless.clone(),
                            ..Default::default()
                        }),
                    ));
                }
                Some("TrapezoidalFins") => {
                    // RocketPy's section slope is its airfoil table's slope at zero angle: the first
                    // segment of the linear interpolation it differentiates there (as in
                    // engine/tests/val_rocketpy_barrowman.rs, which checks the slopes it gives).
                    let slope = match s.get("airfoil").filter(|a| !a.is_null()) {
                        None => None,
                        Some(a) => {
                            let p = |i: usize, j: usize| self.num_at(a, &format!("/table_as_loaded/{i}/{j}"));
                            let per = (p(1, 1)? - p(0, 1)?) / (p(1, 0)? - p(0, 0)?);
                            Some(match a["angle_unit"].as_str() {
                                Some("degrees") => per * 180.0 / PI,
                                _ => per,
                            })
                        }
                    };
                    placed.push((
                        at,
                        ComponentSpec::FinSet(FinSetSpec {
                            station_m: at,
                            count: s["n"]
                                .as_u64()
                                .ok_or_else(|| self.field_err(&format!("{path}/n"), "missing or not a count"))?
                                as u32,
                            root_chord_m: self.num_at(s, "/root_chord")?,
                            tip_chord_m: self.num_at(s, "/geometry/tip_chord")?,
                            span_m: self.num_at(s, "/span")?,
                            sweep_m: self.num_at(s, "/geometry/sweep_length")?,
                            thickness_m: 0.0,
                            cant_deg: self.num_at(s, "/cant_angle_rad")?.to_degrees(),
                            body_radius_m: self.num_at(s, "/rocket_radius")?,
                            section_lift_slope_per_rad: slope,
                            mass: massless.clone(),
                            ..Default::default()
                        }),
                    ));
                }
                Some("Tail") => {
                    tails.push((
                        at,
                        self.num_at(s, "/length")?,
                        self.num_at(s, "/top_radius")?,
                        self.num_at(s, "/bottom_radius")?,
                    ));
                }
                other => {
                    return Err(
                        self.field_err(&format!("{path}/type"), format!("surface {other:?} has no hpr component"))
                    )
                }
            }
        }
        tails.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut at = nose_end;
        let mut r = radius;
        // A tube shorter than this is a rounding gap between RocketPy's positions (Calisto's tail
        // ends 0.34 mm before its nozzle), kept; anything shorter is dropped.
        const MIN_TUBE_M: f64 = 1e-6;
        for &(s, len, fore, aft) in &tails {
            if s - at > MIN_TUBE_M {
                placed.push((
                    at,
                    ComponentSpec::BodyTube(BodyTubeSpec {
                        station_m: at,
                        length_m: s - at,
                        radius_m: r,
                        mass: massless.clone(),
                        ..Default::default()
                    }),
                ));
            }
            placed.push((
                s,
                ComponentSpec::Transition(TransitionSpec {
                    station_m: s,
                    length_m: len,
                    fore_radius_m: fore,
                    aft_radius_m: aft,
                    mass: massless.clone(),
                    ..Default::default()
                }),
            ));
            at = s + len;
            r = aft;
        }
        if nozzle_station - at > MIN_TUBE_M {
            placed.push((
                at,
                ComponentSpec::BodyTube(BodyTubeSpec {
                    station_m: at,
                    length_m: nozzle_station - at,
                    radius_m: r,
                    mass: massless.clone(),
                    ..Default::default()
                }),
            ));
        }

        // Rail buttons, and RocketPy's rail exit: it frees the rocket when the centre of dry mass
        // has travelled rail_length − |z_nozzle − z_upper| (RocketPy 1.13.0 Flight.effective_1rl,
        // the upper button at the top of a rail whose foot is at the nozzle).
        let rail_length = self.num_at(doc, "/flight_kwargs/rail_length")?;
        let mut rail_exit_travel = rail_length;
        if let Some(b) = rocket["rail_buttons"].as_array().and_then(|v| v.first()) {
            let upper = self.num_at(b, "/upper_button_position_m")?;
            let lower = self.num_at(b, "/lower_button_position_m")?;
            rail_exit_travel = rail_length - (self.num_at(rocket, "/nozzle_position_m")? - upper).abs();
            for z in [upper, lower] {
                let s = station(z) - 0.5 * BUTTON_DIAMETER_M;
                placed.push((
                    s,
                    ComponentSpec::RailButton(RailButtonSpec {
                        station_m: s,
                        outer_diameter_m: BUTTON_DIAMETER_M,
                        ..Default::default()
                    }),
                ));
            }
        }
        placed.sort_by(|a, b| a.0.total_cmp(&b.0));
        let components: Vec<ComponentSpec> = placed.into_iter().map(|(_, c)| c).collect();

        // The declared mass of everything but the motor.
        let i = &rocket["inertia_without_motor_about_own_cm_kgm2"];
        let inertia = ["I_11", "I_22", "I_33", "I_12", "I_13", "I_23"]
            .iter()
            .map(|k| self.num_at(i, &format!("/{k}")))
            .collect::<Result<Vec<_>, _>>()?;
        let mass_override = MassOverrideSpec {
            mass_kg: self.num_at(rocket, "/mass_without_motor_kg")?,
            cg_station_m: station(self.num_at(rocket, "/center_of_mass_without_motor_m")?),
            inertia_kg_m2: inertia,
        };

        // Drag: the file each power state declares, read as hpr reads a user's CSV (linear, constant
        // beyond the ends, as RocketPy interpolates it: the case's `rocketpy_interpolation_note`);
        // otherwise the table RocketPy sampled from its own Function.
        let variant = &doc["drag_variants"][drag.key()];
        let dv = &variant["effective_cd_sampled_from_rocketpy"];
        let numbers = |v: &Value, field: &str| -> Result<Vec<f64>, ValidateError> {
            v.as_array()
                .ok_or_else(|| self.field_err(field, "missing or not a list"))?
                .iter()
                .map(|x| x.as_f64().ok_or_else(|| self.field_err(field, "not a number")))
                .collect()
        };
        let mach = numbers(&dv["mach"], "drag_variants.effective_cd_sampled_from_rocketpy.mach")?;
        let mut drag_checks: Vec<(usize, bool, Vec<f64>)> = Vec::new(); // (input index, power on, sampled C_D)
        let mut inputs: Vec<InputSource> = Vec::new();
        let mut drag_specs = Vec::new();
        for (which, input, power_on) in [("power_off", "power_off_drag", false), ("power_on", "power_on_drag", true)] {
            let field = format!("drag_variants.{}.effective_cd_sampled_from_rocketpy.{which}", drag.key());
            let cd = numbers(&dv[which], &field)?;
            if cd.len() != mach.len() || cd.is_empty() {
                return Err(self.field_err(&field, "length differs from mach"));
            }
            // The declaration under its RocketPy name, or under a key that starts with it (Prometheus
            // 2022 declares `power_off_table_mach_cd (…)` and `power_on`).
            let declared = &variant["declared"];
            let decl = declared
                .get(input)
                .or_else(|| declared.as_object()?.iter().find(|(k, _)| k.starts_with(which)).map(|(_, v)| v));
            let decl = decl.unwrap_or(&Value::Null);
            match sources::is_drag_file(decl) {
                Some(rel) => {
                    let (path, bytes) = sources::read_named(&self.name, &self.data_root, rel)?;
                    let rows = sources::drag_rows(&sources::latin1(&bytes))
                        .map_err(|reason| ValidateError::Read { path: path.display().to_string(), reason })?;
                    drag_specs.push(CdSpec::Table(rows));
                    drag_checks.push((inputs.len(), power_on, cd));
                    inputs.push(InputSource { input, file: Some(rel.to_string()), note: "read".into(), check: None });
                }
                None => {
                    let rows: Vec<[f64; 2]> = mach.iter().zip(&cd).map(|(&m, &c)| [m, c]).collect();
                    // A constant table is flown as the constant it is.
                    let constant = cd.iter().all(|&c| c == cd[0]);
                    let flown = if constant {
                        format!("RocketPy's sampled table flown (the constant {})", cd[0])
                    } else {
                        "RocketPy's sampled table flown".into()
                    };
                    drag_specs.push(if constant { CdSpec::Constant(cd[0]) } else { CdSpec::Table(rows) });
                    inputs.push(InputSource {
                        input,
                        file: None,
                        note: format!("declared {}, not a file: {flown}", sources::describe(decl)),
                        check: None,
                    });
                }
            }
        }
        let power_on_drag = drag_specs.pop();
        let power_off_drag = drag_specs.pop().ok_or_else(|| self.field_err("drag_variants", "no power-off drag"))?;
        let aerodynamics = AeroSpec {
            power_off_drag: Some(power_off_drag),
            power_on_drag,
            normal_force: NormalForceSpec::Rocketpy,
            ..Default::default()
        };

        let (motor, thrust_source, rocketpy_points) = self.motor(&rocket["motor"], nozzle_station)?;
        let thrust_index = inputs.len();
        inputs.push(thrust_source);

        // Parachutes: 'apogee', or a height above the ground on the way down.
        let mut parachutes = Vec::new();
        let mut trigger_heights_m = Vec::new();
        for (k, p) in rocket["parachutes"].as_array().map(Vec::as_slice).unwrap_or(&[]).iter().enumerate() {
            let path = format!("/rocket/parachutes/{k}");
            let (trigger, h) = match &p["trigger"] {
                Value::String(s) if s == "apogee" => (TriggerSpec::Apogee, None),
                Value::Number(n) => {
                    let h = n.as_f64().unwrap_or(f64::NAN);
                    (TriggerSpec::HeightM(h), Some(h))
                }
                other => {
                    return Err(self.field_err(&format!("{path}/trigger"), format!("trigger {other} has no hpr form")))
                }
            };
            trigger_heights_m.push(h);
            parachutes.push(ParachuteSpec {
                name: self.str_at(p, "/name")?.to_string(),
                cd_s_m2: self.num_at(p, "/cd_s_m2")?,
                trigger,
                lag_s: self.num_at(p, "/lag_s")?,
            });
        }

        // RocketPy flies one parachute at a time: each opening starts a descent phase with that
        // parachute's C_D·S alone (RocketPy 1.13.0 `Flight.u_dot_parachute` takes
        // `self.parachute_cd_s`, set from the parachute whose event began the phase), so a main
        // replaces the drogue. hpr sums the drag areas of every open parachute. Each parachute is
        // therefore given its C_D·S less those that open before it, in the order they open
        // (apogee first, then height triggers from the highest down), so that the sum hpr flies
        // is RocketPy's area at every moment. A later parachute smaller than an earlier one has
        // no such form and is refused.
        let mut order: Vec<usize> = (0..parachutes.len()).collect();
        let rank = |k: usize| trigger_heights_m[k].unwrap_or(f64::INFINITY);
        order.sort_by(|&i, &j| rank(j).total_cmp(&rank(i)));
        let mut open_before = 0.0;
        for &k in &order {
            let own = parachutes[k].cd_s_m2;
            let added = own - open_before;
            if added.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
                return Err(self.field_err(
                    &format!("/rocket/parachutes/{k}/cd_s_m2"),
                    format!("{own} m² is not larger than the {open_before} m² open before it: RocketPy's replacement has no hpr form"),
                ));
            }
            parachutes[k].cd_s_m2 = added;
            open_before = own;
        }

        // The environment.
        let env = doc["environments"]
            .get(environment)
            .ok_or_else(|| self.field_err("environments", format!("no environment {environment:?}")))?;
        let gravity_text = self.str_at(env, "/gravity_model")?.to_lowercase();
        // Somigliana is hpr's WGS84 normal gravity. A declared constant (NDRT 2020's 9.81 m/s²) keeps
        // RocketPy's Coriolis terms (`Flight.u_dot_generalized`, `- 2 (w_earth × v)`), so it is
        // flown on the turning WGS84 Earth with gravity of that magnitude along the normal.
        let gravity = if gravity_text.contains("somigliana") {
            GravitySpec::Normal
        } else if gravity_text.contains("constant") {
            GravitySpec::Constant(self.num_at(env, "/gravity_at_ground_m_s2")?)
        } else {
            return Err(self.field_err("environments.gravity_model", format!("unknown gravity {gravity_text:?}")));
        };
        let environment = EnvironmentSpec {
            latitude_deg: self.num_at(env, "/latitude_deg")?,
            longitude_deg: self.num_at(env, "/longitude_deg")?,
            elevation_m: Some(self.num_at(env, "/elevation_m")?),
            ellipsoidal_height_m: None,
            // RocketPy has no geoid: its heights above sea level are the ellipsoidal heights its
            // gravity formula takes (as engine/tests/val_rocketpy_environment.rs).
            geoid_undulation_m: 0.0,
            gravity,
            earth_rotation: true,
            atmosphere: Default::default(),
            wind: WindSpec::Constant {
                east_m_s: self.num_at(env, "/wind_u_east_m_s")?,
                north_m_s: self.num_at(env, "/wind_v_north_m_s")?,
            },
        };
        let launch = LaunchSpec {
            rail_length_m: rail_length,
            inclination_deg: self.num_at(doc, "/flight_kwargs/inclination")?,
            heading_deg: self.num_at(doc, "/flight_kwargs/heading")?,
            friction: 0.0,
        };
        let mut flight = Flight {
            rocket: RocketSpec {
                components,
                mass_override: Some(mass_override),
                reference_diameter_m: Some(2.0 * radius),
                aerodynamics,
            },
            motors: vec![motor],
            parachutes,
            environment,
            launch,
            settings: SettingsSpec::default(),
        };

        // Built as a user's flight is built, then checked: every file read against what RocketPy
        // flew (crate::sources), on the curves and tables the wire made of it.
        let sim = flight.build().map_err(|e| ValidateError::Build { reason: e.to_string() })?;
        let mismatch = |rel: &Option<String>, reason: String| ValidateError::CrossCheck {
            case: self.name.clone(),
            file: rel.as_deref().map(|r| self.data_root.join(r).display().to_string()).unwrap_or_default(),
            reason,
        };
        for (k, power_on, cd) in drag_checks {
            let check = sources::check_drag(&sim, power_on, &mach, &cd);
            if let Some(why) = check.failure() {
                return Err(mismatch(&inputs[k].file, format!("{}: {why}", inputs[k].input)));
            }
            inputs[k].check = Some(check);
        }
        if inputs[thrust_index].file.is_some() {
            let built = &sim
                .vehicle
                .motors
                .first()
                .ok_or_else(|| ValidateError::Build { reason: "no motor".into() })?
                .motor
                .curve;
            let check = sources::check_thrust(built, &rocketpy_points, rocket["motor"]["total_impulse_Ns"].as_f64())
                .map_err(|reason| self.field_err("rocket.motor.thrust_curve_as_used_by_rocketpy", reason))?;
            if let Some(why) = check.failure() {
                return Err(mismatch(&inputs[thrust_index].file, format!("thrust: {why}")));
            }
            inputs[thrust_index].check = Some(check);
        }

        // RocketPy's trigger heights are heights of the centre of dry mass above its launch height;
        // hpr measures its trigger heights from the site, so each is raised by the centre of dry
        // mass's height above the site on the pad.
        let earth = &sim.env.earth;
        let lift = earth.height_m(&crate::measure::dry_cg_on_pad(&sim)) - earth.site().h_m;
        for (p, h) in flight.parachutes.iter_mut().zip(&trigger_heights_m) {
            if let Some(h) = h {
                p.trigger = TriggerSpec::HeightM(h + lift);
            }
        }
        Ok(Converted { flight, inputs, rail_exit_travel_m: rail_exit_travel, trigger_heights_m, trigger_lift_m: lift })
    }

    /// The motor: RocketPy's `SolidMotor` (BATES grains) or `GenericMotor` (a lumped cylinder of
    /// propellant filling its chamber, RocketPy 1.13.0 `GenericMotor`); where its thrust came
    /// from; and RocketPy's curve as used, which that thrust is checked against.
    fn motor(&self, m: &Value, nozzle_station_m: f64) -> Result<MotorParts, ValidateError> {
        let a = &m["rocketpy_attrs"];
        let kappa = match self.str_at(a, "/coordinate_system_orientation")? {
            "nozzle_to_combustion_chamber" => 1.0,
            "combustion_chamber_to_nozzle" => -1.0,
            other => {
                return Err(
                    self.field_err("rocket.motor.coordinate_system_orientation", format!("unknown axis {other:?}"))
                )
            }
        };
        let p_nozzle = self.num_at(a, "/nozzle_position")?;
        let fwd = |p: f64| kappa * (p - p_nozzle);
        let used = &m["thrust_curve_as_used_by_rocketpy"];
        let rocketpy_points: Vec<(f64, f64)> = used["points_t_s_thrust_N"]
            .as_array()
            .ok_or_else(|| self.field_err("rocket.motor.thrust_curve_as_used_by_rocketpy", "missing"))?
            .iter()
            .map(|p| (p[0].as_f64().unwrap_or(f64::NAN), p[1].as_f64().unwrap_or(f64::NAN)))
            .collect();
        // hpr's thrust is linear between points; a curve RocketPy interpolated otherwise is not the
        // same curve, whatever its points.
        match used["interpolation"].as_str() {
            None | Some("linear") => {}
            Some(other) => {
                return Err(self.field_err(
                    "rocket.motor.thrust_curve_as_used_by_rocketpy.interpolation",
                    format!("{other:?} has no hpr form (linear only)"),
                ))
            }
        }
        let (thrust, source) = self.thrust(m, &rocketpy_points)?;
        let class = self.str_at(m, "/class")?;
        let (grains, propellant_mass_kg, length_m, diameter_m, propellant_cg_m) = match class {
            "SolidMotor" => (
                Some(GrainsSpec {
                    count: a["grain_number"]
                        .as_u64()
                        .ok_or_else(|| self.field_err("rocket.motor.grain_number", "missing"))?
                        as u32,
                    density_kg_m3: self.num_at(a, "/grain_density")?,
                    outer_radius_m: self.num_at(a, "/grain_outer_radius")?,
                    initial_inner_radius_m: self.num_at(a, "/grain_initial_inner_radius")?,
                    initial_height_m: self.num_at(a, "/grain_initial_height")?,
                    separation_m: self.num_at(a, "/grain_separation")?,
                    cg_m: fwd(self.num_at(a, "/grains_center_of_mass_position")?),
                }),
                None,
                None,
                None,
                None,
            ),
            "GenericMotor" => (
                None,
                Some(self.num_at(a, "/propellant_initial_mass")?),
                Some(self.num_at(a, "/chamber_height")?),
                Some(2.0 * self.num_at(a, "/chamber_radius")?),
                Some(fwd(self.num_at(a, "/chamber_position")?)),
            ),
            other => return Err(self.field_err("rocket.motor.class", format!("motor class {other:?} has no hpr form"))),
        };
        Ok((
            MotorSpec {
                nozzle_station_m,
                ignition_s: self.num_at(m, "/burn_start_time_s")?,
                thrust,
                propellant_mass_kg,
                dry_mass_kg: Some(self.num_at(a, "/dry_mass")?),
                dry_cg_m: Some(fwd(self.num_at(a, "/center_of_dry_mass_position")?)),
                dry_inertia_kg_m2: Some([self.num_at(a, "/dry_I_11")?, self.num_at(a, "/dry_I_33")?]),
                length_m,
                diameter_m,
                propellant_cg_m,
                grains,
                nozzle_exit_radius_m: self.num_at(a, "/nozzle_radius")?,
                reference_pressure_pa: None,
            },
            source,
            rocketpy_points,
        ))
    }

    /// A keyword of the motor's constructor, or of the example's literal motor inputs.
    fn motor_kwarg<'a>(&'a self, m: &'a Value, key: &str) -> Option<&'a Value> {
        m["constructor_kwargs"]
            .get(key)
            .or_else(|| self.inputs.pointer(&format!("/rocket/literal_inputs/motor_kwargs/{key}")))
            .filter(|v| !v.is_null())
    }

    /// The thrust the motor declares: the text of its `.eng` or `.csv` file, cut at its declared
    /// burn time as RocketPy cuts it (crate::sources); RocketPy's curve as used where the source
    /// is not such a file or RocketPy reshapes it.
    fn thrust(&self, m: &Value, rocketpy_points: &[(f64, f64)]) -> Result<(ThrustSpec, InputSource), ValidateError> {
        let declared = self.motor_kwarg(m, "thrust_source").unwrap_or(&Value::Null);
        let fallback = |why: String| {
            let points = rocketpy_points.iter().map(|&(t, f)| [t, f]).collect();
            (
                ThrustSpec::Points(points),
                InputSource {
                    input: "thrust",
                    file: None,
                    note: format!("{why}: RocketPy's curve as used flown"),
                    check: None,
                },
            )
        };
        let Some((rel, kind)) = declared.as_str().and_then(|s| Some((s, ThrustFile::of(s)?))) else {
            return Ok(fallback(format!("thrust_source is {}, not an .eng or .csv file", sources::describe(declared))));
        };
        // RocketPy rescales a curve to a declared impulse and burn time when asked to; hpr does not.
        if let Some(r) = self.motor_kwarg(m, "reshape_thrust_curve").filter(|r| **r != Value::Bool(false)) {
            return Ok(fallback(format!("reshape_thrust_curve is {}", sources::describe(r))));
        }
        let (path, bytes) = sources::read_named(&self.name, &self.data_root, rel)?;
        let file_err = |reason: String| ValidateError::Read { path: path.display().to_string(), reason };
        let text = sources::latin1(&bytes);
        let full = kind.curve(&text).map_err(file_err)?;
        let end = full.burn_time_s();
        let (text, note) = match self.motor_kwarg(m, "burn_time").map(|v| (v, sources::declared_burn_time(v))) {
            None => (text, "read; no burn_time declared".to_string()),
            Some((v, None)) => {
                return Err(self.field_err(
                    "rocket.motor.constructor_kwargs.burn_time",
                    format!("{} is not a time or a pair of times", sources::describe(v)),
                ))
            }
            Some((_, Some((start, _)))) if start != 0.0 => {
                return Err(self.field_err(
                    "rocket.motor.constructor_kwargs.burn_time",
                    format!("a burn starting at {start} s has no hpr form (hpr's curves start at ignition)"),
                ))
            }
            Some((_, Some((_, t)))) if t < end => {
                let f = full.thrust_n(t);
                (sources::cut_at_burn_time(kind, &text, t, f), format!("read; cut at the declared burn_time {t} s (the file ends at {end} s), the end point {f} N interpolated"))
            }
            Some((_, Some((_, t)))) if t > end => (
                text,
                format!("read; the declared burn_time {t} s is after the file's end {end} s, which RocketPy keeps"),
            ),
            Some((_, Some((_, t)))) => (text, format!("read; the declared burn_time {t} s is the file's end")),
        };
        let spec = match kind {
            ThrustFile::Eng => ThrustSpec::Eng { text, designation: None },
            ThrustFile::Csv => ThrustSpec::Csv(text),
        };
        Ok((spec, InputSource { input: "thrust", file: Some(rel.to_string()), note, check: None }))
    }
}
