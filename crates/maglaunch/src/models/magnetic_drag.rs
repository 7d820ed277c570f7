//! Eddy-current (magnetic) drag along the track, `[magnetic_drag]`.
//!
//! Conducting parts moving through the track's field (the cryostats' metal walls, the
//! motor's secondary, the rails' own eddy currents) carry induced currents whose force opposes
//! the motion. Below the conductor's characteristic speed `w = 2 / (mu0 sigma d)` (Reitz,
//! J. Appl. Phys. 41, 2067, 1970: thin plate of conductivity `sigma` and thickness `d`) the
//! drag grows linearly with speed. The cart's total drag coefficient `c` is split equally
//! over the four support bottoms, where those parts sit, each against its own along-track
//! speed:
//!
//! ```text
//!   F_T,i = (-(c/4) v_x,i, 0, 0),   v_x,i = (v_O,T + w_T x r_T,i)_x      (i = 1..4)
//!   M_T   = sum_i r_T,i x F_T,i                                           (about O)
//! ```
//!
//! Track axes (x along the track, z down); `r_T,i = R p_B,i` the support's arm from O.
//! Units: `c` in N s/m (`c_n_s_m`), speeds in m/s, forces in N. `c = 0` (the default)
//! switches the model off: a scenario without `[magnetic_drag]` runs as the paper's.
//!
//! WARNING: the linear law holds for `v << w` only. Above `w` the drag of a real conductor
//! peaks and then falls as `1/sqrt(v)` (Reitz 1970), so at launch speeds (20-30 m/s) over a
//! thick, well-conducting plate this model overstates it; `c` must be identified from a
//! measured deceleration of the coasting cart, not derived from geometry here.

use super::registry::{BuildContext, Section};
use super::{ForceContext, ForceModel, LoadSum, SUPPORT_COUNT};
use crate::problems::Problems;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// `[magnetic_drag]`: the cart's eddy-current drag.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MagneticDragConfig {
    /// Drag force per unit of along-track speed, the whole cart, N s/m; 0 switches it off.
    /// Eddy-current drag, split equally over the four support bottoms, each against its own
    /// along-track speed. Not in the paper: identify it from a measured deceleration of the
    /// coasting cart (the linear law holds only well below the conductor's characteristic
    /// speed, Reitz 1970).
    pub c_n_s_m: f64,
}

/// Linear eddy-current drag at the four support bottoms.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MagneticDrag {
    /// The drag coefficient of one support, N s/m (a quarter of the cart's).
    pub per_support_n_s_m: f64,
}

/// Largest accepted coefficient: 1e3 N s/m stops a 1.4 kg cart from 25 m/s in a few
/// milliseconds, far beyond any launcher's parasitic drag.
const MAX_C_N_S_M: f64 = 1e3;

/// Off (`None`) where the coefficient is 0, the default.
impl Section for Option<MagneticDrag> {
    type Config = MagneticDragConfig;
    const UNITS: &'static [(&'static str, &'static str)] = &[("c_n_s_m", "N s/m")];

    fn validate(c: &MagneticDragConfig, p: &mut Problems) {
        p.up_to("c_n_s_m", c.c_n_s_m, MAX_C_N_S_M, "N s/m");
    }

    fn build(c: &MagneticDragConfig, _ctx: &BuildContext) -> Result<Self, String> {
        Ok((c.c_n_s_m > 0.0).then(|| MagneticDrag { per_support_n_s_m: c.c_n_s_m / SUPPORT_COUNT as f64 }))
    }
}

impl ForceModel for MagneticDrag {
    const NAME: &'static str = "magnetic drag";

