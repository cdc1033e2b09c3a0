//! Tables against the Mach number, linear between their points and constant beyond the ends
//! (RocketPy's interpolation of its drag tables), looked up through an index over equal cells
//! so that a query walks a step or two instead of bisecting; and a table of several columns on
//! one grid, which the per-flight aerodynamics uses so that one lookup serves every quantity.

use std::sync::Arc;

use super::AeroError;

/// Lookup cells per table interval: enough that a cell spans about a quarter of a mean interval.
const CELLS_PER_INTERVAL: usize = 4;

/// Strictly increasing, finite Mach numbers with their lookup index.
#[derive(Clone, Debug, PartialEq)]
pub struct MachGrid {
    /// Shared, not copied, by a clone (the computed model is cloned out of its memo at every
    /// sweep run); so are the columns' data below.
    mach: Arc<[f64]>,
    /// `cell[c]` is the interval that holds the cell's lower edge, so a query walks up from
    /// there to its own interval (a step or two) instead of bisecting the whole table. The
    /// interval found is the bisection's.
    cell: Arc<[u32]>,
    /// Cells per unit Mach.
    cells_per_mach: f64,
    /// The first and last Mach numbers and the last point's index, kept beside the shared
    /// data so that a lookup's end checks read no slice and check no bound.
    lo: f64,
    hi: f64,
    last: usize,
}

impl MachGrid {
    /// The grid with its index (`mach` strictly increasing, finite, at least one point).
    fn indexed(mach: Vec<f64>) -> Self {
        let n = mach.len();
        let (lo, hi, last) = (mach[0], mach[n - 1], n - 1);
        if n < 2 {
            return Self { mach: mach.into(), cell: Arc::new([]), cells_per_mach: 0.0, lo, hi, last };
        }
        let cells = CELLS_PER_INTERVAL * (n - 1);
        let cells_per_mach = cells as f64 / (mach[n - 1] - mach[0]);
        // Each cell's interval: the last knot at or below its edge (the edge is at or above
        // mach[0]), at most the last interval. The edges increase, so one pass finds them all.
        let mut i = 0;
        let cell: Arc<[u32]> = (0..cells)
            .map(|c| {
                let edge = mach[0] + c as f64 / cells_per_mach;
                while i + 1 < n - 1 && mach[i + 1] <= edge {
                    i += 1;
                }
                i as u32
            })
            .collect();
        Self { mach: mach.into(), cell, cells_per_mach, lo, hi, last }
    }

    /// A grid from strictly increasing, finite, non-negative Mach numbers.
    pub fn new(field: &str, mach: Vec<f64>) -> Result<Self, AeroError> {
        let bad = |reason: &str| AeroError::Invalid { field: field.to_string(), reason: reason.to_string() };
        if mach.is_empty() {
            return Err(bad("needs at least one point"));
        }
        if mach.iter().any(|v| !v.is_finite()) || mach[0] < 0.0 {
            return Err(bad("Mach numbers must be finite and non-negative"));
        }
        if mach.windows(2).any(|w| w[1] <= w[0]) {
            return Err(bad("Mach numbers must be strictly increasing"));
        }
        Ok(Self::indexed(mach))
    }

    /// The Mach numbers.
    pub fn points(&self) -> &[f64] {
        &self.mach
    }

    /// Where `m` falls: the interval i with x[i] <= m < x[i+1] and m − x[i], or the end point
    /// with 0 at or beyond either end (so a value there is the end's). NaN gives NaN.
    #[inline(always)]
    pub fn locate(&self, m: f64) -> (usize, f64) {
        // At or below the first point, or NaN (which stays a NaN); with one point, every other
        // Mach number is at or beyond the last.
        if !(m > self.lo) {
            return (0, if m.is_nan() { m } else { 0.0 });
        }
        if m >= self.hi {
            return (self.last, 0.0);
        }
        // From the cell's interval, up. A cell's edge may round to just above its true place,
        // so its interval is also checked from below. Here lo < m < hi, so there are cells and
        // (m − lo)·cells_per_mach is in [0, cells] (to rounding): `as u32` floors it as
        // `as usize` would, in fewer instructions.
        let x = &self.mach;
        let c = (((m - self.lo) * self.cells_per_mach) as u32 as usize).min(self.cell.len() - 1);
        let mut i = self.cell[c] as usize;
        while i > 0 && x[i] > m {
            i -= 1;
        }
        while x[i + 1] <= m {
            i += 1;
        }
        (i, m - x[i])
    }
}

