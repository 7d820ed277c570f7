//! Scenarios: the one load -> validate -> build path of every run kind.
//!
//! - `config`: the TOML types (serde only, no loaded data), for a launch (cart, and possibly a
//!   UAV on it) and for a free flight (a `[free_flight]` table);
//! - `resources`: the files a scenario names (a field map), read once at load time, kept beside
//!   the configuration;
//! - `validate`: every problem at once, each with its field, value and allowed range;
//! - `build`: a validated configuration and its resources -> the runtime [`Simulation`];
//! - `overrides` (`--set`), `presets` (the built-in scenarios).
//!
//! [`Scenario::load`] reads the file (or preset) once and parses it once, merging an included
//! support model (`levitation_file`) and applying the overrides before the text is typed.
//! The layers import downward only: `config` <- `validate`, `resources` <- `build` <- `error`
//! (the one error type, gathering theirs) <- this module and `overrides`.

mod build;
pub mod config;
mod error;
mod overrides;
pub mod presets;
mod resources;
mod validate;

pub use build::{table_inputs, BuildError};
pub use config::{FreeFlightConfig, ScenarioConfig};
pub use error::ScenarioError;
pub(crate) use overrides::parse_value;
pub use overrides::{apply_override, apply_override_value};
pub use resources::{ResourceError, Resources};
pub use validate::{Problem, ValidationError};

use crate::launch::Simulation;
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// A scenario's configuration, of either kind.
#[derive(Debug, Clone, PartialEq)]
pub enum Config {
    /// A launch: the cart, and possibly a UAV on it (a takeoff).
    Launch(Box<ScenarioConfig>),
    /// The UAV alone.
    FreeFlight(Box<FreeFlightConfig>),
}

/// A loaded scenario: its configuration, the resources its files hold, and where it came from.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    pub config: Config,
    pub resources: Resources,
    /// `preset NAME` or the file's path, for messages and the provenance.
    pub origin: String,
    /// The `--set` overrides applied, in order.
    pub overrides: Vec<String>,
    /// The directory relative paths of the file were resolved against.
    pub base_dir: Option<PathBuf>,
}

impl Scenario {
    /// Loads a preset by name or a file by path, applying `path=value` overrides.
    pub fn load(preset_or_path: &str, overrides: &[String]) -> Result<Self, ScenarioError> {
        if let Some(p) = presets::find(preset_or_path) {
            return Self::from_toml(p.toml, &format!("preset {}", p.name), overrides, None);
        }
        let path = Path::new(preset_or_path);
        if !path.exists() && !preset_or_path.contains(['/', '.']) {
            return Err(ScenarioError::UnknownPreset(preset_or_path.to_owned()));
        }
        let text = std::fs::read_to_string(path)
            .map_err(|source| ScenarioError::Read { path: preset_or_path.to_owned(), source })?;
        // Relative paths in the file (a field map, a support model) are the file's neighbours.
        Self::from_toml(&text, preset_or_path, overrides, path.parent())
    }

    /// Parses scenario TOML (once), merging an included support model and applying the
    /// overrides; relative paths resolve against `base_dir`; `origin` names the source.
    pub fn from_toml(
        text: &str,
        origin: &str,
        overrides: &[String],
        base_dir: Option<&Path>,
    ) -> Result<Self, ScenarioError> {
        let parse_err = |message: String| ScenarioError::Parse { origin: origin.to_owned(), message };
        // The one parse: spans kept, so that errors point at the user's own lines.
        let root = toml::de::DeTable::parse(text).map_err(|e| parse_err(located(text, &e)))?;
        let has = |key: &str| root.get_ref().iter().any(|(k, _)| k.get_ref().as_ref() == key);
        let free_flight = has("free_flight");
        let config = if overrides.is_empty() && !has("levitation_file") {
            let de = || toml::de::Deserializer::from(root.clone());
            let located_err = |e: toml::de::Error| parse_err(located(text, &e));
            if free_flight {
                Config::FreeFlight(Box::new(FreeFlightConfig::deserialize(de()).map_err(located_err)?))
            } else {
                Config::Launch(Box::new(ScenarioConfig::deserialize(de()).map_err(located_err)?))
            }
        } else {
            let mut table = toml::Table::deserialize(toml::de::Deserializer::from(root))
                .map_err(|e| parse_err(located(text, &e)))?;
            if table.contains_key("levitation_file") {
                merge_levitation_file(&mut table, base_dir)?;
            }
            for assignment in overrides {
                apply_override(&mut table, assignment)?;
            }
            let value = toml::Value::Table(table);
            let typed_err = |e: toml::de::Error| parse_err(e.message().to_owned());
            if free_flight {
                Config::FreeFlight(Box::new(value.try_into().map_err(typed_err)?))
            } else {
                Config::Launch(Box::new(value.try_into().map_err(typed_err)?))
            }
        };
        let resources = match &config {
            Config::Launch(c) => Resources::load(c, base_dir)?,
            Config::FreeFlight(_) => Resources::default(),
        };
        Ok(Self {
            config,
            resources,
            origin: origin.to_owned(),
            overrides: overrides.to_vec(),
            base_dir: base_dir.map(Path::to_path_buf),
        })
    }

