//! The sweep spec format and its seed streams, through the library and `flotilla sweep`: world
//! seeds and random draws derive from (sweep seed, run index) only; draws stay within their
//! bounds and repeat; linspace hits both ends; a parameter can set several keys and fill a
//! structured field through a template; bad specs (unknown key, non-finite number, a value that
//! makes an invalid world, bad ranges) exit 2 naming the file, the field or parameter and the
//! rule, never panicking.

use std::path::{Path, PathBuf};

use crate::common::flotilla;
use flotilla::sweep::spec::toml_text;
use flotilla::sweep::Plan;

fn spec_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("{name}.sweep.toml"))
}

fn with_world(body: &str) -> String {
    format!(
        "world = \"{}/worlds/paper_tank.toml\"\ncontrollers = [\"geometric\", \"formation_pd\"]\n{body}",
        env!("CARGO_MANIFEST_DIR")
    )
}

fn plan(body: &str) -> Plan {
    Plan::parse(
        &with_world(body),
        Path::new("test.toml"),
        &flotilla::control::registry::Registry::builtin(),
    )
    .unwrap_or_else(|e| panic!("{e}"))
}

fn float(v: &toml::Value) -> f64 {
    v.as_float().unwrap_or_else(|| panic!("{v} is not a float"))
}

const GRID: &str = "seeds = 3\n[[param]]\nname = \"m\"\nkey = \"load.mass\"\nvalues = [0.1, 0.2]\n";

#[test]
fn world_seeds_derive_from_the_sweep_seed_and_the_run_index() {
    let a = plan(&format!("seed = 1\n{GRID}"));
    let b = plan(&format!("seed = 2\n{GRID}"));
    let n = a.total_runs().unwrap();
    assert_eq!(n, 2 * 3 * 2);
    let seeds: Vec<u64> = (0..n).map(|i| a.world_seed(i)).collect();
    assert_eq!(
        seeds,
        (0..n)
            .map(|i| plan(&format!("seed = 1\n{GRID}")).world_seed(i))
            .collect::<Vec<_>>()
    );
    for i in 0..n {
        assert_ne!(a.world_seed(i), b.world_seed(i), "run {i}");
        // the controllers of one sample share the world seed; samples differ
        assert_eq!(seeds[i as usize], seeds[(i - i % 2) as usize]);
        if i % 2 == 0 && i > 0 {
            assert_ne!(seeds[i as usize], seeds[i as usize - 2]);
        }
    }
    // the enumeration visits every (cell, replicate, controller) once
    let mut seen: Vec<(u64, u64, usize)> = (0..n)
        .map(|i| a.run(i))
        .map(|r| (r.cell, r.replicate, r.controller))
        .collect();
    seen.sort();
    seen.dedup();
    assert_eq!(seen.len() as u64, n);
}

#[test]
fn random_draws_stay_in_bounds_and_repeat() {
    let body = "seed = 5\ndraws = 200\n\
        [[param]]\nname = \"u\"\nkey = \"load.mass\"\nuniform = { low = 0.05, high = 0.15 }\n\
        [[param]]\nname = \"lu\"\nkey = \"load.inertia\"\nlog_uniform = { low = 1e-5, high = 1e-3 }\n\
        [[param]]\nname = \"n\"\nkey = \"vehicles.0.mass\"\nnormal = { mean = 0.045, std = 0.001 }\n\
        [[param]]\nname = \"g\"\nkey = \"vehicles.1.mass\"\nvalues = [0.04, 0.05]\n";
    let (p, q) = (plan(body), plan(body));
    assert_eq!(p.cells, 2);
    assert_eq!(p.total_runs(), Some(2 * 200 * 2));
    let mut us = Vec::new();
    for cell in 0..2 {
        for draw in 0..200 {
            let v = p.values(cell, draw);
            assert_eq!(v, q.values(cell, draw), "reproducible");
            let (u, lu, n) = (float(&v[0]), float(&v[1]), float(&v[2]));
            assert!((0.05..=0.15).contains(&u), "{u}");
            assert!((1e-5..=1e-3).contains(&lu), "{lu}");
            assert!((n - 0.045).abs() < 0.01, "{n}");
            assert_eq!(float(&v[3]), [0.04, 0.05][cell as usize]);
            us.push(u);
        }
    }
    us.sort_by(f64::total_cmp);
    us.dedup();
    assert_eq!(us.len(), 400, "every draw differs");
    let mean = us.iter().sum::<f64>() / 400.0;
    assert!((mean - 0.1).abs() < 0.01, "mean {mean}");
    // another sweep seed, other draws
    assert_ne!(
        plan(&body.replace("seed = 5", "seed = 6")).values(0, 0),
        p.values(0, 0)
    );
}

#[test]
fn linspace_hits_both_ends() {
    let p = plan(
        "[[param]]\nname = \"a\"\nkey = \"load.mass\"\nlinspace = { start = 0.1, stop = 0.3, num = 3 }\n\
         [[param]]\nname = \"b\"\nkey = \"load.inertia\"\nlinspace = { start = 1e-4, stop = 7e-4, num = 1 }\n\
         [[param]]\nname = \"c\"\nkey = \"vehicles.0.mass\"\nlinspace = { start = 0.01, stop = 0.07, num = 7 }\n",
    );
    let vals = |i| {
        p.families[0]
            .grid_values(i)
            .iter()
            .map(float)
            .collect::<Vec<_>>()
    };
    assert_eq!(vals(0), [0.1, 0.2, 0.30000000000000004f64.min(0.3)]);
    assert_eq!(vals(0)[2], 0.3);
    assert_eq!(vals(1), [1e-4]);
    let c = vals(2);
    assert_eq!((c[0], c[6], c.len()), (0.01, 0.07, 7));
    assert_eq!(p.cells, 3 * 7);
    // the last grid parameter varies fastest
    assert_eq!(p.families[0].cell_position(8), [1, 0, 1]);
}

