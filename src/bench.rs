//! Step-rate measurement (`flotilla bench`), the way MuJoCo's `testspeed` does it: the full loop
//! (plant, drag, thrusters, sensing, controller, metrics; no CSV log) warmed up to a taut state
//! and timed over a batch of steps, its split into physics, hydrodynamics + thrusters,
//! controller and metrics, and in the same run the same scene stepped through bare Rapier (same
//! bodies and joints, and the very wrenches the full loop applied, replayed; nothing else). Also Monte-Carlo throughput of short episodes at one
//! thread and at all cores. Figures are measurements, never asserted.

use std::time::{Duration, Instant};

use rayon::prelude::*;
use serde::Serialize;

use crate::control::registry::Registry;
use crate::control::Wrench;
use crate::physics::RapierPlant;
use crate::runner::Episode;
use crate::world::{Model, VehicleStart, World};

/// Vehicles per ring of the star and the angle between neighbours on a ring.
const PER_RING: usize = 16;
const SPACING_DEG: f64 = 10.7;

/// The benchmark star: `base`'s first vehicle replicated `n` times on rings ahead of the load
/// (ring k has cable length L + 0.15 k, its vehicles fanned over at least ±30°), validated like
/// any world.
pub fn star_world(base: &World, n: usize) -> Result<World, String> {
    let w = star_spec(base, n)?;
    match crate::world::validate(&w).as_slice() {
        [] => Ok(w),
        problems => Err(format!(
            "the star of {n} is not a valid world: {problems:?}"
        )),
    }
}

/// The star's spec, not yet checked.
fn star_spec(base: &World, n: usize) -> Result<World, String> {
    let proto = base
        .vehicles
        .first()
        .cloned()
        .ok_or("the bench world needs one template vehicle")?;
    let mut w = base.clone();
    w.vehicles.clear();
    for ring in 0..n.div_ceil(PER_RING) {
        let here = (n - ring * PER_RING).min(PER_RING);
        // at least the paper's 60° fan (cables far from parallel), neighbours ≥ 10.7° apart
        let spacing = if here > 1 {
            SPACING_DEG.max(60.0 / (here as f64 - 1.0))
        } else {
            0.0
        };
        for k in 0..here {
            let a = (spacing * (k as f64 - (here as f64 - 1.0) / 2.0)).to_radians();
            let mut v = proto.clone();
            v.cable.length = proto.cable.length + 0.15 * ring as f64;
            v.start = VehicleStart::Cable {
                angle: a,
                heading: a,
                slack: 0.0,
            };
            w.vehicles.push(v);
        }
    }
    Ok(w)
}

/// The split of one step (µs).
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Split {
    pub physics: f64,
    pub hydro: f64,
    pub controller: f64,
    pub metrics: f64,
}

/// One row of the table.
#[derive(Debug, Clone, Serialize)]
pub struct BenchResult {
    pub vehicles: usize,
    pub steps: usize,
    pub steps_per_s: f64,
    pub us_per_step: f64,
    pub real_time_factor: f64,
    pub bare_rapier_steps_per_s: f64,
    pub overhead_ratio: f64,
    pub split_us: Split,
    pub termination: String,
}

fn per_step(d: Duration, steps: usize) -> f64 {
    d.as_secs_f64() * 1e6 / steps.max(1) as f64
}

