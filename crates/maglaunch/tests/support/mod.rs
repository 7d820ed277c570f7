//! Fixtures shared by the integration tests (`mod support;` in each test file that needs
//! them): one way to run a preset, and the scenario's own numbers instead of copies of them.
#![allow(dead_code)] // each test file uses a part

use maglaunch::launch::RunResult;
use maglaunch::scenario::Scenario;

/// The preset (or scenario file) with the `--set` style assignments `set`, loaded.
pub fn scenario(preset: &str, set: &[&str]) -> Scenario {
    let set = owned(set);
    Scenario::load(preset, &set).unwrap_or_else(|e| panic!("{preset} {set:?}: {e}"))
}

/// Scenario TOML `text` (its origin named `name`) with `set` applied, loaded.
pub fn scenario_text(text: &str, name: &str, set: &[&str]) -> Scenario {
    let set = owned(set);
    Scenario::from_toml(text, name, &set, None).unwrap_or_else(|e| panic!("{name} {set:?}: {e}"))
}

/// [`scenario_text`], built and run to its end.
pub fn run_text(text: &str, name: &str, set: &[&str]) -> RunResult {
    let s = scenario_text(text, name, set);
    s.build().unwrap_or_else(|e| panic!("{name}: {e}")).run().unwrap_or_else(|e| panic!("{name}: {e}"))
}

fn owned(set: &[&str]) -> Vec<String> {
    set.iter().map(|s| s.to_string()).collect()
}

/// The preset with `set` applied, built and run to its end.
pub fn run(preset: &str, set: &[&str]) -> RunResult {
    let s = scenario(preset, set);
    s.build().unwrap_or_else(|e| panic!("{preset}: {e}")).run().unwrap_or_else(|e| panic!("{preset}: {e}"))
}

/// The cart's mass as the preset gives it, kg (never a copy of the number).
pub fn cart_mass_kg(preset: &str) -> f64 {
    scenario(preset, &[]).launch().expect("a launch scenario").cart.mass_kg
}
