//! Scenario files: TOML types (`config`), validation that reports every problem at once
//! (`validate`), `--set` overrides (`overrides`), building into a runtime [`Simulation`]
//! (`build`), and the built-in presets (`presets`).
//!
//! Load -> override -> validate -> build. Loading does the I/O (the file, a field map, an
//! included support model); building does none, and fails on a validated config only where
//! the field model's table cannot be made from the given map.

mod build;
pub mod config;
pub mod free_flight;
mod overrides;
pub mod presets;
mod validate;

pub use config::ScenarioConfig;
pub use overrides::apply_override;
pub use validate::{Problem, ValidationError};

use crate::launch::Simulation;
use crate::magnetics::field_map::FieldMap;
use std::path::Path;

/// Why a scenario could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    #[error("cannot read scenario file {path}: {source}")]
    Read { path: String, source: std::io::Error },
    #[error("scenario {origin} is not valid TOML for a scenario: {message}")]
    Parse { origin: String, message: String },
    #[error("bad override `{assignment}`: {reason}")]
    Override { assignment: String, reason: String },
    #[error("unknown preset `{0}` (see `maglaunch presets`)")]
    UnknownPreset(String),
    #[error("scenario {origin} has {} problem(s):\n{problems}", problems.problems.len())]
    Invalid { origin: String, problems: ValidationError },
    #[error("cannot read field map {path}: {message}")]
    FieldMap { path: String, message: String },
    #[error("the field model cannot be built: {0}")]
    FieldModel(#[from] crate::magnetics::support_table::TableError),
}

impl ScenarioConfig {
    /// Parses scenario TOML, applying `key.path=value` overrides first; `origin` names the
    /// source in messages.
    pub fn from_toml(text: &str, origin: &str, overrides: &[String]) -> Result<Self, ScenarioError> {
        Self::from_toml_in(text, origin, overrides, None)
    }

    /// As [`from_toml`](Self::from_toml), resolving relative paths against `base_dir`.
    pub fn from_toml_in(
        text: &str,
        origin: &str,
        overrides: &[String],
        base_dir: Option<std::path::PathBuf>,
    ) -> Result<Self, ScenarioError> {
        let with_base = |mut cfg: Self| -> Result<Self, ScenarioError> {
            cfg.base_dir = base_dir.clone();
            cfg.load_resources()?;
            Ok(cfg)
        };
        let parse_err =
            |e: toml::de::Error| ScenarioError::Parse { origin: origin.to_owned(), message: e.to_string() };
        let mut table: toml::Table = text.parse().map_err(parse_err)?;
        let includes = table.contains_key("levitation_file");
        if overrides.is_empty() && !includes {
            // Straight from the text, so that errors point at the user's own lines.
            return with_base(toml::from_str(text).map_err(parse_err)?);
        }
        if includes {
            merge_levitation_file(&mut table, base_dir.as_deref())?;
        }
        for assignment in overrides {
            apply_override(&mut table, assignment)?;
        }
        let edited = toml::to_string(&table)
            .map_err(|e| ScenarioError::Parse { origin: origin.to_owned(), message: e.to_string() })?;
        with_base(toml::from_str(&edited).map_err(parse_err)?)
    }

    /// Reads the files the scenario names (a field map), relative to `base_dir`.
    fn load_resources(&mut self) -> Result<(), ScenarioError> {
        let Some(name) = self.levitation.field.map_file.clone() else { return Ok(()) };
        let path = self.base_dir.as_deref().unwrap_or(Path::new(".")).join(&name);
        let shown = path.display().to_string();
        let text = std::fs::read_to_string(&path)
            .map_err(|e| ScenarioError::FieldMap { path: shown.clone(), message: e.to_string() })?;
        let map = FieldMap::from_csv(&text, &shown)
            .map_err(|e| ScenarioError::FieldMap { path: shown.clone(), message: e.to_string() })?;
        self.levitation.field.loaded_map = Some(std::sync::Arc::new(map));
        Ok(())
    }

    /// Loads a preset by name or a file by path.
    pub fn load(preset_or_path: &str, overrides: &[String]) -> Result<Self, ScenarioError> {
        if let Some(p) = presets::find(preset_or_path) {
            return Self::from_toml(p.toml, &format!("preset {}", p.name), overrides);
        }
        let path = Path::new(preset_or_path);
        if !path.exists() && !preset_or_path.contains(['/', '.']) {
            return Err(ScenarioError::UnknownPreset(preset_or_path.to_owned()));
        }
        let text = std::fs::read_to_string(path)
            .map_err(|source| ScenarioError::Read { path: preset_or_path.to_owned(), source })?;
        // Relative paths in the file (a field map, a support model) are the file's neighbours.
        Self::from_toml_in(&text, preset_or_path, overrides, path.parent().map(Path::to_path_buf))
    }

