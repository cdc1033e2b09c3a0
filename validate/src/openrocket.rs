//! OpenRocket 23.09's neutral JSON geometry (`openrocket/aero/<design>.json` of the reference
//! data, described field by field in its `aero/README.md`) turned into hpr's wire [`RocketSpec`],
//! and a design's recorded flight (`flights/examples_sim0.json`) into an hpr [`Flight`].
//!
//! The converter reads only the format's documented fields, never a design's name, so that it
//! runs on designs it has never seen. What it cannot build is a [`ValidateError::Field`] naming
//! the component (its JSON pointer, kind and name) and the reason.
//!
//! - **Bodies.** `NoseCone`, `BodyTube` and `Transition` become hpr's nose cone, tube and
//!   transition at their `x_from_nose_tip_m`, with OpenRocket's shape and `shape_parameter`
//!   (its ogive is hpr's ogive series, its ellipsoid hpr's elliptical nose), radii, finish
//!   (`roughness_m`) and drag override.
//! - **Fins.** `TrapezoidFinSet` from its chords, span and sweep length; `EllipticalFinSet` from
//!   its root chord and height; `FreeformFinSet` from `fin_points_m`; each at
//!   `leading_root_x_from_nose_tip_m`, with its count, thickness, cant, cross-section, base
//!   rotation and body radius. `TubeFinSet` from its tubes' radii.
//! - **Guides.** `LaunchLug` and `RailButton`, one hpr guide per instance position.
//! - **Masses, as OpenRocket computed them.** Each massive component carries
//!   `component_mass_kg` at `component_cg_x_m_relative` (or the override), for every position
//!   the component has: a component inside a cluster (an engine block in a clustered inner
//!   tube) lists one position per tube and its mass is one tube's, so the mass is multiplied by
//!   `len(x_from_nose_tip_m)/instance_count`. An override of a subtree's mass
//!   (`override_subcomponents_mass`) scales that subtree's masses to the override, keeping its
//!   centre of mass (measured: 12 of the 13 designs' structure masses and centres to 1e-15,
//!   "Dual parachute deployment"'s centre within 1 mm of OpenRocket's). Bodies and fins keep
//!   their shape's inertia (a thin shell or plate scaled to the mass, ADR 0008); internal parts
//!   (rings, tubes, parachutes, mass components) are point masses on the axis.
//! - **Not built yet:** pods (`PodSet`), parallel boosters (`ParallelStage`) and more than one
//!   axial stage, because hpr flies one body of revolution on its axis.

use std::f64::consts::PI;
use std::path::{Path, PathBuf};

use hpr_service::wire::{
    AeroSpec, BodyTubeSpec, CdSpec, ComponentSpec, CrossSectionSpec, EllipticalFinSetSpec, EnvironmentSpec, FinSetSpec,
    FinishSpec, Flight, FreeFormFinSetSpec, GravitySpec, LaunchLugSpec, LaunchSpec, MotorSpec, NoseConeSpec,
    NoseShapeSpec, PartMassSpec, PointMassSpec, RailButtonSpec, RocketSpec, SettingsSpec, ThrustSpec, TransitionSpec,
    TubeFinSetSpec, WindSpec,
};
use serde_json::Value;

use crate::ValidateError;

/// The reference folder's layout: `aero/*.json`, `flights/examples_sim0.json`,
/// `flights/supersonic.json`, `motors/*.eng` with `motors/index.json`.
#[derive(Clone, Debug)]
pub struct ReferenceDir {
    /// The folder given (`…/reference/openrocket`).
    pub root: PathBuf,
}

fn read_json(path: &Path) -> Result<Value, ValidateError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| ValidateError::Read { path: path.display().to_string(), reason: e.to_string() })?;
    serde_json::from_str(&text)
        .map_err(|e| ValidateError::Read { path: path.display().to_string(), reason: format!("not JSON: {e}") })
}

impl ReferenceDir {
    /// The folder, checked to hold `aero/`.
    pub fn new(root: &Path) -> Result<Self, ValidateError> {
        if !root.join("aero").is_dir() {
            return Err(ValidateError::Read {
                path: root.join("aero").display().to_string(),
                reason: "not a directory: give the OpenRocket reference folder (holding aero/, flights/, motors/)"
                    .into(),
            });
        }
        Ok(Self { root: root.to_path_buf() })
    }

