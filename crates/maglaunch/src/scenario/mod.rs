//! Scenario files: TOML types (`config`), validation that reports every problem at once
//! (`validate`), `--set` overrides (`overrides`), building into a runtime [`Simulation`]
//! (`build`), and the built-in presets (`presets`).
//!
//! Load -> override -> validate -> build: building does no I/O and cannot fail on a
//! validated config.

mod build;
pub mod config;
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
        if overrides.is_empty() {
            return toml::from_str(text).map_err(parse_err);
        }
        let mut table: toml::Table = text.parse().map_err(parse_err)?;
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
        Self::from_toml(&text, preset_or_path, overrides)
    }

    /// Validates, then builds the runtime simulation.
    pub fn build(&self) -> Result<Simulation, ScenarioError> {
        self.validate()
            .map_err(|problems| ScenarioError::Invalid { origin: format!("`{}`", self.name), problems })?;
        Ok(build::simulation(self)?)
    }
}

/// Load, override, validate and build in one call.
pub fn load_simulation(preset_or_path: &str, overrides: &[String]) -> Result<Simulation, ScenarioError> {
    ScenarioConfig::load(preset_or_path, overrides)?.build()
}
