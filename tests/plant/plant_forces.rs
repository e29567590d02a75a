//! User forces do not accumulate across steps: Rapier keeps user forces until reset, so the
//! plant must reset and re-apply them every step.

use crate::support;

use flotilla::control::Wrench;
use flotilla::physics::RapierPlant;
use flotilla::plant::Plant;
use flotilla::world::VehicleStart;

#[test]
fn one_step_of_thrust_then_only_drag() {
    let mut w = support::single_tow();
    // a very slack cable, so the vehicle moves freely
    w.vehicles[0].start = VehicleStart::Cable {
        angle: 0.0,
        heading: 0.0,
        slack: 0.9,
    };
    support::assert_valid(&w);
    let dt = w.simulation.dt;
    let v = &w.vehicles[0];
    let m = v.mass;
    let mut p = RapierPlant::new(&support::model(&w));
    let f = 0.02;
    p.step(&[Wrench {
        force: f,
        torque: 0.0,
    }])
    .expect("step");
    let mut u = p.state().vehicles[0].velocity.x;
    assert!(
        (u - f * dt / m).abs() < 1e-6 * u,
        "first step Δu {u} vs {}",
        f * dt / m
    );
    for _ in 0..200 {
        p.step(&[Wrench::default()]).expect("step");
        let next = p.state().vehicles[0].velocity.x;
        let expect = u - dt * (v.drag.xu * u + v.drag.xuu * u * u) / m;
        assert!(next < u, "speed grew without thrust: {u} -> {next}");
        assert!(
            (next - expect).abs() < 1e-5 * u,
            "{next} vs drag-only {expect}"
        );
        u = next;
    }
}
