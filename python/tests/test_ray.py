"""Sweeps and suites as Ray tasks (`flotilla.ray`), on a local Ray cluster this test starts:
one shard per task, the shards' files brought back to the driver and merged, and the merged
`results.csv`, `summary.md` (a suite's `scorecard.md` and `.svg`) and figures byte for byte
those of the single-machine run of the same spec (`sweep.json` / `suite.json` differ only in
their provenance); bad arguments are refused by name
before any task starts."""

import json
import os

import pytest

ray = pytest.importorskip("ray")

import flotilla  # noqa: E402
import flotilla.ray  # noqa: E402


@pytest.fixture(scope="module")
def cluster():
    # a cluster of this machine's two cores, started (and stopped) by the test
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False, configure_logging=False)
    yield
    ray.shutdown()


def _same_outputs(a: str, b: str) -> None:
    names = sorted(n for n in os.listdir(a) if os.path.isfile(os.path.join(a, n)) and not n.startswith("."))
    assert "results.csv" in names and ("summary.md" in names or "scorecard.md" in names)
    for n in names:
        if n in ("sweep.json", "suite.json"):
            # provenance only: how many runs this directory executed, and what it merged
            with open(os.path.join(a, n)) as f, open(os.path.join(b, n)) as g:
                x, y = json.load(f), json.load(g)
            assert y.pop("merged_from") and y.pop("executed") == 0 and x.pop("executed") > 0
            assert x == y, n
            continue
        with open(os.path.join(a, n), "rb") as f, open(os.path.join(b, n), "rb") as g:
            assert f.read() == g.read(), n


def test_a_sweep_on_ray_merges_to_the_single_machine_bytes(cluster, tmp_path):
    alone = flotilla.sweep("smoke", tmp_path / "alone", jobs=2)
    on_ray = flotilla.ray.sweep("smoke", tmp_path / "ray", shards=3)
    assert on_ray["total"] == alone["total"] == 8
    assert len(on_ray.rows) == 8
    _same_outputs(str(tmp_path / "alone"), str(tmp_path / "ray"))
    shards = sorted(os.listdir(tmp_path / "ray" / "ray-shards"))
    assert shards == ["shard0", "shard1", "shard2"]


def test_a_suite_file_on_a_shared_path_runs_on_ray(cluster, tmp_path):
    spec = tmp_path / "tiny.toml"
    world = os.path.join(flotilla.worlds_dir(), "paper_tank.toml")
    spec.write_text(
        'name = "tiny"\ncontrollers = ["formation_pd"]\nseeds = 2\nseed = 3\n\n'
        "[success]\nsettled_rms_max = 0.1\n\n"
        f'[[family]]\nname = "mass"\nworld = "{os.path.abspath(world)}"\n'
        'set = ["simulation.duration=2.0", "simulation.settle_time=1.0"]\n'
        '[[family.param]]\nname = "m"\nkey = "load.mass"\nvalues = [0.08, 0.1]\n'
    )
    alone = flotilla.suite(spec, tmp_path / "alone", jobs=1)
    on_ray = flotilla.ray.suite(spec, tmp_path / "ray")  # shards: the cluster's 2 CPUs
    assert len(os.listdir(tmp_path / "ray" / "ray-shards")) == 2
    assert len(on_ray.rows) == len(alone.rows) == 4
    _same_outputs(str(tmp_path / "alone"), str(tmp_path / "ray"))


def test_bad_arguments_are_refused_before_any_task(tmp_path):
    with pytest.raises(TypeError, match="shards must be an int"):
        flotilla.ray.sweep("smoke", tmp_path / "x", shards=2.0)
    with pytest.raises(ValueError, match="jobs_per_shard must be in 1..=4096"):
        flotilla.ray.sweep("smoke", tmp_path / "x", jobs_per_shard=0)
    with pytest.raises(FileNotFoundError, match="no such sweep spec"):
        flotilla.ray.sweep(tmp_path / "missing.toml", tmp_path / "x")
