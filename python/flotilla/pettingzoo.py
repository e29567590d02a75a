"""The tow as a PettingZoo ``ParallelEnv``: each vehicle an agent (``vehicle_0`` ..
``vehicle_{N-1}``), stepped together on the Rust task of ``flotilla.gym.TowEnv``.

- **Observation** of agent i: the task's observation (the load's error and velocity, the
  reference, every vehicle, cable and command, as ``flotilla.gym`` documents) followed by a
  one-hot of i (N entries), so a shared policy knows which vehicle it drives.
- **Action** of agent i: its two thrusters, normalised to [-1, 1] as in ``TowEnv`` (shape (2,)).
- **Reward** of agent i: the team's reward (the task's, shared) plus an individual term,
  ``-individual_effort * mean((set point / largest |limit|)²)`` over its own two thrusters
  (``individual_effort`` = 0.01 by default, the task's effort weight).
- **Termination / truncation**: the team's (the load is towed by all); every agent leaves
  ``agents`` when the episode ends. ``infos`` carry the team reward terms and, on an ending,
  the named termination.

Needs ``pettingzoo`` and ``gymnasium``.
"""

from __future__ import annotations

import warnings
from typing import Any, Dict, List, Optional, Sequence, Tuple

import numpy as np

try:
    from gymnasium import spaces
    from pettingzoo import ParallelEnv  # type: ignore[import-untyped, unused-ignore]
except ImportError as e:  # pragma: no cover - a clear message instead of an AttributeError
    raise ImportError("flotilla.pettingzoo needs pettingzoo and gymnasium: pip install pettingzoo") from e

from .gym import TowEnv

__all__ = ["TowParallelEnv"]


class TowParallelEnv(ParallelEnv):  # type: ignore[misc, type-arg, unused-ignore]
    """Each vehicle of a world an agent (see the module docs)."""

    metadata: Dict[str, Any] = {"name": "flotilla_tow_v0", "render_modes": []}

    def __init__(
        self,
        world: Any = "paper_tank",
        set: Optional[Sequence[str]] = None,
        plant: str = "rapier",
        duration: Optional[float] = None,
        reward_weights: Optional[Dict[str, float]] = None,
        terminate_on_collision: bool = True,
        individual_effort: float = 0.01,
        randomize: Optional[Dict[str, float]] = None,
        tracking_scale: Optional[float] = None,
    ) -> None:
        if not (np.isfinite(individual_effort) and individual_effort >= 0):
            raise ValueError(f"individual_effort must be a finite number >= 0 (got {individual_effort})")
        self._env = TowEnv(
            world, set, plant, duration, reward_weights, terminate_on_collision, randomize=randomize,
            tracking_scale=tracking_scale,
        )
        self.world = self._env.world
        n = self.world.vehicles
        self._n = n
        self._individual = float(individual_effort)
        self.possible_agents: List[str] = [f"vehicle_{i}" for i in range(n)]
        self.agents: List[str] = []
        # the task's observation (its bounds), then the agent's one-hot
        task_space = self._env.observation_space
        assert isinstance(task_space, spaces.Box)
        low, high = task_space.low, task_space.high
        self._obs_space = spaces.Box(
            np.concatenate([low, np.zeros(n)]), np.concatenate([high, np.ones(n)]), dtype=np.float64
        )
        self._act_space = spaces.Box(-1.0, 1.0, shape=(2,), dtype=np.float64)
        self.render_mode = None
        self._limits = np.array(
            [[v.thrusters.min, v.thrusters.max] for v in self.world.plant_info().vehicles]
        )

    def observation_space(self, agent: str) -> spaces.Box:
        return self._obs_space

    def action_space(self, agent: str) -> spaces.Box:
        return self._act_space

    def _observations(self, obs: Any) -> Dict[str, Any]:
        out = {}
        for i, a in enumerate(self.possible_agents):
            one_hot = np.zeros(self._n)
            one_hot[i] = 1.0
            out[a] = np.concatenate([obs, one_hot])
        return out

    def reset(
        self, seed: Optional[int] = None, options: Optional[Dict[str, Any]] = None
    ) -> Tuple[Dict[str, Any], Dict[str, Any]]:
        if options:
            # TowEnv's keys ("set", "randomize") pass through; PettingZoo's API test resets with
            # an arbitrary key, so another key is warned about and dropped, not an error here
            known = {k: v for k, v in options.items() if k in ("set", "randomize")}
            dropped = sorted(set(options) - set(known))
            if dropped:
                warnings.warn(
                    f"TowParallelEnv.reset: options {dropped} are not known and are ignored "
                    "(known: 'set', 'randomize')",
                    stacklevel=2,
                )
            options = known
        obs, info = self._env.reset(seed=seed, options=options)
        self.agents = list(self.possible_agents)
        return self._observations(obs), {a: dict(info) for a in self.agents}

    def step(
        self, actions: Dict[str, Any]
    ) -> Tuple[
        Dict[str, Any], Dict[str, float], Dict[str, bool], Dict[str, bool], Dict[str, Any]
    ]:
        if not self.agents:
            raise RuntimeError("TowParallelEnv.step() with no live agents: call reset() first")
        missing = [a for a in self.agents if a not in actions]
        if missing:
            raise ValueError(f"actions: no action for {missing}")
        a = np.stack([np.asarray(actions[x], dtype=np.float64).reshape(2) for x in self.possible_agents])
        obs, reward, terminated, truncated, info = self._env.step(a)
        # the individual term: the agent's own thrust effort, as the task's effort term counts it
        effort = np.mean(self._setpoint_fraction(a) ** 2, axis=1)
        rewards = {x: float(reward) - self._individual * float(effort[i]) for i, x in enumerate(self.possible_agents)}
        agents = list(self.agents)
        terms = {x: bool(terminated) for x in agents}
        truncs = {x: bool(truncated) for x in agents}
        infos = {x: dict(info) for x in agents}
        if terminated or truncated:
            self.agents = []
        return self._observations(obs), rewards, terms, truncs, infos

    def _setpoint_fraction(self, a: Any) -> Any:
        """Each thruster's set point over its largest |limit| (the task's effort term), from the
        normalised actions: T = min + (a + 1)(max − min)/2."""
        lo, hi = self._limits[:, :1], self._limits[:, 1:]
        t = lo + (np.clip(a, -1.0, 1.0) + 1.0) * (hi - lo) / 2.0
        return t / np.maximum(np.maximum(np.abs(lo), np.abs(hi)), np.finfo(float).tiny)

    def close(self) -> None:
        pass
