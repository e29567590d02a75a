"""Runs from Python: `run` gives the metrics of `flotilla run` (and its directory with `out`),
logs read as numpy arrays, `compare` runs controllers side by side; the results equal the
command line's."""

import json
import os
import subprocess

import numpy as np
import pytest

import flotilla


def test_run_returns_the_metrics_and_writes_the_run_directory(tmp_path, short_world):
    m = flotilla.run(short_world, out=tmp_path / "r")
    assert m["termination"] == "completed"
    assert m["run_dir"] == str(tmp_path / "r")
    on_disk = json.load(open(tmp_path / "r" / "metrics.json"))
    assert on_disk["tracking_rms_m"] == m["tracking_rms_m"]
    log = flotilla.read_log(m["run_dir"])
    assert log["t"].dtype == np.float64 and log["t"][0] == 0.0
    assert log["t"][-1] == pytest.approx(3.0, abs=0.02)
    assert {"load_x", "v0_f_req", "v1_f_app", "c0_tension"} <= set(log)
    assert len(log["load_x"]) == len(log["t"])
    assert log["c0_state"][0] == "taut", "state columns are words"


def test_run_with_log_matches_the_written_log(tmp_path, short_world):
    written = flotilla.run(short_world, out=tmp_path / "r")
    m, log = flotilla.run_with_log(short_world)
    on_disk = flotilla.read_log(tmp_path / "r")
    assert m["tracking_rms_m"] == written["tracking_rms_m"]
    assert set(log) == set(on_disk)
    for k in log:
        np.testing.assert_array_equal(log[k], on_disk[k])


def test_a_chain_run_logs_its_shape_and_reports_its_bow():
    world = flotilla.load_world(
        os.path.join(os.path.dirname(__file__), "..", "..", "worlds", "slack_start_chain.toml"),
        set=["simulation.duration=2.0", "simulation.settle_time=1.0"],
    )
    m, log = flotilla.run_with_log(world, controller="formation_pd")
    assert m["termination"] == "completed"
    assert m["max_bow_m"] > 0.0 and m["cables"][0]["mean_bow_m"] > 0.0
    # K = 20 segments: 19 free nodes per cable, vehicle end first
    assert {"c0_bow", "c0_max_tension", "c1_load_tension", "c1_p19_y"} <= set(log)
    assert "c0_p20_x" not in log
    assert np.nanmax(log["c0_bow"]) <= m["max_bow_m"]
    assert np.all(log["c0_max_tension"] >= log["c0_tension"])


def test_a_rope_run_reports_no_bow(short_world):
    m = flotilla.run(short_world)
    assert m["max_bow_m"] is None and m["cables"][0]["peak_segment_tension_n"] is None


def test_run_seed_and_plant_are_honoured(short_world):
    a = flotilla.run(short_world, seed=5, plant="ideal")
    b = flotilla.run(short_world, seed=5, plant="ideal")
    assert a["tracking_rms_m"] == b["tracking_rms_m"]
    assert a["termination"] == "completed"


def test_the_python_run_equals_the_command_line_run(tmp_path, paper_path):
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    cli = os.environ.get("FLOTILLA_BIN")
    if not cli:
        pytest.skip("FLOTILLA_BIN not set (tests/python_package.rs sets it)")
    subprocess.run(
        [cli, "run", paper_path, "--set", "simulation.duration=3.0", "--set", "simulation.settle_time=1.0", "--out", str(tmp_path / "cli")],
        check=True,
        capture_output=True,
        cwd=root,
    )
    w = flotilla.load_world(paper_path, set=["simulation.duration=3.0", "simulation.settle_time=1.0"])
    m = flotilla.run(w)
    on_disk = json.load(open(tmp_path / "cli" / "metrics.json"))
    for k in ["tracking_rms_m", "tracking_max_m", "peak_tension_n", "thrust_effort_ns"]:
        assert m[k] == on_disk[k], k


def test_compare_runs_every_pair_and_writes_its_outputs(tmp_path, short_world):
    runs = flotilla.compare(short_world, ["geometric", "formation_pd"], seeds=2, out=tmp_path / "c")
    assert [(r["controller"], r["seed"]) for r in runs] == [
        ("geometric", 1),
        ("geometric", 2),
        ("formation_pd", 1),
        ("formation_pd", 2),
    ]
    assert all(r["termination"] == "completed" for r in runs)
    assert (tmp_path / "c" / "compare.csv").exists()
    assert (tmp_path / "c" / "summary.md").exists()


def test_sweep_runs_a_spec(tmp_path):
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    out = flotilla.sweep(os.path.join(root, "sweeps", "smoke.toml"), tmp_path / "s", jobs=2)
    assert out["executed"] == out["total"] > 0
    assert (tmp_path / "s" / "results.csv").exists()
    again = flotilla.sweep(os.path.join(root, "sweeps", "smoke.toml"), tmp_path / "s")
    assert again["executed"] == 0 and again["skipped"] == out["total"], "resumed"


def test_sharded_sweeps_merge_into_the_unsharded_result(tmp_path):
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    spec = os.path.join(root, "sweeps", "smoke.toml")
    whole = flotilla.sweep(spec, tmp_path / "whole")
    parts = [flotilla.sweep(spec, tmp_path / f"part{k}", shard=f"{k}/2") for k in range(2)]
    assert sum(p["executed"] for p in parts) == whole["total"]
    merged = flotilla.merge([tmp_path / "part0", tmp_path / "part1"], tmp_path / "merged")
    assert merged["controllers"] == whole["controllers"]
    with pytest.raises(flotilla.WorldError, match="shard"):
        flotilla.sweep(spec, tmp_path / "bad", shard="3/2")
