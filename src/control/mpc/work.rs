//! `mpc`'s state built at reset ([`Work::build`]: the plan, the nominal rollout and its
//! linearisation, the condensed QP's storage and both solvers, the measurements and the
//! current estimate, all sized once) and the plan between ticks: shifted to the tick, moved by
//! the QP's solution.

use nalgebra::{DMatrix, DVector};

use super::dual::DualQp;
use super::params::QpMethod;
use super::predict::{Layout, Predictor, VehicleConst};
use super::qp::Qp;
use super::{Params, QpOutcome, Work};
use crate::control::{
    formation_angles, BodyMeasurement, ControlError, HeldMeasurements, PlantInfo, ReferenceSample,
};
use crate::geometry::TowModel;

/// Thrust box margin, as a fraction of each thruster's range: the command is kept this far
/// inside the limits so rounding in the actuators' split never reads as a clamp.
const BOX_MARGIN: f64 = 1e-6;

/// Where each kind of the hard QP's constraint rows sits: 4 per vehicle and step (its two
/// thrusters, two sides), then 4 per cable and step (tension above and below, the vehicle's
/// angle to its cable above and below), then one per neighbouring pair on the fan and step (the
/// hulls' gap). The soft problem appends one row per cable and step (−σ ≤ 0).
#[derive(Debug, Clone, Copy)]
pub(super) struct Rows {
    nv: usize,
    hz: usize,
    np: usize,
}

impl Rows {
    pub(super) fn new(nv: usize, hz: usize, np: usize) -> Self {
        Rows { nv, hz, np }
    }

    /// Vehicle i's first thrust-box row at step k.
    pub(super) fn thrust(&self, k: usize, i: usize) -> usize {
        4 * (k * self.nv + i)
    }

    /// Cable i's first row at step k (the tension's upper side; then its lower, then ε's two).
    pub(super) fn cable(&self, k: usize, i: usize) -> usize {
        4 * self.nv * self.hz + 4 * (k * self.nv + i)
    }

    /// Neighbouring pair q's gap row at step k.
    pub(super) fn gap(&self, k: usize, q: usize) -> usize {
        8 * self.nv * self.hz + k * self.np + q
    }

    /// The hard QP's rows.
    pub(super) fn hard(&self) -> usize {
        self.gap(self.hz, 0)
    }

    /// The rows a slack σ_j (cable i at step k, j = k·N + i) relaxes in the soft problem, as
    /// (row, j): its cable's four, and the gap rows of the pairs whose first vehicle it is.
    pub(super) fn slackened<'a>(
        &self,
        neighbours: &'a [(usize, usize)],
    ) -> impl Iterator<Item = (usize, usize)> + 'a {
        let at = *self;
        let cables =
            (0..at.nv * at.hz).flat_map(move |j| (0..4).map(move |r| (at.cable(0, j) + r, j)));
        let gaps = (0..at.hz).flat_map(move |k| {
            neighbours
                .iter()
                .enumerate()
                .map(move |(q, &(i, _))| (at.gap(k, q), k * at.nv + i))
        });
        cables.chain(gaps)
    }
}