    pub fn name(&self) -> &str {
        match &self.config {
            Config::Launch(c) => &c.name,
            Config::FreeFlight(c) => &c.name,
        }
    }

    /// The launch configuration, if this is a launch.
    pub fn launch(&self) -> Option<&ScenarioConfig> {
        match &self.config {
            Config::Launch(c) => Some(c),
            Config::FreeFlight(_) => None,
        }
    }

    /// The launch configuration to change in place (typed, no text round trip), if a launch.
    pub fn launch_mut(&mut self) -> Option<&mut ScenarioConfig> {
        match &mut self.config {
            Config::Launch(c) => Some(c),
            Config::FreeFlight(_) => None,
        }
    }

    /// Every problem of the scenario at once.
    pub fn validate(&self) -> Result<(), ValidationError> {
        match &self.config {
            Config::Launch(c) => c.validate(),
            Config::FreeFlight(c) => c.validate(),
        }
    }

    /// Validates, then builds the runtime simulation.
    pub fn build(&self) -> Result<Simulation, ScenarioError> {
        self.validate()
            .map_err(|problems| ScenarioError::Invalid { origin: format!("`{}`", self.name()), problems })?;
        Ok(match &self.config {
            Config::Launch(c) => build::simulation(c, &self.resources)?,
            Config::FreeFlight(c) => build::free_flight(c)?,
        })
    }

    /// The scenario as resolved: overrides applied, every default written out, an included
    /// support model merged in and file paths made absolute, so that loading this text runs
    /// the same simulation from anywhere.
    pub fn resolved_toml(&self) -> Result<String, ScenarioError> {
        let text = match &self.config {
            Config::Launch(c) => {
                let mut c = c.as_ref().clone();
                c.levitation_file = None;
                if let Some(map) = &c.levitation.field.map_file {
                    let path = self.base_dir.as_deref().unwrap_or(Path::new(".")).join(map);
                    let abs = std::fs::canonicalize(&path).unwrap_or(path);
                    c.levitation.field.map_file = Some(abs.display().to_string());
                }
                toml::to_string(&c)
            }
            Config::FreeFlight(c) => toml::to_string(c.as_ref()),
        };
        text.map_err(|e| ScenarioError::Parse { origin: self.origin.clone(), message: e.to_string() })
    }
}

/// A TOML error with its line and column in `text`.
fn located(text: &str, e: &toml::de::Error) -> String {
    let Some(span) = e.span() else { return e.message().to_owned() };
    let before = &text[..span.start.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    format!("line {line}, column {column}: {}", e.message())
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

/// The field model's support table for a launch scenario's rail and support geometry (built
/// or taken from the cache), whatever levitation model the scenario runs.
pub fn support_table_of(
    cfg: &ScenarioConfig,
    resources: &Resources,
) -> Result<std::sync::Arc<crate::magnetics::support_table::SupportFieldTable>, ScenarioError> {
    build::support_table(&cfg.levitation.field, resources).map_err(|e| BuildError::FieldModel(e).into())
}

/// Load, override, validate and build in one call.
pub fn load_simulation(preset_or_path: &str, overrides: &[String]) -> Result<Simulation, ScenarioError> {
    Scenario::load(preset_or_path, overrides)?.build()
}
