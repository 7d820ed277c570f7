//! The landing's approach (issue 27, part 2): the cart waiting levitated, its motor's tracking
//! law bringing the mount point under the UAV, the touchdown on the mount or off it.

use maglaunch::launch::{Event, RunResult, RunStatus};

mod support;

/// The mount point's track x at a cart row (the mount 0.10 m above the reference point: its
/// x moves with the pitch only by 0.10 sin(pitch)).
fn mount_x(o: &maglaunch::launch::Observation, mount_b_m: nalgebra::Vector3<f64>) -> f64 {
    o.state.position_t_m.x + (o.state.attitude * mount_b_m).x
}

fn landing(set: &[&str]) -> RunResult {
    support::run("landing-calm", set)
}

#[test]
fn analytic_the_waiting_cart_floats_at_the_laws_equilibrium_for_its_own_mass() {
    // Before the tracking starts the empty cart levitates at rest: four supports carry its
    // weight, 4 f0 e^(-g/l) = m g, so g = -l ln(m g / (4 f0)) (4.4484 mm for 2.80 kg; loaded
    // with the 1.27 kg UAV, as in the takeoff, 3.3 mm).
    let s = support::scenario("landing-calm", &[]);
    let cfg = s.launch().expect("a launch scenario");
    let (f0, l) = (cfg.levitation.f0_n.unwrap(), cfg.levitation.decay_length_m.unwrap());
    let weight = cfg.cart.mass_kg * cfg.simulation.gravity_m_s2;
    let equilibrium = -l * (weight / (4.0 * f0)).ln();
    let run = landing(&[]);
    let start = run.events.iter().find(|e| e.event == Event::CartTracking).expect("the tracking starts").t_s;
    let waiting: Vec<f64> =
        run.cart.iter().filter(|o| o.t_s > start - 2.0 && o.t_s < start).map(|o| o.gaps_m[0]).collect();
    assert!(waiting.len() > 100);
    for g in &waiting {
        assert!((g - equilibrium).abs() < 2e-7, "gap {g} against the law's {equilibrium}");
    }
    let loaded = -l * ((cfg.cart.mass_kg + cfg.uav.as_ref().unwrap().mass_kg) * 9.80665 / (4.0 * f0)).ln();
    assert!(equilibrium > loaded + 1e-3, "alone it floats higher than loaded: {equilibrium} vs {loaded}");
}

#[test]
fn analytic_the_tracking_law_brings_the_mount_under_the_uav_at_its_speed() {
    let run = landing(&[]);
    assert_eq!(run.status, RunStatus::Completed);
    let mount_b = support::scenario("landing-calm", &[])
        .launch()
        .unwrap()
        .uav
        .as_ref()
        .unwrap()
        .mount
        .position
        .body_m();
    // The law starts where the UAV is 10 m behind the mount point.
    let start = run.events.iter().find(|e| e.event == Event::CartTracking).expect("the tracking starts");
    let (cart, uav) = (
        run.cart.iter().find(|o| o.t_s == start.t_s).expect("a cart row at the start"),
        run.uav.iter().find(|r| r.obs.t_s == start.t_s).expect("a UAV row at the start"),
    );
    let behind = uav.obs.state.position_t_m.x - mount_x(cart, mount_b);
    assert!((behind + 10.0).abs() < 1e-6, "the UAV {behind} m from the mount point at the start");
    // The motor never pushes harder than its limit (the lag follows a clamped command).
    let peak = run.cart.iter().map(|o| o.thrust_n.abs()).fold(0.0, f64::max);
    assert!(peak <= 50.0 + 1e-9 && peak > 45.0, "peak thrust {peak} N: it catches up at its limit");
    // At the touchdown the mount is under the UAV, at its speed, on the mount.
    let t = run.touchdown.as_ref().expect("a touchdown");
    assert!(t.on_mount, "{t:?}");
    assert!(t.along_m.abs() < 0.03 && t.relative_speed_along_m_s.abs() < 0.03, "{t:?}");
    // Down at the flare's sink rate (the cart's own vertical motion is micrometres per second).
    assert!((t.relative_sink_m_s - 0.3).abs() < 0.03, "{t:?}");
    assert!(run.events.iter().any(|e| e.event == Event::Touchdown));
}

