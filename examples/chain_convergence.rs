//! Convergence of the chain cable (issue 16) as the number of segments doubles and the physics
//! step halves, on two single-vehicle tows built from `worlds/paper_tank_chain.toml` (open
//! water, one vehicle in line ahead of the load, constant thrust, no controller):
//!
//! - **snap**: the cable starts 30 % slack and the vehicle pulls it taut at 0.02 N: the peak
//!   vehicle-end tension (step mean), the largest segment tension, and the load's x after 5 s;
//! - **cross current**: `worlds/paper_tank_chain.toml` itself, two vehicles under
//!   `formation_pd` towing the load along the tan curve in a 2 cm/s current from −y (a free tow
//!   drifts with a uniform current and its line stays straight; a tow held on a path does not):
//!   the largest and mean bow, the peak end and segment tensions, the settled RMS and the load's
//!   final position.
//!
//! `cargo run --release --example chain_convergence [explicit|implicit]` prints both tables
//! (markdown) for the chain's integrator (default: the world file's default, implicit).

use flotilla::control::registry::Registry;
use flotilla::control::Wrench;
use flotilla::physics::RapierPlant;
use flotilla::plant::Plant;
use flotilla::runner::Episode;
use flotilla::world::{
    load_world, CableModel, ChainIntegrator, Current, LoadStart, Model, VehicleStart, World,
};

/// The integrator named on the command line (`explicit` or `implicit`, default implicit).
fn integrator() -> ChainIntegrator {
    match std::env::args().nth(1).as_deref() {
        Some("explicit") => ChainIntegrator::Explicit,
        None | Some("implicit") => ChainIntegrator::Implicit,
        Some(other) => {
            eprintln!("usage: chain_convergence [explicit|implicit] (got `{other}`)");
            std::process::exit(2)
        }
    }
}

fn base(k: usize, dt: f64, slack: f64, current: [f64; 2]) -> World {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/paper_tank_chain.toml");
    let mut w = load_world(path.as_ref(), &[]).expect("bundled world");
    w.vehicles.truncate(1);
    w.tank.walls = false;
    w.tank.size = [40.0, 40.0];
    w.load.start = LoadStart::World {
        x: -15.0,
        y: 0.0,
        heading: 0.0,
    };
    let v = &mut w.vehicles[0];
    v.start = VehicleStart::Cable {
        angle: 0.0,
        heading: 0.0,
        slack,
    };
    if let CableModel::Chain {
        segments,
        integrator: i,
        ..
    } = &mut v.cable.model
    {
        *segments = k;
        *i = integrator();
    }
    w.water.current = Current::Uniform { velocity: current };
    w.simulation.dt = dt;
    w.simulation.control_rate = 1.0 / dt;
    w.simulation.log_rate = 1.0 / dt;
    w
}

/// Steps the plant for `seconds` at constant thrust `f`; returns the peaks and the final state.
fn tow(w: &World, f: f64, seconds: f64) -> (f64, f64, flotilla::plant::PlantState) {
    let m = Model::compile(w, &Registry::builtin()).expect("a valid world");
    let mut p = RapierPlant::new(&m);
    let cmd = [Wrench {
        force: f,
        torque: 0.0,
    }];
    let (mut peak, mut peak_max) = (0.0f64, 0.0f64);
    for _ in 0..(seconds / w.simulation.dt).round() as usize {
        p.step(&cmd).expect("step");
        let c = p.state().cables[0];
        peak = peak.max(c.tension);
        peak_max = peak_max.max(c.chain.map_or(0.0, |r| r.max_tension));
    }
    (peak, peak_max, p.state().clone())
}

fn main() {
    let dts = [1.0 / 240.0, 1.0 / 480.0, 1.0 / 960.0];
    println!("snap: 30 % slack, 0.02 N thrust, 5 s\n");
    println!("| K | dt (s) | peak vehicle-end tension (N) | peak segment tension (N) | load x after 5 s (m) |");
    println!("|---|---|---|---|---|");
    for k in [10, 20, 40] {
        for dt in dts {
            let (peak, peak_max, s) = tow(&base(k, dt, 0.3, [0.0, 0.0]), 0.02, 5.0);
            println!(
                "| {k} | {dt:.6} | {peak:.4} | {peak_max:.4} | {:.5} |",
                s.load.position.x
            );
        }
    }
    for dt in dts {
        let mut w = base(10, dt, 0.3, [0.0, 0.0]);
        w.vehicles[0].cable.model = CableModel::Rope;
        let (peak, _, s) = tow(&w, 0.02, 5.0);
        println!(
            "| rope | {dt:.6} | {peak:.4} | - | {:.5} |",
            s.load.position.x
        );
    }
    println!("\ncross current: paper_tank_chain, formation_pd, 2 cm/s towards +y\n");
    println!("| K | dt (s) | max bow (mm) | mean bow (mm) | peak vehicle-end tension (N) | peak segment tension (N) | settled RMS (mm) | load at the end (m) |");
    println!("|---|---|---|---|---|---|---|---|");
    let registry = Registry::builtin();
    for k in [10, 20, 40] {
        for dt in dts {
            let path = concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/paper_tank_chain.toml");
            let mut w = load_world(path.as_ref(), &[]).expect("bundled world");
            w.controller.kind = "formation_pd".into();
            w.water.current = Current::Uniform {
                velocity: [0.0, 0.02],
            };
            w.simulation.dt = dt;
            for v in &mut w.vehicles {
                if let CableModel::Chain {
                    segments,
                    integrator: i,
                    ..
                } = &mut v.cable.model
                {
                    *segments = k;
                    *i = integrator();
                }
            }
            let m = Model::compile(&w, &registry).expect("a valid world");
            let mut r = Episode::of(&m).runner(&m, &registry).expect("a runner");
            while r.step() {}
            let end = r.plant().state().load.position;
            let mt = r.finish(0.0);
            let c0 = &mt.cables[0];
            println!(
                "| {k} | {dt:.6} | {:.2} | {:.2} | {:.4} | {:.4} | {:.2} | ({:.4}, {:.4}) |",
                1e3 * mt.max_bow_m.unwrap_or(f64::NAN),
                1e3 * c0.mean_bow_m.unwrap_or(f64::NAN),
                mt.peak_tension_n,
                mt.peak_segment_tension_n.unwrap_or(f64::NAN),
                1e3 * mt.tracking_rms_settled_m,
                end.x,
                end.y
            );
        }
    }
}
