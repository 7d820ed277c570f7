//! Closed-form checks of the levitated cart: static equilibrium, heave frequency against
//! sqrt(k/m) from the force law's slope, and the event machinery on the real system.

use maglaunch::launch::{RunStatus, Simulation};
use maglaunch::scenario::load_simulation;

fn preset_with(overrides: &[&str]) -> Simulation {
    let o: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    load_simulation("paper-longitudinal", &o).unwrap()
}

/// A centred cart (CoM over the geometric centre), no thrust, no damping.
fn centred(extra: &[&str]) -> Simulation {
    let mut o = vec!["cart.com.x_m=0.0", "motor.thrust_profile=[]", "levitation.damping_ratio=0.0"];
    o.extend_from_slice(extra);
    preset_with(&o)
}

fn equilibrium_gap_m(sim: &Simulation) -> f64 {
    let d = sim.cart().unwrap();
    d.models
        .levitation
        .closed_form_law()
        .unwrap()
        .equilibrium_gap_m(d.cart.mass.mass_kg * d.models.gravity.g_m_s2 / 4.0)
        .unwrap()
}

#[test]
fn analytic_centred_cart_at_equilibrium_stays_put() {
    let probe = centred(&[]);
    let g_eq = equilibrium_gap_m(&probe);
    let sim = centred(&[&format!("initial.height_m={g_eq}")]);
    let run = sim.run().unwrap();
    let worst = run.cart.iter().map(|o| (-o.state.position_t_m.z - g_eq).abs()).fold(0.0, f64::max);
    // Forces balance to round-off; the integrator's atol (1e-10) bounds any drift.
    assert!(worst < 1e-9, "height drifted by {worst:e} m");
}

/// Times at which `x` crosses zero upwards, by linear interpolation between samples.
fn upward_crossings(t: &[f64], x: &[f64]) -> Vec<f64> {
    (1..x.len())
        .filter(|&i| x[i - 1] < 0.0 && x[i] >= 0.0)
        .map(|i| t[i - 1] + (t[i] - t[i - 1]) * (-x[i - 1]) / (x[i] - x[i - 1]))
        .collect()
}

#[test]
fn analytic_heave_frequency_matches_sqrt_k_over_m() {
    // Small-amplitude heave (2 um about equilibrium) of a centred, undamped cart: the period is
    // 2 pi sqrt(m / (4 k)), k = -dF/dg of one support at the equilibrium gap. The amplitude
    // makes the nonlinear period shift ~1e-7; sampling at 20 kHz and linear interpolation of
    // the crossings resolve the period to ~1e-6. Tolerance 1e-4 relative.
    let probe = centred(&[]);
    let g_eq = equilibrium_gap_m(&probe);
    let sim = centred(&[
        &format!("initial.height_m={}", g_eq + 2e-6),
        "simulation.output_rate_hz=20000",
        "simulation.t_end_s=1.5",
    ]);
    let run = sim.run().unwrap();
    let t: Vec<f64> = run.cart.iter().map(|o| o.t_s).collect();
    let x: Vec<f64> = run.cart.iter().map(|o| -o.state.position_t_m.z - g_eq).collect();
    let crossings = upward_crossings(&t, &x);
    assert!(crossings.len() >= 10, "{} crossings", crossings.len());
    let measured = (crossings.last().unwrap() - crossings[0]) / (crossings.len() - 1) as f64;
    let k = 4.0 * sim.cart().unwrap().models.levitation.closed_form_law().unwrap().stiffness_n_m(g_eq);
    let expected = std::f64::consts::TAU * (sim.cart().unwrap().cart.mass.mass_kg / k).sqrt();
    assert!((measured / expected - 1.0).abs() < 1e-4, "period {measured} s vs sqrt(k/m) {expected} s");
}