/// A quantity against the Mach number: linear between its points, constant beyond the ends
/// (RocketPy's interpolation of its drag tables: linear, constant extrapolation).
#[derive(Clone, Debug, PartialEq)]
pub struct MachTable {
    grid: MachGrid,
    /// Each point's value and its interval's slope (value[i+1] − value[i])/(mach[i+1] −
    /// mach[i]), 0 for the last point: a lookup then multiplies instead of dividing, which
    /// matters on the derivative's critical path, and reads one pair (as [`MachColumns`] do).
    data: Arc<[[f64; 2]]>,
}

impl MachTable {
    /// One value at every Mach number.
    pub fn constant(value: f64) -> Self {
        Self::indexed(vec![0.0], vec![value])
    }

    /// The table with its lookup index (`mach` strictly increasing and finite).
    fn indexed(mach: Vec<f64>, value: Vec<f64>) -> Self {
        let slope = slopes(&mach, &value, 1);
        Self { grid: MachGrid::indexed(mach), data: value.iter().zip(&slope).map(|(&v, &s)| [v, s]).collect() }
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
        let (i, dm) = self.grid.locate(m);
        lerp(self.data[i], dm)
    }

    /// Its values, one a Mach number.
    fn values(&self) -> impl Iterator<Item = f64> + '_ {
        self.data.iter().map(|&[v, _]| v)
    }

    /// The largest value in the table.
    pub fn max_value(&self) -> f64 {
        self.values().fold(f64::NEG_INFINITY, f64::max)
    }

    /// The same table with every value times `k`.
    pub fn scaled(&self, k: f64) -> Self {
        Self::indexed(self.grid.mach.to_vec(), self.values().map(|v| v * k).collect())
    }

    /// Its Mach numbers.
    pub fn mach(&self) -> &[f64] {
        &self.grid.mach
    }
}

/// Per interval and column, (v[i+1] − v[i])/(x[i+1] − x[i]); zeros for the last point.
fn slopes(mach: &[f64], values: &[f64], cols: usize) -> Vec<f64> {
    let n = mach.len();
    let mut out = vec![0.0; n * cols];
    for i in 0..n.saturating_sub(1) {
        for c in 0..cols {
            out[i * cols + c] = (values[(i + 1) * cols + c] - values[i * cols + c]) / (mach[i + 1] - mach[i]);
        }
    }
    out
}

/// Several quantities on one Mach grid, row by row: one `locate` serves every column.
#[derive(Clone, Debug, PartialEq)]
pub struct MachColumns {
    grid: MachGrid,
    cols: usize,
    /// Row by row, each column's value at the row's Mach number and its slope to the next row
    /// ([`slopes`]; 0 on the last row): a lookup reads the pair side by side, and a located row
    /// is one slice, so reading its columns in turn checks one bound, not two a column.
    data: Arc<[[f64; 2]]>,
    /// Whether every value and slope is finite, found once where the columns are sampled (they
    /// never change after): a flight checks its aerodynamics three times before it flies, and
    /// the pass over a computed model's 291 rows at each was 3 % of a sweep's run.
    finite: bool,
}

/// A located Mach number: the grid's row and the offset into its interval, good for every
/// set of columns on the grid.
#[derive(Clone, Copy, Debug)]
pub struct At {
    row: usize,
    dm: f64,
}

/// One located row of a [`MachColumns`]: each column's value at the Mach number it was located
/// at is `v + dm·s` of its (value, slope) pair, as [`MachColumns::get`] computes it.
#[derive(Clone, Copy, Debug)]
pub struct Row<'a> {
    /// The row's (value, slope) pairs, one a column.
    pub pairs: &'a [[f64; 2]],
    /// The offset into the row's interval.
    pub dm: f64,
}

impl Row<'_> {
    /// Column `c`.
    #[inline(always)]
    pub fn get(&self, c: usize) -> f64 {
        lerp(self.pairs[c], self.dm)
    }
}

/// A (value, slope) pair at an offset `dm` into its interval: v + dm·s.
#[inline(always)]
pub fn lerp([v, s]: [f64; 2], dm: f64) -> f64 {
    v + dm * s
}

impl MachColumns {
    /// Columns `f(mach)` (each call returns the row of `cols` values) sampled on `mach`, a
    /// strictly increasing, finite, non-negative grid.
    pub fn sample<F: FnMut(f64) -> Vec<f64>>(mach: Vec<f64>, cols: usize, f: F) -> Self {
        Self::sample_on(&MachGrid::indexed(mach), cols, f)
    }