    /// Every geometry file `aero/*.json`, sorted by name (the README is not one).
    pub fn design_files(&self) -> Result<Vec<PathBuf>, ValidateError> {
        let dir = self.root.join("aero");
        let mut out: Vec<PathBuf> = std::fs::read_dir(&dir)
            .map_err(|e| ValidateError::Read { path: dir.display().to_string(), reason: e.to_string() })?
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "json"))
            .collect();
        out.sort();
        Ok(out)
    }

    /// `flights/examples_sim0.json`: one record per design.
    pub fn flights(&self) -> Result<Vec<Value>, ValidateError> {
        let path = self.root.join("flights/examples_sim0.json");
        match read_json(&path)? {
            Value::Array(a) => Ok(a),
            _ => Err(ValidateError::Read { path: path.display().to_string(), reason: "not a list of flights".into() }),
        }
    }

    /// `flights/supersonic.json`: the supersonic flights (a list of records like the others).
    pub fn supersonic_flights(&self) -> Result<Vec<Value>, ValidateError> {
        let path = self.root.join("flights/supersonic.json");
        match read_json(&path)? {
            Value::Array(a) => Ok(a),
            _ => Err(ValidateError::Read { path: path.display().to_string(), reason: "not a list of flights".into() }),
        }
    }

    /// `motors/index.json`.
    pub fn motors(&self) -> Result<MotorIndex, ValidateError> {
        let path = self.root.join("motors/index.json");
        let doc = read_json(&path)?;
        let motors = doc["motors"].as_array().cloned().ok_or_else(|| ValidateError::Read {
            path: path.display().to_string(),
            reason: "no `motors` list".into(),
        })?;
        Ok(MotorIndex { dir: self.root.join("motors"), motors })
    }
}

/// OpenRocket's motors: `motors/index.json` and the `.eng` files beside it.
#[derive(Clone, Debug)]
pub struct MotorIndex {
    dir: PathBuf,
    motors: Vec<Value>,
}

/// One motor as the index describes it, with its RASP text.
#[derive(Clone, Debug)]
pub struct IndexedMotor {
    /// The index entry.
    pub entry: Value,
    /// The `.eng` file's text.
    pub eng_text: String,
}

impl MotorIndex {
    /// The motor a design's configuration flies in `mount`: the entry whose `used_by` names the
    /// design's file, the configuration and the mount; failing that, the only entry of that
    /// designation (Estes A8 and B6 have two curves each, so a designation alone may not do).
    pub fn find(
        &self,
        design: &str,
        file: &str,
        configuration_id: &str,
        designation: &str,
        mount: &str,
    ) -> Result<IndexedMotor, ValidateError> {
        let used_here = |m: &&Value| {
            m["designation"].as_str() == Some(designation)
                && m["used_by"].as_array().is_some_and(|u| {
                    u.iter().any(|use_| {
                        use_["file"].as_str() == Some(file)
                            && use_["configurations"]
                                .as_array()
                                .is_some_and(|c| c.iter().any(|c| c["id"].as_str() == Some(configuration_id)))
                            && use_["mounts"].as_array().is_some_and(|ms| ms.iter().any(|x| x.as_str() == Some(mount)))
                    })
                })
        };
        let by_use: Vec<&Value> = self.motors.iter().filter(used_here).collect();
        let by_name: Vec<&Value> =
            self.motors.iter().filter(|m| m["designation"].as_str() == Some(designation)).collect();
        let entry = match (by_use.as_slice(), by_name.as_slice()) {
            ([one], _) => *one,
            ([], [one]) => *one,
            (found, named) => {
                return Err(ValidateError::Field {
                    case: design.into(),
                    field: "configuration.motors".into(),
                    reason: format!(
                        "motor {designation:?} in {mount:?}: {} entries of motors/index.json are used by this configuration and {} share the designation; need exactly one",
                        found.len(),
                        named.len()
                    ),
                })
            }
        };
        let eng = entry["eng_file"].as_str().ok_or_else(|| ValidateError::Field {
            case: design.into(),
            field: "motors/index.json eng_file".into(),
            reason: format!("motor {designation:?} names no .eng file"),
        })?;
        let path = self.dir.join(eng);
        let eng_text = std::fs::read_to_string(&path)
            .map_err(|e| ValidateError::Read { path: path.display().to_string(), reason: e.to_string() })?;
        Ok(IndexedMotor { entry: entry.clone(), eng_text })
    }
}

/// A design's geometry file, read.
#[derive(Clone, Debug)]
pub struct Design {
    /// `design` (the file stem).
    pub name: String,
    /// The file.
    pub path: PathBuf,
    /// The document.
    pub doc: Value,
}

/// A motor mount found in the geometry.
#[derive(Clone, Debug, PartialEq)]
pub struct Mount {
    /// Its name.
    pub name: String,
    /// Station of its aft end plus the motor overhang: the motors' nozzle exit, m.
    pub nozzle_station_m: f64,
    /// Motors it holds (an inner tube's `cluster_count`).
    pub motors: u32,
}

/// The rocket built from a geometry: hpr's description, each wire component's OpenRocket
/// name, and the motor mounts.
#[derive(Clone, Debug)]
pub struct BuiltRocket {
    /// The wire rocket (aerodynamics computed).
    pub spec: RocketSpec,
    /// For each of `spec.components`, the OpenRocket component it comes from (its name).
    pub origin: Vec<String>,
    /// Motor mounts by name.
    pub mounts: Vec<Mount>,
}

/// Lengths below this are taken as rounding in OpenRocket's positions, m.
const LENGTH_EPS_M: f64 = 1e-9;

struct Walk<'a> {
    design: &'a str,
    components: Vec<(f64, ComponentSpec, String)>,
    mounts: Vec<Mount>,
    axial_stages: usize,
}

