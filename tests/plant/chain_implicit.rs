//! The chain's implicit integrator (`integrator = "implicit"`, `flotilla::chain::Integrator`)
//! against the explicit one, its reference: stable at a sub-step far beyond the explicit
//! limit (ω_max·h ≫ 2) and creating no energy on an undamped free line (its static bow in a
//! cross current is pinned with the explicit one's in `chain_physics`); a held tow's mean
//! tensions within 0.5 % of the explicit chain's on the bundled chain world from one sub-step
//! per step on, converging to it as the sub-step shrinks (the default, 5 sub-steps, against the
//! explicit chain's 91); the slack-start snap's peak tension within 5 % of the explicit
//! chain's, closer at a finer step.

use super::chain_physics::line;
use flotilla::chain::{Chain, Integrator};
use flotilla::control::Wrench;
use flotilla::physics::RapierPlant;
use flotilla::plant::Plant;
use flotilla::world::{load_world, Model, NoControllers};
use nalgebra::Vector2;

fn still(_: Vector2<f64>) -> Vector2<f64> {
    Vector2::zeros()
}

#[test]
fn an_undamped_free_line_gains_no_energy_at_a_step_beyond_the_explicit_limit() {
    let spec = line(20);
    let dt = 1.0 / 240.0;
    // ω_max·h at one sub-step per 1/240 s: the explicit step needs it below 2
    let wh = spec.max_frequency() * dt;
    assert!(wh > 50.0, "ω_max·h = {wh}");
    let d = spec.length * 1.002;
    let (a, b) = (Vector2::zeros(), Vector2::new(d, 0.0));
    let mut c = Chain::new(spec, a, b, 1).with_integrator(Integrator::Implicit);
    // kick the middle node sideways: a transverse wave on a taut line
    let mut vel = c.velocities().to_vec();
    vel[10] = Vector2::new(0.0, 0.05);
    let pos = c.nodes().to_vec();
    c.set_state(&pos, &vel);
    let e0 = c.kinetic_energy() + c.strain_energy();
    let mut last = e0;
    for k in 0..2400 {
        c.step(a, Vector2::zeros(), b, Vector2::zeros(), dt, &still);
        let e = c.kinetic_energy() + c.strain_energy();
        assert!(
            e.is_finite() && e <= last * (1.0 + 1e-9),
            "step {k}: {e:.6e} J after {last:.6e} J"
        );
        last = e;
    }
    // backward Euler's numerical damping takes some; the line still holds its pre-tension
    let t = c.tensions()[10];
    assert!(
        (t - spec.ea * 0.002).abs() < 0.01 * spec.ea * 0.002,
        "tension {t}"
    );
}

/// Each cable's mean tension over the second half of `seconds` s of a tow under a constant
/// surge force on every vehicle, and the first cable's sub-steps per physics step.
fn mean_tensions(path: &str, set: &[&str], seconds: f64) -> (Vec<f64>, usize) {
    let overrides: Vec<String> = set.iter().map(|s| s.to_string()).collect();
    let w = load_world(path.as_ref(), &overrides).unwrap();
    let sub = w.vehicles[0]
        .cable
        .model
        .chain_substeps(w.vehicles[0].cable.length, w.simulation.dt)
        .unwrap();
    let model = Model::compile(&w, &NoControllers).unwrap_or_else(|e| panic!("{e:?}"));
    let mut plant = RapierPlant::new(&model);
    let n = model.vehicle_count();
    let steps = (seconds / model.dt()) as usize;
    let window = steps / 2;
    let mut sums = vec![0.0; n];
    let wrench = vec![
        Wrench {
            force: 0.02,
            torque: 0.0,
        };
        n
    ];
    for k in 0..steps {
        plant.step(&wrench).expect("step");
        if k >= steps - window {
            for (i, c) in plant.state().cables.iter().enumerate() {
                sums[i] += c.tension;
            }
        }
    }
    (sums.iter().map(|s| s / window as f64).collect(), sub)
}