#[test]
fn one_parameter_sets_several_keys_and_fills_a_template() {
    let p = plan(
        "set = [\"simulation.duration=2.0\", \"simulation.settle_time=1.0\"]\n\
         [[param]]\nname = \"slack\"\nkeys = [\"vehicles.0.start.slack\", \"vehicles.1.start.slack\"]\nvalues = [0.05]\n\
         [[param]]\nname = \"current\"\nkey = \"water.current\"\n\
         template = \"{kind=\\\"uniform\\\",velocity=[{},0.0]}\"\nuniform = { low = 0.01, high = 0.02 }\n",
    );
    let v = p.values(0, 0);
    let cur = toml_text(&v[1]);
    let o = p.overrides(0, 0);
    assert_eq!(
        o,
        [
            "simulation.duration=2.0".to_string(),
            "simulation.settle_time=1.0".into(),
            "vehicles.0.start.slack=0.05".into(),
            "vehicles.1.start.slack=0.05".into(),
            format!("water.current={{kind=\"uniform\",velocity=[{cur},0.0]}}"),
        ]
    );
    let m = flotilla::world::Model::load(
        &p.world_path(&p.families[0]),
        &o,
        &flotilla::control::registry::Registry::builtin(),
    )
    .expect("valid world");
    let w = m.world();
    assert_eq!(
        w.water.current,
        flotilla::world::Current::Uniform {
            velocity: [float(&v[1]), 0.0]
        }
    );
    for veh in &w.vehicles {
        assert!(
            matches!(veh.start, flotilla::world::VehicleStart::Cable { slack, .. } if slack == 0.05)
        );
    }
}

/// Writes a spec, runs `flotilla sweep` on it and asserts exit 2 with every needle.
fn rejected(name: &str, text: &str, needles: &[&str]) {
    let p = spec_path(name);
    std::fs::write(&p, text).unwrap();
    let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("{name}-out"));
    let (code, stdout, err) =
        flotilla(&["sweep", p.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert_eq!(code, 2, "{name}: {stdout}{err}");
    assert!(!err.contains("panicked"), "{name}: {err}");
    for n in needles
        .iter()
        .chain(&[p.file_name().unwrap().to_str().unwrap()])
    {
        assert!(err.contains(n), "{name}: `{n}` missing from:\n{err}");
    }
    assert!(
        !out.join("results.csv").exists(),
        "{name}: no run may start"
    );
}

#[test]
fn bad_specs_exit_2_with_a_clear_message() {
    rejected(
        "unknown_key",
        &with_world("seeds = 1\nrepeats = 3\n"),
        &[":4:1:", "unknown field `repeats`"],
    );
    rejected(
        "unknown_param_key",
        &with_world("[[param]]\nname = \"m\"\nkey = \"load.mass\"\nvalue = [1.0]\n"),
        &[":6:1:", "unknown field `value`"],
    );
    rejected(
        "non_finite",
        &with_world("[success]\nsettled_rms_max = nan\n"),
        &[":4:19:", "success.settled_rms_max", "finite"],
    );
    rejected(
        "negative_mass",
        &with_world("[[param]]\nname = \"load_mass\"\nkey = \"load.mass\"\nvalues = [0.1, -0.1]\n"),
        &[
            "parameter `load_mass` = -0.1",
            "cell 1",
            "load.mass",
            "invalid world",
        ],
    );
    rejected(
        "bad_linspace",
        &with_world("[[param]]\nname = \"m\"\nkey = \"load.mass\"\nlinspace = { start = 0.1, stop = 0.2, num = 0 }\n"),
        &["param[0] (`m`)", "linspace.num must be ≥ 1"],
    );
    rejected(
        "two_axes",
        &with_world("[[param]]\nname = \"m\"\nkey = \"load.mass\"\nvalues = [0.1]\nuniform = { low = 0.1, high = 0.2 }\n"),
        &["exactly one of"],
    );
    rejected(
        "bad_uniform",
        &with_world(
            "[[param]]\nname = \"m\"\nkey = \"load.mass\"\nuniform = { low = 0.2, high = 0.1 }\n",
        ),
        &["low must be ≤ high"],
    );
    rejected(
        "unknown_controller",
        &with_world("").replace("formation_pd", "nope"),
        &["controllers[1]", "unknown controller `nope`"],
    );
    rejected(
        "no_template_slot",
        &with_world("[[param]]\nname = \"c\"\nkey = \"water.current\"\ntemplate = \"{kind=\\\"none\\\"}\"\nvalues = [1.0]\n"),
        &["template", "no `{}`"],
    );
    rejected(
        "bad_key",
        &with_world("[[param]]\nname = \"m\"\nkey = \"load.masss\"\nvalues = [0.1]\n"),
        &["parameter `m` = 0.1", "masss"],
    );
    rejected(
        "draws_without_random",
        &with_world("draws = 4\n"),
        &["draws", "no parameter is random"],
    );
}

#[test]
fn the_shipped_sweeps_load() {
    // every bundled sweep parses against the registry (its controllers, keys and values); the
    // currents sweep is the issue-14 grid: 25 current cells, every bundled tension controller
    let reg = flotilla::control::registry::Registry::builtin();
    for name in ["smoke", "slack_robustness", "currents"] {
        let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(format!("sweeps/{name}.toml"));
        let plan = Plan::load(&path, &reg).unwrap_or_else(|e| panic!("{name}: {e}"));
        if name == "currents" {
            assert_eq!(plan.cells, 25);
            assert!(plan.controllers.iter().any(|c| c == "geometric_paper"));
        }
    }
}
