//! Units of the batch tables: every input column carries its field's declared unit
//! (`scenario::units`), every metric its own, and no column a unit guessed from its name.
//!
//! What makes these fail: a numeric scenario field added without a declared unit (the first
//! test walks every preset's resolved scenario), a unit lost on the way to the Parquet file
//! (the second reads the file back), or a suffix rule coming back (`stiffness_n_m` is N/m; a
//! suffix rule reads "N m").

use maglaunch::batch::sweep::{Grid, Sweep};
use maglaunch::batch::{self, Base, BatchOptions, Progress, Table, METRICS};
use maglaunch::scenario::config::ModelSections;
use maglaunch::scenario::presets::PRESETS;
use maglaunch::scenario::units::unit_of;
use maglaunch::scenario::Scenario;

/// Every numeric leaf of `value` as a batch path (array elements by index).
fn numeric_paths(value: &toml::Value, at: &str, out: &mut Vec<String>) {
    let join = |k: &str| if at.is_empty() { k.to_owned() } else { format!("{at}.{k}") };
    match value {
        toml::Value::Table(t) => t.iter().for_each(|(k, v)| numeric_paths(v, &join(k), out)),
        toml::Value::Array(a) => {
            a.iter().enumerate().for_each(|(i, v)| numeric_paths(v, &join(&i.to_string()), out))
        }
        toml::Value::Integer(_) | toml::Value::Float(_) => out.push(at.to_owned()),
        _ => {}
    }
}

#[test]
fn analytic_every_numeric_field_of_every_preset_has_a_declared_unit() {
    let mut undeclared = Vec::new();
    let mut seen = 0;
    for preset in PRESETS {
        let text = Scenario::load(preset.name, &[]).unwrap().resolved_toml().unwrap();
        let mut paths = Vec::new();
        numeric_paths(&toml::from_str(&text).unwrap(), "", &mut paths);
        seen += paths.len();
        undeclared.extend(
            paths.into_iter().filter(|p| unit_of(p).is_none()).map(|p| format!("{}: {p}", preset.name)),
        );
    }
    // The model sections a preset leaves out, at their defaults: their keys are batch
    // paths too (a sweep may set them), so each must have its unit (`Section::UNITS`).
    let mut sections = Vec::new();
    numeric_paths(&toml::Value::Table(ModelSections::defaults_toml().unwrap()), "", &mut sections);
    assert!(!sections.is_empty(), "no section key read");
    seen += sections.len();
    undeclared.extend(sections.into_iter().filter(|p| unit_of(p).is_none()).map(|p| format!("section: {p}")));
    assert!(seen > 500, "only {seen} numeric fields read");
    assert!(undeclared.is_empty(), "numeric fields without a declared unit:\n{}", undeclared.join("\n"));
}

#[test]
fn xval_runs_parquet_columns_carry_their_declared_units() {
    let base =
        Base::new(Scenario::load("paper-longitudinal", &["simulation.t_end_s=0.2".into()]).unwrap()).unwrap();
    let grids =
        ["stator.stiffness_n_m=1e4:2e4:2", "stator.damping_n_s_m=5:10:2", "magnetic_drag.c_n_s_m=0:1:2"];
    let sweep = Sweep { list: None, grids: grids.iter().map(|g| Grid::parse(&base, g).unwrap()).collect() };
    let table = batch::sweep_table(&base, &sweep, &BatchOptions::default(), &Progress::default()).unwrap();
    // Through the file, as a reader sees it.
    let back = Table::read_parquet(table.to_parquet().unwrap()).unwrap();
    let units = back.units();
    assert_eq!(units.get("stator.stiffness_n_m").map(String::as_str), Some("N/m"));
    assert_eq!(units.get("stator.damping_n_s_m").map(String::as_str), Some("N s/m"));
    assert_eq!(units.get("magnetic_drag.c_n_s_m").map(String::as_str), Some("N s/m"));
    for column in &back.columns {
        let name = column.name.as_str();
        let declared = METRICS
            .iter()
            .find(|m| m.name == name)
            .map(|m| m.unit)
            .or_else(|| unit_of(name))
            .or((name == "failure_t_s").then_some("s"));
        assert!(declared.is_some() || ["run", "status", "failure", "final_event", "message"].contains(&name));
        assert_eq!(units.get(name).map(String::as_str), Some(declared.unwrap_or("")), "column {name}");
    }
    // Every column declared; not a quantity: "".
    assert_eq!(units.len(), back.columns.len());
    for name in ["run", "status", "message"] {
        assert_eq!(units.get(name).map(String::as_str), Some(""), "{name}");
    }
}
