"""Type stubs of the extension module (the Rust layer under `maglaunch`)."""

from os import PathLike
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np

__version__: str

class ScenarioError(ValueError):
    """A scenario that cannot be loaded, changed or built."""

    problems: List[Dict[str, str]]
    """Every problem: dicts with `path`, `value`, `allowed` and `message`."""

class SimulationError(RuntimeError):
    """A run that could not finish (a numerical failure or a model limit)."""

class InternalError(RuntimeError):
    """A fault inside maglaunch (a Rust panic, caught before it reached Python)."""

class Scenario:
    """A loaded scenario, read and changed by path (`sc["cart.com.x_m"] = 0.12`)."""

    @property
    def name(self) -> str: ...
    @property
    def origin(self) -> str: ...
    @property
    def overrides(self) -> List[str]: ...
    def __getitem__(self, path: str) -> Any: ...
    def __setitem__(self, path: str, value: Any) -> None: ...
    def __contains__(self, path: str) -> bool: ...
    def validate(self) -> None:
        """Raises ScenarioError listing every problem."""
    def to_toml(self) -> str:
        """The scenario with every default written out (runs again with `maglaunch run`)."""
    def keys(self) -> Dict[str, str]:
        """Every key holding a value (defaults written out): path -> unit ("" if not a quantity)."""
    def describe(self, path: str) -> Dict[str, Any]:
        """The key's reference: kind, unit, default, required, allowed, description, example."""
    def copy(self) -> "Scenario": ...
    def __copy__(self) -> "Scenario": ...

class RunData:
    @property
    def status(self) -> str: ...
    def __len__(self) -> int: ...
    def summary_json(self) -> str: ...
    def channels(self) -> List[Tuple[str, str, "np.ndarray[Any, np.dtype[np.float64]]"]]: ...
    def write(self, out: Union[str, PathLike[str]], force: bool = ..., format: str = ...) -> List[str]: ...

Columns = List[Tuple[str, Any]]

def load(preset_or_path: str, overrides: Sequence[str] = ...) -> Scenario: ...
def presets() -> List[Tuple[str, str]]: ...
def run(scenario: Scenario) -> RunData: ...
def sweep(
    scenario: Scenario,
    grid: Sequence[str] = ...,
    list: Optional[str] = ...,
    threads: Optional[int] = ...,
    sample_rate_hz: float = ...,
    out: Optional[str] = ...,
    force: bool = ...,
) -> Tuple[Columns, str, Dict[str, str]]: ...
def mc(
    scenario: Scenario,
    montecarlo: Optional[Dict[str, Any]] = ...,
    threads: Optional[int] = ...,
    sample_rate_hz: float = ...,
    out: Optional[str] = ...,
    force: bool = ...,
) -> Tuple[Columns, str, Dict[str, str]]: ...
def envelope(
    scenario: Scenario, param: str, lo: float, hi: float, tol: Optional[float] = ..., points: int = ...
) -> str: ...
def read_montecarlo(path: str) -> Dict[str, Any]: ...
def _panic_for_test() -> None: ...
