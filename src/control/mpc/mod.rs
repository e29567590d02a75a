//! `mpc`: a linear time-varying model predictive controller on the reduced towing model
//! (docs/model.md), the baseline that plans within the input limits.
//!
//! Each tick it predicts the towing system over `horizon` steps of `step` seconds (7 × 2/7 s)
//! from the measured state, with the thrusters' first-order lag, linearises the prediction along
//! the previous plan shifted to this tick (real-time iteration: one QP per tick, its solution the
//! next tick's nominal), and solves one convex QP for the change of the plan: track
//! the load's reference pose and speed, hold the formation (each cable at its nominal angle in
//! the load's frame, each vehicle along its cable), change the inputs smoothly and the plan by
//! small steps (a proximal term: the linearisation holds near the plan it was taken along),
//! subject to hard limits on every thruster's set point, T_min ≤ T_i ≤ T_max on every cable at
//! every step, |ε_i| ≤ ε_max on each vehicle's angle to its cable (a vehicle across its cable
//! is the model's singularity, b_i = 0) and each neighbouring pair of hulls at least
//! `clearance` apart (`gap`). The first step of the plan is sent. The thruster limits
//! hold by construction: the command is inside the box (shrunk by a part in 10⁶), so the
//! actuators never clamp it.
//!
//! The model: minimal coordinates s = (x, y, θ, ψ_1..ψ_N, θ_1..θ_N, v, ω, ω_1..ω_N) (ψ_i the
//! world angle of cable i from the tow point to the hitch, so every cable is taut at its
//! length), the applied wrenches as lag states, RK4 for the nominal over a step under the step's
//! mean wrench (exact for the lag under a held set point; in as many RK4 steps as the model's
//! fastest mode needs), the step's Jacobians from forward differences of the continuous model
//! and the RK4 polynomial of that frozen linearisation. The
//! condensed QP's variables are the plan's changes in units of each vehicle's surge and torque
//! capacity (optionally held over `hold` steps). The hard problem is solved by Goldfarb and
//! Idnani's dual active-set method (`dual`: the Hessian factored once a tick, the binding rows
//! added one at a time; `qp = "interior_point"` hands it to clarabel instead), and, when it has
//! no solution, a soft one whose cable rows have penalised slacks by clarabel; the clarabel
//! solvers are set up at reset and updated in place, each two-sided cable row reaching clarabel
//! as an equality on a new variable and its box (`Qp`: one dense row in the KKT system instead
//! of two).
//! The current is estimated from the load's balance (`current = "load"`, the default; under
//! `geometric`'s default, `"estimate"`, bounded by the vehicles' surges, it lost 6 standard
//! runs net) and the prediction runs in the water's frame.
//!
//! Guards: `flag_qp_soft` (the hard QP had no solution: the cable rows were relaxed, e.g. a slack
//! start), `flag_replanned` (the plan carried from the last tick led the prediction astray, so
//! the tick was planned again from nothing), `flag_qp_failed` (even then neither QP solved, or
//! the prediction broke down: the plan is dropped and the tick idles; the next starts from
//! nothing), `flag_regrouping` (the load has stayed farther from its reference than `regroup`
//! of a cable length for `regroup_time`: the team follows `formation_pd`'s slots, fixed to the
//! reference and clamped into the thrust box, until the load is back within a quarter of that,
//! and then plans from nothing; the last command the plan's rate cost compares with stays the
//! plan's own). Diagnostics `qp_status` (0 hard, 1 soft, 2 neither QP solved, 3 the prediction was
//! singular), `qp_iterations`, `substeps` (RK4 steps per prediction step: as many as the
//! fastest mode of the model at the tick's state needs), the planned tension `T<i>_plan`, and
//! with `timing = true` the wall time of the tick's update `solve_time` (s; off by default,
//! since it makes logs differ run to run).
//!
//! The parts: `params` (the parameters and their validation), `predict` (the reduced model's
//! prediction and its linearisation along the plan), `condense` (the condensed QP built from
//! that linearisation), `gap` (the rows on neighbouring hulls' gap), `dual` (the active-set
//! solver), `qp` (the clarabel glue) and `work`
//! (the state built at reset, and the plan between ticks); this file holds the controller, its
//! state (`Work`) and its tick.

