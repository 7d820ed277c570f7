//! Cross-validation against NASA's 6-DOF check-case Atmos 02 (tumbling brick, no damping),
//! NASA/TM-2015-218675: the rotational equations of a torque-free asymmetric rigid body.
//!
//! The reference tools agree on body rates to about 0.003 deg/s at 30 s; the issue asks for
//! 0.01 deg/s. A sign error in the gyroscopic term (as Eq. 1 is printed in the paper) drives
//! the rates apart within a second. Euler angles are not compared: the reference measures them
//! against a rotating Earth's local level (a 0.13 deg drift over 30 s, README).

use maglaunch::body::{BodyState, FreeBody, MassProperties, BODY_STATE_LEN};
use maglaunch_ode::{solve, Method, Options};
use nalgebra::{Matrix3, UnitQuaternion, Vector3};

const SLUG_FT2_TO_KG_M2: f64 = 1.355_817_95;

fn brick() -> FreeBody {
    let inertia =
        Matrix3::from_diagonal(&Vector3::new(0.00189422, 0.006211019, 0.007194665)) * SLUG_FT2_TO_KG_M2;
    FreeBody { mass: MassProperties::new(2.26796, Vector3::zeros(), inertia).unwrap(), gravity_m_s2: 9.80665 }
}

/// (t, p, q, r) in s and deg/s from one reference file.
fn reference_rates(text: &str) -> Vec<[f64; 4]> {
    text.lines()
        .skip(1)
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            [v[0], v[4], v[5], v[6]]
        })
        .collect()
}

const REFERENCES: [(&str, &str); 5] = [
    ("sim_01", include_str!("../../../reference/nesc-atmos-02-tumbling-brick/sim_01.csv")),
    ("sim_02", include_str!("../../../reference/nesc-atmos-02-tumbling-brick/sim_02.csv")),
    ("sim_04", include_str!("../../../reference/nesc-atmos-02-tumbling-brick/sim_04.csv")),
    ("sim_05", include_str!("../../../reference/nesc-atmos-02-tumbling-brick/sim_05.csv")),
    ("sim_06", include_str!("../../../reference/nesc-atmos-02-tumbling-brick/sim_06.csv")),
];

#[test]
fn xval_nesc_tumbling_brick_body_rates_within_0_01_deg_s() {
    let state = BodyState {
        position_t_m: Vector3::new(0.0, 0.0, -9144.0),
        attitude: UnitQuaternion::identity(),
        velocity_b_m_s: Vector3::zeros(),
        omega_b_rad_s: Vector3::new(10.0, 20.0, 30.0).map(f64::to_radians),
    };
    let mut y0 = [0.0; BODY_STATE_LEN];
    state.write(&mut y0);
    for (name, text) in REFERENCES {
        let rows = reference_rates(text);
        // sim_05 and sim_06 stamp times with float noise (29.8999996 s): sample at those times.
        let times: Vec<f64> = rows.iter().map(|r| r[0]).filter(|&t| t <= 30.0).collect();
        let sol = solve(&brick(), Options::new(Method::Dop853, 1e-12, 1e-14), 0.0, y0, 30.0, &times).unwrap();
        let mut worst = 0.0_f64;
        for ((t, y), r) in sol.samples.iter().zip(&rows) {
            assert_eq!(*t, r[0]);
            let ours = [y[10], y[11], y[12]].map(f64::to_degrees);
            for k in 0..3 {
                worst = worst.max((ours[k] - r[k + 1]).abs());
            }
        }
        assert_eq!(sol.samples.len(), times.len());
        eprintln!("{name}: worst body-rate difference {worst:.2e} deg/s");
        assert!(worst < 0.01, "{name}: worst body-rate difference {worst:.5} deg/s");
    }
}
