//! The `mpc` controller's cost per control tick (issue 14, item 2): criterion times one
//! `update` (linearise, condense, solve the QP) inside a closed loop on the paper tank with its
//! two vehicles and with a team of four (`mpc_tick/N`); then a whole closed-loop run of each
//! prints the median, 99th percentile and worst wall time of a tick's `update` (of one run, and
//! per tick the least of five identical runs: the cost without the host's preemptions), the
//! figure the 60 Hz control rate's 16.7 ms budget is judged by (the target is ≤ 1 ms at N = 2).
//! Run: `cargo bench --bench mpc`.

use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use criterion::{criterion_group, BenchmarkId, Criterion};
use flotilla::control::registry::{self, Registry};
use flotilla::control::{Command, ControlError, Controller, Diagnostics, Observation, PlantInfo};
use flotilla::runner::{PlantKind, Runner};
use flotilla::world::{load_world, Model, VehicleStart, World};

/// The paper tank with `n` copies of its first vehicle at the default cable angles; beyond two
/// the cables at the hull centres (where `mpc` held the four-vehicle tow when the bench was
/// written; it lost it from the sterns until its tension floor was shared over the team, and
/// the scene is kept so that the figures stay comparable).
fn team(n: usize) -> World {
    let mut w = load_world(
        concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/paper_tank.toml").as_ref(),
        &[],
    )
    .expect("bundled world");
    let proto = w.vehicles[0].clone();
    w.vehicles.clear();
    for a in flotilla::control::default_cable_angles(n) {
        let mut v = proto.clone();
        if n > 2 {
            v.cable.vehicle_attach = [0.0, 0.0];
        }
        v.start = VehicleStart::Cable {
            angle: a,
            heading: a,
            slack: 0.0,
        };
        w.vehicles.push(v);
    }
    w
}

/// Wraps the MPC and records the wall time of each `update`.
struct Timed {
    inner: Box<dyn Controller>,
    times: Arc<Mutex<Vec<Duration>>>,
}

impl Controller for Timed {
    fn reset(&mut self, plant: &PlantInfo, seed: u64) -> Result<(), ControlError> {
        self.inner.reset(plant, seed)
    }
    fn update(
        &mut self,
        obs: &Observation,
        cmd: &mut Command,
        diag: &mut Diagnostics,
    ) -> Result<(), ControlError> {
        let t0 = Instant::now();
        let r = self.inner.update(obs, cmd, diag);
        let dt = t0.elapsed();
        self.times.lock().expect("times").push(dt);
        r
    }
}

fn mpc(w: &World) -> Box<dyn Controller> {
    registry::build(&w.controller, Some("mpc")).expect("mpc")
}

/// A runner on the team of `n`, 5 s into its run (past the start's transient).
fn warmed(n: usize) -> (Runner, usize) {
    let w = team(n);
    let model = Model::compile(&w, &Registry::builtin()).expect("team world");
    let mut r = Runner::new(&model, PlantKind::Rapier, mpc(&w)).expect("runner");
    let per_tick = (w.simulation.dt * w.simulation.control_rate)
        .recip()
        .round() as usize;
    for _ in 0..5 * 60 * per_tick {
        r.step();
    }
    (r, per_tick)
}

/// One control period (the MPC's update and the plant's steps until the next tick), timed
/// tick by tick; a run that reaches its end is replaced by a fresh one, untimed.
fn mpc_tick(c: &mut Criterion) {
    let mut g = c.benchmark_group("mpc_tick");
    for n in [2usize, 4] {
        let (mut r, per_tick) = warmed(n);
        g.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
            b.iter_custom(|iters| {
                let mut total = Duration::ZERO;
                for _ in 0..iters {
                    let t0 = Instant::now();
                    let mut going = true;
                    for _ in 0..per_tick {
                        going &= r.step();
                    }
                    total += t0.elapsed();
                    if !going {
                        r = warmed(n).0;
                    }
                }
                total
            })
        });
    }
    g.finish();
}

/// Median, 99th percentile and worst `update` over a whole run of the paper tank's team of n,
/// as measured, and per tick the least of `REPS` runs: the runs are bit-identical, so a tick
/// does the same work in each and its least time is its cost without the host's preemptions
/// (on a shared 2-core machine those, not the QP, set the raw worst tick).
fn worst_ticks() {
    const REPS: usize = 5;
    println!("mpc per-tick update wall time over a whole run (Rapier plant, 60 Hz):");
    for n in [2usize, 4] {
        let w = team(n);
        let model = Model::compile(&w, &Registry::builtin()).expect("team world");
        let mut least: Vec<Duration> = Vec::new();
        let mut raw: Vec<Duration> = Vec::new();
        for rep in 0..REPS {
            let times = Arc::new(Mutex::new(Vec::with_capacity(4096)));
            let timed = Timed {
                inner: mpc(&w),
                times: times.clone(),
            };
            let mut r = Runner::new(&model, PlantKind::Rapier, Box::new(timed)).expect("runner");
            while r.step() {}
            let times = times.lock().expect("times").clone();
            if rep == 0 {
                least = times.clone();
                raw = times;
            } else {
                assert_eq!(times.len(), least.len(), "identical runs");
                for (l, t) in least.iter_mut().zip(&times) {
                    *l = (*l).min(*t);
                }
            }
        }
        let worst_at = (0..least.len()).max_by_key(|&i| least[i]).unwrap_or(0);
        let report = |what: &str, mut t: Vec<Duration>| {
            t.sort();
            let q = |f: f64| t[((t.len() - 1) as f64 * f) as usize].as_secs_f64() * 1e3;
            println!(
                "  N = {n}, {what}: {} ticks, median {:.3} ms, p99 {:.3} ms, worst {:.3} ms",
                t.len(),
                q(0.5),
                q(0.99),
                q(1.0)
            );
        };
        report("one run", raw);
        report(
            &format!("least of {REPS} runs per tick (worst at tick {worst_at})"),
            least,
        );
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10).warm_up_time(Duration::from_millis(500)).measurement_time(Duration::from_secs(3));
    targets = mpc_tick
}

fn main() {
    benches();
    Criterion::default().configure_from_args().final_summary();
    worst_ticks();
}
