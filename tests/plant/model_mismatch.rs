//! Model mismatch: `[controller.belief]` factors scale what the controller is told
//! (`PlantInfo::from_world`: masses, inertias, drag) and nothing else; the plant keeps the true
//! values, so the same wrenches give the same trajectory.

use crate::support;

use flotilla::control::{PlantInfo, Wrench};
use flotilla::physics::RapierPlant;
use flotilla::plant::Plant;
use flotilla::world::Belief;

#[test]
fn belief_factors_change_plant_info_only() {
    let w = support::paper();
    let mut wb = w.clone();
    wb.controller.belief = Belief {
        load_mass_factor: 1.5,
        load_drag_factor: 0.5,
        vehicle_mass_factor: 0.8,
        vehicle_drag_factor: 2.0,
    };
    support::assert_valid(&wb);
    let (a, b) = (PlantInfo::from_world(&w), PlantInfo::from_world(&wb));
    assert!((b.load.mass - 1.5 * a.load.mass).abs() < 1e-15);
    assert!((b.load.inertia - 1.5 * a.load.inertia).abs() < 1e-15);
    assert!((b.load.drag.xu - 0.5 * a.load.drag.xu).abs() < 1e-15);
    assert!((b.load.drag.yvv - 0.5 * a.load.drag.yvv).abs() < 1e-15);
    for (x, y) in a.vehicles.iter().zip(&b.vehicles) {
        assert!((y.body.mass - 0.8 * x.body.mass).abs() < 1e-15);
        assert!((y.body.drag.nrr - 2.0 * x.body.drag.nrr).abs() < 1e-15);
        assert_eq!(x.thrusters, y.thrusters);
        assert_eq!(x.cable_length, y.cable_length);
    }
    // the plant is the truth: identical under identical inputs
    let (mut p, mut q) = (
        RapierPlant::new(&support::model(&w)),
        RapierPlant::new(&support::model(&wb)),
    );
    let u = [
        Wrench {
            force: 0.03,
            torque: 2e-4,
        },
        Wrench {
            force: 0.02,
            torque: -1e-4,
        },
    ];
    for _ in 0..480 {
        p.step(&u).unwrap();
        q.step(&u).unwrap();
    }
    assert_eq!(p.state(), q.state());
}
