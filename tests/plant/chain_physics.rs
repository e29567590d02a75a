//! The lumped-mass cable's integrator (`flotilla::chain`) against answers known in closed form:
//! a longitudinal pulse along a taut cable arrives after L / sqrt(EA/μ); a cable held still
//! between two fixed points in a uniform cross current takes the bow of a uniformly loaded
//! string, q·D²/(8H) (with either integrator); the work the ends put in equals the kinetic and strain energy gained plus
//! what damping and drag took out; a slack cable (chord shorter than L) carries nothing; a line
//! blown against a tank wall stops at it.

use flotilla::chain::{Chain, ChainSpec, Integrator, RHO_WATER};
use nalgebra::Vector2;

/// A 0.3 m line of `segments` segments without damping or drag (`chain_implicit` too).
pub(crate) fn line(segments: usize) -> ChainSpec {
    ChainSpec {
        segments,
        length: 0.3,
        mass_per_length: 0.002,
        ea: 100.0,
        damping: 0.0,
        diameter: 1e-3,
        cdn: 0.0,
        cdt: 0.0,
        added_mass_n: 0.0,
    }
}

/// A chain from (0, 0) along +x with every segment at strain `eps`, at rest.
fn stretched(spec: ChainSpec, eps: f64, dt: f64) -> Chain {
    let d = spec.length * (1.0 + eps);
    let sub = Chain::substeps_for(&spec, dt) as usize;
    Chain::new(spec, Vector2::zeros(), Vector2::new(d, 0.0), sub)
}

fn still(_: Vector2<f64>) -> Vector2<f64> {
    Vector2::zeros()
}

#[test]
fn a_longitudinal_pulse_arrives_after_length_over_wave_speed() {
    let spec = line(40);
    let dt = 1e-4;
    let eps = 1e-3;
    let mut c = stretched(spec, eps, dt);
    let (a, b) = (Vector2::zeros(), Vector2::new(0.3 * (1.0 + eps), 0.0));
    let t0 = spec.ea * eps;
    // end A steps to 0.1 m/s away from B at t = 0: a tension step mu*c*v travels to B and
    // doubles there on reflection; the arrival is the step's half-height at B
    let v = Vector2::new(-0.1, 0.0);
    let wave = (spec.ea / spec.mass_per_length).sqrt();
    let jump = (spec.ea * spec.mass_per_length).sqrt() * 0.1;
    let mut arrival = None;
    let mut before = t0;
    for k in 0..40 {
        let t = k as f64 * dt;
        let s = c.step(a + t * v, v, b, Vector2::zeros(), dt, &still);
        let thr = t0 + jump;
        if arrival.is_none() && s.tension_b > thr {
            // a step's mean tension stands for its midpoint: interpolate the crossing
            let mid = t + dt / 2.0;
            arrival = Some(mid - dt * (s.tension_b - thr) / (s.tension_b - before));
        }
        before = s.tension_b;
    }
    let expected = spec.length / wave;
    let got = arrival.expect("the pulse arrives");
    // measured at dt = 0.1 ms: 1.383 / 1.366 / 1.356 ms at K = 20 / 40 / 80 (the lumped
    // chain's dispersion, shrinking with K), L/c = 1.342 ms
    assert!(
        (got - expected).abs() <= dt,
        "arrival {got:.6} s, L/c = {expected:.6} s"
    );
}

#[test]
fn a_cable_in_a_cross_current_bows_like_a_uniformly_loaded_string() {
    let mut spec = line(40);
    spec.cdn = 1.2;
    spec.cdt = 0.01;
    spec.damping = 0.05;
    let eps = 2e-3;
    let span = 0.3 * (1.0 + eps);
    let (a, b) = (Vector2::zeros(), Vector2::new(span, 0.0));
    // the explicit chain at its stable sub-step, and the implicit one at one sub-step of
    // 1/240 s (ω_max·h ≈ 390)
    let explicit = stretched(spec, eps, 1e-3);
    let implicit = Chain::new(spec, a, b, 1).with_integrator(Integrator::Implicit);
    for (mut c, dt, steps) in [(explicit, 1e-3, 6000), (implicit, 1.0 / 240.0, 2400)] {
        let u = 0.05;
        let current = move |_: Vector2<f64>| Vector2::new(0.0, u);
        for _ in 0..steps {
            c.step(a, Vector2::zeros(), b, Vector2::zeros(), dt, &current);
        }
        let speed = c.velocities().iter().map(|v| v.norm()).fold(0.0, f64::max);
        assert!(speed < 1e-6, "settled: {speed} m/s");
        // horizontal tension from the middle segment (its slope is ~0 there)
        let mid = spec.segments / 2;
        let r = c.nodes()[mid + 1] - c.nodes()[mid];
        let h = c.tensions()[mid] * r.x / r.norm();
        let q = 0.5 * RHO_WATER * spec.cdn * spec.diameter * u * u;
        let expected = q * span * span / (8.0 * h);
        let bow = c.bow();
        let rel = (bow - expected).abs() / expected;
        // measured: 8.4535e-5 m against 8.4704e-5 m (0.2 %) at K = 40, explicit
        assert!(
            rel < 0.01,
            "{:?}: bow {bow:.4e} m, q·D²/(8H) = {expected:.4e} m ({:.2} %)",
            c.integrator(),
            100.0 * rel
        );
    }
}

