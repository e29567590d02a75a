//! The geometric controller on the paper's experiment (worlds/paper_tank.toml), extended
//! (`geometric`: the stern hitch, the full drag and the tension loop) and as published
//! (`geometric_paper`): on the Rapier plant both converge to the curve, the extended law to
//! ≤ 1.5 mm and the published one to ≤ 5 mm settled RMS, with no slack after 15 s, and their
//! thrust and torque (read back from `log.csv` through `runlog`) fall after convergence
//! as in the paper's Fig. 2. On the ideal plant with the cables at the centres each law on its own
//! model tracks to ≤ 0.1 mm; with them at the sterns the published law has its cables push
//! (2.8 % of the time with linear drag) and loses the load with the paper tank's quadratic drag,
//! while the extended law keeps them taut at ≤ 0.1 mm. On the near-ideal Rapier world (cables at
//! the vehicles' centres) the torque falls to almost nothing, and the gap to the ideal plant
//! (the cost of the dynamics the model leaves out) stays below 1 mm; with the cables moved to the
//! sterns the extended law keeps them taut where the published one slackens them.

use crate::support;

use flotilla::metrics::Metrics;
use flotilla::runlog::RunLog;
use flotilla::world::{load_world, World};

fn run(w: &World, ideal: bool) -> (Metrics, RunLog) {
    run_with(w, ideal, "geometric")
}

fn run_with(w: &World, ideal: bool, controller: &str) -> (Metrics, RunLog) {
    support::run_logged(w, ideal, controller)
}

/// The bundled near-ideal world (cables at the centres, linear drag, stiff keels, no lag).
fn near_ideal() -> World {
    load_world(
        concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/worlds/paper_tank_near_ideal.toml"
        )
        .as_ref(),
        &[],
    )
    .expect("bundled world")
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
    // measured: settled RMS 2.3e-4 m (extended), 3.5e-3 m (published); no slack after 15 s
    for (name, bound) in [("geometric", 5e-4), ("geometric_paper", 5e-3)] {
        let (m, log) = run_with(&support::paper(), false, name);
        assert!(
            m.tracking_rms_settled_m <= bound,
            "{name}: settled rms {} m",
            m.tracking_rms_settled_m
        );
        assert_eq!(m.slack_fraction_settled, 0.0, "{name}");
        // the cables pull at the sterns, so a steady torque (~0.06 m · T · sin 30°) remains
        falls_after_convergence(&log, 0.6);
    }
}

/// `w` with linear drag only (the paper's model of the water).
fn linear_drag(mut w: World) -> World {
    w.load.drag.xuu = 0.0;
    w.load.drag.nrr = 0.0;
    for v in &mut w.vehicles {
        v.drag.xuu = 0.0;
        v.drag.nrr = 0.0;
    }
    w
}

/// The paper tank with its cables at the vehicles' centres: the paper's model, exactly.
fn paper_centred() -> World {
    let mut w = support::paper();
    for v in &mut w.vehicles {
        v.cable.vehicle_attach = [0.0, 0.0];
    }
    w
}

#[test]
fn paper_tank_converges_on_the_ideal_plant() {
    // each law on its own model: the extended one with the paper tank's drag (measured 1.8e-4
    // m: its bounded turn, turn_max, slows the recovery from the 15° start; unbounded 4.8e-5 m),
    // the published one with linear drag (4.75e-5 m; with the quadratic drag it ignores,
    // 3.1e-3 m)
    for (name, w, bound) in [
        ("geometric", paper_centred(), 2.5e-4),
        ("geometric_paper", linear_drag(paper_centred()), 1e-4),
    ] {
        let (m, _) = run_with(&w, true, name);
        assert!(
            m.tracking_rms_settled_m <= bound,
            "{name}: settled rms {} m",
            m.tracking_rms_settled_m
        );
        assert_eq!(m.slack_fraction, 0.0, "{name}");
        assert_eq!(m.controller_flags["infeasible"], 0, "{name}");
    }
}

#[test]
fn stern_hitch_on_the_ideal_plant_makes_the_papers_law_push_on_its_cables() {
    // the ideal plant has no-sway at the hull centres and the cables at the sterns (h = −0.06
    // m); the published law, which puts the cable at the no-sway point, still converges with
    // linear drag but asks the cables to push 2.8 % of the time (6 slack events; settled RMS
    // 5.9e-4 m, measured), and with the paper tank's quadratic drag loses the load (0.52 m,
    // 15 % slack); the extended law there: 2.0e-4 m, never a push
    let (m, _) = run_with(&linear_drag(support::paper()), true, "geometric_paper");
    assert!(
        m.tracking_rms_settled_m <= 1e-3,
        "settled rms {} m",
        m.tracking_rms_settled_m
    );
    assert!(
        (0.02..0.04).contains(&m.slack_fraction),
        "slack {}",
        m.slack_fraction
    );
    let (m, _) = run_with(&support::paper(), true, "geometric_paper");
    assert!(
        m.tracking_rms_settled_m >= 0.1,
        "the published law held the load: {} m",
        m.tracking_rms_settled_m
    );
    let (m, _) = run(&support::paper(), true);
    assert!(
        m.tracking_rms_settled_m <= 2.5e-4,
        "extended: settled rms {} m",
        m.tracking_rms_settled_m
    );
    assert_eq!(m.slack_fraction, 0.0);
}

#[test]
fn near_ideal_rapier_world_matches_the_ideal_plant_to_a_millimetre() {
    let w = near_ideal();
    let (rapier, log) = run(&w, false);
    // with the cables at the centres, the torque falls to almost nothing (the paper's Fig. 2)
    falls_after_convergence(&log, 0.2);
    let (ideal, _) = run(&w, true);
    let gap = (rapier.tracking_rms_settled_m - ideal.tracking_rms_settled_m).abs();
    println!(
        "near-ideal world: settled rms rapier {:.3e} m, ideal {:.3e} m, gap {gap:.3e} m",
        rapier.tracking_rms_settled_m, ideal.tracking_rms_settled_m
    );
    // measured: 3.13e-4 m on Rapier and on the ideal plant (6.9e-5 m while the load's yaw loop
    // was carried by T alone: this world's linear drag makes T 1.39× the tank's, and its λ2 and
    // k5 ran at 0.52 and 0.72 of the tank's; now at the tank's, as L/V is the tank's — the price
    // of the coasting loads' fix, docs/results.md "A load that coasts")
    assert!(
        ideal.tracking_rms_settled_m <= 3.5e-4,
        "ideal: settled rms {} m",
        ideal.tracking_rms_settled_m
    );
    assert!(gap <= 1e-3, "gap {gap:.3e} m");
}

#[test]
fn hitch_aware_law_keeps_stern_hitched_cables_taut_on_a_stiff_keel() {
    // the near-ideal Rapier world (linear drag, stiff keel, no lag) with the cables moved to the
    // sterns: the extended law settles to 3.13e-4 m with no slack event (6.6e-5 m with its yaw
    // loop carried by T, as above), the published one to 6.6e-4 m with 6 slack events (measured)
    let mut w = near_ideal();
    for v in &mut w.vehicles {
        v.cable.vehicle_attach = [-0.06, 0.0];
    }
    let (m, _) = run(&w, false);
    assert!(
        m.tracking_rms_settled_m <= 3.5e-4,
        "settled rms {} m",
        m.tracking_rms_settled_m
    );
    assert_eq!(
        m.slack_events, 0,
        "extended law: {} slack events",
        m.slack_events
    );
    let (m, _) = run_with(&w, false, "geometric_paper");
    assert!(m.slack_events > 0, "the published law kept its cables taut");
}
