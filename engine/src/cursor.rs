//! A hinted segment search for the tables a flight reads at every derivative evaluation (the
//! table atmosphere and wind against height, a tabulated propellant and a thrust curve against
//! time): a flight
//! moves through them monotonically, a step or none at a time, so the segment of the last
//! lookup is nearly always the next one's. The hint is checked before it is used and a miss
//! falls back to the binary search, so the segment found is the search's whatever the hint:
//! a cursor changes the cost of a lookup, never its result, and a flight's bits do not depend
//! on what was asked of it before.
//!
//! The cursor lives with the flight (the derivative's context), not with the table: the tables
//! sit in the `Simulation`, which a sweep's threads share.

use core::cell::Cell;

/// The last segment a table lookup found (a hint; any value is safe).
#[derive(Clone, Debug, Default)]
pub struct Cursor(Cell<usize>);

impl Cursor {
    /// A cursor at the first segment.
    pub fn new() -> Self {
        Self::default()
    }

    /// A cursor whose hint is segment `i` (any value is safe).
    pub(crate) fn at(i: usize) -> Self {
        Self(Cell::new(i))
    }
}

/// The segment i of increasing `xs` (n ≥ 2) whose interval [xs[i], xs[i + 1]) holds `x`,
/// clamped to the first and the last segment: i = clamp(#{xs ≤ x}, 1, n − 1) − 1, what
/// `xs.partition_point(|&v| v <= x).clamp(1, n - 1) - 1` gives, bit for bit (a NaN `x` gives 0,
/// as the search does). The hint is taken when it is that segment, and `cursor` keeps the
/// answer.
#[inline(always)]
pub fn segment(xs: &[f64], x: f64, cursor: &Cursor) -> usize {
    let n = xs.len();
    let i = cursor.0.get();
    // The hint is the answer when it is in range and x lies in its interval; the first and the
    // last segment are open below and above (the clamp).
    if i + 2 <= n && (i == 0 || xs[i] <= x) && (i + 2 == n || x < xs[i + 1]) {
        return i;
    }
    let i = xs.partition_point(|&v| v <= x).clamp(1, n - 1) - 1;
    cursor.0.set(i);
    i
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The hinted segment is the binary search's for every hint, at and between every knot,
    /// beyond both ends and at NaN: the cursor can change the cost only, never the segment.
    #[test]
    fn regress_hinted_segment_is_the_search_s() {
        let tables: [&[f64]; 3] = [&[0.0, 1.0], &[-3.0, 0.0, 0.5, 2.0, 7.0], &[1.0, 1.0 + 1e-12, 5.0, 5.5]];
        for xs in tables {
            let n = xs.len();
            let mut probes: Vec<f64> = vec![f64::NAN, f64::NEG_INFINITY, f64::INFINITY, -1e300, 1e300];
            for w in xs.windows(2) {
                probes.extend([w[0], w[0].next_down(), w[0].next_up(), 0.5 * (w[0] + w[1]), w[1].next_down(), w[1]]);
            }
            for &x in &probes {
                let want = xs.partition_point(|&v| v <= x).clamp(1, n - 1) - 1;
                for hint in 0..n + 2 {
                    let c = Cursor(Cell::new(hint));
                    assert_eq!(segment(xs, x, &c), want, "xs {xs:?}, x {x}, hint {hint}");
                    // And again from the cursor the lookup left.
                    assert_eq!(segment(xs, x, &c), want, "xs {xs:?}, x {x}, hint {hint}, second lookup");
                }
            }
        }
    }
}
