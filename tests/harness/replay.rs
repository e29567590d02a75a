//! Pins the replay contract (`report::replay`, `flotilla run --replay`, `flotilla replay`,
//! `compare --replay`): `replay.html` is one self-contained page (no URL to fetch, the data
//! inline as JSON) whose geometry (tank, hulls, attach points) is the run manifest's world and
//! whose frames are the log decimated to at most 30 per simulated second; a 60 s paper-tank run
//! stays under 400 kB; several run directories, or the controllers of a comparison, are
//! overlaid one run each; snap and break events are found at the full log rate, so
//! decimation loses none; the sea at the load (water, waves' elevation, wind) rides along
//! where the world has one; a directory without a manifest is refused with exit code 2.

use crate::support::scratch;

use crate::common;
use crate::support;

use std::path::Path;

use flotilla::plant::{BodyState, CableCondition, CableState, PlantState};
use flotilla::report::replay::{render, Track};
use serde_json::Value;

fn paper_tank() -> String {
    concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/paper_tank.toml").to_string()
}

/// Runs the paper tank for `duration` s with extra arguments into `dir`.
fn run(dir: &Path, duration: &str, extra: &[&str]) -> String {
    let world = paper_tank();
    let dir_s = dir.display().to_string();
    let mut args = vec!["run", &world, "--duration", duration, "--out", &dir_s];
    args.extend_from_slice(&["--set", "simulation.settle_time=1.0"]);
    args.extend_from_slice(extra);
    let (code, out, err) = common::flotilla(&args);
    assert_eq!(code, 0, "{out}{err}");
    out
}

/// The JSON data embedded in a replay page.
fn data(html: &str) -> Value {
    let open = r#"<script id="data" type="application/json">"#;
    let start = html.find(open).expect("data element") + open.len();
    let len = html[start..]
        .find("</script>")
        .expect("closed data element");
    serde_json::from_str(&html[start..start + len]).expect("the data is JSON")
}

fn assert_self_contained(html: &str) {
    for needle in ["http://", "https://", "src=", "<link", "@import", "fetch("] {
        assert!(!html.contains(needle), "the page references `{needle}`");
    }
    assert!(html.contains("<canvas"));
}

#[test]
fn run_replay_is_self_contained_and_decimated_from_the_manifest_world() {
    let dir = scratch("replay_run");
    let out = run(&dir, "6", &["--replay"]);
    assert!(out.contains("wrote replay.html"), "{out}");
    let html = std::fs::read_to_string(dir.join("replay.html")).unwrap();
    assert_self_contained(&html);
    let d = data(&html);
    let w = support::paper();
    assert_eq!(d["tank"]["size"], serde_json::json!(w.tank.size));
    let r = &d["runs"][0];
    assert_eq!(d["runs"].as_array().unwrap().len(), 1);
    assert_eq!(r["label"], "geometric");
    assert_eq!(r["load_hull"], serde_json::to_value(w.load.hull).unwrap());
    assert_eq!(
        r["vehicle_hulls"][1],
        serde_json::to_value(w.vehicles[1].hull).unwrap()
    );
    assert_eq!(
        r["vehicle_attach"][0],
        serde_json::json!(w.vehicles[0].cable.vehicle_attach)
    );
    assert_eq!(r["load_attach"][0], serde_json::json!(w.load.tow_point));
    // the paper tank logs at 20 Hz: every row is a frame
    let t: Vec<f64> = serde_json::from_value(r["t"].clone()).unwrap();
    let rows = std::fs::read_to_string(dir.join("log.csv"))
        .unwrap()
        .lines()
        .count()
        - 1;
    assert_eq!(t.len(), rows);
    assert!((t[t.len() - 1] - 6.0).abs() < 1e-9);
    assert_eq!(r["load"].as_array().unwrap().len(), 3 * t.len());
    assert_eq!(r["vehicles"][1].as_array().unwrap().len(), 3 * t.len());
    assert_eq!(r["tension"][0].as_array().unwrap().len(), t.len());
    assert_eq!(r["state"][0].as_str().unwrap().len(), t.len());
    assert_eq!(r["error"].as_array().unwrap().len(), t.len());
    // the first frame is the load's start: 5 cm off the reference
    assert!((r["error"][0].as_f64().unwrap() - 0.05).abs() < 1e-3);

    // 120 Hz logging is decimated to 30 frames per simulated second
    let fast = scratch("replay_fast");
    run(
        &fast,
        "2",
        &["--replay", "--set", "simulation.log_rate=120"],
    );
    let d = data(&std::fs::read_to_string(fast.join("replay.html")).unwrap());
    let t: Vec<f64> = serde_json::from_value(d["runs"][0]["t"].clone()).unwrap();
    assert_eq!(t.len(), 61, "2 s at 30 fps");
}

