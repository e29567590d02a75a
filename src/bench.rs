//! Step-rate measurement (`flotilla bench`), the way MuJoCo's `testspeed` does it: the full loop
//! (plant, drag, thrusters, sensing, controller, metrics; no CSV log) warmed up to a taut state
//! and timed in five batches (median, slowest, fastest), its split into physics, hydrodynamics
//! and thrusters, controller and metrics, and in the same run the same scene stepped through bare
//! Rapier (same bodies and joints, and the very wrenches the full loop applied, replayed; nothing
//! else). Each row says whether the timed scene was a valid tow (tracking, slack, collisions).
//! Also Monte-Carlo throughput of short episodes at one thread and at all cores. Figures are
//! measurements, never asserted.

use std::time::{Duration, Instant};

use rayon::prelude::*;
use serde::Serialize;

use crate::control::default_cable_angles;
use crate::control::registry::Registry;
use crate::control::Wrench;
use crate::metrics::{Metrics, Termination};
use crate::physics::RapierPlant;
use crate::runner::Episode;
use crate::trajectory::ReferenceSpec;
use crate::world::{hull_aabb, Model, Pose2, VehicleStart, World};

/// Clearance between neighbouring hulls in the star's formation (m): ~2.5 hull widths of the
/// paper tank's mASV, room for the formation's transients.
pub const CLEARANCE: f64 = 0.1;

/// Why a benchmark star could not be built from the base world.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct StarError(pub String);

/// The benchmark star: `base`'s first vehicle replicated `n` times on one fan ahead of the load,
/// at the cable angles every bundled controller holds by default (±30° for two, ±35° for more,
/// evenly spaced), on cables long enough that neighbouring hulls pointing along their cables
/// clear each other by [`CLEARANCE`]; the load's mass, inertia and drag scaled by n/2 so that
/// each vehicle's share of the tow is the paper tank's. Validated like any world.
pub fn star_world(base: &World, n: usize) -> Result<World, StarError> {
    let w = star_spec(base, n).map_err(StarError)?;
    match crate::world::validate(&w).as_slice() {
        [] => Ok(w),
        problems => Err(StarError(format!(
            "the star of {n} is not a valid world: {problems:?}"
        ))),
    }
}

