//! `maglaunch validate FILE`: parse, validate and build; print every problem; exit 2 if any.

use crate::Outcome;
use maglaunch::scenario::Scenario;

/// `maglaunch validate`'s arguments.
#[derive(clap::Args)]
pub struct Args {
    pub scenario: String,
    #[arg(long = "set", value_name = "PATH=VALUE")]
    pub overrides: Vec<String>,
}

pub fn execute(a: &Args) -> anyhow::Result<Outcome> {
    let scenario = &a.scenario;
    let loaded = Scenario::load(scenario, &a.overrides)?;
    drop(loaded.build()?);
    println!("{scenario}: valid (scenario `{}`)", loaded.name());
    Ok(Outcome::Ok)
}
