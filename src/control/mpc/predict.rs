//! The prediction: the reduced model in minimal coordinates ([`Predictor`]: its rate and one
//! RK4 step), the index layout of its state, the per-vehicle constants of the thrusters' lag
//! and of the plan's scale, and the linearisation of the nominal rollout along the plan (each
//! step's Jacobians by forward differences and the RK4 polynomial of the frozen linearisation).

use nalgebra::{DMatrix, DVector, Vector2};

use super::Work;
use crate::control::{wrap_angle, BodyMeasurement};
use crate::geometry::{n, u, CableTerms, TowModel};

/// Per-vehicle constants of the prediction.
#[derive(Debug, Clone, Copy)]
pub(super) struct VehicleConst {
    /// Lag update over one step, α = 1 − e^(−δ/lag), and the step's mean weight on the new set
    /// point, β = 1 − (lag/δ) α (both 1 without lag).
    pub(super) alpha: f64,
    pub(super) beta: f64,
    /// Scale of the plan variables: surge capacity 2·max|thrust|, torque capacity max|thrust|·sep.
    pub(super) f_scale: f64,
    pub(super) tau_scale: f64,
    /// Thruster set-point box (N), shrunk by the margin, and the separation (m).
    pub(super) lo: f64,
    pub(super) hi: f64,
    pub(super) sep: f64,
}

/// The reduced model in minimal coordinates, with scratch space (no allocation after reset).
pub(super) struct Predictor {
    pub(super) model: TowModel,
    pub(super) n: usize,
    q: DVector<f64>,
    nu: DVector<f64>,
    nu_dot: DVector<f64>,
    inputs: Vec<(f64, f64)>,
    /// The cable terms and the wrench-free rates at the state of the last `set_state`.
    terms: Vec<CableTerms>,
    kin: Vec<f64>,
    k: [Vec<f64>; 4],
    tmp: Vec<f64>,
    t_stage: Vec<f64>,
}

impl Predictor {
    pub(super) fn new(model: TowModel) -> Self {
        let n = model.n();
        let ns = 5 + 3 * n;
        Predictor {
            q: DVector::zeros(model.dim_q()),
            nu: DVector::zeros(model.dim_nu()),
            nu_dot: DVector::zeros(model.dim_nu()),
            inputs: vec![(0.0, 0.0); n],
            terms: vec![CableTerms::default(); n],
            kin: vec![0.0; ns],
            k: std::array::from_fn(|_| vec![0.0; ns]),
            tmp: vec![0.0; ns],
            t_stage: vec![0.0; n],
            model,
            n,
        }
    }

    fn ns(&self) -> usize {
        5 + 3 * self.n
    }

    /// ṡ and the tensions at s under the wrenches w = (f_1, τ_1, …).
    fn deriv(&mut self, s: &[f64], w: &[f64], ds: &mut [f64], tension: &mut [f64]) {
        self.set_state(s);
        self.rates(w, ds, tension);
    }

    /// The chart's coordinates, the cable terms and the rates that do not depend on the
    /// wrenches (the poses' and the cable angles') at s, for [`Self::rates`].
    fn set_state(&mut self, s: &[f64]) {
        let nv = self.n;
        let m = &self.model;
        let th = s[2];
        let (uth, nth) = (u(th), n(th));
        let pa = Vector2::new(s[0], s[1]) + m.tow_offset * uth;
        self.q[0] = s[0];
        self.q[1] = s[1];
        self.q[2] = th;
        self.nu[0] = s[3 + 2 * nv];
        self.nu[1] = s[4 + 2 * nv];
        for i in 0..nv {
            let veh = &m.vehicles[i];
            let thi = s[3 + nv + i];
            let p = pa + veh.cable_length * u(s[3 + i]) - veh.hitch * u(thi);
            self.q[3 + 3 * i] = p.x;
            self.q[4 + 3 * i] = p.y;
            self.q[5 + 3 * i] = thi;
            self.nu[2 + i] = s[5 + 2 * nv + i];
        }
        let (v, om) = (self.nu[0], self.nu[1]);
        let ds = &mut self.kin;
        for i in 0..nv {
            let veh = &m.vehicles[i];
            let t = m.cable_terms(&self.q, &self.nu, i);
            let thi = s[3 + nv + i];
            let wi = self.nu[2 + i];
            // ṙ_i = v_i u_i + h_i ω_i n_i − v u − d ω n, turning the cable at n(ψ_i)·ṙ_i / l_i
            let rdot = t.v_i * u(thi) + veh.hitch * wi * n(thi) - v * uth - m.tow_offset * om * nth;
            ds[3 + i] = n(s[3 + i]).dot(&rdot) / veh.cable_length;
            ds[3 + nv + i] = wi;
            self.terms[i] = t;
        }
        ds[0] = v * th.cos();
        ds[1] = v * th.sin();
        ds[2] = om;
    }

