"""Gymnasium environments over flotilla's runner: one step is one control tick.

``TowEnv(world, set=None, plant="rapier", duration=None, reward_weights=None,
terminate_on_collision=True)`` and ``TowVectorEnv(world, num_envs, ...)`` (K copies stepped
inside Rust across threads, numpy in and out, no per-environment Python loop).

The task itself (action, observation, reward, termination and truncation, as below) lives in
the Rust core as ``flotilla::task::Task`` (its rustdoc, ``src/task/mod.rs``, holds the same
tables); these environments only convert numpy arrays, so a Rust program runs the same task
bit for bit (``tests/packages.rs`` checks it against ``TowEnv``).

Action, shape (N, 2), in [-1, 1]: the set point of each vehicle's left and right thruster,
mapped affinely onto that thruster's [min, max] from the world file (-1 -> min, 1 -> max;
values outside are clipped). Action 0 is the midpoint of the thrust range, not zero thrust
(on the paper tank, min -0.02 N and max 0.04 N, it asks 0.01 N of each thruster). The pair
becomes the vehicle's command (surge force f = T_left + T_right, yaw torque =
(T_right - T_left) * separation / 2), held over the control period; the thrusters' lag,
deadband and reverse efficiency act downstream, as for every controller. A non-finite action
(NaN or +-inf, not clipped) ends the episode as ``controller_failed``.

Observation, float64 (``dtype=np.float32`` for both spaces in float32), length 10 + 13 N, from the *measured* state (sensor noise, latency and
dropout as the world sets them; the last delivered measurement is held through a dropout),
world frame, SI units:

====================  =====  ====================================================
index                 count  content
====================  =====  ====================================================
0..3                  3      load position minus reference position (m), load heading
                             minus reference heading (rad, wrapped)
3..6                  3      load velocity vx, vy (m/s), yaw rate (rad/s)
6..9                  3      reference velocity vx, vy (m/s), reference turn rate (rad/s)
9 + 7 i ..            7 N    vehicle i: position minus load position (m), cos and sin of
                             heading, vx, vy (m/s), yaw rate (rad/s)
9 + 7 N + 3 i ..      3 N    cable i: length / nominal length, tension (N), taut (0/1)
9 + 10 N + 2 i ..     2 N    command applied to vehicle i over the last period: surge force
                             (N), yaw torque (N m)
9 + 12 N ..           N + 1  1 when the load's (then each vehicle's) measurement was
                             delivered at this tick, 0 when held or never measured
====================  =====  ====================================================

Every entry lies within finite bounds derived from the world (the observation space's
``low`` and ``high``): the arena's extent (the tank and its walls or the ``left_tank``
monitor's margin, joined with the reference's path) for positions, the ``speed_exceeded``
monitor's bound for velocities (over the smallest hull's half-length for yaw rates), the
reference's own largest velocity and turn rate at the control ticks, ``1 + max_stretch`` for a
cable's relative length, 100 × the team's whole forward thrust for a tension, the thrusters'
ranges for the applied command; sensor noise adds 6 sigma. An entry beyond is clipped to its
bound and counted (``info["clipped"]``, per episode): noise beyond 6 sigma, a snap's impulse.

Reward per step (ground truth, at the new tick):
``w_tracking b - (w_effort u + w_slack s + w_snap k + w_collision c)`` with the tracking bonus
``b = 1 / (1 + (e / l)^2)`` in (0, 1] of e the load's distance from its reference (m) at the
world's tracking scale l (``env.tracking_scale``: a tenth of the mean cable length, 3 cm on the
paper tank, 1 m on the harbour tow), u the mean over thrusters of (set point / largest
|limit|)^2, s the fraction of cables slack, k the number of snaps (a slack cable coming taut)
and c the number of contact onsets (hull-hull, hull-wall) during the step. The default weights
are 1, 0.05, 0.1, 0.1 and 1: a step is worth at most 1 and an episode at most its number of
steps, at every scale of world, and an episode that ends early forfeits the steps it did not
run (a reward <= 0 everywhere would pay a policy for leaving the tank at once).
``reward_weights={"tracking", "effort", "slack", "snap", "collision"}`` replaces any of the
five weights; ``info["reward_terms"]`` holds the unweighted terms.

Termination: the run ended other than by its duration (``diverged``, a monitor's
``left_tank``, ``rope_overstretched`` or ``speed_exceeded``, ``controller_failed``), a cable
broke (``cable_broke``: the load is lost to that vehicle), or a collision (``collision``, unless
``terminate_on_collision=False``). Truncation: the world's duration (or ``duration``) is
reached. ``info`` carries ``t``, ``tracking_error``, ``reward_terms``, ``clipped`` and, once
terminated, ``termination`` and ``termination_detail``.

Reproducibility: ``reset(seed=s)`` runs the world with seed ``s`` (its sensor noise, gusts
and random currents), bit for bit; ``reset()`` without a seed uses the world's own seed on the
first call and then the next integer. The vector environment resets env k with ``s + k`` and
autoresets it at the step after its episode ended (gymnasium's next-step mode, or within the
step with ``autoreset_mode=AutoresetMode.SAME_STEP``) with ``s + k + K e`` for its e-th
episode since the reset (``s`` below 2**63, so no seed wraps).

Start-state randomisation (the core's ``flotilla::task::Randomize``): ``randomize={"load_lateral":
m, "load_heading": rad, "slack": fraction, "current": m/s}`` in the constructor draws every
episode's start from its seed (the load's offset across the path and heading uniform in
+-range, each cable-frame vehicle's slack in [0, range], a uniform current of speed in
[0, range] from a uniform direction, replacing the world's); ``reset(options={"randomize":
{...}, "set": [...]})`` does so, or applies world overrides, for the episodes that reset
begins. ``info["randomized"]`` (``TowEnv``) says what was drawn.
"""

