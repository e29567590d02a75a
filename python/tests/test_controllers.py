"""Python controllers in the Rust runner: the same observation and failure rules as a Rust
controller. A Python port of `formation_pd` reproduces the bundled one on the paper tank; an
exception, a wrong shape or a non-finite command ends only that run as `controller_failed`
(with the traceback); a registered class is named like a bundled controller."""

import math

import numpy as np
import pytest

import flotilla
from pd_controller import FormationPd

KEYS = [
    "tracking_rms_settled_m",
    "tracking_rms_m",
    "tracking_max_m",
    "heading_rms_rad",
    "peak_tension_n",
    "mean_tension_n",
    "thrust_effort_ns",
    "slack_fraction",
]


def test_the_python_pd_reproduces_formation_pd_on_the_paper_tank(paper_path):
    w = flotilla.load_world(paper_path)
    ours = flotilla.run(w, FormationPd())
    theirs = flotilla.run(w, "formation_pd")
    assert ours["termination"] == theirs["termination"] == "completed"
    for k in KEYS:
        # measured: identical to the last bit (relative difference 0.0)
        assert ours[k] == pytest.approx(theirs[k], rel=1e-9, abs=1e-15), k


class Zero:
    def reset(self, plant, seed):
        self.n = len(plant.vehicles)
        self.seen = []

    def update(self, obs):
        self.seen.append(obs.t)
        return np.zeros((self.n, 2))


def test_the_controller_sees_the_observation_at_the_control_rate(short_world):
    c = Zero()
    m = flotilla.run(short_world, c)
    assert m["termination"] == "completed"
    assert len(c.seen) == 180  # 3 s at 60 Hz
    assert c.seen[1] == pytest.approx(1 / 60)


class Inspect(Zero):
    def update(self, obs):
        if obs.t == 0.0:
            self.first = obs
            self.load = obs.load
            self.vehicles = obs.vehicles
            self.cables = obs.cables
            self.ref = obs.reference
            self.applied = obs.last_applied
        return super().update(obs)


def test_the_observation_carries_measurements_cables_reference_and_last_command(short_world):
    c = Inspect()
    flotilla.run(short_world, c)
    assert c.load.shape == (7,) and all(v.shape == (7,) for v in c.vehicles)
    assert c.cables.shape == (2, 4) and c.applied.shape == (2, 2)
    assert c.ref.position.shape == (2,) and c.ref.speed > 0
    assert np.all(np.isfinite(c.load))


class KeepPlant(Zero):
    def reset(self, plant, seed):
        self.plant = plant
        super().reset(plant, seed)


def test_the_plant_info_describes_each_hull(short_world):
    # the paper tank's 12 x 4 cm box hulls, as the stadium that covers each (what `geometric`
    # keeps apart)
    c = KeepPlant()
    flotilla.run(short_world, c)
    for v in c.plant.vehicles:
        assert v.hull.half_length == pytest.approx(0.06) and v.hull.radius == pytest.approx(0.02)
        assert v.vehicle_attach[0] == pytest.approx(-0.06)
    assert c.plant.obstacles == []


def test_the_plant_info_carries_the_obstacles(paper_path):
    w = flotilla.load_world(
        paper_path,
        set=[
            "simulation.duration=1.0",
            "simulation.settle_time=0.0",
            'obstacles=[{shape="circle",center=[0.0,1.2],radius=0.1},'
            '{shape="box",center=[0.0,-1.3],size=[2.0,0.1],angle=0.0}]',
        ],
    )
    c = KeepPlant()
    flotilla.run(w, c)
    kinds = [o.shape for o in c.plant.obstacles]
    assert kinds == ["circle", "box"]
    box = c.plant.obstacles[1].outline
    assert box.shape == (4, 2)
    assert np.allclose(sorted(box[:, 0]), [-1.0, -1.0, 1.0, 1.0])
    assert np.allclose(sorted(set(box[:, 1])), [-1.35, -1.25])
    assert c.plant.obstacles[0].outline.shape == (48, 2)


def test_dropouts_arrive_as_none(paper_path):
    w = flotilla.load_world(paper_path, set=["simulation.duration=2.0", "simulation.settle_time=0.0", "sensors.dropout=0.5"])
    c = Inspect()

    nones = []

    class Count(Zero):
        def update(self, obs):
            nones.append(obs.load is None)
            return super().update(obs)

    flotilla.run(w, Count())
    assert 0.3 < np.mean(nones) < 0.7


class Raises(Zero):
    def update(self, obs):
        if obs.t > 0.5:
            raise ValueError("deliberate failure in a test controller")
        return super().update(obs)


class WrongShape(Zero):
    def update(self, obs):
        return np.zeros(3)


class NonFinite(Zero):
    def update(self, obs):
        return np.full((self.n, 2), math.nan)


def test_an_exception_ends_the_run_with_the_traceback(short_world):
    m = flotilla.run(short_world, Raises())
    assert m["termination"] == "controller_failed"
    d = m["termination_detail"]
    assert "Traceback" in d and "deliberate failure" in d and "test_controllers.py" in d


@pytest.mark.parametrize("ctrl, why", [(WrongShape(), "shape"), (NonFinite(), "non-finite")])
def test_a_wrong_shape_or_a_non_finite_command_ends_the_run(short_world, ctrl, why):
    m = flotilla.run(short_world, ctrl)
    assert m["termination"] == "controller_failed"
    assert why in m["termination_detail"]


