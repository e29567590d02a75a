//! worlds/load_drift.toml, the paper's 5–10 s episode: a scheduled gust pushes the load toward
//! vehicle 0 and that cable goes slack for a noticeable time (> 1 s) with the published law
//! (`geometric_paper`), only during the episode; without the gust the same world has no slack,
//! and the run completes either way. The extended `geometric` (tension loop) keeps it taut.

use crate::support;

use flotilla::control::registry;
use flotilla::metrics::Termination;
use flotilla::plant::CableCondition;
use flotilla::world::load_world;

#[test]
fn the_gust_slackens_the_cable_toward_which_it_drives_the_load() {
    let w = load_world(
        concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/load_drift.toml").as_ref(),
        &[],
    )
    .unwrap();
    let mut calm = w.clone();
    calm.disturbances.gusts_at.clear();
    for (world, gusty) in [(&w, true), (&calm, false)] {
        let ctrl = registry::build(&world.controller, Some("geometric_paper")).unwrap();
        let mut r = support::runner(world, ctrl);
        let mut slack_times = Vec::new();
        while r.step() {
            let s = r.plant().state();
            if s.cables[0].condition == CableCondition::Slack {
                slack_times.push(s.t);
            }
        }
        let m = r.finish(0.0);
        assert_eq!(m.termination, Termination::Completed);
        if gusty {
            assert!(m.cables[0].longest_slack_s > 1.0, "{:?}", m.cables[0]);
            assert!(
                slack_times.iter().all(|t| (5.0..11.0).contains(t)),
                "slack outside the episode"
            );
            assert_eq!(m.gusts, 1);
        } else {
            assert!(slack_times.is_empty(), "slack without the gust");
        }
    }
}

#[test]
fn the_extended_law_keeps_the_cable_taut_through_the_gust() {
    // measured: no slack step, settled RMS 1.0e-3 m (the published law: 5.8e-3 m, 1.7 s slack)
    let w = load_world(
        concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/load_drift.toml").as_ref(),
        &[],
    )
    .unwrap();
    let m = support::runner(
        &w,
        registry::build(&w.controller, Some("geometric")).unwrap(),
    )
    .run(None::<std::io::Sink>)
    .expect("run");
    assert_eq!(m.termination, Termination::Completed);
    assert_eq!(m.slack_fraction, 0.0, "{:?}", m.cables);
    assert!(
        m.tracking_rms_settled_m < 2e-3,
        "{}",
        m.tracking_rms_settled_m
    );
}
