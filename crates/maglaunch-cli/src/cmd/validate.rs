//! `maglaunch validate FILE`: parse and validate; print every problem; exit 2 if any.

use crate::Outcome;
use maglaunch::scenario::ScenarioConfig;

pub fn execute(scenario: &str, overrides: &[String]) -> anyhow::Result<Outcome> {
    let cfg = ScenarioConfig::load(scenario, overrides)?;
    cfg.build()?;
    println!("{scenario}: valid (scenario `{}`)", cfg.name);
    Ok(Outcome::Ok)
}
