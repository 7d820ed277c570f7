//! Trim and modes of the cart against independent numbers: the heave frequency from the
//! support law's slope, the damping ratio the scenario states, and the lateral modes against
//! time responses of the full nonlinear model.

use maglaunch::analysis::modes::{modes, Mode};
use maglaunch::launch::metrics::CartMetrics;
use maglaunch::scenario::load_simulation;
use std::f64::consts::PI;

fn sim(preset: &str, set: &[&str]) -> maglaunch::launch::Simulation {
    load_simulation(preset, &set.iter().map(|s| s.to_string()).collect::<Vec<_>>()).unwrap()
}

fn mode<'a>(modes: &'a [Mode], motion: &str) -> &'a Mode {
    modes
        .iter()
        .find(|m| m.kind == "oscillatory" && m.main_motion() == motion)
        .unwrap_or_else(|| panic!("no {motion} mode in {modes:#?}"))
}

#[test]
fn analytic_heave_frequency_is_the_support_laws_and_its_damping_the_scenarios() {
    // The centred cart on the closed-form ZFC law, after the thrust ends (t = 2.5 s): heave is
    // decoupled, with four supports of stiffness k = F0/lambda exp(-g/lambda) at the trimmed
    // gap: f_n = sqrt(4 k / m) / (2 pi); the damping coefficient was set for zeta = 0.061.
    let s = sim("paper-longitudinal", &["cart.com.x_m=0.0"]);
    let r = modes(&s, 2.5).unwrap();
    let g = r.trim.gaps_m[0];
    assert!(r.trim.gaps_m.iter().all(|x| (x - g).abs() < 1e-9), "level: {:?}", r.trim.gaps_m);
    let (f0, lambda) = (28.42, 3.131e-3);
    let mass = s.cart().unwrap().cart.mass.mass_kg;
    assert!((4.0 * f0 * (-g / lambda).exp() - mass * 9.80665).abs() < 1e-6, "the trim carries the weight");
    let k = f0 / lambda * (-g / lambda).exp();
    let f_n = (4.0 * k / mass).sqrt() / (2.0 * PI);
    let heave = mode(&r.modes, "heave");
    assert!(
        (heave.natural_frequency_hz / f_n - 1.0).abs() < 1e-4,
        "{} Hz vs {f_n} Hz",
        heave.natural_frequency_hz
    );
    assert!((heave.damping_ratio / 0.061 - 1.0).abs() < 1e-3, "zeta {}", heave.damping_ratio);
    assert!(heave.dominant[0].1 > 0.99);
    assert!(r.trim.track_accel_m_s2.abs() < 1e-12, "no thrust at 2.5 s");
}

#[test]
fn analytic_the_trim_carries_the_offset_com_as_the_paper_says() {
    // The paper's settled pitch under a 0.1 m forward CoM: -0.005 rad, front supports lower.
    let r = modes(&sim("paper-longitudinal", &[]), 2.5).unwrap();
    assert!((r.trim.pitch_rad / -0.005 - 1.0).abs() < 0.02, "pitch {}", r.trim.pitch_rad);
    assert!(r.trim.gaps_m[0] < r.trim.gaps_m[2]);
    assert!(r.trim.residual < 1e-9 && r.trim.iterations > 0);
}

/// The period of `y` (zero crossings, after the first quarter period).
fn period_of_lateral(preset: &str, set: &[&str]) -> f64 {
    let run = sim(preset, set).run().unwrap();
    CartMetrics::of(&run).unwrap().lateral.expect("a lateral oscillation").period_s
}

#[test]
fn xval_lateral_modes_match_small_time_responses_of_the_nonlinear_model() {
    // A 0.1 mm lateral offset, no thrust: the linear sway mode's period against the run's
    // (zero crossings over 2 s), for both pinning models. The reduced model's sway and yaw
    // modes lie close (2.66 and 2.79 Hz) and beat; the response's period is their mix: 3 %.
    for pinning in ["reduced", "full"] {
        let set = [
            &format!("levitation.field.lateral_pinning={pinning}")[..],
            "motor.thrust_profile=[]",
            "initial.lateral_offset_m=0.0001",
        ];
        let r = modes(&sim("paper-lateral", &set), 0.0).unwrap();
        let sway = mode(&r.modes, "sway");
        let linear = 1.0 / sway.frequency_hz;
        let response = period_of_lateral("paper-lateral", &set);
        assert!((response / linear - 1.0).abs() < 0.03, "{pinning}: response {response} s, mode {linear} s");
    }
}

