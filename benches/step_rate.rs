//! Criterion step rates of the bundled benchmark scene (worlds/bench_star.toml): a star of N
//! vehicles on one load for N = 1…128, and N independent vehicle–load pairs (N one-vehicle
//! worlds stepped together), each with the geometric controller, a baseline (formation_pd) and
//! no controller, warmed up to a taut state and timed per step (`Throughput::Elements(1)`).
//! Run: `cargo bench --bench step_rate`; the same figures per N come from `flotilla bench`.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use flotilla::bench::star_world;
use flotilla::control::registry;
use flotilla::control::{Command, ControlError, Controller, Diagnostics, Observation, PlantInfo};
use flotilla::runner::{PlantKind, Runner};
use flotilla::world::{load_world, Model, World};

/// No controller: zero commands.
struct Idle;
impl Controller for Idle {
    fn reset(&mut self, _: &PlantInfo, _: u64) -> Result<(), ControlError> {
        Ok(())
    }
    fn update(
        &mut self,
        _: &Observation,
        c: &mut Command,
        _: &mut Diagnostics,
    ) -> Result<(), ControlError> {
        c.vehicles.iter_mut().for_each(|w| *w = Default::default());
        Ok(())
    }
}

fn runner(w: &World, controller: &str) -> Runner {
    let mut w = w.clone();
    w.simulation.duration = 1e6; // never ends inside a benchmark
    let ctrl: Box<dyn Controller> = match controller {
        "none" => Box::new(Idle),
        name => registry::build(&w.controller, Some(name)).expect("controller"),
    };
    let model = Model::compile(&w, &registry::Registry::builtin()).expect("bench world");
    let mut r = Runner::new(&model, PlantKind::Rapier, ctrl).expect("runner");
    for _ in 0..480 {
        r.step(); // 2 s: cables taut, controller settled
    }
    r
}

fn bench(c: &mut Criterion) {
    let base = load_world(
        concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/bench_star.toml").as_ref(),
        &[],
    )
    .expect("bundled bench world");
    for controller in ["geometric", "formation_pd", "none"] {
        let mut g = c.benchmark_group(format!("star/{controller}"));
        g.throughput(Throughput::Elements(1));
        for n in [1usize, 2, 4, 8, 16, 32, 64, 128] {
            let w = star_world(&base, n).expect("star");
            let mut r = runner(&w, controller);
            g.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
                b.iter(|| r.step())
            });
        }
        g.finish();
        let mut g = c.benchmark_group(format!("pairs/{controller}"));
        g.throughput(Throughput::Elements(1));
        let one = star_world(&base, 1).expect("pair");
        for n in [1usize, 2, 4, 8, 16, 32, 64, 128] {
            let mut rs: Vec<Runner> = (0..n).map(|_| runner(&one, controller)).collect();
            g.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
                b.iter(|| {
                    rs.iter_mut().for_each(|r| {
                        r.step();
                    })
                })
            });
        }
        g.finish();
    }
}

/// One `update` of a controller on a taut star of N (the issue's < 2 µs at N = 8 target).
fn controller_update(c: &mut Criterion) {
    let base = load_world(
        concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/bench_star.toml").as_ref(),
        &[],
    )
    .expect("bundled bench world");
    let mut g = c.benchmark_group("controller_update");
    for n in [2usize, 8, 32] {
        let w = star_world(&base, n).expect("star");
        let r = runner(&w, "geometric");
        let s = r.plant().state();
        let meas = |b: &flotilla::plant::BodyState| flotilla::control::BodyMeasurement {
            position: b.position,
            heading: b.heading,
            velocity: b.velocity,
            yaw_rate: b.yaw_rate,
            stamp: s.t,
        };
        let obs = Observation {
            t: s.t,
            load: Some(meas(&s.load)),
            vehicles: s.vehicles.iter().map(|v| Some(meas(v))).collect(),
            cables: vec![Default::default(); n],
            reference: w.reference.sample(s.t),
            last_applied: vec![Default::default(); n],
        };
        for name in ["geometric", "formation_pd"] {
            let mut ctrl = registry::build(&w.controller, Some(name)).expect("controller");
            ctrl.reset(&PlantInfo::from_world(&w), 1).expect("reset");
            let mut cmd = Command {
                vehicles: vec![Default::default(); n],
            };
            let mut diag = Diagnostics::default();
            g.bench_with_input(BenchmarkId::new(name, n), &n, |b, _| {
                b.iter(|| ctrl.update(&obs, &mut cmd, &mut diag).expect("update"))
            });
        }
    }
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20).warm_up_time(std::time::Duration::from_millis(500)).measurement_time(std::time::Duration::from_secs(2));
    targets = controller_update, bench
}
criterion_main!(benches);
