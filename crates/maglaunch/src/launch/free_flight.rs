//! The UAV alone: 6-DOF with aerodynamics in the wind, gravity and optional thrust, from a
//! given position, velocity, attitude and rates (a free flight), or flying on after its
//! cart's phase of a takeoff ended. The [`PhaseKind::UavAlone`] phase.
//!
//! State: the 13-number rigid-body state of `body` with the reference point at the CoM; with
//! flight control ([`FlightControl`]) then the four actuator deflections
//! ([`crate::models::actuators`]: elevator, aileron, rudder, throttle) and the autopilot's four
//! integrals ([`crate::models::autopilot`]): 21 in all. Forces through the force-model context,
//! in this order: gravity, aerodynamics (`V_a = v - R^T w(t)`, body axes, density of the
//! standard atmosphere at the site altitude plus the height above the track, the surfaces at
//! their actuators' deflections or fixed), thrust (constant, or the propeller's at the
//! throttle and airspeed).
//!
//! Events: `ground_contact` (the CoM reaches the ground plane z = 0 of the track frame,
//! terminal failure); `stall` (the angle of attack rises through the critical angle; recorded
//! only); with an altitude loop, `autopilot_mode` (its output leaves or enters saturation at
//! the climb pitch: `altitude_hold`, `climb`); with an approach that flares, `autopilot_mode`
//! `flare` where the CoM passes the flare's start along the track; at `start + inhibit`,
//! `autopilot_engaged`. On a
//! takeoff, the climb-out rule ([`ClimbOut`]): `climb_out_complete` when the CoM rises through
//! the safe height, `climb_out_failed` when the airspeed falls through the least multiple of
//! the stall speed, the load factor rises through its limit, or the time limit passes first
//! (the run keeps only the first of these, [`super::run`]).

use super::events::{AutopilotMode, ClimbOutFailure, Event};
use super::phase::{Phase, PhaseKind, Recorder};
use super::rows::{ControlRow, UavObservation, UavRow};
use crate::body::{state_derivative, BodyState, BODY_STATE_LEN};
use crate::frames::EulerAngles;
use crate::models::actuators::{Actuators, Channels};
use crate::models::autopilot::{Autopilot, Law, Sensed};
use crate::models::gravity::Gravity;
use crate::models::uav_aero::{AeroLoads, Controls, UavAerodynamics};
use crate::models::uav_thrust::UavThrust;
use crate::models::wind::WindField;
use crate::models::{ForceContext, ForceModel};
use crate::numerics;
use crate::vehicle::uav::Uav;
use crate::wrench::Wrench;
use maglaunch_ode::{Direction, EventSpec, OdeSystem};

/// Actuators driven by an autopilot: the UAV's flight control.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlightControl {
    pub actuators: Actuators,
    pub autopilot: Autopilot,
}

/// States of a controlled UAV: body, actuators, autopilot integrals.
pub const CONTROLLED_STATE_LEN: usize = BODY_STATE_LEN + Channels::LEN + Autopilot::STATES;

/// The climb-out rule that decides whether a takeoff succeeded: the CoM at `safe_height_m`
/// above the track within `within_s` of release, with the airspeed never below
/// `min_stall_margin` times the 1 g stall speed and the load factor never above
/// `max_load_factor` on the way, and no ground contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClimbOut {
    pub safe_height_m: f64,
    pub within_s: f64,
    pub min_stall_margin: f64,
    pub max_load_factor: f64,
}

/// A takeoff's climb-out, as `summary.json` reports it: the verdict (`complete`, `failed`,
/// `undecided` when the run ended before the rule's time limit, `not_released`), its reason
/// and time, and the margins over the rule's window (release to the verdict, or to the end).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ClimbOutReport {
    pub verdict: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reason: Option<&'static str>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub t_s: Option<f64>,
    /// From release to the safe height.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub time_to_safe_height_s: Option<f64>,
    /// Least airspeed over the 1 g stall speed, and largest load factor, in the window.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub least_stall_margin: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub peak_load_factor: Option<f64>,
    pub safe_height_m: f64,
    pub within_s: f64,
    pub min_stall_margin: f64,
    pub max_load_factor: f64,
}

