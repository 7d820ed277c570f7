//! Reference frames, attitude and Euler angles.
//!
//! **Track frame T**: origin on the top surface of the magnets at the start of the track,
//! midway between the two rails; x along the track in the launch direction, y to the right,
//! z down (flight-mechanics axes, docs/parameters.md "Conventions"). Heights and gaps are reported
//! positive *up*, i.e. `h = -z`.
//!
//! **Body frame B** (cart): origin at the cart's reference point, its geometric centre at the
//! level of the support bottoms; x forward, y right, z down.
//!
//! Attitude is the unit quaternion `q` that rotates B into T: `v_T = R(q) v_B`. Euler angles
//! are the aerospace Z-Y-X sequence (yaw psi, pitch theta, roll phi): roll > 0 right side down,
//! pitch > 0 nose up, yaw > 0 nose right. They are for input and output only; the equations
//! never use them, so there is no singularity at pitch +-90 deg.

use crate::numerics;
use crate::problems::Problems;
use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

/// Standard gravity, m/s^2 (CGPM 1901), acting along +z of T.
pub const STANDARD_GRAVITY_M_S2: f64 = 9.80665;

/// A point on a body as a scenario gives it, from the body's reference point: x forward,
/// y right, height *up* (m). The models' files take their points in this form.
/// The axes are the body's own and turn with it; the cart's reference point is its geometric
/// centre at the level of the support bottoms.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PointConfig {
    /// Distance of the point forward of the body's reference point, along the body x axis.
    /// Negative values lie behind it.
    #[serde(default)]
    pub x_m: f64,
    /// Distance of the point to the right of the body's reference point, along the body y axis.
    /// Negative values lie to the left.
    #[serde(default)]
    pub y_m: f64,
    /// Height of the point above the body's reference point, positive up (minus the body z).
    #[serde(default)]
    pub height_m: f64,
}

impl PointConfig {
    /// The point in body axes (x forward, y right, z down), m.
    pub fn body_m(&self) -> Vector3<f64> {
        Vector3::new(self.x_m, self.y_m, -self.height_m)
    }

    /// A point of a body: within 100 m of its origin (bodies here are a few metres).
    pub fn check(&self, path: &str, problems: &mut Problems) {
        for (k, v) in [("x_m", self.x_m), ("y_m", self.y_m), ("height_m", self.height_m)] {
            problems.within(&format!("{path}.{k}"), v, -100.0, 100.0, "finite and within +-100 m");
        }
    }
}

/// Euler angles in radians, Z-Y-X (yaw, then pitch, then roll).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct EulerAngles {
    pub roll_rad: f64,
    pub pitch_rad: f64,
    pub yaw_rad: f64,
}

impl EulerAngles {
    /// The attitude quaternion (B -> T) for these angles.
    pub fn to_quaternion(self) -> UnitQuaternion<f64> {
        UnitQuaternion::from_euler_angles(self.roll_rad, self.pitch_rad, self.yaw_rad)
    }

    /// Z-Y-X angles of the rotation matrix `r` (B -> T).
    pub fn from_rotation(r: &Matrix3<f64>) -> Self {
        Self {
            roll_rad: numerics::atan2(r[(2, 1)], r[(2, 2)]),
            pitch_rad: -numerics::asin(r[(2, 0)].clamp(-1.0, 1.0)),
            yaw_rad: numerics::atan2(r[(1, 0)], r[(0, 0)]),
        }
    }
}

/// Quaternion from its four stored components `[w, x, y, z]`, renormalised: the integrator
/// does not keep |q| = 1 exactly, so every use goes through here.
#[inline]
pub fn attitude_from_components(c: &[f64]) -> UnitQuaternion<f64> {
    UnitQuaternion::from_quaternion(Quaternion::new(c[0], c[1], c[2], c[3]))
}

/// Time derivative of the attitude quaternion components: `q' = 1/2 q (x) (0, w_B)`.
#[inline]
pub fn quaternion_rate(c: &[f64], omega_b: &Vector3<f64>) -> [f64; 4] {
    let q = Quaternion::new(c[0], c[1], c[2], c[3]);
    let w = Quaternion::from_imag(*omega_b);
    let d = q * w * 0.5;
    [d.w, d.i, d.j, d.k]
}

/// Height above the magnets (positive up) of a point given in T.
#[inline]
pub fn height_m(p_t: &Vector3<f64>) -> f64 {
    -p_t.z
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn analytic_euler_round_trip() {
        let e = EulerAngles { roll_rad: 0.3, pitch_rad: -0.2, yaw_rad: 1.1 };
        let back = EulerAngles::from_rotation(e.to_quaternion().to_rotation_matrix().matrix());
        assert!((back.roll_rad - e.roll_rad).abs() < 1e-14);
        assert!((back.pitch_rad - e.pitch_rad).abs() < 1e-14);
        assert!((back.yaw_rad - e.yaw_rad).abs() < 1e-14);
    }

    #[test]
    fn analytic_positive_pitch_is_nose_up() {
        let r = EulerAngles { pitch_rad: 0.1, ..Default::default() }.to_quaternion();
        let nose_t = r * Vector3::x();
        assert!(height_m(&nose_t) > 0.0, "nose should rise: {nose_t}");
        let r = EulerAngles { roll_rad: 0.1, ..Default::default() }.to_quaternion();
        assert!(height_m(&(r * Vector3::y())) < 0.0, "right side should go down");
    }
}
