//! The controller contract, checked for every registered controller: finite commands for random
//! finite observations (with dropouts), identical command sequences after `reset(seed)` twice, no
//! panic when every measurement is missing, no heap allocation per `update` after warm-up; and
//! no controller module imports the physics engine.

use flotilla::control::registry::Registry;
use flotilla::control::{
    BodyMeasurement, CableReading, Command, Controller, Diagnostics, Observation, PlantInfo, Wrench,
};
use flotilla::world::{load_world, World};
use nalgebra::Vector2;
use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

mod counting_alloc;
use counting_alloc::allocations;

fn world() -> World {
    load_world(
        concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/paper_tank.toml").as_ref(),
        &[],
    )
    .expect("bundled world")
}

fn controllers(w: &World) -> Vec<(&'static str, Box<dyn Controller>)> {
    let reg = Registry::builtin();
    reg.entries()
        .iter()
        .map(|e| {
            (
                e.name,
                reg.build(&w.controller, Some(e.name)).expect("builds"),
            )
        })
        .collect()
}

/// A random but physically plausible observation: the load somewhere in the tank, vehicles
/// around it near their cable length (sometimes anywhere), random dropouts.
fn observation(rng: &mut ChaCha8Rng, w: &World, dropout: f64) -> Observation {
    let meas = |rng: &mut ChaCha8Rng, p: Vector2<f64>| BodyMeasurement {
        position: p,
        heading: rng.random_range(-std::f64::consts::PI..std::f64::consts::PI),
        velocity: Vector2::new(rng.random_range(-0.3..0.3), rng.random_range(-0.3..0.3)),
        yaw_rate: rng.random_range(-2.0..2.0),
        stamp: 0.0,
    };
    let pl = Vector2::new(rng.random_range(-1.3..1.3), rng.random_range(-1.3..1.3));
    let load = meas(rng, pl);
    let n = w.vehicles.len();
    let vehicles: Vec<Option<BodyMeasurement>> = (0..n)
        .map(|_| {
            let p = if rng.random_bool(0.8) {
                let a: f64 = rng.random_range(-3.2..3.2);
                pl + rng.random_range(0.2..0.45) * Vector2::new(a.cos(), a.sin())
            } else {
                Vector2::new(rng.random_range(-1.5..1.5), rng.random_range(-1.5..1.5))
            };
            let m = meas(rng, p);
            (!rng.random_bool(dropout)).then_some(m)
        })
        .collect();
    let t = rng.random_range(0.0..28.0);
    Observation {
        t,
        load: (!rng.random_bool(dropout)).then_some(load),
        vehicles,
        cables: vec![
            CableReading {
                length: 0.3,
                tension: rng.random_range(0.0..0.05),
                taut: true,
                broken: false
            };
            n
        ],
        reference: w.reference.sample(t),
        last_applied: vec![Wrench::default(); n],
    }
}

fn finite(c: &Command) -> bool {
    c.vehicles
        .iter()
        .all(|w| w.force.is_finite() && w.torque.is_finite())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]
    #[test]
    fn finite_commands_for_random_finite_observations(seed in any::<u64>(), dropout in 0.0..0.5f64) {
        let w = world();
        let info = PlantInfo::from_world(&w);
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        for (name, mut c) in controllers(&w) {
            c.reset(&info, 3).expect("reset");
            let mut cmd = Command { vehicles: vec![Wrench::default(); w.vehicles.len()] };
            let mut diag = Diagnostics::default();
            for _ in 0..20 {
                let obs = observation(&mut rng, &w, dropout);
                c.update(&obs, &mut cmd, &mut diag).map_err(|e| TestCaseError::fail(format!("{name}: {e}")))?;
                prop_assert!(finite(&cmd), "{name}: non-finite command {:?} for {:?}", cmd, obs);
                prop_assert!(diag.values().iter().all(|v| v.is_finite()), "{name}: non-finite diagnostics");
            }
        }
    }
}

#[test]
fn reset_twice_gives_identical_command_sequences() {
    let w = world();
    let info = PlantInfo::from_world(&w);
    for (name, mut c) in controllers(&w) {
        let run = |c: &mut Box<dyn Controller>| {
            c.reset(&info, 5).expect("reset");
            let mut rng = ChaCha8Rng::seed_from_u64(9);
            let mut cmd = Command {
                vehicles: vec![Wrench::default(); w.vehicles.len()],
            };
            let mut diag = Diagnostics::default();
            let mut seq = Vec::new();
            for _ in 0..200 {
                c.update(&observation(&mut rng, &w, 0.1), &mut cmd, &mut diag)
                    .expect("update");
                seq.extend(
                    cmd.vehicles
                        .iter()
                        .flat_map(|w| [w.force.to_bits(), w.torque.to_bits()]),
                );
            }
            seq
        };
        let (a, b) = (run(&mut c), run(&mut c));
        assert!(a == b, "{name}: command sequences differ after reset");
    }
}

#[test]
fn no_panic_when_every_measurement_is_missing() {
    let w = world();
    let info = PlantInfo::from_world(&w);
    for (name, mut c) in controllers(&w) {
        c.reset(&info, 1).expect("reset");
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let mut cmd = Command {
            vehicles: vec![Wrench::default(); w.vehicles.len()],
        };
        let mut diag = Diagnostics::default();
        let obs = observation(&mut rng, &w, 1.0);
        assert!(obs.load.is_none() && obs.vehicles.iter().all(|v| v.is_none()));
        c.update(&obs, &mut cmd, &mut diag)
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(finite(&cmd), "{name}");
    }
}

#[test]
fn update_does_not_allocate_after_warm_up() {
    // the counter sees this thread's allocations
    let before = allocations();
    let probe = std::hint::black_box(vec![1u8; 64]);
    assert!(allocations() > before && probe.len() == 64);
    let w = world();
    let info = PlantInfo::from_world(&w);
    for (name, mut c) in controllers(&w) {
        c.reset(&info, 1).expect("reset");
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        let obs: Vec<Observation> = (0..110).map(|_| observation(&mut rng, &w, 0.0)).collect();
        let mut cmd = Command {
            vehicles: vec![Wrench::default(); w.vehicles.len()],
        };
        let mut diag = Diagnostics::default();
        for o in &obs[..10] {
            c.update(o, &mut cmd, &mut diag).expect("update");
        }
        let before = allocations();
        for o in &obs[10..] {
            c.update(o, &mut cmd, &mut diag).expect("update");
        }
        let n = allocations() - before;
        assert_eq!(n, 0, "{name}: {n} allocations in 100 updates");
    }
}

#[test]
fn controller_modules_do_not_import_the_engine() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/src/control");
    let mut checked = 0;
    for e in std::fs::read_dir(dir).expect("src/control") {
        let p = e.expect("entry").path();
        let text = std::fs::read_to_string(&p).expect("read");
        for (i, line) in text.lines().enumerate() {
            let code = line.split("//").next().unwrap_or("");
            assert!(
                !code.contains("rapier")
                    && !code.contains("crate::physics")
                    && !code.contains("parry"),
                "{}:{}: a controller must not reach the engine: {line}",
                p.display(),
                i + 1
            );
        }
        checked += 1;
    }
    assert!(checked >= 5);
}
