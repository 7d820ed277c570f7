//! The landing (issue 27): the UAV flies its approach down to the levitating cart, which the
//! linear motor drives to meet it.
//!
//! **Approach**: one phase with both bodies integrated together (the cart's motor follows the
//! UAV, so neither can run ahead of the other): the cart's states (13 body states and its
//! models', the motor's thrust lag among them) then the controlled UAV's 21
//! ([`FreeFlight`] under its [`Approach`](crate::models::autopilot::Approach) autopilot). The
//! bodies do not touch: each has its own forces, as in a takeoff's separated phases. Until the
//! UAV's CoM comes within `start_behind_m` behind the mount point along the track (the event
//! `cart_tracking`, a handover to the tracking phase) the motor is commanded zero; from then
//! on the commanded thrust is a PID law on the UAV's position and speed relative to the mount
//! point (its speed term the feedforward of the UAV's speed), its integral a state of the
//! phase with back-calculation anti-windup:
//!
//! ```text
//!   T_u = m_c (wn^2 (e + wi I) + 2 zeta wn e'),   e = x_u - x_m,  e' = x_u' - x_m'
//!   T_c = clamp(T_u, -T_max, T_max)
//!   dI/dt = e + (T_c - T_u) / (m_c wn^2 wi T_t),   T_t = 1 / wn     (I = 0 until the start)
//!   dT_a/dt = (T_c - T_a) / tau                                      (the motor's lag, models::thrust_lag)
//! ```
//!
//! with `x_m` the mount point's track x (the UAV's CoM when mounted: `[uav.mount]`'s position
//! on the cart), `m_c` the cart's mass: inside the thrust limit and with a short lag the error
//! obeys `e''' + 2 zeta wn e'' + wn^2 e' + wn^2 wi e = a_u' - F'/m_c` (F the cart's drag and
//! other forces), so the mount point settles under a UAV flying at constant speed against a
//! constant drag (without the integral the drag would leave `F / (m_c wn^2)`: 2.5 m for the
//! calm preset's 6.9 N at 18 m/s).
//!
//! **Touchdown**: the UAV's CoM descends to the mount point's height, measured along the
//! mount's normal (the cart's body z: where the pads begin to compress; the event `touchdown`,
//! falling). Within the mount's window along and across the track it is a touchdown; outside
//! it the UAV has missed the cart (`missed_capture`, a failure). The summary's `touchdown`
//! block gives the relative state: offsets, the relative speeds along, across and down, the
//! UAV's attitude against the mount's. The pads' contact, the latch and the braking that
//! follow are [`touchdown`](super::touchdown)'s phases.
//!
//! Frames: track frame T (x along the track, y right, z down); heights are up (`-z`). Units SI.
//! WARNING: the tracking law senses the UAV's state ideally (no measurement delay or noise);
//! the motor's force limit is symmetric and independent of speed.

use super::assembly::Assembly;
use super::dynamics::CartDynamics;
use super::error::RunError;
use super::events::Event;
use super::free_flight::{FreeFlight, CONTROLLED_STATE_LEN};
use super::phase::{Phase, PhaseKind, Recorder};
use super::rows::MountRelative;
use crate::body::{BodyState, BODY_STATE_LEN};
use crate::frames::EulerAngles;
use crate::models::mount_pads::MountPads;
use maglaunch_ode::{Direction, EventSpec, OdeSystem};
use nalgebra::Vector3;

/// The UAV's states in a landing: it flies under its autopilot.
pub const UAV_STATES: usize = CONTROLLED_STATE_LEN;

/// The tracking law's own states (its integral), after the cart's and the UAV's.
pub const TRACKING_STATES: usize = 1;

/// The cart's tracking law (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CartTracking {
    pub natural_frequency_rad_s: f64,
    pub damping_ratio: f64,
    /// `wi`, 1/s: the integral's weight against the position error.
    pub integral_rate_per_s: f64,
    pub max_thrust_n: f64,
    /// The law starts when the UAV's CoM is this far behind the mount point along the track.
    pub start_behind_m: f64,
}

