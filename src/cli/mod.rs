//! The `flotilla` command line: one file per command, each returning `Result<(), CliError>`;
//! exit codes are mapped here only: 0 success, 2 bad input (world file, overrides, arguments),
//! 3 a run that ended other than `completed`, 1 an output could not be written.
//!
//! [`main_with`] is the whole command line over any controller registry: a user's binary that
//! registers its own controllers gets `check`, `run`, `compare`, `sweep` and `suite` for them.

mod bench;
mod compare;
mod inspect;
mod report;
mod run;
mod sweep;

use std::ffi::OsString;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Parser, Subcommand};

use crate::control::registry::Registry;
use crate::world::{Model, WorldError};

/// `println!` that ignores a closed stdout (`flotilla list | head` must not panic).
macro_rules! out {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stdout(), $($t)*);
    }};
}
pub(crate) use out;

#[derive(Parser)]
#[command(
    name = "flotilla",
    version,
    about = "Cooperative towing by autonomous surface vehicles on slack-capable cables"
)]
struct Cli {
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// Simulate a world and write log.csv, metrics.json and manifest.json.
    Run(run::Args),
    /// Write replay.html for existing run directories (several are overlaid, one colour each).
    Replay(report::ReplayArgs),
    /// Draw the paper's Fig. 2 panels (fig2_*.svg) from an existing run directory.
    Plot(report::PlotArgs),
    /// Run several controllers on the same world and seeds, in parallel, and compare them.
    Compare(compare::Args),
    /// Run a parameter sweep (grid and Monte Carlo) from a spec file; resumable, shardable.
    Sweep(sweep::SweepArgs),
    /// Run a scenario suite (families of scenarios × controllers × seeds) and write its
    /// scorecard; resumable, shardable.
    Suite(sweep::SweepArgs),
    /// Join the output directories of a sharded sweep or suite into one.
    Merge(sweep::MergeArgs),
    /// Measure step rates: full loop against bare Rapier per N, the split of a step, and
    /// Monte-Carlo throughput.
    Bench(bench::Args),
    /// Validate a world file without running it.
    Check(inspect::CheckArgs),
    /// List the registered controllers and the bundled worlds.
    List,
    /// Print the JSON Schema of the world file format.
    Schema,
}

/// Why a command failed; [`CliError::exit_code`] is the one mapping to exit codes.
#[derive(Debug)]
pub enum CliError {
    /// A world file breaks rules (printed with its file, lines and fields).
    World(WorldError),
    /// Other bad input: arguments, sweep specs, run directories.
    Bad(String),
    /// An output could not be written.
    Io(String),
    /// A run ended other than `completed` (already reported, outputs written).
    NotCompleted,
    /// A sweep or suite stopped by SIGINT/SIGTERM (its finished runs kept).
    Interrupted(String),
    /// The arguments do not parse (clap has printed why).
    Usage,
}

impl CliError {
    pub fn exit_code(&self) -> u8 {
        match self {
            CliError::World(_) | CliError::Bad(_) | CliError::Usage => 2,
            CliError::Io(_) => 1,
            CliError::NotCompleted | CliError::Interrupted(_) => 3,
        }
    }

    fn report(&self) {
        match self {
            CliError::World(e) => eprintln!("{}", render_world_error(e)),
            CliError::Bad(m) | CliError::Io(m) => eprintln!("error: {m}"),
            CliError::Interrupted(m) => eprintln!("{m}"),
            CliError::NotCompleted | CliError::Usage => {}
        }
    }
}

impl From<WorldError> for CliError {
    fn from(e: WorldError) -> Self {
        CliError::World(e)
    }
}

impl From<crate::sweep::SweepError> for CliError {
    fn from(e: crate::sweep::SweepError) -> Self {
        match e {
            crate::sweep::SweepError::Bad(m) => CliError::Bad(m),
            crate::sweep::SweepError::Io(m) => CliError::Io(m),
            e @ crate::sweep::SweepError::Interrupted => CliError::Interrupted(e.to_string()),
        }
    }
}

/// A world error as miette draws it: every problem with its file, line and source excerpt.
fn render_world_error(e: &WorldError) -> String {
    use std::io::IsTerminal;
    let theme = if std::io::stderr().is_terminal() && std::env::var_os("NO_COLOR").is_none() {
        miette::GraphicalTheme::unicode()
    } else {
        miette::GraphicalTheme::unicode_nocolor()
    };
    // wide enough that a rule is never wrapped mid-sentence
    let handler = miette::GraphicalReportHandler::new_themed(theme).with_width(200);
    let mut s = String::new();
    if handler.render_report(&mut s, e).is_err() {
        s = e.problems.iter().map(|p| format!("{p}\n")).collect();
    }
    s
}

/// Reads and compiles a world file with overrides against `registry`.
fn load(registry: &Registry, path: &Path, set: &[String]) -> Result<Model, CliError> {
    Ok(Model::load(path, set, registry)?)
}

/// The bundled worlds directory: `./worlds` if present, else the source tree's.
pub fn worlds_dir() -> PathBuf {
    let local = PathBuf::from("worlds");
    if local.is_dir() {
        local
    } else {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("worlds")
    }
}

/// Entry point of the `flotilla` binary: the command line over the bundled controllers.
pub fn main() -> ExitCode {
    main_with(&Registry::builtin())
}

/// The command line over `registry`, reading the process's arguments.
pub fn main_with(registry: &Registry) -> ExitCode {
    match run_with(registry, std::env::args_os()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            e.report();
            ExitCode::from(e.exit_code())
        }
    }
}

/// Parses `args` (the first is the program name) and runs the command over `registry`.
/// `--help` and `--version` print and return `Ok`.
pub fn run_with<I, T>(registry: &Registry, args: I) -> Result<(), CliError>
where
    I: IntoIterator<Item = T>,
    T: Into<OsString> + Clone,
{
    let cli = match Cli::try_parse_from(args) {
        Ok(c) => c,
        Err(e) => {
            let _ = e.print();
            return if e.use_stderr() {
                Err(CliError::Usage)
            } else {
                Ok(())
            };
        }
    };
    match cli.cmd {
        Cmd::Run(a) => run::run(registry, a),
        Cmd::Replay(a) => report::replay(a),
        Cmd::Plot(a) => report::plot(a),
        Cmd::Compare(a) => compare::compare(registry, a),
        Cmd::Sweep(a) => sweep::sweep(registry, a),
        Cmd::Suite(a) => sweep::suite(registry, a),
        Cmd::Merge(a) => sweep::merge(registry, a),
        Cmd::Bench(a) => bench::bench(registry, a),
        Cmd::Check(a) => inspect::check(registry, a),
        Cmd::List => inspect::list(registry),
        Cmd::Schema => inspect::schema(),
    }
}
