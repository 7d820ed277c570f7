//! A batch's inputs: scenario paths and the values each run gives them, applied to the
//! already parsed scenario (its configuration as a typed tree), never through TOML text.
//!
//! The base scenario is turned into a table once (every default written out); a run's
//! values are set in a copy of that table at their paths and the copy is typed again
//! (`toml::Value` -> `ScenarioConfig`, no text parse), so every run of a batch is validated and
//! built exactly as `maglaunch run --set PATH=VALUE` would be. The loaded resources (a field
//! map) are shared, and the support tables are cached by their geometry's content
//! (`scenario::build`), so a batch builds each distinct table once.
//!
//! A path must name a field of the scenario: its parent table must exist in the base
//! (a sweep over `uav.mass_kg` of a cart-only scenario is an error, not a silent new UAV),
//! and the leaf must be a field the configuration knows (checked once, before any run). A
//! model section (`[magnetic_drag]`) is always there, at its defaults where the scenario
//! leaves it out.

use crate::models::cart_models::ModelSections;
use crate::scenario::typing::{self, Kind};
use crate::scenario::{apply_override_value, Config, Scenario, ScenarioError};
use serde::Serialize;

/// One input of a batch: a scenario path (`cart.com.x_m`, `motor.thrust_profile.0.thrust_n`).
#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize)]
#[serde(transparent)]
pub struct ParamPath(String);

impl ParamPath {
    pub fn as_str(&self) -> &str {
        &self.0
    }

    fn keys(&self) -> Vec<&str> {
        self.0.split('.').collect()
    }
}

impl std::fmt::Display for ParamPath {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

/// The largest whole number a batch input may be: 2^53 - 1, the last one the runs table's
/// 64-bit float columns keep exactly (a seed beyond it would be recorded as another seed).
pub const MAX_EXACT_WHOLE: i64 = (1 << 53) - 1;

/// A value one run gives one input: a number (grids, dispersions) or any scenario value
/// (a choice from a list: a string, a boolean, a number).
#[derive(Debug, Clone, PartialEq)]
pub enum ParamValue {
    Number(f64),
    Other(toml::Value),
}

impl ParamValue {
    fn to_toml(&self) -> toml::Value {
        match self {
            ParamValue::Number(x) => toml::Value::Float(*x),
            ParamValue::Other(v) => v.clone(),
        }
    }

    /// A value as a user writes it (a list cell, a `--case` value): a number, else as `--set`
    /// reads it (any TOML value, or a bare string).
    pub fn parse(text: &str) -> Self {
        match text.trim().parse::<f64>() {
            Ok(x) => ParamValue::Number(x),
            Err(_) => ParamValue::Other(crate::scenario::parse_value(text.trim())),
        }
    }

    /// The number, if the value is one (integers included).
    pub fn as_f64(&self) -> Option<f64> {
        match self {
            ParamValue::Number(x) => Some(*x),
            ParamValue::Other(toml::Value::Integer(i)) => Some(*i as f64),
            ParamValue::Other(toml::Value::Float(x)) => Some(*x),
            ParamValue::Other(_) => None,
        }
    }

    /// The whole number, if the value is a TOML integer (a seed, a count).
    pub fn as_i64(&self) -> Option<i64> {
        match self {
            ParamValue::Other(toml::Value::Integer(i)) => Some(*i),
            _ => None,
        }
    }

    /// The value as a table cell's text (strings without quotes).
    pub fn to_text(&self) -> String {
        match self {
            ParamValue::Number(x) => x.to_string(),
            ParamValue::Other(toml::Value::String(s)) => s.clone(),
            ParamValue::Other(v) => v.to_string(),
        }
    }
}

/// The base of a batch: the scenario as a typed tree, and what it was loaded with.
#[derive(Debug, Clone)]
pub struct Base {
    scenario: Scenario,
    table: toml::Table,
}

/// Paths that name files the scenario loaded at load time: a batch cannot vary them.
const LOAD_TIME_PATHS: [&str; 2] = ["levitation_file", "levitation.field.map_file"];

impl Base {
    pub fn new(scenario: Scenario) -> Result<Self, ScenarioError> {
        let parse_error = |message| ScenarioError::Parse { origin: scenario.origin.clone(), message };
        let mut table = typing::resolved_table(&scenario.config).map_err(parse_error)?;
        if Kind::of(&scenario.config) == Kind::Launch {
            // Every model section is a field of a launch, at its defaults where left out: its
            // paths can be swept with no prior `--set`.
            for (name, defaults) in ModelSections::defaults_toml().map_err(parse_error)? {
                table.entry(name).or_insert(defaults);
            }
        }
        Ok(Self { scenario, table })
    }

    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// The scenario as the typed tree every run starts from (overrides applied, defaults
    /// written out, every model section present).
    pub fn table(&self) -> &toml::Table {
        &self.table
    }

    /// Checks that `path` names a field of this scenario (see the module docs).
    pub fn path(&self, path: &str) -> Result<ParamPath, ScenarioError> {
        let bad = |reason: String| ScenarioError::Override { assignment: path.to_owned(), reason };
        let p = ParamPath(path.trim().to_owned());
        if LOAD_TIME_PATHS.iter().any(|l| p.0 == *l || p.0.starts_with(&format!("{l}."))) {
            return Err(bad("names a file read at load time; a batch cannot vary it".into()));
        }
        let keys = p.keys();
        let numbers = keys.iter().filter(|k| k.parse::<usize>().is_ok());
        if let Some(reason) = numbers.map(|k| crate::scenario::array_index(k)).find_map(Result::err) {
            return Err(bad(reason));
        }
        let parent = keys.split_last().map_or(&[][..], |(_, parent)| parent);
        if !parent.is_empty() {
            if let Err(missing) = self.lookup(parent) {
                let at = keys[..=missing].join(".");
                return Err(bad(format!("the scenario has no `{at}` (set it in the scenario first)")));
            }
        }
        // The leaf: a field the configuration knows (set to its own value, or a number).
        let probe = self.value_at(&p).unwrap_or(toml::Value::Float(0.0));
        self.config_with(&[(&p, probe)]).map_err(|e| bad(e.to_string()))?;
        Ok(p)
    }

