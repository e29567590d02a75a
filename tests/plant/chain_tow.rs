//! Chain cables in the Rapier plant: a vehicle pulling the load in line on a chain cable without
//! drag reaches the rope's steady speed and its end tensions carry the load's drag (the chain's
//! coupling to the hulls is force-exact in steady state); with drag, the line's own drag adds to
//! the vehicle's end and slows the tow; the chain moves its ends as the hulls move (from the
//! first step, on the path of Rapier's sub-steps), so that they finish each step on the attach
//! points; a line bowed by a cross current but pulling end to end reads taut; the ideal plant
//! refuses chain cables; the world rules name the chain's fields and
//! its sub-step limit.

use crate::support;

use flotilla::control::Wrench;
use flotilla::physics::RapierPlant;
use flotilla::plant::{CableCondition, Plant};
use flotilla::world::{CableModel, ChainIntegrator, World};

fn chain(cdn: f64, cdt: f64) -> CableModel {
    CableModel::Chain {
        segments: 10,
        mass_per_length: 0.002,
        ea: 100.0,
        damping: 0.002,
        diameter: 0.0015,
        cdn,
        cdt,
        added_mass_n: 0.0,
        substeps: None,
        integrator: Default::default(),
    }
}

fn tow(w: &World, seconds: f64) -> flotilla::plant::PlantState {
    let mut p = RapierPlant::new(&support::model(w));
    let cmd = [Wrench {
        force: 0.01,
        torque: 0.0,
    }];
    for _ in 0..(seconds / w.simulation.dt) as usize {
        p.step(&cmd).expect("step");
    }
    p.state().clone()
}

#[test]
fn a_chain_without_drag_tows_like_the_rope_and_carries_the_loads_drag() {
    let rope = support::single_tow();
    let mut w = rope.clone();
    w.vehicles[0].cable.model = chain(0.0, 0.0);
    support::assert_valid(&w);
    let (r, c) = (tow(&rope, 30.0), tow(&w, 30.0));
    let (ur, uc) = (r.load.velocity.x, c.load.velocity.x);
    // measured: 0.13117376903 vs 0.13117376904 m/s (5.4e-11 relative)
    assert!((uc - ur).abs() < 1e-9 * ur, "chain {uc} vs rope {ur} m/s");
    let dl = w.load.drag;
    let load_drag = dl.xu * uc + dl.xuu * uc * uc;
    let s = c.cables[0];
    let reading = s.chain.expect("a chain reads its ends");
    assert_eq!(s.condition, CableCondition::Taut);
    for (what, t) in [
        ("vehicle end", s.tension),
        ("load end", reading.load_tension),
    ] {
        // measured: 2.8e-9 relative at both ends
        assert!(
            (t - load_drag).abs() < 1e-7 * load_drag,
            "{what} {t} N vs the load's drag {load_drag} N"
        );
    }
    assert!(reading.bow < 1e-6, "in line: {}", reading.bow);
}

#[test]
fn the_lines_drag_slows_the_tow_and_loads_the_vehicle_end() {
    let mut w = support::single_tow();
    w.vehicles[0].cable.model = chain(1.2, 0.008);
    let rope = tow(&support::single_tow(), 30.0);
    let c = tow(&w, 30.0);
    assert!(c.load.velocity.x < rope.load.velocity.x);
    let s = c.cables[0];
    let r = s.chain.unwrap();
    // in line the drag is tangential: π d L · ½ρ C_dt u² for the whole line, of which the
    // end segments' outer halves go straight to the hulls (the lumping): the two end tensions
    // differ by (K − 1)/K of it
    let u = c.load.velocity.x;
    let line = 0.5 * 1000.0 * 0.008 * std::f64::consts::PI * 0.0015 * 0.3 * u * u * 0.9;
    let extra = s.tension - r.load_tension;
    // measured: 8.632312e-5 N vs 8.632312e-5 N (1.2e-8 relative)
    assert!(
        (extra - line).abs() < 1e-6 * line,
        "vehicle end minus load end {extra:.4e} N vs the line's drag {line:.4e} N"
    );
}

