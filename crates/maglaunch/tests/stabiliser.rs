//! Active lateral stabilisation (`models::stabiliser`, preset `lateral-stabilised`): the
//! paper's 2 mm lateral case settles, within the force limit; the linearised closed loop
//! (`maglaunch modes`, with the actuators' states) predicts the nonlinear response; the
//! lateral limit with the stabiliser beside the passive one.

use maglaunch::analysis::envelope::{find_limit, EnvelopeSpec};
use maglaunch::analysis::modes::modes;
use maglaunch::launch::metrics::CartMetrics;
use maglaunch::launch::RunStatus;
use maglaunch::scenario::{load_simulation, Scenario};

mod support;
use support::run;

#[test]
fn xval_the_stabiliser_settles_the_papers_lateral_case_within_its_force_limit() {
    let active = run("lateral-stabilised", &[]);
    assert_eq!(active.status, RunStatus::Completed);
    let m = CartMetrics::of(&active).unwrap();
    let s = m.stabiliser.expect("the stabiliser's metrics");
    assert!(s.settling_time_s < 0.5, "settles in {} s", s.settling_time_s);
    assert!(s.final_lateral_m < 1e-6, "{} m left", s.final_lateral_m);
    assert!(s.peak_force_n > 0.1 && s.peak_force_n <= 5.0, "{} N", s.peak_force_n);
    // Without it, the same case keeps oscillating at 2 mm (the paper's "not damped").
    let passive = CartMetrics::of(&run("paper-lateral", &[])).unwrap();
    assert!(passive.stabiliser.is_none());
    let last = |m: &CartMetrics| m.lateral.map_or(0.0, |l| l.amplitude_m);
    assert!(last(&passive) > 1.5e-3, "passive amplitude {}", last(&passive));
    // A drive of 0.05 N saturates: its peak is the limit, and the offset takes longer to go.
    let weak = CartMetrics::of(&run("lateral-stabilised", &["stabiliser.force_limit_n=0.05"])).unwrap();
    let w = weak.stabiliser.unwrap();
    assert!((w.peak_force_n - 0.05).abs() < 1e-3, "saturated at {} N", w.peak_force_n);
    assert!(
        w.settling_time_s > 2.0 * s.settling_time_s,
        "{} s vs {} s",
        w.settling_time_s,
        s.settling_time_s
    );
}

#[test]
fn xval_the_linearised_closed_loop_predicts_a_small_nonlinear_response() {
    for law in ["pd", "lqr"] {
        closed_loop_against_its_linearisation(law);
    }
}

fn closed_loop_against_its_linearisation(law: &str) {
    // From the trim (no thrust), a 0.1 mm lateral step: y(t) of the nonlinear run against
    // x' = A x from the same start (RK4, 0.1 ms), over 1 s; the modes are the eigenvalues of
    // that A, so agreement checks them (two close sway-yaw modes and the actuators' lags mix:
    // a fitted single frequency would not).
    let law = format!("stabiliser.law={law}");
    let set = ["motor.thrust_profile=[]", "simulation.output_rate_hz=1000", law.as_str()];
    let sim = load_simulation("lateral-stabilised", &set.map(String::from)).unwrap();
    let r = modes(&sim, 0.0).unwrap();
    let dy = 1e-4;
    let start = [
        format!("initial.height_m={}", r.trim.height_m),
        format!("initial.pitch_deg={}", r.trim.pitch_rad.to_degrees()),
        format!("initial.lateral_offset_m={dy}"),
    ];
    let all: Vec<String> = set.iter().map(|s| s.to_string()).chain(start).collect();
    let nonlinear = load_simulation("lateral-stabilised", &all).unwrap().run().unwrap();
    let n = r.a_matrix.len();
    let a = nalgebra::DMatrix::from_fn(n, n, |i, j| r.a_matrix[i][j]);
    let mut x = nalgebra::DVector::zeros(n);
    x[1] = dy;
    let h = 1e-4;
    let mut worst: f64 = 0.0;
    let mut k = 0;
    for o in nonlinear.cart.iter().filter(|o| o.t_s <= 1.0) {
        while (k as f64) * h < o.t_s - 1e-12 {
            let k1 = &a * &x;
            let k2 = &a * (&x + &k1 * (h / 2.0));
            let k3 = &a * (&x + &k2 * (h / 2.0));
            let k4 = &a * (&x + &k3 * h);
            x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
            k += 1;
        }
        worst = worst.max((o.state.position_t_m.y - x[1]).abs());
    }
    assert!(worst < 0.01 * dy, "{law}: linear and nonlinear y differ by {worst:e} m of a {dy:e} m step");
    let oscillatory =
        r.modes.iter().filter(|m| m.kind == "oscillatory" && m.main_motion() != "heave").count();
    assert!(oscillatory >= 3);
    assert!(r.modes.iter().any(|m| m.kind == "subsidence"), "the actuators' lags are modes too");
}

