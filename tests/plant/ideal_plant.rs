//! The ideal plant itself (not just the reduced model): stepped through the `Plant` interface
//! with constant thrusts from the paper tank's start (cables at the vehicles' centres), its
//! trajectory agrees with the independently integrated KKT DAE to ≤ 1e-8 m over 3 s at
//! dt = 1/120 s (a step the world's rules accept; plants are built only for valid worlds), its cable constraints drift ≤ 1e-10 m² without projection, and a cable whose
//! multiplier goes negative is reported slack (and counted) instead of being carried on silently.

use crate::support;

use flotilla::control::Wrench;
use flotilla::geometry::kkt::dae_rk4_step;
use flotilla::ideal::IdealPlant;
use flotilla::metrics::MetricsAccumulator;
use flotilla::plant::{CableCondition, Plant};
use nalgebra::DVector;

fn world() -> flotilla::world::World {
    let mut w = support::paper();
    for v in &mut w.vehicles {
        v.cable.vehicle_attach = [0.0, 0.0];
    }
    w.simulation.dt = DT;
    w
}

/// The step: the largest the world's rules allow below 0.01 s at the paper tank's 60 Hz control.
const DT: f64 = 1.0 / 120.0;

#[test]
fn ideal_plant_matches_the_kkt_dae_over_three_seconds() {
    let w = world();
    let mut p = IdealPlant::new(&support::model(&w)).expect("ideal");
    let model = p.model().clone();
    let (q0, nu0) = (p.coordinates().0.clone(), p.coordinates().1.clone());
    let (mut q, mut qd) = (q0.clone(), model.qdot(&q0, &nu0));
    // unequal constant thrusts, no torque: the vehicles keep their headings and swing the load
    let inputs = [(0.012, 0.0), (0.008, 0.0)];
    let cmd: Vec<Wrench> = inputs
        .iter()
        .map(|&(f, t)| Wrench {
            force: f,
            torque: t,
        })
        .collect();
    let law = |_: f64, _: &DVector<f64>, _: &DVector<f64>| inputs.to_vec();
    let (mut worst, mut drift): (f64, f64) = (0.0, 0.0);
    for k in 0..360 {
        p.step(&cmd).expect("step");
        (q, qd) = dae_rk4_step(&model, &law, k as f64 * DT, &q, &qd, DT);
        let (qi, _) = p.coordinates();
        for i in 0..model.n() + 1 {
            let e =
                ((qi[3 * i] - q[3 * i]).powi(2) + (qi[3 * i + 1] - q[3 * i + 1]).powi(2)).sqrt();
            worst = worst.max(e);
        }

        drift = model
            .constraints(qi)
            .iter()
            .fold(drift, |m, c| m.max(c.abs()));
    }
    assert!(worst <= 1e-8, "ideal plant vs DAE: {worst:.3e} m");
    assert!(drift <= 1e-10, "constraint drift {drift:.3e} m²");
    // the plant moved: this is not a trivially resting comparison
    let (qi, _) = p.coordinates();
    assert!((qi[0] - q0[0]).abs() + (qi[1] - q0[1]).abs() > 0.01);
}

#[test]
fn negative_multiplier_is_reported_as_slack() {
    let w = world();
    let model = support::model(&w);
    let mut p = IdealPlant::new(&model).expect("ideal");
    let mut m = MetricsAccumulator::new(&model, p.state());
    let r = w.reference.sample(0.0);
    // vehicles reverse: a real cable would go slack, the bilateral model would push
    let cmd = [Wrench {
        force: -0.02,
        torque: 0.0,
    }; 2];
    let mut slack = false;
    for _ in 0..60 {
        p.step(&cmd).expect("step");
        m.on_step(p.state(), &r, 0.0, &[false, false], DT);
        slack |= p
            .state()
            .cables
            .iter()
            .any(|c| c.condition == CableCondition::Slack && c.tension == 0.0);
    }
    assert!(slack, "a pushing cable must be reported slack");
    let metrics = m.finish(
        flotilla::metrics::Termination::Completed,
        String::new(),
        0.5,
        1.0,
    );
    assert!(
        metrics.slack_events >= 1 && metrics.slack_fraction > 0.5,
        "{metrics:?}"
    );
}
