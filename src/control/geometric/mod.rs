//! `geometric`: the reference paper's differential-geometric towing controller, done right
//! (Hajieghrary, Kularatne & Hsieh; corrected model in docs/model.md).
//!
//! 1. Load tracking by backstepping on the load's surge acceleration a = v̇ and yaw acceleration
//!    α = ω̇ (model notes §4.2), with the Lyapunov function
//!    V = ½(e1² + e2²) + (1 − cos e3)/k2 + z1²/(2λ1) + z2²/(2k2λ2), non-increasing in closed loop.
//! 2. The inverse problem (§3.4): the net cable force the load needs,
//!    F_c = (M a + c_v v) u + ((J α + c_ω ω)/d) n, distributed over the cables
//!    (`allocation`), then each vehicle's surge force from the constrained dynamics,
//!    f_i = m_i(β_i a + γ_i α + η_i ω̇_i + κ_i) + c_{v,i} v_i + T_i b_i/l_i.
//! 3. Vehicle torque by a linear heading controller towards either the paper's heading (parallel
//!    to the reference tangent) or the cable-angle law that holds the formation (§4.3), plus the
//!    planned tension's moment about the hull centre, T_i h_i e_i/l_i.
//!
//! Beyond the paper (each a parameter; `Params::paper()` / the registered `geometric_paper` is
//! the published law, as corrected; docs/controllers.md, "The extended law"): `hitch = "model"`
//! puts the cable at the plant description's hitch h_i on the vehicle's axis (docs/model.md,
//! "The hitch"; the paper's h = 0), `drag = "full"` feeds forward the described quadratic surge
//! and yaw drag too, `tension_gain` closes a loop on the measured tension of taut cables around
//! the feedforward surge force, `tension_aware` plans an infeasible demand for the load
//! accelerations the allocated tensions give, `turn_max` bounds the backstepping's yaw-rate
//! correction, `formation_turn` turns the formation into the reference's turns, `clearance`
//! turns each vehicle only as far as keeps its hull clear of the others' (`super::clearance`),
//! `slot_margin` widens the fan where a turn would bring the hulls together, `slack_swing`
//! carries a vehicle the cable law cannot steer across its cable by its surge while that cable
//! is measured slack (the taut-cable surge plan does not hold there),
//! `current = "estimate"` runs the law in the frame of the estimated water
//! (`super::current`), `line_drag` feeds forward the drag and mass of a cable that lies in the
//! water (a chain: `super::line`) and holds each such line at the chord its planned tension
//! gives it (`chord_omega_n`, `bow_max`), steering a vehicle hitched off its centre no faster
//! than such a line can swing (`heading_mode_fraction`), and `governor` retimes the reference where the
//! demand is out of what the cables and thrusters give (`governor`).
//!
//! Guards report instead of producing huge numbers: `flag_b_small` (|b_i|/l_i < 0.3: a vehicle
//! nearly perpendicular to its cable), `flag_b_singular` (< 0.1: its thrust no longer acts on the
//! cable; the inverse-dynamics terms are dropped for it), `flag_infeasible` (no tensions in
//! [T_min, T_max] give F_c: soft allocation), `flag_no_yaw_authority` (|d| < 1 mm),
//! `flag_cable_slow` (the cable-angle law could not steer a vehicle by its cable and held it
//! parallel to the load), `flag_slack_swing` (such a vehicle, its cable slack, was swung).
//!
//! The parts: `params` (the parameters, the published law's values and their validation),
//! `heading` (the cable-angle law and the heading loop), `fan` (the formation's turn and the
//! fan's widening), `law` (one evaluation of the law: backstepping, allocation, each vehicle's
//! heading, torque and surge force), `governor` (the reference's retiming); this file holds
//! the controller's state and its tick.

mod fan;
mod governor;
mod heading;
mod law;
mod params;

use nalgebra::{DVector, Vector2};

use super::clearance::Placed;
use super::current::CurrentObserver;
use super::line::LineLoad;
use super::tow_model;
use super::HeldMeasurements;
use super::{
    formation_angles, BodyMeasurement, Command, ControlError, Controller, Diagnostics, HullOutline,
    Observation, PlantInfo, ReferenceSample,
};
use crate::control::after_reset;
use crate::geometry::{CableTerms, TowModel};
use crate::world::LineInfo;

