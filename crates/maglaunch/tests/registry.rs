//! The model registry, seen from outside: a model added as one file plus its line in the
//! model list (`models/magnetic_drag.rs`, `[magnetic_drag]`) is typed, validated, built, run,
//! traced in diagnoses and swept, with no other edit anywhere.
//!
//! The physics check: a cart coasting on a level track with no thrust and no air drag feels
//! along the track only the eddy-current drag `F = -c v` (levitation, gravity and the guide
//! act across it), so `m dv/dt = -c v` and `v(t) = v0 exp(-c t / m)`. A registry that lost the
//! model (not in the sum), built it from the wrong section, scaled it per support wrongly or
//! dropped a swept value would miss this curve.

use maglaunch::batch::montecarlo::MonteCarlo;
use maglaunch::batch::sweep::{Grid, Sweep};
use maglaunch::batch::{self, Base, BatchOptions, Progress, Values};
use maglaunch::scenario::config::{
    DispersionConfig, DistributionConfig, ModelSections, MonteCarloConfig, UniformConfig,
};
use maglaunch::scenario::Scenario;

/// The cart of paper 4.1 coasting from 5 m/s: no thrust, no air drag, CoM over the centre
/// (no pitch trim to settle), 1 s.
const COASTING: [&str; 6] = [
    "motor.thrust_profile.0.thrust_n=0",
    "motor.thrust_profile.1.thrust_n=0",
    "initial.velocity_m_s=[5.0, 0.0, 0.0]",
    "cart.com.x_m=0",
    "simulation.t_end_s=1",
    "aero.cla_m2=0",
];

fn coasting(extra: &[&str]) -> Scenario {
    let all: Vec<String> = COASTING.iter().chain(extra).map(|s| s.to_string()).collect();
    Scenario::load("paper-longitudinal", &all).unwrap()
}

/// The cart's along-track speed at its last row.
fn final_speed_m_s(s: &Scenario) -> (f64, f64) {
    let run = s.build().unwrap().run().unwrap();
    let last = run.cart.last().unwrap();
    (last.t_s, last.velocity_t_m_s.x)
}

#[test]
fn analytic_coasting_cart_decays_as_exp_minus_c_t_over_m() {
    let c_n_s_m = 0.7;
    let s = coasting(&[&format!("magnetic_drag.c_n_s_m={c_n_s_m}")]);
    let mass_kg = s.launch().unwrap().cart.mass_kg;
    let (t_s, v) = final_speed_m_s(&s);
    let expected = 5.0 * (-c_n_s_m * t_s / mass_kg).exp();
    // The law holds for the CoM. The drag acts at the support bottoms, 33 mm below the CoM,
    // so its moment pitches the cart a little and the reference point O (whose speed is
    // output) moves against the CoM by w x r: about 2e-6 relative here (seen 2.1e-6). A model
    // left out of the sum would leave 5 m/s (64 % off), one scaled per support wrongly 4x
    // the decay.
    assert!((v - expected).abs() < 1e-5 * expected, "v(1 s) = {v}, expected {expected}");
    let (_, v_free) = final_speed_m_s(&coasting(&[]));
    assert!((v_free - 5.0).abs() < 1e-9, "without the section the cart coasts: {v_free}");
}

#[test]
fn analytic_a_sweep_over_the_new_key_runs_without_a_prior_set() {
    let base = Base::new(coasting(&[])).unwrap();
    // The base scenario never names [magnetic_drag]: the registry gives it at its defaults.
    let path = base.path("magnetic_drag.c_n_s_m").unwrap();
    assert_eq!(base.number_at(&path), Some(0.0));
    let grid = Grid::parse(&base, "magnetic_drag.c_n_s_m=0:1.4:3").unwrap();
    let sweep = Sweep { list: None, grids: vec![grid] };
    let table = batch::sweep_table(&base, &sweep, &BatchOptions::default(), &Progress::default()).unwrap();
    assert_eq!(table.rows(), 3);
    let Some(Values::Float(c)) = table.column("magnetic_drag.c_n_s_m") else { panic!("no input column") };
    assert_eq!(c, &[Some(0.0), Some(0.7), Some(1.4)]);
    // Each run's final speed follows its own c: the swept value reached the model.
    let Some(Values::Float(v)) = table.column("cart_final_speed_m_s") else { panic!("no final speed") };
    let mass_kg = base.scenario().launch().unwrap().cart.mass_kg;
    for (c, v) in c.iter().zip(v) {
        let (c, v) = (c.unwrap(), v.unwrap());
        let expected = 5.0 * (-c * 1.0 / mass_kg).exp();
        assert!((v - expected).abs() < 1e-5 * expected, "c = {c}: v = {v}, expected {expected}");
    }
}