impl Walk<'_> {
    fn err(&self, pointer: &str, node: &Value, reason: impl Into<String>) -> ValidateError {
        ValidateError::Field {
            case: self.design.into(),
            field: format!(
                "geometry{pointer} ({} {:?})",
                node["kind"].as_str().unwrap_or("?"),
                node["name"].as_str().unwrap_or("?")
            ),
            reason: reason.into(),
        }
    }

    fn num(&self, pointer: &str, node: &Value, field: &str) -> Result<f64, ValidateError> {
        node[field]
            .as_f64()
            .filter(|v| v.is_finite())
            .ok_or_else(|| self.err(pointer, node, format!("`{field}` is missing or not a finite number")))
    }

    fn flag(&self, node: &Value, field: &str) -> bool {
        node[field].as_bool().unwrap_or(false)
    }

    /// The absolute positions of the component's instances (`x_from_nose_tip_m`).
    fn positions(&self, pointer: &str, node: &Value) -> Result<Vec<f64>, ValidateError> {
        let xs: Option<Vec<f64>> =
            node["x_from_nose_tip_m"].as_array().map(|a| a.iter().filter_map(Value::as_f64).collect());
        match xs {
            Some(xs) if !xs.is_empty() && xs.iter().all(|x| x.is_finite()) => Ok(xs),
            _ => Err(self.err(pointer, node, "`x_from_nose_tip_m` is missing or empty")),
        }
    }

    /// The finish as a roughness height.
    fn finish(&self, pointer: &str, node: &Value) -> Result<FinishSpec, ValidateError> {
        let r = self.num(pointer, node, "roughness_m")?;
        if r < 0.0 {
            return Err(self.err(pointer, node, "`roughness_m` must be >= 0"));
        }
        Ok(FinishSpec::Roughness { roughness_m: r })
    }

    /// The component's own drag override, or `inherited` (0 under an ancestor's override of its
    /// subcomponents' drag).
    fn cd_override(&self, pointer: &str, node: &Value, inherited: Option<f64>) -> Result<Option<f64>, ValidateError> {
        if self.flag(node, "cd_overridden") {
            let cd = self.num(pointer, node, "override_cd")?;
            return Ok(Some(cd));
        }
        Ok(inherited)
    }

    fn nose_shape(&self, pointer: &str, node: &Value) -> Result<NoseShapeSpec, ValidateError> {
        let p = node["shape_parameter"].as_f64().unwrap_or(0.0);
        let shape = node["shape"].as_str().unwrap_or_default();
        Ok(match shape {
            "CONICAL" => NoseShapeSpec::Conical,
            "OGIVE" => NoseShapeSpec::OgiveSeries { k: p },
            "ELLIPSOID" => NoseShapeSpec::Elliptical,
            "POWER" if p > 0.0 => NoseShapeSpec::PowerSeries { n: p },
            "POWER" => {
                return Err(self.err(
                    pointer,
                    node,
                    "a power series with `shape_parameter` 0 is a cylinder: no hpr shape",
                ))
            }
            "PARABOLIC" => NoseShapeSpec::ParabolicSeries { k: p },
            "HAACK" => NoseShapeSpec::Haack { c: p },
            other => return Err(self.err(pointer, node, format!("`shape` {other:?} has no hpr profile"))),
        })
    }

    /// Refuses what hpr cannot fly: pods, parallel boosters, a second axial stage.
    fn structure_of(&mut self, pointer: &str, node: &Value) -> Result<(), ValidateError> {
        let kind = node["kind"].as_str().unwrap_or_default();
        match kind {
            "PodSet" => {
                return Err(self.err(
                    pointer,
                    node,
                    "pods (bodies off the axis) have no hpr form yet: hpr flies one body of revolution",
                ))
            }
            "ParallelStage" => {
                return Err(self.err(
                    pointer,
                    node,
                    "parallel boosters have no hpr form yet: hpr flies one body of revolution",
                ))
            }
            "AxialStage" => {
                self.axial_stages += 1;
                if self.axial_stages > 1 {
                    return Err(self.err(
                        pointer,
                        node,
                        "a second axial stage: hpr flies single-stage rockets only (no staging yet)",
                    ));
                }
            }
            _ => {}
        }
        Ok(())
    }

    /// [`Walk::structure_of`] over the whole tree.
    fn structure(&mut self, pointer: &str, node: &Value) -> Result<(), ValidateError> {
        self.structure_of(pointer, node)?;
        for (i, c) in node["children"].as_array().map(Vec::as_slice).unwrap_or(&[]).iter().enumerate() {
            self.structure(&format!("{pointer}/children/{i}"), c)?;
        }
        Ok(())
    }

    fn visit(
        &mut self,
        pointer: &str,
        node: &Value,
        mass_scale: f64,
        cd_inherited: Option<f64>,
    ) -> Result<(), ValidateError> {
        let kind = node["kind"].as_str().unwrap_or_default();
        self.structure_of(pointer, node)?;
        let xs = self.positions(pointer, node)?;
        let x0 = xs[0];
        let count = node["instance_count"].as_u64().unwrap_or(1).max(1) as f64;
        // A component's mass is its instances'; one listed per position of its parents' (module doc).
        let multiplicity = xs.len() as f64 / count;
        let massive = self.flag(node, "massive");
        let computed = if massive { self.num(pointer, node, "component_mass_kg")? * multiplicity } else { 0.0 };
        let overridden = self.flag(node, "mass_overridden");
        let subtree = overridden && self.flag(node, "override_subcomponents_mass");
        let cg_rel = if self.flag(node, "cg_overridden") {
            self.num(pointer, node, "override_cg_x_m")?
        } else {
            node["component_cg_x_m_relative"].as_f64().unwrap_or(0.0)
        };
        // An override of the subtree's mass scales the subtree (own part included) to it; an
        // override of the component alone replaces its own mass.
        let (own_mass, child_scale) = if subtree {
            let target = self.num(pointer, node, "override_mass_kg")? * multiplicity;
            let unscaled =
                computed + children_mass(node).map_err(|(p, why)| self.err(&format!("{pointer}{p}"), node, why))?;
            let k = if unscaled > 0.0 { target / unscaled } else { 0.0 };
            (computed * mass_scale * k, mass_scale * k)
        } else if overridden {
            (self.num(pointer, node, "override_mass_kg")? * multiplicity * mass_scale, mass_scale)
        } else {
            (computed * mass_scale, mass_scale)
        };
        let cd_here = self.cd_override(pointer, node, cd_inherited)?;
        let cd_children = if self.flag(node, "cd_overridden") && self.flag(node, "override_subcomponents_cd") {
            Some(0.0)
        } else {
            cd_inherited
        };
        let name = node["name"].as_str().unwrap_or(kind).to_string();
        let length = node["length_m"].as_f64().unwrap_or(0.0);
        // A mass on the shape when its centre lies on it; otherwise a point at that centre.
        let on_part = |len: f64| (0.0..=len).contains(&cg_rel);
        let shaped_mass = |len: f64| PartMassSpec::Given {
            mass_kg: if on_part(len) { own_mass } else { 0.0 },
            cg_from_fore_m: Some(cg_rel.clamp(0.0, len.max(0.0))),
        };
        let mut point_needed = massive && own_mass > 0.0;
        let aerodynamic = self.flag(node, "aerodynamic");
        match kind {
            "NoseCone" => {
                if self.flag(node, "flipped") {
                    return Err(self.err(pointer, node, "a flipped nose cone (tip aft) has no hpr form"));
                }
                if self.num(pointer, node, "fore_radius_m")? > LENGTH_EPS_M {
                    return Err(self.err(
                        pointer,
                        node,
                        "a nose with a blunt tip (`fore_radius_m` > 0) has no hpr form",
                    ));
                }
                self.components.push((
                    x0,
                    ComponentSpec::NoseCone(NoseConeSpec {
                        station_m: x0,
                        shape: self.nose_shape(pointer, node)?,
                        length_m: length,
                        base_radius_m: self.num(pointer, node, "aft_radius_m")?,
                        finish: self.finish(pointer, node)?,
                        cd_override: cd_here,
                        mass: shaped_mass(length),
                    }),
                    name.clone(),
                ));
                point_needed &= !on_part(length);
            }
            "BodyTube" => {
                self.components.push((
                    x0,
                    ComponentSpec::BodyTube(BodyTubeSpec {
                        station_m: x0,
                        length_m: length,
                        radius_m: self.num(pointer, node, "outer_radius_m")?,
                        finish: self.finish(pointer, node)?,
                        cd_override: cd_here,
                        mass: shaped_mass(length),
                    }),
                    name.clone(),
                ));
                point_needed &= !on_part(length);
            }
            "Transition" => {
                let shape = self.nose_shape(pointer, node)?;
                if self.flag(node, "clipped") && shape != NoseShapeSpec::Conical {
                    return Err(self.err(
                        pointer,
                        node,
                        "a clipped shaped transition has no hpr form (hpr's are unclipped)",
                    ));
                }
                self.components.push((
                    x0,
                    ComponentSpec::Transition(TransitionSpec {
                        station_m: x0,
                        length_m: length,
                        fore_radius_m: self.num(pointer, node, "fore_radius_m")?,
                        aft_radius_m: self.num(pointer, node, "aft_radius_m")?,
                        shape,
                        finish: self.finish(pointer, node)?,
                        cd_override: cd_here,
                        mass: shaped_mass(length),
                    }),
                    name.clone(),
                ));
                point_needed &= !on_part(length);
            }
            "TrapezoidFinSet" | "EllipticalFinSet" | "FreeformFinSet" => {
                let at = self.num(pointer, node, "leading_root_x_from_nose_tip_m")?;
                let fin_count =
                    node["fin_count"].as_u64().ok_or_else(|| self.err(pointer, node, "`fin_count` is missing"))? as u32;
                let cross_section = match node["cross_section"].as_str() {
                    Some("SQUARE") | None => CrossSectionSpec::Square,
                    Some("ROUNDED") => CrossSectionSpec::Rounded,
                    Some("AIRFOIL") => CrossSectionSpec::Airfoil,
                    Some(other) => {
                        return Err(self.err(pointer, node, format!("`cross_section` {other:?} is unknown")))
                    }
                };
                let thickness_m = self.num(pointer, node, "fin_thickness_m")?;
                let cant_deg = self.num(pointer, node, "cant_angle_rad")?.to_degrees();
                let roll_deg = self.num(pointer, node, "base_rotation_rad")?.to_degrees();
                let body_radius_m = self.num(pointer, node, "body_radius_m")?;
                if !(body_radius_m > 0.0) {
                    return Err(self.err(pointer, node, "fins on no body (`body_radius_m` 0) have no hpr form"));
                }
                let finish = self.finish(pointer, node)?;
                let root = self.num(pointer, node, "root_chord_m")?;
                let mass = shaped_mass(root);
                point_needed &= !on_part(root);
                let spec = match kind {
                    "TrapezoidFinSet" => ComponentSpec::FinSet(FinSetSpec {
                        station_m: at,
                        count: fin_count,
                        root_chord_m: root,
                        tip_chord_m: self.num(pointer, node, "tip_chord_m")?,
                        span_m: self.num(pointer, node, "span_m")?,
                        sweep_m: self.num(pointer, node, "sweep_length_m")?,
                        thickness_m,
                        cant_deg,
                        body_radius_m,
                        section_lift_slope_per_rad: None,
                        cross_section,
                        roll_deg,
                        finish,
                        cd_override: cd_here,
                        mass,
                    }),
                    "EllipticalFinSet" => ComponentSpec::EllipticalFinSet(EllipticalFinSetSpec {
                        station_m: at,
                        count: fin_count,
                        root_chord_m: root,
                        span_m: self.num(pointer, node, "span_m")?,
                        thickness_m,
                        cant_deg,
                        body_radius_m,
                        section_lift_slope_per_rad: None,
                        cross_section,
                        roll_deg,
                        finish,
                        cd_override: cd_here,
                        mass,
                    }),
                    _ => ComponentSpec::FreeFormFinSet(FreeFormFinSetSpec {
                        station_m: at,
                        count: fin_count,
                        points_m: self.outline(pointer, node)?,
                        thickness_m,
                        cant_deg,
                        body_radius_m,
                        section_lift_slope_per_rad: None,
                        cross_section,
                        roll_deg,
                        finish,
                        cd_override: cd_here,
                        mass,
                    }),
                };
                self.components.push((at, spec, name.clone()));
            }
            "TubeFinSet" => {
                self.components.push((
                    x0,
                    ComponentSpec::TubeFinSet(TubeFinSetSpec {
                        station_m: x0,
                        count: node["fin_count"]
                            .as_u64()
                            .ok_or_else(|| self.err(pointer, node, "`fin_count` is missing"))?
                            as u32,
                        length_m: length,
                        outer_radius_m: self.num(pointer, node, "outer_radius_m")?,
                        inner_radius_m: self.num(pointer, node, "inner_radius_m")?,
                        body_radius_m: self.num(pointer, node, "body_radius_m")?,
                        roll_deg: self.num(pointer, node, "base_rotation_rad")?.to_degrees(),
                        finish: self.finish(pointer, node)?,
                        cd_override: cd_here,
                        mass: shaped_mass(length),
                    }),
                    name.clone(),
                ));
                point_needed &= !on_part(length);
            }
            "LaunchLug" => {
                let per = own_mass / xs.len() as f64;
                for &x in &xs {
                    self.components.push((
                        x,
                        ComponentSpec::LaunchLug(LaunchLugSpec {
                            station_m: x,
                            length_m: length,
                            outer_diameter_m: Some(2.0 * self.num(pointer, node, "outer_radius_m")?),
                            inner_diameter_m: Some(2.0 * self.num(pointer, node, "inner_radius_m")?),
                            finish: self.finish(pointer, node)?,
                            cd_override: cd_here,
                            mass_kg: per,
                        }),
                        name.clone(),
                    ));
                }
                point_needed = false;
            }
            "RailButton" => {
                let per = own_mass / xs.len() as f64;
                for &x in &xs {
                    self.components.push((
                        x,
                        ComponentSpec::RailButton(RailButtonSpec {
                            station_m: x,
                            outer_diameter_m: self.num(pointer, node, "outer_diameter_m")?,
                            height_m: Some(self.num(pointer, node, "total_height_m")?),
                            inner_diameter_m: Some(self.num(pointer, node, "inner_diameter_m")?),
                            base_height_m: Some(self.num(pointer, node, "base_height_m")?),
                            flange_height_m: Some(self.num(pointer, node, "flange_height_m")?),
                            finish: self.finish(pointer, node)?,
                            cd_override: cd_here,
                            mass_kg: per,
                        }),
                        name.clone(),
                    ));
                }
                point_needed = false;
            }
            "Rocket" | "AxialStage" => {}
            _ if aerodynamic => {
                return Err(self.err(
                    pointer,
                    node,
                    format!("an aerodynamic component of kind {kind:?} has no hpr form"),
                ))
            }
            _ => {}
        }
        if node["motor_mount"].as_bool() == Some(true) {
            let overhang = node["motor_overhang_m"].as_f64().unwrap_or(0.0);
            let motors = node["cluster_count"].as_u64().unwrap_or(1).max(1) as u32;
            self.mounts.push(Mount { name: name.clone(), nozzle_station_m: x0 + length + overhang, motors });
        }
        if point_needed {
            // Internal parts, and masses whose centre lies off their part: a point on the axis at
            // the mean position of the instances plus the centre.
            let x = xs.iter().sum::<f64>() / xs.len() as f64 + cg_rel;
            self.components.push((
                x,
                ComponentSpec::PointMass(PointMassSpec { station_m: x.max(0.0), mass_kg: own_mass }),
                format!("{name} (mass)"),
            ));
        }
        if let Some(children) = node["children"].as_array() {
            for (i, c) in children.iter().enumerate() {
                self.visit(&format!("{pointer}/children/{i}"), c, child_scale, cd_children)?;
            }
        }
        Ok(())
    }

    /// A free-form outline as hpr takes it: from [0, 0] round to [c_r, 0]. OpenRocket's points on
    /// a curved body may sit a hair inside it (y < 0) or end above the root; within 1% of the span
    /// those are moved onto the root line, beyond that it is refused.
    fn outline(&self, pointer: &str, node: &Value) -> Result<Vec<[f64; 2]>, ValidateError> {
        let pts: Option<Vec<[f64; 2]>> = node["fin_points_m"]
            .as_array()
            .map(|a| a.iter().filter_map(|p| Some([p.get(0)?.as_f64()?, p.get(1)?.as_f64()?])).collect());
        let mut pts = pts
            .filter(|p| p.len() >= 3)
            .ok_or_else(|| self.err(pointer, node, "`fin_points_m` needs 3 or more points"))?;
        let span = pts.iter().map(|p| p[1]).fold(0.0, f64::max);
        let slack = 0.01 * span;
        for p in pts.iter_mut() {
            if p[1] < 0.0 {
                if p[1] < -slack {
                    return Err(self.err(
                        pointer,
                        node,
                        "`fin_points_m` reaches inside the body by more than 1% of the span",
                    ));
                }
                p[1] = 0.0;
            }
        }
        let last = *pts.last().unwrap_or(&[0.0, 0.0]);
        if last[1] != 0.0 {
            if last[1] > slack {
                return Err(self.err(
                    pointer,
                    node,
                    "`fin_points_m` does not end on the root (its last y is above 1% of the span)",
                ));
            }
            let n = pts.len();
            pts[n - 1][1] = 0.0;
        }
        if pts[0] != [0.0, 0.0] {
            return Err(self.err(pointer, node, "`fin_points_m` does not start at the root's leading edge [0, 0]"));
        }
        Ok(pts)
    }
}

