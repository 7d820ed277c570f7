//! The field-based support model: agreement with the closed-form vertical law, conservation
//! of energy (its forces and torque derive from one potential), derailment, field maps.

use maglaunch::body::kinetic_energy_j;
use maglaunch::launch::{RunError, RunStatus, Simulation};
use maglaunch::models::levitation::LevitationLaw;
use maglaunch::scenario::{load_simulation, Scenario};

fn lateral(overrides: &[&str]) -> Simulation {
    let o: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    load_simulation("paper-lateral", &o).unwrap()
}

const ZFC: LevitationLaw = LevitationLaw { f0_n: 28.42, decay_length_m: 3.131e-3, image_distance_m: None };

#[test]
fn xval_field_model_vertical_force_agrees_with_the_closed_form_law() {
    // Zero-field cooled, centred: the field model's Meissner force against F0 exp(-g / lambda).
    // The effective rail was fitted to the same two paper points: 2.5 % over 2-10 mm (the
    // field's decay is not exactly exponential), 0.5 % at 5.2 and 6.6 mm where both are pinned.
    let mut loaded = Scenario::load("paper-lateral", &[]).unwrap();
    loaded.launch_mut().unwrap().levitation.field_cooling_height_m = None;
    let zfc = loaded.build().unwrap();
    let f = zfc.cart().unwrap().models.levitation.field().unwrap();
    for g_mm in [2.0, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0] {
        let g = g_mm * 1e-3;
        let ratio = f.vertical_force_n(g).unwrap() / ZFC.force_n(g);
        assert!((ratio - 1.0).abs() < 0.025, "g = {g_mm} mm: field / closed form = {ratio}");
    }
    for g in [5.2e-3, 6.6e-3] {
        assert!((f.vertical_force_n(g).unwrap() / ZFC.force_n(g) - 1.0).abs() < 0.005);
    }
    // Field cooled at 3 mm against the frozen-image law (z0 = 5.2 mm): the FC force is the
    // difference of Meissner repulsion and pinning attraction, so compare on the scale of the
    // two terms (the sum of their sizes in the law): within 3 % of it over 2-8 mm.
    let fc_law = LevitationLaw { image_distance_m: Some(5.2e-3), ..ZFC };
    let fc = lateral(&[]);
    let f = fc.cart().unwrap().models.levitation.field().unwrap();
    for g_mm in [2.0, 3.0, 4.0, 5.2, 6.0, 8.0] {
        let g = g_mm * 1e-3;
        let (ours, law) = (f.vertical_force_n(g).unwrap(), fc_law.force_n(g));
        let scale = ZFC.force_n(g) + (ZFC.force_n(g) - law);
        assert!((ours - law).abs() < 0.03 * scale, "g = {g_mm} mm: field {ours} N vs frozen image {law} N");
    }
}

/// Total energy: kinetic + gravity + per support (Meissner energy - m . B).
fn total_energy_j(sim: &Simulation, t: f64, y: &[f64; 13]) -> f64 {
    let d = sim.cart().unwrap();
    let ctx = d.context(t, y);
    let s = &ctx.state;
    let field = d.models.levitation.field().unwrap();
    let m_t = ctx.rot_b_to_t * nalgebra::Vector3::new(0.0, 0.0, -field.moment_up_a_m2);
    let magnetic: f64 = ctx
        .supports
        .iter()
        .map(|k| {
            let f = field.table.eval(k.offset_m, k.gap_m).unwrap();
            f.energy_j - (m_t.y * f.by_t - m_t.z * f.bw_t)
        })
        .sum();
    let com_t = s.position_t_m + s.attitude * d.cart.mass.com_b_m;
    let gravity = -d.cart.mass.mass_kg * d.models.gravity.g_m_s2 * com_t.z;
    kinetic_energy_j(&d.cart.mass, s) + gravity + magnetic
}

/// Largest drift of the total energy over an undamped, unpowered 1 s run, and the largest
/// kinetic energy of the motion.
fn energy_drift(pinning: &str) -> (f64, f64) {
    let sim = lateral(&[
        &format!("levitation.field.lateral_pinning={pinning}"),
        "levitation.damping_ratio=0.0",
        "motor.thrust_profile=[]",
        "solver.rtol=1e-10",
        "solver.atol=1e-12",
        "simulation.t_end_s=1.0",
        "initial.roll_deg=0.2",
    ]);
    let run = sim.run().unwrap();
    assert_eq!(run.status, RunStatus::Completed);
    let energies: Vec<f64> = run
        .cart
        .iter()
        .map(|o| {
            let mut y = [0.0; 13];
            o.state.write(&mut y);
            total_energy_j(&sim, o.t_s, &y)
        })
        .collect();
    let max_kinetic = run
        .cart
        .iter()
        .map(|o| kinetic_energy_j(&sim.cart().unwrap().cart.mass, &o.state))
        .fold(0.0, f64::max);
    let drift = energies.iter().map(|e| (e - energies[0]).abs()).fold(0.0, f64::max);
    (drift, max_kinetic)
}

