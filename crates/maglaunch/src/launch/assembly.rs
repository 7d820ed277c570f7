//! The UAV on the cart as one rigid body: the takeoff's attached phase and the landing's
//! captured one.
//!
//! **Mass**: cart and UAV combined about the cart's reference point O (the UAV's CoM at the
//! mount point `r_m`, its axes pitched by the mount's incidence), the parallel-axis shifts of
//! both bodies to the common CoM. **Loads**: the cart's models, and the UAV's aerodynamics
//! and propeller at the mount ([`MountedUav`]).
//!
//! **Interface force** (the cradle and pusher on the UAV): from the UAV's own Newton equation,
//! `F_mount = m_u a_u - F_aero - m_u g`, with `a_u` the acceleration of the UAV's CoM as part
//! of the assembly. Its normal component is the vertical one in the track frame, pressing the
//! UAV up positive: the cradle carries the vertical load, a pusher the longitudinal one.
//!
//! **Capture** (a landing's latch, [`Assembly::captured_state`]): the two bodies become one
//! at an instant, the latch's impulse internal, so the linear momentum and the angular
//! momentum about O are those of the two bodies just before, the UAV counted where the latch
//! puts it (at the mount point, at the mount's incidence):
//!
//! ```text
//!   [ P  ]   [ M I       -M s(r_g) ] [ v ]      P   = m_c (v_c + w_c x r_gc) + m_u u_u
//!   [ H_O] = [ M s(r_g)   J_O      ] [ w ],     H_O = J_Oc w_c + m_c r_gc x v_c
//!                                                     + J_u w_u + r_u x m_u u_u
//! ```
//!
//! (cart body axes; `u_u`, `w_u` the UAV's velocity and rates, `r_u` the mount point, `J_u`
//! its inertia at the mount's incidence): the assembly keeps the cart's pose and takes the
//! `(v, w)` that solve it. A UAV moving with the mount point leaves the cart's motion as it
//! was. The latch centres the UAV at once: the pads' last compression (millimetres) and its
//! offset in the window (centimetres) are closed, and the relative motion's energy is lost
//! (a perfectly inelastic capture).
//!
//! Frames: cart body B (x forward, z down), track T. Units SI.
//! WARNING: the latch is rigid and instantaneous; its own compliance and the UAV's structure
//! are not modelled.

use super::dynamics::CartDynamics;
use super::free_flight::FreeFlight;
use super::phase::Recorder;
use super::rows::UavRow;
use crate::body::{BodyState, MassProperties, SingularMass, BODY_STATE_LEN};
use crate::models::payload::MountedUav;
use crate::models::uav_aero::AeroLoads;
use crate::models::uav_thrust::UavThrust;
use crate::models::ForceContext;
use crate::vehicle::uav::Uav;
use nalgebra::{Matrix3, Matrix6, UnitQuaternion, Vector3, Vector6};

/// Where and how the UAV sits on the cart.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mount {
    /// UAV CoM from the cart's reference point, cart body axes.
    pub position_b_m: Vector3<f64>,
    /// Nose-up incidence of the UAV on the cart.
    pub incidence_rad: f64,
    /// Extra pull the latch holds before release (N).
    pub latch_force_n: f64,
}

/// Cart and UAV as one rigid body (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct Assembly {
    /// The cart's models with the combined mass and the mounted UAV's loads.
    pub dynamics: CartDynamics,
    pub mount: Mount,
    /// The cart's and the UAV's own mass properties (the capture's momentum).
    cart_mass: MassProperties,
    uav_mass: MassProperties,
    uav_to_cart: UnitQuaternion<f64>,
}

/// Mass properties of cart and UAV as one body about the cart's reference point.
fn combined(
    cart: &MassProperties,
    uav: &MassProperties,
    mount: &Mount,
    uav_to_cart: &UnitQuaternion<f64>,
) -> Result<MassProperties, SingularMass> {
    let (mc, mu) = (cart.mass_kg, uav.mass_kg);
    let m = mc + mu;
    let com = (cart.com_b_m * mc + mount.position_b_m * mu) / m;
    let shift = |mass: f64, r: Vector3<f64>| mass * (Matrix3::identity() * r.dot(&r) - r * r.transpose());
    let r_uav = uav_to_cart.to_rotation_matrix();
    let j_uav = r_uav.matrix() * uav.inertia_com_kg_m2 * r_uav.matrix().transpose();
    let j =
        cart.inertia_com_kg_m2 + shift(mc, cart.com_b_m - com) + j_uav + shift(mu, mount.position_b_m - com);
    MassProperties::new(m, com, j)
}

