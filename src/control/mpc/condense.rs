//! The condensed QP from the linearisation: the prediction's sensitivities G_k to the plan's
//! changes, the costs (tracking, formation, inputs), the thrust boxes and the cable rows
//! (tension, and each vehicle's angle to its cable), the hull-gap rows (`gap`), and the soft
//! problem's penalised slacks.

use nalgebra::{DMatrix, DVector};

use super::predict::gemm_into;
use super::{Params, Work};
use crate::control::geometric::formation_turn;
use crate::control::wrap_angle;

/// Accumulates quadratic residual costs w (r̄ + c·G_k z)² into the condensed QP, where c picks
/// state entry `a` minus (optionally) entry `b`.
struct Residuals<'a> {
    cols: usize,
    g: &'a DMatrix<f64>,
    row: &'a mut DVector<f64>,
    hess: &'a mut DMatrix<f64>,
    grad: &'a mut [f64],
}

impl Residuals<'_> {
    fn add(&mut self, w: f64, res: f64, a: usize, b: Option<usize>) {
        if w == 0.0 {
            return;
        }
        let cols = self.cols;
        for c in 0..cols {
            self.row[c] = self.g[(a, c)] - b.map_or(0.0, |b| self.g[(b, c)]);
        }
        // the upper triangle only (mirrored once the tracking costs are in), skipping the
        // row's zeros
        let n = self.hess.nrows();
        let rv = self.row.as_slice();
        let hs = self.hess.as_mut_slice();
        for c in 0..cols {
            let f = 2.0 * w * rv[c];
            if f != 0.0 {
                for (h, x) in hs[c * n..c * n + c + 1].iter_mut().zip(&rv[..c + 1]) {
                    *h += f * x;
                }
            }
            self.grad[c] += 2.0 * w * res * rv[c];
        }
    }
}

