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

impl VehicleConst {
    /// The wrench (f, τ) with each thruster's set point clamped into the box.
    pub(super) fn in_box(&self, f: f64, tq: f64) -> crate::control::Wrench {
        let l = (0.5 * f - tq / self.sep).clamp(self.lo, self.hi);
        let r = (0.5 * f + tq / self.sep).clamp(self.lo, self.hi);
        crate::control::Wrench {
            force: l + r,
            torque: 0.5 * (r - l) * self.sep,
        }
    }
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

    /// `n` RK4 steps of `h` from s under the held wrenches w, the first from its rate at s
    /// (`rate0`, already evaluated), into `out` (the state between the steps).
    fn advance(&mut self, s: &[f64], rate0: &[f64], w: &[f64], h: f64, n: usize, out: &mut [f64]) {
        let ns = self.ns();
        let mut k = std::mem::take(&mut self.k);
        let mut tmp = std::mem::take(&mut self.tmp);
        let mut ts = std::mem::take(&mut self.t_stage);
        let y = out;
        y.copy_from_slice(s);
        for j in 0..n {
            if j == 0 {
                k[0].copy_from_slice(rate0);
            } else {
                self.deriv(y, w, &mut k[0], &mut ts);
            }
            for i in 0..ns {
                tmp[i] = y[i] + 0.5 * h * k[0][i];
            }
            self.deriv(&tmp, w, &mut k[1], &mut ts);
            for i in 0..ns {
                tmp[i] = y[i] + 0.5 * h * k[1][i];
            }
            self.deriv(&tmp, w, &mut k[2], &mut ts);
            for i in 0..ns {
                tmp[i] = y[i] + h * k[2][i];
            }
            self.deriv(&tmp, w, &mut k[3], &mut ts);
            for i in 0..ns {
                y[i] += h / 6.0 * (k[0][i] + 2.0 * k[1][i] + 2.0 * k[2][i] + k[3][i]);
            }
        }
        self.k = k;
        self.tmp = tmp;
        self.t_stage = ts;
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

/// RK4 steps per prediction step of `step` under the continuous Jacobian `ac`: enough that
/// ρ(A_c)·h ≤ [`MAX_RATE_STEP`]. A_c's columns of x and y are zero (the model is invariant under
/// translation), so its spectrum is two zeros and that of the block without them, Y; ρ(Y) is
/// bounded above by ‖Y³²‖_F^(1/32) (five squarings, each scaled to a unit largest entry; `p`,
/// `q` scratch of Y's size), which exceeds it by at most the 32nd root of Y's departure from
/// normality. 1 on 567 of the paper tank's 571 logged ticks (its fastest mode, 3.4 rad/s at
/// its start, gives ρ δ ≈ 1), 2 on the others.
fn substeps(ac: &DMatrix<f64>, step: f64, p: &mut DMatrix<f64>, q: &mut DMatrix<f64>) -> usize {
    let n = p.nrows();
    p.copy_from(&ac.view((ac.nrows() - n, ac.ncols() - n), (n, n)));
    let s0 = p.amax();
    if !(s0.is_finite() && s0 > 0.0) {
        return 1;
    }
    *p /= s0;
    // Y_j = Y_{j-1}² = c_j P_j with P_j = P_{j-1}² / s_j, so ln c_j = 2 ln c_{j-1} + ln s_j
    let mut log_c = s0.ln();
    for _ in 0..SQUARINGS {
        gemm_into(q, 1.0, p, p, 0.0, usize::MAX);
        let sj = q.amax();
        if !(sj.is_finite() && sj > 0.0) {
            // nilpotent to this power: every mode at rest
            return 1;
        }
        p.copy_from(q);
        *p /= sj;
        log_c = 2.0 * log_c + sj.ln();
    }
    let rho = ((log_c + p.norm().ln()) / f64::from(1u32 << SQUARINGS)).exp();
    let k = (rho * step / MAX_RATE_STEP).ceil();
    if k.is_finite() {
        (k as usize).clamp(1, MAX_SUBSTEPS)
    } else {
        1
    }
}

/// Squarings in [`substeps`]' bound on the spectral radius.
const SQUARINGS: u32 = 5;

/// The largest |λ| h an RK4 step of the prediction takes (its stability bound is 2.8 on the
/// imaginary axis, 2.8 on the real one; at 1.5 an oscillation keeps 94 % of its amplitude a
/// step, its phase within 1.4 %).
const MAX_RATE_STEP: f64 = 1.5;

/// Most RK4 steps in one prediction step.
const MAX_SUBSTEPS: usize = 64;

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
            // the step's Jacobians: the continuous ones at its start by forward differences,
            // then the RK4 polynomial of the frozen linearisation over each of the step's
            // `substeps` parts of h = δ/n (M = h A_c): A₁ = I + M Q, B₁ = h Q B_c,
            // Q = I + M/2 (I + M/3 (I + M/4)) (one model evaluation per column instead of one
            // RK4 step), A = A₁ⁿ, B = Σ A₁ʲ B₁. The model is invariant under translation: the
            // columns of x and y are zero, and so is their effect on the tensions.
            self.pred.deriv(&x[..ns], &self.w_nom, &mut self.ds_nom, tb);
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
            if k == 0 {
                // the swing of the boats on their lines quickens as the load they swing about
                // grows heavier: one RK4 step of 0.89 s on a 0.5 kg load (|λ| δ ≈ 5.5, past its
                // stability bound of 2.8 on the imaginary axis, when the step was carried by the
                // load's long T) blew the prediction up on every other tick; a stated step, or a
                // mode faster still, is split as far as it needs (docs/results.md, "The MPC's
                // step and a load that coasts")
                self.substeps = substeps(&self.ac, step, &mut self.spec_p, &mut self.spec_q);
            }
            let n = self.substeps;
            let h = step / n as f64;
            self.pred
                .advance(&x[..ns], &self.ds_nom, &self.w_nom, h, n, &mut next[..ns]);
            self.ac *= h;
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
            gemm_into(&mut self.bw[k], h, &self.poly, &self.bc, 0.0, usize::MAX);
            if n > 1 {
                // A₁ in `poly`, B₁ in `bc`; B ← A₁ B + B₁, A ← A₁ A, n − 1 times
                self.poly.copy_from(&self.as_[k]);
                self.bc.copy_from(&self.bw[k]);
                for _ in 1..n {
                    self.tmpb.copy_from(&self.bc);
                    gemm_into(
                        &mut self.tmpb,
                        1.0,
                        &self.poly,
                        &self.bw[k],
                        1.0,
                        usize::MAX,
                    );
                    self.bw[k].copy_from(&self.tmpb);
                    gemm_into(
                        &mut self.tmpm,
                        1.0,
                        &self.poly,
                        &self.as_[k],
                        0.0,
                        usize::MAX,
                    );
                    self.as_[k].copy_from(&self.tmpm);
                }
            }
        }
        self.xbar.iter().all(|v| v.is_finite())
            && self.tbar.iter().all(|v| v.is_finite())
            && self.as_.iter().all(|a| a.iter().all(|v| v.is_finite()))
            && self.bw.iter().all(|a| a.iter().all(|v| v.is_finite()))
            && self.ts.iter().all(|a| a.iter().all(|v| v.is_finite()))
            && self.tw.iter().all(|a| a.iter().all(|v| v.is_finite()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn substeps_resolve_the_fastest_mode_and_leave_a_slow_one_whole() {
        let mut p = DMatrix::zeros(4, 4);
        let mut q = DMatrix::zeros(4, 4);
        // two undamped oscillations at 6 and 1 rad/s and nothing else: ρ = 6; the estimate
        // ‖Y³²‖_F^(1/32) = 6 · 2^(1/64) for this normal block, so 0.89 s needs ⌈6.07 · 0.89 / 1.5⌉;
        // the rates of x and y (rows 0 and 1) do not move the spectrum, however large
        let mut a = DMatrix::zeros(6, 6);
        a[(2, 3)] = -6.0;
        a[(3, 2)] = 6.0;
        a[(4, 5)] = -1.0;
        a[(5, 4)] = 1.0;
        a[(0, 2)] = 50.0;
        a[(1, 4)] = -50.0;
        assert_eq!(substeps(&a, 0.89, &mut p, &mut q), 4);
        assert_eq!(substeps(&a, 0.2, &mut p, &mut q), 1);
        // a fast decay counts as a fast mode (RK4's real bound is 2.8 too)
        let mut d = DMatrix::zeros(6, 6);
        d[(2, 2)] = -30.0;
        d[(3, 3)] = -0.1;
        assert_eq!(substeps(&d, 0.49, &mut p, &mut q), 10);
        // a nilpotent or zero Jacobian (every mode at rest), or a non-finite one, takes one step
        let mut n = DMatrix::zeros(6, 6);
        n[(2, 3)] = 5.0;
        assert_eq!(substeps(&n, 10.0, &mut p, &mut q), 1);
        assert_eq!(substeps(&DMatrix::zeros(6, 6), 10.0, &mut p, &mut q), 1);
        n[(4, 4)] = f64::NAN;
        assert_eq!(substeps(&n, 10.0, &mut p, &mut q), 1);
        // never more than MAX_SUBSTEPS
        d[(2, 2)] = -1e9;
        assert_eq!(substeps(&d, 1.0, &mut p, &mut q), MAX_SUBSTEPS);
    }
}
