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
//! (the one error type, gathering theirs) <- this module and `overrides`; `units` (the
//! declared unit of every numeric field) and `typing` beside them. A model with a section of
//! its own carries its type, validation and build in its file (`models::registry`).

mod build;
pub mod config;
mod error;
mod overrides;
pub mod presets;
pub mod reference;
mod resources;
pub mod schema;
pub mod typing;
pub mod units;
mod validate;

pub use build::{table_inputs, BuildError};
pub use config::{FreeFlightConfig, ScenarioConfig};
pub use error::ScenarioError;
pub use overrides::{apply_override, apply_override_value, override_path};
pub(crate) use overrides::{array_index, parse_value};
pub use resources::{ResourceError, Resources};
pub use validate::{Problem, ValidationError};

use crate::launch::Simulation;
use serde::Deserialize;
use std::path::{Path, PathBuf};
use typing::Kind;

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
            return Err(ScenarioError::UnknownPreset {
                name: preset_or_path.to_owned(),
                suggestion: presets::closest(preset_or_path).map(str::to_owned),
            });
        }
        let text = typing::read_limited(path)
            .map_err(|message| ScenarioError::Read { path: preset_or_path.to_owned(), message })?;
        // Relative paths in the file (a field map, a support model) are the file's neighbours.
        Self::from_toml(&text, preset_or_path, overrides, path.parent())
    }

    /// Parses scenario TOML (once), merging an included support model and applying the
    /// overrides; relative paths resolve against `base_dir`; `origin` names the source.
    ///
    /// The overrides are applied to the scenario as resolved (every default written out), so
    /// that `--set` can change one key of a table or one element of an array the file leaves
    /// at its default; `--set levitation_file=...` is applied first, before the merge.
    pub fn from_toml(
        text: &str,
        origin: &str,
        overrides: &[String],
        base_dir: Option<&Path>,
    ) -> Result<Self, ScenarioError> {
        let parse_err = |message: String| ScenarioError::Parse { origin: origin.to_owned(), message };
        if let Some(line) = typing::too_deep(text) {
            let max = typing::MAX_NESTING;
            return Err(parse_err(format!("line {line}: arrays or tables nested more than {max} deep")));
        }
        let root = toml::de::DeTable::parse(text).map_err(|e| parse_err(located(text, &e)))?;
        let mut table = toml::Table::deserialize(toml::de::Deserializer::from(root))
            .map_err(|e| parse_err(located(text, &e)))?;
        let kind = if table.contains_key("free_flight") { Kind::FreeFlight } else { Kind::Launch };
        let (file_overrides, overrides_rest): (Vec<&String>, Vec<&String>) =
            overrides.iter().partition(|o| o.split('=').next().map(str::trim) == Some("levitation_file"));
        for assignment in file_overrides {
            apply_override(&mut table, assignment)?;
        }
        if table.contains_key("levitation_file") {
            merge_levitation_file(&mut table, base_dir)?;
        }
        let (mut config, mut resolved) =
            typing::typed(&toml::Value::Table(table), kind).map_err(parse_err)?;
        if !overrides_rest.is_empty() {
            for assignment in &overrides_rest {
                apply_override(&mut resolved, assignment)?;
            }
            let list: Vec<&str> = overrides_rest.iter().map(|s| s.as_str()).collect();
            (config, _) = typing::typed(&toml::Value::Table(resolved), kind).map_err(|message| {
                ScenarioError::Parse { origin: format!("{origin} with --set {}", list.join(" ")), message }
            })?;
        }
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

    /// Every problem of the scenario's fields at once (the quantities derived from them are
    /// checked by [`build`](Self::build), which `maglaunch validate` runs).
    pub fn validate(&self) -> Result<(), ValidationError> {
        match &self.config {
            Config::Launch(c) => c.validate(),
            Config::FreeFlight(c) => c.validate(),
        }
    }

    /// Validates, then builds the runtime simulation. What the build derives (the field
    /// model's support table over the rail's field, the mass properties of each body and of
    /// the assembly) is checked as it is built: a failure there is a validation problem
    /// naming the fields it comes from, like any other.
    pub fn build(&self) -> Result<Simulation, ScenarioError> {
        let invalid = |problems| ScenarioError::Invalid {
            origin: format!("`{}`", self.name().escape_debug()),
            problems,
        };
        self.validate().map_err(invalid)?;
        let built = match &self.config {
            Config::Launch(c) => build::simulation(c, &self.resources),
            Config::FreeFlight(c) => build::free_flight(c),
        };
        built.map_err(|e| invalid(ValidationError { problems: vec![self.derived_problem(e)] }))
    }

    /// A build failure as the problem of the fields it derives from.
    fn derived_problem(&self, e: BuildError) -> Problem {
        match e {
            BuildError::FieldModel(e) => {
                let map = self.launch().and_then(|c| c.levitation.field.map_file.clone());
                let (path, value) = match map {
                    Some(m) => ("levitation.field.map_file".to_owned(), format!("{m:?}")),
                    None => ("levitation.field".to_owned(), "the rail's field".to_owned()),
                };
                Problem { path, value, allowed: format!("a field source covering the support table: {e}") }
            }
            BuildError::Lqr(reason) => Problem {
                path: "stabiliser.law".to_owned(),
                value: "\"lqr\"".to_owned(),
                allowed: format!("a design that converges: {reason}"),
            },
            BuildError::MassProperties { body, reason } => Problem {
                path: match body {
                    "cart" => "cart.inertia_kg_m2",
                    "UAV" => "uav.inertia_kg_m2",
                    _ => "uav.mount.position",
                }
                .to_owned(),
                value: format!("the {body}'s mass properties ({reason})"),
                allowed: "those of a rigid body (positive definite inertia)".to_owned(),
            },
            BuildError::Overweight { mass, mass_kg, lift_n, weight_n, clearance_m, most_kg } => {
                let lift = if lift_n > 0.0 {
                    format!("lift at most {lift_n:.4} N together (at most {most_kg:.4} kg in all)")
                } else {
                    format!("lift nothing (their greatest force is {lift_n:.4} N)")
                };
                Problem {
                    path: mass.to_owned(),
                    value: mass_kg.to_string(),
                    allowed: format!(
                        "light enough to levitate: with the levitation as given, the four supports, centred, {lift} at gaps above track.contact_clearance_m = {clearance_m} m, against a weight of {weight_n:.4} N; lighten it, change the levitation, or set track.on_contact = \"penalty\" to let the cart rest on the rails"
                    ),
                }
            }
            BuildError::Section { section, message } => Problem {
                path: section.to_owned(),
                value: "the section as given".to_owned(),
                allowed: format!("a section its model can be built from: {message}"),
            },
        }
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
                // The model sections after the rest (a scenario without them reads as before).
                toml::to_string(&c).and_then(|text| {
                    let sections = toml::to_string(&c.model_sections)?;
                    Ok(if sections.is_empty() { text } else { format!("{text}\n{sections}") })
                })
            }
            Config::FreeFlight(c) => toml::to_string(c.as_ref()),
        };
        text.map_err(|e| ScenarioError::Parse { origin: self.origin.clone(), message: e.to_string() })
    }
}

