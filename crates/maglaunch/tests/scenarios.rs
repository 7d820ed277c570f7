//! Every scenario file shipped under `scenarios/` loads, validates and runs; every built-in
//! preset is one of those files; bad files give errors that name the field, value and range.

use maglaunch::launch::RunStatus;
use maglaunch::scenario::presets::PRESETS;
use maglaunch::scenario::{AnyScenario, ScenarioConfig, ScenarioError};
use std::path::{Path, PathBuf};

fn scenario_files() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    files
}

#[test]
fn regress_every_shipped_scenario_loads_validates_and_runs() {
    let files = scenario_files();
    assert!(!files.is_empty());
    for f in files {
        let path = f.to_str().unwrap();
        match AnyScenario::load(path, &[]).unwrap_or_else(|e| panic!("{path}: {e}")) {
            AnyScenario::Launch(cfg) => {
                let run = cfg
                    .build()
                    .unwrap_or_else(|e| panic!("{path}: {e}"))
                    .run()
                    .unwrap_or_else(|e| panic!("{path}: {e}"));
                assert_eq!(run.status, RunStatus::Completed, "{path}");
                assert!(run.samples.len() > 1);
            }
            AnyScenario::FreeFlight(cfg) => {
                let run = cfg
                    .build()
                    .unwrap_or_else(|e| panic!("{path}: {e}"))
                    .run()
                    .unwrap_or_else(|e| panic!("{path}: {e}"));
                assert!(
                    run.samples.len() > 1 && run.events.iter().all(|(n, _)| *n != "ground_contact"),
                    "{path}"
                );
            }
        }
    }
}

#[test]
fn regress_every_preset_is_a_shipped_file() {
    for p in PRESETS {
        let file = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../../scenarios/{}.toml", p.name));
        assert_eq!(std::fs::read_to_string(&file).unwrap(), p.toml, "{}", p.name);
    }
}

fn bad(name: &str) -> ScenarioError {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/bad").join(name);
    let result = ScenarioConfig::load(path.to_str().unwrap(), &[]).and_then(|c| c.build().map(|_| ()));
    result.expect_err(name)
}

fn problems(e: &ScenarioError) -> Vec<(String, String)> {
    match e {
        ScenarioError::Invalid { problems, .. } => {
            problems.problems.iter().map(|p| (p.path.clone(), p.value.clone())).collect()
        }
        other => panic!("expected validation problems, got {other}"),
    }
}

#[test]
fn regress_negative_mass_names_the_field_value_and_range() {
    let e = bad("negative-mass.toml");
    assert_eq!(problems(&e), vec![("cart.mass_kg".into(), "-1.408".into())]);
    assert!(e.to_string().contains("> 0"), "{e}");
}

#[test]
fn regress_unknown_key_is_rejected_with_its_name() {
    let e = bad("unknown-key.toml");
    assert!(matches!(e, ScenarioError::Parse { .. }), "{e}");
    assert!(e.to_string().contains("wheel_count"), "{e}");
}

#[test]
fn regress_nan_is_rejected() {
    assert_eq!(problems(&bad("nan.toml")), vec![("levitation.f0_n".into(), "NaN".into())]);
}

#[test]
fn regress_non_positive_end_time_is_rejected() {
    assert_eq!(problems(&bad("t-end-zero.toml")), vec![("simulation.t_end_s".into(), "0".into())]);
}

#[test]
fn regress_all_problems_are_reported_at_once() {
    let paths: Vec<String> = problems(&bad("many-problems.toml")).into_iter().map(|p| p.0).collect();
    assert_eq!(paths, ["cart.mass_kg", "cart.inertia_kg_m2", "simulation.t_end_s", "solver.rtol"]);
}

#[test]
fn regress_overrides_are_validated_like_file_values() {
    let e =
        ScenarioConfig::load("paper-longitudinal", &["cart.mass_kg=-2".into(), "solver.max_step_s=5".into()])
            .unwrap()
            .build()
            .unwrap_err();
    assert_eq!(problems(&e).len(), 2, "{e}");
    let e = ScenarioConfig::load("paper-longitudinal", &["cart.mass_gk=2".into()]).unwrap_err();
    assert!(e.to_string().contains("mass_gk"), "{e}");
    assert!(matches!(ScenarioConfig::load("no-such-preset", &[]), Err(ScenarioError::UnknownPreset(_))));
}
