"""The Python argument layer never panics: random mutations of the arguments of `load_world`,
`run`, `compare` and `sweep` (the values the attack campaigns tried: NaN, infinities, huge
and negative numbers, wrong types, unknown names, a controller twice, table-valued `--set`
keys) end in a result or in one of the package's typed exceptions (WorldError, a ValueError,
TypeError, OverflowError or FlotillaError), never in `pyo3_runtime.PanicException` (a
BaseException that `except Exception` misses). Seeded, so a failure repeats."""

import math
import os
import random

import pytest

import flotilla

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PAPER = os.path.join(ROOT, "worlds", "paper_tank.toml")

NUMBERS = [0, 1, -1, 0.5, math.nan, math.inf, -math.inf, 1e308, 2**64, -(2**63), "x", None, [1]]
SETS = [
    "vehicles.0=5",
    "vehicles.0={mass=0.05}",
    "simulation.duration=0.001",
    "monitors.max_speed=1e308",
    "monitors.off=[\"max_speed\"]",
    "controller.params.geometric={cable_angles=[0.1]}",
    "reference.speed_x=1e9",
    "load.mass=nan",
    "simulation.seed=-1",
    "=",
    "",
    "a.b.c=1",
]
CONTROLLERS = ["geometric", "nope", "", 5, None, ["geometric", "geometric"], []]
TYPED = (flotilla.WorldError, flotilla.FlotillaError, ValueError, TypeError, OverflowError)


def short():
    return flotilla.load_world(PAPER, set=["simulation.duration=0.2", "simulation.settle_time=0.1"])


def case(rng, w, tmp):
    kind = rng.randrange(4)
    if kind == 0:
        return flotilla.load_world(PAPER, set=rng.sample(SETS, rng.randrange(1, 3)))
    if kind == 1:
        kwargs = {}
        for k in rng.sample(["seed", "duration", "plant"], rng.randrange(0, 3)):
            kwargs[k] = rng.choice(NUMBERS + ["ideal", "rapier", "bogus"])
        return flotilla.run(w, rng.choice(CONTROLLERS[:4]), **kwargs)
    if kind == 2:
        c = rng.choice(CONTROLLERS)
        return flotilla.compare(w, c if isinstance(c, list) else [c], seeds=rng.choice(NUMBERS))
    return flotilla.sweep(
        os.path.join(ROOT, "sweeps", "smoke.toml"),
        tmp,
        jobs=rng.choice([0, -1, 10**6, 10**30, math.nan, "2"]),
        shard=rng.choice([None, "0/0", "3/2", "x", "1/1"]),
    )


def test_random_arguments_end_in_a_result_or_a_typed_exception(tmp_path):
    rng = random.Random(29)
    w = short()
    for i in range(150):
        try:
            case(rng, w, tmp_path / f"s{i}")
        except TYPED:
            pass
        except BaseException as e:  # noqa: BLE001 - a panic is what this test is for
            pytest.fail(f"case {i}: {type(e).__module__}.{type(e).__name__}: {e}")
