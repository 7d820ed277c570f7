//! Force models: one file each, behind one trait, over one context computed per RHS call.
//!
//! Each body's right-hand side builds one [`ForceContext`] per call (attitude matrix,
//! velocities, the wind at this instant and, for the cart, the gap and gap rate of every
//! support) and hands it by reference to each of its models in a fixed order. The cart:
//! gravity, levitation, rail contact, motor, cart aerodynamics, stator guide, and the mounted
//! UAV's aerodynamics while it rides the cart (`payload`). The free UAV: gravity, its
//! aerodynamics (`uav_aero`), its thrust (`uav_thrust`). No model reads another model's
//! output. Each returns a [`Wrench`] about the body reference point in body axes.

pub mod actuators;
pub mod aero;
pub mod atmosphere;
pub mod autopilot;
pub mod cart_models;
pub mod contact;
pub mod field_levitation;
pub mod gravity;
pub mod levitation;
pub mod magnetic_drag;
pub mod motor;
pub mod mount_pads;
pub mod payload;
pub mod registry;
pub mod spectral;
pub mod stabiliser;
pub mod stator;
pub mod suspension;
pub mod thrust_lag;
pub mod track_profile;
pub mod turbulence;
pub mod uav_aero;
pub mod uav_thrust;
pub mod wind;

use crate::body::BodyState;
use crate::wrench::Wrench;
use nalgebra::{Matrix3, Vector3};

/// Number of superconducting supports on the cart.
pub const SUPPORT_COUNT: usize = 4;

/// Most states the models of one body may own together (appended to its 13 body states).
pub const MAX_MODEL_STATES: usize = 4;

/// Kinematics of one support bottom, computed once per RHS call.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SupportKinematics {
    /// Support-bottom point relative to O, in track axes (`R p_B`): the lever arm of the
    /// support's forces for moments about O taken in track axes.
    pub arm_t_m: Vector3<f64>,
    /// Height of the support bottom above the rail top (positive up).
    pub gap_m: f64,
    /// d(gap)/dt.
    pub gap_rate_m_s: f64,
    /// Lateral offset of the support bottom from its rail's centre line (track y).
    pub offset_m: f64,
    /// d(lateral position)/dt (track y).
    pub lateral_rate_m_s: f64,
}

/// Everything a force model may read: the state and quantities derived from it once.
#[derive(Debug, Clone, PartialEq)]
pub struct ForceContext {
    pub t_s: f64,
    pub state: BodyState,
    /// Rotation B -> T as a matrix (`v_T = R v_B`).
    pub rot_b_to_t: Matrix3<f64>,
    pub mass_kg: f64,
    /// CoM position relative to O, body axes.
    pub com_b_m: Vector3<f64>,
    /// Velocity of O in track axes.
    pub velocity_t_m_s: Vector3<f64>,
    /// Angular velocity in track axes (`R w_B`).
    pub omega_t_rad_s: Vector3<f64>,
    /// The CoM relative to O in track axes (`R r_G`): the arm of gravity and drag.
    pub com_arm_t_m: Vector3<f64>,
    pub supports: [SupportKinematics; SUPPORT_COUNT],
    /// Wind velocity (air relative to the ground) at this instant, track axes.
    pub wind_t_m_s: Vector3<f64>,
    /// The states the models own (a thrust lag's applied thrust), in their offsets' order;
    /// the unused tail is zero.
    pub model_states: [f64; MAX_MODEL_STATES],
}

impl ForceContext {
    /// The context of a free rigid body (no supports): the UAV in flight, with the wind at
    /// this instant. (Inlined into the UAV's right-hand side: out of line, since the landing's
    /// phases were added, it cost 0.6 % of a calm takeoff's integration.)
    #[inline(always)]
    pub fn free_body(
        t_s: f64,
        state: BodyState,
        mass: &crate::body::MassProperties,
        wind_t_m_s: Vector3<f64>,
    ) -> Self {
        let rot = *state.attitude.to_rotation_matrix().matrix();
        Self {
            t_s,
            state,
            rot_b_to_t: rot,
            mass_kg: mass.mass_kg,
            com_b_m: mass.com_b_m,
            velocity_t_m_s: rot * state.velocity_b_m_s,
            omega_t_rad_s: rot * state.omega_b_rad_s,
            com_arm_t_m: rot * mass.com_b_m,
            supports: [SupportKinematics::default(); SUPPORT_COUNT],
            wind_t_m_s,
            model_states: [0.0; MAX_MODEL_STATES],
        }
    }

    /// A track-frame vector in body axes.
    #[inline]
    pub fn to_body(&self, v_t: &Vector3<f64>) -> Vector3<f64> {
        self.rot_b_to_t.tr_mul(v_t)
    }

    /// Velocity in T of a body point `p_b` (relative to O).
    #[inline]
    pub fn point_velocity_t(&self, p_b: &Vector3<f64>) -> Vector3<f64> {
        self.rot_b_to_t * (self.state.velocity_b_m_s + self.state.omega_b_rad_s.cross(p_b))
    }

    /// The wrench about O of a track-frame force `force_t` applied at body point `p_b`.
    #[inline]
    pub fn track_force_at(&self, force_t: Vector3<f64>, p_b: &Vector3<f64>) -> Wrench {
        Wrench::at_point(self.to_body(&force_t), p_b)
    }