/// Where on the cart the UAV lands: the mount point (the UAV's CoM when mounted, cart body
/// axes), and how far from it along and across the track a touchdown still counts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LandingMount {
    pub position_b_m: Vector3<f64>,
    pub incidence_rad: f64,
    pub window_along_m: f64,
    pub window_across_m: f64,
}

/// When the latch closes on a UAV on the pads (besides the mount's window along and across).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CaptureWindow {
    /// The UAV's speed over the mount in the mount's plane.
    pub max_speed_m_s: f64,
    /// Its speed toward the pads.
    pub max_sink_m_s: f64,
    /// Its pitch and roll against the mount's.
    pub max_attitude_rad: f64,
    /// After the touchdown: a window not met by then is a missed capture.
    pub within_s: f64,
}

/// A landing template: the approach, contact and captured phases are made from it.
#[derive(Debug, Clone, PartialEq)]
pub struct Landing {
    /// The cart, its motor with a thrust lag (the tracking law drives it).
    pub cart: CartDynamics,
    /// The UAV under its approach autopilot.
    pub uav: FreeFlight,
    /// The UAV's start (body states).
    pub uav_start: [f64; BODY_STATE_LEN],
    pub mount: LandingMount,
    pub tracking: CartTracking,
    /// The mount's pads (the contact phase).
    pub pads: MountPads,
    pub capture: CaptureWindow,
    /// The largest force of the pads or the cradle on the UAV (above it: `hard_landing`).
    pub max_interface_load_n: f64,
    /// The UAV this far above the pads after the touchdown has bounced.
    pub bounce_clearance_m: f64,
    /// The motor's braking force after the capture.
    pub brake_thrust_n: f64,
    /// Cart and UAV as one body after the capture (the takeoff's attached assembly).
    pub assembly: Assembly,
}

/// The touchdown, as `summary.json` reports it.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TouchdownReport {
    pub t_s: f64,
    /// Inside the mount's window (else the UAV missed the cart).
    pub on_mount: bool,
    /// UAV CoM minus mount point, along (x) and across (y) the track.
    pub along_m: f64,
    pub across_m: f64,
    /// UAV minus mount point velocity along and across; the sink toward the mount (down
    /// positive).
    pub relative_speed_along_m_s: f64,
    pub relative_speed_across_m_s: f64,
    pub relative_sink_m_s: f64,
    /// The UAV's pitch above the mount's (cart pitch plus incidence) and its roll above the
    /// cart's.
    pub relative_pitch_rad: f64,
    pub relative_roll_rad: f64,
    pub cart_speed_m_s: f64,
    pub uav_airspeed_m_s: f64,
    pub window_along_m: f64,
    pub window_across_m: f64,
}

/// The mount point's track position and velocity at the cart state `y`.
pub(crate) fn mount_point(mount_b_m: &Vector3<f64>, y: &[f64]) -> (Vector3<f64>, Vector3<f64>) {
    let s = BodyState::from_slice(y);
    let rot = s.attitude.to_rotation_matrix();
    let arm = rot * mount_b_m;
    let velocity = rot * (s.velocity_b_m_s + s.omega_b_rad_s.cross(mount_b_m));
    (s.position_t_m + arm, velocity)
}

/// The UAV's CoM position and velocity, track frame, at its state `y`.
pub(crate) fn uav_point(y: &[f64]) -> (Vector3<f64>, Vector3<f64>) {
    let s = BodyState::from_slice(y);
    (s.position_t_m, s.attitude * s.velocity_b_m_s)
}

impl Landing {
    /// The motor's lag: its time constant and its state's index in the cart's states.
    pub(crate) fn lag(&self) -> (f64, usize) {
        let lag = self.cart.models.motor.lag.expect("validation asks a landing's motor for a thrust lag");
        (lag.time_constant_s, super::CART_STATE_LEN + lag.state_index)
    }

