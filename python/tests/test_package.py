"""The package a researcher installs (issue 32): the bundled worlds, suites and sweeps load by
name from any directory and ship in the wheel; ``import flotilla`` exposes ``flotilla.gym``,
``__version__`` and a clean namespace; the typing marker ships; arguments are blamed as
arguments, with the standard exception types (``ValueError``, ``TypeError``,
``FileNotFoundError``, ``KeyError``) inside the ``flotilla`` hierarchy where one applies."""

import glob
import importlib.metadata
import os
import subprocess
import sys
import zipfile

import pytest

import flotilla

HERE = os.path.dirname(os.path.abspath(__file__))


# 0.1 s episodes: 6 control ticks at 60 Hz, then truncation
SHORT = ["simulation.duration=0.1", "simulation.settle_time=0.0"]


def test_bundled_worlds_suites_and_sweeps_load_by_name_from_any_directory(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    names = flotilla.worlds()
    assert {"paper_tank", "paper_tank_chain", "slack_start", "bench_star"} <= set(names), names
    for name in names:
        w = flotilla.load_world(name)
        assert w.vehicles >= 1
    assert "standard" in flotilla.suites() and "smoke" in flotilla.sweeps()
    out = flotilla.sweep("smoke", tmp_path / "smoke", shard="0/100000")
    assert out is not None


def test_import_flotilla_exposes_gym_version_and_a_clean_namespace():
    # a fresh interpreter: nothing imported flotilla.gym before
    code = (
        "import flotilla, json; "
        "print(json.dumps([flotilla.gym.TowEnv.__name__, flotilla.__version__, dir(flotilla)]))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    import json

    env, version, names = json.loads(out.stdout)
    assert env == "TowEnv"
    assert version == importlib.metadata.version("flotilla") == flotilla.__version__
    for leaked in ("os", "Any", "Dict", "Optional", "annotations", "operator"):
        assert leaked not in names, names
    assert set(flotilla.__all__) <= set(names)


def test_the_typing_marker_ships_with_the_package():
    assert os.path.isfile(os.path.join(os.path.dirname(flotilla.__file__), "py.typed"))


def test_a_bad_seed_is_a_value_or_type_error_naming_the_argument():
    w = flotilla.load_world("paper_tank", set=["simulation.duration=0.1", "simulation.settle_time=0.0"])
    with pytest.raises(ValueError, match="seed must be in"):
        flotilla.run(w, seed=-1)
    with pytest.raises(ValueError, match="seed must be in"):
        flotilla.run(w, seed=2**64)
    with pytest.raises(TypeError, match="seed must be an int"):
        flotilla.run(w, seed="7")
    with pytest.raises(TypeError, match="seed must be an int"):
        flotilla.run_with_log(w, seed=1.5)
    with pytest.raises(ValueError, match=r"seeds\[\] must be in"):
        flotilla.compare(w, ["geometric"], seeds=[1, -2])


def test_an_unknown_controller_name_blames_the_argument_not_the_world_file():
    w = flotilla.load_world("paper_tank")
    with pytest.raises(flotilla.WorldError) as e:
        flotilla.run(w, "geometrc")
    msg = str(e.value)
    assert msg.startswith("controller (argument): unknown controller `geometrc`"), msg
    assert "paper_tank.toml" not in msg
    assert isinstance(e.value, ValueError)


def test_a_missing_world_is_a_file_not_found_error_and_a_world_error(tmp_path):
    with pytest.raises(FileNotFoundError) as e:
        flotilla.load_world(tmp_path / "nope.toml")
    assert isinstance(e.value, flotilla.WorldError)
    with pytest.raises(FileNotFoundError, match="bundled worlds"):
        flotilla.load_world("paper_tnak")


def test_unregistering_an_unknown_controller_is_a_key_error():
    with pytest.raises(KeyError, match="nope"):
        flotilla.unregister_controller("nope")


def test_the_wheel_carries_the_worlds_suites_sweeps_and_typing_marker(tmp_path):
    # maturin is in the test venv (run-tests installs it); a dev-profile wheel builds in seconds
    # from the already compiled crate
    maturin = os.path.join(os.path.dirname(sys.executable), "maturin")
    if not os.path.exists(maturin):
        pytest.skip("maturin is not installed next to this interpreter")
    subprocess.run(
        [maturin, "build", "--profile", "dev", "-q", "-o", str(tmp_path)],
        cwd=os.path.dirname(HERE),
        check=True,
        capture_output=True,
    )
    (wheel,) = glob.glob(str(tmp_path / "*.whl"))
    names = set(zipfile.ZipFile(wheel).namelist())
    root = os.path.dirname(os.path.dirname(HERE))
    for kind in ("worlds", "suites", "sweeps"):
        for f in os.listdir(os.path.join(root, kind)):
            if f.endswith(".toml"):
                assert f"flotilla/{kind}/{f}" in names, (kind, f)
    assert "flotilla/py.typed" in names
    assert "flotilla/gym.py" in names and "flotilla/_api.py" in names


def test_a_world_pickles_as_its_text_and_runs_the_same_elsewhere(tmp_path):
    import pickle

    src = tmp_path / "w.toml"
    text = open(os.path.join(flotilla.worlds_dir(), "paper_tank.toml")).read()
    src.write_text(text)
    w = flotilla.load_world(src, set=["simulation.duration=1.0", "simulation.settle_time=0.5"])
    blob = pickle.dumps(w)
    src.unlink()  # the unpickled world does not need the file
    w2 = pickle.loads(blob)
    assert (w2.path, w2.overrides, w2.duration) == (w.path, w.overrides, 1.0)
    a, b = flotilla.run(w, seed=3), flotilla.run(w2, seed=3)
    assert a["tracking_rms_m"] == b["tracking_rms_m"] and a["steps"] == b["steps"]


def test_a_world_from_toml_text_names_its_source_in_errors():
    text = open(os.path.join(flotilla.worlds_dir(), "paper_tank.toml")).read()
    w = flotilla.World.from_toml(text, name="mine.toml", set=["load.mass=0.3"])
    assert w.vehicles == 2 and w.overrides == ["load.mass=0.3"]
    with pytest.raises(flotilla.WorldError, match=r"mine\.toml:\d+:\d+: load\.mass"):
        flotilla.World.from_toml(text.replace("mass = 0.1", "mass = -0.1", 1), name="mine.toml")


def test_a_world_from_a_dict_runs_as_its_file_and_refuses_what_toml_cannot_hold():
    tomllib = pytest.importorskip("tomllib")  # Python >= 3.11

    path = os.path.join(flotilla.worlds_dir(), "paper_tank.toml")
    with open(path, "rb") as f:
        d = tomllib.load(f)
    short = ["simulation.duration=2.0", "simulation.settle_time=1.0"]
    a = flotilla.run(flotilla.World.from_dict(d, set=short), "geometric")
    b = flotilla.run(flotilla.load_world(path, set=short), "geometric")
    assert a["tracking_rms_m"] == b["tracking_rms_m"] and a["steps"] == b["steps"]
    d["load"]["mass"] = -0.1
    with pytest.raises(flotilla.WorldError, match=r"mine:\d+:\d+: load\.mass"):
        flotilla.World.from_dict(d, name="mine")
    d["load"]["mass"] = 0.1
    d["vehicles"][1]["mass"] = object()
    with pytest.raises(TypeError, match=r"`vehicles\[1\]\.mass` is a object"):
        flotilla.World.from_dict(d)
    with pytest.raises(TypeError, match="not a str"):
        flotilla.World.from_dict({1: "x"})
    with pytest.raises(ValueError, match="beyond 64 bits"):
        flotilla.World.from_dict({"simulation": {"seed": 2**70}})


def test_envs_pickle_step_from_another_thread_and_refuse_a_step_before_reset():
    import pickle
    import threading

    gym = pytest.importorskip("gymnasium")
    import numpy as np

    env = flotilla.gym.TowEnv("paper_tank")
    with pytest.raises(gym.error.ResetNeeded):
        env.step(np.zeros((2, 2)))
    env2 = pickle.loads(pickle.dumps(env))
    obs, _ = env2.reset(seed=1)
    assert obs.shape == env.observation_space.shape
    # another thread may step it (it raised PanicException "Env is unsendable" before)
    out = {}
    t = threading.Thread(target=lambda: out.update(r=env2.step(np.zeros((2, 2)))))
    t.start()
    t.join()
    assert out["r"][0].shape == obs.shape
    venv = pickle.loads(pickle.dumps(flotilla.gym.TowVectorEnv("paper_tank", num_envs=2)))
    with pytest.raises(gym.error.ResetNeeded):
        venv.step(np.zeros((2, 2, 2)))
    venv.reset(seed=0)
    # an infinite action ends the episode as NaN does (it was clipped and the episode went on)
    _, _, term, _, info = venv.step(np.stack([np.full((2, 2), np.inf), np.zeros((2, 2))]))
    assert list(term) == [True, False]
    assert info["termination"][0] == "controller_failed" and list(info["_termination"]) == [True, False]


def test_gym_make_and_make_vec_know_the_bundled_worlds():
    code = (
        "import gymnasium as gym, flotilla, json; "
        "e = gym.make('flotilla/Tow-v0'); o, _ = e.reset(seed=1); "
        "v = gym.make_vec('flotilla/Tow-paper_tank_chain-v0', num_envs=3, "
        "vectorization_mode='vector_entry_point'); ov, _ = v.reset(seed=0); "
        "print(json.dumps([e.spec.id, list(o.shape), type(v).__name__, list(ov.shape), "
        "sorted(k for k in gym.registry if k.startswith('flotilla/'))]))"
    )
    pytest.importorskip("gymnasium")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    import json

    env_id, shape, vec, vshape, ids = json.loads(out.stdout)
    assert (env_id, vec) == ("flotilla/Tow-v0", "TowVectorEnv")
    assert vshape == [3, shape[0]]
    assert {f"flotilla/Tow-{w}-v0" for w in flotilla.worlds()} | {"flotilla/Tow-v0"} == set(ids)


def test_a_sweep_returns_its_rows_with_numbers_as_numbers(tmp_path):
    out = flotilla.sweep("smoke", tmp_path / "s", jobs=1)
    rows = out.rows
    assert len(rows) == out["total"] > 0
    r = rows[0]
    assert isinstance(r["success"], bool) and isinstance(r["tracking_rms_settled_m"], float)
    assert isinstance(r["seed"], int) and isinstance(r["controller"], str)
    assert out["executed"] == out["total"]  # the counts are still there


def test_float32_spaces_on_request():
    pytest.importorskip("gymnasium")
    import numpy as np

    env = flotilla.gym.TowEnv("paper_tank", dtype=np.float32)
    obs, _ = env.reset(seed=2)
    assert obs.dtype == np.float32 and env.observation_space.dtype == np.float32
    assert env.observation_space.contains(obs)
    obs64, _ = flotilla.gym.TowEnv("paper_tank").reset(seed=2)
    assert np.array_equal(obs, obs64.astype(np.float32))
    venv = flotilla.gym.TowVectorEnv("paper_tank", num_envs=2, dtype="float32")
    o, _ = venv.reset(seed=0)
    assert o.dtype == np.float32 and venv.single_action_space.dtype == np.float32
    with pytest.raises(TypeError, match="float64 or float32"):
        flotilla.gym.TowEnv("paper_tank", dtype=np.int32)


def test_info_carries_the_unweighted_reward_terms_that_make_the_reward():
    pytest.importorskip("gymnasium")
    import numpy as np

    weights = {"tracking": 1.0, "effort": 0.05, "slack": 0.1, "snap": 0.1, "collision": 1.0}
    penalties = [k for k in weights if k != "tracking"]

    def reward_of(terms):
        return weights["tracking"] * terms["tracking"] - sum(weights[k] * terms[k] for k in penalties)

    env = flotilla.gym.TowEnv("paper_tank")
    assert env.tracking_scale == pytest.approx(0.03, rel=1e-12)  # a tenth of the 0.3 m cables
    env.reset(seed=4)
    for _ in range(20):
        _, reward, _, _, info = env.step(np.full((2, 2), 0.3))
    terms = info["reward_terms"]
    assert set(terms) == set(weights)
    assert reward == pytest.approx(reward_of(terms), rel=1e-12)
    q = info["tracking_error"] / env.tracking_scale
    assert terms["tracking"] == pytest.approx(1 / (1 + q * q), rel=1e-12)
    venv = flotilla.gym.TowVectorEnv("paper_tank", num_envs=3)
    venv.reset(seed=0)
    _, rewards, _, _, vinfo = venv.step(np.zeros((3, 2, 2)))
    vt = vinfo["reward_terms"]
    assert vt["tracking"].shape == (3,)
    assert np.allclose(rewards, reward_of(vt), rtol=1e-12)
    # the scale is the world's: the harbour's 10 m lines give 1 m; it can be set, not broken
    assert flotilla.gym.TowEnv("harbour_tow").tracking_scale == pytest.approx(1.0)
    assert flotilla.gym.TowEnv("paper_tank", tracking_scale=0.1).tracking_scale == 0.1
    with pytest.raises(ValueError, match="tracking_scale must be a finite number > 0"):
        flotilla.gym.TowEnv("paper_tank", tracking_scale=0.0)
    with pytest.raises(TypeError, match="tracking_scale must be a number"):
        flotilla.gym.TowVectorEnv("paper_tank", num_envs=2, tracking_scale="1")


def test_reset_options_set_and_randomize_the_start_from_the_episode_seed():
    pytest.importorskip("gymnasium")
    import numpy as np

    env = flotilla.gym.TowEnv("paper_tank")
    r = {"load_lateral": 0.05, "load_heading": 0.3, "slack": 0.2, "current": 0.02}
    o1, i1 = env.reset(seed=5, options={"randomize": r})
    o2, i2 = env.reset(seed=5, options={"randomize": r})
    assert np.array_equal(o1, o2) and i1["randomized"] == i2["randomized"]
    d = i1["randomized"]
    assert set(d) == set(r) and len(d["slack"]) == 2
    assert abs(d["load_lateral"]) <= 0.05 and abs(d["load_heading"]) <= 0.3
    assert all(0 <= s <= 0.2 for s in d["slack"]) and np.hypot(*d["current"]) <= 0.02
    # the drawn start is the one observed: the load's offset across the path and heading
    assert abs(o1[2] - d["load_heading"]) < 1e-9
    o3, i3 = env.reset(seed=6, options={"randomize": r})
    assert i3["randomized"] != i1["randomized"]
    # one range off leaves the other draws as they were
    _, i5 = env.reset(seed=5, options={"randomize": dict(r, slack=0.0)})
    assert "slack" not in i5["randomized"] and i5["randomized"]["current"] == d["current"]
    plain, info = env.reset(seed=5)
    assert "randomized" not in info and not np.array_equal(plain, o1)
    # an explicit override for one episode, then the world as built again
    _, i4 = env.reset(seed=5, options={"set": ["load.mass=0.3"]})
    assert i4["overrides"] == ["load.mass=0.3"]
    again, _ = env.reset(seed=5)
    assert np.array_equal(again, plain)
    with pytest.raises(ValueError, match="unknown key"):
        env.reset(options={"randomise": {"slack": 0.1}})
    with pytest.raises(ValueError, match="unknown key"):
        env.reset(options={"randomize": {"mass": 0.1}})
    with pytest.raises(ValueError, match="randomize.slack must be a finite number >= 0 and < 1"):
        env.reset(options={"randomize": {"slack": float("inf")}})
    with pytest.raises(ValueError, match="randomize.current must be a finite number >= 0"):
        env.reset(options={"randomize": {"current": -0.1}})
    with pytest.raises(TypeError, match="must be a number"):
        env.reset(options={"randomize": {"current": "fast"}})
    with pytest.raises(flotilla.WorldError, match="load.mass"):
        env.reset(options={"set": ["load.mass=-1"]})


def test_randomize_in_the_constructor_draws_every_episode_and_autoreset():
    pytest.importorskip("gymnasium")
    import numpy as np

    r = {"load_lateral": 0.04, "load_heading": 0.2}
    env = flotilla.gym.TowEnv("paper_tank", randomize=r)
    _, a = env.reset(seed=3)
    _, b = env.reset()
    assert a["randomized"] != b["randomized"]
    # the vector env draws env k's episodes from their own seeds: env 0 of seed 3 is TowEnv's
    venv = flotilla.gym.TowVectorEnv("paper_tank", num_envs=2, randomize=r)
    obs, _ = venv.reset(seed=3)
    single, _ = flotilla.gym.TowEnv("paper_tank", randomize=r).reset(seed=3)
    assert np.array_equal(obs[0], single)
    # options for this reset only, in place of the constructor's ranges
    o2, _ = venv.reset(seed=3, options={"randomize": {"load_heading": 0.5}})
    want, _ = flotilla.gym.TowEnv("paper_tank").reset(seed=3, options={"randomize": {"load_heading": 0.5}})
    assert np.array_equal(o2[0], want)
    o3, info = venv.reset(seed=3, options={"set": ["load.mass=0.3"]})
    assert info["overrides"] == ["load.mass=0.3"]
    with pytest.raises(ValueError, match="randomize.slack"):
        flotilla.gym.TowVectorEnv("paper_tank", num_envs=2, randomize={"slack": 1.0})
    with pytest.raises(TypeError, match="num_envs must be an int"):
        flotilla.gym.TowVectorEnv("paper_tank", num_envs=2.0)

def test_rgb_array_frames_draw_the_load_hulls_and_cables_where_they_are():
    pytest.importorskip("gymnasium")
    import pickle

    import numpy as np

    env = flotilla.gym.TowEnv("paper_tank_chain", render_mode="rgb_array", render_width=300)
    assert env.metadata["render_fps"] == 60
    env.reset(seed=1)
    f = env.render()
    assert f.dtype == np.uint8 and f.shape == (300, 300, 3)  # the 3 m × 3 m tank
    scene = env._env.scene()
    x, y, _ = scene["load"]
    col, row = int((x + 1.5) * 100), int((1.5 - y) * 100)
    assert tuple(f[row, col]) == (235, 150, 40), "the load's colour at the load's centre"
    for vx, vy, _ in scene["vehicles"]:
        assert tuple(f[int((1.5 - vy) * 100), int((vx + 1.5) * 100)]) == (245, 245, 245)
    assert all(len(c) == 21 for c in scene["cables"])  # hitch, 19 nodes, tow point
    for _ in range(60):
        env.step(np.zeros((2, 2)))
    assert (env.render() != f).any(), "the scene moved"
    assert pickle.loads(pickle.dumps(env)).render_mode == "rgb_array"
    assert flotilla.gym.TowEnv("paper_tank").render() is None
    with pytest.raises(ValueError, match="render_mode"):
        flotilla.gym.TowEnv("paper_tank", render_mode="human")


def test_the_vector_env_in_same_step_mode_keeps_the_final_observation():
    gym = pytest.importorskip("gymnasium")
    import numpy as np

    a = np.array([[0.3, -0.2], [-0.1, 0.4]])
    mode = gym.vector.AutoresetMode.SAME_STEP
    venv = flotilla.gym.TowVectorEnv("paper_tank", num_envs=2, set=SHORT, autoreset_mode=mode)
    assert venv.metadata["autoreset_mode"] == mode
    venv.reset(seed=7)
    alone = flotilla.gym.TowEnv("paper_tank", set=SHORT)
    alone.reset(seed=7)
    for _ in range(6):  # 0.1 s at 60 Hz
        obs, _, term, trunc, info = venv.step(np.stack([a, a]))
        last, _, _, t1, _ = alone.step(a)
    assert trunc.all() and t1 and not term.any()
    assert info["_final_obs"].all() and np.array_equal(info["final_obs"][0], last)
    assert info["final_obs"].shape == (2,) and info["final_obs"][1].dtype == np.float64
    first, _ = flotilla.gym.TowEnv("paper_tank", set=SHORT).reset(seed=9)  # 7 + 0 + 2·1
    assert np.array_equal(obs[0], first)
    # the next step is the new episode's, not a reset step
    _, rewards, _, _, info = venv.step(np.stack([a, a]))
    assert "final_obs" not in info and (rewards != 0).all()
    with pytest.raises(ValueError, match="autoreset_mode must be"):
        flotilla.gym.TowVectorEnv("paper_tank", num_envs=2, autoreset_mode="sometimes")
    with pytest.raises(ValueError, match="autoreset_mode must be"):
        flotilla.gym.TowVectorEnv("paper_tank", num_envs=2, autoreset_mode=gym.vector.AutoresetMode.DISABLED)


def test_env_seeds_are_checked_and_vector_seeds_cannot_wrap():
    pytest.importorskip("gymnasium")
    env = flotilla.gym.TowEnv("paper_tank")
    with pytest.raises(ValueError, match=r"seed must be in \[0, 2\*\*64\)"):
        env.reset(seed=-1)
    with pytest.raises(TypeError, match="seed must be an int"):
        env.reset(seed=1.5)
    venv = flotilla.gym.TowVectorEnv("paper_tank", num_envs=2)
    with pytest.raises(ValueError, match=r"\[0, 2\*\*63\) for the vector env"):
        venv.reset(seed=2**64 - 1)
    obs, _ = venv.reset(seed=2**63 - 1)
    assert obs.shape == (2, 36)
