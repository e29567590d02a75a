//! The stepping loop of a [`Runner`]: the first half of a step (faults, gusts, sensors, the
//! controller at the control rate, the thrusters) and the second (the physics step, metrics,
//! monitors); stepping driven from outside, tick by tick ([`Runner::advance_to_tick`],
//! [`Runner::apply_tick`]); and running to the end with the observers shown every log-rate
//! frame, then the metrics.

use std::io::Write;
use std::sync::atomic::Ordering;
use std::time::Instant;

use super::{Frame, LogObserver, Observer, Runner};
use crate::control::{CableReading, Wrench};
use crate::disturbance::step_window;
use crate::metrics::{Metrics, Termination};
use crate::plant::CableCondition;
use crate::record::LogSchema;
use crate::world::{Fault, ThrusterSide};

impl Runner {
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
                    let msg = super::panic_message(payload.as_ref());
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
            environment: self.plant.environment(),
            clearance: self.metrics.clearances(),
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
