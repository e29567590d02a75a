//! Pins what a run with chain cables writes beyond a rope's (issue 16): `log.csv` carries, per
//! chain cable, the load-end tension, the largest segment tension, the bow and every free
//! node's position (`c<i>_load_tension`, `c<i>_max_tension`, `c<i>_bow`, `c<i>_p<k>_{x,y}`),
//! consistent with each other (the bow is the nodes' largest distance from the chord between
//! the logged attach points; the largest tension bounds both step-mean end tensions), and a
//! broken chain logs zero tensions and `NaN` for its shape; `metrics.json` reports each chain's
//! peak load-end and segment tensions and its largest and mean bow (`null` for a rope);
//! `run.mcap` puts the readings and the nodes on `/cable/<i>` (`flotilla.ChainCable`); the
//! replay page carries the shapes it draws.

use crate::common;

use std::path::{Path, PathBuf};

use flotilla::runlog::RunLog;
use flotilla::world::{load_world, Pose2};

const WORLD: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/slack_start_chain.toml");

fn run(name: &str, extra: &[&str]) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    let d = dir.display().to_string();
    let mut args = vec![
        "run",
        WORLD,
        "--controller",
        "formation_pd",
        "--duration",
        "4",
        "--set",
        "simulation.settle_time=1.0",
        "--out",
        &d,
    ];
    args.extend_from_slice(extra);
    let (code, out, err) = common::flotilla(&args);
    assert_eq!(code, 0, "{out}{err}");
    assert!(
        out.contains("chain cables: largest segment tension"),
        "{out}"
    );
    dir
}

fn metrics(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("metrics.json")).unwrap()).unwrap()
}

#[test]
fn a_chain_run_logs_its_readings_and_shape_and_they_agree() {
    let dir = run("chain_outputs", &["--mcap", "--replay"]);
    let world = load_world(Path::new(WORLD), &[]).unwrap();
    let log = RunLog::read(&dir.join("log.csv")).unwrap();
    assert_eq!(log.len(), 81, "4 s at 20 Hz");
    let mut largest_bow = 0.0f64;
    let mut largest_max = 0.0f64;
    for (c, cable) in log.cables.iter().enumerate() {
        let ch = cable.chain.as_ref().expect("a chain cable's columns");
        assert_eq!(ch.nodes.len(), 19, "K = 20 segments: 19 free nodes");
        let v = &world.vehicles[c];
        // the chain starts on its chord, carrying nothing
        assert_eq!((ch.bow[0], ch.max_tension[0]), (0.0, 0.0));
        for i in 0..log.len() {
            // the readings bound each other
            assert!(ch.max_tension[i] >= cable.tension[i] - 1e-15, "row {i}");
            assert!(ch.max_tension[i] >= ch.load_tension[i] - 1e-15, "row {i}");
            assert!(ch.bow[i] >= 0.0);
            // the bow is the logged nodes' largest distance from the logged chord
            let pose = |b: &flotilla::runlog::BodySeries| Pose2 {
                x: b.x[i],
                y: b.y[i],
                heading: b.heading[i],
            };
            let a = pose(&log.vehicles[c].body).transform(v.cable.vehicle_attach);
            let b = pose(&log.load).transform(v.cable.load_point(&world.load));
            let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
            let chord = dx.hypot(dy);
            assert!(
                (chord - cable.length[i]).abs() < 1e-12,
                "row {i}: the chord"
            );
            let bow = ch
                .nodes
                .iter()
                .map(|(x, y)| ((x[i] - a[0]) * dy - (y[i] - a[1]) * dx).abs() / chord)
                .fold(0.0, f64::max);
            assert!(
                (bow - ch.bow[i]).abs() < 1e-12,
                "row {i}: bow {bow} from the nodes, {} logged",
                ch.bow[i]
            );
            // the line is never longer than its stretched length allows
            let mut path = 0.0;
            let mut prev = a;
            for (x, y) in &ch.nodes {
                path += (x[i] - prev[0]).hypot(y[i] - prev[1]);
                prev = [x[i], y[i]];
            }
            path += (b[0] - prev[0]).hypot(b[1] - prev[1]);
            assert!(
                path >= chord - 1e-12 && path < 1.01 * v.cable.length,
                "row {i}"
            );
        }
        largest_bow = largest_bow.max(ch.bow.iter().copied().fold(0.0, f64::max));
        largest_max = largest_max.max(ch.max_tension.iter().copied().fold(0.0, f64::max));
    }
    // the slack start's lines lie in curves, not on their chords (measured 0.030 m)
    assert!(largest_bow > 0.025, "largest logged bow {largest_bow}");

    // metrics: every step's figures bound the 20 Hz log's
    let m = metrics(&dir);
    let bow = m["max_bow_m"]
        .as_f64()
        .expect("a chain world reports its bow");
    let seg = m["peak_segment_tension_n"].as_f64().unwrap();
    assert!(bow >= largest_bow && bow < 0.3, "{bow} vs {largest_bow}");
    assert!(seg >= largest_max && seg >= m["peak_tension_n"].as_f64().unwrap());
    for c in m["cables"].as_array().unwrap() {
        let mean = c["mean_bow_m"].as_f64().unwrap();
        assert!(mean > 0.0 && mean <= c["max_bow_m"].as_f64().unwrap());
        assert!(c["peak_load_tension_n"].as_f64().unwrap() <= seg);
    }

    // MCAP: the chain's readings and nodes on /cable/<i>, equal to the log's
    let bytes = std::fs::read(dir.join("run.mcap")).unwrap();
    let mut seen = 0;
    for msg in mcap::MessageStream::new(&bytes).unwrap() {
        let msg = msg.unwrap();
        if msg.channel.topic != "/cable/1" {
            continue;
        }
        assert_eq!(
            msg.channel.schema.as_ref().unwrap().name,
            "flotilla.ChainCable"
        );
        let i = msg.sequence as usize;
        let v: serde_json::Value = serde_json::from_slice(&msg.data).unwrap();
        let ch = log.cables[1].chain.as_ref().unwrap();
        assert_eq!(v["bow"].as_f64(), Some(ch.bow[i]).filter(|b| b.is_finite()));
        assert_eq!(v["max_tension"].as_f64(), Some(ch.max_tension[i]));
        let points = v["points"].as_array().unwrap();
        assert_eq!(points.len(), 19);
        assert_eq!(points[4][0].as_f64(), Some(ch.nodes[4].0[i]));
        assert_eq!(points[4][1].as_f64(), Some(ch.nodes[4].1[i]));
        seen += 1;
    }
    assert_eq!(seen, log.len());

    // the replay carries the shapes it draws
    let page = std::fs::read_to_string(dir.join("replay.html")).unwrap();
    assert!(page.contains("\"shape_nodes\":[19,19]"));
}

