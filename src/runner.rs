//! The loop every harness shares: fixed dt, the controller called at the control rate with the
//! command held in between, thrusters downstream of the request, monitors that end a run with a
//! named termination, metrics every step and a log row at the log rate. Scheduled faults fire
//! and gusts are handed to the plant at the start of a step. `run`, and later `compare`,
//! `sweep` and `bench`, are thin layers over [`Runner`].

use std::io::Write;
use std::time::Instant;

use nalgebra::Vector2;

use crate::actuation::Actuators;
use crate::control::{
    CableReading, Command, Controller, Diagnostics, Observation, PlantInfo, Wrench,
};
use crate::disturbance::{step_window, Gusts};
use crate::metrics::{Metrics, MetricsAccumulator, Termination};
use crate::physics::RapierPlant;
use crate::plant::{CableCondition, Plant};
use crate::record::LogWriter;
use crate::sensing::Sensing;
use crate::world::{Fault, ThrusterSide, World};

/// Where a profiled run spent its time (see [`Runner::set_profiling`]).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RunTimings {
    /// The engine step and cable readout.
    pub physics: std::time::Duration,
    /// Drag, thrust and cable forces.
    pub hydro: std::time::Duration,
    /// Sensing, the controller and the thrusters.
    pub controller: std::time::Duration,
    /// Metrics (and the reference they compare with).
    pub metrics: std::time::Duration,
}

/// One episode of a world with a controller.
pub struct Runner {
    world: World,
    plant: Box<dyn Plant>,
    controller: Box<dyn Controller>,
    sensing: Sensing,
    actuators: Actuators,
    obs: Observation,
    requested: Command,
    diagnostics: Diagnostics,
    applied: Vec<Wrench>,
    saturated: Vec<bool>,
    metrics: MetricsAccumulator,
    step: usize,
    control_every: usize,
    log_every: usize,
    termination: Option<(Termination, String)>,
    profile: Option<RunTimings>,
    gusts: Gusts,
    /// This step's gust force per body, load first.
    external: Vec<Vector2<f64>>,
    /// Scheduled faults with the step they fire at, in firing order.
    faults: Vec<(usize, Fault)>,
    next_fault: usize,
}

impl Runner {
    /// A runner on the Rapier plant; `reset(seed)` is done here.
    pub fn new(world: &World, controller: Box<dyn Controller>) -> Self {
        Self::with_plant(world, Box::new(RapierPlant::new(world)), controller)
    }

