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
    AeroSpec, AirBrakesSpec, AtmosphereSpec, BodyTubeSpec, BrakeInterpolationSpec, BrakeModeSpec, CdSpec,
    ComponentSpec, CrossSectionSpec, EllipticalFinSetSpec, EnvironmentSpec, FinSetSpec, Flight, FreeFormFinSetSpec,
    FreeStartSpec, GrainsSpec, GravitySpec, LaunchSpec, MassOverrideSpec, MotorSpec, NormalForceSpec, NoseConeSpec,
    NoseShapeSpec, OffsetsSpec, ParachuteSpec, PartMassSpec, PropellantTableSpec, RailButtonSpec, RocketSpec,
    SettingsSpec, StartPointSpec, StopAtSpec, ThrustSpec, TransitionSpec, TriggerSpec, WindSpec,
};
use serde_json::Value;

use crate::sources::{self, InputSource, ThrustFile};
use crate::ValidateError;

/// Outer diameter given to each rail button, m: OpenRocket 23.09's default button (a 1010 rail
/// button, 9.7 mm across and 9.7 mm tall with an 8 mm notch between a 2 mm standoff and a 2 mm
/// flange; hpr's default proportions of the outer diameter give the same within 0.05 mm).
/// RocketPy's buttons are points on the axis with no size and no drag; the cases state none, so
/// each button is OpenRocket's, centred on RocketPy's position (ADR 0036). Its length moves hpr's
/// own rail-exit point by half of it, which the comparison does not use (it measures RocketPy's
/// rail exit by a user event).
pub const BUTTON_DIAMETER_M: f64 = 0.0097;

/// Thickness given to every fin, m: OpenRocket 23.09's default for a new fin set (3 mm). The
/// cases state no fin thickness; a fin of no thickness has no edge or base drag, which no real fin
/// is (ADR 0036).
pub const FIN_THICKNESS_M: f64 = 0.003;

/// The fins' cross-section where the case names no airfoil: OpenRocket 23.09's default, square
/// edges. A case that names an airfoil (RocketPy's `airfoil`, a lift-curve file) gets airfoil
/// edges (ADR 0036).
pub const FIN_CROSS_SECTION: CrossSectionSpec = CrossSectionSpec::Square;

/// The conditions a parachute's trigger function may be recorded with (Camoes's reference case
/// has the first two): the vertical speed below a value, m/s, the centre of dry mass's height
/// above or below one, above sea level (`z_asl_`, RocketPy's `y[2]`) or above the ground
/// (`z_agl_`, its trigger's `h`), m, and the pressure its trigger is given (`p`) above or below
/// one, Pa.
pub const TRIGGER_CONDITIONS: [&str; 7] = [
    "vz_below_m_s",
    "z_asl_above_m",
    "z_agl_above_m",
    "z_asl_below_m",
    "z_agl_below_m",
    "pressure_above_pa",
    "pressure_below_pa",
];

/// A trigger condition's key in its canonical form (`TRIGGER_CONDITIONS`), or `None` for a key
/// hpr does not know. Besides the canonical keys, a record may spell each part of a key in
/// another unambiguous way: the vertical speed as `vz`, `v_z` or `vertical_speed`, a height as
/// `z`, `h`, `height` or `altitude`, always with its datum (`asl` or `agl`) and its relation
/// (`above` or `below`), the pressure as `p` or `pressure` with its relation and `pa`. A height
/// without a datum, or any other word, is not guessed.
pub fn trigger_condition(key: &str) -> Option<&'static str> {
    let parts: Vec<&str> = key.split('_').collect();
    match parts.as_slice() {
        ["vz", "below", "m", "s"] | ["v", "z", "below", "m", "s"] | ["vertical", "speed", "below", "m", "s"] => {
            Some("vz_below_m_s")
        }
        [q, datum, relation, "m"] if matches!(*q, "z" | "h" | "height" | "altitude") => {
            TRIGGER_CONDITIONS.iter().copied().find(|c| *c == format!("z_{datum}_{relation}_m"))
        }
        [q, relation, "pa"] if matches!(*q, "p" | "pressure") => {
            TRIGGER_CONDITIONS.iter().copied().find(|c| *c == format!("pressure_{relation}_pa"))
        }
        _ => None,
    }
}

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
/// The motor, where its thrust came from, RocketPy's curve as used, and any other line about it.
type MotorParts = (MotorSpec, InputSource, Vec<(f64, f64)>, Option<InputSource>);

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
    /// Whether the environment flown is a weather profile (`real`: a table atmosphere and wind
    /// against height) or RocketPy's standard atmosphere with a constant wind.
    pub weather: Weather,
}