#[test]
fn analytic_the_tracking_law_is_its_pid_inside_the_limit_and_bleeds_its_integral_outside() {
    let sim = support::scenario("landing-calm", &[]).build().unwrap();
    let maglaunch::launch::Plan::Landing(l) = &sim.plan else { panic!("a landing") };
    let t = &l.tracking;
    let m = l.cart.cart.mass.mass_kg;
    // The cart at rest at x = 300 m; the UAV at x_u with speed v_u along the track.
    let cart = |x: f64| {
        let mut y = vec![0.0; 14];
        (y[0], y[3]) = (x, 1.0);
        y
    };
    let uav = |x: f64, v: f64| {
        let mut y = vec![0.0; 21];
        (y[0], y[3], y[7]) = (x, 1.0, v);
        y
    };
    // 0.2 m ahead, 0.1 m/s faster, integral 0.05 m s: inside the limit.
    let (e, e_dot, i) = (0.2, 0.1, 0.05);
    let (wn, wi, z) = (t.natural_frequency_rad_s, t.integral_rate_per_s, t.damping_ratio);
    let mount_x = 300.0 + l.mount.position_b_m.x;
    let (thrust, rate) = l.tracking_law(&cart(300.0), &uav(mount_x + e, e_dot), i);
    let expected = m * (wn * wn * (e + wi * i) + 2.0 * z * wn * e_dot);
    assert!((thrust - expected).abs() < 1e-9 && expected.abs() < t.max_thrust_n, "{thrust} vs {expected}");
    assert!((rate - e).abs() < 1e-12, "the integral runs at the error inside the limit");
    // 10 m ahead at 18 m/s: the command saturates and the integral bleeds (back-calculation).
    let (thrust, rate) = l.tracking_law(&cart(300.0), &uav(mount_x + 10.0, 18.0), 0.0);
    assert_eq!(thrust, t.max_thrust_n);
    let unsaturated = m * (wn * wn * 10.0 + 2.0 * z * wn * 18.0);
    let bled = 10.0 + (t.max_thrust_n - unsaturated) * wn / (m * wn * wn * wi);
    assert!((rate - bled).abs() < 1e-9 && rate < 0.0, "windup bled: {rate} vs {bled}");
}

#[test]
fn analytic_the_cart_needs_the_time_its_poles_take() {
    // The law settles in a few times 1/1.5 s: a cart waiting at 100 or 200 m (starting 13 s
    // and more before the touchdown) meets the UAV as well as the preset's at 300 m; one
    // waiting at 350 m starts 4.5 s before and is still 0.29 m behind it: a missed capture.
    for x in ["initial.x_m=100.0", "initial.x_m=200.0"] {
        let t = landing(&[x]).touchdown.expect("a touchdown");
        assert!(t.on_mount && t.along_m.abs() < 0.03, "{x}: {t:?}");
    }
    let late = landing(&["initial.x_m=350.0"]);
    let t = late.touchdown.as_ref().expect("a touchdown");
    assert!(!t.on_mount && t.along_m > 0.15, "{t:?}");
}

#[test]
fn regress_a_motor_too_weak_to_catch_up_misses_the_uav() {
    // 10 N cannot bring the 2.80 kg cart to 18 m/s in time: the UAV comes down ahead of the
    // mount, a missed capture (a failure of the run).
    let run = landing(&["landing.tracking.max_thrust_n=10.0"]);
    let t = run.touchdown.as_ref().expect("the UAV still comes down to the mount's height");
    assert!(!t.on_mount && t.along_m > t.window_along_m, "{t:?}");
    assert!(matches!(run.status, RunStatus::Failed { event: Event::MissedCapture, .. }), "{:?}", run.status);
    assert!(!run.events.iter().any(|e| e.event == Event::Touchdown), "relabelled, not both");
}

#[test]
fn regress_a_landing_that_cannot_be_flown_is_refused_with_every_problem() {
    let s = support::scenario("landing-calm", &[]);
    let bad = support::scenario(
        "landing-calm",
        &[
            "motor.thrust_profile=[{until_s = 1.0, thrust_n = 5.0}]",
            "uav.separation.dwell_s=0.1",
            "landing.tracking.integral_rate_per_s=10.0",
            "landing.window_along_m=-1.0",
        ],
    );
    let e = bad.validate().expect_err("refused").to_string();
    for field in [
        "motor.thrust_profile",
        "uav.separation",
        "landing.tracking.integral_rate_per_s",
        "landing.window_along_m",
    ] {
        assert!(e.contains(field), "{field} not named in: {e}");
    }
    assert!(s.validate().is_ok());
}

#[test]
fn regress_the_wind_presets_come_down_on_the_mount_and_report_what_the_wind_left() {
    // Into 5 m/s the UAV covers the flare at 13 m/s over the track: it sinks at about 13/18 of
    // the 0.3 m/s asked (0.211). Across 3 m/s from 5 m off the line the localiser brings its
    // track within the 8 cm window, but not onto the line: the summary says how far (4.5 cm).
    let head = support::run("landing-headwind", &[]).touchdown.expect("a touchdown");
    assert!(head.on_mount && (head.relative_sink_m_s / (0.3 * 13.0 / 18.0) - 1.0).abs() < 0.05, "{head:?}");
    assert!((head.cart_speed_m_s - 13.0).abs() < 0.5, "the cart meets the UAV at its ground speed: {head:?}");
    let cross = support::run("landing-crosswind", &[]).touchdown.expect("a touchdown");
    assert!(cross.on_mount && cross.across_m.abs() > 0.01 && cross.across_m.abs() < 0.08, "{cross:?}");
}
