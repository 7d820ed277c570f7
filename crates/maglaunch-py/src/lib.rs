//! `maglaunch._native`: the Python extension module under the `maglaunch` package.
//!
//! A thin layer over the Rust run surface, with no second implementation of anything: a
//! scenario is the library's [`Base`] (the parsed, typed configuration, read and changed by
//! path as a batch changes it); a run is [`Scenario::build`] then `Simulation::run`; its
//! summary is the very serializer of `summary.json`; sweeps and Monte Carlo runs are the
//! batch module's tables and statistics. The pure-Python part of the package
//! (`python/maglaunch/__init__.py`) turns what this module returns into numpy arrays, dicts
//! and (when pandas is installed) DataFrames.
//!
//! Rules at this boundary:
//! - the GIL is released while Rust integrates (`Python::detach`);
//! - a batch runs on its own thread pool while the calling thread polls Python's signals
//!   every 20 ms: Ctrl-C cancels the batch (the runs in flight finish, no file is written)
//!   and raises `KeyboardInterrupt`;
//! - no Rust panic crosses into Python: each call runs under `catch_unwind` and a panic
//!   becomes `maglaunch.InternalError` naming it (a batch already turns a panicking run into
//!   a row whose outcome is `error`);
//! - bad input is a `maglaunch.ScenarioError` (a `ValueError`) whose `problems` list holds
//!   every problem found, each with the path, the value and what is allowed.

use maglaunch::analysis::envelope::{find_limit, EnvelopeError, EnvelopeSpec};
use maglaunch::batch::montecarlo::{config_of, MonteCarlo};
use maglaunch::batch::report::write_batch;
use maglaunch::batch::sweep::{Grid, RunList, Sweep};
use maglaunch::batch::{
    self, Base, BatchError, BatchInfo, BatchOptions, BatchSummary, ParamValue, Progress, Table, Values,
};
use maglaunch::launch::{RowBuffers, RunResult, RunStatus};
use maglaunch::output::{channels_of, publish_dir, write_run_as, Provenance, SeriesFormat, Summary};
use maglaunch::scenario::config::MonteCarloConfig;
use maglaunch::scenario::presets::PRESETS;
use maglaunch::scenario::{Scenario, ScenarioError as CoreScenarioError};
use numpy::ndarray::ArrayViewMut1;
use numpy::{IntoPyArray, PyArray1};
use pyo3::exceptions::{PyKeyError, PyRuntimeError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;
use std::sync::atomic::Ordering;
use std::time::Duration;

pyo3::create_exception!(
    _native,
    ScenarioError,
    PyValueError,
    "A scenario that cannot be loaded, changed or built; `problems` lists every problem \
     (dicts with `path`, `value`, `allowed` and `message`)."
);
pyo3::create_exception!(
    _native,
    SimulationError,
    PyRuntimeError,
    "A run that could not finish: a numerical failure or a model limit, with the time and state."
);
pyo3::create_exception!(
    _native,
    InternalError,
    PyRuntimeError,
    "A fault inside maglaunch (a Rust panic, caught at the boundary): please report it."
);

// ---------------------------------------------------------------------------------------
// Errors

/// One problem as Python sees it.
fn problem<'py>(
    py: Python<'py>,
    path: &str,
    value: &str,
    allowed: &str,
    message: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("path", path)?;
    d.set_item("value", value)?;
    d.set_item("allowed", allowed)?;
    d.set_item("message", message)?;
    Ok(d)
}

/// A `ScenarioError` carrying every problem of `e`.
fn scenario_error(py: Python<'_>, e: &CoreScenarioError) -> PyErr {
    let build = || -> PyResult<PyErr> {
        let problems = PyList::empty(py);
        match e {
            CoreScenarioError::Invalid { problems: v, .. } => {
                for p in &v.problems {
                    problems.append(problem(py, &p.path, &p.value, &p.allowed, &p.to_string())?)?;
                }
            }
            CoreScenarioError::Override { assignment, reason } => {
                let (path, value) = assignment.split_once('=').unwrap_or((assignment, ""));
                problems.append(problem(py, path.trim(), value.trim(), reason, &e.to_string())?)?;
            }
            other => problems.append(problem(py, "", "", "", &other.to_string())?)?,
        }
        let err = ScenarioError::new_err(e.to_string());
        err.value(py).setattr("problems", problems)?;
        Ok(err)
    };
    build().unwrap_or_else(|fault| fault)
}

