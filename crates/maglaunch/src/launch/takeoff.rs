//! The takeoff (paper section 5): the UAV rides the levitating cart, lifts off it, flies on.
//!
//! **Attached**: cart and UAV are one rigid [`Assembly`] (13 states and the cart's models'):
//! the combined mass, the UAV's aerodynamics at the mount, and the mount's interface force
//! from the UAV's own Newton equation, `F_mount = m_u a_u - F_aero - m_u g`; its normal
//! component (vertical in the track frame, pressing the UAV up positive: the cradle carries
//! the UAV's weight, a pusher its thrust) is recorded every step.
//! It falls to zero when the lift (with the vertical part of the other aerodynamic forces)
//! carries the weight: the paper's separation rule.
//!
//! **Separation** is a terminal event, the first rule to fire of: the lift rule (the normal
//! force falling below minus the latch preload: lift carrying the weight plus the preload),
//! a commanded airspeed, the release point along the track. The lift rule may be gated by a
//! least airspeed and a least ground speed (all must hold: one event function, the largest
//! of `N + preload` in N and each speed's shortfall in m/s, at or below zero while all
//! hold) and held for a dwell: the condition then arms the release (`release_armed`, which
//! ends the attached phase watching for it) and an armed attached phase releases the UAV at
//! arming plus the dwell unless the condition is lost first (`release_disarmed`, back to
//! watching). The armed phase watches the condition with a hysteresis of
//! [`RELEASE_HYSTERESIS`] (the arming root may sit on either side of the zero), so a phase
//! does not disarm at its own start. (A gust that lifts the UAV off early at too low an
//! airspeed is what the gates and the dwell are for: launchers latch the UAV until both
//! lift and speed are there.) Both bodies continue from the same state and no longer act on each other, so each
//! is a phase of its own, integrated with its own steps over the same output grid: the UAV
//! **alone** ([`FreeFlight`], 13 states) and the **separated** cart (its own mass again, its
//! thrust braking to a stop (the default), cut or continuing as the scenario says). The UAV
//! runs first: its ground contact ends the run, so the cart's phase ends there too; a
//! terminal cart event (a rail contact, `track_end`) ends only the cart's phase.
//! (Integrated together, the UAV's steps were cut to the cart's, whose levitation modes set
//! them: 26 states at the cart's step cost twice the work of the two phases apart.)
//!
//! Support damping: the scenario's damping ratio is that of the loaded assembly (built from
//! the assembly's mass and stiffness, `scenario::build`); the coefficient stays with the
//! supports after separation, so the empty cart is damped more (a physical damper does not
//! change when the UAV leaves).
//!
//! The brake (`models::motor`) pushes against the cart's motion until it stands still and
//! then holds it; the summary lists it as a segment of `-F_brake` from separation until the
//! cart's speed first falls within the brake's speed band.

use super::assembly::Assembly;
pub use super::assembly::Mount;
use super::dynamics::CartDynamics;
use super::error::RunError;
use super::events::{Event, SeparationReason};
use super::free_flight::FreeFlight;
use super::phase::{Phase, PhaseKind, Recorder};
use super::rows::{Observation, UavRow};
use crate::body::{BodyState, SingularMass, BODY_STATE_LEN};
use crate::models::motor::Brake;
use crate::models::uav_aero::AeroLoads;
use crate::vehicle::uav::Uav;
use maglaunch_ode::{Direction, EventSpec, OdeSystem};
use nalgebra::Vector3;

/// What ends the attached phase (the first rule that fires).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeparationRule {
    /// Release when the mount's normal force falls to minus the latch force.
    pub on_lift: bool,
    /// The lift rule waits for this airspeed.
    pub min_airspeed_m_s: Option<f64>,
    /// The lift rule waits for this ground speed (of the UAV's CoM).
    pub min_ground_speed_m_s: Option<f64>,
    /// The lift rule's conditions must hold this long (0: release at once).
    pub dwell_s: f64,
    /// Release at this airspeed, whatever the lift.
    pub airspeed_m_s: Option<f64>,
    /// Release when the cart's reference point reaches this distance along the track.
    pub track_length_m: Option<f64>,
}