    #[inline]
    fn accumulate(&self, ctx: &ForceContext, sum: &mut LoadSum) {
        for s in &ctx.supports {
            let v_x = ctx.velocity_t_m_s.x + ctx.omega_t_rad_s.cross(&s.arm_t_m).x;
            sum.add_track_force(Vector3::new(-self.per_support_n_s_m * v_x, 0.0, 0.0), &s.arm_t_m);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::body::{BodyState, MassProperties};
    use crate::models::SupportKinematics;
    use nalgebra::Matrix3;

    fn ctx(v_x: f64, omega_z: f64) -> ForceContext {
        let mass = MassProperties::new(1.0, Vector3::zeros(), Matrix3::identity()).unwrap();
        let mut y = [0.0; 13];
        y[3] = 1.0;
        let mut ctx = ForceContext::free_body(0.0, BodyState::from_slice(&y), &mass, Vector3::zeros());
        ctx.rot_b_to_t = Matrix3::identity();
        ctx.velocity_t_m_s = Vector3::new(v_x, 0.0, 0.0);
        ctx.omega_t_rad_s = Vector3::new(0.0, 0.0, omega_z);
        let arms = [(0.2, -0.1), (0.2, 0.1), (-0.2, -0.1), (-0.2, 0.1)];
        ctx.supports =
            arms.map(|(x, y)| SupportKinematics { arm_t_m: Vector3::new(x, y, 0.05), ..Default::default() });
        ctx
    }

    fn model(c: f64) -> MagneticDrag {
        let ctx = BuildContext {
            supported_mass_kg: 1.0,
            gravity_m_s2: 9.81,
            support_points_b_m: [Vector3::zeros(); SUPPORT_COUNT],
            t_end_s: 1.0,
        };
        <Option<MagneticDrag>>::build(&MagneticDragConfig { c_n_s_m: c }, &ctx).unwrap().unwrap()
    }

    #[test]
    fn analytic_translation_gives_minus_c_v_and_the_pitch_moment_of_the_support_height() {
        let (c, v) = (8.0, 12.5);
        let mut sum = LoadSum::default();
        model(c).accumulate(&ctx(v, 0.0), &mut sum);
        // Four equal forces -c v / 4 along x at height z = 0.05 below O (track z down): the
        // total is -c v, the moment about y is r_z F_x summed = 0.05 (-c v).
        assert!((sum.force_t_n.x + c * v).abs() < 1e-12, "{}", sum.force_t_n.x);
        assert_eq!((sum.force_t_n.y, sum.force_t_n.z), (0.0, 0.0));
        assert!((sum.moment_t_n_m.y - 0.05 * (-c * v)).abs() < 1e-12, "{}", sum.moment_t_n_m.y);
        // Symmetric supports (y = +-0.1): no yaw moment.
        assert!(sum.moment_t_n_m.z.abs() < 1e-12);
    }

    #[test]
    fn analytic_yaw_rate_alone_gives_a_pure_yaw_damping_moment() {
        // w_z > 0 moves the left supports (y < 0) forward (v_x = -w y > 0) and the right
        // ones back: no net force, a moment M_z = -(c/4) w sum y_i^2 = -c w 0.01.
        let (c, w) = (4.0, 2.0);
        let mut sum = LoadSum::default();
        model(c).accumulate(&ctx(0.0, w), &mut sum);
        assert!(sum.force_t_n.x.abs() < 1e-12);
        assert!((sum.moment_t_n_m.z + c * w * 0.01).abs() < 1e-12, "{}", sum.moment_t_n_m.z);
    }

    #[test]
    fn analytic_zero_coefficient_builds_no_model_and_out_of_range_values_are_named() {
        let ctx = BuildContext {
            supported_mass_kg: 1.0,
            gravity_m_s2: 9.81,
            support_points_b_m: [Vector3::zeros(); SUPPORT_COUNT],
            t_end_s: 1.0,
        };
        assert_eq!(<Option<MagneticDrag>>::build(&MagneticDragConfig::default(), &ctx), Ok(None));
        let mut p = Problems::default();
        p.under("magnetic_drag", |p| {
            <Option<MagneticDrag>>::validate(&MagneticDragConfig { c_n_s_m: -1.0 }, p)
        });
        let err = p.into_result().unwrap_err().to_string();
        assert!(err.contains("magnetic_drag.c_n_s_m = -1: must be finite and in [0, 1e3] N s/m"), "{err}");
    }
}
