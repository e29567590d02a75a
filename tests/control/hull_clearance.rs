//! Six boats on one tow point sit a few centimetres apart: the extended `geometric` keeps each
//! hull clear of the others as it turns to its heading (`clearance`, the check of
//! `control::clearance`), where without it the boats' hulls collide, the cables go slack and the
//! formation is lost (the standard suite's six stern-hitched vehicles on the circle).

use crate::support;

use flotilla::metrics::Metrics;
use flotilla::world::World;

/// The paper tank's boats, six at the sterns, on the suite's circle (r 0.8 m at 6 cm/s).
fn six_on_the_circle() -> World {
    let mut w = support::paper_team(6, -0.06);
    w.reference =
        toml::from_str("kind = \"circle\"\ncenter = [0.0, 0.0]\nradius = 0.8\nspeed = 0.06")
            .expect("reference");
    support::assert_valid(&w);
    w
}

fn run(w: &World) -> Metrics {
    support::run_logged(w, false, "geometric").0
}

#[test]
fn six_stern_hitched_vehicles_on_a_circle_keep_their_hulls_apart() {
    // measured: no collision, hulls at least 8.6 mm apart, settled RMS 1.9 mm, no slack; the
    // check held a heading on 299 ticks
    let m = run(&six_on_the_circle());
    assert_eq!(m.collisions, 0, "{m:?}");
    assert!(m.min_separation_m > 0.005, "{}", m.min_separation_m);
    assert!(
        m.tracking_rms_settled_m < 2.5e-3,
        "{}",
        m.tracking_rms_settled_m
    );
    assert_eq!(m.slack_fraction_settled, 0.0);
    assert!(m.controller_flags.get("clearance").copied().unwrap_or(0) > 0);
}

#[test]
fn without_the_clearance_check_six_hulls_collide_and_lose_the_load() {
    // measured with clearance = 0: 24 collisions, 71 % settled slack, settled RMS 0.26 m
    let mut w = six_on_the_circle();
    w.controller
        .params
        .entry("geometric".to_string())
        .or_default()
        .insert("clearance".into(), toml::Value::Float(0.0));
    let m = run(&w);
    assert!(m.collisions > 10, "{}", m.collisions);
    assert!(
        m.slack_fraction_settled > 0.3,
        "{}",
        m.slack_fraction_settled
    );
    assert!(
        m.tracking_rms_settled_m > 0.1,
        "{}",
        m.tracking_rms_settled_m
    );
}
