"""Sweeps and suites on a Ray cluster, for users who outgrow one machine: ``sweep(spec, out,
shards=...)`` and ``suite(suite, out, shards=...)`` run one shard per Ray task
(``flotilla.sweep(spec, shard="k/n")`` on the worker, into a scratch directory there), bring
each shard's files back to the driver, and join them with ``flotilla.merge`` into ``out``, as
``flotilla merge`` joins the shards of a Slurm array. The merged ``results.csv``,
``summary.md`` and figures are byte for byte those of a single-machine run of the same spec
(``sweep.json`` differs only in its provenance: ``executed`` and ``merged_from``); each shard's
own directory is kept under ``out/ray-shards/``.

Ray is used as it is found: a cluster ``ray.init(address=...)`` already connected to, else
``ray.init()`` (which joins the cluster ``RAY_ADDRESS`` names, or starts one on this machine).
The spec and the worlds it names must be readable at the same path on every worker (a shared
filesystem), unless the spec is a bundled one given by name (``"smoke"``), which every worker's
installed flotilla carries. A shard that fails raises its error on the driver; rerunning
reruns every shard (a shard's resume lives on its worker's scratch disk, which Ray does not
keep).

Needs ``pip install ray``.
"""

from __future__ import annotations

import os
from typing import Any, Dict, List, Optional

try:
    import ray
except ImportError as e:  # pragma: no cover - a clear message instead of an AttributeError
    raise ImportError("flotilla.ray needs Ray: pip install ray") from e

from . import _api
from ._api import PathLike, SweepResult

__all__ = ["sweep", "suite"]


def _run_shard(kind: str, spec: str, k: int, n: int, jobs: int) -> Dict[str, bytes]:
    """One shard on a worker: the shard's output files (name -> bytes)."""
    import tempfile

    import flotilla

    run = flotilla.sweep if kind == "sweep" else flotilla.suite
    with tempfile.TemporaryDirectory(prefix="flotilla-shard-") as d:
        out = os.path.join(d, "shard")
        run(spec, out, jobs=jobs, shard=f"{k}/{n}")
        files: Dict[str, bytes] = {}
        for name in sorted(os.listdir(out)):
            p = os.path.join(out, name)
            if name != ".flotilla.lock" and os.path.isfile(p):
                with open(p, "rb") as f:
                    files[name] = f.read()
        return files


def _spec_for_workers(spec: PathLike, kind: str) -> str:
    """A bundled spec's name as given (each worker resolves it in its own install), else the
    spec's absolute path (for a shared filesystem)."""
    p = os.fspath(spec)
    if not os.path.exists(p) and not os.path.dirname(p):
        return p
    if not os.path.isfile(p):
        raise FileNotFoundError(f"{p}: no such {kind} spec")
    return os.path.abspath(p)


def _int(value: Any, name: str, low: int, high: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int):
        raise TypeError(f"{name} must be an int (got {value!r})")
    if not low <= value <= high:
        raise ValueError(f"{name} must be in {low}..={high} (got {value})")
    return value


def _distributed(
    kind: str, spec: PathLike, out: PathLike, shards: Optional[int], jobs_per_shard: int
) -> SweepResult:
    name = _spec_for_workers(spec, kind)
    jobs = _int(jobs_per_shard, "jobs_per_shard", 1, 4096)
    if not ray.is_initialized():
        ray.init()
    if shards is None:
        shards = max(1, int(ray.cluster_resources().get("CPU", 1)) // jobs)
    n = _int(shards, "shards", 1, 65536)
    task = ray.remote(num_cpus=jobs)(_run_shard)
    futures = [task.remote(kind, name, k, n, jobs) for k in range(n)]
    results: List[Dict[str, bytes]] = ray.get(futures)
    out = os.fspath(out)
    dirs = []
    for k, files in enumerate(results):
        d = os.path.join(out, "ray-shards", f"shard{k}")
        os.makedirs(d, exist_ok=True)
        for fname, data in files.items():
            with open(os.path.join(d, fname), "wb") as f:
                f.write(data)
        dirs.append(d)
    return _api.merge(dirs, out)


def sweep(
    spec: PathLike, out: PathLike, shards: Optional[int] = None, jobs_per_shard: int = 1
) -> SweepResult:
    """Runs a sweep spec (a path on a shared filesystem, or a bundled spec's name) as
    ``shards`` Ray tasks (default: the cluster's CPUs / ``jobs_per_shard``), each with
    ``jobs_per_shard`` threads, and merges them into ``out`` (see the module docs)."""
    return _distributed("sweep", spec, out, shards, jobs_per_shard)


def suite(
    suite: PathLike, out: PathLike, shards: Optional[int] = None, jobs_per_shard: int = 1
) -> SweepResult:
    """Runs a scenario suite as ``sweep`` runs a spec (see the module docs)."""
    return _distributed("suite", suite, out, shards, jobs_per_shard)