pub use fan::formation_turn;
pub use heading::{heading_torque, CableAngleLaw, CableHeading};
pub use params::{paper_params, CurrentModel, DragModel, HeadingLaw, Hitch, Params};

/// The `geometric` controller (and `geometric_paper`, the published law): backstepping on the load,
/// tension allocation, each vehicle's surge force and heading.
pub struct Geometric {
    /// The parameters as built; `p`, those of the run: `given` carried to the world at reset.
    given: Params,
    p: Params,
    model: Option<TowModel>,
    attach: Vec<Vector2<f64>>,
    phi_star: Vec<f64>,
    held: HeldMeasurements,
    meas: Vec<BodyMeasurement>,
    q: DVector<f64>,
    nu: DVector<f64>,
    rho: Vec<Vector2<f64>>,
    terms: Vec<CableTerms>,
    tensions: Vec<f64>,
    names: Vec<String>,
    /// Cables the allocation may use (all, for the plain controller): `geometric_recovery`
    /// takes slack cables out while their vehicles re-tension them.
    pub(crate) active: Vec<bool>,
    /// When the demand is infeasible, compute the vehicles' forces from the load accelerations
    /// the allocated tensions actually produce (tension-aware), not from the unreachable demand.
    pub(crate) consistent: bool,
    /// Subtracted from the reference's position (m) and heading (rad): `geometric_recovery`
    /// hands back from a slack episode with the error it left, fading it out.
    pub(crate) reference_offset: (Vector2<f64>, f64),
    rho_active: Vec<Vector2<f64>>,
    t_active: Vec<f64>,
    /// The cables' measured tensions of this tick (empty when the law is evaluated directly).
    measured: Vec<f64>,
    /// The current estimate, with `current = "estimate"` or `"load"` (set at reset).
    observer: Option<CurrentObserver>,
    /// Each vehicle's hull, its hitch on its axis (m), and where the hulls were measured.
    hulls: Vec<HullOutline>,
    hitch_x: Vec<f64>,
    placed: Vec<Placed>,
    near: Vec<Placed>,
    /// Each vehicle's heading-loop natural frequency (rad/s), capped by its thrusters' lag.
    omega_n: Vec<f64>,
    /// The vehicles by nominal cable angle, the fan's middle angle (rad, midway between its
    /// edges), and each one's cable length (m): the neighbours, the centre and the radii for
    /// [`Geometric::fan_scale`].
    fan_order: Vec<usize>,
    fan_mid: f64,
    cable_len: Vec<f64>,
    /// Each cable's own drag (`line_drag`; all dry on ropes), its attach point on its vehicle
    /// (m, vehicle frame) and the drag's load on its ends this tick.
    lines: Vec<LineInfo>,
    line_attach: Vec<Vector2<f64>>,
    line_loads: Vec<LineLoad>,
    /// Each line's chord rate this tick (m/s, the hitch's velocity along the chord).
    chord_rate: Vec<f64>,
    /// The reference governor's time and rate, the reference it retimes, and each vehicle's
    /// thrusters (whose limits the governor keeps the demand within).
    governor: governor::Governor,
    spec: Option<crate::trajectory::ReferenceSpec>,
    thrusters: Vec<crate::world::Thrusters>,
}