/// The mass of a node's whole subtree below it, as the walk counts it (overrides included).
fn children_mass(node: &Value) -> Result<f64, (String, String)> {
    let mut sum = 0.0;
    for (i, c) in node["children"].as_array().map(Vec::as_slice).unwrap_or(&[]).iter().enumerate() {
        let xs = c["x_from_nose_tip_m"].as_array().map_or(1, Vec::len).max(1) as f64;
        let count = c["instance_count"].as_u64().unwrap_or(1).max(1) as f64;
        let pick = |f: &str| c[f].as_f64().ok_or((format!("/children/{i}"), format!("`{f}` is missing")));
        let overridden = c["mass_overridden"].as_bool().unwrap_or(false);
        let own = if !c["massive"].as_bool().unwrap_or(false) {
            0.0
        } else if overridden {
            pick("override_mass_kg")?
        } else {
            pick("component_mass_kg")?
        } * xs
            / count;
        if overridden && c["override_subcomponents_mass"].as_bool().unwrap_or(false) {
            sum += own;
        } else {
            sum += own + children_mass(c).map_err(|(p, w)| (format!("/children/{i}{p}"), w))?;
        }
    }
    Ok(sum)
}

impl Design {
    /// Reads a geometry file.
    pub fn load(path: &Path) -> Result<Self, ValidateError> {
        let doc = read_json(path)?;
        let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or_default().to_string();
        let name = doc["design"].as_str().map(str::to_string).unwrap_or(stem);
        Ok(Self { name, path: path.to_path_buf(), doc })
    }

