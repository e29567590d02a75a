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

pub fn compare(reg: &Registry, a: Args) -> Result<(), CliError> {
    let model = load(reg, &a.world, &a.set)?;
    let w = model.world();
    let names: Vec<String> = if a.controllers.is_empty() {
        reg.entries().iter().map(|e| e.name.to_string()).collect()
    } else {
        a.controllers
    };
    if let Some(bad) = names.iter().find(|n| reg.find(n).is_none()) {
        return Err(CliError::Bad(format!(
            "unknown controller `{bad}` (known: {})",
            reg.names()
        )));
    }
    if a.seeds == 0 {
        return Err(CliError::Bad("--seeds must be ≥ 1".into()));
    }
    let seed_list: Vec<u64> = (0..a.seeds)
        .map(|k| w.simulation.seed.wrapping_add(k))
        .collect();
    let dir = a
        .out
        .unwrap_or_else(|| PathBuf::from("runs").join(format!("{}-compare", w.name)));
    let runs = crate::compare::run_all_with(&model, reg, &names, &seed_list, a.replay);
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
