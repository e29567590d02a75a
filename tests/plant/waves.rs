//! The waves (`[water.waves]`, `src/waves/`) against linear wave theory: a long record of a
//! JONSWAP or Pierson–Moskowitz sea recovers its significant height (4√m₀, within 2 %) and
//! its peak period (the Welch estimate's peak, within 5 %); a regular wave's surface orbital
//! velocity and acceleration at a point are Airy's, a ω coth(kh) cos θ and its time
//! derivative, with k the root of the dispersion relation (1e-9 relative); the drift force's
//! mean over a long irregular record is Newman's Σ ½ρ g R² B a²; a free, unpowered hull in a
//! regular head sea drifts at the speed its drag and the wall-sided drift force balance
//! (within 5 %), in a beam sea between that speed and it plus the surface Stokes drift (the
//! hull rides the orbital flow); a neutrally buoyant slack line moves with a long wave's orbital flow (within
//! 1 %: the flow's inertia on its segments); the same seed raises the same sea (its own
//! ChaCha stream, WAVE_STREAM) and the same run log, another seed another; bad values are refused by name,
//! and the ideal plant refuses a world with waves.

use crate::support;

use flotilla::ideal::tow_model;
use flotilla::waves::{wavenumber, HullDrift, WaveField};
use flotilla::world::{Fault, Hull, LoadStart, WaveDrift, WaveSpectrum, Waves, GRAVITY};
use nalgebra::Vector2;
use std::f64::consts::TAU;

fn sea(spectrum: WaveSpectrum, components: usize, spreading: Option<f64>) -> Waves {
    Waves {
        spectrum,
        toward: 0.4,
        spreading,
        components: Some(components),
        f_min: None,
        f_max: None,
        depth: None,
    }
}

fn regular(height: f64, period: f64, depth: Option<f64>) -> Waves {
    Waves {
        spectrum: WaveSpectrum::Regular {
            height,
            period,
            phase: 0.3,
        },
        toward: 0.0,
        spreading: None,
        components: None,
        f_min: None,
        f_max: None,
        depth,
    }
}

/// Hs from the record's variance and Tp from the peak of its Welch estimate smoothed over
/// ±`half` bins.
fn hs_tp(field: &WaveField, dt: f64, n: usize) -> (f64, f64) {
    let p = Vector2::new(0.7, -0.2);
    let record: Vec<f64> = (0..n)
        .map(|k| field.at(p, k as f64 * dt).elevation)
        .collect();
    let var = record.iter().map(|x| x * x).sum::<f64>() / n as f64;
    let (psd, df) = support::welch(&record, dt, 2048, 4.0);
    let half = 5;
    let smooth = |j: usize| psd[j - half..=j + half].iter().sum::<f64>();
    let peak = (half + 1..psd.len() - half)
        .max_by(|&a, &b| smooth(a).total_cmp(&smooth(b)))
        .unwrap();
    (4.0 * var.sqrt(), 1.0 / (peak as f64 * df))
}

