//! `mpc`'s parameters (`[controller.params.mpc]`): the horizon, the weights of the cost, the
//! limits on the cables and on each vehicle's angle to its cable, the solver's settings, their
//! defaults, and their validation ([`Mpc::new`]).

use serde::Deserialize;

use super::Mpc;
use crate::control::formation_pd::{FormationPd, Params as SlotParams};
use crate::control::geometric::CurrentModel;
use crate::control::scale::{carried, Stated};
use crate::control::{check_non_negative, check_positive};

/// The hard QP's solver.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum QpMethod {
    /// Goldfarb and Idnani's dual active-set method (`dual`): the Hessian factored once a tick.
    ActiveSet,
    /// clarabel's interior-point method: the KKT system factored at every iteration.
    InteriorPoint,
}

/// Parameters of `mpc` (`[controller.params.mpc]`); every field has a default.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Params {
    /// Number of prediction steps H (2..=40). Unless `horizon` or `step` is stated, the tank's 7
    /// are extended at reset to look as far ahead, in the world's terms, as on the tank: by the
    /// slower of the tow's time T and the reference's L/V, in steps carried by the faster (24 on
    /// harbour_tow; at most 24 so extended, 40 stated).
    pub horizon: usize,
    /// Length of one prediction step (s): by default the tank's 2/7 s carried by the faster of
    /// T and L/V (the swing of the boats on their lines quickens as the load grows heavier, and
    /// a step carried by a heavy load's long T let the prediction run away from it).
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
    /// Weight on the load's yaw-rate error ((s/rad)²): by default the tank's for its pair,
    /// times `team_yaw_rate_factor` for a larger team.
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
    /// Lower tension limit on every cable at every step (N): by default the tank's 1 mN for its
    /// pair, shared over the team and lowered with the load's drag on a slower tow
    /// (`Dim::FloorForce`: 0.5 mN a cable for four boats on the tan curve, 0.4 mN for two at
    /// 4 cm/s).
    pub t_min: f64,
    /// Upper tension limit on every cable at every step (N).
    pub t_max: f64,
    /// Bound on each vehicle's angle to its cable at every step (rad, < π/2).
    pub eps_max: f64,
    /// Least gap between neighbouring hulls at every step (m; 0: no such rows), or their gap
    /// now where that is smaller.
    pub clearance: f64,
    /// Penalty per unit of tension-limit violation (in units of t_max) in the soft fallback QP.
    pub soft_penalty: f64,
    /// Nominal cable angles in the load frame (rad); symmetric defaults when omitted.
    pub cable_angles: Option<Vec<f64>>,
    /// How far the nominal formation turns into the reference's turns (as `geometric`'s).
    pub formation_turn: f64,
    /// The water's motion assumed (default `load`, the load's balance alone; `estimate`, as
    /// `geometric`'s default, bounded by the vehicles' surges; `none`: still water).
    pub current: CurrentModel,
    /// Time constant of the current estimate's low-pass (s).
    pub current_time: f64,
    /// How the hard QP is solved: `active_set` (default; the dual active-set method, exact at
    /// the rows it finds binding) or `interior_point` (clarabel, as before issue 31's fast MPC).
    pub qp: QpMethod,
    /// Iterations of the interior-point solver per QP (the soft fallback's, and the hard QP's
    /// with `qp = "interior_point"`).
    pub max_iter: u32,
    /// Linearise-and-solve passes on the first tick (later ticks: one).
    pub first_passes: usize,
    /// Hand the team over to `formation_pd`'s slots (fixed to the reference, the load towed as
    /// a trailer) while the load is farther than this from its reference, as a fraction of the
    /// mean cable length; back to the plan once it is within a quarter of that (0: never). A
    /// local plan cannot bring back a load that points away from where its reference went:
    /// the marina's hairpin start, where every pull in the plan's linearisation moved the
    /// pontoon away (57.8 m settled; docs/results.md, "The MPC hands a lost load to slots").
    pub regroup: f64,
    /// How long (s) the load must have stayed that far before the team hands over: a transient
    /// the plan brings back by itself is left to it (a 1 kg load that coasts passed 9 cm for
    /// 1.2 s and settled at 14.6 mm; handed over at once, 23.8 mm). Carried by the tow's time T.
    pub regroup_time: f64,
    /// Report each tick's solve wall time as `d_solve_time` (makes logs differ run to run).
    pub timing: bool,
    /// Which values the user stated: the others are the tank's defaults, carried to the world
    /// at reset (`crate::control::scale`; `step` too, which may then exceed the 1 s a stated
    /// one is held to). Not a table key.
    #[serde(skip)]
    pub stated: Stated,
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
            clearance: 0.01,
            soft_penalty: 1.0e3,
            cable_angles: None,
            formation_turn: 0.7,
            current: CurrentModel::Load,
            current_time: 1.0,
            qp: QpMethod::ActiveSet,
            max_iter: 50,
            first_passes: 1,
            regroup: 0.3,
            regroup_time: 2.0,
            timing: false,
            stated: Stated::All,
        }
    }
}