def test_a_failing_python_controller_ends_only_its_own_run_in_compare(short_world):
    runs = flotilla.compare(short_world, [Raises(), "formation_pd", Zero()])
    by = {r["controller"]: r["termination"] for r in runs}
    assert by == {
        "python:Raises": "controller_failed",
        "formation_pd": "completed",
        "python:Zero": "completed",
    }


class Gain(Zero):
    def __init__(self, force=0.01):
        self.force = force

    def update(self, obs):
        super().update(obs)
        out = np.zeros((self.n, 2))
        out[:, 0] = self.force
        return out


def test_a_registered_class_is_named_by_world_files_and_compare(paper_path, tmp_path):
    flotilla.register_controller("py_gain", Gain, "constant forward thrust")
    try:
        assert ("py_gain", "constant forward thrust") in flotilla.controllers()
        w = flotilla.load_world(
            paper_path,
            set=[
                "simulation.duration=2.0", "simulation.settle_time=0.0",
                'controller.kind="py_gain"',
                "controller.params.py_gain={force=0.02}",
            ],
        )
        m = flotilla.run(w)
        assert m["termination"] == "completed" and m["thrust_effort_ns"] > 0
        runs = flotilla.compare(w, ["py_gain", "open_loop"], seeds=2)
        assert len(runs) == 4 and all(r["termination"] == "completed" for r in runs)
        with pytest.raises(flotilla.WorldError, match="already registered"):
            flotilla.register_controller("geometric", Gain)
        with pytest.raises(flotilla.WorldError, match="unexpected keyword|py_gain"):
            flotilla.load_world(
                paper_path,
                set=['controller.kind="py_gain"', "controller.params.py_gain={nope=1}"],
            )
    finally:
        flotilla.unregister_controller("py_gain")
    with pytest.raises(flotilla.WorldError, match="unknown controller"):
        flotilla.load_world(paper_path, set=['controller.kind="py_gain"'])


class Reporting(Zero):
    def update(self, obs):
        out = super().update(obs)
        self.diagnostics = {"t_seen": obs.t, "flag_late": float(obs.t > 1.0)}
        return out


def test_python_diagnostics_become_log_columns_and_counted_flags(paper_path):
    w = flotilla.load_world(paper_path, set=["simulation.duration=2.0", "simulation.settle_time=0.0"])
    c = Reporting()
    c.diagnostics = {}
    m, log = flotilla.run_with_log(w, c)
    assert not m.get("late_diagnostics"), "every name was set at the first tick"
    # the log rate (20 Hz) divides the control rate: each row holds its own tick's value
    # (the final row, at the end of the run, has no tick of its own)
    np.testing.assert_allclose(log["d_t_seen"][:-1], log["t"][:-1], rtol=0, atol=1e-12)
    assert m["controller_flags"]["late"] == 60 - 1  # ticks after t = 1 s in 2 s at 60 Hz


def test_a_registered_python_controller_runs_in_a_sweep(tmp_path, paper_path):
    spec = tmp_path / "spec.toml"
    spec.write_text(
        f"""
world = "{paper_path}"
set = ["simulation.duration=2.0", "simulation.settle_time=0.0"]
controllers = ["py_sweep_gain", "open_loop"]
seeds = 2
seed = 3
[success]
settled_rms_max = 10.0
[[param]]
name = "force"
key = "controller.params.py_sweep_gain.force"
values = [0.0, 0.02]
"""
    )
    flotilla.register_controller("py_sweep_gain", Gain)
    try:
        out = flotilla.sweep(spec, tmp_path / "out", jobs=2)
    finally:
        flotilla.unregister_controller("py_sweep_gain")
    assert out["total"] == 8 and out["executed"] == 8
    assert out["controllers"]["py_sweep_gain"] == {"runs": 4, "successes": 4}


class Stateful(Zero):
    """Its command depends on how many ticks it has seen: interleaved runs would differ."""

    def update(self, obs):
        super().update(obs)
        out = np.zeros((self.n, 2))
        out[:, 0] = 0.01 * (len(self.seen) % 3)
        return out


def test_compare_copies_an_instance_so_parallel_runs_never_share_it(short_world):
    runs = flotilla.compare(short_world, [Stateful()], seeds=[1, 1, 1, 1])
    alone = flotilla.run(short_world, Stateful(), seed=1)
    for r in runs:
        assert r["termination"] == "completed"
        for k in ["tracking_rms_m", "thrust_effort_ns", "peak_tension_n"]:
            assert r[k] == alone[k], k


def test_compare_runs_two_instances_of_one_class_and_refuses_a_name_twice(short_world):
    # regression: the second instance was refused as "already registered"
    runs = flotilla.compare(short_world, [Stateful(), Stateful()], seeds=[1])
    names = sorted(r["controller"] for r in runs)
    assert names == ["python:Stateful", "python:Stateful#2"], names
    assert runs[0]["tracking_rms_m"] == runs[1]["tracking_rms_m"]
    # a name (or one instance) listed twice would write every row twice
    with pytest.raises(flotilla.WorldError, match="listed twice"):
        flotilla.compare(short_world, ["geometric", "geometric"])
    one = Stateful()
    with pytest.raises(flotilla.WorldError, match="listed twice"):
        flotilla.compare(short_world, [one, one])
    with pytest.raises(flotilla.WorldError, match="unknown controller"):
        flotilla.compare(short_world, ["nope"])