/// What one evaluation of the law produced (also logged as diagnostics).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LawReport {
    /// Along-track error: the reference position minus the load's, along the load's surge axis (m).
    pub e1: f64,
    /// Cross-track error: the reference position minus the load's, along the load's left normal
    /// (m).
    pub e2: f64,
    /// Heading error: the reference heading minus the load's, wrapped to (−π, π] (rad).
    pub e3: f64,
    /// The Lyapunov function V = ½(e1² + e2²) + (1 − cos e3)/k2 + z1²/(2λ1) + z2²/(2k2λ2)
    /// (non-increasing in closed loop).
    pub lyapunov: f64,
    /// The load surge acceleration planned for (m/s²): the backstepping's, or the one the allocated
    /// tensions give when the demand was infeasible and `tension_aware` is on.
    pub a: f64,
    /// The load yaw acceleration planned for (rad/s², counter-clockwise), as `a`.
    pub alpha: f64,
    /// No tensions in [t_min, t_max] give the net cable force the load needs: the allocation was
    /// soft.
    pub infeasible: bool,
    /// How far the allocated tensions' net force falls short of the one asked, |Σ T_i ρ_i − F_c|
    /// (N; 0 when feasible).
    pub shortfall: f64,
    /// Some vehicle has |b_i|/l_i < 0.3: it is nearly perpendicular to its cable.
    pub b_small: bool,
    /// Some vehicle has |b_i|/l_i < 0.1: its thrust no longer acts on its cable, and its
    /// inverse-dynamics terms were dropped.
    pub b_singular: bool,
    /// The load's tow offset |d| < 1 mm: the cables cannot turn the load, and no yaw force was
    /// asked of them.
    pub no_yaw_authority: bool,
    /// A vehicle's heading was held short of its law's to keep its hull clear.
    pub clearance: bool,
    /// A vehicle's attach point moved along its cable slower than `v_min`: the cable-angle law
    /// held it parallel to the load instead of steering its cable angle.
    pub cable_slow: bool,
    /// A vehicle in the blind spot with its cable slack was swung across it by its surge
    /// (`slack_swing`).
    pub slack_swing: bool,
}

impl LawReport {
    /// A tick without measurements: no errors to report (zeros: diagnostics are finite), no
    /// guard tripped. Every diagnostic is still set, since the log's columns are the names of
    /// the first tick.
    pub const IDLE: LawReport = LawReport {
        e1: 0.0,
        e2: 0.0,
        e3: 0.0,
        lyapunov: 0.0,
        a: 0.0,
        alpha: 0.0,
        infeasible: false,
        shortfall: 0.0,
        b_small: false,
        b_singular: false,
        no_yaw_authority: false,
        clearance: false,
        cable_slow: false,
        slack_swing: false,
    };
}

impl Geometric {
    /// The parameters of the run (after `reset`: carried to the world).
    pub fn params(&self) -> &Params {
        &self.p
    }
}

impl Geometric {
    /// One evaluation of the law on the tick's reference, or with the governor on, on the
    /// reference retimed to the largest feasible rate of its band (`governor`); `current`:
    /// the estimated water's velocity the measurements were moved into.
    fn governed(
        &mut self,
        load: &BodyMeasurement,
        meas: &[BodyMeasurement],
        obs: &Observation,
        current: Option<Vector2<f64>>,
        out: &mut [crate::control::Wrench],
    ) -> Result<LawReport, ControlError> {
        let in_water = |r: &ReferenceSample| match current {
            Some(c) => ReferenceSample::from_derivatives(
                r.t,
                r.position,
                r.velocity - c,
                r.acceleration,
                r.jerk,
            ),
            None => *r,
        };
        if !self.p.governor {
            return self.law(load, meas, &in_water(&obs.reference), out);
        }
        let set = governor::Settings {
            govern_time: self.p.govern_time,
            catch_time: self.p.catch_time,
            speed_min: self.p.speed_min,
            speed_max: self.p.speed_max,
        };
        let band = self.governor.advance(obs.t, &set);
        // the reference at the governed time, sampled once: the rates only scale it (and a
        // spline's spec is not cloned per tick)
        let base = after_reset(&self.spec)?.sample(self.governor.tau());
        // the largest rate in the band whose demand is within reach, else the one nearest to
        // it (the least `reach`: cables asked past t_max, surges beyond the thrusters)
        let mut best = (f64::INFINITY, band.1);
        for s in governor::Governor::tries(band) {
            let r = governor::retimed(&base, obs.t, s);
            let rep = self.law(load, meas, &in_water(&r), out)?;
            let excess = self.reach(&rep, out);
            if excess <= governor::REACH_TOLERANCE {
                self.governor.rate = s;
                return Ok(rep);
            }
            if excess < best.0 {
                best = (excess, s);
            }
            if band.0 == band.1 {
                break;
            }
        }
        let s = best.1;
        self.governor.rate = s;
        let r = governor::retimed(&base, obs.t, s);
        self.law(load, meas, &in_water(&r), out)
    }