/// The band (N for the force, m/s for a speed gate) by which the lift rule's condition must
/// rise above zero to disarm an armed release: far above the arming root's error (about
/// 1e-11 at the event tolerance), far below any physical change.
pub const RELEASE_HYSTERESIS: f64 = 1e-6;

/// The cart's thrust after separation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum AfterSeparation {
    Continue,
    Cut,
    /// Reverse thrust of this size until the cart would stop.
    Brake {
        thrust_n: f64,
    },
}

/// A takeoff template, immutable: the attached, separated and UAV-alone phases are made
/// from it ([`Simulation::run`](super::Simulation::run) runs them).
#[derive(Debug, Clone, PartialEq)]
pub struct Takeoff {
    /// The cart alone, with its models (wind included).
    pub cart: CartDynamics,
    pub uav: Uav,
    pub mount: Mount,
    pub rule: SeparationRule,
    pub after: AfterSeparation,
    pub site_altitude_m: f64,
    /// For the summary's comparison with a conventional catapult.
    pub catapult_peak_g: f64,
    assembly: Assembly,
    free: FreeFlight,
    attached_events: Vec<EventSpec>,
    /// The attached phase's events once the release is armed (the lift rule's rising).
    armed_events: Vec<EventSpec>,
}

/// The separation, as `summary.json` reports it.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Separation {
    pub t_s: f64,
    pub reason: SeparationReason,
    /// The rule that fired, in words with its settings.
    pub rule: String,
    /// When a dwelling lift rule's condition began to hold (the last arming).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub armed_s: Option<f64>,
    pub ground_speed_m_s: f64,
    pub airspeed_m_s: f64,
    pub distance_m: f64,
    pub peak_accel_g: f64,
    pub mean_accel_g: f64,
    /// A conventional catapult's peak (a parameter; the paper: 10 g and more) and how many
    /// times lower the magnetic launcher's peak is.
    pub catapult_peak_g: f64,
    pub catapult_over_magnetic: f64,
}

const SEPARATION_REASONS: [SeparationReason; 3] =
    [SeparationReason::Lift, SeparationReason::Airspeed, SeparationReason::ReleasePoint];

impl Takeoff {
    pub fn new(
        cart: CartDynamics,
        uav: Uav,
        mount: Mount,
        rule: SeparationRule,
        after: AfterSeparation,
        site_altitude_m: f64,
    ) -> Result<Self, SingularMass> {
        let assembly = Assembly::new(&cart, &uav, mount, site_altitude_m)?;
        let cart_events = assembly.dynamics.event_specs();
        let mut attached_events = cart_events.to_vec();
        attached_events.push(EventSpec { direction: Direction::Falling, terminal: true });
        attached_events.extend([EventSpec { direction: Direction::Rising, terminal: true }; 2]);
        let mut armed_events = attached_events.clone();
        armed_events[cart_events.len()].direction = Direction::Rising;
        let free = FreeFlight::new(
            uav.clone(),
            cart.models.wind.clone(),
            cart.models.gravity.g_m_s2,
            site_altitude_m,
        );
        Ok(Self {
            cart,
            uav,
            mount,
            rule,
            after,
            site_altitude_m,
            catapult_peak_g: 10.0,
            assembly,
            free,
            attached_events,
            armed_events,
        })
    }

    /// The assembly: the cart's models with the UAV's mass and its mounted aerodynamics.
    pub fn assembly(&self) -> &CartDynamics {
        &self.assembly.dynamics
    }

    /// The UAV's own state, rigidly carried by the assembly at cart state `y`.
    pub fn uav_state(&self, y: &[f64]) -> [f64; BODY_STATE_LEN] {
        self.assembly.uav_state(y)
    }

    /// Normal force of the mount on the UAV (pressing it up positive) and the UAV's
    /// longitudinal acceleration, at assembly state `y` (costs one RHS evaluation).
    pub fn mount_force(&self, t_s: f64, y: &[f64]) -> (f64, f64) {
        self.assembly.mount_force(t_s, y)
    }