impl Work {
    pub(super) fn build(
        p: &Params,
        plant: &PlantInfo,
        model: TowModel,
    ) -> Result<Work, ControlError> {
        let nv = model.n();
        let l = Layout { nv };
        let (ns, nx, m, hz) = (l.ns(), l.nx(), 2 * nv, p.horizon);
        let nz = m * hz.div_ceil(p.hold);
        let blk = |k: usize| k / p.hold;
        let veh: Vec<VehicleConst> = plant
            .vehicles
            .iter()
            .map(|v| {
                let t = v.thrusters;
                let (alpha, beta) = if t.lag > 0.0 {
                    let a = 1.0 - (-p.step / t.lag).exp();
                    (a, 1.0 - t.lag / p.step * a)
                } else {
                    (1.0, 1.0)
                };
                let cap = t.max.abs().max(t.min.abs());
                let margin = BOX_MARGIN * (t.max - t.min);
                VehicleConst {
                    alpha,
                    beta,
                    f_scale: 2.0 * cap,
                    tau_scale: cap * t.separation,
                    lo: t.min + margin,
                    hi: t.max - margin,
                    sep: t.separation,
                }
            })
            .collect();
        let phi_star = formation_angles(&p.cable_angles, nv)?;
        // the gap rows' neighbouring pairs on the fan
        let nt = nv * hz;
        let mut order: Vec<usize> = (0..nv).collect();
        order.sort_by(|&a, &b| phi_star[b].total_cmp(&phi_star[a]));
        let neighbours: Vec<(usize, usize)> = if p.clearance > 0.0 {
            order.windows(2).map(|w| (w[0], w[1])).collect()
        } else {
            Vec::new()
        };
        let np = neighbours.len();
        let at = Rows::new(nv, hz, np);
        let rows = at.hard();
        let mut mask = DMatrix::from_element(rows, nz, false);
        for k in 0..hz {
            for i in 0..nv {
                for r in 0..4 {
                    let row = at.thrust(k, i) + r;
                    mask[(row, blk(k) * m + 2 * i)] = true;
                    mask[(row, blk(k) * m + 2 * i + 1)] = true;
                }
                for r in 0..4 {
                    let row = at.cable(k, i) + r;
                    for c in 0..(blk(k) + 1) * m {
                        mask[(row, c)] = true;
                    }
                }
            }
            for q in 0..np {
                let row = at.gap(k, q);
                for c in 0..(blk(k) + 1) * m {
                    mask[(row, c)] = true;
                }
            }
        }
        // each row's span of nonzero columns, for the active-set solver
        let span: Vec<(usize, usize)> = (0..rows)
            .map(|r| {
                let cols: Vec<usize> = (0..nz).filter(|&c| mask[(r, c)]).collect();
                match (cols.first(), cols.last()) {
                    (Some(&lo), Some(&hi)) => (lo, hi + 1),
                    _ => (0, 0),
                }
            })
            .collect();
        // the soft problem: slack σ per cable and step (columns after z), rows −σ ≤ 0 appended
        let mut mask_s = DMatrix::from_element(rows + nt, nz + nt, false);
        mask_s.view_mut((0, 0), (rows, nz)).copy_from(&mask);
        for (row, j) in at.slackened(&neighbours) {
            mask_s[(row, nz + j)] = true;
        }
        for j in 0..nt {
            mask_s[(rows + j, nz + j)] = true;
        }
        // the cable rows' two sides, split for clarabel (Qp)
        let pairs: Vec<usize> = (0..2 * nt).map(|j| at.cable(0, 0) + 2 * j).collect();
        let mut names: Vec<String> = (0..nv).map(|i| format!("T{i}_plan")).collect();
        names.shrink_to_fit();
        Ok(Work {
            hold: p.hold,
            pred: Predictor::new(model),
            scale: veh.iter().flat_map(|v| [v.f_scale, v.tau_scale]).collect(),
            veh,
            phi_star,
            hulls: plant
                .vehicles
                .iter()
                .map(|v| super::gap::HullConst {
                    half: v.hull.half_length,
                    radius: v.hull.radius,
                    hitch: v.vehicle_attach.x,
                    len: v.cable_length,
                })
                .collect(),
            gap_now: vec![0.0; np],
            neighbours,
            at,
            spec: plant.reference.clone(),
            plan: vec![0.0; m * hz],
            plan_t: 0.0,
            planned: false,
            ubar: vec![0.0; m * hz],
            xbar: vec![0.0; (hz + 1) * nx],
            tbar: vec![0.0; hz * nv],
            as_: vec![DMatrix::zeros(ns, ns); hz],
            bw: vec![DMatrix::zeros(ns, m); hz],
            ts: vec![DMatrix::zeros(nv, ns); hz],
            tw: vec![DMatrix::zeros(nv, m); hz],
            g: vec![DMatrix::zeros(nx, nz); hz + 1],
            a_full: DMatrix::zeros(nx, nx),
            b_full: DMatrix::zeros(nx, m),
            hess: DMatrix::zeros(nz, nz),
            grad: vec![0.0; nz],
            amat: DMatrix::zeros(rows, nz),
            bvec: vec![0.0; rows],
            hess_s: DMatrix::zeros(nz + nt, nz + nt),
            grad_s: vec![0.0; nz + nt],
            amat_s: DMatrix::zeros(rows + nt, nz + nt),
            bvec_s: vec![0.0; rows + nt],
            z: vec![0.0; nz],
            z_s: vec![0.0; nz + nt],
            row: DVector::zeros(nz),
            hard: Qp::new(&mask, nz, &pairs, p.max_iter),
            dual: DualQp::new(nz, span),
            soft: Qp::new(&mask_s, nz, &pairs, p.max_iter),
            refs: vec![ReferenceSample::default(); hz + 1],
            s0: vec![0.0; ns],
            s_pert: vec![0.0; ns],
            w_nom: vec![0.0; m],
            w_pert: vec![0.0; m],
            applied: vec![0.0; m],
            t_pert: vec![0.0; nv],
            t_col: vec![0.0; nv],
            ac: DMatrix::zeros(ns, ns),
            bc: DMatrix::zeros(ns, m),
            poly: DMatrix::zeros(ns, ns),
            tmpm: DMatrix::zeros(ns, ns),
            tmpb: DMatrix::zeros(ns, m),
            substeps: 1,
            spec_p: DMatrix::zeros(ns - 2, ns - 2),
            spec_q: DMatrix::zeros(ns - 2, ns - 2),
            ds_nom: vec![0.0; ns],
            ds_pert: vec![0.0; ns],
            held: HeldMeasurements::new(nv),
            meas: vec![BodyMeasurement::default(); nv],
            last_cmd: vec![0.0; m],
            observer: p.current.observer(plant, p.current_time),
            names,
            t_plan: vec![0.0; nv],
        })
    }

