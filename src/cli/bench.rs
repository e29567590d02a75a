//! `flotilla bench`: step rates of the star scene per N and Monte-Carlo throughput.

use std::path::PathBuf;

use serde_json::json;

use super::{load, out, worlds_dir, CliError};
use crate::control::registry::Registry;

#[derive(clap::Args)]
pub struct Args {
    /// Vehicle counts of the star scene (comma-separated).
    #[arg(long, value_delimiter = ',', default_value = "1,2,4,8,16,32,64,128")]
    vehicles: Vec<usize>,
    /// Timed steps per N.
    #[arg(long, default_value_t = 20000)]
    steps: usize,
    /// Controller of the full loop [default: the world's, formation_pd in bench_star.toml].
    #[arg(long)]
    controller: Option<String>,
    /// The scene's world file (one template vehicle).
    #[arg(long, default_value = "worlds/bench_star.toml")]
    world: PathBuf,
    /// Override a field of the scene's world (as `run --set`; repeatable), e.g.
    /// `--set vehicles.0.cable.model.integrator="implicit"`.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// Episodes for the Monte-Carlo throughput (0 skips it).
    #[arg(long, default_value_t = 16)]
    mc_runs: usize,
    /// Print the figures as JSON.
    #[arg(long)]
    json: bool,
}

/// The Monte-Carlo episodes: the paper tank cut to 5 s (settled after 1 s).
const MC_EPISODE: [&str; 2] = ["simulation.duration=5.0", "simulation.settle_time=1.0"];

/// Vehicles of one star scene (the default list goes to 128).
const MAX_VEHICLES: usize = 1024;
/// Timed steps per N (default 20 000).
const MAX_STEPS: usize = 1_000_000;
/// Vehicle-steps per N: they bound the time of an N (full loop, profiled run and bare replay;
/// one batch of applied wrenches is recorded for the replay).
const MAX_VEHICLE_STEPS: usize = 10_000_000;
/// Monte-Carlo episodes (5 s each, run twice: on one thread and on all).
const MAX_MC_RUNS: usize = 10_000;

/// Refuses sizes that would not fit in memory or time, before anything is built.
fn check_size(a: &Args) -> Result<(), CliError> {
    if a.steps == 0 || a.vehicles.is_empty() || a.vehicles.contains(&0) {
        return Err(CliError::Bad(
            "--steps and every --vehicles count must be ≥ 1".into(),
        ));
    }
    let n = a.vehicles.iter().copied().max().unwrap_or(1);
    let bad = |m: String| Err(CliError::Bad(m));
    if n > MAX_VEHICLES {
        return bad(format!(
            "--vehicles {n} is more than the limit of {MAX_VEHICLES}"
        ));
    }
    if a.steps > MAX_STEPS {
        return bad(format!(
            "--steps {} is more than the limit of {MAX_STEPS}",
            a.steps
        ));
    }
    if a.steps * n > MAX_VEHICLE_STEPS {
        return bad(format!(
            "--steps {} × --vehicles {n} = {} vehicle-steps, more than the limit of \
             {MAX_VEHICLE_STEPS} (the applied wrenches are recorded); use fewer steps for large N",
            a.steps,
            a.steps * n
        ));
    }
    if a.mc_runs > MAX_MC_RUNS {
        return bad(format!(
            "--mc-runs {} is more than the limit of {MAX_MC_RUNS}",
            a.mc_runs
        ));
    }
    Ok(())
}

