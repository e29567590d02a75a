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

use crate::counting_alloc::allocations;

fn world() -> World {
    load_world(
        concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/paper_tank.toml").as_ref(),
        &[],
    )
    .expect("bundled world")
}

fn controllers(w: &World) -> Vec<(&'static str, Box<dyn Controller>)> {
    let reg = Registry::builtin();
    flotilla::control::registry::entries()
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
        if name == "mpc" {
            // clarabel's solve rebuilds one hash table of its internal timers on every call
            // (upstream, not switchable off): at most one per update, never more; measured 69
            // in 100 updates (a tick whose QP solves twice, hard then soft, makes two)
            assert!(n <= 100, "{name}: {n} allocations in 100 updates");
        } else {
            assert_eq!(n, 0, "{name}: {n} allocations in 100 updates");
        }
    }
}

#[test]
fn controller_modules_do_not_import_the_engine() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/src/control");
    let mut checked = 0;
    // a controller split into a folder (`mpc/mod.rs` and its parts) is read file by file
    let mut dirs = vec![std::path::PathBuf::from(dir)];
    while let Some(d) = dirs.pop() {
        for e in std::fs::read_dir(&d).expect("src/control") {
            let p = e.expect("entry").path();
            if p.is_dir() {
                dirs.push(p);
                continue;
            }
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
    }
    assert!(checked >= 5);
}

/// The layers of `src/`, bottom first (the same list as `lib.rs`'s docs): a module may use only
/// modules of lower layers.
const LAYERS: &[&[&str]] = &[
    &["input", "geometry", "trajectory", "chain"],
    &["world"],
    &["plant", "water", "waves", "wind", "hydro", "disturbance"],
    &["physics", "ideal"],
    &["control"],
    &[
        "sensing",
        "actuation",
        "metrics",
        "record",
        "manifest",
        "outdir",
    ],
    &["runlog"],
    &["report"],
    &["runner"],
    &["task"],
    &["rundir", "compare", "bench"],
    &["sweep"],
    &["cli"],
];

/// Every `.rs` file under `src/` with its module path (`src/control/mod.rs` → `control`).
fn source_modules() -> Vec<(Vec<String>, std::path::PathBuf)> {
    fn walk(dir: &std::path::Path, out: &mut Vec<std::path::PathBuf>) {
        for e in std::fs::read_dir(dir).expect("src dir") {
            let p = e.expect("entry").path();
            if p.is_dir() {
                walk(&p, out);
            } else if p.extension().is_some_and(|x| x == "rs") {
                out.push(p);
            }
        }
    }
    let root = std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/src"));
    let mut files = Vec::new();
    walk(root, &mut files);
    files.sort();
    files
        .into_iter()
        .map(|p| {
            let rel = p.strip_prefix(root).expect("under src").with_extension("");
            let mut m: Vec<String> = rel
                .iter()
                .map(|s| s.to_string_lossy().into_owned())
                .collect();
            if matches!(m.last().map(String::as_str), Some("mod" | "lib" | "main")) {
                m.pop();
            }
            (m, p)
        })
        .collect()
}

/// The module paths a file's code names through `crate::`, `super::` and `self::` (brace
/// groups expanded), resolved against the file's module `m`; comments are skipped.
fn named_paths(code: &str, m: &[String]) -> Vec<Vec<String>> {
    fn ws(s: &[u8], i: &mut usize) {
        while *i < s.len() && s[*i].is_ascii_whitespace() {
            *i += 1;
        }
    }
    fn ident(s: &[u8], i: &mut usize) -> String {
        let start = *i;
        while *i < s.len() && (s[*i].is_ascii_alphanumeric() || s[*i] == b'_') {
            *i += 1;
        }
        String::from_utf8_lossy(&s[start..*i]).into_owned()
    }
    fn tree(s: &[u8], i: &mut usize, mut path: Vec<String>, out: &mut Vec<Vec<String>>) {
        loop {
            ws(s, i);
            if s.get(*i) == Some(&b'{') {
                *i += 1;
                while *i < s.len() {
                    ws(s, i);
                    match s.get(*i) {
                        Some(b'}') => {
                            *i += 1;
                            return;
                        }
                        Some(b',') => *i += 1,
                        _ => {
                            let before = *i;
                            tree(s, i, path.clone(), out);
                            if *i == before {
                                *i += 1; // `*`, `as`, anything else: step over it
                            }
                        }
                    }
                }
                return;
            }
            let id = ident(s, i);
            if id.is_empty() {
                out.push(path);
                return;
            }
            path.push(id);
            if s[*i..].starts_with(b"::") {
                *i += 2;
            } else {
                out.push(path);
                return;
            }
        }
    }
    let code: String = code
        .lines()
        .map(|l| l.split("//").next().unwrap_or(""))
        .collect::<Vec<_>>()
        .join("\n");
    let s = code.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < s.len() {
        let boundary = i == 0 || !(s[i - 1].is_ascii_alphanumeric() || s[i - 1] == b'_');
        let head = ["crate::", "super::", "self::"]
            .into_iter()
            .find(|h| boundary && s[i..].starts_with(h.as_bytes()));
        let Some(head) = head else {
            i += 1;
            continue;
        };
        i += head.len();
        let mut base: Vec<String> = match head {
            "crate::" => Vec::new(),
            "self::" => m.to_vec(),
            _ => m[..m.len().saturating_sub(1)].to_vec(),
        };
        // further `super::`s climb on
        while s[i..].starts_with(b"super::") {
            base.pop();
            i += "super::".len();
        }
        tree(s, &mut i, base, &mut out);
    }
    out
}

