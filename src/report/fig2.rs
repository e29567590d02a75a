//! The six panels of the reference paper's Fig. 2, drawn as SVG from a run's `log.csv` (read
//! with [`RunLog`]): trajectories, yaw rates, speeds, cable lengths, torques and surge forces.
//! Cable samples are marked ○ when slack and × when broken. Drawing, decimation and the legend
//! are [`super::plot`]'s; the same log gives the same bytes.

use std::path::{Path, PathBuf};

pub use super::error::ReportError;
use super::plot::{
    finite_range, path_series, plottable, thin_markers, time_series, vehicle_color, write_panels,
    Dash, LegendEntry, LegendSample, Mark, Markers, Panel, DASHED, DOTTED, LOAD, OBSTACLE,
    REFERENCE,
};
use crate::plant::CableCondition;
use crate::runlog::{BodySeries, RunLog};
use crate::world::Obstacle;

/// Writes the six panels of the paper's Fig. 2 for the run whose log is `log_csv` into `out_dir`:
/// fig2_trajectories.svg (reference dotted, load solid, each vehicle; x east, y north, equal axis scale),
/// fig2_angular_velocities.svg (each vehicle's yaw rate r and the load's, rad/s vs t),
/// fig2_speeds.svg (each vehicle's and the load's speed |v|, m/s vs t),
/// fig2_cable_lengths.svg (distance between attach points per cable, m vs t, with the slack samples marked),
/// fig2_torques.svg (each vehicle's applied torque tau_app, dashed requested tau_req, N m vs t),
/// fig2_forces.svg (each vehicle's applied surge force f_app, dashed requested f_req, N vs t).
/// Returns the paths written.
///
/// `out_dir` is created if missing. A log with a header and no rows gives empty axes.
pub fn write_fig2(log_csv: &Path, out_dir: &Path) -> Result<Vec<PathBuf>, ReportError> {
    let log = RunLog::read(log_csv)?;
    // the world's obstacles, from the run's manifest beside the log (a bare log has none)
    let dir = log_csv.parent().unwrap_or(Path::new("."));
    let obstacles = if dir.join("manifest.json").exists() {
        super::replay::read_manifest(dir)?.world.obstacles
    } else {
        Vec::new()
    };
    let panels = [
        trajectories(&log, &obstacles),
        angular_velocities(&log),
        speeds(&log),
        cable_lengths(&log),
        wrench_panel(&log, Wrench::Torque),
        wrench_panel(&log, Wrench::Force),
    ];
    write_panels(&panels, out_dir)
}

fn over_time<'a>(log: &'a RunLog, values: impl Iterator<Item = f64> + 'a) -> Vec<Vec<(f64, f64)>> {
    time_series(log.t.iter().copied().zip(values))
}

fn speed(body: &BodySeries) -> impl Iterator<Item = f64> + '_ {
    body.vx.iter().zip(&body.vy).map(|(a, b)| a.hypot(*b))
}

fn time_panel(
    log: &RunLog,
    file: &'static str,
    title: &'static str,
    y_desc: &'static str,
) -> Panel {
    let mut p = Panel::new(file, title, "t (s)", y_desc);
    // the x axis of the time panels: the log's finite time span
    p.x_span = finite_range(log.t.iter().copied());
    p
}

fn trajectories(log: &RunLog, obstacles: &[Obstacle]) -> Panel {
    let mut p = Panel::new(
        "fig2_trajectories.svg",
        "Trajectories",
        "x, east (m)",
        "y, north (m)",
    );
    p.equal_axes = true;
    for (k, o) in obstacles.iter().enumerate() {
        let mut outline: Vec<(f64, f64)> = o.outline().iter().map(|c| (c[0], c[1])).collect();
        outline.push(outline[0]);
        let label = (k == 0).then(|| "obstacles".to_string());
        p.line(label, OBSTACLE, 2, Dash::Solid, vec![outline]);
    }
    p.line(
        Some("reference".into()),
        REFERENCE,
        2,
        DOTTED,
        path_series(&log.ref_x, &log.ref_y),
    );
    p.line(
        Some("load".into()),
        LOAD,
        2,
        Dash::Solid,
        path_series(&log.load.x, &log.load.y),
    );
    for (i, v) in log.vehicles.iter().enumerate() {
        p.line(
            Some(format!("vehicle {i}")),
            vehicle_color(i),
            1,
            Dash::Solid,
            path_series(&v.body.x, &v.body.y),
        );
    }
    p
}

