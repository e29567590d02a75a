//! A dense, strictly convex QP solved by Goldfarb and Idnani's dual active-set method
//! (D. Goldfarb, A. Idnani, "A numerically stable dual method for solving strictly convex
//! quadratic programs", Math. Programming 27, 1983; the algorithm of R's `quadprog`), sized at
//! reset and allocation-free after it.
//!
//! Why not clarabel here: `mpc`'s condensed QP is small and dense (2N·H variables) and at a
//! solution only a few of its rows bind. An interior-point method factors its whole KKT system
//! at every one of its ~14 iterations (three quarters of a tick at N = 4, perf); the dual method
//! factors the Hessian once, starts from the unconstrained minimum and adds the violated rows
//! one at a time (O(n²) each), and ends at the exact optimum of the active set it finds, with no
//! interior-point tolerance. The `quadprog` crate implements the same method but allocates on
//! every solve, which the control hot path must not (tests/no_alloc_step.rs). clarabel stays
//! as the `qp = "interior_point"` choice and for the soft fallback.

use nalgebra::DMatrix;

/// Why a solve gave no solution.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum DualFailure {
    /// The Hessian is not positive definite (or not finite).
    NotConvex,
    /// The rows cannot all hold: a violated row no step of the primal or the duals can reach.
    Infeasible,
    /// The iteration cap was reached (degenerate cycling): no solution is claimed.
    Cycled,
}

/// min ½ zᵀHz + gᵀz subject to A z ≤ b, with A's nonzeros in each row inside a known column
/// span (so a row's product costs its span, not n).
pub(super) struct DualQp {
    n: usize,
    /// Per row, the span [lo, hi) of its nonzero columns.
    span: Vec<(usize, usize)>,
    /// Cholesky factor of H (lower), then J = L⁻ᵀ rotated as rows join and leave.
    l: DMatrix<f64>,
    j: DMatrix<f64>,
    /// Aᵀ over the rows' spans (n × rows: a row is a contiguous column).
    at: DMatrix<f64>,
    /// Upper triangular R of the active rows' normals in J's frame (its first q columns used).
    r: DMatrix<f64>,
    x: Vec<f64>,
    np: Vec<f64>,
    d: Vec<f64>,
    zdir: Vec<f64>,
    rdir: Vec<f64>,
    /// Multipliers of the active rows (and, at index q, of the row being added).
    u: Vec<f64>,
    active: Vec<usize>,
    is_active: Vec<bool>,
    /// Per row: |a_row|, and its slack when last evaluated with the path length of x then.
    norm: Vec<f64>,
    seen: Vec<(f64, f64)>,
    /// Length of the path x has travelled in this solve.
    path: f64,
    /// Iterations of the last solve (rows added and dropped).
    pub(super) iterations: u32,
}

/// A row counts as violated beyond this (the rows are in units of capacity or of their limit).
const FEAS_TOL: f64 = 1e-10;

impl DualQp {
    /// A solver for n variables and rows whose nonzeros lie in `span` (one [lo, hi) per row).
    pub(super) fn new(n: usize, span: Vec<(usize, usize)>) -> Self {
        let rows = span.len();
        DualQp {
            n,
            span,
            l: DMatrix::zeros(n, n),
            j: DMatrix::zeros(n, n),
            at: DMatrix::zeros(n, rows),
            r: DMatrix::zeros(n, n),
            x: vec![0.0; n],
            np: vec![0.0; n],
            d: vec![0.0; n],
            zdir: vec![0.0; n],
            rdir: vec![0.0; n],
            u: vec![0.0; n + 1],
            active: Vec::with_capacity(n + 1),
            is_active: vec![false; rows],
            norm: vec![0.0; rows],
            seen: vec![(0.0, 0.0); rows],
            path: 0.0,
            iterations: 0,
        }
    }

