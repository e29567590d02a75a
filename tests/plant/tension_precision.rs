//! Tension is precise anywhere in the tank: a steady constant-thrust tow reads its true tension
//! (the load's drag at the force-balance speed) to 1e-7 at every step whether it passes the
//! origin or 9 m from it (f32 read 3.8 % off at the origin), and cables that start taut stay
//! taut through the first second, with no slack or snap event that did not happen.

use crate::support;

use flotilla::control::registry::Registry;
use flotilla::control::Wrench;
use flotilla::physics::RapierPlant;
use flotilla::plant::{CableCondition, Plant};
use flotilla::world::{load_world, LoadStart};

/// The largest relative step-tension error over 5 s of a steady tow whose window is centred
/// at x = `centre`.
fn steady_tow_error(centre: f64) -> f64 {
    let mut w = support::single_tow();
    w.tank.size = [60.0, 60.0];
    let f = 0.01;
    let (dv, dl) = (w.vehicles[0].drag, w.load.drag);
    let (a, b) = (dv.xuu + dl.xuu, dv.xu + dl.xu);
    let u = (-b + (b * b + 4.0 * a * f).sqrt()) / (2.0 * a);
    let truth = dl.xu * u + dl.xuu * u * u;
    w.load.start = LoadStart::World {
        x: centre - u * 27.5,
        y: 0.0,
        heading: 0.0,
    };
    let mut p = RapierPlant::new(&support::model(&w));
    let cmd = [Wrench {
        force: f,
        torque: 0.0,
    }];
    let steps = |s: f64| (s / w.simulation.dt).round() as usize;
    for _ in 0..steps(25.0) {
        p.step(&cmd).expect("step");
    }
    let mut worst: f64 = 0.0;
    for _ in 0..steps(5.0) {
        p.step(&cmd).expect("step");
        worst = worst.max((p.state().cables[0].tension - truth).abs() / truth);
    }
    worst
}

#[test]
fn steady_tow_tension_is_exact_at_every_step_near_and_far_from_the_origin() {
    for centre in [0.0, 9.0] {
        let e = steady_tow_error(centre);
        // measured 9.3e-9 at both (f32: 3.8e-2 at x = 0)
        assert!(e < 2e-8, "x = {centre} m: largest step error {e:e}");
    }
}

#[test]
fn taut_start_has_no_slack_or_snap_in_the_first_second() {
    // the paper tank, and the same team on a line 9 m east of the origin (f32 reported 42
    // condition changes there in the first second)
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/paper_tank.toml");
    let far = [
        "tank.size=[21.0,3.0]".to_string(),
        "reference={kind=\"line\",start=[8.0,0.0],heading=0.0,speed=0.07}".to_string(),
    ];
    for set in [&[][..], &far[..]] {
        let w = load_world(path.as_ref(), set).expect("world");
        let m = support::model(&w);
        let ctrl = Registry::builtin()
            .build(&w.controller, None)
            .expect("controller");
        let mut r = flotilla::runner::Runner::new(&m, flotilla::runner::PlantKind::Rapier, ctrl)
            .expect("runner");
        assert!(r
            .plant()
            .state()
            .cables
            .iter()
            .all(|c| c.condition == CableCondition::Taut));
        for _ in 0..240 {
            assert!(r.step());
            let s = r.plant().state();
            for (i, c) in s.cables.iter().enumerate() {
                assert_eq!(
                    c.condition,
                    CableCondition::Taut,
                    "{set:?}: cable {i} at t = {} s",
                    s.t
                );
            }
        }
    }
}
