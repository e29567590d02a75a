//! `flotilla sweep` and `flotilla merge` on `sweeps/smoke.toml` (2 × 2 grid, 2 controllers,
//! 3 s runs): results.csv is the same bytes at `--jobs 1` and `--jobs 2`, after an interrupted
//! run is resumed (only the missing runs are simulated), and after shards 0/2 and 1/2 are
//! merged (summary.md too); a directory of another spec is refused; merge reports missing runs
//! and refuses rows the spec cannot have produced (controller, seed, parameter value, a
//! `success` its metrics do not give, a run not in its shard) and an `--out` that is an input;
//! the heatmaps are SVG with one rect per cell per controller; no wall-clock column.

use std::path::{Path, PathBuf};

use crate::common::flotilla;

const SPEC: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/sweeps/smoke.toml");
const RUNS: usize = 8;

fn dir(name: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("sweep")
        .join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(d.parent().unwrap()).unwrap();
    d
}

fn sweep(out: &Path, extra: &[&str]) -> String {
    let mut args = vec!["sweep", SPEC, "--out", out.to_str().unwrap()];
    args.extend_from_slice(extra);
    let (code, stdout, stderr) = flotilla(&args);
    assert_eq!(code, 0, "sweep {extra:?}\n{stdout}\n{stderr}");
    stdout
}

