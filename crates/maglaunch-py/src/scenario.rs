//! The `Scenario` class (a loaded scenario, read and changed by path), `load` and `presets`.

use crate::convert::{py_to_toml, toml_to_py};
use crate::errors::{guarded, scenario_error};
use maglaunch::batch::{Base, ParamValue};
use maglaunch::scenario::presets::PRESETS;
use maglaunch::scenario::reference::{key_paths, reference};
use maglaunch::scenario::units::unit_of_key;
use maglaunch::scenario::{Scenario, ScenarioError as CoreScenarioError};
use pyo3::exceptions::{PyKeyError, PyRuntimeError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// A loaded scenario, read and changed by path (`sc["cart.com.x_m"] = 0.12`); validated
/// when it is built to run.
#[pyclass(module = "maglaunch._native", name = "Scenario")]
#[derive(Clone)]
pub(crate) struct PyScenario {
    pub(crate) base: Base,
}

impl PyScenario {
    pub(crate) fn scenario(&self) -> &Scenario {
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
    pub(crate) fn to_toml(&self, py: Python<'_>) -> PyResult<String> {
        guarded(|| self.scenario().resolved_toml().map_err(|e| scenario_error(py, &e)))
    }

    /// Every key that holds a value, with every default written out, as a dict of path ->
    /// unit (`"kg"`, `"1"` for a dimensionless one, `""` for one that is not a quantity), in
    /// the scenario file's order of tables: `sc.keys()["cart.mass_kg"] == "kg"`.
    fn keys<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        guarded(|| {
            let text = self.scenario().resolved_toml().map_err(|e| scenario_error(py, &e))?;
            let table: toml::Table = text.parse().map_err(|e| PyRuntimeError::new_err(format!("{e}")))?;
            let out = PyDict::new(py);
            for path in key_paths(&table) {
                out.set_item(&path, unit_of_key(&path).unwrap_or(""))?;
            }
            Ok(out)
        })
    }

    /// The reference of the key at `path` (as docs/scenarios.md gives it): a dict with
    /// `kind`, `unit`, `default`, `required`, `allowed` (a list), `description` and `example`.
    fn describe<'py>(&self, py: Python<'py>, path: &str) -> PyResult<Bound<'py, PyDict>> {
        let Some(f) = reference().field(path) else {
            return Err(PyKeyError::new_err(format!("{path}: no such key in the scenario reference")));
        };
        let out = PyDict::new(py);
        out.set_item("path", &f.path)?;
        out.set_item("kind", &f.kind)?;
        out.set_item("unit", f.unit.unwrap_or(""))?;
        out.set_item("default", &f.default)?;
        out.set_item("required", f.required)?;
        out.set_item("allowed", &f.allowed)?;
        out.set_item("description", &f.description)?;
        out.set_item("example", f.example.as_ref().map(|(v, _)| v.clone()))?;
        Ok(out)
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
pub(crate) fn load(py: Python<'_>, preset_or_path: &str, overrides: Vec<String>) -> PyResult<PyScenario> {
    guarded(|| {
        let s = Scenario::load(preset_or_path, &overrides).map_err(|e| scenario_error(py, &e))?;
        PyScenario::of(py, s)
    })
}

/// The built-in scenarios: `(name, one-line description)`.
#[pyfunction]
pub(crate) fn presets() -> Vec<(&'static str, &'static str)> {
    PRESETS.iter().map(|p| (p.name, p.summary)).collect()
}
