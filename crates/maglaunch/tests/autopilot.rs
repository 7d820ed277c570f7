//! The UAV under control (`models::actuators`, `models::autopilot`, `launch::free_flight`):
//! actuators within their limits, the inhibit delay, anti-windup, and the climb-out verdict
//! that decides whether a takeoff succeeded.

use maglaunch::launch::{RunResult, RunStatus, UavRow};
use maglaunch::scenario::{load_simulation, Scenario};

fn run(preset: &str, set: &[&str]) -> RunResult {
    let set: Vec<String> = set.iter().map(|s| (*s).to_string()).collect();
    load_simulation(preset, &set).unwrap().run().unwrap()
}

fn event_t(run: &RunResult, name: &str) -> Option<f64> {
    run.events.iter().find(|e| e.name() == name).map(|e| e.t_s)
}

fn free_rows(run: &RunResult) -> Vec<&UavRow> {
    run.uav.iter().filter(|r| !r.attached).collect()
}

fn elevator(r: &UavRow) -> f64 {
    r.obs.controls.as_ref().expect("a controlled UAV's rows carry its actuators").channels.elevator_rad
}

/// A stiff pitch loop on slow servos: the commands saturate both the rate and the range.
#[test]
fn regress_actuators_never_exceed_their_deflection_and_rate_limits() {
    let rate_deg_s: f64 = 60.0;
    let r = run(
        "takeoff-autopilot-tailwind",
        &[
            "uav.autopilot.pitch.kp=8.0",
            "uav.actuators.elevator={time_constant_s = 0.02, rate_deg_s = 60.0, min_deg = -6.0, max_deg = 4.0}",
            "simulation.t_end_s=6.0",
            // The rate limit's onsets are kinks in the deflection's slope: at the preset's rtol
            // 1e-8 the rows' dense output rounds them, and the rate between rows 1 ms apart
            // overshot the limit by up to 1.6e-5 of it; at 1e-10 the steps shrink onto the kinks
            // (1.3e-12 seen), so the rows can be held to 1e-6 of the limit.
            "solver.rtol=1e-10",
            "solver.atol=1e-12",
        ],
    );
    let rows = free_rows(&r);
    let (lo, hi) = ((-6f64).to_radians(), 4f64.to_radians());
    let (mut at_range, mut at_rate) = (false, false);
    // Rates from the 1 kHz rows (dense output: 1e-6 of the limit allowed for its error).
    for w in rows.windows(2) {
        let (a, b) = (elevator(w[0]), elevator(w[1]));
        assert!(
            (lo - 1e-12..=hi + 1e-12).contains(&b),
            "elevator {b} outside [{lo}, {hi}] at {}",
            w[1].obs.t_s
        );
        let rate = (b - a) / (w[1].obs.t_s - w[0].obs.t_s);
        assert!(
            rate.abs() <= rate_deg_s.to_radians() * (1.0 + 1e-6),
            "rate {rate} rad/s at {}",
            w[1].obs.t_s
        );
        at_range |= (b - lo).abs() < 1e-4 || (b - hi).abs() < 1e-4;
        at_rate |= rate.abs() > 0.99 * rate_deg_s.to_radians();
    }
    assert!(at_range && at_rate, "the case must reach both limits (range {at_range}, rate {at_rate})");
}

/// The surfaces hold their mounted settings until release plus the inhibit delay, and the
/// autopilot moves them from then on.
#[test]
fn regress_the_autopilot_engages_after_its_inhibit_delay_and_not_before() {
    let r = run("takeoff-autopilot-calm", &["uav.autopilot.inhibit_s=0.5", "simulation.t_end_s=5.0"]);
    let sep = event_t(&r, "separation").expect("separates");
    let engaged = event_t(&r, "autopilot_engaged").expect("engages");
    assert!((engaged - (sep + 0.5)).abs() < 1e-12, "engaged at {engaged}, released at {sep}");
    let trim = elevator(&r.uav[0]);
    for row in r.uav.iter().filter(|row| row.obs.t_s <= engaged) {
        assert_eq!(elevator(row), trim, "moved before engagement at {}", row.obs.t_s);
    }
    let moved = r
        .uav
        .iter()
        .filter(|row| row.obs.t_s > engaged + 0.05)
        .any(|row| (elevator(row) - trim).abs() > 1e-3);
    assert!(moved, "the autopilot moves the elevator once engaged");
}