/// A `ScenarioError` with one problem, `message` (a file or table that is not a scenario's).
fn scenario_error_text(py: Python<'_>, message: String) -> PyErr {
    let err = ScenarioError::new_err(message.clone());
    let problems = problem(py, "", "", "", &message).and_then(|p| PyList::new(py, [p]));
    match problems.and_then(|p| err.value(py).setattr("problems", p)) {
        Ok(()) => err,
        Err(fault) => fault,
    }
}

/// The message of a caught panic.
fn panic_text(panic: Box<dyn std::any::Any + Send>) -> String {
    panic
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| panic.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into())
}

/// Runs `f`, turning a panic into `InternalError`.
fn guarded<T>(f: impl FnOnce() -> PyResult<T>) -> PyResult<T> {
    catch_unwind(AssertUnwindSafe(f))
        .unwrap_or_else(|p| Err(InternalError::new_err(format!("maglaunch panicked: {}", panic_text(p)))))
}

fn io_error(e: impl std::fmt::Display) -> PyErr {
    pyo3::exceptions::PyOSError::new_err(e.to_string())
}

fn batch_error(py: Python<'_>, e: BatchError) -> PyErr {
    match e {
        BatchError::Scenario(e) => scenario_error(py, &e),
        BatchError::Cancelled(_) => pyo3::exceptions::PyKeyboardInterrupt::new_err("the batch was cancelled"),
        other => PyRuntimeError::new_err(other.to_string()),
    }
}

// ---------------------------------------------------------------------------------------
// Values between TOML and Python

fn toml_to_py<'py>(py: Python<'py>, v: &toml::Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        toml::Value::String(s) => PyString::new(py, s).into_any(),
        toml::Value::Integer(i) => i.into_pyobject(py)?.into_any(),
        toml::Value::Float(x) => PyFloat::new(py, *x).into_any(),
        toml::Value::Boolean(b) => PyBool::new(py, *b).to_owned().into_any(),
        toml::Value::Datetime(d) => PyString::new(py, &d.to_string()).into_any(),
        toml::Value::Array(a) => {
            let list = PyList::empty(py);
            for x in a {
                list.append(toml_to_py(py, x)?)?;
            }
            list.into_any()
        }
        toml::Value::Table(t) => {
            let d = PyDict::new(py);
            for (k, x) in t {
                d.set_item(k, toml_to_py(py, x)?)?;
            }
            d.into_any()
        }
    })
}

/// A Python value as TOML: bool, int, float, str, and lists and dicts of them.
fn py_to_toml(v: &Bound<'_, PyAny>, at: &str) -> PyResult<toml::Value> {
    if v.is_instance_of::<PyBool>() {
        return Ok(toml::Value::Boolean(v.extract()?));
    }
    if v.is_instance_of::<PyInt>() {
        return Ok(toml::Value::Integer(v.extract()?));
    }
    if v.is_instance_of::<PyFloat>() {
        return Ok(toml::Value::Float(v.extract()?));
    }
    if v.is_instance_of::<PyString>() {
        return Ok(toml::Value::String(v.extract()?));
    }
    if let Ok(d) = v.cast::<PyDict>() {
        let mut t = toml::Table::new();
        for (k, x) in d.iter() {
            let key: String =
                k.extract().map_err(|_| PyTypeError::new_err(format!("{at}: keys must be str")))?;
            let inner = py_to_toml(&x, &format!("{at}.{key}"))?;
            t.insert(key, inner);
        }
        return Ok(toml::Value::Table(t));
    }
    if let Ok(items) = v.try_iter() {
        let mut a = Vec::new();
        for (i, x) in items.enumerate() {
            a.push(py_to_toml(&x?, &format!("{at}.{i}"))?);
        }
        return Ok(toml::Value::Array(a));
    }
    // numpy scalars and other number types.
    if let Ok(x) = v.extract::<f64>() {
        return Ok(toml::Value::Float(x));
    }
    Err(PyTypeError::new_err(format!(
        "{at}: a {} cannot be a scenario value (bool, int, float, str, or lists and dicts of them)",
        v.get_type().name()?
    )))
}

