//! The geometric controller on the paper's experiment (worlds/paper_tank.toml): on the Rapier
//! plant the load converges to the curve (settled RMS ≤ 2 cm, settled slack ≤ 5 %), on the ideal
//! plant to ≤ 1 mm, and thrust and torque (read back from `log.csv` through `report::runlog`)
//! fall after convergence as in the paper's Fig. 2. On the near-ideal Rapier world (cables at
//! the vehicles' centres) the torque falls to almost nothing, and the gap to the ideal plant
//! (the cost of the dynamics the model leaves out) stays below 1 mm.

use crate::support;

use flotilla::control::registry;
use flotilla::ideal::IdealPlant;
use flotilla::metrics::Metrics;
use flotilla::report::runlog::RunLog;
use flotilla::runner::Runner;
use flotilla::world::{load_world, World};

fn run(w: &World, ideal: bool) -> (Metrics, RunLog) {
    let ctrl = registry::build(&w.controller, Some("geometric")).expect("controller");
    let runner = if ideal {
        let m = support::model(w);
        Runner::with_plant(&m, Box::new(IdealPlant::new(&m).expect("ideal")), ctrl)
    } else {
        support::runner(w, ctrl)
    };
    let mut log = Vec::new();
    let m = runner.run(Some(&mut log)).expect("run");
    assert_eq!(m.termination.as_str(), "completed", "{m:?}");
    let log = RunLog::from_reader(&log[..], "log.csv".as_ref()).expect("the log reads back");
    (m, log)
}

/// Largest |value| of a series over rows with t in [t0, t1).
fn max_abs(log: &RunLog, values: &[f64], t0: f64, t1: f64) -> f64 {
    log.t
        .iter()
        .zip(values)
        .filter(|(t, _)| **t >= t0 && **t < t1)
        .fold(0.0, |m: f64, (_, v)| m.max(v.abs()))
}

/// Thrust and torque peak during convergence and fall after it (the paper's Fig. 2). `torque_ratio`
/// bounds late over early peak torque.
fn falls_after_convergence(log: &RunLog, torque_ratio: f64) {
    assert!(!log.vehicles.is_empty(), "the log has vehicle columns");
    for (v, vehicle) in log.vehicles.iter().enumerate() {
        let v = format!("v{v}");
        let tau = |a, b| max_abs(log, &vehicle.tau_app, a, b);
        let f = |a, b| max_abs(log, &vehicle.f_app, a, b);
        let (tau0, tau1) = (tau(0.0, 8.0), tau(20.0, 28.5));
        assert!(
            tau1 < torque_ratio * tau0,
            "{v}: torque peak {tau0:.2e} -> {tau1:.2e} N m"
        );
        let (f0, f1) = (f(0.0, 8.0), f(20.0, 28.5));
        assert!(f1 < f0, "{v}: thrust peak {f0:.2e} -> {f1:.2e} N");
    }
}

#[test]
fn paper_tank_converges_on_the_rapier_plant() {
    let (m, log) = run(&support::paper(), false);
    assert!(
        m.tracking_rms_settled_m <= 0.02,
        "settled rms {} m",
        m.tracking_rms_settled_m
    );
    assert!(
        m.slack_fraction_settled <= 0.05,
        "settled slack {}",
        m.slack_fraction_settled
    );
    // the cables pull at the sterns, so a steady torque (~0.06 m · T · sin 30°) remains
    falls_after_convergence(&log, 0.6);
}

#[test]
fn paper_tank_converges_on_the_ideal_plant() {
    let (m, _) = run(&support::paper(), true);
    assert!(
        m.tracking_rms_settled_m <= 1e-3,
        "settled rms {} m",
        m.tracking_rms_settled_m
    );
    assert_eq!(m.slack_fraction, 0.0);
    assert_eq!(m.controller_flags["infeasible"], 0);
}

#[test]
fn near_ideal_rapier_world_matches_the_ideal_plant_to_a_millimetre() {
    let w = load_world(
        concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/worlds/paper_tank_near_ideal.toml"
        )
        .as_ref(),
        &[],
    )
    .expect("bundled world");
    let (rapier, log) = run(&w, false);
    // with the cables at the centres, the torque falls to almost nothing (the paper's Fig. 2)
    falls_after_convergence(&log, 0.2);
    let (ideal, _) = run(&w, true);
    let gap = (rapier.tracking_rms_settled_m - ideal.tracking_rms_settled_m).abs();
    println!(
        "near-ideal world: settled rms rapier {:.3e} m, ideal {:.3e} m, gap {gap:.3e} m",
        rapier.tracking_rms_settled_m, ideal.tracking_rms_settled_m
    );
    assert!(ideal.tracking_rms_settled_m <= 1e-4);
    assert!(gap <= 1e-3, "gap {gap:.3e} m");
}
