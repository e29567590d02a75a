"""Type stubs of the Rust extension (python/src/*.rs, built by maturin). The public API is
re-exported by ``flotilla``; checked against the built module by ``stubtest`` in the test
command."""

from os import PathLike
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union, final

import numpy as np
import numpy.typing as npt

__all__ = [
    "__version__",
    "WorldError",
    "FlotillaError",
    "World",
    "Observation",
    "Env",
    "VecEnv",
    "load_world",
    "run",
    "run_log",
    "compare",
    "sweep",
    "suite",
    "merge",
    "register_controller",
    "unregister_controller",
    "controllers",
    "read_log",
    "_world_from_pickle",
]

__version__: str

_Path = Union[str, PathLike[str]]

class WorldError(ValueError): ...
class FlotillaError(RuntimeError): ...

@final
class World:
    @property
    def path(self) -> str: ...
    @property
    def overrides(self) -> List[str]: ...
    @property
    def text(self) -> str: ...
    @property
    def vehicles(self) -> int: ...
    @property
    def dt(self) -> float: ...
    @property
    def control_period(self) -> float: ...
    @property
    def duration(self) -> float: ...
    @property
    def seed(self) -> int: ...
    @property
    def controller(self) -> str: ...
    def plant_info(self) -> Any: ...
    @staticmethod
    def from_toml(text: str, name: str = "<string>", set: Optional[Sequence[str]] = None) -> "World": ...
    def __reduce__(self) -> Tuple[Any, Tuple[str, str, List[str]]]: ...

@final
class Observation:
    @property
    def t(self) -> float: ...
    @property
    def load(self) -> Optional[npt.NDArray[np.float64]]: ...
    @property
    def vehicles(self) -> List[Optional[npt.NDArray[np.float64]]]: ...
    @property
    def cables(self) -> npt.NDArray[np.float64]: ...
    @property
    def last_applied(self) -> npt.NDArray[np.float64]: ...
    @property
    def reference(self) -> Any: ...

@final
class Env:
    def __new__(
        cls,
        world: World,
        plant: str = "rapier",
        duration: Optional[float] = None,
        reward_weights: Optional[Dict[str, float]] = None,
        terminate_on_collision: bool = True,
    ) -> "Env": ...
    @property
    def vehicles(self) -> int: ...
    @property
    def obs_dim(self) -> int: ...
    @property
    def control_period(self) -> float: ...
    @property
    def seed(self) -> int: ...
    @property
    def t(self) -> float: ...
    def reset(self, seed: int) -> npt.NDArray[np.float64]: ...
    def step(
        self, action: npt.NDArray[np.float64]
    ) -> Tuple[npt.NDArray[np.float64], float, bool, bool, float]: ...
    def termination(self) -> Tuple[Optional[str], str]: ...
    def metrics(self) -> Dict[str, Any]: ...
    def reward_terms(self) -> Dict[str, float]: ...

@final
class VecEnv:
    def __new__(
        cls,
        world: World,
        num_envs: int,
        plant: str = "rapier",
        duration: Optional[float] = None,
        reward_weights: Optional[Dict[str, float]] = None,
        terminate_on_collision: bool = True,
    ) -> "VecEnv": ...
    @property
    def num_envs(self) -> int: ...
    @property
    def vehicles(self) -> int: ...
    @property
    def obs_dim(self) -> int: ...
    def reset(self, seed: int) -> npt.NDArray[np.float64]: ...
    def step(
        self, actions: npt.NDArray[np.float64]
    ) -> Tuple[
        npt.NDArray[np.float64],
        npt.NDArray[np.float64],
        npt.NDArray[np.bool_],
        npt.NDArray[np.bool_],
        npt.NDArray[np.float64],
    ]: ...
    def terminations(self) -> List[Tuple[Optional[str], str]]: ...
    def reward_terms(self) -> Dict[str, npt.NDArray[np.float64]]: ...

def load_world(path: _Path, set: Optional[Sequence[str]] = None) -> World: ...
def run(
    world: World,
    controller: Any = None,
    plant: str = "rapier",
    seed: Optional[int] = None,
    duration: Optional[float] = None,
    out: Optional[_Path] = None,
    log: bool = True,
    plots: bool = False,
    replay: bool = False,
    mcap: bool = False,
) -> Dict[str, Any]: ...
def run_log(
    world: World, controller: Any = None, seed: Optional[int] = None
) -> Tuple[Dict[str, Any], Dict[str, npt.NDArray[np.float64]]]: ...
def compare(
    world: World,
    controllers: Optional[Sequence[Any]] = None,
    seeds: Union[int, Sequence[int], None] = None,
    out: Optional[_Path] = None,
) -> List[Dict[str, Any]]: ...
def sweep(
    spec: _Path, out: _Path, jobs: Optional[int] = None, shard: Optional[str] = None
) -> Dict[str, Any]: ...
def suite(
    suite: _Path, out: _Path, jobs: Optional[int] = None, shard: Optional[str] = None
) -> Dict[str, Any]: ...
def merge(dirs: Sequence[_Path], out: _Path) -> Dict[str, Any]: ...
def register_controller(name: str, factory: Any, summary: str = "") -> None: ...
def unregister_controller(name: str) -> None: ...
def controllers() -> List[Tuple[str, str]]: ...
def read_log(path: _Path) -> Dict[str, npt.NDArray[np.float64]]: ...
def _world_from_pickle(text: str, name: str, overrides: List[str]) -> World: ...