#[test]
fn analytic_undamped_field_model_conserves_energy() {
    // With full pinning (lateral part on) the support forces are -grad(U - m.B) and the torque
    // m x B: all from one potential, so with no damping and no thrust the total energy is
    // constant; the splines make the interpolated model exactly conservative, so only the
    // integrator's error (rtol 1e-10) shows. Tolerance: 1e-6 of the oscillation's energy.
    let (drift, max_kinetic) = energy_drift("full");
    assert!(max_kinetic > 1e-6, "the cart must move: {max_kinetic:e} J");
    assert!(drift < 1e-6 * max_kinetic, "energy drift {drift:e} J against {max_kinetic:e} J of motion");
}

#[test]
fn regress_four_mm_offset_oscillates_and_seven_mm_derails() {
    let ok = lateral(&["initial.lateral_offset_m=0.004"]).run().unwrap();
    assert_eq!(ok.status, RunStatus::Completed);
    let bad = lateral(&["initial.lateral_offset_m=0.007"]).run().unwrap();
    assert!(
        matches!(&bad.status, RunStatus::Failed { event, .. } if event.name() == "derail"),
        "{:?}",
        bad.status
    );
}

#[test]
fn xval_paper_lateral_period_and_amplitude() {
    // Paper section 4.2: period 0.45 s, amplitude 2 mm, no derailment (2 % and 5 %).
    let run = lateral(&[]).run().unwrap();
    let m = maglaunch::launch::metrics::CartMetrics::of(&run).unwrap();
    let l = m.lateral.expect("a lateral oscillation");
    assert!((l.period_s / 0.45 - 1.0).abs() < 0.02, "period {}", l.period_s);
    assert!((l.amplitude_m / 2e-3 - 1.0).abs() < 0.05, "amplitude {}", l.amplitude_m);
    assert!(l.height_offcentre_correlation > 0.3, "the cart rises off centre");
    assert_eq!(m.derailments, 0);
}

fn map_scenario(dir: &std::path::Path, z_max_m: f64) -> Scenario {
    // A field map as a finite-element program would write it, sampled from the analytic rail.
    use maglaunch::magnetics::{bars::BarLayout, FieldSource};
    let rail = BarLayout::gabriel_effective();
    let mut csv = String::from("# sampled from the effective GABRIEL rail\ny_m,z_m,by_t,bz_t\n");
    let step = 0.25e-3;
    let nz = ((z_max_m - 1e-3) / step).round() as i64;
    for j in 0..=nz {
        for i in -120..=120 {
            let (y, z) = (i as f64 * step, 1e-3 + j as f64 * step);
            let b = rail.sample(y, z).unwrap();
            csv += &format!("{y},{z},{},{}\n", b.by_t, b.bw_t);
        }
    }
    std::fs::create_dir_all(dir).unwrap();
    std::fs::write(dir.join("rail.csv"), csv).unwrap();
    let text = maglaunch::scenario::presets::find("paper-lateral").unwrap().toml;
    let set = vec!["levitation.field.map_file=\"rail.csv\"".to_string()];
    Scenario::from_toml(text, "test", &set, Some(dir)).unwrap()
}

#[test]
fn xval_field_map_of_the_rail_reproduces_the_analytic_run() {
    let dir = std::env::temp_dir().join(format!("maglaunch-map-{}", std::process::id()));
    let run_map = map_scenario(&dir, 31e-3).build().unwrap().run().unwrap();
    let run_bars = lateral(&[]).run().unwrap();
    let (a, b) = (run_map.cart.last().unwrap(), run_bars.cart.last().unwrap());
    // Interpolating a 0.25 mm map of the field, then the support table: ~1e-4 of the forces,
    // which over 2 s of oscillation moves the cart by well under a micrometre.
    assert!(
        (a.state.position_t_m - b.state.position_t_m).norm() < 2e-6,
        "{} vs {}",
        a.state.position_t_m,
        b.state.position_t_m
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn regress_a_map_too_small_for_the_table_is_a_clear_error() {
    let dir = std::env::temp_dir().join(format!("maglaunch-smallmap-{}", std::process::id()));
    let err = map_scenario(&dir, 15e-3).build().unwrap_err();
    let msg = err.to_string();
    assert!(msg.contains("field map") || msg.contains("field source"), "{msg}");
    // With a smaller table the map serves, and a support that leaves the table stops the run.
    let mut loaded = map_scenario(&dir, 15e-3);
    let cfg = loaded.launch_mut().unwrap();
    cfg.levitation.field.table_g_max_m = 8e-3;
    cfg.initial.height_m = 0.0079;
    cfg.levitation.field_cooling_height_m = None;
    let err = loaded.build().unwrap().run().unwrap_err();
    assert!(matches!(err, RunError::OutsideFieldModel { .. }), "{err}");
    assert!(err.to_string().contains("left the field model"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn regress_field_map_path_is_relative_to_the_scenario_file() {
    let dir = std::env::temp_dir().join(format!("maglaunch-relmap-{}", std::process::id()));
    let cfg = map_scenario(&dir, 31e-3);
    let text = toml::to_string(cfg.launch().unwrap()).unwrap();
    std::fs::write(dir.join("scenario.toml"), text).unwrap();
    let loaded = Scenario::load(dir.join("scenario.toml").to_str().unwrap(), &[]).unwrap();
    assert!(loaded.resources.field_map.is_some(), "rail.csv found beside the scenario");
    std::fs::remove_dir_all(&dir).unwrap();
}
