//! The extended `geometric` on lines that lie in the water (chain cables): it feeds forward each
//! line's own drag on the load and on its vehicle and holds each line at the chord its planned
//! tension gives it (`line_drag`, `chord_omega_n`: `flotilla::control::line`). On
//! `paper_tank_chain` that is the difference between a settled load and a lost one; the
//! published law (`geometric_paper`) keeps treating the lines as dry ropes.

use crate::support;

use flotilla::metrics::Metrics;
use flotilla::world::World;

fn chain_world(extra: &[&str]) -> World {
    let sets: Vec<String> = extra.iter().map(|s| s.to_string()).collect();
    support::bundled("paper_tank_chain", &sets)
}

fn run(w: &World, line_drag: bool) -> Metrics {
    let w = support::with_param(w, "geometric", "line_drag", line_drag.into());
    support::run_logged(&w, false, "geometric").0
}

#[test]
fn geometric_settles_on_the_paper_tanks_chain_lines() {
    // measured: 0.3 mm settled and no settled slack with the lines' drag and chord held (and
    // the chain's drag in the current estimate's balance); as dry ropes the chord of one line
    // shrinks to a half of the line and the load is lost, 0.842 m settled
    let w = chain_world(&[]);
    let (on, off) = (run(&w, true), run(&w, false));
    assert!(
        on.tracking_rms_settled_m < 5e-4,
        "{}",
        on.tracking_rms_settled_m
    );
    assert_eq!(on.slack_fraction_settled, 0.0);
    assert!(
        off.tracking_rms_settled_m > 0.3,
        "{}",
        off.tracking_rms_settled_m
    );
}

#[test]
fn geometric_settles_on_chain_lines_round_a_circle() {
    // another path and speed than the tan curve (r = 0.8 m at 6 cm/s, stern hitch): measured
    // 0.8 mm settled with the lines' drag (1.0 mm before the stern-hitched heading loop was
    // held below the line's mode, 0.5 mm with the loops' gains before `line_tension_gain` = 1
    // and `bow_max` = 0.6); 0.512 m as dry ropes
    let w = chain_world(&["reference={kind=\"circle\",center=[0.0,0.0],radius=0.8,speed=0.06}"]);
    let (on, off) = (run(&w, true), run(&w, false));
    assert!(
        on.tracking_rms_settled_m < 1.0e-3,
        "{}",
        on.tracking_rms_settled_m
    );
    assert!(
        off.tracking_rms_settled_m > 0.2,
        "{}",
        off.tracking_rms_settled_m
    );
}
