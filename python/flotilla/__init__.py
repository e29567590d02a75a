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

import os
from typing import Any, Dict, Iterable, List, Optional, Sequence, Union

from . import _flotilla
from ._flotilla import (  # noqa: F401  (re-exported)
    FlotillaError,
    Observation,
    World,
    WorldError,
    controllers,
    register_controller,
    unregister_controller,
)

__all__ = [
    "FlotillaError",
    "Log",
    "Observation",
    "World",
    "WorldError",
    "compare",
    "controllers",
    "load_world",
    "merge",
    "read_log",
    "register_controller",
    "run",
    "run_with_log",
    "suite",
    "sweep",
    "unregister_controller",
    "worlds_dir",
]

PathLike = Union[str, "os.PathLike[str]"]


def worlds_dir() -> str:
    """The bundled worlds (``worlds/`` of the source tree this package was built from)."""
    return os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(__file__))), "worlds")


def _world_path(path: PathLike) -> str:
    p = os.fspath(path)
    if not os.path.exists(p) and not os.path.dirname(p):
        bundled = os.path.join(worlds_dir(), p if p.endswith(".toml") else p + ".toml")
        if os.path.exists(bundled):
            return bundled
    return p


def load_world(path: PathLike, set: Optional[Sequence[str]] = None) -> World:
    """Reads and compiles a world file with ``--set``-style overrides such as
    ``"load.mass=0.3"``. Inside a source checkout (``maturin develop``, ``pip install -e``) a
    bundled world's name such as ``"paper_tank"`` also works; a wheel installed with pip does
    not ship ``worlds/``, so pass a path there."""
    if isinstance(set, str):
        set = [set]
    return _flotilla.load_world(_world_path(path), list(set) if set else None)


def _as_world(world: Union[World, PathLike]) -> World:
    return world if isinstance(world, World) else load_world(world)


class Log(dict):
    """A run's log: column name -> 1-D float64 numpy array (the columns of ``log.csv``)."""

    def to_pandas(self):
        """The log as a ``pandas.DataFrame`` (pandas must be installed)."""
        import pandas as pd

        return pd.DataFrame(dict(self))

    def to_polars(self):
        """The log as a ``polars.DataFrame`` (polars must be installed)."""
        import polars as pl

        return pl.DataFrame(dict(self))


def read_log(path: PathLike) -> Log:
    """A run directory's (or a ``log.csv`` file's) log as numpy arrays."""
    return Log(_flotilla.read_log(os.fspath(path)))


def run(
    world: Union[World, PathLike],
    controller: Any = None,
    plant: str = "rapier",
    seed: Optional[int] = None,
    duration: Optional[float] = None,
    out: Optional[PathLike] = None,
    *,
    log: bool = True,
    plots: bool = False,
    replay: bool = False,
    mcap: bool = False,
) -> Dict[str, Any]:
    """Runs one episode; returns its metrics (the keys of ``metrics.json``).

    ``controller`` is a registered name (default: the world's) or a Python controller object.
    With ``out`` the run directory is written as ``flotilla run --out`` writes it and its path
    is under ``"run_dir"``; ``read_log(result["run_dir"])`` reads the log. A run that ends other
    than ``completed`` is not an exception: see ``termination`` and ``termination_detail``.
    """
    return _flotilla.run(
        _as_world(world),
        controller,
        plant,
        seed,
        duration,
        None if out is None else os.fspath(out),
        log,
        plots,
        replay,
        mcap,
    )


def run_with_log(
    world: Union[World, PathLike], controller: Any = None, seed: Optional[int] = None
):
    """Runs one episode without writing files; returns ``(metrics, Log)``."""
    metrics, log = _flotilla.run_log(_as_world(world), controller, seed)
    return metrics, Log(log)


def compare(
    world: Union[World, PathLike],
    controllers: Optional[Iterable[Any]] = None,
    seeds: Union[int, Sequence[int], None] = None,
    out: Optional[PathLike] = None,
) -> List[Dict[str, Any]]:
    """Every controller (names or Python objects; default: all registered) on the same world
    and seeds (a count ``n`` means seeds 1..n), in parallel; one dict of metrics per run with
    ``controller`` and ``seed``. With ``out``, ``compare.csv``, ``summary.md`` and the figures."""
    ctrls = None if controllers is None else list(controllers)
    return _flotilla.compare(
        _as_world(world), ctrls, seeds, None if out is None else os.fspath(out)
    )


def sweep(spec: PathLike, out: PathLike, jobs: Optional[int] = None, shard: Optional[str] = None):
    """Runs (or resumes) a sweep spec into ``out``, as ``flotilla sweep`` does."""
    return _flotilla.sweep(os.fspath(spec), os.fspath(out), jobs, shard)


def suite(suite: PathLike, out: PathLike, jobs: Optional[int] = None, shard: Optional[str] = None):
    """Runs (or resumes) a scenario suite into ``out``, as ``flotilla suite`` does."""
    return _flotilla.suite(os.fspath(suite), os.fspath(out), jobs, shard)


def merge(dirs: Sequence[PathLike], out: PathLike):
    """Joins the outputs of ``sweep(..., shard="k/n")`` or ``suite(..., shard=...)`` runs into
    what one unsharded run writes, as ``flotilla merge`` does."""
    return _flotilla.merge([os.fspath(d) for d in dirs], os.fspath(out))
