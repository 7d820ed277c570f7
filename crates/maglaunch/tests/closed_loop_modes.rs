//! `maglaunch modes` of the UAV under its autopilot (issue 26, item 4): the closed loop's poles
//! against the nonlinear flight's response to a small disturbance from the same trim.

use maglaunch::analysis::modes::{modes, Mode, ModesReport};
use maglaunch::launch::free_flight::{FreeFlight, CONTROLLED_STATE_LEN};
use maglaunch::launch::Plan;
use maglaunch_ode::{solve, Method, Options};
use nalgebra::{Complex, DMatrix};

mod support;

const DT_S: f64 = 0.02;

/// The modes of `takeoff-autopilot-calm`'s UAV under its autopilot, and the UAV.
fn closed_loop() -> (ModesReport, FreeFlight) {
    let sim = support::scenario("takeoff-autopilot-calm", &[]).build().unwrap();
    let report = modes(&sim, 0.0).unwrap();
    let Plan::Takeoff(tk) = &sim.plan else { panic!("a takeoff") };
    (report, tk.alone().clone())
}

/// The nonlinear flight from the trim with `kick` added to the state, sampled every `DT_S`
/// for `span_s`: the states' histories.
fn response(
    r: &ModesReport,
    f: &FreeFlight,
    kick: &[(usize, f64)],
    span_s: f64,
) -> Vec<[f64; CONTROLLED_STATE_LEN]> {
    let mut y0: [f64; CONTROLLED_STATE_LEN] = r.trim_state.clone().try_into().expect("21 states");
    for &(i, dx) in kick {
        y0[i] += dx;
    }
    let t0 = r.trim.at_t_s;
    let n = (span_s / DT_S) as usize;
    let times: Vec<f64> = (0..n).map(|k| t0 + k as f64 * DT_S).collect();
    let opts = Options::new(Method::Dop853, 1e-11, 1e-13);
    let sol = solve(f, opts, t0, y0, t0 + span_s, &times).unwrap();
    assert_eq!(sol.samples.len(), n, "no terminal event on the way");
    sol.samples.into_iter().map(|(_, y)| y).collect()
}

/// The continuous-time poles in the sampled signal `x` (step `DT_S`), by the matrix pencil
/// method (Hua and Sarkar, IEEE Trans. ASSP 38(5), 1990): the signal's Hankel matrix, its
/// dominant right singular vectors, the eigenvalues of the shifted pencil.
fn matrix_pencil(x: &[f64]) -> Vec<Complex<f64>> {
    let n = x.len();
    let l = n / 3;
    let hankel = DMatrix::from_fn(n - l, l + 1, |i, j| x[i + j]);
    let svd = hankel.svd(false, true);
    let mut order: Vec<usize> = (0..svd.singular_values.len()).collect();
    order.sort_by(|&a, &b| svd.singular_values[b].total_cmp(&svd.singular_values[a]));
    let top = svd.singular_values[order[0]];
    let m = order.iter().take_while(|&&k| svd.singular_values[k] > 1e-7 * top).count().min(16);
    let v_t = svd.v_t.expect("right singular vectors");
    let v = DMatrix::from_fn(l + 1, m, |i, j| v_t[(order[j], i)]);
    let (v1, v2) = (v.rows(0, l).into_owned(), v.rows(1, l).into_owned());
    let pencil = v1.pseudo_inverse(1e-12).unwrap() * v2;
    pencil.complex_eigenvalues().iter().map(|z| z.ln() / DT_S).collect()
}

/// The pole of `found` nearest the mode `(frequency, damping)`: its relative errors in both.
fn nearest(found: &[Complex<f64>], f_hz: f64, zeta: f64) -> (f64, f64) {
    let wn = 2.0 * std::f64::consts::PI * f_hz / (1.0 - zeta * zeta).sqrt();
    let target = Complex::new(-zeta * wn, 2.0 * std::f64::consts::PI * f_hz);
    let p = found
        .iter()
        .filter(|p| p.im > 0.0)
        .min_by(|a, b| (*a - target).norm().total_cmp(&(*b - target).norm()))
        .unwrap();
    let (f, z) = (p.im / (2.0 * std::f64::consts::PI), -p.re / p.norm());
    ((f - f_hz).abs() / f_hz, (z - zeta).abs() / zeta)
}

/// Every mode of `modes` has a pole of `found` within 3 % in frequency and damping.
fn assert_rings_at(found: &[Complex<f64>], modes: &[&Mode]) {
    for m in modes {
        let (df, dz) = nearest(found, m.frequency_hz, m.damping_ratio);
        assert!(
            df < 0.03 && dz < 0.03,
            "{:?}: {} Hz, zeta {}: off by {df:.4}, {dz:.4}; {found:?}",
            m.name,
            m.frequency_hz,
            m.damping_ratio
        );
    }
}

fn mode<'a>(r: &'a ModesReport, name: &str) -> &'a Mode {
    r.modes
        .iter()
        .filter(|m| m.name == Some(name))
        .max_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz))
        .unwrap()
}

