//! The extended `geometric` retimes its reference where the demand is out of what the cables
//! and thrusters give (`governor`: `flotilla::control::geometric`'s governor): a 1000 kg barge
//! started from rest behind a reference already at 0.5 m/s is brought up to it late and then
//! caught up, where the law on time saturates every cable and thruster and loses the barge.
//! The run is still judged against the reference on time.

use crate::support;

use flotilla::metrics::Metrics;

fn barge(governor: bool) -> (Metrics, flotilla::runlog::RunLog) {
    let w = support::bundled("harbour_tow", &["load.mass=1000.0".to_string()]);
    let w = support::with_param(&w, "geometric", "governor", governor.into());
    support::run_logged(&w, false, "geometric")
}

#[test]
fn a_heavy_barge_started_behind_its_reference_is_caught_up_not_lost() {
    // measured: governed, 73.7 mm settled, the reference up to 4.30 s late and 1.6 ms late at
    // the end of the 240 s run (68.0 mm and 4.35 s with the load's own current estimate,
    // `current = "load"`, before the vehicles bounded it); on time, the load is lost, 65.0 m
    let (on, log) = barge(true);
    let (off, _) = barge(false);
    assert!(
        on.tracking_rms_settled_m < 0.08,
        "{}",
        on.tracking_rms_settled_m
    );
    assert!(
        off.tracking_rms_settled_m > 10.0,
        "{}",
        off.tracking_rms_settled_m
    );
    let delay = support::diagnostic(&log, "governor_delay").expect("the governor logs its delay");
    let max = delay.iter().copied().fold(0.0, f64::max);
    assert!((3.5..5.5).contains(&max), "largest delay {max} s");
    assert!(
        *delay.last().unwrap() < 0.1,
        "final delay {:?}",
        delay.last()
    );
}
