//! The loop every harness shares: fixed dt, the controller called at the control rate with the
//! command held in between, thrusters downstream of the request, monitors that end a run with a
//! named termination, metrics every step and, at the log rate, a [`Frame`] handed to the
//! attached [`Observer`]s (the log writer, replay frames, ...). Scheduled faults fire and gusts
//! are handed to the plant at the start of a step. A [`Runner`] is the mutable data of one
//! [`Episode`] over an immutable [`Model`]; `run`, `compare`, `sweep` and `bench` are thin
//! layers over it.
//!
//! A runner needs no controller: [`Runner::without_controller`] is stepped by its caller (a
//! Gymnasium environment, an RL policy, a controller in another language), like MuJoCo's
//! `mj_step1` / `mj_step2`: [`Runner::advance_to_tick`] simulates up to the next control tick
//! and stops there with the tick's [`Observation`]; the caller computes a command and hands it
//! to [`Runner::apply_tick`], which requests it from the thrusters and simulates that step.
//! [`Runner::step`] does the same with the runner's own controller, or with the held command
//! (see [`Runner::set_command`]) when it has none.

mod monitor;

pub use monitor::Monitor;

use std::io::Write;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Instant;

use nalgebra::Vector2;
use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::actuation::Actuators;
use crate::control::registry::Registry;
use crate::control::{CableReading, Command, Controller, Diagnostics, Observation, Wrench};
use crate::disturbance::{step_window, Gusts};
use crate::ideal::IdealPlant;
use crate::metrics::{Metrics, MetricsAccumulator, Termination};
use crate::physics::RapierPlant;
use crate::plant::{CableCondition, Plant, PlantState};
use crate::record::{LogSchema, LogWriter};
use crate::sensing::Sensing;
use crate::trajectory::ReferenceSample;
use crate::world::{Fault, Model, ThrusterSide, WorldError};

/// Which plant simulates a model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PlantKind {
    /// Rigid hulls, rope joints, drag and walls in Rapier.
    #[default]
    Rapier,
    /// The reduced model the geometric controller assumes (no sway, taut cables).
    Ideal,
}

impl PlantKind {
    pub const ALL: [PlantKind; 2] = [PlantKind::Rapier, PlantKind::Ideal];

    pub fn name(self) -> &'static str {
        match self {
            PlantKind::Rapier => "rapier",
            PlantKind::Ideal => "ideal",
        }
    }

    /// The plant of `model`; the ideal plant refuses worlds it cannot represent.
    pub fn build(self, model: &Model) -> Result<Box<dyn Plant>, SetupError> {
        Ok(match self {
            PlantKind::Rapier => Box::new(RapierPlant::new(model)),
            PlantKind::Ideal => {
                Box::new(IdealPlant::new(model).map_err(|e| SetupError::Plant(e.to_string()))?)
            }
        })
    }
}

/// A plant name that is not `rapier` or `ideal`.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("unknown plant `{0}` (known: rapier, ideal)")]
pub struct UnknownPlant(pub String);

impl std::str::FromStr for PlantKind {
    type Err = UnknownPlant;
    fn from_str(s: &str) -> Result<Self, UnknownPlant> {
        PlantKind::ALL
            .into_iter()
            .find(|p| p.name() == s)
            .ok_or_else(|| UnknownPlant(s.to_string()))
    }
}

