//! The UAV under its autopilot against JSBSim (issue 26): the same Bullit with the same
//! aerodynamics, propeller, actuators and autopilot (gains, limits, lags), rebuilt as a JSBSim
//! aircraft by `tools/jsbsim_autopilot.py` from the scenario files in
//! `reference/jsbsim-autopilot/` and flown there by JSBSim 1.3.3 (PyPI) at 2 kHz; its CSVs are
//! committed beside the scenarios (provenance in their header lines and the folder's README).
//! maglaunch flies the same scenario files; each response must follow JSBSim's within 2 % of
//! its swing (max - min over the 20 s) at every row.

use maglaunch::launch::RunResult;

mod support;

/// A row: time and the compared channels.
type Row = (f64, [f64; 3]);

/// A JSBSim reference: the scenario, and the CSV the script wrote from it.
struct Case {
    name: &'static str,
    scenario: &'static str,
    jsbsim_csv: &'static str,
}

macro_rules! case {
    ($name:literal) => {
        Case {
            name: $name,
            scenario: include_str!(concat!("../../../reference/jsbsim-autopilot/", $name, ".toml")),
            jsbsim_csv: include_str!(concat!("../../../reference/jsbsim-autopilot/", $name, ".csv")),
        }
    };
}

const PITCH_STEP: Case = case!("pitch-step");
const AIRSPEED_STEP: Case = case!("airspeed-step");
const ALTITUDE_CAPTURE: Case = case!("altitude-capture");

/// The compared channels: pitch (rad), airspeed (m/s), height above the track (m).
const CHANNELS: [&str; 3] = ["pitch_rad", "airspeed_m_s", "h_m"];

/// Bound on the difference, as a share of the reference's swing.
const TOLERANCE: f64 = 0.02;

/// JSBSim's rows: time and the compared channels.
fn jsbsim_rows(csv: &str) -> Vec<Row> {
    let mut lines = csv.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<&str> = lines.next().expect("a header").split(',').collect();
    let column = |name: &str| header.iter().position(|h| *h == name).unwrap_or_else(|| panic!("{name}"));
    let (t, cols) = (column("t_s"), CHANNELS.map(column));
    lines
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.parse().expect("a number")).collect();
            (v[t], cols.map(|c| v[c]))
        })
        .collect()
}

fn fly(case: &Case, set: &[&str]) -> RunResult {
    support::run_text(case.scenario, case.name, set)
}

/// maglaunch's rows in the reference's channels.
fn maglaunch_rows(run: &RunResult) -> Vec<Row> {
    let row = |r: &maglaunch::launch::UavRow| {
        let o = &r.obs;
        (o.t_s, [o.euler.pitch_rad, o.aero.airspeed_m_s, -o.state.position_t_m.z])
    };
    run.uav.iter().map(row).collect()
}

/// Each channel's largest difference over the reference's swing, at the reference's times
/// (maglaunch adds rows at its events: those are left out).
fn worst_shares(ours: &[Row], reference: &[Row]) -> [f64; 3] {
    let on_grid: Vec<(&Row, &Row)> = ours
        .iter()
        .filter_map(|a| reference.iter().find(|b| (a.0 - b.0).abs() < 1e-9).map(|b| (a, b)))
        .collect();
    assert!(on_grid.len() >= 2000, "{} rows at the reference's times", on_grid.len());
    std::array::from_fn(|c| {
        let values = reference.iter().map(|r| r.1[c]);
        let swing = values.clone().fold(f64::NEG_INFINITY, f64::max) - values.fold(f64::INFINITY, f64::min);
        assert!(swing > 0.0, "{}: a response that does not move checks nothing", CHANNELS[c]);
        on_grid.iter().map(|(a, b)| (a.1[c] - b.1[c]).abs()).fold(0.0, f64::max) / swing
    })
}

/// The shares, printed (`--nocapture`) for the closing note's table.
fn report(name: &str, set: &[&str], s: [f64; 3]) -> [f64; 3] {
    eprintln!("{name} {set:?}: pitch {:.4} airspeed {:.4} height {:.4} of the swing", s[0], s[1], s[2]);
    s
}

fn shares(case: &Case, set: &[&str]) -> [f64; 3] {
    report(case.name, set, worst_shares(&maglaunch_rows(&fly(case, set)), &jsbsim_rows(case.jsbsim_csv)))
}

/// The two actuator models differ only when a rate limit binds (JSBSim limits the lag's
/// output, maglaunch the lag's rate): the cases must stay below the limits, or the comparison
/// would not be of the same laws. Surfaces 300 deg/s, throttle 5 /s in the scenarios.
fn assert_rates_inside_the_limits(run: &RunResult) {
    let channels: Vec<(f64, [f64; 2])> = run
        .uav
        .iter()
        .map(|r| {
            let c = r.obs.controls.as_ref().expect("a controlled UAV").channels;
            (r.obs.t_s, [c.elevator_rad, c.throttle])
        })
        .collect();
    let limits = [300f64.to_radians(), 5.0];
    for w in channels.windows(2) {
        let dt = w[1].0 - w[0].0;
        for (k, limit) in limits.iter().enumerate() {
            let rate = (w[1].1[k] - w[0].1[k]).abs() / dt;
            assert!(rate < 0.5 * limit, "channel {k} at {} s moves at {rate} (limit {limit})", w[0].0);
        }
    }
}

/// The case as it stands follows JSBSim, inside the actuators' rate limits.
fn assert_follows_jsbsim(case: &Case) {
    let run = fly(case, &[]);
    assert_rates_inside_the_limits(&run);
    let s = report(case.name, &[], worst_shares(&maglaunch_rows(&run), &jsbsim_rows(case.jsbsim_csv)));
    assert!(s.iter().all(|&x| x < TOLERANCE), "pitch, airspeed, height: {s:?} of their swings");
}

#[test]
fn xval_a_pitch_command_step_follows_jsbsim() {
    assert_follows_jsbsim(&PITCH_STEP);
}

#[test]
fn xval_an_airspeed_step_follows_jsbsim() {
    assert_follows_jsbsim(&AIRSPEED_STEP);
}

#[test]
fn xval_an_altitude_capture_follows_jsbsim() {
    assert_follows_jsbsim(&ALTITUDE_CAPTURE);
}

/// The comparison can fail: a UAV that differs from the one JSBSim flies in one setting is
/// outside the bound on some channel (no anti-windup: 9 % of the pitch swing; the pitch loop's
/// kd 30 % low: 3.1 %; the elevator servo's lag doubled: 5.1 %; the airspeed loop's ki 20 %
/// low: 4.2 %; the pitch damping Cmq a third low: 4.2 %).
#[test]
fn xval_a_different_autopilot_does_not_follow_jsbsim() {
    let cases: [(&Case, &str); 5] = [
        (&ALTITUDE_CAPTURE, "uav.autopilot.anti_windup=false"),
        (&PITCH_STEP, "uav.autopilot.pitch.kd=0.035"),
        (&PITCH_STEP, "uav.actuators.elevator.time_constant_s=0.06"),
        (&AIRSPEED_STEP, "uav.autopilot.airspeed.ki=0.04"),
        (&PITCH_STEP, "uav.aero.cm_q=-0.8"),
    ];
    for (case, set) in cases {
        let s = shares(case, &[set]);
        assert!(s.iter().any(|&x| x > TOLERANCE), "{} with {set}: {s:?}", case.name);
    }
}
