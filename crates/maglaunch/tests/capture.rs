//! After the touchdown (issue 27, part 3): the pads, the latch's capture, the braking, and
//! the verdicts. Most of it on a drop rig: landing-calm's cart at rest and the UAV released
//! 0.05 mm above its mount point at a set sink rate and speed over the cart (no propeller
//! thrust), the touchdown conditions that the published GABRIEL landing studies impose.

use maglaunch::body::BodyState;
use maglaunch::launch::touchdown::LandingReport;
use maglaunch::launch::{Event, Plan, RunResult, RunStatus};
use nalgebra::{UnitQuaternion, Vector3};

mod support;

/// The drop rig's overrides with the UAV's velocity `[along, across, up]` over the cart.
fn drop_rig(velocity: [f64; 3]) -> Vec<String> {
    let [x, y, up] = velocity;
    vec![
        "uav.propulsion.static_thrust_n=1e-6".into(),
        "landing.uav_start.x_m=300".into(),
        // The mount point 0.10 m above the cart's reference point at its 4.448 mm float.
        "landing.uav_start.height_m=0.10450".into(),
        "landing.uav_start.pitch_deg=2.2".into(),
        format!("landing.uav_start.velocity_m_s=[{x}, {y}, {up}]"),
        "simulation.t_end_s=1.5".into(),
    ]
}

fn run(preset: &str, set: &[String]) -> RunResult {
    let set: Vec<&str> = set.iter().map(String::as_str).collect();
    support::run(preset, &set)
}

fn landing(run: &RunResult) -> &LandingReport {
    run.landing.as_ref().expect("a touchdown on the mount and what followed")
}

fn has(run: &RunResult, event: Event) -> bool {
    run.events.iter().any(|e| e.event == event)
}

/// The cart at 17.7 m/s along the track, pitched and rolling a little; a UAV over its mount
/// point (offset by `offset_t`) moving with it plus `relative_t`, pitched `pitch_rad` against
/// the mount and turning at `rates_b` (its own axes). Returns the landing, the two states.
fn capture_case(
    offset_t: Vector3<f64>,
    relative_t: Vector3<f64>,
    pitch_rad: f64,
    rates_b: Option<Vector3<f64>>,
) -> (Box<maglaunch::launch::landing::Landing>, BodyState, BodyState) {
    let sim = support::scenario("landing-calm", &[]).build().unwrap();
    let Plan::Landing(l) = sim.plan else { panic!("a landing") };
    let cart = BodyState {
        position_t_m: Vector3::new(400.0, 0.001, -0.0045),
        attitude: UnitQuaternion::from_euler_angles(0.002, -0.001, 0.0005),
        velocity_b_m_s: Vector3::new(17.7, 0.0, 0.0),
        omega_b_rad_s: Vector3::new(0.01, -0.02, 0.0),
    };
    let mount_t = cart.position_t_m + cart.attitude * l.mount.position_b_m;
    let v_mount = cart.attitude * (cart.velocity_b_m_s + cart.omega_b_rad_s.cross(&l.mount.position_b_m));
    let attitude =
        cart.attitude * UnitQuaternion::from_euler_angles(0.0, l.mount.incidence_rad + pitch_rad, 0.0);
    let uav = BodyState {
        position_t_m: mount_t + offset_t,
        attitude,
        velocity_b_m_s: attitude.inverse() * (v_mount + relative_t),
        // Default: turning with the cart.
        omega_b_rad_s: rates_b.unwrap_or(attitude.inverse() * (cart.attitude * cart.omega_b_rad_s)),
    };
    (l, cart, uav)
}

fn captured(l: &maglaunch::launch::landing::Landing, cart: &BodyState, uav: &BodyState) -> BodyState {
    let (mut yc, mut yu) = ([0.0; 13], [0.0; 13]);
    cart.write(&mut yc);
    uav.write(&mut yu);
    BodyState::from_slice(&l.assembly.captured_state(&yc, &yu))
}

