//! The geometric law's current estimate (`current = "estimate"`, `control::current`,
//! `CurrentObserver::with_vehicles`) does not read a push on the load as water. The load alone
//! cannot tell a push along its path from a current along it; the vehicles can (the current
//! moves them, the push does not), so the load's reading along its axis is kept near their
//! surge balances'. Pinned: a push ahead of a two-boat tow, which the load alone
//! (`current = "load"`) reads as 4 cm/s of water and loses the tow over, and a true current,
//! which both read alike.

use crate::support;

use flotilla::world::World;

fn with_model(sets: &[&str], model: &str) -> World {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    let w = support::bundled("paper_tank", &sets);
    support::with_param(&w, "geometric", "current", model.into())
}

/// The tank's diagonal at 7 cm/s, pushed 2.5 mN along it from 6 to 10 s (suites/gusts.toml's
/// `gust_line_ahead`, two boats at the sterns).
const PUSH_AHEAD: [&str; 2] = [
    "reference={kind=\"line\",start=[-0.8,-0.8],heading=0.7853981633974483,speed=0.07}",
    "disturbances.gusts_at=[{t=6.0,duration=4.0,body=\"load\",force=[0.00177,0.00177]}]",
];

#[test]
fn a_push_ahead_of_the_tow_is_not_read_as_a_current() {
    // measured in still water, the estimate's largest error from 6 to 12 s and the settled
    // RMS: "estimate" 3.8 mm/s and 0.7 mm; "load" 42.7 mm/s and 245 mm with 53 % of the run
    // slack
    let (m, log) = support::run_logged(&with_model(&PUSH_AHEAD, "estimate"), false, "geometric");
    let e = support::estimate_error(&log, [0.0, 0.0], 6.0, 12.0);
    assert!(e < 5e-3, "{e}");
    assert!(
        m.tracking_rms_settled_m < 1.5e-3,
        "{}",
        m.tracking_rms_settled_m
    );
    let (m, log) = support::run_logged(&with_model(&PUSH_AHEAD, "load"), false, "geometric");
    let e = support::estimate_error(&log, [0.0, 0.0], 6.0, 12.0);
    assert!(e > 0.03, "{e}");
    assert!(
        m.tracking_rms_settled_m > 0.1,
        "{}",
        m.tracking_rms_settled_m
    );
}

#[test]
fn a_true_current_is_read_as_the_load_alone_reads_it() {
    // measured, 2 cm/s from behind on the tan curve, the largest error after 20 s: 0.73 mm/s
    // both ways; settled 0.2 mm
    let sets = ["water.current={ kind = \"uniform\", velocity = [-0.02, 0.0] }"];
    let (m, log) = support::run_logged(&with_model(&sets, "estimate"), false, "geometric");
    let e = support::estimate_error(&log, [-0.02, 0.0], 20.0, f64::INFINITY);
    assert!(e < 1e-3, "{e}");
    assert!(
        m.tracking_rms_settled_m < 4e-4,
        "{}",
        m.tracking_rms_settled_m
    );
}
