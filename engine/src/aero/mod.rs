//! The aerodynamic interface the engine flies on: drag as an axial-force coefficient, and the
//! normal force component by component, each with its slope against the Mach number and its
//! station (the component's small-angle centre of pressure), evaluated in its own local flow
//! (spec: Aerodynamics in flight). The declared-drag model (RocketPy's `power_off_drag` and
//! `power_on_drag`) lives here; a component buildup (Barrowman 1967) produces the same
//! `LiftSurface`s.

pub mod rocketpy;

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

/// A quantity against the Mach number: linear between its points, constant beyond the ends
/// (RocketPy's interpolation of its drag tables: linear, constant extrapolation).
#[derive(Clone, Debug, PartialEq)]
pub struct MachTable {
    mach: Vec<f64>,
    value: Vec<f64>,
    /// A lookup index over equal cells of the table's span: `cell[c]` is the interval that
    /// holds the cell's lower edge, so a query walks up from there to its own interval (a step
    /// or two) instead of bisecting the whole table. The interval found is the bisection's.
    cell: Vec<u32>,
    /// Cells per unit Mach.
    cells_per_mach: f64,
    /// Each interval's slope (value[i+1] − value[i])/(mach[i+1] − mach[i]): a lookup then
    /// multiplies instead of dividing, which matters on the derivative's critical path.
    slope: Vec<f64>,
}

/// Lookup cells per table interval: enough that a cell spans about a quarter of a mean interval.
const CELLS_PER_INTERVAL: usize = 4;

impl MachTable {
    /// One value at every Mach number.
    pub fn constant(value: f64) -> Self {
        Self::indexed(vec![0.0], vec![value])
    }

    /// The table with its lookup index (`mach` strictly increasing and finite).
    fn indexed(mach: Vec<f64>, value: Vec<f64>) -> Self {
        let n = mach.len();
        if n < 2 {
            return Self { mach, value, cell: Vec::new(), cells_per_mach: 0.0, slope: Vec::new() };
        }
        let slope = (0..n - 1).map(|i| (value[i + 1] - value[i]) / (mach[i + 1] - mach[i])).collect();
        let cells = CELLS_PER_INTERVAL * (n - 1);
        let cells_per_mach = cells as f64 / (mach[n - 1] - mach[0]);
        // Each cell's interval: the last knot at or below its edge (the edge is at or above
        // mach[0]), at most the last interval. The edges increase, so one pass finds them all.
        let mut i = 0;
        let cell = (0..cells)
            .map(|c| {
                let edge = mach[0] + c as f64 / cells_per_mach;
                while i + 1 < n - 1 && mach[i + 1] <= edge {
                    i += 1;
                }
                i as u32
            })
            .collect();
        Self { mach, value, cell, cells_per_mach, slope }
    }
    /// A table from strictly increasing, non-negative Mach numbers and finite values.
    pub fn new(field: &str, mach: Vec<f64>, value: Vec<f64>) -> Result<Self, AeroError> {
        let bad = |reason: &str| AeroError::Invalid { field: field.to_string(), reason: reason.to_string() };
        if mach.is_empty() || mach.len() != value.len() {
            return Err(bad("needs at least one point and as many values as Mach numbers"));
        }
        if mach.iter().chain(value.iter()).any(|v| !v.is_finite()) || mach[0] < 0.0 {
            return Err(bad("Mach numbers must be finite and non-negative, values finite"));
        }
        if mach.windows(2).any(|w| w[1] <= w[0]) {
            return Err(bad("Mach numbers must be strictly increasing"));
        }
        Ok(Self::indexed(mach, value))
    }
    /// The value at Mach `m`.
    #[inline(always)]
    pub fn at(&self, m: f64) -> f64 {
        let (x, y) = (&self.mach, &self.value);
        if m <= x[0] {
            return y[0];
        }
        let n = x.len();
        if m >= x[n - 1] {
            return y[n - 1];
        }
        // The interval x[i] <= m < x[i+1]: from the cell's, up. A cell's edge may round to
        // just above its true place, so its interval is also checked from below.
        let c = (((m - x[0]) * self.cells_per_mach) as usize).min(self.cell.len() - 1);
        let mut i = self.cell[c] as usize;
        while i > 0 && x[i] > m {
            i -= 1;
        }
        while x[i + 1] <= m {
            i += 1;
        }
        y[i] + (m - x[i]) * self.slope[i]
    }
    /// The largest value in the table.
    pub fn max_value(&self) -> f64 {
        self.value.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
    }
}

