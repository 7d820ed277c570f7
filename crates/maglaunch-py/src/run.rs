//! One run: `run` (build and run a scenario with the GIL released) and its result, the
//! `RunData` class (status, summary, the channels as numpy arrays over one pooled buffer,
//! writing the run's files).

use crate::errors::{guarded, io_error, panic_text, scenario_error, InternalError, SimulationError};
use crate::scenario::PyScenario;
use maglaunch::launch::{RowBuffers, RunResult, RunStatus};
use maglaunch::output::{channels_of, write_run_as, Provenance, SeriesFormat, Summary};
use maglaunch::scenario::Scenario;
use numpy::ndarray::ArrayViewMut1;
use numpy::PyArray1;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;

/// A finished run: its rows (by channel), summary, events and status.
#[pyclass(module = "maglaunch._native", name = "RunData", frozen)]
pub(crate) struct PyRun {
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
pub(crate) struct ChannelColumns {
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
pub(crate) fn run(py: Python<'_>, scenario: &PyScenario) -> PyResult<PyRun> {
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