#[test]
fn regress_the_lateral_limit_with_the_stabiliser_beside_the_passive_one() {
    // Over 20 s the passive cart derails from 4.36 mm (a slow yaw instability); stabilised,
    // every offset passes up to where the supports start beyond their Meissner limit u_b.
    let spec = EnvelopeSpec {
        scan_points: 11,
        run_length_s: Some(20.0),
        ..EnvelopeSpec::new("initial.lateral_offset_m", 0.004, 0.006, 1e-5)
    };
    let base = |name: &str| maglaunch::batch::Base::new(Scenario::load(name, &[]).unwrap()).unwrap();
    let passive = find_limit(&base("paper-lateral"), &spec).unwrap();
    let active = find_limit(&base("lateral-stabilised"), &spec).unwrap();
    assert!((passive.limit - 4.356e-3).abs() < 2e-5, "passive {}", passive.limit);
    assert!((active.limit - 5.697e-3).abs() < 2e-5, "stabilised {}", active.limit);
    let fail = active.runs.iter().find(|r| r.value == active.bracket[1]).unwrap();
    assert!(
        fail.outcome.starts_with("derail at 0.0000"),
        "fails only where it starts derailed: {}",
        fail.outcome
    );
}

#[test]
fn xval_the_lqr_design_poles_are_those_of_the_simulated_closed_loop() {
    // With a drive 200 times faster than the loop (1e4 Hz), the simulated closed loop's
    // lateral modes (`modes`, full coupled model) are the design's poles eig(A - B K).
    use maglaunch::control::{linear::cart_linearisation, lqr::lateral_model};
    use maglaunch::models::stabiliser::ControlLaw;
    let set: Vec<String> = ["stabiliser.law=lqr", "stabiliser.bandwidth_hz=10000"].map(String::from).to_vec();
    let sim = load_simulation("lateral-stabilised", &set).unwrap();
    let d = sim.cart().unwrap();
    let st = d.models.stabiliser.as_ref().unwrap();
    let ControlLaw::Gain(k) = &st.law else { panic!("an LQR law") };
    let mut bare = d.clone();
    bare.models.stabiliser = None;
    let (a, y0) = cart_linearisation(&bare, &sim.initial_state, 0.0).unwrap();
    let (a_lat, b) = lateral_model(&bare, &a, &y0, &st.points_b_m);
    let mut design: Vec<f64> =
        (a_lat - b * k).complex_eigenvalues().iter().filter(|l| l.im > 1e-6).map(|l| l.im).collect();
    design.sort_by(f64::total_cmp);
    let r = modes(&sim, 0.0).unwrap();
    let lateral = |m: &&maglaunch::analysis::modes::Mode| {
        m.kind == "oscillatory" && ["sway", "yaw", "roll"].contains(&m.main_motion())
    };
    let mut flown: Vec<f64> = r.modes.iter().filter(lateral).map(|m| m.eigenvalue_im).collect();
    flown.sort_by(f64::total_cmp);
    assert_eq!(design.len(), flown.len(), "{design:?} {flown:?}");
    for (dsg, fl) in design.iter().zip(&flown) {
        assert!((fl / dsg - 1.0).abs() < 0.02, "design {dsg} rad/s, flown {fl} rad/s");
    }
    // The LQR loop settles faster than the PD preset, within the same force limit.
    let lqr =
        CartMetrics::of(&run("lateral-stabilised", &["stabiliser.law=lqr"])).unwrap().stabiliser.unwrap();
    let pd = CartMetrics::of(&run("lateral-stabilised", &[])).unwrap().stabiliser.unwrap();
    assert!(lqr.settling_time_s < pd.settling_time_s && lqr.peak_force_n <= 5.0 + 1e-9, "{lqr:?} {pd:?}");
    // A PD start that does not stabilise cannot start the design: a clear error.
    let bad = Scenario::load(
        "lateral-stabilised",
        &["stabiliser.law=lqr".into(), "stabiliser.kp_n_m=0".into(), "stabiliser.kd_n_s_m=0".into()],
    )
    .unwrap()
    .build();
    let e = bad.map(|_| ()).unwrap_err().to_string();
    assert!(e.contains("stabiliser.law") && e.contains("do not stabilise"), "{e}");
}
