//! A suite's `scorecard.md` and `scorecard.svg`: per controller the success rate, the median
//! and worst settled RMS, the median settled slack fraction, the snaps and the median effort;
//! success per family × controller and per scenario × controller (the SVG matrix).

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use super::results::Row;
use super::summary::{percent, rate, sci, Table};
use super::{io_err, spec, Plan, SweepError};
use crate::compare::median;

/// The metrics of the scorecard, in its column order.
const METRICS: [&str; 4] = [
    "tracking_rms_settled_m",
    "slack_fraction_settled",
    "snap_events",
    "thrust_effort_ns",
];

/// A scenario's label: its family and its parameter values.
fn scenario(plan: &Plan, cell: u64) -> (String, String) {
    let (fam, _) = plan.family_of(cell);
    let values = plan.values(cell, 0);
    let params: Vec<String> = fam
        .params
        .iter()
        .zip(&values)
        .filter(|(p, _)| matches!(p.axis, spec::Axis::Grid(_)))
        .map(|(p, v)| format!("{}={}", p.name, spec::csv_text(v)))
        .collect();
    (fam.name.clone(), params.join(" "))
}

/// scorecard.md.
fn markdown(plan: &Plan, t: &Table) -> String {
    let mut md = format!(
        "# suite `{}`: {} scenarios in {} families × {} draw(s) × {} seed(s) × {} controllers = {} runs\n\n\
         success: {}\n\n## Per controller\n\n\
         | controller | runs | successes | success rate | settled RMS median (m) | settled RMS worst (m) | settled slack median | snap events (sum) | effort median (N s) |\n\
         |---|---|---|---|---|---|---|---|---|\n",
        plan.name,
        plan.cells,
        plan.families.len(),
        plan.draws,
        plan.seeds,
        plan.controllers.len(),
        plan.total_runs().unwrap_or(0),
        plan.success.describe()
    );
    for f in &plan.families {
        if let Some(s) = &f.success {
            let _ = writeln!(md, "- family `{}`: {}", f.name, s.describe());
        }
    }
    if plan.families.iter().any(|f| f.success.is_some()) {
        md.push('\n');
    }
    for c in &plan.controllers {
        let (n, ok, v) = t.stats(c, None);
        let worst = v[0].iter().copied().fold(f64::NAN, f64::max);
        let snaps: f64 = v[2].iter().sum();
        let _ = writeln!(
            md,
            "| {c} | {n} | {ok} | {} | {} | {} | {} | {snaps} | {} |",
            percent(rate(ok, n)),
            sci(median(v[0].clone())),
            sci(worst),
            sci(median(v[1].clone())),
            sci(median(v[3].clone()))
        );
    }
    let head = |md: &mut String, first: &str| {
        let _ = write!(md, "| {first} |");
        for c in &plan.controllers {
            let _ = write!(md, " {c} |");
        }
        md.push_str("\n|---|---|");
        md.push_str(&"---|".repeat(plan.controllers.len()));
        md.push('\n');
    };
    md.push_str("\n## Successes per family (successes / runs)\n\n");
    head(&mut md, "family | scenarios");
    for f in &plan.families {
        let _ = write!(md, "| {} | {} |", f.name, f.cells);
        for c in &plan.controllers {
            let (n, ok, _) = t.stats_in(c, |k| (f.first_cell..f.first_cell + f.cells).contains(&k));
            let _ = write!(md, " {ok} / {n} |");
        }
        md.push('\n');
    }
    md.push_str("\n## Successes per scenario (successes / runs)\n\n");
    head(&mut md, "scenario | family: parameters");
    for cell in 0..plan.cells {
        let (fam, params) = scenario(plan, cell);
        let _ = write!(md, "| {cell} | {fam}: {params} |");
        for c in &plan.controllers {
            let (n, ok, _) = t.stats(c, Some(cell));
            let _ = write!(md, " {ok} / {n} |");
        }
        md.push('\n');
    }
    md
}

/// Writes scorecard.md and scorecard.svg (success rate per scenario × controller).
pub(crate) fn write(
    plan: &Plan,
    header: &[String],
    rows: &BTreeMap<u64, Row>,
    out: &Path,
) -> Result<Vec<PathBuf>, SweepError> {
    use crate::report::heatmap::{render, Grid2, Panel, Scale};
    let t = Table::with(header, rows, &METRICS);
    let md = out.join("scorecard.md");
    std::fs::write(&md, markdown(plan, &t)).map_err(io_err("cannot write", &md))?;
    let grid = Grid2 {
        x_name: "controller".into(),
        x_labels: plan.controllers.clone(),
        y_name: "scenario (scorecard.md)".into(),
        y_labels: (0..plan.cells)
            .map(|c| format!("{} {c}", plan.family_of(c).0.name))
            .collect(),
    };
    let panel = Panel {
        title: "success rate".into(),
        values: plan
            .controllers
            .iter()
            .flat_map(|c| {
                (0..plan.cells).map(|cell| {
                    let (n, ok, _) = t.stats(c, Some(cell));
                    rate(ok, n)
                })
            })
            .collect(),
    };
    let svg = render(
        &format!("suite {}: success per scenario and controller", plan.name),
        &grid,
        &[panel],
        Scale::Percent,
    )
    .map_err(|e| SweepError::Io(format!("scorecard.svg: {e}")))?;
    let path = out.join("scorecard.svg");
    std::fs::write(&path, svg).map_err(io_err("cannot write", &path))?;
    Ok(vec![md, path])
}
