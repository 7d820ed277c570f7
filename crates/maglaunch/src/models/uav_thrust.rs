//! The UAV's propulsion along the body x axis through the CoM, `F_B = (T, 0, 0)`, no moment:
//! a constant thrust, or a fixed-pitch propeller on an electric motor driven by a throttle.
//!
//! ```text
//!   constant:   T = T_0
//!   propeller:  T = T_s max(0, dt^2 - (u_a / V_p)^2),   u_a = max(0, V_a cos(alpha) cos(beta))
//! ```
//!
//! The propeller law is Beard and McLain's (Small Unmanned Aircraft, Princeton 2012, eq. 4.18:
//! `T = rho S_prop C_prop ((k_motor dt)^2 - V_a^2) / 2`) in the two numbers a user can measure:
//! `T_s`, the static thrust at full throttle (`dt = 1`, `V_a = 0`), and `V_p`, the airspeed at
//! which full-throttle thrust falls to zero (`k_motor`: about the propeller's pitch speed,
//! pitch times revolutions per second). Throttle `dt` in [0, 1]. Where the law turns negative
//! (a windmilling propeller) the thrust is taken as zero: a folding or freewheeling propeller
//! (WARNING: a windmilling fixed propeller's drag is not modelled; nor the density's effect on
//! thrust, small at the sites of a launcher; nor torque, P-factor or slipstream).
//!
//! Units: N, m/s. The paper's takeoffs are unpowered (`T = 0`).

use super::{ForceContext, ForceModel, LoadSum};
use crate::wrench::Wrench;
use nalgebra::Vector3;

/// A fixed-pitch propeller's static curve (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Propeller {
    pub static_thrust_n: f64,
    pub pitch_speed_m_s: f64,
}

impl Propeller {
    /// Thrust at throttle `throttle` (0-1) and airspeed `airspeed_m_s`.
    #[inline]
    pub fn thrust_n(&self, throttle: f64, airspeed_m_s: f64) -> f64 {
        let ratio = airspeed_m_s / self.pitch_speed_m_s;
        self.static_thrust_n * (throttle * throttle - ratio * ratio).max(0.0)
    }
}

/// The air's speed along the propeller's axis (body x), never negative: `V cos(alpha)
/// cos(beta)` (flow from behind, a tailwind at rest, counts as none: the static thrust).
#[inline]
pub fn axial_airspeed_m_s(aero: &super::uav_aero::AeroLoads) -> f64 {
    (aero.airspeed_m_s * aero.alpha_rad.cos() * aero.beta_rad.cos()).max(0.0)
}

/// A propeller's thrust in the airflow `aero`, out of line: the unpowered UAV's right-hand
/// sides (the paper's, and every mounted evaluation of the assembly) stay as small as they were,
/// and the compiler keeps inlining the cart's models into them.
#[inline(never)]
fn propeller_thrust_n(p: &Propeller, throttle: f64, aero: &super::uav_aero::AeroLoads) -> f64 {
    p.thrust_n(throttle, axial_airspeed_m_s(aero))
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UavThrust {
    /// The constant thrust (no propeller).
    pub thrust_n: f64,
    /// With a propeller, the thrust follows the throttle and the airspeed instead.
    pub propeller: Option<Propeller>,
}

impl UavThrust {
    /// The thrust at throttle `throttle` in the airflow `aero` (its axial speed taken only
    /// for a propeller).
    #[inline]
    pub fn thrust_n(&self, throttle: f64, aero: &super::uav_aero::AeroLoads) -> f64 {
        match &self.propeller {
            None => self.thrust_n,
            Some(p) => propeller_thrust_n(p, throttle, aero),
        }
    }

    /// The wrench of thrust `thrust_n` along the body x axis.
    #[inline]
    pub fn wrench_of(thrust_n: f64) -> Wrench {
        Wrench { force_n: Vector3::new(thrust_n, 0.0, 0.0), moment_n_m: Vector3::zeros() }
    }
}

impl ForceModel for UavThrust {
    const NAME: &'static str = "UAV thrust";

    #[inline]
    fn accumulate(&self, ctx: &ForceContext, sum: &mut LoadSum) {
        sum.body += self.wrench(ctx);
    }

    /// The constant thrust (a propeller's depends on the throttle and airspeed, which the
    /// free flight gives [`UavThrust::thrust_n`]).
    fn wrench(&self, _ctx: &ForceContext) -> Wrench {
        Self::wrench_of(self.thrust_n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn analytic_the_propeller_curve_at_its_two_defining_points() {
        let p = Propeller { static_thrust_n: 9.0, pitch_speed_m_s: 30.0 };
        assert_eq!(p.thrust_n(1.0, 0.0), 9.0, "static thrust at full throttle");
        assert_eq!(p.thrust_n(1.0, 30.0), 0.0, "none at the pitch speed");
        assert!((p.thrust_n(1.0, 15.0) - 6.75).abs() < 1e-12, "9 (1 - 1/4)");
        assert!((p.thrust_n(0.5, 0.0) - 2.25).abs() < 1e-12, "quadratic in throttle");
        assert_eq!(p.thrust_n(0.5, 20.0), 0.0, "windmilling: zero, not negative");
    }
}
