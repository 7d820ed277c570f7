//! `maglaunch._native`: the Python extension module under the `maglaunch` package.
//!
//! A thin layer over the Rust run surface, with no second implementation of anything: a
//! scenario is the library's [`Base`](maglaunch::batch::Base) (the parsed, typed
//! configuration, read and changed by path as a batch changes it); a run is
//! [`Scenario::build`](maglaunch::scenario::Scenario::build) then `Simulation::run`; its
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
//!
//! The modules, one concern each:
//! - `errors`: the exceptions, the conversion of Rust errors into them, the panic guard;
//! - `convert`: values between TOML and Python;
//! - `scenario`: the `Scenario` class, `load` and `presets`;
//! - `run`: `run` and its result, `RunData` (the channels as numpy arrays);
//! - `batch`: `sweep` and `mc` (Ctrl-C cancels them), `read_montecarlo`, `read_list`;
//! - `envelope`: `envelope`.

mod batch;
mod convert;
mod envelope;
mod errors;
mod run;
mod scenario;

use errors::{InternalError, ScenarioError, SimulationError};
use pyo3::prelude::*;

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("ScenarioError", py.get_type::<ScenarioError>())?;
    m.add("SimulationError", py.get_type::<SimulationError>())?;
    m.add("InternalError", py.get_type::<InternalError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<scenario::PyScenario>()?;
    m.add_class::<run::PyRun>()?;
    m.add_class::<run::ChannelColumns>()?;
    m.add_function(wrap_pyfunction!(scenario::load, m)?)?;
    m.add_function(wrap_pyfunction!(scenario::presets, m)?)?;
    m.add_function(wrap_pyfunction!(run::run, m)?)?;
    m.add_function(wrap_pyfunction!(batch::sweep, m)?)?;
    m.add_function(wrap_pyfunction!(batch::mc, m)?)?;
    m.add_function(wrap_pyfunction!(envelope::envelope, m)?)?;
    m.add_function(wrap_pyfunction!(batch::read_montecarlo, m)?)?;
    m.add_function(wrap_pyfunction!(batch::read_list, m)?)?;
    m.add_function(wrap_pyfunction!(errors::_panic_for_test, m)?)?;
    Ok(())
}
