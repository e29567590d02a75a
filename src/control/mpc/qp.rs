//! The clarabel glue: one persistent QP with fixed sparsity, set up at reset and updated in
//! place at every solve, its two-sided rows handed to clarabel split into equalities.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus, ZeroConeT,
};
use nalgebra::DMatrix;

/// One persistent clarabel QP: min ½ zᵀPz + qᵀz s.t. Az ≤ b, with fixed sparsity (P dense
/// upper triangle over the first `dense` variables, diagonal over the rest; A's pattern set at
/// construction), values copied in each solve.
///
/// Two-sided rows are handed to clarabel split: each pair (r, r + 1) with A_{r+1} = −A_r over
/// the dense variables (l ≤ a·z ≤ u, as a·z ≤ u and −a·z ≤ −l) becomes one equality row
/// a·z − y = 0 on a new variable y and the two rows ±y ≤ b. The problem and its solution are
/// the same; the KKT system clarabel factors every iteration has one dense row per pair
/// instead of two (the largest part of a tick's cost is that factorisation).
pub(super) struct Qp {
    /// The problem's variables (z; the split's y follow them in clarabel's problem).
    nz: usize,
    /// P's entries as (row, column) of the problem's dense P, in clarabel's CSC order.
    p_src: Vec<(usize, usize)>,
    /// A's entries from the problem's dense A: (index into clarabel's values, (row, column));
    /// the split's ±1 entries are set once, at construction.
    a_src: Vec<(usize, (usize, usize))>,
    /// Clarabel's equality rows, which come before the problem's rows.
    neq: usize,
    p: CscMatrix<f64>,
    a: CscMatrix<f64>,
    q: Vec<f64>,
    b: Vec<f64>,
    /// `None` if clarabel refused the set-up (every solve then fails: a flagged fallback).
    solver: Option<DefaultSolver<f64>>,
}

impl Qp {
    /// `mask[(r, c)]`: whether the problem's A has an entry at (r, c); P is dense over the
    /// first `dense` variables and diagonal over the rest; `pairs`: the upper rows r of the
    /// two-sided pairs (r, r + 1) to split, whose entries in the first `dense` columns are
    /// opposite.
    pub(super) fn new(mask: &DMatrix<bool>, dense: usize, pairs: &[usize], max_iter: u32) -> Self {
        let (rows, nz) = mask.shape();
        let neq = pairs.len();
        let (crows, cnz) = (rows + neq, nz + neq);
        let mut paired = vec![false; rows];
        for &r in pairs {
            paired[r] = true;
            paired[r + 1] = true;
        }
        // columns of A: the problem's (paired rows lose their dense entries to the equality
        // rows), then y_j: −1 in equality row j, ±1 in the pair's rows
        let mut colptr = Vec::with_capacity(cnz + 1);
        let mut rowval = Vec::new();
        let mut aval = Vec::new();
        let mut a_src = Vec::new();
        colptr.push(0);
        for c in 0..nz {
            for (j, &r) in pairs.iter().enumerate() {
                if c < dense && mask[(r, c)] {
                    a_src.push((rowval.len(), (r, c)));
                    rowval.push(j);
                    aval.push(0.0);
                }
            }
            for r in 0..rows {
                if mask[(r, c)] && (c >= dense || !paired[r]) {
                    a_src.push((rowval.len(), (r, c)));
                    rowval.push(neq + r);
                    aval.push(0.0);
                }
            }
            colptr.push(rowval.len());
        }
        for (j, &r) in pairs.iter().enumerate() {
            rowval.extend([j, neq + r, neq + r + 1]);
            aval.extend([-1.0, 1.0, -1.0]);
            colptr.push(rowval.len());
        }
        let a = CscMatrix::new(crows, cnz, colptr, rowval, aval);
        let mut pcol = Vec::with_capacity(cnz + 1);
        let mut prow = Vec::new();
        let mut p_src = Vec::new();
        pcol.push(0);
        for c in 0..cnz {
            if c < dense {
                prow.extend(0..=c);
                p_src.extend((0..=c).map(|r| (r, c)));
            } else if c < nz {
                prow.push(c);
                p_src.push((c, c));
            }
            pcol.push(prow.len());
        }
        // set up on a placeholder problem (P = I over the problem's variables, A's entries
        // from the problem zero, b = 1): the solver's structures are allocated here, at reset, and only updated
        // in place afterwards
        let pval = p_src
            .iter()
            .map(|&(r, c)| if r == c { 1.0 } else { 0.0 })
            .collect();
        let p = CscMatrix::new(cnz, cnz, pcol, prow, pval);
        let settings = DefaultSettingsBuilder::default()
            .verbose(false)
            .presolve_enable(false)
            .input_sparse_dropzeros(false)
            // the rows and variables are scaled by the capacities already; an equilibration
            // computed once on the placeholder would be kept for every later problem
            .equilibrate_enable(false)
            // a plan of forces to a part in 10⁶ of the capacity is as good as the model
            .tol_gap_abs(1e-6)
            .tol_gap_rel(1e-6)
            .tol_feas(1e-6)
            .iterative_refinement_enable(false)
            .max_iter(max_iter)
            .build()
            .expect("clarabel settings");
        let q = vec![0.0; cnz];
        let mut b = vec![1.0; crows];
        b[..neq].fill(0.0);
        let cones = vec![ZeroConeT(neq), NonnegativeConeT(rows)];
        let solver = DefaultSolver::new(&p, &q, &a, &b, &cones, settings).ok();
        Qp {
            nz,
            p_src,
            a_src,
            neq,
            p,
            a,
            q,
            b,
            solver,
        }
    }