/// The free-flying UAV in its environment.
#[derive(Debug, Clone, PartialEq)]
pub struct FreeFlight {
    pub uav: Uav,
    pub wind: WindField,
    pub gravity: Gravity,
    pub aero: UavAerodynamics,
    pub thrust: UavThrust,
    pub control: Option<FlightControl>,
    /// The climb-out rule (takeoffs).
    pub climb_out: Option<ClimbOut>,
    /// When the flight began (a takeoff's release; a free flight's start): the autopilot
    /// engages its inhibit delay after, the climb-out's time limit counts from it.
    pub start_s: f64,
    stall_speed_m_s: f64,
    events: Vec<EventSpec>,
    kinds: Vec<Event>,
}

/// One evaluation of the UAV in its context: the surfaces and throttle it flies with, the
/// aerodynamic state, the thrust, and the autopilot's law (if controlled). (The context stays
/// the caller's local: moved into this struct it was copied in every RHS call.)
struct Evaluation {
    channels: Channels,
    aero: AeroLoads,
    thrust_n: f64,
    law: Option<Law>,
}

impl FreeFlight {
    pub fn new(uav: Uav, wind: WindField, gravity_m_s2: f64, site_altitude_m: f64) -> Self {
        let aero = UavAerodynamics { coefficients: uav.aero, controls: uav.controls, site_altitude_m };
        let thrust = UavThrust { thrust_n: uav.thrust_n, propeller: uav.propeller };
        let mut f = Self {
            uav,
            wind,
            gravity: Gravity { g_m_s2: gravity_m_s2 },
            aero,
            thrust,
            control: None,
            climb_out: None,
            start_s: 0.0,
            stall_speed_m_s: 0.0,
            events: Vec::new(),
            kinds: Vec::new(),
        };
        f.stall_speed_m_s = f.stall_speed_from_aero();
        f.lay_out_events();
        f
    }

    /// The same UAV flown by `control`.
    #[must_use]
    pub fn with_control(mut self, control: FlightControl) -> Self {
        self.control = Some(control);
        self.lay_out_events();
        self
    }

    /// The same UAV judged by the climb-out rule `rule`.
    #[must_use]
    pub fn with_climb_out(mut self, rule: ClimbOut) -> Self {
        self.climb_out = Some(rule);
        self.lay_out_events();
        self
    }

    /// The same flight beginning at `start_s` (a takeoff's release).
    #[must_use]
    pub fn starting_at(&self, start_s: f64) -> Self {
        Self { start_s, ..self.clone() }
    }

    fn lay_out_events(&mut self) {
        let spec = |direction, terminal| EventSpec { direction, terminal };
        let mut events = vec![spec(Direction::Falling, true), spec(Direction::Rising, false)];
        let mut kinds = vec![Event::GroundContact, Event::Stall];
        if self.control.is_some_and(|c| c.autopilot.altitude.is_some()) {
            events.extend([spec(Direction::Falling, false), spec(Direction::Rising, false)]);
            kinds.push(Event::AutopilotMode { mode: AutopilotMode::AltitudeHold });
            kinds.push(Event::AutopilotMode { mode: AutopilotMode::Climb });
        }
        if self.flare().is_some() {
            events.push(spec(Direction::Rising, false));
            kinds.push(Event::AutopilotMode { mode: AutopilotMode::Flare });
        }
        if self.climb_out.is_some() {
            events.extend([spec(Direction::Rising, false), spec(Direction::Falling, false)]);
            events.push(spec(Direction::Falling, false));
            kinds.push(Event::ClimbOutComplete);
            kinds.push(Event::ClimbOutFailed { reason: ClimbOutFailure::StallMargin });
            kinds.push(Event::ClimbOutFailed { reason: ClimbOutFailure::LoadFactor });
        }
        (self.events, self.kinds) = (events, kinds);
    }

    /// Where along the track an approach's flare starts (none without an approach that flares).
    fn flare(&self) -> Option<f64> {
        let approach = self.control.and_then(|c| c.autopilot.approach)?;
        (approach.flare_height_m > 0.0).then(|| approach.flare_x_m())
    }

    /// The number of states: 13, or [`CONTROLLED_STATE_LEN`] with flight control.
    pub fn state_len(&self) -> usize {
        if self.control.is_some() {
            CONTROLLED_STATE_LEN
        } else {
            BODY_STATE_LEN
        }
    }

