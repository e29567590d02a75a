//! The per-step hot path does not allocate: after warm-up, stepping the full loop (sensing,
//! controller, thrusters, metrics; no CSV log) performs no heap allocation outside the plant,
//! for every bundled controller on both plants, and the ideal plant's own step allocates
//! nothing. (Rapier 0.36's `PhysicsPipeline::step` itself allocates ~4 small buffers per step:
//! modified-object lists, the island solver's sync, active joint selection, broad-phase pairs;
//! that is the engine's cost, reported in the bench notes.) Writing a `log.csv` row (through the
//! `csv` crate) allocates nothing either, and neither does the implicit chain's step.

mod support;

use flotilla::control::registry;
use flotilla::ideal::IdealPlant;
use flotilla::runner::Runner;
use flotilla::world::{load_world, World};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;

use flotilla::control::Wrench;
use flotilla::physics::RapierPlant;
use flotilla::plant::{Plant, PlantFault, PlantState};

mod counting_alloc;
use counting_alloc::allocations;

/// A plant wrapper that counts the allocations made inside the plant's own step.
struct Counted<P: Plant> {
    inner: P,
    inside: Arc<AtomicU64>,
}

impl<P: Plant> Plant for Counted<P> {
    fn state(&self) -> &PlantState {
        self.inner.state()
    }
    fn environment(&self) -> flotilla::plant::Environment {
        self.inner.environment()
    }
    fn step(&mut self, applied: &[Wrench]) -> Result<(), PlantFault> {
        let b = allocations();
        let r = self.inner.step(applied);
        self.inside.fetch_add(allocations() - b, Ordering::Relaxed);
        r
    }
}

/// Allocations outside and inside the plant over 2000 steps of `controller` on `w` after 600
/// steps of warm-up, or `None` if the run ended before (a controller that loses this plant:
/// not a hot path).
fn allocations_over_2000_steps(w: &World, controller: &str, ideal: bool) -> Option<(u64, u64)> {
    let ctrl = registry::build(&w.controller, Some(controller)).unwrap();
    let inside = Arc::new(AtomicU64::new(0));
    let plant: Box<dyn Plant> = if ideal {
        Box::new(Counted {
            inner: IdealPlant::new(&support::model(w)).unwrap(),
            inside: inside.clone(),
        })
    } else {
        Box::new(Counted {
            inner: RapierPlant::new(&support::model(w)),
            inside: inside.clone(),
        })
    };
    let mut r = Runner::with_plant(&support::model(w), plant, ctrl);
    for _ in 0..600 {
        r.step();
    }
    let (before, before_inside) = (allocations(), inside.load(Ordering::Relaxed));
    let mut steps = 0;
    while steps < 2000 && r.step() {
        steps += 1;
    }
    if steps < 2000 {
        return None;
    }
    let in_plant = inside.load(Ordering::Relaxed) - before_inside;
    Some((allocations() - before - in_plant, in_plant))
}

#[test]
fn stepping_the_full_loop_does_not_allocate() {
    let before = allocations();
    let probe = std::hint::black_box(vec![0u8; 16]);
    assert!(
        allocations() > before && probe.len() == 16,
        "the counter works"
    );
    let mut w = load_world(
        concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/paper_tank.toml").as_ref(),
        &[],
    )
    .unwrap();
    w.sensors.position_noise = 0.001; // exercise the sensor streams too
    w.sensors.latency = 0.05;
    w.sensors.rate = 30.0;
    let mut checked = 0;
    for e in registry::entries() {
        for ideal in [true, false] {
            let Some((outside, in_plant)) = allocations_over_2000_steps(&w, e.name, ideal) else {
                continue;
            };
            let what = format!(
                "{} on the {} plant",
                e.name,
                if ideal { "ideal" } else { "rapier" }
            );
            // `mpc` solves a QP every tick: with the released clarabel 0.11.1 that made one
            // allocation a solve (500 in 2000 steps, its timers); vendor/clarabel/PATCH.md
            assert_eq!(
                outside, 0,
                "{what}: {outside} allocations outside the plant in 2000 steps"
            );
            if ideal {
                assert_eq!(
                    in_plant, 0,
                    "{what}: the ideal plant allocated {in_plant} times"
                );
            }
            checked += 1;
        }
    }
    assert!(
        checked >= 7,
        "only {checked} controller × plant pairs ran 2000 steps"
    );
}