from __future__ import annotations

import os
import sys
from typing import Any, Dict, List, Optional, Sequence

import numpy as np

try:
    import gymnasium as gym
    from gymnasium import spaces
    from gymnasium.vector.utils import batch_space
except ImportError as e:  # pragma: no cover - a clear message instead of an AttributeError
    raise ImportError("flotilla.gym needs gymnasium: pip install gymnasium") from e

from . import _api, _flotilla, load_world
from ._flotilla import World

__all__ = ["TowEnv", "TowVectorEnv"]


def _world(world: Any, set: Optional[Sequence[str]]) -> World:
    if isinstance(world, World):
        if set:
            raise ValueError("set= applies to a world path, not to a loaded World")
        return world
    return load_world(world, set=set)


def _arguments(
    world: World,
    plant: str,
    duration: Optional[float],
    reward_weights: Optional[Dict[str, float]],
    terminate_on_collision: bool,
    randomize: Optional[Dict[str, float]],
    tracking_scale: Optional[float],
) -> Dict[str, Any]:
    """An env's constructor arguments, kept for pickling."""
    if tracking_scale is not None and (
        isinstance(tracking_scale, bool) or not isinstance(tracking_scale, (int, float))
    ):
        raise TypeError(f"tracking_scale must be a number (got {tracking_scale!r})")
    return dict(
        world=world,
        plant=plant,
        duration=duration,
        reward_weights=reward_weights,
        terminate_on_collision=terminate_on_collision,
        randomize=randomize,
        tracking_scale=None if tracking_scale is None else float(tracking_scale),
    )


def _check_randomize(name: str, r: Any) -> Optional[Dict[str, float]]:
    """``randomize`` as the core takes it: a dict of numbers (its keys and their rules are the
    core's, ``flotilla::task::Randomize``, which names a bad one)."""
    if r is None:
        return None
    if not isinstance(r, dict):
        raise TypeError(f"{name} must be a dict of ranges (got {type(r).__name__})")
    out: Dict[str, float] = {}
    for k, v in r.items():
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise TypeError(f"{name}['{k}'] must be a number (got {v!r})")
        out[k] = float(v)
    return out