#[test]
fn a_long_record_of_the_sea_recovers_its_significant_height_and_peak_period() {
    // a tank-scale sea: Hs 10 mm, Tp 0.8 s; 2^16 samples at 20 Hz (55 min)
    let (hs, tp) = (0.01, 0.8);
    let (dt, n) = (0.05, 1usize << 16);
    for (name, spectrum, spreading) in [
        (
            "jonswap γ 3.3, spread s = 10",
            WaveSpectrum::Jonswap { hs, tp, gamma: 3.3 },
            Some(10.0),
        ),
        (
            "pierson_moskowitz, long-crested",
            WaveSpectrum::PiersonMoskowitz { hs, tp },
            None,
        ),
    ] {
        let field = WaveField::new(&sea(spectrum, 256, spreading), 7);
        // the spectrum itself carries hs²/16 (a fine midpoint rule over 0.05–20 f_p)
        let (a, b, m) = (0.05 / tp, 20.0 / tp, 400_000);
        let h = (b - a) / m as f64;
        let m0: f64 = (0..m)
            .map(|i| field.spectrum_density(a + (i as f64 + 0.5) * h) * h)
            .sum();
        assert!(
            (4.0 * m0.sqrt() / hs - 1.0).abs() < 1e-4,
            "{name}: 4√m₀ = {} vs hs {hs}",
            4.0 * m0.sqrt()
        );
        let (hs_est, tp_est) = hs_tp(&field, dt, n);
        eprintln!(
            "{name}: Hs {:.3} mm ({:+.2} %), Tp {:.4} s ({:+.2} %)",
            hs_est * 1e3,
            100.0 * (hs_est / hs - 1.0),
            tp_est,
            100.0 * (tp_est / tp - 1.0)
        );
        // measured (seed 7): jonswap Hs −0.05 %, Tp −2.3 %; pierson_moskowitz Hs −0.20 %,
        // Tp +2.4 % (the flat top of its peak)
        assert!((hs_est / hs - 1.0).abs() < 0.02, "{name}: Hs {hs_est}");
        assert!((tp_est / tp - 1.0).abs() < 0.05, "{name}: Tp {tp_est}");
    }
}

#[test]
fn a_regular_waves_orbital_velocity_is_linear_theorys() {
    let (height, period) = (0.02, 0.8);
    for depth in [None, Some(0.3), Some(0.05)] {
        let field = WaveField::new(&regular(height, period, depth), 0);
        let omega = TAU / period;
        // the dispersion relation's root, here by bisection (independent of the field's Newton)
        let k = match depth {
            None => omega * omega / GRAVITY,
            Some(h) => {
                let f = |k: f64| GRAVITY * k * (k * h).tanh() - omega * omega;
                let (mut lo, mut hi) = (1e-9, 1e4);
                for _ in 0..200 {
                    let mid = 0.5 * (lo + hi);
                    if f(mid) > 0.0 {
                        hi = mid;
                    } else {
                        lo = mid;
                    }
                }
                0.5 * (lo + hi)
            }
        };
        let kf = wavenumber(omega, depth);
        assert!((kf / k - 1.0).abs() < 1e-12, "k {kf} vs {k} ({depth:?})");
        // Airy at the surface: u = a ω cosh(kh)/sinh(kh) cos θ along the wave, ∂u/∂t its rate
        let coth = depth.map_or(1.0, |h| (k * h).cosh() / (k * h).sinh());
        let a = 0.5 * height;
        for (x, y, t) in [(0.0, 0.0, 0.0), (0.37, -1.2, 3.05), (-2.5, 0.4, 11.7)] {
            let theta = k * x - omega * t + 0.3;
            let got = field.at(Vector2::new(x, y), t);
            let u = a * omega * coth * theta.cos();
            let du = a * omega * omega * coth * theta.sin();
            let eta = a * theta.cos();
            let scale = a * omega * coth;
            assert!(
                (got.velocity.x - u).abs() <= 1e-9 * scale && got.velocity.y == 0.0,
                "u {:?} vs {u} ({depth:?}, {x}, {y}, {t})",
                got.velocity
            );
            assert!(
                (got.acceleration.x - du).abs() <= 1e-9 * scale * omega,
                "∂u/∂t {:?} vs {du}",
                got.acceleration
            );
            assert!((got.elevation - eta).abs() <= 1e-9 * a, "η");
            let v = field.velocity(Vector2::new(x, y), t);
            assert!((v - got.velocity).norm() <= 1e-12 * scale);
        }
    }
}

