//! `summary.md` and the heatmaps: the rows of `results.csv` parsed into a [`Table`] of
//! controller, cell, success and the key metrics, then per controller and cell the runs, the
//! success rate, and the median and p90 of each key metric.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use super::results::Row;
use super::{io_err, spec, Plan, SweepError};
use crate::compare::median;

/// The parsed rows: controller, cell, success and the numeric columns.
pub(crate) struct Table {
    rows: Vec<(String, u64, bool, Vec<f64>)>,
    names: Vec<String>,
}

/// The metrics summary.md and the heatmaps report, with their labels.
const KEY_METRICS: [(&str, &str); 5] = [
    ("tracking_rms_settled_m", "settled RMS (m)"),
    ("tracking_max_m", "max error (m)"),
    ("slack_fraction", "slack fraction"),
    ("peak_tension_n", "peak tension (N)"),
    ("thrust_effort_ns", "effort (N s)"),
];

impl Table {
    pub(crate) fn new(header: &[String], rows: &BTreeMap<u64, Row>) -> Table {
        let names: Vec<&str> = KEY_METRICS.iter().map(|(k, _)| *k).collect();
        Table::with(header, rows, &names)
    }

    /// The table of `metrics` (numeric columns) instead of the key metrics.
    pub(crate) fn with(header: &[String], rows: &BTreeMap<u64, Row>, metrics: &[&str]) -> Table {
        let col = |n: &str| header.iter().position(|h| h == n);
        let (c_ctrl, c_cell, c_ok) = (col("controller"), col("cell"), col("success"));
        let metric_cols: Vec<Option<usize>> = metrics.iter().map(|k| col(k)).collect();
        let rows = rows
            .values()
            .map(|f| {
                let get = |c: Option<usize>| c.and_then(|c| f.get(c)).unwrap_or("");
                (
                    get(c_ctrl).to_string(),
                    get(c_cell).parse().unwrap_or(u64::MAX),
                    get(c_ok) == "true",
                    metric_cols
                        .iter()
                        .map(|&c| get(c).parse().unwrap_or(f64::NAN))
                        .collect(),
                )
            })
            .collect();
        Table {
            rows,
            names: metrics.iter().map(|k| k.to_string()).collect(),
        }
    }

    fn select<'a>(
        &'a self,
        controller: &'a str,
        cell: Option<u64>,
    ) -> impl Iterator<Item = &'a (String, u64, bool, Vec<f64>)> + 'a {
        self.rows
            .iter()
            .filter(move |r| r.0 == controller && cell.is_none_or(|c| r.1 == c))
    }

    /// (runs, successes, per key metric the finite values) of a controller (and cell).
    pub(crate) fn stats(&self, controller: &str, cell: Option<u64>) -> (u64, u64, Vec<Vec<f64>>) {
        self.stats_in(controller, |c| cell.is_none_or(|k| k == c))
    }

    /// [`Table::stats`] over the cells `keep` accepts.
    pub(crate) fn stats_in(
        &self,
        controller: &str,
        keep: impl Fn(u64) -> bool,
    ) -> (u64, u64, Vec<Vec<f64>>) {
        let mut v = vec![Vec::new(); self.names.len()];
        let (mut n, mut ok) = (0, 0);
        for r in self.select(controller, None).filter(|r| keep(r.1)) {
            n += 1;
            ok += r.2 as u64;
            for (k, x) in r.3.iter().enumerate() {
                if x.is_finite() {
                    v[k].push(*x);
                }
            }
        }
        (n, ok, v)
    }
}

/// The nearest-rank 90th percentile (NaN when empty).
fn p90(mut v: Vec<f64>) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(|a, b| a.total_cmp(b));
    v[((0.9 * v.len() as f64).ceil() as usize).clamp(1, v.len()) - 1]
}

pub(crate) fn sci(x: f64) -> String {
    if x.is_finite() {
        format!("{x:.3e}")
    } else {
        "–".into()
    }
}

pub(crate) fn rate(ok: u64, n: u64) -> f64 {
    if n == 0 {
        f64::NAN
    } else {
        ok as f64 / n as f64
    }
}

pub(crate) fn percent(r: f64) -> String {
    if r.is_finite() {
        format!("{:.0} %", 100.0 * r)
    } else {
        "–".into()
    }
}