def _options(options: Optional[Dict[str, Any]]) -> "tuple[List[str], Optional[Dict[str, float]]]":
    """``reset(options=...)``: the world overrides ``options["set"]`` and the start-state ranges
    ``options["randomize"]`` for the episodes this reset begins; unknown keys are refused."""
    if not options:
        return [], None
    unknown = set(options) - {"set", "randomize"}
    if unknown:
        raise ValueError(f"options: unknown key(s) {sorted(unknown)}; known: 'set', 'randomize'")
    overrides = options.get("set") or []
    if isinstance(overrides, str) or not all(isinstance(o, str) for o in overrides):
        raise TypeError("options['set'] must be a list of 'field=value' strings")
    return list(overrides), _check_randomize("options['randomize']", options.get("randomize"))


def _overridden(world: World, overrides: List[str]) -> World:
    """``world`` with the episode's overrides after its own."""
    return World.from_toml(world.text, name=world.path, set=list(world.overrides) + overrides)


def _rebuild(cls: Any, kwargs: Dict[str, Any]) -> Any:
    """Unpickles an env (see ``TowEnv.__reduce__``)."""
    return cls(**kwargs)


def _dtype(dtype: Any) -> Any:
    """The spaces' dtype: float64 (the plant's own numbers) or float32 (what most learning
    libraries feed their networks)."""
    d = np.dtype(dtype)
    if d not in (np.dtype(np.float64), np.dtype(np.float32)):
        raise TypeError(f"dtype must be float64 or float32, not {d}")
    return d


def _check_display() -> None:
    """``render_mode="human"`` needs matplotlib and a display (on Linux: ``DISPLAY`` or
    ``WAYLAND_DISPLAY``); without them, say so now rather than at the first frame."""
    try:
        import matplotlib  # noqa: F401
    except ImportError as e:
        raise gym.error.DependencyNotInstalled(
            "render_mode='human' draws in a matplotlib window: pip install matplotlib"
        ) from e
    if sys.platform.startswith("linux") and not (
        os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")
    ):
        raise ValueError(
            "render_mode='human' needs a display (neither DISPLAY nor WAYLAND_DISPLAY is set): "
            "use render_mode='rgb_array', and gymnasium.wrappers.RecordVideo for a video"
        )


def _spaces(env: Any, dtype: Any) -> "tuple[spaces.Box, spaces.Box]":
    """The observation space, bounded as the task bounds (and clips) each entry, and the
    action space."""
    low, high = env.obs_bounds()
    obs = spaces.Box(low.astype(dtype), high.astype(dtype), dtype=dtype)
    act = spaces.Box(-1.0, 1.0, shape=(env.vehicles, 2), dtype=dtype)
    return obs, act


