//! Currents: the Gauss–Markov current has its stated mean, stationary spread and correlation
//! time and is reproducible from the seed; the point vortex has the Lamb–Oseen speed profile;
//! the vortex and the double gyre are divergence-free and the gyre does not flow through the
//! tank walls; and in the plant, drag acts on velocity relative to the local current (a hull at
//! rest in a vortex is carried round it, counter-clockwise for Γ > 0).

use crate::support;

use flotilla::physics::RapierPlant;
use flotilla::plant::Plant;
use flotilla::water::CurrentField;
use flotilla::world::Current;
use nalgebra::Vector2;

fn divergence(f: &CurrentField, p: Vector2<f64>) -> f64 {
    let h = 1e-5;
    let dx = Vector2::new(h, 0.0);
    let dy = Vector2::new(0.0, h);
    (f.velocity(p + dx).x - f.velocity(p - dx).x + f.velocity(p + dy).y - f.velocity(p - dy).y)
        / (2.0 * h)
}

#[test]
fn gauss_markov_current_has_its_statistics_and_is_seeded() {
    let spec = Current::GaussMarkov {
        mean: [0.02, -0.01],
        sigma: 0.01,
        tau: 2.0,
    };
    let dt = 0.05;
    let sample = |seed| {
        let mut f = CurrentField::new(&spec, [3.0, 3.0], seed);
        (0..200_000)
            .map(|_| {
                f.advance(dt);
                f.velocity(Vector2::zeros())
            })
            .collect::<Vec<_>>()
    };
    let xs = sample(7);
    let n = xs.len() as f64;
    let mean = xs.iter().sum::<Vector2<f64>>() / n;
    assert!(
        (mean - Vector2::new(0.02, -0.01)).norm() < 1e-3,
        "mean {mean:?}"
    );
    let var = xs.iter().map(|v| (v.x - mean.x).powi(2)).sum::<f64>() / n;
    assert!((var.sqrt() - 0.01).abs() < 0.001, "std {}", var.sqrt());
    // correlation at lag τ is e^(−1)
    let lag = (2.0 / dt) as usize;
    let c = xs
        .windows(lag + 1)
        .map(|w| (w[0].x - mean.x) * (w[lag].x - mean.x))
        .sum::<f64>()
        / (n - lag as f64);
    assert!(
        (c / var - (-1f64).exp()).abs() < 0.05,
        "correlation {}",
        c / var
    );
    assert_eq!(sample(7)[1000], xs[1000]);
    assert_ne!(sample(8)[1000], xs[1000]);
}

#[test]
fn point_vortex_has_the_lamb_oseen_profile_and_no_divergence() {
    let spec = Current::PointVortex {
        center: [0.5, -0.2],
        circulation: 0.05,
        core_radius: 0.1,
    };
    let f = CurrentField::new(&spec, [3.0, 3.0], 1);
    for r in [0.02, 0.1, 0.3, 1.0] {
        let p = Vector2::new(0.5 + r, -0.2);
        let v = f.velocity(p);
        let expect = 0.05 / (2.0 * std::f64::consts::PI * r) * (1.0 - (-(r * r) / 0.01f64).exp());
        assert!(
            v.x.abs() < 1e-15 && (v.y - expect).abs() < 1e-12,
            "r = {r}: {v:?}"
        );
        assert!(divergence(&f, Vector2::new(0.5 + 0.7 * r, -0.2 + 0.7 * r)).abs() < 1e-6);
    }
}

#[test]
fn double_gyre_is_divergence_free_and_stays_in_the_tank() {
    let spec = Current::DoubleGyre {
        amplitude: 0.03,
        epsilon: 0.25,
        omega: 0.6,
    };
    let mut f = CurrentField::new(&spec, [3.0, 2.0], 1);
    let mut peak: f64 = 0.0;
    for step in 0..40 {
        for i in 0..=20 {
            for j in 0..=20 {
                let p = Vector2::new(-1.5 + 3.0 * i as f64 / 20.0, -1.0 + 2.0 * j as f64 / 20.0);
                let v = f.velocity(p);
                peak = peak.max(v.norm());
                if i == 0 || i == 20 {
                    assert!(v.x.abs() < 1e-12, "flow through an x wall at {p:?}: {v:?}");
                }
                if j == 0 || j == 20 {
                    assert!(v.y.abs() < 1e-12, "flow through a y wall at {p:?}: {v:?}");
                }
                if i % 5 == 2 && j % 5 == 2 {
                    assert!(divergence(&f, p).abs() < 1e-7, "divergence at {p:?}");
                }
            }
        }
        f.advance(0.5 + step as f64 * 0.0);
    }
    assert!(peak > 0.02 && peak < 0.1, "peak speed {peak}");
}

#[test]
fn a_hull_at_rest_in_a_vortex_is_carried_round_it() {
    let mut w = support::paper();
    support::lone_load(&mut w);
    w.tank.walls = false;
    w.tank.size = [20.0, 20.0];
    let p0 = w.load_start();
    // the vortex centre 0.3 m east of the load: counter-clockwise flow points south (−y) here
    w.water.current = Current::PointVortex {
        center: [p0.x + 0.3, p0.y],
        circulation: 0.1,
        core_radius: 0.05,
    };
    support::assert_valid(&w);
    let mut p = RapierPlant::new(&support::model(&w));
    for _ in 0..240 {
        p.step(&[]).expect("step");
    }
    let v = p.state().load.velocity;
    assert!(
        v.y < -0.01,
        "carried clockwise round a counter-clockwise vortex? {v:?}"
    );
}