    /// `passes` rounds of linearising along the nominal plan, solving the QP (the hard one, or
    /// when it has no solution the soft one) and moving the plan by its solution; how the last
    /// round ended and the solvers' iterations.
    pub(super) fn solve_passes(
        &mut self,
        p: &Params,
        applied: &[f64],
        passes: usize,
    ) -> (QpOutcome, u32) {
        let mut iters = 0;
        let mut outcome = QpOutcome::Hard;
        for _ in 0..passes {
            if !self.linearise(p.step, p.horizon, applied) {
                return (QpOutcome::Singular, iters);
            }
            self.condense(p);
            let (ok, it) = match p.qp {
                QpMethod::ActiveSet => {
                    let r = self.dual.solve(
                        &self.hess,
                        &self.grad,
                        &self.amat,
                        &self.bvec,
                        &mut self.z,
                    );
                    (r.is_ok(), self.dual.iterations)
                }
                QpMethod::InteriorPoint => {
                    self.hard
                        .solve(&self.hess, &self.grad, &self.amat, &self.bvec, &mut self.z)
                }
            };
            iters += it;
            if ok {
                outcome = QpOutcome::Hard;
            } else {
                self.soften(p);
                let (ok, it) = self.soft.solve(
                    &self.hess_s,
                    &self.grad_s,
                    &self.amat_s,
                    &self.bvec_s,
                    &mut self.z_s,
                );
                iters += it;
                if !ok {
                    return (QpOutcome::Fallback, iters);
                }
                outcome = QpOutcome::Soft;
                let nz = self.z.len();
                self.z.copy_from_slice(&self.z_s[..nz]);
            }
            let z = std::mem::take(&mut self.z);
            self.step_plan(&z);
            self.z = z;
        }
        (outcome, iters)
    }

    /// Moves the nominal plan by the QP's solution z: ū_k += S z_b(k).
    pub(super) fn step_plan(&mut self, z: &[f64]) {
        let m = self.scale.len();
        for (k, u) in self.ubar.chunks_mut(m).enumerate() {
            for (c, u) in u.iter_mut().enumerate() {
                *u += self.scale[c] * z[(k / self.hold) * m + c];
            }
        }
    }

    /// Nominal inputs for this tick: the previous plan shifted to `t` (held past its end).
    pub(super) fn shift_plan(&mut self, t: f64, step: f64, hz: usize) {
        let m = 2 * self.pred.n;
        for k in 0..hz {
            let src = if self.planned {
                (((t + k as f64 * step - self.plan_t) / step + 1e-9)
                    .floor()
                    .max(0.0) as usize)
                    .min(hz - 1)
            } else {
                k
            };
            for c in 0..m {
                self.ubar[k * m + c] = self.plan[src * m + c];
            }
        }
    }
}