/// The mount's normal force on the UAV and the UAV's longitudinal acceleration (track x)
/// from the mount's force `f_mount_b` and the UAV's acceleration `a_uav_b` (body axes). The
/// cradle carries the vertical load, a pusher the longitudinal one: the normal force is the
/// vertical (track frame) component, zero when lift carries the weight.
#[inline(always)]
fn normal_and_ax(ctx: &ForceContext, f_mount_b: &Vector3<f64>, a_uav_b: &Vector3<f64>) -> (f64, f64) {
    let up_b = ctx.to_body(&Vector3::new(0.0, 0.0, -1.0));
    (f_mount_b.dot(&up_b), (ctx.rot_b_to_t * a_uav_b).x)
}

/// The skew matrix `s(r)` with `s(r) w = r x w`.
fn skew(r: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -r.z, r.y, r.z, 0.0, -r.x, -r.y, r.x, 0.0)
}

impl Assembly {
    /// The UAV `uav` mounted on `cart` at `mount`.
    pub fn new(
        cart: &CartDynamics,
        uav: &Uav,
        mount: Mount,
        site_altitude_m: f64,
    ) -> Result<Self, SingularMass> {
        let uav_to_cart = UnitQuaternion::from_euler_angles(0.0, mount.incidence_rad, 0.0);
        let mut dynamics = cart.clone();
        dynamics.cart.mass = combined(&cart.cart.mass, &uav.mass, &mount, &uav_to_cart)?;
        dynamics.models.payload = Some(
            MountedUav::new(uav.aero, uav.controls, mount.position_b_m, uav_to_cart, site_altitude_m)
                .with_thrust(UavThrust { thrust_n: uav.thrust_n, propeller: uav.propeller }, uav.throttle),
        );
        // The models after the payload keep their states' places only if it owns none: lay
        // them out again.
        dynamics.models.place_states();
        Ok(Self {
            dynamics,
            mount,
            cart_mass: cart.cart.mass.clone(),
            uav_mass: uav.mass.clone(),
            uav_to_cart,
        })
    }

    /// The UAV's own state, rigidly carried by the assembly at state `y`.
    pub fn uav_state(&self, y: &[f64]) -> [f64; BODY_STATE_LEN] {
        let s = BodyState::from_slice(y);
        let to_uav = self.uav_to_cart.inverse();
        let u = BodyState {
            position_t_m: s.position_t_m + s.attitude * self.mount.position_b_m,
            attitude: s.attitude * self.uav_to_cart,
            velocity_b_m_s: to_uav * (s.velocity_b_m_s + s.omega_b_rad_s.cross(&self.mount.position_b_m)),
            omega_b_rad_s: to_uav * s.omega_b_rad_s,
        };
        let mut out = [0.0; BODY_STATE_LEN];
        u.write(&mut out);
        out
    }