fn implicit(n: Option<usize>) -> Vec<String> {
    let mut set = Vec::new();
    for v in 0..2 {
        set.push(format!("vehicles.{v}.cable.model.integrator=\"implicit\""));
        if let Some(n) = n {
            set.push(format!("vehicles.{v}.cable.model.substeps={n}"));
        }
    }
    set
}

/// The reference: both cables on the explicit integrator.
fn explicit() -> Vec<String> {
    (0..2)
        .map(|v| format!("vehicles.{v}.cable.model.integrator=\"explicit\""))
        .collect()
}

fn refs(v: &[String]) -> Vec<&str> {
    v.iter().map(String::as_str).collect()
}

#[test]
fn a_held_tow_s_mean_tensions_match_the_explicit_chain_and_converge_with_the_sub_step() {
    let world = concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/paper_tank_chain.toml");
    let (ex, sub_ex) = mean_tensions(world, &refs(&explicit()), 6.0);
    let worst = |im: &[f64]| {
        ex.iter()
            .zip(im)
            .map(|(e, m)| (m - e).abs() / e)
            .fold(0.0, f64::max)
    };
    let mut last = f64::INFINITY;
    for n in [1, 2, 4, 8] {
        let (im, _) = mean_tensions(world, &refs(&implicit(Some(n))), 6.0);
        let w = worst(&im);
        eprintln!("implicit, {n} sub-steps: {im:?} N against {ex:?} N ({sub_ex} explicit sub-steps), worst {:.4} %", 100.0 * w);
        // measured: 0.36 %, 0.065 %, 0.0035 %, 0.0019 % at 1, 2, 4, 8 sub-steps (a step where
        // no tension moves by 2 % is taken in one sub-step whatever the count)
        assert!(w < 0.005 && w < last, "{n} sub-steps: {w} after {last}");
        last = w;
    }
    // the default: sub-steps of at most 1 ms, 5 at dt = 1/240 s (the explicit chain takes 91)
    let (im, sub_im) = mean_tensions(world, &refs(&implicit(None)), 6.0);
    assert_eq!((sub_im, sub_ex), (5, 91));
    assert!(worst(&im) < 1e-4, "{:.4} %", 100.0 * worst(&im));
}

/// The run's peak segment tension on the slack-start chain world under its own controller.
fn snap_peak(set: &[&str]) -> f64 {
    let world = concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/slack_start_chain.toml");
    let overrides: Vec<String> = set.iter().map(|s| s.to_string()).collect();
    let reg = flotilla::control::registry::Registry::builtin();
    let model = Model::load(world.as_ref(), &overrides, &reg).unwrap_or_else(|e| panic!("{e:?}"));
    let m = flotilla::runner::Episode::of(&model)
        .runner(&model, &reg)
        .expect("runner")
        .run(None::<std::io::Sink>)
        .expect("no i/o");
    assert_eq!(m.termination, flotilla::metrics::Termination::Completed);
    m.peak_tension_n
}

#[test]
fn the_slack_start_snap_peak_is_within_five_per_cent_of_the_explicit_chain_and_converges() {
    let explicit = snap_peak(&refs(&explicit()));
    let default = snap_peak(&refs(&implicit(None)));
    let fine = snap_peak(&refs(&implicit(Some(20))));
    let (e5, e20) = (
        (default - explicit).abs() / explicit,
        (fine - explicit).abs() / explicit,
    );
    eprintln!("snap peak: explicit {explicit:.4} N, implicit {default:.4} N (5 sub-steps), {fine:.4} N (20)");
    // measured: 0.7711 N explicit, 0.7484 N (−2.9 %) at 5 sub-steps, 0.7556 N (−2.0 %) at 20
    assert!(e5 < 0.05, "{:.2} %", 100.0 * e5);
    assert!(
        e20 < e5,
        "20 sub-steps: {:.2} %, 5: {:.2} %",
        100.0 * e20,
        100.0 * e5
    );
}
