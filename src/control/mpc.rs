//! `mpc`: a linear time-varying model predictive controller on the reduced towing model
//! (docs/model.md), the baseline that plans within the input limits.
//!
//! Each tick it predicts the towing system over `horizon` steps of `step` seconds (7 × 2/7 s)
//! from the measured state, with the thrusters' first-order lag, linearises the prediction along
//! the previous plan shifted to this tick (real-time iteration: one QP per tick, its solution the
//! next tick's nominal), and solves one convex QP with clarabel for the change of the plan: track
//! the load's reference pose and speed, hold the formation (each cable at its nominal angle in
//! the load's frame, each vehicle along its cable), change the inputs smoothly and the plan by
//! small steps (a proximal term: the linearisation holds near the plan it was taken along),
//! subject to hard limits on every thruster's set point, T_min ≤ T_i ≤ T_max on every cable at
//! every step and |ε_i| ≤ ε_max on each vehicle's angle to its cable (a vehicle across its cable
//! is the model's singularity, b_i = 0). The first step of the plan is sent. The thruster limits
//! hold by construction: the command is inside the box (shrunk by a part in 10⁶), so the
//! actuators never clamp it.
//!
//! The model: minimal coordinates s = (x, y, θ, ψ_1..ψ_N, θ_1..θ_N, v, ω, ω_1..ω_N) (ψ_i the
//! world angle of cable i from the tow point to the hitch, so every cable is taut at its
//! length), the applied wrenches as lag states, RK4 for the nominal over a step under the step's
//! mean wrench (exact for the lag under a held set point), the step's Jacobians from forward
//! differences of the continuous model and the RK4 polynomial of that frozen linearisation. The
//! condensed QP's variables are the plan's changes in units of each vehicle's surge and torque
//! capacity (optionally held over `hold` steps); both clarabel solvers (the hard problem, and a
//! soft one whose cable rows have penalised slacks) are set up at reset and updated in place;
//! each two-sided cable row reaches clarabel as an equality on a new variable and its box
//! (`Qp`: one dense row in the KKT system instead of two).
//! The current is estimated as by `geometric` (`current = "estimate"`) and the prediction runs
//! in the water's frame.
//!
//! Guards: `flag_qp_soft` (the hard QP had no solution: the cable rows were relaxed, e.g. a slack
//! start), `flag_qp_failed` (neither QP solved, or the prediction along the plan broke down: the
//! plan is dropped and the tick idles; the next starts from nothing). Diagnostics `qp_status`
//! (0 hard, 1 soft, 2 neither QP solved, 3 the prediction was singular), `qp_iterations`, the
//! planned tension `T<i>_plan`, and with `timing = true` the wall time of the tick's update
//! `solve_time` (s; off by default, since it makes logs differ run to run).

use std::time::Instant;

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus, ZeroConeT,
};
use nalgebra::{DMatrix, DVector, Vector2};
use serde::Deserialize;

use super::current::CurrentObserver;
use super::geometric::{formation_turn, CurrentModel};
use super::tow_model;
use super::{
    check_non_negative, check_positive, formation_angles, wrap_angle, BodyMeasurement, Command,
    ControlError, Controller, Diagnostics, HeldMeasurements, Observation, PlantInfo,
    ReferenceSample,
};
use crate::geometry::{n, u, TowModel};
use crate::trajectory::ReferenceSpec;

