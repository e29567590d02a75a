//! Scheduled faults: a broken cable carries zero tension for the rest of the run, reports
//! `broken`, is counted once, and the run goes on to complete (worlds/cable_break.toml); a dead
//! thruster applies zero thrust from its time on and its requests count as saturated; a sensor
//! blackout gives `None` measurements of that body exactly during its window; every firing is
//! recorded in the metrics with its time.

use crate::support;

use flotilla::control::{registry, Command, ControlError, Controller, Diagnostics, Observation};
use flotilla::control::{PlantInfo, Wrench};
use flotilla::metrics::Termination;
use flotilla::plant::CableCondition;
use flotilla::world::{load_world, BodyRef, Fault, LoadName, ThrusterSide, World};
use std::sync::{Arc, Mutex};

fn world(name: &str) -> World {
    load_world(
        format!("{}/worlds/{name}.toml", env!("CARGO_MANIFEST_DIR")).as_ref(),
        &[],
    )
    .expect("bundled world")
}

#[test]
fn a_broken_cable_carries_nothing_forever_and_the_run_completes() {
    let w = world("cable_break");
    let dt = w.simulation.dt;
    let ctrl = registry::build(&w.controller, None).unwrap();
    let mut r = support::runner(&w, ctrl);
    let mut after = 0;
    while r.step() {
        let s = r.plant().state();
        let c = s.cables[1];
        if s.t > 12.0 + dt / 2.0 {
            assert_eq!(c.condition, CableCondition::Broken, "t = {}", s.t);
            assert_eq!(c.tension, 0.0, "t = {}", s.t);
            after += 1;
        } else if s.t < 12.0 - dt / 2.0 {
            assert_ne!(
                c.condition,
                CableCondition::Broken,
                "broke early, t = {}",
                s.t
            );
        }
    }
    assert!(after > 3000, "only {after} steps after the break");
    let m = r.finish(0.0);
    assert_eq!(
        m.termination,
        Termination::Completed,
        "{}",
        m.termination_detail
    );
    assert_eq!(m.cable_breaks, 1);
    assert!(m.cables[1].broken && !m.cables[0].broken);
    assert_eq!(m.faults_fired, 1);
    assert_eq!(m.faults[0].kind, "cable_break");
    assert_eq!(m.faults[0].target, "vehicles[1]");
    assert!((m.faults[0].t_s - 12.0).abs() < dt);
}

#[test]
fn a_dead_thruster_applies_zero_thrust_after_its_time() {
    let mut w = world("paper_tank");
    w.faults = vec![Fault::ThrusterDead {
        t: 5.0,
        vehicle: 0,
        thruster: ThrusterSide::Left,
    }];
    support::assert_valid(&w);
    let dt = w.simulation.dt;
    let ctrl = registry::build(&w.controller, None).unwrap();
    let mut r = support::runner(&w, ctrl);
    let (mut before, mut dead_steps, mut sat) = (0.0f64, 0, 0);
    while r.step() {
        let t = r.plant().state().t; // after the step: this step started at t − dt
        let [left, right] = r.actuators().thruster_forces(0);
        if t < 5.0 + dt / 2.0 {
            before = before.max(left.abs());
        } else {
            assert_eq!(left, 0.0, "dead left thruster pushes at t = {t}");
            dead_steps += 1;
            sat += r.saturated()[0] as u32;
            let _ = right;
        }
    }
    assert!(
        before > 1e-4,
        "the left thruster never worked before the fault"
    );
    assert!(dead_steps > 1000);
    assert!(
        sat as f64 > 0.9 * dead_steps as f64,
        "requests to a dead thruster must count as not met ({sat} of {dead_steps})"
    );
    let m = r.finish(0.0);
    assert_eq!(m.faults_fired, 1);
    assert_eq!(m.faults[0].target, "vehicles[0].left");
}

/// Records, per control tick, the time and whether the load and vehicle 1 were measured.
struct Recorder(Arc<Mutex<Vec<(f64, bool, bool)>>>);

impl Controller for Recorder {
    fn reset(&mut self, _p: &PlantInfo, _seed: u64) -> Result<(), ControlError> {
        Ok(())
    }
    fn update(
        &mut self,
        obs: &Observation,
        cmd: &mut Command,
        _d: &mut Diagnostics,
    ) -> Result<(), ControlError> {
        self.0
            .lock()
            .unwrap()
            .push((obs.t, obs.load.is_some(), obs.vehicles[1].is_some()));
        cmd.vehicles.fill(Wrench::default());
        Ok(())
    }
}

#[test]
fn a_sensor_blackout_gives_none_exactly_during_its_window() {
    let mut w = world("paper_tank");
    w.simulation.duration = 6.0;
    w.simulation.settle_time = 1.0;
    w.faults = vec![
        Fault::SensorBlackout {
            t: 2.0,
            body: BodyRef::Load(LoadName::Load),
            duration: 1.5,
        },
        Fault::SensorBlackout {
            t: 4.0,
            body: BodyRef::Vehicle(1),
            duration: 0.5,
        },
    ];
    support::assert_valid(&w);
    let log = Arc::new(Mutex::new(Vec::new()));
    let m = support::runner(&w, Box::new(Recorder(log.clone())))
        .run(None::<std::io::Sink>)
        .unwrap();
    let ticks = log.lock().unwrap().clone();
    assert!(ticks.len() > 300);
    let eps = 1e-9;
    for (t, load, v1) in ticks {
        let load_dark = (2.0 - eps..3.5 - eps).contains(&t);
        let v1_dark = (4.0 - eps..4.5 - eps).contains(&t);
        assert_eq!(load, !load_dark, "load measured = {load} at t = {t}");
        assert_eq!(v1, !v1_dark, "vehicle 1 measured = {v1} at t = {t}");
    }
    assert_eq!(m.faults_fired, 2);
    assert_eq!(m.faults[0].target, "load");
    assert_eq!(m.faults[1].target, "vehicles[1]");
}