    fn field_err(&self, field: &str, reason: impl Into<String>) -> ValidateError {
        ValidateError::Field { case: self.name.clone(), field: field.into(), reason: reason.into() }
    }

    /// A number at a JSON pointer of the document.
    pub fn num_at(&self, pointer: &str) -> Result<f64, ValidateError> {
        self.doc
            .pointer(pointer)
            .and_then(Value::as_f64)
            .ok_or_else(|| self.field_err(pointer, "missing or not a number"))
    }

    /// The `.ork` file it was taken from (`file`).
    pub fn file(&self) -> &str {
        self.doc["file"].as_str().unwrap_or_default()
    }

    /// hpr's rocket: the geometry's components with OpenRocket's masses, on OpenRocket's
    /// reference length, aerodynamics computed.
    pub fn rocket(&self) -> Result<BuiltRocket, ValidateError> {
        let geometry = self.doc.get("geometry").ok_or_else(|| self.field_err("geometry", "missing"))?;
        let mut walk = Walk { design: &self.name, components: Vec::new(), mounts: Vec::new(), axial_stages: 0 };
        // The structure first, so that a design hpr cannot fly says so before any detail.
        walk.structure("", geometry)?;
        walk.axial_stages = 0;
        walk.visit("", geometry, 1.0, None)?;
        // hpr wants body components in order from the nose; a stable sort keeps a component's
        // point mass after it.
        walk.components.sort_by(|a, b| a.0.total_cmp(&b.0));
        let (components, origin): (Vec<ComponentSpec>, Vec<String>) =
            walk.components.into_iter().map(|(_, c, n)| (c, n)).unzip();
        let perfect_finish = self.doc.pointer("/reference/perfect_finish").and_then(Value::as_bool).unwrap_or(false);
        let spec = RocketSpec {
            components,
            mass_override: None,
            reference_diameter_m: Some(self.num_at("/reference/ref_length_m")?),
            aerodynamics: AeroSpec { perfect_finish, ..Default::default() },
            offsets: None,
        };
        Ok(BuiltRocket { spec, origin, mounts: walk.mounts })
    }

