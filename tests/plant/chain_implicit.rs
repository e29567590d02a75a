//! The chain's implicit integrator (`integrator = "implicit"`, `flotilla::chain::Integrator`)
//! against the explicit one, its reference: stable at a sub-step far beyond the explicit
//! limit (ω_max·h ≫ 2) and creating no energy on an undamped free line (its static bow in a
//! cross current is pinned with the explicit one's in `chain_physics`); a held tow's mean
//! tensions within 0.5 % of the explicit chain's on the bundled chain world from one sub-step
//! per step on, converging to it as the sub-step shrinks (the default, 5 sub-steps, against the
//! explicit chain's 91); the slack-start snap's peak tension within 5 % of the explicit
//! chain's, closer at a finer step, with the vehicles driven open loop (the same thrust for
//! both integrators: a controller feeding back on the line makes the two runs part before the
//! peak).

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
    for n in [1, 2, 4, 8] {
        let (im, _) = mean_tensions(world, &refs(&implicit(Some(n))), 6.0);
        let w = worst(&im);
        eprintln!("implicit, {n} sub-steps: {im:?} N against {ex:?} N ({sub_ex} explicit sub-steps), worst {:.4} %", 100.0 * w);
        // measured: 0.0019 %, 0.0019 %, 0.0019 %, 0.0019 % at 1, 2, 4, 8 sub-steps: a step
        // where no tension moves by 10 % is taken in one sub-step whatever the count, and this
        // tow's are (its convergence with the sub-step is pinned by the snaps below)
        assert!(w < 3e-5, "{n} sub-steps: {:.4} %", 100.0 * w);
    }
    // the default: 8 sub-steps per axial transit, 19 at dt = 1/240 s (the explicit chain's 91)
    let (im, sub_im) = mean_tensions(world, &refs(&implicit(None)), 6.0);
    assert_eq!((sub_im, sub_ex), (19, 91));
    assert!(worst(&im) < 3e-5, "{:.4} %", 100.0 * worst(&im));
}

/// The run's peak segment tension on the slack-start chain world with the vehicles driven open
/// loop (`open_loop`: the reference's nominal thrust, whatever the line does). Under a
/// feedback controller the two integrators' runs part before the peak and the comparison is
/// the controller's: `geometric` 0.5723 N explicit, −5.9 % implicit at 19 sub-steps, +0.12 % at
/// 76; `geometric_paper` −34 % at both.
fn snap_peak(set: &[&str]) -> f64 {
    let world = concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/slack_start_chain.toml");
    let overrides: Vec<String> = set.iter().map(|s| s.to_string()).collect();
    let reg = flotilla::control::registry::Registry::builtin();
    let model = Model::load(world.as_ref(), &overrides, &reg).unwrap_or_else(|e| panic!("{e:?}"));
    let episode = flotilla::runner::Episode {
        controller: "open_loop".into(),
        ..flotilla::runner::Episode::of(&model)
    };
    let m = episode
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
    let fine = snap_peak(&refs(&implicit(Some(76))));
    let (e5, e20) = (
        (default - explicit).abs() / explicit,
        (fine - explicit).abs() / explicit,
    );
    eprintln!("snap peak: explicit {explicit:.4} N, implicit {default:.4} N (19 sub-steps), {fine:.4} N (76)");
    // measured: 0.2355 N explicit, 0.2302 N (−2.25 %) at 19 sub-steps, 0.2320 N (−1.49 %) at 76
    assert!(e5 < 0.05, "{:.2} %", 100.0 * e5);
    assert!(
        e20 < e5,
        "20 sub-steps: {:.2} %, 5: {:.2} %",
        100.0 * e20,
        100.0 * e5
    );
}

/// The closed loop (the controller answering a slack line) is itself sensitive over the whole
/// 28.5 s run: a 1e-12 m start shift grows to ~1e-7 m by 8 s and ~1 cm by 28 s under either
/// integrator, and a later, smaller snap can then set the run's peak. The slack-start snap is the
/// first 2 s.
#[test]
fn the_slack_start_snap_peak_moves_by_under_one_per_cent_when_an_end_starts_1e_12_m_further() {
    // vehicle 0's attach point starts (0.3 + δ)·0.3 m short of taut: δ·0.3 = 1e-12 m further out
    let shifted = "vehicles.0.start.slack=0.30000000000333333";
    for integrator in ["implicit", "explicit"] {
        let mut set = vec![
            format!("vehicles.0.cable.model.integrator=\"{integrator}\""),
            format!("vehicles.1.cable.model.integrator=\"{integrator}\""),
            "simulation.duration=2.0".to_string(),
            "simulation.settle_time=1.0".to_string(),
        ];
        let base = snap_peak(&refs(&set));
        set.push(shifted.to_string());
        let moved = snap_peak(&refs(&set));
        let change = (moved - base).abs() / base;
        eprintln!(
            "{integrator}: snap peak {base:.9} N, shifted {moved:.9} N ({:.2e})",
            change
        );
        // measured: 9.2e-13 implicit, 9.0e-13 explicit with damping on slack segments
        // (MoorDyn's rule); 6.2e-11 and 4.4e-3 without it (the earlier rule)
        assert!(change < 0.01, "{integrator}: {:.3} %", 100.0 * change);
    }
}

