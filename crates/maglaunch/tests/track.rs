//! Track irregularities and the motor's normal force and thrust ripple
//! (`models::track_profile`, `models::motor`): off by default (the paper's numbers do not move),
//! a resonance of the heave mode with the magnet joints at the speed where the joint pitch
//! meets the heave frequency, of the size the linear response predicts.

use maglaunch::analysis::modes::modes;
use maglaunch::launch::RunStatus;
use maglaunch::models::track_profile::{Joints, TrackProfile};
use maglaunch::scenario::load_simulation;
use std::f64::consts::PI;

const PITCH_M: f64 = 0.514; // the wheelbase: front and rear meet their joints together
const DEPTH_M: f64 = 50e-6;
const WIDTH_M: f64 = 0.05;

fn set_for(v_m_s: f64, height_m: f64) -> Vec<String> {
    [
        "cart.com.x_m=0.0".to_string(),
        "motor.thrust_profile=[]".into(),
        format!("initial.velocity_m_s=[{v_m_s}, 0.0, 0.0]"),
        format!("initial.height_m={height_m}"),
        format!("track.irregularity={{joint_pitch_m = {PITCH_M}, joint_depth_m = {DEPTH_M}, joint_width_m = {WIDTH_M}}}"),
        "simulation.t_end_s=4.0".into(),
        "simulation.output_rate_hz=2000".into(),
    ]
    .to_vec()
}

/// The gap's component at the joint frequency `v / p` over the last 2 s (whole periods).
fn gap_fundamental_m(v_m_s: f64, height_m: f64) -> f64 {
    let run = load_simulation("paper-longitudinal", &set_for(v_m_s, height_m)).unwrap().run().unwrap();
    assert_eq!(run.status, RunStatus::Completed);
    let w = 2.0 * PI * v_m_s / PITCH_M;
    let periods = (2.0 * v_m_s / PITCH_M).floor();
    let t0 = run.cart.last().unwrap().t_s - periods * PITCH_M / v_m_s;
    let rows: Vec<_> = run.cart.iter().filter(|o| o.t_s >= t0).collect();
    // The mean gap (6.6 mm) off first: over a window a sample short of whole periods it would
    // leak microns into the projection.
    let mean = rows.iter().map(|o| o.gaps_m[0]).sum::<f64>() / rows.len() as f64;
    let (mut c, mut s) = (0.0, 0.0);
    for o in &rows {
        let g = o.gaps_m[0] - mean;
        c += g * (w * o.t_s).cos();
        s += g * (w * o.t_s).sin();
    }
    2.0 * c.hypot(s) / rows.len() as f64
}

#[test]
fn xval_the_joints_excite_the_heave_mode_at_v_equal_f_times_pitch_as_the_linear_response_says() {
    // The heave mode of the centred cart (modes: f_n, zeta), the joint train's first Fourier
    // coefficient c1 (numerically), and the gap's response to a base excitation of one
    // degree of freedom: |g| = c1 r^2 / sqrt((1 - r^2)^2 + (2 zeta r)^2), r = f / f_n.
    let base: Vec<String> = ["cart.com.x_m=0.0", "motor.thrust_profile=[]"].map(String::from).to_vec();
    let r = modes(&load_simulation("paper-longitudinal", &base).unwrap(), 0.0).unwrap();
    let heave = r.modes.iter().find(|m| m.kind == "oscillatory" && m.main_motion() == "heave").unwrap();
    let (f_n, zeta, height) = (heave.natural_frequency_hz, heave.damping_ratio, r.trim.height_m);
    // c1 of the rails the run meets (the model's dip shape, sampled over one pitch).
    let joints = Joints { pitch_m: PITCH_M, depth_m: DEPTH_M, width_m: WIDTH_M };
    let rails = TrackProfile::new(Some(joints), (0.0, 0.0), (0.1, 1.0), 1);
    let n = 20_000;
    let c1 = (0..n)
        .map(|i| {
            let s = -0.5 * PITCH_M + PITCH_M * (i as f64 + 0.5) / n as f64;
            rails.at(s).height_m * (2.0 * PI * s / PITCH_M).cos()
        })
        .sum::<f64>()
        * 2.0
        / n as f64;
    let v_res = f_n * PITCH_M;
    let speeds: Vec<f64> =
        [0.6, 0.8, 0.9, 0.95, 1.0, 1.05, 1.1, 1.2, 1.4].iter().map(|k| k * v_res).collect();
    let measured: Vec<f64> = speeds.iter().map(|v| gap_fundamental_m(*v, height)).collect();
    let peak = measured.iter().enumerate().max_by(|a, b| a.1.total_cmp(b.1)).unwrap().0;
    assert!(
        (speeds[peak] / v_res - 1.0).abs() < 0.06,
        "peak at {} m/s, v = f p = {v_res} m/s: {measured:?}",
        speeds[peak]
    );
    assert!(measured[peak] > 4.0 * measured[0], "a resonance: {measured:?}");
    for (v, m) in speeds.iter().zip(&measured) {
        let ratio = v / v_res;
        let linear =
            c1.abs() * ratio * ratio / ((1.0 - ratio * ratio).powi(2) + (2.0 * zeta * ratio).powi(2)).sqrt();
        // Measured within 2 % over the sweep; the bound is 20 %.
        assert!((m / linear - 1.0).abs() < 0.05, "v = {v:.3} m/s: gap {m:e} m, linear {linear:e} m");
    }
}

