//! Lateral guidance by the linear-motor stator while the cart is coupled to it (paper
//! sections 4 and 4.1: "its structure restricts the lateral movements of the cart").
//!
//! Two guide shoes on the cart's centreline at `x = +-l` (body axes, at the guide height) are
//! held to the track's centre line by a stiff spring-damper each:
//!
//! ```text
//!   F_T,y = -k y_shoe - c y_shoe'      (per shoe, along the track frame's y)
//! ```
//!
//! Together they restrain lateral translation and yaw; roll stays free apart from the
//! moment of these forces about O. With the cart decoupled (`coupled = false`) the model
//! applies nothing.
//!
//! WARNING: a compliant penalty guide, not an ideal constraint: its default stiffness
//! (2e4 N/m per shoe, a ~17 Hz lateral mode) keeps lateral motion to micrometres under the
//! loads of this problem while leaving the explicit integrator's steps long.

use super::{ForceContext, ForceModel};
use crate::wrench::Wrench;
use nalgebra::Vector3;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StatorGuide {
    pub coupled: bool,
    /// Guide-shoe points, body axes relative to O.
    pub shoes_b_m: [Vector3<f64>; 2],
    pub stiffness_n_m: f64,
    pub damping_n_s_m: f64,
}

impl ForceModel for StatorGuide {
    fn wrench(&self, ctx: &ForceContext) -> Wrench {
        if !self.coupled {
            return Wrench::ZERO;
        }
        let mut w = Wrench::ZERO;
        for p_b in &self.shoes_b_m {
            let p_t = ctx.state.position_t_m + ctx.rot_b_to_t * p_b;
            let v_t = ctx.point_velocity_t(p_b);
            let f_y = -self.stiffness_n_m * p_t.y - self.damping_n_s_m * v_t.y;
            w += ctx.track_force_at(Vector3::new(0.0, f_y, 0.0), p_b);
        }
        w
    }
}
