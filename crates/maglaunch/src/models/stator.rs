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

//!
//! **Scenario section** `[stator]` ([`StatorConfig`]): `coupled`, the shoes' half spacing
//! and height (m), the stiffness (N/m) and damping (N s/m) of each shoe.

use super::registry::{BuildContext, Section};
use super::{ForceContext, ForceModel, LoadSum};
use crate::problems::Problems;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// `[stator]`: the guide shoes (every key optional, defaults as documented above).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct StatorConfig {
    /// Whether the cart is coupled to the motor stator, whose guide holds it to the track's
    /// centre line; `false` detaches it and the guide applies no force.
    /// Paper Sec. 4: the stator restricts the cart's lateral motion (Sec. 4.1); Sec. 4.2
    /// detaches the cart (docs/parameters.md section 3, "Stator coupling").
    pub coupled: bool,
    /// Half the distance between the two guide shoes, fore and aft of the cart's reference point.
    /// Guide shoes at x = +-this on the centreline (body axes).
    pub shoe_half_spacing_m: f64,
    /// Height of the two guide shoes above the cart's reference point (the level of the
    /// support bottoms), positive up.
    pub shoe_height_m: f64,
    /// Lateral stiffness of each guide shoe, pulling it back to the track's centre line along
    /// the track frame's y. Per shoe. A compliant penalty, not an ideal constraint: the default
    /// keeps lateral motion to micrometres and leaves the integrator's steps long.
    pub stiffness_n_m: f64,
    /// Lateral damping of each guide shoe, against the shoe's speed along the track frame's y.
    pub damping_n_s_m: f64,
}

impl Default for StatorConfig {
    fn default() -> Self {
        Self {
            coupled: true,
            shoe_half_spacing_m: 0.2,
            shoe_height_m: 0.033,
            stiffness_n_m: 2.0e4,
            damping_n_s_m: 150.0,
        }
    }
}

impl Section for StatorGuide {
    type Config = StatorConfig;
    const UNITS: &'static [(&'static str, &'static str)] = &[
        ("damping_n_s_m", "N s/m"),
        ("shoe_half_spacing_m", "m"),
        ("shoe_height_m", "m"),
        ("stiffness_n_m", "N/m"),
    ];

    fn validate(s: &StatorConfig, c: &mut Problems) {
        c.positive_up_to("shoe_half_spacing_m", s.shoe_half_spacing_m, 10.0, "m");
        c.within("shoe_height_m", s.shoe_height_m, -10.0, 10.0, "finite and within +-10 m");
        c.up_to("stiffness_n_m", s.stiffness_n_m, 1e9, "N/m");
        c.up_to("damping_n_s_m", s.damping_n_s_m, 1e7, "N s/m");
    }

    fn build(s: &StatorConfig, _ctx: &BuildContext) -> Result<Self, String> {
        let shoe = |x: f64| Vector3::new(x, 0.0, -s.shoe_height_m);
        Ok(StatorGuide {
            coupled: s.coupled,
            shoes_b_m: [shoe(s.shoe_half_spacing_m), shoe(-s.shoe_half_spacing_m)],
            stiffness_n_m: s.stiffness_n_m,
            damping_n_s_m: s.damping_n_s_m,
        })
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StatorGuide {
    pub coupled: bool,
    /// Guide-shoe points, body axes relative to O.
    pub shoes_b_m: [Vector3<f64>; 2],
    pub stiffness_n_m: f64,
    pub damping_n_s_m: f64,
}

impl ForceModel for StatorGuide {
    const NAME: &'static str = "stator guide";

    /// In track axes: the lateral force `F_y` at arm `r_T` gives `r_T x (0, F_y, 0) =
    /// (-r_z F_y, 0, r_x F_y)`, written out.
    #[inline(always)]
    fn accumulate(&self, ctx: &ForceContext, sum: &mut LoadSum) {
        if !self.coupled {
            return;
        }
        for p_b in &self.shoes_b_m {
            let arm_t = ctx.rot_b_to_t * p_b;
            let y = ctx.state.position_t_m.y + arm_t.y;
            let vy = ctx.velocity_t_m_s.y + ctx.omega_t_rad_s.z * arm_t.x - ctx.omega_t_rad_s.x * arm_t.z;
            let f_y = -self.stiffness_n_m * y - self.damping_n_s_m * vy;
            sum.force_t_n.y += f_y;
            sum.moment_t_n_m.x -= arm_t.z * f_y;
            sum.moment_t_n_m.z += arm_t.x * f_y;
        }
    }
}
