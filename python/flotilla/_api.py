"""The pure-Python part of the API (re-exported by ``flotilla``)."""

from __future__ import annotations

import operator
import os
from typing import Any, Dict, Iterable, List, Optional, Sequence, Union

from . import _flotilla
from ._flotilla import World, WorldError


class WorldNotFoundError(FileNotFoundError, WorldError):
    """A world, suite or sweep file that does not exist (a ``FileNotFoundError`` and a
    ``flotilla.WorldError``)."""


_SEED_END = 2**64


def _opt_seed(value: Any, name: str = "seed") -> Optional[int]:
    """A seed argument checked: ``None`` or an int in [0, 2**64)."""
    return None if value is None else _seed(value, name)


def _seed(value: Any, name: str) -> int:
    """A seed checked: an int in [0, 2**64)."""
    if isinstance(value, bool):
        raise TypeError(f"{name} must be an int in [0, 2**64) or None, not bool")
    try:
        v = operator.index(value)
    except TypeError:
        raise TypeError(
            f"{name} must be an int in [0, 2**64) or None, not {type(value).__name__}"
        ) from None
    if not 0 <= v < _SEED_END:
        raise ValueError(f"{name} must be in [0, 2**64) (got {v})")
    return v


PathLike = Union[str, "os.PathLike[str]"]


_HERE = os.path.dirname(os.path.abspath(__file__))


def worlds_dir() -> str:
    """The bundled worlds' directory (inside the installed package)."""
    return os.path.join(_HERE, "worlds")


def _bundled(kind: str) -> List[str]:
    d = os.path.join(_HERE, kind)
    if not os.path.isdir(d):
        return []
    return sorted(f[: -len(".toml")] for f in os.listdir(d) if f.endswith(".toml"))


def worlds() -> List[str]:
    """The bundled worlds' names, each loadable as ``load_world(name)``."""
    return _bundled("worlds")


def suites() -> List[str]:
    """The bundled suites' names, each runnable as ``suite(name, out)``."""
    return _bundled("suites")


def sweeps() -> List[str]:
    """The bundled sweep specs' names, each runnable as ``sweep(name, out)``."""
    return _bundled("sweeps")


def _resolve(path: PathLike, kind: str) -> str:
    """A path as given, or a bundled file's when it is a bare name (``"paper_tank"``) that is
    not a file here."""
    p = os.fspath(path)
    if not os.path.exists(p) and not os.path.dirname(p):
        bundled = os.path.join(_HERE, kind, p if p.endswith(".toml") else p + ".toml")
        if os.path.exists(bundled):
            return bundled
    return p


def _world_path(path: PathLike) -> str:
    p = _resolve(path, "worlds")
    if not os.path.exists(p):
        raise WorldNotFoundError(
            f"{p}: no such world file (bundled worlds, loadable by name: {', '.join(worlds())})"
        )
    return p


def load_world(path: PathLike, set: Optional[Sequence[str]] = None) -> World:
    """Reads and compiles a world file with ``--set``-style overrides such as
    ``"load.mass=0.3"``. A bundled world's name (``"paper_tank"``; ``worlds()`` lists them)
    works from any directory."""
    if isinstance(set, str):
        set = [set]
    return _flotilla.load_world(_world_path(path), list(set) if set else None)


def _as_world(world: Union[World, PathLike]) -> World:
    return world if isinstance(world, World) else load_world(world)


class Log(Dict[str, Any]):
    """A run's log: column name -> 1-D float64 numpy array (the columns of ``log.csv``)."""

    def to_pandas(self) -> Any:
        """The log as a ``pandas.DataFrame`` (pandas must be installed)."""
        import pandas as pd  # type: ignore[import-untyped, import-not-found, unused-ignore]

        return pd.DataFrame(dict(self))

    def to_polars(self) -> Any:
        """The log as a ``polars.DataFrame`` (polars must be installed)."""
        import polars as pl  # type: ignore[import-untyped, import-not-found, unused-ignore]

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
        _opt_seed(seed),
        duration,
        None if out is None else os.fspath(out),
        log,
        plots,
        replay,
        mcap,
    )


def run_with_log(
    world: Union[World, PathLike], controller: Any = None, seed: Optional[int] = None
) -> "tuple[Dict[str, Any], Log]":
    """Runs one episode without writing files; returns ``(metrics, Log)``."""
    metrics, log = _flotilla.run_log(_as_world(world), controller, _opt_seed(seed))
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
    if seeds is not None and not isinstance(seeds, int):
        seeds = [_seed(s, "seeds[]") for s in seeds]
    elif isinstance(seeds, bool):
        raise TypeError("seeds must be a count, a sequence of seeds or None, not bool")
    return _flotilla.compare(
        _as_world(world), ctrls, seeds, None if out is None else os.fspath(out)
    )


def _cell(text: str) -> Any:
    """A results.csv cell as a Python value: bool, int, float, or the text itself."""
    if text in ("true", "false"):
        return text == "true"
    for kind in (int, float):
        try:
            return kind(text)
        except ValueError:
            pass
    return text


class SweepResult(Dict[str, Any]):
    """What ``sweep``, ``suite`` and ``merge`` return: the counts and paths (``out``,
    ``total``, ``in_shard``, ``skipped``, ``executed``, ``controllers``, ``files``), and the
    rows of ``<out>/results.csv`` — one dict per run, numbers as numbers — as ``rows``,
    ``to_pandas()`` and ``to_polars()``."""

    @property
    def rows(self) -> List[Dict[str, Any]]:
        """Every run's row of ``results.csv`` (those of every shard written there so far)."""
        import csv

        path = os.path.join(self["out"], "results.csv")
        if not os.path.exists(path):
            return []
        with open(path, newline="") as f:
            return [{k: _cell(v) for k, v in r.items()} for r in csv.DictReader(f)]

    def to_pandas(self) -> Any:
        """The rows as a ``pandas.DataFrame`` (pandas must be installed)."""
        import pandas as pd  # type: ignore[import-untyped, import-not-found, unused-ignore]

        return pd.DataFrame(self.rows)

    def to_polars(self) -> Any:
        """The rows as a ``polars.DataFrame`` (polars must be installed)."""
        import polars as pl  # type: ignore[import-untyped, import-not-found, unused-ignore]

        return pl.DataFrame(self.rows)


def sweep(
    spec: PathLike, out: PathLike, jobs: Optional[int] = None, shard: Optional[str] = None
) -> SweepResult:
    """Runs (or resumes) a sweep spec (a path, or a bundled spec's name: ``sweeps()``) into
    ``out``, as ``flotilla sweep`` does; the result's ``rows`` are the runs'."""
    return SweepResult(_flotilla.sweep(_resolve(spec, "sweeps"), os.fspath(out), jobs, shard))


def suite(
    suite: PathLike, out: PathLike, jobs: Optional[int] = None, shard: Optional[str] = None
) -> SweepResult:
    """Runs (or resumes) a scenario suite (a path, or a bundled suite's name: ``suites()``) into
    ``out``, as ``flotilla suite`` does; the result's ``rows`` are the runs'."""
    return SweepResult(_flotilla.suite(_resolve(suite, "suites"), os.fspath(out), jobs, shard))


def merge(dirs: Sequence[PathLike], out: PathLike) -> SweepResult:
    """Joins the outputs of ``sweep(..., shard="k/n")`` or ``suite(..., shard=...)`` runs into
    what one unsharded run writes, as ``flotilla merge`` does."""
    return SweepResult(_flotilla.merge([os.fspath(d) for d in dirs], os.fspath(out)))
