//! The autopilot's approach (issue 27, item 1): the Bullit flown down a glide path to an aim
//! point over the track's centre line, from 10 m right of it, with a flare to a sink rate.

use maglaunch::launch::{Event, RunResult};
use maglaunch::models::autopilot::Approach;

mod support;

/// A free flight 400 m before the aim point, on the 4 deg glide path at 18 m/s, 10 m right of
/// the centre line, near the level trim (elevator, throttle) of `reference/jsbsim-autopilot`.
const APPROACH: &str = r#"
name = "approach"
[free_flight]
height_m = 28.4714                          # 0.5 + 400 tan(4 deg)
y_m = 10.0
velocity_m_s = [18.0, 0.0, 0.0]
pitch_deg = 3.54
[uav]
elevator_deg = 1.729
[uav.propulsion]
throttle = 0.755
[uav.autopilot]
airspeed_m_s = 18.0
approach = { aim_x_m = 400.0, aim_height_m = 0.5, glide_deg = 4.0, flare_height_m = 2.0, touchdown_sink_m_s = 0.3 }
[simulation]
t_end_s = 40.0
output_rate_hz = 100.0
[solver]
method = "dop853"
rtol = 1e-8
atol = 1e-10
"#;

fn fly(set: &[&str]) -> RunResult {
    support::run_text(APPROACH, "approach", set)
}

/// The approach as the scenario builds it.
fn approach_of(set: &[&str]) -> Approach {
    let sim = support::scenario_text(APPROACH, "approach", set).build().unwrap();
    let maglaunch::launch::Plan::FreeFlight(f) = &sim.plan else { panic!("a free flight") };
    f.control.and_then(|c| c.autopilot.approach).expect("an approach")
}

/// Where the CoM passes down through the aim height, 0.5 m (linear between rows).
struct Crossing {
    x_m: f64,
    y_m: f64,
    sink_m_s: f64,
}

fn at_aim_height(run: &RunResult) -> Crossing {
    let rows: Vec<[f64; 4]> = run
        .uav
        .iter()
        .map(|r| {
            let p = r.obs.state.position_t_m;
            [p.x, p.y, -p.z, -r.obs.velocity_t_m_s.z]
        })
        .collect();
    let w = rows.windows(2).find(|w| w[0][2] >= 0.5 && w[1][2] < 0.5).expect("it passes the aim height");
    let f = (w[0][2] - 0.5) / (w[0][2] - w[1][2]);
    let at = |k: usize| w[0][k] + f * (w[1][k] - w[0][k]);
    Crossing { x_m: at(0), y_m: at(1), sink_m_s: -at(3) }
}

#[test]
fn analytic_the_approach_holds_its_glide_path_and_centre_line_and_flares_to_its_sink_rate() {
    let (run, a) = (fly(&[]), approach_of(&[]));
    let x_f = a.flare_x_m();
    // The flare begins where the CoM passes its start along the track.
    let flare = run.events.iter().find(|e| e.event.name() == "autopilot_mode").expect("the flare event");
    assert!(matches!(flare.event, Event::AutopilotMode { .. }));
    let at = run.uav.iter().find(|r| (r.obs.t_s - flare.t_s).abs() < 1e-12).expect("a row at the event");
    assert!((at.obs.state.position_t_m.x - x_f).abs() < 1e-6, "flare at x = {}", at.obs.state.position_t_m.x);
    // From 8 s to the flare the CoM stays within 0.1 m of the glide path; from 20 s within
    // 5 cm of the centre line it started 10 m from.
    for r in &run.uav {
        let (x, h, y) = (r.obs.state.position_t_m.x, -r.obs.state.position_t_m.z, r.obs.state.position_t_m.y);
        if r.obs.t_s >= 8.0 && x < x_f {
            assert!((h - a.path(x).0).abs() < 0.1, "{} m off the glide path at x = {x}", h - a.path(x).0);
        }
        if r.obs.t_s >= 20.0 {
            assert!(y.abs() < 0.05, "{y} m off the centre line at {} s", r.obs.t_s);
        }
    }
    // At the aim height it sinks at the flare's rate (0.3 m/s) within 10 %, a few metres short
    // of the path's own touchdown point (the loops lag the flare).
    let c = at_aim_height(&run);
    assert!((c.sink_m_s / 0.3 - 1.0).abs() < 0.1, "sink {} m/s at the aim height", c.sink_m_s);
    let x_td = a.touchdown_x_m();
    assert!(c.x_m < x_td && x_td - c.x_m < 10.0, "{} vs {x_td}", c.x_m);
    // Another sink rate asked, another sink rate flown.
    let sink_2 = at_aim_height(&fly(&["uav.autopilot.approach.touchdown_sink_m_s=0.6"])).sink_m_s;
    assert!((sink_2 / 0.6 - 1.0).abs() < 0.1, "sink {sink_2} m/s where 0.6 was asked");
}

