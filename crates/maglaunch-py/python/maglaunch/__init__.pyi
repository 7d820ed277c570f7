"""Type stubs of the `maglaunch` package (see its docstrings for the details)."""

import os
from typing import Any, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from ._native import InternalError as InternalError
from ._native import Scenario as Scenario
from ._native import ScenarioError as ScenarioError
from ._native import SimulationError as SimulationError

__version__: str
ScenarioLike = Union[str, os.PathLike[str], Scenario]
Table = Any  # pandas.DataFrame when pandas is installed, else Dict[str, np.ndarray | list]

def presets() -> Dict[str, str]: ...
def load(preset_or_path: Union[str, os.PathLike[str]], set: Optional[Mapping[str, Any]] = ...) -> Scenario: ...

class Run:
    timeseries: Dict[str, "np.ndarray[Any, np.dtype[np.float64]]"]
    units: Dict[str, str]
    summary: Dict[str, Any]
    events: List[Dict[str, Any]]
    status: str
    def __len__(self) -> int: ...
    def to_pandas(self) -> Any: ...
    def write(self, out: Union[str, os.PathLike[str]], force: bool = ..., format: str = ...) -> List[str]: ...

def run(
    scenario: ScenarioLike,
    set: Optional[Mapping[str, Any]] = ...,
    output_rate_hz: Optional[float] = ...,
    out: Optional[Union[str, os.PathLike[str]]] = ...,
    force: bool = ...,
) -> Run: ...
def sweep(
    scenario: ScenarioLike,
    grid: Union[Mapping[str, Tuple[float, float, int]], Iterable[str], None] = ...,
    list: Optional[Union[str, os.PathLike[str]]] = ...,
    set: Optional[Mapping[str, Any]] = ...,
    threads: Optional[int] = ...,
    sample_rate_hz: float = ...,
    out: Optional[Union[str, os.PathLike[str]]] = ...,
    force: bool = ...,
) -> Tuple[Table, Dict[str, Any]]: ...
def mc(
    scenario: ScenarioLike,
    runs: Optional[int] = ...,
    seed: Optional[int] = ...,
    dispersions: Optional[Sequence[Mapping[str, Any]]] = ...,
    config: Optional[Union[Mapping[str, Any], str, os.PathLike[str]]] = ...,
    set: Optional[Mapping[str, Any]] = ...,
    threads: Optional[int] = ...,
    sample_rate_hz: float = ...,
    out: Optional[Union[str, os.PathLike[str]]] = ...,
    force: bool = ...,
) -> Tuple[Table, Dict[str, Any]]: ...
def envelope(
    scenario: ScenarioLike,
    param: str,
    lo: float,
    hi: float,
    tol: Optional[float] = ...,
    points: int = ...,
    set: Optional[Mapping[str, Any]] = ...,
) -> Dict[str, Any]: ...