    /// The mount's normal force and the UAV's airspeed at `(t, y)`; with the assembly's
    /// derivative `dy` there known, only the UAV's aerodynamics are evaluated.
    #[inline]
    fn mount_force_and_airspeed(&self, t_s: f64, y: &[f64], dy: Option<&[f64]>) -> (f64, f64) {
        let asm = &self.assembly;
        let ctx = asm.dynamics.context(t_s, y);
        let acc = match dy {
            Some(dy) => (Vector3::new(dy[7], dy[8], dy[9]), Vector3::new(dy[10], dy[11], dy[12])),
            None => asm.dynamics.accelerations_in(&ctx),
        };
        let aero = asm.payload().loads(&ctx);
        (asm.mount_force_in(&ctx, acc, &aero).0, aero.airspeed_m_s)
    }

    /// The UAV's aerodynamic state while it rides the assembly at state `y` (UAV axes).
    fn mounted_aero(&self, t_s: f64, y: &[f64]) -> AeroLoads {
        self.assembly.payload().loads(&self.assembly.dynamics.context(t_s, y))
    }

    /// The attached phase, watching for the release (`armed_at_s: None`) or with the release
    /// armed at that time (a dwelling lift rule).
    pub(crate) fn attached(&self, armed_at_s: Option<f64>) -> Attached<'_> {
        Attached { tk: self, armed_at_s }
    }

    /// The lift rule's condition from the mount's normal force and the UAV's airspeed at
    /// assembly state `y`: at or below zero while the rule and all its gates hold.
    #[inline]
    fn lift_condition(&self, normal_n: f64, airspeed_m_s: f64, y: &[f64]) -> f64 {
        let r = &self.rule;
        let mut g = normal_n + self.mount.latch_force_n;
        if let Some(v) = r.min_airspeed_m_s {
            g = g.max(v - airspeed_m_s);
        }
        if let Some(v) = r.min_ground_speed_m_s {
            g = g.max(v - self.uav_ground_speed_m_s(y));
        }
        g
    }

    /// The UAV's ground speed while it rides the assembly at state `y` (its CoM's).
    fn uav_ground_speed_m_s(&self, y: &[f64]) -> f64 {
        BodyState::from_slice(&self.uav_state(y)).velocity_b_m_s.norm()
    }

    /// The rule that released the UAV, in words with its settings (for the summary).
    pub fn rule_fired(&self, reason: SeparationReason) -> String {
        let r = &self.rule;
        match reason {
            SeparationReason::Lift => {
                let preload = self.mount.latch_force_n;
                let mut all = vec![match preload {
                    0.0 => "lift carries the weight".to_owned(),
                    p => format!("lift carries the weight plus the {p} N latch preload"),
                }];
                all.extend(r.min_airspeed_m_s.map(|v| format!("airspeed >= {v} m/s")));
                all.extend(r.min_ground_speed_m_s.map(|v| format!("ground speed >= {v} m/s")));
                let held = if r.dwell_s > 0.0 { format!(", held {} s", r.dwell_s) } else { String::new() };
                format!("{}{held}", all.join(" and "))
            }
            SeparationReason::Airspeed => {
                format!("airspeed reached {} m/s", r.airspeed_m_s.unwrap_or(f64::NAN))
            }
            SeparationReason::ReleasePoint => {
                format!("cart reached {} m along the track", r.track_length_m.unwrap_or(f64::NAN))
            }
        }
    }

    /// The cart's phase after separation at `t_sep`.
    pub(crate) fn separated_cart(&self, t_sep: f64) -> SeparatedCart {
        SeparatedCart(self.cart_after(t_sep))
    }

    /// The UAV in free flight (after separation).
    pub fn alone(&self) -> &FreeFlight {
        &self.free
    }

    /// The same takeoff with the UAV flying as `free` after separation (its flight control
    /// and climb-out rule).
    #[must_use]
    pub fn with_free_flight(mut self, free: FreeFlight) -> Self {
        self.free = free;
        self
    }

    /// The separation figures from the rows recorded up to and including the separation row.
    pub(crate) fn separation_report(
        &self,
        uav: &[UavRow],
        cart: &[Observation],
        t_s: f64,
        reason: SeparationReason,
        armed_s: Option<f64>,
    ) -> Separation {
        let g = self.cart.models.gravity.g_m_s2;
        let (Some(last_uav), Some(last_cart)) = (uav.last(), cart.last()) else {
            unreachable!("the attached phase records its first row before it can separate")
        };
        let peak = uav.iter().fold(0.0_f64, |m, r| m.max(r.ax_m_s2.abs())) / g;
        Separation {
            t_s,
            reason,
            rule: self.rule_fired(reason),
            armed_s: armed_s.filter(|_| reason == SeparationReason::Lift),
            ground_speed_m_s: last_uav.obs.velocity_t_m_s.norm(),
            airspeed_m_s: last_uav.obs.aero.airspeed_m_s,
            distance_m: last_cart.state.position_t_m.x,
            peak_accel_g: peak,
            mean_accel_g: uav.iter().map(|r| r.ax_m_s2).sum::<f64>() / uav.len() as f64 / g,
            catapult_peak_g: self.catapult_peak_g,
            catapult_over_magnetic: self.catapult_peak_g / peak,
        }
    }

    /// The cart alone after separation at `t_sep`: its motor profile is the one applied over
    /// the whole run (the segments before separation, then the rest of the profile, or
    /// nothing), and for `Brake` the brake from `t_sep` on.
    fn cart_after(&self, t_sep: f64) -> CartDynamics {
        let mut cart = self.cart.clone();
        let profile = &self.cart.models.motor.profile;
        let motor = &mut cart.models.motor;
        motor.profile.segments = match self.after {
            AfterSeparation::Continue => profile.segments.clone(),
            AfterSeparation::Cut | AfterSeparation::Brake { .. } => profile.until(t_sep),
        };
        if let AfterSeparation::Brake { thrust_n } = self.after {
            motor.brake = Some(Brake {
                from_s: t_sep,
                thrust_n: thrust_n.abs(),
                speed_band_m_s: Brake::SPEED_BAND_M_S,
            });
        }
        cart
    }
}