    /// Whether the field at `path` (already checked by [`path`](Self::path)) takes `value`:
    /// the configuration types with it.
    pub fn accepts(&self, path: &ParamPath, value: &ParamValue) -> bool {
        self.config_with(&[(path, value.to_toml())]).is_ok()
    }

    /// The paths the base's `--set` overrides name, in order.
    pub fn set_paths(&self) -> Vec<&str> {
        self.scenario.overrides.iter().map(|o| crate::scenario::override_path(o)).collect()
    }

    /// The base's value at `path`, if it has one.
    pub fn value_at(&self, path: &ParamPath) -> Option<toml::Value> {
        self.lookup(&path.keys()).ok().cloned()
    }

    /// The base table's node at `keys`; on a miss, the index of the first key that is not
    /// there (0 for no keys). A key indexes a table, a number an array (in its one spelling,
    /// as `--set` takes it).
    fn lookup(&self, keys: &[&str]) -> Result<&toml::Value, usize> {
        let (first, rest) = keys.split_first().ok_or(0usize)?;
        let mut node = self.table.get(*first).ok_or(0usize)?;
        for (i, key) in rest.iter().enumerate() {
            let child = match node {
                toml::Value::Table(t) => t.get(*key),
                toml::Value::Array(a) => crate::scenario::array_index(key).ok().and_then(|k| a.get(k)),
                _ => None,
            };
            node = child.ok_or(i + 1)?;
        }
        Ok(node)
    }

    /// The base's number at `path` (integers included), if it is one.
    pub fn number_at(&self, path: &ParamPath) -> Option<f64> {
        match self.value_at(path)? {
            toml::Value::Float(x) => Some(x),
            toml::Value::Integer(i) => Some(i as f64),
            _ => None,
        }
    }

    /// The scenario with `values` set (not yet validated: [`Scenario::build`] does that).
    pub fn with(&self, values: &[(ParamPath, ParamValue)]) -> Result<Scenario, ScenarioError> {
        let typed: Vec<(&ParamPath, toml::Value)> = values.iter().map(|(p, v)| (p, v.to_toml())).collect();
        let config = self.config_with(&typed)?;
        let overrides = values.iter().map(|(p, v)| format!("{p}={}", v.to_text())).collect();
        Ok(Scenario { config, overrides, ..self.scenario.clone() })
    }

    fn config_with(&self, values: &[(&ParamPath, toml::Value)]) -> Result<Config, ScenarioError> {
        let mut table = self.table.clone();
        for (path, value) in values {
            apply_override_value(&mut table, path.as_str(), value.clone())?;
        }
        let kind = Kind::of(&self.scenario.config);
        typing::typed_fields(&toml::Value::Table(table), kind)
            .map_err(|message| ScenarioError::Parse { origin: self.scenario.origin.clone(), message })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn base(preset: &str) -> Base {
        Base::new(Scenario::load(preset, &[]).unwrap()).unwrap()
    }

    #[test]
    fn regress_values_by_path_equal_the_same_overrides() {
        let b = base("paper-takeoff-calm");
        let (com, thrust) =
            (b.path("cart.com.x_m").unwrap(), b.path("motor.thrust_profile.0.thrust_n").unwrap());
        let by_path =
            b.with(&[(com, ParamValue::Number(0.004)), (thrust, ParamValue::Number(47.5))]).unwrap();
        let by_text = Scenario::load(
            "paper-takeoff-calm",
            &["cart.com.x_m=0.004".into(), "motor.thrust_profile.0.thrust_n=47.5".into()],
        )
        .unwrap();
        assert_eq!(by_path.config, by_text.config);
        assert_eq!(by_path.build().unwrap(), by_text.build().unwrap());
        // The values arrived (equal because both changed, not because neither did).
        let cfg = by_path.launch().unwrap();
        assert_eq!((cfg.cart.com.x_m, cfg.motor.thrust_profile[0].thrust_n), (0.004, 47.5));
        assert_ne!(by_path.config, b.scenario().config);
    }

    #[test]
    fn analytic_unknown_and_absent_paths_are_refused_before_any_run() {
        let cart_only = base("paper-longitudinal");
        let err = cart_only.path("uav.mass_kg").unwrap_err().to_string();
        assert!(err.contains("no `uav`"), "{err}");
        let err = cart_only.path("cart.mass_kgg").unwrap_err().to_string();
        assert!(err.contains("mass_kgg"), "{err}");
        let err = cart_only.path("levitation.field.map_file").unwrap_err().to_string();
        assert!(err.contains("read at load time"), "{err}");
        let err = cart_only.path("motor.thrust_profile.5.thrust_n").unwrap_err().to_string();
        assert!(err.contains("no `motor.thrust_profile.5`"), "{err}");
        // An optional field the base leaves out is still a field.
        assert!(base("paper-takeoff-calm").path("uav.separation.airspeed_m_s").is_ok());
        assert_eq!(cart_only.number_at(&cart_only.path("cart.mass_kg").unwrap()), Some(1.408));
    }
}