    /// ṡ and the tensions under the wrenches w at the state of the last [`Self::set_state`].
    fn rates(&mut self, w: &[f64], ds: &mut [f64], tension: &mut [f64]) {
        let nv = self.n;
        for i in 0..nv {
            self.inputs[i] = (w[2 * i], w[2 * i + 1]);
        }
        self.model.reduced_dynamics_from(
            &self.terms,
            &self.nu,
            &self.inputs,
            &mut self.nu_dot,
            tension,
        );
        ds[..3 + 2 * nv].copy_from_slice(&self.kin[..3 + 2 * nv]);
        for i in 0..nv {
            ds[5 + 2 * nv + i] = self.nu_dot[2 + i];
        }
        ds[3 + 2 * nv] = self.nu_dot[0];
        ds[4 + 2 * nv] = self.nu_dot[1];
    }

    /// One RK4 step of `h` from s under the held wrenches w; the tensions at the step's start
    /// (its rate there is left in `start_rate`).
    fn step(&mut self, s: &[f64], w: &[f64], h: f64, out: &mut [f64], tension: &mut [f64]) {
        let ns = self.ns();
        let mut k = std::mem::take(&mut self.k);
        let mut tmp = std::mem::take(&mut self.tmp);
        let mut ts = std::mem::take(&mut self.t_stage);
        self.deriv(s, w, &mut k[0], tension);
        for j in 0..ns {
            tmp[j] = s[j] + 0.5 * h * k[0][j];
        }
        self.deriv(&tmp, w, &mut k[1], &mut ts);
        for j in 0..ns {
            tmp[j] = s[j] + 0.5 * h * k[1][j];
        }
        self.deriv(&tmp, w, &mut k[2], &mut ts);
        for j in 0..ns {
            tmp[j] = s[j] + h * k[2][j];
        }
        self.deriv(&tmp, w, &mut k[3], &mut ts);
        for j in 0..ns {
            out[j] = s[j] + h / 6.0 * (k[0][j] + 2.0 * k[1][j] + 2.0 * k[2][j] + k[3][j]);
        }
        self.k = k;
        self.tmp = tmp;
        self.t_stage = ts;
    }

    /// ṡ at the start of the last `step`.
    fn start_rate(&self) -> &[f64] {
        &self.k[0]
    }
}

/// Index helpers for s = (x, y, θ, ψ_i, θ_i, v, ω, ω_i).
#[derive(Clone, Copy)]
pub(super) struct Layout {
    pub(super) nv: usize,
}

impl Layout {
    pub(super) fn psi(self, i: usize) -> usize {
        3 + i
    }
    pub(super) fn th(self, i: usize) -> usize {
        3 + self.nv + i
    }
    pub(super) fn v(self) -> usize {
        3 + 2 * self.nv
    }
    pub(super) fn w(self) -> usize {
        4 + 2 * self.nv
    }
    pub(super) fn wi(self, i: usize) -> usize {
        5 + 2 * self.nv + i
    }
    pub(super) fn ns(self) -> usize {
        5 + 3 * self.nv
    }
    pub(super) fn nx(self) -> usize {
        self.ns() + 2 * self.nv
    }
}

/// c ← α a b + β c over c's first `cols` columns (the rest set to 0 when β = 0), column by
/// column as sums of a's columns, skipping b's zeros (A_full and G_k are mostly zeros): nalgebra's
/// gemm hands these sizes to matrixmultiply, whose packing buffers are allocated on every call.
pub(super) fn gemm_into(
    c: &mut DMatrix<f64>,
    alpha: f64,
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    beta: f64,
    cols: usize,
) {
    let (rows, inner) = a.shape();
    let cols_all = c.ncols();
    let asl = a.as_slice();
    for j in 0..cols_all {
        let cj = &mut c.as_mut_slice()[j * rows..(j + 1) * rows];
        if j >= cols {
            if beta == 0.0 {
                cj.fill(0.0);
            }
            continue;
        }
        if beta == 0.0 {
            cj.fill(0.0);
        } else if beta != 1.0 {
            cj.iter_mut().for_each(|v| *v *= beta);
        }
        for k in 0..inner {
            let f = alpha * b[(k, j)];
            if f != 0.0 {
                for (v, x) in cj.iter_mut().zip(&asl[k * rows..(k + 1) * rows]) {
                    *v += f * x;
                }
            }
        }
    }
}

/// Finite-difference step for state entry j: 1e-7 m or rad for the poses, 1e-8 m/s or rad/s
/// for the velocities.
fn fd_state(l: Layout, j: usize) -> f64 {
    if j < l.v() {
        1e-7
    } else {
        1e-8
    }
}

impl Work {
    pub(super) fn layout(&self) -> Layout {
        Layout { nv: self.pred.n }
    }

