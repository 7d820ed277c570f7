"""maglaunch: magnetic-levitation UAV launcher simulation, from Python.

A thin layer over the Rust library (the extension module ``maglaunch._native``): every
number comes from the same code as the ``maglaunch`` command line, and nothing here
reimplements it. Quick start::

    import maglaunch
    run = maglaunch.run("paper-takeoff-calm")
    run.summary["separation"]["t_s"]          # 2.1708... s, as summary.json says
    run.timeseries["uav_vx_m_s"]              # numpy float64 array, one value per row
    df = run.to_pandas()                      # columns named with their units, as the CSV

    sc = maglaunch.load("paper-takeoff-calm")
    sc["cart.com.x_m"] = 0.012                # any scenario path, typed and checked
    runs, stats = maglaunch.mc(sc, runs=200, seed=1,
                               dispersions=[{"path": "uav.mass_kg", "normal": {"sd": 0.0127}}])

Errors: ``ScenarioError`` (a ``ValueError``) lists every problem of a scenario in its
``problems`` attribute; ``SimulationError`` is a run that could not finish (a numerical
failure or a model limit); ``InternalError`` is a fault inside maglaunch (a Rust panic,
caught before it reaches Python). Long calls release the GIL; Ctrl-C stops a batch with
``KeyboardInterrupt`` and writes no file.
"""

from __future__ import annotations

import json
import os
from typing import Any, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _native
from ._native import InternalError, Scenario, ScenarioError, SimulationError

__version__ = _native.__version__
__all__ = [
    "InternalError",
    "Run",
    "Scenario",
    "ScenarioError",
    "SimulationError",
    "envelope",
    "load",
    "mc",
    "presets",
    "run",
    "sweep",
]

ScenarioLike = Union[str, "os.PathLike[str]", Scenario]


def presets() -> Dict[str, str]:
    """The built-in scenarios: name -> one-line description (``maglaunch presets``)."""
    return dict(_native.presets())


def load(preset_or_path: Union[str, "os.PathLike[str]"], set: Optional[Mapping[str, Any]] = None) -> Scenario:
    """Loads a preset by name or a scenario file by path, then sets ``set``'s values by path.

    ``set={"cart.com.x_m": 0.12}`` is ``--set cart.com.x_m=0.12``, but typed: a value of the
    wrong type, or a path the scenario does not have, raises ``ScenarioError`` at once. The
    scenario is validated when it runs (or by ``Scenario.validate()``), with every problem
    listed in one ``ScenarioError``.
    """
    scenario = _native.load(os.fspath(preset_or_path))
    for path, value in _mapping("set", set or {}).items():
        scenario[path] = value
    return scenario


def _whole(name: str, value: Any, lo: int = -(2**63)) -> int:
    """``value`` as an int, or an error naming ``name``: never a silent truncation
    (``runs=2.5`` is refused, not run as 2). Its range is checked where the field is, by the
    library; here only that it fits the field's integer type (a TOML integer, from ``lo``)."""
    allowed = f"must be a whole number in [{lo}, 2^63 - 1]"
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise TypeError(f"{name} = {value!r}: {allowed}")
    if isinstance(value, (float, np.floating)) and not float(value).is_integer():
        raise ValueError(f"{name} = {value!r}: {allowed}")
    n = int(value)
    if not lo <= n < 2**63:
        raise ValueError(f"{name} = {value!r}: {allowed}")
    return n


def _number(name: str, value: Any) -> float:
    """``value`` as a float, or a ``TypeError`` naming ``name``."""
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise TypeError(f"{name} = {value!r}: must be a number")
    return float(value)


def _mapping(name: str, value: Any) -> Mapping[str, Any]:
    """``value`` if it is a mapping (``set=``, a dispersion), else a ``TypeError`` naming
    ``name``."""
    if not isinstance(value, Mapping):
        raise TypeError(f"{name}: must be a dict, not {type(value).__name__} ({value!r})")
    return value


def _scenario(scenario: ScenarioLike, set: Optional[Mapping[str, Any]]) -> Scenario:
    if set is not None:
        _mapping("set", set)
    if isinstance(scenario, Scenario):
        if not set:
            return scenario
        scenario = scenario.copy()
        for path, value in set.items():
            scenario[path] = value
        return scenario
    return load(scenario, set)


