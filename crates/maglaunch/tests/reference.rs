//! The scenario reference (`scenario::reference`): complete, current, and true to the parser.
//!
//! - `docs/scenarios.md` and `docs/scenario.schema.json` are what the types generate today
//!   (`BLESS=1 cargo test -p maglaunch --test reference` rewrites them);
//! - every key has a meaning, every numeric key a declared unit;
//! - every key a preset resolves to is in the reference (the walk over the schema misses
//!   none), and `show`'s commented TOML reads back as the same scenario;
//! - a file missing every required key is answered with all of them, in one error.

use maglaunch::scenario::reference::{commented_toml, file_comments, key_paths, reference, schema};
use maglaunch::scenario::schema::pattern_of;
use maglaunch::scenario::{presets::PRESETS, units, Scenario, ScenarioError};
use std::path::Path;

fn docs(file: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs").join(file)
}

/// The committed file equals `generated`, or is rewritten with BLESS=1.
fn check_current(file: &str, generated: &str, command: &str) {
    let path = docs(file);
    if std::env::var_os("BLESS").is_some() {
        std::fs::write(&path, generated).unwrap();
        return;
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        committed == generated,
        "docs/{file} is stale: regenerate it with `{command}` (or BLESS=1 cargo test -p maglaunch --test reference)"
    );
}

#[test]
fn regress_docs_scenarios_md_is_generated_from_the_types() {
    check_current(
        "scenarios.md",
        &reference().markdown(),
        "maglaunch schema --markdown --out docs/scenarios.md",
    );
}

#[test]
fn regress_docs_schema_is_generated_from_the_types() {
    let text = format!("{}\n", serde_json::to_string_pretty(schema()).unwrap());
    check_current("scenario.schema.json", &text, "maglaunch schema --out docs/scenario.schema.json");
}

#[test]
fn analytic_every_key_has_a_meaning_and_every_quantity_a_unit() {
    let r = reference();
    assert!(r.fields.len() > 250, "only {} keys: the walk over the schema lost some", r.fields.len());
    let undocumented: Vec<&str> =
        r.fields.iter().filter(|f| f.description.trim().is_empty()).map(|f| f.path.as_str()).collect();
    assert!(undocumented.is_empty(), "keys without a doc comment: {undocumented:?}");
    let numeric =
        |k: &str| k.starts_with("number") || k.starts_with("whole number") || k.contains("(number)");
    let no_unit: Vec<&str> = r
        .fields
        .iter()
        .filter(|f| numeric(&f.kind))
        .filter(|f| units::unit_of(&f.path).or_else(|| units::unit_of(&format!("{}.*", f.path))).is_none())
        .map(|f| f.path.as_str())
        .collect();
    assert!(no_unit.is_empty(), "numeric keys without a declared unit (scenario/units.rs): {no_unit:?}");
}

#[test]
fn xval_every_key_of_every_preset_is_in_the_reference_and_show_reads_back() {
    for preset in PRESETS {
        let loaded = Scenario::load(preset.name, &[]).unwrap();
        let resolved: toml::Table = loaded.resolved_toml().unwrap().parse().unwrap();
        let paths = key_paths(&resolved);
        // An empty array of tables (`wind.gusts = []`) is a leaf here and a table there.
        let known = |p: &str| reference().field(p).is_some() || reference().table(p).is_some();
        let missing: Vec<&String> = paths.iter().filter(|p| !known(p)).collect();
        assert!(missing.is_empty(), "{}: keys not in the reference: {missing:?}", preset.name);
        // The commented text is TOML and the same scenario, value for value.
        let text = commented_toml(&resolved, Some(preset.toml));
        let back: toml::Table = text.parse().unwrap_or_else(|e| panic!("{}: show's TOML: {e}", preset.name));
        assert_eq!(back, resolved, "{}: show's TOML reads back differently", preset.name);
        assert!(text.lines().filter(|l| l.starts_with('#')).count() >= paths.len() / 2, "{}", preset.name);
    }
}