/// Measures the star of `n` vehicles with `controller` (from `registry`) over `steps` steps.
pub fn measure(
    base: &World,
    n: usize,
    steps: usize,
    controller: &str,
    registry: &Registry,
) -> Result<BenchResult, String> {
    let mut w = star_spec(base, n)?;
    let dt = w.simulation.dt;
    let warm = (2.0 / dt) as usize;
    w.simulation.duration = (warm + 2 * steps + 10) as f64 * dt;
    w.controller.kind = controller.to_string();
    let model = Model::compile(&w, registry)
        .map_err(|e| format!("the star of {n} is not a valid world: {e:?}"))?;
    let mut r = Episode::of(&model)
        .runner(&model, registry)
        .map_err(|e| e.to_string())?;
    // the applied wrenches are recorded so the bare scene gets exactly the same forces
    let mut record: Vec<Wrench> = Vec::with_capacity((warm + steps) * n);
    for _ in 0..warm {
        r.step();
        record.extend_from_slice(r.applied());
    }
    let t = Instant::now();
    let mut done = 0;
    while done < steps && r.step() {
        record.extend_from_slice(r.applied()); // within capacity: no allocation
        done += 1;
    }
    let full = t.elapsed();
    // a second batch with the per-part timers on (they cost a little, so not in the rate)
    r.set_profiling(true);
    let mut prof = 0;
    while prof < steps && r.step() {
        prof += 1;
    }
    let tm = r.timings().unwrap_or_default();
    let termination = r.finish(0.0).termination.as_str().to_string();

    let mut bare = RapierPlant::new(&model);
    let (warm_cmds, timed_cmds) = record.split_at(warm * n);
    for cmd in warm_cmds.chunks_exact(n.max(1)) {
        bare.step_bare(cmd);
    }
    let t = Instant::now();
    for cmd in timed_cmds.chunks_exact(n.max(1)) {
        bare.step_bare(cmd);
    }
    let bare_t = t.elapsed();
    let bare_steps = timed_cmds.len() / n.max(1);

    let us = per_step(full, done);
    let bare_us = per_step(bare_t, bare_steps);
    Ok(BenchResult {
        vehicles: n,
        steps: done,
        steps_per_s: 1e6 / us,
        us_per_step: us,
        real_time_factor: dt * 1e6 / us,
        bare_rapier_steps_per_s: 1e6 / bare_us,
        overhead_ratio: us / bare_us,
        split_us: Split {
            physics: per_step(tm.physics, prof),
            hydro: per_step(tm.hydro, prof),
            controller: per_step(tm.controller, prof),
            metrics: per_step(tm.metrics, prof),
        },
        termination,
    })
}

/// Monte-Carlo throughput (runs/s) of `runs` episodes of `model` (seeds counted up from its
/// own) on `threads` threads.
pub fn monte_carlo(
    model: &Model,
    registry: &Registry,
    runs: usize,
    threads: usize,
) -> Result<f64, String> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| e.to_string())?;
    let t = Instant::now();
    pool.install(|| {
        (0..runs).into_par_iter().try_for_each(|k| {
            let mut ep = Episode::of(model);
            ep.seed = ep.seed.wrapping_add(k as u64);
            ep.runner(model, registry)
                .map_err(|e| e.to_string())?
                .run(None::<std::io::Sink>)
                .map(|_| ())
                .map_err(|e| e.to_string())
        })
    })?;
    Ok(runs as f64 / t.elapsed().as_secs_f64())
}

/// A one-line description of this machine.
pub fn machine() -> String {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|m| m.trim().to_string())
        })
        .unwrap_or_else(|| "unknown cpu".into());
    let cores = std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1);
    format!("{cpu}, {cores} cores")
}

/// Least-squares slope of µs/step against N (µs per vehicle) and intercept.
pub fn linear_fit(rows: &[BenchResult]) -> (f64, f64) {
    let n = rows.len() as f64;
    if rows.len() < 2 {
        return (f64::NAN, f64::NAN);
    }
    let (sx, sy) = rows.iter().fold((0.0, 0.0), |(a, b), r| {
        (a + r.vehicles as f64, b + r.us_per_step)
    });
    let (mx, my) = (sx / n, sy / n);
    let (mut sxy, mut sxx) = (0.0, 0.0);
    for r in rows {
        let dx = r.vehicles as f64 - mx;
        sxy += dx * (r.us_per_step - my);
        sxx += dx * dx;
    }
    let slope = sxy / sxx;
    (slope, my - slope * mx)
}