    /// A runner on any plant.
    pub fn with_plant(
        world: &World,
        plant: Box<dyn Plant>,
        mut controller: Box<dyn Controller>,
    ) -> Self {
        let n = world.vehicles.len();
        let sim = world.simulation;
        let info = PlantInfo::from_world(world);
        let mut termination = None;
        let reset = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            controller.reset(&info, sim.seed)
        }));
        match reset {
            Ok(Ok(())) => {}
            Ok(Err(e)) => {
                termination = Some((Termination::ControllerFailed, format!("reset: {e}")))
            }
            Err(_) => termination = Some((Termination::ControllerFailed, "reset panicked".into())),
        }
        let metrics = MetricsAccumulator::new(
            sim.settle_time,
            plant.state(),
            world.vehicles.iter().map(|v| v.cable.length).collect(),
        );
        let mut faults: Vec<(usize, Fault)> = world
            .faults
            .iter()
            .map(|f| (step_window(f.t(), 0.0, sim.dt).0, *f))
            .collect();
        faults.sort_by_key(|f| f.0);
        Runner {
            sensing: Sensing::new(world.sensors, sim.dt, n + 1, sim.seed),
            actuators: Actuators::new(&world.vehicles, sim.dt),
            gusts: Gusts::new(&world.disturbances, n, sim.dt, sim.seed),
            external: vec![Vector2::zeros(); n + 1],
            faults,
            next_fault: 0,
            obs: Observation {
                vehicles: vec![None; n],
                cables: vec![CableReading::default(); n],
                last_applied: vec![Wrench::default(); n],
                ..Default::default()
            },
            requested: Command {
                vehicles: vec![Wrench::default(); n],
            },
            diagnostics: Diagnostics::default(),
            applied: vec![Wrench::default(); n],
            saturated: vec![false; n],
            metrics,
            step: 0,
            control_every: sim.control_every(),
            log_every: sim.log_every(),
            termination,
            profile: None,
            world: world.clone(),
            plant,
            controller,
        }
    }

    pub fn plant(&self) -> &dyn Plant {
        self.plant.as_ref()
    }

    /// The thrusters (their actual forces, for tests and reports).
    pub fn actuators(&self) -> &Actuators {
        &self.actuators
    }

    /// Whether each vehicle's request was not met during the last step.
    pub fn saturated(&self) -> &[bool] {
        &self.saturated
    }

    /// The wrench applied to each vehicle during the last step (after the thrusters).
    pub fn applied(&self) -> &[Wrench] {
        &self.applied
    }

    pub fn is_done(&self) -> bool {
        self.termination.is_some() || self.step >= self.world.simulation.steps()
    }

    fn control_tick(&mut self) {
        let s = self.plant.state();
        let t = self.step as f64 * self.world.simulation.dt;
        self.obs.t = t;
        self.obs.reference = self.world.reference.sample(t);
        for (o, c) in self.obs.cables.iter_mut().zip(&s.cables) {
            *o = CableReading {
                length: c.length,
                tension: c.tension,
                taut: c.condition == CableCondition::Taut,
                broken: c.condition == CableCondition::Broken,
            };
        }
        self.obs.last_applied.copy_from_slice(&self.applied);
        self.sensing.deliver(self.step, s, &mut self.obs);
        // a panicking controller ends its own run, never the process (compare and sweep go on)
        let (ctrl, obs, req, diag) = (
            &mut self.controller,
            &self.obs,
            &mut self.requested,
            &mut self.diagnostics,
        );
        let outcome =
            std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| ctrl.update(obs, req, diag)))
                .unwrap_or_else(|payload| {
                    let msg = payload
                        .downcast_ref::<&str>()
                        .map(|s| s.to_string())
                        .or_else(|| payload.downcast_ref::<String>().cloned())
                        .unwrap_or_else(|| "unknown panic".into());
                    Err(crate::control::ControlError(format!("panicked: {msg}")))
                });
        match outcome {
            Err(e) => self.termination = Some((Termination::ControllerFailed, e.to_string())),
            Ok(()) => {
                if let Some(i) = self
                    .requested
                    .vehicles
                    .iter()
                    .position(|w| !w.force.is_finite() || !w.torque.is_finite())
                {
                    self.termination = Some((
                        Termination::ControllerFailed,
                        format!(
                            "non-finite command for vehicle {i} at t = {t} s: {:?}",
                            self.requested.vehicles[i]
                        ),
                    ));
                }
            }
        }
    }

    /// Fires the faults due at this step.
    fn fire_faults(&mut self) {
        let dt = self.world.simulation.dt;
        while let Some(&(at, f)) = self.faults.get(self.next_fault) {
            if at > self.step {
                break;
            }
            self.next_fault += 1;
            let target = match f {
                Fault::CableBreak { vehicle, .. } => {
                    self.plant.break_cable(vehicle);
                    format!("vehicles[{vehicle}]")
                }
                Fault::ThrusterDead {
                    vehicle, thruster, ..
                } => {
                    self.actuators.kill(vehicle, thruster);
                    let side = match thruster {
                        ThrusterSide::Left => "left",
                        ThrusterSide::Right => "right",
                        ThrusterSide::Both => "both",
                    };
                    format!("vehicles[{vehicle}].{side}")
                }
                Fault::SensorBlackout { t, body, duration } => {
                    self.sensing
                        .blackout(body.index(), step_window(t, duration, dt).1);
                    body.name()
                }
            };
            self.metrics
                .on_fault(self.step as f64 * dt, f.kind(), target);
        }
    }

    /// First half of a step: fire due faults, hand the gusts to the plant, sample the sensors,
    /// call the controller when due, advance the thrusters. Returns false when the run is over.
    fn prepare(&mut self) -> bool {
        if self.is_done() {
            return false;
        }
        self.fire_faults();
        if self.gusts.any() {
            self.gusts.step(self.step, &mut self.external);
            self.plant.set_external_forces(&self.external);
            self.metrics
                .set_gusts(self.gusts.count(), self.gusts.impulse());
        }
        let t0 = self.profile.is_some().then(Instant::now);
        self.sensing.on_step(self.step, self.plant.state());
        if self.step % self.control_every == 0 {
            self.control_tick();
            if self.termination.is_some() {
                return false;
            }
            self.metrics.on_diagnostics(&self.diagnostics);
        }
        self.actuators.step(
            &self.requested.vehicles,
            &self.plant.state().vehicles,
            &mut self.applied,
            &mut self.saturated,
        );
        if let (Some(p), Some(t0)) = (self.profile.as_mut(), t0) {
            p.controller += t0.elapsed();
        }
        true
    }

    /// Starts timing the loop's parts (benchmarks); `timings` reads them.
    pub fn set_profiling(&mut self, on: bool) {
        self.profile = on.then(RunTimings::default);
        self.plant.set_profiling(on);
    }

    /// Time spent so far in each part of the loop, when profiling.
    pub fn timings(&self) -> Option<RunTimings> {
        self.profile.map(|p| {
            let t = self.plant.timings();
            RunTimings {
                physics: t.physics,
                hydro: t.hydro,
                ..p
            }
        })
    }

    /// Second half: the physics step and the metrics.
    fn advance(&mut self) -> bool {
        if let Err(f) = self.plant.step(&self.applied) {
            let t = (self.step + 1) as f64 * self.world.simulation.dt;
            self.termination = Some((Termination::Diverged, format!("{f} at t = {t:.4} s")));
            return false;
        }
        self.step += 1;
        let t0 = self.profile.is_some().then(Instant::now);
        let s = self.plant.state();
        let r = self.world.reference.sample(s.t);
        let effort = (0..self.applied.len())
            .map(|i| self.actuators.effort(i))
            .sum();
        self.metrics
            .on_step(s, &r, effort, &self.saturated, self.world.simulation.dt);
        if self.step % self.log_every == 0 {
            self.metrics.sample_separation(s);
        }
        if let (Some(p), Some(t0)) = (self.profile.as_mut(), t0) {
            p.metrics += t0.elapsed();
        }
        true
    }

    /// Advances one physics step (calling the controller when due). Returns false when done.
    pub fn step(&mut self) -> bool {
        self.prepare() && self.advance()
    }

    fn row<W: Write>(&self, log: &mut LogWriter<W>) -> std::io::Result<()> {
        let s = self.plant.state();
        log.row(
            s,
            &self.world.reference.sample(s.t),
            &self.requested.vehicles,
            &self.applied,
            &self.saturated,
            self.diagnostics.values(),
        )
    }

    /// Runs to the end, writing `log.csv` rows into `log` when given. Returns the metrics.
    pub fn run<W: Write>(mut self, log: Option<W>) -> std::io::Result<Metrics> {
        let start = Instant::now();
        self.metrics.sample_separation(self.plant.state());
        let mut log = log;
        let mut writer: Option<LogWriter<W>> = None;
        loop {
            let ready = self.prepare();
            if self.step % self.log_every == 0 || !ready {
                if let Some(out) = log.take() {
                    // the header needs the diagnostics' names, known after the first tick
                    writer = Some(LogWriter::new(
                        out,
                        self.world.vehicles.len(),
                        self.diagnostics.names(),
                    )?);
                }
                if let Some(w) = writer.as_mut() {
                    self.row(w)?;
                }
            }
            if !ready || !self.advance() {
                break;
            }
        }
        if let Some(w) = writer {
            w.finish()?;
        }
        Ok(self.finish(start.elapsed().as_secs_f64()))
    }

    /// The metrics so far, with the given wall time.
    pub fn finish(&self, wall: f64) -> Metrics {
        let (term, detail) = self
            .termination
            .clone()
            .unwrap_or((Termination::Completed, String::new()));
        self.metrics.finish(
            term,
            detail,
            self.step as f64 * self.world.simulation.dt,
            wall,
        )
    }
}