    /// [`MachColumns::sample`] on a grid already indexed, which the columns share rather than
    /// copy: columns on the same grid can then be read at one [`MachColumns::locate`]
    /// ([`MachColumns::same_grid`]).
    pub fn sample_on<F: FnMut(f64) -> Vec<f64>>(grid: &MachGrid, cols: usize, mut f: F) -> Self {
        let mach = grid.points();
        let mut value = Vec::with_capacity(mach.len() * cols);
        for &m in mach {
            let row = f(m);
            debug_assert_eq!(row.len(), cols);
            value.extend(row);
        }
        let slope = slopes(mach, &value, cols);
        let finite = value.iter().chain(&slope).all(|v| v.is_finite());
        let data = value.iter().zip(&slope).map(|(&v, &s)| [v, s]).collect();
        Self { grid: grid.clone(), cols, data, finite }
    }

    /// Whether every sample and interval slope is finite (so that every lookup is): one pass
    /// over the data where they were sampled, not a lookup per sample.
    pub fn all_finite(&self) -> bool {
        self.finite
    }

    /// No columns: every lookup is cheap and nothing is read.
    pub fn empty() -> Self {
        Self::sample(vec![0.0], 0, |_| Vec::new())
    }

    /// Where Mach `m` falls.
    #[inline(always)]
    pub fn locate(&self, m: f64) -> At {
        let (row, dm) = self.grid.locate(m);
        At { row, dm }
    }

    /// Whether `other` is sampled on this grid itself (the same shared points, not only equal
    /// ones), so that an `At` located in one reads the same Mach number in the other.
    #[inline(always)]
    pub fn same_grid(&self, other: &MachColumns) -> bool {
        Arc::ptr_eq(&self.grid.mach, &other.grid.mach)
    }

    /// The row at a located Mach number.
    #[inline(always)]
    pub fn row(&self, at: At) -> Row<'_> {
        let start = at.row * self.cols;
        Row { pairs: &self.data[start..start + self.cols], dm: at.dm }
    }

    /// Column `c` at a located Mach number.
    #[inline(always)]
    pub fn get(&self, at: At, c: usize) -> f64 {
        lerp(self.data[at.row * self.cols + c], at.dm)
    }

    /// Column `c` at Mach `m`.
    pub fn at(&self, m: f64, c: usize) -> f64 {
        self.get(self.locate(m), c)
    }

    /// The number of columns.
    pub fn cols(&self) -> usize {
        self.cols
    }

    /// The grid's Mach numbers.
    pub fn mach(&self) -> &[f64] {
        self.grid.points()
    }
}

/// A quantity on a grid of Mach numbers and angles of attack: bilinear inside, held at the
/// edges beyond them.
#[derive(Clone, Debug, PartialEq)]
pub struct MachAlphaTable {
    mach: MachGrid,
    alpha: MachGrid,
    /// Row-major: value[i * n_alpha + j] at (mach[i], alpha[j]).
    value: Vec<f64>,
}

impl MachAlphaTable {
    /// A table from increasing Mach numbers, increasing angles (rad, from 0) and one row of
    /// values per Mach number.
    pub fn new(field: &str, mach: Vec<f64>, alpha_rad: Vec<f64>, rows: &[Vec<f64>]) -> Result<Self, AeroError> {
        let bad = |reason: String| AeroError::Invalid { field: field.to_string(), reason };
        let n_alpha = alpha_rad.len();
        if rows.len() != mach.len() {
            return Err(bad(format!("needs one row per Mach number ({})", mach.len())));
        }
        if let Some(i) = rows.iter().position(|r| r.len() != n_alpha) {
            return Err(bad(format!("row {i} needs one value per angle ({n_alpha})")));
        }
        if rows.iter().flatten().any(|v| !v.is_finite()) {
            return Err(bad("values must be finite".into()));
        }
        let mach = MachGrid::new(field, mach)?;
        let alpha = MachGrid::new(field, alpha_rad)
            .map_err(|_| bad("angles must be finite, non-negative and strictly increasing".into()))?;
        Ok(Self { mach, alpha, value: rows.concat() })
    }

