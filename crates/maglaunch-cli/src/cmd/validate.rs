//! `maglaunch validate FILE`: parse and validate; print every problem; exit 2 if any.

use crate::Outcome;
use maglaunch::scenario::AnyScenario;

pub fn execute(scenario: &str, overrides: &[String]) -> anyhow::Result<Outcome> {
    let cfg = AnyScenario::load(scenario, overrides)?;
    match &cfg {
        AnyScenario::Launch(c) => drop(c.build()?),
        AnyScenario::FreeFlight(c) => drop(c.build()?),
    }
    println!("{scenario}: valid (scenario `{}`)", cfg.name());
    Ok(Outcome::Ok)
}