impl Work {
    /// The condensed QP (G_k, cost, constraints) from the linearisation.
    pub(super) fn condense(&mut self, p: &Params) {
        let l = self.layout();
        let (ns, nx, nv) = (l.ns(), l.nx(), l.nv);
        let m = 2 * nv;
        let hz = p.horizon;
        // G_{k+1} = A_k G_k + B_k E_k, A_k = [[A_s, B_w(1−β)], [0, 1−α]], B_k = [[B_w β], [α]] S
        for k in 0..hz {
            self.a_full.fill(0.0);
            self.b_full.fill(0.0);
            self.a_full
                .view_mut((0, 0), (ns, ns))
                .copy_from(&self.as_[k]);
            for c in 0..m {
                let vc = self.veh[c / 2];
                let sc = self.scale[c];
                for r in 0..ns {
                    let b = self.bw[k][(r, c)];
                    self.a_full[(r, ns + c)] = b * (1.0 - vc.beta);
                    self.b_full[(r, c)] = b * vc.beta * sc;
                }
                self.a_full[(ns + c, ns + c)] = 1.0 - vc.alpha;
                self.b_full[(ns + c, c)] = vc.alpha * sc;
            }
            let (head, tail) = self.g.split_at_mut(k + 1);
            let gk = &head[k];
            let gn = &mut tail[0];
            // G_k's columns past step k − 1's block are zero; step k's inputs are block b(k)'s
            let b = k / self.hold;
            gemm_into(gn, 1.0, &self.a_full, gk, 0.0, (b + 1) * m);
            let mut gb = gn.view_mut((0, b * m), (nx, m));
            gb += &self.b_full;
        }

        self.hess.fill(0.0);
        self.grad.fill(0.0);
        // tracking cost at steps 1..=H: w (r̄ + c·G_k z)²
        for k in 1..=hz {
            let wk = if k == hz { p.terminal } else { 1.0 };
            let x = &self.xbar[k * nx..(k + 1) * nx];
            let r = self.refs[k];
            let th_r = r.heading;
            let mut acc = Residuals {
                cols: ((k - 1) / self.hold + 1) * m,
                g: &self.g[k],
                row: &mut self.row,
                hess: &mut self.hess,
                grad: &mut self.grad,
            };
            acc.add(wk * p.q_position, x[0] - r.position.x, 0, None);
            acc.add(wk * p.q_position, x[1] - r.position.y, 1, None);
            acc.add(wk * p.q_heading, wrap_angle(x[2] - th_r), 2, None);
            acc.add(wk * p.q_speed, x[l.v()] - r.speed, l.v(), None);
            acc.add(wk * p.q_yaw_rate, x[l.w()] - r.turn_rate, l.w(), None);
            for i in 0..nv {
                let len = self.pred.model.vehicles[i].cable_length;
                let star = self.phi_star[i] + formation_turn(p.formation_turn, len, &r).0;
                let phi = wrap_angle(x[l.psi(i)] - x[2] - star);
                acc.add(wk * p.q_formation, phi, l.psi(i), Some(2));
                let eps = wrap_angle(x[l.th(i)] - x[l.psi(i)]);
                acc.add(wk * p.q_align, eps, l.th(i), Some(l.psi(i)));
                acc.add(
                    wk * p.q_vehicle_yaw_rate,
                    x[l.wi(i)] - r.turn_rate,
                    l.wi(i),
                    None,
                );
            }
        }
        let nz = self.hess.nrows();
        for c in 0..nz {
            for r in c + 1..nz {
                self.hess[(r, c)] = self.hess[(c, r)];
            }
        }
        // input cost in capacity units, per step k with its block's z_b(k):
        // r_rate (d̄_k + z_b(k) − z_b(k−1))² + (r_effort (ū_k/S + z_b(k))² + r_step z_b(k)²)
        let blk = |k: usize| k / self.hold;
        for k in 0..hz {
            for c in 0..m {
                let sc = self.scale[c];
                let (j, ju) = (blk(k) * m + c, k * m + c);
                let prev = if k == 0 {
                    self.last_cmd[c]
                } else {
                    self.ubar[ju - m]
                };
                let d = (self.ubar[ju] - prev) / sc;
                if k == 0 || blk(k) != blk(k - 1) {
                    self.hess[(j, j)] += 2.0 * p.r_rate;
                    self.grad[j] += 2.0 * p.r_rate * d;
                    if k > 0 {
                        let jp = blk(k - 1) * m + c;
                        self.hess[(jp, jp)] += 2.0 * p.r_rate;
                        self.hess[(j, jp)] -= 2.0 * p.r_rate;
                        self.hess[(jp, j)] -= 2.0 * p.r_rate;
                        self.grad[jp] -= 2.0 * p.r_rate * d;
                    }
                }
                self.hess[(j, j)] += 2.0 * (p.r_effort + p.r_step);
                self.grad[j] += 2.0 * p.r_effort * self.ubar[ju] / sc;
            }
        }
        // thrust boxes: lo ≤ ½ f ± τ/sep ≤ hi, rows normalised by the capacity
        self.amat.fill(0.0);
        let at = self.at;
        for k in 0..hz {
            for i in 0..nv {
                let vc = self.veh[i];
                let cap = 0.5 * vc.f_scale;
                let f = self.ubar[k * m + 2 * i];
                let tq = self.ubar[k * m + 2 * i + 1];
                let col = blk(k) * m + 2 * i;
                for (s, sign) in [(0usize, -1.0), (1, 1.0)] {
                    let tbar = 0.5 * f + sign * tq / vc.sep;
                    let cf = 0.5 * vc.f_scale / cap;
                    let ct = sign * vc.tau_scale / vc.sep / cap;
                    let row = at.thrust(k, i) + 2 * s;
                    self.amat[(row, col)] = cf;
                    self.amat[(row, col + 1)] = ct;
                    self.bvec[row] = (vc.hi - tbar) / cap;
                    self.amat[(row + 1, col)] = -cf;
                    self.amat[(row + 1, col + 1)] = -ct;
                    self.bvec[row + 1] = (tbar - vc.lo) / cap;
                }
            }
        }
        // tensions at each step's start under its mean wrench:
        // δT = T_s δs_k + T_w ((1−β) δF_k + β S z_k), rows normalised by t_max
        for k in 0..hz {
            let g = &self.g[k];
            let cols = (blk(k) + 1) * m;
            // per column c of G_k: δT = T_s G_k[..ns, c] + T_w (1−β) G_k[ns.., c] (+ the
            // step's own inputs), summed over the Jacobians' contiguous columns
            let (ts, tw) = (self.ts[k].as_slice(), self.tw[k].as_slice());
            for c in 0..cols {
                let gc = &g.as_slice()[c * nx..(c + 1) * nx];
                let v = &mut self.t_col[..nv];
                v.fill(0.0);
                for (j, &gj) in gc[..ns].iter().enumerate() {
                    if gj != 0.0 {
                        for (vi, t) in v.iter_mut().zip(&ts[j * nv..(j + 1) * nv]) {
                            *vi += t * gj;
                        }
                    }
                }
                for cc in 0..m {
                    let gj = (1.0 - self.veh[cc / 2].beta) * gc[ns + cc];
                    if gj != 0.0 {
                        for (vi, t) in v.iter_mut().zip(&tw[cc * nv..(cc + 1) * nv]) {
                            *vi += t * gj;
                        }
                    }
                }
                if c >= blk(k) * m {
                    let cc = c - blk(k) * m;
                    let f = self.veh[cc / 2].beta * self.scale[cc];
                    for (vi, t) in v.iter_mut().zip(&tw[cc * nv..(cc + 1) * nv]) {
                        *vi += t * f;
                    }
                }
                for (i, &vi) in v.iter().enumerate() {
                    let row = at.cable(k, i);
                    self.amat[(row, c)] = vi / p.t_max;
                    self.amat[(row + 1, c)] = -vi / p.t_max;
                }
            }
            for i in 0..nv {
                let tb = self.tbar[k * nv + i];
                let row = at.cable(k, i);
                self.bvec[row] = (p.t_max - tb) / p.t_max;
                self.bvec[row + 1] = (tb - p.t_min) / p.t_max;
                // |ε_i| ≤ ε_max at the step's end: a vehicle across its cable is the model's
                // singularity (b_i = 0), which no prediction can pass
                let gn = &self.g[k + 1];
                let (a, b) = (l.th(i), l.psi(i));
                for c in 0..cols {
                    let v = (gn[(a, c)] - gn[(b, c)]) / p.eps_max;
                    self.amat[(row + 2, c)] = v;
                    self.amat[(row + 3, c)] = -v;
                }
                let x = &self.xbar[(k + 1) * nx..];
                let eps = wrap_angle(x[a] - x[b]);
                self.bvec[row + 2] = (p.eps_max - eps) / p.eps_max;
                self.bvec[row + 3] = (p.eps_max + eps) / p.eps_max;
            }
        }
        if !self.neighbours.is_empty() {
            let hold = self.hold;
            self.gap_rows(at.gap(0, 0), p.clearance, |k| (k / hold + 1) * m);
        }
    }