#[test]
fn the_ideal_plant_refuses_a_chain_and_the_rules_name_its_fields() {
    let mut w = support::paper();
    for v in &mut w.vehicles {
        v.cable.model = chain(1.2, 0.008);
    }
    support::assert_valid(&w);
    let m = support::model(&w);
    let e = flotilla::ideal::IdealPlant::new(&m).err().expect("refused");
    assert!(e.to_string().contains("chain"), "{e}");

    let bad = |model: CableModel, field: &str, rule: &str| {
        let mut w = support::paper();
        w.vehicles[1].cable.model = model;
        let problems = flotilla::world::validate(&w);
        assert!(
            problems
                .iter()
                .any(|(f, r)| f.contains(field) && r.contains(rule)),
            "{field}: {problems:?}"
        );
    };
    // the sub-step rules are the explicit integrator's (the implicit one is stable at any)
    let with = |f: &dyn Fn(&mut CableModel)| {
        let mut m = chain(1.2, 0.008);
        if let CableModel::Chain { integrator, .. } = &mut m {
            *integrator = ChainIntegrator::Explicit;
        }
        f(&mut m);
        m
    };
    bad(
        with(&|m| {
            if let CableModel::Chain { segments, .. } = m {
                *segments = 1
            }
        }),
        "vehicles[1].cable.model.segments",
        "at least 2",
    );
    bad(
        with(&|m| {
            if let CableModel::Chain { ea, .. } = m {
                *ea = f64::INFINITY
            }
        }),
        "cable.model.ea",
        "finite",
    );
    bad(
        with(&|m| {
            if let CableModel::Chain { substeps, .. } = m {
                *substeps = Some(3)
            }
        }),
        "cable.model.substeps",
        "ω_max",
    );
    bad(
        with(&|m| {
            if let CableModel::Chain { ea, .. } = m {
                *ea = 1e12
            }
        }),
        "cable.model.ea",
        "too stiff",
    );
    // EA = 10 kN on 0.3 m holds the hulls explicitly at dt = 1/240 s (ω·dt ≈ 3.8): refused
    // (measured before the rule: "completed" with a 575 N tension peak)
    bad(
        with(&|m| {
            if let CableModel::Chain { ea, .. } = m {
                *ea = 1e4
            }
        }),
        "simulation.dt",
        "chain's axial period",
    );
}

/// The largest gap between a chain's end nodes and the hulls' attach points after a step, over
/// 6 s of a two-vehicle tow under a constant surge force on `paper_tank_chain`: over the whole
/// run, and over its second half; `integrator` for both cables.
fn end_gaps(integrator: &str) -> (f64, f64) {
    let world = concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/paper_tank_chain.toml");
    let set: Vec<String> = (0..2)
        .map(|v| format!("vehicles.{v}.cable.model.integrator=\"{integrator}\""))
        .collect();
    let w = flotilla::world::load_world(world.as_ref(), &set).expect("world");
    let mut plant = RapierPlant::new(&support::model(&w));
    let cmd = vec![
        Wrench {
            force: 0.02,
            torque: 0.0
        };
        2
    ];
    let steps = (6.0 / w.simulation.dt) as usize;
    let (mut all, mut late) = (0.0f64, 0.0f64);
    for k in 0..steps {
        plant.step(&cmd).expect("step");
        for i in 0..2 {
            let (a, b) = plant.chain_end_gap(i).expect("a chain");
            all = all.max(a).max(b);
            if k >= steps / 2 {
                late = late.max(a).max(b);
            }
        }
    }
    (all, late)
}

#[test]
fn a_chain_s_ends_finish_each_step_on_the_hulls_attach_points() {
    for integrator in ["implicit", "explicit"] {
        let (all, late) = end_gaps(integrator);
        eprintln!("{integrator}: largest end gap {all:.3e} m, {late:.3e} m over the second half");
        // measured: 9.7e-7 / 1.1e-8 m implicit, 1.0e-6 / 9.9e-9 m explicit (the largest while
        // the tow starts, its tension rising 0 → 13 mN in four steps); with the end moved by
        // the last step's acceleration and ½·a·dt² (before): 4.8e-6 / 8.8e-7 m
        assert!(
            all < 1.5e-6 && late < 2e-8,
            "{integrator}: {all:.3e}, {late:.3e}"
        );
    }
}

/// paper_tank_chain under `formation_pd` held on its path in a 2 cm/s current from −y (the lines
/// bow: a free tow would drift with the water), the log's rows after 15 s: how many have a chord
/// more than 1 % short of the line's length, and how many of those read taut.
#[test]
fn a_chain_bowed_by_a_cross_current_but_pulling_end_to_end_reads_taut() {
    let world = concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/paper_tank_chain.toml");
    let set = [
        "water.current={kind=\"uniform\",velocity=[0.0,0.02]}".to_string(),
        "controller.kind=\"formation_pd\"".to_string(),
    ];
    let reg = flotilla::control::registry::Registry::builtin();
    let model = flotilla::world::Model::load(world.as_ref(), &set, &reg).expect("world");
    let mut log = Vec::new();
    let m = flotilla::runner::Episode::of(&model)
        .runner(&model, &reg)
        .expect("runner")
        .run(Some(&mut log))
        .expect("no i/o");
    let mut rd = csv::Reader::from_reader(log.as_slice());
    let head = rd.headers().expect("header").clone();
    let col = |name: &str| head.iter().position(|h| h == name).expect(name);
    let (t, len, state) = (col("t"), col("c0_length"), col("c0_state"));
    let (mut bowed, mut taut) = (0, 0);
    for row in rd.records() {
        let row = row.expect("row");
        let short = 1.0 - row[len].parse::<f64>().unwrap() / 0.30;
        if row[t].parse::<f64>().unwrap() >= 15.0 && short > 0.01 {
            bowed += 1;
            taut += (&row[state] == "taut") as usize;
        }
    }
    eprintln!(
        "{bowed} settled rows with the chord > 1 % short, {taut} of them taut; settled slack {:.3}",
        m.slack_fraction_settled
    );
    // measured: 181 such rows, all taut, settled slack 0 (by the chord rule before: all 181
    // slack)
    assert!(bowed > 50 && taut == bowed, "{taut} of {bowed}");
}