    /// Solves; on success the minimiser is in `out`.
    pub(super) fn solve(
        &mut self,
        h: &DMatrix<f64>,
        g: &[f64],
        a: &DMatrix<f64>,
        b: &[f64],
        out: &mut [f64],
    ) -> Result<(), DualFailure> {
        let n = self.n;
        self.iterations = 0;
        self.active.clear();
        self.is_active.fill(false);
        // A's rows over their spans as contiguous columns of Aᵀ (a row's product is then a
        // dot of two slices), with their norms. Each row's slack is kept as last evaluated
        // with the path length of x then: x has since moved by at most (path now − path
        // then), so a row whose slack exceeds |a|·that cannot be violated and is not evaluated
        // again (the same rows are picked as by a full scan).
        let rows = self.span.len();
        for (row, &(lo, hi)) in self.span.iter().enumerate() {
            let col = &mut self.at.as_mut_slice()[row * n + lo..row * n + hi];
            for (c, v) in (lo..hi).zip(col.iter_mut()) {
                *v = a[(row, c)];
            }
            self.norm[row] = dot(col, col).sqrt();
            self.seen[row] = (f64::NEG_INFINITY, 0.0);
        }
        self.path = 0.0;
        self.factor(h)?;
        // the unconstrained minimum x = −H⁻¹g = −J Jᵀ g (J upper triangular)
        let js = self.j.as_slice();
        for c in 0..n {
            self.d[c] = dot(&js[c * n..c * n + c + 1], &g[..c + 1]);
        }
        self.x.fill(0.0);
        for c in 0..n {
            axpy(-self.d[c], &js[c * n..c * n + c + 1], &mut self.x[..c + 1]);
        }
        let cap = 8 * (rows + n) as u32;
        loop {
            // the most violated row not in the active set
            let mut worst = -FEAS_TOL;
            let mut pick = None;
            for (row, &b_row) in b.iter().enumerate().take(rows) {
                if self.is_active[row] {
                    continue;
                }
                let (slack, at) = self.seen[row];
                if slack - self.norm[row] * (self.path - at) >= 0.0 {
                    continue;
                }
                let s = b_row - self.row_dot(row);
                self.seen[row] = (s, self.path);
                if s < worst {
                    worst = s;
                    pick = Some(row);
                }
            }
            let Some(p) = pick else {
                out.copy_from_slice(&self.x);
                return Ok(());
            };
            self.add_row(b, p, cap)?;
        }
    }

    /// a_row · x over the row's span.
    fn row_dot(&self, row: usize) -> f64 {
        let (lo, hi) = self.span[row];
        let n = self.n;
        dot(
            &self.at.as_slice()[row * n + lo..row * n + hi],
            &self.x[lo..hi],
        )
    }

    /// H = L Lᵀ in place (column by column), then J = L⁻ᵀ (upper triangular).
    fn factor(&mut self, h: &DMatrix<f64>) -> Result<(), DualFailure> {
        let n = self.n;
        let ls = self.l.as_mut_slice();
        for c in 0..n {
            // column c of L from H's and the earlier columns' entries at and below row c
            ls[c * n + c..(c + 1) * n].copy_from_slice(&h.as_slice()[c * n + c..(c + 1) * n]);
            let (before, col) = ls.split_at_mut(c * n);
            for k in 0..c {
                let lck = before[k * n + c];
                axpy(-lck, &before[k * n + c..(k + 1) * n], &mut col[c..n]);
            }
            let diag = col[c];
            if !(diag > 0.0 && diag.is_finite()) {
                return Err(DualFailure::NotConvex);
            }
            let dc = diag.sqrt();
            for v in &mut col[c..n] {
                *v /= dc;
            }
        }
        // J = L⁻ᵀ: M = L⁻¹ by forward substitution, column by column as sums of L's
        // contiguous columns (M's column c into J's row c, J's columns being M's rows); the
        // scratch column is x, free until the unconstrained minimum is formed
        self.j.fill(0.0);
        let ls = self.l.as_slice();
        let js = self.j.as_mut_slice();
        let m = &mut self.x;
        for c in 0..n {
            m.fill(0.0);
            m[c] = 1.0;
            for k in c..n {
                let mk = m[k] / ls[k * n + k];
                m[k] = mk;
                if mk != 0.0 {
                    axpy(-mk, &ls[k * n + k + 1..(k + 1) * n], &mut m[k + 1..n]);
                }
            }
            for (r, &v) in m.iter().enumerate().skip(c) {
                js[r * n + c] = v;
            }
        }
        Ok(())
    }