#[test]
fn writing_a_log_row_does_not_allocate() {
    use flotilla::record::LogWriter;
    let w = load_world(
        concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/paper_tank.toml").as_ref(),
        &[],
    )
    .unwrap();
    let plant = IdealPlant::new(&support::model(&w)).unwrap();
    let s = plant.state().clone();
    let n = s.vehicles.len();
    let r = w.reference.sample(s.t);
    let wrenches = vec![
        Wrench {
            force: 1.0 / 3.0,
            torque: -2.5e-7
        };
        n
    ];
    let saturated = vec![true; n];
    let names = vec!["lyapunov".to_string(), "b_small".to_string()];
    let diagnostics = [std::f64::consts::PI, f64::NAN];
    let mut log = LogWriter::new(std::io::sink(), n, &names).unwrap();
    let sea = flotilla::plant::Environment::default();
    let row = |log: &mut LogWriter<std::io::Sink>| {
        let (w, d) = (&wrenches, &diagnostics);
        log.row(&s, &r, w, w, &saturated, d, &sea, &[]).unwrap()
    };
    row(&mut log);
    let before = allocations();
    for _ in 0..1000 {
        row(&mut log);
    }
    let during = allocations() - before;
    log.finish().unwrap();
    assert_eq!(during, 0, "{during} allocations in 1000 log rows");
}

#[test]
fn keeping_six_hulls_apart_does_not_allocate() {
    // six stern-hitched vehicles on the standard suite's circle: `geometric`'s clearance check
    // holds a heading on 71 of the log's rows between 2.5 and 10.8 s (the steps counted here)
    let mut w = support::paper_team(6, -0.06);
    w.reference =
        toml::from_str("kind = \"circle\"\ncenter = [0.0, 0.0]\nradius = 0.8\nspeed = 0.06")
            .unwrap();
    let (outside, _) = allocations_over_2000_steps(&w, "geometric", false).expect("2000 steps");
    assert_eq!(
        outside, 0,
        "{outside} allocations outside the plant in 2000 steps"
    );
}

#[test]
fn the_implicit_chain_step_allocates_nothing() {
    use flotilla::chain::{Chain, ChainSpec, Integrator};
    use nalgebra::Vector2;
    let spec = ChainSpec {
        segments: 20,
        length: 0.3,
        mass_per_length: 0.002,
        ea: 100.0,
        damping: 0.002,
        diameter: 0.0015,
        cdn: 1.2,
        cdt: 0.008,
        added_mass_n: 1.0,
    };
    let (a, b) = (Vector2::zeros(), Vector2::new(0.25, 0.0));
    let mut c = Chain::new(spec, a, b, 5).with_integrator(Integrator::Implicit);
    let water = |_: Vector2<f64>| Vector2::new(0.0, 0.02);
    let dt = 1.0 / 240.0;
    // the ends pull apart through the slack into a snap, then hold: every branch runs
    let step = |c: &mut Chain, k: usize| {
        let t = k as f64 * dt;
        let vb = Vector2::new(if t < 1.0 { 0.1 } else { 0.0 }, 0.0);
        let pb = b + vb * t.min(1.0);
        c.step(a, Vector2::zeros(), pb, vb, dt, &water);
    };
    for k in 0..100 {
        step(&mut c, k);
    }
    let before = allocations();
    for k in 100..600 {
        step(&mut c, k);
    }
    assert_eq!(allocations() - before, 0);
    assert!(c.tensions().iter().any(|&t| t > 0.0), "the chain went taut");
}
