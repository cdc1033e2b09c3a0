//! The aerodynamics the engine flies on, and the one call the equations of motion make:
//! [`Aerodynamics::loads`], the force and moment in body axes from the flow at each component
//! (spec: Aerodynamics in flight).
//!
//! - `table`: quantities against the Mach number (and Mach and α), looked up by an index.
//! - `coefficients`: the empirical and theoretical coefficients of the buildup.
//! - `body`, `fins`: bodies of revolution and fin sets (normal force, centre of pressure,
//!   pressure drag, roll).
//! - `build`: the computed model of a list of components, precomputed once a flight into
//!   tables against Mach (plus the skin friction's Reynolds number, taken in flight).
//! - `rocketpy`: Barrowman's normal force with RocketPy 1.13.0's conventions, for parity.
//! - `report`: the coefficient table and the stability numbers the service prints.
//!
//! The model page is docs/aerodynamics.md; the choices are ADRs 0002, 0009, 0021 and 0025–0028.

pub mod body;
pub mod build;
pub mod coefficients;
pub mod fins;
pub mod report;
pub mod rocketpy;
pub mod table;

pub use build::{computed, computed_drag_and_lift, computed_lift, BuildOptions, DragBuildup, DragSplit};
pub use table::{MachAlphaTable, MachColumns, MachGrid, MachTable};

use table::lerp;

use crate::frames::{Body, Vec3};

/// Errors in an aerodynamic description.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum AeroError {
    /// A table or coefficient that is out of range.
    #[error("{field}: {reason}")]
    Invalid {
        /// The field at fault.
        field: String,
        /// Why.
        reason: String,
    },
}

/// How a component's normal force follows its local flow.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LiftKind {
    /// q A C_Nα sin α along the crossing air (noses, transitions, three or more fins, tube
    /// fins): −½ρA C_Nα |v| v_⊥.
    Slope,
    /// Body lift, q A K sin²α along the crossing air (Galejs 1999): −½ρA K |v_⊥| v_⊥.
    BodyLift,
    /// One or two fins, which lift only across their own planes: −½ρA C_Nα |v| M v_⊥ with M
    /// their roll-position matrix (xx, xy, yy) (Niskanen 2013, eq. 3.39).
    Directional([f64; 3]),
}

/// One component's normal force, as a model is built: its coefficient and station against Mach.
#[derive(Clone, Debug, PartialEq)]
pub struct LiftSurface {
    /// A name for reports.
    pub name: String,
    /// How it follows its flow.
    pub kind: LiftKind,
    /// The normal-force slope (or body-lift coefficient) on the reference area, per radian,
    /// against Mach.
    pub cn_alpha: MachTable,
    /// The station where it acts (its centre of pressure), m aft of the nose tip, against Mach.
    pub station_m: MachTable,
}

impl LiftSurface {
    /// A slope at a fixed station.
    pub fn slope(name: impl Into<String>, cn_alpha: MachTable, station_m: f64) -> Self {
        Self { name: name.into(), kind: LiftKind::Slope, cn_alpha, station_m: MachTable::constant(station_m) }
    }
}

/// Roll forcing and damping of canted fins: a moment q A d (C_l0 cos α + C_lp p d / 2V) about
/// z_B (spec: Aerodynamics in flight, Roll; Barrowman 1967, roll forcing and damping).
#[derive(Clone, Debug, PartialEq)]
pub struct Roll {
    /// Rolling-moment coefficient from the cant, per reference area and length.
    pub c_l0: f64,
    /// Roll-damping coefficient (negative), per unit p d / 2V.
    pub c_lp: f64,
}

/// A declared normal force: C_N and the centre of pressure against Mach and α, at the centre of
/// mass's flow (RASAero II's tables); the components add only the part the rotation makes.
#[derive(Clone, Debug, PartialEq)]
pub struct NormalTable {
    /// C_N on the reference area.
    pub cn: MachAlphaTable,
    /// Centre of pressure, m aft of the nose tip.
    pub cp_station_m: MachAlphaTable,
}

/// The normal force and roll: every component's coefficient and station, and the roll
/// coefficients, as columns on one Mach grid, so one lookup serves them all.
#[derive(Clone, Debug, PartialEq)]
pub struct Lift {
    /// Two columns a component (coefficient, station), then C_l0 and C_lp when `roll`.
    columns: MachColumns,
    kinds: Vec<LiftKind>,
    names: Vec<String>,
    roll: bool,
    /// A declared table replacing the components' own force at the centre of mass's flow.
    pub table: Option<NormalTable>,
}

