//! The extended `geometric` caps its heading loop by the thrusters' described lag
//! (`lag_bandwidth`: ω_n τ ≤ 0.7): four boats whose thrust lags 0.2 s track the paper's curve,
//! where the uncapped loop (ω_n = 4 rad/s) chases its own lag, folds the formation and loses the
//! load (the standard suite's `thrust_lag` family at N = 4).

use crate::support;

use flotilla::metrics::Metrics;
use flotilla::world::World;

fn lagging_four(lag_bandwidth: Option<f64>) -> World {
    let mut w = support::paper_team(4, -0.06);
    for v in &mut w.vehicles {
        v.thrusters.lag = 0.2;
    }
    if let Some(c) = lag_bandwidth {
        w.controller
            .params
            .entry("geometric".to_string())
            .or_default()
            .insert("lag_bandwidth".into(), toml::Value::Float(c));
    }
    support::assert_valid(&w);
    w
}

fn run(w: &World) -> Metrics {
    support::run_logged(w, false, "geometric").0
}

#[test]
fn four_vehicles_with_a_0_2_s_thrust_lag_track_with_the_capped_heading_loop() {
    // measured: settled RMS 0.3 mm, no settled slack (ω_n = 3.5 rad/s)
    let m = run(&lagging_four(None));
    assert!(
        m.tracking_rms_settled_m < 1e-3,
        "{}",
        m.tracking_rms_settled_m
    );
    assert_eq!(m.slack_fraction_settled, 0.0);
}

#[test]
fn uncapped_the_heading_loop_chases_a_0_2_s_lag_and_loses_the_load() {
    // measured with lag_bandwidth = 0: settled RMS 0.97 m, 56 % settled slack
    let m = run(&lagging_four(Some(0.0)));
    assert!(
        m.tracking_rms_settled_m > 0.5,
        "{}",
        m.tracking_rms_settled_m
    );
    assert!(
        m.slack_fraction_settled > 0.3,
        "{}",
        m.slack_fraction_settled
    );
}