#[test]
fn analytic_file_comments_are_found_at_their_paths() {
    let text = "name = \"x\"  # the name\n[cart]\nmass_kg = 1.4 # [D] 20 N\ns = \"a # b\"\n\
                [[motor.thrust_profile]]  # first\nthrust_n = 2.0 # two\n[[motor.thrust_profile]]\n\
                thrust_n = 3.0 # three\nlist = [\n  1, # not a key\n]\nafter = 1 # after\n";
    let c = file_comments(text);
    assert_eq!(c["name"], "the name");
    assert_eq!(c["cart.mass_kg"], "[D] 20 N");
    assert!(!c.contains_key("cart.s"), "a # inside a string is not a comment");
    assert_eq!(c["motor.thrust_profile.0"], "first");
    assert_eq!(c["motor.thrust_profile.0.thrust_n"], "two");
    assert_eq!(c["motor.thrust_profile.1.thrust_n"], "three");
    assert_eq!(c["motor.thrust_profile.1.after"], "after");
    assert_eq!(c.len(), 6, "{c:?}");
    assert_eq!(pattern_of("motor.thrust_profile.3.thrust_n"), "motor.thrust_profile.*.thrust_n");
    assert_eq!(pattern_of("initial.rates_deg_s[2]"), "initial.rates_deg_s.*");
}

/// The problems of a scenario that does not type, one per line of the message.
fn parse_problems(text: &str) -> Vec<String> {
    match Scenario::from_toml(text, "test", &[], None) {
        Err(ScenarioError::Parse { message, .. }) => {
            message.lines().map(|l| l.trim_start_matches("  - ").to_owned()).collect()
        }
        other => panic!("expected a parse error, got {other:?}"),
    }
}

#[test]
fn xval_every_missing_required_key_in_one_error_with_unit_and_example() {
    let problems = parse_problems("description = \"every required key left out\"\n");
    // The required keys by the reference (a separate walk over the schema), whose tables are
    // themselves required; tables without required keys are named as tables.
    let r = reference();
    let required_chain = |path: &str| {
        let parts: Vec<&str> = path.split('.').collect();
        (1..parts.len()).all(|n| r.table(&parts[..n].join(".")).is_some_and(|t| t.required))
    };
    let expected: Vec<&str> = r
        .fields
        .iter()
        .filter(|f| f.required && required_chain(&f.path) && !f.path.starts_with("free_flight."))
        .map(|f| f.path.as_str())
        .collect();
    for key in ["name", "cart.mass_kg", "cart.half_gauge_m", "cart.inertia_kg_m2.zz", "simulation.t_end_s"] {
        assert!(expected.contains(&key), "the reference does not require {key}");
    }
    for key in &expected {
        let line = problems.iter().find(|p| p.starts_with(&format!("{key}: missing")));
        let line = line.unwrap_or_else(|| panic!("{key} not reported: {problems:#?}"));
        assert!(line.contains("e.g."), "{line}: no example value");
    }
    let mass = problems.iter().find(|p| p.starts_with("cart.mass_kg")).unwrap();
    assert!(mass.contains("number in kg"), "{mass}");
    assert!(problems.iter().any(|p| p.starts_with("cart.com: missing table")), "{problems:#?}");
    assert!(problems.iter().any(|p| p.starts_with("levitation: missing table")), "{problems:#?}");
    assert_eq!(problems.len(), expected.len() + 2 + 1, "{problems:#?}"); // + 2 tables, + the count line
}

#[test]
fn xval_unknown_and_missing_keys_reported_together_with_suggestions() {
    let text = Scenario::load("paper-longitudinal", &[]).unwrap().resolved_toml().unwrap();
    let text = text.replace("mass_kg = ", "masss_kg = ").replace("t_end_s = ", "t_end = ");
    let problems = parse_problems(&text);
    let has = |s: &str| problems.iter().any(|p| p.contains(s));
    assert!(has("cart.masss_kg: unknown key (did you mean `mass_kg`?"), "{problems:#?}");
    assert!(has("cart.mass_kg: missing"), "{problems:#?}");
    assert!(has("simulation.t_end: unknown key (did you mean `t_end_s`?"), "{problems:#?}");
    assert!(has("simulation.t_end_s: missing"), "{problems:#?}");
}

#[test]
fn xval_a_type_error_is_reported_beside_the_unknown_keys() {
    let text = Scenario::load("paper-longitudinal", &[]).unwrap().resolved_toml().unwrap();
    let text =
        text.replace("t_end_s = ", "t_end = ").replace("half_gauge_m = 0.08", "half_gauge_m = \"wide\"");
    let problems = parse_problems(&text);
    let has = |s: &str| problems.iter().any(|p| p.contains(s));
    assert!(has("simulation.t_end: unknown key"), "{problems:#?}");
    assert!(has("cart.half_gauge_m: invalid type: string \"wide\", expected a number"), "{problems:#?}");
}
