//! Rail contact: what happens when a support bottom reaches the rail (or a set clearance).
//!
//! Reaching the clearance is always an event (`rail_contact`, see `launch::events`). By
//! default it ends the run: the paper's model has no impact physics. With the penalty option
//! a support below the clearance feels a one-sided spring-damper,
//!
//! ```text
//!   F_up = max(0, k d + c d'),   d = clearance - gap  (penetration, m)
//! ```
//!
//! vertical in T at the support point, and the run goes on.
//!
//! WARNING: the penalty model is a numerical convenience (a stiff, lossy bumper), not a model
//! of the cryostat striking the magnets; its stiffness shortens the integrator's steps.

use super::{ForceContext, ForceModel, LoadSum};
use nalgebra::Vector3;

/// What a rail contact does to the run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ContactResponse {
    /// The run stops at the contact (a failure event).
    Stop,
    /// A penalty spring-damper pushes back and the run continues.
    Penalty { stiffness_n_m: f64, damping_n_s_m: f64 },
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RailContact {
    pub clearance_m: f64,
    /// A support above this gap has left the rails (the `lift_off` failure event).
    pub lift_off_gap_m: f64,
    pub response: ContactResponse,
}

impl RailContact {
    /// Upward contact force of one support, N.
    pub fn support_force_n(&self, gap_m: f64, gap_rate_m_s: f64) -> f64 {
        match self.response {
            ContactResponse::Stop => 0.0,
            ContactResponse::Penalty { stiffness_n_m, damping_n_s_m } => {
                let depth = self.clearance_m - gap_m;
                if depth <= 0.0 {
                    0.0
                } else {
                    (stiffness_n_m * depth - damping_n_s_m * gap_rate_m_s).max(0.0)
                }
            }
        }
    }
}

impl ForceModel for RailContact {
    const NAME: &'static str = "rail contact";

    #[inline]
    fn accumulate(&self, ctx: &ForceContext, sum: &mut LoadSum) {
        if self.response == ContactResponse::Stop {
            return;
        }
        for s in &ctx.supports {
            let f = self.support_force_n(s.gap_m, s.gap_rate_m_s);
            if f > 0.0 {
                sum.add_track_force(Vector3::new(0.0, 0.0, -f), &s.arm_t_m);
            }
        }
    }
}