/// Why an episode could not start: all of them are bad input.
#[derive(Debug, Error)]
pub enum SetupError {
    /// The world with the episode's settings breaks a rule (every problem in the message).
    #[error("{}", problems(.0))]
    World(#[from] WorldError),
    /// The controller cannot be built (unknown name, bad parameters).
    #[error("controller: {0}")]
    Controller(#[from] crate::control::registry::RegistryError),
    /// The chosen plant cannot represent the world.
    #[error("{0}")]
    Plant(String),
}

/// A world error's problems on one line, each with its file, line, field and rule.
fn problems(e: &WorldError) -> String {
    let all: Vec<String> = e.problems.iter().map(|p| p.to_string()).collect();
    all.join("; ")
}

/// What varies between runs of one model: the seed, the controller, the run length and the
/// plant. [`Episode::of`] gives the world's own choices.
#[derive(Debug, Clone, PartialEq)]
pub struct Episode {
    pub seed: u64,
    /// Registry name of the controller.
    pub controller: String,
    /// Run length (s).
    pub duration: f64,
    pub plant: PlantKind,
}

impl Episode {
    /// The episode the world file describes (its seed, controller and duration; Rapier).
    pub fn of(model: &Model) -> Self {
        let w = model.world();
        Episode {
            seed: w.simulation.seed,
            controller: w.controller.kind.clone(),
            duration: w.simulation.duration,
            plant: PlantKind::Rapier,
        }
    }

    /// The model this episode runs: `model` itself when the episode is the world's own, else
    /// the world with the episode's seed, controller and duration compiled again, so every
    /// rule (fault times within the run, the reference long enough, ...) holds for it too.
    pub fn model(&self, model: &Model, registry: &Registry) -> Result<Model, WorldError> {
        let w = model.world();
        if w.simulation.seed == self.seed
            && w.controller.kind == self.controller
            && w.simulation.duration == self.duration
        {
            return Ok(model.clone());
        }
        let mut w = w.clone();
        w.simulation.seed = self.seed;
        w.simulation.duration = self.duration;
        w.controller.kind.clone_from(&self.controller);
        Model::compile(&w, registry)
    }

    /// A runner for this episode: the model with its settings, the plant and the controller
    /// built from the registry (with the world's parameters for it).
    pub fn runner(&self, model: &Model, registry: &Registry) -> Result<Runner, SetupError> {
        let m = self.model(model, registry)?;
        let ctrl = registry
            .build(&m.world().controller, None)
            .map_err(SetupError::Controller)?;
        let plant = self.plant.build(&m)?;
        Ok(Runner::with_plant(&m, plant, ctrl))
    }
}

/// What the runner shows its observers at each log row: the state at t, the reference, the
/// command requested at the last tick and applied over [t, t + dt), and the diagnostics.
pub struct Frame<'a> {
    pub state: &'a PlantState,
    pub reference: &'a ReferenceSample,
    pub requested: &'a [Wrench],
    pub applied: &'a [Wrench],
    pub saturated: &'a [bool],
    /// Values in the order of the names given to [`Observer::start`].
    pub diagnostics: &'a [f64],
}

/// An output attached to a run: it sees every log-rate [`Frame`] (log writer, replay frames,
/// a Python callback, ...). The runner itself writes nothing.
pub trait Observer {
    /// Before the first frame, once the controller's diagnostics are named (after its first
    /// tick), with the columns of the log (vehicles, cables, diagnostics).
    fn start(&mut self, schema: &LogSchema) -> std::io::Result<()>;
    fn frame(&mut self, frame: &Frame<'_>) -> std::io::Result<()>;
    /// After the last frame.
    fn finish(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

/// The `log.csv` writer as an observer.
pub struct LogObserver<W: Write> {
    out: Option<W>,
    writer: Option<LogWriter<W>>,
}

impl<W: Write> LogObserver<W> {
    pub fn new(out: W) -> Self {
        LogObserver {
            out: Some(out),
            writer: None,
        }
    }
}

impl<W: Write> Observer for LogObserver<W> {
    fn start(&mut self, schema: &LogSchema) -> std::io::Result<()> {
        if let Some(out) = self.out.take() {
            self.writer = Some(LogWriter::with_schema(out, schema)?);
        }
        Ok(())
    }

    fn frame(&mut self, f: &Frame<'_>) -> std::io::Result<()> {
        match self.writer.as_mut() {
            Some(w) => w.row(
                f.state,
                f.reference,
                f.requested,
                f.applied,
                f.saturated,
                f.diagnostics,
            ),
            None => Ok(()),
        }
    }

    fn finish(&mut self) -> std::io::Result<()> {
        match self.writer.take() {
            Some(w) => w.finish().map(|_| ()),
            None => Ok(()),
        }
    }
}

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

/// One episode of a model, with or without a controller: the mutable data of a run.
pub struct Runner {
    model: Model,
    plant: Box<dyn Plant>,
    /// `None`: the caller chooses the commands ([`Runner::apply_tick`], [`Runner::set_command`]).
    controller: Option<Box<dyn Controller>>,
    sensing: Sensing,
    actuators: Actuators,
    obs: Observation,
    requested: Command,
    diagnostics: Diagnostics,
    applied: Vec<Wrench>,
    saturated: Vec<bool>,
    metrics: MetricsAccumulator,
    monitor: Monitor,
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
    /// How many diagnostics were named at the first log row: the log's columns.
    logged_diagnostics: Option<usize>,
    /// Set from outside (a signal handler) to stop the run early as `interrupted`.
    interrupt: Option<Arc<AtomicBool>>,
    next_fault: usize,
    /// [`Runner::advance_to_tick`] stopped at a tick that awaits its command.
    tick_pending: bool,
}

impl Runner {
    /// A runner of `model` on the plant `plant`; the controller's `reset(seed)` is done here.
    pub fn new(
        model: &Model,
        plant: PlantKind,
        controller: Box<dyn Controller>,
    ) -> Result<Self, SetupError> {
        Ok(Self::with_plant(model, plant.build(model)?, controller))
    }

    /// A runner on any plant.
    pub fn with_plant(
        model: &Model,
        plant: Box<dyn Plant>,
        mut controller: Box<dyn Controller>,
    ) -> Self {
        let seed = model.world().simulation.seed;
        let reset = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            controller.reset(model.plant_info(), seed)
        }));
        let mut runner = Self::without_controller(model, plant);
        runner.controller = Some(controller);
        match reset {
            Ok(Ok(())) => {}
            Ok(Err(e)) => runner.terminate(Termination::ControllerFailed, format!("reset: {e}")),
            Err(_) => runner.terminate(Termination::ControllerFailed, "reset panicked".into()),
        }
        runner
    }

