//! `geometric_recovery`: the geometric controller with slack recovery (beyond the paper, which
//! assumes taut cables and leaves slack to future work).
//!
//! Each vehicle is in one of four modes, judged from the measured poses (not from the plant's
//! cable state, which a real team would not have; a line that lies in the water is not slack
//! while its tension sensor reads it taut, since its chord is short of its length whenever its
//! drag bows it):
//! - *tracking*: the paper's law ([`Geometric`]); its allocation uses only the cables in this
//!   mode, and it is tension-aware: when the demand is infeasible the vehicles plan for the load
//!   acceleration the allocated tensions (all in [T_min, T_max]) produce, instead of braking or
//!   pushing for one the cables cannot give — which is what slackens the plain controller's cables;
//! - *recovering* (slack l − |r| above `slack_enter`·l): the vehicle points along its cable,
//!   away from the load, and moves so that its cable end follows the load's tow point plus an
//!   outward speed min(`speed`, `gain`·slack): bounded, and falling to a few mm/s as the slack
//!   closes, so the cable comes taut without jerking the load; below `slack_exit`·l it hands
//!   back to the tracking law;
//! - *regrouping*, the whole team at once, when any cable angle φ_i (in the load frame) is
//!   more than `angle_enter` from its nominal φ_i*: the formation is folding. With a cable far
//!   off its angle the vehicle's speed along the cable is too small for the cable-angle law to
//!   steer it back, and after a strong push on the load the vehicles end up beside or behind it,
//!   pulling the wrong way. The team then falls back on the virtual structure
//!   ([`FormationPd`]'s slot law: slots fixed to the reference, the load towed as a trailer),
//!   which does not depend on the cable angles, until every angle is within `angle_exit`; then
//!   back to tracking (or recovering, if a cable is slack). Regrouping early, at a 46° error by
//!   default, matters: entered late (> 1 rad) the slots are behind the vehicles, which then pull
//!   outwards against each other on either side of the load and stay there;
//! - *broken* (the cable reports broken): left out of the allocation for good; the vehicle stops.
//!
//! Parameters: every `geometric` parameter, plus the recovery ones below, in one table
//! `[controller.params.geometric_recovery]`.

use nalgebra::Vector2;
use serde::Deserialize;

use super::formation_pd::{FormationPd, Params as SlotParams};
use super::geometric::{heading_torque, Geometric, Params as LawParams};
use super::scale::{carried, from_table, Carried, Scales, Stated};
use super::{
    check_positive, perp, rot, wrap_angle, BodyMeasurement, Command, ControlError, Controller,
    Diagnostics, HeldMeasurements, Observation, PlantInfo, Wrench,
};
use crate::world::Drag;

/// The recovery's own parameters.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RecoveryParams {
    /// Slack (fraction of the cable length) above which a vehicle starts recovering. Well above
    /// the few per cent a start's transient gives, which the tracking law takes back itself.
    pub slack_enter: f64,
    /// Slack (fraction of the cable length) below which it hands back to the tracking law.
    pub slack_exit: f64,
    /// Largest outward speed of the cable end relative to the tow point (m/s).
    pub speed: f64,
    /// Outward speed per metre of slack (1/s): sets how gently the cable comes taut.
    pub gain: f64,
    /// Bandwidth of the surge-speed loop while recovering (1/s).
    pub speed_gain: f64,
    /// While a vehicle recovers, the tracking law's reference is shifted onto the load; after
    /// the hand-back the shift fades out with this time constant (s), so the error the slack
    /// episode left is closed smoothly instead of by a saturating demand.
    pub return_time: f64,
    /// Cable-angle error (rad) above which the team regroups on the virtual structure.
    pub angle_enter: f64,
    /// Cable-angle error (rad) below which every cable must be for the team to hand back.
    pub angle_exit: f64,
    /// Which values the user stated: the others are the tank's defaults, carried to the world
    /// at reset (`crate::control::scale`). Not a table key.
    #[serde(skip)]
    pub stated: Stated,
}

carried!(RecoveryParams {
    speed: Speed,
    gain: Rate,
    speed_gain: Rate,
    return_time: Time,
});