impl Lift {
    /// No normal force and no roll.
    pub fn none() -> Self {
        Self { columns: MachColumns::empty(), kinds: Vec::new(), names: Vec::new(), roll: false, table: None }
    }

    /// From surfaces and a constant roll, on the union of their tables' grids: each column is
    /// its table's value at that table's own points (so the same bits as its table).
    pub fn from_surfaces(surfaces: Vec<LiftSurface>, roll: Option<Roll>) -> Self {
        let mut grid: Vec<f64> = vec![0.0];
        for s in &surfaces {
            grid.extend_from_slice(s.cn_alpha.mach());
            grid.extend_from_slice(s.station_m.mach());
        }
        grid.sort_by(f64::total_cmp);
        grid.dedup();
        let cols = 2 * surfaces.len() + if roll.is_some() { 2 } else { 0 };
        let columns = MachColumns::sample(grid, cols, |m| {
            let mut row: Vec<f64> = surfaces.iter().flat_map(|s| [s.cn_alpha.at(m), s.station_m.at(m)]).collect();
            if let Some(r) = &roll {
                row.extend([r.c_l0, r.c_lp]);
            }
            row
        });
        Self {
            columns,
            kinds: surfaces.iter().map(|s| s.kind).collect(),
            names: surfaces.into_iter().map(|s| s.name).collect(),
            roll: roll.is_some(),
            table: None,
        }
    }

    /// Sampled on `grid` (shared, not copied): `row(m)` returns each component's (coefficient,
    /// station), then C_l0 and C_lp when `roll`.
    pub fn sampled<F: FnMut(f64) -> Vec<f64>>(
        grid: &MachGrid,
        kinds: Vec<LiftKind>,
        names: Vec<String>,
        roll: bool,
        row: F,
    ) -> Self {
        let cols = 2 * kinds.len() + if roll { 2 } else { 0 };
        Self { columns: MachColumns::sample_on(grid, cols, row), kinds, names, roll, table: None }
    }

    /// Whether there is any normal force at all.
    pub fn is_empty(&self) -> bool {
        self.kinds.is_empty() && self.table.is_none()
    }

    /// The components' names.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// The components' kinds.
    pub fn kinds(&self) -> &[LiftKind] {
        &self.kinds
    }

    /// Component `k`'s coefficient and station at Mach `m`.
    pub fn surface_at(&self, k: usize, m: f64) -> (f64, f64) {
        let at = self.columns.locate(m);
        (self.columns.get(at, 2 * k), self.columns.get(at, 2 * k + 1))
    }

    /// (C_l0, C_lp) at Mach `m`; None without fins.
    pub fn roll_at(&self, m: f64) -> Option<(f64, f64)> {
        let c = 2 * self.kinds.len();
        self.roll.then(|| (self.columns.at(m, c), self.columns.at(m, c + 1)))
    }

    /// Component `k`'s small-angle slope for a crossflow along x_B (the plane of the
    /// coefficient tables) in a located row: its column, times xx of its roll-position matrix
    /// for one or two fins; zero for body lift, which has no slope at α = 0. The row is located
    /// once for all components (the stability report asks at 12 Mach numbers a run).
    fn slope_along_x(&self, k: usize, row: &table::Row) -> (f64, f64) {
        let (cn, x) = (row.get(2 * k), row.get(2 * k + 1));
        match self.kinds[k] {
            LiftKind::Slope => (cn, x),
            LiftKind::BodyLift => (0.0, x),
            LiftKind::Directional([xx, _, _]) => (cn * xx, x),
        }
    }

    /// The small-angle centre of pressure at Mach `m` for a crossflow along x_B: Σ C_Nα x /
    /// Σ C_Nα over the slopes, m aft of the nose tip; None when they sum to zero. A declared
    /// table gives its own at α = 0.
    pub fn cp_station_m(&self, m: f64) -> Option<f64> {
        if let Some(t) = &self.table {
            return Some(t.cp_station_m.at(m, 0.0));
        }
        let row = self.columns.row(self.columns.locate(m));
        let (mut sum, mut moment) = (0.0, 0.0);
        for k in 0..self.kinds.len() {
            if self.kinds[k] == LiftKind::BodyLift {
                continue;
            }
            let (cn, x) = self.slope_along_x(k, &row);
            sum += cn;
            moment += cn * x;
        }
        (sum != 0.0 && sum.is_finite()).then(|| moment / sum)
    }