#[test]
fn the_mean_drift_force_of_an_irregular_sea_is_newmans_sum() {
    let spectrum = WaveSpectrum::Jonswap {
        hs: 0.01,
        tp: 0.8,
        gamma: 3.3,
    };
    let w = sea(spectrum, 128, Some(4.0));
    let field = WaveField::new(&w, 5);
    let hull = Hull::Box {
        length: 0.15,
        width: 0.10,
    };
    let (mass, heading) = (0.1, 1.1);
    let drift = WaveDrift {
        reflection: 0.8,
        draft: None,
    };
    let d = HullDrift::new(&field, &hull, mass, Some(&drift));
    // Σ ½ρ g R² B a² d over the components, by hand
    let draft = mass / (1000.0 * 0.15 * 0.10);
    let want: Vector2<f64> = field
        .components()
        .iter()
        .map(|c| {
            let g = c.direction.y.atan2(c.direction.x) - heading;
            let b = 0.15 * g.sin().abs() + 0.10 * g.cos().abs();
            let r2 = 0.64 * (1.0 - (-2.0 * c.k * draft).exp());
            0.5 * 1000.0 * GRAVITY * r2 * b * c.amplitude * c.amplitude * c.direction
        })
        .sum();
    // the record's mean over 2^16 samples at 20 Hz
    let (dt, n) = (0.05, 1usize << 16);
    let p = Vector2::new(0.2, 0.1);
    let mean: Vector2<f64> = (0..n)
        .map(|k| field.at_hull(p, k as f64 * dt, heading, &d).1)
        .sum::<Vector2<f64>>()
        / n as f64;
    let err = (mean - want).norm() / want.norm();
    eprintln!(
        "mean drift {mean:?} vs Newman's {want:?}: {:.3} %",
        100.0 * err
    );
    // measured 0.18 % (seed 5): the difference-frequency terms average out
    assert!(err < 0.01, "mean drift {mean:?} vs {want:?}");
}

/// A free hull in a regular wave of 2 cm and 0.8 s travelling toward `toward`, after it settled:
/// the paper tank's load alone, unpowered (its one vehicle's cable cut at the start), heading
/// east. Returns the drift speed along the wave's direction (from 12 s, over sixteen whole
/// periods), the largest excursion across it from the start, the final heading and the world.
fn free_hull_drift(toward: f64) -> (f64, f64, f64, flotilla::world::World) {
    let mut w = support::free_load(0.0);
    w.load.drag = support::paper().load.drag;
    let mut sea = regular(0.02, 0.8, None);
    sea.toward = toward;
    w.water.waves = Some(sea);
    w.faults = vec![Fault::CableBreak { t: 0.0, vehicle: 0 }];
    w.simulation.duration = 28.0;
    w.vehicles[0].start = flotilla::world::VehicleStart::World {
        x: -8.0,
        y: 2.0,
        heading: 0.0,
    };
    w.load.start = LoadStart::World {
        x: -10.0,
        y: 0.0,
        heading: 0.0,
    };
    support::assert_valid(&w);
    let (d, start) = (
        Vector2::new(toward.cos(), toward.sin()),
        Vector2::new(-10.0, 0.0),
    );
    let mut r = support::runner(&w, Box::new(support::Idle));
    let (mut t, mut s0) = (0.0, None);
    let mut across: f64 = 0.0;
    while r.step() {
        let s = r.plant().state();
        t = s.t;
        let p = s.load.position - start;
        across = across.max((p.y * d.x - p.x * d.y).abs());
        // from 12 s (over three drag time constants M/x_u = 3.3 s), over whole wave periods
        if s0.is_none() && t >= 12.0 {
            s0 = Some((t, d.dot(&p)));
        }
        if let Some((t0, _)) = s0 {
            if t - t0 >= 16.0 * 0.8 - 1e-9 {
                break;
            }
        }
    }
    let (t0, s_start) = s0.expect("reached 12 s");
    let s = r.plant().state();
    let speed = (d.dot(&(s.load.position - start)) - s_start) / (t - t0);
    (speed, across, s.load.heading, w)
}

/// The drift force ½ρ g R² B a² on the paper tank's load (R² = 1 − e^{−2k·draft}) in the
/// free-hull wave, with B its width across the wave, and the surface Stokes drift a²ωk.
fn drift_force_and_stokes(b: f64) -> (f64, f64) {
    let (omega, a) = (TAU / 0.8, 0.01);
    let k = omega * omega / GRAVITY;
    let draft = 0.10 / (1000.0 * 0.15 * 0.10);
    let force = 0.5 * 1000.0 * GRAVITY * (1.0 - (-2.0 * k * draft).exp()) * b * a * a;
    (force, a * a * omega * k)
}