    /// OpenRocket's C_D at α = 0 against Mach, from the table (`totals.cd_total`), as a drag
    /// table hpr can fly: for the cross-check that separates the flight from the drag.
    pub fn openrocket_drag(&self) -> Result<CdSpec, ValidateError> {
        let mut rows: Vec<[f64; 2]> = self.doc["table"]
            .as_array()
            .ok_or_else(|| self.field_err("table", "missing or not a list"))?
            .iter()
            .filter(|r| r["aoa_deg"].as_f64() == Some(0.0))
            .filter_map(|r| Some([r["mach"].as_f64()?, r["totals"]["cd_total"].as_f64()?]))
            .collect();
        rows.sort_by(|a, b| a[0].total_cmp(&b[0]));
        rows.dedup_by(|a, b| a[0] == b[0]);
        if rows.len() < 2 {
            return Err(self.field_err("table", "fewer than two rows at aoa_deg 0"));
        }
        Ok(CdSpec::Table(rows))
    }
}

/// A design's flight as OpenRocket recorded it, converted.
#[derive(Clone, Debug)]
pub struct ConvertedFlight {
    /// The wire flight (computed aerodynamics unless replaced).
    pub flight: Flight,
    /// OpenRocket's launch-rod length: the CG travel at which OpenRocket frees the rocket, m.
    pub rod_length_m: f64,
}

