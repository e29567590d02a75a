//! Pins `flotilla run --mcap` (`report::mcap`): `run.mcap`, read back with the `mcap` crate,
//! holds the documented topics (`/reference`, `/load/pose`, `/load/twist`, per vehicle
//! `/vehicle/<i>/{pose,twist,command}`, per cable `/cable/<i>`, `/tracking`,
//! `/controller/diagnostics`), each with message encoding `json` and a `jsonschema` schema
//! (`foxglove.PoseInFrame` for poses); one message per log row on every channel, log times the
//! log's `t` in ns, and values equal to the log's; the summary's statistics agree; a world
//! with waves and wind adds `/sea`, the log's sea columns row for row. `--mcap` with
//! `--no-log` is refused with exit code 2.

use crate::common;

use std::collections::BTreeMap;
use std::path::Path;

use flotilla::runlog::RunLog;

#[test]
fn run_mcap_matches_the_log() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("mcap_run");
    let _ = std::fs::remove_dir_all(&dir);
    let (code, out, err) = common::flotilla(&[
        "run",
        concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/slack_start.toml"),
        "--duration",
        "4",
        "--set",
        "simulation.settle_time=1.0",
        "--out",
        &dir.display().to_string(),
        "--mcap",
    ]);
    assert_eq!(code, 0, "{out}{err}");
    assert!(out.contains("wrote run.mcap"), "{out}");
    let log = RunLog::read(&dir.join("log.csv")).unwrap();
    let rows = log.len() as u64;
    assert_eq!(rows, 81, "4 s at 20 Hz");
    let bytes = std::fs::read(dir.join("run.mcap")).unwrap();

    let mut per_topic: BTreeMap<String, Vec<mcap::Message>> = BTreeMap::new();
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        assert_eq!(m.channel.message_encoding, "json");
        let schema = m
            .channel
            .schema
            .as_ref()
            .expect("every channel has a schema");
        assert_eq!(schema.encoding, "jsonschema");
        serde_json::from_slice::<serde_json::Value>(&schema.data).expect("the schema is JSON");
        per_topic
            .entry(m.channel.topic.clone())
            .or_default()
            .push(m);
    }
    let mut expected: Vec<String> = [
        "/reference",
        "/load/pose",
        "/load/twist",
        "/tracking",
        "/controller/diagnostics",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    for i in 0..2 {
        for k in ["pose", "twist", "command"] {
            expected.push(format!("/vehicle/{i}/{k}"));
        }
        expected.push(format!("/cable/{i}"));
    }
    expected.sort();
    assert_eq!(per_topic.keys().cloned().collect::<Vec<_>>(), expected);

    let ns = |t: f64| (t * 1e9).round() as u64;
    for (topic, msgs) in &per_topic {
        assert_eq!(msgs.len() as u64, rows, "{topic}");
        for (m, t) in msgs.iter().zip(&log.t) {
            assert_eq!(m.log_time, ns(*t), "{topic}");
            assert_eq!(m.publish_time, m.log_time);
        }
    }
    let json = |topic: &str, i: usize| -> serde_json::Value {
        serde_json::from_slice(&per_topic[topic][i].data).unwrap()
    };
    let k = 40;
    let pose = json("/vehicle/1/pose", k);
    assert_eq!(
        per_topic["/vehicle/1/pose"][k]
            .channel
            .schema
            .as_ref()
            .unwrap()
            .name,
        "foxglove.PoseInFrame"
    );
    assert_eq!(pose["frame_id"], "world");
    assert_eq!(pose["pose"]["position"]["x"], log.vehicles[1].body.x[k]);
    assert_eq!(pose["pose"]["position"]["y"], log.vehicles[1].body.y[k]);
    let (qz, qw) = (
        pose["pose"]["orientation"]["z"].as_f64().unwrap(),
        pose["pose"]["orientation"]["w"].as_f64().unwrap(),
    );
    let heading = log.vehicles[1].body.heading[k];
    assert!((2.0 * qz.atan2(qw) - heading).abs() < 1e-12);
    assert_eq!(
        pose["timestamp"]["sec"].as_u64().unwrap() * 1_000_000_000
            + pose["timestamp"]["nsec"].as_u64().unwrap(),
        ns(log.t[k])
    );
    let cmd = json("/vehicle/0/command", k);
    assert_eq!(cmd["f_app"], log.vehicles[0].f_app[k]);
    assert_eq!(cmd["tau_req"], log.vehicles[0].tau_req[k]);
    // the slack start: the cables begin slack and are taut later
    let states: Vec<String> = (0..log.len())
        .map(|i| json("/cable/0", i)["state"].as_str().unwrap().to_string())
        .collect();
    assert_eq!(states[0], "slack");
    assert!(states.iter().any(|s| s == "taut"));
    assert_eq!(json("/cable/1", k)["tension"], log.cables[1].tension[k]);

    let summary = mcap::Summary::read(&bytes).unwrap().expect("a summary");
    let stats = summary.stats.expect("statistics");
    assert_eq!(stats.message_count, rows * expected.len() as u64);
    assert_eq!(stats.channel_count as usize, expected.len());
    assert_eq!(stats.message_start_time, 0);
    assert_eq!(stats.message_end_time, ns(log.t[log.len() - 1]));
    assert_eq!(stats.message_end_time, 4_000_000_000);

    let (code, _, err) = common::flotilla(&[
        "run",
        concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/paper_tank.toml"),
        "--no-log",
        "--mcap",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("--mcap"), "{err}");
}

#[test]
fn the_sea_reaches_run_mcap_as_its_own_topic() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("mcap_sea");
    let _ = std::fs::remove_dir_all(&dir);
    let (code, out, err) = common::flotilla(&[
        "run",
        concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/paper_tank.toml"),
        "--duration",
        "2",
        "--set",
        "simulation.settle_time=1.0",
        "--set",
        "wind={speed=1.0,toward=0.5}",
        "--set",
        "water.waves={spectrum={kind=\"regular\",height=0.01,period=0.8},toward=0.3}",
        "--out",
        &dir.display().to_string(),
        "--mcap",
    ]);
    assert_eq!(code, 0, "{out}{err}");
    let log = RunLog::read(&dir.join("log.csv")).unwrap();
    let names: Vec<&str> = log.sea.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(
        names,
        [
            "load_water_u",
            "load_water_v",
            "load_eta",
            "wind_u",
            "wind_v"
        ]
    );
    let bytes = std::fs::read(dir.join("run.mcap")).unwrap();
    let sea: Vec<serde_json::Value> = mcap::MessageStream::new(&bytes)
        .unwrap()
        .map(|m| m.unwrap())
        .filter(|m| m.channel.topic == "/sea")
        .map(|m| serde_json::from_slice(&m.data).unwrap())
        .collect();
    assert_eq!(sea.len(), log.len());
    for (i, msg) in sea.iter().enumerate() {
        for (n, v) in &log.sea {
            assert_eq!(msg[n.as_str()], v[i], "{n} at row {i}");
        }
    }
}