class TowEnv(gym.Env):  # type: ignore[type-arg, misc, unused-ignore]
    """One world as a ``gymnasium.Env`` (see the module docs for spaces, reward, termination)."""

    metadata: Dict[str, Any] = {"render_modes": ["rgb_array", "human"], "render_fps": 60}

    def __init__(
        self,
        world: Any = "paper_tank",
        set: Optional[Sequence[str]] = None,
        plant: str = "rapier",
        duration: Optional[float] = None,
        reward_weights: Optional[Dict[str, float]] = None,
        terminate_on_collision: bool = True,
        dtype: Any = np.float64,
        render_mode: Optional[str] = None,
        render_width: int = 480,
        randomize: Optional[Dict[str, float]] = None,
        tracking_scale: Optional[float] = None,
    ) -> None:
        if render_mode not in (None, "rgb_array", "human"):
            raise ValueError(
                f"render_mode must be None, 'rgb_array' or 'human' (got {render_mode!r})"
            )
        if render_mode == "human":
            _check_display()
        if isinstance(render_width, bool) or not isinstance(render_width, int) or not 16 <= render_width <= 4096:
            raise ValueError(f"render_width must be an int in [16, 4096] (got {render_width!r})")
        self.render_mode = render_mode
        self._render_width = render_width
        self.world = _world(world, set)
        # one frame per control tick, in real time
        self.metadata = dict(self.metadata, render_fps=round(1.0 / self.world.control_period))
        self._dtype = _dtype(dtype)
        randomize = _check_randomize("randomize", randomize)
        self._init = _arguments(
            self.world, plant, duration, reward_weights, terminate_on_collision, randomize,
            tracking_scale,
        )
        self._env = self._make(self.world)
        self._base_env = self._env
        self.tracking_scale = self._env.tracking_scale
        self.observation_space, self.action_space = _spaces(self._env, self._dtype)
        self._next_seed = self.world.seed
        self._started = False
        self._init["dtype"] = self._dtype
        self._init["render_mode"] = render_mode
        self._init["render_width"] = render_width

    def _make(self, world: World) -> _flotilla.Env:
        i = self._init
        return _flotilla.Env(
            world,
            i["plant"],
            i["duration"],
            i["reward_weights"],
            i["terminate_on_collision"],
            i["randomize"],
            i["tracking_scale"],
        )

    def render(self) -> Any:
        """The scene now as an (H, W, 3) uint8 array (``render_mode="rgb_array"``): the tank,
        the reference point, the load, the hulls and the cables (chains through their nodes);
        ``None`` without a render mode (before the first ``reset``, the world's start)."""
        if self.render_mode is None:
            return None
        scene = self._env.scene()
        if scene is None:
            return None
        from ._render import draw

        frame = draw(scene, self._render_width)
        if self.render_mode == "rgb_array":
            return frame
        self._show(frame)
        return None

    def _show(self, frame: Any) -> None:
        """``render_mode="human"``: the frame in a matplotlib window, paced at ``render_fps``."""
        import matplotlib.pyplot as plt

        if getattr(self, "_window", None) is None:
            fig, ax = plt.subplots()
            ax.set_axis_off()
            self._window: Optional[Any] = (fig, ax.imshow(frame))
            plt.ion()
            plt.show(block=False)
        else:
            assert self._window is not None
            self._window[1].set_data(frame)
        plt.pause(1.0 / self.metadata["render_fps"])

    def close(self) -> None:
        """Closes the ``render_mode="human"`` window, if one is open."""
        window = getattr(self, "_window", None)
        if window is not None:
            import matplotlib.pyplot as plt

            plt.close(window[0])
            self._window = None
        super().close()

    def __reduce__(self) -> Any:
        # a fresh env of the same world and arguments (the episode in progress is not kept):
        # what SubprocVecEnv and Ray need to build copies in other processes
        return (_rebuild, (type(self), self._init))

    def reset(
        self, *, seed: Optional[int] = None, options: Optional[Dict[str, Any]] = None
    ) -> "tuple[Any, Dict[str, Any]]":
        """Starts an episode. ``options`` (see the module docs) sets or randomises the start of
        this episode only: ``{"set": [overrides]}`` and ``{"randomize": {key: range}}`` (in
        place of the constructor's ``randomize``); any other key is a ``ValueError``."""
        seed = _api._opt_seed(seed)
        super().reset(seed=seed)
        if seed is not None:
            self._next_seed = seed
        episode_seed = self._next_seed % 2**64
        overrides, randomize = _options(options)
        if overrides:
            self._env = self._make(_overridden(self.world, overrides))
            if self._env.obs_dim != self._base_env.obs_dim:
                self._env = self._base_env
                raise ValueError("options['set'] may not change the number of vehicles")
        elif self._env is not self._base_env:
            self._env = self._base_env
        obs = self._env.reset(episode_seed, randomize)
        self._next_seed += 1
        self._started = True
        info: Dict[str, Any] = {"t": self._env.t, "seed": self._env.seed}
        if overrides:
            info["overrides"] = overrides
        drawn = self._env.drawn()
        if drawn:
            info["randomized"] = drawn
        if self.render_mode == "human":
            self.render()
        return obs.astype(self._dtype, copy=False), info

    def step(self, action: Any) -> "tuple[Any, float, bool, bool, Dict[str, Any]]":
        if not self._started:
            raise gym.error.ResetNeeded("TowEnv.step() before reset(): call reset() first")
        a = np.asarray(action, dtype=np.float64).reshape(self.action_space.shape)
        obs, reward, terminated, truncated, error = self._env.step(a)
        info: Dict[str, Any] = {
            "t": self._env.t,
            "tracking_error": error,
            "reward_terms": self._env.reward_terms(),
            "clipped": self._env.clipped,
        }
        if terminated:
            term, detail = self._env.termination()
            info["termination"] = term or "terminated"
            info["termination_detail"] = detail
        if self.render_mode == "human":
            self.render()
        return obs.astype(self._dtype, copy=False), reward, terminated, truncated, info

    def metrics(self) -> Dict[str, Any]:
        """The metrics of the current episode so far (the keys of ``metrics.json``)."""
        return self._env.metrics()


