//! Rows that keep neighbouring hulls apart: for each pair of vehicles next to each other on the
//! fan, at every step, the gap between their hulls (the stadiums of [`HullOutline`], placed by
//! the plan's cable angle and heading) linearised at the nominal and held above a margin, or
//! above the pair's gap now where that is smaller (the plan may not close it further). Without
//! them six boats' plan put two hulls on one spot (docs/results.md, "The MPC's hull-gap
//! rows").
//!
//! [`HullOutline`]: crate::world::HullOutline

use nalgebra::Vector2;

use super::predict::Layout;
use super::Work;
use crate::geometry::u;

/// One vehicle's hull as the plan places it: its stadium's half length and radius, its hitch's
/// offset along its axis and its cable's length (m).
#[derive(Debug, Clone, Copy)]
pub(super) struct HullConst {
    pub(super) half: f64,
    pub(super) radius: f64,
    pub(super) hitch: f64,
    pub(super) len: f64,
}

/// Where on two segments [a0, a1], [b0, b1] their closest points are, as offsets from each
/// segment's centre along its unit direction (da, db), and the distance.
fn closest(
    ca: Vector2<f64>,
    da: Vector2<f64>,
    ha: f64,
    cb: Vector2<f64>,
    db: Vector2<f64>,
    hb: f64,
) -> (f64, f64, f64) {
    let at =
        |c: Vector2<f64>, d: Vector2<f64>, h: f64, p: Vector2<f64>| (p - c).dot(&d).clamp(-h, h);
    let mut best = (0.0, 0.0, f64::INFINITY);
    let mut take = |sa: f64, sb: f64| {
        let dist = (ca + sa * da - cb - sb * db).norm();
        if dist < best.2 {
            best = (sa, sb, dist);
        }
    };
    for sa in [-ha, ha] {
        take(sa, at(cb, db, hb, ca + sa * da));
    }
    for sb in [-hb, hb] {
        take(at(ca, da, ha, cb + sb * db), sb);
    }
    // the interior solution, where the segments are not parallel
    let cross = da.x * db.y - da.y * db.x;
    if cross.abs() > 1e-12 {
        let w = cb - ca;
        let sa = (w.x * db.y - w.y * db.x) / cross;
        let sb = (w.x * da.y - w.y * da.x) / cross;
        if sa.abs() <= ha && sb.abs() <= hb {
            take(sa, sb);
        }
    }
    best
}

/// The gap between hulls `i` and `j` on the state `x` (m; negative where they overlap), and its
/// derivatives by ψ_i, θ_i, ψ_j, θ_j: the closest points held, the envelope of the minimum.
fn pair_gap(
    l: Layout,
    x: &[f64],
    i: usize,
    j: usize,
    hi: &HullConst,
    hj: &HullConst,
) -> (f64, [f64; 4]) {
    // each hull's centre relative to the tow point, which both share
    let place = |k: usize, h: &HullConst| {
        (
            h.len * u(x[l.psi(k)]) - h.hitch * u(x[l.th(k)]),
            u(x[l.th(k)]),
        )
    };
    let (ci, di) = place(i, hi);
    let (cj, dj) = place(j, hj);
    let (si, sj, d) = closest(ci, di, hi.half, cj, dj, hj.half);
    let n = if d > 1e-12 {
        (ci + si * di - cj - sj * dj) / d
    } else {
        // on one spot: apart along the line between their centres
        (ci - cj).try_normalize(1e-12).unwrap_or(Vector2::x())
    };
    let perp = |a: f64| Vector2::new(-a.sin(), a.cos());
    let grad = [
        n.dot(&(hi.len * perp(x[l.psi(i)]))),
        n.dot(&((si - hi.hitch) * perp(x[l.th(i)]))),
        -n.dot(&(hj.len * perp(x[l.psi(j)]))),
        -n.dot(&((sj - hj.hitch) * perp(x[l.th(j)]))),
    ];
    (d - hi.radius - hj.radius, grad)
}