impl Default for RecoveryParams {
    fn default() -> Self {
        RecoveryParams {
            slack_enter: 0.10,
            slack_exit: 0.005,
            speed: 0.05,
            gain: 2.0,
            speed_gain: 4.0,
            return_time: 4.0,
            angle_enter: 0.8,
            angle_exit: 0.3,
            stated: Stated::All,
        }
    }
}

const RECOVERY_KEYS: [&str; 8] = [
    "slack_enter",
    "slack_exit",
    "speed",
    "gain",
    "speed_gain",
    "return_time",
    "angle_enter",
    "angle_exit",
];

/// What a vehicle is doing.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// Following the geometric law, its cable in the allocation.
    Tracking,
    /// Re-tensioning a slack cable: pointing along it, away from the load, out of the allocation.
    Recovering,
    /// The whole team on the virtual-structure slots while the formation's cable angles are too far
    /// off.
    Regrouping,
    /// Its cable broke: out of the allocation for good, the vehicle stopped.
    Broken,
}

struct VehicleConsts {
    mass: f64,
    inertia: f64,
    drag: Drag,
    length: f64,
    attach: Vector2<f64>,
    /// The cable lies in the water (a chain): its chord is not a slack measure.
    wet: bool,
}

/// The `geometric_recovery` controller: the geometric law plus slack recovery and regrouping, one
/// [`Mode`] per vehicle.
pub struct GeometricRecovery {
    law: Geometric,
    /// The virtual structure the team falls back on while it regroups.
    fallback: FormationPd,
    /// The parameters as built; `rp`, those of the run (carried to the world at reset).
    given_rp: RecoveryParams,
    rp: RecoveryParams,
    omega_n: f64,
    zeta: f64,
    tow: Vector2<f64>,
    vehicles: Vec<VehicleConsts>,
    modes: Vec<Mode>,
    slack: Vec<f64>,
    /// Each cable as measured: tow point → cable end on the vehicle (m).
    cable: Vec<Vector2<f64>>,
    held: HeldMeasurements,
    meas: Vec<BodyMeasurement>,
    names: Vec<[String; 2]>,
    /// Fade factor of the reference shift per control period.
    fade: f64,
}

impl GeometricRecovery {
    /// Builds from one parameter table holding the law's and the recovery's keys.
    pub fn from_table(t: &toml::Table) -> Result<Self, crate::control::ParamError> {
        let mut law = t.clone();
        let mut rec = toml::Table::new();
        for k in RECOVERY_KEYS {
            if let Some(v) = law.remove(k) {
                rec.insert(k.to_string(), v);
            }
        }
        let mut made = Self::new(from_table(&law)?, from_table(&rec)?)?;
        // the virtual structure it falls back on is formation_pd at its defaults: carried
        made.fallback = FormationPd::new(SlotParams {
            cable_angles: made.law.params().cable_angles.clone(),
            stated: Stated::Keys(Vec::new()),
            ..SlotParams::default()
        })?;
        Ok(made)
    }

    /// The controller with the law's parameters `lp` and the recovery's `rp`; refuses values out of
    /// range.
    pub fn new(lp: LawParams, rp: RecoveryParams) -> Result<Self, crate::control::ParamError> {
        check_positive(&[
            ("slack_enter", rp.slack_enter),
            ("slack_exit", rp.slack_exit),
            ("speed", rp.speed),
            ("gain", rp.gain),
            ("speed_gain", rp.speed_gain),
            ("return_time", rp.return_time),
            ("angle_enter", rp.angle_enter),
            ("angle_exit", rp.angle_exit),
        ])?;
        if rp.angle_exit >= rp.angle_enter || rp.angle_enter >= std::f64::consts::PI {
            return Err(format!(
                "need 0 < angle_exit < angle_enter < π (got {} and {})",
                rp.angle_exit, rp.angle_enter
            )
            .into());
        }
        if rp.slack_exit >= rp.slack_enter || rp.slack_enter >= 1.0 {
            return Err(format!(
                "need 0 < slack_exit < slack_enter < 1 (got {} and {})",
                rp.slack_exit, rp.slack_enter
            )
            .into());
        }
        let (omega_n, zeta) = (lp.heading_omega_n, lp.heading_zeta);
        let fallback = FormationPd::new(SlotParams {
            cable_angles: lp.cable_angles.clone(),
            ..SlotParams::default()
        })?;
        let mut law = Geometric::new(lp)?;
        law.consistent = true;
        Ok(GeometricRecovery {
            law,
            fallback,
            given_rp: rp.clone(),
            rp,
            omega_n,
            zeta,
            tow: Vector2::zeros(),
            vehicles: Vec::new(),
            modes: Vec::new(),
            slack: Vec::new(),
            cable: Vec::new(),
            held: HeldMeasurements::default(),
            meas: Vec::new(),
            names: Vec::new(),
            fade: 1.0,
        })
    }

