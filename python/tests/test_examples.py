"""The Python examples run as shipped: the scripted policy through the vector environment,
and the matplotlib plot of a log (the PD controller's reproduction is pinned in
test_controllers.py)."""

import os

import numpy as np

import plot_log
import vector_policy


def test_the_vector_policy_example_runs_and_ends_episodes():
    mean, done = vector_policy.main(4, 200)
    # a step is worth at most 1 (the tracking bonus); the scripted policy keeps the load in reach
    assert np.isfinite(mean) and 0 < mean <= 1
    assert done == 0, "the paper tank's 28.5 s outlast 200 ticks"


def test_the_plot_example_writes_a_png(tmp_path):
    out = plot_log.main("formation_pd", str(tmp_path / "p.png"))
    assert os.path.getsize(out) > 10_000
    with open(out, "rb") as f:
        assert f.read(8) == b"\x89PNG\r\n\x1a\n"