    /// Validates, then builds the runtime simulation.
    pub fn build(&self) -> Result<Simulation, ScenarioError> {
        self.validate()
            .map_err(|problems| ScenarioError::Invalid { origin: format!("`{}`", self.name), problems })?;
        Ok(build::simulation(self)?)
    }
}

/// Merges the `[levitation]` table of the file that `levitation_file` names (e.g. the support
/// model `maglaunch fit levitation` writes) under the scenario's own `[levitation]` keys,
/// which take precedence.
fn merge_levitation_file(table: &mut toml::Table, base_dir: Option<&Path>) -> Result<(), ScenarioError> {
    let Some(toml::Value::String(name)) = table.get("levitation_file").cloned() else {
        return Err(ScenarioError::Parse {
            origin: "levitation_file".into(),
            message: "must be a file path".into(),
        });
    };
    let path = base_dir.unwrap_or(Path::new(".")).join(&name);
    let shown = path.display().to_string();
    let text = std::fs::read_to_string(&path)
        .map_err(|source| ScenarioError::Read { path: shown.clone(), source })?;
    let parse_err =
        |e: toml::de::Error| ScenarioError::Parse { origin: shown.clone(), message: e.to_string() };
    let file: toml::Table = text.parse().map_err(parse_err)?;
    let Some(toml::Value::Table(mut merged)) = file.get("levitation").cloned() else {
        return Err(ScenarioError::Parse { origin: shown, message: "has no [levitation] table".into() });
    };
    if let Some(toml::Value::Table(own)) = table.get("levitation") {
        deep_merge(&mut merged, own);
    }
    table.insert("levitation".into(), toml::Value::Table(merged));
    Ok(())
}

/// `over`'s keys replace `base`'s, recursing into tables.
fn deep_merge(base: &mut toml::Table, over: &toml::Table) {
    for (k, v) in over {
        match (base.get_mut(k), v) {
            (Some(toml::Value::Table(b)), toml::Value::Table(o)) => deep_merge(b, o),
            _ => {
                base.insert(k.clone(), v.clone());
            }
        }
    }
}

/// The field model's support table for a scenario's rail and support geometry (built or taken
/// from the cache), whatever levitation model the scenario runs.
pub fn support_table_of(
    cfg: &ScenarioConfig,
) -> Result<std::sync::Arc<crate::magnetics::support_table::SupportFieldTable>, ScenarioError> {
    Ok(build::support_table(&cfg.levitation.field)?)
}

/// A scenario of either kind: a launch (cart, and possibly a UAV on it) or a free flight.
#[derive(Debug, Clone, PartialEq)]
pub enum AnyScenario {
    Launch(Box<ScenarioConfig>),
    FreeFlight(Box<free_flight::FreeFlightConfig>),
}

impl AnyScenario {
    /// Loads a preset or file; a `[free_flight]` table makes it a free flight.
    pub fn load(preset_or_path: &str, overrides: &[String]) -> Result<Self, ScenarioError> {
        let text = match presets::find(preset_or_path) {
            Some(p) => p.toml.to_owned(),
            None if Path::new(preset_or_path).exists() => std::fs::read_to_string(preset_or_path)
                .map_err(|source| ScenarioError::Read { path: preset_or_path.to_owned(), source })?,
            None => {
                return ScenarioConfig::load(preset_or_path, overrides)
                    .map(|c| AnyScenario::Launch(Box::new(c)))
            }
        };
        let parse_err = |e: toml::de::Error| ScenarioError::Parse {
            origin: preset_or_path.to_owned(),
            message: e.to_string(),
        };
        let mut table: toml::Table = text.parse().map_err(parse_err)?;
        if !table.contains_key("free_flight") {
            return ScenarioConfig::load(preset_or_path, overrides).map(|c| AnyScenario::Launch(Box::new(c)));
        }
        for assignment in overrides {
            apply_override(&mut table, assignment)?;
        }
        let edited = toml::to_string(&table).map_err(|e| ScenarioError::Parse {
            origin: preset_or_path.to_owned(),
            message: e.to_string(),
        })?;
        let cfg = if overrides.is_empty() { toml::from_str(&text) } else { toml::from_str(&edited) }
            .map_err(parse_err)?;
        Ok(AnyScenario::FreeFlight(Box::new(cfg)))
    }

    pub fn name(&self) -> &str {
        match self {
            AnyScenario::Launch(c) => &c.name,
            AnyScenario::FreeFlight(c) => &c.name,
        }
    }
}

/// Load, override, validate and build in one call.
pub fn load_simulation(preset_or_path: &str, overrides: &[String]) -> Result<Simulation, ScenarioError> {
    ScenarioConfig::load(preset_or_path, overrides)?.build()
}