    /// Each vehicle's current mode.
    pub fn modes(&self) -> &[Mode] {
        &self.modes
    }

    /// The recovery command of vehicle `i`: point along the cable, cable end at the tow point's
    /// velocity plus a bounded outward speed.
    fn recover(&self, i: usize, load: &BodyMeasurement, m: &BodyMeasurement) -> Wrench {
        let c = &self.vehicles[i];
        let tow_off = rot(load.heading) * self.tow;
        let tow_vel = load.velocity + load.yaw_rate * perp(tow_off);
        let fwd = super::unit(m.heading);
        let r = self.cable[i];
        let rho = if r.norm() > 1e-9 { r / r.norm() } else { fwd };
        let out = (self.rp.gain * self.slack[i] * c.length).min(self.rp.speed);
        let want = tow_vel + out * rho;
        let surge = m.velocity.dot(&fwd);
        let force = c.mass * self.rp.speed_gain * (want.dot(&fwd) - surge)
            + c.drag.xu * surge
            + c.drag.xuu * surge.abs() * surge;
        let torque = heading_torque(
            c.inertia,
            c.drag.nr,
            self.omega_n,
            self.zeta,
            m,
            (rho.y.atan2(rho.x), 0.0, 0.0),
        );
        Wrench { force, torque }
    }
}

impl Controller for GeometricRecovery {
    fn reset(&mut self, plant: &PlantInfo, seed: u64) -> Result<(), ControlError> {
        self.law.reset(plant, seed)?;
        self.rp = self
            .given_rp
            .carried(Scales::of(plant))
            .map_err(ControlError)?;
        // the heading loops run at the law's (carried) frequency
        self.omega_n = self.law.params().heading_omega_n;
        self.fallback.reset(plant, seed)?;
        let n = plant.vehicles.len();
        self.tow = plant
            .vehicles
            .first()
            .map(|v| v.load_attach)
            .unwrap_or_else(Vector2::zeros);
        self.vehicles = plant
            .vehicles
            .iter()
            .map(|v| VehicleConsts {
                mass: v.body.mass,
                inertia: v.body.inertia,
                drag: v.body.drag,
                length: v.cable_length,
                attach: v.vehicle_attach,
                wet: !v.line.is_dry(),
            })
            .collect();
        self.modes = vec![Mode::Tracking; n];
        self.fade = (-plant.control_period / self.rp.return_time).exp();
        self.law.reference_offset = (Vector2::zeros(), 0.0);
        self.slack = vec![0.0; n];
        self.cable = vec![Vector2::zeros(); n];
        self.held = HeldMeasurements::new(n);
        self.meas = vec![BodyMeasurement::default(); n];
        self.names = (0..n)
            .map(|i| [format!("mode{i}"), format!("slack{i}")])
            .collect();
        Ok(())
    }