#[test]
fn analytic_a_monte_carlo_disperses_the_new_key_without_a_prior_set() {
    let base = Base::new(coasting(&[])).unwrap();
    let dispersion = DispersionConfig {
        path: "magnetic_drag.c_n_s_m".into(),
        distribution: DistributionConfig::Uniform(UniformConfig { lo: 0.2, hi: 1.2 }),
    };
    let cfg = MonteCarloConfig { runs: 6, seed: 3, dispersions: vec![dispersion] };
    let mc = MonteCarlo::new(&base, &cfg).unwrap();
    let table =
        batch::montecarlo_table(&base, &mc, 0..6, &BatchOptions::default(), &Progress::default()).unwrap();
    let Some(Values::Float(c)) = table.column("magnetic_drag.c_n_s_m") else { panic!("no input column") };
    let Some(Values::Float(v)) = table.column("cart_final_speed_m_s") else { panic!("no final speed") };
    let mass_kg = base.scenario().launch().unwrap().cart.mass_kg;
    assert_eq!(c.len(), 6);
    for (c, v) in c.iter().zip(v) {
        let (c, v) = (c.unwrap(), v.unwrap());
        assert!((0.2..=1.2).contains(&c), "{c}");
        let expected = 5.0 * (-c / mass_kg).exp();
        assert!((v - expected).abs() < 1e-5 * expected, "c = {c}: v = {v}, expected {expected}");
    }
}

#[test]
fn analytic_no_model_section_shadows_a_scenario_field() {
    // The sections are taken out of the scenario's table before the rest is typed: a section
    // named as one of the scenario's own fields would silently take that field's table.
    let text = Scenario::load("paper-takeoff-calm", &[]).unwrap().resolved_toml().unwrap();
    let keys: Vec<String> = toml::from_str::<toml::Table>(&text).unwrap().keys().cloned().collect();
    assert!(keys.len() > 10 && keys.contains(&"stator".to_owned()), "{keys:?}");
    for name in ModelSections::NAMES {
        assert!(!keys.contains(&(*name).to_owned()), "section `{name}` is also a scenario field");
    }
}

#[test]
fn regress_the_section_round_trips_and_a_scenario_without_it_is_written_as_before() {
    let with = coasting(&["magnetic_drag.c_n_s_m=0.25"]);
    let text = with.resolved_toml().unwrap();
    assert!(text.contains("[magnetic_drag]\nc_n_s_m = 0.25"), "{text}");
    let again = Scenario::from_toml(&text, "resolved", &[], None).unwrap();
    assert_eq!(again.config, with.config);
    assert!(!coasting(&[]).resolved_toml().unwrap().contains("magnetic_drag"));
}

#[test]
fn analytic_the_section_is_validated_with_the_rest_and_typos_are_refused() {
    let bad =
        Scenario::load("paper-longitudinal", &["magnetic_drag.c_n_s_m=-2".into(), "cart.mass_kg=-1".into()])
            .unwrap()
            .validate()
            .unwrap_err()
            .to_string();
    // Both problems at once, each at its full path.
    assert!(bad.contains("magnetic_drag.c_n_s_m = -2: must be finite and in [0, 1e3] N s/m"), "{bad}");
    assert!(bad.contains("cart.mass_kg"), "{bad}");
    let typo = Scenario::load("paper-longitudinal", &["magnetic_drag.c_n_s_mm=1".into()]).unwrap_err();
    assert!(typo.to_string().contains("c_n_s_mm"), "{typo}");
}

#[test]
fn analytic_a_present_model_is_named_in_diagnoses_and_an_absent_one_is_not() {
    let names = |s: &Scenario| -> Vec<&'static str> {
        let sim = s.build().unwrap();
        let cart = sim.cart().unwrap();
        cart.model_forces_n(0.0, &sim.initial_state).into_iter().map(|(n, _)| n).collect()
    };
    let with = names(&coasting(&["magnetic_drag.c_n_s_m=1"]));
    assert_eq!(with.last(), Some(&"magnetic drag"), "{with:?}");
    assert!(!names(&coasting(&[])).contains(&"magnetic drag"));
}