mod condense;
mod dual;
mod gap;
mod params;
mod predict;
mod qp;
mod work;

use std::time::Instant;

use nalgebra::{DMatrix, DVector, Vector2};

use super::current::CurrentObserver;
use super::formation_pd::FormationPd;
use super::tow_model;
use super::{
    BodyMeasurement, Command, ControlError, Controller, Diagnostics, HeldMeasurements, Observation,
    PlantInfo, ReferenceSample,
};
use crate::trajectory::ReferenceSpec;
use dual::DualQp;
use predict::{Predictor, VehicleConst};
use qp::Qp;

pub use params::{Params, MAX_HORIZON};

/// Most steps of a look-ahead extended by default: the condensed QP's cost grows as H³, and
/// the longer the prediction runs open-loop the further its taut-cable model strays from the
/// plant (a 1 kg load that coasts, T 5.7× the tank's: 25 mm settled at 22 steps, 390 mm and
/// 5–10× the run time at 40; docs/results.md, "The MPC's step and a load that coasts"). A stated
/// horizon may be up to [`MAX_HORIZON`].
const DEFAULT_HORIZON_MAX: usize = 24;

/// The team hands back from its slots to the plan once the load is within this fraction of the
/// distance at which it handed over (`regroup`): the hysteresis keeps it from switching on every
/// tick at the edge.
const REGROUP_EXIT: f64 = 0.25;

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