// ---------------------------------------------------------------------------------------
// Scenario

/// A loaded scenario, read and changed by path (`sc["cart.com.x_m"] = 0.12`); validated
/// when it is built to run.
#[pyclass(module = "maglaunch._native", name = "Scenario")]
#[derive(Clone)]
struct PyScenario {
    base: Base,
}

impl PyScenario {
    fn scenario(&self) -> &Scenario {
        self.base.scenario()
    }

    fn of(py: Python<'_>, scenario: Scenario) -> PyResult<Self> {
        Ok(Self { base: Base::new(scenario).map_err(|e| scenario_error(py, &e))? })
    }
}

#[pymethods]
impl PyScenario {
    /// The scenario's name (its `name` field).
    #[getter]
    fn name(&self) -> String {
        self.scenario().name().to_owned()
    }

    /// Where it came from: `preset NAME` or the file's path.
    #[getter]
    fn origin(&self) -> String {
        self.scenario().origin.clone()
    }

    /// The changes made to it by path, in order (`path=value`, as `--set` writes them).
    #[getter]
    fn overrides(&self) -> Vec<String> {
        self.scenario().overrides.clone()
    }

    fn __getitem__<'py>(&self, py: Python<'py>, path: &str) -> PyResult<Bound<'py, PyAny>> {
        guarded(|| {
            let p = self.base.path(path).map_err(|_| PyKeyError::new_err(path.to_owned()))?;
            match self.base.value_at(&p) {
                Some(v) => toml_to_py(py, &v),
                None => Err(PyKeyError::new_err(format!(
                    "{path} (a field the scenario leaves at its default or unset)"
                ))),
            }
        })
    }

    fn __contains__(&self, path: &str) -> PyResult<bool> {
        guarded(|| Ok(self.base.path(path).ok().and_then(|p| self.base.value_at(&p)).is_some()))
    }

    fn __setitem__(&mut self, py: Python<'_>, path: &str, value: &Bound<'_, PyAny>) -> PyResult<()> {
        guarded(|| {
            let p = self.base.path(path).map_err(|e| scenario_error(py, &e))?;
            let mut v = py_to_toml(value, path)?;
            // An int where the scenario holds a float is that float (`sc["cart.mass_kg"] = 3`).
            if let (toml::Value::Integer(i), Some(toml::Value::Float(_))) = (&v, self.base.value_at(&p)) {
                v = toml::Value::Float(*i as f64);
            }
            let value = match v {
                toml::Value::Float(x) => ParamValue::Number(x),
                other => ParamValue::Other(other),
            };
            let text = value.to_text();
            let mut changed = self.base.with(&[(p, value)]).map_err(|e| {
                let reason = match &e {
                    CoreScenarioError::Parse { message, .. } => message.clone(),
                    other => other.to_string(),
                };
                scenario_error(
                    py,
                    &CoreScenarioError::Override { assignment: format!("{path}={text}"), reason },
                )
            })?;
            let mut overrides = self.scenario().overrides.clone();
            overrides.append(&mut changed.overrides);
            changed.overrides = overrides;
            self.base = Base::new(changed).map_err(|e| scenario_error(py, &e))?;
            Ok(())
        })
    }

    /// Checks the scenario; raises `ScenarioError` listing every problem.
    fn validate(&self, py: Python<'_>) -> PyResult<()> {
        guarded(|| self.scenario().build().map(|_| ()).map_err(|e| scenario_error(py, &e)))
    }

    /// The scenario as TOML with every default written out (what `run` writes as
    /// `scenario.toml`; `maglaunch run FILE` runs it again).
    fn to_toml(&self, py: Python<'_>) -> PyResult<String> {
        guarded(|| self.scenario().resolved_toml().map_err(|e| scenario_error(py, &e)))
    }

    /// A copy to change independently.
    fn copy(&self) -> Self {
        self.clone()
    }

    fn __copy__(&self) -> Self {
        self.clone()
    }

    fn __repr__(&self) -> String {
        let s = self.scenario();
        let changes =
            if s.overrides.is_empty() { String::new() } else { format!(", {} change(s)", s.overrides.len()) };
        format!("<maglaunch.Scenario {} from {}{changes}>", s.name(), s.origin)
    }
}