    /// The tracking law at the cart state `yc`, the UAV state `yu` and the integral
    /// `integral`: the commanded (saturated) thrust and the integral's rate.
    pub fn tracking_law(&self, yc: &[f64], yu: &[f64], integral: f64) -> (f64, f64) {
        let t = &self.tracking;
        let ((p_m, v_m), (p_u, v_u)) = (mount_point(&self.mount.position_b_m, yc), uav_point(yu));
        let (e, e_dot) = (p_u.x - p_m.x, v_u.x - v_m.x);
        let (wn, wi) = (t.natural_frequency_rad_s, t.integral_rate_per_s);
        let m = self.cart.cart.mass.mass_kg;
        let unsaturated = m * (wn * wn * (e + wi * integral) + 2.0 * t.damping_ratio * wn * e_dot);
        let commanded = unsaturated.clamp(-t.max_thrust_n, t.max_thrust_n);
        let integral_gain = m * wn * wn * wi;
        let back = if integral_gain > 0.0 { (commanded - unsaturated) * wn / integral_gain } else { 0.0 };
        (commanded, e + back)
    }

    /// The UAV's CoM against the mount point at the cart state `yc` and the UAV state `yu`:
    /// its offset and its velocity (track frame).
    pub(crate) fn offset_from_mount(&self, yc: &[f64], yu: &[f64]) -> (Vector3<f64>, Vector3<f64>) {
        let ((p_m, v_m), (p_u, v_u)) = (mount_point(&self.mount.position_b_m, yc), uav_point(yu));
        (p_u - p_m, v_u - v_m)
    }

    /// The UAV's pitch and roll against the mount's (the cart's and the incidence) at the
    /// cart state `yc` and the UAV's `yu`.
    pub(crate) fn relative_attitude_rad(&self, yc: &[f64], yu: &[f64]) -> (f64, f64) {
        let euler = |y: &[f64]| {
            EulerAngles::from_rotation(BodyState::from_slice(y).attitude.to_rotation_matrix().matrix())
        };
        let (ec, eu) = (euler(yc), euler(yu));
        (eu.pitch_rad - (ec.pitch_rad + self.mount.incidence_rad), eu.roll_rad - ec.roll_rad)
    }

    /// Each body's force models' force magnitudes (N) at `(t, yc, yu)`, the cart's first.
    pub(crate) fn apart_forces_n(
        &self,
        t_s: f64,
        yc: &[f64],
        yu: &[f64; UAV_STATES],
    ) -> Vec<(&'static str, f64)> {
        let mut forces = self.cart.model_forces_n(t_s, yc);
        forces.extend(Phase::<UAV_STATES>::model_forces_n(&self.uav, t_s, yu));
        forces
    }

    /// The touchdown's report at the cart state `yc` and the UAV state `yu`.
    pub fn touchdown_report(&self, t_s: f64, yc: &[f64], yu: &[f64]) -> TouchdownReport {
        let ((_, v_m), (_, v_u)) = (mount_point(&self.mount.position_b_m, yc), uav_point(yu));
        let (offset, relative) = (self.offset_from_mount(yc, yu), v_u - v_m);
        let (along_m, across_m) = (offset.0.x, offset.0.y);
        let (relative_pitch_rad, relative_roll_rad) = self.relative_attitude_rad(yc, yu);
        let m = &self.mount;
        let wind = self.uav.wind.velocity_t_m_s(t_s);
        TouchdownReport {
            t_s,
            on_mount: along_m.abs() <= m.window_along_m && across_m.abs() <= m.window_across_m,
            along_m,
            across_m,
            relative_speed_along_m_s: relative.x,
            relative_speed_across_m_s: relative.y,
            relative_sink_m_s: relative.z,
            relative_pitch_rad,
            relative_roll_rad,
            cart_speed_m_s: v_m.x,
            uav_airspeed_m_s: (v_u - wind).norm(),
            window_along_m: m.window_along_m,
            window_across_m: m.window_across_m,
        }
    }
}

/// The events of a phase over both bodies apart: the cart's, then the UAV's, then the
/// phase's own ([`JoinedEvents::push`]).
pub(crate) struct JoinedEvents {
    pub specs: Vec<EventSpec>,
    pub kinds: Vec<Event>,
    cart: usize,
    uav: usize,
}

