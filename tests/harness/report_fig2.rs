//! Pins `report::fig2::write_fig2` on a synthetic two-vehicle log with a slack stretch and an
//! unknown diagnostics column: it writes the six Fig. 2 panels as well-formed SVG, each with a
//! many-point line and the legend entry "vehicle 1", writes the same bytes for the same log, and
//! rejects a log without the `t` column with a `ReportError::Format` that names the column.
//! Also pins that a 60 s, 20 Hz log of eight chattering vehicles gives panels under 300 kB, and
//! that degenerate logs (header only, one row, NaN/inf values) give panels while a non-numeric
//! value, an empty file and a missing file give errors naming the line, column or file.

use crate::support::scratch;

use std::fmt::Write as _;

use flotilla::record::LogSchema;
use flotilla::report::fig2::{write_fig2, ReportError};

const PANELS: [&str; 6] = [
    "fig2_trajectories.svg",
    "fig2_angular_velocities.svg",
    "fig2_speeds.svg",
    "fig2_cable_lengths.svg",
    "fig2_torques.svg",
    "fig2_forces.svg",
];

/// `rows` rows at 20 Hz of `n` vehicles towing a load around a circle; cable 1 is slack for
/// 5 s ≤ t < 8 s. `drop` names a column to leave out; `chatter` makes the wrenches flip sign
/// every step (the worst case for file size).
fn synthetic_log(n: usize, n_rows: usize, drop: Option<&str>, chatter: bool) -> String {
    // the writer's own column list; the rows below push their values in its order
    let names = LogSchema::new(n, &["lyapunov".to_string()]).header();

    let mut rows: Vec<Vec<String>> = Vec::new();
    for step in 0..n_rows {
        let t = step as f64 * 0.05;
        let a = 0.1 * t;
        let (s, c) = a.sin_cos();
        let mut row: Vec<f64> = vec![
            t,
            10.0 * s,
            10.0 - 10.0 * c,
            a,
            10.0 * s - 0.2,
            10.0 - 10.0 * c,
            a,
            c,
            s,
            0.1 + 0.01 * (3.0 * t).sin(),
        ];
        for i in 0..n {
            let side = i as f64 - 0.5 * (n as f64 - 1.0);
            let (vs, vc) = (a + 0.3).sin_cos();
            let flip = if chatter && step % 2 == 1 { -1.0 } else { 1.0 };
            let f_req = flip * (20.0 + 5.0 * (t + i as f64).sin());
            let tau_req = flip * 2.0 * (0.7 * t + i as f64).cos();
            row.extend([
                12.0 * vs + side,
                10.0 - 12.0 * vc,
                a + 0.3,
                1.2 * vc,
                1.2 * vs,
                0.1 + 0.05 * (2.0 * t + i as f64).sin(),
                f_req,
                tau_req,
                f_req.min(23.0),
                tau_req.clamp(-1.5, 1.5),
                f64::from(u8::from(f_req > 23.0)),
            ]);
        }
        let mut row: Vec<String> = row.iter().map(|v| v.to_string()).collect();
        for i in 0..n {
            let slack = i == 1 && (5.0..8.0).contains(&t);
            let length = if slack { 1.8 + 0.1 * (t - 5.0) } else { 2.0 };
            row.push(length.to_string());
            row.push(if slack { "0" } else { "40.5" }.into());
            row.push(if slack { "slack" } else { "taut" }.into());
        }
        row.push((1.0 / (1.0 + t)).to_string());
        rows.push(row);
    }

    let keep: Vec<bool> = names.iter().map(|c| Some(c.as_str()) != drop).collect();
    let mut out = String::new();
    let mut line = |fields: &[String]| {
        let kept: Vec<&str> = fields
            .iter()
            .zip(&keep)
            .filter(|(_, k)| **k)
            .map(|(f, _)| f.as_str())
            .collect();
        writeln!(out, "{}", kept.join(",")).unwrap();
    };
    line(&names);
    for row in &rows {
        line(row);
    }
    out
}

/// The largest number of points in one `<polyline points="…">` or `<path d="…">`.
fn most_points(svg: &str) -> usize {
    let mut best = 0;
    for (open, attr) in [("<polyline", "points=\""), ("<path", " d=\"")] {
        for element in svg.split(open).skip(1) {
            let element = element.split('>').next().unwrap_or("");
            if let Some(start) = element.find(attr) {
                let value = &element[start + attr.len()..];
                let value = value.split('"').next().unwrap_or("");
                best = best.max(value.split_whitespace().count());
            }
        }
    }
    best
}

