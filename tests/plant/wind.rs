//! The wind (`[wind]`, `src/wind.rs`): a free hull held at rest in a steady wind feels the
//! formula's force and moment, ½ρ c_x A_F Vᵣ uᵣ and ½ρ c_y A_L Vᵣ vᵣ in its body frame and
//! N = center · Y (its first step's change of momentum, to 1e-9); the defaults come from the
//! hull (A_F = width × width/2, A_L = length × width/2, c_x 0.6, c_y 0.8); the gusts' record
//! has the spectrum it was drawn from (Harris: the record's variance within 1 % of ∫S df, its
//! Welch estimate within 10 % in every band); the same seed blows the same wind and another
//! another (their own ChaCha stream, WIND_STREAM); bad values are refused by name, and the
//! ideal plant refuses a world with wind.

use crate::support;

use flotilla::ideal::tow_model;
use flotilla::wind::WindField;
use flotilla::world::{GustSpectrum, Wind, WindGusts, Windage};
use nalgebra::Vector2;

fn steady(speed: f64, toward: f64) -> Wind {
    Wind {
        speed,
        toward,
        density: 1.225,
        gusts: None,
    }
}

#[test]
fn a_held_hull_in_steady_wind_feels_the_formulas_force() {
    let heading = 0.4;
    let (speed, toward) = (3.0, 1.2);
    let mut w = support::free_load(heading);
    w.wind = Some(steady(speed, toward));
    w.load.windage = Some(Windage {
        center: 0.02,
        ..Windage::default()
    });
    support::assert_valid(&w);
    let m = support::model(&w);
    let (mass, inertia) = (m.load_mass().mass, m.load_mass().inertia);
    let mut r = support::runner(&w, Box::new(support::Idle));
    assert!(r.step());
    let s = r.plant().state().load;
    let dt = w.simulation.dt;
    // the formula by hand: the paper tank's load is a 0.15 × 0.10 m box
    let (a_f, a_l) = (0.10 * 0.05, 0.15 * 0.05);
    let gamma = toward - heading; // the wind's direction in the body frame (the hull at rest)
    let (u, v) = (speed * gamma.cos(), speed * gamma.sin());
    let q = 0.5 * 1.225 * speed;
    let (x, y) = (q * 0.6 * a_f * u, q * 0.8 * a_l * v);
    let force = Vector2::new(
        x * heading.cos() - y * heading.sin(),
        x * heading.sin() + y * heading.cos(),
    );
    let got = mass * s.velocity / dt;
    assert!(
        (got - force).norm() <= 1e-9 * force.norm(),
        "m Δv/dt {got:?} vs the formula's {force:?}"
    );
    let moment = 0.02 * y;
    let got_n = inertia * s.yaw_rate / dt;
    assert!(
        (got_n - moment).abs() <= 1e-9 * moment.abs(),
        "I Δω/dt {got_n} vs center · Y = {moment}"
    );
}

fn harris(components: usize) -> Wind {
    Wind {
        gusts: Some(WindGusts {
            spectrum: GustSpectrum::Harris {
                length: 1800.0,
                surface_drag: 0.0026,
            },
            components,
            f_min: 0.005,
            f_max: 1.0,
        }),
        ..steady(8.0, 0.3)
    }
}