#[test]
fn analytic_a_rigid_capture_keeps_the_momentum_of_both_bodies() {
    // A UAV on the mount point 0.3 m/s faster than it, drifting across, sinking, 2 deg
    // pitched against the mount and pitching.
    let (l, cart, uav) = capture_case(
        Vector3::zeros(),
        Vector3::new(0.3, 0.05, 0.2),
        0.035,
        Some(Vector3::new(0.0, 0.05, 0.0)),
    );
    let joined = captured(&l, &cart, &uav);
    let (mc, mu) = (l.cart.cart.mass.mass_kg, l.uav.uav.mass.mass_kg);
    let asm = &l.assembly.dynamics.cart.mass;
    // Linear momentum (track frame): the assembly's CoM velocity against the two bodies'.
    let v_com =
        |s: &BodyState, com_b: &Vector3<f64>| s.attitude * (s.velocity_b_m_s + s.omega_b_rad_s.cross(com_b));
    let v_uav = uav.attitude * uav.velocity_b_m_s;
    let before = mc * v_com(&cart, &l.cart.cart.mass.com_b_m) + mu * v_uav;
    let after = (mc + mu) * v_com(&joined, &asm.com_b_m);
    assert!((after - before).norm() < 1e-9 * before.norm(), "momentum {before} -> {after}");
    // The form: the assembly's speed is the mass-weighted mean along the track.
    let expected = (mc * v_com(&cart, &l.cart.cart.mass.com_b_m).x + mu * v_uav.x) / (mc + mu);
    assert!((v_com(&joined, &asm.com_b_m).x - expected).abs() < 1e-9 * expected, "speed");
    // Angular momentum about the common CoM (track frame): the UAV's spin is taken at the
    // mount's incidence, where the assembly holds it (the latch turns it by the 2 deg).
    let g_t = cart.position_t_m + cart.attitude * asm.com_b_m;
    let spin = |s: &BodyState, j: &nalgebra::Matrix3<f64>| s.attitude * (j * s.omega_b_rad_s);
    let mounted = BodyState {
        attitude: cart.attitude * UnitQuaternion::from_euler_angles(0.0, l.mount.incidence_rad, 0.0),
        ..uav
    };
    let cart_com_t = cart.position_t_m + cart.attitude * l.cart.cart.mass.com_b_m;
    let h_before = spin(&cart, &l.cart.cart.mass.inertia_com_kg_m2)
        + (cart_com_t - g_t).cross(&(mc * v_com(&cart, &l.cart.cart.mass.com_b_m)))
        + spin(&mounted, &l.uav.uav.mass.inertia_com_kg_m2)
        + (uav.position_t_m - g_t).cross(&(mu * v_uav));
    // About the assembly's CoM its linear momentum adds nothing: its spin is all.
    let h_after = spin(&joined, &asm.inertia_com_kg_m2);
    let relative = (h_after - h_before).norm() / h_before.norm();
    assert!(relative < 1e-9, "angular momentum {h_before} -> {h_after} ({relative:e})");
    // The pose is the cart's.
    assert_eq!(joined.position_t_m, cart.position_t_m);
    assert!(joined.attitude.angle_to(&cart.attitude) < 1e-12);
}

#[test]
fn analytic_a_capture_without_relative_motion_leaves_the_carts_motion() {
    // The UAV 4.5 cm right of the mount point and 2 mm into the pads (the crosswind preset's
    // touchdown), moving and turning with the mount: the latch centres it and nothing else
    // changes. (Counting its momentum where it was, not where the latch puts it, gave the
    // cart 2 rad/s of yaw at 17.7 m/s.)
    let (l, cart, uav) = capture_case(Vector3::new(0.0, 0.045, 0.002), Vector3::zeros(), 0.0, None);
    let joined = captured(&l, &cart, &uav);
    assert!((joined.velocity_b_m_s - cart.velocity_b_m_s).norm() < 1e-12, "{}", joined.velocity_b_m_s);
    assert!((joined.omega_b_rad_s - cart.omega_b_rad_s).norm() < 1e-12, "{}", joined.omega_b_rad_s);
}

#[test]
fn analytic_the_captured_cart_floats_at_the_laws_equilibrium_for_the_added_mass() {
    // After the stop the brake holds the assembly, the engine is cut: four supports carry
    // the cart and the UAV, 4 f0 e^(-g/l) = (m_c + m_u) g.
    let s = support::scenario("landing-calm", &[]);
    let cfg = s.launch().unwrap();
    let (f0, l) = (cfg.levitation.f0_n.unwrap(), cfg.levitation.decay_length_m.unwrap());
    let g = cfg.simulation.gravity_m_s2;
    let m = cfg.cart.mass_kg + cfg.uav.as_ref().unwrap().mass_kg;
    let loaded = -l * (m * g / (4.0 * f0)).ln();
    let alone = -l * (cfg.cart.mass_kg * g / (4.0 * f0)).ln();
    let r = support::run("landing-calm", &[]);
    assert_eq!(r.status, RunStatus::Completed);
    let report = landing(&r);
    assert!(report.stopped_t_s.is_some_and(|t| t < 30.0), "{report:?}");
    let resting = report.final_mean_gap_m;
    assert!((resting - loaded).abs() < 1e-3 * loaded, "{resting} against the law's {loaded} for {m} kg");
    // Alone it floats higher (4.448 mm against about 3.3 mm loaded).
    assert!(alone - resting > 1e-3, "{resting} loaded, {alone} alone");
}

