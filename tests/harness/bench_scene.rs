//! The benchmark scene is a valid tow at every N it is timed at: the star of `bench_star.toml`
//! run for 30 s (settled after 15 s) with the world's own controller at N = 2, 8 and 32 tracks
//! within 2 cm, keeps its cables taut, and its hulls never touch and keep most of the 10 cm
//! clearance the layout gives them.

use crate::support;

use flotilla::bench::{star_world, TowCheck, CLEARANCE};
use flotilla::world::load_world;

#[test]
fn bench_star_is_a_valid_tow_at_2_8_and_32_vehicles() {
    let base = load_world(
        concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/bench_star.toml").as_ref(),
        &[],
    )
    .expect("bench world");
    // measured (formation_pd, f64 plant): settled RMS 11.1 / 5.6 / 4.2 mm, slack 0, no
    // collision, smallest hull gap 241 / 93 / 81 mm
    for n in [2, 8, 32] {
        let mut w = star_world(&base, n).expect("star");
        w.simulation.duration = 30.0;
        w.simulation.settle_time = 15.0;
        let m = support::runner(&w, support::world_controller(&w))
            .run(None::<std::io::Sink>)
            .expect("run");
        let t = TowCheck::of(&m);
        assert!(t.holds, "N = {n}: {t:?}");
        assert_eq!(m.slack_events, 0, "N = {n}");
        assert!(
            m.min_separation_m > CLEARANCE / 2.0,
            "N = {n}: hulls came {} m apart",
            m.min_separation_m
        );
    }
}