    /// The total small-angle slope Σ C_Nα at Mach `m` for a crossflow along x_B, per radian (a
    /// declared table's C_N/α at 10⁻³ rad).
    pub fn cn_alpha(&self, m: f64) -> f64 {
        if let Some(t) = &self.table {
            let a = 1e-3;
            return t.cn.at(m, a) / a;
        }
        let row = self.columns.row(self.columns.locate(m));
        (0..self.kinds.len()).map(|k| self.slope_along_x(k, &row).0).sum()
    }
}

/// The drag coefficient model.
#[derive(Clone, Debug, PartialEq)]
pub enum Drag {
    /// Declared tables (RocketPy's `power_off_drag` and `power_on_drag`, or another tool's),
    /// each already times its factor; the axial force is −q A C_A cos α (ADR 0002).
    Declared {
        /// While no motor burns.
        power_off: MachTable,
        /// While any motor burns.
        power_on: MachTable,
    },
    /// The component buildup, precomputed against Mach, with its Reynolds-number terms.
    Computed(Box<build::DragBuildup>),
}

impl Drag {
    /// A declared table, the same power on and off.
    pub fn declared(cd: MachTable) -> Self {
        Drag::Declared { power_off: cd.clone(), power_on: cd }
    }
    /// The declared table flown power on or off; None for the computed drag.
    pub fn table(&self, power_on: bool) -> Option<&MachTable> {
        match self {
            Drag::Declared { power_off, power_on: on } => Some(if power_on { on } else { power_off }),
            Drag::Computed(_) => None,
        }
    }
}

/// The aerodynamic model the engine flies on.
#[derive(Clone, Debug, PartialEq)]
pub struct Aerodynamics {
    /// Reference area, m².
    pub reference_area_m2: f64,
    /// Reference length (diameter), m.
    pub reference_length_m: f64,
    /// Drag.
    pub drag: Drag,
    /// Normal force and roll.
    pub lift: Lift,
    /// The highest Mach number the models cover; flow at or beyond it is an error.
    pub max_mach: f64,
}

/// The flow the aerodynamics sees at one instant, body axes.
#[derive(Clone, Copy, Debug)]
pub struct Flow {
    /// The nose tip's velocity relative to the air, m/s.
    pub v_o_air: Vec3<Body>,
    /// The centre of mass's velocity relative to the air, m/s.
    pub v_cm_air: Vec3<Body>,
    /// The body rates, rad/s.
    pub omega: Vec3<Body>,
    /// |v_cm_air|, m/s.
    pub speed_m_s: f64,
    /// The Mach number at the centre of mass.
    pub mach: f64,
    /// Air density, kg/m³.
    pub rho_kg_m3: f64,
    /// Air's dynamic viscosity, Pa·s.
    pub viscosity_pa_s: f64,
    /// Whether a motor burns (a declared power-on table applies).
    pub powered: bool,
    /// The burning motors' nozzle exit area, m², taken off the base's drag (zero when the
    /// whole base is kept under power).
    pub exit_area_m2: f64,
}

/// The aerodynamic force and its moment about the nose tip O, body axes.
#[derive(Clone, Copy, Debug)]
pub struct Loads {
    /// Force, N.
    pub force: Vec3<Body>,
    /// Moment about O, N·m.
    pub moment: Vec3<Body>,
}

impl Aerodynamics {
    /// Drag only, at a constant C_D power on and off, on a reference diameter.
    pub fn constant_drag(cd: f64, reference_diameter_m: f64) -> Self {
        let area = core::f64::consts::PI * 0.25 * reference_diameter_m * reference_diameter_m;
        Self {
            reference_area_m2: area,
            reference_length_m: reference_diameter_m,
            drag: Drag::declared(MachTable::constant(cd)),
            lift: Lift::none(),
            max_mach: 5.0,
        }
    }

