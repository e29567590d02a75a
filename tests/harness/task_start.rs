//! The task's start-state randomisation and its reward's scale (`flotilla::task::Randomize`,
//! `tracking_scale`): a drawn start is the one the episode runs (the load's observed heading
//! error is the drawn heading, the world compiled with the drawn slack and current), the same
//! seed draws the same start and another seed another, turning one range off leaves the other
//! draws as they were, ranges break their rules by name, slack is refused for a world-frame
//! vehicle; the tracking bonus is ½ at one tracking scale on every world size.

use flotilla::control::registry::Registry;
use flotilla::task::{tracking_bonus, tracking_scale, Randomize, RandomizeError, Task, TaskError};
use flotilla::world::Model;

use crate::task_rollout::task_of;

const ALL: Randomize = Randomize {
    load_lateral: 0.05,
    load_heading: 0.3,
    slack: 0.2,
    current: 0.02,
};

#[test]
fn a_drawn_start_is_the_one_the_episode_runs_and_its_seed_reproduces_it() {
    let mut t = task_of("worlds/paper_tank.toml", &[]);
    let mut obs = vec![0.0; Task::obs_dim(t.vehicles())];
    t.set_randomize(ALL).expect("ranges within their rules");
    t.reset(7, &mut obs).expect("reset");
    let d = t.drawn().clone();
    let (lat, head) = (d.load_lateral.unwrap(), d.load_heading.unwrap());
    assert!(lat.abs() <= 0.05 && head.abs() <= 0.3, "{d:?}");
    let slack = d.slack.clone().unwrap();
    assert_eq!(slack.len(), 2);
    assert!(slack.iter().all(|s| (0.0..=0.2).contains(s)), "{slack:?}");
    let c = d.current.unwrap();
    assert!(c[0].hypot(c[1]) <= 0.02, "{c:?}");
    // the observation's heading error is the drawn heading (the paper tank's sensors are ideal)
    assert!((obs[2] - head).abs() < 1e-12, "{} vs {head}", obs[2]);
    // the load's observed offset from the reference is the drawn lateral offset
    assert!(
        (obs[0].hypot(obs[1]) - lat.abs()).abs() < 1e-9,
        "{:?}",
        &obs[..2]
    );
    let first = obs.clone();
    t.reset(7, &mut obs).expect("reset");
    assert_eq!(obs, first, "the same seed draws the same start");
    t.reset(8, &mut obs).expect("reset");
    assert_ne!(t.drawn(), &d, "another seed draws another start");
    // one range off: the others' draws are unchanged
    let no_slack = Randomize { slack: 0.0, ..ALL };
    t.reset_with(7, no_slack, &mut obs).expect("reset");
    assert_eq!(t.drawn().slack, None);
    assert_eq!(t.drawn().current, d.current);
    assert_eq!(t.drawn().load_heading, d.load_heading);
    // reset_with is for one episode: the task's own ranges stay
    assert_eq!(t.randomize(), ALL);
}

#[test]
fn without_ranges_the_episode_is_the_worlds_own_to_the_bit() {
    let mut a = task_of("worlds/paper_tank.toml", &[]);
    let mut b = task_of("worlds/paper_tank.toml", &[]);
    b.set_randomize(Randomize::default()).expect("no ranges");
    let (mut oa, mut ob) = (vec![0.0; 36], vec![0.0; 36]);
    a.reset(3, &mut oa).expect("reset");
    b.reset_with(3, Randomize::default(), &mut ob)
        .expect("reset");
    for _ in 0..60 {
        let sa = a.step(&[0.2, -0.1, 0.4, 0.0], &mut oa);
        let sb = b.step(&[0.2, -0.1, 0.4, 0.0], &mut ob);
        assert_eq!(sa.reward.to_bits(), sb.reward.to_bits());
    }
    assert_eq!(oa, ob);
    assert!(b.drawn().load_lateral.is_none());
}

#[test]
fn bad_ranges_are_refused_by_name() {
    let mut r = Randomize::default();
    assert_eq!(
        r.set("slack", 1.0).unwrap_err().to_string(),
        "randomize.slack must be a finite number >= 0 and < 1 (got 1)"
    );
    assert!(matches!(
        r.set("current", f64::NAN),
        Err(RandomizeError::Range { key: "current", .. })
    ));
    assert_eq!(
        r.set("load_heading", -0.1).unwrap_err().to_string(),
        "randomize.load_heading must be a finite number >= 0 (got -0.1)"
    );
    assert!(r
        .set("mass", 0.1)
        .unwrap_err()
        .to_string()
        .contains("unknown key `mass` (known: load_lateral, load_heading, slack, current)"));
    assert!(r.is_off(), "nothing refused was set");
    // a range set by hand breaks its rule at the task, not at the draw
    let mut t = task_of("worlds/paper_tank.toml", &[]);
    let bad = Randomize {
        load_lateral: f64::INFINITY,
        ..Randomize::default()
    };
    assert!(matches!(
        t.set_randomize(bad),
        Err(TaskError::Randomize(RandomizeError::Range {
            key: "load_lateral",
            ..
        }))
    ));
    let mut obs = vec![0.0; 36];
    assert!(t.reset_with(1, bad, &mut obs).is_err());
    // slack needs cable-frame starts
    let mut w = task_of(
        "worlds/paper_tank.toml",
        &["vehicles.1.start={frame=\"world\",x=-0.6966,y=-0.4830,heading=0.5158}"],
    );
    assert_eq!(
        w.set_randomize(Randomize {
            slack: 0.1,
            ..Randomize::default()
        })
        .unwrap_err()
        .to_string(),
        "randomize.slack needs every vehicle to start in the cable frame; vehicles.1.start is in the world frame"
    );
}

#[test]
fn the_tracking_bonus_is_half_at_one_tracking_scale_on_every_world_size() {
    for (world, cable) in [
        ("worlds/paper_tank.toml", 0.30),
        ("worlds/harbour_tow.toml", 10.0),
    ] {
        let t = task_of(world, &[]);
        assert!(
            (t.tracking_scale() - 0.1 * cable).abs() < 1e-12,
            "{world}: {}",
            t.tracking_scale()
        );
        let l = t.tracking_scale();
        assert_eq!(tracking_bonus(0.0, l), 1.0);
        assert!((tracking_bonus(l, l) - 0.5).abs() < 1e-15);
        assert!((tracking_bonus(3.0 * l, l) - 0.1).abs() < 1e-15);
        assert_eq!(tracking_bonus(f64::NAN, l), 0.0);
    }
    let reg = Registry::builtin();
    let m = Model::load("worlds/paper_tank.toml".as_ref(), &[], &reg).expect("world");
    assert!((tracking_scale(&m) - 0.03).abs() < 1e-12);
}