/// Loads a preset by name or a scenario file by path, with `path=value` overrides.
#[pyfunction]
#[pyo3(signature = (preset_or_path, overrides=Vec::new()))]
fn load(py: Python<'_>, preset_or_path: &str, overrides: Vec<String>) -> PyResult<PyScenario> {
    guarded(|| {
        let s = Scenario::load(preset_or_path, &overrides).map_err(|e| scenario_error(py, &e))?;
        PyScenario::of(py, s)
    })
}

/// The built-in scenarios: `(name, one-line description)`.
#[pyfunction]
fn presets() -> Vec<(&'static str, &'static str)> {
    PRESETS.iter().map(|p| (p.name, p.summary)).collect()
}

// ---------------------------------------------------------------------------------------
// Runs

/// A finished run: its rows (by channel), summary, events and status.
#[pyclass(module = "maglaunch._native", name = "RunData", frozen)]
struct PyRun {
    run: RunResult,
    scenario: Scenario,
}

thread_local! {
    /// The buffer of the last [`ChannelColumns`] dropped on this thread.
    static COLUMNS: std::cell::Cell<Vec<f64>> = const { std::cell::Cell::new(Vec::new()) };
}

/// The memory of one `channels()` call's arrays (they are views into it), back to this
/// thread's pool when the last of them is gone: 57 fresh arrays a run (2.7 MB for a 1 kHz
/// takeoff) were trimmed from and paged back into the heap at every run of a loop.
#[pyclass(module = "maglaunch._native", frozen)]
struct ChannelColumns {
    values: Vec<f64>,
}

impl Drop for ChannelColumns {
    fn drop(&mut self) {
        let values = std::mem::take(&mut self.values);
        let _ = COLUMNS.try_with(|pool| pool.set(values));
    }
}

/// A run's row vectors go back to this thread's pool ([`RowBuffers::give_back`]) for the next
/// run. A notebook's loop of runs otherwise frees ~4 MB of rows and 2.7 MB of arrays (1 kHz
/// takeoff) at each step, glibc hands the top of its heap back to the system, and the next
/// run pages it in again: `maglaunch.run` in a loop took 10.0 ms a run (1,690 minor faults)
/// against 4.3 ms for the Rust run alone; with the rows and the columns pooled, 5.6-6.1 ms
/// (90 faults).
impl Drop for PyRun {
    fn drop(&mut self) {
        self.run.take_row_buffers().give_back();
    }
}

#[pymethods]
impl PyRun {
    /// `completed` or `failed`.
    #[getter]
    fn status(&self) -> &'static str {
        match self.run.status {
            RunStatus::Completed => "completed",
            RunStatus::Failed { .. } => "failed",
        }
    }

    /// Number of output rows.
    fn __len__(&self) -> usize {
        self.run.len()
    }

    /// `summary.json` exactly as `maglaunch run` writes it (same serializer).
    fn summary_json(&self) -> PyResult<String> {
        guarded(|| {
            serde_json::to_string(&Summary::of(&self.run)).map_err(|e| PyRuntimeError::new_err(e.to_string()))
        })
    }

    /// Every channel as `(name with unit, unit, float64 array)`, in the CSV's column order;
    /// NaN where the channel's body has no row (the cart's rows end when its phase ends).
    /// The arrays are views into one buffer (a [`ChannelColumns`], their numpy base).
    fn channels<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<Vec<(&'static str, &'static str, Bound<'py, PyAny>)>> {
        guarded(|| {
            let (n, channels) = (self.run.len(), channels_of(&self.run));
            let mut values = COLUMNS.with(|pool| pool.take());
            values.clear();
            values.reserve(n * channels.len());
            for c in &channels {
                c.extend_column(&self.run, &mut values);
            }
            // The pointer is taken before the vector moves into its Python owner (a move
            // leaves its heap buffer where it is), and mutably: numpy may write through it.
            let data = values.as_mut_ptr();
            let owner = Bound::new(py, ChannelColumns { values })?.into_any();
            let arrays = channels.iter().enumerate().map(|(k, c)| {
                // SAFETY: `data` points at `n * channels.len()` initialised values owned by
                // `owner`, which each array holds as its base (so the buffer outlives the
                // array), and which neither moves nor reads them until it is dropped.
                let array = unsafe {
                    let view = ArrayViewMut1::from_shape_ptr(n, data.add(k * n));
                    PyArray1::borrow_from_array(&view, owner.clone())
                };
                (c.name, c.unit, array.into_any())
            });
            Ok(arrays.collect())
        })
    }

    /// Writes the run's files into the directory `out` as `maglaunch run --out` does (one
    /// unit: an interrupted write leaves nothing behind); `format` is csv, parquet or both.
    #[pyo3(signature = (out, force=false, format="csv"))]
    fn write(&self, py: Python<'_>, out: PathBuf, force: bool, format: &str) -> PyResult<Vec<PathBuf>> {
        guarded(|| {
            let format = match format {
                "csv" => SeriesFormat::Csv,
                "parquet" => SeriesFormat::Parquet,
                "both" => SeriesFormat::Both,
                other => {
                    return Err(PyValueError::new_err(format!(
                        "format = {other:?}: must be csv, parquet or both"
                    )))
                }
            };
            let resolved = self.scenario.resolved_toml().map_err(|e| scenario_error(py, &e))?;
            let provenance = Provenance::of_scenario(String::from("python run"), &self.scenario);
            py.detach(|| write_run_as(&out, &self.run, &provenance, &resolved, force, format))
                .map_err(io_error)
        })
    }
}

