//! `flotilla plot` and `flotilla replay`: figures and replays of existing run directories.

use std::path::PathBuf;

use super::{out, CliError};

#[derive(clap::Args)]
pub struct ReplayArgs {
    /// Directories written by `flotilla run` (holding log.csv and manifest.json).
    #[arg(required = true)]
    run_dirs: Vec<PathBuf>,
    /// Output file (default: RUN_DIR/replay.html for one run, ./replay.html for several).
    #[arg(long)]
    out: Option<PathBuf>,
}

#[derive(clap::Args)]
pub struct PlotArgs {
    /// A directory written by `flotilla run` (holding log.csv).
    run_dir: PathBuf,
}

pub fn plot(a: PlotArgs) -> Result<(), CliError> {
    let log = a.run_dir.join("log.csv");
    if !log.is_file() {
        return Err(CliError::Bad(format!(
            "{}: no log.csv (not a run directory?)",
            a.run_dir.display()
        )));
    }
    let files = crate::report::fig2::write_fig2(&log, &a.run_dir).map_err(|e| match e {
        e if e.is_write() => CliError::Io(e.to_string()),
        e => CliError::Bad(format!("{}: {e}", log.display())),
    })?;
    for f in files {
        out!("wrote {}", f.display());
    }
    Ok(())
}

pub fn replay(a: ReplayArgs) -> Result<(), CliError> {
    for d in &a.run_dirs {
        // a killed run leaves its log (cut at a line end) but no metrics: replayed, and said
        if d.join("log.csv").is_file() && !d.join("metrics.json").exists() {
            eprintln!(
                "warning: {}: no metrics.json, the run did not finish (killed?): replaying the \
                 part it logged",
                d.display()
            );
        }
    }
    let (path, n) =
        crate::report::replay::replay_run_dirs(&a.run_dirs, a.out).map_err(|e| match e {
            e if e.is_write() => CliError::Io(format!("replay: {e}")),
            e => CliError::Bad(format!("replay: {e}")),
        })?;
    out!("wrote {} ({} kB)", path.display(), n.div_ceil(1000));
    Ok(())
}
