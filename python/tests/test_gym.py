"""The Gymnasium environments: `TowEnv` passes gymnasium's `check_env`, resets
reproducibly bit for bit, and terminates/truncates as documented; `TowVectorEnv` steps K
worlds in Rust with next-step autoreset and gives the same trajectories as K single envs;
the task is the Rust core's `flotilla::task::Task` bit for bit (the rollout `cargo test` writes
in Rust, replayed here)."""

import json
import os
import struct

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from flotilla.gym import TowEnv, TowVectorEnv


def test_check_env_passes():
    env = TowEnv("paper_tank", set=["simulation.duration=2.0", "simulation.settle_time=0.0"])
    check_env(env, skip_render_check=True)


def test_spaces_are_as_documented():
    env = TowEnv("paper_tank")
    assert env.observation_space.shape == (10 + 13 * 2,)
    assert env.action_space.shape == (2, 2)
    obs, info = env.reset(seed=3)
    assert obs.shape == env.observation_space.shape and info["seed"] == 3
    # reset at t = 0: the load starts at its reference's start offset; flags all delivered
    assert obs[-3:].tolist() == [1.0, 1.0, 1.0]


def test_the_observation_space_is_finite_and_random_thrust_stays_inside_it():
    for world in ["paper_tank", "harbour_tow"]:
        env = TowEnv(world)
        space = env.observation_space
        assert np.all(np.isfinite(space.low)) and np.all(np.isfinite(space.high))
        # the applied command's bounds are the thrusters' ranges, exactly
        n = env.world.vehicles
        lim = env.world.plant_info().vehicles[0].thrusters
        assert space.low[9 + 10 * n] == 2 * lim.min and space.high[9 + 10 * n] == 2 * lim.max
        obs, _ = env.reset(seed=1)
        rng = np.random.default_rng(1)
        for _ in range(300):
            obs, _, term, trunc, info = env.step(rng.uniform(-1, 1, size=(n, 2)))
            assert space.contains(obs), world
            if term or trunc:
                break
        assert info["clipped"] == 0
    f32 = TowEnv("paper_tank", dtype=np.float32)
    assert f32.observation_space.low.dtype == np.float32
    assert f32.observation_space.contains(f32.reset(seed=2)[0])


def test_a_chain_world_keeps_the_observation_shape_and_passes_check_env():
    # chain cables add log columns, not observation entries: the controller still gets each
    # cable's end tension and chord
    env = TowEnv(
        "paper_tank_chain", set=["simulation.duration=2.0", "simulation.settle_time=0.0"]
    )
    assert env.observation_space.shape == TowEnv("paper_tank").observation_space.shape
    check_env(env, skip_render_check=True)
    obs, _ = env.reset(seed=1)
    for _ in range(60):
        obs, r, term, trunc, _ = env.step(np.zeros((2, 2)))
        assert np.all(np.isfinite(obs)) and np.isfinite(r)
        if term or trunc:
            break


def rollout(env, seed, steps=120):
    obs, _ = env.reset(seed=seed)
    out = [obs]
    rng = np.random.default_rng(0)
    for _ in range(steps):
        obs, r, term, trunc, info = env.step(rng.uniform(-1, 1, size=(2, 2)))
        out.append(np.append(obs, r))
        if term or trunc:
            break
    return np.concatenate(out)


def test_reset_with_the_same_seed_is_bit_identical():
    env = TowEnv("paper_tank", set=["sensors.position_noise=0.002"])
    a, b = rollout(env, 7), rollout(env, 7)
    assert np.array_equal(a, b)
    c = rollout(env, 8)
    assert not np.array_equal(a, c), "the seed drives the sensor noise"


def test_the_duration_truncates_and_a_monitor_terminates():
    env = TowEnv("paper_tank", set=["simulation.duration=0.5", "simulation.settle_time=0.0"])
    env.reset(seed=1)
    steps, trunc = 0, False
    while not trunc:
        _, _, term, trunc, info = env.step(np.zeros((2, 2)))
        assert not term
        steps += 1
    assert steps == 30  # 0.5 s at 60 Hz
    # full thrust forward breaks a tightened speed monitor: a named termination
    env = TowEnv("paper_tank", set=["monitors.max_speed=0.08"])
    env.reset(seed=1)
    for _ in range(1710):
        _, r, term, trunc, info = env.step(np.ones((2, 2)))
        if term or trunc:
            break
    assert term and info["termination"] == "speed_exceeded"
    assert r < 1  # full thrust costs effort; the load is off its reference


def test_a_non_finite_action_terminates_as_controller_failed():
    env = TowEnv("paper_tank")
    env.reset(seed=1)
    _, _, term, _, info = env.step(np.full((2, 2), np.nan))
    assert term and info["termination"] == "controller_failed"


