//! The cart's right-hand side (the [`PhaseKind::Cart`] phase, and the attached assembly's):
//! context -> force models in a fixed order -> Newton-Euler.
//!
//! The models and their order are the one list of [`crate::models::cart_models`]: gravity,
//! levitation, rail contact, motor, aerodynamic drag, stator guide, lateral stabiliser, the
//! mounted UAV's aerodynamics while it rides the cart, magnetic drag. Their wrenches about O are summed and
//! [`MassProperties::accelerations`](crate::body::MassProperties::accelerations) solves the
//! paper's Eq. 1 (standard signs).

use super::error::RunError;
use super::events::{self, Event};
use super::phase::{Phase, PhaseKind, Recorder};
use super::rows::Observation;
use crate::body::{state_derivative, BodyState, BODY_STATE_LEN};
use crate::frames::EulerAngles;
pub use crate::models::cart_models::{BuiltCartModels, CartModels, ModelSections};
use crate::models::contact::ContactResponse;
use crate::models::track_profile::TrackProfile;
use crate::models::uav_aero::AeroLoads;
use crate::models::{ForceContext, LoadSum, ObservedLoads, MAX_MODEL_STATES, SUPPORT_COUNT};
use crate::vehicle::cart::Cart;
use maglaunch_ode::{EventSpec, OdeSystem};
use nalgebra::Vector3;

/// Length of the cart's body state (one rigid body); the states its models own follow
/// (`CartDynamics::state_len`).
pub const CART_STATE_LEN: usize = BODY_STATE_LEN;

/// The cart and its force models: everything the RHS needs, immutable during a run.
#[derive(Debug, Clone, PartialEq)]
pub struct CartDynamics {
    pub cart: Cart,
    pub models: CartModels,
    /// Track y of the rail centre line under each support.
    pub rail_y_m: [f64; SUPPORT_COUNT],
    /// Track x of the end of the track: the reference point reaching it is `track_end`.
    pub track_length_m: f64,
    /// The rails' irregularities (straight and level by default): each support's gap and
    /// offset are measured from the rail under it.
    pub track_profile: TrackProfile,
    event_specs: Vec<EventSpec>,
    event_kinds: Vec<Event>,
}

/// The outputs at one instant with what other outputs are computed from: the body
/// accelerations `(v', w')` of the state derivative and the mounted UAV's aerodynamics.
pub struct Observed {
    pub obs: Observation,
    pub acc: (Vector3<f64>, Vector3<f64>),
    pub payload: Option<AeroLoads>,
}

impl CartDynamics {
    pub fn new(cart: Cart, models: CartModels, rail_y_m: [f64; SUPPORT_COUNT], track_length_m: f64) -> Self {
        let terminal = models.contact.response == ContactResponse::Stop;
        let (event_specs, event_kinds) = events::cart_events(terminal, models.levitation.field().is_some());
        Self {
            cart,
            models,
            rail_y_m,
            track_length_m,
            track_profile: TrackProfile::default(),
            event_specs,
            event_kinds,
        }
    }

    /// The event functions' directions and terminal flags (the same for every state length).
    pub fn event_specs(&self) -> &[EventSpec] {
        &self.event_specs
    }

    /// What event `index` of [`OdeSystem::events`] stands for.
    pub fn event_kind(&self, index: usize) -> Event {
        self.event_kinds[index]
    }

    /// The error a `field_range` event stands for: where the support left the table.
    pub fn outside_field_model(&self, event: Event, t_s: f64, y: &[f64]) -> RunError {
        let (Some(support), Some(field)) = (event.support(), self.models.levitation.field()) else {
            return RunError::ModelLimit { event: event.name(), t_s, state: y.to_vec() };
        };
        let (gap_m, offset_m) = self.support_positions_m(y)[support];
        let (_, u_max_m, g_min_m, g_max_m) = field.table.range_m();
        RunError::OutsideFieldModel {
            support: crate::vehicle::cart::SUPPORT_NAMES[support],
            t_s,
            gap_m,
            offset_m,
            g_min_m,
            g_max_m,
            u_max_m,
        }
    }

