//! The release rules of `[uav.separation]` (issue 26, item 5): a latch preload, least airspeed
//! and ground speed gates on the lift rule, a dwell, each against what the rule says must hold
//! at the release instant; the summary names the rule that fired.

use maglaunch::launch::{Event, RunResult, SeparationReason, UavRow};
use maglaunch::scenario::Scenario;

mod support;

/// A 2 m/s upgust (1-cosine, 0.2 s from 1.5 s) that lifts the UAV off the cart at 17.8 m/s,
/// 0.6 s before the calm release: the early lift-off of the issue's failed Monte Carlo runs.
const UPGUST: &str = r#"wind.gusts=[{ shape = "one_minus_cosine", amplitude_m_s = 2.0, start_s = 1.5, duration_s = 0.2, axis = "h" }]"#;

fn attached_at_release(r: &RunResult) -> &UavRow {
    r.uav.iter().rfind(|u| u.attached).expect("attached rows")
}

fn events_named<'a>(r: &'a RunResult, name: &'a str) -> impl Iterator<Item = f64> + 'a {
    r.events.iter().filter(move |e| e.name() == name).map(|e| e.t_s)
}

#[test]
fn analytic_a_latch_preload_holds_the_uav_until_lift_exceeds_weight_by_it() {
    let free = support::run("paper-takeoff-calm", &[]);
    let held = support::run("paper-takeoff-calm", &["uav.mount.latch_force_n=2.0"]);
    let (f, h) = (free.separation.as_ref().unwrap(), held.separation.as_ref().unwrap());
    // The mount pulls the UAV down by the preload at the release: its normal force is -2 N.
    let n = attached_at_release(&held).mount_normal_force_n;
    assert!((n + 2.0).abs() < 1e-6, "normal force at release {n} N");
    assert!(h.t_s > f.t_s + 0.05 && h.airspeed_m_s > f.airspeed_m_s + 0.5, "{h:?} vs {f:?}");
    assert_eq!(h.reason, SeparationReason::Lift);
    assert!(h.rule.contains("2 N latch preload"), "{}", h.rule);
    assert_eq!(f.rule, "lift carries the weight");
}

#[test]
fn analytic_speed_gates_hold_the_release_until_every_condition_holds() {
    // Calm air: lift reaches weight at 23.7 m/s; a 26 m/s airspeed gate releases at 26 m/s
    // with the lift by then above the weight (the normal force below zero).
    let gated = support::run("paper-takeoff-calm", &["uav.separation.min_airspeed_m_s=26"]);
    let s = gated.separation.as_ref().unwrap();
    assert!((s.airspeed_m_s - 26.0).abs() < 1e-6, "{s:?}");
    assert!(attached_at_release(&gated).mount_normal_force_n < -0.5);
    assert!(s.rule.ends_with("and airspeed >= 26 m/s"), "{}", s.rule);
    // A headwind separates the gates: airspeed is ground speed plus the wind. A 24 m/s
    // ground-speed gate releases at 24 m/s over the ground, well above 24 m/s airspeed.
    let head = support::run("paper-takeoff-headwind", &[]);
    let gated = support::run("paper-takeoff-headwind", &["uav.separation.min_ground_speed_m_s=24"]);
    let (h, g) = (head.separation.as_ref().unwrap(), gated.separation.as_ref().unwrap());
    assert!(h.ground_speed_m_s < 23.0, "the ungated headwind release is below the gate: {h:?}");
    assert!((g.ground_speed_m_s - 24.0).abs() < 1e-6 && g.airspeed_m_s > g.ground_speed_m_s + 1.0, "{g:?}");
    // A gate below the lift rule's own release speed changes nothing.
    let low = support::run("paper-takeoff-headwind", &["uav.separation.min_ground_speed_m_s=5"]);
    assert_eq!(low.separation.as_ref().unwrap().t_s, h.t_s);
}

