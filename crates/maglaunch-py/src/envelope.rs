//! `envelope`: the largest value of one parameter for which a run ends without a failure
//! event (`maglaunch envelope`), searched with the GIL released.

use crate::errors::{guarded, panic_text, scenario_error, InternalError};
use crate::scenario::PyScenario;
use maglaunch::analysis::envelope::{find_limit, EnvelopeError, EnvelopeSpec};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// The largest value of `param` in `[lo, hi]` for which the run ends without a failure
/// event (`maglaunch envelope`); returns envelope.json's content as JSON.
#[pyfunction]
#[pyo3(signature = (scenario, param, lo, hi, tol=None, points=3))]
pub(crate) fn envelope(
    py: Python<'_>,
    scenario: &PyScenario,
    param: String,
    lo: f64,
    hi: f64,
    tol: Option<f64>,
    points: usize,
) -> PyResult<String> {
    guarded(|| {
        let base = &scenario.base;
        let spec = EnvelopeSpec {
            points_per_round: points,
            ..EnvelopeSpec::new(param, lo, hi, tol.unwrap_or(1e-3 * (hi - lo)))
        };
        let result = py.detach(|| catch_unwind(AssertUnwindSafe(|| find_limit(base, &spec))));
        match result {
            Ok(Ok(r)) => serde_json::to_string(&r).map_err(|e| PyRuntimeError::new_err(e.to_string())),
            Ok(Err(EnvelopeError::Scenario { source, .. })) => Err(scenario_error(py, &source)),
            Ok(Err(e)) => Err(PyValueError::new_err(e.to_string())),
            Err(p) => Err(InternalError::new_err(format!("maglaunch panicked: {}", panic_text(p)))),
        }
    })
}