    /// The cart's state length: its 13 body states and the states its models own.
    pub fn state_len(&self) -> usize {
        CART_STATE_LEN + self.models.state_len()
    }

    /// The full initial state from the body's: the models' own states start at zero (a
    /// thrust lag's applied thrust starts from rest).
    pub fn initial_state<const N: usize>(&self, body: &[f64; CART_STATE_LEN]) -> [f64; N] {
        let mut y = [0.0; N];
        y[..CART_STATE_LEN].copy_from_slice(body);
        y
    }

    /// The force-model context at `(t, y)` (body states, then the models' own), wind
    /// included: built once per RHS call.
    #[inline]
    pub fn context(&self, t_s: f64, y: &[f64]) -> ForceContext {
        // The models' own states (none for most carts: no copy then).
        let mut model_states = [0.0; MAX_MODEL_STATES];
        for (slot, v) in model_states.iter_mut().zip(&y[CART_STATE_LEN..]) {
            *slot = *v;
        }
        let wind = self.models.wind.velocity_t_m_s(t_s);
        let state = BodyState::from_slice(y);
        self.cart.context(t_s, state, &self.rail_y_m, &self.track_profile, wind, model_states)
    }

    /// The body accelerations `(v', w')` in the context `ctx` (body axes).
    #[inline]
    pub fn accelerations_in(&self, ctx: &ForceContext) -> (Vector3<f64>, Vector3<f64>) {
        // The models' loads in the list's order ([`crate::models::cart_models`]).
        let mut sum = LoadSum::default();
        self.models.accumulate(ctx, &mut sum);
        let load = sum.total(ctx);
        let s = &ctx.state;
        self.cart.mass.accelerations(&s.velocity_b_m_s, &s.omega_b_rad_s, &load)
    }

    /// `dy/dt` at `(t, y)`, for any state length (`y.len() == self.state_len()`).
    #[inline(always)]
    pub fn rhs_slice(&self, t_s: f64, y: &[f64], dydt: &mut [f64]) {
        let ctx = self.context(t_s, y);
        let acc = self.accelerations_in(&ctx);
        state_derivative(y, &ctx.state, &ctx.velocity_t_m_s, acc, dydt);
        if y.len() > CART_STATE_LEN {
            self.models.state_derivative(&ctx, &mut dydt[CART_STATE_LEN..]);
        }
    }

    /// Each force model's force magnitude (N) at `(t, y)`, in evaluation order.
    pub fn model_forces_n(&self, t_s: f64, y: &[f64]) -> Vec<(&'static str, f64)> {
        self.models.forces_n(&self.context(t_s, y))
    }

    /// All outputs at `(t, y)`; costs one RHS evaluation.
    pub fn observe(&self, t_s: f64, y: &[f64]) -> Observation {
        self.observe_in(&self.context(t_s, y)).obs
    }

    /// The outputs in the context `ctx`, with what the mount force is computed from.
    pub fn observe_in(&self, ctx: &ForceContext) -> Observed {
        let t_s = ctx.t_s;
        // The same sum as the right-hand side's, keeping the supports' and the mounted UAV's parts.
        let (mut sum, mut parts) = (LoadSum::default(), ObservedLoads::default());
        self.models.accumulate_observed(ctx, &mut sum, &mut parts);
        let (load, ObservedLoads { supports: loads, payload }) = (sum.total(ctx), parts);
        let s = &ctx.state;
        let (v_dot, w_dot) = self.cart.mass.accelerations(&s.velocity_b_m_s, &s.omega_b_rad_s, &load);
        let accel_b = v_dot + s.omega_b_rad_s.cross(&s.velocity_b_m_s);
        let support_forces_n = std::array::from_fn(|i| {
            let k = &ctx.supports[i];
            loads[i].up_n + self.models.contact.support_force_n(k.gap_m, k.gap_rate_m_s)
        });
        let obs = Observation {
            t_s,
            state: *s,
            velocity_t_m_s: ctx.velocity_t_m_s,
            acceleration_t_m_s2: ctx.rot_b_to_t * accel_b,
            euler: EulerAngles::from_rotation(&ctx.rot_b_to_t),
            gaps_m: ctx.supports.map(|k| k.gap_m),
            offsets_m: ctx.supports.map(|k| k.offset_m),
            support_forces_n,
            lateral_forces_n: loads.map(|l| l.lateral_n),
            thrust_n: self.models.motor.applied_thrust_n(ctx),
            stabiliser_n: self.models.stabiliser.as_ref().map(|s| s.applied_n(ctx)),
        };
        Observed { obs, acc: (v_dot, w_dot), payload }
    }