    /// The value at Mach `m` and angle `alpha_rad`.
    pub fn at(&self, m: f64, alpha_rad: f64) -> f64 {
        let na = self.alpha.mach.len();
        let (i, dm) = self.mach.locate(m);
        let (j, da) = self.alpha.locate(alpha_rad);
        let v = |i: usize, j: usize| self.value[i * na + j];
        let tm = if dm > 0.0 { dm / (self.mach.mach[i + 1] - self.mach.mach[i]) } else { 0.0 };
        let ta = if da > 0.0 { da / (self.alpha.mach[j + 1] - self.alpha.mach[j]) } else { 0.0 };
        let (i1, j1) = (if tm > 0.0 { i + 1 } else { i }, if ta > 0.0 { j + 1 } else { j });
        let lo = v(i, j) + ta * (v(i, j1) - v(i, j));
        let hi = v(i1, j) + ta * (v(i1, j1) - v(i1, j));
        lo + tm * (hi - lo)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The one-pass check finds a non-finite sample in any column and row (the last row's too,
    /// which has no interval after it), and passes finite ones.
    #[test]
    fn regress_all_finite_finds_any_bad_sample() {
        let mach: Vec<f64> = (0..50).map(|i| f64::from(i) / 10.0).collect();
        assert!(MachColumns::sample(mach.clone(), 3, |m| vec![m, 2.0 * m, 1.0]).all_finite());
        for (bad_m, col) in [(0.0, 0), (2.5, 1), (4.9, 2)] {
            let t = MachColumns::sample(mach.clone(), 3, |m| {
                let mut row = vec![m, 2.0 * m, 1.0];
                if (m - bad_m).abs() < 1e-12 {
                    row[col] = f64::NAN;
                }
                row
            });
            assert!(!t.all_finite(), "a NaN at Mach {bad_m}, column {col}");
        }
        assert!(!MachColumns::sample(mach, 1, |m| vec![if m > 4.85 { f64::INFINITY } else { m }]).all_finite());
    }

    /// The value by bisection over the whole table, as `at` computed it before its index and
    /// its slopes (with the slope's rounding as `at` has it).
    fn bisected(t: &MachTable, m: f64) -> f64 {
        let (x, y) = (&t.grid.mach, t.values().collect::<Vec<f64>>());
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
    /// the interval's slope taken once), on uneven grids (steps from 1e-9 to 0.5), at every
    /// knot, a hair either side of it, and at 10⁴ points in between; beyond the ends it holds
    /// the end values; NaN gives NaN. The columns' lookup gives each column's table's bits.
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
            let f = |m: f64| (3.0 * m).cos() + m * m;
            let v: Vec<f64> = g.iter().map(|&m| f(m)).collect();
            let t = MachTable::new("t", g.clone(), v).unwrap();
            let cols = MachColumns::sample(g.clone(), 2, |m| vec![f(m), -f(m)]);
            let (lo, hi) = (g[0], g[g.len() - 1]);
            let mut probes: Vec<f64> = Vec::new();
            for &k in &g {
                probes.extend([k, k.next_up(), k.next_down()]);
            }
            probes.extend((0..10_000).map(|i| lo - 0.1 + (hi - lo + 0.2) * f64::from(i) / 9_999.0));
            for m in probes {
                assert_eq!(t.at(m).to_bits(), bisected(&t, m).to_bits(), "at Mach {m:e}");
                assert_eq!(cols.at(m, 0).to_bits(), t.at(m).to_bits(), "column at Mach {m:e}");
                assert_eq!(cols.at(m, 1).to_bits(), (-t.at(m)).to_bits(), "column at Mach {m:e}");
            }
            assert!(t.at(f64::NAN).is_nan());
        }
        assert_eq!(MachTable::constant(0.7).at(3.0), 0.7);
    }

    /// Bilinear interpolation reproduces a bilinear function exactly inside the grid (to
    /// rounding) and holds the edge values outside it.
    #[test]
    fn analytic_mach_alpha_table_is_bilinear() {
        let f = |m: f64, a: f64| 0.3 + 2.0 * m - 0.7 * a + 1.5 * m * a;
        let mach = vec![0.0, 0.5, 1.2, 3.0];
        let alpha = vec![0.0, 0.05, 0.2];
        let rows: Vec<Vec<f64>> = mach.iter().map(|&m| alpha.iter().map(|&a| f(m, a)).collect()).collect();
        let t = MachAlphaTable::new("t", mach, alpha, &rows).unwrap();
        for (m, a) in [(0.1, 0.01), (0.77, 0.13), (2.9, 0.199), (1.2, 0.05)] {
            assert!((t.at(m, a) - f(m, a)).abs() < 1e-14, "({m}, {a})");
        }
        assert!((t.at(4.0, 0.5) - f(3.0, 0.2)).abs() < 1e-14);
        assert!(MachAlphaTable::new("t", vec![0.0, 1.0], vec![0.0], &[vec![1.0]]).is_err());
    }
}
