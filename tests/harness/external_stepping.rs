//! The runner driven from outside, with no controller object (what the Gymnasium environment
//! and Python agents use): `advance_to_tick` stops at each control tick with its observation,
//! `apply_tick` takes the tick's command. Driving it with a bundled controller's own commands
//! reproduces that controller's run bit for bit, a command held with `set_command` through
//! `step` is the same run as the same command applied at every tick, and a bad command ends
//! the run as `controller_failed`.

use flotilla::control::registry::Registry;
use flotilla::control::{Command, Diagnostics, Wrench};
use flotilla::metrics::Termination;
use flotilla::runner::{Episode, PlantKind, Runner};
use flotilla::world::Model;

fn paper_model() -> Model {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/paper_tank.toml");
    Model::load(path.as_ref(), &[], &Registry::builtin()).expect("bundled world")
}

#[test]
fn externally_driven_formation_pd_reproduces_its_own_run_exactly() {
    let model = paper_model();
    let reg = Registry::builtin();
    let episode = Episode {
        controller: "formation_pd".into(),
        ..Episode::of(&model)
    };
    let model = episode.model(&model, &reg).unwrap();
    let own = episode
        .runner(&model, &reg)
        .unwrap()
        .run(None::<std::io::Sink>)
        .unwrap();

    let mut ctrl = reg.build(&model.world().controller, None).unwrap();
    ctrl.reset(model.plant_info(), model.world().simulation.seed)
        .unwrap();
    let mut r = Runner::without_controller(&model, PlantKind::Rapier.build(&model).unwrap());
    assert!(!r.has_controller());
    let n = model.vehicle_count();
    let mut cmd = Command {
        vehicles: vec![Wrench::default(); n],
    };
    let mut diag = Diagnostics::default();
    let mut ticks = 0;
    while r.advance_to_tick() {
        ctrl.update(r.observation(), &mut cmd, &mut diag).unwrap();
        ticks += 1;
        if !r.apply_tick(&cmd.vehicles) {
            break;
        }
    }
    let driven = r.finish(own.wall_time_s);
    assert_eq!(
        ticks,
        model.steps().div_ceil(model.control_every()),
        "every tick once"
    );
    assert_eq!(driven.termination, Termination::Completed);
    let json = |m: &flotilla::metrics::Metrics| serde_json::to_string(m).unwrap();
    assert_eq!(json(&driven), json(&own));
}

#[test]
fn a_non_finite_or_wrongly_sized_external_command_ends_the_run_as_controller_failed() {
    let model = paper_model();
    for bad in [
        vec![
            Wrench {
                force: f64::NAN,
                torque: 0.0
            };
            2
        ],
        vec![Wrench::default(); 3],
    ] {
        let mut r = Runner::without_controller(&model, PlantKind::Rapier.build(&model).unwrap());
        assert!(r.advance_to_tick());
        assert!(r.apply_tick(&[Wrench::default(); 2]));
        assert!(r.advance_to_tick());
        assert!(!r.apply_tick(&bad));
        assert!(!r.advance_to_tick(), "the run stays over");
        let m = r.finish(0.0);
        assert_eq!(m.termination, Termination::ControllerFailed);
        assert!(
            m.termination_detail.contains("t = 0.0166"),
            "{}",
            m.termination_detail
        );
    }
}

#[test]
fn a_command_held_through_step_is_the_same_run_as_applying_it_at_every_tick() {
    let model = paper_model();
    let plant = || PlantKind::Rapier.build(&model).unwrap();
    let push = [
        Wrench {
            force: 0.02,
            torque: 1e-4,
        },
        Wrench {
            force: 0.015,
            torque: -1e-4,
        },
    ];
    let mut held = Runner::without_controller(&model, plant());
    assert!(held.set_command(&push));
    let held = held.run(None::<std::io::Sink>).unwrap();

    let mut ticked = Runner::without_controller(&model, plant());
    while ticked.advance_to_tick() && ticked.apply_tick(&push) {}
    let ticked = ticked.finish(held.wall_time_s);
    assert_eq!(
        held.termination, ticked.termination,
        "{}",
        held.termination_detail
    );
    assert!(held.steps > 0);
    let json = |m: &flotilla::metrics::Metrics| serde_json::to_string(m).unwrap();
    assert_eq!(json(&held), json(&ticked));
}