/// summary.md: per controller a table of its cells and an overall line.
pub(crate) fn summary(plan: &Plan, t: &Table) -> String {
    let fam = &plan.families[0];
    let mut md = format!(
        "# sweep `{}`: {} runs ({} cell(s) × {} draw(s) × {} seed(s) × {} controller(s))\n\nsuccess: {}\n",
        plan.name,
        plan.total_runs().unwrap_or(0),
        plan.cells,
        plan.draws,
        plan.seeds,
        plan.controllers.len(),
        plan.success.describe()
    );
    let random: Vec<&str> = fam
        .params
        .iter()
        .filter(|p| !matches!(p.axis, spec::Axis::Grid(_)))
        .map(|p| p.name.as_str())
        .collect();
    if !random.is_empty() {
        let _ = writeln!(
            md,
            "\nrandom parameters (over the draws of each cell): {}",
            random.join(", ")
        );
    }
    let grid_names: Vec<&str> = fam
        .grid
        .iter()
        .map(|&i| fam.params[i].name.as_str())
        .collect();
    for c in &plan.controllers {
        let _ = write!(md, "\n## {c}\n\n| cell |");
        for n in &grid_names {
            let _ = write!(md, " {n} |");
        }
        md += " runs | success |";
        for (_, label) in KEY_METRICS {
            let _ = write!(md, " {label} median / p90 |");
        }
        md += "\n|---|";
        md += &"---|".repeat(grid_names.len() + 2 + KEY_METRICS.len());
        md.push('\n');
        let line = |md: &mut String, label: String, cols: Vec<String>, cell: Option<u64>| {
            let (n, ok, v) = t.stats(c, cell);
            let _ = write!(md, "| {label} |");
            for x in cols {
                let _ = write!(md, " {x} |");
            }
            let _ = write!(md, " {n} | {} |", percent(rate(ok, n)));
            for x in v {
                let _ = write!(md, " {} / {} |", sci(median(x.clone())), sci(p90(x)));
            }
            md.push('\n');
        };
        for cell in 0..plan.cells {
            let pos = fam.cell_position(cell);
            let cols = fam
                .grid
                .iter()
                .zip(&pos)
                .map(|(&i, &k)| spec::csv_text(&fam.grid_values(i)[k]))
                .collect();
            line(&mut md, cell.to_string(), cols, Some(cell));
        }
        line(
            &mut md,
            "all".into(),
            vec![String::new(); grid_names.len()],
            None,
        );
    }
    md
}

/// Per controller: (name, runs, successes).
pub(crate) fn overall(
    plan: &Plan,
    header: &[String],
    rows: &BTreeMap<u64, Row>,
) -> Vec<(String, u64, u64)> {
    let t = Table::new(header, rows);
    plan.controllers
        .iter()
        .map(|c| {
            let (n, ok, _) = t.stats(c, None);
            (c.clone(), n, ok)
        })
        .collect()
}

/// With exactly two grid parameters: heatmap_success_rate.svg and the median heatmaps.
pub(crate) fn heatmaps(plan: &Plan, t: &Table, out: &Path) -> Result<Vec<PathBuf>, SweepError> {
    use crate::report::heatmap::{render, Grid2, Panel, Scale};
    let fam = &plan.families[0];
    if fam.grid.len() != 2 {
        return Ok(Vec::new());
    }
    let labels =
        |i: usize| -> Vec<String> { fam.grid_values(i).iter().map(spec::csv_text).collect() };
    let grid = Grid2 {
        x_name: fam.params[fam.grid[0]].name.clone(),
        x_labels: labels(fam.grid[0]),
        y_name: fam.params[fam.grid[1]].name.clone(),
        y_labels: labels(fam.grid[1]),
    };
    let mut files = Vec::new();
    let metrics: [(&str, &str, Option<usize>); 3] = [
        ("success_rate", "success rate", None),
        ("tracking_rms_settled_m", "median settled RMS (m)", Some(0)),
        ("slack_fraction", "median slack fraction", Some(2)),
    ];
    for (file_key, title, metric) in metrics {
        let panels: Vec<Panel> = plan
            .controllers
            .iter()
            .map(|c| Panel {
                title: c.clone(),
                values: (0..plan.cells)
                    .map(|cell| {
                        let (n, ok, v) = t.stats(c, Some(cell));
                        match metric {
                            None => rate(ok, n),
                            Some(k) => median(v[k].clone()),
                        }
                    })
                    .collect(),
            })
            .collect();
        let scale = match metric {
            None => Scale::Percent,
            Some(_) => Scale::Scientific,
        };
        let svg = render(&format!("{}: {title}", plan.name), &grid, &panels, scale)
            .map_err(|e| SweepError::Io(format!("heatmap {file_key}: {e}")))?;
        let path = out.join(format!("heatmap_{file_key}.svg"));
        std::fs::write(&path, svg).map_err(io_err("cannot write", &path))?;
        files.push(path);
    }
    Ok(files)
}
