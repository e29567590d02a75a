//! Prints the largest gap between a chain's end nodes and the hulls' attach points after each
//! step (the chain's assumed end path against the bodies' own), and the first steps' tensions,
//! on a world file under a constant surge force: `cargo run --release --example chain_end_gap
//! -- worlds/paper_tank_chain.toml [seconds] [--set k=v ...]`.
use flotilla::control::Wrench;
use flotilla::physics::RapierPlant;
use flotilla::plant::Plant;
use flotilla::world::{load_world, Model, NoControllers};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let path = args
        .first()
        .cloned()
        .unwrap_or("worlds/paper_tank_chain.toml".into());
    let seconds: f64 = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(6.0);
    let set: Vec<String> = args
        .windows(2)
        .filter(|w| w[0] == "--set")
        .map(|w| w[1].clone())
        .collect();
    let w = load_world(path.as_ref(), &set).expect("world");
    let model = Model::compile(&w, &NoControllers).expect("model");
    let mut plant = RapierPlant::new(&model);
    let n = model.vehicle_count();
    let wrench = vec![
        Wrench {
            force: 0.02,
            torque: 0.0
        };
        n
    ];
    let steps = (seconds / model.dt()) as usize;
    let (mut worst, mut worst_late, mut at) = (0.0f64, 0.0f64, 0);
    for k in 0..steps {
        plant.step(&wrench).expect("step");
        for i in 0..n {
            let (a, b) = plant.chain_end_gap(i).expect("a chain");
            if a.max(b) > worst {
                worst = a.max(b);
                at = k;
            }
            if k > steps / 2 {
                worst_late = worst_late.max(a).max(b);
            }
        }
        if k < 4 {
            let t: Vec<f64> = plant.state().cables.iter().map(|c| c.tension).collect();
            println!("step {k}: tensions {t:?}");
        }
    }
    println!(
        "largest end gap: {worst:.3e} m at step {at}; over the second half: {worst_late:.3e} m"
    );
}
