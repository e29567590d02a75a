//! The plant's hydrodynamic drag: a lone hull coasting with linear drag follows
//! u(t) = u0·e^(−d·t/m), with quadratic drag u0/(1 + c·u0·t/m), and the error shrinks with dt
//! (drag is held over each step, so the scheme is first order).

use crate::support;

use flotilla::physics::RapierPlant;
use flotilla::plant::Plant;
use flotilla::world::{load_world, validate, Drag, World};

fn coasting_world(dt: f64, drag: Drag) -> World {
    let mut w = load_world(
        concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/paper_tank.toml").as_ref(),
        &[],
    )
    .expect("bundled world");
    support::lone_load(&mut w);
    w.tank.walls = false;
    w.tank.size = [20.0, 20.0];
    w.load.drag = drag;
    w.load.initial_velocity = [0.2, 0.0, 0.0];
    w.simulation.dt = dt;
    w.simulation.control_rate = 1.0 / dt;
    w.simulation.log_rate = 1.0 / dt;
    assert!(validate(&w).is_empty(), "{:?}", validate(&w));
    w
}

/// Largest |u_sim − u_exact| over 3 s.
fn coast_error(dt: f64, drag: Drag, exact: impl Fn(f64) -> f64) -> f64 {
    let w = coasting_world(dt, drag);
    let mut p = RapierPlant::new(&support::model(&w));
    let mut worst: f64 = 0.0;
    let steps = (3.0 / dt).round() as usize;
    for _ in 0..steps {
        p.step(&[]).expect("step");
        let s = p.state();
        let (sn, c) = s.load.heading.sin_cos();
        let u = c * s.load.velocity.x + sn * s.load.velocity.y;
        let sway = -sn * s.load.velocity.x + c * s.load.velocity.y;
        assert!(sway.abs() < 1e-6, "coasting straight must not sway: {sway}");
        worst = worst.max((u - exact(s.t)).abs());
    }
    worst
}

const ZERO: Drag = Drag::ZERO;

#[test]
fn linear_drag_decays_exponentially_and_converges_with_dt() {
    let m = 0.10;
    let d = 0.03;
    let drag = Drag { xu: d, ..ZERO };
    let exact = |t: f64| 0.2 * (-d * t / m).exp();
    let errs: Vec<f64> = [1.0 / 60.0, 1.0 / 240.0, 1.0 / 960.0]
        .iter()
        .map(|&dt| coast_error(dt, drag, exact))
        .collect();
    // first order: 4× smaller dt gives ~4× smaller error
    assert!(errs[1] < errs[0] / 3.0, "{errs:?}");
    assert!(errs[2] < errs[1] / 3.0, "{errs:?}");
    assert!(errs[1] < 1e-3 * 0.2, "default dt error {:.3e} m/s", errs[1]);
}

#[test]
fn quadratic_drag_decays_hyperbolically_and_converges_with_dt() {
    let m = 0.10;
    let c = 0.8;
    let drag = Drag { xuu: c, ..ZERO };
    let exact = |t: f64| 0.2 / (1.0 + c * 0.2 * t / m);
    let errs: Vec<f64> = [1.0 / 60.0, 1.0 / 240.0, 1.0 / 960.0]
        .iter()
        .map(|&dt| coast_error(dt, drag, exact))
        .collect();
    assert!(errs[1] < errs[0] / 3.0, "{errs:?}");
    assert!(errs[2] < errs[1] / 3.0, "{errs:?}");
    assert!(errs[1] < 2e-3 * 0.2, "default dt error {:.3e} m/s", errs[1]);
}

#[test]
fn drag_acts_on_velocity_relative_to_the_current() {
    // a hull at rest in a uniform current is carried up to the current's speed
    let mut w = coasting_world(
        1.0 / 240.0,
        Drag {
            xu: 0.03,
            yv: 0.4,
            ..ZERO
        },
    );
    w.load.initial_velocity = [0.0; 3];
    w.water.current = flotilla::world::Current::Uniform {
        velocity: [0.0, 0.05],
    };
    let mut p = RapierPlant::new(&support::model(&w));
    for _ in 0..(30.0 * 240.0) as usize {
        p.step(&[]).expect("step");
    }
    let v = p.state().load.velocity;
    assert!(
        (v.y - 0.05).abs() < 1e-4 && v.x.abs() < 1e-4,
        "velocity {v:?}"
    );
}
