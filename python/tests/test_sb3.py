"""stable-baselines3 over the Rust vector env (`flotilla.sb3.TowSB3VecEnv`): it is an SB3
`VecEnv` that PPO trains on as it is and under SB3's wrappers; same-step autoreset with
`terminal_observation` equal, bit for bit, to the last observation of the same episode run
alone in `TowEnv`, the returned observation the next episode's first; `TimeLimit.truncated`
for an episode that ran out of time and the named termination for one that ended; `seed(s)`
seeds env k with s + k at the next reset; SB3's calls it cannot serve are refused, not
ignored."""

import numpy as np
import pytest

sb3 = pytest.importorskip("stable_baselines3")

import flotilla  # noqa: E402
from flotilla.gym import TowEnv  # noqa: E402
from flotilla.sb3 import TowSB3VecEnv  # noqa: E402

ACTION = np.array([[0.3, -0.2], [-0.1, 0.4]])


# 0.1 s episodes: 6 control ticks at 60 Hz, then truncation
SHORT = ["simulation.duration=0.1", "simulation.settle_time=0.0"]


def test_it_is_an_sb3_vecenv_with_float32_spaces():
    from stable_baselines3.common.vec_env import VecEnv

    env = TowSB3VecEnv("paper_tank", num_envs=3)
    assert isinstance(env, VecEnv) and env.num_envs == 3
    assert env.observation_space.dtype == np.float32 and env.action_space.shape == (2, 2)
    env.seed(4)
    obs = env.reset()
    assert obs.shape == (3, 36) and obs.dtype == np.float32
    # env k of seed s is TowEnv's episode of seed s + k
    single, _ = TowEnv("paper_tank", dtype=np.float32).reset(seed=5)
    assert np.array_equal(obs[1], single)
    assert env.get_attr("tracking_scale") == [pytest.approx(0.03)] * 3
    assert env.env_is_wrapped(sb3.common.monitor.Monitor) == [False] * 3
    with pytest.raises(AttributeError, match="live in Rust"):
        env.set_attr("world", None)
    with pytest.raises(AttributeError, match="live in Rust"):
        env.env_method("reset")


def test_same_step_autoreset_keeps_the_terminal_observation():
    # 0.1 s episodes: 6 control ticks, then truncation
    env = TowSB3VecEnv("paper_tank", num_envs=2, set=SHORT, dtype=np.float64)
    env.seed(7)
    env.reset()
    alone = TowEnv("paper_tank", set=SHORT)
    last, _ = alone.reset(seed=7)
    for step in range(6):
        obs, rewards, dones, infos = env.step(np.stack([ACTION, ACTION]))
        last, r, term, trunc, _ = alone.step(ACTION)
        assert rewards[0] == np.float32(r)
        assert dones[0] == (term or trunc)
    assert dones.all() and trunc and not term
    # every env ended in the same step: each terminal observation is still one float vector
    for info in infos:
        assert info["terminal_observation"].dtype == np.float64
        assert info["terminal_observation"].shape == (36,)
    assert np.array_equal(infos[0]["terminal_observation"], last)
    assert infos[0]["TimeLimit.truncated"] is True and "termination" not in infos[0]
    # the observation returned is the next episode's first: seed 7 + 0 + 2 * 1
    first, _ = TowEnv("paper_tank", set=SHORT).reset(seed=9)
    assert np.array_equal(obs[0], first)


def test_an_episode_that_ends_names_why():
    # full reverse on the paper tank drives the hulls into the load: a collision
    env = TowSB3VecEnv("paper_tank", num_envs=1)
    env.reset()
    for _ in range(2000):
        _, _, dones, infos = env.step(-np.ones((1, 2, 2), dtype=np.float32))
        if dones[0]:
            break
    assert dones[0], "the episode did not end"
    assert infos[0]["TimeLimit.truncated"] is False
    assert infos[0]["termination"] in {"collision", "left_tank", "cable_broke"}
    assert infos[0]["termination_detail"]


def test_ppo_trains_on_it_under_sb3s_wrappers():
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import VecMonitor, VecNormalize

    env = VecNormalize(VecMonitor(TowSB3VecEnv("paper_tank", num_envs=4, set=["simulation.duration=1.0", "simulation.settle_time=0.0"])))
    model = PPO("MlpPolicy", env, n_steps=64, batch_size=64, n_epochs=1, seed=0, device="cpu")
    model.learn(512)
    assert model.num_timesteps >= 512
    # 1 s episodes of 60 ticks: the monitor saw episodes end and autoreset
    assert len(model.ep_info_buffer) >= 4
    assert all(e["l"] == 60 for e in model.ep_info_buffer)
    action, _ = model.predict(env.reset(), deterministic=True)
    assert action.shape == (4, 2, 2) and np.all(np.abs(action) <= 1)