class TowVectorEnv(gym.vector.VectorEnv):  # type: ignore[type-arg, misc, unused-ignore]
    """K copies of one world stepped in Rust across threads (gymnasium's vector API).

    ``autoreset_mode`` is gymnasium's ``AutoresetMode.NEXT_STEP`` (the default: an ended env is
    reset at its next step, whose action is ignored) or ``AutoresetMode.SAME_STEP`` (reset within
    the step that ended it: the reset observation is returned, the ended episode's last one is
    ``info["final_obs"][k]`` and its ``termination`` and ``termination_detail`` are under
    ``info["final_info"]``). ``randomize`` draws every episode's start (autoresets included);
    ``reset(options=...)`` takes ``set`` and ``randomize`` as ``TowEnv.reset`` does, for the
    episodes that reset begins."""

    metadata: Dict[str, Any] = {"autoreset_mode": gym.vector.AutoresetMode.NEXT_STEP}

    def __init__(
        self,
        world: Any = "paper_tank",
        num_envs: int = 16,
        set: Optional[Sequence[str]] = None,
        plant: str = "rapier",
        duration: Optional[float] = None,
        reward_weights: Optional[Dict[str, float]] = None,
        terminate_on_collision: bool = True,
        dtype: Any = np.float64,
        randomize: Optional[Dict[str, float]] = None,
        autoreset_mode: Any = gym.vector.AutoresetMode.NEXT_STEP,
        tracking_scale: Optional[float] = None,
    ) -> None:
        modes = (gym.vector.AutoresetMode.NEXT_STEP, gym.vector.AutoresetMode.SAME_STEP)
        try:
            mode = gym.vector.AutoresetMode(autoreset_mode)
        except ValueError:
            mode = None
        if mode not in modes:
            raise ValueError(
                f"autoreset_mode must be AutoresetMode.NEXT_STEP or SAME_STEP (got {autoreset_mode!r})"
            )
        if isinstance(num_envs, bool) or not isinstance(num_envs, (int, np.integer)):
            raise TypeError(f"num_envs must be an int (got {num_envs!r})")
        self.world = _world(world, set)
        self._dtype = _dtype(dtype)
        randomize = _check_randomize("randomize", randomize)
        self._same_step = mode == gym.vector.AutoresetMode.SAME_STEP
        self.metadata = dict(self.metadata, autoreset_mode=mode)
        self._init = _arguments(
            self.world, plant, duration, reward_weights, terminate_on_collision, randomize,
            tracking_scale,
        )
        self._env = self._make(self.world, int(num_envs))
        self._base_env = self._env
        self.tracking_scale = self._env.tracking_scale
        self.num_envs = self._env.num_envs
        self.single_observation_space, self.single_action_space = _spaces(self._env, self._dtype)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self._next_seed = self.world.seed
        self._started = False
        self._init["num_envs"] = self.num_envs
        self._init["dtype"] = self._dtype
        self._init["autoreset_mode"] = mode

    def _make(self, world: World, num_envs: int) -> _flotilla.VecEnv:
        i = self._init
        return _flotilla.VecEnv(
            world,
            num_envs,
            i["plant"],
            i["duration"],
            i["reward_weights"],
            i["terminate_on_collision"],
            i["randomize"],
            self._same_step,
            i["tracking_scale"],
        )

    def __reduce__(self) -> Any:
        # fresh envs of the same world and arguments, as TowEnv's
        return (_rebuild, (type(self), self._init))

    def reset(
        self, *, seed: Optional[int] = None, options: Optional[Dict[str, Any]] = None
    ) -> "tuple[Any, Dict[str, Any]]":
        if seed is not None:
            # env k's e-th episode has seed s + k + K e: below 2**63, no run can wrap it
            seed = _api._seed(seed, "seed")
            if seed >= 2**63:
                raise ValueError(
                    f"seed must be in [0, 2**63) for the vector env (got {seed}): its envs' "
                    "seeds s + k + K e must not wrap"
                )
        super().reset(seed=seed)
        if seed is not None:
            self._next_seed = seed
        overrides, randomize = _options(options)
        if overrides:
            env = self._make(_overridden(self.world, overrides), self.num_envs)
            if env.obs_dim != self._base_env.obs_dim:
                raise ValueError("options['set'] may not change the number of vehicles")
            self._env = env
        else:
            self._env = self._base_env
        obs = self._env.reset(self._next_seed % 2**64, randomize)
        self._next_seed += self.num_envs
        self._started = True
        info: Dict[str, Any] = {"overrides": overrides} if overrides else {}
        return obs.astype(self._dtype, copy=False), info

    def step(self, actions: Any) -> "tuple[Any, Any, Any, Any, Dict[str, Any]]":
        if not self._started:
            raise gym.error.ResetNeeded("TowVectorEnv.step() before reset(): call reset() first")
        a = np.asarray(actions, dtype=np.float64).reshape(self.action_space.shape)
        obs, rewards, terminated, truncated, errors = self._env.step(a)
        info: Dict[str, Any] = {"tracking_error": errors, "reward_terms": self._env.reward_terms()}
        if terminated.any():
            # why each ended environment ended, in gymnasium's vector-info layout (a value array
            # and its "_" mask)
            causes = self._env.terminations()
            why = {
                "termination": np.array(
                    [c[0] or "terminated" if t else "" for c, t in zip(causes, terminated)],
                    dtype=object,
                ),
                "termination_detail": np.array(
                    [c[1] if t else "" for c, t in zip(causes, terminated)], dtype=object
                ),
            }
            why["_termination"] = why["_termination_detail"] = terminated.copy()
            if self._same_step:
                info["final_info"] = why
            else:
                info.update(why)
        if self._same_step:
            ended = terminated | truncated
            if ended.any():
                final = self._env.final_observations().astype(self._dtype, copy=False)
                # filled by assignment: np.array over K equal-length rows would make a 2-D
                # object array, whose rows are object arrays, not observations
                fo = np.full(self.num_envs, None, dtype=object)
                for k in np.flatnonzero(ended):
                    fo[k] = final[k]
                info["final_obs"] = fo
                info["_final_obs"] = ended.copy()
                info["_final_info"] = ended.copy()
                info.setdefault("final_info", {})
        return obs.astype(self._dtype, copy=False), rewards, terminated, truncated, info


def _register() -> None:
    """Registers ``flotilla/Tow-v0`` (the paper tank) and ``flotilla/Tow-<world>-v0`` for every
    bundled world, with the Rust vector env as their vector entry point (``gym.make_vec``)."""
    from . import _api

    ids = [("flotilla/Tow-v0", "paper_tank")] + [(f"flotilla/Tow-{w}-v0", w) for w in _api.worlds()]
    for env_id, name in ids:
        if env_id in gym.registry:
            continue
        gym.register(
            id=env_id,
            entry_point="flotilla.gym:TowEnv",
            vector_entry_point="flotilla.gym:TowVectorEnv",
            kwargs={"world": name},
        )


_register()