#[test]
fn regress_the_rough_track_takeoff_flies_and_the_flat_track_is_unchanged() {
    // The irregular track moves the gaps but not the launch; the defaults keep every paper
    // number (the claims test covers them) and an all-zero irregularity changes nothing.
    let rough = load_simulation("takeoff-rough-track", &[]).unwrap().run().unwrap();
    assert_eq!(rough.status, RunStatus::Completed, "{:?}", rough.status);
    let calm = load_simulation("paper-takeoff-calm", &[]).unwrap().run().unwrap();
    let (a, b) = (rough.separation.as_ref().unwrap(), calm.separation.as_ref().unwrap());
    assert!((a.t_s - b.t_s).abs() < 0.05 && (a.ground_speed_m_s - b.ground_speed_m_s).abs() < 0.5);
    let spread = |r: &maglaunch::launch::RunResult| {
        let g: Vec<f64> = r.cart.iter().filter(|o| o.t_s > 0.5 && o.t_s < 2.0).map(|o| o.gaps_m[0]).collect();
        g.windows(2).map(|w| (w[1] - w[0]).abs()).sum::<f64>()
    };
    assert!(spread(&rough) > 2.0 * spread(&calm), "the rough track shakes the supports");
    let zero = ["track.irregularity={}".to_string()];
    let flat = load_simulation("paper-takeoff-calm", &zero).unwrap().run().unwrap();
    assert_eq!(flat.cart, calm.cart, "an irregularity of zeros is the flat track, bit for bit");
}

#[test]
fn analytic_the_motors_normal_force_lowers_the_trim_as_the_support_law_says() {
    // 4 F0 exp(-g / lambda) = W + F_n: the centred cart's trimmed gap with 3 N of attraction.
    let (f0, lambda) = (28.42, 3.131e-3);
    let set: Vec<String> = ["cart.com.x_m=0.0", "motor.thrust_profile=[]", "motor.normal_force_n=3.0"]
        .map(String::from)
        .to_vec();
    let sim = load_simulation("paper-longitudinal", &set).unwrap();
    let weight = sim.cart().unwrap().cart.mass.mass_kg * 9.80665;
    let g = modes(&sim, 0.0).unwrap().trim.gaps_m[0];
    let expect = -lambda * ((weight + 3.0) / (4.0 * f0)).ln();
    assert!((g - expect).abs() < 1e-9, "{g} vs {expect}");
}

#[test]
fn analytic_thrust_ripple_follows_the_pole_pitch() {
    // 20 N with a 5 % ripple over 40 mm poles: at rest a quarter pole from the origin the
    // thrust is 21 N, three quarters 19 N; the cart's first acceleration says so.
    for (x, expect) in [(0.01, 21.0), (0.03, 19.0)] {
        let set: Vec<String> = [
            "motor.thrust_ripple=0.05".to_string(),
            "motor.pole_pitch_m=0.04".into(),
            format!("initial.x_m={x}"),
            "simulation.t_end_s=0.1".into(),
        ]
        .to_vec();
        let run = load_simulation("paper-longitudinal", &set).unwrap().run().unwrap();
        assert!((run.cart[0].thrust_n - expect).abs() < 1e-9, "{} at x = {x}", run.cart[0].thrust_n);
    }
}

#[test]
fn regress_smooth_disturbances_cost_few_rejected_steps() {
    // The mark: rejected steps below 20 % of accepted ones on the rough track and in
    // turbulence (with a raised-cosine joint, a cubic rail table and the elementary step
    // controller 95 %; with the sampled Dryden wind 137 %). Seen: 19 % and 1.5 %.
    for preset in ["takeoff-rough-track", "mc-takeoff-dispersions"] {
        let run = load_simulation(preset, &[]).unwrap().run().unwrap();
        let s = &run.solver;
        let ratio = s.steps_rejected as f64 / s.steps_accepted as f64;
        assert!(ratio < 0.2, "{preset}: {} rejected for {} accepted", s.steps_rejected, s.steps_accepted);
        assert!(s.phases.iter().all(|w| w.rough_model.is_none()), "{preset}: {:?}", s.phases);
    }
}
