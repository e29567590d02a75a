//! Gusts: a scheduled gust changes a free load's momentum by exactly its impulse F·duration
//! (in still water, no cables, no drag), and is counted in the metrics; random gusts arrive at
//! their rate with their mean impulse, are reproducible for the same seed and differ for another
//! (their own ChaCha stream, GUST_STREAM).

use crate::support;

use flotilla::control::registry;
use flotilla::disturbance::Gusts;
use flotilla::world::{BodyRef, Disturbances, GustTargets, LoadName, RandomGusts, ScheduledGust};
use nalgebra::Vector2;

#[test]
fn a_scheduled_gust_changes_the_load_momentum_by_its_impulse() {
    let mut w = support::free_load(0.4);
    w.simulation.duration = 3.0;
    let f = [0.01, -0.02];
    w.disturbances.gusts_at = vec![ScheduledGust {
        t: 1.0,
        body: BodyRef::Load(LoadName::Load),
        force: f,
        duration: 0.5,
    }];
    support::assert_valid(&w);
    let mut r = support::runner(&w, Box::new(support::Idle));
    let mut p_before = None;
    while r.step() {
        let s = r.plant().state();
        if (s.t - 1.0).abs() < 1e-6 {
            p_before = Some(w.load.mass * s.load.velocity);
        }
    }
    let p0 = p_before.expect("sampled at t = 1 s");
    assert!(p0.norm() < 1e-9, "moved before the gust: {p0:?}");
    let dp = w.load.mass * r.plant().state().load.velocity - p0;
    let expect = 0.5 * Vector2::from(f);
    assert!(
        (dp - expect).norm() < 0.01 * expect.norm(),
        "Δp {dp:?} vs F·duration {expect:?}"
    );
    let m = r.finish(0.0);
    assert_eq!(m.gusts, 1);
    assert!((m.gust_impulse_ns - expect.norm()).abs() < 1e-9 * 1e3);
}

fn random(rate: f64) -> Disturbances {
    Disturbances {
        gusts: Some(RandomGusts {
            rate,
            impulse_mean: 0.004,
            impulse_std: 0.001,
            duration: 0.2,
            on: GustTargets::All,
        }),
        gusts_at: vec![],
    }
}

fn forces(seed: u64) -> (Vec<Vector2<f64>>, u64, f64) {
    let dt = 1.0 / 240.0;
    let mut g = Gusts::new(&random(2.0), 2, dt, seed);
    let mut out = vec![Vector2::zeros(); 3];
    let mut all = Vec::new();
    for k in 0..24_000 {
        g.step(k, &mut out);
        all.extend_from_slice(&out);
    }
    (all, g.count(), g.impulse())
}

#[test]
fn random_gusts_have_their_rate_and_impulse_and_are_seeded() {
    let (a, n, j) = forces(7);
    // 100 s at 2 /s: Poisson(200), σ ≈ 14
    assert!((150..=250).contains(&n), "{n} gusts in 100 s at 2 /s");
    assert!(
        (j / n as f64 - 0.004).abs() < 0.0004,
        "mean impulse {}",
        j / n as f64
    );
    let (b, nb, _) = forces(7);
    assert_eq!(a, b, "same seed, different gusts");
    assert_eq!(n, nb);
    let (c, _, _) = forces(8);
    assert_ne!(a, c, "another seed gave the same gusts");
    assert!(
        a.iter().skip(1).step_by(3).any(|f| f.norm() > 0.0),
        "no gust on a vehicle"
    );
}

#[test]
fn random_gusts_in_a_run_are_reproducible_from_the_world_seed() {
    let mut w = support::paper();
    w.simulation.duration = 8.0;
    w.simulation.settle_time = 1.0;
    w.disturbances = random(1.5);
    support::assert_valid(&w);
    let run = |seed| {
        let mut w = w.clone();
        w.simulation.seed = seed;
        let mut r = support::runner(&w, registry::build(&w.controller, None).unwrap());
        while r.step() {}
        (r.plant().state().load, r.finish(0.0))
    };
    let (s1, m1) = run(3);
    let (s2, m2) = run(3);
    let (s3, m3) = run(4);
    assert!(m1.gusts > 3, "{} gusts", m1.gusts);
    assert_eq!(s1, s2);
    assert_eq!(
        (m1.gusts, m1.gust_impulse_ns),
        (m2.gusts, m2.gust_impulse_ns)
    );
    assert_ne!(s1, s3);
    assert_ne!(m1.gust_impulse_ns, m3.gust_impulse_ns);
}
