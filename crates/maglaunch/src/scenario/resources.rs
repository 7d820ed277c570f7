//! Files a scenario names, read once when it is loaded and kept beside its configuration
//! (never inside the serde types): today the field map of `levitation.field.map_file`, path
//! relative to the scenario file. The support model of `levitation_file` is merged into the
//! configuration's text instead (it is scenario data, not a resource).

use super::config::ScenarioConfig;
use crate::magnetics::field_map::FieldMap;
use std::path::Path;
use std::sync::Arc;

/// A file a scenario names that could not be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("cannot read field map {path}: {message}")]
pub struct ResourceError {
    pub path: String,
    pub message: String,
}

/// What a scenario's files hold, loaded.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Resources {
    /// The field map, if the scenario names one.
    pub field_map: Option<Arc<FieldMap>>,
}

impl Resources {
    /// Reads the files `cfg` names, relative to `base_dir` (the scenario file's directory).
    pub fn load(cfg: &ScenarioConfig, base_dir: Option<&Path>) -> Result<Self, ResourceError> {
        let Some(name) = &cfg.levitation.field.map_file else { return Ok(Self::default()) };
        let path = base_dir.unwrap_or(Path::new(".")).join(name);
        let shown = path.display().to_string();
        let map_err = |message: String| ResourceError { path: shown.clone(), message };
        let text = super::typing::read_limited(&path).map_err(map_err)?;
        let map = FieldMap::from_csv(&text, &shown).map_err(|e| map_err(e.to_string()))?;
        Ok(Self { field_map: Some(Arc::new(map)) })
    }
}