    /// The measured state in minimal coordinates (velocities through the water `c`).
    pub(super) fn measure(&mut self, load: &BodyMeasurement, c: Vector2<f64>) {
        let l = self.layout();
        let m = &self.pred.model;
        let th = load.heading;
        let s = &mut self.s0;
        s[0] = load.position.x;
        s[1] = load.position.y;
        s[2] = th;
        s[l.v()] = (load.velocity - c).dot(&u(th));
        s[l.w()] = load.yaw_rate;
        let pa = load.position + m.tow_offset * u(th);
        for (i, mi) in self.meas.iter().enumerate() {
            let r = mi.position + m.vehicles[i].hitch * u(mi.heading) - pa;
            let psi = th + wrap_angle(r.y.atan2(r.x) - th);
            s[l.psi(i)] = psi;
            s[l.th(i)] = psi + wrap_angle(mi.heading - psi);
            s[l.wi(i)] = mi.yaw_rate;
        }
    }

    /// Rolls the nominal out from s0 and the applied wrenches, and linearises every step.
    /// False when the model breaks down (non-finite values).
    pub(super) fn linearise(&mut self, step: f64, hz: usize, applied: &[f64]) -> bool {
        let l = self.layout();
        let (ns, nx, nv) = (l.ns(), l.nx(), l.nv);
        let m = 2 * nv;
        self.xbar[..ns].copy_from_slice(&self.s0);
        self.xbar[ns..nx].copy_from_slice(applied);
        for k in 0..hz {
            let (cur, next) = self.xbar.split_at_mut((k + 1) * nx);
            let x = &cur[k * nx..];
            for c in 0..m {
                let vc = self.veh[c / 2];
                let f = x[ns + c];
                let uu = self.ubar[k * m + c];
                self.w_nom[c] = f + vc.beta * (uu - f);
                next[ns + c] = f + vc.alpha * (uu - f);
            }
            let tb = &mut self.tbar[k * nv..(k + 1) * nv];
            self.pred
                .step(&x[..ns], &self.w_nom, step, &mut next[..ns], tb);
            // the step's Jacobians: the continuous ones at its start by forward differences,
            // then the RK4 polynomial of the frozen linearisation (M = δ A_c):
            // A = I + M Q, B = δ Q B_c, Q = I + M/2 (I + M/3 (I + M/4)) (one model evaluation per
            // column instead of one RK4 step). The model is invariant under translation: the
            // columns of x and y are zero, and so is their effect on the tensions.
            self.ds_nom.copy_from_slice(self.pred.start_rate());
            self.ac.fill(0.0);
            for i in 0..nv {
                self.ts[k][(i, 0)] = 0.0;
                self.ts[k][(i, 1)] = 0.0;
            }
            for j in 2..ns {
                let e = fd_state(l, j);
                self.s_pert.copy_from_slice(&x[..ns]);
                self.s_pert[j] += e;
                self.pred.deriv(
                    &self.s_pert,
                    &self.w_nom,
                    &mut self.ds_pert,
                    &mut self.t_pert,
                );
                for r in 0..ns {
                    self.ac[(r, j)] = (self.ds_pert[r] - self.ds_nom[r]) / e;
                }
                for (i, t) in tb.iter().enumerate() {
                    self.ts[k][(i, j)] = (self.t_pert[i] - t) / e;
                }
            }
            // the input columns at the step's start: its geometry evaluated once
            self.pred.set_state(&x[..ns]);
            for c in 0..m {
                let e = 1e-6 * self.scale[c];
                self.w_pert.copy_from_slice(&self.w_nom);
                self.w_pert[c] += e;
                self.pred
                    .rates(&self.w_pert, &mut self.ds_pert, &mut self.t_pert);
                for r in 0..ns {
                    self.bc[(r, c)] = (self.ds_pert[r] - self.ds_nom[r]) / e;
                }
                for (i, t) in tb.iter().enumerate() {
                    self.tw[k][(i, c)] = (self.t_pert[i] - t) / e;
                }
            }
            self.ac *= step;
            self.poly.fill_with_identity();
            for d in [4.0, 3.0, 2.0] {
                self.tmpm.copy_from(&self.poly);
                self.poly.fill_with_identity();
                gemm_into(
                    &mut self.poly,
                    1.0 / d,
                    &self.ac,
                    &self.tmpm,
                    1.0,
                    usize::MAX,
                );
            }
            self.as_[k].fill_with_identity();
            gemm_into(&mut self.as_[k], 1.0, &self.ac, &self.poly, 1.0, usize::MAX);
            gemm_into(&mut self.bw[k], step, &self.poly, &self.bc, 0.0, usize::MAX);
        }
        self.xbar.iter().all(|v| v.is_finite())
            && self.tbar.iter().all(|v| v.is_finite())
            && self.as_.iter().all(|a| a.iter().all(|v| v.is_finite()))
            && self.bw.iter().all(|a| a.iter().all(|v| v.is_finite()))
            && self.ts.iter().all(|a| a.iter().all(|v| v.is_finite()))
            && self.tw.iter().all(|a| a.iter().all(|v| v.is_finite()))
    }
}