    /// The initial state from the body state `body`: the actuators at their trims, the
    /// integrals at zero.
    pub fn initial_state<const N: usize>(&self, body: &[f64; BODY_STATE_LEN]) -> [f64; N] {
        let mut y = [0.0; N];
        y[..BODY_STATE_LEN].copy_from_slice(body);
        if let Some(c) = &self.control {
            y[BODY_STATE_LEN..BODY_STATE_LEN + Channels::LEN].copy_from_slice(&c.autopilot.trim.to_array());
        }
        y
    }

    /// The time the autopilot engages (infinite without one).
    pub fn engage_s(&self) -> f64 {
        self.control.map_or(f64::INFINITY, |c| self.start_s + c.autopilot.inhibit_s)
    }

    /// The UAV's 1 g stall speed at the site: `sqrt(2 m g / (rho S CL_max))`, with the
    /// density of the standard atmosphere at the site altitude and `CL_max` at its (trim)
    /// elevator.
    pub fn stall_speed_m_s(&self) -> f64 {
        self.stall_speed_m_s
    }

    fn stall_speed_from_aero(&self) -> f64 {
        let a = &self.aero.coefficients;
        let rho = crate::models::atmosphere::isa_density_kg_m3(self.aero.site_altitude_m);
        let weight_n = self.uav.mass.mass_kg * self.gravity.g_m_s2;
        (2.0 * weight_n / (rho * a.wing_area_m2 * a.max_lift_coefficient(self.aero.controls.elevator_rad)))
            .sqrt()
    }

    /// The context at `(t, y)`: one per RHS call, wind included.
    #[inline(always)]
    fn context(&self, t_s: f64, y: &[f64]) -> ForceContext {
        let s = BodyState::from_slice(y);
        ForceContext::free_body(t_s, s, &self.uav.mass, self.wind.velocity_t_m_s(t_s))
    }

    /// The fixed surfaces and throttle of an uncontrolled UAV (its mounted settings).
    fn fixed_channels(&self) -> Channels {
        let c = &self.uav.controls;
        Channels {
            elevator_rad: c.elevator_rad,
            aileron_rad: c.aileron_rad,
            rudder_rad: c.rudder_rad,
            throttle: self.uav.throttle,
        }
    }

    #[inline(always)]
    fn evaluate(&self, ctx: &ForceContext, y: &[f64]) -> Evaluation {
        let (channels, controls) = match self.control {
            Some(_) => {
                let c = Channels::from_slice(&y[BODY_STATE_LEN..]);
                (
                    c,
                    Controls {
                        elevator_rad: c.elevator_rad,
                        aileron_rad: c.aileron_rad,
                        rudder_rad: c.rudder_rad,
                    },
                )
            }
            None => (self.fixed_channels(), self.uav.controls),
        };
        let aero = self.aero.loads_with(ctx, controls);
        let thrust_n = self.thrust.thrust_n(channels.throttle, &aero);
        let law = self.control.map(|c| {
            let euler = EulerAngles::from_rotation(&ctx.rot_b_to_t);
            let sensed = Sensed {
                roll_rad: euler.roll_rad,
                pitch_rad: euler.pitch_rad,
                yaw_rad: euler.yaw_rad,
                omega_b_rad_s: ctx.state.omega_b_rad_s,
                height_m: -ctx.state.position_t_m.z,
                climb_rate_m_s: -ctx.velocity_t_m_s.z,
                airspeed_m_s: aero.airspeed_m_s,
                track_x_m: ctx.state.position_t_m.x,
                lateral_m: ctx.state.position_t_m.y,
                ground_speed_x_m_s: ctx.velocity_t_m_s.x,
                ground_speed_y_m_s: ctx.velocity_t_m_s.y,
            };
            let integrals = &y[BODY_STATE_LEN + Channels::LEN..];
            c.autopilot.law(&sensed, integrals, ctx.t_s >= self.engage_s())
        });
        Evaluation { channels, aero, thrust_n, law }
    }

    /// The total wrench about the CoM, in the documented order.
    fn wrench_sum(&self, ctx: &ForceContext, e: &Evaluation) -> Wrench {
        self.gravity.wrench(ctx) + e.aero.wrench() + UavThrust::wrench_of(e.thrust_n)
    }

