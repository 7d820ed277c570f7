//! The UAV riding the cart: its aerodynamic loads on the assembly while mounted.
//!
//! The UAV's CoM sits at `mount_b_m` (cart body axes, from O); its body axes are the cart's
//! turned by the mount incidence about y (`uav_to_cart`). Its air-relative velocity is the
//! assembly's velocity at the mount point minus the wind, in UAV axes; the aerodynamic force
//! and moment (about the UAV's CoM) are turned back into cart axes and applied at the mount.
//! The UAV's weight is part of the assembly's mass properties (gravity acts at the combined
//! CoM), so it is not added here. Its propulsion (a constant thrust, or a propeller at the
//! throttle it is held at: [`super::uav_thrust`]) acts along its body x axis through its CoM
//! and is added to the force of its loads (so the mount force carries it too).

use super::atmosphere::isa_density_kg_m3;
use super::uav_aero::{AeroCoefficients, AeroLoads, Controls};
use super::uav_thrust::UavThrust;
use super::{ForceContext, ForceModel, LoadSum, ObservedLoads};
use crate::wrench::Wrench;
use nalgebra::{Matrix3, UnitQuaternion, Vector3};

#[derive(Debug, Clone, PartialEq)]
pub struct MountedUav {
    pub aero: AeroCoefficients,
    pub controls: Controls,
    pub mount_b_m: Vector3<f64>,
    pub site_altitude_m: f64,
    /// Rotation from UAV body axes to cart body axes (the incidence), as a matrix made once:
    /// the loads turn four vectors in every evaluation of the attached assembly, a matrix
    /// product half the work of a quaternion's.
    uav_to_cart_m: Matrix3<f64>,
    /// The UAV's propulsion and the throttle it is held at while mounted (`None`: no thrust,
    /// the paper's unpowered UAV, whose mounted loads then cost what they did).
    thrust: Option<(UavThrust, f64)>,
}

impl MountedUav {
    pub fn new(
        aero: AeroCoefficients,
        controls: Controls,
        mount_b_m: Vector3<f64>,
        uav_to_cart: UnitQuaternion<f64>,
        site_altitude_m: f64,
    ) -> Self {
        let uav_to_cart_m = *uav_to_cart.to_rotation_matrix().matrix();
        Self { aero, controls, mount_b_m, site_altitude_m, uav_to_cart_m, thrust: None }
    }

    /// The same mounted UAV with its propulsion `thrust` at `throttle`.
    #[must_use]
    pub fn with_thrust(mut self, thrust: UavThrust, throttle: f64) -> Self {
        let none = thrust.propeller.is_none() && thrust.thrust_n == 0.0;
        self.thrust = (!none).then_some((thrust, throttle));
        self
    }

    /// The UAV's aerodynamic state and loads (UAV axes) in the assembly's motion.
    pub fn loads(&self, ctx: &ForceContext) -> AeroLoads {
        let s = &ctx.state;
        let v_mount_b = s.velocity_b_m_s + s.omega_b_rad_s.cross(&self.mount_b_m);
        let v_air_cart = v_mount_b - ctx.to_body(&ctx.wind_t_m_s);
        let to_uav = |v: &Vector3<f64>| self.uav_to_cart_m.tr_mul(v);
        let height = -(s.position_t_m + ctx.rot_b_to_t * self.mount_b_m).z;
        let rho = isa_density_kg_m3(self.site_altitude_m + height);
        let mut loads = self.aero.loads(&to_uav(&v_air_cart), &to_uav(&s.omega_b_rad_s), rho, self.controls);
        if let Some((thrust, throttle)) = &self.thrust {
            loads.force_b_n.x += thrust.thrust_n(*throttle, &loads);
        }
        loads
    }

    /// A vector in UAV axes, in cart axes.
    #[inline]
    pub fn to_cart(&self, v_uav: &Vector3<f64>) -> Vector3<f64> {
        self.uav_to_cart_m * v_uav
    }

    /// The wrench about O (cart body axes) of the UAV's loads `l` (UAV axes, at its CoM).
    pub fn wrench_of(&self, l: &AeroLoads) -> Wrench {
        let (force_b, moment_b) = (self.to_cart(&l.force_b_n), self.to_cart(&l.moment_b_n_m));
        Wrench::at_point(force_b, &self.mount_b_m) + Wrench::pure_moment(moment_b)
    }
}

impl ForceModel for MountedUav {
    const NAME: &'static str = "UAV aerodynamics (mounted)";

    #[inline]
    fn accumulate(&self, ctx: &ForceContext, sum: &mut LoadSum) {
        sum.body += self.wrench_of(&self.loads(ctx));
    }

    /// The outputs' path: the UAV's loads (its axes) recorded.
    fn accumulate_observed(&self, ctx: &ForceContext, sum: &mut LoadSum, parts: &mut ObservedLoads) {
        let loads = self.loads(ctx);
        sum.body += self.wrench_of(&loads);
        parts.payload = Some(loads);
    }
}