    /// Whether the flow at Mach `mach` is outside the models: at or past `max_mach` with a
    /// normal force or a computed drag (a declared drag table alone covers any Mach).
    #[inline]
    pub fn out_of_range(&self, mach: f64) -> bool {
        mach >= self.max_mach && (!self.lift.is_empty() || matches!(self.drag, Drag::Computed(_)))
    }

    /// The drag coefficient at a flow (before its growth with the angle of attack).
    #[inline]
    pub fn drag_coefficient(&self, flow: &Flow) -> f64 {
        match &self.drag {
            Drag::Declared { power_off, power_on } => {
                if flow.powered {
                    power_on.at(flow.mach)
                } else {
                    power_off.at(flow.mach)
                }
            }
            Drag::Computed(b) => b.cd(flow.mach, b.reynolds(flow), flow.exit_area_m2).total(),
        }
    }

    /// The aerodynamic loads at a flow (spec: Aerodynamics in flight):
    ///
    /// - axial: −q A C_A cos α z_B, written −½ρ A C_A V u_z, for a declared drag (ADR 0002); the
    ///   computed drag grows with α as Niskanen 2013 section 3.4.6 gives, −q A C_D f(α) sgn u_z;
    /// - each component in its own local flow v_O − wind + ω × p_i at its station p_i, as its
    ///   kind says, with moment p_i × F_i about O: the pitch and yaw damping, with no other
    ///   coefficient;
    /// - a declared normal-force table at the centre of mass's flow and centre of pressure,
    ///   plus each component's force in its own flow less its force in the centre of mass's;
    /// - roll: ½ρ V A d C_l0 u_z + ¼ρ V A d² C_lp p.
    #[inline]
    pub fn loads(&self, flow: &Flow) -> Loads {
        self.loads_with(flow, None)
    }