    /// A force and a moment about O, both in track axes, as a body wrench: models with
    /// several application points sum in track axes (`M_T = sum r_T x F_T`) and turn the
    /// total once, instead of turning every force.
    #[inline]
    pub fn track_wrench(&self, force_t: Vector3<f64>, moment_t: Vector3<f64>) -> Wrench {
        Wrench { force_n: self.to_body(&force_t), moment_n_m: self.to_body(&moment_t) }
    }
}

/// What one support exerts: vertical (up) and lateral (track y) force at its bottom point,
/// and a pure moment (track axes).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SupportLoad {
    pub up_n: f64,
    pub lateral_n: f64,
    pub moment_t_n_m: Vector3<f64>,
}

/// The total load of one body in the making: each model adds its part in the frame it has it
/// in (a support's force is vertical in track axes, an aerodynamic force is given in body
/// axes), and [`total`](Self::total) turns the track-frame part to body axes once.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LoadSum {
    /// Forces and moments about O given in body axes.
    pub body: Wrench,
    /// Forces in track axes.
    pub force_t_n: Vector3<f64>,
    /// Moments about O in track axes (`r_T x F_T` for a force at arm `r_T = R p_B`).
    pub moment_t_n_m: Vector3<f64>,
}

impl LoadSum {
    /// Adds a track-frame force `f_t` acting at the track-frame arm `arm_t` from O.
    #[inline]
    pub fn add_track_force(&mut self, f_t: Vector3<f64>, arm_t: &Vector3<f64>) {
        self.force_t_n += f_t;
        self.moment_t_n_m += arm_t.cross(&f_t);
    }

    /// The total wrench about O in body axes.
    #[inline]
    pub fn total(&self, ctx: &ForceContext) -> Wrench {
        self.body + ctx.track_wrench(self.force_t_n, self.moment_t_n_m)
    }
}

/// A force model: reads the context, adds its load to the body's sum. `accumulate` is the one
/// required method; a model that owns states (an actuator's lag, a controller's integrator)
/// also gives their number, where they start and their derivatives.
///
/// A model takes part in a body's right-hand side by one line in that body's list
/// ([`cart_models`](crate::models::cart_models) for the cart): the list fixes the order of
/// evaluation, the names of diagnosis and the layout of the states.
pub trait ForceModel {
    /// The model's name in diagnoses ("traced to the levitation: 3e9 N").
    const NAME: &'static str;

    /// Adds the model's load to `sum`, in the frame the model has it in (a support's force
    /// in track axes, an aerodynamic force in body axes).
    fn accumulate(&self, ctx: &ForceContext, sum: &mut LoadSum);

    /// The model's wrench about O in body axes (alone: for diagnosis and tests).
    fn wrench(&self, ctx: &ForceContext) -> Wrench {
        let mut sum = LoadSum::default();
        self.accumulate(ctx, &mut sum);
        sum.total(ctx)
    }

    /// As [`accumulate`](Self::accumulate), keeping the parts the outputs report (each
    /// support's load, the mounted UAV's aerodynamics) in `parts`; the same arithmetic.
    #[inline]
    fn accumulate_observed(&self, ctx: &ForceContext, sum: &mut LoadSum, _parts: &mut ObservedLoads) {
        self.accumulate(ctx, sum);
    }

    /// Whether the model takes part (an absent optional model does not).
    fn present(&self) -> bool {
        true
    }

    /// Number of states the model owns (appended to the body's 13, in list order).
    fn state_len(&self) -> usize {
        0
    }

    /// Tells the model where its states start among the body's model states.
    fn place_states(&mut self, _first: usize) {}

    /// Writes the derivatives of the model's own states into `d` (indexed as the context's
    /// `model_states`).
    #[inline]
    fn state_derivative(&self, _ctx: &ForceContext, _d: &mut [f64]) {}
}

/// A model the scenario may leave out: absent, it adds nothing and owns no states.
impl<M: ForceModel> ForceModel for Option<M> {
    const NAME: &'static str = M::NAME;

    fn present(&self) -> bool {
        self.is_some()
    }

    #[inline]
    fn accumulate(&self, ctx: &ForceContext, sum: &mut LoadSum) {
        if let Some(m) = self {
            m.accumulate(ctx, sum);
        }
    }

    #[inline]
    fn accumulate_observed(&self, ctx: &ForceContext, sum: &mut LoadSum, parts: &mut ObservedLoads) {
        if let Some(m) = self {
            m.accumulate_observed(ctx, sum, parts);
        }
    }

    fn state_len(&self) -> usize {
        self.as_ref().map_or(0, M::state_len)
    }

    fn place_states(&mut self, first: usize) {
        if let Some(m) = self {
            m.place_states(first);
        }
    }

    #[inline]
    fn state_derivative(&self, ctx: &ForceContext, d: &mut [f64]) {
        if let Some(m) = self {
            m.state_derivative(ctx, d);
        }
    }
}

/// The parts of a body's load the outputs report, filled by
/// [`ForceModel::accumulate_observed`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ObservedLoads {
    /// Each support's levitation load.
    pub supports: [SupportLoad; SUPPORT_COUNT],
    /// The mounted UAV's aerodynamics (UAV axes), while it rides the cart.
    pub payload: Option<uav_aero::AeroLoads>,
}
