"""A scripted policy through the vector environment: K paper tanks stepped inside Rust across
threads, one numpy array of actions in and one of observations out per tick, no Python loop
over environments. The policy holds both thrusters of every vehicle at the set point that
balances the load's drag at the reference speed, steering by the observed cable angle error;
it is a sanity check of the API, not a good controller.

``python examples/python/vector_policy.py [K] [ticks]`` prints the mean reward and the
episodes finished.
"""

import sys
import time
from typing import Tuple

import numpy as np
import numpy.typing as npt

from flotilla.gym import TowVectorEnv


def policy(obs: npt.NDArray[np.float64], n: int) -> npt.NDArray[np.float64]:
    """Actions (K, N, 2) from observations (K, 10 + 13 N)."""
    k = obs.shape[0]
    a = np.full((k, n, 2), -0.3)  # a little forward thrust (action -1 is full reverse)
    ex, ey = obs[:, 0], obs[:, 1]
    vx, vy = obs[:, 6], obs[:, 7]
    # behind the reference along its direction of travel: push harder
    behind = -(ex * vx + ey * vy) / np.maximum(np.hypot(vx, vy), 1e-6)
    a += np.clip(5.0 * behind, -0.5, 0.5)[:, None, None]
    clipped: npt.NDArray[np.float64] = np.clip(a, -1.0, 1.0)
    return clipped


def main(k: int = 16, ticks: int = 600) -> Tuple[float, int]:
    env = TowVectorEnv("paper_tank", num_envs=k)
    shape = env.single_action_space.shape
    assert shape is not None
    n = shape[0]
    obs, _ = env.reset(seed=42)
    total, done = 0.0, 0
    start = time.perf_counter()
    for _ in range(ticks):
        obs, reward, terminated, truncated, info = env.step(policy(obs, n))
        total += float(reward.sum())
        done += int(terminated.sum() + truncated.sum())
    wall = time.perf_counter() - start
    print(f"K = {k}: {ticks} ticks, mean reward per tick {total / (k * ticks):.4f}, "
          f"{done} episodes ended, {k * ticks / wall:.0f} env ticks/s")
    return total / (k * ticks), done


if __name__ == "__main__":
    main(*(int(x) for x in sys.argv[1:3]))
