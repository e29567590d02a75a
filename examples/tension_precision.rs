//! How precisely the Rapier plant reads cable tension: the measurement behind the plant's
//! choice of precision (docs/plant.md, "Precision").
//!
//! 1. A steady straight tow at constant thrust (one paper-tank vehicle ahead of the load in
//!    open water), whose true tension is the load's drag at the speed where thrust balances both
//!    hulls' drag. The tow is placed so that the 5 s measurement window is centred at x = 0, 5
//!    and 10 m from the origin (a 20 m tank reaches 10 m). Printed: the largest and the rms
//!    step-tension error relative to the true tension, raw and averaged over one control tick
//!    (4 steps: what a readout filter would give).
//! 2. paper_tank under its own controller: the step-to-step jitter of each cable's tension,
//!    rms of the second difference scaled to a white-noise σ (T_k − (T_{k−1}+T_{k+1})/2 has
//!    variance 1.5 σ²), beside the mean tension; the same on a straight line
//!    through x = 0, 5 and 9 m.
//! 3. Taut starts: slack or snap events in the first second of paper_tank and of the lines
//!    (their cables start taut).
//!
//! Run: `cargo run --release --example tension_precision`.

use flotilla::control::registry::Registry;
use flotilla::control::Wrench;
use flotilla::physics::RapierPlant;
use flotilla::plant::{CableCondition, Plant};
use flotilla::runner::{PlantKind, Runner};
use flotilla::world::{load_world, LoadStart, Model, VehicleStart, World};

fn paper() -> World {
    load_world(
        concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/paper_tank.toml").as_ref(),
        &[],
    )
    .expect("bundled world")
}

fn compile(w: &World) -> Model {
    Model::compile(w, &Registry::builtin()).expect("valid world")
}

/// (max, rms) relative error of `xs` against `truth`.
fn errors(xs: &[f64], truth: f64) -> (f64, f64) {
    let max = xs.iter().map(|x| (x - truth).abs()).fold(0.0, f64::max) / truth;
    let rms =
        (xs.iter().map(|x| (x - truth).powi(2)).sum::<f64>() / xs.len() as f64).sqrt() / truth;
    (max, rms)
}

fn steady_tow(centre: f64) {
    let mut w = paper();
    w.vehicles.truncate(1);
    w.tank.walls = false;
    w.tank.size = [60.0, 60.0];
    let f = 0.01;
    let (dv, dl) = (w.vehicles[0].drag, w.load.drag);
    let (a, b) = (dv.xuu + dl.xuu, dv.xu + dl.xu);
    let u = (-b + (b * b + 4.0 * a * f).sqrt()) / (2.0 * a);
    let truth = dl.xu * u + dl.xuu * u * u;
    let (settle, window) = (25.0, 5.0);
    // the load covers ≈ u·t; the window's middle is at settle + window/2
    w.load.start = LoadStart::World {
        x: centre - u * (settle + window / 2.0),
        y: 0.0,
        heading: 0.0,
    };
    w.vehicles[0].start = VehicleStart::Cable {
        angle: 0.0,
        heading: 0.0,
        slack: 0.0,
    };
    let dt = w.simulation.dt;
    let mut p = RapierPlant::new(&compile(&w));
    let cmd = [Wrench {
        force: f,
        torque: 0.0,
    }];
    for _ in 0..(settle / dt).round() as usize {
        p.step(&cmd).expect("step");
    }
    let n = (window / dt).round() as usize;
    let mut t = Vec::with_capacity(n);
    let mut x = 0.0;
    for _ in 0..n {
        p.step(&cmd).expect("step");
        t.push(p.state().cables[0].tension);
        x += p.state().load.position.x / n as f64;
    }
    let tick: Vec<f64> = t
        .chunks(4)
        .map(|c| c.iter().sum::<f64>() / c.len() as f64)
        .collect();
    let (m, r) = errors(&t, truth);
    let (mt, rt) = errors(&tick, truth);
    println!(
        "steady tow at x = {x:6.2} m: true {truth:.4e} N, step error max {:.2e} rms {:.2e}; \
         tick-mean max {:.2e} rms {:.2e} (relative)",
        m, r, mt, rt
    );
}

fn paper_jitter(dx: Option<f64>) {
    // None: the paper's own tan curve; Some(x0): a straight line along +x through x0 (the same
    // 2 m in 28.5 s), in a tank grown to keep it inside the walls
    let set = match dx {
        None => vec![],
        Some(x0) => vec![
            format!("tank.size=[{},{}]", 3.0 + 2.0 * x0, 3.0),
            format!(
                "reference={{kind=\"line\",start=[{},0.0],heading=0.0,speed=0.07}}",
                x0 - 1.0
            ),
        ],
    };
    let w = load_world(
        concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/paper_tank.toml").as_ref(),
        &set,
    )
    .expect("world");
    let name = match dx {
        None => "paper_tank".to_string(),
        Some(x0) => format!("line through x = {x0} m"),
    };
    let m = compile(&w);
    let reg = Registry::builtin();
    let ctrl = reg.build(&w.controller, None).expect("controller");
    let mut r = Runner::new(&m, PlantKind::Rapier, ctrl).expect("runner");
    let nc = w.vehicles.len();
    let mut series: Vec<Vec<f64>> = vec![vec![]; nc];
    let mut early_events = 0;
    let mut prev: Vec<CableCondition> = r
        .plant()
        .state()
        .cables
        .iter()
        .map(|c| c.condition)
        .collect();
    while r.step() {
        let s = r.plant().state();
        for (i, c) in s.cables.iter().enumerate() {
            series[i].push(c.tension);
            if s.t <= 1.0 && c.condition != prev[i] {
                early_events += 1;
            }
            prev[i] = c.condition;
        }
    }
    for (i, t) in series.iter().enumerate() {
        // after the first 2 s (the start transient)
        let t = &t[480..];
        let d2: f64 = t
            .windows(3)
            .map(|w| (w[1] - (w[0] + w[2]) / 2.0).powi(2))
            .sum::<f64>()
            / (t.len() - 2) as f64;
        let sigma = (d2 / 1.5).sqrt();
        let mean = t.iter().sum::<f64>() / t.len() as f64;
        println!(
            "{name}, cable {i}: mean {mean:.4e} N, step jitter σ {sigma:.3e} N ({:.2} %)",
            sigma / mean * 100.0
        );
    }
    println!("{name}: condition changes in the first second: {early_events}");
}

fn main() {
    for c in [0.0, 5.0, 10.0] {
        steady_tow(c);
    }
    for dx in [None, Some(0.0), Some(5.0), Some(9.0)] {
        paper_jitter(dx);
    }
}