/// The attached phase as an ODE system: the assembly (its 13 body states and its models'
/// own, `N` in all) plus the separation events; with a dwelling lift rule, watching for
/// the release or with it armed since `armed_at_s`.
pub(crate) struct Attached<'a> {
    tk: &'a Takeoff,
    armed_at_s: Option<f64>,
}

impl Attached<'_> {
    /// The separation rules' event values; `mount` gives the mount's normal force and the
    /// UAV's airspeed at `(t, y)` (one evaluation of its aerodynamics serves both).
    fn separation_values(&self, t_s: f64, y: &[f64], mount: impl FnOnce() -> (f64, f64), out: &mut [f64]) {
        let tk = self.tk;
        let r = &tk.rule;
        let n = tk.assembly().event_specs().len();
        tk.assembly().event_values_slice(y, &mut out[..n]);
        out[n] = 1.0;
        out[n + 1] = -1.0;
        if r.on_lift {
            let (normal, airspeed) = mount();
            let g = tk.lift_condition(normal, airspeed, y);
            out[n] = if self.armed_at_s.is_some() { g - RELEASE_HYSTERESIS } else { g };
            if let Some(v) = r.airspeed_m_s {
                out[n + 1] = airspeed - v;
            }
        } else if let Some(v) = r.airspeed_m_s {
            out[n + 1] = tk.mounted_aero(t_s, y).airspeed_m_s - v;
        }
        out[n + 2] = r.track_length_m.map_or(-1.0, |l| y[0] - l);
    }
}