#[test]
fn the_ends_work_equals_the_energy_gained_plus_the_losses() {
    let mut spec = line(20);
    spec.cdn = 1.2;
    spec.cdt = 0.02;
    spec.damping = 0.02;
    let dt = 1.0 / 240.0;
    let mut c = stretched(spec, 1e-3, dt);
    let e0 = c.kinetic_energy() + c.strain_energy();
    let mut b = Vector2::new(0.3 * 1.001, 0.0);
    let mut a = Vector2::zeros();
    let (mut work, mut lost) = (0.0, 0.0);
    // A swings sideways and back while B pulls away and stops: waves, drag and damping
    for k in 0..240 {
        let t = k as f64 * dt;
        let va = Vector2::new(0.0, 0.2 * (2.0 * std::f64::consts::PI * t).cos());
        let vb = if t < 0.25 {
            Vector2::new(0.02, 0.0)
        } else {
            Vector2::zeros()
        };
        let s = c.step(a, va, b, vb, dt, &still);
        a += dt * va;
        b += dt * vb;
        work += s.work_in;
        lost += s.dissipated;
    }
    let gained = c.kinetic_energy() + c.strain_energy() - e0;
    let imbalance = (work - gained - lost).abs() / work.abs();
    // measured: 0.0104 % of the work put in
    assert!(
        imbalance < 0.01,
        "work {work:.4e} J, gained {gained:.4e} J, lost {lost:.4e} J ({:.3} %)",
        100.0 * imbalance
    );
    // measured: 3.7 % of the work lost
    assert!(
        lost > 0.02 * work,
        "the losses are not negligible: {lost:.3e} of {work:.3e}"
    );
}

#[test]
fn a_slack_cable_carries_nothing() {
    let spec = line(10);
    let dt = 1.0 / 240.0;
    let mut c = Chain::new(spec, Vector2::zeros(), Vector2::new(0.25, 0.0), 8);
    for _ in 0..100 {
        let s = c.step(
            Vector2::zeros(),
            Vector2::zeros(),
            Vector2::new(0.25, 0.0),
            Vector2::zeros(),
            dt,
            &still,
        );
        assert_eq!(
            (s.force_a.norm(), s.force_b.norm(), s.max_tension),
            (0.0, 0.0, 0.0)
        );
    }
    assert!(c.chord() < 0.3);
}

#[test]
fn the_spec_rules_name_the_field() {
    let mut s = line(1);
    assert!(s.check().unwrap_err().to_string().contains("segments"));
    s = line(10);
    s.ea = f64::NAN;
    assert!(s.check().unwrap_err().to_string().contains("ea"));
    s = line(10);
    s.cdn = -1.0;
    assert!(s.check().unwrap_err().to_string().contains("cdn"));
    assert!(line(10).check().is_ok());
    // the sub-step rule: omega_max * h <= 1
    let spec = line(20);
    let dt = 1.0 / 240.0;
    let n = Chain::substeps_for(&spec, dt);
    assert!(spec.max_frequency() * dt / n <= 1.0);
    assert!(
        spec.max_frequency() * dt / (n - 1.0) > 1.0,
        "no more than needed"
    );
    let mut damped = line(20);
    damped.damping = 0.05;
    let rate = 4.0 * damped.damping / (damped.node_mass() * damped.segment_length());
    assert!(rate * dt / Chain::substeps_for(&damped, dt) <= 1.0);
}

#[test]
fn a_line_blown_against_a_wall_stops_at_it() {
    // a slack line (0.3 m between ends 0.1 m apart, 0.05 m from the wall at x = 0.1) in a
    // 0.1 m/s current towards the wall: without the wall it bows to x = 0.183 (measured)
    let mut spec = line(20);
    spec.cdn = 1.2;
    spec.cdt = 0.01;
    spec.damping = 0.002;
    let dt = 1.0 / 240.0;
    let sub = Chain::substeps_for(&spec, dt) as usize;
    let (a, b) = (Vector2::new(0.05, -0.05), Vector2::new(0.05, 0.05));
    let flow = |_: Vector2<f64>| Vector2::new(0.1, 0.0);
    let mut walled = Chain::new(spec, a, b, sub).with_walls(Vector2::new(0.1, 1.0));
    let mut open = Chain::new(spec, a, b, sub);
    for _ in 0..2400 {
        walled.step(a, Vector2::zeros(), b, Vector2::zeros(), dt, &flow);
        open.step(a, Vector2::zeros(), b, Vector2::zeros(), dt, &flow);
    }
    let reach = |c: &Chain| c.nodes().iter().map(|p| p.x).fold(f64::MIN, f64::max);
    assert!(reach(&open) > 0.17, "open water: {}", reach(&open));
    assert!(reach(&walled) <= 0.1, "walled: {}", reach(&walled));
    // the line lies along the wall: 13 of its 21 nodes touch it (measured)
    let touching = walled.nodes().iter().filter(|p| p.x == 0.1).count();
    assert!(touching >= 10, "{touching} nodes on the wall");
}