/// The peak segment tension of a 30 %-slack chain (the bundled chain worlds' line) whose far end
/// is pulled away at 0.1 m/s, 30° off the chord, through a 2 cm/s cross current, for 1.6 s,
/// with the near end starting `shift` m along the chord; and the near end's mean pull over the
/// last 0.1 s.
fn open_loop_snap(integrator: Integrator, shift: f64) -> (f64, f64) {
    open_loop_snap_in(integrator, None, shift)
}

/// [`open_loop_snap`] in `substeps` sub-steps (the default's, 19 for the implicit, if none).
fn open_loop_snap_in(integrator: Integrator, substeps: Option<usize>, shift: f64) -> (f64, f64) {
    let spec = flotilla::chain::ChainSpec {
        damping: 0.002,
        cdn: 1.2,
        cdt: 0.008,
        diameter: 0.0015,
        added_mass_n: 1.0,
        ..line(20)
    };
    let dt = 1.0 / 240.0;
    let sub = match integrator {
        Integrator::Explicit => Chain::substeps_for(&spec, dt) as usize,
        Integrator::Implicit => 19,
    };

    let sub = substeps.unwrap_or(sub);
    let a = Vector2::new(shift, 0.0);
    let b0 = Vector2::new(0.21, 0.0);
    let mut c = Chain::new(spec, a, b0, sub).with_integrator(integrator);
    let (s30, c30) = std::f64::consts::FRAC_PI_6.sin_cos();
    let vb = 0.1 * Vector2::new(c30, s30);
    let cross = |_: Vector2<f64>| Vector2::new(0.0, 0.02);
    let (mut peak, mut late) = (0.0f64, 0.0);
    let steps = (1.6 / dt) as usize;
    let mut b = b0;
    for k in 0..steps {
        // the far end stops where the chord is the line's length: the line snaps taut as it
        // does, and bounces
        let v = if (b - a).norm() < spec.length {
            vb
        } else {
            Vector2::zeros()
        };
        let s = c.step(a, Vector2::zeros(), b, v, dt, &cross);
        b += v * dt;
        peak = peak.max(s.max_tension);
        if k + 24 >= steps {
            late += s.tension_a / 24.0;
        }
    }
    (peak, late)
}

#[test]
fn an_open_loop_slack_snap_is_the_same_snap_when_an_end_starts_1e_12_m_further() {
    for integrator in [Integrator::Explicit, Integrator::Implicit] {
        let (p0, t0) = open_loop_snap(integrator, 0.0);
        let (p1, t1) = open_loop_snap(integrator, 1e-12);
        let (dp, dt) = ((p1 - p0).abs() / p0, (t1 - t0).abs() / t0);
        eprintln!("{integrator:?}: peak {p0:.6} N → {p1:.6} N ({dp:.2e}); late pull {t0:.6e} N → {t1:.6e} N ({dt:.2e})");
        // measured (MoorDyn's slack rule): 2.5e-10 / 3.8e-8 explicit, 1.7e-9 / 3.8e-8
        // implicit; with no damping on a slack segment (the earlier rule) the explicit chain's
        // late pull moved by 6.4e-2
        assert!(dp < 0.01 && dt < 0.01, "{integrator:?}: {dp:.3e}, {dt:.3e}");
    }
}

#[test]
fn an_open_loop_slack_snap_s_peak_converges_to_the_explicit_chain_s() {
    let (explicit, _) = open_loop_snap(Integrator::Explicit, 0.0);
    let errors: Vec<f64> = [19, 76]
        .iter()
        .map(|&n| {
            let (p, _) = open_loop_snap_in(Integrator::Implicit, Some(n), 0.0);
            (p - explicit).abs() / explicit
        })
        .collect();
    eprintln!("open-loop snap peak {explicit:.6} N explicit; implicit off by {errors:?} at 19, 76 sub-steps");
    // measured: 0.063743 N; −1.9 % at 19 sub-steps (the default), −0.9 % at 76
    assert!(
        errors[0] < 0.025 && errors[1] < errors[0] / 1.5,
        "{errors:?}"
    );
}