/// The gap `g_min` at which the levitation's work since `g0` has taken the assembly's kinetic
/// energy `e`: `e = int_{g_min}^{g0} (4 f0 e^(-g/l) - m g) dg` (bisection).
fn least_gap_by_energy(e_j: f64, g0_m: f64, (f0, l, m, g): (f64, f64, f64, f64)) -> f64 {
    let work = |g_min: f64| 4.0 * f0 * l * ((-g_min / l).exp() - (-g0_m / l).exp()) - m * g * (g0_m - g_min);
    let (mut lo, mut hi) = (-0.02, g0_m);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if work(mid) > e_j {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

#[test]
fn analytic_a_drop_onto_the_resting_cart_balances_the_energy() {
    // Stiff, undamped pads (quarter period 0.2 ms), no support damping, no friction; the latch
    // closes at the pads' largest compression (sink within 0.01 m/s). The capture shares the
    // UAV's momentum, V = m_u w / (m_c + m_u); the assembly then descends until the supports'
    // extra force has taken its kinetic energy.
    let s = support::scenario("landing-calm", &[]);
    let cfg = s.launch().unwrap();
    let (f0, l) = (cfg.levitation.f0_n.unwrap(), cfg.levitation.decay_length_m.unwrap());
    let (mc, mu) = (cfg.cart.mass_kg, cfg.uav.as_ref().unwrap().mass_kg);
    let g = cfg.simulation.gravity_m_s2;
    for w in [0.2, 0.4] {
        let mut set = drop_rig([0.0, 0.0, -w]);
        set.extend(
            [
                "levitation.damping_ratio=0",
                "landing.pads.stiffness_n_m=5e7",
                "landing.pads.damping_n_s_m=0",
                "landing.pads.friction=0",
                "landing.capture.max_sink_m_s=0.01",
                "landing.max_interface_load_n=1e6",
            ]
            .map(String::from),
        );
        let r = run("landing-calm", &set);
        let (td, report) = (r.touchdown.as_ref().unwrap(), landing(&r));
        assert!(report.captured_t_s.is_some(), "captured: {:?}", r.events);
        let sink = td.relative_sink_m_s;
        let v = mu * sink / (mc + mu);
        let g0 = report.gap_at_touchdown_m;
        let predicted = g0 - least_gap_by_energy(0.5 * (mc + mu) * v * v, g0, (f0, l, mc + mu, g));
        let simulated = g0 - report.least_gap_m;
        let error = (simulated - predicted).abs() / predicted;
        eprintln!("drop at {sink:.4} m/s: gap change {simulated:.6e} m, energy balance {predicted:.6e} m ({error:.4})");
        assert!(error < 0.05, "{simulated} against {predicted}");
    }
}

#[test]
fn regress_the_three_landing_presets_capture_and_stop() {
    for (preset, across) in [("landing-calm", 0.0), ("landing-headwind", 0.0), ("landing-crosswind", 0.045)] {
        let r = support::run(preset, &[]);
        assert_eq!(r.status, RunStatus::Completed, "{preset}: {:?}", r.events);
        let (td, report) = (r.touchdown.as_ref().unwrap(), landing(&r));
        let (captured, stopped) = (report.captured_t_s.unwrap(), report.stopped_t_s.unwrap());
        assert!(captured > td.t_s && captured < td.t_s + 0.05, "{preset}: latched on the pads' first stroke");
        assert!((td.across_m - across).abs() < 0.005, "{preset}: {} m across", td.across_m);
        // Braking 4.07 kg from 13-18 m/s with 50 N (less the lag): 5-15 m in 1-1.6 s.
        let d = report.stopping_distance_m.unwrap();
        assert!(
            (5.0..15.0).contains(&d) && stopped - captured < 2.0,
            "{preset}: {d} m, {} s",
            stopped - captured
        );
        assert!(report.peak_interface_load_n < report.max_interface_load_n, "{preset}: {report:?}");
        assert!(report.least_gap_m > 1e-3 && report.least_gap_m < report.gap_at_touchdown_m, "{preset}");
    }
}

#[test]
fn xval_interface_loads_rise_with_sink_rate_and_speed_mismatch() {
    // The published GABRIEL landing studies' trend, on the drop rig with the default pads.
    let peak = |v: [f64; 3]| {
        let r = run("landing-calm", &drop_rig(v));
        let report = landing(&r);
        assert!(report.captured_t_s.is_some(), "{v:?}: {:?}", r.events);
        (report.peak_interface_load_n, report.peak_pad_friction_n, report.least_gap_m)
    };
    let by_sink: Vec<_> = [0.2, 0.4, 0.6].iter().map(|w| peak([0.0, 0.0, -w])).collect();
    let by_speed: Vec<_> = [0.0, 0.1, 0.3].iter().map(|dv| peak([*dv, 0.0, -0.3])).collect();
    eprintln!("sink 0.2/0.4/0.6 m/s: {by_sink:?}\nspeed over the cart 0/0.1/0.3 m/s: {by_speed:?}");
    for w in by_sink.windows(2) {
        assert!(w[1].0 > 1.3 * w[0].0, "the load rises with the sink rate: {by_sink:?}");
        assert!(w[1].2 < w[0].2, "and the least gap falls: {by_sink:?}");
    }
    for w in by_speed.windows(2) {
        assert!(w[1].0 > w[0].0 && w[1].1 > w[0].1, "the load rises with the mismatch: {by_speed:?}");
    }
}

#[test]
fn regress_the_verdicts_after_a_touchdown() {
    // A hard landing: the pads' 38 N at 0.3 m/s over a 20 N limit fails the run, which still
    // captures and stops.
    let mut hard = drop_rig([0.0, 0.0, -0.3]);
    hard.push("landing.max_interface_load_n=20".into());
    let r = run("landing-calm", &hard);
    assert!(matches!(r.status, RunStatus::Failed { event: Event::HardLanding, .. }), "{:?}", r.status);
    assert!(has(&r, Event::Captured) && has(&r, Event::Stopped));
    assert_eq!(r.events.iter().filter(|e| e.event == Event::HardLanding).count(), 1);
    assert!(landing(&r).peak_interface_load_n > 20.0);
    // A latch that never closes (the UAV rolled 1 deg against a 0.5 deg window): the undamped
    // pads throw the UAV back up, a bounce.
    let unlatched =
        ["landing.uav_start.roll_deg=1", "landing.capture.max_attitude_deg=0.5"].map(String::from);
    let mut bouncing = drop_rig([0.0, 0.0, -0.3]);
    bouncing.extend(unlatched.clone());
    bouncing.push("landing.pads.damping_n_s_m=0".into());
    let r = run("landing-calm", &bouncing);
    assert!(matches!(r.status, RunStatus::Failed { event: Event::Bounce, .. }), "{:?}", r.events);
    // Near-critically damped pads that keep the UAV, and the same latch: the window is not met
    // in 0.2 s.
    let mut never = drop_rig([0.0, 0.0, -0.3]);
    never.extend(unlatched);
    never.extend(
        [
            "landing.capture.within_s=0.2",
            "landing.pads.damping_n_s_m=250",
            "landing.max_interface_load_n=1e3",
        ]
        .map(String::from),
    );
    let r = run("landing-calm", &never);
    // A heavy damper's largest force is its jump to c w at the touchdown (75 N here), which no
    // row holds: the report adds it.
    let onset = 250.0 * r.touchdown.as_ref().unwrap().relative_sink_m_s;
    assert!(landing(&r).peak_pad_load_n >= 0.999 * onset, "{} against {onset}", landing(&r).peak_pad_load_n);
    match r.status {
        RunStatus::Failed { event: Event::MissedCapture, t_s } => {
            assert!((t_s - (r.touchdown.as_ref().unwrap().t_s + 0.2)).abs() < 1e-9, "{t_s}")
        }
        s => panic!("{s:?}: {:?}", r.events),
    }
    // Too little track to brake on (the capture near 421 m, 12 m of braking): the captured
    // cart runs off its end.
    let r = support::run("landing-calm", &["track.length_m=425"]);
    assert!(matches!(r.status, RunStatus::Failed { event: Event::TrackEnd, .. }), "{:?}", r.events);
    assert!(has(&r, Event::Captured) && !has(&r, Event::Stopped));
}
