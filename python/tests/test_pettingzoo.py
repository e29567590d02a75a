"""The PettingZoo env (issue 32): each vehicle an agent, passing PettingZoo's parallel API test;
its team reward is the single-agent task's, each agent's individual term its own effort."""

import numpy as np
import pytest

pytest.importorskip("pettingzoo")

import flotilla  # noqa: E402
from flotilla.pettingzoo import TowParallelEnv  # noqa: E402


def test_the_parallel_env_passes_pettingzoos_api_test():
    from pettingzoo.test import parallel_api_test

    parallel_api_test(TowParallelEnv("paper_tank"), num_cycles=200)


def test_each_agent_gets_the_team_reward_less_its_own_effort():
    env = TowParallelEnv("paper_tank", individual_effort=0.5)
    single = flotilla.gym.TowEnv("paper_tank")
    obs, _ = env.reset(seed=3)
    s_obs, _ = single.reset(seed=3)
    assert set(obs) == {"vehicle_0", "vehicle_1"}
    assert np.array_equal(obs["vehicle_1"][:-2], s_obs) and list(obs["vehicle_1"][-2:]) == [0, 1]
    acts = {"vehicle_0": np.array([1.0, 1.0]), "vehicle_1": np.array([0.0, 0.0])}
    _, rewards, _, _, _ = env.step(acts)
    _, team, _, _, _ = single.step(np.stack([acts["vehicle_0"], acts["vehicle_1"]]))
    # paper tank thrusters: min -0.02, max 0.04 N; action 1 is 0.04 (fraction 1), 0 is 0.01 (1/4)
    assert rewards["vehicle_0"] == pytest.approx(team - 0.5 * 1.0, rel=1e-12)
    assert rewards["vehicle_1"] == pytest.approx(team - 0.5 * 0.0625, rel=1e-12)
    with pytest.raises(ValueError, match="no action"):
        env.step({"vehicle_0": np.zeros(2)})
