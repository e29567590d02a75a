"""Worlds from Python: `load_world` compiles a world file once; bad input raises
`flotilla.WorldError` carrying the command line's lines (file, line, field, rule), never a
Rust panic."""

import os

import pytest

import flotilla


def test_a_bundled_world_loads_with_its_properties(paper_path):
    w = flotilla.load_world(paper_path)
    assert w.vehicles == 2
    assert w.dt == pytest.approx(1 / 240)
    assert w.control_period == pytest.approx(1 / 60)
    assert w.controller == "geometric"
    assert flotilla.load_world("paper_tank").path.endswith("worlds/paper_tank.toml")
    p = w.plant_info()
    assert p.vehicles[0].body.mass > 0 and p.load.drag.xu > 0
    assert p.vehicles[0].thrusters.max > p.vehicles[0].thrusters.min


def test_a_bad_value_names_file_line_field_and_rule(tmp_path, paper_path):
    text = open(paper_path).read().replace("length = 0.3", "length = -0.3", 1)
    assert text != open(paper_path).read()
    bad = tmp_path / "bad.toml"
    bad.write_text(text)
    with pytest.raises(flotilla.WorldError) as e:
        flotilla.load_world(bad)
    msg = str(e.value)
    assert str(bad) in msg and "cable.length" in msg
    line = next(i + 1 for i, l in enumerate(text.splitlines()) if "length = -0.3" in l)
    assert f":{line}:" in msg, msg
    p = e.value.problems[0]
    assert p["line"] == line and "cable.length" in p["field"] and p["rule"]


@pytest.mark.parametrize(
    "override, field",
    [("load.mass=nan", "load.mass"), ("load.mass=inf", "load.mass"), ("nope.x=1", "nope")],
)
def test_non_finite_and_unknown_overrides_are_world_errors(paper_path, override, field):
    with pytest.raises(flotilla.WorldError) as e:
        flotilla.load_world(paper_path, set=[override])
    assert field in str(e.value) and "--set" in str(e.value)


def test_set_takes_the_suite_keys_team_size_and_every_vehicle(paper_path):
    w = flotilla.load_world(paper_path, set=["team.size=4", "vehicles.*.mass=0.05"])
    assert w.vehicles == 4
    assert all(v.body.mass == 0.05 for v in w.plant_info().vehicles)
    with pytest.raises(flotilla.WorldError, match="whole number from 1 to 128"):
        flotilla.load_world(paper_path, set=["team.size=0"])


def test_a_missing_file_and_an_oversized_run_are_world_errors(tmp_path, paper_path):
    with pytest.raises(flotilla.WorldError, match="no_such_world"):
        flotilla.load_world(tmp_path / "no_such_world.toml")
    with pytest.raises(flotilla.WorldError, match="duration"):
        flotilla.load_world(paper_path, set=["simulation.duration=1e12"])


def test_bad_run_arguments_raise_world_error_not_a_panic(short_world):
    with pytest.raises(flotilla.WorldError, match="unknown plant"):
        flotilla.run(short_world, plant="mujoco")
    with pytest.raises(flotilla.WorldError, match="unknown controller"):
        flotilla.run(short_world, controller="nope")
    with pytest.raises(flotilla.WorldError, match="duration"):
        flotilla.run(short_world, duration=float("nan"))
    with pytest.raises(TypeError, match="update"):
        flotilla.run(short_world, controller=object())