/// `flotilla merge DIRS... --out OUT`: (exit code, stdout + stderr).
fn merge(dirs: &[&Path], out: &Path) -> (i32, String) {
    let mut args = vec!["merge"];
    args.extend(dirs.iter().map(|d| d.to_str().unwrap()));
    args.extend(["--out", out.to_str().unwrap()]);
    let (code, stdout, stderr) = flotilla(&args);
    (code, stdout + &stderr)
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

#[test]
fn results_do_not_depend_on_the_thread_count() {
    let (a, b) = (dir("jobs1"), dir("jobs2"));
    sweep(&a, &["--jobs", "1"]);
    sweep(&b, &["--jobs", "2"]);
    let csv = read(&a.join("results.csv"));
    assert_eq!(csv, read(&b.join("results.csv")));
    assert_eq!(read(&a.join("summary.md")), read(&b.join("summary.md")));
    let mut reader = csv::Reader::from_reader(csv.as_bytes());
    let header_record = reader.headers().unwrap().clone();
    let header: Vec<&str> = header_record.iter().collect();
    assert_eq!(
        &header[..8],
        [
            "run",
            "cell",
            "draw",
            "controller",
            "seed",
            "load_mass",
            "slack",
            "success"
        ]
    );
    for h in ["wall_time_s", "real_time_factor"] {
        assert!(!header.contains(&h), "{h} is wall-clock");
    }
    for h in [
        "tracking_rms_settled_m",
        "cable_breaks",
        "c1_slack_fraction",
        "controller_flags",
    ] {
        assert!(header.contains(&h), "{h} missing");
    }
    let records: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
    let rows: Vec<Vec<&str>> = records.iter().map(|r| r.iter().collect()).collect();
    assert_eq!(rows.len(), RUNS);
    for (i, r) in rows.iter().enumerate() {
        assert_eq!(r.len(), header.len());
        assert_eq!(r[0], i.to_string(), "sorted by run index");
        assert_eq!(r[1], (i / 2).to_string(), "cell");
        assert_eq!(r[3], ["geometric", "formation_pd"][i % 2]);
    }
    // both controllers of a cell meet the same world seed; cells differ
    assert_eq!(rows[0][4], rows[1][4]);
    assert_ne!(rows[0][4], rows[2][4]);
    assert_eq!((rows[0][5], rows[0][6]), ("0.08", "0.0"));
    assert_eq!((rows[7][5], rows[7][6]), ("0.12", "0.1"));
    let summary = read(&a.join("summary.md"));
    assert!(summary.contains("## geometric") && summary.contains("## formation_pd"));
    assert!(summary.contains("| all |"), "{summary}");
    let manifest: serde_json::Value = serde_json::from_str(&read(&a.join("sweep.json"))).unwrap();
    assert_eq!(manifest["runs_total"], RUNS);
    assert_eq!(manifest["executed"], RUNS);
    assert_eq!(manifest["complete"], true);
}

#[test]
fn an_interrupted_sweep_resumes_to_the_same_file() {
    let full = dir("resume_full");
    sweep(&full, &[]);
    let reference = read(&full.join("results.csv"));

    let part = dir("resume_part");
    sweep(&part, &[]);
    // keep the header and three rows, plus half of the fourth (an interrupted write)
    let lines: Vec<&str> = reference.split_inclusive('\n').collect();
    let mut cut: String = lines[..4].concat();
    cut += &lines[4][..lines[4].len() / 2];
    std::fs::write(part.join("results.csv"), cut).unwrap();
    let stdout = sweep(&part, &["--jobs", "2"]);
    assert!(stdout.contains("3 already done, 5 executed"), "{stdout}");
    assert_eq!(read(&part.join("results.csv")), reference);
    assert_eq!(
        read(&part.join("summary.md")),
        read(&full.join("summary.md"))
    );
    let m: serde_json::Value = serde_json::from_str(&read(&part.join("sweep.json"))).unwrap();
    assert_eq!(
        (m["skipped_existing"].as_u64(), m["executed"].as_u64()),
        (Some(3), Some(5))
    );

    // a finished sweep rerun does nothing and changes nothing
    let stdout = sweep(&part, &[]);
    assert!(stdout.contains("8 already done, 0 executed"), "{stdout}");
    assert_eq!(read(&part.join("results.csv")), reference);

    // another spec on the same directory is refused
    let other = full.with_file_name("other_spec.toml");
    let text = read(Path::new(SPEC))
        .replace("seed = 7", "seed = 8")
        .replace(
            "\"../worlds/paper_tank.toml\"",
            &format!("\"{}/worlds/paper_tank.toml\"", env!("CARGO_MANIFEST_DIR")),
        );
    std::fs::write(&other, text).unwrap();
    let (code, _, err) = flotilla(&[
        "sweep",
        other.to_str().unwrap(),
        "--out",
        part.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("different sweep spec"), "{err}");
    assert_eq!(read(&part.join("results.csv")), reference);
}

#[test]
fn merged_shards_equal_the_unsharded_sweep() {
    let full = dir("shard_full");
    sweep(&full, &[]);
    let root = dir("shards");
    let s0 = root.join("shard0");
    let s1 = root.join("shard1");
    let o0 = sweep(&s0, &["--shard", "0/2"]);
    assert!(o0.contains("8 runs in the sweep, 4 in this shard"), "{o0}");
    let rows0 = read(&s0.join("results.csv"));
    assert!(csv::Reader::from_reader(rows0.as_bytes())
        .records()
        .all(|r| r.unwrap()[0].parse::<u64>().unwrap() % 2 == 0));

    // one shard alone: the other's runs are reported missing
    let lone = root.join("lone");
    let (code, err) = merge(&[&s0], &lone);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("4 of 8 runs missing: 1, 3, 5, 7"), "{err}");

    sweep(&s1, &["--shard", "1/2"]);
    // the same shard twice: duplicates
    let (code, err) = merge(&[&s1, &s1], &lone);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("appears in both"), "{err}");

    let merged = root.join("merged");
    let (code, err) = merge(&[&s0, &s1], &merged);
    assert_eq!(code, 0, "{err}");
    for f in ["results.csv", "summary.md", "heatmap_success_rate.svg"] {
        assert_eq!(read(&merged.join(f)), read(&full.join(f)), "{f}");
    }
}

#[test]
fn heatmaps_have_a_rect_per_cell_per_controller() {
    let d = dir("heatmaps");
    sweep(&d, &[]);
    for metric in ["success_rate", "tracking_rms_settled_m", "slack_fraction"] {
        let svg = read(&d.join(format!("heatmap_{metric}.svg")));
        assert!(
            svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"),
            "{metric}"
        );
        // the background plus 2 × 2 cells for each of the 2 controllers
        assert_eq!(svg.matches("<rect").count(), 1 + 4 * 2, "{metric}");
        for label in ["load_mass", "slack", "geometric", "formation_pd"] {
            assert!(svg.contains(label), "{metric}: {label}");
        }
    }
}

