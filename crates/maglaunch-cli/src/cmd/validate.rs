//! `maglaunch validate FILE`: parse, validate and build; print every problem; exit 2 if any.

use crate::Outcome;
use maglaunch::scenario::Scenario;

pub fn execute(scenario: &str, overrides: &[String]) -> anyhow::Result<Outcome> {
    let loaded = Scenario::load(scenario, overrides)?;
    drop(loaded.build()?);
    println!("{scenario}: valid (scenario `{}`)", loaded.name());
    Ok(Outcome::Ok)
}
