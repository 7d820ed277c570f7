//! Batches: `sweep` and `mc` (run on their own thread pool while the calling thread polls
//! Python's signals, so that Ctrl-C cancels them), their runs table and statistics for
//! Python, `read_montecarlo` (a file's `[montecarlo]` table) and `read_list` (a `--list`
//! file's text).

use crate::convert::{py_to_toml, toml_to_py};
use crate::errors::{
    batch_error, guarded, io_error, panic_text, scenario_error, scenario_error_text, InternalError,
};
use crate::scenario::PyScenario;
use maglaunch::batch::montecarlo::{config_of, MonteCarlo};
use maglaunch::batch::report::write_batch;
use maglaunch::batch::sweep::{Grid, RunList, Sweep};
use maglaunch::batch::{self, BatchError, BatchInfo, BatchOptions, BatchSummary, Progress, Table, Values};
use maglaunch::output::publish_dir;
use maglaunch::scenario::config::MonteCarloConfig;
use maglaunch::scenario::ScenarioError as CoreScenarioError;
use numpy::IntoPyArray;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use std::path::PathBuf;
use std::sync::atomic::Ordering;
use std::time::Duration;

/// Runs `work` on a pool of `threads` (every core if `None`) while this thread, without the
/// GIL, waits for it; every 20 ms it checks Python's signals, and on Ctrl-C cancels the
/// batch and raises `KeyboardInterrupt`.
fn run_batch<T: Send>(
    py: Python<'_>,
    threads: Option<usize>,
    work: impl FnOnce(&Progress) -> Result<T, BatchError> + Send,
) -> PyResult<T> {
    let threads = batch::thread_count(threads, "threads").map_err(PyValueError::new_err)?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    let progress = Progress::default();
    // NumPy's C API is loaded on first use, by Python code that a pending Ctrl-C interrupts
    // (the numpy crate then panics): load it now, before the batch, not while its results
    // are converted.
    let _ = numpy::PyArray1::<f64>::zeros(py, 0, false);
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
        // A Ctrl-C in the batch's last 20 ms stops it too (its results are not converted).
        if let Some(e) = interrupt.or_else(|| py.check_signals().err()) {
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
/// A batch's result for Python: its columns, its statistics as JSON and its columns' units
/// (`""` for a column that is not a quantity).
type BatchOut<'py> = (Columns<'py>, String, std::collections::BTreeMap<String, String>);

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
    Ok((table_columns(py, table)?, stats, table.units()))
}

fn batch_options(sample_rate_hz: f64) -> PyResult<BatchOptions> {
    if !(sample_rate_hz.is_finite() && (1.0..=100_000.0).contains(&sample_rate_hz)) {
        return Err(PyValueError::new_err(format!(
            "sample_rate_hz = {sample_rate_hz}: must be 1 to 100000 Hz"
        )));
    }
    Ok(BatchOptions { sample_rate_hz })
}

/// The output directory and `force`, claimed for this process until the returned lock is
/// dropped (after the batch is published), or `None` without one.
type ClaimedOut = (Option<(PathBuf, bool)>, Option<maglaunch::output::OutputLock>);

fn check_out(out: &Option<PathBuf>, force: bool) -> PyResult<ClaimedOut> {
    let claim = match out {
        Some(dir) => Some(maglaunch::output::check_target(dir, force).map_err(io_error)?),
        None => None,
    };
    Ok((out.clone().map(|d| (d, force)), claim))
}

/// A sweep: full factorial over `grid` (`PATH=LO:HI:N` each), or the rows of `list` (CSV
/// text with a header of paths).
#[pyfunction]
#[pyo3(signature = (scenario, grid=Vec::new(), list=None, threads=None, sample_rate_hz=100.0, out=None, force=false))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn sweep<'py>(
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
        let sweep = Sweep::new(base, list, grids).map_err(serr)?;
        let (opts, (out, _claim)) = (batch_options(sample_rate_hz)?, check_out(&out, force)?);
        let table = run_batch(py, threads, |progress| batch::sweep_table(base, &sweep, &opts, progress))?;
        finish_batch(py, &table, batch::sweep_info(base, &sweep), out)
    })
}

/// A Monte Carlo: `montecarlo` is a `[montecarlo]` table as a dict (`runs`, `seed`,
/// `dispersion`: a list of `{path, normal|uniform|triangular|integer|choice}`), or `None`
/// for the scenario's own.
#[pyfunction]
#[pyo3(signature = (scenario, montecarlo=None, threads=None, sample_rate_hz=100.0, out=None, force=false))]
pub(crate) fn mc<'py>(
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
        let (opts, (out, _claim)) = (batch_options(sample_rate_hz)?, check_out(&out, force)?);
        let table = run_batch(py, threads, |progress| {
            batch::montecarlo_table(base, &mc, 0..mc.runs, &opts, progress)
        })?;
        finish_batch(py, &table, batch::montecarlo_info(base, &mc), out)
    })
}

/// The `[montecarlo]` table of a TOML file (as `mc --config FILE` reads it), as a dict.
#[pyfunction]
pub(crate) fn read_montecarlo<'py>(py: Python<'py>, path: PathBuf) -> PyResult<Bound<'py, PyAny>> {
    let text = maglaunch::input::read_text(&path, maglaunch::input::SCENARIO).map_err(io_error)?;
    let table: toml::Table = toml::from_str(&text).map_err(|e| {
        scenario_error_text(py, format!("{}: not valid TOML: {}", path.display(), e.message()))
    })?;
    let mc = table
        .get("montecarlo")
        .ok_or_else(|| scenario_error_text(py, format!("{}: no [montecarlo] table", path.display())))?;
    toml_to_py(py, mc)
}

/// A `--list` file's text, read as the command line reads it (capped: an endless file such
/// as `/dev/zero` is refused at the cap).
#[pyfunction]
pub(crate) fn read_list(path: PathBuf) -> PyResult<String> {
    maglaunch::input::read_text(&path, maglaunch::input::RUN_LIST).map_err(io_error)
}