#[test]
fn regress_reduced_pinning_has_a_slowly_growing_mode_and_full_pinning_none() {
    // Under the 20 N of the lateral run's first second, the reduced model (not conservative)
    // has one growing mode, the yaw-sway one (zeta -1.4e-4); the full model's modes all decay
    // (zeta >= 0.008) through their coupling with the damped heave.
    let reduced = modes(&sim("paper-lateral", &[]), 0.0).unwrap();
    let full = modes(&sim("paper-lateral", &["levitation.field.lateral_pinning=full"]), 0.0).unwrap();
    let growing = |r: &maglaunch::analysis::modes::ModesReport| {
        r.modes.iter().filter(|m| m.kind == "oscillatory" && m.damping_ratio < 0.0).count()
    };
    assert_eq!(growing(&reduced), 1, "{:#?}", reduced.modes);
    let grows = reduced.modes.iter().find(|m| m.damping_ratio < 0.0).unwrap();
    assert_eq!(grows.main_motion(), "yaw");
    assert_eq!(growing(&full), 0, "{:#?}", full.modes);
    assert!(full.modes.iter().filter(|m| m.kind == "oscillatory").all(|m| m.damping_ratio > 0.008));
    let sway = |r: &maglaunch::analysis::modes::ModesReport| mode(&r.modes, "sway").frequency_hz;
    assert!(sway(&full) > 3.0 * sway(&reduced), "full pinning guides far more stiffly");
}

/// The linearised stiffness `K = -M A21` of the cart at rest (no thrust), in body axes: forces
/// and moments against displacements and rotations. For loads that derive from a potential
/// it is that potential's Hessian: symmetric.
fn stiffness(set: &[&str]) -> nalgebra::Matrix6<f64> {
    let s = sim("paper-lateral", set);
    let r = modes(&s, 3.0).unwrap();
    let body = &s.cart().unwrap().cart.mass;
    let (m, rg) = (body.mass_kg, body.com_b_m);
    let mut m6 = nalgebra::Matrix6::zeros();
    m6.fixed_view_mut::<3, 3>(0, 0).copy_from(&(nalgebra::Matrix3::identity() * m));
    m6.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-m * rg.cross_matrix()));
    m6.fixed_view_mut::<3, 3>(3, 0).copy_from(&(m * rg.cross_matrix()));
    m6.fixed_view_mut::<3, 3>(3, 3).copy_from(&body.inertia_ref_kg_m2);
    // Rows 6..12 of A (v', w') against columns 0..6 (r_t, dtheta); r_t to body axes at the
    // trim attitude.
    let a21 = nalgebra::Matrix6::from_fn(|i, j| r.a_matrix[6 + i][j]);
    let rot = nalgebra::UnitQuaternion::from_euler_angles(r.trim.roll_rad, r.trim.pitch_rad, r.trim.yaw_rad);
    let mut t = nalgebra::Matrix6::identity();
    t.fixed_view_mut::<3, 3>(0, 0).copy_from(rot.to_rotation_matrix().matrix());
    -(m6 * a21 * t)
}

/// Asymmetry of the sway-roll-yaw block of `k` (rows/columns y, roll, yaw), relative to its
/// size, with rotations measured as the displacement they give over 0.1 m (N/m throughout).
fn lateral_asymmetry(k: &nalgebra::Matrix6<f64>) -> f64 {
    let idx = [1, 3, 5];
    let scale = [1.0, 10.0, 10.0];
    let b = nalgebra::Matrix3::from_fn(|i, j| k[(idx[i], idx[j])] * scale[i] * scale[j]);
    (b - b.transpose()).norm() / b.norm()
}

#[test]
fn analytic_full_pinning_is_conservative_and_reduced_pinning_is_not() {
    // The full model's loads are -grad(U - m.B) and m x B: one potential, so its stiffness is
    // symmetric (to the finite differences' 1e-6). The reduced model keeps the torque m x B
    // (which changes with the lateral position through B_y) but not the lateral force
    // m dB_w/du it would pair with: the sway-roll coupling is one-sided, K is asymmetric,
    // and no potential exists; its undamped motion need not conserve energy.
    let full = lateral_asymmetry(&stiffness(&["levitation.field.lateral_pinning=full"]));
    let reduced = lateral_asymmetry(&stiffness(&["levitation.field.lateral_pinning=reduced"]));
    assert!(full < 1e-5, "full: asymmetry {full:e}");
    assert!(reduced > 0.05, "reduced: asymmetry {reduced:e}");
}

/// The free flight started from the UAV's trim, with body rates `rates_deg_s`.
fn glide_from_trim(
    r: &maglaunch::analysis::modes::ModesReport,
    rates_deg_s: [f64; 3],
    t_end_s: f64,
) -> maglaunch::launch::RunResult {
    let (v, alpha, theta) = (r.trim.airspeed_m_s.unwrap(), r.trim.alpha_rad.unwrap(), r.trim.pitch_rad);
    let (u, w) = (v * alpha.cos(), v * alpha.sin());
    let (vx, vh) = (theta.cos() * u + theta.sin() * w, theta.sin() * u - theta.cos() * w);
    let set = [
        format!("free_flight.velocity_m_s=[{vx}, 0.0, {vh}]"),
        format!("free_flight.pitch_deg={}", theta.to_degrees()),
        format!("free_flight.rates_deg_s=[{}, {}, {}]", rates_deg_s[0], rates_deg_s[1], rates_deg_s[2]),
        format!("simulation.t_end_s={t_end_s}"),
        "simulation.output_rate_hz=100".to_string(),
    ];
    load_simulation("free-flight-glide", &set).unwrap().run().unwrap()
}

