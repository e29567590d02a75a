//! Cables: a slack cable carries exactly zero tension (and the load feels nothing); a
//! slack → taut snap is finite and counted; a taut rope stretches < 0.05 % in a 60 s
//! random-thrust stress run at the default dt; a cable over its breaking load breaks.

use crate::support;

use flotilla::control::Wrench;
use flotilla::metrics::MetricsAccumulator;
use flotilla::physics::RapierPlant;
use flotilla::plant::{CableCondition, Plant};
use flotilla::world::{CableModel, VehicleStart};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

#[test]
fn slack_cable_carries_exactly_zero_tension_then_snaps_once() {
    let mut w = support::single_tow();
    w.vehicles[0].start = VehicleStart::Cable {
        angle: 0.0,
        heading: 0.0,
        slack: 0.5,
    };
    support::assert_valid(&w);
    let model = support::model(&w);
    let mut p = RapierPlant::new(&model);
    let mut m = MetricsAccumulator::new(&model, p.state());
    let r = w.reference.sample(0.0);
    let cmd = [Wrench {
        force: 0.02,
        torque: 0.0,
    }];
    let (mut slack_steps, mut snapped_at) = (0, None);
    for k in 0..(6.0 / w.simulation.dt) as usize {
        p.step(&cmd).expect("step");
        let s = p.state();
        m.on_step(s, &r, 0.0, &[false], w.simulation.dt);
        let c = s.cables[0];
        if snapped_at.is_none() {
            if c.condition == CableCondition::Slack {
                slack_steps += 1;
                assert_eq!(c.tension, 0.0, "slack cable with tension at step {k}");
                assert!(c.length < 0.3);
                // nothing reaches the load while the cable is slack
                assert_eq!(s.load.velocity.norm(), 0.0);
            } else {
                snapped_at = Some(k);
                assert!(
                    c.tension.is_finite() && c.tension > 0.0,
                    "snap tension {}",
                    c.tension
                );
            }
        }
    }
    assert!(
        slack_steps > 100,
        "the vehicle should travel slack first ({slack_steps} steps)"
    );
    assert!(snapped_at.is_some(), "the cable never came taut");
    let metrics = m.finish(
        flotilla::metrics::Termination::Completed,
        String::new(),
        6.0,
        1.0,
    );
    assert_eq!(metrics.snap_events, 1, "{metrics:?}");
    assert_eq!(
        metrics.slack_events, 0,
        "an inelastic rope does not rebound"
    );
    assert!(metrics.peak_tension_n.is_finite());
}

#[test]
fn taut_rope_stretches_less_than_0_05_percent_under_random_thrust() {
    let mut w = support::paper();
    w.tank.walls = false;
    w.tank.size = [40.0, 40.0];
    support::assert_valid(&w);
    let dt = w.simulation.dt;
    let mut p = RapierPlant::new(&support::model(&w));
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut cmd = [Wrench::default(); 2];
    let (mut max_stretch, mut taut_steps): (f64, usize) = (0.0, 0);
    let hold = (0.5 / dt) as usize;
    for k in 0..(60.0 / dt) as usize {
        if k % hold == 0 {
            for c in &mut cmd {
                c.force = rng.random_range(-0.04..0.08);
                c.torque = rng.random_range(-1.2e-3..1.2e-3);
            }
        }
        p.step(&cmd).expect("step");
        for c in &p.state().cables {
            max_stretch = max_stretch.max((c.length - 0.3) / 0.3);
            if c.condition == CableCondition::Taut {
                taut_steps += 1;
            }
        }
    }
    assert!(
        taut_steps > 1000,
        "the stress run must load the cables ({taut_steps})"
    );
    assert!(
        max_stretch < 5e-4,
        "max stretch {:.3} %",
        100.0 * max_stretch
    );
}

#[test]
fn cable_over_its_breaking_load_breaks_and_goes_quiet() {
    let mut w = support::single_tow();
    w.vehicles[0].cable.breaking_load = Some(0.005);
    w.vehicles[0].cable.model = CableModel::Rope;
    let mut p = RapierPlant::new(&support::model(&w));
    let cmd = [Wrench {
        force: 0.05,
        torque: 0.0,
    }];
    let mut broke = false;
    for _ in 0..(5.0 / w.simulation.dt) as usize {
        p.step(&cmd).expect("step");
        let c = p.state().cables[0];
        if broke {
            assert_eq!(c.condition, CableCondition::Broken);
            assert_eq!(c.tension, 0.0);
        }
        broke |= c.condition == CableCondition::Broken;
    }
    assert!(broke);
    // the load, no longer towed, slows down while the vehicle runs away
    let s = p.state();
    assert!(s.vehicles[0].position.x - s.load.position.x > 0.6);
}

#[test]
fn elastic_cable_steady_tension_matches_the_rope() {
    let run = |elastic: bool| {
        let mut w = support::single_tow();
        if elastic {
            w.vehicles[0].cable.model = CableModel::Elastic {
                stiffness: 355.0,
                damping: 1.0,
                backstop: 1.05,
            };
        }
        let mut p = RapierPlant::new(&support::model(&w));
        let cmd = [Wrench {
            force: 0.01,
            torque: 0.0,
        }];
        for _ in 0..(30.0 / w.simulation.dt) as usize {
            p.step(&cmd).expect("step");
        }
        p.state().cables[0]
    };
    let (rope, spring) = (run(false), run(true));
    assert!(
        (rope.tension - spring.tension).abs() < 1e-3 * rope.tension,
        "{rope:?} {spring:?}"
    );
    // the spring stretches by T/k
    let stretch = spring.length - 0.3;
    assert!(
        (stretch - spring.tension / 355.0).abs() < 0.05 * stretch,
        "{spring:?}"
    );
}