/// A TOML error with its line and column in `text`.
fn located(text: &str, e: &toml::de::Error) -> String {
    let Some((line, column)) = line_and_column(text, e) else { return e.message().to_owned() };
    format!("line {line}, column {column}: {}", e.message())
}

/// Where in `text` (1-based line and column) a TOML error is, if it has a span.
fn line_and_column(text: &str, e: &toml::de::Error) -> Option<(usize, usize)> {
    let before = &text[..e.span()?.start.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    Some((line, column))
}

/// Merges the `[levitation]` table of the file that `levitation_file` names (e.g. the support
/// model `maglaunch fit levitation` writes) into the scenario's. A key both define is refused
/// (naming each), since which one the run used would otherwise be silent; `--set` is the way
/// to change one value of an included model.
fn merge_levitation_file(table: &mut toml::Table, base_dir: Option<&Path>) -> Result<(), ScenarioError> {
    let Some(toml::Value::String(name)) = table.get("levitation_file").cloned() else {
        let message = "must be a file path (a string)".into();
        return Err(ScenarioError::Include { path: "(not a string)".into(), message });
    };
    let path = base_dir.unwrap_or(Path::new(".")).join(&name);
    let shown = path.display().to_string();
    let text = typing::read_limited(&path)
        .map_err(|message| ScenarioError::Read { path: shown.clone(), message })?;
    // Describe, never quote: the file may be anything the user named (a system file).
    let not_model = |what: String| ScenarioError::Include {
        path: shown.clone(),
        message: format!("{what}; expected a support model with a [levitation] table"),
    };
    if typing::too_deep(&text).is_some() {
        return Err(not_model("nests arrays or tables too deep".into()));
    }
    let file: toml::Table = text.parse().map_err(|e: toml::de::Error| {
        let line = line_and_column(&text, &e).map_or(1, |(line, _)| line);
        not_model(format!("is not TOML (first fault on line {line})"))
    })?;
    let Some(toml::Value::Table(mut merged)) = file.get("levitation").cloned() else {
        return Err(not_model("has no [levitation] table".into()));
    };
    if let Some(toml::Value::Table(own)) = table.get("levitation") {
        let mut both = Vec::new();
        shared_keys(&merged, own, "levitation", &mut both);
        if !both.is_empty() {
            return Err(ScenarioError::Include {
                path: shown.clone(),
                message: format!(
                    "{} given both here and in the scenario: remove one (or change it with --set)",
                    both.join(", ")
                ),
            });
        }
        deep_merge(&mut merged, own);
    }
    table.insert("levitation".into(), toml::Value::Table(merged));
    Ok(())
}

/// The leaf paths `a` and `b` both hold.
fn shared_keys(a: &toml::Table, b: &toml::Table, path: &str, out: &mut Vec<String>) {
    for (k, bv) in b {
        match (a.get(k), bv) {
            (Some(toml::Value::Table(at)), toml::Value::Table(bt)) => {
                shared_keys(at, bt, &format!("{path}.{k}"), out)
            }
            (Some(_), _) => out.push(format!("{path}.{k}")),
            (None, _) => {}
        }
    }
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
