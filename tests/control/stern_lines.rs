//! The geometric law's heading loop on a vehicle whose line lies in the water and is hitched off
//! the hull's centre (`heading_mode_fraction`, `heading_mode_floor`). The vehicle's yaw swings
//! the hitch across the line and the line's end pulls the hitch back, so a heading loop near
//! the line's first transverse mode rings with the line: it runs at most at half that mode at
//! the planned tension, and never below half its own rate, which the formation needs. Two
//! contracts, each with the failing contrast: a tank tow at the sterns that the loop at its
//! full rate loses after settling, and a field tow on a slow heavy line that a loop held at
//! half the line's mode cannot steer.

use crate::support;

use flotilla::metrics::Metrics;
use flotilla::world::World;

fn run(w: &World, key: &str, value: f64) -> Metrics {
    let w = support::with_param(w, "geometric", key, value.into());
    support::run_logged(&w, false, "geometric").0
}

#[test]
fn boats_hitched_at_the_sterns_do_not_ring_their_lines_and_lose_the_load() {
    // one of suites/chain_drawn.toml's tan-curve draws: two boats at the sterns on a 5.3 g/m,
    // 2.8 mm, 0.339 m line, whose mode is ~5.1 rad/s at its 3.5 mN. Measured: 7.2 mm settled,
    // no settled slack, with the heading loop capped (2.5 rad/s); uncapped (4 rad/s) the tow
    // held 1.7 mm at 7 s, then the boats' yaw rang at ~5 rad/s and the load was lost, 0.581 m
    // settled with 5.4 % slack over the run
    let sets: Vec<String> = [
        "team.size=2",
        "vehicles.*.cable.vehicle_attach=[-0.06, 0.0]",
        "vehicles.*.cable.model.mass_per_length=0.005318",
        "vehicles.*.cable.model.diameter=0.002783",
        "vehicles.*.cable.length=0.33866",
    ]
    .map(String::from)
    .to_vec();
    let w = support::bundled("paper_tank_chain", &sets);
    let capped = run(&w, "heading_mode_fraction", 0.5);
    let free = run(&w, "heading_mode_fraction", 0.0);
    assert!(
        capped.tracking_rms_settled_m < 8e-3,
        "{}",
        capped.tracking_rms_settled_m
    );
    assert_eq!(capped.slack_fraction_settled, 0.0);
    assert!(
        free.tracking_rms_settled_m > 0.3,
        "{}",
        free.tracking_rms_settled_m
    );
}

#[test]
fn a_slow_heavy_line_at_field_scale_keeps_a_heading_loop_that_steers() {
    // harbour_tow's two Herons (hitched at their sterns, 0.675 m) on 10 m chains of 2 kg/m,
    // 30 mm: the line's mode is ~0.79 rad/s, so half of it is a third of the heading loop's
    // carried rate. Measured: 51.9 mm settled at the floor (half the loop's own rate; 69.6 mm
    // before the cap); with no floor (0) the loop at 0.39 rad/s cannot steer and the barge
    // is lost, 44.5 m settled
    let sets = vec![
        "vehicles.*.cable.model={kind=\"chain\",segments=20,mass_per_length=2.0,ea=1e5,\
         damping=200.0,diameter=0.03,cdn=1.2,cdt=0.01,added_mass_n=1.0}"
            .to_string(),
    ];
    let w = support::bundled("harbour_tow", &sets);
    let floored = run(&w, "heading_mode_floor", 0.5);
    let unfloored = run(&w, "heading_mode_floor", 0.0);
    assert!(
        floored.tracking_rms_settled_m < 0.06,
        "{}",
        floored.tracking_rms_settled_m
    );
    assert!(
        unfloored.tracking_rms_settled_m > 1.0,
        "{}",
        unfloored.tracking_rms_settled_m
    );
}
