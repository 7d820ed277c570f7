//! The launcher cart: a rigid duralumin frame on four superconducting supports.
//!
//! Body frame B (see `frames`): origin O at the geometric centre of the four support bottoms,
//! x forward, y right, z down. Supports sit at `(+-a, +-b, 0)` with `a` the half-wheelbase and
//! `b` the half-gauge (parameters.md: 0.257 m and 0.080 m), in the order front-left,
//! front-right, rear-left, rear-right (left is -y). The CoM is at `(x_g, y_g, -h_g)`: the
//! paper's offset is horizontal, `h_g` its height above the support bottoms.

use crate::body::{BodyState, MassProperties};
use crate::models::track_profile::TrackProfile;
use crate::models::{ForceContext, SupportKinematics, MAX_MODEL_STATES, SUPPORT_COUNT};
use nalgebra::Vector3;

/// Short names of the supports, in state and output order.
pub const SUPPORT_NAMES: [&str; SUPPORT_COUNT] = ["fl", "fr", "rl", "rr"];

#[derive(Debug, Clone, PartialEq)]
pub struct Cart {
    pub mass: MassProperties,
    /// Half-wheelbase `a` and half-gauge `b`: the supports sit at `(+-a, +-b, 0)`.
    half_wheelbase_m: f64,
    half_gauge_m: f64,
    supports_b_m: [Vector3<f64>; SUPPORT_COUNT],
}

impl Cart {
    pub fn new(mass: MassProperties, half_wheelbase_m: f64, half_gauge_m: f64) -> Self {
        let supports_b_m = Self::support_layout(half_wheelbase_m, half_gauge_m);
        Self { mass, half_wheelbase_m, half_gauge_m, supports_b_m }
    }

    /// Support-bottom points relative to O, body axes, in the order of [`SUPPORT_NAMES`].
    pub fn supports_b_m(&self) -> &[Vector3<f64>; SUPPORT_COUNT] {
        &self.supports_b_m
    }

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

    /// Builds the context every force model reads, once per RHS call: `rail_y_m` is the
    /// track y of the rail centre line under each support, `track` the rails' irregularities
    /// (each support's gap and offset are measured from the rail under it), `wind_t_m_s` the
    /// wind at this instant and `model_states` the states the models own.
    ///
    /// The context is written once, as one value: patching it after it is built made the
    /// compiler build it aside and copy its ~570 bytes in every call.
    #[inline]
    pub fn context(
        &self,
        t_s: f64,
        state: BodyState,
        rail_y_m: &[f64; SUPPORT_COUNT],
        track: &TrackProfile,
        wind_t_m_s: Vector3<f64>,
        model_states: [f64; MAX_MODEL_STATES],
    ) -> ForceContext {
        let rot = *state.attitude.to_rotation_matrix().matrix();
        let velocity_t = rot * state.velocity_b_m_s;
        let omega_t = rot * state.omega_b_rad_s;
        // The layout is symmetric, `(+-a, +-b, 0)`: the arms `R p_B` are `+-A +- B` with
        // `A = a R x_B`, `B = b R y_B`, and `w x R p_B = +-(w x A) +-(w x B)` (half the work
        // of four general rotations and cross products; this runs in every RHS call).
        let arm_a = rot.column(0) * self.half_wheelbase_m;
        let arm_b = rot.column(1) * self.half_gauge_m;
        let (w_a, w_b) = (omega_t.cross(&arm_a), omega_t.cross(&arm_b));
        let signs = [(1.0, -1.0), (1.0, 1.0), (-1.0, -1.0), (-1.0, 1.0)];
        let mut supports = [SupportKinematics::default(); SUPPORT_COUNT];
        for ((k, (sa, sb)), rail_y) in supports.iter_mut().zip(signs).zip(rail_y_m) {
            let arm_t = arm_a * sa + arm_b * sb;
            let v_t = velocity_t + w_a * sa + w_b * sb;
            *k = SupportKinematics {
                arm_t_m: arm_t,
                gap_m: -(state.position_t_m.z + arm_t.z),
                gap_rate_m_s: -v_t.z,
                offset_m: state.position_t_m.y + arm_t.y - rail_y,
                lateral_rate_m_s: v_t.y,
            };
        }
        if !track.is_flat() {
            for k in supports.iter_mut() {
                let vx = velocity_t.x + omega_t.cross(&k.arm_t_m).x;
                track.measure_from_rail(k, state.position_t_m.x + k.arm_t_m.x, vx);
            }
        }
        ForceContext {
            t_s,
            state,
            rot_b_to_t: rot,
            mass_kg: self.mass.mass_kg,
            com_b_m: self.mass.com_b_m,
            velocity_t_m_s: velocity_t,
            omega_t_rad_s: omega_t,
            com_arm_t_m: rot * self.mass.com_b_m,
            supports,
            wind_t_m_s,
            model_states,
        }
    }
}
