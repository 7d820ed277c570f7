//! Invariants of torque-free rigid-body motion about an off-CoM reference point.
//!
//! With gravity off and no loads, kinetic energy, the CoM velocity and the angular momentum
//! about the CoM (in inertial axes) are constant. The body here has its CoM away from the
//! reference point and products of inertia, so every coupling term of the Newton-Euler
//! equations about O takes part: a reversed velocity-product sign (as Eq. 1 is printed) makes
//! energy grow by tens of percent; a wrong parallel-axis shift breaks momentum conservation.
//! Tolerance 1e-9 relative over 30 s at rtol 1e-12 (the figure); the integrator's
//! drift at this tolerance is ~1e-11.

use maglaunch::body::{
    angular_momentum_t, kinetic_energy_j, BodyState, FreeBody, MassProperties, BODY_STATE_LEN,
};
use maglaunch_ode::{solve, Method, Options};
use nalgebra::{Matrix3, UnitQuaternion, Vector3};

fn lopsided_body(gravity_m_s2: f64) -> FreeBody {
    let inertia = Matrix3::new(0.02, -0.001, 0.0005, -0.001, 0.05, -0.0008, 0.0005, -0.0008, 0.06);
    let mass = MassProperties::new(1.4, Vector3::new(0.1, 0.02, -0.033), inertia).unwrap();
    FreeBody { mass, gravity_m_s2 }
}

fn spinning_state() -> [f64; BODY_STATE_LEN] {
    let s = BodyState {
        position_t_m: Vector3::new(0.0, 0.0, -1.0),
        attitude: UnitQuaternion::from_euler_angles(0.2, -0.1, 0.4),
        velocity_b_m_s: Vector3::new(3.0, -0.5, 0.2),
        omega_b_rad_s: Vector3::new(1.5, -2.0, 3.0),
    };
    let mut y = [0.0; BODY_STATE_LEN];
    s.write(&mut y);
    y
}

fn com_velocity_t(body: &FreeBody, s: &BodyState) -> Vector3<f64> {
    s.attitude * (s.velocity_b_m_s + s.omega_b_rad_s.cross(&body.mass.com_b_m))
}

#[test]
fn analytic_torque_free_invariants_hold_to_1e9_over_30_s() {
    let body = lopsided_body(0.0);
    let y0 = spinning_state();
    let times: Vec<f64> = (1..=30).map(f64::from).collect();
    let sol = solve(&body, Options::new(Method::Dop853, 1e-12, 1e-14), 0.0, y0, 30.0, &times).unwrap();
    let s0 = BodyState::from_slice(&y0);
    let (e0, h0, vg0) =
        (kinetic_energy_j(&body.mass, &s0), angular_momentum_t(&body.mass, &s0), com_velocity_t(&body, &s0));
    for (t, y) in &sol.samples {
        let s = BodyState::from_slice(y);
        let de = (kinetic_energy_j(&body.mass, &s) - e0).abs() / e0;
        let dh = (angular_momentum_t(&body.mass, &s) - h0).norm() / h0.norm();
        let dv = (com_velocity_t(&body, &s) - vg0).norm() / vg0.norm();
        assert!(
            de < 1e-9 && dh < 1e-9 && dv < 1e-9,
            "t = {t}: energy {de:e}, momentum {dh:e}, CoM velocity {dv:e}"
        );
    }
}

#[test]
fn analytic_free_fall_of_an_off_centre_body_is_parabolic_at_the_com() {
    // Gravity acts at the CoM only: the CoM falls as g t^2 / 2 whatever the body spins.
    let body = lopsided_body(9.80665);
    let y0 = spinning_state();
    let sol = solve(&body, Options::new(Method::Dop853, 1e-12, 1e-14), 0.0, y0, 2.0, &[]).unwrap();
    let com_t = |y: &[f64]| {
        let s = BodyState::from_slice(y);
        s.position_t_m + s.attitude * body.mass.com_b_m
    };
    let s0 = BodyState::from_slice(&y0);
    let expected =
        com_t(&y0) + com_velocity_t(&body, &s0) * 2.0 + Vector3::new(0.0, 0.0, 0.5 * 9.80665 * 4.0);
    assert!((com_t(&sol.y) - expected).norm() < 1e-9, "{} vs {}", com_t(&sol.y), expected);
}
