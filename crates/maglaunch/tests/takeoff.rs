//! The UAV takeoff presets (paper section 5): separation in calm air against the paper's
//! numbers, the wind trends, the flight after separation, the mount force and the gust.

use maglaunch::launch::{RunResult, RunStatus};
use maglaunch::scenario::load_simulation;

fn run(preset: &str) -> RunResult {
    load_simulation(preset, &[]).unwrap().run().unwrap()
}

#[test]
fn xval_calm_takeoff_separates_at_the_papers_time_speed_and_distance() {
    // Paper 5.1: 2.2 s, 24 m/s, 28 m. Ours carries the cart's pitch under the UAV's pitching
    // moment and drag (the paper's rule does not): 1-3 % early. Tolerances 3 %, 3 %, 4 %.
    let r = run("paper-takeoff-calm");
    assert_eq!(r.status, RunStatus::Completed);
    let s = r.separation.expect("the UAV separates");
    assert_eq!(s.reason, maglaunch::launch::SeparationReason::Lift);
    assert!((s.t_s / 2.2 - 1.0).abs() < 0.03, "t {}", s.t_s);
    assert!((s.ground_speed_m_s / 24.0 - 1.0).abs() < 0.03, "v {}", s.ground_speed_m_s);
    assert!((s.distance_m / 28.0 - 1.0).abs() < 0.04, "x {}", s.distance_m);
    // The magnetic launcher's gentle ride: about 1.1 g on average, 1.25 g at most.
    assert!(s.peak_accel_g < 1.5 && s.mean_accel_g > 1.0, "{s:?}");
    assert_eq!(r.uav.len(), r.cart.len());
}

#[test]
fn analytic_mount_force_carries_the_weight_at_rest_and_vanishes_at_separation() {
    let r = run("paper-takeoff-calm");
    let w = 1.27 * 9.80665;
    // At rest the cradle carries the weight, up to the small vertical acceleration of a cart
    // released 0.002 mm off its exact equilibrium (0.1 %).
    assert!((r.uav[0].mount_normal_force_n - w).abs() < 1e-2 * w, "{} vs {w}", r.uav[0].mount_normal_force_n);
    let t_sep = r.separation.unwrap().t_s;
    let at_sep = r.uav.iter().rfind(|u| u.attached).unwrap();
    assert!(
        (at_sep.obs.t_s - t_sep).abs() < 1e-9 && at_sep.mount_normal_force_n.abs() < 1e-6,
        "{}",
        at_sep.mount_normal_force_n
    );
    assert!(r.uav.iter().filter(|u| u.obs.t_s > t_sep).all(|u| !u.attached && u.mount_normal_force_n == 0.0));
}

#[test]
fn xval_wind_trends_of_figure_15() {
    // Paper 5.1: a headwind separates sooner, shorter and at a lower ground speed; a tailwind
    // later and longer; the airspeed at separation is the same (lift = weight).
    let (calm, head, tail) =
        (run("paper-takeoff-calm"), run("paper-takeoff-headwind"), run("paper-takeoff-tailwind"));
    let [c, h, t] = [&calm, &head, &tail].map(|r| r.separation.unwrap());
    assert!(h.t_s < c.t_s && h.distance_m < c.distance_m && h.ground_speed_m_s < c.ground_speed_m_s);
    assert!(t.t_s > c.t_s && t.distance_m > c.distance_m && t.ground_speed_m_s > c.ground_speed_m_s);
    assert!((h.airspeed_m_s - c.airspeed_m_s).abs() < 0.05 && (t.airspeed_m_s - c.airspeed_m_s).abs() < 0.05);
}

#[test]
fn analytic_unpowered_uav_climbs_and_slows_after_separation() {
    let r = run("paper-takeoff-calm");
    let t_sep = r.separation.unwrap().t_s;
    let after: Vec<_> = r.uav.iter().filter(|u| u.obs.t_s >= t_sep).collect();
    let h = |u: &&maglaunch::launch::UavRow| -u.obs.state.position_t_m.z;
    let top = after.iter().map(h).fold(f64::NEG_INFINITY, f64::max);
    assert!(top > h(&after[0]) + 5.0, "climbs: {top}");
    assert!(
        after.last().unwrap().obs.velocity_t_m_s.norm() < after[0].obs.velocity_t_m_s.norm() - 5.0,
        "slows"
    );
    // Energy: with no thrust, kinetic + potential energy can only fall (drag).
    let g = 9.80665;
    let e = |u: &&maglaunch::launch::UavRow| 0.5 * u.obs.velocity_t_m_s.norm_squared() + g * h(u);
    assert!(after.windows(2).all(|w| e(&w[1]) <= e(&w[0]) + 1e-6), "specific energy never rises");
}

#[test]
fn xval_levitation_force_follows_the_gust_with_cart_lift() {
    // Paper Fig. 17b: with a lift area the cart's levitation force moves with the gust: a
    // tailwind gust lowers the cart's airspeed, so less lift and more levitation force.
    let (calm, gust) = (run("paper-takeoff-calm"), run("paper-gust-tailwind"));
    let at = |r: &RunResult, t: f64| r.cart.iter().find(|o| o.t_s >= t).unwrap().levitation_force_n();
    let during = at(&gust, 2.8) - at(&gust, 2.25);
    assert!(during > 0.01, "levitation force change at the gust peak {during} N");
    let calm_change = at(&calm, 2.8) - at(&calm, 2.25);
    assert!(calm_change.abs() < during, "calm {calm_change} vs gust {during}");
}
