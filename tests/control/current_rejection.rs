//! Rejecting a uniform current (issue 14, item 1): the extended `geometric` estimates the current
//! from its measurements (`control::current`) and runs its law in the frame moving with the
//! estimated water. On the paper tank with a 2 cm/s current from each of four directions the
//! estimate is within 1 mm/s of the truth after 15 s, the load settles to ≤ 2 mm (Rapier) with
//! no slack, where the published law ends 5–87 cm off; on the ideal plant, where the current is
//! exact (the model in the water's frame), the estimate is within 0.1 mm/s and the load converges
//! below 1 mm (issue 14's 1e-3 m) from every side; in still water it stays within 1 mm/s of zero
//! (the Rapier load's sway through the water).

use crate::support;

use flotilla::metrics::Metrics;
use flotilla::runlog::RunLog;
use flotilla::world::World;

const DIRECTIONS: [[f64; 2]; 4] = [[0.02, 0.0], [-0.02, 0.0], [0.0, 0.02], [0.0, -0.02]];

fn in_current(c: [f64; 2]) -> World {
    let mut w = support::paper();
    w.water.current = flotilla::world::Current::Uniform { velocity: c };
    support::assert_valid(&w);
    w
}

/// Runs `controller` on `w` and returns its metrics and `support::estimate_error` after 15 s.
fn run(w: &World, ideal: bool, controller: &str, truth: [f64; 2]) -> (Metrics, f64) {
    let (m, log) = support::run_logged(w, ideal, controller);
    (m, support::estimate_error(&log, truth, 15.0, f64::INFINITY))
}

/// The load's distance from the reference at each logged time.
fn tracking_error(log: &RunLog) -> impl Iterator<Item = (f64, f64)> + '_ {
    (0..log.t.len()).map(|k| {
        let e = (log.load.x[k] - log.ref_x[k]).hypot(log.load.y[k] - log.ref_y[k]);
        (log.t[k], e)
    })
}

#[test]
fn a_two_cm_per_second_current_from_any_side_is_estimated_and_rejected_on_the_rapier_plant() {
    // measured: settled RMS 0.26 / 0.18 / 1.55 / 0.15 mm, estimate error ≤ 0.75 mm/s after 15 s;
    // the published law: 5.4 / 87 / 7.0 / 83 cm
    for c in DIRECTIONS {
        let w = in_current(c);
        let (m, err) = run(&w, false, "geometric", c);
        assert!(
            m.tracking_rms_settled_m <= 2e-3,
            "{c:?}: settled rms {} m",
            m.tracking_rms_settled_m
        );
        assert_eq!(m.slack_fraction_settled, 0.0, "{c:?}");
        assert!(err <= 1e-3, "{c:?}: current estimate off by {err:.2e} m/s");
        let (paper, _) = run(&w, false, "geometric_paper", c);
        assert!(
            paper.tracking_rms_settled_m > 0.02,
            "{c:?}: the published law held to {} m",
            paper.tracking_rms_settled_m
        );
    }
}

#[test]
fn the_ideal_plant_in_a_current_is_exact_and_the_estimate_converges() {
    // measured: estimate error ≤ 0.03 mm/s after 15 s; settled RMS 0.33 / 0.05 / 1.76 / 0.02 mm
    // (the cross current from +y converges slowest: the bounded turn limits how fast the load
    // can turn into it). Issue 14's target, convergence to ≤ 1e-3 m from the paper's 5 cm / 15°
    // start: the error stays below 1 mm from 14.6 / 13.1 / 19.7 / 9.5 s on, and is at most
    // 0.061 / 0.033 / 0.143 / 0.029 mm over the run's last 3 s (the run ends at 28.5 s).
    for (c, bound) in DIRECTIONS.into_iter().zip([5e-4, 2e-4, 2e-3, 1e-4]) {
        let (m, log) = support::run_logged(&in_current(c), true, "geometric");
        let err = support::estimate_error(&log, c, 15.0, f64::INFINITY);
        assert!(
            m.tracking_rms_settled_m <= bound,
            "{c:?}: settled rms {} m",
            m.tracking_rms_settled_m
        );
        assert!(err <= 1e-4, "{c:?}: current estimate off by {err:.2e} m/s");
        let last_above = tracking_error(&log)
            .filter(|&(_, e)| e > 1e-3)
            .map(|(t, _)| t)
            .fold(0.0, f64::max);
        assert!(
            last_above <= 20.0,
            "{c:?}: 1 mm off still at {last_above} s"
        );
        let tail = tracking_error(&log)
            .filter(|&(t, _)| t >= 25.5)
            .map(|(_, e)| e)
            .fold(0.0, f64::max);
        assert!(tail <= 2e-4, "{c:?}: {tail:.2e} m off in the last 3 s");
    }
}

#[test]
fn still_water_reads_as_still_water() {
    // measured: the estimate stays within 0.66 mm/s of zero after 15 s on Rapier
    let w = support::paper();
    let (m, err) = run(&w, false, "geometric", [0.0, 0.0]);
    assert!(err <= 1e-3, "still water read as {err:.2e} m/s");
    assert!(m.tracking_rms_settled_m <= 1e-3);
}