#[test]
fn bad_shards_and_jobs_are_refused() {
    let d = dir("bad_shard");
    for (args, needle) in [
        (vec!["--shard", "3/2"], "0 ≤ K < N"),
        (vec!["--shard", "1/0"], "N must be ≥ 1"),
        (vec!["--shard", "x"], "K/N"),
        (vec!["--jobs", "0"], "--jobs"),
    ] {
        let mut a = vec!["sweep", SPEC, "--out", d.to_str().unwrap()];
        a.extend(args.iter());
        let (code, _, err) = flotilla(&a);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(
            err.contains(needle) && !err.contains("panicked"),
            "{args:?}: {err}"
        );
    }
    assert!(!d.join("results.csv").exists());
}

/// A copy of shard directory `src` at `dst` whose results.csv has `column` of its first data
/// row replaced by `value(old)`; the run index of that row.
fn tampered(src: &Path, dst: &Path, column: &str, value: impl Fn(&str) -> String) -> String {
    let _ = std::fs::remove_dir_all(dst);
    std::fs::create_dir_all(dst).unwrap();
    for e in std::fs::read_dir(src).unwrap() {
        let e = e.unwrap();
        if e.file_type().unwrap().is_file() {
            std::fs::copy(e.path(), dst.join(e.file_name())).unwrap();
        }
    }
    let text = read(&dst.join("results.csv"));
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .from_reader(text.as_bytes());
    let mut rows: Vec<csv::StringRecord> = reader.records().map(|r| r.unwrap()).collect();
    let k = rows[0].iter().position(|h| h == column).unwrap();
    let mut row: Vec<String> = rows[1].iter().map(str::to_string).collect();
    row[k] = value(&row[k]);
    rows[1] = csv::StringRecord::from(row);
    let mut w = csv::Writer::from_path(dst.join("results.csv")).unwrap();
    for r in &rows {
        w.write_record(r).unwrap();
    }
    w.flush().unwrap();
    rows[1][0].to_string()
}

#[test]
fn merge_refuses_rows_the_spec_cannot_have_produced_and_an_out_that_is_a_shard() {
    let root = dir("merge_tamper");
    let (s0, s1) = (root.join("shard0"), root.join("shard1"));
    sweep(&s0, &["--shard", "0/2"]);
    sweep(&s1, &["--shard", "1/2"]);
    for (column, value, needle) in [
        (
            "controller",
            "mpc",
            "`controller` is `mpc`, the spec's is `geometric`",
        ),
        ("seed", "12345", "`seed` is `12345`, the spec's is"),
        ("load_mass", "0.5", "`load_mass` is `0.5`, the spec's is"),
        ("success", "flip", "by `[success]` on the row's own metrics"),
    ] {
        let bad = root.join(format!("bad_{column}"));
        let run = tampered(&s0, &bad, column, |old| match value {
            "flip" if old == "true" => "false".into(),
            "flip" => "true".into(),
            v => v.into(),
        });
        let (code, err) = merge(&[&bad, &s1], &root.join("merged"));
        assert_eq!(code, 2, "{column}: {err}");
        let at = format!("bad_{column}/results.csv:2: run {run}: ");
        assert!(err.contains(&at) && err.contains(needle), "{column}: {err}");
    }
    // a shard's row that is not the shard's (run 1 in shard 0/2)
    let foreign = root.join("foreign");
    tampered(&s0, &foreign, "run", |_| "1".into());
    let (code, err) = merge(&[&foreign], &root.join("merged"));
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("run 1 is not one of shard 0/2's runs"),
        "{err}"
    );
    // --out naming one of the inputs would overwrite it
    let before = read(&s0.join("results.csv"));
    let (code, err) = merge(&[&s0, &s1], &s0);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("is one of the shards being merged"), "{err}");
    assert_eq!(read(&s0.join("results.csv")), before);
}