#[test]
fn analytic_in_a_crosswind_the_localiser_keeps_the_track_on_the_centre_line() {
    // 3 m/s from the left: the UAV crabs 9.5 deg into it; steering the course (not the
    // heading), it reaches the aim height on the line.
    let c = at_aim_height(&fly(&["wind.constant_m_s=[0.0, 3.0, 0.0]"]));
    assert!(c.y_m.abs() < 0.1, "{} m off the centre line at the aim height", c.y_m);
}

#[test]
fn analytic_the_flare_is_a_path_over_the_track_so_its_sink_rate_follows_the_ground_speed() {
    // The flare's path is designed for the airspeed as ground speed (18 m/s); in a 5 m/s
    // headwind the UAV covers it at 13 m/s, and sinks at 13/18 of the rate asked; in a
    // tailwind at 23/18.
    let calm = at_aim_height(&fly(&[])).sink_m_s;
    for (wind_x, ground_speed) in [(-5.0, 13.0), (5.0, 23.0)] {
        let set = format!("wind.constant_m_s=[{wind_x:.1}, 0.0, 0.0]");
        let ratio = at_aim_height(&fly(&[&set])).sink_m_s / calm;
        assert!((ratio / (ground_speed / 18.0) - 1.0).abs() < 0.1, "{set}: sink over calm {ratio}");
    }
}

#[test]
fn regress_an_approach_that_cannot_be_flown_is_refused_with_every_problem() {
    // A 30 deg glide path beside an altitude hold and a heading hold, and no airspeed loop.
    let set = [
        "uav.autopilot.approach.glide_deg=30.0",
        "uav.autopilot.altitude_m=20.0",
        "uav.autopilot.heading={heading_deg = 0.0, kp = 1.0, max_roll_deg = 20.0}",
    ];
    let e = support::scenario_text(APPROACH, "approach", &set).validate().expect_err("refused").to_string();
    for field in ["uav.autopilot.approach.glide_deg", "uav.autopilot.altitude_m", "uav.autopilot.heading"] {
        assert!(e.contains(field), "{field} not named in: {e}");
    }
    // A flare that ends steeper than its path: 1.5 m/s at 18 m/s against tan 4 deg = 0.070.
    let steep =
        support::scenario_text(APPROACH, "approach", &["uav.autopilot.approach.touchdown_sink_m_s=1.5"]);
    let e = steep.validate().expect_err("refused").to_string();
    assert!(e.contains("uav.autopilot.approach.touchdown_sink_m_s") && e.contains("1.2587"), "{e}");
    // No airspeed loop: the flare has no design speed.
    let unpaced = APPROACH.replace("airspeed_m_s = 18.0\n", "");
    let e = support::scenario_text(&unpaced, "approach", &[]).validate().expect_err("refused");
    assert!(e.to_string().contains("uav.autopilot.airspeed_m_s"), "{e}");
}