    /// A runner with no controller: its caller chooses every command, through
    /// [`Runner::advance_to_tick`] and [`Runner::apply_tick`] (or [`Runner::set_command`] and
    /// [`Runner::step`]). Until a command is given the thrusters are asked for nothing.
    pub fn without_controller(model: &Model, plant: Box<dyn Plant>) -> Self {
        let world = model.world();
        let n = model.vehicle_count();
        let sim = world.simulation;
        let metrics = MetricsAccumulator::new(model, plant.state());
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
            tick_pending: false,
            logged_diagnostics: None,
            interrupt: None,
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
            monitor: Monitor::new(model),
            step: 0,
            control_every: model.control_every(),
            log_every: model.log_every(),
            termination: None,
            profile: None,
            model: model.clone(),
            plant,
            controller: None,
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
        self.termination.is_some() || self.step >= self.model.steps()
    }

    /// The tick's observation: cable readings, the reference, the last applied command and
    /// the sensors' deliveries.
    fn observe(&mut self) {
        let s = self.plant.state();
        let t = self.step as f64 * self.model.dt();
        self.obs.t = t;
        self.obs.reference = self.model.world().reference.sample(t);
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
    }

    /// The controller's update on the tick's observation (none: the held command stays).
    fn control_tick(&mut self) {
        let t = self.obs.t;
        let Some(ctrl) = self.controller.as_mut() else {
            return;
        };
        // a panicking controller ends its own run, never the process (compare and sweep go on)
        let (obs, req, diag) = (&self.obs, &mut self.requested, &mut self.diagnostics);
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

    /// Ends the run as `interrupted` at the next step once `flag` is set (by a signal handler,
    /// a user interface, a Python `KeyboardInterrupt`); the outputs so far are kept.
    pub fn watch_interrupt(&mut self, flag: Arc<AtomicBool>) {
        self.interrupt = Some(flag);
    }

    /// Fires the faults due at this step.
    fn fire_faults(&mut self) {
        let dt = self.model.dt();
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
        if !self.pre_step() {
            return false;
        }
        let t0 = self.profile.is_some().then(Instant::now);
        self.sensing.on_step(self.step, self.plant.state());
        if self.step.is_multiple_of(self.control_every) {
            self.observe();
            self.control_tick();
            if self.termination.is_some() {
                return false;
            }
            self.metrics.on_diagnostics(&self.diagnostics);
        }
        self.actuate();
        if let (Some(p), Some(t0)) = (self.profile.as_mut(), t0) {
            p.controller += t0.elapsed();
        }
        true
    }

    /// The start of every step: stop when done or interrupted, fire faults, set the gusts.
    fn pre_step(&mut self) -> bool {
        if self.is_done() {
            return false;
        }
        if self
            .interrupt
            .as_ref()
            .is_some_and(|f| f.load(Ordering::Relaxed))
        {
            let t = self.step as f64 * self.model.dt();
            self.termination = Some((
                Termination::Interrupted,
                format!("interrupted at t = {t:.4} s"),
            ));
            return false;
        }
        self.fire_faults();
        if self.gusts.any() {
            self.gusts.step(self.step, &mut self.external);
            self.plant.set_external_forces(&self.external);
            self.metrics
                .set_gusts(self.gusts.count(), self.gusts.impulse());
        }
        true
    }

    /// The thrusters follow the request over this step.
    fn actuate(&mut self) {
        self.actuators.step(
            &self.requested.vehicles,
            &self.plant.state().vehicles,
            &mut self.applied,
            &mut self.saturated,
        );
    }

    /// Externally driven stepping (a Gymnasium environment, a Python agent): runs the physics
    /// up to the next control tick and stops there with its observation delivered
    /// ([`Runner::observation`]), so that the caller can choose the tick's command and hand it
    /// to [`Runner::apply_tick`]. Between ticks the last command is held, as for a
    /// controller. A runner's own controller, if it has one, is not called. Returns false when
    /// the run is over (see [`Runner::termination`]).
    pub fn advance_to_tick(&mut self) -> bool {
        loop {
            if self.tick_pending {
                return true;
            }
            if !self.pre_step() {
                return false;
            }
            self.sensing.on_step(self.step, self.plant.state());
            if self.step.is_multiple_of(self.control_every) {
                self.observe();
                self.tick_pending = true;
                return true;
            }
            self.actuate();
            if !self.advance() {
                return false;
            }
        }
    }

    /// The command of the tick [`Runner::advance_to_tick`] stopped at: requested from the
    /// thrusters (saturation and lag downstream, as always), then that step is simulated. A
    /// non-finite command or one of the wrong length ends the run as `controller_failed`.
    /// Returns false when the run is over.
    pub fn apply_tick(&mut self, command: &[Wrench]) -> bool {
        if !self.advance_to_tick() {
            return false;
        }
        self.tick_pending = false;
        if !self.set_command(command) {
            return false;
        }
        self.metrics.on_diagnostics(&self.diagnostics);
        self.actuate();
        self.advance()
    }

    /// Holds `command` as the request to the thrusters from now on (until the next tick's
    /// controller, or the next command). A non-finite command or one of the wrong length ends
    /// the run as `controller_failed` and returns false.
    pub fn set_command(&mut self, command: &[Wrench]) -> bool {
        let t = self.step as f64 * self.model.dt();
        if command.len() != self.requested.vehicles.len() {
            self.termination = Some((
                Termination::ControllerFailed,
                format!(
                    "a command for {} vehicles at t = {t} s; the world has {}",
                    command.len(),
                    self.requested.vehicles.len()
                ),
            ));
            return false;
        }
        if let Some(i) = command
            .iter()
            .position(|w| !w.force.is_finite() || !w.torque.is_finite())
        {
            self.termination = Some((
                Termination::ControllerFailed,
                format!(
                    "non-finite command for vehicle {i} at t = {t} s: {:?}",
                    command[i]
                ),
            ));
            return false;
        }
        self.requested.vehicles.copy_from_slice(command);
        true
    }

    /// Whether this runner calls a controller of its own at each tick.
    pub fn has_controller(&self) -> bool {
        self.controller.is_some()
    }

    /// The observation of the latest control tick (what a controller was, or is about to be,
    /// shown).
    pub fn observation(&self) -> &Observation {
        &self.obs
    }

    /// The model this runner simulates.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// Collisions, snaps and saturated steps so far.
    pub fn counts(&self) -> crate::metrics::LiveCounts {
        self.metrics.counts()
    }

    /// Steps simulated so far.
    pub fn steps_done(&self) -> usize {
        self.step
    }

    /// Why the run ended, once it has ended other than by reaching its duration.
    pub fn termination(&self) -> Option<(Termination, &str)> {
        self.termination.as_ref().map(|(t, d)| (*t, d.as_str()))
    }

    /// Ends the run now with `termination` (the caller's verdict: a Python controller that
    /// raised, say); the metrics say so.
    pub fn terminate(&mut self, termination: Termination, detail: String) {
        if self.termination.is_none() {
            self.termination = Some((termination, detail));
        }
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

    /// Second half: the physics step, the metrics and the monitors.
    fn advance(&mut self) -> bool {
        if let Err(f) = self.plant.step(&self.applied) {
            let t = (self.step + 1) as f64 * self.model.dt();
            self.termination = Some((Termination::Diverged, format!("{f} at t = {t:.4} s")));
            return false;
        }
        self.step += 1;
        let t0 = self.profile.is_some().then(Instant::now);
        let s = self.plant.state();
        let r = self.model.world().reference.sample(s.t);
        let effort = (0..self.applied.len())
            .map(|i| self.actuators.effort(i))
            .sum();
        self.metrics
            .on_step(s, &r, effort, &self.saturated, self.model.dt());
        if self.step.is_multiple_of(self.log_every) {
            self.metrics.sample_separation(s);
        }
        // the step counts in the metrics (its state is finite), then an impossible one ends it
        let broken = self.monitor.check(s);
        if let (Some(p), Some(t0)) = (self.profile.as_mut(), t0) {
            p.metrics += t0.elapsed();
        }
        if broken.is_some() {
            self.termination = broken;
            return false;
        }
        true
    }

    /// Advances one physics step (calling the controller when due). Returns false when done.
    pub fn step(&mut self) -> bool {
        self.prepare() && self.advance()
    }

    fn frame(&self, observers: &mut [&mut dyn Observer]) -> std::io::Result<()> {
        let s = self.plant.state();
        let r = self.model.world().reference.sample(s.t);
        let f = Frame {
            state: s,
            reference: &r,
            requested: &self.requested.vehicles,
            applied: &self.applied,
            saturated: &self.saturated,
            // the columns fixed at the first row; names set later are reported in the metrics
            diagnostics: &self.diagnostics.values()[..self.logged_diagnostics.unwrap_or(0)],
        };
        for o in observers.iter_mut() {
            o.frame(&f)?;
        }
        Ok(())
    }

    /// Runs to the end, writing `log.csv` rows into `log` when given. Returns the metrics.
    pub fn run<W: Write>(self, log: Option<W>) -> std::io::Result<Metrics> {
        match log {
            Some(out) => self.run_observed(&mut [&mut LogObserver::new(out)]),
            None => self.run_observed(&mut []),
        }
    }

    /// Runs to the end, showing every log-rate frame to `observers`. Returns the metrics.
    pub fn run_observed(mut self, observers: &mut [&mut dyn Observer]) -> std::io::Result<Metrics> {
        let start = Instant::now();
        self.metrics.sample_separation(self.plant.state());
        let mut started = false;
        loop {
            let ready = self.prepare();
            if self.step.is_multiple_of(self.log_every) || !ready {
                if !started {
                    // the diagnostics' names are known after the first tick
                    let names = self.diagnostics.names();
                    self.logged_diagnostics = Some(names.len());
                    let schema = LogSchema::for_world(self.model.world(), names);
                    for o in observers.iter_mut() {
                        o.start(&schema)?;
                    }
                    started = true;
                }
                self.frame(observers)?;
            }
            if !ready || !self.advance() {
                break;
            }
        }
        for o in observers.iter_mut() {
            o.finish()?;
        }
        Ok(self.finish(start.elapsed().as_secs_f64()))
    }

    /// The metrics so far, with the given wall time.
    pub fn finish(&self, wall: f64) -> Metrics {
        let (term, detail) = self
            .termination
            .clone()
            .unwrap_or((Termination::Completed, String::new()));
        let mut m = self
            .metrics
            .finish(term, detail, self.step as f64 * self.model.dt(), wall);
        if let Some(k) = self.logged_diagnostics {
            m.late_diagnostics = self.diagnostics.names()[k..].join(";");
        }
        m
    }
}