    /// Copies P (upper triangle of `pd`), q, A (its pattern's entries of `ad`) and b, and
    /// solves; the solution is in `x` when the status is returned as solved.
    pub(super) fn solve(
        &mut self,
        pd: &DMatrix<f64>,
        q: &[f64],
        ad: &DMatrix<f64>,
        b: &[f64],
        x: &mut [f64],
    ) -> (bool, u32) {
        for (v, &(r, c)) in self.p.nzval.iter_mut().zip(&self.p_src) {
            *v = pd[(r, c)];
        }
        for &(k, (r, c)) in &self.a_src {
            self.a.nzval[k] = ad[(r, c)];
        }
        self.q[..self.nz].copy_from_slice(q);
        self.b[self.neq..].copy_from_slice(b);
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        if !(finite(&self.p.nzval) && finite(&self.a.nzval) && finite(&self.q) && finite(&self.b)) {
            return (false, 0);
        }
        let Some(solver) = self.solver.as_mut() else {
            return (false, 0);
        };
        let ok = solver.update_P(&self.p.nzval).is_ok()
            && solver.update_q(&self.q).is_ok()
            && solver.update_A(&self.a.nzval).is_ok()
            && solver.update_b(&self.b).is_ok();
        if !ok {
            return (false, 0);
        }
        solver.solve();
        let st = solver.solution.status;
        let ok = matches!(st, SolverStatus::Solved | SolverStatus::AlmostSolved)
            && solver.solution.x.iter().all(|v| v.is_finite());
        if ok {
            x.copy_from_slice(&solver.solution.x[..x.len()]);
        }
        (ok, solver.solution.iterations)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_two_sided_row_split_for_clarabel_is_the_same_qp() {
        // min ½ zᵀPz + qᵀz over 4 variables with two two-sided dense rows (each as a pair of
        // opposite rows) and a bound on z₀; q pulls z against the upper side of the first row
        let nz = 4;
        let mut pd = DMatrix::<f64>::identity(nz, nz) * 2.0;
        pd[(0, 1)] = 0.5;
        pd[(1, 0)] = 0.5;
        pd[(2, 3)] = -0.3;
        pd[(3, 2)] = -0.3;
        let q = [-3.0, -2.0, 1.0, -0.5];
        let a1 = [1.0, 1.0, 0.5, 0.0];
        let a2 = [0.0, -1.0, 1.0, 2.0];
        let mut ad = DMatrix::<f64>::zeros(5, nz);
        for c in 0..nz {
            ad[(0, c)] = a1[c];
            ad[(1, c)] = -a1[c];
            ad[(2, c)] = a2[c];
            ad[(3, c)] = -a2[c];
        }
        ad[(4, 0)] = 1.0;
        // 0.2 ≤ a1·z ≤ 1, −0.5 ≤ a2·z ≤ 0.4, z₀ ≤ 0.8
        let b = [1.0, -0.2, 0.4, 0.5, 0.8];
        let mask = ad.map(|v| v != 0.0);
        let mut whole = Qp::new(&mask, nz, &[], 50);
        let mut split = Qp::new(&mask, nz, &[0, 2], 50);
        let (mut xw, mut xs) = ([0.0; 4], [0.0; 4]);
        assert!(whole.solve(&pd, &q, &ad, &b, &mut xw).0);
        assert!(split.solve(&pd, &q, &ad, &b, &mut xs).0);
        let a1z: f64 = a1.iter().zip(&xs).map(|(a, x)| a * x).sum();
        assert!(
            (a1z - 1.0).abs() < 1e-6,
            "the upper side binds: a1·z = {a1z}"
        );
        for (w, s) in xw.iter().zip(&xs) {
            assert!((w - s).abs() < 1e-6, "{xw:?} against {xs:?}");
        }
    }
}