/// Builds (validating: every problem in one `ScenarioError`) and runs the scenario, with
/// the GIL released.
#[pyfunction]
fn run(py: Python<'_>, scenario: &PyScenario) -> PyResult<PyRun> {
    guarded(|| {
        let scenario = scenario.scenario().clone();
        let sim = scenario.build().map_err(|e| scenario_error(py, &e))?;
        let rows = RowBuffers::take_pooled();
        let result = py.detach(|| catch_unwind(AssertUnwindSafe(|| sim.run_in(rows))));
        match result {
            Ok(Ok(run)) => Ok(PyRun { run, scenario }),
            Ok(Err(e)) => Err(SimulationError::new_err(format!("running `{}`: {e}", sim.name))),
            Err(p) => Err(InternalError::new_err(format!("maglaunch panicked: {}", panic_text(p)))),
        }
    })
}

// ---------------------------------------------------------------------------------------
// Batches

/// Runs `work` on a pool of `threads` (every core if `None`) while this thread, without the
/// GIL, waits for it; every 20 ms it checks Python's signals, and on Ctrl-C cancels the
/// batch and raises `KeyboardInterrupt`.
fn run_batch<T: Send>(
    py: Python<'_>,
    threads: Option<usize>,
    work: impl FnOnce(&Progress) -> Result<T, BatchError> + Send,
) -> PyResult<T> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads.unwrap_or(0))
        .build()
        .map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    let progress = Progress::default();
    std::thread::scope(|s| {
        let worker = s.spawn(|| pool.install(|| work(&progress)));
        let mut interrupt = None;
        while !worker.is_finished() {
            py.detach(|| std::thread::sleep(Duration::from_millis(20)));
            if interrupt.is_none() {
                if let Err(e) = py.check_signals() {
                    progress.cancel.store(true, Ordering::Relaxed);
                    interrupt = Some(e);
                }
            }
        }
        let joined = worker.join();
        if let Some(e) = interrupt {
            return Err(e);
        }
        match joined {
            Ok(result) => result.map_err(|e| batch_error(py, e)),
            Err(p) => Err(InternalError::new_err(format!("maglaunch panicked: {}", panic_text(p)))),
        }
    })
}

/// A table's columns for Python: `(name, values)` each.
type Columns<'py> = Vec<(String, Bound<'py, PyAny>)>;
/// A batch's result for Python: its columns and its statistics as JSON.
type BatchOut<'py> = (Columns<'py>, String);

/// A runs table for Python: `(name, values)` per column, values an int64 or float64 array
/// (NaN where a run has no value) or a list of str / None.
fn table_columns<'py>(py: Python<'py>, table: &Table) -> PyResult<Columns<'py>> {
    let mut out = Vec::new();
    for c in &table.columns {
        let values = match &c.values {
            Values::Int(v) => v.clone().into_pyarray(py).into_any(),
            Values::Float(v) => {
                v.iter().map(|x| x.unwrap_or(f64::NAN)).collect::<Vec<_>>().into_pyarray(py).into_any()
            }
            Values::Text(v) => PyList::new(py, v)?.into_any(),
        };
        out.push((c.name.clone(), values));
    }
    Ok(out)
}