    /// The soft problem from the hard one: slacks σ ≥ 0 on each cable's rows, penalised.
    pub(super) fn soften(&mut self, p: &Params) {
        let nv = self.pred.n;
        let hz = p.horizon;
        let nz = self.z.len();
        let nt = nv * hz;
        let rows = self.at.hard();
        self.hess_s.fill(0.0);
        self.hess_s.view_mut((0, 0), (nz, nz)).copy_from(&self.hess);
        self.grad_s[..nz].copy_from_slice(&self.grad);
        self.amat_s.fill(0.0);
        self.amat_s
            .view_mut((0, 0), (rows, nz))
            .copy_from(&self.amat);
        self.bvec_s[..rows].copy_from_slice(&self.bvec);
        for j in 0..nt {
            self.hess_s[(nz + j, nz + j)] = 1e-3 * p.soft_penalty;
            self.grad_s[nz + j] = p.soft_penalty;
            self.amat_s[(rows + j, nz + j)] = -1.0;
            self.bvec_s[rows + j] = 0.0;
        }
        for (row, j) in self.at.slackened(&self.neighbours) {
            self.amat_s[(row, nz + j)] = -1.0;
        }
    }
}

#[cfg(test)]
mod tests {
    //! The condensed prediction is the linearisation of the model's rollout: for a small change
    //! of the plan, G_k z matches the nonlinear rollout's change of the state to first order.
    use super::super::Mpc;
    use super::*;
    use crate::control::Controller;
    use crate::world::{load_world, PlantInfo};

