//! The command line never panics: random mutations of every subcommand's arguments (huge,
//! negative, NaN and malformed numbers, random and unknown flags, missing and unwritable paths)
//! run in-process through `flotilla::cli::run_with` end `Ok` or in an error whose exit code is
//! 1, 2 or 3. Every case stays cheap (short runs, no Monte Carlo, few bench steps) and writes
//! only under CARGO_TARGET_TMPDIR.

use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::OnceLock;

use flotilla::cli::run_with;
use flotilla::control::registry::Registry;
use proptest::prelude::*;

const WORLD: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/paper_tank.toml");
const BENCH_WORLD: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/bench_star.toml");

/// Numbers a researcher (or a typo) might give: none is both accepted and expensive.
const NUMBERS: &[&str] = &[
    "0",
    "1",
    "2",
    "-1",
    "-0",
    "0.5",
    "1.5",
    "NaN",
    "nan",
    "inf",
    "-inf",
    "1e9",
    "1e308",
    "4294967296",
    "9223372036854775807",
    "9223372036854775808",
    "18446744073709551615",
    "18446744073709551616",
    "",
    "abc",
];

const PATHS: &[&str] = &["/nonexistent/x.toml", "", "/dev/null", "/dev/full", "/"];

/// `--set` keys whose values come from [`NUMBERS`] (the duration is capped by the reference).
const KEYS: &[&str] = &[
    "simulation.duration",
    "simulation.dt",
    "simulation.substeps",
    "simulation.log_rate",
    "simulation.control_rate",
    "simulation.seed",
    "simulation.max_steps",
    "sensors.latency",
    "sensors.rate",
    "load.mass",
    "vehicles.0.cable.length",
    "vehicles.9.mass",
    // the second attack campaign's: a whole vehicle, monitor bounds, the reference's speed,
    // a controller parameter's shape
    "vehicles.0",
    "monitors.max_speed",
    "monitors.tank_margin",
    "reference.speed_x",
    "controller.params.geometric.cable_angles",
];

fn root() -> &'static PathBuf {
    static ROOT: OnceLock<PathBuf> = OnceLock::new();
    ROOT.get_or_init(|| {
        let r = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("cli_fuzz");
        let _ = std::fs::remove_dir_all(&r);
        std::fs::create_dir_all(&r).unwrap();
        let spec = format!(
            "world = {WORLD:?}\ncontrollers = [\"geometric\"]\n\
             set = [\"simulation.duration=0.5\", \"simulation.settle_time=0.2\"]\n"
        );
        std::fs::write(r.join("spec.toml"), spec).unwrap();
        let run = r.join("run");
        let args = [
            "flotilla",
            "run",
            WORLD,
            "--out",
            run.to_str().unwrap(),
            "--set",
            "simulation.duration=0.5",
            "--set",
            "simulation.settle_time=0.2",
        ];
        run_with(&Registry::builtin(), args).expect("the fixture run");
        r
    })
}

/// A fresh output directory under the fuzz root.
fn fresh() -> String {
    static N: AtomicUsize = AtomicUsize::new(0);
    let d = root().join(format!("out{}", N.fetch_add(1, Ordering::Relaxed)));
    d.display().to_string()
}

#[derive(Debug, Clone)]
enum Extra {
    /// A flag of the subcommand (or an unknown one) with a random value.
    Flag(&'static str, &'static str),
    /// A `--set key=value`.
    Set(&'static str, &'static str),
    /// A bare flag.
    Bare(&'static str),
    /// A random path as an extra positional argument.
    Path(&'static str),
    /// An `--out` that cannot be written (nothing is created outside the fuzz root).
    Out(&'static str),
}

fn extra() -> impl Strategy<Value = Extra> {
    let flag = prop::sample::select(vec![
        "--seed",
        "--seeds",
        "--duration",
        "--jobs",
        "--shard",
        "--steps",
        "--vehicles",
        "--controllers",
        "--controller",
        "--plant",
        "--frobnicate",
    ]);
    let num = prop::sample::select(NUMBERS);
    prop_oneof![
        (flag, num.clone()).prop_map(|(f, v)| Extra::Flag(f, v)),
        (prop::sample::select(KEYS), num).prop_map(|(k, v)| Extra::Set(k, v)),
        prop::sample::select(vec!["--no-log", "--replay", "--json", "--help", "-x"])
            .prop_map(Extra::Bare),
        prop::sample::select(PATHS).prop_map(Extra::Path),
        prop::sample::select(vec!["/dev/full", "/dev/null/x"]).prop_map(Extra::Out),
    ]
}

/// The base arguments of each subcommand, kept cheap.
fn base(cmd: usize) -> Vec<String> {
    let r = root();
    let s = |x: &str| x.to_string();
    let short = [
        "--set",
        "simulation.duration=0.5",
        "--set",
        "simulation.settle_time=0.2",
    ];
    let mut a: Vec<String> = match cmd {
        0 => vec![s("run"), s(WORLD), s("--out"), fresh()],
        1 => vec![s("check"), s(WORLD)],
        2 => vec![
            s("compare"),
            s(WORLD),
            s("--controllers"),
            s("geometric,kinematic"),
            s("--out"),
            fresh(),
        ],
        3 => vec![
            s("sweep"),
            r.join("spec.toml").display().to_string(),
            s("--out"),
            fresh(),
        ],
        4 => vec![
            s("merge"),
            r.join("run").display().to_string(),
            s("--out"),
            fresh(),
        ],
        5 => vec![
            s("replay"),
            r.join("run").display().to_string(),
            s("--out"),
            format!("{}/r.html", fresh()),
        ],
        6 => vec![s("plot"), r.join("run").display().to_string()],
        7 => vec![
            s("bench"),
            s("--world"),
            s(BENCH_WORLD),
            s("--mc-runs"),
            s("0"),
            s("--steps"),
            s("20"),
            s("--vehicles"),
            s("1,2"),
        ],
        8 => vec![s("list")],
        _ => vec![s("schema")],
    };
    if matches!(cmd, 0..=2) {
        a.extend(short.iter().map(|x| x.to_string()));
    }
    a
}

/// Applies `e`: a flag already in `args` gets the new value instead of a repeat (which clap
/// refuses before anything else is exercised); `--out` is only ever replaced by an unwritable
/// path, so outputs stay under the fuzz root.
fn apply(args: &mut Vec<String>, e: &Extra) {
    match *e {
        Extra::Flag(f, v) => {
            if let Some(i) = args.iter().position(|a| a == f) {
                if i + 1 < args.len() {
                    args[i + 1] = v.to_string();
                }
            } else {
                args.push(f.to_string());
                args.push(v.to_string());
            }
        }
        Extra::Set(k, v) => {
            args.push("--set".into());
            args.push(format!("{k}={v}"));
        }
        Extra::Bare(f) => args.push(f.to_string()),
        Extra::Path(p) => args.push(p.to_string()),
        Extra::Out(p) => {
            if let Some(i) = args.iter().position(|a| a == "--out") {
                args[i + 1] = p.to_string();
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 1000, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn every_subcommand_survives_random_arguments(
        cmd in 0usize..10,
        extras in prop::collection::vec(extra(), 0..4),
    ) {
        let mut args = base(cmd);
        for e in &extras {
            apply(&mut args, e);
        }
        let argv = std::iter::once("flotilla".to_string()).chain(args.iter().cloned());
        match run_with(&Registry::builtin(), argv) {
            Ok(()) => {}
            Err(e) => prop_assert!(
                [1, 2, 3].contains(&e.exit_code()),
                "{args:?}: exit code {}", e.exit_code()
            ),
        }
    }
}