    fn update(
        &mut self,
        obs: &Observation,
        cmd: &mut Command,
        diag: &mut Diagnostics,
    ) -> Result<(), ControlError> {
        self.held.update(obs);
        let Some(load) = self.held.complete(&mut self.meas) else {
            // nothing measured yet: the law holds still
            self.law.update(obs, cmd, diag)?;
            self.report(false, diag);
            return Ok(());
        };
        let tow = load.position + rot(load.heading) * self.tow;
        let (mut folded, mut home) = (false, true);
        let fan = self.law.fan_for(&obs.reference);
        for i in 0..self.modes.len() {
            let v = &self.vehicles[i];
            let m = &self.meas[i];
            self.cable[i] = m.position + rot(m.heading) * v.attach - tow;
            // slack as a fraction of the cable length, from the measured poses; a line in the
            // water bows under its drag while it pulls end to end (its chord well short of its
            // length: the 50 g/m line at 2–9 cm off its path, read as slack and re-tensioned),
            // so one its tension sensor reads taut is not slack
            let taut = v.wet && obs.cables.get(i).is_some_and(|c| c.taut);
            self.slack[i] = if taut {
                0.0
            } else {
                1.0 - self.cable[i].norm() / v.length
            };
            let psi = self.cable[i].y.atan2(self.cable[i].x);
            let nominal = self
                .law
                .nominal_angle(i, self.cable[i].norm(), &obs.reference, fan);
            let err = wrap_angle(psi - load.heading - nominal);
            if obs.cables.get(i).is_some_and(|c| c.broken) {
                self.modes[i] = Mode::Broken;
            }
            if self.modes[i] != Mode::Broken {
                folded |= err.abs() > self.rp.angle_enter;
                home &= err.abs() < self.rp.angle_exit;
            }
        }
        // the team regroups together: one folded vehicle is enough to leave the law's domain
        let regrouping = self.modes.contains(&Mode::Regrouping);
        for i in 0..self.modes.len() {
            let slack = self.slack[i];
            self.modes[i] = match self.modes[i] {
                Mode::Broken => Mode::Broken,
                Mode::Regrouping if home && slack > self.rp.slack_enter => Mode::Recovering,
                Mode::Regrouping if home => Mode::Tracking,
                Mode::Regrouping => Mode::Regrouping,
                _ if folded && !regrouping => Mode::Regrouping,
                Mode::Tracking if slack > self.rp.slack_enter => Mode::Recovering,
                Mode::Recovering if slack < self.rp.slack_exit => Mode::Tracking,
                keep => keep,
            };
            self.law.active[i] = self.modes[i] == Mode::Tracking;
        }
        let r = &obs.reference;
        let regain = |m: &Mode| matches!(m, Mode::Recovering | Mode::Regrouping);
        self.law.reference_offset = if self.modes.iter().any(regain) {
            (
                r.position - load.position,
                wrap_angle(r.heading - load.heading),
            )
        } else {
            let (p, h) = self.law.reference_offset;
            (p * self.fade, h * self.fade)
        };
        self.law.update(obs, cmd, diag)?;
        let mut recovering = false;
        for i in 0..self.modes.len() {
            match self.modes[i] {
                Mode::Tracking => {}
                Mode::Recovering => {
                    recovering = true;
                    cmd.vehicles[i] = self.recover(i, &load, &self.meas[i]);
                }
                Mode::Regrouping => {
                    recovering = true;
                    cmd.vehicles[i] = self.fallback.vehicle_command(i, &self.meas[i], r);
                }
                Mode::Broken => {
                    // nothing to tow with: coast, damping the yaw rate
                    let (v, m) = (&self.vehicles[i], &self.meas[i]);
                    let torque = heading_torque(
                        v.inertia,
                        v.drag.nr,
                        self.omega_n,
                        self.zeta,
                        m,
                        (m.heading, 0.0, 0.0),
                    );
                    cmd.vehicles[i] = Wrench { force: 0.0, torque };
                }
            }
        }
        self.report(recovering, diag);
        Ok(())
    }
}

impl GeometricRecovery {
    /// Each vehicle's mode (0 tracking, 1 recovering, 2 broken, 3 regrouping) and slack fraction.
    fn report(&self, recovering: bool, diag: &mut Diagnostics) {
        for (i, names) in self.names.iter().enumerate() {
            let mode = match self.modes[i] {
                Mode::Tracking => 0.0,
                Mode::Recovering => 1.0,
                Mode::Broken => 2.0,
                Mode::Regrouping => 3.0,
            };
            diag.set(&names[0], mode);
            diag.set(&names[1], self.slack[i]);
        }
        diag.set("flag_recovering", recovering as u8 as f64);
    }
}
