//! A RocketPy free-form fin's outline as hpr's free-form fin set takes it.
//!
//! RocketPy 1.13.0's `FreeFormFins` takes any list of (x, y) points, x aft of the root's leading
//! edge and y out from the body, "interpolated in the order given, the last connected to the
//! first" (its docstring). It neither requires the root on y = 0 nor an order: teams close the
//! outline by repeating the first point, walk it root first, or let the root follow a boattail
//! below y = 0 (ADR 0041). hpr's outline runs from the root's leading edge [0, 0] round the fin
//! to the root's trailing edge [c_r, 0], every point at y ≥ 0 (`FreeFormFinSetSpec`). This module
//! turns the one into the other: the fin is the part of the outline outside the body (y ≥ 0),
//! its root the edge it has on y = 0. Where the body narrows under the fin (a boattail) and the
//! root is drawn down along it, the whole outline stands in the flow: its height above the root
//! is kept, the root put on y = 0 (ADR 0041, 2026-12-22 amendment).

/// The outline in hpr's form, and how far aft of RocketPy's origin its leading edge lies, m.
#[derive(Clone, Debug, PartialEq)]
pub struct Outline {
    /// hpr's outline, from [0, 0] round to [c_r, 0], m.
    pub points_m: Vec<[f64; 2]>,
    /// The root's leading edge, m aft of RocketPy's origin of the points.
    pub leading_edge_x_m: f64,
}

/// The part of `points` at y ≥ 0, from its root's leading edge round to its trailing edge, with
/// x measured from that leading edge; or why there is none. With `body_narrows` (a boattail
/// under the fin), a root drawn down along it is first made y = 0 (`onto_sloping_root`).
pub fn hpr_outline(points: &[[f64; 2]], body_narrows: bool) -> Result<Outline, String> {
    if points.iter().any(|p| !(p[0].is_finite() && p[1].is_finite())) {
        return Err("a point is not finite".into());
    }
    let mut ring = ring_of(points);
    if body_narrows {
        if let Some(sheared) = onto_sloping_root(&ring) {
            ring = sheared;
        }
    }
    let ring = clip_to_upper_half_plane(&ring);
    let ring = ring_of(&ring);
    if ring.len() < 3 {
        return Err("fewer than three distinct points lie outside the body (y ≥ 0)".into());
    }
    let n = ring.len();
    // The root is the one run of consecutive points on y = 0 (cyclically).
    let on_root = |i: usize| ring[i % n][1] == 0.0;
    let starts: Vec<usize> = (0..n).filter(|&i| on_root(i) && !on_root(i + n - 1)).collect();
    let (first, last) = match starts.as_slice() {
        [] if (0..n).all(on_root) => return Err("the outline encloses no area".into()),
        [] => return Err("the outline has no edge on the body (y = 0)".into()),
        [s] => {
            let mut e = *s;
            while on_root(e + 1) {
                e += 1;
            }
            (*s, e)
        }
        _ => return Err("the outline meets the body (y = 0) in more than one place".into()),
    };
    if first == last {
        return Err("the outline touches the body (y = 0) at one point only: it has no root".into());
    }
    // Walk off the root from its leading end to its trailing end, round the fin.
    let (a, b) = (ring[first % n], ring[last % n]);
    let root: Vec<f64> = (first..=last).map(|i| ring[i % n][0]).collect();
    let monotone = root.windows(2).all(|w| w[1] > w[0]) || root.windows(2).all(|w| w[1] < w[0]);
    if !monotone {
        return Err("the outline's edge on the body (y = 0) doubles back".into());
    }
    let off: Vec<[f64; 2]> = (last + 1..first + n).map(|i| ring[i % n]).collect();
    let (le, te, inner): ([f64; 2], [f64; 2], Vec<[f64; 2]>) =
        if b[0] < a[0] { (b, a, off) } else { (a, b, off.into_iter().rev().collect()) };
    let x0 = le[0];
    let mut out = Vec::with_capacity(inner.len() + 2);
    out.push([0.0, 0.0]);
    out.extend(inner.iter().map(|p| [p[0] - x0, p[1]]));
    out.push([te[0] - x0, 0.0]);
    Ok(Outline { points_m: out, leading_edge_x_m: x0 })
}