#[test]
fn a_broken_chain_logs_no_shape_and_a_rope_reports_no_bow() {
    // the snap off the slack start peaks at 0.28 N in the line (measured): a 0.1 N line breaks
    let dir = run(
        "chain_outputs_broken",
        &["--set", "vehicles.1.cable.breaking_load=0.1", "--replay"],
    );
    let log = RunLog::read(&dir.join("log.csv")).unwrap();
    let c = &log.cables[1];
    let ch = c.chain.as_ref().unwrap();
    let first = c
        .state
        .iter()
        .position(|s| *s == flotilla::plant::CableCondition::Broken)
        .expect("the line broke");
    for i in first + 1..log.len() {
        assert_eq!(c.state[i], flotilla::plant::CableCondition::Broken);
        assert_eq!(
            (c.tension[i], ch.load_tension[i], ch.max_tension[i]),
            (0.0, 0.0, 0.0)
        );
        assert!(ch.bow[i].is_nan());
        assert!(ch.nodes.iter().all(|(x, y)| x[i].is_nan() && y[i].is_nan()));
    }
    assert!(log.cables[0].chain.as_ref().unwrap().bow[first + 1].is_finite());
    assert_eq!(metrics(&dir)["cable_breaks"], 1);

    // a rope world: no chain columns, null chain metrics
    let rope = Path::new(env!("CARGO_TARGET_TMPDIR")).join("chain_outputs_rope");
    let _ = std::fs::remove_dir_all(&rope);
    let (code, out, err) = common::flotilla(&[
        "run",
        concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/slack_start.toml"),
        "--duration",
        "2",
        "--set",
        "simulation.settle_time=1.0",
        "--out",
        &rope.display().to_string(),
    ]);
    assert_eq!(code, 0, "{out}{err}");
    let header = std::fs::read_to_string(rope.join("log.csv")).unwrap();
    assert!(!header.lines().next().unwrap().contains("bow"));
    let m = metrics(&rope);
    assert!(m["max_bow_m"].is_null() && m["peak_segment_tension_n"].is_null());
    assert!(m["cables"][0]["mean_bow_m"].is_null());
}