    /// [`Aerodynamics::loads`] with the drag area A C_D passed through `drag_area` (air brakes,
    /// which replace or add to it).
    #[inline]
    pub fn loads_with(&self, flow: &Flow, drag_area: Option<&dyn Fn(f64) -> f64>) -> Loads {
        let rho = flow.rho_kg_m3;
        let area = self.reference_area_m2;
        let speed = flow.speed_m_s;
        let u = flow.v_cm_air;
        let w = flow.omega;
        let lift = &self.lift;
        // The axial force, and where the Mach number falls in the lift's columns when the
        // computed drag located it on the same grid already (the computed model samples both
        // on one grid).
        let (drag_z, located) = match &self.drag {
            Drag::Declared { .. } => {
                let cd = self.drag_coefficient(flow);
                let z = match drag_area {
                    None => -0.5 * rho * area * cd * speed * u.z(),
                    Some(f) => -0.5 * rho * f(area * cd) * speed * u.z(),
                };
                (z, None)
            }
            Drag::Computed(b) => {
                let at = b.locate(flow.mach);
                let cd = b.cd_at(at, flow.mach, b.reynolds(flow), flow.exit_area_m2).total();
                let cross = (u.x() * u.x() + u.y() * u.y()).sqrt();
                let growth = coefficients::axial_drag_growth(cross.atan2(u.z().abs()));
                let cd_a = match drag_area {
                    None => area * cd,
                    Some(f) => f(area * cd),
                };
                // The sign of u_z as `signum` gives it, in fewer instructions; it differs only
                // for a NaN, where the speed makes the force NaN anyway.
                let z = -0.5 * rho * cd_a * speed * speed * growth * 1.0f64.copysign(u.z());
                (z, b.on_grid_of(&lift.columns).then_some(at))
            }
        };
        if lift.kinds.is_empty() && lift.table.is_none() && !lift.roll {
            return Loads { force: Vec3::new(0.0, 0.0, drag_z), moment: Vec3::zeros() };
        }
        let row = lift.columns.row(located.unwrap_or_else(|| lift.columns.locate(flow.mach)));
        let (surfaces, roll) = row.pairs.split_at(2 * lift.kinds.len());
        let (surfaces, _) = surfaces.as_chunks::<2>();
        let k_all = -0.5 * rho * area;
        // Each component's force at a flow v: −½ρA c (|v| or |v_⊥|) (M) v_⊥, across z_B.
        let component = |kind: LiftKind, c: f64, v: Vec3<Body>| -> (f64, f64) {
            match kind {
                LiftKind::Slope => {
                    let s = k_all * c * v.norm();
                    (s * v.x(), s * v.y())
                }
                LiftKind::BodyLift => {
                    let s = k_all * c * (v.x() * v.x() + v.y() * v.y()).sqrt();
                    (s * v.x(), s * v.y())
                }
                LiftKind::Directional([xx, xy, yy]) => {
                    let s = k_all * c * v.norm();
                    (s * (xx * v.x() + xy * v.y()), s * (xy * v.x() + yy * v.y()))
                }
            }
        };
        // A component at p = −x z_B (x its station) flies in v_O + ω × p = v_O + x (−ω_y, ω_x, 0)
        // and adds p × F = x (F_y, −F_x, 0) to the moment. Written out, the products with p's
        // and F's zero components that the cross products computed are gone; they only ever
        // gave zeros, whose signs the sums below (from +0) drop, so the bits are the same.
        let (mut fx, mut fy, mut mx, mut my) = (0.0, 0.0, 0.0, 0.0);
        let mut add = |x: f64, (f_x, f_y): (f64, f64)| {
            fx += f_x;
            fy += f_y;
            mx += x * f_y;
            my -= x * f_x;
        };
        let v_o = flow.v_o_air;
        let at_station = |x: f64| Vec3::<Body>::new(v_o.x() - w.y() * x, v_o.y() + w.x() * x, v_o.z());
        // Whether any force was added, whose zero axial part the sum took in.
        let added = match &lift.table {
            None => {
                for (&kind, &[c, x]) in lift.kinds.iter().zip(surfaces) {
                    let (c, x) = (lerp(c, row.dm), lerp(x, row.dm));
                    add(x, component(kind, c, at_station(x)));
                }
                !lift.kinds.is_empty()
            }
            Some(t) => {
                // The table's C_N along the crossing air at the centre of mass's flow.
                let cross = (u.x() * u.x() + u.y() * u.y()).sqrt();
                if cross > 0.0 {
                    let alpha = cross.atan2(u.z());
                    let cn = t.cn.at(flow.mach, alpha);
                    let s = k_all * speed * speed * cn / cross;
                    add(t.cp_station_m.at(flow.mach, alpha), (s * u.x(), s * u.y()));
                }
                // The rotation's part: each component's force in its own flow less in the
                // centre of mass's (zero without rotation).
                for (&kind, &[c, x]) in lift.kinds.iter().zip(surfaces) {
                    let (c, x) = (lerp(c, row.dm), lerp(x, row.dm));
                    let (own, cm) = (component(kind, c, at_station(x)), component(kind, c, u));
                    add(x, (own.0 - cm.0, own.1 - cm.1));
                }
                cross > 0.0 || !lift.kinds.is_empty()
            }
        };
        // The forces' axial parts were zeros: adding one keeps a zero drag's sign as their sum
        // did (−0 + 0 = +0).
        let force = Vec3::<Body>::new(fx, fy, if added { drag_z + 0.0 } else { drag_z });
        let mut moment = Vec3::<Body>::new(mx, my, 0.0);
        if lift.roll {
            let d = self.reference_length_m;
            let (c_l0, c_lp) = (lerp(roll[0], row.dm), lerp(roll[1], row.dm));
            let mz = 0.5 * rho * speed * area * d * c_l0 * u.z() + 0.25 * rho * speed * area * d * d * c_lp * w.z();
            moment += Vec3::new(0.0, 0.0, mz);
        }
        Loads { force, moment }
    }