/// What a batch returns to Python: the runs table's columns and the statistics as JSON
/// (the content of sweep.json / mc.json); the files too, if `out` is given.
fn finish_batch<'py>(
    py: Python<'py>,
    table: &Table,
    info: BatchInfo,
    out: Option<(PathBuf, bool)>,
) -> PyResult<BatchOut<'py>> {
    let summary = BatchSummary::of(info, table);
    if let Some((dir, force)) = out {
        py.detach(|| {
            publish_dir(&dir, force, |d| write_batch(d, table, &summary, &[]).map_err(std::io::Error::other))
        })
        .map_err(io_error)?;
    }
    let stats = serde_json::to_string(&summary).map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    Ok((table_columns(py, table)?, stats))
}

fn batch_options(sample_rate_hz: f64) -> PyResult<BatchOptions> {
    if !(sample_rate_hz.is_finite() && (1.0..=100_000.0).contains(&sample_rate_hz)) {
        return Err(PyValueError::new_err(format!(
            "sample_rate_hz = {sample_rate_hz}: must be 1 to 100000 Hz"
        )));
    }
    Ok(BatchOptions { sample_rate_hz })
}

fn check_out(out: &Option<PathBuf>, force: bool) -> PyResult<Option<(PathBuf, bool)>> {
    if let Some(dir) = out {
        maglaunch::output::check_target(dir, force).map_err(io_error)?;
    }
    Ok(out.clone().map(|d| (d, force)))
}

/// A sweep: full factorial over `grid` (`PATH=LO:HI:N` each), or the rows of `list` (CSV
/// text with a header of paths).
#[pyfunction]
#[pyo3(signature = (scenario, grid=Vec::new(), list=None, threads=None, sample_rate_hz=100.0, out=None, force=false))]
#[allow(clippy::too_many_arguments)]
fn sweep<'py>(
    py: Python<'py>,
    scenario: &PyScenario,
    grid: Vec<String>,
    list: Option<String>,
    threads: Option<usize>,
    sample_rate_hz: f64,
    out: Option<PathBuf>,
    force: bool,
) -> PyResult<BatchOut<'py>> {
    guarded(|| {
        let base = &scenario.base;
        let serr = |e: CoreScenarioError| scenario_error(py, &e);
        let grids = grid.iter().map(|g| Grid::parse(base, g)).collect::<Result<Vec<_>, _>>().map_err(serr)?;
        let list = list.map(|text| RunList::parse(base, "list", &text)).transpose().map_err(serr)?;
        if grids.is_empty() && list.is_none() {
            return Err(PyValueError::new_err("give a grid (PATH=LO:HI:N ...) or a list"));
        }
        let sweep = Sweep { list, grids };
        let (opts, out) = (batch_options(sample_rate_hz)?, check_out(&out, force)?);
        let table = run_batch(py, threads, |progress| batch::sweep_table(base, &sweep, &opts, progress))?;
        finish_batch(py, &table, batch::sweep_info(base, &sweep), out)
    })
}

/// A Monte Carlo: `montecarlo` is a `[montecarlo]` table as a dict (`runs`, `seed`,
/// `dispersion`: a list of `{path, normal|uniform|triangular|integer|choice}`), or `None`
/// for the scenario's own.
#[pyfunction]
#[pyo3(signature = (scenario, montecarlo=None, threads=None, sample_rate_hz=100.0, out=None, force=false))]
fn mc<'py>(
    py: Python<'py>,
    scenario: &PyScenario,
    montecarlo: Option<&Bound<'py, PyDict>>,
    threads: Option<usize>,
    sample_rate_hz: f64,
    out: Option<PathBuf>,
    force: bool,
) -> PyResult<BatchOut<'py>> {
    guarded(|| {
        let base = &scenario.base;
        let cfg: MonteCarloConfig = match montecarlo {
            Some(d) => py_to_toml(d.as_any(), "montecarlo")?.try_into().map_err(|e: toml::de::Error| {
                scenario_error_text(py, format!("montecarlo: {}", e.message()))
            })?,
            None => config_of(base).cloned().ok_or_else(|| {
                PyValueError::new_err(format!(
                    "scenario `{}` has no [montecarlo] table: give one",
                    base.scenario().name()
                ))
            })?,
        };
        let mc = MonteCarlo::new(base, &cfg).map_err(|e| scenario_error(py, &e))?;
        let (opts, out) = (batch_options(sample_rate_hz)?, check_out(&out, force)?);
        let table = run_batch(py, threads, |progress| {
            batch::montecarlo_table(base, &mc, 0..mc.runs, &opts, progress)
        })?;
        finish_batch(py, &table, batch::montecarlo_info(base, &mc), out)
    })
}