/// The points as a ring: consecutive repeats, and a last point repeating the first, dropped.
fn ring_of(points: &[[f64; 2]]) -> Vec<[f64; 2]> {
    let mut r: Vec<[f64; 2]> = Vec::with_capacity(points.len());
    for p in points {
        // −0 is 0 (a y of −0 is on the body).
        let p = [p[0] + 0.0, p[1] + 0.0];
        if r.last() != Some(&p) {
            r.push(p);
        }
    }
    while r.len() > 1 && r.first() == r.last() {
        r.pop();
    }
    r
}

/// The ring with its root, drawn down along a narrowing body, made y = 0: each point keeps its
/// height above the root at its x (y − y_root(x)), which keeps the area and puts the span at
/// RocketPy's max y − min y. The root is the lower chain from the forward-most point to the
/// aft-most one (the lowest of each where several share an x): it must start on the body
/// (y = 0), run aft (x increasing) and never rise, and reach below y = 0 somewhere. `None` for
/// any other ring, which is then cut at y = 0 as it stands. The other edges get a point at each
/// x where the root bends, so that the map, affine between those x, keeps them straight.
fn onto_sloping_root(ring: &[[f64; 2]]) -> Option<Vec<[f64; 2]>> {
    let n = ring.len();
    if n < 3 {
        return None;
    }
    let lowest_at = |pick: fn(f64, f64) -> bool| {
        (0..n).reduce(|i, j| {
            let (p, q) = (ring[i], ring[j]);
            if pick(q[0], p[0]) || (q[0] == p[0] && q[1] < p[1]) {
                j
            } else {
                i
            }
        })
    };
    let (a, b) = (lowest_at(|q, p| q < p)?, lowest_at(|q, p| q > p)?);
    // Shoelace: a positive area walks the ring anticlockwise, the interior on the left, so the
    // lower chain runs from a to b in the ring's order; otherwise against it.
    let twice_area: f64 = (0..n).map(|i| ring[i][0] * ring[(i + 1) % n][1] - ring[(i + 1) % n][0] * ring[i][1]).sum();
    if twice_area == 0.0 {
        return None;
    }
    let step = |i: usize| if twice_area > 0.0 { (i + 1) % n } else { (i + n - 1) % n };
    let mut chain = vec![a];
    while *chain.last()? != b {
        chain.push(step(*chain.last()?));
    }
    let root: Vec<[f64; 2]> = chain.iter().map(|&i| ring[i]).collect();
    let runs_aft = root.windows(2).all(|w| w[1][0] > w[0][0]);
    let never_rises = root.windows(2).all(|w| w[1][1] <= w[0][1]);
    if root[0][1] != 0.0 || !runs_aft || !never_rises || root.iter().all(|p| p[1] == 0.0) {
        return None;
    }
    let y_root = |x: f64| {
        let k = root.windows(2).position(|w| x <= w[1][0]).unwrap_or(root.len() - 2);
        let (p, q) = (root[k], root[k + 1]);
        p[1] + (q[1] - p[1]) * (x - p[0]) / (q[0] - p[0])
    };
    let bends: Vec<f64> = root[1..root.len() - 1].iter().map(|p| p[0]).collect();
    let on_root = |i: usize| chain.contains(&i);
    let mut out = Vec::with_capacity(n + bends.len());
    for i in 0..n {
        let (p, j) = (ring[i], (i + 1) % n);
        out.push(if on_root(i) { [p[0], 0.0] } else { [p[0], p[1] - y_root(p[0])] });
        if on_root(i) && on_root(j) {
            continue;
        }
        // A point where the edge to the next crosses each bend's x, in the edge's direction.
        let q = ring[j];
        let mut cross: Vec<f64> = bends.iter().copied().filter(|&x| (x - p[0]) * (x - q[0]) < 0.0).collect();
        cross.sort_by(|u, v| if q[0] > p[0] { u.total_cmp(v) } else { v.total_cmp(u) });
        for x in cross {
            let y = p[1] + (q[1] - p[1]) * (x - p[0]) / (q[0] - p[0]);
            out.push([x, y - y_root(x)]);
        }
    }
    Some(out)
}