/// Parameters of `mpc` (`[controller.params.mpc]`); every field has a default.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Params {
    /// Number of prediction steps H (2..=40).
    pub horizon: usize,
    /// Length of one prediction step (s).
    pub step: f64,
    /// Prediction steps over which one change of the plan is held (move blocking: the QP has
    /// ⌈horizon / hold⌉ input blocks; the nominal plan still varies step by step).
    pub hold: usize,
    /// Weight on the load's position error (1/m², per step).
    pub q_position: f64,
    /// Weight on the load's heading error (1/rad²).
    pub q_heading: f64,
    /// Weight on the load's surge-speed error ((s/m)²).
    pub q_speed: f64,
    /// Weight on the load's yaw-rate error ((s/rad)²).
    pub q_yaw_rate: f64,
    /// Weight on each cable's angle from its nominal angle in the load's frame (1/rad²).
    pub q_formation: f64,
    /// Weight on each vehicle's heading from its cable's direction (1/rad²).
    pub q_align: f64,
    /// Weight on each vehicle's yaw rate from the reference's ((s/rad)²).
    pub q_vehicle_yaw_rate: f64,
    /// Factor on the state weights at the last step.
    pub terminal: f64,
    /// Weight on each step's change of the inputs, in units of each vehicle's capacity.
    pub r_rate: f64,
    /// Weight on the inputs themselves, in units of capacity.
    pub r_effort: f64,
    /// Weight on each tick's change of the plan, in units of capacity (a proximal term: the
    /// linearisation holds near the plan it was taken along, so the plan moves in steps).
    pub r_step: f64,
    /// Tension limits on every cable at every step (N).
    pub t_min: f64,
    pub t_max: f64,
    /// Bound on each vehicle's angle to its cable at every step (rad, < π/2).
    pub eps_max: f64,
    /// Penalty per unit of tension-limit violation (in units of t_max) in the soft fallback QP.
    pub soft_penalty: f64,
    /// Nominal cable angles in the load frame (rad); symmetric defaults when omitted.
    pub cable_angles: Option<Vec<f64>>,
    /// How far the nominal formation turns into the reference's turns (as `geometric`'s).
    pub formation_turn: f64,
    /// The water's motion assumed (default `estimate`, as `geometric`; `none`: still water).
    pub current: CurrentModel,
    /// Time constant of the current estimate's low-pass (s).
    pub current_time: f64,
    /// Iterations of the interior-point solver per QP.
    pub max_iter: u32,
    /// Linearise-and-solve passes on the first tick (later ticks: one).
    pub first_passes: usize,
    /// Report each tick's solve wall time as `d_solve_time` (makes logs differ run to run).
    pub timing: bool,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            horizon: 7,
            step: 2.0 / 7.0,
            hold: 1,
            q_position: 1.0e4,
            q_heading: 10.0,
            q_speed: 1.0e2,
            q_yaw_rate: 30.0,
            q_formation: 10.0,
            q_align: 1.0,
            q_vehicle_yaw_rate: 0.1,
            terminal: 5.0,
            r_rate: 100.0,
            r_effort: 0.01,
            r_step: 300.0,
            t_min: 1.0e-3,
            t_max: 0.05,
            eps_max: 1.0,
            soft_penalty: 1.0e3,
            cable_angles: None,
            formation_turn: 0.7,
            current: CurrentModel::Estimate,
            current_time: 1.0,
            max_iter: 50,
            first_passes: 1,
            timing: false,
        }
    }
}

/// Most prediction steps (the QP's size grows with its square).
pub const MAX_HORIZON: usize = 40;

/// Thrust box margin, as a fraction of each thruster's range: the command is kept this far
/// inside the limits so rounding in the actuators' split never reads as a clamp.
const BOX_MARGIN: f64 = 1e-6;

/// Per-vehicle constants of the prediction.
#[derive(Debug, Clone, Copy)]
struct VehicleConst {
    /// Lag update over one step, α = 1 − e^(−δ/lag), and the step's mean weight on the new set
    /// point, β = 1 − (lag/δ) α (both 1 without lag).
    alpha: f64,
    beta: f64,
    /// Scale of the plan variables: surge capacity 2·max|thrust|, torque capacity max|thrust|·sep.
    f_scale: f64,
    tau_scale: f64,
    /// Thruster set-point box (N), shrunk by the margin, and the separation (m).
    lo: f64,
    hi: f64,
    sep: f64,
}