    /// How far the last evaluation's demand is beyond what a slower reference would bring
    /// within reach: the allocation's shortfall over `t_max` when a cable is at `t_max` (a
    /// pull too strong; a shortfall with every cable below it is a push, which a slower
    /// reference does not remove, nor does measurement noise), plus each vehicle's thruster
    /// surge excess over its range. Up to [`governor::REACH_TOLERANCE`]: within reach.
    fn reach(&self, rep: &LawReport, out: &[crate::control::Wrench]) -> f64 {
        let pulled = rep.infeasible && self.tensions.iter().any(|t| *t >= self.p.t_max);
        let mut excess = if pulled {
            rep.shortfall / self.p.t_max
        } else {
            0.0
        };
        for (w, th) in out.iter().zip(&self.thrusters) {
            excess += governor::thrust_excess(th, w);
        }
        excess
    }
}

impl Controller for Geometric {
    fn reset(&mut self, plant: &PlantInfo, _seed: u64) -> Result<(), ControlError> {
        use crate::control::scale::{Carried, Scales};
        self.p = self
            .given
            .carried(Scales::of(plant))
            .map_err(ControlError)?;
        Geometric::check(&self.p).map_err(|e| {
            ControlError(format!(
                "{}, once the values not stated are carried to this world's scales: state them",
                e.0
            ))
        })?;
        let nv = plant.vehicles.len();
        let tow = plant
            .vehicles
            .first()
            .map(|v| v.load_attach)
            .unwrap_or_else(Vector2::zeros);
        if tow.y != 0.0 {
            return Err(ControlError(
                "geometric needs the tow point on the load's axis (tow_point = [d, 0])".into(),
            ));
        }
        if self.p.hitch == Hitch::Model && plant.vehicles.iter().any(|v| v.vehicle_attach.y != 0.0)
        {
            return Err(ControlError(
                "geometric with hitch = \"model\" needs every hitch on its vehicle's axis \
                 (vehicle_attach = [h, 0]); hitch = \"paper\" takes any"
                    .into(),
            ));
        }
        if plant.vehicles.iter().any(|v| v.load_attach != tow) {
            return Err(ControlError(
                "geometric needs every cable at the one tow point of the paper's model".into(),
            ));
        }
        self.phi_star = formation_angles(&self.p.cable_angles, nv)?;
        let quad = match self.p.drag {
            DragModel::Full => 1.0,
            DragModel::Linear => 0.0,
        };
        let model = tow_model(plant, quad, self.p.hitch == Hitch::Model);
        // the offset from the measured hull centre to the model's vehicle point
        self.attach = plant
            .vehicles
            .iter()
            .map(|v| match self.p.hitch {
                Hitch::Model => Vector2::zeros(),
                Hitch::Paper => v.vehicle_attach,
            })
            .collect();
        self.q = DVector::zeros(3 + 3 * nv);
        self.nu = DVector::zeros(2 + nv);
        self.rho = vec![Vector2::zeros(); nv];
        self.terms = vec![CableTerms::default(); nv];
        self.tensions = vec![0.0; nv];
        self.active = vec![true; nv];
        self.rho_active = Vec::with_capacity(nv);
        self.t_active = Vec::with_capacity(nv);
        self.measured = Vec::with_capacity(nv);
        self.observer = self.p.current.observer(plant, self.p.current_time);
        self.hulls = plant.vehicles.iter().map(|v| v.hull).collect();
        self.hitch_x = plant.vehicles.iter().map(|v| v.vehicle_attach.x).collect();
        self.placed = vec![Placed::default(); nv];
        self.near = Vec::with_capacity(nv);
        // a heading loop faster than the thrusters can follow chases its own lag
        self.omega_n = plant
            .vehicles
            .iter()
            .map(|v| {
                let (c, lag) = (self.p.lag_bandwidth, v.thrusters.lag);
                if c > 0.0 && lag > 0.0 {
                    self.p.heading_omega_n.min(c / lag)
                } else {
                    self.p.heading_omega_n
                }
            })
            .collect();
        self.fan_order = (0..nv).collect();
        let phi = &self.phi_star;
        self.fan_order.sort_by(|&a, &b| phi[b].total_cmp(&phi[a]));
        self.fan_mid = match (self.fan_order.first(), self.fan_order.last()) {
            (Some(&hi), Some(&lo)) => 0.5 * (phi[hi] + phi[lo]),
            _ => 0.0,
        };
        self.cable_len = plant.vehicles.iter().map(|v| v.cable_length).collect();
        self.lines = plant
            .vehicles
            .iter()
            .map(|v| {
                if self.p.line_drag {
                    v.line
                } else {
                    LineInfo::default()
                }
            })
            .collect();
        self.line_attach = plant.vehicles.iter().map(|v| v.vehicle_attach).collect();
        self.model = Some(if self.lines.iter().all(|l| l.is_dry()) {
            model
        } else {
            super::line::with_line_mass(model, &self.lines, &self.cable_len)
        });
        self.line_loads = vec![LineLoad::default(); nv];
        self.chord_rate = vec![0.0; nv];
        self.governor = governor::Governor::default();
        self.spec = Some(plant.reference.clone());
        self.thrusters = plant.vehicles.iter().map(|v| v.thrusters).collect();
        self.held = HeldMeasurements::new(nv);
        self.meas = vec![BodyMeasurement::default(); nv];
        self.names = (0..nv).map(|i| format!("T{i}_plan")).collect();
        Ok(())
    }

