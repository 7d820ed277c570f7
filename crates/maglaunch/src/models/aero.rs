//! Aerodynamic drag and lift of the cart, at the centre of mass, track axes:
//! `F_drag = -1/2 rho CdA |v_a| v_a` and `F_lift = 1/2 rho ClA |v_a|^2` upward, with `v_a` the
//! velocity of the cart relative to the air (the wind of the context subtracted). Lift on the
//! cart unloads the supports: the paper's levitation force follows the gust (Fig. 17b).
//!
//! The paper's section 4.1 results (deceleration equal to acceleration, stop at 2 s) imply no
//! drag, so the default `CdA` is 0 (parameters.md section 1). Winds come with the UAV issue.
//!
//! WARNING: quadratic drag and lift with constant areas; no moments, no ground effect of the
//! cart body close to the track.

use super::{ForceContext, ForceModel, LoadSum};
use nalgebra::Vector3;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CartDrag {
    pub cda_m2: f64,
    /// Lift area (upward force per dynamic pressure), m^2.
    pub cla_m2: f64,
    pub air_density_kg_m3: f64,
}

impl ForceModel for CartDrag {
    const NAME: &'static str = "cart drag";

    #[inline]
    fn accumulate(&self, ctx: &ForceContext, sum: &mut LoadSum) {
        if self.cda_m2 == 0.0 && self.cla_m2 == 0.0 {
            return;
        }
        sum.add_track_force(self.force_t_n(ctx), &ctx.com_arm_t_m);
    }
}

impl CartDrag {
    /// Drag against the air-relative velocity and lift up, track axes, at the CoM.
    #[inline]
    fn force_t_n(&self, ctx: &ForceContext) -> Vector3<f64> {
        let v_air = ctx.velocity_t_m_s - ctx.wind_t_m_s;
        let q = 0.5 * self.air_density_kg_m3 * v_air.norm();
        let lift_t = Vector3::new(0.0, 0.0, -q * self.cla_m2 * v_air.norm());
        -q * self.cda_m2 * v_air + lift_t
    }
}