/// The reduced model in minimal coordinates, with scratch space (no allocation after reset).
struct Predictor {
    model: TowModel,
    n: usize,
    q: DVector<f64>,
    nu: DVector<f64>,
    nu_dot: DVector<f64>,
    inputs: Vec<(f64, f64)>,
    k: [Vec<f64>; 4],
    tmp: Vec<f64>,
    t_stage: Vec<f64>,
}

impl Predictor {
    fn new(model: TowModel) -> Self {
        let n = model.n();
        let ns = 5 + 3 * n;
        Predictor {
            q: DVector::zeros(model.dim_q()),
            nu: DVector::zeros(model.dim_nu()),
            nu_dot: DVector::zeros(model.dim_nu()),
            inputs: vec![(0.0, 0.0); n],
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
        let nv = self.n;
        let m = &self.model;
        let th = s[2];
        let pa = Vector2::new(s[0], s[1]) + m.tow_offset * u(th);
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
        for i in 0..nv {
            let veh = &m.vehicles[i];
            let t = m.cable_terms(&self.q, &self.nu, i);
            let thi = s[3 + nv + i];
            let wi = self.nu[2 + i];
            // ṙ_i = v_i u_i + h_i ω_i n_i − v u − d ω n, turning the cable at n(ψ_i)·ṙ_i / l_i
            let rdot =
                t.v_i * u(thi) + veh.hitch * wi * n(thi) - v * u(th) - m.tow_offset * om * n(th);
            ds[3 + i] = n(s[3 + i]).dot(&rdot) / veh.cable_length;
            ds[3 + nv + i] = wi;
            self.inputs[i] = (w[2 * i], w[2 * i + 1]);
        }
        m.reduced_dynamics(&self.q, &self.nu, &self.inputs, &mut self.nu_dot, tension);
        ds[0] = v * th.cos();
        ds[1] = v * th.sin();
        ds[2] = om;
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

/// One persistent clarabel QP: min ½ zᵀPz + qᵀz s.t. Az ≤ b, with fixed sparsity (P dense
/// upper triangle over the first `dense` variables, diagonal over the rest; A's pattern set at
/// construction), values copied in each solve.
///
/// Two-sided rows are handed to clarabel split: each pair (r, r + 1) with A_{r+1} = −A_r over
/// the dense variables (l ≤ a·z ≤ u, as a·z ≤ u and −a·z ≤ −l) becomes one equality row
/// a·z − y = 0 on a new variable y and the two rows ±y ≤ b. The problem and its solution are
/// the same; the KKT system clarabel factors every iteration has one dense row per pair
/// instead of two (the largest part of a tick's cost is that factorisation).
struct Qp {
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
    fn new(mask: &DMatrix<bool>, dense: usize, pairs: &[usize], max_iter: u32) -> Self {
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
    fn solve(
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
        let rv = self.row.rows(0, cols);
        self.hess
            .view_mut((0, 0), (cols, cols))
            .ger(2.0 * w, &rv, &rv, 1.0);
        for c in 0..cols {
            self.grad[c] += 2.0 * w * res * self.row[c];
        }
    }
}

/// How a tick's plan was obtained.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum QpOutcome {
    Hard,
    Soft,
    /// Neither QP solved.
    Fallback,
    /// The prediction along the plan broke down (non-finite: a vehicle across its cable).
    Singular,
}

/// Everything sized at reset.
struct Work {
    pred: Predictor,
    /// Steps per input block of the QP.
    hold: usize,
    veh: Vec<VehicleConst>,
    /// Scale of each plan input (f_1, τ_1, …): its vehicle's surge or torque capacity.
    scale: Vec<f64>,
    phi_star: Vec<f64>,
    spec: ReferenceSpec,
    /// Plan: set points per step (f_1, τ_1, …), H × 2N, and the time of its first step.
    plan: Vec<f64>,
    plan_t: f64,
    planned: bool,
    /// Nominal inputs, states (H + 1) × n, tensions at each step H × N.
    ubar: Vec<f64>,
    xbar: Vec<f64>,
    tbar: Vec<f64>,
    /// Per step: ∂s⁺/∂s (ns × ns), ∂s⁺/∂w (ns × 2N), ∂T/∂s (N × ns), ∂T/∂w (N × 2N).
    as_: Vec<DMatrix<f64>>,
    bw: Vec<DMatrix<f64>>,
    ts: Vec<DMatrix<f64>>,
    tw: Vec<DMatrix<f64>>,
    /// δX_k = G_k z, k = 0..H (n × nz).
    g: Vec<DMatrix<f64>>,
    a_full: DMatrix<f64>,
    b_full: DMatrix<f64>,
    /// Dense QP data: Hessian, gradient, constraint matrix and bounds (hard, then soft with the
    /// slack columns and rows appended).
    hess: DMatrix<f64>,
    grad: Vec<f64>,
    amat: DMatrix<f64>,
    bvec: Vec<f64>,
    hess_s: DMatrix<f64>,
    grad_s: Vec<f64>,
    amat_s: DMatrix<f64>,
    bvec_s: Vec<f64>,
    z: Vec<f64>,
    z_s: Vec<f64>,
    row: DVector<f64>,
    hard: Qp,
    soft: Qp,
    refs: Vec<ReferenceSample>,
    s0: Vec<f64>,
    s_pert: Vec<f64>,
    w_nom: Vec<f64>,
    w_pert: Vec<f64>,
    t_pert: Vec<f64>,
    /// Continuous Jacobians of a step's start and the RK4 polynomial's scratch.
    ac: DMatrix<f64>,
    bc: DMatrix<f64>,
    poly: DMatrix<f64>,
    tmpm: DMatrix<f64>,
    ds_nom: Vec<f64>,
    ds_pert: Vec<f64>,
    applied: Vec<f64>,
    held: HeldMeasurements,
    meas: Vec<BodyMeasurement>,
    last_cmd: Vec<f64>,
    observer: Option<CurrentObserver>,
    names: Vec<String>,
    t_plan: Vec<f64>,
}

pub struct Mpc {
    p: Params,
    work: Option<Box<Work>>,
}

impl Mpc {
    pub fn new(p: Params) -> Result<Self, String> {
        if !(2..=MAX_HORIZON).contains(&p.horizon) {
            return Err(format!(
                "horizon must be in 2..={MAX_HORIZON} steps (got {})",
                p.horizon
            ));
        }
        if !(1..=p.horizon).contains(&p.hold) {
            return Err(format!(
                "hold must be in 1..=horizon = {} steps (got {})",
                p.horizon, p.hold
            ));
        }
        check_positive(&[
            ("step", p.step),
            ("q_position", p.q_position),
            ("t_max", p.t_max),
            ("soft_penalty", p.soft_penalty),
            ("current_time", p.current_time),
        ])?;
        check_non_negative(&[
            ("q_heading", p.q_heading),
            ("q_speed", p.q_speed),
            ("q_yaw_rate", p.q_yaw_rate),
            ("q_formation", p.q_formation),
            ("q_align", p.q_align),
            ("q_vehicle_yaw_rate", p.q_vehicle_yaw_rate),
            ("terminal", p.terminal),
            ("r_rate", p.r_rate),
            ("r_effort", p.r_effort),
            ("r_step", p.r_step),
        ])?;
        if p.r_rate + p.r_effort <= 0.0 {
            return Err("r_rate + r_effort must be > 0 (the QP needs a cost on the inputs)".into());
        }
        if !(p.eps_max > 0.0 && p.eps_max < std::f64::consts::FRAC_PI_2) {
            return Err(format!("eps_max must be in (0, π/2) (got {})", p.eps_max));
        }
        if p.step > 1.0 {
            return Err(format!("step must be ≤ 1 s (got {})", p.step));
        }
        if !p.t_min.is_finite() || p.t_min < 0.0 || p.t_min > p.t_max {
            return Err(format!(
                "t_min must be in [0, t_max = {}] (got {})",
                p.t_max, p.t_min
            ));
        }
        if !p.formation_turn.is_finite() || !(0.0..=1.0).contains(&p.formation_turn) {
            return Err(format!(
                "formation_turn must be in [0, 1] (got {})",
                p.formation_turn
            ));
        }
        if !(1..=1000).contains(&p.max_iter) {
            return Err(format!("max_iter must be in 1..=1000 (got {})", p.max_iter));
        }
        if !(1..=20).contains(&p.first_passes) {
            return Err(format!(
                "first_passes must be in 1..=20 (got {})",
                p.first_passes
            ));
        }
        if let Some(a) = &p.cable_angles {
            if a.iter().any(|x| !x.is_finite()) {
                return Err("cable_angles must be finite".into());
            }
        }
        Ok(Mpc { p, work: None })
    }
}

/// Index helpers for s = (x, y, θ, ψ_i, θ_i, v, ω, ω_i).
#[derive(Clone, Copy)]
struct Layout {
    nv: usize,
}

impl Layout {
    fn psi(self, i: usize) -> usize {
        3 + i
    }
    fn th(self, i: usize) -> usize {
        3 + self.nv + i
    }
    fn v(self) -> usize {
        3 + 2 * self.nv
    }
    fn w(self) -> usize {
        4 + 2 * self.nv
    }
    fn wi(self, i: usize) -> usize {
        5 + 2 * self.nv + i
    }
    fn ns(self) -> usize {
        5 + 3 * self.nv
    }
    fn nx(self) -> usize {
        self.ns() + 2 * self.nv
    }
}

/// c ← α a b + β c over c's first `cols` columns (the rest set to 0 when β = 0), by plain
/// loops: nalgebra's gemm hands these sizes to matrixmultiply, whose packing buffers are
/// allocated on every call.
fn gemm_into(
    c: &mut DMatrix<f64>,
    alpha: f64,
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    beta: f64,
    cols: usize,
) {
    let (rows, inner) = a.shape();
    let cols_all = c.ncols();
    for j in 0..cols_all {
        if j >= cols {
            if beta == 0.0 {
                c.column_mut(j).fill(0.0);
            }
            continue;
        }
        for i in 0..rows {
            let mut v = 0.0;
            for k in 0..inner {
                v += a[(i, k)] * b[(k, j)];
            }
            c[(i, j)] = alpha * v + if beta == 0.0 { 0.0 } else { beta * c[(i, j)] };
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
    fn build(p: &Params, plant: &PlantInfo, model: TowModel) -> Result<Work, ControlError> {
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
        // constraint rows: 4 per vehicle and step (two thrusters, two sides), then 4 per cable
        // and step (tension above and below, the vehicle's angle to its cable above and below)
        let nbox = 4 * nv * hz;
        let nt = nv * hz;
        let rows = nbox + 4 * nt;
        let mut mask = DMatrix::from_element(rows, nz, false);
        for k in 0..hz {
            for i in 0..nv {
                for r in 0..4 {
                    let row = 4 * (k * nv + i) + r;
                    mask[(row, blk(k) * m + 2 * i)] = true;
                    mask[(row, blk(k) * m + 2 * i + 1)] = true;
                }
                for r in 0..4 {
                    let row = nbox + 4 * (k * nv + i) + r;
                    for c in 0..(blk(k) + 1) * m {
                        mask[(row, c)] = true;
                    }
                }
            }
        }
        // the soft problem: slack σ per cable and step (columns after z), rows −σ ≤ 0 appended
        let mut mask_s = DMatrix::from_element(rows + nt, nz + nt, false);
        mask_s.view_mut((0, 0), (rows, nz)).copy_from(&mask);
        for j in 0..nt {
            for r in 0..4 {
                mask_s[(nbox + 4 * j + r, nz + j)] = true;
            }
            mask_s[(rows + j, nz + j)] = true;
        }
        // the cable rows' two sides, split for clarabel (Qp)
        let pairs: Vec<usize> = (0..2 * nt).map(|j| nbox + 2 * j).collect();
        let mut names: Vec<String> = (0..nv).map(|i| format!("T{i}_plan")).collect();
        names.shrink_to_fit();
        Ok(Work {
            hold: p.hold,
            pred: Predictor::new(model),
            scale: veh.iter().flat_map(|v| [v.f_scale, v.tau_scale]).collect(),
            veh,
            phi_star,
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
            soft: Qp::new(&mask_s, nz, &pairs, p.max_iter),
            refs: vec![ReferenceSample::default(); hz + 1],
            s0: vec![0.0; ns],
            s_pert: vec![0.0; ns],
            w_nom: vec![0.0; m],
            w_pert: vec![0.0; m],
            applied: vec![0.0; m],
            t_pert: vec![0.0; nv],
            ac: DMatrix::zeros(ns, ns),
            bc: DMatrix::zeros(ns, m),
            poly: DMatrix::zeros(ns, ns),
            tmpm: DMatrix::zeros(ns, ns),
            ds_nom: vec![0.0; ns],
            ds_pert: vec![0.0; ns],
            held: HeldMeasurements::new(nv),
            meas: vec![BodyMeasurement::default(); nv],
            last_cmd: vec![0.0; m],
            observer: match p.current {
                CurrentModel::Estimate => Some(CurrentObserver::new(plant, p.current_time)),
                CurrentModel::None => None,
            },
            names,
            t_plan: vec![0.0; nv],
        })
    }

    fn layout(&self) -> Layout {
        Layout { nv: self.pred.n }
    }

    /// The measured state in minimal coordinates (velocities through the water `c`).
    fn measure(&mut self, load: &BodyMeasurement, c: Vector2<f64>) {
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

    /// Moves the nominal plan by the QP's solution z: ū_k += S z_b(k).
    fn step_plan(&mut self, z: &[f64]) {
        let m = self.scale.len();
        for (k, u) in self.ubar.chunks_mut(m).enumerate() {
            for (c, u) in u.iter_mut().enumerate() {
                *u += self.scale[c] * z[(k / self.hold) * m + c];
            }
        }
    }

    /// Nominal inputs for this tick: the previous plan shifted to `t` (held past its end).
    fn shift_plan(&mut self, t: f64, step: f64, hz: usize) {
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

    /// Rolls the nominal out from s0 and the applied wrenches, and linearises every step.
    /// False when the model breaks down (non-finite values).
    fn linearise(&mut self, step: f64, hz: usize, applied: &[f64]) -> bool {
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
            for c in 0..m {
                let e = 1e-6 * self.scale[c];
                self.w_pert.copy_from_slice(&self.w_nom);
                self.w_pert[c] += e;
                self.pred
                    .deriv(&x[..ns], &self.w_pert, &mut self.ds_pert, &mut self.t_pert);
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

    /// The condensed QP (G_k, cost, constraints) from the linearisation.
    fn condense(&mut self, p: &Params) {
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
        let nbox = 4 * nv * hz;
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
                    let row = 4 * (k * nv + i) + 2 * s;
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
            for i in 0..nv {
                for c in 0..cols {
                    let mut v = 0.0;
                    for j in 0..ns {
                        v += self.ts[k][(i, j)] * g[(j, c)];
                    }
                    for cc in 0..m {
                        let vc = self.veh[cc / 2];
                        v += self.tw[k][(i, cc)] * (1.0 - vc.beta) * g[(ns + cc, c)];
                    }
                    if c >= blk(k) * m {
                        let cc = c - blk(k) * m;
                        v += self.tw[k][(i, cc)] * self.veh[cc / 2].beta * self.scale[cc];
                    }
                    let row = nbox + 4 * (k * nv + i);
                    self.amat[(row, c)] = v / p.t_max;
                    self.amat[(row + 1, c)] = -v / p.t_max;
                }
                let tb = self.tbar[k * nv + i];
                let row = nbox + 4 * (k * nv + i);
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
    }

    /// The soft problem from the hard one: slacks σ ≥ 0 on each cable's rows, penalised.
    fn soften(&mut self, p: &Params) {
        let nv = self.pred.n;
        let hz = p.horizon;
        let nz = self.z.len();
        let nt = nv * hz;
        let nbox = 4 * nv * hz;
        let rows = nbox + 4 * nt;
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
            for r in 0..4 {
                self.amat_s[(nbox + 4 * j + r, nz + j)] = -1.0;
            }
            self.amat_s[(rows + j, nz + j)] = -1.0;
            self.bvec_s[rows + j] = 0.0;
        }
    }
}

impl Controller for Mpc {
    fn reset(&mut self, plant: &PlantInfo, _seed: u64) -> Result<(), ControlError> {
        let tow = plant
            .vehicles
            .first()
            .map(|v| v.load_attach)
            .unwrap_or_else(Vector2::zeros);
        if tow.y != 0.0 || plant.vehicles.iter().any(|v| v.load_attach != tow) {
            return Err(ControlError(
                "mpc needs every cable at one tow point on the load's axis (tow_point = [d, 0])"
                    .into(),
            ));
        }
        if plant.vehicles.iter().any(|v| v.vehicle_attach.y != 0.0) {
            return Err(ControlError(
                "mpc needs every hitch on its vehicle's axis (vehicle_attach = [h, 0])".into(),
            ));
        }
        if plant
            .vehicles
            .iter()
            .any(|v| v.thrusters.speed_loop.is_some())
        {
            return Err(ControlError(
                "mpc plans thruster forces; a vehicle with an onboard speed loop takes speed \
                 set points (remove thrusters.speed_loop)"
                    .into(),
            ));
        }
        if plant
            .vehicles
            .iter()
            .any(|v| v.thrusters.max <= v.thrusters.min || v.thrusters.separation <= 0.0)
        {
            return Err(ControlError(
                "mpc needs thrusters with max > min and a separation > 0".into(),
            ));
        }
        let model = tow_model(plant, 1.0, true);
        self.work = Some(Box::new(Work::build(&self.p, plant, model)?));
        Ok(())
    }

    fn update(
        &mut self,
        obs: &Observation,
        cmd: &mut Command,
        diag: &mut Diagnostics,
    ) -> Result<(), ControlError> {
        let p = &self.p;
        let w = self
            .work
            .as_deref_mut()
            .ok_or_else(|| ControlError("update before reset".into()))?;
        let started = p.timing.then(Instant::now);
        let nv = w.pred.n;
        let m = 2 * nv;
        let hz = p.horizon;
        w.held.update(obs);
        let mut meas = std::mem::take(&mut w.meas);
        let load = w.held.complete(&mut meas);
        w.meas = meas;
        let mut outcome = QpOutcome::Hard;
        let mut iters = 0;
        match load {
            None => {
                cmd.idle();
                w.t_plan.fill(0.0);
            }
            Some(load) => {
                let c = match w.observer.as_mut() {
                    Some(ob) => ob.update(&load, &w.meas, &obs.cables),
                    None => Vector2::zeros(),
                };
                w.measure(&load, c);
                // the reference at each step, in the frame of the water
                for k in 0..=hz {
                    let tk = obs.t + k as f64 * p.step;
                    let r = w.spec.sample(tk);
                    w.refs[k] = ReferenceSample::from_derivatives(
                        tk,
                        r.position - c * (tk - obs.t),
                        r.velocity - c,
                        r.acceleration,
                        r.jerk,
                    );
                }
                let passes = if w.planned { 1 } else { p.first_passes };
                w.shift_plan(obs.t, p.step, hz);
                // the thrusters' present output (their lag state): what was applied last period
                for c in 0..m {
                    let a = obs.last_applied.get(c / 2).copied().unwrap_or_default();
                    w.applied[c] = if c % 2 == 0 { a.force } else { a.torque };
                }
                let applied_now = std::mem::take(&mut w.applied);
                for _ in 0..passes {
                    if !w.linearise(p.step, hz, &applied_now) {
                        outcome = QpOutcome::Singular;
                        break;
                    }
                    w.condense(p);
                    let (ok, it) = w.hard.solve(&w.hess, &w.grad, &w.amat, &w.bvec, &mut w.z);
                    iters += it;
                    if ok {
                        outcome = QpOutcome::Hard;
                    } else {
                        w.soften(p);
                        let (ok, it) = w
                            .soft
                            .solve(&w.hess_s, &w.grad_s, &w.amat_s, &w.bvec_s, &mut w.z_s);
                        iters += it;
                        if ok {
                            outcome = QpOutcome::Soft;
                            let nz = w.z.len();
                            w.z.copy_from_slice(&w.z_s[..nz]);
                        } else {
                            outcome = QpOutcome::Fallback;
                            break;
                        }
                    }
                    let z = std::mem::take(&mut w.z);
                    w.step_plan(&z);
                    w.z = z;
                }
                w.applied = applied_now;
                let failed = matches!(outcome, QpOutcome::Fallback | QpOutcome::Singular);
                if failed {
                    // the plan led the prediction into a singular or unsolvable place: drop it
                    // (every later linearisation along it would fail too) and idle this tick;
                    // the next starts again from nothing, like the first
                    w.ubar.fill(0.0);
                    w.planned = false;
                } else {
                    w.planned = true;
                }
                // the new plan, its first step clamped into the thrust box (a no-op for a
                // solved QP up to its tolerance)
                w.plan.copy_from_slice(&w.ubar);
                w.plan_t = obs.t;
                for i in 0..nv {
                    let vc = w.veh[i];
                    let (f, tq) = (w.plan[2 * i], w.plan[2 * i + 1]);
                    let l = (0.5 * f - tq / vc.sep).clamp(vc.lo, vc.hi);
                    let r = (0.5 * f + tq / vc.sep).clamp(vc.lo, vc.hi);
                    let (f, tq) = (l + r, 0.5 * (r - l) * vc.sep);
                    cmd.vehicles[i] = super::Wrench {
                        force: f,
                        torque: tq,
                    };
                    w.last_cmd[2 * i] = w.plan[2 * i];
                    w.last_cmd[2 * i + 1] = w.plan[2 * i + 1];
                    // the planned tension at this step: T̄_0 + its row · z
                    let row = 4 * nv * hz + 4 * i;
                    let mut t = w.tbar[i];
                    if !failed {
                        for c in 0..m {
                            t += p.t_max * w.amat[(row, c)] * w.z[c];
                        }
                    }
                    w.t_plan[i] = t;
                }
            }
        }
        for i in 0..nv {
            diag.set(&w.names[i], w.t_plan[i]);
        }
        let code = match outcome {
            QpOutcome::Hard => 0.0,
            QpOutcome::Soft => 1.0,
            QpOutcome::Fallback => 2.0,
            QpOutcome::Singular => 3.0,
        };
        diag.set("qp_status", code);
        diag.set("qp_iterations", iters as f64);
        diag.set("flag_qp_soft", (outcome == QpOutcome::Soft) as u8 as f64);
        diag.set(
            "flag_qp_failed",
            matches!(outcome, QpOutcome::Fallback | QpOutcome::Singular) as u8 as f64,
        );
        if let Some(ob) = &w.observer {
            let c = ob.estimate();
            diag.set("current_x", c.x);
            diag.set("current_y", c.y);
        }
        if let Some(t0) = started {
            diag.set("solve_time", t0.elapsed().as_secs_f64());
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    //! The condensed prediction is the linearisation of the model's rollout: for a small change
    //! of the plan, G_k z matches the nonlinear rollout's change of the state to first order.
    use super::*;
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
