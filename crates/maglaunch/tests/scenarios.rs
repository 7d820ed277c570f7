//! Every scenario file shipped under `scenarios/` loads, validates and runs; every built-in
//! preset is one of those files; bad files give errors that name the field, value and range.

use maglaunch::launch::{Event, RunStatus};
use maglaunch::scenario::presets::PRESETS;
use maglaunch::scenario::{Config, Scenario, ScenarioError};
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
    assert!(files.len() >= 8, "{} scenario files", files.len());
    for f in files {
        let path = f.to_str().unwrap();
        let loaded = Scenario::load(path, &[]).unwrap_or_else(|e| panic!("{path}: {e}"));
        let run = loaded
            .build()
            .unwrap_or_else(|e| panic!("{path}: {e}"))
            .run()
            .unwrap_or_else(|e| panic!("{path}: {e}"));
        // Run to its end without a failure of the cart or the UAV; the launch's own verdict may
        // be a failed climb-out (the shipped Monte Carlo's uncontrolled glider).
        let ok = matches!(
            run.status,
            RunStatus::Completed | RunStatus::Failed { event: Event::ClimbOutFailed { .. }, .. }
        );
        assert!(ok, "{path}: {:?}", run.status);
        assert!(run.len() > 1, "{path}");
        match loaded.config {
            Config::Launch(c) => {
                assert_eq!(run.cart.len(), run.len(), "{path}: a launch has cart rows throughout");
                assert_eq!(run.uav.is_empty(), c.uav.is_none(), "{path}: UAV rows exactly for a takeoff");
            }
            Config::FreeFlight(_) => assert!(run.cart.is_empty() && run.uav.len() == run.len(), "{path}"),
        }
    }
}

#[test]
fn regress_presets_and_shipped_files_are_the_same_scenarios_and_their_resolved_text_reproduces_them() {
    // Each preset is a file under scenarios/ and each file a preset, named as the file (the
    // preset's text is the file's, `include_str!`, so comparing the two configurations could
    // not fail). What can: the resolved scenario a run writes (every default written out)
    // must load back to the same configuration and the same simulation, or `maglaunch run
    // out/x/scenario.toml` would run something else.
    let files = scenario_files();
    let stems: Vec<String> =
        files.iter().map(|f| f.file_stem().unwrap().to_string_lossy().into_owned()).collect();
    let mut names: Vec<String> = PRESETS.iter().map(|p| p.name.to_owned()).collect();
    names.sort();
    assert_eq!(names, stems, "presets and scenario files");
    for (p, f) in PRESETS
        .iter()
        .zip(PRESETS.iter().map(|p| files[stems.iter().position(|s| s == p.name).unwrap()].clone()))
    {
        let by_name = Scenario::load(p.name, &[]).unwrap();
        assert_eq!(by_name.name(), p.name, "the scenario inside {} is named after its file", p.name);
        assert!(f.exists());
        let resolved = by_name.resolved_toml().unwrap();
        let again = Scenario::from_toml(&resolved, "resolved", &[], f.parent()).unwrap();
        assert_eq!(again.config, by_name.config, "{}", p.name);
        assert_eq!(again.build().unwrap(), by_name.build().unwrap(), "{}", p.name);
        assert!(!p.summary.is_empty());
    }
}

fn bad(name: &str) -> ScenarioError {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/bad").join(name);
    let result = Scenario::load(path.to_str().unwrap(), &[]).and_then(|c| c.build().map(|_| ()));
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
    assert!(e.to_string().contains("in [1e-3, 1e5] kg"), "{e}");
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
    let e = Scenario::load("paper-longitudinal", &["cart.mass_kg=-2".into(), "solver.max_step_s=5".into()])
        .unwrap()
        .build()
        .unwrap_err();
    assert_eq!(problems(&e).len(), 2, "{e}");
    let e = Scenario::load("paper-longitudinal", &["cart.mass_gk=2".into()]).unwrap_err();
    assert!(e.to_string().contains("mass_gk"), "{e}");
    assert!(matches!(Scenario::load("no-such-preset", &[]), Err(ScenarioError::UnknownPreset { .. })));
}

#[test]
fn regress_a_table_set_changes_only_the_keys_it_names() {
    // `--set cart.com={x_m = 0.01}` used to replace the table, so the file's CoM height
    // (33 mm) silently fell to its default 0 and the cart flew a different question.
    let s = Scenario::load("paper-takeoff-calm", &["cart.com={x_m = 0.01}".to_string()]).unwrap();
    let com = s.launch().unwrap().cart.com;
    assert_eq!((com.x_m, com.height_m), (0.01, 0.033));
    // A table the scenario does not have is set whole, at its defaults where it says nothing.
    let t = Scenario::load("paper-takeoff-calm", &["wind.turbulence={w20_m_s = 6.0, seed = 3}".to_string()]);
    let turbulence = t.unwrap().launch().unwrap().wind.turbulence.unwrap();
    assert_eq!((turbulence.w20_m_s, turbulence.seed, turbulence.height_m), (6.0, 3, 10.0));
}

#[test]
fn regress_the_last_row_is_at_the_end_time_at_any_output_rate() {
    // At 1e-10 Hz the end time is far from any output instant; its row was dropped (the
    // check compared against a spacing of 1e10 s), and the summary said 0 m in 0 s.
    for rate in ["1e-10", "0.5", "1000"] {
        let set = ["simulation.t_end_s=0.3".to_string(), format!("simulation.output_rate_hz={rate}")];
        let run = maglaunch::scenario::load_simulation("paper-longitudinal", &set).unwrap().run().unwrap();
        assert_eq!(run.cart.last().unwrap().t_s, 0.3, "at {rate} Hz");
    }
}