    fn paper() -> (Params, PlantInfo) {
        let w = load_world(
            concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/paper_tank.toml").as_ref(),
            &[],
        )
        .expect("paper tank");
        (Params::default(), PlantInfo::from_world(&w))
    }

    #[test]
    fn the_condensed_prediction_is_the_rollouts_linearisation() {
        let (mut p, plant) = paper();
        // the frozen Jacobians' error grows with the step: pinned at 8 × 0.25 s, where it was
        // measured (at the default 7 × 2/7 s it is 9.6 %)
        p.horizon = 8;
        p.step = 0.25;
        let mut c = Mpc::new(p.clone()).expect("params");
        c.reset(&plant, 1).expect("reset");
        let w = c.work.as_deref_mut().expect("work");
        let l = w.layout();
        let (ns, nx, nv) = (l.ns(), l.nx(), l.nv);
        let m = 2 * nv;
        let hz = p.horizon;
        // a towing state: the load moving at 5 cm/s, the formation at ±30°, a nominal pull
        let th = 0.3;
        w.s0.fill(0.0);
        w.s0[2] = th;
        for i in 0..nv {
            let a = th + if i == 0 { 0.5 } else { -0.5 };
            w.s0[l.psi(i)] = a;
            w.s0[l.th(i)] = a + 0.05;
        }
        w.s0[l.v()] = 0.05;
        for k in 0..hz {
            for i in 0..nv {
                w.ubar[k * m + 2 * i] = 0.006;
                w.ubar[k * m + 2 * i + 1] = 1e-5 * (k as f64 - 3.0);
            }
        }
        let applied: Vec<f64> = (0..m)
            .map(|c| if c % 2 == 0 { 0.005 } else { 0.0 })
            .collect();
        assert!(w.linearise(p.step, hz, &applied));
        w.condense(&p);
        let base = w.xbar.clone();
        // z: a small change of every input (capacity units)
        let z: Vec<f64> = (0..w.z.len())
            .map(|j| 1e-3 * (((j * 7919) % 13) as f64 / 6.0 - 1.0))
            .collect();
        let gz: Vec<DVector<f64>> =
            w.g.iter()
                .map(|g| g * DVector::from_column_slice(&z))
                .collect();
        w.step_plan(&z);
        assert!(w.linearise(p.step, hz, &applied));
        let mut worst: f64 = 0.0;
        let mut size: f64 = 0.0;
        for k in 1..=hz {
            for j in 0..ns {
                let d = w.xbar[k * nx + j] - base[k * nx + j];
                worst = worst.max((d - gz[k][j]).abs());
                size = size.max(d.abs());
            }
        }
        // measured: the first-order prediction is off by 7.4 % of the change (the Jacobians are
        // frozen at each 0.25 s step's start, and second order in z)
        assert!(size > 1e-4, "the change is visible ({size:.2e})");
        assert!(
            worst <= 0.08 * size,
            "prediction off by {worst:.2e} for a change of {size:.2e}"
        );
    }
}