    /// Checks the numbers.
    pub fn validate(&self) -> Result<(), AeroError> {
        let bad = |field: &str, reason: &str| Err(AeroError::Invalid { field: field.into(), reason: reason.into() });
        if !(self.reference_area_m2 > 0.0 && self.reference_area_m2.is_finite()) {
            return bad("reference_area_m2", "must be positive");
        }
        if !(self.reference_length_m > 0.0 && self.reference_length_m.is_finite()) {
            return bad("reference_length_m", "must be positive");
        }
        if !self.lift.columns.all_finite() {
            return bad("surfaces", "coefficients and stations must be finite");
        }
        if !(self.max_mach > 0.0) {
            return bad("max_mach", "must be positive");
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rocket::{BodyTube, Component, FinSet, NoseCone, NoseShape, PartMass, Placed, Surface, Transition};

    /// The loads as they were written before the components' flows and moments were written
    /// out: full cross products ω × p and p × F, each force a vector, and the Mach number
    /// located in every table on its own.
    fn loads_by_cross_products(a: &Aerodynamics, flow: &Flow, drag_area: Option<&dyn Fn(f64) -> f64>) -> Loads {
        let (rho, area, speed, u, w) = (flow.rho_kg_m3, a.reference_area_m2, flow.speed_m_s, flow.v_cm_air, flow.omega);
        let mut force = match &a.drag {
            Drag::Declared { .. } => {
                let cd = a.drag_coefficient(flow);
                let z = match drag_area {
                    None => -0.5 * rho * area * cd * speed * u.z(),
                    Some(f) => -0.5 * rho * f(area * cd) * speed * u.z(),
                };
                Vec3::<Body>::new(0.0, 0.0, z)
            }
            Drag::Computed(_) => {
                let cd = a.drag_coefficient(flow);
                let cross = (u.x() * u.x() + u.y() * u.y()).sqrt();
                let growth = coefficients::axial_drag_growth(cross.atan2(u.z().abs()));
                let cd_a = drag_area.map_or(area * cd, |f| f(area * cd));
                Vec3::<Body>::new(0.0, 0.0, -0.5 * rho * cd_a * speed * speed * growth * u.z().signum())
            }
        };
        let mut moment = Vec3::<Body>::zeros();
        let lift = &a.lift;
        if lift.kinds.is_empty() && lift.table.is_none() && !lift.roll {
            return Loads { force, moment };
        }
        let k_all = -0.5 * rho * area;
        let component = |k: usize, c: f64, v: Vec3<Body>| -> Vec3<Body> {
            match lift.kinds[k] {
                LiftKind::Slope => {
                    let s = k_all * c * v.norm();
                    Vec3::new(s * v.x(), s * v.y(), 0.0)
                }
                LiftKind::BodyLift => {
                    let s = k_all * c * (v.x() * v.x() + v.y() * v.y()).sqrt();
                    Vec3::new(s * v.x(), s * v.y(), 0.0)
                }
                LiftKind::Directional([xx, xy, yy]) => {
                    let s = k_all * c * v.norm();
                    Vec3::new(s * (xx * v.x() + xy * v.y()), s * (xy * v.x() + yy * v.y()), 0.0)
                }
            }
        };
        if let Some(t) = &lift.table {
            let cross = (u.x() * u.x() + u.y() * u.y()).sqrt();
            if cross > 0.0 {
                let alpha = cross.atan2(u.z());
                let s = k_all * speed * speed * t.cn.at(flow.mach, alpha) / cross;
                let f = Vec3::<Body>::new(s * u.x(), s * u.y(), 0.0);
                let p = Vec3::<Body>::new(0.0, 0.0, -t.cp_station_m.at(flow.mach, alpha));
                force += f;
                moment += p.cross(&f);
            }
        }
        for k in 0..lift.kinds.len() {
            let (c, x) = lift.surface_at(k, flow.mach);
            let p = Vec3::<Body>::new(0.0, 0.0, -x);
            let mut f = component(k, c, flow.v_o_air + w.cross(&p));
            if lift.table.is_some() {
                f -= component(k, c, u);
            }
            force += f;
            moment += p.cross(&f);
        }
        if let Some((c_l0, c_lp)) = lift.roll_at(flow.mach) {
            let d = a.reference_length_m;
            let mz = 0.5 * rho * speed * area * d * c_l0 * u.z() + 0.25 * rho * speed * area * d * d * c_lp * w.z();
            moment += Vec3::new(0.0, 0.0, mz);
        }
        Loads { force, moment }
    }

    /// A nose, a tube, `fins` fins and a boattail.
    fn components(fins: u32) -> Vec<Placed> {
        let (r, surface) = (0.05, Surface::default());
        let mass = PartMass::Given { mass_kg: 0.2, cg_from_fore_m: None };
        let nose = NoseCone { shape: NoseShape::VonKarman, length_m: 0.4, base_radius_m: r, surface, mass };
        let tail = Transition {
            length_m: 0.08,
            fore_radius_m: r,
            aft_radius_m: 0.04,
            shape: NoseShape::Conical,
            surface,
            mass,
        };
        vec![
            Placed { station_m: 0.0, component: Component::NoseCone(nose) },
            Placed {
                station_m: 0.4,
                component: Component::BodyTube(BodyTube { length_m: 1.6, radius_m: r, surface, mass }),
            },
            Placed {
                station_m: 1.7,
                component: Component::FinSet(FinSet::trapezoidal(fins, 0.2, 0.1, 0.1, 0.1, 0.004, 0.05, r, None, mass)),
            },
            Placed { station_m: 2.0, component: Component::Transition(tail) },
        ]
    }

    /// The written-out flows and moments, and the one Mach lookup the computed drag and lift
    /// share, give the cross products' loads bit for bit: on computed models (four fins, and
    /// two fins with their directional lift), declared drag on RocketPy-style lift, a declared
    /// normal-force table, and air brakes' drag area; over 20,000 flows with rates and
    /// velocities of either sign, exact zeros of either sign among them, from Mach 0 to 4.9.
    #[test]
    fn regress_written_out_loads_are_the_cross_products() {
        let opts = build::BuildOptions::new(0.1);
        let mut models = vec![build::computed(&components(4), &opts), build::computed(&components(2), &opts)];
        let mut declared = models[0].clone();
        declared.drag = Drag::Declared {
            power_off: MachTable::new("cd", vec![0.0, 0.8, 1.2, 3.0], vec![0.4, 0.45, 0.7, 0.5]).unwrap(),
            power_on: MachTable::constant(0.38),
        };
        declared.lift = Lift::from_surfaces(
            vec![
                LiftSurface::slope("nose", MachTable::constant(2.0), 0.2),
                LiftSurface::slope("fins", MachTable::new("f", vec![0.0, 1.0, 2.0], vec![6.0, 7.5, 4.0]).unwrap(), 1.8),
            ],
            Some(Roll { c_l0: 0.01, c_lp: -3.0 }),
        );
        models.push(declared);
        let mut tabled = models[0].clone();
        let (mach, alpha) = (vec![0.0, 1.0, 3.0], vec![0.0, 0.1, 0.3]);
        let cn: Vec<Vec<f64>> = mach.iter().map(|m| alpha.iter().map(|a| (8.0 + m) * a).collect()).collect();
        let cp: Vec<Vec<f64>> = mach.iter().map(|m| alpha.iter().map(|a| 1.4 + 0.1 * m - a).collect()).collect();
        tabled.lift.table = Some(NormalTable {
            cn: MachAlphaTable::new("cn", mach.clone(), alpha.clone(), &cn).unwrap(),
            cp_station_m: MachAlphaTable::new("cp", mach, alpha, &cp).unwrap(),
        });
        models.push(tabled);
        let brakes = |cd_a: f64| 0.8 * cd_a + 1e-3;
        let mut seed = 0x2545_f491_4f6c_dd1d_u64;
        let mut next = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        for (n, a) in models.iter().enumerate() {
            for i in 0..5_000 {
                // Every fourth component an exact zero of either sign, the rest of either sign.
                let mut c = |scale: f64| match (next() * 8.0) as u32 {
                    0 => 0.0,
                    1 => -0.0,
                    _ => scale * (2.0 * next() - 1.0),
                };
                let v_cm_air = Vec3::<Body>::new(c(40.0), c(40.0), c(300.0));
                let omega = Vec3::<Body>::new(c(3.0), c(3.0), c(20.0));
                let v_o_air = v_cm_air + omega.cross(&Vec3::new(0.0, 0.0, 1.1));
                let mach = 4.9 * next();
                let flow = Flow {
                    v_o_air,
                    v_cm_air,
                    omega,
                    speed_m_s: v_cm_air.norm(),
                    mach,
                    rho_kg_m3: 1.2 * next(),
                    viscosity_pa_s: 1.8e-5,
                    powered: i % 3 == 0,
                    exit_area_m2: 1e-3 * next(),
                };
                let area: Option<&dyn Fn(f64) -> f64> = if i % 2 == 0 { None } else { Some(&brakes) };
                let (got, want) = (a.loads_with(&flow, area), loads_by_cross_products(a, &flow, area));
                for (g, w) in [(got.force, want.force), (got.moment, want.moment)] {
                    for k in 0..3 {
                        assert_eq!(g.v[k].to_bits(), w.v[k].to_bits(), "model {n}, {flow:?}: {g:?} vs {w:?}");
                    }
                }
            }
        }
    }
}
