//! `collisions` counts real touches: hulls that rest 16 mm apart, or a hull that coasts to a stop
//! 7 mm from a wall (inside Rapier's 2 cm prediction distance, where it keeps speculative
//! contacts) are not a collision, and a
//! hull driven into a wall is one collision, its rebounds included (it bounces 0.25 mm twice
//! before it rests: touches within the prediction distance of the first are the same one).

use crate::support;

use flotilla::control::Wrench;
use flotilla::physics::RapierPlant;
use flotilla::plant::Plant;
use flotilla::world::{LoadStart, VehicleStart};

/// Collision onsets over `seconds` with every vehicle pushed forward by `thrust`.
fn onsets(w: &flotilla::world::World, thrust: f64, seconds: f64) -> u32 {
    let mut p = RapierPlant::new(&support::model(w));
    let cmd = vec![
        Wrench {
            force: thrust,
            torque: 0.0,
        };
        w.vehicles.len()
    ];
    let mut n = 0;
    for _ in 0..(seconds / w.simulation.dt).round() as usize {
        p.step(&cmd).expect("step");
        n += p.state().new_contacts;
    }
    n
}

#[test]
fn hulls_resting_16_mm_apart_are_not_a_collision() {
    let mut w = support::paper();
    w.load.start = LoadStart::World {
        x: 0.0,
        y: 0.0,
        heading: 0.0,
    };
    // side by side, parallel, their long sides 16 mm apart; cables slack (no pull)
    for (i, y) in [0.038, -0.038].into_iter().enumerate() {
        w.vehicles[i].start = VehicleStart::World {
            x: 0.25,
            y,
            heading: 0.0,
        };
    }
    support::assert_valid(&w);
    assert_eq!(onsets(&w, 0.0, 2.0), 0);
}

#[test]
fn hull_pressed_into_a_wall_is_one_collision() {
    let mut w = support::single_tow();
    w.tank.walls = true;
    w.tank.size = [3.0, 3.0];
    // the vehicle's bow 5 cm from the east wall, heading into it
    w.load.start = LoadStart::World {
        x: 1.5 - 0.05 - 0.12 - 0.3 - 0.05,
        y: 0.0,
        heading: 0.0,
    };
    support::assert_valid(&w);
    assert_eq!(onsets(&w, 0.02, 5.0), 1);
}
#[test]
fn hull_coasting_to_a_stop_7_mm_from_a_wall_is_not_a_collision() {
    let mut w = support::single_tow();
    w.tank.walls = true;
    w.tank.size = [3.0, 3.0];
    // bow 15 mm from the east wall, coasting at 4 mm/s: surge drag stops it 7.1 mm short (Rapier had a speculative contact for it, which the collision events counted);
    // the cable is slack so the load does not pull it back
    w.vehicles[0].start = VehicleStart::World {
        x: 1.5 - 0.06 - 0.015,
        y: 0.0,
        heading: 0.0,
    };
    w.vehicles[0].initial_velocity = [0.004, 0.0, 0.0];
    w.load.start = LoadStart::World {
        x: 1.5 - 0.06 - 0.015 - 0.06 - 0.2 - 0.05,
        y: 0.0,
        heading: 0.0,
    };
    support::assert_valid(&w);
    let mut p = RapierPlant::new(&support::model(&w));
    let cmd = [Wrench::default()];
    let mut n = 0;
    for _ in 0..1200 {
        p.step(&cmd).expect("step");
        n += p.state().new_contacts;
    }
    let gap = 1.5 - (p.state().vehicles[0].position.x + 0.06);
    assert!(gap > 0.003 && gap < 0.015, "stopped {gap} m short");
    assert_eq!(n, 0, "stopped {gap} m short of the wall");
}