    /// The observation at `(t, y)` with the aerodynamic state `aero` known (a mounted UAV's,
    /// evaluated in the assembly's motion) and the surfaces and throttle `channels` it is held
    /// at there.
    pub(crate) fn observe_mounted(&self, t_s: f64, body: &[f64], aero: AeroLoads) -> UavObservation {
        let ctx = self.context(t_s, body);
        let channels = self.control.map_or_else(|| self.fixed_channels(), |c| c.autopilot.trim);
        let thrust_n = self.thrust.thrust_n(channels.throttle, &aero);
        self.observe_in(&ctx, aero, self.control_row(channels, thrust_n))
    }

    /// The control channels of a row: for a UAV with flight control or a propeller.
    fn control_row(&self, channels: Channels, thrust_n: f64) -> Option<Box<ControlRow>> {
        (self.control.is_some() || self.thrust.propeller.is_some())
            .then(|| Box::new(ControlRow { channels, thrust_n }))
    }

    /// The observation in the context `ctx` with the aerodynamic state `aero` there.
    fn observe_in(
        &self,
        ctx: &ForceContext,
        aero: AeroLoads,
        controls: Option<Box<ControlRow>>,
    ) -> UavObservation {
        let (t_s, s) = (ctx.t_s, ctx.state);
        let v_t = ctx.velocity_t_m_s;
        UavObservation {
            t_s,
            state: s,
            velocity_t_m_s: v_t,
            euler: EulerAngles::from_rotation(&ctx.rot_b_to_t),
            aero,
            wind_t_m_s: ctx.wind_t_m_s,
            load_factor: -aero.force_b_n.z / self.uav.mass.mass_kg / self.gravity.g_m_s2,
            gamma_rad: (-v_t.z).atan2(numerics::hypot(v_t.x, v_t.y)),
            controls,
        }
    }

    /// The output row of the free UAV: its observation and its longitudinal acceleration
    /// (one context, one aerodynamic evaluation).
    pub fn row(&self, t_s: f64, y: &[f64]) -> UavRow {
        let ctx = self.context(t_s, y);
        let e = self.evaluate(&ctx, y);
        let w = self.wrench_sum(&ctx, &e);
        let s = &ctx.state;
        let (v_dot, _) = self.uav.mass.accelerations(&s.velocity_b_m_s, &s.omega_b_rad_s, &w);
        let a_b = v_dot + s.omega_b_rad_s.cross(&s.velocity_b_m_s);
        UavRow {
            obs: self.observe_in(&ctx, e.aero, self.control_row(e.channels, e.thrust_n)),
            attached: false,
            mount_normal_force_n: 0.0,
            ax_m_s2: (ctx.rot_b_to_t * a_b).x,
            relative: None,
        }
    }
}

impl FreeFlight {
    /// The state derivative at `(t, y)`, either state length ([`FreeFlight::state_len`]).
    pub fn rhs_slice(&self, t_s: f64, y: &[f64], dydt: &mut [f64]) {
        fn with<const N: usize>(f: &FreeFlight, t_s: f64, y: &[f64], dydt: &mut [f64]) {
            let (y, mut dy): ([f64; N], [f64; N]) = (y.try_into().expect("N states"), [0.0; N]);
            f.rhs(t_s, &y, &mut dy);
            dydt.copy_from_slice(&dy);
        }
        match y.len() {
            CONTROLLED_STATE_LEN => with::<CONTROLLED_STATE_LEN>(self, t_s, y, dydt),
            _ => with::<BODY_STATE_LEN>(self, t_s, y, dydt),
        }
    }

    /// The state derivative with the actuator of channel `channel` ([`Channels`] order)
    /// driven by `command` instead of the autopilot, and the autopilot's commands there: the
    /// loop broken at that actuator's input (the margins of `analysis::modes`). `y` and
    /// `dydt` have [`CONTROLLED_STATE_LEN`] states; `None` without flight control. (The
    /// channels' actuators are independent: the closed loop's derivative with one actuator's
    /// rate taken at `command` instead.)
    pub fn rhs_loop_broken(
        &self,
        t_s: f64,
        y: &[f64],
        dydt: &mut [f64],
        channel: usize,
        command: f64,
    ) -> Option<Channels> {
        let c = self.control?;
        self.rhs_slice(t_s, y, dydt);
        let ctx = self.context(t_s, y);
        let law = self.evaluate(&ctx, y).law?;
        let mut driving = law.commands.to_array();
        driving[channel] = command;
        let deflections = Channels::from_slice(&y[BODY_STATE_LEN..]);
        let rates = c.actuators.rates(&Channels::from_slice(&driving), &deflections);
        dydt[BODY_STATE_LEN + channel] = rates[channel];
        Some(law.commands)
    }
}