class Run:
    """A finished run.

    ``timeseries``: dict of numpy float64 arrays by channel name (the CSV's columns, units in
    the names; NaN where the channel's body has no row, e.g. the cart's channels after a cart
    failure while the UAV flies on). The arrays are writeable views into one buffer (their
    numpy ``base``), which lives as long as any of them and is then reused by a later run. ``units``: channel name -> unit. ``summary``: the dict
    of ``summary.json``. ``events``: list of ``{"name", "t_s", "detail"}``. ``status``:
    ``"completed"`` or ``"failed"``.
    """

    def __init__(self, data: "_native.RunData") -> None:
        self._data = data
        channels = data.channels()
        self.timeseries: Dict[str, np.ndarray] = {name: values for name, _, values in channels}
        self.units: Dict[str, str] = {name: unit for name, unit, _ in channels}
        self.summary: Dict[str, Any] = json.loads(data.summary_json())
        self.events: List[Dict[str, Any]] = self.summary["events"]
        self.status: str = data.status

    def __len__(self) -> int:
        return len(self._data)

    def __repr__(self) -> str:
        return f"<maglaunch.Run {self.summary['scenario']}: {self.status}, {len(self)} rows>"

    def to_pandas(self):
        """The time series as a pandas DataFrame (columns as in timeseries.csv), the units in
        ``df.attrs["units"]`` (column -> unit)."""
        import pandas as pd

        df = pd.DataFrame(self.timeseries)
        df.attrs["units"] = dict(self.units)
        return df

    def write(self, out: Union[str, "os.PathLike[str]"], force: bool = False, format: str = "csv") -> List[str]:
        """Writes the run's files into the directory ``out`` as ``maglaunch run --out`` does
        (published as one unit; ``format``: csv, parquet or both). Returns the files."""
        return [os.fspath(p) for p in self._data.write(os.fspath(out), force, format)]


def run(
    scenario: ScenarioLike,
    set: Optional[Mapping[str, Any]] = None,
    output_rate_hz: Optional[float] = None,
    out: Optional[Union[str, "os.PathLike[str]"]] = None,
    force: bool = False,
) -> Run:
    """Runs a scenario (a ``Scenario``, a preset name or a file path).

    ``set``: values by path for this run only; ``output_rate_hz``: the rows' rate (the
    scenario's ``simulation.output_rate_hz``, 1 kHz by default); ``out``: also write the
    run's files there. Raises ``ScenarioError`` (every problem listed) or
    ``SimulationError`` (a run that could not finish). A run that ends on a failure event
    (``status == "failed"``) is a result, not an exception.
    """
    sc = _scenario(scenario, set)
    if output_rate_hz is not None:
        sc = sc.copy() if sc is scenario else sc
        sc["simulation.output_rate_hz"] = float(output_rate_hz)
    result = Run(_native.run(sc))
    if out is not None:
        result.write(out, force)
    return result


def _table(columns: Sequence[Tuple[str, Any]], units: Mapping[str, str]):
    """A runs table: a pandas DataFrame when pandas is installed (its columns' units in
    ``df.attrs["units"]``, ``""`` for a column that is not a quantity), else a dict of arrays."""
    table = {name: values for name, values in columns}
    try:
        import pandas as pd
    except ImportError:
        return table
    df = pd.DataFrame(table)
    df.attrs["units"] = dict(units)
    return df


def sweep(
    scenario: ScenarioLike,
    grid: Union[Mapping[str, Tuple[float, float, int]], Iterable[str], None] = None,
    list: Optional[Union[str, "os.PathLike[str]"]] = None,
    set: Optional[Mapping[str, Any]] = None,
    threads: Optional[int] = None,
    sample_rate_hz: float = 100.0,
    out: Optional[Union[str, "os.PathLike[str]"]] = None,
    force: bool = False,
):
    """A parameter sweep (``maglaunch sweep``): returns ``(runs, stats)``.

    ``grid``: ``{"cart.com.x_m": (-0.02, 0.02, 9), ...}`` or ``["cart.com.x_m=-0.02:0.02:9"]``
    (full factorial); ``list``: a CSV file whose header names paths, one run per row.
    ``runs``: one row per run (its inputs, outcome and metrics) as a DataFrame, or a dict of
    arrays without pandas; ``stats``: the dict of sweep.json. ``out``: also write
    runs.parquet, runs.csv, sweep.json and report.md there.
    """
    sc = _scenario(scenario, set)
    specs = _grid_specs(grid)
    text = None
    if list is not None:
        text = _native.read_list(os.fspath(list))  # capped as the command line caps it
    out = None if out is None else os.fspath(out)
    columns, stats, units = _native.sweep(sc, specs, text, threads, float(sample_rate_hz), out, force)
    return _table(columns, units), json.loads(stats)