    /// Brings violated row p into the active set: steps in the primal and the duals, dropping
    /// rows whose multipliers would turn negative, until p holds with equality.
    fn add_row(&mut self, b: &[f64], p: usize, cap: u32) -> Result<(), DualFailure> {
        let n = self.n;
        // normal n_p = −a_p (the method's rows read n·x ≥ −b)
        let (lo, hi) = self.span[p];
        for c in lo..hi {
            self.np[c] = -self.at[(c, p)];
        }
        let mut q = self.active.len();
        self.u[q] = 0.0;
        loop {
            self.iterations += 1;
            if self.iterations > cap {
                return Err(DualFailure::Cycled);
            }
            // d = Jᵀ n_p, the step z = J₂ d₂ in the primal, r = R⁻¹ d₁ in the duals
            let js = self.j.as_slice();
            for c in 0..n {
                self.d[c] = dot(&js[c * n + lo..c * n + hi], &self.np[lo..hi]);
            }
            self.zdir.fill(0.0);
            for c in q..n {
                axpy(self.d[c], &js[c * n..(c + 1) * n], &mut self.zdir);
            }
            for i in (0..q).rev() {
                let mut v = self.d[i];
                for k in i + 1..q {
                    v -= self.r[(i, k)] * self.rdir[k];
                }
                self.rdir[i] = v / self.r[(i, i)];
            }
            // the partial step: the first active multiplier to reach zero
            let mut t1 = f64::INFINITY;
            let mut drop = None;
            for i in 0..q {
                if self.rdir[i] > 0.0 {
                    let t = self.u[i] / self.rdir[i];
                    if t < t1 {
                        t1 = t;
                        drop = Some(i);
                    }
                }
            }
            // the full step: row p reaches equality (z = 0: n_p is a combination of the
            // active rows' normals, and only the duals can move)
            let zz = dot(&self.zdir, &self.zdir);
            let dd = dot(&self.d, &self.d);
            let zn = dot(&self.zdir[lo..hi], &self.np[lo..hi]);
            let s = b[p] - self.row_dot(p);
            let t2 = if zz > 1e-24 * dd && zn > 0.0 {
                (-s / zn).max(0.0)
            } else {
                f64::INFINITY
            };
            let t = t1.min(t2);
            if !t.is_finite() {
                return Err(DualFailure::Infeasible);
            }
            if t2.is_finite() {
                axpy(t, &self.zdir, &mut self.x);
                // rounded up a part in 10¹², so that the bound on a row's change holds
                self.path += t * zz.sqrt() * (1.0 + 1e-12);
            }
            for i in 0..q {
                self.u[i] -= t * self.rdir[i];
            }
            self.u[q] += t;
            if t2 <= t1 {
                self.join(p, q);
                return Ok(());
            }
            let Some(k) = drop else {
                return Err(DualFailure::Infeasible);
            };
            self.leave(k, q);
            q -= 1;
        }
    }

    /// Row p joins at position q: rotations in J's columns q.. zero d below q; R gains d₁.
    fn join(&mut self, p: usize, q: usize) {
        let n = self.n;
        for c in (q + 1..n).rev() {
            let (x, y) = (self.d[c - 1], self.d[c]);
            if y == 0.0 {
                continue;
            }
            let h = (x * x + y * y).sqrt();
            self.d[c - 1] = h;
            self.d[c] = 0.0;
            rotate_columns(&mut self.j, c - 1, x / h, y / h);
        }
        for i in 0..=q {
            self.r[(i, q)] = self.d[i];
        }
        self.active.push(p);
        self.is_active[p] = true;
    }