impl<const N: usize> OdeSystem<N> for Attached<'_> {
    #[inline]
    fn rhs(&self, t_s: f64, y: &[f64; N], dydt: &mut [f64; N]) {
        self.tk.assembly().rhs_slice(t_s, y, dydt);
    }

    fn events(&self) -> &[EventSpec] {
        if self.armed_at_s.is_some() {
            &self.tk.armed_events
        } else {
            &self.tk.attached_events
        }
    }

    fn event_values(&self, t_s: f64, y: &[f64; N], out: &mut [f64]) {
        self.separation_values(t_s, y, || self.tk.mount_force_and_airspeed(t_s, y, None), out);
    }

    fn event_values_with_derivative(&self, t_s: f64, y: &[f64; N], dydt: &[f64; N], out: &mut [f64]) {
        self.separation_values(t_s, y, || self.tk.mount_force_and_airspeed(t_s, y, Some(dydt)), out);
    }
}

impl<const N: usize> Phase<N> for Attached<'_> {
    fn kind(&self) -> PhaseKind {
        PhaseKind::Attached
    }

    fn event(&self, index: usize) -> Event {
        let tk = self.tk;
        let n = tk.assembly().event_specs().len();
        match index.checked_sub(n) {
            None => tk.assembly().event_kind(index),
            Some(0) if self.armed_at_s.is_some() => Event::ReleaseDisarmed,
            Some(0) if tk.rule.dwell_s > 0.0 => Event::ReleaseArmed,
            Some(k) => Event::Separation { reason: SEPARATION_REASONS[k] },
        }
    }

    fn timed_stop(&self) -> Option<(f64, Event)> {
        let armed = self.armed_at_s?;
        Some((armed + self.tk.rule.dwell_s, Event::Separation { reason: SeparationReason::Lift }))
    }

    fn record(&self, t_s: f64, y: &[f64; N], rec: &mut Recorder<'_>) {
        self.tk.assembly.record(&self.tk.free, t_s, y, rec);
    }

    fn model_forces_n(&self, t_s: f64, y: &[f64; N]) -> Vec<(&'static str, f64)> {
        self.tk.assembly().model_forces_n(t_s, y)
    }

    fn tstops_s(&self) -> Vec<f64> {
        self.tk.assembly().models.motor.profile.switch_times_s()
    }

    fn input_switch_times_s(&self) -> Vec<f64> {
        self.tk.assembly().models.wind.switch_times_s()
    }

    fn model_limit(&self, event: Event, t_s: f64, y: &[f64; N]) -> RunError {
        self.tk.assembly().outside_field_model(event, t_s, y)
    }
}

/// The cart after separation: its own mass again, its motor as [`Takeoff::cart_after`] set it.
/// The UAV flies its own phase ([`FreeFlight`]) beside it: the two bodies no longer interact,
/// so each is integrated with its own steps (the UAV's are not cut to the cart's).
pub(crate) struct SeparatedCart(pub CartDynamics);

impl<const N: usize> OdeSystem<N> for SeparatedCart {
    #[inline]
    fn rhs(&self, t_s: f64, y: &[f64; N], dydt: &mut [f64; N]) {
        self.0.rhs_slice(t_s, y, dydt);
    }

    fn events(&self) -> &[EventSpec] {
        self.0.event_specs()
    }

    fn event_values(&self, _t_s: f64, y: &[f64; N], out: &mut [f64]) {
        self.0.event_values_slice(y, out);
    }
}

impl<const N: usize> Phase<N> for SeparatedCart {
    fn kind(&self) -> PhaseKind {
        PhaseKind::Separated
    }

    fn event(&self, index: usize) -> Event {
        self.0.event_kind(index)
    }

    fn record(&self, t_s: f64, y: &[f64; N], rec: &mut Recorder<'_>) {
        rec.cart.push(self.0.observe(t_s, y));
    }

    fn model_forces_n(&self, t_s: f64, y: &[f64; N]) -> Vec<(&'static str, f64)> {
        self.0.model_forces_n(t_s, y)
    }

    fn tstops_s(&self) -> Vec<f64> {
        self.0.models.motor.profile.switch_times_s()
    }

    fn input_switch_times_s(&self) -> Vec<f64> {
        self.0.models.wind.switch_times_s()
    }

    fn model_limit(&self, event: Event, t_s: f64, y: &[f64; N]) -> RunError {
        self.0.outside_field_model(event, t_s, y)
    }
}