#[test]
fn analytic_a_dwell_releases_only_after_the_condition_held_for_it() {
    // Without a dwell the upgust releases the UAV at once; the same instant arms a dwell.
    let early = support::run("paper-takeoff-calm", &[UPGUST]);
    let e = early.separation.as_ref().unwrap();
    assert!(e.t_s < 1.6 && e.airspeed_m_s < 18.0, "the gust lifts the UAV off early: {e:?}");
    let dwell_s = 0.3;
    let set = format!("uav.separation.dwell_s={dwell_s}");
    let held = support::run("paper-takeoff-calm", &[UPGUST, &set]);
    let armed: Vec<f64> = events_named(&held, "release_armed").collect();
    let disarmed: Vec<f64> = events_named(&held, "release_disarmed").collect();
    assert_eq!(armed[0], e.t_s, "the dwell's first arming is the undwelled release");
    // Armed and disarmed alternate, every disarming less than the dwell after its arming, and
    // the last arming is followed by the release exactly one dwell later.
    assert_eq!(armed.len(), disarmed.len() + 1, "{armed:?} {disarmed:?}");
    assert!(armed.len() >= 2, "the gust's arming is lost again: {armed:?}");
    for (a, d) in armed.iter().zip(&disarmed) {
        assert!(a < d && d - a < dwell_s, "armed {a} disarmed {d}");
    }
    assert!(armed.windows(2).zip(&disarmed).all(|(w, d)| w[0] < *d && *d < w[1]));
    let s = held.separation.as_ref().unwrap();
    let last = *armed.last().unwrap();
    assert_eq!(s.armed_s, Some(last));
    assert!((s.t_s - last - dwell_s).abs() < 1e-9, "released at {} after arming at {last}", s.t_s);
    // The condition held from the last arming to the release: the normal force stayed at or
    // below zero on every row between; at each disarming it had come back above zero.
    let rows = |from: f64, to: f64| {
        held.uav.iter().filter(move |u| u.attached && u.obs.t_s >= from && u.obs.t_s <= to)
    };
    assert!(rows(last, s.t_s).count() > 100);
    assert!(rows(last, s.t_s).all(|u| u.mount_normal_force_n <= 1e-6), "the lift held while armed");
    for d in &disarmed {
        let at = held.uav.iter().find(|u| u.attached && u.obs.t_s == *d).expect("a row at the disarming");
        assert!(
            at.mount_normal_force_n > 0.0 && at.mount_normal_force_n < 1e-5,
            "{}",
            at.mount_normal_force_n
        );
    }
    assert!(s.airspeed_m_s > 24.0 && s.rule.ends_with(", held 0.3 s"), "{s:?}");
    // Each arming and disarming hands over to the next attached phase; the last one releases.
    let attached = held.phases.iter().filter(|p| p.phase == maglaunch::launch::PhaseKind::Attached).count();
    assert_eq!(attached, armed.len() + disarmed.len() + 1);
    assert!(held.events.iter().any(|r| r.event == Event::Separation { reason: SeparationReason::Lift }));
}

#[test]
fn regress_release_rules_that_cannot_work_are_refused_naming_each() {
    let problems = |set: &[&str]| {
        let set: Vec<String> = set.iter().map(|s| s.to_string()).collect();
        match Scenario::load("paper-takeoff-calm", &set) {
            Ok(s) => s.validate().expect_err("refused").to_string(),
            Err(e) => e.to_string(),
        }
    };
    let e = problems(&[
        "uav.separation.on_lift=false",
        "uav.separation.dwell_s=-0.1",
        "uav.separation.min_airspeed_m_s=0",
        "uav.separation.track_length_m=30",
    ]);
    for field in ["uav.separation.on_lift", "uav.separation.dwell_s", "uav.separation.min_airspeed_m_s"] {
        assert!(e.contains(field), "{field} not named in: {e}");
    }
    assert!(e.contains("gate the lift rule"), "{e}");
}
