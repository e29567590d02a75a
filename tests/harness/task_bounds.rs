//! The task's observation bounds (`Task::observation_bounds`): finite, one pair per entry, and
//! met by whole episodes of random thrust on the bundled worlds (tank, slack start, chain,
//! harbour) with no entry clipped (the clip itself and its count: `flotilla::task`'s unit
//! test).

use flotilla::task::Task;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::task_rollout::task_of;

fn task(world: &str, set: &[&str]) -> Task {
    task_of(
        &format!("{}/worlds/{world}.toml", env!("CARGO_MANIFEST_DIR")),
        set,
    )
}

/// An episode of uniform random actions: every observation, and whether it ended early.
fn random_episode(t: &mut Task, seed: u64, steps: usize) -> (Vec<Vec<f64>>, bool) {
    let dim = Task::obs_dim(t.vehicles());
    let mut obs = vec![0.0; dim];
    t.reset(seed, &mut obs).expect("reset");
    let mut all = vec![obs.clone()];
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut a = vec![0.0; 2 * t.vehicles()];
    for _ in 0..steps {
        a.iter_mut().for_each(|x| *x = rng.random_range(-1.0..=1.0));
        let out = t.step(&a, &mut obs);
        all.push(obs.clone());
        if out.terminated || out.truncated {
            return (all, out.terminated);
        }
    }
    (all, false)
}

fn within(t: &Task, o: &[f64]) -> bool {
    let (lo, hi) = t.observation_bounds();
    o.iter()
        .zip(lo.iter().zip(hi))
        .all(|(x, (l, h))| l <= x && x <= h)
}

#[test]
fn random_thrust_on_the_bundled_worlds_stays_inside_the_finite_bounds() {
    for world in [
        "paper_tank",
        "slack_start",
        "paper_tank_chain",
        "harbour_tow",
    ] {
        let mut t = task(world, &[]);
        let (lo, hi) = t.observation_bounds();
        let dim = Task::obs_dim(t.vehicles());
        assert_eq!((lo.len(), hi.len()), (dim, dim), "{world}");
        assert!(
            lo.iter()
                .zip(hi)
                .all(|(l, h)| l.is_finite() && h.is_finite() && l <= h),
            "{world}: {lo:?} {hi:?}"
        );
        for seed in [1, 2] {
            // measured: no entry clipped in 600 steps (10 s of the tank, 30 s of the harbour)
            let (all, _) = random_episode(&mut t, seed, 600);
            assert!(all.iter().all(|o| within(&t, o)), "{world}");
            assert_eq!(t.clipped(), 0, "{world}, seed {seed}");
        }
    }
}
