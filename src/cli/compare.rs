//! `flotilla compare`: every chosen controller on one world and the same seeds.

use std::path::PathBuf;

use super::{load, out, CliError};
use crate::control::registry::Registry;
use crate::metrics::Termination;

#[derive(clap::Args)]
pub struct Args {
    world: PathBuf,
    /// Comma-separated controller names (default: every registered controller).
    #[arg(long, value_delimiter = ',')]
    controllers: Vec<String>,
    /// Number of seeds, counted up from the world's seed.
    #[arg(long, default_value_t = 1)]
    seeds: u64,
    /// Output directory (default: runs/<world>-compare/).
    #[arg(long)]
    out: Option<PathBuf>,
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// Also write replay.html: the first seed of every controller, overlaid.
    #[arg(long)]
    replay: bool,
}

/// Runs of one comparison (seeds × controllers): they run at once and every one is kept in memory
/// until the figures are drawn; `flotilla sweep` streams any number to results.csv.
const MAX_RUNS: u64 = 1000;
/// Log-rate frames kept over all runs (the load's path and error, 32 bytes a frame: 640 MB).
const MAX_FRAMES: u64 = 20_000_000;
/// The largest seed: a TOML integer, as world files and `run --seed` require.
const MAX_SEED: u64 = i64::MAX as u64;

/// Refuses a comparison too large to hold, or whose seeds leave the world files' range.
fn check_size(seeds: u64, controllers: usize, first: u64, rows: usize) -> Result<(), CliError> {
    if seeds == 0 {
        return Err(CliError::Bad("--seeds must be ≥ 1".into()));
    }
    if first
        .checked_add(seeds - 1)
        .is_none_or(|last| last > MAX_SEED)
    {
        return Err(CliError::Bad(format!(
            "--seeds {seeds} counts from the world's seed {first} past 2^63 − 1 (seeds are TOML \
             integers, as in world files and `run --seed`)"
        )));
    }
    let runs = seeds.saturating_mul(controllers as u64);
    if runs > MAX_RUNS {
        return Err(CliError::Bad(format!(
            "--seeds {seeds} × {controllers} controllers = {runs} runs, more than compare's limit \
             of {MAX_RUNS} (it keeps every run in memory); use `flotilla sweep` for more"
        )));
    }
    let frames = runs.saturating_mul(rows as u64);
    if frames > MAX_FRAMES {
        return Err(CliError::Bad(format!(
            "{runs} runs × {rows} log rows = {frames} frames kept in memory, more than compare's \
             limit of {MAX_FRAMES}; lower simulation.log_rate or use `flotilla sweep`"
        )));
    }
    Ok(())
}

pub fn compare(reg: &Registry, a: Args) -> Result<(), CliError> {
    let model = load(reg, &a.world, &a.set)?;
    let w = model.world();
    let names: Vec<String> = if a.controllers.is_empty() {
        reg.entries().iter().map(|e| e.name.to_string()).collect()
    } else {
        a.controllers
    };
    crate::compare::check_controllers(&names, reg)
        .map_err(|e| CliError::Bad(format!("--controllers: {e}")))?;
    check_size(
        a.seeds,
        names.len(),
        w.simulation.seed,
        model.steps() / model.log_every(),
    )?;
    let seed_list: Vec<u64> = (0..a.seeds).map(|k| w.simulation.seed + k).collect();
    let dir = a
        .out
        .unwrap_or_else(|| PathBuf::from("runs").join(format!("{}-compare", w.name)));
    if dir.exists() && !dir.is_dir() {
        // refused before the runs, as `run` and `sweep` refuse it (not after them, as a
        // failure to write)
        return Err(CliError::Bad(format!(
            "{}: not a directory (--out must name a directory, new or existing)",
            dir.display()
        )));
    }
    let interrupt = super::run::interrupt_flag();
    let runs = crate::compare::run_all_with(
        &model,
        reg,
        &names,
        &seed_list,
        a.replay,
        interrupt.as_ref(),
    );
    crate::compare::write_outputs(w, &runs, &names, &dir)
        .map_err(|e| CliError::Io(format!("writing {}: {e}", dir.display())))?;
    out!("{}", crate::compare::summary(&runs, &names));
    for r in runs
        .iter()
        .filter(|r| r.metrics.termination != Termination::Completed)
    {
        out!(
            "{} seed {}: {}: {}",
            r.controller,
            r.seed,
            r.metrics.termination.as_str(),
            r.metrics.termination_detail
        );
    }
    if a.replay {
        let tracks: Vec<_> = names
            .iter()
            .filter_map(|c| runs.iter().find(|r| &r.controller == c))
            .filter_map(|r| r.track.clone())
            .collect();
        let path = dir.join("replay.html");
        let n = crate::report::replay::write_replay(&tracks, &path)
            .map_err(|e| CliError::Io(format!("replay: {e}")))?;
        out!("wrote {} ({} kB)", path.display(), n.div_ceil(1000));
    }
    out!("outputs in {}", dir.display());
    Ok(())
}