    /// The assembly's body state when the latch joins the cart at body state `cart` and the
    /// UAV at `uav` (13 states each): the cart's pose, the velocity and rates that keep both
    /// momenta (see the module docs).
    pub fn captured_state(&self, cart: &[f64], uav: &[f64]) -> [f64; BODY_STATE_LEN] {
        let (c, u) = (BodyState::from_slice(cart), BodyState::from_slice(uav));
        let to_cart = c.attitude.inverse() * u.attitude;
        let (mc, mu) = (self.cart_mass.mass_kg, self.uav_mass.mass_kg);
        let r_gc = self.cart_mass.com_b_m;
        let (v_c, w_c) = (c.velocity_b_m_s, c.omega_b_rad_s);
        let u_u = to_cart * u.velocity_b_m_s;
        let w_u = to_cart * u.omega_b_rad_s;
        // The UAV as the assembly holds it: at the mount point, at the mount's incidence. (Its
        // momentum taken where it actually is, the latch's centring of it, up to the window's
        // size, would turn into a spin: 4.5 cm across at 17.5 m/s gave the cart 2 rad/s of yaw.)
        let r_u = self.mount.position_b_m;
        let rot = self.uav_to_cart.to_rotation_matrix();
        let j_u = rot.matrix() * self.uav_mass.inertia_com_kg_m2 * rot.matrix().transpose();
        let p = mc * (v_c + w_c.cross(&r_gc)) + mu * u_u;
        let h = self.cart_mass.inertia_ref_kg_m2 * w_c
            + mc * r_gc.cross(&v_c)
            + j_u * w_u
            + r_u.cross(&(mu * u_u));
        let mass = &self.dynamics.cart.mass;
        let (m, s) = (mass.mass_kg, skew(&mass.com_b_m));
        let mut matrix = Matrix6::zeros();
        matrix.fixed_view_mut::<3, 3>(0, 0).copy_from(&(Matrix3::identity() * m));
        matrix.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-m * s));
        matrix.fixed_view_mut::<3, 3>(3, 0).copy_from(&(m * s));
        matrix.fixed_view_mut::<3, 3>(3, 3).copy_from(&mass.inertia_ref_kg_m2);
        let rhs = Vector6::new(p.x, p.y, p.z, h.x, h.y, h.z);
        // Regular: its determinant is m^3 det(J_G) (`MassProperties::new` checked both).
        let vw = matrix.lu().solve(&rhs).expect("the assembly's mass matrix is regular");
        let joined = BodyState {
            velocity_b_m_s: Vector3::new(vw[0], vw[1], vw[2]),
            omega_b_rad_s: Vector3::new(vw[3], vw[4], vw[5]),
            ..c
        };
        let mut out = [0.0; BODY_STATE_LEN];
        joined.write(&mut out);
        out
    }

    /// The UAV's loads while mounted.
    pub fn payload(&self) -> &MountedUav {
        self.dynamics.models.payload.as_ref().expect("the assembly carries the UAV")
    }

    /// Normal force of the mount on the UAV (pressing it up positive) and the UAV's
    /// longitudinal acceleration, at assembly state `y` (costs one RHS evaluation).
    pub fn mount_force(&self, t_s: f64, y: &[f64]) -> (f64, f64) {
        let ctx = self.dynamics.context(t_s, y);
        self.mount_force_in(&ctx, self.dynamics.accelerations_in(&ctx), &self.payload().loads(&ctx))
    }

    /// The mount's normal force and the UAV's longitudinal acceleration in the assembly's
    /// context `ctx` with its body accelerations `acc` and the UAV's aerodynamic loads `aero`
    /// there (UAV axes).
    #[inline]
    pub fn mount_force_in(
        &self,
        ctx: &ForceContext,
        acc: (Vector3<f64>, Vector3<f64>),
        aero: &AeroLoads,
    ) -> (f64, f64) {
        let (f_mount, a_uav_b) = self.interface_b(ctx, acc, aero);
        normal_and_ax(ctx, &f_mount, &a_uav_b)
    }

    /// The mount's whole force on the UAV (track frame, N) at assembly state `y`: the
    /// cradle's, the pusher's and any side load (costs one RHS evaluation).
    pub fn interface_t_n(&self, t_s: f64, y: &[f64]) -> Vector3<f64> {
        let ctx = self.dynamics.context(t_s, y);
        let acc = self.dynamics.accelerations_in(&ctx);
        ctx.rot_b_to_t * self.interface_b(&ctx, acc, &self.payload().loads(&ctx)).0
    }

    /// The mount's force on the UAV and the UAV's acceleration, body axes.
    #[inline(always)]
    fn interface_b(
        &self,
        ctx: &ForceContext,
        (v_dot, w_dot): (Vector3<f64>, Vector3<f64>),
        aero: &AeroLoads,
    ) -> (Vector3<f64>, Vector3<f64>) {
        let s = &ctx.state;
        let (w, r) = (s.omega_b_rad_s, self.mount.position_b_m);
        let a_uav_b = v_dot + w.cross(&s.velocity_b_m_s) + w_dot.cross(&r) + w.cross(&w.cross(&r));
        let aero_b = self.payload().to_cart(&aero.force_b_n);
        let m_u = self.uav_mass.mass_kg;
        let weight_b = ctx.to_body(&Vector3::new(0.0, 0.0, m_u * self.dynamics.models.gravity.g_m_s2));
        (m_u * a_uav_b - aero_b - weight_b, a_uav_b)
    }

    /// The assembly's rows at `(t, y)`: the cart's and the UAV's as it rides the cart
    /// (`flight` observes it), with the mount's normal force; returns the mount's whole force
    /// on the UAV (track frame).
    pub(crate) fn record(
        &self,
        flight: &FreeFlight,
        t_s: f64,
        y: &[f64],
        rec: &mut Recorder<'_>,
    ) -> Vector3<f64> {
        let ctx = self.dynamics.context(t_s, y);
        let observed = self.dynamics.observe_in(&ctx);
        // One evaluation of the UAV's aerodynamics serves the assembly's load, the mount force
        // and the UAV's outputs (the same airflow: the mount point is the UAV's CoM).
        let aero = observed.payload.expect("the assembly carries the UAV");
        let (f_mount_b, a_uav_b) = self.interface_b(&ctx, observed.acc, &aero);
        let (normal, ax) = normal_and_ax(&ctx, &f_mount_b, &a_uav_b);
        rec.cart.push(observed.obs);
        rec.uav.push(UavRow {
            obs: flight.observe_mounted(t_s, &self.uav_state(y), aero),
            attached: true,
            mount_normal_force_n: normal,
            ax_m_s2: ax,
            relative: None,
        });
        ctx.rot_b_to_t * f_mount_b
    }
}