/// The record of `design`'s `.ork` file among the flights.
pub fn flight_record<'a>(flights: &'a [Value], file: &str) -> Option<&'a Value> {
    flights.iter().find(|f| f["file"].as_str() == Some(file))
}

impl Design {
    /// The flight OpenRocket flew with `options` (`calm_options`, …) of `record`, on `rocket`:
    /// its motors from the index (ignited when OpenRocket's events of `events` say), the rod, the
    /// site and the ISA atmosphere. Parachutes are not carried: the neutral geometry gives no
    /// canopy's drag, and a flight whose OpenRocket deployment comes before apogee is refused.
    pub fn flight(
        &self,
        rocket: &BuiltRocket,
        motors: &MotorIndex,
        record: &Value,
        options: &str,
        events: &str,
    ) -> Result<ConvertedFlight, ValidateError> {
        let ferr = |field: String, reason: String| self.field_err(&field, reason);
        let opt = |k: &str| -> Result<f64, ValidateError> {
            record[options][k]
                .as_f64()
                .ok_or_else(|| ferr(format!("flights: {options}.{k}"), "missing or not a number".into()))
        };
        let stages = record["stages"].as_u64().unwrap_or(1);
        if stages > 1 {
            return Err(ferr(
                "flights: stages".into(),
                format!("{stages} stages: hpr flies single-stage rockets only"),
            ));
        }
        // Events OpenRocket recorded: ignitions by mount, and any deployment before apogee.
        let evs = record[events].as_array().map(Vec::as_slice).unwrap_or(&[]);
        let apogee_t = evs.iter().find(|e| e["type"] == "APOGEE").and_then(|e| e["t"].as_f64());
        if let (Some(ta), Some(d)) = (
            apogee_t,
            evs.iter().find(|e| {
                e["type"] == "RECOVERY_DEVICE_DEPLOYMENT"
                    && e["t"].as_f64().is_some_and(|t| t < apogee_t.unwrap_or(0.0))
            }),
        ) {
            return Err(ferr(
                format!("flights: {events}"),
                format!(
                    "OpenRocket deployed {:?} at {} s, before apogee at {ta} s: the neutral geometry gives no parachute drag",
                    d["source"].as_str().unwrap_or("?"),
                    d["t"]
                ),
            ));
        }
        let ignition_of = |mount: &str| {
            evs.iter()
                .filter(|e| e["type"] == "IGNITION" && e["source"].as_str() == Some(mount))
                .filter_map(|e| e["t"].as_f64())
                .fold(f64::INFINITY, f64::min)
        };
        let wind = opt("wind_speed_avg_mps")?;
        if wind != 0.0 {
            return Err(ferr(
                format!("flights: {options}.wind_speed_avg_mps"),
                format!("{wind} m/s: only calm flights are compared"),
            ));
        }
        // The configuration the geometry file was taken with; a flight of another configuration
        // (the supersonic one) finds its motors by designation.
        let config_id = self.doc.pointer("/configuration/id").and_then(Value::as_str).unwrap_or_default();
        let list = record["motors"]
            .as_array()
            .filter(|m| !m.is_empty())
            .ok_or_else(|| ferr("flights: motors".into(), "no motors".into()))?;
        let mut specs = Vec::new();
        for (k, m) in list.iter().enumerate() {
            let designation = m["designation"].as_str().unwrap_or_default();
            let mount_name = m["mount"].as_str().unwrap_or_default();
            let mount = rocket.mounts.iter().filter(|x| x.name == mount_name).collect::<Vec<_>>();
            let [mount] = mount.as_slice() else {
                return Err(ferr(
                    format!("flights: motors[{k}].mount"),
                    format!("{} motor mounts named {mount_name:?} in the geometry; need exactly one", mount.len()),
                ));
            };
            let found = motors.find(&self.name, self.file(), config_id, designation, mount_name)?;
            let e = &found.entry;
            let num = |f: &str| {
                e[f].as_f64().ok_or_else(|| ferr(format!("motors/index.json {designation}.{f}"), "missing".into()))
            };
            let length = num("length_m")?;
            // OpenRocket holds the CG a constant distance from the motor's front (index.json).
            let cg_front = e["cg_vs_time"]["cg_x_m_from_motor_front"]
                .as_array()
                .and_then(|a| a.first())
                .and_then(Value::as_f64)
                .unwrap_or(0.5 * length);
            let ignition = ignition_of(mount_name);
            let ignition = if ignition.is_finite() { ignition } else { 0.0 };
            for _ in 0..mount.motors {
                // Built through serde, so that fields the wire adds later keep their defaults.
                let motor = serde_json::json!({
                    "nozzle_station_m": mount.nozzle_station_m,
                    "ignition_s": ignition,
                    "thrust": ThrustSpec::Eng { text: found.eng_text.clone(), designation: None },
                    "propellant_mass_kg": num("propellant_mass_kg")?,
                    "dry_mass_kg": num("burnout_mass_kg")?,
                    "dry_cg_m": length - cg_front,
                    "length_m": length,
                    "diameter_m": num("diameter_m")?,
                    "propellant_cg_m": length - cg_front,
                });
                specs.push(
                    serde_json::from_value::<MotorSpec>(motor)
                        .map_err(|e| ferr(format!("motors/index.json {designation}"), format!("no hpr motor: {e}")))?,
                );
            }
        }
        // The site and the air: OpenRocket's ISA, at its launch altitude, on a flat Earth or on
        // its spherical one (which adds the Coriolis acceleration; rotating WGS84 here).
        if record[options]["isa_atmosphere"].as_bool() != Some(true)
            && (opt("launch_temperature_K")? != 288.15 || opt("launch_pressure_Pa")? != 101_325.0)
        {
            return Err(ferr(
                format!("flights: {options}.isa_atmosphere"),
                "a non-standard launch temperature or pressure has no hpr atmosphere here yet".into(),
            ));
        }
        let rotating = match record[options]["geodetic"].as_str() {
            Some("Flat Earth") => false,
            Some("Spherical approximation") | Some("WGS84 ellipsoid") => true,
            other => return Err(ferr(format!("flights: {options}.geodetic"), format!("{other:?} is unknown"))),
        };
        let environment = EnvironmentSpec {
            latitude_deg: opt("launch_latitude_deg")?,
            longitude_deg: opt("launch_longitude_deg")?,
            elevation_m: Some(opt("launch_altitude_m")?),
            ellipsoidal_height_m: None,
            geoid_undulation_m: 0.0,
            gravity: GravitySpec::Normal,
            earth_rotation: rotating,
            atmosphere: Default::default(),
            wind: WindSpec::default(),
        };
        let rod = opt("launch_rod_length_m")?;
        let launch = LaunchSpec {
            rail_length_m: rod,
            inclination_deg: 90.0 - opt("launch_rod_angle_rad")?.to_degrees(),
            heading_deg: opt("launch_rod_direction_rad")?.to_degrees(),
            friction: 0.0,
            free_start: None,
        };
        let flight = serde_json::from_value::<Flight>(serde_json::json!({
            "rocket": rocket.spec,
            "motors": specs,
            "environment": environment,
            "launch": launch,
            "settings": SettingsSpec::default(),
        }))
        .map_err(|e| ferr("flight".into(), format!("no hpr flight: {e}")))?;
        Ok(ConvertedFlight { flight, rod_length_m: rod })
    }
}

/// The reference area on a reference length (OpenRocket's A_ref = π (L_ref/2)²), m².
pub fn reference_area_m2(reference_length_m: f64) -> f64 {
    PI * 0.25 * reference_length_m * reference_length_m
}
