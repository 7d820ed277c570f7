//! Uniform gravity: `F_T = (0, 0, m g)` (z down) at the centre of mass.
//!
//! Flat, non-rotating Earth; `g` constant (standard gravity by default). Valid for a launcher
//! tens of metres long; no Coriolis or centrifugal terms (~1e-4 of g).

use super::{ForceContext, ForceModel};
use crate::wrench::Wrench;
use nalgebra::Vector3;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gravity {
    pub g_m_s2: f64,
}

impl ForceModel for Gravity {
    fn wrench(&self, ctx: &ForceContext) -> Wrench {
        ctx.track_force_at(Vector3::new(0.0, 0.0, ctx.mass_kg * self.g_m_s2), &ctx.com_b_m)
    }
}