impl JoinedEvents {
    /// The two bodies' own events.
    pub fn of(landing: &Landing) -> Self {
        let cart_specs = landing.cart.event_specs();
        let uav_specs = <FreeFlight as OdeSystem<UAV_STATES>>::events(&landing.uav);
        let specs = cart_specs.iter().chain(uav_specs).copied().collect();
        let mut kinds: Vec<Event> = (0..cart_specs.len()).map(|i| landing.cart.event_kind(i)).collect();
        kinds.extend((0..uav_specs.len()).map(|i| Phase::<UAV_STATES>::event(&landing.uav, i)));
        Self { specs, kinds, cart: cart_specs.len(), uav: uav_specs.len() }
    }

    /// Appends one of the phase's own events.
    pub fn push(&mut self, kind: Event, direction: Direction, terminal: bool) {
        self.specs.push(EventSpec { direction, terminal });
        self.kinds.push(kind);
    }

    /// Writes the two bodies' event values at `(t, yc, yu)` into `out`; returns the rest of
    /// it, for the phase's own.
    pub fn body_values<'o>(
        &self,
        landing: &Landing,
        t_s: f64,
        (yc, yu): (&[f64], &[f64; UAV_STATES]),
        out: &'o mut [f64],
    ) -> &'o mut [f64] {
        let (cart, rest) = out.split_at_mut(self.cart);
        let (uav, own) = rest.split_at_mut(self.uav);
        landing.cart.event_values_slice(yc, cart);
        <FreeFlight as OdeSystem<UAV_STATES>>::event_values(&landing.uav, t_s, yu, uav);
        own
    }
}

/// The approach phase with `NC` cart states, then the UAV's 21 and the tracking integral (see
/// the module docs): before the tracking starts (watching for it) or after.
pub(crate) struct ApproachPhase<'a, const NC: usize> {
    landing: &'a Landing,
    tracking: bool,
    events: JoinedEvents,
}

impl<'a, const NC: usize> ApproachPhase<'a, NC> {
    pub fn new(landing: &'a Landing, tracking: bool) -> Self {
        let mut events = JoinedEvents::of(landing);
        if !tracking {
            events.push(Event::CartTracking, Direction::Rising, true);
        }
        events.push(Event::Touchdown, Direction::Falling, true);
        Self { landing, tracking, events }
    }

    /// The phase's state split into the cart's and the UAV's (the tracking integral is last).
    fn split<const N: usize>(y: &[f64; N]) -> ([f64; NC], [f64; UAV_STATES]) {
        let (c, u, _) = split_joined::<NC, N>(y);
        (c, u)
    }
}

/// The initial state of an approach: the cart's from its body state `cart0` (its models' own
/// states at zero), the UAV's start (its actuators at their trims, its integrals at zero), the
/// tracking integral at zero.
pub(crate) fn approach_start<const NC: usize, const N: usize>(
    landing: &Landing,
    cart0: &[f64; BODY_STATE_LEN],
) -> [f64; N] {
    let mut y = [0.0; N];
    let cart: [f64; NC] = landing.cart.initial_state(cart0);
    let uav: [f64; UAV_STATES] = landing.uav.initial_state(&landing.uav_start);
    y[..NC].copy_from_slice(&cart);
    y[NC..NC + UAV_STATES].copy_from_slice(&uav);
    y
}

impl Landing {
    /// The two bodies' derivatives apart, each under its own forces, into `dc` and `du`, and
    /// the tracking integral's rate (the motor's lag follows the tracking law, zero before it
    /// starts, not the profile).
    pub(crate) fn apart_rhs<const NC: usize>(
        &self,
        tracking: bool,
        t_s: f64,
        (yc, yu, integral): (&[f64; NC], &[f64; UAV_STATES], f64),
        (dc, du): (&mut [f64; NC], &mut [f64; UAV_STATES]),
    ) -> f64 {
        self.cart.rhs_slice(t_s, yc, dc);
        <FreeFlight as OdeSystem<UAV_STATES>>::rhs(&self.uav, t_s, yu, du);
        let (tau_s, lag) = self.lag();
        let (commanded_n, integral_rate) =
            if tracking { self.tracking_law(yc, yu, integral) } else { (0.0, 0.0) };
        dc[lag] = (commanded_n - yc[lag]) / tau_s;
        integral_rate
    }
}

