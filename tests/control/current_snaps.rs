//! The current estimate (`control::current`) is not fooled by what is not current: a rope that
//! snaps taut is an impulse the tick's tension sample miscounts, so on such a tick the observer
//! takes the load's measured change of surge speed instead; and a chain in the water pulls the
//! load by its own drag besides its tension, which the observer's balance includes.

use crate::support;

use flotilla::world::World;

fn in_current(world: &str, c: f64) -> World {
    support::bundled(
        world,
        &[format!(
            "water.current={{ kind = \"uniform\", velocity = [{c}, 0.0] }}"
        )],
    )
}

#[test]
fn a_slack_start_that_snaps_taut_is_not_read_as_current() {
    // measured after the first second (the estimate starts at still water): 1 cm/s, 6.2 mm/s
    // at most; −2 cm/s, 12.1 mm/s, and 0.73 mm/s after 15 s. Integrating the snap's sample as
    // surge instead: 50.7 and 57.3 mm/s, and 12.9 mm/s after 15 s
    let (_, log) = support::run_logged(&in_current("slack_start", 0.01), false, "geometric");
    let e = support::estimate_error(&log, [0.01, 0.0], 1.0, f64::INFINITY);
    assert!(e < 8e-3, "{e}");
    let (m, log) = support::run_logged(&in_current("slack_start", -0.02), false, "geometric");
    let (e, settled) = (
        support::estimate_error(&log, [-0.02, 0.0], 1.0, f64::INFINITY),
        support::estimate_error(&log, [-0.02, 0.0], 15.0, f64::INFINITY),
    );
    assert!(e < 0.014, "{e}");
    assert!(settled < 1e-3, "{settled}");
    assert!(
        m.tracking_rms_settled_m < 1e-3,
        "{}",
        m.tracking_rms_settled_m
    );
}

#[test]
fn a_chain_in_a_current_is_estimated_with_its_own_drag() {
    // measured: 2.26 mm/s at most after 15 s in a 1 cm/s current; 7.0 mm/s with the balance
    // on the tension alone (the chain's drag on the load read as still water)
    let (_, log) = support::run_logged(&in_current("paper_tank_chain", 0.01), false, "geometric");
    let e = support::estimate_error(&log, [0.01, 0.0], 15.0, f64::INFINITY);
    assert!(e < 3e-3, "{e}");
}
