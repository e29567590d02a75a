//! The extended `geometric` acts on each measurement predicted to the tick from its stamp
//! (`predict`, `BodyMeasurement::predicted`): 50 ms of sensing latency with a 1 cm/s oblique
//! current, where acting on the stale samples slackened and snapped the cables (issue 31's
//! cause 2), and 50 ms with motion-capture noise and 2 % dropout; the prediction itself is
//! exact for a body turning at constant speed. (At 150 ms the load is lost either way.)

use crate::support;

use flotilla::control::BodyMeasurement;
use flotilla::metrics::Metrics;
use flotilla::world::World;
use nalgebra::Vector2;

/// The paper tank with `latency` (s) of sensing delay and a 1 cm/s current from the
/// south-west, plus `extra` overrides.
fn late(latency: f64, extra: &[&str]) -> World {
    let mut sets = vec![
        format!("sensors.latency={latency}"),
        "water.current={ kind = \"uniform\", velocity = [0.00707, 0.00707] }".to_string(),
    ];
    sets.extend(extra.iter().map(|s| s.to_string()));
    support::bundled("paper_tank", &sets)
}

fn run(w: &World, predict: bool) -> Metrics {
    let w = support::with_param(w, "geometric", "predict", predict.into());
    support::run_logged(&w, false, "geometric").0
}

#[test]
fn a_tenth_of_a_second_of_latency_in_a_current_tracks_with_predicted_measurements() {
    // measured: predicted, 0.8 mm settled, no settled slack; on the stale samples the load is
    // lost, 1.47 m settled, 46 snaps, 53 % of the cable time slack
    let w = late(0.1, &[]);
    let (on, off) = (run(&w, true), run(&w, false));
    assert!(
        on.tracking_rms_settled_m < 1.5e-3,
        "{}",
        on.tracking_rms_settled_m
    );
    assert_eq!(on.slack_fraction_settled, 0.0);
    assert!(
        off.tracking_rms_settled_m > 0.5,
        "{}",
        off.tracking_rms_settled_m
    );
}

#[test]
fn fifty_ms_with_noise_and_dropout_settles_closer_predicted() {
    // measured (1 mm / 0.5° noise, 2 % dropout, 50 ms, the current): 0.7 mm settled predicted,
    // 4.4 mm on the stale samples
    let w = late(
        0.05,
        &[
            "sensors.position_noise=0.001",
            "sensors.heading_noise=0.0087",
            "sensors.dropout=0.02",
        ],
    );
    let (on, off) = (run(&w, true), run(&w, false));
    assert!(
        on.tracking_rms_settled_m < 1e-3,
        "{}",
        on.tracking_rms_settled_m
    );
    assert!(
        off.tracking_rms_settled_m > 3e-3,
        "{}",
        off.tracking_rms_settled_m
    );
}

#[test]
fn a_turning_body_is_predicted_onto_its_circle() {
    // a body on a circle of radius 0.5 m at 0.1 m/s, sampled 0.3 s ago
    let (r, v) = (0.5, 0.1);
    let w = v / r;
    let at = |t: f64| BodyMeasurement {
        position: Vector2::new(r * (w * t).cos(), r * (w * t).sin()),
        heading: w * t + std::f64::consts::FRAC_PI_2,
        velocity: Vector2::new(-v * (w * t).sin(), v * (w * t).cos()),
        yaw_rate: w,
        stamp: t,
    };
    let p = at(1.0).predicted(1.3);
    let truth = at(1.3);
    assert!((p.position - truth.position).norm() < 1e-15, "{p:?}");
    assert!((p.velocity - truth.velocity).norm() < 1e-15);
    assert!((p.heading - truth.heading).abs() < 1e-15);
    assert_eq!(at(1.0).predicted(1.0), at(1.0));
}