#[test]
fn xval_uav_modes_against_time_responses_of_the_nonlinear_glide() {
    let s = sim("free-flight-glide", &[]);
    let r = modes(&s, 0.0).unwrap();
    let named = |n: &str| {
        r.modes.iter().find(|m| m.name == Some(n)).unwrap_or_else(|| panic!("no {n}: {:#?}", r.modes))
    };
    for n in ["short_period", "phugoid", "dutch_roll", "roll_subsidence", "spiral"] {
        named(n);
    }
    // A glide from the trim holds it: the trim is the nonlinear model's equilibrium (an
    // angle of attack 0.01 rad off would start a short period of ~0.01 rad/s).
    let still = glide_from_trim(&r, [0.0; 3], 5.0);
    let last = still.uav.last().unwrap();
    let v = last.obs.state.velocity_b_m_s;
    // (Only the density's rise over the 10 m of descent moves it: 5e-4 in speed.)
    assert!((v.norm() / r.trim.airspeed_m_s.unwrap() - 1.0).abs() < 1e-3, "{}", v.norm());
    assert!(last.obs.state.omega_b_rad_s.norm() < 1e-4);
    // A small pitch and roll rate kick: the body velocities and rates of the nonlinear run
    // against x' = drift + A x (RK4; the drift is the glide's descent, through which the
    // density rises) from the same start, over 20 s, within 3 % of each one's swing.
    let kick = [2.0, 2.0, 0.0];
    let run = glide_from_trim(&r, kick, 20.0);
    let n = r.a_matrix.len();
    let a = nalgebra::DMatrix::from_fn(n, n, |i, j| r.a_matrix[i][j]);
    let drift = nalgebra::DVector::from_column_slice(&r.drift);
    let mut x = nalgebra::DVector::zeros(n);
    x[9] = kick[0].to_radians();
    x[10] = kick[1].to_radians();
    let v0 = r.trim.airspeed_m_s.unwrap();
    let trim_b = [v0 * r.trim.alpha_rad.unwrap().cos(), 0.0, v0 * r.trim.alpha_rad.unwrap().sin()];
    let (h, mut k) = (1e-3, 0usize);
    let mut worst = [0.0_f64; 6];
    let mut swing = [0.0_f64; 6];
    for row in &run.uav {
        while (k as f64) * h < row.obs.t_s - 1e-12 {
            let f = |x: &nalgebra::DVector<f64>| &drift + &a * x;
            let k1 = f(&x);
            let k2 = f(&(&x + &k1 * (h / 2.0)));
            let k3 = f(&(&x + &k2 * (h / 2.0)));
            let k4 = f(&(&x + &k3 * h));
            x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
            k += 1;
        }
        let s = &row.obs.state;
        let got = [
            s.velocity_b_m_s.x - trim_b[0],
            s.velocity_b_m_s.y,
            s.velocity_b_m_s.z - trim_b[2],
            s.omega_b_rad_s.x,
            s.omega_b_rad_s.y,
            s.omega_b_rad_s.z,
        ];
        for i in 0..6 {
            worst[i] = worst[i].max((got[i] - x[6 + i]).abs());
            swing[i] = swing[i].max(x[6 + i].abs());
        }
    }
    for i in 0..6 {
        assert!(
            worst[i] < 0.03 * swing[i],
            "state {}: {:e} against a swing of {:e}",
            6 + i,
            worst[i],
            swing[i]
        );
    }
    // The phugoid's period in the nonlinear speed: the kicked glide's speed less the unkicked
    // one's (which drifts with the density), its crossings over 40 s.
    let long = glide_from_trim(&r, [0.0, 2.0, 0.0], 40.0);
    let base = glide_from_trim(&r, [0.0; 3], 40.0);
    assert_eq!(long.uav.len(), base.uav.len());
    let t: Vec<f64> = long.uav.iter().map(|u| u.obs.t_s).collect();
    let du: Vec<f64> = long
        .uav
        .iter()
        .zip(&base.uav)
        .map(|(k, b)| k.obs.state.velocity_b_m_s.norm() - b.obs.state.velocity_b_m_s.norm())
        .collect();
    let crossings: Vec<f64> = (1..du.len())
        .filter(|&i| t[i] > 2.0 && du[i - 1] * du[i] < 0.0)
        .map(|i| t[i - 1] + (t[i] - t[i - 1]) * du[i - 1] / (du[i - 1] - du[i]))
        .collect();
    assert!(crossings.len() >= 6, "{crossings:?}");
    let period = 2.0 * (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
    let phugoid = 1.0 / named("phugoid").frequency_hz;
    assert!((period / phugoid - 1.0).abs() < 0.03, "phugoid: response {period} s, mode {phugoid} s");
}
