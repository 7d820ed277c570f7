//! Aerodynamic drag of the cart: `F_T = -1/2 rho CdA |v_a| v_a` at the centre of mass, with
//! `v_a` the velocity of the cart relative to still air, in track axes.
//!
//! The paper's section 4.1 results (deceleration equal to acceleration, stop at 2 s) imply no
//! drag, so the default `CdA` is 0 (parameters.md section 1). Winds come with the UAV issue.
//!
//! WARNING: quadratic drag with a constant area; no lift, no moments, no ground effect of the
//! cart body close to the track.

use super::{ForceContext, ForceModel};
use crate::wrench::Wrench;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CartDrag {
    pub cda_m2: f64,
    pub air_density_kg_m3: f64,
}

impl ForceModel for CartDrag {
    fn wrench(&self, ctx: &ForceContext) -> Wrench {
        if self.cda_m2 == 0.0 {
            return Wrench::ZERO;
        }
        let v_air = ctx.velocity_t_m_s;
        let force_t = -0.5 * self.air_density_kg_m3 * self.cda_m2 * v_air.norm() * v_air;
        ctx.track_force_at(force_t, &ctx.com_b_m)
    }
}
