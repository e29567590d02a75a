//! `run.mcap`: a run's log as an MCAP file that Foxglove (and the other MCAP tools) open and
//! plot. Every channel has message encoding `json` and a schema of encoding `jsonschema`; one
//! message per log row on each channel, log and publish time = sim time in ns. Topics:
//!
//! | topic | schema | fields |
//! |---|---|---|
//! | `/reference`, `/load/pose`, `/vehicle/<i>/pose` | `foxglove.PoseInFrame` | timestamp, frame_id `world`, position, orientation (yaw about +z) |
//! | `/load/twist`, `/vehicle/<i>/twist` | `flotilla.Twist2` | vx, vy (m/s, world frame), yaw_rate (rad/s) |
//! | `/vehicle/<i>/command` | `flotilla.Command` | f_req, tau_req, f_app, tau_app, saturated |
//! | `/cable/<i>` | `flotilla.Cable` | length (m), tension (N), state (`taut`, `slack`, `broken`) |
//! | `/cable/<i>` of a chain cable | `flotilla.ChainCable` | the same, and load_tension (N), max_tension (N), bow (m), points (the free nodes' [x, y], m) |
//! | `/tracking` | `flotilla.Tracking` | error (m), heading_error (rad, wrapped) |
//! | `/controller/diagnostics` | `flotilla.Diagnostics` | the controller's diagnostics, when it has any |
//! | `/sea` | `flotilla.Sea` | the sea at the load, when the world has one: `load_water_u`, `load_water_v` (m/s, with a current or waves), `load_eta` (m, with waves), `wind_u`, `wind_v` (m/s, with wind) |
//! | `/obstacles` | `flotilla.Obstacles` | one message at the first row, when the world has obstacles: each one's shape and outline (its corners' [x, y], m; a circle's as a 48-gon) |
//!
//! Written uncompressed (the crate is built without its zstd and lz4 features), with chunks and
//! a summary so readers can seek. Non-finite numbers become `null`.

use std::collections::BTreeMap;
use std::f64::consts::PI;
use std::io::{BufWriter, Write as _};
use std::path::Path;

use serde_json::{json, Value};

use super::error::{write_error, ReportError};
use crate::runlog::{BodySeries, RunLog};
use crate::world::Obstacle;

fn mcap_error(e: mcap::McapError, out: &Path) -> ReportError {
    match e {
        mcap::McapError::Io(e) => write_error(out)(e),
        // the writer only fails on its own bookkeeping otherwise (a full channel table, ...)
        e => ReportError::Format(format!("mcap: {e}")),
    }
}

fn number() -> Value {
    json!({ "type": ["number", "null"] })
}

fn object(title: &str, fields: &[(&str, Value)]) -> Value {
    let props: serde_json::Map<String, Value> = fields
        .iter()
        .map(|(k, v)| (k.to_string(), v.clone()))
        .collect();
    json!({ "title": title, "type": "object", "properties": props })
}

fn pose_schema() -> Value {
    let xyz = |names: &[&str]| {
        object(
            "",
            &names.iter().map(|n| (*n, number())).collect::<Vec<_>>(),
        )
    };
    object(
        "foxglove.PoseInFrame",
        &[
            (
                "timestamp",
                object(
                    "time",
                    &[
                        ("sec", json!({"type": "integer"})),
                        ("nsec", json!({"type": "integer"})),
                    ],
                ),
            ),
            ("frame_id", json!({"type": "string"})),
            (
                "pose",
                object(
                    "foxglove.Pose",
                    &[
                        ("position", xyz(&["x", "y", "z"])),
                        ("orientation", xyz(&["x", "y", "z", "w"])),
                    ],
                ),
            ),
        ],
    )
}

fn numbers_schema(title: &str, names: &[&str]) -> Value {
    object(
        title,
        &names.iter().map(|n| (*n, number())).collect::<Vec<_>>(),
    )
}

/// Row `i` of named series as one object, {name: value}.
fn row_of(series: &[(String, Vec<f64>)], i: usize) -> Value {
    Value::Object(
        series
            .iter()
            .map(|(n, v)| (n.clone(), json!(v[i])))
            .collect(),
    )
}

/// The sim time `t` (s) in ns, as MCAP log times; negative or non-finite times clamp to 0.
pub fn log_time_ns(t: f64) -> u64 {
    if t.is_finite() && t > 0.0 {
        (t * 1e9).round() as u64
    } else {
        0
    }
}

