//! The UAV flight model against flight mechanics: trimmed glide, phugoid (Lanchester),
//! short period (its linear estimate), symmetry, and deterministic turbulence.

use maglaunch::body::{BodyState, BODY_STATE_LEN};
use maglaunch::launch::free_flight::FreeFlight;
use maglaunch::launch::UavObservation;
use maglaunch::launch::{Event, Plan, RowInterpolation, RunResult, Simulation, SolverSettings};
use maglaunch::models::atmosphere::isa_density_kg_m3;
use maglaunch::models::turbulence::{SpectrumForm, Turbulence, TurbulenceSpec};
use maglaunch::models::wind::WindField;
use maglaunch::vehicle::uav::Uav;
use maglaunch_ode::{Method, OdeSystem};
use nalgebra::{DMatrix, UnitQuaternion, Vector3};

const G: f64 = 9.80665;
const START_HEIGHT_M: f64 = 100.0;

/// Trimmed glide with the elevator neutral: Cm = 0 gives alpha; L = W cos(gamma),
/// D = W sin(gamma) give the flight-path angle and the speed.
struct Trim {
    alpha: f64,
    gamma: f64,
    speed: f64,
    cl: f64,
    cd: f64,
}

fn trim(uav: &Uav) -> Trim {
    let a = &uav.aero;
    let alpha = -a.cm0 / a.cm_alpha;
    let cl = a.lift_coefficient(alpha, 0.0, 0.0);
    let cd = a.cd0 + a.k_induced * cl * cl;
    let gamma = -(cd / cl).atan();
    let rho = isa_density_kg_m3(START_HEIGHT_M);
    let speed = (2.0 * uav.mass.mass_kg * G * gamma.cos() / (rho * a.wing_area_m2 * cl)).sqrt();
    Trim { alpha, gamma, speed, cl, cd }
}

fn state(t: &Trim, extra_speed: f64, q: f64) -> [f64; BODY_STATE_LEN] {
    let v = t.speed + extra_speed;
    let s = BodyState {
        position_t_m: Vector3::new(0.0, 0.0, -START_HEIGHT_M),
        attitude: UnitQuaternion::from_euler_angles(0.0, t.gamma + t.alpha, 0.0),
        velocity_b_m_s: Vector3::new(v * t.alpha.cos(), 0.0, v * t.alpha.sin()),
        omega_b_rad_s: Vector3::new(0.0, q, 0.0),
    };
    let mut y = [0.0; BODY_STATE_LEN];
    s.write(&mut y);
    y
}

/// The free flight of `sys` from `y0` through the one run loop, as any scenario runs.
fn fly(sys: &FreeFlight, y0: [f64; BODY_STATE_LEN], t_end_s: f64, rate_hz: f64) -> RunResult {
    let solver = SolverSettings {
        method: Method::Dop853,
        rtol: 1e-10,
        atol: 1e-12,
        max_step_s: 0.05,
        max_steps: 1_000_000,
    };
    let sim = Simulation {
        name: "flight-test".into(),
        plan: Plan::FreeFlight(Box::new(sys.clone())),
        initial_state: y0,
        t_end_s,
        output_rate_hz: rate_hz,
        row_interpolation: RowInterpolation::Dense,
        solver,
    };
    sim.run().unwrap()
}

fn observations(run: &RunResult) -> Vec<&UavObservation> {
    run.uav.iter().map(|r| &r.obs).collect()
}

fn calm() -> FreeFlight {
    FreeFlight::new(Uav::bullit(), WindField::calm(), G, 0.0)
}

#[test]
fn analytic_trimmed_glide_holds_its_flight_path_angle() {
    // In a steady glide tan(gamma) = -D/L = -CD/CL. Started exactly in trim, the UAV keeps
    // gamma; the slow density change over the 20 m it descends excites a phugoid of ~1e-4 rad.
    let sys = calm();
    let t = trim(&sys.uav);
    let run = fly(&sys, state(&t, 0.0, 0.0), 10.0, 10.0);
    let last = *observations(&run).last().unwrap();
    assert!(
        (last.gamma_rad - t.gamma).abs() < 1e-3,
        "gamma {} vs atan(1/(L/D)) = {}",
        last.gamma_rad,
        t.gamma
    );
    assert!((last.aero.alpha_rad - t.alpha).abs() < 1e-3);
    // The simulated loads balance the weight along and across the flight path (steady glide):
    // L = W cos(gamma), D = -W sin(gamma), from the run's own aerodynamic state.
    let w = sys.uav.mass.mass_kg * G;
    let gamma = last.gamma_rad;
    assert!(
        (last.aero.lift_n / (w * gamma.cos()) - 1.0).abs() < 2e-3,
        "lift {} vs W cos(gamma)",
        last.aero.lift_n
    );
    assert!(
        (last.aero.drag_n / (-w * gamma.sin()) - 1.0).abs() < 2e-2,
        "drag {} vs -W sin(gamma)",
        last.aero.drag_n
    );
    assert!((t.cl / t.cd - last.aero.lift_n / last.aero.drag_n).abs() < 0.1, "L/D of trim and of the run");
}

