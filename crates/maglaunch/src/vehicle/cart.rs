//! The launcher cart: a rigid duralumin frame on four superconducting supports.
//!
//! Body frame B (see `frames`): origin O at the geometric centre of the four support bottoms,
//! x forward, y right, z down. Supports sit at `(+-a, +-b, 0)` with `a` the half-wheelbase and
//! `b` the half-gauge (parameters.md: 0.257 m and 0.080 m), in the order front-left,
//! front-right, rear-left, rear-right (left is -y). The CoM is at `(x_g, y_g, -h_g)`: the
//! paper's offset is horizontal, `h_g` its height above the support bottoms.

use crate::body::{BodyState, MassProperties};
use crate::models::{ForceContext, SupportKinematics, SUPPORT_COUNT};
use nalgebra::Vector3;

/// Short names of the supports, in state and output order.
pub const SUPPORT_NAMES: [&str; SUPPORT_COUNT] = ["fl", "fr", "rl", "rr"];

#[derive(Debug, Clone, PartialEq)]
pub struct Cart {
    pub mass: MassProperties,
    /// Support-bottom points relative to O, body axes.
    pub supports_b_m: [Vector3<f64>; SUPPORT_COUNT],
}

impl Cart {
    /// The support layout for a half-wheelbase and half-gauge.
    pub fn support_layout(half_wheelbase_m: f64, half_gauge_m: f64) -> [Vector3<f64>; SUPPORT_COUNT] {
        let (a, b) = (half_wheelbase_m, half_gauge_m);
        [
            Vector3::new(a, -b, 0.0),
            Vector3::new(a, b, 0.0),
            Vector3::new(-a, -b, 0.0),
            Vector3::new(-a, b, 0.0),
        ]
    }

    /// Builds the context every force model reads, once per RHS call; `rail_y_m` is the track
    /// y of the rail centre line under each support.
    pub fn context(&self, t_s: f64, state: BodyState, rail_y_m: &[f64; SUPPORT_COUNT]) -> ForceContext {
        let rot = *state.attitude.to_rotation_matrix().matrix();
        let velocity_t = rot * state.velocity_b_m_s;
        // A plain loop: `array::map` with a closure compiles to a slower copy-heavy form here.
        let mut supports = [SupportKinematics::default(); SUPPORT_COUNT];
        for ((k, p_b), rail_y) in supports.iter_mut().zip(&self.supports_b_m).zip(rail_y_m) {
            let point_t = state.position_t_m + rot * p_b;
            let v_t = velocity_t + rot * state.omega_b_rad_s.cross(p_b);
            *k = SupportKinematics {
                point_b_m: *p_b,
                point_t_m: point_t,
                gap_m: -point_t.z,
                gap_rate_m_s: -v_t.z,
                lateral_t_m: point_t.y,
                offset_m: point_t.y - rail_y,
                lateral_rate_m_s: v_t.y,
            };
        }
        ForceContext {
            t_s,
            state,
            rot_b_to_t: rot,
            mass_kg: self.mass.mass_kg,
            com_b_m: self.mass.com_b_m,
            velocity_t_m_s: velocity_t,
            supports,
            wind_t_m_s: Vector3::zeros(),
        }
    }
}
