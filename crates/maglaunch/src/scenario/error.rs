//! Why a scenario could not be loaded or built: the one error type of the scenario layer,
//! above the layers whose errors it gathers (`validate`, `resources`, `build`).

use super::build::BuildError;
use super::resources::ResourceError;
use super::validate::ValidationError;

/// Why a scenario could not be loaded or built.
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
    #[error(transparent)]
    Resource(#[from] ResourceError),
    #[error(transparent)]
    Build(#[from] BuildError),
}