/// The largest value of `param` in `[lo, hi]` for which the run ends without a failure
/// event (`maglaunch envelope`); returns envelope.json's content as JSON.
#[pyfunction]
#[pyo3(signature = (scenario, param, lo, hi, tol=None, points=3))]
fn envelope(
    py: Python<'_>,
    scenario: &PyScenario,
    param: String,
    lo: f64,
    hi: f64,
    tol: Option<f64>,
    points: usize,
) -> PyResult<String> {
    guarded(|| {
        let resolved = scenario.to_toml(py)?;
        let s = scenario.scenario();
        let (origin, base_dir) = (s.origin.clone(), s.base_dir.clone());
        let load = move |o: &[String]| Scenario::from_toml(&resolved, &origin, o, base_dir.as_deref());
        let spec = EnvelopeSpec {
            points_per_round: points,
            ..EnvelopeSpec::new(param, lo, hi, tol.unwrap_or(1e-3 * (hi - lo)))
        };
        let result = py.detach(|| catch_unwind(AssertUnwindSafe(|| find_limit(&load, &[], &spec))));
        match result {
            Ok(Ok(r)) => serde_json::to_string(&r).map_err(|e| PyRuntimeError::new_err(e.to_string())),
            Ok(Err(EnvelopeError::Scenario { source, .. })) => Err(scenario_error(py, &source)),
            Ok(Err(e)) => Err(PyValueError::new_err(e.to_string())),
            Err(p) => Err(InternalError::new_err(format!("maglaunch panicked: {}", panic_text(p)))),
        }
    })
}

/// The `[montecarlo]` table of a TOML file (as `mc --config FILE` reads it), as a dict.
#[pyfunction]
fn read_montecarlo<'py>(py: Python<'py>, path: PathBuf) -> PyResult<Bound<'py, PyAny>> {
    let text = std::fs::read_to_string(&path).map_err(|e| io_error(format!("{}: {e}", path.display())))?;
    let table: toml::Table = toml::from_str(&text).map_err(|e| {
        scenario_error_text(py, format!("{}: not valid TOML: {}", path.display(), e.message()))
    })?;
    let mc = table
        .get("montecarlo")
        .ok_or_else(|| scenario_error_text(py, format!("{}: no [montecarlo] table", path.display())))?;
    toml_to_py(py, mc)
}

/// Raises `InternalError` through the panic guard (for the package's own tests: that no
/// panic crosses into Python).
#[pyfunction]
fn _panic_for_test() -> PyResult<()> {
    guarded(|| -> PyResult<()> { panic!("a deliberate panic (maglaunch._native._panic_for_test)") })
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("ScenarioError", py.get_type::<ScenarioError>())?;
    m.add("SimulationError", py.get_type::<SimulationError>())?;
    m.add("InternalError", py.get_type::<InternalError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<PyScenario>()?;
    m.add_class::<PyRun>()?;
    m.add_class::<ChannelColumns>()?;
    m.add_function(wrap_pyfunction!(load, m)?)?;
    m.add_function(wrap_pyfunction!(presets, m)?)?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(sweep, m)?)?;
    m.add_function(wrap_pyfunction!(mc, m)?)?;
    m.add_function(wrap_pyfunction!(envelope, m)?)?;
    m.add_function(wrap_pyfunction!(read_montecarlo, m)?)?;
    m.add_function(wrap_pyfunction!(_panic_for_test, m)?)?;
    Ok(())
}