/// A time panel with the load's signal (thick, black) and each vehicle's.
fn bodies_panel(
    mut p: Panel,
    log: &RunLog,
    signal: impl Fn(&RunLog, &BodySeries) -> Vec<Vec<(f64, f64)>>,
) -> Panel {
    p.line(
        Some("load".into()),
        LOAD,
        2,
        Dash::Solid,
        signal(log, &log.load),
    );
    for (i, v) in log.vehicles.iter().enumerate() {
        p.line(
            Some(format!("vehicle {i}")),
            vehicle_color(i),
            1,
            Dash::Solid,
            signal(log, &v.body),
        );
    }
    p
}

fn angular_velocities(log: &RunLog) -> Panel {
    let p = time_panel(
        log,
        "fig2_angular_velocities.svg",
        "Angular velocities",
        "yaw rate r (rad/s)",
    );
    bodies_panel(p, log, |log, b| over_time(log, b.r.iter().copied()))
}

fn speeds(log: &RunLog) -> Panel {
    let p = time_panel(log, "fig2_speeds.svg", "Speeds", "speed |v| (m/s)");
    bodies_panel(p, log, |log, b| over_time(log, speed(b)))
}

fn cable_lengths(log: &RunLog) -> Panel {
    let mut p = time_panel(
        log,
        "fig2_cable_lengths.svg",
        "Cable lengths (distance between attach points)",
        "length (m)",
    );
    // Cable i joins vehicle i to the load when there is one cable per vehicle.
    let per_vehicle = log.cables.len() == log.vehicles.len();
    let mut any = [false; 2];
    for (i, c) in log.cables.iter().enumerate() {
        let color = vehicle_color(i);
        let label = if per_vehicle {
            format!("vehicle {i}")
        } else {
            format!("cable {i}")
        };
        p.line(
            Some(label),
            color,
            1,
            Dash::Solid,
            over_time(log, c.length.iter().copied()),
        );
        for (k, (wanted, mark)) in [
            (CableCondition::Slack, Mark::Circle),
            (CableCondition::Broken, Mark::Cross),
        ]
        .into_iter()
        .enumerate()
        {
            let points: Vec<(f64, f64)> = log
                .t
                .iter()
                .zip(&c.length)
                .zip(&c.state)
                .filter(|((t, l), s)| **s == wanted && plottable(**t) && plottable(**l))
                .map(|((t, l), _)| (*t, *l))
                .collect();
            if points.is_empty() {
                continue;
            }
            any[k] = true;
            p.markers.push(Markers {
                color,
                mark,
                points: thin_markers(points, p.x_span, 4.0),
            });
        }
    }
    for (shown, text, mark) in [
        (any[0], "slack", Mark::Circle),
        (any[1], "broken", Mark::Cross),
    ] {
        if shown {
            p.legend.push(LegendEntry {
                text: text.into(),
                sample: LegendSample::Mark { color: LOAD, mark },
            });
        }
    }
    p
}

#[derive(Debug, Clone, Copy)]
enum Wrench {
    Torque,
    Force,
}

fn wrench_panel(log: &RunLog, which: Wrench) -> Panel {
    let mut p = match which {
        Wrench::Torque => time_panel(
            log,
            "fig2_torques.svg",
            "Yaw torques (applied solid, requested dashed)",
            "torque (N m)",
        ),
        Wrench::Force => time_panel(
            log,
            "fig2_forces.svg",
            "Surge forces (applied solid, requested dashed)",
            "force (N)",
        ),
    };
    for (i, v) in log.vehicles.iter().enumerate() {
        let (applied, requested) = match which {
            Wrench::Torque => (&v.tau_app, &v.tau_req),
            Wrench::Force => (&v.f_app, &v.f_req),
        };
        let color = vehicle_color(i);
        p.line(
            None,
            color,
            1,
            DASHED,
            over_time(log, requested.iter().copied()),
        );
        p.line(
            Some(format!("vehicle {i}")),
            color,
            1,
            Dash::Solid,
            over_time(log, applied.iter().copied()),
        );
    }
    if !log.vehicles.is_empty() {
        p.legend.push(LegendEntry {
            text: "requested".into(),
            sample: LegendSample::Line {
                color: LOAD,
                width: 1,
                dash: DASHED,
            },
        });
    }
    p
}