#[test]
fn xval_closed_loop_poles_ring_in_the_nonlinear_flight() {
    let (r, f) = closed_loop();
    assert!(r.trim.residual < 1e-9, "{:?}", r.trim);
    // The trim is the autopilot's: level at its 30 m, at its 18 m/s, every rate at rest.
    assert!((r.trim.height_m - 30.0).abs() < 1e-12 && (r.trim.airspeed_m_s.unwrap() - 18.0).abs() < 1e-9);
    let still = response(&r, &f, &[], 2.0);
    let drift = still
        .iter()
        .flat_map(|y| [y[2] + 30.0, y[7] - still[0][7], y[11]])
        .fold(0.0_f64, |m, d| m.max(d.abs()));
    assert!(drift < 1e-6, "the trim holds in the nonlinear flight: {drift}");
    // Longitudinal: a 0.2 m/s kick in w (0.6 deg of alpha); the pitch rate rings with the short
    // period and the slower altitude-airspeed oscillation.
    let lon = response(&r, &f, &[(9, 0.2)], 8.0);
    let q: Vec<f64> = lon.iter().map(|y| y[11]).collect();
    let poles = matrix_pencil(&q);
    let lon_modes: Vec<_> = ["short_period", "phugoid"].iter().map(|n| mode(&r, n)).collect();
    assert_rings_at(&poles, &lon_modes);
    // Lateral: a 0.2 m/s kick in v (0.6 deg of sideslip); the roll rate rings with the Dutch
    // roll and the roll loop's oscillation.
    let lat = response(&r, &f, &[(8, 0.2)], 8.0);
    let p: Vec<f64> = lat.iter().map(|y| y[10]).collect();
    let poles = matrix_pencil(&p);
    let lateral: Vec<_> = r.modes.iter().filter(|m| m.name == Some("dutch_roll")).collect();
    assert_eq!(lateral.len(), 2, "{:?}", r.modes);
    assert_rings_at(&poles, &lateral);
}

#[test]
fn regress_the_autopilots_loops_have_margins_and_a_stable_closed_loop() {
    let (r, _) = closed_loop();
    let names: Vec<&str> = r.loops.iter().map(|l| l.channel).collect();
    assert_eq!(names, ["elevator", "aileron", "throttle"], "no yaw damper in the preset: no rudder loop");
    for l in &r.loops {
        let pm = l.phase_margin_deg.expect("every loop crosses 0 dB");
        assert!(pm > 30.0, "{l:?}");
        assert!(l.gain_margin_db.is_none_or(|g| g > 6.0), "{l:?}");
    }
    assert!(
        r.modes.iter().all(|m| m.kind != "divergence" && (m.kind == "neutral" || m.eigenvalue_re < 0.0)),
        "{:?}",
        r.modes
    );
    // The actuators' and integrals' states are in the state; the uncontrolled glide has 12.
    assert_eq!(r.state_names.len(), 20);
    assert_eq!(r.a_matrix.len(), 20);
}

#[test]
fn xval_the_designed_preset_flies_the_short_period_its_design_placed() {
    use maglaunch::analysis::pitch_design::{place_short_period, DesignError};
    let sim = support::scenario("takeoff-autopilot-calm", &[]).build().unwrap();
    let d = place_short_period(&sim, 0.65, 18.0).unwrap();
    let (re, im) = d.after;
    assert!(
        (re + 0.65 * 18.0).abs() < 1e-6 && (im - 18.0 * (1.0f64 - 0.65 * 0.65).sqrt()).abs() < 1e-6,
        "{d:?}"
    );
    // The preset carries the design's gains to their 4 printed digits.
    let scenario = support::scenario("takeoff-autopilot-designed", &[]);
    let cfg = scenario.launch().unwrap();
    let pitch = &cfg.uav.as_ref().unwrap().autopilot.as_ref().unwrap().pitch;
    assert!((pitch.kp - d.kp).abs() <= 5e-5 && (pitch.kd - d.kd).abs() <= 5e-6, "{pitch:?} vs {d:?}");
    // Its closed loop has the short period there (to what 4 digits of the gains allow).
    let designed =
        modes(&support::scenario("takeoff-autopilot-designed", &[]).build().unwrap(), 0.0).unwrap();
    let sp = mode(&designed, "short_period");
    assert!(
        (sp.damping_ratio - 0.65).abs() < 2e-3
            && (sp.natural_frequency_hz * std::f64::consts::TAU - 18.0).abs() < 0.05,
        "{sp:?}"
    );
    // Placing the pair where the gains already put it changes nothing.
    let before = mode(&modes(&sim, 0.0).unwrap(), "short_period").clone();
    let wn = before.natural_frequency_hz * std::f64::consts::TAU;
    let same = place_short_period(&sim, before.damping_ratio, wn).unwrap();
    assert!(
        same.iterations <= 1 && (same.kp - 0.5).abs() < 1e-6 && (same.kd - 0.05).abs() < 1e-7,
        "{same:?}"
    );
    // A target no positive gains reach, and one that is no target, are refused.
    assert!(matches!(place_short_period(&sim, 0.7, 15.0), Err(DesignError::NoConvergence { .. })));
    assert!(matches!(place_short_period(&sim, 1.2, 18.0), Err(DesignError::Target { .. })));
    // The designed launch climbs out.
    let run = support::run("takeoff-autopilot-designed", &[]);
    assert_eq!(run.climb_out.as_ref().unwrap().verdict, "complete");
}
