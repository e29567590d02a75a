//! Reproducibility: the same world and seed give a bit-identical log.csv, also with noisy,
//! dropping, delayed sensors; a different seed changes a noisy run.

use crate::support;

use flotilla::control::registry;
use flotilla::world::World;

fn log_of(w: &World) -> Vec<u8> {
    let ctrl = registry::build(&w.controller, None).expect("controller");
    let mut out = Vec::new();
    let m = support::runner(w, ctrl).run(Some(&mut out)).expect("run");
    assert_eq!(m.termination.as_str(), "completed");
    out
}

#[test]
fn same_seed_same_bytes() {
    let mut w = support::paper();
    w.simulation.duration = 10.0;
    w.simulation.settle_time = 5.0;
    let a = log_of(&w);
    let b = log_of(&w);
    assert!(a.len() > 10_000);
    assert!(a == b, "logs differ");
}

#[test]
fn noisy_sensors_are_reproducible_and_seeded() {
    let mut w = support::paper();
    w.simulation.duration = 10.0;
    w.simulation.settle_time = 5.0;
    w.sensors.position_noise = 0.005;
    w.sensors.heading_noise = 0.02;
    w.sensors.velocity_noise = 0.005;
    w.sensors.dropout = 0.1;
    w.sensors.latency = 0.05;
    w.sensors.rate = 30.0;
    support::assert_valid(&w);
    let a = log_of(&w);
    let b = log_of(&w);
    assert!(a == b, "noisy logs differ for the same seed");
    w.simulation.seed += 1;
    let c = log_of(&w);
    assert!(a != c, "a different seed must change a noisy run");
}
