//! Why a scenario could not be loaded or built: the one error type of the scenario layer,
//! above the layers whose errors it gathers (`validate`, `resources`, `build`).

use super::build::BuildError;
use super::resources::ResourceError;
use super::validate::ValidationError;

/// Why a scenario could not be loaded or built.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    #[error("cannot read {path}: {message}")]
    Read { path: String, message: String },
    #[error("scenario {origin} is not valid TOML for a scenario: {message}")]
    Parse { origin: String, message: String },
    #[error("levitation_file {path}: {message}")]
    Include { path: String, message: String },
    #[error("bad override `{}`: {reason}", shortened(assignment))]
    Override { assignment: String, reason: String },
    /// A batch's inputs (a `--grid`, a `--list` file, their combination) that cannot be run.
    #[error("{what}: {reason}")]
    Batch { what: String, reason: String },
    #[error(
        "no preset or file `{name}`{}; `maglaunch presets` lists the presets",
        suggestion.as_ref().map_or(String::new(), |s| format!(" (did you mean `{s}`?)"))
    )]
    UnknownPreset { name: String, suggestion: Option<String> },
    #[error("scenario {origin} has {} problem(s):\n{problems}", problems.problems.len())]
    Invalid { origin: String, problems: ValidationError },
    #[error(transparent)]
    Resource(#[from] ResourceError),
    #[error(transparent)]
    Build(#[from] BuildError),
}

/// `text` as a message quotes it: whole up to 100 characters, else its start and its length.
fn shortened(text: &str) -> String {
    const MAX: usize = 100;
    match text.char_indices().nth(MAX) {
        None => text.to_owned(),
        Some((at, _)) => format!("{}... ({} characters)", &text[..at], text.chars().count()),
    }
}
