//! The geometric family on heavy lines in the water (a 50 g/m, 5 mm chain between 45 g boats
//! and the tank's load: the line weighs half a boat and its drag is the tow's own size). Two
//! contracts: the chord loop runs no faster than the line's own first transverse mode at its
//! planned tension (`chord_mode_fraction`), since a loop at the light line's 2 rad/s chased the
//! heavy line's lag and lost the tow; and `geometric_recovery` does not read a line that its
//! tension sensor reads taut as slack because its chord is short of its length (a bowed line
//! pulls end to end). The first two are pinned at the line loops' gains they were found
//! with (`line_tension_gain` = 0.5, `bow_max` = 0.3): at today's defaults (1 and 0.6, chosen on
//! drawn chains, docs/results.md) the two-boat tow holds with the loop uncapped as well.

use crate::support;

use flotilla::metrics::Metrics;
use flotilla::plant::CableCondition;
use flotilla::runlog::RunLog;
use flotilla::world::{CableModel, World};

/// `worlds/paper_tank_chain.toml` with `n` copies of its first vehicle at the controllers'
/// default cable angles, hitched at the hull centre, every line `mass_per_length` kg/m and
/// `diameter` m.
fn heavy_team(n: usize, mass_per_length: f64, diameter: f64) -> World {
    let mut w = support::bundled("paper_tank_chain", &[]);
    match &mut w.vehicles[0].cable.model {
        CableModel::Chain {
            mass_per_length: m,
            diameter: d,
            ..
        } => (*m, *d) = (mass_per_length, diameter),
        other => panic!("paper_tank_chain's cable is a chain, not {other:?}"),
    }
    support::team(w, n, 0.0)
}

fn run(w: &World, controller: &str, fraction: Option<f64>) -> (Metrics, RunLog) {
    let w = match fraction {
        Some(f) => support::with_param(w, controller, "chord_mode_fraction", f.into()),
        None => w.clone(),
    };
    support::run_logged(&w, false, controller)
}

/// `w` with the line loops' gains before they were raised (`line_tension_gain` 0.5,
/// `bow_max` 0.3), under which the chord cap was found.
fn earlier_gains(w: &World) -> World {
    let w = support::with_param(w, "geometric", "line_tension_gain", 0.5.into());
    support::with_param(&w, "geometric", "bow_max", 0.3.into())
}

/// `geometric` on `w` with the chord loop capped (the default) and uncapped (fraction 0).
fn capped_and_fast(w: &World) -> (Metrics, Metrics) {
    let (capped, _) = run(w, "geometric", None);
    let (fast, _) = run(w, "geometric", Some(0.0));
    (capped, fast)
}

#[test]
fn a_heavy_line_is_not_lost_to_a_chord_loop_faster_than_the_line() {
    // measured (two boats at the centres, the tan curve), at the earlier gains: 3.6 mm settled
    // at the default cap (half the line's first mode, about 1.1 rad/s at its ~3 mN), no slack;
    // the loop at chord_omega_n's 2 rad/s whatever the line (fraction 0, the law before)
    // 61.7 mm, the load 17 cm off the path at the worst. At today's defaults 1.7 mm (1.8 mm
    // uncapped).
    let w = heavy_team(2, 0.05, 0.005);
    let (now, _) = run(&w, "geometric", None);
    assert!(
        now.tracking_rms_settled_m < 0.0025,
        "{}",
        now.tracking_rms_settled_m
    );
    let (capped, fast) = capped_and_fast(&earlier_gains(&w));
    assert!(
        capped.tracking_rms_settled_m < 0.005,
        "{}",
        capped.tracking_rms_settled_m
    );
    assert_eq!(capped.slack_fraction_settled, 0.0);
    assert!(
        fast.tracking_rms_settled_m > 0.04,
        "{}",
        fast.tracking_rms_settled_m
    );
}

#[test]
fn a_heavier_line_on_three_boats_settles_too() {
    // off the line the fraction was chosen on (50 g/m, 5 mm): 100 g/m, 4 mm, three boats, at
    // the earlier gains; measured 4.7 mm settled, and 0.331 m with the loop at 2 rad/s
    // (fraction 0). At today's defaults this tow is worse: 11.4 mm with 5.3 % settled slack
    // (7.9 mm uncapped), one of the raised gains' losses (docs/results.md).
    let (capped, fast) = capped_and_fast(&earlier_gains(&heavy_team(3, 0.1, 0.004)));
    assert!(
        capped.tracking_rms_settled_m < 0.006,
        "{}",
        capped.tracking_rms_settled_m
    );
    assert!(
        fast.tracking_rms_settled_m > 0.2,
        "{}",
        fast.tracking_rms_settled_m
    );
}

#[test]
fn recovery_does_not_read_a_bowed_taut_heavy_line_as_slack() {
    // three boats at the centres on the 50 g/m line: measured 11.3 mm settled (5.1 mm at the
    // earlier line gains), no vehicle ever recovering, while a line read taut had its chord
    // more than 15 % short of its length — past slack_enter (10 %), which the chord alone read
    // as slack (9.1 cm settled then, with the loop capped as now; 10.7 cm before both)
    let w = heavy_team(3, 0.05, 0.005);
    let (m, log) = run(&w, "geometric_recovery", None);
    let length = w.vehicles[0].cable.length;
    let mut shortest = 0.0f64;
    let mut recovering = 0;
    for (i, c) in log.cables.iter().enumerate() {
        let mode =
            support::diagnostic(&log, &format!("mode{i}")).expect("the recovery logs its modes");
        for (k, d) in c.length.iter().enumerate() {
            if c.state[k] == CableCondition::Taut {
                shortest = shortest.max(1.0 - d / length);
            }
            recovering += (mode[k] == 1.0) as usize;
        }
    }
    assert!(shortest > 0.15, "{shortest}");
    assert_eq!(recovering, 0);
    assert!(
        m.tracking_rms_settled_m < 0.013,
        "{}",
        m.tracking_rms_settled_m
    );
}