def _grid_specs(grid: Any) -> List[str]:
    """``sweep``'s ``grid`` as ``PATH=LO:HI:N`` specs, every shape checked (a string is
    refused: iterated, it would be one axis per character)."""
    if grid is None:
        return []
    if isinstance(grid, (str, bytes)):
        raise TypeError(
            f"grid = {grid!r}: give a list of 'PATH=LO:HI:N' strings or a dict "
            "{path: (lo, hi, n)}, not one string"
        )
    if isinstance(grid, Mapping):
        specs = []
        for path, axis in grid.items():
            if isinstance(axis, (str, bytes)) or not isinstance(axis, Sequence) or len(axis) != 3:
                raise ValueError(f"grid[{path!r}] = {axis!r}: must be (lo, hi, n)")
            lo, hi = _number(f"grid[{path!r}] lo", axis[0]), _number(f"grid[{path!r}] hi", axis[1])
            n = _whole(f"grid[{path!r}] n", axis[2])
            specs.append(f"{path}={lo!r}:{hi!r}:{n}")
        return specs
    specs = []
    for i, g in enumerate(grid):
        if not isinstance(g, str):
            raise TypeError(f"grid[{i}] = {g!r}: must be a 'PATH=LO:HI:N' string")
        specs.append(g)
    return specs


def _dispersions(dispersions: Any) -> List[Dict[str, Any]]:
    """``mc``'s ``dispersions`` as the ``[[montecarlo.dispersion]]`` tables, each a dict
    (their keys are checked by the same strict reading as the TOML's)."""
    if isinstance(dispersions, (str, bytes, Mapping)) or not isinstance(dispersions, Iterable):
        raise TypeError(f"dispersions = {dispersions!r}: must be a list of dicts")
    return [dict(_mapping(f"dispersions[{i}]", d)) for i, d in enumerate(dispersions)]


def mc(
    scenario: ScenarioLike,
    runs: Optional[int] = None,
    seed: Optional[int] = None,
    dispersions: Optional[Sequence[Mapping[str, Any]]] = None,
    config: Optional[Union[Mapping[str, Any], str, "os.PathLike[str]"]] = None,
    set: Optional[Mapping[str, Any]] = None,
    threads: Optional[int] = None,
    sample_rate_hz: float = 100.0,
    out: Optional[Union[str, "os.PathLike[str]"]] = None,
    force: bool = False,
):
    """A Monte Carlo (``maglaunch mc``): returns ``(runs, stats)``.

    The ``[montecarlo]`` table comes from ``config`` (a dict of it, or a TOML file with a
    ``[montecarlo]`` table, as ``mc --config``), else the scenario's own; ``runs``, ``seed``
    and ``dispersions`` (a list of ``{"path": ..., "normal": {"sd": ...}}``, as the TOML's
    ``[[montecarlo.dispersion]]``) replace its fields. The same seed gives the same table as
    the command line, for any thread count. ``stats``: the dict of mc.json (statistics,
    failure probabilities with Wilson intervals, Spearman sensitivities).
    """
    if config is not None and set is not None:
        lost = [p for p in _mapping("set", set) if p == "montecarlo" or str(p).startswith("montecarlo.")]
        if lost:
            raise ValueError(
                f"set={{{lost[0]!r}: ...}} with config: config's [montecarlo] table replaces the "
                "scenario's, so the value would be lost; put it in config (or use runs=, seed=, dispersions=)"
            )
    sc = _scenario(scenario, set)
    table: Optional[Dict[str, Any]] = None
    if isinstance(config, Mapping):
        table = dict(config)
    elif isinstance(config, bytes) or (config is not None and not isinstance(config, (str, os.PathLike))):
        raise TypeError(f"config = {config!r}: must be a dict of [montecarlo] or a TOML file's path")
    elif config is not None:
        table = _native.read_montecarlo(os.fspath(config))
    if table is None and (runs is not None or seed is not None or dispersions is not None):
        table = _native_montecarlo_of(sc)
    if table is not None:
        if runs is not None:
            table["runs"] = _whole("runs", runs)
        if seed is not None:
            table["seed"] = _whole("seed", seed)
        if dispersions is not None:
            table["dispersion"] = _dispersions(dispersions)
    out = None if out is None else os.fspath(out)
    columns, stats, units = _native.mc(sc, table, threads, float(sample_rate_hz), out, force)
    return _table(columns, units), json.loads(stats)


def _native_montecarlo_of(sc: Scenario) -> Dict[str, Any]:
    """The scenario's own [montecarlo] table, or an empty one to fill."""
    if "montecarlo" in sc:
        return dict(sc["montecarlo"])
    return {"runs": 100, "seed": 0, "dispersion": []}


def envelope(
    scenario: ScenarioLike,
    param: str,
    lo: float,
    hi: float,
    tol: Optional[float] = None,
    points: int = 3,
    set: Optional[Mapping[str, Any]] = None,
) -> Dict[str, Any]:
    """The largest ``param`` in ``[lo, hi]`` for which the run ends without a failure event
    (``maglaunch envelope``): the dict of envelope.json (``limit``, ``bracket``, ``runs``)."""
    sc = _scenario(scenario, set)
    lo, hi = _number("lo", lo), _number("hi", hi)
    tol = None if tol is None else _number("tol", tol)
    points = _whole("points", points, lo=0)  # a count (the library checks its range)
    return json.loads(_native.envelope(sc, param, lo, hi, tol, points))
