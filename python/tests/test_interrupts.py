"""Ctrl-C and SystemExit reach the caller: `run` (a registered or a Python controller),
`compare` and `sweep` raise KeyboardInterrupt within a second of SIGINT instead of running on
to "completed"; a SystemExit raised inside a controller's update propagates instead of ending
the run as `controller_failed`; a sweep keeps the rows of its finished runs and resumes.
Regression: SIGINT 4 s into `run(w, "geometric", duration=20000)` ran 137 s more."""

import os
import signal
import threading
import time

import numpy as np
import pytest

import flotilla

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CIRCLE = 'reference={kind="circle",center=[-2.0,0.0],radius=2.0,speed=0.05}'


@pytest.fixture(autouse=True)
def _sigint_raises_keyboard_interrupt():
    # A process started with SIGINT ignored (a background job of a shell without job control,
    # as some CI runners start their steps) leaves Python without its default handler, and
    # these tests would pass the signal to nothing: install it for each test, as an
    # interactive interpreter has it.
    old = signal.signal(signal.SIGINT, signal.default_int_handler)
    yield
    signal.signal(signal.SIGINT, old)


def long_world(duration):
    """The bench star towing round a circle that stays in its tank, for `duration` s."""
    return flotilla.load_world(
        os.path.join(ROOT, "worlds", "bench_star.toml"),
        set=[CIRCLE, f"simulation.duration={duration}", "simulation.settle_time=1.0"],
    )


def sigint_in(seconds):
    t = threading.Timer(seconds, lambda: os.kill(os.getpid(), signal.SIGINT))
    t.start()
    return t


def test_ctrl_c_stops_a_long_run_within_a_second():
    w = long_world(20000)
    sigint_in(0.5)
    start = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        flotilla.run(w, "geometric")
    # measured 0.50–0.51 s: the signal at 0.5 s, then a 50 ms poll and the run's next step
    assert time.monotonic() - start < 1.5


class Slow:
    def reset(self, plant, seed):
        self.n = len(plant.vehicles)

    def update(self, obs):
        return np.zeros((self.n, 2))


def test_ctrl_c_stops_a_run_with_a_python_controller():
    w = long_world(20000)
    sigint_in(0.5)
    start = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        flotilla.run(w, Slow())
    assert time.monotonic() - start < 1.5


class Exits(Slow):
    def update(self, obs):
        if obs.t > 0.1:
            raise SystemExit(7)
        return np.zeros((self.n, 2))


def test_system_exit_inside_update_propagates():
    with pytest.raises(SystemExit) as e:
        flotilla.run(long_world(5.0), Exits())
    assert e.value.code == 7
    # an ordinary exception is still a failed controller, not an exception here
    class Fails(Slow):
        def update(self, obs):
            raise ValueError("no")

    m = flotilla.run(long_world(5.0), Fails())
    assert m["termination"] == "controller_failed"


def test_ctrl_c_stops_a_compare_within_a_second():
    w = long_world(20000)
    sigint_in(0.5)
    start = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        flotilla.compare(w, ["geometric", "formation_pd"], seeds=2)
    assert time.monotonic() - start < 1.5


def test_ctrl_c_stops_a_sweep_which_keeps_its_finished_rows(tmp_path):
    spec = tmp_path / "long.toml"
    world = os.path.join(ROOT, "worlds", "bench_star.toml")
    # 8 short runs, then 2 that would take minutes
    # (CIRCLE's repr is a TOML literal string: single quotes, no escapes)
    spec.write_text(
        f'world = "{world}"\ncontrollers = ["formation_pd"]\n'
        f"set = [{CIRCLE!r}, 'simulation.settle_time=0.5']\n"
        '[[param]]\nname = "d"\nkey = "simulation.duration"\n'
        "values = [1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 20000.0, 20000.0]\n"
    )
    out = tmp_path / "out"
    sigint_in(1.5)
    start = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        flotilla.sweep(spec, out, jobs=1)
    assert time.monotonic() - start < 3.0
    rows = (out / "results.csv").read_text().splitlines()
    # the header and the finished short runs; the cut-short long one is not a row
    assert 2 <= len(rows) <= 9, rows
    assert all(",20000.0," not in r for r in rows[1:]), rows


def test_jobs_beyond_eight_per_core_are_refused_before_any_work(tmp_path):
    spec = os.path.join(ROOT, "sweeps", "smoke.toml")
    with pytest.raises(ValueError, match="cores this machine reports"):
        flotilla.sweep(spec, tmp_path / "s", jobs=10**6)
    with pytest.raises(ValueError, match="jobs must be"):
        flotilla.sweep(spec, tmp_path / "s", jobs=0)
    assert not (tmp_path / "s").exists()


def test_ctrl_c_reaches_a_loop_stepping_the_vector_env():
    pytest.importorskip("gymnasium")
    env = flotilla.gym.TowVectorEnv("paper_tank", num_envs=256)
    env.reset(seed=0)
    a = np.zeros((256, 2, 2))
    sigint_in(0.5)
    start = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        while time.monotonic() - start < 30.0:
            env.step(a)
    # measured 0.506 s (a 256-env tick took 15 ms): one vector step is one control period, and
    # the signal is raised when it returns
    assert time.monotonic() - start < 1.5
