//! `mpc` hands a lost load to slots (`regroup`, `regroup_time`): once the load has stayed
//! farther from its reference than a fraction of the cable length for a while, the team
//! follows `formation_pd`'s slots, fixed to the reference, which tow the load back as a
//! trailer; within a quarter of that distance it plans again.
//! A local plan cannot bring back a load that points away from where its reference went: on
//! the marina's hairpin start every pull in the plan's linearisation moved the pontoon away.

use crate::support;

use flotilla::metrics::Metrics;

fn marina(regroup: f64) -> Metrics {
    // harbour_tow_three with its 300 kg pontoon on the 1000 s loop (a standard field_marina
    // scenario), run to 160 s (settled from 120 s) to keep the test short
    let sets: Vec<String> = [
        "load.mass=300",
        "reference.period=1000",
        "simulation.duration=160",
    ]
    .map(String::from)
    .to_vec();
    let w = support::bundled("harbour_tow_three", &sets);
    let w = support::with_param(&w, "mpc", "regroup", regroup.into());
    support::run_logged(&w, false, "mpc").0
}

#[test]
fn mpc_no_longer_loses_the_marina_pontoon_round_the_hairpin_start() {
    // measured to 160 s: 19.8 mm settled and no settled slack with the default hand-over (0.3
    // of the cable length for 2 s carried by the tow's time; 20.7 mm over the full 240 s),
    // 51.1 m without it (57.8 m over 240 s: the pontoon never caught up after the start)
    let on = marina(0.3);
    let off = marina(0.0);
    assert!(
        on.tracking_rms_settled_m < 0.025,
        "{}",
        on.tracking_rms_settled_m
    );
    assert_eq!(on.slack_fraction_settled, 0.0);
    assert!(
        off.tracking_rms_settled_m > 10.0,
        "{}",
        off.tracking_rms_settled_m
    );
}
