//! `maglaunch presets`: one line per built-in scenario.

use crate::Outcome;
use maglaunch::scenario::presets::PRESETS;

pub fn execute() -> anyhow::Result<Outcome> {
    let width = PRESETS.iter().map(|p| p.name.len()).max().unwrap_or(0);
    for p in PRESETS {
        println!("{:width$}  {}", p.name, p.summary);
    }
    Ok(Outcome::Ok)
}