/// The polygon cut by the half-plane y ≥ 0 (Sutherland and Hodgman 1974, one clipping edge).
fn clip_to_upper_half_plane(ring: &[[f64; 2]]) -> Vec<[f64; 2]> {
    let n = ring.len();
    let mut out = Vec::with_capacity(n + 2);
    for i in 0..n {
        let (p, q) = (ring[i], ring[(i + 1) % n]);
        let (pin, qin) = (p[1] >= 0.0, q[1] >= 0.0);
        if pin {
            out.push(p);
        }
        if pin != qin && p[1] != 0.0 && q[1] != 0.0 {
            // The edge crosses y = 0 strictly between its ends.
            out.push([p[0] + (0.0 - p[1]) * (q[0] - p[0]) / (q[1] - p[1]), 0.0]);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A trapezoid given RocketPy's way round (leading edge, tip, trailing edge) is hpr's
    /// outline as it is.
    #[test]
    fn a_well_formed_outline_is_kept() {
        let p = vec![[0.0, 0.0], [0.1, 0.1], [0.2, 0.1], [0.3, 0.0]];
        assert_eq!(hpr_outline(&p, false).unwrap(), Outline { points_m: p, leading_edge_x_m: 0.0 });
    }

    /// Closed by repeating the first point, walked root first: the same outline.
    #[test]
    fn a_closed_outline_walked_root_first_is_turned_round() {
        let p = [[0.0, 0.0], [0.3, 0.0], [0.2, 0.1], [0.1, 0.1], [0.0, 0.0]];
        let o = hpr_outline(&p, false).unwrap();
        assert_eq!(o.points_m, vec![[0.0, 0.0], [0.1, 0.1], [0.2, 0.1], [0.3, 0.0]]);
    }

    /// A root below y = 0 where the body does not narrow: the part inside the body goes, the
    /// root is where the outline crosses y = 0.
    #[test]
    fn the_part_inside_the_body_is_cut_off() {
        let p = [[0.0, 0.0], [0.25, -0.012], [0.25, 0.108], [0.195, 0.108], [0.0, 0.0]];
        let o = hpr_outline(&p, false).unwrap();
        assert_eq!(o.points_m, vec![[0.0, 0.0], [0.195, 0.108], [0.25, 0.108], [0.25, 0.0]]);
        assert_eq!(o.leading_edge_x_m, 0.0);
    }

    /// A root that starts aft of RocketPy's origin moves the leading edge, and the set's
    /// station with it.
    #[test]
    fn a_root_aft_of_the_origin_moves_the_leading_edge() {
        let p = [[0.0, -0.02], [0.2, 0.02], [0.3, 0.02], [0.3, -0.02]];
        let o = hpr_outline(&p, false).unwrap();
        // The leading edge crosses y = 0 halfway up, at x = 0.1.
        assert!((o.leading_edge_x_m - 0.1).abs() < 1e-15, "{o:?}");
        assert_eq!(o.points_m.len(), 4);
        assert!((o.points_m[3][0] - 0.2).abs() < 1e-15, "{o:?}");
    }

    /// Outlines with no fin outside the body, or with two roots, are refused with the reason.
    #[test]
    fn outlines_without_one_root_are_refused() {
        let inside = [[0.0, 0.0], [0.1, -0.1], [0.2, 0.0]];
        assert!(hpr_outline(&inside, false).unwrap_err().contains("fewer than three"));
        let floating = [[0.0, 0.01], [0.1, 0.1], [0.2, 0.01]];
        assert!(hpr_outline(&floating, false).unwrap_err().contains("no edge on the body"));
        let two = [[0.0, 0.0], [0.1, 0.1], [0.2, 0.0], [0.3, 0.0], [0.4, 0.1], [0.5, 0.0], [0.5, -0.1], [0.0, -0.1]];
        assert!(hpr_outline(&two, false).unwrap_err().contains("more than one place"));
        assert!(hpr_outline(&[[0.0, 0.0], [f64::NAN, 0.1], [0.2, 0.0]], false).unwrap_err().contains("finite"));
    }

    fn twice_area(p: &[[f64; 2]]) -> f64 {
        (0..p.len()).map(|i| p[i][0] * p[(i + 1) % p.len()][1] - p[(i + 1) % p.len()][0] * p[i][1]).sum()
    }

    /// Hedy's outline over its boattail (RocketPy's example): the root drawn 12 mm down along
    /// it becomes y = 0, every point keeps its height above the root (0.108 + 0.012 at the
    /// trailing edge, 0.108 + 0.012·0.195/0.25 at the tip's leading end), the area is the
    /// outline's and the span RocketPy's max y − min y, 0.120 m; to rounding (1e-15).
    #[test]
    fn a_root_drawn_down_a_boattail_is_kept_whole() {
        let p = [[0.0, 0.0], [0.25, -0.012], [0.25, 0.108], [0.195, 0.108], [0.0, 0.0]];
        let o = hpr_outline(&p, true).unwrap();
        let want = [[0.0, 0.0], [0.195, 0.108 + 0.012 * 0.195 / 0.25], [0.25, 0.120], [0.25, 0.0]];
        assert_eq!(o.points_m.len(), 4, "{o:?}");
        for (got, want) in o.points_m.iter().zip(want) {
            assert!((got[0] - want[0]).abs() < 1e-15 && (got[1] - want[1]).abs() < 1e-15, "{o:?}");
        }
        assert!((twice_area(&o.points_m).abs() - twice_area(&p[..4]).abs()).abs() < 1e-15);
        assert_eq!(o.leading_edge_x_m, 0.0);
    }

    /// A root on the body then down a boattail (bending at x = 0.1): the other edges gain a
    /// point at the bend, every height above the root is kept, and the area with them.
    #[test]
    fn a_root_that_bends_onto_a_boattail_keeps_every_height() {
        let p = [[0.0, 0.0], [0.1, 0.0], [0.3, -0.02], [0.3, 0.08], [0.0, 0.1]];
        let o = hpr_outline(&p, true).unwrap();
        // The leading edge's line from (0, 0.1) to (0.3, 0.08) is 0.0933… at x = 0.1.
        let want = [[0.0, 0.0], [0.0, 0.1], [0.1, 0.1 - 0.02 / 3.0], [0.3, 0.1], [0.3, 0.0]];
        assert_eq!(o.points_m.len(), want.len(), "{o:?}");
        for (got, want) in o.points_m.iter().zip(want) {
            assert!((got[0] - want[0]).abs() < 1e-15 && (got[1] - want[1]).abs() < 1e-15, "{o:?}");
        }
        assert!((twice_area(&o.points_m).abs() - twice_area(&p).abs()).abs() < 1e-15);
    }

    /// What the shear does not take: a root that rises, starts off the body or lies on it
    /// already is cut at y = 0 as without a boattail.
    #[test]
    fn other_roots_over_a_boattail_are_cut_as_before() {
        for p in [
            vec![[0.0, 0.0], [0.1, -0.01], [0.2, 0.0], [0.2, 0.1], [0.1, 0.1]],
            vec![[0.0, -0.01], [0.2, -0.02], [0.2, 0.1], [0.1, 0.1]],
            vec![[0.0, 0.0], [0.1, 0.1], [0.2, 0.1], [0.3, 0.0]],
        ] {
            assert_eq!(hpr_outline(&p, true), hpr_outline(&p, false), "{p:?}");
        }
    }
}
