//! A run's whole `log.csv` as typed series (read with the Fig. 2 reader's column picker, so
//! there is one CSV parser): the reference, the load, every vehicle with its commands, every
//! cable, and the controller's diagnostics. The replay and the MCAP export read runs through it.

use std::path::Path;

use super::fig2::{count_indexed, read_columns, BodyCols, ReportError, Schema};
use crate::plant::CableCondition;

/// One body's pose and velocity over the log.
#[derive(Debug, Clone, Default)]
pub struct BodySeries {
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub heading: Vec<f64>,
    pub vx: Vec<f64>,
    pub vy: Vec<f64>,
    pub r: Vec<f64>,
}

/// One vehicle: its body and its requested and applied (surge force, yaw torque).
#[derive(Debug, Clone, Default)]
pub struct VehicleSeries {
    pub body: BodySeries,
    pub f_req: Vec<f64>,
    pub tau_req: Vec<f64>,
    pub f_app: Vec<f64>,
    pub tau_app: Vec<f64>,
    /// 1 when the command was saturated, else 0.
    pub saturated: Vec<f64>,
}

/// One cable: attach-point distance, tension and condition.
#[derive(Debug, Clone, Default)]
pub struct CableSeries {
    pub length: Vec<f64>,
    pub tension: Vec<f64>,
    pub state: Vec<CableCondition>,
}

/// Every column of a `log.csv`, one vector per column, all of the log's length.
#[derive(Debug, Clone, Default)]
pub struct RunLog {
    pub t: Vec<f64>,
    pub ref_x: Vec<f64>,
    pub ref_y: Vec<f64>,
    pub ref_heading: Vec<f64>,
    pub load: BodySeries,
    pub vehicles: Vec<VehicleSeries>,
    pub cables: Vec<CableSeries>,
    /// The controller's diagnostics (`d_<name>` columns) as (name without `d_`, values).
    pub diagnostics: Vec<(String, Vec<f64>)>,
}

struct Picked {
    t: usize,
    reference: [usize; 3],
    load: (BodyCols, usize),
    vehicles: Vec<((BodyCols, usize), [usize; 5])>,
    cables: Vec<(usize, usize, usize)>,
    diagnostics: Vec<(String, usize)>,
}

fn body(schema: &mut Schema<'_>, prefix: &str) -> Result<(BodyCols, usize), ReportError> {
    Ok((
        schema.body(prefix)?,
        schema.num(&format!("{prefix}_heading"))?,
    ))
}

impl RunLog {
    /// Reads the `log.csv` at `path`; errors name the file and the line or column.
    pub fn read(path: &Path) -> Result<RunLog, ReportError> {
        let mut c = read_columns(path, |s, names| {
            let n_vehicles = count_indexed(names, "v", "_x");
            let n_cables = count_indexed(names, "c", "_length");
            Ok(Picked {
                t: s.num("t")?,
                reference: [s.num("ref_x")?, s.num("ref_y")?, s.num("ref_heading")?],
                load: body(s, "load")?,
                vehicles: (0..n_vehicles)
                    .map(|i| {
                        let b = body(s, &format!("v{i}"))?;
                        let mut k = |what: &str| s.num(&format!("v{i}_{what}"));
                        let cmd = [
                            k("f_req")?,
                            k("tau_req")?,
                            k("f_app")?,
                            k("tau_app")?,
                            k("saturated")?,
                        ];
                        Ok((b, cmd))
                    })
                    .collect::<Result<_, ReportError>>()?,
                cables: (0..n_cables)
                    .map(|i| {
                        Ok((
                            s.num(&format!("c{i}_length"))?,
                            s.num(&format!("c{i}_tension"))?,
                            s.state(&format!("c{i}_state"))?,
                        ))
                    })
                    .collect::<Result<_, ReportError>>()?,
                diagnostics: names
                    .iter()
                    .filter_map(|n| n.strip_prefix("d_"))
                    .map(|d| Ok((d.to_string(), s.num(&format!("d_{d}"))?)))
                    .collect::<Result<_, ReportError>>()?,
            })
        })?;
        let p = &c.picked;
        let mut take = |i: usize| std::mem::take(&mut c.num[i]);
        let mut series = |(b, h): &(BodyCols, usize)| BodySeries {
            x: take(b.x),
            y: take(b.y),
            heading: take(*h),
            vx: take(b.vx),
            vy: take(b.vy),
            r: take(b.r),
        };
        let load = series(&p.load);
        let mut vehicles = Vec::with_capacity(p.vehicles.len());
        for (b, _) in &p.vehicles {
            vehicles.push(VehicleSeries {
                body: series(b),
                ..VehicleSeries::default()
            });
        }
        for (v, (_, [f_req, tau_req, f_app, tau_app, sat])) in vehicles.iter_mut().zip(&p.vehicles)
        {
            v.f_req = take(*f_req);
            v.tau_req = take(*tau_req);
            v.f_app = take(*f_app);
            v.tau_app = take(*tau_app);
            v.saturated = take(*sat);
        }
        let cables = p
            .cables
            .iter()
            .map(|&(length, tension, state)| CableSeries {
                length: take(length),
                tension: take(tension),
                state: std::mem::take(&mut c.states[state]),
            })
            .collect();
        Ok(RunLog {
            t: take(p.t),
            ref_x: take(p.reference[0]),
            ref_y: take(p.reference[1]),
            ref_heading: take(p.reference[2]),
            load,
            vehicles,
            cables,
            diagnostics: p
                .diagnostics
                .iter()
                .map(|(n, i)| (n.clone(), take(*i)))
                .collect(),
        })
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }
}