#[test]
fn a_sixty_second_replay_stays_small() {
    let dir = scratch("replay_60s");
    // x from −1 to 1 m at 0.033 m/s: the reference lasts 60.6 s
    run(
        &dir,
        "60",
        &["--replay", "--set", "reference.speed_x=0.033"],
    );
    let size = std::fs::metadata(dir.join("replay.html")).unwrap().len();
    eprintln!("60 s paper-tank replay.html: {size} bytes");
    assert!(size < 400_000, "{size} bytes");
}

#[test]
fn replay_subcommand_overlays_run_directories_and_refuses_non_runs() {
    let a = scratch("replay_overlay_a");
    let b = scratch("replay_overlay_b");
    run(&a, "3", &[]);
    run(&b, "3", &["--controller", "formation_pd"]);
    let out = scratch("replay_overlay").join("both.html");
    let (code, stdout, err) = common::flotilla(&[
        "replay",
        &a.display().to_string(),
        &b.display().to_string(),
        "--out",
        &out.display().to_string(),
    ]);
    assert_eq!(code, 0, "{stdout}{err}");
    let d = data(&std::fs::read_to_string(&out).unwrap());
    let labels: Vec<&str> = d["runs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["label"].as_str().unwrap())
        .collect();
    assert_eq!(labels, ["geometric", "formation_pd"]);

    // one directory: replay.html beside its log
    let (code, _, err) = common::flotilla(&["replay", &a.display().to_string()]);
    assert_eq!(code, 0, "{err}");
    assert!(a.join("replay.html").is_file());

    let empty = scratch("replay_not_a_run");
    let (code, _, err) = common::flotilla(&["replay", &empty.display().to_string()]);
    assert_eq!(code, 2);
    assert!(err.contains("manifest.json"), "{err}");
}

#[test]
fn compare_replay_overlays_every_controller() {
    let dir = scratch("replay_compare");
    let (code, out, err) = common::flotilla(&[
        "compare",
        &paper_tank(),
        "--controllers",
        "geometric,formation_pd",
        "--set",
        "simulation.duration=3.0",
        "--set",
        "simulation.settle_time=1.0",
        "--replay",
        "--out",
        &dir.display().to_string(),
    ]);
    assert_eq!(code, 0, "{out}{err}");
    let html = std::fs::read_to_string(dir.join("replay.html")).unwrap();
    assert_self_contained(&html);
    let d = data(&html);
    let runs = d["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 2);
    assert_eq!(runs[1]["label"], "formation_pd");
    assert_eq!(runs[0]["t"].as_array().unwrap().len(), 61, "3 s at 20 Hz");
}

/// The world overrides of a sea: tank-scale waves and a mean wind.
const SEA: [&str; 4] = [
    "--set",
    "water.waves={spectrum={kind=\"jonswap\",hs=0.01,tp=0.8},toward=0.5}",
    "--set",
    "wind={speed=2.0,toward=1.0}",
];

#[test]
fn the_sea_reaches_the_replay_from_the_log_and_from_a_comparison() {
    // a still, windless world carries no sea
    let still = scratch("replay_still_sea");
    run(&still, "2", &["--replay"]);
    let d = data(&std::fs::read_to_string(still.join("replay.html")).unwrap());
    assert_eq!(d["runs"][0]["sea"], serde_json::json!({}));

    // waves and wind: each frame's sea is the log row's, to the page's rounding
    let dir = scratch("replay_sea");
    let mut extra = vec!["--replay"];
    extra.extend_from_slice(&SEA);
    run(&dir, "3", &extra);
    let html = std::fs::read_to_string(dir.join("replay.html")).unwrap();
    assert!(html.contains("water at the load") && html.contains("'wind '"));
    let sea = &data(&html)["runs"][0]["sea"];
    let log = std::fs::read_to_string(dir.join("log.csv")).unwrap();
    let mut lines = log.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| {
            l.split(',')
                .map(|v| v.parse().unwrap_or(f64::NAN))
                .collect()
        })
        .collect();
    let columns = [
        "load_water_u",
        "load_water_v",
        "load_eta",
        "wind_u",
        "wind_v",
    ];
    assert_eq!(sea.as_object().unwrap().len(), columns.len(), "{sea}");
    for c in columns {
        let k = header.iter().position(|h| *h == c).expect(c);
        let page: Vec<f64> = serde_json::from_value(sea[c].clone()).expect(c);
        assert_eq!(page.len(), rows.len(), "{c}: one value a frame at 20 Hz");
        // velocities to 1e-4 m/s, the elevation to 1e-5 m
        let half = if c == "load_eta" { 0.5e-5 } else { 0.5e-4 };
        for (p, row) in page.iter().zip(&rows) {
            assert!(
                (p - row[k]).abs() <= half * (1.0 + 1e-9),
                "{c}: {p} against {}",
                row[k]
            );
        }
        assert!(page.iter().any(|v| *v != 0.0), "{c} is all zero");
    }

    // a comparison records the same sea from its frames
    let cmp = scratch("replay_sea_compare");
    let mut args = vec![
        "compare".to_string(),
        paper_tank(),
        "--controllers".into(),
        "geometric".into(),
        "--set".into(),
        "simulation.duration=3.0".into(),
        "--set".into(),
        "simulation.settle_time=1.0".into(),
        "--replay".into(),
        "--out".into(),
        cmp.display().to_string(),
    ];
    args.extend(SEA.iter().map(|s| s.to_string()));
    let args: Vec<&str> = args.iter().map(|s| s.as_str()).collect();
    let (code, out, err) = common::flotilla(&args);
    assert_eq!(code, 0, "{out}{err}");
    let d = data(&std::fs::read_to_string(cmp.join("replay.html")).unwrap());
    let csea = &d["runs"][0]["sea"];
    for c in columns {
        assert_eq!(csea[c].as_array().map(|a| a.len()), Some(rows.len()), "{c}");
    }
    // the mean wind is the world's, whatever the seed
    assert_eq!(csea["wind_u"][0], sea["wind_u"][0]);
}

/// A 240 Hz synthetic track whose cable 0 is slack on (0.5 s, 0.51 s) — a 2-sample stretch
/// between two 30 fps frames — and whose cable 1 breaks at 1 s.
fn synthetic() -> Track {
    let w = support::paper();
    let mut track = Track::new("synthetic", &w);
    let r = w.reference.sample(0.0);
    for k in 0..=480 {
        let t = k as f64 / 240.0;
        let body = |x: f64, y: f64| BodyState {
            position: nalgebra::Vector2::new(x, y),
            heading: 0.3,
            ..BodyState::default()
        };
        let cable = |condition: CableCondition| CableState {
            length: 0.3,
            tension: if condition == CableCondition::Taut {
                0.01
            } else {
                0.0
            },
            condition,
            from_impulse: false,
            chain: None,
        };
        let slack = (121..=122).contains(&k);
        track.push(
            &PlantState {
                t,
                load: body(0.1 * t, 0.0),
                vehicles: vec![body(0.4, 0.2), body(0.4, -0.2)],
                cables: vec![
                    cable(if slack {
                        CableCondition::Slack
                    } else {
                        CableCondition::Taut
                    }),
                    cable(if t >= 1.0 {
                        CableCondition::Broken
                    } else {
                        CableCondition::Taut
                    }),
                ],
                new_contacts: 0,
                new_obstacle_contacts: 0,
                cable_nodes: vec![Vec::new(); 2],
            },
            &r,
        );
    }
    track
}

#[test]
fn snap_and_break_events_survive_decimation() {
    let html = render(&[synthetic()]).unwrap();
    let d = data(&html);
    let r = &d["runs"][0];
    assert_eq!(r["t"].as_array().unwrap().len(), 61, "2 s at 30 fps");
    let events = r["events"].as_array().unwrap();
    assert_eq!(events.len(), 2, "{events:?}");
    assert_eq!(events[0][1], 0);
    assert_eq!(events[0][2], "snap");
    assert!((events[0][0].as_f64().unwrap() - 123.0 / 240.0).abs() < 1e-4);
    assert_eq!(events[1][1], 1);
    assert_eq!(events[1][2], "break");
    assert!((events[1][0].as_f64().unwrap() - 1.0).abs() < 1e-9);
    // the marker sits midway along the cable (load tow point to vehicle stern)
    let (x, y) = (
        events[1][3].as_f64().unwrap(),
        events[1][4].as_f64().unwrap(),
    );
    assert!(x > 0.1 && x < 0.4 && y < 0.0 && y > -0.2, "({x}, {y})");
    let state = r["state"][1].as_str().unwrap();
    assert!(state.starts_with('t') && state.ends_with('b'));
    assert_eq!(d["peak_tension"].as_f64().unwrap(), 0.01);

    // a label cannot close the data element
    let mut t = synthetic();
    t.label = "</script><b>".into();
    let html = render(&[t]).unwrap();
    assert_eq!(data(&html)["runs"][0]["label"], "</script><b>");
    assert!(render(&[]).is_err());
}