/// The star's cable length for `n` vehicles of hull width `width` whose cables are at least
/// `min_length` long: neighbours' sterns (the hull corners nearest each other when the hulls
/// point along their cables) `CLEARANCE` apart.
pub fn star_cable_length(n: usize, width: f64, min_length: f64) -> f64 {
    let angles: Vec<f64> = default_cable_angles(n).collect();
    let spacing = angles
        .windows(2)
        .map(|w| (w[0] - w[1]).abs())
        .fold(f64::INFINITY, f64::min);
    if spacing.is_finite() {
        min_length.max((CLEARANCE + width) / (2.0 * (spacing / 2.0).sin()))
    } else {
        min_length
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
    let aabb = hull_aabb(&proto.hull, &Pose2::default());
    let length = star_cable_length(n, aabb[3] - aabb[1], proto.cable.length);
    let scale = n as f64 / 2.0;
    w.load.mass *= scale;
    w.load.inertia *= scale;
    let d = &mut w.load.drag;
    for c in [
        &mut d.xu, &mut d.xuu, &mut d.yv, &mut d.yvv, &mut d.nr, &mut d.nrr,
    ] {
        *c *= scale;
    }
    w.vehicles = default_cable_angles(n)
        .map(|a| {
            let mut v = proto.clone();
            v.cable.length = length;
            v.start = VehicleStart::Cable {
                angle: a,
                heading: a,
                slack: 0.0,
            };
            v
        })
        .collect();
    let duration = w.simulation.duration;
    fit_tank(&mut w, duration, length + 0.5);
    Ok(w)
}

/// `w` with its line reference starting so that a run of `duration` ends as far past the tank's
/// centre as it started before it, and its tank grown to hold the tow (the load, and the fan
/// of cables of `reach` ahead of it) all the way, with 1 m to spare.
fn fit_tank(w: &mut World, duration: f64, reach: f64) {
    if let ReferenceSpec::Line {
        start,
        heading,
        speed,
    } = &mut w.reference
    {
        let travel = *speed * duration;
        let (s, c) = heading.sin_cos();
        *start = [-c * travel / 2.0, -s * travel / 2.0];
        let need = travel + 2.0 * (reach + 1.0);
        w.tank.size = [w.tank.size[0].max(need), w.tank.size[1].max(need)];
    }
}

/// The split of one step (µs).
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Split {
    pub physics: f64,
    pub hydro: f64,
    pub controller: f64,
    pub metrics: f64,
}

/// Timed batches per N: the rates are their median, with the slowest and fastest beside it, so
/// that one cold or disturbed batch cannot make the figure.
pub const BATCHES: usize = 5;

/// Whether the tow was a tow (a benchmark of a failing scene times the wrong thing): settled
/// tracking RMS below 2 cm, cables slack less than 5 % of the settled time, no collision, run
/// completed.
#[derive(Debug, Clone, Serialize)]
pub struct TowCheck {
    pub tracking_rms_settled_m: f64,
    pub slack_fraction_settled: f64,
    pub collisions: u64,
    pub min_separation_m: f64,
    pub termination: String,
    pub holds: bool,
}

impl TowCheck {
    pub fn of(m: &Metrics) -> Self {
        TowCheck {
            tracking_rms_settled_m: m.tracking_rms_settled_m,
            slack_fraction_settled: m.slack_fraction_settled,
            collisions: m.collisions,
            min_separation_m: m.min_separation_m,
            termination: m.termination.as_str().to_string(),
            holds: m.termination == Termination::Completed
                && m.tracking_rms_settled_m < 0.02
                && m.slack_fraction_settled < 0.05
                && m.collisions == 0,
        }
    }
}

/// One row of the table.
#[derive(Debug, Clone, Serialize)]
pub struct BenchResult {
    pub vehicles: usize,
    pub cable_length_m: f64,
    pub steps: usize,
    /// Median over the batches, then the slowest and the fastest batch.
    pub steps_per_s: f64,
    pub steps_per_s_min: f64,
    pub steps_per_s_max: f64,
    pub us_per_step: f64,
    pub real_time_factor: f64,
    pub bare_rapier_steps_per_s: f64,
    /// Median over the batches of full-loop time / bare time of the same batch.
    pub overhead_ratio: f64,
    pub split_us: Split,
    pub tow: TowCheck,
}

fn per_step(d: Duration, steps: usize) -> f64 {
    d.as_secs_f64() * 1e6 / steps.max(1) as f64
}

/// Median, min and max of a few rates.
fn spread(mut xs: [f64; BATCHES]) -> (f64, f64, f64) {
    xs.sort_by(f64::total_cmp);
    (xs[BATCHES / 2], xs[0], xs[BATCHES - 1])
}

/// Measures the star of `n` vehicles with `controller` (from `registry`) over `steps` steps,
/// timed in [`BATCHES`] batches.
pub fn measure(
    base: &World,
    n: usize,
    steps: usize,
    controller: &str,
    registry: &Registry,
) -> Result<BenchResult, String> {
    let dt = base.simulation.dt;
    let warm = (2.0 / dt) as usize;
    let batch = steps.div_ceil(BATCHES);
    let steps = batch * BATCHES;
    // the run's length first: the star fits its tank and line to it
    let mut timed = base.clone();
    let duration = (warm + 2 * steps + 10) as f64 * dt;
    timed.simulation.duration = duration;
    // a short bench (few --steps) would end before the world's settle time: its settled
    // window starts halfway through instead
    if timed.simulation.settle_time >= duration {
        timed.simulation.settle_time = duration / 2.0;
    }
    let mut w = star_spec(&timed, n)?;
    w.controller.kind = controller.to_string();
    let model = Model::compile(&w, registry).map_err(|e| {
        let rules: Vec<String> = e
            .problems
            .iter()
            .map(|p| format!("{}: {}", p.field, p.rule))
            .collect();
        format!(
            "the bench's star of {n} (from {}, run for {duration:.3} s to time {steps} steps) \
             is not a valid world: {}",
            e.file,
            rules.join("; ")
        )
    })?;
    let mut r = Episode::of(&model)
        .runner(&model, registry)
        .map_err(|e| e.to_string())?;
    // the applied wrenches are recorded so the bare scene gets exactly the same forces
    // the bare plant replays the very wrenches the full loop applied, batch by batch right after
    // it, so both see the same machine (a slow spell of the host hits both, not the ratio)
    let mut bare = RapierPlant::new(&model);
    let nn = n.max(1);
    let mut record: Vec<Wrench> = Vec::with_capacity(warm.max(batch) * nn);
    for _ in 0..warm {
        r.step();
        record.extend_from_slice(r.applied());
    }
    for cmd in record.chunks_exact(nn) {
        bare.step_bare(cmd);
    }
    let (mut rates, mut bare_rates, mut ratios) = ([0.0; BATCHES], [0.0; BATCHES], [0.0; BATCHES]);
    let mut done = 0;
    for k in 0..BATCHES {
        record.clear();
        let t = Instant::now();
        let mut m = 0;
        while m < batch && r.step() {
            record.extend_from_slice(r.applied()); // within capacity: no allocation
            m += 1;
        }
        let full = t.elapsed().as_secs_f64().max(1e-12);
        let t = Instant::now();
        for cmd in record.chunks_exact(nn) {
            bare.step_bare(cmd);
        }
        let bare_t = t.elapsed().as_secs_f64().max(1e-12);
        rates[k] = m as f64 / full;
        bare_rates[k] = m as f64 / bare_t;
        ratios[k] = full / bare_t;
        done += m;
    }
    // a second run of steps with the per-part timers on (they cost a little, so not in the rate)
    r.set_profiling(true);
    let mut prof = 0;
    while prof < steps && r.step() {
        prof += 1;
    }
    let tm = r.timings().unwrap_or_default();
    // to the end of the episode, so the tow is judged on its settled part
    while r.step() {}
    let tow = TowCheck::of(&r.finish(0.0));

    let (rate, lo, hi) = spread(rates);
    let (bare_rate, _, _) = spread(bare_rates);
    let (overhead, _, _) = spread(ratios);
    let us = 1e6 / rate;
    Ok(BenchResult {
        vehicles: n,
        cable_length_m: w.vehicles.first().map_or(0.0, |v| v.cable.length),
        steps: done,
        steps_per_s: rate,
        steps_per_s_min: lo,
        steps_per_s_max: hi,
        us_per_step: us,
        real_time_factor: dt * rate,
        bare_rapier_steps_per_s: bare_rate,
        overhead_ratio: overhead,
        split_us: Split {
            physics: per_step(tm.physics, prof),
            hydro: per_step(tm.hydro, prof),
            controller: per_step(tm.controller, prof),
            metrics: per_step(tm.metrics, prof),
        },
        tow,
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
