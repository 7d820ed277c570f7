//! Aerodynamic drag and lift of the cart, at the centre of mass, track axes:
//! `F_drag = -1/2 rho CdA |v_a| v_a` and `F_lift = 1/2 rho ClA |v_a|^2` upward, with `v_a` the
//! velocity of the cart relative to the air (the wind of the context subtracted). Lift on the
//! cart unloads the supports: the paper's levitation force follows the gust (Fig. 17b).
//!
//! The paper's section 4.1 results (deceleration equal to acceleration, stop at 2 s) imply no
//! drag, so the default `CdA` is 0 (parameters.md section 1). Winds come with the UAV issue.
//!
//! **Scenario section** `[aero]` ([`AeroConfig`]): `cda_m2` and `cla_m2` (m^2) and
//! `air_density_kg_m3` (kg/m^3, default the ISA sea-level 1.225). Validated and built here.
//!
//! WARNING: quadratic drag and lift with constant areas; no moments, no ground effect of the
//! cart body close to the track.

use super::registry::{BuildContext, Section};
use super::{ForceContext, ForceModel, LoadSum};
use crate::problems::Problems;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// `[aero]`: the cart's drag and lift areas.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct AeroConfig {
    /// Cart drag area CdA: drag force per dynamic pressure, against the cart's velocity
    /// relative to the air, at the CoM. 0 for the paper's Sec. 4 cart, whose braking implies no
    /// drag (docs/parameters.md section 1); docs/parameters.md section 5 fits the takeoffs'
    /// total CdA and gives the cart its share.
    #[serde(default)]
    pub cda_m2: f64,
    /// Cart lift area (upward force per dynamic pressure).
    /// The lift acts straight up in the track frame, at the CoM, and unloads the supports;
    /// negative values press the cart down. Unknown from the paper: its levitation force
    /// follows the gust (Paper Fig. 17b), which needs some lift (docs/parameters.md section 5).
    #[serde(default)]
    pub cla_m2: f64,
    /// Air density for the cart's drag and lift, constant over the run.
    /// The UAV's own aerodynamics use the standard atmosphere at `simulation.site_altitude_m`.
    #[serde(default = "default_density")]
    pub air_density_kg_m3: f64,
}

fn default_density() -> f64 {
    1.225
}

impl Default for AeroConfig {
    fn default() -> Self {
        Self { cda_m2: 0.0, cla_m2: 0.0, air_density_kg_m3: default_density() }
    }
}

impl Section for CartDrag {
    type Config = AeroConfig;
    const UNITS: &'static [(&'static str, &'static str)] =
        &[("air_density_kg_m3", "kg/m^3"), ("cda_m2", "m^2"), ("cla_m2", "m^2")];

    fn validate(a: &AeroConfig, c: &mut Problems) {
        c.up_to("cda_m2", a.cda_m2, 100.0, "m^2");
        c.within("cla_m2", a.cla_m2, -100.0, 100.0, "finite and within +-100 m^2");
        c.positive_up_to("air_density_kg_m3", a.air_density_kg_m3, 100.0, "kg/m^3");
    }

    fn build(a: &AeroConfig, _ctx: &BuildContext) -> Result<Self, String> {
        Ok(CartDrag { cda_m2: a.cda_m2, cla_m2: a.cla_m2, air_density_kg_m3: a.air_density_kg_m3 })
    }
}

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
