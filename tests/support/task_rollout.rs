//! The Gymnasium task's reference rollout, shared by the Rust test of `flotilla::task`
//! (`tests/harness/task.rs`) and the cross-language check (`tests/packages.rs` writes it as JSON
//! for `python/tests/test_gym.py`, which replays it through `flotilla.gym.TowEnv` and asserts
//! the same bits): the paper tank with sensor noise and a random current (so that the seed matters), a fixed seed,
//! and the deterministic action
//! `a[i][j] = sin(0.1 k + i + j)` at step k for [`STEPS`] steps (or until the episode ends).

use flotilla::control::registry::Registry;
use flotilla::runner::PlantKind;
use flotilla::task::{Task, Weights};
use flotilla::world::Model;

/// The world every rollout runs.
pub const WORLD: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/paper_tank.toml");
/// The overrides on [`WORLD`]: position noise and a random current, so that the seed drives
/// the observations and the plant (the rewards: the actions are open loop).
pub const SET: &[&str] = &[
    "sensors.position_noise=0.002",
    r#"water.current={ kind = "gauss_markov", mean = [0.0, 0.0], sigma = 0.005, tau = 2.0 }"#,
];
/// The seed of the reference rollout.
pub const SEED: u64 = 7;
/// Steps after the reset (fewer when the episode ends first).
pub const STEPS: usize = 200;

/// The normalised action of vehicle `i`'s thruster `j` (0 left, 1 right) at step `k`.
pub fn action(k: usize, i: usize, j: usize) -> f64 {
    (0.1 * k as f64 + i as f64 + j as f64).sin()
}

/// What a rollout gave: the reset's observation then one per step, and per step the action
/// (flattened N × 2), the reward, the flags and the tracking error.
#[derive(Debug, Clone, PartialEq)]
pub struct Rollout {
    pub obs_dim: usize,
    pub vehicles: usize,
    pub observations: Vec<Vec<f64>>,
    pub actions: Vec<Vec<f64>>,
    pub rewards: Vec<f64>,
    pub terminated: Vec<bool>,
    pub truncated: Vec<bool>,
    pub errors: Vec<f64>,
}

/// [`WORLD`] with [`SET`] as a [`Task`] with the default plant, duration and weights.
pub fn task() -> Task {
    task_of(WORLD, SET)
}

/// The world file `world` with `set` as a [`Task`] with the default plant, duration and
/// weights.
pub fn task_of(world: &str, set: &[&str]) -> Task {
    let reg = Registry::builtin();
    let set: Vec<String> = set.iter().map(|s| s.to_string()).collect();
    let model = Model::load(world.as_ref(), &set, &reg).expect("bundled world");
    Task::new(
        &model,
        PlantKind::Rapier,
        None,
        true,
        Weights::default(),
        reg,
    )
    .expect("the paper tank is a valid task")
}

/// Resets `task` with `seed` and steps it with [`action`] for [`STEPS`] steps.
pub fn rollout(task: &mut Task, seed: u64) -> Rollout {
    let n = task.vehicles();
    let dim = Task::obs_dim(n);
    let mut obs = vec![0.0; dim];
    task.reset(seed, &mut obs).expect("reset");
    let mut out = Rollout {
        obs_dim: dim,
        vehicles: n,
        observations: vec![obs.clone()],
        actions: Vec::new(),
        rewards: Vec::new(),
        terminated: Vec::new(),
        truncated: Vec::new(),
        errors: Vec::new(),
    };
    for k in 0..STEPS {
        let a: Vec<f64> = (0..n)
            .flat_map(|i| (0..2).map(move |j| action(k, i, j)))
            .collect();
        let s = task.step(&a, &mut obs);
        out.observations.push(obs.clone());
        out.actions.push(a);
        out.rewards.push(s.reward);
        out.terminated.push(s.terminated);
        out.truncated.push(s.truncated);
        out.errors.push(s.error);
        if s.terminated || s.truncated {
            break;
        }
    }
    out
}

/// The bits of `x` as 16 hex digits (`f64::to_bits`): exact across languages.
fn bits(x: f64) -> serde_json::Value {
    format!("{:016x}", x.to_bits()).into()
}

fn bits_rows(rows: &[Vec<f64>]) -> serde_json::Value {
    rows.iter()
        .map(|r| r.iter().map(|&x| bits(x)).collect::<Vec<_>>())
        .collect::<Vec<_>>()
        .into()
}

/// The rollout as JSON: the world, its overrides, the seed, and every float as the hex of its
/// bits.
pub fn to_json(r: &Rollout, seed: u64) -> String {
    let v = serde_json::json!({
        "world": WORLD,
        "set": SET,
        "seed": seed,
        "vehicles": r.vehicles,
        "obs_dim": r.obs_dim,
        "observations": bits_rows(&r.observations),
        "actions": bits_rows(&r.actions),
        "rewards": r.rewards.iter().map(|&x| bits(x)).collect::<Vec<_>>(),
        "errors": r.errors.iter().map(|&x| bits(x)).collect::<Vec<_>>(),
        "terminated": r.terminated,
        "truncated": r.truncated,
    });
    serde_json::to_string_pretty(&v).expect("JSON")
}
