//! The `flotilla` command line: `run`, `compare`, `sweep`, `merge`, `replay`, `plot`, `bench`,
//! `check`, `list`, `schema`. Exit codes: 0 success,
//! 2 bad input (world file, overrides, arguments), 3 a run that ended other than `completed`,
//! 1 an I/O failure writing outputs.

use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use serde_json::json;

use crate::control::registry;

/// `println!` that ignores a closed stdout (`flotilla list | head` must not panic).
macro_rules! out {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stdout(), $($t)*);
    }};
}
use crate::metrics::Termination;
use crate::runner::Runner;
use crate::world::{load_world, World, WorldError};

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

#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum PlantKind {
    Rapier,
    Ideal,
}

#[derive(Subcommand)]
enum Cmd {
    /// Simulate a world and write log.csv, metrics.json and manifest.json.
    Run {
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
    },
    /// Write replay.html for existing run directories (several are overlaid, one colour each).
    Replay {
        /// Directories written by `flotilla run` (holding log.csv and manifest.json).
        #[arg(required = true)]
        run_dirs: Vec<PathBuf>,
        /// Output file (default: RUN_DIR/replay.html for one run, ./replay.html for several).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Draw the paper's Fig. 2 panels (fig2_*.svg) from an existing run directory.
    Plot {
        /// A directory written by `flotilla run` (holding log.csv).
        run_dir: PathBuf,
    },
    /// Run several controllers on the same world and seeds, in parallel, and compare them.
    Compare {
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
    },
    /// Run a parameter sweep (grid and Monte Carlo) from a spec file; resumable, shardable.
    Sweep {
        /// Sweep spec (TOML; format in README and `flotilla::sweep`).
        spec: PathBuf,
        /// Worker threads (default: all cores).
        #[arg(long)]
        jobs: Option<usize>,
        /// Run only the run indices i with i % N == K (0-based K), e.g. --shard 0/4.
        #[arg(long, value_name = "K/N")]
        shard: Option<String>,
        /// Output directory (default: runs/<spec name>-sweep/); rerun on it to resume.
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Join the output directories of a sharded sweep into one.
    Merge {
        /// Shard output directories (each written by `flotilla sweep --shard`).
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
        /// Output directory (default: the parent of the first directory).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Measure step rates: full loop against bare Rapier per N, the split of a step, and
    /// Monte-Carlo throughput.
    Bench {
        /// Vehicle counts of the star scene (comma-separated).
        #[arg(long, value_delimiter = ',', default_value = "1,2,4,8,16,32,64,128")]
        vehicles: Vec<usize>,
        /// Timed steps per N.
        #[arg(long, default_value_t = 20000)]
        steps: usize,
        /// Controller of the full loop.
        #[arg(long, default_value = "geometric")]
        controller: String,
        /// The scene's world file (one template vehicle).
        #[arg(long, default_value = "worlds/bench_star.toml")]
        world: PathBuf,
        /// Episodes for the Monte-Carlo throughput (0 skips it).
        #[arg(long, default_value_t = 16)]
        mc_runs: usize,
        /// Print the figures as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Validate a world file without running it.
    Check {
        world: PathBuf,
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
    },
    /// List the registered controllers and the bundled worlds.
    List,
    /// Print the JSON Schema of the world file format.
    Schema,
}

fn bad_world(e: WorldError) -> ExitCode {
    use std::io::IsTerminal;
    let theme = if std::io::stderr().is_terminal() && std::env::var_os("NO_COLOR").is_none() {
        miette::GraphicalTheme::unicode()
    } else {
        miette::GraphicalTheme::unicode_nocolor()
    };
    // wide enough that a rule is never wrapped mid-sentence
    let handler = miette::GraphicalReportHandler::new_themed(theme).with_width(200);
    let mut s = String::new();
    if handler.render_report(&mut s, &e).is_err() {
        s = e.problems.iter().map(|p| format!("{p}\n")).collect();
    }
    eprintln!("{s}");
    ExitCode::from(2)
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

/// Entry point of the binary.
pub fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let _ = e.print();
            return ExitCode::from(if e.use_stderr() { 2 } else { 0 });
        }
    };
    match cli.cmd {
        Cmd::Schema => {
            let schema = schemars::schema_for!(World);
            out!(
                "{}",
                serde_json::to_string_pretty(&schema).expect("a schema serializes")
            );
            ExitCode::SUCCESS
        }
        Cmd::Compare {
            world,
            controllers,
            seeds,
            out,
            set,
            replay,
        } => {
            let w = match load_world(&world, &set) {
                Ok(w) => w,
                Err(e) => return bad_world(e),
            };
            let reg = registry::Registry::builtin();
            let names: Vec<String> = if controllers.is_empty() {
                reg.entries().iter().map(|e| e.name.to_string()).collect()
            } else {
                controllers
            };
            if let Some(bad) = names.iter().find(|n| reg.find(n).is_none()) {
                eprintln!("error: unknown controller `{bad}` (known: {})", reg.names());
                return ExitCode::from(2);
            }
            if seeds == 0 {
                eprintln!("error: --seeds must be ≥ 1");
                return ExitCode::from(2);
            }
            let seed_list: Vec<u64> = (0..seeds)
                .map(|k| w.simulation.seed.wrapping_add(k))
                .collect();
            let dir =
                out.unwrap_or_else(|| PathBuf::from("runs").join(format!("{}-compare", w.name)));
            let runs = crate::compare::run_all_with(&w, &reg, &names, &seed_list, replay);
            match crate::compare::write_outputs(&w, &runs, &names, &dir) {
                Ok(_) => {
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
                    if replay {
                        let tracks: Vec<_> = names
                            .iter()
                            .filter_map(|c| runs.iter().find(|r| &r.controller == c))
                            .filter_map(|r| r.track.clone())
                            .collect();
                        let path = dir.join("replay.html");
                        match crate::report::replay::write_replay(&tracks, &path) {
                            Ok(n) => out!("wrote {} ({} kB)", path.display(), n.div_ceil(1000)),
                            Err(e) => {
                                eprintln!("error: replay: {e}");
                                return ExitCode::from(1);
                            }
                        }
                    }
                    out!("outputs in {}", dir.display());
                    ExitCode::SUCCESS
                }
                Err(e) => {
                    eprintln!("error: writing {}: {e}", dir.display());
                    ExitCode::from(1)
                }
            }
        }
        Cmd::Sweep {
            spec,
            jobs,
            shard,
            out,
        } => sweep(&spec, jobs, shard.as_deref(), out),
        Cmd::Merge { dirs, out } => {
            let out = out.unwrap_or_else(|| {
                dirs[0]
                    .parent()
                    .map(Path::to_path_buf)
                    .unwrap_or_else(|| PathBuf::from("."))
            });
            report_sweep(crate::sweep::merge(&dirs, &out), &out)
        }
        Cmd::Bench {
            vehicles,
            steps,
            controller,
            world,
            mc_runs,
            json,
        } => bench(&world, &vehicles, steps, &controller, mc_runs, json),
        Cmd::Plot { run_dir } => {
            let log = run_dir.join("log.csv");
            if !log.is_file() {
                eprintln!(
                    "error: {}: no log.csv (not a run directory?)",
                    run_dir.display()
                );
                return ExitCode::from(2);
            }
            match crate::report::fig2::write_fig2(&log, &run_dir) {
                Ok(files) => {
                    for f in files {
                        out!("wrote {}", f.display());
                    }
                    ExitCode::SUCCESS
                }
                Err(e) => {
                    eprintln!("error: {}: {e}", log.display());
                    ExitCode::from(2)
                }
            }
        }
        Cmd::Replay { run_dirs, out } => {
            match crate::report::replay::replay_run_dirs(&run_dirs, out) {
                Ok((path, n)) => {
                    out!("wrote {} ({} kB)", path.display(), n.div_ceil(1000));
                    ExitCode::SUCCESS
                }
                Err(e) => {
                    eprintln!("error: replay: {e}");
                    ExitCode::from(2)
                }
            }
        }
        Cmd::List => {
            out!("controllers:");
            for e in registry::entries() {
                out!("  {:<20} {}", e.name, e.summary);
            }
            out!("worlds ({}):", worlds_dir().display());
            let mut names: Vec<_> = std::fs::read_dir(worlds_dir())
                .map(|d| {
                    d.filter_map(|e| e.ok())
                        .map(|e| e.path())
                        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
                        .collect()
                })
                .unwrap_or_default();
            names.sort();
            for p in names {
                match load_world(&p, &[]) {
                    Ok(w) => out!("  {:<36} {}", p.display(), w.description),
                    Err(_) => out!(
                        "  {:<36} (does not validate: run `flotilla check`)",
                        p.display()
                    ),
                }
            }
            ExitCode::SUCCESS
        }
        Cmd::Check { world, set } => match load_world(&world, &set) {
            Ok(w) => {
                out!(
                    "ok: {}: `{}`, {} vehicle(s), controller {}, {} s at dt = {} s",
                    world.display(),
                    w.name,
                    w.vehicles.len(),
                    w.controller.kind,
                    w.simulation.duration,
                    w.simulation.dt
                );
                ExitCode::SUCCESS
            }
            Err(e) => bad_world(e),
        },
        Cmd::Run {
            world,
            controller,
            out,
            seed,
            duration,
            mut set,
            no_log,
            plant,
            plots,
            replay,
            mcap,
        } => {
            if let Some(c) = &controller {
                set.push(format!("controller.kind=\"{c}\""));
            }
            if let Some(s) = seed {
                set.push(format!("simulation.seed={s}"));
            }
            if let Some(d) = duration {
                set.push(format!("simulation.duration={d:?}"));
            }
            let w = match load_world(&world, &set) {
                Ok(w) => w,
                Err(e) => return bad_world(e),
            };
            if (plots || replay || mcap) && no_log {
                eprintln!("error: --plots, --replay and --mcap need the log: drop --no-log");
                return ExitCode::from(2);
            }
            let outputs = Outputs {
                plots,
                replay,
                mcap,
            };
            run(&world, &w, &set, out, !no_log, plant, outputs)
        }
    }
}

/// The optional outputs of `run`, drawn from its log.
struct Outputs {
    plots: bool,
    replay: bool,
    mcap: bool,
}

fn run(
    path: &Path,
    w: &World,
    set: &[String],
    out: Option<PathBuf>,
    log: bool,
    plant: PlantKind,
    outputs: Outputs,
) -> ExitCode {
    let ctrl = match registry::build(&w.controller, None) {
        Ok(c) => c,
        Err(m) => {
            eprintln!("error: {}: controller: {m}", path.display());
            return ExitCode::from(2);
        }
    };
    let plant_box: Box<dyn crate::plant::Plant> = match plant {
        PlantKind::Rapier => Box::new(crate::physics::RapierPlant::new(w)),
        PlantKind::Ideal => match crate::ideal::IdealPlant::new(w) {
            Ok(p) => Box::new(p),
            Err(e) => {
                eprintln!("error: {}: {e}", path.display());
                return ExitCode::from(2);
            }
        },
    };
    let plant_name = match plant {
        PlantKind::Rapier => "rapier",
        PlantKind::Ideal => "ideal",
    };
    let seed = w.simulation.seed;
    let dir = out.unwrap_or_else(|| {
        let suffix = if plant == PlantKind::Ideal {
            "-ideal"
        } else {
            ""
        };
        PathBuf::from("runs").join(format!("{}-{}-{}{suffix}", w.name, w.controller.kind, seed))
    });
    let io = |what: &str, e: std::io::Error| {
        eprintln!("error: {what}: {e}");
        ExitCode::from(1)
    };
    if let Err(e) = std::fs::create_dir_all(&dir) {
        return io(&format!("cannot create {}", dir.display()), e);
    }
    let manifest = json!({
        "world_file": path.display().to_string(),
        "overrides": set,
        "seed": seed,
        "controller": w.controller.kind,
        "plant": plant_name,
        "crate_version": env!("CARGO_PKG_VERSION"),
        "git_revision": option_env!("FLOTILLA_GIT_REVISION").unwrap_or("unknown"),
        "world": w,
        "world_toml": toml::to_string(w).unwrap_or_default(),
    });
    let write_json = |name: &str, v: &serde_json::Value| {
        std::fs::write(
            dir.join(name),
            serde_json::to_string_pretty(v).expect("json") + "\n",
        )
    };
    if let Err(e) = write_json("manifest.json", &manifest) {
        return io("cannot write manifest.json", e);
    }
    let runner = Runner::with_plant(w, plant_box, ctrl);
    let logw = if log {
        match File::create(dir.join("log.csv")) {
            Ok(f) => Some(BufWriter::new(f)),
            Err(e) => return io("cannot create log.csv", e),
        }
    } else {
        None
    };
    let m = match runner.run(logw) {
        Ok(m) => m,
        Err(e) => return io("cannot write log.csv", e),
    };
    let mj = serde_json::to_value(&m).expect("metrics serialize");
    if let Err(e) = write_json("metrics.json", &mj) {
        return io("cannot write metrics.json", e);
    }
    out!(
        "{} with {} on the {plant_name} plant (seed {}): {} after {:.2} s simulated in {:.2} s ({:.0}× real time)",
        w.name,
        w.controller.kind,
        seed,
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
    if outputs.plots {
        match crate::report::fig2::write_fig2(&dir.join("log.csv"), &dir) {
            Ok(files) => out!("  wrote {} figure panels (fig2_*.svg)", files.len()),
            Err(e) => {
                eprintln!("error: plotting: {e}");
                return ExitCode::from(1);
            }
        }
    }
    if outputs.replay {
        let path = dir.join("replay.html");
        let written = crate::report::replay::Track::from_run_dir(&dir)
            .and_then(|t| crate::report::replay::write_replay(&[t], &path));
        match written {
            Ok(n) => out!("  wrote replay.html ({} kB)", n.div_ceil(1000)),
            Err(e) => {
                eprintln!("error: replay: {e}");
                return ExitCode::from(1);
            }
        }
    }
    if outputs.mcap {
        let written = crate::report::runlog::RunLog::read(&dir.join("log.csv"))
            .and_then(|log| crate::report::mcap::write_mcap(&log, &dir.join("run.mcap")));
        match written {
            Ok(s) => out!(
                "  wrote run.mcap ({} channels, {} messages, {} kB)",
                s.channels,
                s.messages,
                s.bytes.div_ceil(1000)
            ),
            Err(e) => {
                eprintln!("error: mcap: {e}");
                return ExitCode::from(1);
            }
        }
    }
    out!("  outputs in {}", dir.display());
    if m.termination == Termination::Completed {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(3)
    }
}

fn sweep(spec: &Path, jobs: Option<usize>, shard: Option<&str>, out: Option<PathBuf>) -> ExitCode {
    let shard = match shard.map(str::parse::<crate::sweep::Shard>).transpose() {
        Ok(s) => s,
        Err(m) => {
            eprintln!("error: {m}");
            return ExitCode::from(2);
        }
    };
    if jobs == Some(0) {
        eprintln!("error: --jobs must be ≥ 1");
        return ExitCode::from(2);
    }
    let out = out.unwrap_or_else(|| {
        let stem = spec.file_stem().unwrap_or_default().to_string_lossy();
        PathBuf::from("runs").join(format!("{stem}-sweep"))
    });
    report_sweep(crate::sweep::sweep(spec, jobs, shard, &out), &out)
}

fn report_sweep(
    r: Result<crate::sweep::Outcome, crate::sweep::SweepError>,
    out: &Path,
) -> ExitCode {
    match r {
        Ok(o) => {
            out!(
                "{} runs in the sweep, {} in this shard: {} already done, {} executed",
                o.total,
                o.in_shard,
                o.skipped,
                o.executed
            );
            for (c, n, ok) in &o.overall {
                out!("  {c}: {ok} of {n} runs succeeded");
            }
            out!("outputs in {}", out.display());
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}

fn bench(
    world: &Path,
    vehicles: &[usize],
    steps: usize,
    controller: &str,
    mc_runs: usize,
    json: bool,
) -> ExitCode {
    let w = match load_world(world, &[]) {
        Ok(w) => w,
        Err(e) => return bad_world(e),
    };
    if registry::Registry::builtin().find(controller).is_none() {
        eprintln!("error: unknown controller `{controller}`");
        return ExitCode::from(2);
    }
    if steps == 0 || vehicles.is_empty() || vehicles.contains(&0) {
        eprintln!("error: --steps and every --vehicles count must be ≥ 1");
        return ExitCode::from(2);
    }
    let mut rows = Vec::new();
    if !json {
        out!(
            "{:>4} {:>11} {:>9} {:>8} {:>12} {:>9} | split µs/step: {:>8} {:>7} {:>10} {:>7}",
            "N",
            "steps/s",
            "µs/step",
            "RTF",
            "bare st/s",
            "overhead",
            "physics",
            "hydro",
            "controller",
            "metrics"
        );
    }
    for &n in vehicles {
        match crate::bench::measure(&w, n, steps, controller) {
            Ok(r) => {
                if !json {
                    out!(
                        "{:>4} {:>11.0} {:>9.2} {:>8.0} {:>12.0} {:>8.2}× | {:>22.2} {:>7.2} {:>10.2} {:>7.2}{}",
                        r.vehicles,
                        r.steps_per_s,
                        r.us_per_step,
                        r.real_time_factor,
                        r.bare_rapier_steps_per_s,
                        r.overhead_ratio,
                        r.split_us.physics,
                        r.split_us.hydro,
                        r.split_us.controller,
                        r.split_us.metrics,
                        if r.termination == "completed" { String::new() } else { format!("  ({})", r.termination) }
                    );
                }
                rows.push(r);
            }
            Err(m) => {
                eprintln!("error: N = {n}: {m}");
                return ExitCode::from(2);
            }
        }
    }
    let (slope, icpt) = crate::bench::linear_fit(&rows);
    let paper = crate::cli::worlds_dir().join("paper_tank.toml");
    let mc = if mc_runs > 0 {
        let mut pw = match load_world(&paper, &[]) {
            Ok(w) => w,
            Err(e) => return bad_world(e),
        };
        pw.simulation.duration = 5.0;
        pw.simulation.settle_time = 1.0;
        let cores = std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1);
        let one = crate::bench::monte_carlo(&pw, mc_runs, 1);
        let all = crate::bench::monte_carlo(&pw, mc_runs, cores);
        match (one, all) {
            (Ok(a), Ok(b)) => Some((a, b, cores)),
            (Err(e), _) | (_, Err(e)) => {
                eprintln!("error: Monte Carlo: {e}");
                return ExitCode::from(1);
            }
        }
    } else {
        None
    };
    let machine = crate::bench::machine();
    if json {
        let v = json!({
            "results": rows,
            "machine": machine,
            "dt": w.simulation.dt,
            "substeps": w.simulation.substeps,
            "controller": controller,
            "us_per_vehicle": slope,
            "us_intercept": icpt,
            "monte_carlo": mc.map(|(a, b, c)| json!({
                "episode_s": 5.0, "runs": mc_runs, "runs_per_s_1_thread": a,
                "runs_per_s_all_threads": b, "threads": c, "speedup": b / a })),
        });
        out!("{}", serde_json::to_string_pretty(&v).expect("json"));
    } else {
        out!("fit: {slope:.3} µs per vehicle + {icpt:.2} µs; dt = {} s, {} substeps, controller {controller}", w.simulation.dt, w.simulation.substeps);
        if let Some((a, b, c)) = mc {
            out!("Monte Carlo (paper tank, 5 s episodes, {mc_runs} runs): {a:.1} runs/s on 1 thread, {b:.1} on {c} ({:.2}×)", b / a);
        }
        out!("machine: {machine}");
    }
    ExitCode::SUCCESS
}
