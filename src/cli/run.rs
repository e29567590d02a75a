//! `flotilla run`: one world, one episode, one run directory ([`crate::rundir::write_run`]).

use std::path::PathBuf;
use std::sync::atomic::AtomicBool;
use std::sync::{Arc, OnceLock};

use super::{load, out, CliError};
use crate::control::registry::Registry;
use crate::metrics::Termination;
use crate::rundir::{write_run, Provenance, RunError, RunOptions};
use crate::runner::{Episode, PlantKind};

#[derive(clap::Args)]
pub struct Args {
    /// World file (TOML).
    world: PathBuf,
    /// Controller name from the registry (default: the world's).
    #[arg(long)]
    controller: Option<String>,
    /// Output directory (default: runs/<world>-<controller>-<seed>/).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Root seed (default: the world's); at most 2^63 − 1, a TOML integer.
    #[arg(long, value_parser = clap::value_parser!(u64).range(..=i64::MAX as u64))]
    seed: Option<u64>,
    /// Run length in seconds (default: the world's).
    #[arg(long)]
    duration: Option<f64>,
    /// Override a world field: --set load.mass=0.3 --set vehicles.0.mass=0.05
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// Skip writing log.csv.
    #[arg(long)]
    no_log: bool,
    /// The plant: `rapier` (rigid bodies, rope joints, drag) or `ideal` (the reduced model
    /// the geometric controller assumes).
    #[arg(long, default_value = "rapier")]
    plant: PlantKind,
    /// Also draw the paper's Fig. 2 panels (fig2_*.svg) from the log.
    #[arg(long)]
    plots: bool,
    /// Also write replay.html (a self-contained animated replay) from the log.
    #[arg(long)]
    replay: bool,
    /// Also write run.mcap (the log as JSON channels, for Foxglove).
    #[arg(long)]
    mcap: bool,
}

/// A flag that SIGINT and SIGTERM set, so a run stops as `interrupted` with its metrics
/// written; a second signal ends the process at once. Registered once per process.
pub(super) fn interrupt_flag() -> Option<Arc<AtomicBool>> {
    static FLAG: OnceLock<Option<Arc<AtomicBool>>> = OnceLock::new();
    FLAG.get_or_init(|| {
        let flag = Arc::new(AtomicBool::new(false));
        for sig in signal_hook::consts::TERM_SIGNALS {
            // order matters: the shutdown fires only when the flag is already set
            signal_hook::flag::register_conditional_shutdown(*sig, 1, flag.clone()).ok()?;
            signal_hook::flag::register(*sig, flag.clone()).ok()?;
        }
        Some(flag)
    })
    .clone()
}

pub fn run(registry: &Registry, a: Args) -> Result<(), CliError> {
    // the choices become overrides, so the manifest's file + overrides reproduce the run and
    // the world's rules (fault times within the run, ...) judge them like the file
    let mut set = a.set;
    if let Some(c) = &a.controller {
        set.push(format!("controller.kind=\"{c}\""));
    }
    if let Some(s) = a.seed {
        set.push(format!("simulation.seed={s}"));
    }
    if let Some(d) = a.duration {
        set.push(format!("simulation.duration={d:?}"));
    }
    let model = load(registry, &a.world, &set)?;
    if (a.plots || a.replay || a.mcap) && a.no_log {
        return Err(CliError::Bad(
            "--plots, --replay and --mcap need the log: drop --no-log".into(),
        ));
    }
    let w = model.world();
    let episode = Episode {
        plant: a.plant,
        ..Episode::of(&model)
    };
    let dir = a.out.unwrap_or_else(|| {
        let suffix = if a.plant == PlantKind::Ideal {
            "-ideal"
        } else {
            ""
        };
        PathBuf::from("runs").join(format!(
            "{}-{}-{}{suffix}",
            w.name, w.controller.kind, episode.seed
        ))
    });
    let options = RunOptions {
        log: !a.no_log,
        plots: a.plots,
        replay: a.replay,
        mcap: a.mcap,
        interrupt: interrupt_flag(),
    };
    let provenance = Provenance {
        world_file: a.world.display().to_string(),
        overrides: set,
    };
    let r = write_run(&model, &episode, registry, &dir, &options, &provenance).map_err(
        |e| match e {
            RunError::Setup(crate::runner::SetupError::World(e)) => CliError::World(e),
            e if e.is_bad_input() => CliError::Bad(format!("{}: {e}", a.world.display())),
            e => CliError::Io(e.to_string()),
        },
    )?;
    let m = &r.metrics;
    out!(
        "{} with {} on the {} plant (seed {}): {} after {:.2} s simulated in {:.2} s ({:.0}× real time)",
        w.name,
        w.controller.kind,
        episode.plant.name(),
        episode.seed,
        m.termination.as_str(),
        m.sim_time_s,
        m.wall_time_s,
        m.real_time_factor
    );
    if !m.termination_detail.is_empty() {
        out!("  ended by: {}", m.termination_detail);
    }
    out!(
        "  tracking rms {:.4} m (settled {:.4} m, max {:.4} m), heading rms {:.3} rad",
        m.tracking_rms_m,
        m.tracking_rms_settled_m,
        m.tracking_max_m,
        m.heading_rms_rad
    );
    out!(
        "  slack {:.1} % ({} slack / {} snap events), tension peak {:.4} N mean {:.4} N, stretch max {:.2e}",
        100.0 * m.slack_fraction,
        m.slack_events,
        m.snap_events,
        m.peak_tension_n,
        m.mean_tension_n,
        m.max_stretch
    );
    out!(
        "  saturation {:.1} %, effort {:.3} N s, collisions {}, min separation {:.3} m, breaks {}",
        100.0 * m.saturation_fraction,
        m.thrust_effort_ns,
        m.collisions,
        m.min_separation_m,
        m.cable_breaks
    );
    if let (Some(seg), Some(bow)) = (m.peak_segment_tension_n, m.max_bow_m) {
        out!("  chain cables: largest segment tension {seg:.4} N, largest bow {bow:.4} m");
    }
    if a.plots {
        out!("  wrote {} figure panels (fig2_*.svg)", r.figures.len());
    }
    if let Some(n) = r.replay_bytes {
        out!("  wrote replay.html ({} kB)", n.div_ceil(1000));
    }
    if let Some(s) = &r.mcap {
        out!(
            "  wrote run.mcap ({} channels, {} messages, {} kB)",
            s.channels,
            s.messages,
            s.bytes.div_ceil(1000)
        );
    }
    out!("  outputs in {}", dir.display());
    if m.termination == Termination::Completed {
        Ok(())
    } else {
        Err(CliError::NotCompleted)
    }
}
