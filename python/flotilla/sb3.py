"""stable-baselines3 over flotilla's Rust vector env: ``TowSB3VecEnv(world, num_envs, ...)`` is
an SB3 ``VecEnv`` whose K environments step inside Rust across threads (no per-environment
Python loop, no subprocesses), so PPO, A2C, SAC and the rest train on it directly.

It is ``flotilla.gym.TowVectorEnv``'s task (the module docs of ``flotilla.gym``: action,
observation, reward, termination) with SB3's conventions: same-step autoreset (an ended env is
reset within the step that ended it; its last observation is ``info["terminal_observation"]``
and ``info["TimeLimit.truncated"]`` says whether the episode ran out of time rather than
ending), ``dones = terminated | truncated``, one info dict per env (``tracking_error``,
``termination`` and ``termination_detail`` for an env that ended other than by its duration),
``seed(s)`` seeding env k with ``s + k`` at the next ``reset()``, float32 spaces by default.
The action space is the task's ``(N, 2)`` box in [-1, 1]; SB3 flattens it.

Needs ``pip install stable-baselines3`` (which pulls torch).
"""

from __future__ import annotations

from typing import Any, Dict, List, Optional, Sequence, Type

import numpy as np

try:
    import gymnasium as gym
    from stable_baselines3.common.vec_env import VecEnv
    from stable_baselines3.common.vec_env.base_vec_env import VecEnvIndices, VecEnvStepReturn
except ImportError as e:  # pragma: no cover - a clear message instead of an AttributeError
    raise ImportError("flotilla.sb3 needs stable-baselines3: pip install stable-baselines3") from e

from .gym import TowVectorEnv

__all__ = ["TowSB3VecEnv"]


class TowSB3VecEnv(VecEnv):  # type: ignore[misc, unused-ignore]
    """K copies of one world as an SB3 ``VecEnv`` (see the module docs). The arguments are
    ``TowVectorEnv``'s (``world`` a bundled world's name, a path or a ``World``; ``randomize``
    draws every episode's start), with float32 spaces unless ``dtype=np.float64``."""

    def __init__(
        self,
        world: Any = "paper_tank",
        num_envs: int = 16,
        set: Optional[Sequence[str]] = None,
        plant: str = "rapier",
        duration: Optional[float] = None,
        reward_weights: Optional[Dict[str, float]] = None,
        terminate_on_collision: bool = True,
        dtype: Any = np.float32,
        randomize: Optional[Dict[str, float]] = None,
        tracking_scale: Optional[float] = None,
    ) -> None:
        self.venv = TowVectorEnv(
            world,
            num_envs,
            set=set,
            plant=plant,
            duration=duration,
            reward_weights=reward_weights,
            terminate_on_collision=terminate_on_collision,
            dtype=dtype,
            randomize=randomize,
            autoreset_mode=gym.vector.AutoresetMode.SAME_STEP,
            tracking_scale=tracking_scale,
        )
        self.world = self.venv.world
        super().__init__(
            self.venv.num_envs, self.venv.single_observation_space, self.venv.single_action_space
        )
        self._actions: Optional[np.ndarray] = None
        self.render_mode = None

    def reset(self) -> np.ndarray:
        seed = self._seeds[0]
        options = self._options[0] or None
        obs, _ = self.venv.reset(seed=seed, options=options)
        self._reset_seeds()
        self._reset_options()
        self.reset_infos = [{} for _ in range(self.num_envs)]
        return obs  # type: ignore[no-any-return]

    def step_async(self, actions: np.ndarray) -> None:
        self._actions = np.asarray(actions)

    def step_wait(self) -> VecEnvStepReturn:
        if self._actions is None:
            raise RuntimeError("TowSB3VecEnv.step_wait() without step_async()")
        a, self._actions = self._actions, None
        obs, rewards, terminated, truncated, info = self.venv.step(
            a.reshape(self.venv.action_space.shape)
        )
        dones = terminated | truncated
        errors = info["tracking_error"]
        infos: List[Dict[str, Any]] = [{"tracking_error": float(e)} for e in errors]
        if dones.any():
            final = info["final_obs"]
            why = info.get("final_info", {})
            for k in np.flatnonzero(dones):
                d = infos[k]
                d["terminal_observation"] = final[k]
                d["TimeLimit.truncated"] = bool(truncated[k] and not terminated[k])
                if terminated[k]:
                    d["termination"] = why["termination"][k]
                    d["termination_detail"] = why["termination_detail"][k]
        return obs, rewards.astype(np.float32), dones, infos

    def close(self) -> None:
        self.venv.close()

    def get_attr(self, attr_name: str, indices: VecEnvIndices = None) -> List[Any]:
        # the K environments are one Rust object: an attribute is the vector env's, for each
        return [getattr(self.venv, attr_name) for _ in self._get_indices(indices)]

    def set_attr(self, attr_name: str, value: Any, indices: VecEnvIndices = None) -> None:
        raise AttributeError(
            f"TowSB3VecEnv.set_attr({attr_name!r}): the environments live in Rust and have no "
            "settable attributes; build a new TowSB3VecEnv instead"
        )

    def env_method(
        self, method_name: str, *method_args: Any, indices: VecEnvIndices = None, **method_kwargs: Any
    ) -> List[Any]:
        raise AttributeError(
            f"TowSB3VecEnv.env_method({method_name!r}): the environments live in Rust and have "
            "no per-environment methods"
        )

    def env_is_wrapped(
        self, wrapper_class: Type[gym.Wrapper], indices: VecEnvIndices = None  # type: ignore[type-arg, unused-ignore]
    ) -> List[bool]:
        return [False for _ in self._get_indices(indices)]