pub fn bench(reg: &Registry, a: Args) -> Result<(), CliError> {
    let base = load(reg, &a.world, &a.set)?;
    let controller = a
        .controller
        .clone()
        .unwrap_or_else(|| base.world().controller.kind.clone());
    let controller = controller.as_str();
    if reg.find(controller).is_none() {
        return Err(CliError::Bad(format!("unknown controller `{controller}`")));
    }
    check_size(&a)?;
    let w = base.world();
    let mut rows = Vec::new();
    if !a.json {
        out!(
            "{:>4} {:>9} {:>15} {:>8} {:>6} {:>10} {:>8} | split µs/step: {:>7} {:>6} {:>6} {:>6} | tow: {:>7} {:>6} {:>4} {:>7}",
            "N",
            "steps/s",
            "(min–max)",
            "µs/step",
            "RTF",
            "bare st/s",
            "overhead",
            "physics",
            "hydro",
            "ctrl",
            "metr",
            "rms mm",
            "slack",
            "coll",
            "sep mm"
        );
    }
    for &n in &a.vehicles {
        let r = crate::bench::measure(w, n, a.steps, controller, reg)
            .map_err(|m| CliError::Bad(format!("N = {n}: {m}")))?;
        if !a.json {
            let t = &r.tow;
            out!(
                "{:>4} {:>9.0} {:>15} {:>8.2} {:>6.0} {:>10.0} {:>7.2}× | {:>21.2} {:>6.2} {:>6.2} {:>6.2} | {:>12.2} {:>5.1}% {:>4} {:>7.0}{}",
                r.vehicles,
                r.steps_per_s,
                format!("({:.0}–{:.0})", r.steps_per_s_min, r.steps_per_s_max),
                r.us_per_step,
                r.real_time_factor,
                r.bare_rapier_steps_per_s,
                r.overhead_ratio,
                r.split_us.physics,
                r.split_us.hydro,
                r.split_us.controller,
                r.split_us.metrics,
                t.tracking_rms_settled_m * 1e3,
                t.slack_fraction_settled * 100.0,
                t.collisions,
                t.min_separation_m * 1e3,
                if t.holds {
                    String::new()
                } else {
                    format!("  NOT A VALID TOW ({})", t.termination)
                }
            );
        }
        rows.push(r);
    }
    let (slope, icpt) = crate::bench::linear_fit(&rows);
    let mc = if a.mc_runs > 0 {
        let episode: Vec<String> = MC_EPISODE.iter().map(|s| s.to_string()).collect();
        let pm = load(reg, &worlds_dir().join("paper_tank.toml"), &episode)?;
        let cores = std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1);
        let one = crate::bench::monte_carlo(&pm, reg, a.mc_runs, 1);
        let all = crate::bench::monte_carlo(&pm, reg, a.mc_runs, cores);
        match (one, all) {
            (Ok(x), Ok(y)) => Some((x, y, cores)),
            (Err(e), _) | (_, Err(e)) => {
                return Err(CliError::Io(format!("Monte Carlo: {e}")));
            }
        }
    } else {
        None
    };
    let machine = crate::bench::machine();
    let mc_runs = a.mc_runs;
    if a.json {
        let v = json!({
            "results": rows,
            "machine": machine,
            "dt": w.simulation.dt,
            "substeps": w.simulation.substeps,
            "controller": controller,
            "us_per_vehicle": slope,
            "us_intercept": icpt,
            "monte_carlo": mc.map(|(x, y, c)| json!({
                "episode_s": 5.0, "runs": mc_runs, "runs_per_s_1_thread": x,
                "runs_per_s_all_threads": y, "threads": c, "speedup": y / x })),
        });
        out!("{}", serde_json::to_string_pretty(&v).expect("json"));
    } else {
        let fit = if slope.is_finite() {
            format!("fit: {slope:.3} µs per vehicle + {icpt:.2} µs")
        } else {
            "fit: needs two or more team sizes (--vehicles)".to_string()
        };
        out!("{fit}; dt = {} s, {} substeps, controller {controller}; rates are the median of {} batches", w.simulation.dt, w.simulation.substeps, crate::bench::BATCHES);
        out!("tow: settled tracking RMS, settled slack fraction, collisions, smallest hull gap (a valid tow: < 20 mm, < 5 %, 0)");
        if let Some((x, y, c)) = mc {
            out!("Monte Carlo (paper tank, 5 s episodes, {mc_runs} runs): {x:.1} runs/s on 1 thread, {y:.1} on {c} ({:.2}×)", y / x);
        }
        out!("machine: {machine}");
    }
    Ok(())
}