/// The joined state `y` split into the cart's, the UAV's and the tracking integral.
pub(crate) fn split_joined<const NC: usize, const N: usize>(
    y: &[f64; N],
) -> ([f64; NC], [f64; UAV_STATES], f64) {
    let (c, u) = y.split_at(NC);
    (
        c.try_into().expect("NC cart states"),
        u[..UAV_STATES].try_into().expect("21 UAV states"),
        y[NC + UAV_STATES],
    )
}

/// Writes the two bodies' derivatives and the integral's rate into the joined `dydt`.
pub(crate) fn join_derivative<const NC: usize, const N: usize>(
    dc: &[f64; NC],
    du: &[f64; UAV_STATES],
    integral_rate: f64,
    dydt: &mut [f64; N],
) {
    dydt[..NC].copy_from_slice(dc);
    dydt[NC..NC + UAV_STATES].copy_from_slice(du);
    dydt[NC + UAV_STATES] = integral_rate;
}

impl<const NC: usize, const N: usize> OdeSystem<N> for ApproachPhase<'_, NC> {
    fn rhs(&self, t_s: f64, y: &[f64; N], dydt: &mut [f64; N]) {
        let (yc, yu, integral) = split_joined::<NC, N>(y);
        let (mut dc, mut du) = ([0.0; NC], [0.0; UAV_STATES]);
        let rate = self.landing.apart_rhs(self.tracking, t_s, (&yc, &yu, integral), (&mut dc, &mut du));
        join_derivative(&dc, &du, rate, dydt);
    }

    fn events(&self) -> &[EventSpec] {
        &self.events.specs
    }

    fn event_values(&self, t_s: f64, y: &[f64; N], out: &mut [f64]) {
        let (yc, yu) = Self::split(y);
        let own = self.events.body_values(self.landing, t_s, (&yc, &yu), out);
        let (offset, _) = self.landing.offset_from_mount(&yc, &yu);
        let mut k = 0;
        if !self.tracking {
            own[k] = offset.x + self.landing.tracking.start_behind_m;
            k += 1;
        }
        // The UAV's CoM above the mount point along the mount's normal (the cart's body z):
        // the pads' compression, negated, so that the contact starts at none.
        let normal_t = BodyState::from_slice(&yc).attitude * Vector3::z();
        own[k] = -offset.dot(&normal_t);
    }
}

impl<const NC: usize, const N: usize> Phase<N> for ApproachPhase<'_, NC> {
    fn kind(&self) -> PhaseKind {
        PhaseKind::Approach
    }

    fn event(&self, index: usize) -> Event {
        self.events.kinds[index]
    }

    fn record(&self, t_s: f64, y: &[f64; N], rec: &mut Recorder<'_>) {
        let (yc, yu) = Self::split(y);
        rec.cart.push(self.landing.cart.observe(t_s, &yc));
        let mut row = self.landing.uav.row(t_s, &yu);
        let (offset_t_m, velocity_t_m_s) = self.landing.offset_from_mount(&yc, &yu);
        row.relative =
            Some(Box::new(MountRelative { offset_t_m, velocity_t_m_s, ..MountRelative::default() }));
        rec.uav.push(row);
    }

    fn tstops_s(&self) -> Vec<f64> {
        Vec::new()
    }

    fn input_switch_times_s(&self) -> Vec<f64> {
        self.landing.cart.models.wind.switch_times_s()
    }

    fn timed_events_s(&self) -> Vec<(f64, Event)> {
        Phase::<UAV_STATES>::timed_events_s(&self.landing.uav)
    }

    fn model_limit(&self, event: Event, t_s: f64, y: &[f64; N]) -> RunError {
        let (yc, _) = Self::split(y);
        self.landing.cart.outside_field_model(event, t_s, &yc)
    }

    fn model_forces_n(&self, t_s: f64, y: &[f64; N]) -> Vec<(&'static str, f64)> {
        let (yc, yu) = Self::split(y);
        self.landing.apart_forces_n(t_s, &yc, &yu)
    }
}