fn pose_msg(ns: u64, x: f64, y: f64, heading: f64) -> Value {
    let (s, c) = (0.5 * heading).sin_cos();
    json!({
        "timestamp": { "sec": ns / 1_000_000_000, "nsec": ns % 1_000_000_000 },
        "frame_id": "world",
        "pose": {
            "position": { "x": x, "y": y, "z": 0.0 },
            "orientation": { "x": 0.0, "y": 0.0, "z": s, "w": c },
        },
    })
}

/// What a channel's message at row `i` is.
type Message<'a> = Box<dyn Fn(usize, u64) -> Value + 'a>;

struct Channel<'a> {
    topic: String,
    schema: u16,
    message: Message<'a>,
}

/// The pose and twist messages of one body.
fn body(b: &BodySeries) -> (Message<'_>, Message<'_>) {
    (
        Box::new(move |i, ns| pose_msg(ns, b.x[i], b.y[i], b.heading[i])),
        Box::new(move |i, _| json!({ "vx": b.vx[i], "vy": b.vy[i], "yaw_rate": b.r[i] })),
    )
}

/// What [`write_mcap`] wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct McapSummary {
    pub channels: usize,
    pub messages: u64,
    pub bytes: u64,
}

/// Writes `log` as MCAP to `out`.
pub fn write_mcap<'a>(
    log: &'a RunLog,
    obstacles: &[Obstacle],
    out: &Path,
) -> Result<McapSummary, ReportError> {
    let file = std::fs::File::create(out).map_err(write_error(out))?;
    let mcap_error = |e| mcap_error(e, out);
    let mut w = mcap::WriteOptions::new()
        .compression(None)
        .profile("")
        .library(concat!("flotilla ", env!("CARGO_PKG_VERSION")))
        .create(BufWriter::new(file))
        .map_err(mcap_error)?;
    let mut schema = |name: &str, s: Value| {
        w.add_schema(name, "jsonschema", s.to_string().as_bytes())
            .map_err(mcap_error)
    };
    let pose = schema("foxglove.PoseInFrame", pose_schema())?;
    let twist = schema(
        "flotilla.Twist2",
        numbers_schema("flotilla.Twist2", &["vx", "vy", "yaw_rate"]),
    )?;
    let command = schema(
        "flotilla.Command",
        object(
            "flotilla.Command",
            &[
                ("f_req", number()),
                ("tau_req", number()),
                ("f_app", number()),
                ("tau_app", number()),
                ("saturated", json!({"type": "boolean"})),
            ],
        ),
    )?;
    // a chain cable's message is a rope's with the line's own readings added
    let cable_fields = [
        ("length", number()),
        ("tension", number()),
        (
            "state",
            json!({"type": "string", "enum": ["taut", "slack", "broken"]}),
        ),
    ];
    let chain_fields = [
        ("load_tension", number()),
        ("max_tension", number()),
        ("bow", number()),
        (
            "points",
            json!({"type": "array", "items": {"type": "array", "items": number()}}),
        ),
    ];
    let cable = schema("flotilla.Cable", object("flotilla.Cable", &cable_fields))?;
    let chain_cable = schema(
        "flotilla.ChainCable",
        object(
            "flotilla.ChainCable",
            &[&cable_fields[..], &chain_fields[..]].concat(),
        ),
    )?;
    let tracking = schema(
        "flotilla.Tracking",
        numbers_schema("flotilla.Tracking", &["error", "heading_error"]),
    )?;
    // a channel of named numbers (`numbers_schema`), when there are any
    let mut named = |title: &str, series: &[(String, Vec<f64>)]| {
        let names: Vec<&str> = series.iter().map(|(n, _)| n.as_str()).collect();
        if names.is_empty() {
            Ok(None)
        } else {
            schema(title, numbers_schema(title, &names)).map(Some)
        }
    };
    let diagnostics = named("flotilla.Diagnostics", &log.diagnostics)?;
    let sea = named("flotilla.Sea", &log.sea)?;

    let obstacles_schema = if obstacles.is_empty() {
        None
    } else {
        Some(schema(
            "flotilla.Obstacles",
            object(
                "flotilla.Obstacles",
                &[(
                    "obstacles",
                    json!({ "type": "array", "items": { "type": "object" } }),
                )],
            ),
        )?)
    };
    let mut channels: Vec<Channel<'_>> = Vec::new();
    let mut add = |topic: String, schema: u16, message: Message<'a>| {
        channels.push(Channel {
            topic,
            schema,
            message,
        })
    };
    add(
        "/reference".into(),
        pose,
        Box::new(|i, ns| pose_msg(ns, log.ref_x[i], log.ref_y[i], log.ref_heading[i])),
    );
    let (p, v) = body(&log.load);
    add("/load/pose".into(), pose, p);
    add("/load/twist".into(), twist, v);
    for (k, veh) in log.vehicles.iter().enumerate() {
        let (p, v) = body(&veh.body);
        add(format!("/vehicle/{k}/pose"), pose, p);
        add(format!("/vehicle/{k}/twist"), twist, v);
        add(
            format!("/vehicle/{k}/command"),
            command,
            Box::new(move |i, _| {
                json!({
                    "f_req": veh.f_req[i],
                    "tau_req": veh.tau_req[i],
                    "f_app": veh.f_app[i],
                    "tau_app": veh.tau_app[i],
                    "saturated": veh.saturated[i] != 0.0,
                })
            }),
        );
    }
    for (k, c) in log.cables.iter().enumerate() {
        let rope = move |i: usize| json!({ "length": c.length[i], "tension": c.tension[i], "state": c.state[i].as_str() });
        match &c.chain {
            None => add(format!("/cable/{k}"), cable, Box::new(move |i, _| rope(i))),
            Some(ch) => add(
                format!("/cable/{k}"),
                chain_cable,
                Box::new(move |i, _| {
                    let mut m = rope(i);
                    m["load_tension"] = json!(ch.load_tension[i]);
                    m["max_tension"] = json!(ch.max_tension[i]);
                    m["bow"] = json!(ch.bow[i]);
                    m["points"] = json!(ch
                        .nodes
                        .iter()
                        .map(|(x, y)| [x[i], y[i]])
                        .collect::<Vec<_>>());
                    m
                }),
            ),
        }
    }
    add(
        "/tracking".into(),
        tracking,
        Box::new(|i, _| {
            let e = (log.load.x[i] - log.ref_x[i]).hypot(log.load.y[i] - log.ref_y[i]);
            let h = (log.load.heading[i] - log.ref_heading[i] + PI).rem_euclid(2.0 * PI) - PI;
            json!({ "error": e, "heading_error": h })
        }),
    );
    if let Some(d) = diagnostics {
        add(
            "/controller/diagnostics".into(),
            d,
            Box::new(|i, _| row_of(&log.diagnostics, i)),
        );
    }

    if let Some(s) = sea {
        add("/sea".into(), s, Box::new(|i, _| row_of(&log.sea, i)));
    }

    let meta = BTreeMap::new();
    let ids: Vec<u16> = channels
        .iter()
        .map(|c| w.add_channel(c.schema, &c.topic, "json", &meta))
        .collect::<Result<_, _>>()
        .map_err(mcap_error)?;
    let mut messages = 0u64;
    if !obstacles.is_empty() {
        // the obstacles do not move: one message, at the first row's time
        let s = obstacles_schema.expect("made when there are obstacles");
        let id = w
            .add_channel(s, "/obstacles", "json", &meta)
            .map_err(mcap_error)?;
        let ns = log.t.first().map_or(0, |t| log_time_ns(*t));
        let data = json!({
            "obstacles": obstacles
                .iter()
                .map(|o| json!({ "shape": o.kind(), "outline": o.outline() }))
                .collect::<Vec<_>>()
        })
        .to_string();
        w.write_to_known_channel(
            &mcap::records::MessageHeader {
                channel_id: id,
                sequence: 0,
                log_time: ns,
                publish_time: ns,
            },
            data.as_bytes(),
        )
        .map_err(mcap_error)?;
        messages += 1;
    }
    for i in 0..log.len() {
        let ns = log_time_ns(log.t[i]);
        for (c, &id) in channels.iter().zip(&ids) {
            let data = (c.message)(i, ns).to_string();
            w.write_to_known_channel(
                &mcap::records::MessageHeader {
                    channel_id: id,
                    sequence: i as u32,
                    log_time: ns,
                    publish_time: ns,
                },
                data.as_bytes(),
            )
            .map_err(mcap_error)?;
            messages += 1;
        }
    }
    w.finish().map_err(mcap_error)?;
    w.into_inner().flush().map_err(write_error(out))?;
    let bytes = std::fs::metadata(out).map_err(write_error(out))?.len();
    Ok(McapSummary {
        channels: channels.len() + usize::from(!obstacles.is_empty()),
        messages,
        bytes,
    })
}