#[test]
fn the_gusts_record_has_the_spectrum_it_was_drawn_from() {
    let wind = harris(512);
    let g = wind.gusts.as_ref().unwrap();
    let field = WindField::new(&wind, 11);
    let s = |f: f64| g.spectrum.density(f, wind.speed);
    // a long record at 4 Hz: 2^17 samples (9.1 h)
    let (dt, n) = (0.25, 1usize << 17);
    let record: Vec<f64> = (0..n)
        .map(|k| field.speed(k as f64 * dt) - wind.speed)
        .collect();
    let var = record.iter().map(|x| x * x).sum::<f64>() / n as f64;
    // ∫S df over [f_min, f_max] by a fine midpoint rule
    let m = 200_000;
    let h = (g.f_max - g.f_min) / m as f64;
    let integral: f64 = (0..m).map(|i| s(g.f_min + (i as f64 + 0.5) * h) * h).sum();
    eprintln!("record variance / ∫S df = {:.5}", var / integral);
    assert!(
        // measured 1.0006 (seed 11)
        (var / integral - 1.0).abs() < 0.01,
        "record variance {var} vs ∫S df {integral}"
    );
    // Welch: Hann-windowed segments of 4096 samples (0.98 mHz bins), half overlapping
    let (psd, df) = support::welch(&record, dt, 4096, 1.0);
    // bands from 0.02 to 0.9 Hz, a factor 2 wide (the last one shorter), away from f_min
    // and f_max
    let mut lo: f64 = 0.02;
    while lo < 0.9 {
        let hi = (lo * 2.0).min(0.9);
        let (a, b) = ((lo / df).ceil() as usize, (hi / df).floor() as usize);
        let est = psd[a..b].iter().sum::<f64>() / (b - a) as f64;
        let want = (a..b).map(|j| s(j as f64 * df)).sum::<f64>() / (b - a) as f64;
        eprintln!("band {lo:.3}–{hi:.3} Hz: Welch / S = {:.4}", est / want);
        // measured 1.081 (the lowest band: leakage from the steep spectrum below it), 1.035,
        // 1.012, 1.008, 1.001, 0.999 (seed 11)
        assert!(
            (est / want - 1.0).abs() < 0.10,
            "band {lo:.3}–{hi:.3} Hz: Welch {est:.4e} vs S {want:.4e}"
        );
        lo = hi;
    }
}

#[test]
fn the_same_seed_blows_the_same_wind_and_another_seed_another() {
    let wind = harris(64);
    let (a, b, c) = (
        WindField::new(&wind, 3),
        WindField::new(&wind, 3),
        WindField::new(&wind, 4),
    );
    assert_eq!(a, b);
    assert_ne!(a.components(), c.components());
    let t = 17.25;
    assert_eq!(a.speed(t).to_bits(), b.speed(t).to_bits());
    assert_ne!(a.speed(t), c.speed(t));
    // the mean direction: toward 0.3 rad
    let v = a.velocity(t);
    assert!((v.y.atan2(v.x) - 0.3).abs() < 1e-12);
    // a whole run's log, twice
    let mut w = support::paper();
    w.simulation.duration = 2.0;
    w.simulation.settle_time = 0.0;
    w.wind = Some(harris(64));
    support::assert_same_seed_same_log(&w);
}

#[test]
fn bad_wind_values_are_refused_by_name_and_the_ideal_plant_refuses_wind() {
    let mut w = support::paper();
    let mut bad = harris(0);
    bad.speed = -1.0;
    bad.density = 0.0;
    if let Some(g) = bad.gusts.as_mut() {
        g.f_max = 0.001;
    }
    w.wind = Some(bad);
    w.vehicles[1].windage = Some(Windage {
        lateral_area: Some(f64::NAN),
        ..Windage::default()
    });
    let problems = flotilla::world::validate(&w);
    let fields: Vec<&str> = problems.iter().map(|(f, _)| f.as_str()).collect();
    for want in [
        "wind.speed",
        "wind.density",
        "wind.gusts.components",
        "wind.gusts.f_max",
        "wind.gusts",
        "vehicles[1].windage.lateral_area",
    ] {
        assert!(fields.contains(&want), "{want} not refused: {problems:?}");
    }
    let mut ok = support::paper();
    ok.wind = Some(steady(1.0, 0.0));
    let e = tow_model(&support::model(&ok)).unwrap_err();
    assert!(
        e.to_string()
            .contains("wind ([wind]) acts outside the reduced model"),
        "{e}"
    );
}
