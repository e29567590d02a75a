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
//!
//! This file owns the [`Runner`]'s data, its construction and what it tells of a run; the
//! stepping loop (the two halves of a step, externally driven ticks, running to the end with
//! observers) is in `stepping`, the [`Episode`] and [`PlantKind`] that set a runner up in
//! `episode`, the [`Observer`]s and the log writer in `observer`, and the monitors in `monitor`.

mod episode;
mod monitor;
mod observer;
mod stepping;

pub use episode::{Episode, PlantKind, SetupError, UnknownPlant};
pub use monitor::Monitor;
pub use observer::{Frame, LogObserver, Observer};

/// The message of a caught panic (`std::panic::catch_unwind`'s payload): the one place a
/// panic becomes text, for a controller that panicked and for the Python bindings' guard.
pub fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into())
}

use std::sync::atomic::AtomicBool;
use std::sync::Arc;

use nalgebra::Vector2;

use crate::actuation::Actuators;
use crate::control::{CableReading, Command, Controller, Diagnostics, Observation, Wrench};
use crate::disturbance::{step_window, Gusts};
use crate::metrics::{MetricsAccumulator, Termination};
use crate::plant::Plant;
use crate::sensing::Sensing;
use crate::world::{Fault, Model};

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

    /// The plant being run (its true state is [`Plant::state`]).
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

    /// Whether the run is over: ended early (diverged, controller failed, a monitor, an interrupt)
    /// or at its duration.
    pub fn is_done(&self) -> bool {
        self.termination.is_some() || self.step >= self.model.steps()
    }

    /// Ends the run as `interrupted` at the next step once `flag` is set (by a signal handler,
    /// a user interface, a Python `KeyboardInterrupt`); the outputs so far are kept.
    pub fn watch_interrupt(&mut self, flag: Arc<AtomicBool>) {
        self.interrupt = Some(flag);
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
}