impl<const N: usize> OdeSystem<N> for FreeFlight {
    fn rhs(&self, t_s: f64, y: &[f64; N], dydt: &mut [f64; N]) {
        let ctx = self.context(t_s, y);
        let e = self.evaluate(&ctx, y);
        let w = self.wrench_sum(&ctx, &e);
        let s = &ctx.state;
        let acc = self.uav.mass.accelerations(&s.velocity_b_m_s, &s.omega_b_rad_s, &w);
        let (body, rest) = dydt.split_at_mut(BODY_STATE_LEN);
        let body: &mut [f64; BODY_STATE_LEN] = body.try_into().expect("13 body states");
        let y_body: &[f64; BODY_STATE_LEN] = y[..BODY_STATE_LEN].try_into().expect("13 body states");
        state_derivative(y_body, s, &ctx.velocity_t_m_s, acc, body);
        if let (Some(c), Some(law)) = (&self.control, &e.law) {
            let (actuators, integrals) = rest.split_at_mut(Channels::LEN);
            actuators.copy_from_slice(&c.actuators.rates(&law.commands, &e.channels));
            integrals.copy_from_slice(&law.integral_rates);
        }
    }

    fn events(&self) -> &[EventSpec] {
        &self.events
    }

    fn event_values(&self, t_s: f64, y: &[f64; N], out: &mut [f64]) {
        let ctx = self.context(t_s, y);
        let e = self.evaluate(&ctx, y);
        let height_m = -ctx.state.position_t_m.z;
        out[0] = height_m;
        out[1] = e.aero.alpha_rad - self.uav.aero.stall_alpha_rad;
        let mut k = 2;
        if let Some(law) = e.law.filter(|_| self.control.is_some_and(|c| c.autopilot.altitude.is_some())) {
            out[k] = law.climb_margin_rad;
            out[k + 1] = law.climb_margin_rad;
            k += 2;
        }
        if let Some(x_f) = self.flare() {
            out[k] = ctx.state.position_t_m.x - x_f;
            k += 1;
        }
        if let Some(rule) = &self.climb_out {
            let load_factor = -e.aero.force_b_n.z / self.uav.mass.mass_kg / self.gravity.g_m_s2;
            out[k] = height_m - rule.safe_height_m;
            out[k + 1] = e.aero.airspeed_m_s / self.stall_speed_m_s - rule.min_stall_margin;
            out[k + 2] = rule.max_load_factor - load_factor;
        }
    }
}

impl<const N: usize> Phase<N> for FreeFlight {
    fn kind(&self) -> PhaseKind {
        PhaseKind::UavAlone
    }

    fn event(&self, index: usize) -> Event {
        self.kinds[index]
    }

    fn record(&self, t_s: f64, y: &[f64; N], rec: &mut Recorder<'_>) {
        rec.uav.push(self.row(t_s, y));
    }

    fn model_forces_n(&self, t_s: f64, y: &[f64; N]) -> Vec<(&'static str, f64)> {
        let ctx = self.context(t_s, y);
        let e = self.evaluate(&ctx, y);
        vec![
            (Gravity::NAME, self.gravity.wrench(&ctx).force_norm_if_finite()),
            (UavAerodynamics::NAME, e.aero.wrench().force_norm_if_finite()),
            (UavThrust::NAME, UavThrust::wrench_of(e.thrust_n).force_norm_if_finite()),
        ]
    }

    fn tstops_s(&self) -> Vec<f64> {
        Vec::new()
    }

    fn timed_events_s(&self) -> Vec<(f64, Event)> {
        let mut timed = Vec::new();
        if self.control.is_some() {
            timed.push((self.engage_s(), Event::AutopilotEngaged));
        }
        if let Some(rule) = &self.climb_out {
            timed.push((
                self.start_s + rule.within_s,
                Event::ClimbOutFailed { reason: ClimbOutFailure::TimeLimit },
            ));
        }
        timed
    }

    fn input_switch_times_s(&self) -> Vec<f64> {
        self.wind.switch_times_s()
    }

    /// The climb-out is decided once: its first event ends the watch for the others.
    fn once_group(&self, event: Event) -> Option<u8> {
        matches!(event, Event::ClimbOutComplete | Event::ClimbOutFailed { .. }).then_some(0)
    }
}