impl QpOutcome {
    /// No plan this tick.
    fn failed(self) -> bool {
        matches!(self, QpOutcome::Fallback | QpOutcome::Singular)
    }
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
    /// Each vehicle's hull as the plan places it, the neighbouring pairs on the fan, and each
    /// pair's hull gap at the tick's state (m).
    hulls: Vec<gap::HullConst>,
    neighbours: Vec<(usize, usize)>,
    /// Where each kind of constraint row sits.
    at: work::Rows,
    gap_now: Vec<f64>,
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
    dual: DualQp,
    soft: Qp,
    refs: Vec<ReferenceSample>,
    s0: Vec<f64>,
    s_pert: Vec<f64>,
    w_nom: Vec<f64>,
    w_pert: Vec<f64>,
    t_pert: Vec<f64>,
    /// One column's tension rows (N) while condensing.
    t_col: Vec<f64>,
    /// Continuous Jacobians of a step's start and the RK4 polynomial's scratch.
    ac: DMatrix<f64>,
    bc: DMatrix<f64>,
    poly: DMatrix<f64>,
    tmpm: DMatrix<f64>,
    tmpb: DMatrix<f64>,
    /// RK4 steps per prediction step this tick (`predict::substeps`).
    substeps: usize,
    /// Scratch of the bound on the step's spectral radius (ns − 2 square).
    spec_p: DMatrix<f64>,
    spec_q: DMatrix<f64>,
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

/// The `mpc` controller: a linear time-varying MPC on the reduced towing model, one QP per tick
/// within the input and tension limits.
pub struct Mpc {
    /// The parameters as built; `p`, those of the run (carried to the world at reset).
    given: Params,
    p: Params,
    work: Option<Box<Work>>,
    /// The slots the team falls back on while the load is lost (`regroup`), and whether it
    /// does now.
    slots: FormationPd,
    regrouping: bool,
    /// The cables' mean length (m, `Scales::length`): the scale of `regroup`.
    cable_mean: f64,
    /// When the load last went farther than `regroup` from its reference (NaN: it is not).
    far_since: f64,
}

impl Controller for Mpc {
    fn reset(&mut self, plant: &PlantInfo, seed: u64) -> Result<(), ControlError> {
        use crate::control::scale::{check_box, Carried, Scales};
        let scales = Scales::of(plant);
        self.p = self.given.carried(scales).map_err(ControlError)?;
        check_box(self.p.t_min, self.p.t_max)?;
        let stated = &self.given.stated;
        // the load's yaw-rate weight grows with the team: with two boats' weight, four to six
        // yawed the load hard at the start's offset, the fan swung off its slots and the
        // boats fouled each other (docs/results.md, "The MPC's tension floor and a larger team")
        if !stated.has("q_yaw_rate") {
            self.p.q_yaw_rate *= params::team_yaw_rate_factor(plant.vehicles.len());
        }
        // the look-ahead by the slower of T and L/V, in steps carried by the faster: a tow
        // whose reference takes longer than its surge time (a barge on 10 m lines) is planned
        // over as much of its path as the tank's is (docs/results.md, "The MPC at field
        // scale"), up to DEFAULT_HORIZON_MAX steps
        if !stated.has("horizon") && !stated.has("step") {
            scales.check().map_err(ControlError)?;
            let h = (self.p.horizon as f64 * scales.lookahead_steps() - 1e-9).ceil();
            self.p.horizon = (h as usize).clamp(self.p.horizon, DEFAULT_HORIZON_MAX);
        }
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
        self.slots.reset(plant, seed)?;
        self.regrouping = false;
        self.far_since = f64::NAN;
        self.cable_mean = scales.length;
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
        let mut replanned = false;
        match load {
            None => {
                cmd.idle();
                w.t_plan.fill(0.0);
            }
            Some(load) => {
                let c = match w.observer.as_mut() {
                    Some(ob) => ob.update(&load, &w.meas, &obs.cables, &obs.last_applied),
                    None => Vector2::zeros(),
                };
                w.measure(&load, c);
                // a load this far from its reference is towed back on slots, not planned for
                if p.regroup > 0.0 {
                    let off = (obs.reference.position - load.position).norm();
                    let lost = p.regroup * self.cable_mean;
                    if off <= lost {
                        self.far_since = f64::NAN;
                    } else if self.far_since.is_nan() {
                        self.far_since = obs.t;
                    }
                    self.regrouping = if self.regrouping {
                        off > REGROUP_EXIT * lost
                    } else {
                        obs.t - self.far_since >= p.regroup_time
                    };
                }
                if self.regrouping {
                    // inside the thrust box, as every plan is: the actuators never clamp
                    for (i, m) in w.meas.iter().enumerate() {
                        let c = self.slots.vehicle_command(i, m, &obs.reference);
                        cmd.vehicles[i] = w.veh[i].in_box(c.force, c.torque);
                    }
                    // the hand-back plans from nothing, as the first tick does
                    w.planned = false;
                    w.ubar.fill(0.0);
                    w.t_plan.fill(0.0);
                } else {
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
                    let (o, it) = w.solve_passes(p, &applied_now, passes);
                    outcome = o;
                    iters += it;
                    replanned = outcome.failed() && w.planned;
                    if replanned {
                        // the plan carried from the last tick led the prediction astray (a heavy
                        // load that coasts, turning the boats across their lines): plan this tick
                        // from nothing, as the first, rather than idle it
                        w.ubar.fill(0.0);
                        let (o, it) = w.solve_passes(p, &applied_now, p.first_passes);
                        outcome = o;
                        iters += it;
                    }
                    w.applied = applied_now;
                    let failed = outcome.failed();
                    if failed {
                        // even a plan from nothing led the prediction into a singular or unsolvable
                        // place: drop it and idle this tick; the next starts again from nothing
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
                        cmd.vehicles[i] = w.veh[i].in_box(w.plan[2 * i], w.plan[2 * i + 1]);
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
        }
        for i in 0..nv {
            diag.set(&w.names[i], w.t_plan[i]);
        }
        diag.set("flag_regrouping", self.regrouping as u8 as f64);
        let code = match outcome {
            QpOutcome::Hard => 0.0,
            QpOutcome::Soft => 1.0,
            QpOutcome::Fallback => 2.0,
            QpOutcome::Singular => 3.0,
        };
        diag.set("qp_status", code);
        diag.set("qp_iterations", iters as f64);
        diag.set("substeps", w.substeps as f64);
        diag.set("flag_qp_soft", (outcome == QpOutcome::Soft) as u8 as f64);
        diag.set("flag_qp_failed", outcome.failed() as u8 as f64);
        diag.set("flag_replanned", replanned as u8 as f64);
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