/// The speed w at which the drag c₁w + c₂w² balances `force`.
fn balance(force: f64, c1: f64, c2: f64) -> f64 {
    (-c1 + (c1 * c1 + 4.0 * c2 * force).sqrt()) / (2.0 * c2)
}

#[test]
fn a_free_hull_in_a_regular_head_sea_drifts_where_drag_balances_the_drift_force() {
    let (speed, sway, _, w) = free_hull_drift(0.0);
    // the prediction: B the beam (a head sea), balanced by the surge drag x_u w + x_uu w²
    let (force, stokes) = drift_force_and_stokes(0.10);
    let want = balance(force, w.load.drag.xu, w.load.drag.xuu);
    eprintln!(
        "drift {:.3} mm/s vs the drag balance's {:.3}: {:+.2} % (the full Stokes drift a²ωk, \
         not in the planar model, would be {:.3} mm/s)",
        speed * 1e3,
        want * 1e3,
        100.0 * (speed / want - 1.0),
        stokes * 1e3
    );
    // measured +1.04 % (99.922 vs 98.891 mm/s): the rest is the hull sampling the orbital
    // flow where it is, a part of the Stokes drift (docs/sea.md)
    assert!((speed / want - 1.0).abs() < 0.05, "drift {speed} vs {want}");
    // a head sea pushes straight: no sway
    assert!(sway < 1e-9, "the hull left its line by {sway} m");
}

#[test]
fn a_free_hull_in_a_regular_beam_sea_drifts_between_the_drift_forces_speed_and_that_plus_stokes() {
    // the wave now from the hull's side (toward north, the hull heading east): the drift force
    // takes the hull's length across the wave, B = L = 0.15 m, against the sway drag
    // y_v w + y_vv w². Held by that strong drag the hull also rides the orbital flow, and
    // sampling it where it is carries a part of the surface Stokes drift a²ωk (docs/sea.md):
    // the speed lies between the force balance's and that plus the whole Stokes drift
    let (speed, surge, heading, w) = free_hull_drift(std::f64::consts::FRAC_PI_2);
    let (force, stokes) = drift_force_and_stokes(0.15);
    let lo = balance(force, w.load.drag.yv, w.load.drag.yvv);
    eprintln!(
        "beam-sea drift {:.3} mm/s: the force balance's {:.3}, plus the Stokes drift {:.3}",
        speed * 1e3,
        lo * 1e3,
        (lo + stokes) * 1e3
    );
    // measured 17.006 mm/s between 14.008 and 18.946 (it gathers 61 % of the Stokes drift;
    // the head sea's hull, on its weak surge drag, about a fifth)
    assert!(
        speed > lo && speed < lo + stokes,
        "drift {speed} outside [{lo}, {}]",
        lo + stokes
    );
    // a beam sea pushes straight across: no surge, no turn
    assert!(surge < 1e-9, "the hull surged by {surge} m");
    assert!(heading.abs() < 1e-12, "the hull turned by {heading} rad");
}

#[test]
fn the_same_seed_raises_the_same_sea_and_another_seed_another() {
    let spectrum = WaveSpectrum::Jonswap {
        hs: 0.01,
        tp: 0.8,
        gamma: 3.3,
    };
    let waves = sea(spectrum, 64, Some(10.0));
    let (a, b, c) = (
        WaveField::new(&waves, 3),
        WaveField::new(&waves, 3),
        WaveField::new(&waves, 4),
    );
    assert_eq!(a, b);
    assert_ne!(a.components(), c.components());
    let (p, t) = (Vector2::new(0.3, 0.2), 9.5);
    assert_eq!(
        a.at(p, t).elevation.to_bits(),
        b.at(p, t).elevation.to_bits()
    );
    assert_ne!(a.at(p, t).elevation, c.at(p, t).elevation);
    // a whole run's log, twice
    let mut w = support::paper();
    w.simulation.duration = 2.0;
    w.simulation.settle_time = 0.0;
    w.water.waves = Some(waves);
    support::assert_same_seed_same_log(&w);
}

