//! worlds/load_drift.toml, the paper's 5–10 s episode: a scheduled gust pushes the load toward
//! vehicle 0 and that cable goes slack for a noticeable time (> 1 s) with the default geometric
//! controller, only during the episode; without the gust the same world has no slack, and the
//! run completes either way.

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
        let mut r = support::runner(world, registry::build(&world.controller, None).unwrap());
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