    /// The active row at position k leaves (q rows active, the joining row's multiplier at
    /// index q): R loses its column and is made triangular again by rotations of its rows,
    /// mirrored in J's columns.
    fn leave(&mut self, k: usize, q: usize) {
        let row = self.active.remove(k);
        self.is_active[row] = false;
        for c in k..q - 1 {
            for i in 0..=c + 1 {
                self.r[(i, c)] = self.r[(i, c + 1)];
            }
        }
        for i in k..q {
            self.u[i] = self.u[i + 1];
        }
        for c in k..q - 1 {
            let (x, y) = (self.r[(c, c)], self.r[(c + 1, c)]);
            if y == 0.0 {
                continue;
            }
            let h = (x * x + y * y).sqrt();
            let (cs, sn) = (x / h, y / h);
            for col in c..q - 1 {
                let (a, b) = (self.r[(c, col)], self.r[(c + 1, col)]);
                self.r[(c, col)] = cs * a + sn * b;
                self.r[(c + 1, col)] = -sn * a + cs * b;
            }
            self.r[(c + 1, c)] = 0.0;
            rotate_columns(&mut self.j, c, cs, sn);
        }
    }
}

/// Columns (c, c + 1) of m ← (cs·m_c + sn·m_{c+1}, −sn·m_c + cs·m_{c+1}).
fn rotate_columns(m: &mut DMatrix<f64>, c: usize, cs: f64, sn: f64) {
    let n = m.nrows();
    let (left, right) = m.as_mut_slice()[c * n..(c + 2) * n].split_at_mut(n);
    for (a, b) in left.iter_mut().zip(right.iter_mut()) {
        let (x, y) = (*a, *b);
        *a = cs * x + sn * y;
        *b = -sn * x + cs * y;
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// y += α x.
fn axpy(alpha: f64, x: &[f64], y: &mut [f64]) {
    for (y, x) in y.iter_mut().zip(x) {
        *y += alpha * x;
    }
}

#[cfg(test)]
mod tests {
    //! The dual method's answer is the QP's optimum: feasible, stationary with non-negative
    //! multipliers on the rows it holds active (KKT, independent of any other solver), and the
    //! same point as clarabel's; an infeasible set of rows is refused, not answered.
    use super::*;
    use crate::control::mpc::qp::Qp;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// H, g, A, b and A's row spans.
    type Problem = (
        DMatrix<f64>,
        Vec<f64>,
        DMatrix<f64>,
        Vec<f64>,
        Vec<(usize, usize)>,
    );

    /// A random strictly convex QP: H = MᵀM + I/10, dense rows inside random spans, b > 0 (so
    /// z = 0 is strictly inside) and g large enough that rows bind.
    fn random_qp(rng: &mut ChaCha8Rng, n: usize, rows: usize) -> Problem {
        let m = DMatrix::from_fn(n, n, |_, _| rng.random_range(-1.0..1.0));
        let h = m.transpose() * &m + DMatrix::identity(n, n) * 0.1;
        let g: Vec<f64> = (0..n).map(|_| rng.random_range(-10.0..10.0)).collect();
        let mut a = DMatrix::zeros(rows, n);
        let mut span = Vec::with_capacity(rows);
        for r in 0..rows {
            let lo = rng.random_range(0..n);
            let hi = rng.random_range(lo + 1..=n);
            for c in lo..hi {
                a[(r, c)] = rng.random_range(-1.0..1.0);
            }
            span.push((lo, hi));
        }
        let b: Vec<f64> = (0..rows).map(|_| rng.random_range(0.1..1.0)).collect();
        (h, g, a, b, span)
    }

    #[test]
    fn the_dual_methods_answer_satisfies_the_kkt_conditions_and_matches_clarabel() {
        let mut rng = ChaCha8Rng::seed_from_u64(31);
        let mut worst_kkt: f64 = 0.0;
        let mut worst_gap: f64 = 0.0;
        let mut actives = 0;
        for case in 0..200 {
            let n = 2 + case % 40;
            let rows = 1 + (case * 7) % 90;
            let (h, g, a, b, span) = random_qp(&mut rng, n, rows);
            let mut qp = DualQp::new(n, span);
            let mut x = vec![0.0; n];
            qp.solve(&h, &g, &a, &b, &mut x)
                .expect("feasible: z = 0 is inside");
            // feasible
            for r in 0..rows {
                let ax: f64 = (0..n).map(|c| a[(r, c)] * x[c]).sum();
                assert!(
                    ax <= b[r] + 1e-9,
                    "case {case}: row {r} violated by {}",
                    ax - b[r]
                );
            }
            // stationary: H x + g + Σ u_i a_i = 0, u ≥ 0, each active row at equality
            let mut res: Vec<f64> = (0..n)
                .map(|i| (0..n).map(|k| h[(i, k)] * x[k]).sum::<f64>() + g[i])
                .collect();
            for (k, &row) in qp.active.iter().enumerate() {
                let u = qp.u[k];
                assert!(u >= -1e-12, "case {case}: multiplier {u} < 0");
                let ax: f64 = (0..n).map(|c| a[(row, c)] * x[c]).sum();
                assert!(
                    (ax - b[row]).abs() <= 1e-9,
                    "case {case}: active row {row} off by {}",
                    ax - b[row]
                );
                for i in 0..n {
                    res[i] += u * a[(row, i)];
                }
            }
            actives += qp.active.len();
            let scale = g.iter().fold(1.0f64, |m, v| m.max(v.abs()));
            worst_kkt = worst_kkt.max(res.iter().fold(0.0f64, |m, v| m.max(v.abs())) / scale);
            // no worse than clarabel's interior-point solution (whose point is feasible to its
            // 1e-6 tolerance, so its cost may be lower by about that)
            let mask = a.map(|v| v != 0.0);
            let mut ip = Qp::new(&mask, n, &[], 100);
            let mut y = vec![0.0; n];
            assert!(
                ip.solve(&h, &g, &a, &b, &mut y).0,
                "case {case}: clarabel failed"
            );
            let f = |z: &[f64]| -> f64 {
                (0..n)
                    .map(|i| z[i] * (0.5 * (0..n).map(|k| h[(i, k)] * z[k]).sum::<f64>() + g[i]))
                    .sum()
            };
            let (fx, fy) = (f(&x), f(&y));
            worst_gap = worst_gap.max((fx - fy) / (1.0 + fy.abs()));
        }
        assert!(
            actives > 200,
            "the cases bind rows ({actives} active in all)"
        );
        // measured: 1957 rows active over the 200 cases, stationarity 2.1e-14 of |g|, the
        // cost at most 4.2e-7 (relative) above clarabel's, whose point may violate rows by its
        // tolerance
        assert!(worst_kkt <= 1e-10, "stationarity residual {worst_kkt:.2e}");
        assert!(worst_gap <= 1e-6, "cost {worst_gap:.2e} above clarabel's");
    }

    #[test]
    fn rows_that_cannot_all_hold_are_refused() {
        // z₀ ≤ −1 and −z₀ ≤ −1 (z₀ ≥ 1), and a copy of the first row (linearly dependent)
        let n = 2;
        let h = DMatrix::identity(n, n);
        let g = [0.0, 0.0];
        let a = DMatrix::from_row_slice(3, 2, &[1.0, 0.0, 1.0, 0.0, -1.0, 0.0]);
        let b = [-1.0, -1.0, -1.0];
        let mut qp = DualQp::new(n, vec![(0, 1); 3]);
        let mut x = [0.0; 2];
        assert_eq!(
            qp.solve(&h, &g, &a, &b, &mut x),
            Err(DualFailure::Infeasible)
        );
        // the same rows made consistent (z₀ ≤ −1 twice, z₀ ≥ −3): the dependent copy is
        // no obstacle, and the answer is z₀ = −1
        let b = [-1.0, -1.0, 3.0];
        assert_eq!(qp.solve(&h, &g, &a, &b, &mut x), Ok(()));
        assert!((x[0] + 1.0).abs() < 1e-12 && x[1].abs() < 1e-12, "{x:?}");
        // and a Hessian that is not positive definite is refused
        let h = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, -1.0]);
        assert_eq!(
            qp.solve(&h, &g, &a, &b, &mut x),
            Err(DualFailure::NotConvex)
        );
    }
}