#[test]
fn analytic_phugoid_period_is_near_lanchester() {
    // Lanchester: T = pi sqrt(2) V / g. The simulated response of the Bullit is 12 % slower
    // (its weak pitch stiffness couples phugoid and short period; see the eigenvalue test
    // below, where the modes separate). Tolerance 15 %.
    let sys = calm();
    let t = trim(&sys.uav);
    let run = fly(&sys, state(&t, 1.0, 0.0), 30.0, 50.0);
    let d: Vec<(f64, f64)> =
        observations(&run).iter().map(|o| (o.t_s, o.aero.airspeed_m_s - t.speed)).collect();
    let crossings: Vec<f64> = d
        .windows(2)
        .filter(|w| (w[0].1 < 0.0) != (w[1].1 < 0.0))
        .map(|w| w[0].0 + (w[1].0 - w[0].0) * w[0].1 / (w[0].1 - w[1].1))
        .collect();
    assert!(crossings.len() >= 4, "{} crossings", crossings.len());
    let period = 2.0 * (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
    let lanchester = std::f64::consts::PI * 2f64.sqrt() * t.speed / G;
    assert!((period / lanchester - 1.0).abs() < 0.15, "phugoid {period} s vs Lanchester {lanchester} s");
}

/// Eigenvalues of the finite-difference Jacobian of the 13-state RHS at `y`.
fn eigenvalues(sys: &FreeFlight, y: &[f64; BODY_STATE_LEN]) -> Vec<(f64, f64)> {
    let n = BODY_STATE_LEN;
    let mut j = DMatrix::zeros(n, n);
    for k in 0..n {
        let h = 1e-6 * y[k].abs().max(1e-3);
        let (mut yp, mut ym) = (*y, *y);
        yp[k] += h;
        ym[k] -= h;
        let (mut fp, mut fm) = ([0.0; 13], [0.0; 13]);
        sys.rhs(0.0, &yp, &mut fp);
        sys.rhs(0.0, &ym, &mut fm);
        for i in 0..n {
            j[(i, k)] = (fp[i] - fm[i]) / (2.0 * h);
        }
    }
    j.complex_eigenvalues().iter().map(|c| (c.re, c.im)).collect()
}

#[test]
fn analytic_short_period_frequency_matches_its_linear_estimate() {
    // Short period: omega^2 = Z_a M_q / (m V I_yy) - M_a / I_yy with Z_a = -qbar S (CL_a +
    // CD), M_a = qbar S c Cm_a, M_q = qbar S c Cm_q c / (2V). The fastest oscillatory pair of
    // the full 13-state Jacobian; the estimate neglects the speed coupling: 10 %.
    let sys = calm();
    let t = trim(&sys.uav);
    let a = &sys.uav.aero;
    let (m, iyy) = (sys.uav.mass.mass_kg, sys.uav.mass.inertia_com_kg_m2[(1, 1)]);
    let qs = 0.5 * isa_density_kg_m3(START_HEIGHT_M) * t.speed * t.speed * a.wing_area_m2;
    let z_a = -qs * (a.cl_alpha + t.cd);
    let m_a = qs * a.chord_m * a.cm_alpha;
    let m_q = qs * a.chord_m * a.cm_q * a.chord_m / (2.0 * t.speed);
    let estimate = (z_a * m_q / (m * t.speed * iyy) - m_a / iyy).sqrt();
    let eig = eigenvalues(&sys, &state(&t, 0.0, 0.0));
    let sp = eig.iter().filter(|e| e.1.abs() > 1e-6).map(|e| e.0.hypot(e.1)).fold(0.0, f64::max);
    assert!(
        (sp / estimate - 1.0).abs() < 0.10,
        "short period {sp} rad/s vs estimate {estimate} rad/s; {eig:?}"
    );
}

#[test]
fn analytic_phugoid_approaches_lanchester_when_the_modes_separate() {
    // Lanchester's omega = sqrt(2) g / V assumes the short period is far faster than the
    // phugoid. The Bullit's 8 % static margin couples them: its phugoid is 12 % slower. With
    // four times the pitch stiffness (same trim) the slowest oscillatory pair of the Jacobian
    // comes within 5 % of Lanchester: the difference is the coupling, not a model error.
    let mut stiff = Uav::bullit();
    stiff.aero.cm_alpha *= 4.0;
    stiff.aero.cm0 *= 4.0;
    for (uav, tolerance) in [(Uav::bullit(), 0.15), (stiff, 0.05)] {
        let sys = FreeFlight::new(uav, WindField::calm(), G, 0.0);
        let t = trim(&sys.uav);
        let eig = eigenvalues(&sys, &state(&t, 0.0, 0.0));
        let ph =
            eig.iter().filter(|e| e.1.abs() > 1e-6).map(|e| e.0.hypot(e.1)).fold(f64::INFINITY, f64::min);
        let lanchester = 2f64.sqrt() * G / t.speed;
        assert!(
            (ph / lanchester - 1.0).abs() < tolerance,
            "phugoid {ph} rad/s vs Lanchester {lanchester} rad/s"
        );
    }
}

#[test]
fn analytic_symmetric_flight_stays_symmetric() {
    // No sideslip, no roll or yaw rate, neutral ailerons: every lateral force and moment is
    // zero, so roll, yaw, side velocity and lateral rates must stay exactly zero, products
    // of inertia (Izx) notwithstanding.
    let sys = calm();
    let t = trim(&sys.uav);
    let run = fly(&sys, state(&t, 2.0, 0.3), 20.0, 20.0);
    for o in observations(&run) {
        let lateral = [
            o.euler.roll_rad,
            o.euler.yaw_rad,
            o.state.omega_b_rad_s.x,
            o.state.omega_b_rad_s.z,
            o.state.position_t_m.y,
        ];
        assert!(lateral.iter().all(|v| v.abs() < 1e-12), "t = {}: {lateral:?}", o.t_s);
    }
}

#[test]
fn regress_same_seed_same_turbulent_flight() {
    let t = trim(&Uav::bullit());
    let fly = |seed: u64| {
        let wind = WindField {
            turbulence: Some(Turbulence::new(
                TurbulenceSpec {
                    form: SpectrumForm::Dryden,
                    height_m: START_HEIGHT_M,
                    w20_m_s: 6.0,
                    airspeed_m_s: t.speed,
                    max_frequency_hz: 20.0,
                    components: 64,
                },
                seed,
            )),
            ..WindField::calm()
        };
        fly(&FreeFlight::new(Uav::bullit(), wind, G, 0.0), state(&t, 0.0, 0.0), 5.0, 20.0).uav
    };
    let (a, b, c) = (fly(5), fly(5), fly(6));
    assert_eq!(a, b, "bit-identical with the same seed");
    assert_ne!(a, c);
    assert!(a.iter().any(|r| r.obs.euler.roll_rad.abs() > 1e-4), "turbulence disturbs the flight");
}

#[test]
fn regress_stall_event_marks_the_critical_angle_and_the_flight_goes_on() {
    // Full up elevator: Cm = Cm0 + Cma a + Cmde de balances near 0.5 rad, past the 15 deg
    // critical angle. The stall event is non-terminal: it is recorded and the run continues.
    let mut uav = Uav::bullit();
    uav.controls.elevator_rad = -0.4;
    let sys = FreeFlight::new(uav, WindField::calm(), G, 0.0);
    let t = trim(&Uav::bullit());
    let run = fly(&sys, state(&t, 0.0, 0.0), 3.0, 50.0);
    let stall = run.events.iter().find(|e| e.event == Event::Stall).map(|e| e.t_s).expect("a stall event");
    let obs = observations(&run);
    let at = obs.iter().find(|o| o.t_s >= stall).unwrap();
    assert!(
        (at.aero.alpha_rad - 15f64.to_radians()).abs() < 0.01,
        "alpha at the event {}",
        at.aero.alpha_rad
    );
    assert!(obs.last().unwrap().t_s > stall + 0.5, "the flight goes on after the stall");
}
