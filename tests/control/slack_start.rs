//! Slack, measured (issue 6): from `worlds/slack_start.toml` (both cables 30 % slack at t = 0)
//! the per-cable figures count the slack episodes, their longest duration and the snaps with
//! their impulse; the published geometric law (`geometric_paper`), which assumes taut cables,
//! loses the load there (the paper's own caveat), while formation_pd, which never relies on cable
//! tension, tracks; the extended `geometric` tracks too, after snapping its cables taut hard.

use crate::support;

use flotilla::control::registry;
use flotilla::metrics::Metrics;
use flotilla::world::load_world;

fn run(controller: &str) -> Metrics {
    let w = load_world(
        concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/slack_start.toml").as_ref(),
        &[],
    )
    .expect("bundled world");
    let ctrl = registry::build(&w.controller, Some(controller)).expect("controller");
    let m = support::runner(&w, ctrl)
        .run(None::<std::io::Sink>)
        .expect("run");
    assert_eq!(m.termination.as_str(), "completed");
    m
}

#[test]
fn slack_start_is_measured_per_cable() {
    let m = run("formation_pd");
    assert_eq!(m.cables.len(), 2);
    for c in &m.cables {
        assert!(c.slack_episodes >= 1, "a slack start is an episode: {c:?}");
        assert!(
            c.snaps >= 1 && c.max_snap_impulse_ns > 0.0 && c.max_snap_impulse_ns.is_finite(),
            "{c:?}"
        );
        assert!(c.longest_slack_s > 0.0 && c.longest_slack_s < 28.5, "{c:?}");
        assert!(c.slack_fraction > 0.0 && c.slack_fraction < 1.0);
    }
    let longest = m
        .cables
        .iter()
        .map(|c| c.longest_slack_s)
        .fold(0.0, f64::max);
    assert_eq!(m.longest_slack_s, longest);
    assert!(m.snap_events >= 2);
    assert!(
        m.tracking_rms_settled_m < 0.05,
        "formation_pd settled {} m",
        m.tracking_rms_settled_m
    );
}

#[test]
fn published_geometric_law_loses_the_load_from_a_slack_start() {
    // measured: 56 % slack, 0.39 m settled
    let m = run("geometric_paper");
    assert!(m.slack_fraction > 0.3, "slack {}", m.slack_fraction);
    assert!(
        m.tracking_rms_settled_m > 0.1,
        "settled {} m",
        m.tracking_rms_settled_m
    );
}

#[test]
fn extended_geometric_law_snaps_taut_and_tracks_from_a_slack_start() {
    // measured: 3.9e-4 m settled, no slack after 15 s, but a 1.53 N peak tension as the cables
    // come taut (geometric_recovery: 0.23 N)
    let m = run("geometric");
    assert!(
        m.tracking_rms_settled_m < 2e-3,
        "settled {} m",
        m.tracking_rms_settled_m
    );
    assert_eq!(m.slack_fraction_settled, 0.0);
    assert!(m.peak_tension_n > 1.0, "peak {} N", m.peak_tension_n);
}
