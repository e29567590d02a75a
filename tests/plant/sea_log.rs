//! The sea in the run log: a world with a current or waves logs the water's velocity at the
//! load's centre (`load_water_u`, `load_water_v`: the current plus the waves' orbital
//! velocity), a world with waves the elevation there (`load_eta`), a world with wind the wind's
//! velocity (`wind_u`, `wind_v`), each at the row's time and the load's logged position as the
//! fields themselves give it; a world with none of them has none of the columns, and the ideal
//! plant logs its uniform current.

use crate::support;

use flotilla::runlog::{LogColumn, LogTable};
use flotilla::waves::WaveField;
use flotilla::wind::WindField;
use flotilla::world::{Current, WaveSpectrum, Waves, Wind, World};
use nalgebra::Vector2;

/// The log of `w` (two seconds of `geometric`) as a table, on Rapier or the ideal plant.
fn table(w: &World, ideal: bool) -> LogTable {
    let ctrl = flotilla::control::registry::build(&w.controller, Some("geometric")).unwrap();
    let m = support::model(w);
    let runner = if ideal {
        let plant = flotilla::ideal::IdealPlant::new(&m).expect("ideal");
        flotilla::runner::Runner::with_plant(&m, Box::new(plant), ctrl)
    } else {
        support::runner(w, ctrl)
    };
    let mut log = Vec::new();
    let metrics = runner.run(Some(&mut log)).expect("run");
    assert_eq!(metrics.termination.as_str(), "completed");
    LogTable::from_reader(&log[..], "log.csv".as_ref()).expect("the log reads back")
}

fn column<'a>(t: &'a LogTable, name: &str) -> Option<&'a [f64]> {
    let i = t.names.iter().position(|n| n == name)?;
    match &t.columns[i] {
        LogColumn::Numbers(v) => Some(v),
        LogColumn::States(_) => None,
    }
}

fn short(mut w: World) -> World {
    w.simulation.duration = 2.0;
    w.simulation.settle_time = 0.0;
    w
}

#[test]
fn the_log_shows_the_water_waves_and_wind_at_the_load() {
    let mut w = short(support::paper());
    let current = [0.01, -0.004];
    w.water.current = Current::Uniform { velocity: current };
    w.water.waves = Some(Waves {
        spectrum: WaveSpectrum::Regular {
            height: 0.01,
            period: 0.8,
            phase: 0.4,
        },
        toward: 0.3,
        spreading: None,
        components: None,
        f_min: None,
        f_max: None,
        depth: None,
    });
    w.wind = Some(Wind {
        speed: 1.2,
        toward: 2.0,
        density: 1.225,
        gusts: None,
    });
    let log = table(&w, false);
    let sea = WaveField::new(w.water.waves.as_ref().unwrap(), w.simulation.seed);
    let wind = WindField::new(w.wind.as_ref().unwrap(), w.simulation.seed);
    let col = |n: &str| column(&log, n).unwrap_or_else(|| panic!("no column {n}"));
    let (t, x, y) = (col("t"), col("load_x"), col("load_y"));
    let (u, v, eta) = (col("load_water_u"), col("load_water_v"), col("load_eta"));
    let (wu, wv) = (col("wind_u"), col("wind_v"));
    assert!(t.len() > 20, "{} rows", t.len());
    let mut worst: f64 = 0.0;
    for k in 0..t.len() {
        let p = Vector2::new(x[k], y[k]);
        let at = sea.at(p, t[k]);
        let water = Vector2::from(current) + at.velocity;
        let blow = wind.velocity(t[k]);
        worst = worst
            .max((u[k] - water.x).abs())
            .max((v[k] - water.y).abs())
            .max((eta[k] - at.elevation).abs())
            .max((wu[k] - blow.x).abs())
            .max((wv[k] - blow.y).abs());
    }
    // the same functions of the logged time and position (the log's numbers round-trip)
    assert!(worst <= 1e-15, "worst difference {worst:e}");
    // the orbital velocity is there: over the run the water's speed at the load ranges over
    // 0.041 m/s (aω = 0.039 m/s; a uniform current alone would give 0)
    let speed: Vec<f64> = u.iter().zip(v).map(|(a, b)| a.hypot(*b)).collect();
    let spread = speed.iter().cloned().fold(f64::MIN, f64::max)
        - speed.iter().cloned().fold(f64::MAX, f64::min);
    assert!(spread > 0.03, "{spread}");
}

#[test]
fn a_still_world_has_no_sea_columns_and_the_ideal_plant_logs_its_current() {
    let still = table(&short(support::paper()), false);
    for n in [
        "load_water_u",
        "load_water_v",
        "load_eta",
        "wind_u",
        "wind_v",
    ] {
        assert!(column(&still, n).is_none(), "{n} in a still world's log");
    }
    let mut w = short(support::paper());
    w.water.current = Current::Uniform {
        velocity: [0.01, 0.002],
    };
    let log = table(&w, true);
    assert!(column(&log, "load_eta").is_none() && column(&log, "wind_u").is_none());
    let (u, v) = (
        column(&log, "load_water_u").unwrap(),
        column(&log, "load_water_v").unwrap(),
    );
    assert!(u.iter().all(|&a| a == 0.01) && v.iter().all(|&b| b == 0.002));
}