/// What air a converted flight flies.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Weather {
    /// The environment's `profile`: the day's atmosphere and wind as RocketPy took them from the
    /// example's weather, flown as hpr's table atmosphere and wind.
    Real,
    /// RocketPy's ISA at the site with the environment's constant wind.
    Isa,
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

    /// The drag variant keys the case defines (`a`, `b`, …), known to hpr or not.
    pub fn drag_keys(&self) -> Vec<String> {
        self.inputs["drag_variants"].as_object().map(|o| o.keys().cloned().collect()).unwrap_or_default()
    }

    /// Converts the case for one drag variant and one environment.
    pub fn convert(&self, drag: DragVariant, environment: &str) -> Result<Converted, ValidateError> {
        let doc = &self.inputs;
        let rocket = &doc["rocket"];
        let env = doc["environments"]
            .get(environment)
            .ok_or_else(|| self.field_err("environments", format!("no environment {environment:?}")))?;
        // The flight's arguments first: one with no hpr form is the reason a case cannot fly,
        // whatever else it lacks.
        let settings = self.flight_settings(doc)?;
        let sigma = match self.str_at(rocket, "/coordinate_system_orientation")? {
            "tail_to_nose" => 1.0,
            "nose_to_tail" => -1.0,
            other => {
                return Err(self.field_err("rocket.coordinate_system_orientation", format!("unknown axis {other:?}")))
            }
        };
        let offsets = self.offsets(rocket, sigma)?;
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
        // The tails first (station, length, fore radius, aft radius): a free-form fin's root may
        // be drawn down along a boattail under it (outline.rs).
        let mut tails: Vec<(f64, f64, f64, f64)> = Vec::new();
        for s in surfaces.iter().filter(|s| s["type"] == "Tail") {
            tails.push((
                station(z_of(s)?),
                self.num_at(s, "/length")?,
                self.num_at(s, "/top_radius")?,
                self.num_at(s, "/bottom_radius")?,
            ));
        }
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
                        // RocketPy 1.13.0's "parabolic" profile is R (2x/L − (x/L)²): the full
                        // parabola, K′ = 1 (`NoseCone.kind`'s `y_nosecone`).
                        "parabolic" => NoseShapeSpec::ParabolicSeries { k: 1.0 },
                        "powerseries" => match s["power"].as_f64() {
                            Some(0.5) => NoseShapeSpec::PowerHalf,
                            Some(n) if n > 0.0 && n <= 1.0 => NoseShapeSpec::PowerSeries { n },
                            _ => {
                                return Err(self.field_err(
                                    &format!("{path}/power"),
                                    "a power-series nose needs its power, in (0, 1]",
                                ))
                            }
                        },
                        other => {
                            return Err(self
                                .field_err(&format!("{path}/kind"), format!("nose kind {other:?} has no hpr shape")))
                        }
                    };
                    // RocketPy's bluffness (a spherical tip) reaches its lift and centre of
                    // pressure only through the shortened length the case records
                    // (`NoseCone.evaluate_geometrical_parameters`); hpr flies the sharp profile of
                    // that length.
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
                Some(fins @ ("TrapezoidalFins" | "EllipticalFins" | "FreeFormFins")) => {
                    // RocketPy's section slope is its airfoil table's slope at zero angle: the first
                    // segment of the linear interpolation it differentiates there (as in
                    // engine/tests/val_rocketpy_barrowman.rs, which checks the slopes it gives).
                    let slope = match s.get("airfoil").filter(|a| !a.is_null()) {
                        None => None,
                        Some(a) => Some(self.airfoil_slope(a, &format!("{path}/airfoil"))?),
                    };
                    // Errors name the field from the document's root.
                    let num = |ptr: &str| {
                        self.num_at(s, ptr)
                            .map_err(|_| self.field_err(&format!("{path}{ptr}"), "missing or not a number"))
                    };
                    let count =
                        s["n"].as_u64().ok_or_else(|| self.field_err(&format!("{path}/n"), "missing or not a count"))?
                            as u32;
                    let cross_section = if slope.is_some() { CrossSectionSpec::Airfoil } else { FIN_CROSS_SECTION };
                    let cant_deg = num("/cant_angle_rad")?.to_degrees();
                    let body_radius_m = num("/rocket_radius")?;
                    // Each kind's own fields, then what every fin set shares.
                    macro_rules! fin_set {
                        ($spec:ident { $($field:ident: $value:expr),* $(,)? }) => {
                            $spec {
                                $($field: $value,)*
                                count,
                                thickness_m: FIN_THICKNESS_M,
                                cross_section,
                                cant_deg,
                                body_radius_m,
                                section_lift_slope_per_rad: slope,
                                mass: massless.clone(),
                                ..Default::default()
                            }
                        };
                    }
                    let component = match fins {
                        "TrapezoidalFins" => ComponentSpec::FinSet(fin_set!(FinSetSpec {
                            station_m: at,
                            root_chord_m: num("/root_chord")?,
                            tip_chord_m: num("/geometry/tip_chord")?,
                            span_m: num("/span")?,
                            sweep_m: num("/geometry/sweep_length")?,
                        })),
                        "EllipticalFins" => ComponentSpec::EllipticalFinSet(fin_set!(EllipticalFinSetSpec {
                            station_m: at,
                            root_chord_m: num("/root_chord")?,
                            span_m: num("/span")?,
                        })),
                        _ => {
                            // The outline is the geometry's `shape_points` (RocketPy 1.13.0
                            // `_FreeFormGeometry`), or the surface's own.
                            let (field, raw) = match s.pointer("/geometry/shape_points") {
                                Some(v) if !v.is_null() => (format!("{path}/geometry/shape_points"), v),
                                _ => (format!("{path}/shape_points"), &s["shape_points"]),
                            };
                            let points = self.points(raw, &field)?;
                            let (x_min, x_max) = points
                                .iter()
                                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| (lo.min(p[0]), hi.max(p[0])));
                            let body_narrows = tails.iter().any(|&(t, len, fore_r, aft_r)| {
                                fore_r > aft_r && t < at + x_max && t + len > at + x_min
                            });
                            let outline = crate::outline::hpr_outline(&points, body_narrows)
                                .map_err(|reason| self.field_err(&field, reason))?;
                            ComponentSpec::FreeFormFinSet(fin_set!(FreeFormFinSetSpec {
                                station_m: at + outline.leading_edge_x_m,
                                points_m: outline.points_m,
                            }))
                        }
                    };
                    placed.push((at, component));
                }
                // Read above, with the other tails.
                Some("Tail") => {}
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
        // In any axes I_11 + I_22 − I_33 = 2∫x₃² dm ≥ 0, and so round: RocketPy flies a tensor
        // that breaks this unchecked (Halcyon's example gives I_33 = 70.074 beside 24.56), hpr
        // refuses it, naming the case's own field rather than the converted flight's.
        let diagonal = [inertia[0], inertia[1], inertia[2]];
        for (k, name) in ["I_11", "I_22", "I_33"].iter().enumerate() {
            let others = diagonal[(k + 1) % 3] + diagonal[(k + 2) % 3];
            if diagonal[k] > others * (1.0 + 1e-9) {
                return Err(self.field_err(
                    &format!("/rocket/inertia_without_motor_about_own_cm_kgm2/{name}"),
                    format!(
                        "{} kg·m² exceeds the sum of the other two moments ({others} kg·m²): no body has it",
                        diagonal[k]
                    ),
                ));
            }
        }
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
        // (input index, power on, sampled C_D, the sampled table to fly if the file differs)
        type DragCheck = (usize, bool, Vec<f64>, Vec<[f64; 2]>);
        let mut drag_checks: Vec<DragCheck> = Vec::new();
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
                    let raw = sources::drag_rows(&sources::latin1(&bytes))
                        .map_err(|reason| ValidateError::Read { path: path.display().to_string(), reason })?;
                    // RocketPy sorts a table by its first column (`Function.set_source`, argsort)
                    // and interpolates between neighbours; hpr's tables need strictly increasing
                    // Mach numbers, so rows repeating a Mach number keep the first.
                    let (rows, note) = sources::sorted_rows(raw);
                    let rows: Vec<[f64; 2]> = rows.into_iter().map(|(m, c)| [m, c]).collect();
                    drag_specs.push(CdSpec::Table(rows.clone()));
                    drag_checks.push((
                        inputs.len(),
                        power_on,
                        cd.clone(),
                        mach.iter().zip(&cd).map(|(&m, &c)| [m, c]).collect(),
                    ));
                    inputs.push(InputSource { input, file: Some(rel.to_string()), note, check: None });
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

        let (motor, thrust_source, rocketpy_points, motor_note) = self.motor(&rocket["motor"], nozzle_station)?;
        let thrust_index = inputs.len();
        inputs.push(thrust_source);
        inputs.extend(motor_note);

        let (environment, weather) = self.environment(env)?;
        // The air the flight flies, for the heights at which a pressure trigger fires.
        let air = environment.build().map_err(|e| ValidateError::Build { reason: e.to_string() })?.atmosphere;

        // Parachutes: 'apogee', a height above the ground on the way down, or conditions on the
        // vertical speed, the height and the pressure (a trigger function recorded in structured
        // form, its conditions' keys `TRIGGER_CONDITIONS`).
        let elevation = self.num_at(env, "/elevation_m")?;
        let mut parachutes = Vec::new();
        let mut added_air: Vec<f64> = Vec::new();
        let mut trigger_heights_m = Vec::new();
        // Each parachute's place in the order they open: apogee and condition triggers (which
        // fire about apogee) first, then height triggers from the highest down.
        let mut rank = Vec::new();
        for (k, p) in rocket["parachutes"].as_array().map(Vec::as_slice).unwrap_or(&[]).iter().enumerate() {
            let path = format!("/rocket/parachutes/{k}");
            let (trigger, h, r) = match &p["trigger"] {
                Value::String(s) if s == "apogee" => (TriggerSpec::Apogee, None, f64::INFINITY),
                Value::Number(n) => {
                    let h = n.as_f64().unwrap_or(f64::NAN);
                    (TriggerSpec::HeightM(h), Some(h), h)
                }
                Value::Object(o)
                    if o.get("type").and_then(Value::as_str) == Some("python_function")
                        || o.keys().any(|k| trigger_condition(k).is_some()) =>
                {
                    // A condition hpr does not know would be left out, and the parachute flown
                    // on the others: refused instead, as every number in the record is one.
                    let mut conditions = serde_json::Map::new();
                    for (key, v) in o.iter().filter(|(_, v)| v.is_number()) {
                        let Some(canonical) = trigger_condition(key) else {
                            return Err(self.field_err(
                                &format!("{path}/trigger/{key}"),
                                format!(
                                    "a condition hpr does not know (it knows {}; the speed may also be \
                                     v_z or vertical_speed, a height h, height or altitude, always with \
                                     asl or agl, the pressure p)",
                                    TRIGGER_CONDITIONS.join(", ")
                                ),
                            ));
                        };
                        if conditions.insert(canonical.to_string(), v.clone()).is_some() {
                            return Err(self.field_err(
                                &format!("{path}/trigger/{key}"),
                                format!("the condition {canonical} is given twice"),
                            ));
                        }
                    }
                    let num = |key: &str| -> Result<Option<f64>, ValidateError> {
                        match conditions.get(key) {
                            None | Some(Value::Null) => Ok(None),
                            Some(v) => v
                                .as_f64()
                                .map(Some)
                                .ok_or_else(|| self.field_err(&format!("{path}/trigger/{key}"), "not a number")),
                        }
                    };
                    // RocketPy's heights are of the centre of dry mass, above sea level (`y[2]`)
                    // or above the ground (its trigger's `h`, y[2] − elevation): as heights above
                    // its launch height, raised below like the height triggers.
                    let height = |asl: &str, agl: &str| -> Result<Option<f64>, ValidateError> {
                        match (num(asl)?, num(agl)?) {
                            (Some(_), Some(_)) => {
                                Err(self.field_err(&format!("{path}/trigger"), format!("both {asl} and {agl}")))
                            }
                            (z, h) => Ok(z.map(|z| z - elevation).or(h)),
                        }
                    };
                    let vz = num("vz_below_m_s")?;
                    let above = height("z_asl_above_m", "z_agl_above_m")?;
                    let (pa, pb) = (num("pressure_above_pa")?, num("pressure_below_pa")?);
                    let pressure = pa.is_some() || pb.is_some();
                    match height("z_asl_below_m", "z_agl_below_m")? {
                        // Descending (vz < 0) and below a height is RocketPy's own height trigger,
                        // and hpr's.
                        Some(below) if vz == Some(0.0) && above.is_none() && !pressure => {
                            (TriggerSpec::HeightM(below), Some(below), below)
                        }
                        Some(_) => {
                            return Err(self.field_err(
                                &format!("{path}/trigger"),
                                "a height below a value has an hpr form only with vz_below_m_s 0 and no height above \
                                 or pressure (descending through that height)",
                            ))
                        }
                        None if vz.is_none() && above.is_none() && !pressure => {
                            return Err(
                                self.field_err(&format!("{path}/trigger"), "a trigger function with no condition")
                            )
                        }
                        None => {
                            // RocketPy's `p` is the atmosphere's pressure at the centre of dry mass's
                            // height (its noise aside), hpr's the same at the centre of mass's.
                            // A pressure above a value holds below the height where the air has it:
                            // the parachute opens there on the way down, after those at apogee.
                            let rank = match pa {
                                Some(x) => pressure_height_agl(&air, x, elevation).ok_or_else(|| {
                                    self.field_err(
                                        &format!("{path}/trigger/pressure_above_pa"),
                                        format!("{x} Pa is no pressure of the flight's air below 30 km"),
                                    )
                                })?,
                                None => f64::INFINITY,
                            };
                            (
                                TriggerSpec::Conditions {
                                    vertical_speed_below_m_s: vz,
                                    height_above_m: above,
                                    pressure_above_pa: pa,
                                    pressure_below_pa: pb,
                                },
                                above,
                                rank,
                            )
                        }
                    }
                }
                other => {
                    return Err(self.field_err(&format!("{path}/trigger"), format!("trigger {other} has no hpr form")))
                }
            };
            trigger_heights_m.push(h);
            rank.push(r);
            let cd_s = self.num_at(p, "/cd_s_m2")?;
            // RocketPy's trigger sees a pressure with random noise (`noise`: bias, deviation,
            // correlation); hpr's triggers see the flight as it is, so noise is said to be left out.
            let noise = p["noise_bias_std_corr"]
                .as_array()
                .or_else(|| p.pointer("/constructor_kwargs/noise").and_then(Value::as_array));
            if noise.is_some_and(|n| n.iter().any(|x| x.as_f64().is_some_and(|x| x != 0.0))) {
                inputs.push(InputSource {
                    input: "parachutes",
                    file: None,
                    note: format!("parachutes[{k}]'s trigger noise {} is RocketPy's random pressure noise: not flown (hpr's trigger sees no noise)", serde_json::Value::Array(noise.cloned().unwrap_or_default())),
                    check: None,
                });
            }
            // RocketPy adds an air mass k_a ρ (2/3)π R² H to the descent (`Parachute`: its
            // `radius` by default √(C_D·S/(1.4π)), its `height` the radius, k_a from the
            // porosity, 0.0432 by default); hpr flies it as the canopy's added air volume.
            let cd_r = p["drag_coefficient_for_radius"].as_f64().unwrap_or(1.4);
            let r = p["radius_m"].as_f64().unwrap_or_else(|| (cd_s / (cd_r * std::f64::consts::PI)).sqrt());
            let h = p["height_m"].as_f64().unwrap_or(r);
            let k_a = p["added_mass_coefficient"].as_f64().unwrap_or_else(|| {
                let q = p["porosity"].as_f64().unwrap_or(0.0432);
                1.068 * (1.0 - 1.465 * q - 0.25975 * q * q + 1.2626 * q * q * q)
            });
            added_air.push(k_a * (2.0 / 3.0) * std::f64::consts::PI * r * r * h);
            parachutes.push(ParachuteSpec {
                name: self.str_at(p, "/name")?.to_string(),
                cd_s_m2: cd_s,
                trigger,
                lag_s: self.num_at(p, "/lag_s")?,
                added_air_m3: 0.0,
            });
        }

        // RocketPy flies one parachute at a time: each opening starts a descent phase with that
        // parachute's C_D·S alone (RocketPy 1.13.0 `Flight.u_dot_parachute` takes
        // `self.parachute_cd_s`, set from the parachute whose event began the phase), so a main
        // replaces the drogue. hpr sums the drag areas of every open parachute. Each parachute is
        // therefore given its C_D·S less those that open before it, in the order they open, so
        // that the sum hpr flies is RocketPy's area at every moment. A later parachute of the
        // same C_D·S changes nothing when RocketPy opens it (RocketPy's Hedy example gives its
        // main the drogue's area, the main having failed to open fully): it is left out, and said
        // so. A later parachute smaller than an earlier one has no such form and is refused.
        let mut order: Vec<usize> = (0..parachutes.len()).collect();
        order.sort_by(|&i, &j| rank[j].total_cmp(&rank[i]));
        let (mut open_before, mut air_before) = (0.0, 0.0);
        let mut unchanged = Vec::new();
        for &k in &order {
            let own = parachutes[k].cd_s_m2;
            let added = own - open_before;
            if added == 0.0 && own > 0.0 {
                unchanged.push((k, added_air[k] - air_before));
                continue;
            }
            if added.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
                return Err(self.field_err(
                    &format!("/rocket/parachutes/{k}/cd_s_m2"),
                    format!("{own} m² is not larger than the {open_before} m² open before it: RocketPy's replacement has no hpr form"),
                ));
            }
            parachutes[k].cd_s_m2 = added;
            open_before = own;
            // The added mass is RocketPy's of the parachute open alone, in the same way.
            let air = added_air[k] - air_before;
            if air < 0.0 {
                return Err(self.field_err(
                    &format!("/rocket/parachutes/{k}/radius_m"),
                    format!("its added air, {:.4} m³, is less than the {air_before:.4} m³ of the parachute it replaces: RocketPy's replacement has no hpr form", added_air[k]),
                ));
            }
            parachutes[k].added_air_m3 = air;
            air_before = added_air[k];
        }
        unchanged.sort_unstable_by_key(|u| u.0);
        for &(k, air) in unchanged.iter().rev() {
            let p = parachutes.remove(k);
            trigger_heights_m.remove(k);
            let air_note = if air.abs() > 1e-9 {
                format!(" (its added air differs by {air:+.4} m³, which is not flown)")
            } else {
                String::new()
            };
            inputs.push(InputSource {
                input: "parachutes",
                file: None,
                note: format!(
                    "parachutes[{k}] ({}) has the C_D·S of the parachute it replaces ({} m²): nothing changes when it opens, so it is not flown{air_note}",
                    p.name, p.cd_s_m2
                ),
                check: None,
            });
        }

        // RocketPy's `Flight` defaults where the case leaves them out: 80° and 90°, said so.
        let mut angle = |key: &str, default: f64| -> Result<f64, ValidateError> {
            match doc["flight_kwargs"].get(key) {
                None | Some(Value::Null) => {
                    inputs.push(InputSource {
                        input: "launch",
                        file: None,
                        note: format!("flight_kwargs.{key} not given: RocketPy's default, {default}°"),
                        check: None,
                    });
                    Ok(default)
                }
                Some(_) => self.num_at(doc, &format!("/flight_kwargs/{key}")),
            }
        };
        let launch = LaunchSpec {
            rail_length_m: rail_length,
            inclination_deg: angle("inclination", 80.0)?,
            heading_deg: angle("heading", 90.0)?,
            friction: 0.0,
            free_start: None,
        };
        let air_brakes = self.air_brakes(rocket)?;
        let mut flight = Flight {
            rocket: RocketSpec {
                components,
                mass_override: Some(mass_override),
                reference_diameter_m: Some(2.0 * radius),
                aerodynamics,
                offsets,
            },
            motors: vec![motor],
            parachutes,
            air_brakes,
            environment,
            launch,
            settings,
        };

        // Built as a user's flight is built, then checked: every file read against what RocketPy
        // flew (crate::sources), on the curves and tables the wire made of it. A file that does not
        // give what RocketPy flew (a table whose repeated Mach numbers RocketPy orders otherwise,
        // a reshaping hpr does not reproduce) is replaced by the normalized field, and the note
        // says by how much it differed.
        let build = |f: &Flight| f.build().map_err(|e| ValidateError::Build { reason: e.to_string() });
        let mut sim = build(&flight)?;
        let mut rebuild = false;
        for (k, power_on, cd, sampled) in drag_checks {
            let check = sources::check_drag(&sim, power_on, &mach, &cd);
            if let Some(why) = check.failure() {
                let aero = &mut flight.rocket.aerodynamics;
                if power_on {
                    aero.power_on_drag = Some(CdSpec::Table(sampled));
                } else {
                    aero.power_off_drag = Some(CdSpec::Table(sampled));
                }
                inputs[k].note =
                    format!("{}; the file, as read, {why}: RocketPy's sampled table flown", inputs[k].note);
                inputs[k].file = None;
                rebuild = true;
            } else {
                inputs[k].check = Some(check);
            }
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
                let points = sources::sorted_rows(rocketpy_points.clone()).0;
                flight.motors[0].thrust = ThrustSpec::Points(points.iter().map(|&(t, f)| [t, f]).collect());
                let i = &mut inputs[thrust_index];
                i.note = format!("{}; the file, as read, {why}: RocketPy's curve as used flown", i.note);
                i.file = None;
                rebuild = true;
            } else {
                inputs[thrust_index].check = Some(check);
            }
        }
        if rebuild {
            sim = build(&flight)?;
        }
        let clipped = sim.vehicle.motors[0].motor.curve.clipped();
        if clipped.samples > 0 {
            let i = &mut inputs[thrust_index];
            i.note = format!(
                "{}; {} samples below zero clipped to zero (thrust flown max(F, 0), as RocketPy's net thrust; {:.3e} N·s of negative impulse left out of the mass flow)",
                i.note, clipped.samples, clipped.impulse_ns
            );
        }

        // RocketPy's trigger heights are heights of the centre of dry mass above its launch height;
        // hpr measures its trigger heights from the site, so each is raised by the centre of dry
        // mass's height above the site on the pad.
        let earth = &sim.env.earth;
        let lift = earth.height_m(&crate::measure::dry_cg_on_pad(&sim)) - earth.site().h_m;
        for (p, h) in flight.parachutes.iter_mut().zip(&trigger_heights_m) {
            match (&mut p.trigger, h) {
                (TriggerSpec::HeightM(t), Some(h)) => *t = h + lift,
                (TriggerSpec::Conditions { height_above_m: Some(t), .. }, Some(h)) => *t = h + lift,
                _ => {}
            }
            // A pressure holds at a height of RocketPy's centre of dry mass, which hpr's is
            // `lift` above: the pressure there (the same air, a little higher).
            if let TriggerSpec::Conditions { pressure_above_pa, pressure_below_pa, .. } = &mut p.trigger {
                for x in [pressure_above_pa, pressure_below_pa].into_iter().flatten() {
                    let z = pressure_height_agl(&sim.env.atmosphere, *x, elevation).ok_or_else(|| {
                        self.field_err(
                            &format!("/rocket/parachutes/{}", p.name),
                            format!("{x} Pa is no pressure of the flight's air below 30 km"),
                        )
                    })?;
                    *x = sim
                        .env
                        .atmosphere
                        .air(elevation + z + lift)
                        .map_err(|e| ValidateError::Build { reason: e.to_string() })?
                        .pressure_pa;
                }
            }
        }
        // RocketPy's frame has its origin at the centre of dry mass on the pad, hpr's at the rail's
        // foot: a state RocketPy starts from is moved by where that centre sits in hpr's.
        let pad_dry_cg = crate::measure::dry_cg_on_pad(&sim);
        flight.launch.free_start = self.initial_solution(
            doc,
            sigma,
            self.num_at(env, "/elevation_m")?,
            [pad_dry_cg.x(), pad_dry_cg.y(), pad_dry_cg.z()],
        )?;
        Ok(Converted {
            flight,
            inputs,
            rail_exit_travel_m: rail_exit_travel,
            trigger_heights_m,
            trigger_lift_m: lift,
            weather,
        })
    }

    /// hpr's settings from RocketPy's `Flight` arguments beyond the rail and its direction.
    /// `max_time` is where RocketPy's flight stops (Lince's example stops its first flight under
    /// the canopy, to go on from there with another rocket): hpr's time cap. RocketPy's own
    /// integrator settings (`rtol`, `atol`, step limits, `time_overshoot`, `ode_solver`) leave the
    /// flight as it is; hpr flies at its own tolerance (ADR 0011). `terminate_on_apogee` is
    /// hpr's `stop_at: apogee`. Anything else, or a flight
    /// that starts from another's state (`initial_solution`), has no hpr form.
    fn flight_settings(&self, doc: &Value) -> Result<SettingsSpec, ValidateError> {
        let mut settings = SettingsSpec::default();
        let Some(kwargs) = doc["flight_kwargs"].as_object() else {
            return Err(self.field_err("flight_kwargs", "missing or not an object"));
        };
        for (k, v) in kwargs {
            let field = format!("flight_kwargs.{k}");
            match k.as_str() {
                "rail_length" | "inclination" | "heading" => {}
                "max_time" => match v.as_f64() {
                    Some(t) if t > 0.0 && t.is_finite() => settings.time_cap_s = t,
                    _ => return Err(self.field_err(&field, "not a positive time")),
                },
                "rtol" | "atol" | "max_time_step" | "min_time_step" | "time_overshoot" | "ode_solver" | "verbose"
                | "name" => {}
                // RocketPy's flight ends at its apogee, and hpr's then does too.
                "terminate_on_apogee" => {
                    if v.as_bool() == Some(true) {
                        settings.stop_at = StopAtSpec::Apogee;
                    }
                }
                "equations_of_motion" if v.as_str().is_none_or(|e| e == "standard") => {}
                _ if v.is_null() => {}
                // A second stage, or a flight after an event, goes on from another flight's state:
                // hpr's free start (`Case::initial_solution`).
                "initial_solution" => {}
                _ => return Err(self.field_err(&field, format!("{} has no hpr form", sources::describe(v)))),
            }
        }
        Ok(settings)
    }

    /// A list of [x, y] points (a free-form fin's outline), or an error naming `field`.
    fn points(&self, v: &Value, field: &str) -> Result<Vec<[f64; 2]>, ValidateError> {
        v.as_array()
            .ok_or_else(|| self.field_err(field, "missing or not a list of points"))?
            .iter()
            .map(|p| match (p.get(0).and_then(Value::as_f64), p.get(1).and_then(Value::as_f64), p.get(2)) {
                (Some(x), Some(y), None) => Ok([x, y]),
                _ => Err(self.field_err(field, "a point is not two numbers")),
            })
            .collect()
    }

    /// An airfoil's section lift slope, per radian, as RocketPy takes it: the slope at 1e-3 of
    /// its lift curve interpolated linearly (`Fins.evaluate_lift_coefficient`,
    /// `differentiate_complex_step(x=1e-3)` on a linear `Function`, then × 180/π for a curve in
    /// degrees), i.e. the slope of the segment that holds 1e-3. The curve is the case's
    /// `table_as_loaded`, the file `source_file` names, or the airfoil itself as a list of
    /// points; `angle_unit` (default radians) is its angle's unit.
    fn airfoil_slope(&self, a: &Value, path: &str) -> Result<f64, ValidateError> {
        let pairs = |v: &Value, field: &str| -> Result<Vec<(f64, f64)>, ValidateError> {
            v.as_array()
                .ok_or_else(|| self.field_err(field, "not a list of points"))?
                .iter()
                .map(|p| match (p.get(0).and_then(Value::as_f64), p.get(1).and_then(Value::as_f64)) {
                    (Some(x), Some(y)) => Ok((x, y)),
                    _ => Err(self.field_err(field, "a point is not two numbers")),
                })
                .collect()
        };
        let (mut points, unit) = match a {
            Value::Array(_) => (pairs(a, path)?, None),
            Value::Object(o) => {
                let unit = o.get("angle_unit").and_then(Value::as_str);
                let points = match (o.get("table_as_loaded").filter(|v| !v.is_null()), o.get("source_file")) {
                    (Some(t), _) => pairs(t, &format!("{path}/table_as_loaded"))?,
                    (None, Some(Value::String(rel))) => {
                        let (file, bytes) = sources::read_named(&self.name, &self.data_root, rel)?;
                        sources::drag_rows(&sources::latin1(&bytes))
                            .map_err(|reason| ValidateError::Read { path: file.display().to_string(), reason })?
                    }
                    _ => return Err(self.field_err(path, "neither table_as_loaded nor source_file")),
                };
                (points, unit)
            }
            _ => return Err(self.field_err(path, "not a table or an object")),
        };
        points.sort_by(|p, q| p.0.total_cmp(&q.0));
        if points.len() < 2 {
            return Err(self.field_err(path, "needs at least two points"));
        }
        // The segment bisect_left puts 1e-3 in: its right end is the first point at or after it.
        let k = points.iter().position(|p| p.0 >= 1e-3).unwrap_or(points.len() - 1).max(1);
        let (p0, p1) = (points[k - 1], points[k]);
        if p1.0 <= p0.0 {
            return Err(self.field_err(path, "repeats an angle where its slope is taken"));
        }
        let per = (p1.1 - p0.1) / (p1.0 - p0.0);
        match unit {
            None | Some("radians") => Ok(per),
            Some("degrees") => Ok(per * 180.0 / PI),
            Some(other) => Err(self.field_err(&format!("{path}/angle_unit"), format!("unknown unit {other:?}"))),
        }
    }

    /// The environment: the site and gravity, and either the `profile` of a weather variant (the
    /// atmosphere and wind RocketPy took from the day's weather, sampled against height above sea
    /// level) as hpr's table atmosphere and wind, or ISA with the variant's constant wind.
    fn environment(&self, env: &Value) -> Result<(EnvironmentSpec, Weather), ValidateError> {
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
        let (atmosphere, wind, weather) = match env.get("profile").filter(|p| p.is_object()) {
            Some(p) => {
                let col = |k: &str| -> Result<Vec<f64>, ValidateError> {
                    let field = format!("environments.profile.{k}");
                    p[k].as_array()
                        .ok_or_else(|| self.field_err(&field, "missing or not a list"))?
                        .iter()
                        .map(|x| x.as_f64().ok_or_else(|| self.field_err(&field, "not a number")))
                        .collect()
                };
                let (mut h, mut pr, mut t) = (col("height_asl_m")?, col("pressure_pa")?, col("temperature_k")?);
                let (east, north) = (col("wind_u_east_m_s")?, col("wind_v_north_m_s")?);
                if h.len() < 2 || [pr.len(), t.len(), east.len(), north.len()].iter().any(|&n| n != h.len()) {
                    return Err(self.field_err("environments.profile", "needs two or more rows of equal length"));
                }
                // The profile starts at the ground, where the flight ends: a centre of mass a hair
                // below it (the last step's end, before the ground event is located) must still
                // find air, so the first layer is carried 100 m down on its own gradients (linear
                // temperature, log-linear pressure, as the table interpolates).
                let f = 100.0 / (h[1] - h[0]);
                h.insert(0, h[0] - 100.0);
                pr.insert(0, (pr[0].ln() - f * (pr[1].ln() - pr[0].ln())).exp());
                t.insert(0, t[0] - f * (t[1] - t[0]));
                let wind_h = h[1..].to_vec();
                (
                    AtmosphereSpec::Table { height_m: h, pressure_pa: pr, temperature_k: t },
                    WindSpec::Table { height_m: wind_h, east_m_s: east, north_m_s: north },
                    Weather::Real,
                )
            }
            None => (
                AtmosphereSpec::Isa,
                WindSpec::Constant {
                    east_m_s: self.num_at(env, "/wind_u_east_m_s")?,
                    north_m_s: self.num_at(env, "/wind_v_north_m_s")?,
                },
                Weather::Isa,
            ),
        };
        Ok((
            EnvironmentSpec {
                latitude_deg: self.num_at(env, "/latitude_deg")?,
                longitude_deg: self.num_at(env, "/longitude_deg")?,
                elevation_m: Some(self.num_at(env, "/elevation_m")?),
                ellipsoidal_height_m: None,
                // RocketPy has no geoid: its heights above sea level are the ellipsoidal heights its
                // gravity formula takes (as engine/tests/val_rocketpy_environment.rs).
                geoid_undulation_m: 0.0,
                gravity,
                earth_rotation: true,
                atmosphere,
                wind,
            },
            weather,
        ))
    }

    /// RocketPy's eccentricities as hpr's offsets (ADR 0042): the rocket's final
    /// `cp_eccentricity_x/y` and `thrust_eccentricity_x/y` (`rocket.eccentricity`; RocketPy's
    /// `add_cm_eccentricity(x, y)` sets both to (−x, −y)), turned from RocketPy's body axes into
    /// hpr's. RocketPy rolls its body axes at launch by the first rail buttons' angular position φ
    /// (`Flight`'s initial spin angle: φ tail to nose, 360° − φ nose to tail), about the axis
    /// from hpr's, whose x is the rail's right: e_hpr = R_z(φ) e. An eccentricity the record
    /// keeps without those four final values is refused rather than flown as zero.
    fn offsets(&self, rocket: &Value, sigma: f64) -> Result<Option<OffsetsSpec>, ValidateError> {
        let e = &rocket["eccentricity"];
        let finals = ["cp_eccentricity_x", "cp_eccentricity_y", "thrust_eccentricity_x", "thrust_eccentricity_y"]
            .map(|k| e[k].as_f64());
        let [Some(cx), Some(cy), Some(tx), Some(ty)] = finals else {
            if let Some((field, v)) = nonzero_under(rocket, "/rocket", &|k| k.contains("eccentricit")) {
                return Err(self.field_err(
                    &field,
                    format!("an eccentricity of {v} m without the rocket's final cp_eccentricity_x/y and thrust_eccentricity_x/y (rocket.eccentricity): hpr cannot tell where it acts"),
                ));
            }
            return Ok(None);
        };
        if [cx, cy, tx, ty].iter().all(|&v| v == 0.0) {
            return Ok(None);
        }
        let phi_deg = self.roll_deg(rocket, sigma)?;
        let (s, c) = phi_deg.to_radians().sin_cos();
        let turn = |x: f64, y: f64| [c * x - s * y, s * x + c * y];
        Ok(Some(OffsetsSpec { aero_m: turn(cx, cy), thrust_m: turn(tx, ty) }))
    }

    /// The angle φ by which RocketPy's body axes are rolled from hpr's (v_hpr = R_z(φ) v_rp):
    /// `Flight`'s initial spin angle, the first rail buttons' angular position tail to nose,
    /// 360° − it nose to tail, 0 without rail buttons (RocketPy 1.13.0 `Flight`'s initial state).
    fn roll_deg(&self, rocket: &Value, sigma: f64) -> Result<f64, ValidateError> {
        Ok(match rocket["rail_buttons"].as_array().and_then(|v| v.first()) {
            None => 0.0,
            Some(b) => {
                let a = b["angular_position"].as_f64().ok_or_else(|| {
                    self.field_err(
                        "/rocket/rail_buttons/0/angular_position",
                        "missing or not a number: RocketPy rolls its body axes by it",
                    )
                })?;
                if sigma > 0.0 {
                    a
                } else {
                    360.0 - a
                }
            }
        })
    }

    /// RocketPy's `initial_solution` (a flight that goes on from another's state: a second
    /// stage, a flight after an event) as hpr's free start, or `None` without one.
    fn initial_solution(
        &self,
        doc: &Value,
        sigma: f64,
        elevation_m: f64,
        pad_dry_cg: [f64; 3],
    ) -> Result<Option<FreeStartSpec>, ValidateError> {
        let field = "flight_kwargs.initial_solution";
        let v = match doc["flight_kwargs"].get("initial_solution") {
            None | Some(Value::Null) => return Ok(None),
            Some(v) => v,
        };
        // Only a flight from a state needs the roll of RocketPy's body axes.
        let roll_deg = self.roll_deg(&doc["rocket"], sigma)?;
        let state: Vec<f64> = v
            .as_array()
            .filter(|a| a.len() == 14)
            .and_then(|a| a.iter().map(Value::as_f64).collect::<Option<Vec<f64>>>())
            .ok_or_else(|| {
                self.field_err(field, "not the 14 numbers [t, x, y, z, vx, vy, vz, e0, e1, e2, e3, w1, w2, w3]")
            })?;
        let state: [f64; 14] = state.try_into().expect("14 numbers");
        Ok(Some(free_start_of_rocketpy_state(&state, roll_deg, elevation_m, pad_dry_cg)))
    }

    /// The air brakes the rocket carries (`rocket.air_brakes`): RocketPy's `AirBrakes` with its
    /// C_D table of (deployment level, Mach, C_D) rows, its reference area, `override_rocket_drag`
    /// (replace) or not (add), and its open-loop schedule sampled at the controller's rate.
    fn air_brakes(&self, rocket: &Value) -> Result<Vec<AirBrakesSpec>, ValidateError> {
        let list: Vec<&Value> = match &rocket["air_brakes"] {
            Value::Null => return Ok(Vec::new()),
            Value::Array(v) => v.iter().collect(),
            one => vec![one],
        };
        let mut out = Vec::new();
        for (k, b) in list.into_iter().enumerate() {
            let path = if rocket["air_brakes"].is_array() {
                format!("/rocket/air_brakes/{k}")
            } else {
                "/rocket/air_brakes".to_string()
            };
            let lit = &b["literal"];
            let rows = lit["drag_coefficient_curve"].as_array().ok_or_else(|| {
                self.field_err(&format!("{path}/literal/drag_coefficient_curve"), "missing or not a list")
            })?;
            let mut triples = Vec::new();
            for r in rows {
                match (
                    r.get(0).and_then(Value::as_f64),
                    r.get(1).and_then(Value::as_f64),
                    r.get(2).and_then(Value::as_f64),
                ) {
                    (Some(l), Some(m), Some(c)) => triples.push((l, m, c)),
                    _ => {
                        return Err(self.field_err(
                            &format!("{path}/literal/drag_coefficient_curve"),
                            "a row is not (deployment level, Mach, C_D)",
                        ))
                    }
                }
            }
            let mut levels: Vec<f64> = triples.iter().map(|t| t.0).collect();
            let mut machs: Vec<f64> = triples.iter().map(|t| t.1).collect();
            levels.sort_by(f64::total_cmp);
            levels.dedup();
            machs.sort_by(f64::total_cmp);
            machs.dedup();
            let mut grid = vec![vec![f64::NAN; machs.len()]; levels.len()];
            for &(l, m, c) in &triples {
                let i = levels.partition_point(|&x| x < l);
                let j = machs.partition_point(|&x| x < m);
                grid[i][j] = c;
            }
            // hpr's table is a grid; RocketPy weighs scattered rows, each as often as it is
            // given, which a grid with holes or a repeated point would not reproduce.
            if grid.iter().flatten().any(|c| c.is_nan()) {
                return Err(self.field_err(
                    &format!("{path}/literal/drag_coefficient_curve"),
                    "the rows do not fill a grid of deployment levels by Mach numbers",
                ));
            }
            if triples.len() != levels.len() * machs.len() {
                return Err(self.field_err(
                    &format!("{path}/literal/drag_coefficient_curve"),
                    "a (deployment level, Mach) point is given more than once",
                ));
            }
            // hpr's air brakes follow a schedule; a controller of the flight's state (RocketPy's
            // `controller_function` reading it) has none, and replaying the levels RocketPy's
            // controller applied would fly RocketPy's flight, not the controller.
            let closed_loop = b["controller_type"].as_str().filter(|c| c.replace(['-', '_', ' '], "") != "openloop");
            let schedule = b["schedule_unclamped_sampled_0p1s"]
                .as_array()
                .ok_or_else(|| match closed_loop {
                    Some(kind) => self.field_err(
                        &format!("{path}/controller_type"),
                        format!("a {kind:?} controller has no hpr form: hpr's air brakes follow a schedule of level against time (schedule_unclamped_sampled_0p1s)"),
                    ),
                    None => self.field_err(&format!("{path}/schedule_unclamped_sampled_0p1s"), "missing or not a list"),
                })?
                .iter()
                .map(|p| match (p.get(0).and_then(Value::as_f64), p.get(1).and_then(Value::as_f64)) {
                    (Some(t), Some(l)) => Ok([t, l]),
                    _ => {
                        Err(self
                            .field_err(&format!("{path}/schedule_unclamped_sampled_0p1s"), "a point is not (t, level)"))
                    }
                })
                .collect::<Result<Vec<_>, _>>()?;
            let rate = b["controller_sampling_rate_hz"].as_f64().or_else(|| lit["sampling_rate"].as_f64()).ok_or_else(
                || self.field_err(&format!("{path}/controller_sampling_rate_hz"), "missing or not a number"),
            )?;
            let clamp = match (&b["clamp"], &lit["clamp"]) {
                (Value::Array(r), _) if r.len() == 2 && r[0].as_f64() == Some(0.0) && r[1].as_f64() == Some(1.0) => {
                    true
                }
                (Value::Bool(c), _) | (Value::Null, Value::Bool(c)) => *c,
                (Value::Null, Value::Null) => true,
                (other, _) => {
                    return Err(self.field_err(
                        &format!("{path}/clamp"),
                        format!("{other} has no hpr form (clamp to [0, 1] or not)"),
                    ))
                }
            };
            let replace =
                b["override_rocket_drag"].as_bool().or_else(|| lit["override_rocket_drag"].as_bool()).unwrap_or(false);
            out.push(AirBrakesSpec {
                name: lit["name"].as_str().unwrap_or("air brakes").to_string(),
                levels,
                mach: machs,
                cd: grid,
                // RocketPy builds the table as a `Function` of two inputs with no interpolation
                // named, which is Shepard's weighting (decision 0016): the same inputs fly the
                // same C_D.
                interpolation: BrakeInterpolationSpec::Shepard,
                reference_area_m2: b["reference_area_m2"].as_f64().or_else(|| lit["reference_area"].as_f64()),
                mode: if replace { BrakeModeSpec::Replace } else { BrakeModeSpec::Add },
                schedule,
                controller_rate_hz: rate,
                clamp,
            });
        }
        Ok(out)
    }

    /// The motor: RocketPy's `SolidMotor` (BATES grains), `GenericMotor` (a lumped cylinder of
    /// propellant filling its chamber, RocketPy 1.13.0 `GenericMotor`), or any other class (a
    /// `HybridMotor`, a `LiquidMotor`) as a table of its propellant's mass, centre and inertia
    /// from the case's `timeseries_motor_frame`; where its thrust came from; and RocketPy's curve
    /// as used, from ignition, which that thrust is checked against.
    ///
    /// RocketPy's motor times are flight times: a burn that starts after the flight does
    /// (`burn_start_time_s` > 0: Defiance's thrust file starts at 0.1 s, with zero thrust before,
    /// `Function(..., extrapolation="zero")`) is hpr's ignition time, and every curve and table is
    /// shifted to start there.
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
        let burn_start = self.num_at(m, "/burn_start_time_s")?;
        let used = &m["thrust_curve_as_used_by_rocketpy"];
        // RocketPy's curve as used, from ignition.
        let rocketpy_points: Vec<(f64, f64)> = used["points_t_s_thrust_N"]
            .as_array()
            .ok_or_else(|| self.field_err("rocket.motor.thrust_curve_as_used_by_rocketpy", "missing"))?
            .iter()
            .map(|p| (p[0].as_f64().unwrap_or(f64::NAN) - burn_start, p[1].as_f64().unwrap_or(f64::NAN)))
            .filter(|p| !(p.0 < 0.0))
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
        let (thrust, source) = self.thrust(m, &rocketpy_points, burn_start)?;
        let class = self.str_at(m, "/class")?;
        let mut table = None;
        let mut motor_note = None;
        // RocketPy's grains may burn at their cores alone (`only_radial_burn`, as Halcyon's
        // hybrid's do); hpr's burn at their ends as well, which moves only the propellant's
        // inertia (on Calisto's grains the apogee by 0.05 m): flown so, and said.
        if a["only_radial_burn"].as_bool() == Some(true) {
            motor_note = Some(InputSource {
                input: "motor",
                file: None,
                note: "RocketPy's grains burn only at their cores (only_radial_burn); hpr's burn at their ends as well, which changes the propellant's inertia, not its mass".into(),
                check: None,
            });
        }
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
            _ => {
                let burn_s = rocketpy_points.last().map_or(0.0, |p| p.0);
                let (spec, note) = self.propellant_table(m, a, &fwd, burn_start, burn_s)?;
                table = Some(spec);
                motor_note = note;
                (None, None, None, None, None)
            }
        };
        Ok((
            MotorSpec {
                nozzle_station_m,
                ignition_s: burn_start,
                thrust,
                propellant_mass_kg,
                dry_mass_kg: Some(self.num_at(a, "/dry_mass")?),
                dry_cg_m: Some(fwd(self.num_at(a, "/center_of_dry_mass_position")?)),
                dry_inertia_kg_m2: Some([self.num_at(a, "/dry_I_11")?, self.num_at(a, "/dry_I_33")?]),
                length_m,
                diameter_m,
                propellant_cg_m,
                grains,
                propellant_table: table,
                nozzle_exit_radius_m: self.num_at(a, "/nozzle_radius")?,
                // RocketPy's pressure thrust, (p_ref − p)·A_nozzle, where the motor names p_ref
                // (`Motor.reference_pressure`); hpr's is the same term.
                reference_pressure_pa: a["reference_pressure"]
                    .as_f64()
                    .or_else(|| self.motor_kwarg(m, "reference_pressure").and_then(Value::as_f64)),
                total_impulse_ns: None,
                thrust_factor: 1.0,
            },
            source,
            rocketpy_points,
            motor_note,
        ))
    }

    /// A motor whose propellant RocketPy tracks by its tanks and grains (a `HybridMotor`, a
    /// `LiquidMotor`) as hpr's propellant table, from the case's `timeseries_motor_frame`:
    /// RocketPy's propellant mass, its centre, and its mass flow at each sample, with the
    /// propellant's own inertia taken from RocketPy's whole-motor inertia by the parallel-axis
    /// theorem: I_p = I_11 − [I_dry + m_dry (z_dry − z)²] − m_p (z_p − z)² about the motor's centre
    /// z, and I_p,axial = I_33 − I_dry,33 (Beer & Johnston; RocketPy's `Motor.I_11` is formed the
    /// same way). Samples after burnout are dropped (hpr fixes the mass properties then).
    fn propellant_table(
        &self,
        m: &Value,
        a: &Value,
        fwd: &dyn Fn(f64) -> f64,
        burn_start: f64,
        burn_s: f64,
    ) -> Result<(PropellantTableSpec, Option<InputSource>), ValidateError> {
        let ts = &m["timeseries_motor_frame"];
        let col = |k: &str, required: bool| -> Result<Option<Vec<f64>>, ValidateError> {
            let field = format!("rocket.motor.timeseries_motor_frame.{k}");
            match ts.get(k) {
                None | Some(Value::Null) if !required => Ok(None),
                v => v
                    .and_then(Value::as_array)
                    .ok_or_else(|| self.field_err(&field, "missing or not a list"))?
                    .iter()
                    .map(|x| x.as_f64().ok_or_else(|| self.field_err(&field, "not a number")))
                    .collect::<Result<Vec<_>, _>>()
                    .map(Some),
            }
        };
        let need = |k: &str| -> Result<Vec<f64>, ValidateError> { Ok(col(k, true)?.unwrap_or_default()) };
        let t = need("t_s")?;
        let mass = need("propellant_mass_kg")?;
        let z_p = need("center_of_propellant_mass_m")?;
        let z = need("center_of_mass_m")?;
        let i11 = need("I_11_about_motor_cm_kgm2")?;
        let i33 = need("I_33_kgm2")?;
        let flow = col("mass_flow_rate_kg_s", false)?;
        let n = t.len();
        if [mass.len(), z_p.len(), z.len(), i11.len(), i33.len()].iter().any(|&k| k != n)
            || flow.as_ref().is_some_and(|f| f.len() != n)
        {
            return Err(self.field_err("rocket.motor.timeseries_motor_frame", "columns of different lengths"));
        }
        let (m_dry, z_dry) = (self.num_at(a, "/dry_mass")?, self.num_at(a, "/center_of_dry_mass_position")?);
        let (dry_11, dry_33) = (self.num_at(a, "/dry_I_11")?, self.num_at(a, "/dry_I_33")?);
        let mut spec = PropellantTableSpec {
            t_s: Vec::new(),
            mass_kg: Vec::new(),
            mass_flow_kg_s: flow.as_ref().map(|_| Vec::new()),
            cg_m: Vec::new(),
            inertia_kg_m2: Some(Vec::new()),
        };
        for k in 0..n {
            let tk = t[k] - burn_start;
            // Within a microsecond of burnout is burnout (the samples' own rounding).
            if tk > burn_s + 1e-6 {
                break;
            }
            let tk = tk.clamp(0.0, burn_s);
            let dz_dry = z_dry - z[k];
            let dz_p = z_p[k] - z[k];
            let it = i11[k] - (dry_11 + m_dry * dz_dry * dz_dry) - mass[k] * dz_p * dz_p;
            let ia = i33[k] - dry_33;
            // Rounding in RocketPy's sums leaves a few parts in 1e12 of the whole below zero
            // when the propellant is nearly gone; more than that is an inconsistent case.
            let floor = |x: f64, whole: f64, what: &str| -> Result<f64, ValidateError> {
                if x >= 0.0 {
                    Ok(x)
                } else if x > -1e-9 * whole.abs().max(1.0) {
                    Ok(0.0)
                } else {
                    Err(self.field_err(
                        &format!("rocket.motor.timeseries_motor_frame.{what}[{k}]"),
                        format!("leaves the propellant a negative inertia ({x} kg·m²)"),
                    ))
                }
            };
            spec.t_s.push(tk);
            spec.mass_kg.push(mass[k]);
            spec.cg_m.push(fwd(z_p[k]));
            if let (Some(out), Some(f)) = (spec.mass_flow_kg_s.as_mut(), flow.as_ref()) {
                out.push(f[k]);
            }
            if let Some(v) = spec.inertia_kg_m2.as_mut() {
                v.push([floor(it, i11[k], "I_11_about_motor_cm_kgm2")?, floor(ia, i33[k], "I_33_kgm2")?]);
            }
        }
        // RocketPy keeps a motor's mass flow apart from its propellant mass and need not make
        // them agree (its SEB example's liquid motor gives −1.73 kg/s at ignition where the mass
        // falls by 0.57 kg/s); a flow the masses cannot have is not flown, and hpr takes the flow
        // from the masses, as where a case gives none. RocketPy uses its flow in the jet's
        // damping alone.
        let mut note = None;
        if let Some(flow) = spec.mass_flow_kg_s.as_deref() {
            if let Err((i, why)) = hpr_engine::motor::flows_fit_masses(&spec.t_s, &spec.mass_kg, flow) {
                note = Some(InputSource {
                    input: "motor",
                    file: None,
                    note: format!(
                        "rocket.motor.timeseries_motor_frame.mass_flow_rate_kg_s[{i}] (t = {} s after ignition): {why}; the flow is taken from the propellant masses",
                        spec.t_s[i]
                    ),
                    check: None,
                });
                spec.mass_flow_kg_s = None;
            }
        }
        Ok((spec, note))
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
    /// is not such a file or RocketPy reshapes it. A CSV's rows are taken as RocketPy's
    /// `Function` takes them (sorted, repeats dropped, `sources::sorted_rows`), and shifted to
    /// start at ignition when the burn starts after the flight (`burn_start_s` > 0).
    fn thrust(
        &self,
        m: &Value,
        rocketpy_points: &[(f64, f64)],
        burn_start_s: f64,
    ) -> Result<(ThrustSpec, InputSource), ValidateError> {
        let declared = self.motor_kwarg(m, "thrust_source").unwrap_or(&Value::Null);
        let fallback = |why: String| {
            let points = sources::sorted_rows(rocketpy_points.to_vec()).0.iter().map(|&(t, f)| [t, f]).collect();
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
        if burn_start_s != 0.0 && kind == ThrustFile::Eng {
            // A RASP curve starts at its ignition; RocketPy's burn starting later has been clipped
            // to it, which the text cannot say.
            return Ok(fallback(format!("the burn starts at {burn_start_s} s on a RASP curve")));
        }
        let (_, bytes) = sources::read_named(&self.name, &self.data_root, rel)?;
        let mut text = sources::latin1(&bytes);
        let mut read_note = "read".to_string();
        // A file hpr's reader refuses (Lince's `.eng` has no RASP header line, which RocketPy's
        // reader does not need) is said so, and RocketPy's curve as used is flown.
        let unreadable = |reason: String| fallback(format!("the file {rel} is not one hpr reads ({reason})"));
        if kind == ThrustFile::Csv {
            let raw = match hpr_service::wire::parse_csv_curve(&text) {
                Ok(raw) => raw,
                Err(reason) => return Ok(unreadable(reason)),
            };
            let (rows, note) = sources::sorted_rows(raw);
            if note != "read" || burn_start_s != 0.0 {
                read_note = note;
                let mut out = String::new();
                for (t, f) in rows {
                    let t = t - burn_start_s;
                    if t >= 0.0 {
                        out += &format!("{t},{f}\n");
                    }
                }
                if burn_start_s != 0.0 {
                    read_note += &format!(
                        "; shifted by −{burn_start_s} s to start at ignition, RocketPy's burn_start_time (thrust zero before it)"
                    );
                }
                text = out;
            }
        }
        let full = match kind.curve(&text) {
            Ok(full) => full,
            Err(reason) => return Ok(unreadable(reason)),
        };
        let end = full.burn_time_s();
        let (text, note) = match self.motor_kwarg(m, "burn_time").map(|v| (v, sources::declared_burn_time(v))) {
            None => (text, format!("{read_note}; no burn_time declared")),
            Some((v, None)) => {
                return Err(self.field_err(
                    "rocket.motor.constructor_kwargs.burn_time",
                    format!("{} is not a time or a pair of times", sources::describe(v)),
                ))
            }
            Some((_, Some((start, _)))) if start != burn_start_s => {
                return Err(self.field_err(
                    "rocket.motor.constructor_kwargs.burn_time",
                    format!("a burn starting at {start} s, not at the motor's burn_start_time {burn_start_s} s, has no hpr form"),
                ))
            }
            Some((_, Some((_, t_abs)))) if t_abs - burn_start_s < end => {
                let t = t_abs - burn_start_s;
                let f = full.thrust_n(t);
                (sources::cut_at_burn_time(kind, &text, t, f), format!("{read_note}; cut at the declared burn_time {t_abs} s (the file ends at {} s), the end point {f} N interpolated", end + burn_start_s))
            }
            Some((_, Some((_, t)))) if t - burn_start_s > end => (
                text,
                format!("{read_note}; the declared burn_time {t} s is after the file's end {} s, which RocketPy keeps", end + burn_start_s),
            ),
            Some((_, Some((_, t)))) => (text, format!("{read_note}; the declared burn_time {t} s is the file's end")),
        };
        let spec = match kind {
            ThrustFile::Eng => ThrustSpec::Eng { text, designation: None },
            ThrustFile::Csv => ThrustSpec::Csv(text),
        };
        Ok((spec, InputSource { input: "thrust", file: Some(rel.to_string()), note, check: None }))
    }
}

/// The first number under `v` (its path below `path`, and its value) whose key `pick` takes and
/// which is not zero.
fn nonzero_under(v: &Value, path: &str, pick: &dyn Fn(&str) -> bool) -> Option<(String, f64)> {
    match v {
        Value::Object(o) => o.iter().find_map(|(k, x)| {
            let here = format!("{path}/{k}");
            match x.as_f64() {
                Some(n) if pick(k) || pick(path) => (n != 0.0).then_some((here, n)),
                _ => nonzero_under(x, &here, pick),
            }
        }),
        Value::Array(a) => a.iter().enumerate().find_map(|(i, x)| {
            let here = format!("{path}/{i}");
            match x.as_f64() {
                Some(n) if pick(path) => (n != 0.0).then_some((here, n)),
                _ => nonzero_under(x, &here, pick),
            }
        }),
        _ => None,
    }
}

/// The height above the site at which `atmosphere` has the pressure `pa`, by bisection over
/// the heights from the site to 30 km up (pressure falls with height: hydrostatics), or `None`
/// where it has no such pressure there. For the order in which parachutes open.
fn pressure_height_agl(atmosphere: &hpr_engine::atmosphere::Atmosphere, pa: f64, elevation_m: f64) -> Option<f64> {
    let p = |h: f64| atmosphere.air(elevation_m + h).ok().map(|a| a.pressure_pa);
    let (mut lo, mut hi) = (0.0, 30_000.0);
    if p(lo)? < pa {
        // Above the value only below the ground: it holds nowhere the flight goes.
        return None;
    }
    if p(hi)? > pa {
        return None;
    }
    // 60 halvings of 30 km: below a micrometre.
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if p(mid)? > pa {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Some(0.5 * (lo + hi))
}

/// A RocketPy state [t, x, y, z, vx, vy, vz, e0, e1, e2, e3, w1, w2, w3] (RocketPy 1.13.0
/// `Flight.initial_solution`: the centre of dry mass in RocketPy's launch frame, x east, y north,
/// z above sea level, its velocity, the quaternion body → launch frame, the body rates) as
/// hpr's free start of the centre of dry mass. `pad_dry_cg` is that centre on the pad in hpr's
/// launch frame (RocketPy's origin; hpr's is the rail's foot), `elevation_m` RocketPy's site
/// height. RocketPy's body axes are hpr's rolled by φ = `roll_deg` (v_hpr = R_z(φ) v_rp,
/// `Case::roll_deg`), so R_hpr = R_rp R_z(−φ): q_hpr = q_rp ⊗ (cos φ/2, 0, 0, −sin φ/2) (the
/// Hamilton product; Kuipers 1999, eq. 5.3) and ω_hpr = R_z(φ) ω_rp.
pub fn free_start_of_rocketpy_state(
    state: &[f64; 14],
    roll_deg: f64,
    elevation_m: f64,
    pad_dry_cg: [f64; 3],
) -> FreeStartSpec {
    let [t, x, y, z, vx, vy, vz, w, qx, qy, qz, p, q, r] = *state;
    let (s, c) = (0.5 * roll_deg.to_radians()).sin_cos();
    let (sp, cp) = roll_deg.to_radians().sin_cos();
    FreeStartSpec {
        t_s: t,
        point: StartPointSpec::CentreOfDryMass,
        east_m: pad_dry_cg[0] + x,
        north_m: pad_dry_cg[1] + y,
        up_m: pad_dry_cg[2] + (z - elevation_m),
        v_east_m_s: vx,
        v_north_m_s: vy,
        v_up_m_s: vz,
        q_wxyz: [w * c + qz * s, qx * c - qy * s, qy * c + qx * s, qz * c - w * s],
        omega_rad_s: [cp * p - sp * q, sp * p + cp * q, r],
    }
}
