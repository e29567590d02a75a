//! The Gymnasium task in the core (`flotilla::task`), run from Rust with the reference rollout
//! (`tests/support/task_rollout.rs`: the paper tank with sensor noise and a random current):
//! the observation has 10 + 13 N entries, the rewards are finite and ≤ 1, the same seed twice
//! gives the same bits, another seed other ones; a step after the end changes nothing; the
//! weights refuse bad values by name and a bad duration is a typed error; the JSON the Python
//! check reads holds every step as bits. (`tests/packages.rs` replays the same rollout through
//! `flotilla.gym.TowEnv` and asserts identical bits.)

use flotilla::control::registry::Registry;
use flotilla::runner::PlantKind;
use flotilla::task::{Task, TaskError, Weights};
use flotilla::world::Model;

use crate::task_rollout::{rollout, task, to_json, Rollout, SEED, SET, STEPS, WORLD};

fn bits(r: &Rollout) -> (Vec<Vec<u64>>, Vec<u64>) {
    (
        r.observations
            .iter()
            .map(|o| o.iter().map(|x| x.to_bits()).collect())
            .collect(),
        r.rewards.iter().map(|x| x.to_bits()).collect(),
    )
}

#[test]
fn the_reference_rollout_is_well_formed_and_reproducible() {
    let mut t = task();
    let n = t.vehicles();
    assert_eq!(n, 2);
    assert_eq!(Task::obs_dim(n), 10 + 13 * n);
    assert!((t.control_period() - 1.0 / 60.0).abs() < 1e-12);
    let a = rollout(&mut t, SEED);
    assert_eq!(t.seed(), SEED);
    assert_eq!(
        a.rewards.len(),
        STEPS,
        "the episode ended early: {:?}",
        t.termination()
    );
    assert!(!t.is_done(), "200 steps are within the paper tank's run");
    assert!((t.t() - STEPS as f64 / 60.0).abs() < 1e-9, "t = {}", t.t());
    assert_eq!(a.observations.len(), STEPS + 1);
    assert!(a.observations.iter().all(|o| o.len() == 10 + 13 * n));
    assert!(a
        .observations
        .iter()
        .all(|o| o.iter().all(|x| x.is_finite())));
    // a step is worth at most w_tracking = 1 (the tracking bonus), less the penalties
    assert!(
        a.rewards.iter().all(|r| r.is_finite() && *r <= 1.0),
        "{:?}",
        a.rewards
    );
    assert!(a.rewards.iter().any(|r| *r < 1.0));
    assert!(a.errors.iter().all(|e| e.is_finite() && *e >= 0.0));
    assert!(!a.terminated.iter().any(|&x| x) && !a.truncated.iter().any(|&x| x));
    // the applied command of the last period is in the observation: it follows the actions
    let last = &a.observations[1];
    let cmd = &last[9 + 10 * n..9 + 12 * n];
    assert!(cmd.iter().any(|&x| x != 0.0), "{cmd:?}");
    // the delivery flags are 0 or 1
    assert!(last[9 + 12 * n..].iter().all(|&f| f == 0.0 || f == 1.0));

    // the same seed again (a reset of the same task, and a fresh task): the same bits
    let b = rollout(&mut t, SEED);
    assert!(bits(&a) == bits(&b), "reset with the same seed differs");
    let c = rollout(&mut task(), SEED);
    assert!(
        bits(&a) == bits(&c),
        "a fresh task with the same seed differs"
    );
    // another seed: the sensor noise and the current differ
    let d = rollout(&mut t, SEED + 1);
    assert!(bits(&a).0 != bits(&d).0, "the seed drives the observations");
    assert!(bits(&a).1 != bits(&d).1, "the seed drives the current");
}

#[test]
fn the_rollout_json_holds_every_step_as_bits() {
    let r = rollout(&mut task(), SEED);
    let v: serde_json::Value = serde_json::from_str(&to_json(&r, SEED)).expect("JSON");
    assert_eq!(v["seed"], SEED);
    assert_eq!(v["world"], WORLD);
    assert_eq!(v["set"].as_array().expect("set").len(), SET.len());
    assert_eq!(v["set"][1], SET[1]);
    let obs = v["observations"].as_array().expect("observations");
    assert_eq!(obs.len(), r.observations.len());
    let first: Vec<u64> = obs[0]
        .as_array()
        .expect("row")
        .iter()
        .map(|h| u64::from_str_radix(h.as_str().expect("hex"), 16).expect("hex"))
        .collect();
    let want: Vec<u64> = r.observations[0].iter().map(|x| x.to_bits()).collect();
    assert_eq!(first, want);
    assert_eq!(
        v["rewards"].as_array().expect("rewards").len(),
        r.rewards.len()
    );
    assert_eq!(
        v["actions"].as_array().expect("actions").len(),
        r.actions.len()
    );
}

#[test]
fn a_step_after_the_end_is_terminated_and_changes_nothing() {
    let reg = Registry::builtin();
    let model = Model::load(
        WORLD.as_ref(),
        &[
            "simulation.duration=0.5".into(),
            "simulation.settle_time=0.0".into(),
        ],
        &reg,
    )
    .expect("world");
    let mut t = Task::new(
        &model,
        PlantKind::Rapier,
        None,
        true,
        Weights::default(),
        reg,
    )
    .expect("task");
    let mut obs = vec![0.0; Task::obs_dim(t.vehicles())];
    // before the first reset the episode is over
    assert!(t.is_done() && t.step(&[0.0; 4], &mut obs).terminated);
    t.reset(1, &mut obs).expect("reset");
    let mut steps = 0;
    loop {
        let s = t.step(&[0.0; 4], &mut obs);
        steps += 1;
        assert!(!s.terminated);
        if s.truncated {
            break;
        }
    }
    assert_eq!(steps, 30, "0.5 s at 60 Hz");
    let before = obs.clone();
    let s = t.step(&[1.0; 4], &mut obs);
    assert!(s.terminated && !s.truncated && s.reward == 0.0);
    assert_eq!(obs, before);
    assert!(t.metrics().is_some());
}

#[test]
fn bad_weights_and_durations_are_typed_errors() {
    let mut w = Weights::default();
    w.set("effort", 0.5).expect("a known weight");
    assert_eq!(w.effort, 0.5);
    let e = w.set("tracking", -1.0).unwrap_err();
    assert!(matches!(&e, TaskError::Weight { key, .. } if key == "tracking"));
    assert_eq!(
        e.to_string(),
        "reward_weights.tracking must be a finite number >= 0 (got -1)"
    );
    assert!(matches!(
        w.set("snap", f64::NAN),
        Err(TaskError::Weight { .. })
    ));
    let e = w.set("speed", 1.0).unwrap_err();
    assert!(matches!(&e, TaskError::UnknownWeight(k) if k == "speed"));
    assert!(e
        .to_string()
        .contains("known: tracking, effort, slack, snap, collision"));
    assert_eq!(
        w,
        Weights {
            effort: 0.5,
            ..Weights::default()
        }
    );
    assert_eq!(Weights::KEYS.len(), 5);

    let reg = Registry::builtin();
    let model = Model::load(WORLD.as_ref(), &[], &reg).expect("world");
    for d in [0.0, -1.0, f64::INFINITY] {
        let e = Task::new(&model, PlantKind::Rapier, Some(d), true, w, reg.clone())
            .err()
            .expect("a bad duration");
        assert!(matches!(e, TaskError::Duration(_)), "{e}");
        assert!(e
            .to_string()
            .starts_with("duration must be a finite number > 0"));
    }
}