/// Module-to-module uses in `src/`, each as (user, used, file, the path named).
fn module_uses() -> Vec<(Vec<String>, Vec<String>, std::path::PathBuf, String)> {
    let modules = source_modules();
    let known: Vec<&Vec<String>> = modules.iter().map(|(m, _)| m).collect();
    let mut uses = Vec::new();
    for (m, p) in &modules {
        let code = std::fs::read_to_string(p).expect("read");
        for path in named_paths(&code, m) {
            // the longest prefix of the path that is a module of ours
            let used = (1..=path.len())
                .rev()
                .map(|k| path[..k].to_vec())
                .find(|q| known.contains(&q));
            if let Some(used) = used {
                if &used != m {
                    uses.push((m.clone(), used, p.clone(), path.join("::")));
                }
            }
        }
    }
    uses
}

fn layer_of(top: &str) -> usize {
    LAYERS
        .iter()
        .position(|l| l.contains(&top))
        .unwrap_or_else(|| panic!("module `{top}` is in no layer: add it to LAYERS and lib.rs"))
}

#[test]
fn modules_use_only_layers_below_their_own() {
    let uses = module_uses();
    assert!(
        uses.len() > 100,
        "the scan found too few uses: {}",
        uses.len()
    );
    let mut upward = Vec::new();
    for (user, used, file, path) in &uses {
        let (Some(a), Some(b)) = (user.first(), used.first()) else {
            continue; // lib.rs and main.rs
        };
        if a != b && layer_of(b) >= layer_of(a) {
            upward.push(format!(
                "{}: `{a}` (layer {}) uses `{path}` (layer {})",
                file.display(),
                layer_of(a),
                layer_of(b)
            ));
        }
    }
    assert!(
        upward.is_empty(),
        "uses that are not downward:\n{}",
        upward.join("\n")
    );
}

#[test]
fn no_import_circles_between_modules() {
    // a module and its own submodules name each other by nature (`mod x;`, `use super::T`);
    // every other pair of modules must not reach each other
    let uses = module_uses();
    let nested = |a: &[String], b: &[String]| a.starts_with(b) || b.starts_with(a);
    let mut edges: Vec<(Vec<String>, Vec<String>)> = uses
        .into_iter()
        .filter(|(a, b, _, _)| !nested(a, b))
        .map(|(a, b, _, _)| (a, b))
        .collect();
    edges.sort();
    edges.dedup();
    let next = |m: &Vec<String>| -> Vec<Vec<String>> {
        edges
            .iter()
            .filter(|(a, _)| a == m)
            .map(|(_, b)| b.clone())
            .collect()
    };
    for (start, _) in &edges {
        // depth-first from `start`: reaching it again is a circle
        let mut stack = vec![(start.clone(), vec![start.join("::")])];
        let mut seen: Vec<Vec<String>> = Vec::new();
        while let Some((m, trail)) = stack.pop() {
            for n in next(&m) {
                let mut t = trail.clone();
                t.push(n.join("::"));
                assert!(&n != start, "import circle: {}", t.join(" → "));
                if !seen.contains(&n) {
                    seen.push(n.clone());
                    stack.push((n, t));
                }
            }
        }
    }
}
