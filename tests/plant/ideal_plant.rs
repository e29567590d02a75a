//! The ideal plant itself (not just the reduced model): stepped through the `Plant` interface
//! with constant thrusts from the paper tank's start (cables at the vehicles' centres), its
//! trajectory agrees with the independently integrated KKT DAE to ≤ 1e-8 m over 3 s at
//! dt = 1/120 s (a step the world's rules accept; plants are built only for valid worlds), its
//! cable constraints drift ≤ 1e-10 m², it converges at fourth order through the pose where a
//! vehicle's axis is perpendicular to its taut cable (two, three and four vehicles, stern,
//! halfway and centre hitches) (where the reduced ODE it
//! replaced divided by zero), and a cable whose multiplier goes negative is reported slack (and
//! counted) instead of being carried on silently.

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

/// A team of `team` vehicles on the paper tank's default fan (the first vehicle replicated, as
/// the suite's `team.size`), hitched at `hitch` m, vehicle 0 turned by a steady `torque` N m
/// through the pose where its axis is perpendicular to its cable, all thrusting ahead: the ideal
/// plant's load and vehicle positions after `seconds` s at step `dt`, the time the crossing
/// happened, and the smallest cable-0 tension within 0.1 s of it.
fn through_the_perpendicular_with(
    team: usize,
    hitch: f64,
    torque: f64,
    dt: f64,
    seconds: f64,
) -> (DVector<f64>, f64, f64) {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/paper_tank.toml");
    let mut set = vec![format!("team.size={team}")];
    set.push(format!("simulation.dt={dt}"));
    for i in 0..team {
        set.push(format!("vehicles.{i}.cable.vehicle_attach=[{hitch}, 0.0]"));
    }
    let w = flotilla::world::load_world(path.as_ref(), &set).expect("world");
    let mut p = IdealPlant::new(&support::model(&w)).expect("ideal");
    let model = p.model().clone();
    // the torque beats the stern hitch's weathervane moment (T·|h| ≈ 1.2e-3 N m)
    let mut cmd = vec![
        Wrench {
            force: 0.02,
            torque: 0.0,
        };
        team
    ];
    cmd[0].torque = torque;
    let b0 = |q: &DVector<f64>| {
        let r = model.hitch_point(q, 0) - model.attach_point(q);
        r.dot(&flotilla::geometry::u(q[5]))
    };
    let (mut crossed, mut t_min) = (f64::NAN, f64::INFINITY);
    let mut tensions = Vec::new();
    let mut last = b0(p.coordinates().0);
    let steps = (seconds / dt).round() as usize;
    for k in 1..=steps {
        p.step(&cmd).expect("step");
        let b = b0(p.coordinates().0);
        if crossed.is_nan() && b.signum() != last.signum() {
            crossed = k as f64 * dt;
        }
        last = b;
        tensions.push((k as f64 * dt, p.state().cables[0].tension));
    }
    for (t, tension) in tensions {
        if (t - crossed).abs() <= 0.1 {
            t_min = t_min.min(tension);
        }
    }
    (p.coordinates().0.clone(), crossed, t_min)
}

#[test]
fn the_ideal_plant_converges_through_a_vehicle_perpendicular_to_its_cable() {
    let seconds = 3.0;
    // the stern-hitched pair, three vehicles hitched halfway, four at their centres (the
    // paper's model, no weathervane moment)
    // each torque beats its hitch's weathervane moment (T·|h|) without slackening the cable
    let cases = [(2, -0.06, 1.5e-3), (3, -0.03, 8e-4), (4, 0.0, 2e-4)];
    for (k, (team, hitch, torque)) in cases.into_iter().enumerate() {
        let run = |dt: f64| through_the_perpendicular_with(team, hitch, torque, dt, seconds);
        let (fine, crossed, tension) = run(DT / 32.0);
        assert!(
            crossed > 0.2 && crossed < seconds - 0.5 && tension > 1e-3,
            "N = {team}: the run must cross the perpendicular pose under a taut cable: at {crossed} s, {tension} N"
        );
        let errors: Vec<f64> = [1.0, 2.0, 4.0]
            .iter()
            .map(|k| {
                let (q, _, _) = run(DT / k);
                (0..=team)
                    .map(|b| {
                        ((q[3 * b] - fine[3 * b]).powi(2)
                            + (q[3 * b + 1] - fine[3 * b + 1]).powi(2))
                        .sqrt()
                    })
                    .fold(0.0, f64::max)
            })
            .collect();
        eprintln!("N = {team}, hitch {hitch}: crossed at {crossed:.3} s (cable-0 tension ≥ {tension:.4} N within 0.1 s); errors against dt/32 at dt, dt/2, dt/4: {errors:?} m");
        // measured (N = 2, stern): 2.24e-8, 1.23e-9, 7.5e-11 m (ratios 18.2, 16.4: fourth
        // order); the reduced-ODE plant this replaced, which divides by the cable's component
        // along the vehicle's axis: 5.4e-2, 1.2e-2, 2.2e-3 m, and 0.2 / 0.01 / 0.05 m with twice
        // the torque (no convergence). N = 3: 6.75e-8, 4.42e-9, 3.34e-10 m (crossing under
        // 1.5 mN); N = 4 at the centres: 3.19e-9, 2.32e-10, 1.53e-11 m (under 103 mN)
        assert!(errors[0] < [3e-8, 1e-7, 5e-9][k], "N = {team}: {errors:?}");
        for w in errors.windows(2) {
            assert!(
                w[1] < w[0] / 10.0,
                "N = {team}: fourth order expected: {errors:?}"
            );
        }
    }
}