carried!(Params {
    step: InnerTime,
    q_position: PerLength2,
    q_speed: PerSpeed2,
    q_yaw_rate: Time2,
    q_vehicle_yaw_rate: Time2,
    t_min: FloorForce,
    t_max: Force,
    clearance: Hull,
    current_time: Time,
    regroup_time: Time,
});

/// The factor on the default yaw-rate weight for a team of `n` (1 for the tank's pair):
/// (n/2)³. Chosen on the standard suite (`mpc` alone, one seed, the tension floor shared over
/// the team): exponents 0 / 2 / 3 / 4 passed 100 / 122 / 126 / 122 of its 157 scenarios, a
/// weight of 300 for every team 123 (its two-boat runs changed both ways); scaling the
/// input costs with the team instead (as if the plan's effort were the load's wrench, not
/// each boat's) passed 101 and 98 (docs/results.md, "The MPC's tension floor and a larger team").
pub fn team_yaw_rate_factor(n: usize) -> f64 {
    let r = n.max(1) as f64 / 2.0;
    r * r * r
}

/// Most prediction steps (the QP's size grows with its square).
pub const MAX_HORIZON: usize = 40;

impl Mpc {
    /// The controller with parameters `p`; refuses a horizon outside 2..=[`MAX_HORIZON`] and values
    /// out of range.
    pub fn new(p: Params) -> Result<Self, crate::control::ParamError> {
        if !(2..=MAX_HORIZON).contains(&p.horizon) {
            return Err(format!(
                "horizon must be in 2..={MAX_HORIZON} steps (got {})",
                p.horizon
            )
            .into());
        }
        if !(1..=p.horizon).contains(&p.hold) {
            return Err(format!(
                "hold must be in 1..=horizon = {} steps (got {})",
                p.horizon, p.hold
            )
            .into());
        }
        check_positive(&[
            ("step", p.step),
            ("q_position", p.q_position),
            ("t_max", p.t_max),
            ("soft_penalty", p.soft_penalty),
            ("current_time", p.current_time),
        ])?;
        check_non_negative(&[
            ("clearance", p.clearance),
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
            ("regroup", p.regroup),
            ("regroup_time", p.regroup_time),
        ])?;
        if p.r_rate + p.r_effort <= 0.0 {
            return Err("r_rate + r_effort must be > 0 (the QP needs a cost on the inputs)".into());
        }
        if !(p.eps_max > 0.0 && p.eps_max < std::f64::consts::FRAC_PI_2) {
            return Err(format!("eps_max must be in (0, π/2) (got {})", p.eps_max).into());
        }
        if p.step > 1.0 {
            return Err(format!("step must be ≤ 1 s (got {})", p.step).into());
        }
        if !p.t_min.is_finite() || p.t_min < 0.0 || p.t_min > p.t_max {
            return Err(format!(
                "t_min must be in [0, t_max = {}] (got {})",
                p.t_max, p.t_min
            )
            .into());
        }
        if !p.formation_turn.is_finite() || !(0.0..=1.0).contains(&p.formation_turn) {
            return Err(format!(
                "formation_turn must be in [0, 1] (got {})",
                p.formation_turn
            )
            .into());
        }
        if !(1..=1000).contains(&p.max_iter) {
            return Err(format!("max_iter must be in 1..=1000 (got {})", p.max_iter).into());
        }
        if !(1..=20).contains(&p.first_passes) {
            return Err(format!("first_passes must be in 1..=20 (got {})", p.first_passes).into());
        }
        if let Some(a) = &p.cable_angles {
            if a.iter().any(|x| !x.is_finite()) {
                return Err("cable_angles must be finite".into());
            }
        }
        // the slots it hands over to: formation_pd at its defaults, carried to the world
        let slots = FormationPd::new(SlotParams {
            cable_angles: p.cable_angles.clone(),
            stated: Stated::Keys(Vec::new()),
            ..SlotParams::default()
        })?;
        Ok(Mpc {
            given: p.clone(),
            p,
            work: None,
            slots,
            regrouping: false,
            far_since: f64::NAN,
            cable_mean: 0.0,
        })
    }
}
