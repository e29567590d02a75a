//! `flotilla sweep`, `flotilla suite` and `flotilla merge`.

use std::path::{Path, PathBuf};

use super::{out, CliError};
use crate::control::registry::Registry;
use crate::sweep::{Outcome, Shard};

#[derive(clap::Args)]
pub struct SweepArgs {
    /// Sweep spec, or for `suite` the suite file (TOML; formats in docs/sweeps.md and `flotilla::sweep`).
    spec: PathBuf,
    /// Worker threads (default: all cores).
    #[arg(long)]
    jobs: Option<usize>,
    /// Run only the run indices i with i % N == K (0-based K), e.g. --shard 0/4.
    #[arg(long, value_name = "K/N")]
    shard: Option<String>,
    /// Output directory (default: runs/<file stem>-sweep/ or -suite/); rerun on it to resume.
    #[arg(long)]
    out: Option<PathBuf>,
}

#[derive(clap::Args)]
pub struct MergeArgs {
    /// Shard output directories (each written by `flotilla sweep --shard`).
    #[arg(required = true)]
    dirs: Vec<PathBuf>,
    /// Output directory (default: the parent of the first directory).
    #[arg(long)]
    out: Option<PathBuf>,
}

pub fn sweep(reg: &Registry, a: SweepArgs) -> Result<(), CliError> {
    start(reg, a, "sweep", crate::sweep::sweep)
}

pub fn suite(reg: &Registry, a: SweepArgs) -> Result<(), CliError> {
    start(reg, a, "suite", crate::sweep::suite)
}

type Execute = fn(
    &Path,
    &Registry,
    &crate::sweep::Options,
    &Path,
) -> Result<Outcome, crate::sweep::SweepError>;

fn start(reg: &Registry, a: SweepArgs, what: &str, execute: Execute) -> Result<(), CliError> {
    let shard = a
        .shard
        .as_deref()
        .map(str::parse::<Shard>)
        .transpose()
        .map_err(CliError::Bad)?;
    crate::sweep::check_jobs(a.jobs).map_err(|e| CliError::Bad(format!("--{e}")))?;
    let out = a.out.unwrap_or_else(|| {
        let stem = a.spec.file_stem().unwrap_or_default().to_string_lossy();
        PathBuf::from("runs").join(format!("{stem}-{what}"))
    });
    let options = crate::sweep::Options {
        jobs: a.jobs,
        shard,
        // SIGINT/SIGTERM: the runs under way stop, the finished rows stay (exit 3)
        interrupt: super::run::interrupt_flag(),
    };
    let o = execute(&a.spec, reg, &options, &out)?;
    print_outcome(&o, &out);
    Ok(())
}

pub fn merge(reg: &Registry, a: MergeArgs) -> Result<(), CliError> {
    let out = a.out.unwrap_or_else(|| {
        a.dirs[0]
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_else(|| PathBuf::from("."))
    });
    let o = crate::sweep::merge(&a.dirs, &out, reg)?;
    print_outcome(&o, &out);
    Ok(())
}

fn print_outcome(o: &Outcome, out: &Path) {
    out!(
        "{} runs in the {}, {} in this shard: {} already done, {} executed",
        o.total,
        if o.suite { "suite" } else { "sweep" },
        o.in_shard,
        o.skipped,
        o.executed
    );
    for (c, n, ok) in &o.overall {
        out!("  {c}: {ok} of {n} runs succeeded");
    }
    out!("outputs in {}", out.display());
}
