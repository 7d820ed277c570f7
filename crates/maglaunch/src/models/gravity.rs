//! Uniform gravity: `F_T = (0, 0, m g)` (z down) at the centre of mass.
//!
//! Flat, non-rotating Earth; `g` constant (standard gravity by default). Valid for a launcher
//! tens of metres long; no Coriolis or centrifugal terms (~1e-4 of g).

use super::{ForceContext, ForceModel, LoadSum};
use crate::wrench::Wrench;
use nalgebra::Vector3;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gravity {
    pub g_m_s2: f64,
}

impl ForceModel for Gravity {
    const NAME: &'static str = "gravity";

    fn wrench(&self, ctx: &ForceContext) -> Wrench {
        ctx.track_force_at(Vector3::new(0.0, 0.0, ctx.mass_kg * self.g_m_s2), &ctx.com_b_m)
    }

    /// `(0, 0, m g)` at the CoM arm: the moment `r_G,T x F = (r_y m g, -r_x m g, 0)`.
    #[inline]
    fn accumulate(&self, ctx: &ForceContext, sum: &mut LoadSum) {
        let w = ctx.mass_kg * self.g_m_s2;
        sum.force_t_n.z += w;
        sum.moment_t_n_m.x += ctx.com_arm_t_m.y * w;
        sum.moment_t_n_m.y -= ctx.com_arm_t_m.x * w;
    }
}