    /// Gaps and lateral offsets (from the rails) of the four supports at state `y`.
    pub fn support_positions_m(&self, y: &[f64]) -> [(f64, f64); SUPPORT_COUNT] {
        // One rotation matrix for the four points, a plain loop, and no profile lookups on a
        // flat track: this runs at every step's end and in every root search.
        let s = BodyState::from_slice(y);
        let rot = s.attitude.to_rotation_matrix();
        let flat = self.track_profile.is_flat();
        let mut out = [(0.0, 0.0); SUPPORT_COUNT];
        for ((o, p_b), rail_y) in out.iter_mut().zip(self.cart.supports_b_m()).zip(&self.rail_y_m) {
            let p = s.position_t_m + rot * p_b;
            let (h, l) = if flat {
                (0.0, 0.0)
            } else {
                let d = self.track_profile.at(p.x);
                (d.height_m, d.lateral_m)
            };
            *o = (-p.z - h, p.y - rail_y - l);
        }
        out
    }
}

/// The cart with `N = state_len()` states (13, or more with models that own states).
impl<const N: usize> OdeSystem<N> for CartDynamics {
    #[inline]
    fn rhs(&self, t_s: f64, y: &[f64; N], dydt: &mut [f64; N]) {
        self.rhs_slice(t_s, y, dydt);
    }

    fn events(&self) -> &[EventSpec] {
        &self.event_specs
    }

    fn event_values(&self, _t_s: f64, y: &[f64; N], out: &mut [f64]) {
        self.event_values_slice(y, out);
    }
}

impl CartDynamics {
    /// The event functions at state `y` (any state length).
    pub(crate) fn event_values_slice(&self, y: &[f64], out: &mut [f64]) {
        let positions = self.support_positions_m(y);
        for (i, (gap, _)) in positions.iter().enumerate() {
            out[i] = gap - self.models.contact.clearance_m;
            out[SUPPORT_COUNT + i] = self.models.contact.lift_off_gap_m - gap;
        }
        if let Some(field) = self.models.levitation.field() {
            let (u_min, u_max, g_min, g_max) = field.table.range_m();
            for (i, (gap, u)) in positions.into_iter().enumerate() {
                let (lo, hi) = field.lateral_limits.at(gap);
                out[2 * SUPPORT_COUNT + i] = (hi - u).min(u - lo);
                out[3 * SUPPORT_COUNT + i] = (u - u_min).min(u_max - u).min(gap - g_min).min(g_max - gap);
            }
        }
        out[self.event_specs.len() - 1] = y[0] - self.track_length_m;
    }
}

impl<const N: usize> Phase<N> for CartDynamics {
    fn kind(&self) -> PhaseKind {
        PhaseKind::Cart
    }

    fn event(&self, index: usize) -> Event {
        self.event_kind(index)
    }

    fn record(&self, t_s: f64, y: &[f64; N], rec: &mut Recorder<'_>) {
        rec.cart.push(self.observe(t_s, y));
    }

    fn model_forces_n(&self, t_s: f64, y: &[f64; N]) -> Vec<(&'static str, f64)> {
        CartDynamics::model_forces_n(self, t_s, y)
    }

    fn tstops_s(&self) -> Vec<f64> {
        self.models.motor.profile.switch_times_s()
    }

    fn input_switch_times_s(&self) -> Vec<f64> {
        self.models.wind.switch_times_s()
    }

    fn model_limit(&self, event: Event, t_s: f64, y: &[f64; N]) -> RunError {
        self.outside_field_model(event, t_s, y)
    }
}
