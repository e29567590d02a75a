"""flotilla: autonomous surface vehicles towing a floating load on cables that can go slack.

The Python face of the Rust simulator (the same runner, plant and controllers as the
``flotilla`` command line):

- ``load_world(path, set=[...])`` compiles a world file once (bad input raises
  ``WorldError`` with the command line's file/line/field/rule lines);
- ``run``, ``run_with_log``, ``compare``, ``sweep`` and ``suite`` run it;
- a controller written in Python is any object with ``reset(plant_info, seed)`` and
  ``update(obs) -> array (N, 2)`` (surge force in N, yaw torque in N m, per vehicle); pass it to
  ``run``/``compare``, or ``register_controller(name, cls)`` so world files, sweeps and suites
  can name it;
- ``read_log(run_dir)`` gives a run's ``log.csv`` as numpy arrays;
- ``flotilla.gym`` holds the Gymnasium environments (``TowEnv``, ``TowVectorEnv``).

Frames and units: SI, radians, x east, y north, heading counter-clockwise from x.
"""

from __future__ import annotations

from typing import Any as _Any

from ._flotilla import (
    FlotillaError,
    Observation,
    World,
    WorldError,
    __version__,
    controllers,
    register_controller,
    unregister_controller,
)
from ._api import (
    Log,
    SweepResult,
    WorldNotFoundError,
    compare,
    load_world,
    merge,
    read_log,
    run,
    run_with_log,
    suite,
    suites,
    sweep,
    sweeps,
    worlds,
    worlds_dir,
)

__all__ = [
    "FlotillaError",
    "Log",
    "Observation",
    "SweepResult",
    "World",
    "WorldError",
    "WorldNotFoundError",
    "__version__",
    "compare",
    "controllers",
    "gym",
    "load_world",
    "merge",
    "pettingzoo",
    "read_log",
    "register_controller",
    "run",
    "run_with_log",
    "suite",
    "suites",
    "sweep",
    "sweeps",
    "unregister_controller",
    "worlds",
    "worlds_dir",
]


def _register_envs_if_gymnasium_is_loaded() -> None:
    # ``import gymnasium; import flotilla; gymnasium.make("flotilla/Tow-v0")`` works without
    # importing flotilla.gym by hand; gymnasium is not imported for a user who does not use it
    import sys

    if "gymnasium" in sys.modules:
        from . import gym as _gym  # noqa: F401  (registers the env ids)


_register_envs_if_gymnasium_is_loaded()


def __getattr__(name: str) -> _Any:
    # ``flotilla.gym`` and ``flotilla.pettingzoo`` on first use: they need gymnasium (and
    # pettingzoo), which plain runs do not
    if name in ("gym", "pettingzoo"):
        import importlib

        return importlib.import_module(f".{name}", __name__)
    raise AttributeError(f"module 'flotilla' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(__all__)
