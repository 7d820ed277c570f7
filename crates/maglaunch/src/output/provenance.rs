//! Provenance of an output directory: `provenance.json` holds the program, its version and
//! commit, the command, the scenario's origin and overrides, the time (UTC) and the wall
//! time of the work; and, where a scenario was run, `scenario.toml` is written as resolved
//! (after `--set`, every default written out), so that `maglaunch run DIR/scenario.toml`
//! reproduces the directory's data byte for byte (`provenance.json` aside: its time and wall
//! time are those of the new run). Publication is `publish`, the time's text `utc`.

use super::utc::utc_now;
use serde::Serialize;

/// The commit the library was built from (see `build.rs`).
pub const COMMIT: &str = env!("MAGLAUNCH_COMMIT");

/// What produced an output directory.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Provenance {
    pub program: &'static str,
    pub version: &'static str,
    pub commit: &'static str,
    /// The subcommand and its main argument, e.g. `run paper-takeoff-calm`.
    pub command: String,
    /// Where the scenario came from (`preset NAME` or a path), if one was run.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub scenario_origin: Option<String>,
    pub overrides: Vec<String>,
    /// When the directory was written, UTC, ISO 8601.
    pub created_utc: String,
    /// Seconds of work (integration for a run, the whole command otherwise).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wall_s: Option<f64>,
}

impl Provenance {
    pub fn new(command: impl Into<String>) -> Self {
        Self {
            program: "maglaunch",
            version: env!("CARGO_PKG_VERSION"),
            commit: COMMIT,
            command: command.into(),
            scenario_origin: None,
            overrides: Vec::new(),
            created_utc: utc_now(),
            wall_s: None,
        }
    }

    /// The provenance of running a loaded scenario.
    pub fn of_scenario(command: impl Into<String>, scenario: &crate::scenario::Scenario) -> Self {
        Self {
            scenario_origin: Some(scenario.origin.clone()),
            overrides: scenario.overrides.clone(),
            ..Self::new(command)
        }
    }
}