def test_the_vector_env_matches_single_envs_and_autoresets():
    k = 3
    venv = TowVectorEnv("paper_tank", num_envs=k, set=["simulation.duration=0.25", "simulation.settle_time=0.0"])
    obs, _ = venv.reset(seed=10)
    assert obs.shape == (k, 36)
    singles = [TowEnv("paper_tank", set=["simulation.duration=0.25", "simulation.settle_time=0.0"]) for _ in range(k)]
    sobs = [e.reset(seed=10 + i)[0] for i, e in enumerate(singles)]
    np.testing.assert_array_equal(obs, np.stack(sobs))
    rng = np.random.default_rng(1)
    for step in range(15):
        a = rng.uniform(-1, 1, size=(k, 2, 2))
        obs, rew, term, trunc, _ = venv.step(a)
        for i, e in enumerate(singles):
            o, r, t, tr, _ = e.step(a[i])
            np.testing.assert_array_equal(obs[i], o)
            assert rew[i] == r and term[i] == t and trunc[i] == tr
    assert trunc.all(), "0.25 s = 15 ticks"
    obs, rew, term, trunc, _ = venv.step(np.zeros((k, 2, 2)))
    assert not trunc.any() and (rew == 0).all(), "next-step autoreset"
    fresh = TowEnv("paper_tank", set=["simulation.duration=0.25", "simulation.settle_time=0.0"]).reset(seed=10 + 1 + k)[0]
    np.testing.assert_array_equal(obs[1], fresh)


def test_the_vector_env_is_a_gymnasium_vector_env():
    venv = TowVectorEnv("paper_tank", num_envs=4)
    assert isinstance(venv, gym.vector.VectorEnv)
    assert venv.action_space.shape == (4, 2, 2)
    venv.reset(seed=0)
    obs, *_ = venv.step(venv.action_space.sample())
    assert obs in venv.observation_space


def test_bad_environment_arguments_are_clear_errors():
    import flotilla

    with pytest.raises(flotilla.WorldError, match="num_envs"):
        TowVectorEnv("paper_tank", num_envs=0)
    with pytest.raises(flotilla.WorldError, match="reward_weights"):
        TowEnv("paper_tank", reward_weights={"tracking": -1.0})
    with pytest.raises(flotilla.WorldError, match="shape"):
        env = TowEnv("paper_tank")
        env.reset(seed=0)
        env._env.step(np.zeros((3, 2)))


def _bits(x: float) -> int:
    return struct.unpack(">Q", struct.pack(">d", float(x)))[0]


def _float(h: str) -> float:
    return struct.unpack(">d", struct.pack(">Q", int(h, 16)))[0]


def test_the_env_is_the_rust_task_bit_for_bit():
    # tests/packages.rs runs the reference rollout of `flotilla::task::Task` in Rust
    # (tests/support/task_rollout.rs: paper tank, seed 7, a[i][j] = sin(0.1 k + i + j)) and
    # passes its JSON here; the same world, seed and actions through TowEnv give the same bits
    path = os.environ.get("FLOTILLA_TASK_ROLLOUT")
    if not path:
        pytest.skip("FLOTILLA_TASK_ROLLOUT is set by `cargo test --test packages`")
    with open(path) as f:
        ref = json.load(f)
    env = TowEnv(ref["world"], set=ref["set"])
    n = ref["vehicles"]
    assert env.observation_space.shape == (ref["obs_dim"],) == (10 + 13 * n,)
    obs, info = env.reset(seed=ref["seed"])
    assert info["seed"] == ref["seed"]
    steps = len(ref["rewards"])
    assert steps == len(ref["actions"]) == len(ref["observations"]) - 1 > 0
    want = np.array([int(h, 16) for h in ref["observations"][0]], dtype=np.uint64)
    np.testing.assert_array_equal(obs.view(np.uint64), want)
    for k in range(steps):
        a = np.array([_float(h) for h in ref["actions"][k]]).reshape(n, 2)
        # the actions are the documented sequence (the file's bits are what is stepped)
        expect = np.array([[np.sin(0.1 * k + i + j) for j in range(2)] for i in range(n)])
        np.testing.assert_allclose(a, expect, rtol=0, atol=1e-15)
        obs, r, term, trunc, info = env.step(a)
        want = np.array([int(h, 16) for h in ref["observations"][k + 1]], dtype=np.uint64)
        np.testing.assert_array_equal(obs.view(np.uint64), want, err_msg=f"observation of step {k}")
        assert _bits(r) == int(ref["rewards"][k], 16), (k, r, _float(ref["rewards"][k]))
        assert _bits(info["tracking_error"]) == int(ref["errors"][k], 16), k
        assert (term, trunc) == (ref["terminated"][k], ref["truncated"][k]), k


@pytest.mark.filterwarnings("ignore:FigureCanvasAgg is non-interactive")
def test_human_rendering_needs_a_display_and_draws_into_a_window(monkeypatch):
    pytest.importorskip("matplotlib")
    import sys

    if sys.platform.startswith("linux"):
        monkeypatch.delenv("DISPLAY", raising=False)
        monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
        with pytest.raises(ValueError, match="needs a display"):
            TowEnv("paper_tank", render_mode="human")
    # with a display (here a stand-in, and matplotlib's non-interactive backend) each step
    # draws the frame into one window
    monkeypatch.setenv("DISPLAY", ":99")
    monkeypatch.setenv("MPLBACKEND", "Agg")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    env = TowEnv("paper_tank", render_mode="human", render_width=64)
    assert env.render_mode == "human" and "human" in env.metadata["render_modes"]
    env.reset(seed=1)
    env.step(np.zeros((2, 2)))
    fig, image = env._window
    assert image.get_array().shape[2] == 3 and image.get_array().shape[1] == 64
    assert env.render() is None
    env.close()
    assert not plt.fignum_exists(fig.number)