impl Work {
    /// The hull-gap rows from `first`: one per neighbouring pair and step, normalised by
    /// `margin` (m), on the state at each step's end; `cols_of(k)` the columns step k's end
    /// depends on.
    pub(super) fn gap_rows(&mut self, first: usize, margin: f64, cols_of: impl Fn(usize) -> usize) {
        let l: Layout = self.layout();
        let nx = l.nx();
        let np = self.neighbours.len();
        let hz = self.g.len() - 1;
        // the gaps at the tick's state, which no row may ask more of than they have
        for (q, &(i, j)) in self.neighbours.iter().enumerate() {
            let (hi, hj) = (self.hulls[i], self.hulls[j]);
            self.gap_now[q] = pair_gap(l, &self.xbar[..nx], i, j, &hi, &hj).0;
        }
        for k in 0..hz {
            let cols = cols_of(k);
            let x = &self.xbar[(k + 1) * nx..(k + 2) * nx];
            let gn = &self.g[k + 1];
            for (q, &(i, j)) in self.neighbours.iter().enumerate() {
                let (hi, hj) = (self.hulls[i], self.hulls[j]);
                let (gap, c) = pair_gap(l, x, i, j, &hi, &hj);
                let need = margin.min(self.gap_now[q]);
                let row = first + k * np + q;
                let at = [l.psi(i), l.th(i), l.psi(j), l.th(j)];
                for col in 0..cols {
                    let dg: f64 = at.iter().zip(&c).map(|(&a, &ca)| ca * gn[(a, col)]).sum();
                    self.amat[(row, col)] = -dg / margin;
                }
                self.bvec[row] = (gap - need) / margin;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    //! The gap is the hulls' distance as `clearance` measures it, and its derivatives are the
    //! gap's first-order change.
    use super::*;
    use crate::control::clearance::Placed;
    use crate::world::HullOutline;

    #[test]
    fn the_pair_gap_is_the_hulls_distance_and_its_derivatives_its_change() {
        let l = Layout { nv: 2 };
        let h = HullConst {
            half: 0.06,
            radius: 0.02,
            hitch: -0.06,
            len: 0.30,
        };
        let outline = HullOutline {
            half_length: h.half,
            radius: h.radius,
        };
        let mut worst_gap: f64 = 0.0;
        let mut worst_grad: f64 = 0.0;
        for (a0, a1, e0, e1) in [
            (0.4, -0.4, 0.0, 0.0),
            (0.3, 0.1, 0.5, -0.4),
            (0.2, 0.05, -0.8, 0.9),
            (2.6, 2.9, 0.3, -0.2),
            (0.35, 0.1, -0.6, 0.2),
        ] {
            let mut x = vec![0.0; l.nx()];
            x[l.psi(0)] = a0;
            x[l.psi(1)] = a1;
            x[l.th(0)] = a0 + e0;
            x[l.th(1)] = a1 + e1;
            let (gap, grad) = pair_gap(l, &x, 0, 1, &h, &h);
            let placed = |k: usize| {
                let centre = h.len * u(x[l.psi(k)]) - h.hitch * u(x[l.th(k)]);
                Placed::new(&outline, centre, x[l.th(k)])
            };
            let exact = placed(0).gap(&placed(1));
            worst_gap = worst_gap.max((gap - exact).abs());
            if gap < -2.0 * h.radius + 1e-9 {
                // crossing: flat inside, and the rows push the hulls apart along their centres
                assert!(grad.iter().any(|g| g.abs() > 0.1), "{grad:?}");
                continue;
            }
            for (g, at) in grad.iter().zip([l.psi(0), l.th(0), l.psi(1), l.th(1)]) {
                let eps = 1e-6;
                let mut xp = x.clone();
                xp[at] += eps;
                let mut xm = x.clone();
                xm[at] -= eps;
                let fd = (pair_gap(l, &xp, 0, 1, &h, &h).0 - pair_gap(l, &xm, 0, 1, &h, &h).0)
                    / (2.0 * eps);
                worst_grad = worst_grad.max((g - fd).abs());
            }
        }
        // measured: the distances agree to rounding, the derivatives to the difference's error
        assert!(worst_gap < 1e-12, "gap off by {worst_gap:.2e} m");
        assert!(
            worst_grad < 1e-6,
            "derivative off by {worst_grad:.2e} m/rad"
        );
    }
}
