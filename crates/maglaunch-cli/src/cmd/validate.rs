//! `maglaunch validate FILE`: parse, validate and build, then check its batch tables
//! (`[montecarlo]`, `[sweep]`, `[envelope]`) as the commands that read them would; print every
//! problem; exit 2 if any.

use crate::Outcome;
use maglaunch::scenario::Scenario;

/// `maglaunch validate`'s arguments.
#[derive(clap::Args)]
pub struct Args {
    /// Preset name (see `maglaunch presets`) or path to a scenario TOML file.
    pub scenario: String,
    /// Override a scenario field first, e.g. --set cart.mass_kg=1.5 (repeatable).
    #[arg(long = "set", value_name = "PATH=VALUE")]
    pub overrides: Vec<String>,
}

pub fn execute(a: &Args) -> anyhow::Result<Outcome> {
    let scenario = &a.scenario;
    let loaded = Scenario::load(scenario, &a.overrides)?;
    drop(loaded.build()?);
    let problems = maglaunch::batch::table_problems(&maglaunch::batch::Base::new(loaded.clone())?);
    if !problems.is_empty() {
        anyhow::bail!("{scenario}: the batch tables are not valid:\n  {}", problems.join("\n  "));
    }
    println!("{scenario}: valid (scenario `{}`)", loaded.name());
    Ok(Outcome::Ok)
}