#[test]
fn bad_wave_values_are_refused_by_name_and_the_ideal_plant_refuses_waves() {
    let mut w = support::paper();
    let mut bad = sea(
        WaveSpectrum::Jonswap {
            hs: 0.3,
            tp: 0.8,
            gamma: 0.5,
        },
        0,
        Some(0.0),
    );
    bad.f_max = Some(0.01);
    bad.depth = Some(-1.0);
    w.water.waves = Some(bad);
    w.vehicles[1].wave_drift = Some(WaveDrift {
        reflection: 1.5,
        draft: Some(f64::NAN),
    });
    let problems = flotilla::world::validate(&w);
    let fields: Vec<&str> = problems.iter().map(|(f, _)| f.as_str()).collect();
    for want in [
        "water.waves.spectrum.gamma",
        "water.waves.components",
        "water.waves.spreading",
        "water.waves.f_max",
        "water.waves.depth",
        "vehicles[1].wave_drift.reflection",
        "vehicles[1].wave_drift.draft",
    ] {
        assert!(fields.contains(&want), "{want} not refused: {problems:?}");
    }
    // too steep to exist, a regular wave with a band, and a step that cannot resolve the sea
    let mut w = support::paper();
    let mut r = regular(0.2, 0.8, None);
    r.components = Some(8);
    w.water.waves = Some(r);
    w.simulation.dt = 0.2;
    let problems = flotilla::world::validate(&w);
    let find = |f: &str, says: &str| {
        problems
            .iter()
            .any(|(field, rule)| field == f && rule.contains(says))
    };
    assert!(
        find("water.waves.spectrum.height", "breaking limit"),
        "{problems:?}"
    );
    assert!(find("water.waves.components", "omit it"), "{problems:?}");
    assert!(find("water.waves", "steps of dt"), "{problems:?}");
    let mut ok = support::paper();
    ok.water.waves = Some(regular(0.01, 0.8, None));
    let e = tow_model(&support::model(&ok)).unwrap_err();
    assert!(
        e.to_string()
            .contains("waves ([water.waves]) act outside the reduced model"),
        "{e}"
    );
}

#[test]
fn the_fast_sine_and_cosine_of_the_hot_loop_match_the_librarys() {
    // the waves' hot loop reduces its phases itself (flotilla::waves::sincos): on every
    // phase a run of hours meets, within a few units in the last place of the library's
    let mut worst: f64 = 0.0;
    let mut x = -3.0e5;
    while x < 3.0e5 {
        let (s, c) = flotilla::waves::sincos(x);
        let (s0, c0) = x.sin_cos();
        worst = worst.max((s - s0).abs()).max((c - c0).abs());
        x += 0.012_345_7;
    }
    for x in [
        0.0,
        -0.0,
        std::f64::consts::FRAC_PI_4,
        1e-300,
        12.0 * std::f64::consts::PI,
    ] {
        let (s, c) = flotilla::waves::sincos(x);
        worst = worst.max((s - x.sin()).abs()).max((c - x.cos()).abs());
    }
    // measured 2.2e-16
    assert!(worst <= 5e-16, "worst |error| {worst:e}");
    // and the hull's reading agrees with the plain sum's
    let field = WaveField::new(
        &sea(
            WaveSpectrum::PiersonMoskowitz { hs: 0.01, tp: 0.7 },
            61,
            Some(5.0),
        ),
        1,
    );
    let hull = Hull::Circle { radius: 0.05 };
    let d = HullDrift::new(&field, &hull, 0.1, None);
    for t in [0.0, 1.7, 250.3] {
        let p = Vector2::new(0.4, -0.9);
        let (fast, _) = field.at_hull(p, t, 0.3, &d);
        let slow = field.at(p, t);
        // the two sum the same terms in other orders and round each phase θ = k·x − ωt + φ
        // in other steps (the hot loop by fused multiply–adds), each within a unit or two of
        // θ's last place: independent errors of ~ε|θᵢ| per component, weighed by its
        // amplitude, add to ε √Σ(aᵢθᵢ)²; the bound is twice that (measured at t = 250.3 s:
        // η 1.6e-15 m against 4.8e-15, u 1.2e-14 m/s against 7.8e-14)
        let (mut eta_tol, mut u_tol) = (0.0, 0.0);
        for c in field.components() {
            let theta = (c.omega * t).abs() + c.k * p.norm() + c.phase.abs();
            eta_tol += (c.amplitude * theta).powi(2);
            u_tol += (c.amplitude * c.omega * theta).powi(2);
        }
        let tol = |v: f64| 1e-17 + 2.0 * f64::EPSILON * v.sqrt();
        let (eta_tol, u_tol) = (tol(eta_tol), tol(u_tol));
        let de = (fast.elevation - slow.elevation).abs();
        assert!(de <= eta_tol, "t {t}: η {de:e} against {eta_tol:e}");
        for (name, u) in [("hull", fast.velocity), ("flow", field.velocity(p, t))] {
            let du = (u - slow.velocity).norm();
            assert!(du <= u_tol, "t {t}: {name} u {du:e} against {u_tol:e}");
        }
    }
}

