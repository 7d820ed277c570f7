//! The Python exceptions of `maglaunch._native` and the conversion of Rust errors into them:
//! `ScenarioError` (a `ValueError` whose `problems` lists every problem), `SimulationError`,
//! and `InternalError`, which the panic guard [`guarded`] raises for a caught Rust panic so
//! that none crosses into Python.

use maglaunch::batch::BatchError;
use maglaunch::scenario::ScenarioError as CoreScenarioError;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use std::panic::{catch_unwind, AssertUnwindSafe};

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
pub(crate) fn scenario_error(py: Python<'_>, e: &CoreScenarioError) -> PyErr {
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
pub(crate) fn scenario_error_text(py: Python<'_>, message: String) -> PyErr {
    let err = ScenarioError::new_err(message.clone());
    let problems = problem(py, "", "", "", &message).and_then(|p| PyList::new(py, [p]));
    match problems.and_then(|p| err.value(py).setattr("problems", p)) {
        Ok(()) => err,
        Err(fault) => fault,
    }
}

/// The message of a caught panic.
pub(crate) fn panic_text(panic: Box<dyn std::any::Any + Send>) -> String {
    panic
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| panic.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into())
}

/// Runs `f`, turning a panic into `InternalError`.
pub(crate) fn guarded<T>(f: impl FnOnce() -> PyResult<T>) -> PyResult<T> {
    catch_unwind(AssertUnwindSafe(f))
        .unwrap_or_else(|p| Err(InternalError::new_err(format!("maglaunch panicked: {}", panic_text(p)))))
}

pub(crate) fn io_error(e: impl std::fmt::Display) -> PyErr {
    pyo3::exceptions::PyOSError::new_err(e.to_string())
}

pub(crate) fn batch_error(py: Python<'_>, e: BatchError) -> PyErr {
    match e {
        BatchError::Scenario(e) => scenario_error(py, &e),
        BatchError::Cancelled(_) => pyo3::exceptions::PyKeyboardInterrupt::new_err("the batch was cancelled"),
        other => PyRuntimeError::new_err(other.to_string()),
    }
}

/// Raises `InternalError` through the panic guard (for the package's own tests: that no
/// panic crosses into Python).
#[pyfunction]
pub(crate) fn _panic_for_test() -> PyResult<()> {
    guarded(|| -> PyResult<()> { panic!("a deliberate panic (maglaunch._native._panic_for_test)") })
}