    fn update(
        &mut self,
        obs: &Observation,
        cmd: &mut Command,
        diag: &mut Diagnostics,
    ) -> Result<(), ControlError> {
        self.held.update(obs);
        self.measured.clear();
        if obs.cables.len() == self.tensions.len() {
            // a slack cable's zero says nothing the feedforward can correct: no loop on it
            self.measured.extend(
                obs.cables
                    .iter()
                    .map(|c| if c.taut { c.tension } else { f64::NAN }),
            );
        }
        let mut meas = std::mem::take(&mut self.meas);
        let mut held = self.held.complete(&mut meas);
        if self.p.predict {
            held = held.map(|l| l.predicted(obs.t));
            for m in meas.iter_mut() {
                *m = m.predicted(obs.t);
            }
        }
        let rep = match held {
            Some(mut load) => {
                // the law runs in the frame moving with the estimated water: velocities and
                // the reference's velocity through it (positions and errors are the same)
                let c = match self.observer.as_mut() {
                    Some(ob) => {
                        let c = ob.update(&load, &meas, &obs.cables, &obs.last_applied);
                        load.velocity -= c;
                        for m in meas.iter_mut() {
                            m.velocity -= c;
                        }
                        Some(c)
                    }
                    None => None,
                };
                self.governed(&load, &meas, obs, c, &mut cmd.vehicles)
            }
            None => {
                cmd.idle(); // nothing measured yet: hold still
                Ok(LawReport::IDLE)
            }
        };
        self.meas = meas;
        let rep = rep?;
        diag.set("lyapunov", rep.lyapunov);
        diag.set("e1", rep.e1);
        diag.set("e2", rep.e2);
        diag.set("e3", rep.e3);
        diag.set("a", rep.a);
        diag.set("alpha", rep.alpha);
        for i in 0..self.tensions.len() {
            diag.set(&self.names[i], self.tensions[i]);
        }
        diag.set("alloc_soft", rep.infeasible as u8 as f64);
        diag.set("flag_infeasible", rep.infeasible as u8 as f64);
        diag.set("flag_b_small", rep.b_small as u8 as f64);
        diag.set("flag_b_singular", rep.b_singular as u8 as f64);
        diag.set("flag_no_yaw_authority", rep.no_yaw_authority as u8 as f64);
        if self.p.heading_law == HeadingLaw::CableAngle {
            diag.set("flag_cable_slow", rep.cable_slow as u8 as f64);
            if self.p.slack_swing > 0.0 {
                diag.set("flag_slack_swing", rep.slack_swing as u8 as f64);
            }
        }
        if self.p.clearance > 0.0 {
            diag.set("flag_clearance", rep.clearance as u8 as f64);
        }
        if self.p.governor {
            diag.set("governor_rate", self.governor.rate);
            diag.set("governor_delay", self.governor.delay);
        }
        if let Some(ob) = &self.observer {
            let c = ob.estimate();
            diag.set("current_x", c.x);
            diag.set("current_y", c.y);
        }
        Ok(())
    }
}
