//! A RocketPy free-form fin's outline as hpr's free-form fin set takes it.
//!
//! RocketPy 1.13.0's `FreeFormFins` takes any list of (x, y) points, x aft of the root's leading
//! edge and y out from the body, "interpolated in the order given, the last connected to the
//! first" (its docstring). It neither requires the root on y = 0 nor an order: teams close the
//! outline by repeating the first point, walk it root first, or let the root follow a boattail
//! below y = 0 (ADR 0041). hpr's outline runs from the root's leading edge [0, 0] round the fin
//! to the root's trailing edge [c_r, 0], every point at y ≥ 0 (`FreeFormFinSetSpec`). This module
//! turns the one into the other: the fin is the part of the outline outside the body (y ≥ 0),
//! its root the edge it has on y = 0.

/// The outline in hpr's form, and how far aft of RocketPy's origin its leading edge lies, m.
#[derive(Clone, Debug, PartialEq)]
pub struct Outline {
    /// hpr's outline, from [0, 0] round to [c_r, 0], m.
    pub points_m: Vec<[f64; 2]>,
    /// The root's leading edge, m aft of RocketPy's origin of the points.
    pub leading_edge_x_m: f64,
}

/// The part of `points` at y ≥ 0, from its root's leading edge round to its trailing edge, with
/// x measured from that leading edge; or why there is none.
pub fn hpr_outline(points: &[[f64; 2]]) -> Result<Outline, String> {
    if points.iter().any(|p| !(p[0].is_finite() && p[1].is_finite())) {
        return Err("a point is not finite".into());
    }
    let ring = clip_to_upper_half_plane(&ring_of(points));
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
        assert_eq!(hpr_outline(&p).unwrap(), Outline { points_m: p, leading_edge_x_m: 0.0 });
    }

    /// Closed by repeating the first point, walked root first: the same outline.
    #[test]
    fn a_closed_outline_walked_root_first_is_turned_round() {
        let p = [[0.0, 0.0], [0.3, 0.0], [0.2, 0.1], [0.1, 0.1], [0.0, 0.0]];
        let o = hpr_outline(&p).unwrap();
        assert_eq!(o.points_m, vec![[0.0, 0.0], [0.1, 0.1], [0.2, 0.1], [0.3, 0.0]]);
    }

    /// A root following a boattail below y = 0 (as Hedy's fins in RocketPy's examples are
    /// drawn): the part inside the body goes, the root is where the outline crosses y = 0.
    #[test]
    fn the_part_inside_the_body_is_cut_off() {
        let p = [[0.0, 0.0], [0.25, -0.012], [0.25, 0.108], [0.195, 0.108], [0.0, 0.0]];
        let o = hpr_outline(&p).unwrap();
        assert_eq!(o.points_m, vec![[0.0, 0.0], [0.195, 0.108], [0.25, 0.108], [0.25, 0.0]]);
        assert_eq!(o.leading_edge_x_m, 0.0);
    }

    /// A root that starts aft of RocketPy's origin moves the leading edge, and the set's
    /// station with it.
    #[test]
    fn a_root_aft_of_the_origin_moves_the_leading_edge() {
        let p = [[0.0, -0.02], [0.2, 0.02], [0.3, 0.02], [0.3, -0.02]];
        let o = hpr_outline(&p).unwrap();
        // The leading edge crosses y = 0 halfway up, at x = 0.1.
        assert!((o.leading_edge_x_m - 0.1).abs() < 1e-15, "{o:?}");
        assert_eq!(o.points_m.len(), 4);
        assert!((o.points_m[3][0] - 0.2).abs() < 1e-15, "{o:?}");
    }

    /// Outlines with no fin outside the body, or with two roots, are refused with the reason.
    #[test]
    fn outlines_without_one_root_are_refused() {
        let inside = [[0.0, 0.0], [0.1, -0.1], [0.2, 0.0]];
        assert!(hpr_outline(&inside).unwrap_err().contains("fewer than three"));
        let floating = [[0.0, 0.01], [0.1, 0.1], [0.2, 0.01]];
        assert!(hpr_outline(&floating).unwrap_err().contains("no edge on the body"));
        let two = [[0.0, 0.0], [0.1, 0.1], [0.2, 0.0], [0.3, 0.0], [0.4, 0.1], [0.5, 0.0], [0.5, -0.1], [0.0, -0.1]];
        assert!(hpr_outline(&two).unwrap_err().contains("more than one place"));
        assert!(hpr_outline(&[[0.0, 0.0], [f64::NAN, 0.1], [0.2, 0.0]]).unwrap_err().contains("finite"));
    }
}