/// The altitude loop sits at its climb-pitch limit through the climb: without anti-windup its
/// integral winds up there and carries the UAV past the altitude it should capture.
#[test]
fn regress_anti_windup_captures_the_altitude_where_a_wound_up_loop_overshoots() {
    let overshoot_m = |anti_windup: bool| {
        let aw = format!("uav.autopilot.anti_windup={anti_windup}");
        let r = run(
            "takeoff-autopilot-calm",
            &[
                "simulation.t_end_s=40.0",
                "uav.autopilot.altitude_m=20.0",
                &aw,
                "simulation.output_rate_hz=50",
            ],
        );
        assert!(event_t(&r, "autopilot_mode").is_some(), "the loop leaves saturation");
        let top = free_rows(&r).iter().map(|row| -row.obs.state.position_t_m.z).fold(f64::MIN, f64::max);
        let last = -r.uav.last().unwrap().obs.state.position_t_m.z;
        assert!((last - 20.0).abs() < 0.5, "held near 20 m at the end: {last}");
        top - 20.0
    };
    let (with, without) = (overshoot_m(true), overshoot_m(false));
    assert!(with < 2.0, "overshoot with anti-windup {with} m");
    assert!(without > 2.0 * with, "overshoot without anti-windup {without} m against {with} m");
}

#[test]
fn regress_the_powered_autopilot_climbs_out_in_calm_air_and_in_a_tailwind() {
    for preset in ["takeoff-autopilot-calm", "takeoff-autopilot-tailwind"] {
        let r = run(preset, &[]);
        assert_eq!(r.status, RunStatus::Completed, "{preset}");
        let sep = event_t(&r, "separation").unwrap();
        let done = event_t(&r, "climb_out_complete").expect("climbs out");
        assert!(done > sep && done < sep + 5.0, "{preset}: {done}");
        let climb_outs = r.events.iter().filter(|e| e.name().starts_with("climb_out")).count();
        assert_eq!(climb_outs, 1, "{preset}: one verdict");
    }
}

/// The uncontrolled, unpowered UAV of the shipped Monte Carlo zooms and bleeds its airspeed
/// below 1.2 times the stall speed before the safe height: the launch failed, though the UAV
/// separated and flies on.
#[test]
fn regress_the_uncontrolled_glider_fails_the_climb_out_on_its_stall_margin() {
    let r = run("mc-takeoff-dispersions", &[]);
    let t = event_t(&r, "climb_out_failed").expect("fails the climb-out");
    let failed = r.events.iter().find(|e| e.name() == "climb_out_failed").unwrap();
    assert_eq!(serde_json::to_value(failed).unwrap()["detail"], "stall_margin");
    assert!(matches!(r.status, RunStatus::Failed { t_s, .. } if t_s == t));
    assert!(r.uav.last().unwrap().obs.t_s > t, "the flight goes on after the verdict");
    // A time limit shorter than the climb fails on it, at release plus the limit.
    let r = run("paper-takeoff-calm", &["uav.climb_out.within_s=1.0"]);
    let sep = event_t(&r, "separation").unwrap();
    let failed = r.events.iter().find(|e| e.name() == "climb_out_failed").expect("time limit");
    assert!((failed.t_s - (sep + 1.0)).abs() < 1e-12);
    assert_eq!(serde_json::to_value(failed).unwrap()["detail"], "time_limit");
    // The paper's calm takeoff climbs out (its zoom passes 10 m at about 4.1 s).
    let r = run("paper-takeoff-calm", &[]);
    assert_eq!(r.status, RunStatus::Completed);
    assert!(event_t(&r, "climb_out_complete").is_some());
}

#[test]
fn regress_flight_control_inputs_that_cannot_work_are_refused_naming_each() {
    let problems = |set: &[String]| match Scenario::load("paper-takeoff-calm", set) {
        Ok(s) => s.validate().expect_err("refused").to_string(),
        Err(e) => e.to_string(),
    };
    let e = problems(&[
        "uav.actuators={}".into(),
        "uav.thrust_n=3.0".into(),
        "uav.propulsion={static_thrust_n = -1.0}".into(),
    ]);
    for field in ["uav.actuators", "uav.thrust_n", "uav.propulsion.static_thrust_n"] {
        assert!(e.contains(field), "{field} not named in: {e}");
    }
    let e = problems(&["uav.autopilot={airspeed_m_s = 18.0}".into()]);
    assert!(e.contains("uav.autopilot.airspeed_m_s") && e.contains("uav.propulsion"), "{e}");
}