#[test]
fn analytic_damping_ratio_gives_the_logarithmic_decrement() {
    // With damping ratio zeta the heave amplitude decays by exp(-2 pi zeta / sqrt(1 - zeta^2))
    // per period. Peaks from 1 kHz samples of a 2 um oscillation: tolerance 2 %.
    let zeta = 0.061;
    let probe = centred(&[]);
    let g_eq = equilibrium_gap_m(&probe);
    let sim = centred(&[
        &format!("initial.height_m={}", g_eq + 2e-6),
        &format!("levitation.damping_ratio={zeta}"),
        "simulation.output_rate_hz=20000",
        "simulation.t_end_s=0.6",
    ]);
    let run = sim.run().unwrap();
    let x: Vec<f64> = run.cart.iter().map(|o| -o.state.position_t_m.z - g_eq).collect();
    let peaks: Vec<f64> = (1..x.len() - 1)
        .filter(|&i| x[i] > x[i - 1] && x[i] >= x[i + 1] && x[i] > 0.0)
        .map(|i| x[i])
        .collect();
    assert!(peaks.len() >= 4);
    let measured = (peaks[0] / peaks[3]).ln() / 3.0;
    let expected = std::f64::consts::TAU * zeta / (1.0 - zeta * zeta).sqrt();
    assert!((measured / expected - 1.0).abs() < 0.02, "decrement {measured} vs {expected}");
}

#[test]
fn analytic_overloaded_cart_strikes_the_rail_and_stops_there() {
    // 11.5 kg is just within what four supports give at zero gap (4 x 28.42 N = 11.59 kg
    // at 9.807 m/s^2; a heavier cart is refused when a contact ends the run): released
    // from the preset's 6.6 mm it overshoots that equilibrium into the rails.
    let sim = preset_with(&["cart.mass_kg=11.5"]);
    let run = sim.run().unwrap();
    let RunStatus::Failed { event, t_s } = &run.status else {
        panic!("expected a failure, got {:?}", run.status)
    };
    assert_eq!(event.name(), "rail_contact");
    let last = run.cart.last().unwrap();
    assert_eq!(last.t_s, *t_s, "the last row is the event instant");
    // The root is located on the dense output: the gap there is zero to the interpolant's accuracy.
    let min_gap = last.gaps_m.iter().copied().fold(f64::INFINITY, f64::min);
    assert!(min_gap.abs() < 1e-9, "gap at contact {min_gap:e} m");
}

#[test]
fn analytic_penalty_contact_lets_the_run_continue() {
    let sim = preset_with(&["cart.mass_kg=20", "track.on_contact=penalty", "simulation.t_end_s=0.5"]);
    let run = sim.run().unwrap();
    assert_eq!(run.status, RunStatus::Completed);
    assert!(run.events.iter().any(|e| e.name() == "rail_contact"));
    // Resting on the bumpers: over the last 0.2 s the support forces carry the weight on
    // average (the lightly damped bounce averages out to ~1 %). The impact at ~0.36 m/s on
    // four 1e6 N/m bumpers sinks the supports by about v sqrt(m / 4k) = 0.8 mm at most.
    let tail: Vec<f64> = run.cart.iter().filter(|o| o.t_s > 0.3).map(|o| o.levitation_force_n()).collect();
    let mean = tail.iter().sum::<f64>() / tail.len() as f64;
    let w = 20.0 * 9.80665;
    assert!((mean - w).abs() / w < 0.02, "mean support force {mean} N vs weight {w} N");
    let deepest = run.cart.iter().flat_map(|o| o.gaps_m).fold(f64::INFINITY, f64::min);
    assert!(deepest > -1.5e-3, "penetration {deepest:e} m");
}

#[test]
fn analytic_start_below_clearance_is_an_immediate_contact() {
    let sim =
        preset_with(&["track.contact_clearance_m=0.004", "initial.height_m=0.0045", "initial.pitch_deg=-10"]);
    let run = sim.run().unwrap();
    assert!(matches!(run.status, RunStatus::Failed { t_s, .. } if t_s == 0.0), "{:?}", run.status);
}