/// The drag: the axial-force coefficient on the reference area, power off and power on.
#[derive(Clone, Debug, PartialEq)]
pub struct Drag {
    /// While no motor burns.
    pub power_off: MachTable,
    /// While any motor burns.
    pub power_on: MachTable,
}

/// One component's normal force: q A C_Nα(M) sin α along the crossing air at its station.
#[derive(Clone, Debug, PartialEq)]
pub struct LiftSurface {
    /// A name for the recorder and errors.
    pub name: String,
    /// The normal-force slope on the reference area, per radian, against Mach.
    pub cn_alpha: MachTable,
    /// The station where it acts (its centre of pressure), m aft of the nose tip.
    pub station_m: f64,
}

/// Roll forcing and damping of a canted fin set: a moment q A d (C_l0 cos α + C_lp p d / 2V)
/// about z_B (spec: Aerodynamics in flight, Roll; Barrowman 1967, roll forcing and damping).
#[derive(Clone, Debug, PartialEq)]
pub struct Roll {
    /// Rolling-moment coefficient from the cant, per reference area and length.
    pub c_l0: f64,
    /// Roll-damping coefficient (negative), per unit p d / 2V.
    pub c_lp: f64,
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
    /// Normal-force components; empty for a drag-only (point-mass-like) body.
    pub surfaces: Vec<LiftSurface>,
    /// Roll forcing and damping, if any.
    pub roll: Option<Roll>,
    /// The highest Mach number the normal-force model covers; faster flow is an error.
    pub max_mach: f64,
}

impl Aerodynamics {
    /// Drag only, at a constant C_D power on and off, on a reference diameter.
    pub fn constant_drag(cd: f64, reference_diameter_m: f64) -> Self {
        let area = core::f64::consts::PI * 0.25 * reference_diameter_m * reference_diameter_m;
        Self {
            reference_area_m2: area,
            reference_length_m: reference_diameter_m,
            drag: Drag { power_off: MachTable::constant(cd), power_on: MachTable::constant(cd) },
            surfaces: Vec::new(),
            roll: None,
            max_mach: 5.0,
        }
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
        for s in &self.surfaces {
            if !s.station_m.is_finite() {
                return bad("surfaces.station_m", "must be finite");
            }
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

    /// The value by bisection over the whole table, as `at` computed it before its index and
    /// its slopes (with the slope's rounding as `at` has it).
    fn bisected(t: &MachTable, m: f64) -> f64 {
        let (x, y) = (&t.mach, &t.value);
        if m <= x[0] {
            return y[0];
        }
        if m >= x[x.len() - 1] {
            return y[x.len() - 1];
        }
        let i = x.partition_point(|&xi| xi <= m) - 1;
        y[i] + (m - x[i]) * ((y[i + 1] - y[i]) / (x[i + 1] - x[i]))
    }

    /// The indexed lookup finds the bisection's interval, so the same value bit for bit (with
    /// the interval's slope taken once), on
    /// uneven grids (steps from 1e-9 to 0.5), at every knot, a hair either side of it, and at
    /// 10⁴ points in between; beyond the ends it holds the end values; NaN gives NaN.
    #[test]
    fn analytic_indexed_lookup_is_the_bisection() {
        let grids: Vec<Vec<f64>> = vec![
            vec![0.0, 1.0],
            vec![0.3, 0.31, 0.5, 0.5 + 1e-9, 2.0, 2.5, 5.0],
            (0..=40)
                .map(|i| f64::from(i) / 50.0)
                .chain([1.1 - 1e-9])
                .chain((220..=260).map(|i| f64::from(i) / 200.0))
                .chain((66..=100).map(|i| f64::from(i) / 50.0))
                .collect(),
            (0..200).map(|i| (f64::from(i) * 0.37).sin().abs() + f64::from(i)).collect(),
        ];
        for g in grids {
            let v: Vec<f64> = g.iter().map(|m| (3.0 * m).cos() + m * m).collect();
            let t = MachTable::new("t", g.clone(), v).unwrap();
            let (lo, hi) = (g[0], g[g.len() - 1]);
            let mut probes: Vec<f64> = Vec::new();
            for &k in &g {
                probes.extend([k, k.next_up(), k.next_down()]);
            }
            probes.extend((0..10_000).map(|i| lo - 0.1 + (hi - lo + 0.2) * f64::from(i) / 9_999.0));
            for m in probes {
                assert_eq!(t.at(m).to_bits(), bisected(&t, m).to_bits(), "at Mach {m:e}");
            }
            assert!(t.at(f64::NAN).is_nan());
        }
        assert_eq!(MachTable::constant(0.7).at(3.0), 0.7);
    }
}
