"""Control ticks per second on paper_tank (60 Hz control, 4 physics steps per tick):
(a) the Rust loop (`run` with the Rust `open_loop` controller, the runner's own wall time),
medians of `repeats` runs each,
(b) the same loop with a trivial Python controller (returns a preallocated zero array),
(c) `TowEnv` stepped from Python, (d) `TowVectorEnv` at K = 1, 16, 64 (K env ticks per step,
threads = rayon's default, one per core). Build the extension with
`maturin develop --release` for figures (the tests' build is a debug profile).

``python examples/python/throughput.py [repeats]``
"""

import statistics
import sys
import time
from typing import Any, Callable

import numpy as np
import numpy.typing as npt

import flotilla
from flotilla.gym import TowEnv, TowVectorEnv


class Trivial:
    def reset(self, plant: Any, seed: int) -> None:
        self.out = np.zeros((len(plant.vehicles), 2))

    def update(self, obs: Any) -> npt.NDArray[np.float64]:
        return self.out


def best(f: Callable[[], float], repeats: int) -> float:
    """The median rate of `repeats` runs (the host has slow spells; see docs/results.md, Performance)."""
    return statistics.median(f() for _ in range(repeats))


def main(repeats: int = 5) -> None:
    world = flotilla.load_world("paper_tank")
    ticks = round(world.duration / world.control_period)

    def rust() -> float:
        m = flotilla.run(world, "open_loop")
        return float(ticks / m["wall_time_s"])

    def python_ctrl() -> float:
        m = flotilla.run(world, Trivial())
        return float(ticks / m["wall_time_s"])

    def gym_env() -> float:
        env = TowEnv(world)
        env.reset(seed=1)
        a = np.zeros((2, 2))
        t0 = time.perf_counter()
        for _ in range(ticks):
            env.step(a)
        return ticks / (time.perf_counter() - t0)

    def vec(k: int) -> Callable[[], float]:
        def f() -> float:
            env = TowVectorEnv(world, num_envs=k)
            env.reset(seed=1)
            a = np.zeros((k, 2, 2))
            steps = max(ticks // k, 200)
            t0 = time.perf_counter()
            for _ in range(steps):
                env.step(a)
            return k * steps / (time.perf_counter() - t0)

        return f

    r = best(rust, repeats)
    p = best(python_ctrl, repeats)
    print(f"(a) Rust loop (open_loop)      {r:10.0f} ticks/s  {1e6 / r:7.2f} us/tick")
    print(f"(b) trivial Python controller  {p:10.0f} ticks/s  {1e6 / p:7.2f} us/tick "
          f"(+{1e6 / p - 1e6 / r:.2f} us/tick over (a))")
    g = best(gym_env, repeats)
    print(f"(c) TowEnv                     {g:10.0f} ticks/s  {1e6 / g:7.2f} us/tick")
    for k in (1, 16, 64):
        v = best(vec(k), repeats)
        print(f"(d) TowVectorEnv K = {k:<3}       {v:10.0f} ticks/s  {v / r:6.2f} x (a)")


if __name__ == "__main__":
    main(*(int(x) for x in sys.argv[1:2]))