#[test]
fn a_neutrally_buoyant_slack_line_moves_with_a_long_waves_orbital_flow() {
    // a 1 m line of density ρ (mass per length ρ π d²/4) with a normal added mass C_a = 1,
    // slack between ends held 0.9 m apart, no drag; a long regular wave (T = 2 s, λ ≈ 6.2 m)
    // travels across it (along +y), a crest's quarter period off the line at t = 0 so the
    // flow starts at rest there. The flow's inertia (ρV a + ρ C_a V a_n) on a node of mass
    // ρV(1 + C_a) moves it with the water: its velocity is the orbital velocity where it is.
    let d = 0.01;
    let spec = flotilla::chain::ChainSpec {
        segments: 10,
        length: 1.0,
        mass_per_length: 1000.0 * 0.25 * std::f64::consts::PI * d * d,
        ea: 100.0,
        damping: 0.0,
        diameter: d,
        cdn: 0.0,
        cdt: 0.0,
        added_mass_n: 1.0,
    };
    let dt = 1.0 / 240.0;
    let (a, b) = (Vector2::new(-0.45, 0.0), Vector2::new(0.45, 0.0));
    let sub = flotilla::chain::Chain::substeps_for(&spec, dt) as usize;
    let mut chain = flotilla::chain::Chain::new(spec, a, b, sub);
    let mut w = regular(0.02, 2.0, None);
    w.toward = std::f64::consts::FRAC_PI_2;
    w.spectrum = WaveSpectrum::Regular {
        height: 0.02,
        period: 2.0,
        phase: -std::f64::consts::FRAC_PI_2,
    };
    let field = WaveField::new(&w, 0).with_step(dt);
    let (mut worst, mut peak): (f64, f64) = (0.0, 0.0);
    for k in 0..480 {
        let t = k as f64 * dt;
        chain.set_flow(&|p| field.flow(p, t));
        chain.step(a, Vector2::zeros(), b, Vector2::zeros(), dt, &|_| {
            Vector2::zeros()
        });
        let t1 = t + dt;
        let mid = chain.nodes()[5];
        let u = field.at(mid, t1).velocity;
        let v = chain.velocities()[5];
        worst = worst.max((v - u).norm());
        peak = peak.max(u.norm());
    }
    eprintln!(
        "middle node against the flow: worst {:.3e} m/s of a peak {:.3e} ({:.2} %)",
        worst,
        peak,
        100.0 * worst / peak
    );
    // measured 0.50 % (the node's own excursion, ~1 cm against a 6.2 m wave, and the line's
    // tangential inertia without added mass)
    assert!(worst < 0.01 * peak, "the node lags the flow by {worst} m/s");
    assert!(peak > 0.9 * 0.01 * TAU / 2.0, "the flow reached {peak} m/s");
}
