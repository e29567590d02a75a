"""Shared fixtures: the bundled worlds and the examples directory on the import path."""

import os
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "examples", "python"))


@pytest.fixture
def paper_path():
    return os.path.join(ROOT, "worlds", "paper_tank.toml")


@pytest.fixture
def short_world(paper_path):
    """The paper tank for 3 s (fast enough for many runs)."""
    import flotilla

    return flotilla.load_world(paper_path, set=["simulation.duration=3.0", "simulation.settle_time=1.0"])