#[test]
fn writes_six_well_formed_deterministic_panels() {
    let dir = scratch("report_fig2_ok");
    let log = dir.join("log.csv");
    std::fs::write(&log, synthetic_log(2, 400, None, false)).unwrap();

    let first = write_fig2(&log, &dir.join("a")).expect("fig2 from a good log");
    assert_eq!(first.len(), 6);
    for (path, name) in first.iter().zip(PANELS) {
        assert_eq!(path, &dir.join("a").join(name));
        let svg = std::fs::read_to_string(path).unwrap();
        assert!(
            svg.starts_with("<svg") || svg.starts_with("<?xml"),
            "{name} does not start like SVG"
        );
        assert!(svg.trim_end().ends_with("</svg>"), "{name} is not closed");
        assert!(
            most_points(&svg) >= 50,
            "{name} has no line with many points"
        );
        assert!(svg.contains("vehicle 1"), "{name} lacks the legend entry");
        assert!(svg.contains("<text"), "{name} has no text");
    }
    let trajectories = std::fs::read_to_string(&first[0]).unwrap();
    assert!(trajectories.contains("reference"));
    assert!(trajectories.contains("load"));
    let cables = std::fs::read_to_string(&first[3]).unwrap();
    assert!(cables.contains("<circle"), "slack samples are not marked");

    let second = write_fig2(&log, &dir.join("b")).unwrap();
    for (a, b) in first.iter().zip(&second) {
        assert!(
            std::fs::read(a).unwrap() == std::fs::read(b).unwrap(),
            "{} differs between two runs on the same log",
            a.display()
        );
    }
}

#[test]
fn missing_time_column_is_a_format_error_naming_it() {
    let dir = scratch("report_fig2_no_t");
    let log = dir.join("log.csv");
    std::fs::write(&log, synthetic_log(2, 400, Some("t"), false)).unwrap();
    match write_fig2(&log, &dir.join("out")) {
        Err(ReportError::Format(msg)) => assert!(msg.contains("`t`"), "message: {msg}"),
        other => panic!("expected a Format error, got {other:?}"),
    }
}

#[test]
fn long_chattering_log_of_eight_vehicles_stays_small() {
    let dir = scratch("report_fig2_big");
    let log = dir.join("log.csv");
    std::fs::write(&log, synthetic_log(8, 1200, None, true)).unwrap();
    for path in write_fig2(&log, &dir.join("out")).unwrap() {
        let size = std::fs::metadata(&path).unwrap().len();
        assert!(size < 300_000, "{} is {size} bytes", path.display());
    }
}

#[test]
fn degenerate_logs_give_panels_or_errors_never_panics() {
    let dir = scratch("report_fig2_degenerate");
    let full = synthetic_log(2, 400, None, false);
    let mut lines: Vec<String> = full.lines().map(str::to_owned).collect();
    let write = |name: &str, text: String| {
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        path
    };

    // Header only, and a single row: empty or one-point axes.
    let header = write("header.csv", format!("{}\n", lines[0]));
    assert_eq!(write_fig2(&header, &dir.join("header")).unwrap().len(), 6);
    let one = write("one.csv", format!("{}\n{}\n", lines[0], lines[1]));
    assert_eq!(write_fig2(&one, &dir.join("one")).unwrap().len(), 6);

    // Non-finite values are skipped; a time that is not after the last one is an error (a
    // log's rows go forward in time).
    let timed = lines.clone();
    for line in lines.iter_mut().skip(100).take(20) {
        *line = line
            .split(',')
            .enumerate()
            .map(|(k, f)| match (k % 3, f.parse::<f64>().is_ok()) {
                _ if k == 0 => f,
                (0, true) => "NaN",
                (1, true) => "-inf",
                _ => f,
            })
            .collect::<Vec<_>>()
            .join(",");
    }
    // (every row ends with its newline, as the writer's do: a last row without one is torn)
    let nan = write("nan.csv", lines.join("\n") + "\n");
    for path in write_fig2(&nan, &dir.join("nan")).unwrap() {
        let svg = std::fs::read_to_string(path).unwrap();
        assert!(!svg.contains("NaN") && !svg.contains("inf"));
    }
    let mut nan_time = timed;
    let (_, rest) = nan_time[100].split_once(',').unwrap();
    nan_time[100] = format!("NaN,{rest}"); // the time is the first column
    let nan_time = write("nan_time.csv", nan_time.join("\n") + "\n");
    let e = write_fig2(&nan_time, &dir.join("nan_time")).unwrap_err();
    assert!(e.to_string().contains("line 101: time NaN s"), "{e}");

    // A non-numeric value names its line and column; an empty file is a format error too.
    let mut bad: Vec<String> = full.lines().map(str::to_owned).collect();
    let fields: Vec<&str> = bad[7].split(',').collect();
    let mut fields: Vec<String> = fields.iter().map(|f| f.to_string()).collect();
    fields[4] = "oops".into();
    bad[7] = fields.join(",");
    let bad = write("bad.csv", bad.join("\n"));
    match write_fig2(&bad, &dir.join("bad")) {
        Err(ReportError::Format(msg)) => {
            assert!(msg.contains("line 8") && msg.contains("`load_x`"), "{msg}")
        }
        other => panic!("expected a Format error, got {other:?}"),
    }
    let empty = write("empty.csv", String::new());
    assert!(matches!(
        write_fig2(&empty, &dir.join("empty")),
        Err(ReportError::Format(_))
    ));
    let missing = dir.join("no_such_log.csv");
    match write_fig2(&missing, &dir.join("missing")) {
        Err(ReportError::Io(e)) => assert!(e.to_string().contains("no_such_log.csv"), "{e}"),
        other => panic!("expected an Io error, got {other:?}"),
    }
}
