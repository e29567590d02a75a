"""PPO (stable-baselines3, its default hyperparameters) on the tow at 10 Hz control: K = 8 environments stepped
in Rust through ``flotilla.sb3.TowSB3VecEnv``, 256 ticks each per rollout (SB3's default
rollout of 2048 steps, shared by the 8), the start drawn per episode (load offset ±4 cm,
heading ±0.3 rad, slack up to 10 %), then the learned policy judged on held-out seeds against
the policy before training.

``python examples/python/train_ppo.py [steps] [out.csv]`` (default 300 000 steps) (needs ``pip install
stable-baselines3``) prints the steps/s inside SB3, the evaluation before and after, and writes
the learning curve (steps, mean return of the last 20 episodes) to ``out.csv`` (default
``ppo_curve.csv``) and, with matplotlib installed, beside it as an SVG. Evaluation: 8 episodes of seeds 10_000.., deterministic
actions; the mean over the episode of the load's distance from its reference, the return and
how each episode ended.
"""

import csv
import sys
import time
from typing import Any, Dict, List

import numpy as np

from flotilla.sb3 import TowSB3VecEnv

WORLD = "paper_tank"
# the tow at 10 Hz control: PPO's discount (gamma = 0.99) looks about 100 steps ahead, 10 s
# here; at the world's own 60 Hz that is 1.7 s, shorter than the load takes to answer, and
# PPO learns nothing in 500 000 steps (docs/results.md#ppo)
SET = ["simulation.control_rate=10.0"]
RANDOMIZE = {"load_lateral": 0.04, "load_heading": 0.3, "slack": 0.1}


def evaluate(model: Any, episodes: int = 8) -> Dict[str, Any]:
    """Deterministic episodes on held-out seeds: mean tracking error (m), return, endings."""
    env = TowSB3VecEnv(WORLD, num_envs=episodes, randomize=RANDOMIZE, set=SET)
    env.seed(10_000)
    obs: Any = env.reset()
    returns = np.zeros(episodes)
    errors: List[List[float]] = [[] for _ in range(episodes)]
    ended: List[str] = [""] * episodes
    while not all(ended):
        action, _ = model.predict(obs, deterministic=True)
        obs, rewards, dones, infos = env.step(action)
        for k in range(episodes):
            if ended[k]:
                continue
            returns[k] += rewards[k]
            errors[k].append(infos[k]["tracking_error"])
            if dones[k]:
                ended[k] = infos[k].get("termination", "truncated")
    return {
        "tracking_error_m": float(np.mean([np.mean(e) for e in errors])),
        "return": float(np.mean(returns)),
        "endings": sorted(set(ended)),
    }


def main() -> None:
    from stable_baselines3 import PPO
    from stable_baselines3.common.callbacks import BaseCallback
    from stable_baselines3.common.vec_env import VecMonitor

    steps = int(sys.argv[1]) if len(sys.argv) > 1 else 300_000
    out = sys.argv[2] if len(sys.argv) > 2 else "ppo_curve.csv"
    env = VecMonitor(TowSB3VecEnv(WORLD, num_envs=8, randomize=RANDOMIZE, set=SET))
    env.seed(0)
    # SB3's default rollout (n_steps = 2048 for one env) split across the envs: n_steps = 2048
    # per env would update 8 times less often than the defaults mean to
    model = PPO("MlpPolicy", env, n_steps=2048 // env.num_envs, seed=0, verbose=0)
    print("before:", evaluate(model))

    curve: List[List[float]] = []

    class Curve(BaseCallback):  # type: ignore[misc, unused-ignore]
        def _on_rollout_end(self) -> None:
            eps = list(self.model.ep_info_buffer or [])[-20:]
            if eps:
                curve.append([self.num_timesteps, float(np.mean([e["r"] for e in eps]))])

        def _on_step(self) -> bool:
            return True

    t0 = time.perf_counter()
    model.learn(steps, callback=Curve())
    dt = time.perf_counter() - t0
    print(f"trained {steps} steps in {dt:.1f} s: {steps / dt:.0f} env steps/s inside SB3")
    print("after:", evaluate(model))
    with open(out, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["steps", "mean_return_last_20_episodes"])
        w.writerows(curve)
    print(f"learning curve: {out}")
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return
    fig, ax = plt.subplots(figsize=(6, 3.5))
    ax.plot([c[0] for c in curve], [c[1] for c in curve])
    ax.set_xlabel("environment steps")
    ax.set_ylabel("mean return, last 20 episodes")
    ax.set_title(f"PPO on {WORLD} at 10 Hz (285-step episodes; a step is worth at most 1)")
    fig.tight_layout()
    svg = out.rsplit(".", 1)[0] + ".svg"
    fig.savefig(svg)
    print(f"figure: {svg}")


if __name__ == "__main__":
    main()
