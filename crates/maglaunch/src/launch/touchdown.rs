//! After a landing's touchdown: the UAV on the pads, the latch, the captured assembly braked
//! to a stop (issue 27).
//!
//! **Contact** (from the touchdown): the approach's two bodies and the tracking law, with the
//! pads' force between them ([`MountPads`]): on the UAV at its CoM, on the cart (opposite) at
//! the contact point, the UAV's CoM put onto the mount's plane. Both bodies' equations are
//! linear in an added wrench, so the pads' accelerations are added to each body's own
//! derivative (`MassProperties::accelerations` at zero velocity and rates is exactly that
//! linear part). The phase ends at the first of:
//! - `captured` (handover): the latch's window met: in contact (compression >= 0), the UAV's
//!   speed over the mount within `max_speed_m_s` in the mount's plane, its speed into the
//!   pads down to `max_sink_m_s` (one-sided: the pads have stopped its sink, and a UAV they
//!   throw back up may still be caught while it touches them; a two-sided window would be
//!   met only for microseconds at the stiff pads' largest compression, between two steps),
//!   its pitch and roll against the mount's within `max_attitude_rad`. One event
//!   function, the largest of each ratio to its limit less one and `-d / clearance`: at or
//!   below zero exactly when all hold;
//! - `bounce`: the UAV `bounce_clearance_m` above the pads (its compression at minus that);
//! - `missed_capture`: the UAV's CoM out of the mount's window along or across, or the
//!   latch's window not met within `within_s` of the touchdown (a timed stop);
//! - any of the cart's and the UAV's own terminal events.
//!
//! `hard_landing` is recorded (once) where the pads' force on the UAV (normal and friction)
//! rises through the limit.
//!
//! **Captured**: the takeoff's rigid [`Assembly`] from the latch's instant, its state from
//! [`Assembly::captured_state`] (momentum kept) and the cart's model states (the motor's lag
//! among them), braked by the motor (`brake_thrust_n`, through its lag); `stopped` is
//! recorded (once) when the cart's speed first falls to [`STOPPED_SPEED_M_S`] (at the
//! capture if it is already there), and the brake then holds the assembly to the run's end,
//! where it floats at its static sink. `hard_landing` is watched on the mount's whole force on
//! the UAV too (the cradle's, the pusher's and any side load), unless the pads recorded it.
//!
//! **Extrema as rows**: the contact phase has a row at each local maximum of the pads' whole
//! force on the UAV (normal and friction: where its rate, a central difference along the
//! phase's own derivative, falls through zero), both phases one at each local minimum of every support's gap (its rate rising
//! through zero). A heavy damper's largest force is Kelvin-Voigt's jump to `c d'` at the
//! touchdown itself, which the report adds. The report's peaks and least gaps are read from the rows, so they are the
//! integrator's extrema, not the output grid's samples. (At a least gap the cart is lowest
//! and its heave's upward acceleration, so the cradle's load, nearly largest: the cradle's
//! peak is read at those rows and the grid's.)
//!
//! Frames: track T (x along, y right, z down), body axes for the accelerations. Units SI.
//! WARNING: the pads act at the UAV's CoM (no pitching moment from their offset); the latch is
//! rigid and closes at once; the UAV's autopilot flies on, unaware of the contact, until the
//! capture (then its surfaces are frozen at the mount as in a takeoff's attached phase).

use super::assembly::Assembly;
use super::error::RunError;
use super::events::{Event, STOPPED_SPEED_M_S};
use super::landing::{join_derivative, split_joined, uav_point, JoinedEvents, Landing, UAV_STATES};
use super::phase::{Phase, PhaseKind, Recorder};
use super::rows::{MountRelative, Observation, UavRow};
use crate::body::{BodyState, BODY_STATE_LEN};
use crate::models::motor::Brake;
use crate::models::mount_pads::PadLoad;
use crate::models::SUPPORT_COUNT;
use crate::vehicle::cart::SUPPORT_NAMES;
use crate::wrench::Wrench;
use maglaunch_ode::{Direction, EventSpec, OdeSystem};
use nalgebra::Vector3;

/// The pads between the bodies at one instant (track frame).
struct Contact {
    load: PadLoad,
    /// Where the pads push the cart: the UAV's CoM put onto the mount's plane.
    point_t: Vector3<f64>,
    /// The mount's normal (the cart's body z).
    normal_t: Vector3<f64>,
    /// The UAV's CoM against the mount point: offset and velocity.
    offset_t: Vector3<f64>,
    relative_t: Vector3<f64>,
}

/// The pads between the cart at state `yc` and the UAV at `yu`.
fn pads_between(l: &Landing, yc: &[f64], yu: &[f64]) -> Contact {
    let (offset_t, relative_t) = l.offset_from_mount(yc, yu);
    let normal_t = BodyState::from_slice(yc).attitude * Vector3::z();
    let load = l.pads.load(&offset_t, &relative_t, &normal_t);
    let point_t = uav_point(yu).0 - normal_t * load.compression_m;
    Contact { load, point_t, normal_t, offset_t, relative_t }
}

/// The body accelerations `(v', w')` the pads add to the cart (`yc`) and the UAV (`yu`).
type PadAccelerations = ((Vector3<f64>, Vector3<f64>), (Vector3<f64>, Vector3<f64>));

fn pad_accelerations(
    l: &Landing,
    yc: &[f64],
    yu: &[f64],
    load: &PadLoad,
    point_t: &Vector3<f64>,
) -> PadAccelerations {
    let (c, u) = (BodyState::from_slice(yc), BodyState::from_slice(yu));
    let zero = Vector3::zeros();
    let to_cart = c.attitude.inverse();
    let arm_b = to_cart * (point_t - c.position_t_m);
    let on_cart = Wrench::at_point(to_cart * -load.on_uav_t_n, &arm_b);
    let mass_u = &l.uav.uav.mass;
    let on_uav = Wrench::at_point(u.attitude.inverse() * load.on_uav_t_n, &mass_u.com_b_m);
    (l.cart.cart.mass.accelerations(&zero, &zero, &on_cart), mass_u.accelerations(&zero, &zero, &on_uav))
}

fn add_accelerations(d: &mut [f64], (v_dot, w_dot): (Vector3<f64>, Vector3<f64>)) {
    for k in 0..3 {
        d[7 + k] += v_dot[k];
        d[10 + k] += w_dot[k];
    }
}

/// Each support's gap rate (m/s, opening positive) at `(t, y)`: measured from the rail under
/// it, as the levitation sees it (a rough track's slope included).
fn gap_rates_m_s(cart: &super::dynamics::CartDynamics, t_s: f64, y: &[f64]) -> [f64; SUPPORT_COUNT] {
    cart.context(t_s, y).supports.map(|k| k.gap_rate_m_s)
}

/// The contact phase (see the module docs): the joined state of the approach.
pub(crate) struct ContactPhase<'a, const NC: usize> {
    landing: &'a Landing,
    touchdown_s: f64,
    events: JoinedEvents,
}

/// The contact phase's own events, after the cart's and the UAV's.
const CONTACT_EVENTS: [(Event, Direction, bool); 5] = [
    (Event::Bounce, Direction::Falling, true),
    (Event::MissedCapture, Direction::Falling, true),
    (Event::HardLanding, Direction::Falling, false),
    (Event::Captured, Direction::Falling, true),
    (Event::PadLoadPeak, Direction::Falling, false),
];

/// Each support's least-gap event (rows only), last in both phases.
fn least_gap_events() -> impl Iterator<Item = (EventSpec, Event)> {
    (0..SUPPORT_COUNT).map(|support| {
        (EventSpec { direction: Direction::Rising, terminal: false }, Event::LeastGap { support })
    })
}

impl<'a, const NC: usize> ContactPhase<'a, NC> {
    pub fn new(landing: &'a Landing, touchdown_s: f64) -> Self {
        let mut events = JoinedEvents::of(landing);
        for (kind, direction, terminal) in CONTACT_EVENTS {
            events.push(kind, direction, terminal);
        }
        for (spec, kind) in least_gap_events() {
            events.push(kind, spec.direction, spec.terminal);
        }
        Self { landing, touchdown_s, events }
    }

    /// The capture latch's condition: at or below zero while its window holds.
    fn capture_condition(&self, yc: &[f64], yu: &[f64], contact: &Contact) -> f64 {
        let w = &self.landing.capture;
        let load = &contact.load;
        let in_plane = (contact.relative_t - contact.normal_t * load.closing_m_s).norm();
        let (pitch, roll) = self.landing.relative_attitude_rad(yc, yu);
        let ratios = [
            in_plane / w.max_speed_m_s,
            load.closing_m_s / w.max_sink_m_s,
            pitch.abs() / w.max_attitude_rad,
            roll.abs() / w.max_attitude_rad,
        ];
        let window = ratios.into_iter().fold(f64::NEG_INFINITY, f64::max) - 1.0;
        window.max(-load.compression_m / self.landing.bounce_clearance_m)
    }

    /// The rate of the pads' whole force on the UAV, `d|F|/dt`, at `(t, y)` while they push,
    /// else -1: a central difference along the phase's own derivative (one more evaluation of
    /// it; 1 us either side, far inside the pads' 0.3 ms and up quarter periods: a relative error
    /// of about 1e-9 where the force turns).
    fn pad_force_rate<const N: usize>(&self, t_s: f64, y: &[f64; N], load: &PadLoad) -> f64 {
        const H_S: f64 = 1e-6;
        if load.normal_n <= 0.0 {
            return -1.0;
        }
        let mut dy = [0.0; N];
        self.rhs(t_s, y, &mut dy);
        let force_at = |sign: f64| {
            let mut z = *y;
            for (zk, dk) in z.iter_mut().zip(&dy) {
                *zk += sign * H_S * dk;
            }
            let (yc, yu, _) = split_joined::<NC, N>(&z);
            pads_between(self.landing, &yc, &yu).load.on_uav_t_n.norm()
        };
        (force_at(1.0) - force_at(-1.0)) / (2.0 * H_S)
    }
}

impl<const NC: usize, const N: usize> OdeSystem<N> for ContactPhase<'_, NC> {
    fn rhs(&self, t_s: f64, y: &[f64; N], dydt: &mut [f64; N]) {
        let l = self.landing;
        let (yc, yu, integral) = split_joined::<NC, N>(y);
        let (mut dc, mut du) = ([0.0; NC], [0.0; UAV_STATES]);
        let rate = l.apart_rhs(true, t_s, (&yc, &yu, integral), (&mut dc, &mut du));
        let contact = pads_between(l, &yc, &yu);
        if contact.load.on_uav_t_n != Vector3::zeros() {
            let (on_cart, on_uav) = pad_accelerations(l, &yc, &yu, &contact.load, &contact.point_t);
            add_accelerations(&mut dc, on_cart);
            add_accelerations(&mut du, on_uav);
        }
        join_derivative(&dc, &du, rate, dydt);
    }

    fn events(&self) -> &[EventSpec] {
        &self.events.specs
    }

    fn event_values(&self, t_s: f64, y: &[f64; N], out: &mut [f64]) {
        let l = self.landing;
        let (yc, yu, _) = split_joined::<NC, N>(y);
        let own = self.events.body_values(l, t_s, (&yc, &yu), out);
        let contact = pads_between(l, &yc, &yu);
        let (load, offset) = (&contact.load, &contact.offset_t);
        own[0] = load.compression_m + l.bounce_clearance_m;
        own[1] = (l.mount.window_along_m - offset.x.abs()).min(l.mount.window_across_m - offset.y.abs());
        own[2] = l.max_interface_load_n - load.on_uav_t_n.norm();
        own[3] = self.capture_condition(&yc, &yu, &contact);
        own[4] = self.pad_force_rate(t_s, y, load);
        own[5..].copy_from_slice(&gap_rates_m_s(&l.cart, t_s, &yc));
    }
}

impl<const NC: usize, const N: usize> Phase<N> for ContactPhase<'_, NC> {
    fn kind(&self) -> PhaseKind {
        PhaseKind::Contact
    }

    fn event(&self, index: usize) -> Event {
        self.events.kinds[index]
    }

    /// The rows of the bodies apart, their accelerations with the pads' (the UAV's row gives
    /// the pads' normal force as its mount force).
    fn record(&self, t_s: f64, y: &[f64; N], rec: &mut Recorder<'_>) {
        let l = self.landing;
        let (yc, yu, _) = split_joined::<NC, N>(y);
        let Contact { load, point_t, offset_t, relative_t, .. } = pads_between(l, &yc, &yu);
        let (on_cart, on_uav) = pad_accelerations(l, &yc, &yu, &load, &point_t);
        let mut cart = l.cart.observe(t_s, &yc);
        cart.acceleration_t_m_s2 += cart.state.attitude * on_cart.0;
        let mut uav = l.uav.row(t_s, &yu);
        uav.ax_m_s2 += (uav.obs.state.attitude * on_uav.0).x;
        uav.mount_normal_force_n = load.normal_n;
        uav.relative = Some(Box::new(MountRelative {
            offset_t_m: offset_t,
            velocity_t_m_s: relative_t,
            pad_friction_n: load.friction_n,
            force_t_n: load.on_uav_t_n,
        }));
        rec.cart.push(cart);
        rec.uav.push(uav);
    }

    fn tstops_s(&self) -> Vec<f64> {
        Vec::new()
    }

    fn input_switch_times_s(&self) -> Vec<f64> {
        self.landing.cart.models.wind.switch_times_s()
    }

    /// Half the inverse of the pads' natural frequency with the two bodies' reduced mass: the
    /// phase starts at the touchdown with no pad force, where the step-size heuristic would
    /// choose the approach's steps.
    fn max_step_s(&self) -> Option<f64> {
        let (mc, mu) = (self.landing.cart.cart.mass.mass_kg, self.landing.uav.uav.mass.mass_kg);
        Some(0.5 / self.landing.pads.natural_frequency_rad_s(mc * mu / (mc + mu)))
    }

    fn timed_events_s(&self) -> Vec<(f64, Event)> {
        Phase::<UAV_STATES>::timed_events_s(&self.landing.uav)
    }

    fn timed_stop(&self) -> Option<(f64, Event)> {
        Some((self.touchdown_s + self.landing.capture.within_s, Event::MissedCapture))
    }

    fn once_group(&self, event: Event) -> Option<u8> {
        (event == Event::HardLanding).then_some(0)
    }

    fn model_limit(&self, event: Event, t_s: f64, y: &[f64; N]) -> RunError {
        self.landing.cart.outside_field_model(event, t_s, &y[..NC])
    }

    fn model_forces_n(&self, t_s: f64, y: &[f64; N]) -> Vec<(&'static str, f64)> {
        let l = self.landing;
        let (yc, yu, _) = split_joined::<NC, N>(y);
        let mut forces = l.apart_forces_n(t_s, &yc, &yu);
        forces.push(("mount pads", pads_between(l, &yc, &yu).load.on_uav_t_n.norm()));
        forces
    }
}

/// The joined state at the capture: the assembly's body state (momentum kept), then the
/// cart's model states (the assembly's models are the cart's and the mounted UAV's, which
/// owns none: the same layout).
pub(crate) fn captured_start<const NC: usize, const N: usize>(l: &Landing, y: &[f64; N]) -> [f64; NC] {
    let (yc, yu, _) = split_joined::<NC, N>(y);
    let mut out = yc;
    out[..BODY_STATE_LEN].copy_from_slice(&l.assembly.captured_state(&yc, &yu[..BODY_STATE_LEN]));
    out
}

/// The captured assembly braked to a stop (see the module docs).
pub(crate) struct CapturedPhase<'a> {
    landing: &'a Landing,
    /// The assembly with its motor braking from the capture on.
    assembly: Assembly,
    watch_hard_landing: bool,
    /// Whether the stop is still to come (else the cart was at rest at the capture).
    watch_stop: bool,
    events: Vec<EventSpec>,
    kinds: Vec<Event>,
}

impl<'a> CapturedPhase<'a> {
    /// From the capture at `captured_s`; `watch_hard_landing` unless the pads recorded one,
    /// `watch_stop` unless the cart was at rest at the capture (`stopped` recorded there).
    pub fn new(landing: &'a Landing, captured_s: f64, watch_hard_landing: bool, watch_stop: bool) -> Self {
        let mut assembly = landing.assembly.clone();
        // Within its band the brake is a speed feedback of gain F / band through the motor's
        // lag tau: `v'' + v' / tau + F v / (band M tau) = 0`, damped 0.707 at band = 2 F tau / M
        // (0.49 m/s for 50 N, 20 ms, 4.07 kg). The takeoff's 0.05 m/s band, with the lag, rings
        // at 17 Hz with the cart's pitch for as long as the brake holds.
        let (tau_s, _) = landing.lag();
        let band = 2.0 * landing.brake_thrust_n * tau_s / assembly.dynamics.cart.mass.mass_kg;
        assembly.dynamics.models.motor.brake = Some(Brake {
            from_s: captured_s,
            thrust_n: landing.brake_thrust_n,
            speed_band_m_s: band.max(Brake::SPEED_BAND_M_S),
        });
        let cart = &assembly.dynamics;
        let mut events = cart.event_specs().to_vec();
        let mut kinds: Vec<Event> = (0..events.len()).map(|i| cart.event_kind(i)).collect();
        events.push(EventSpec { direction: Direction::Falling, terminal: false });
        kinds.push(Event::Stopped);
        events.push(EventSpec { direction: Direction::Falling, terminal: false });
        kinds.push(Event::HardLanding);
        let (specs, gaps): (Vec<_>, Vec<_>) = least_gap_events().unzip();
        events.extend(specs);
        kinds.extend(gaps);
        Self { landing, assembly, watch_hard_landing, watch_stop, events, kinds }
    }
}

impl<const N: usize> OdeSystem<N> for CapturedPhase<'_> {
    #[inline]
    fn rhs(&self, t_s: f64, y: &[f64; N], dydt: &mut [f64; N]) {
        self.assembly.dynamics.rhs_slice(t_s, y, dydt);
    }

    fn events(&self) -> &[EventSpec] {
        &self.events
    }

    fn event_values(&self, t_s: f64, y: &[f64; N], out: &mut [f64]) {
        let cart = &self.assembly.dynamics;
        let n = cart.event_specs().len();
        cart.event_values_slice(y, &mut out[..n]);
        out[n] = if self.watch_stop {
            BodyState::from_slice(y).velocity_t_m_s().x.abs() - STOPPED_SPEED_M_S
        } else {
            1.0
        };
        out[n + 1] = if self.watch_hard_landing {
            self.landing.max_interface_load_n - self.assembly.interface_t_n(t_s, y).norm()
        } else {
            1.0
        };
        out[n + 2..].copy_from_slice(&gap_rates_m_s(cart, t_s, y));
    }
}

impl<const N: usize> Phase<N> for CapturedPhase<'_> {
    fn kind(&self) -> PhaseKind {
        PhaseKind::Captured
    }

    fn event(&self, index: usize) -> Event {
        self.kinds[index]
    }

    fn record(&self, t_s: f64, y: &[f64; N], rec: &mut Recorder<'_>) {
        let mount_t = self.assembly.record(&self.landing.uav, t_s, y, rec);
        if let Some(row) = rec.uav.last_mut() {
            row.relative = Some(Box::new(MountRelative { force_t_n: mount_t, ..MountRelative::default() }));
        }
    }

    fn tstops_s(&self) -> Vec<f64> {
        Vec::new()
    }

    fn input_switch_times_s(&self) -> Vec<f64> {
        self.assembly.dynamics.models.wind.switch_times_s()
    }

    fn once_group(&self, event: Event) -> Option<u8> {
        match event {
            Event::HardLanding => Some(0),
            Event::Stopped => Some(1),
            _ => None,
        }
    }

    fn model_limit(&self, event: Event, t_s: f64, y: &[f64; N]) -> RunError {
        self.assembly.dynamics.outside_field_model(event, t_s, y)
    }

    fn model_forces_n(&self, t_s: f64, y: &[f64; N]) -> Vec<(&'static str, f64)> {
        self.assembly.dynamics.model_forces_n(t_s, y)
    }
}

/// What followed the touchdown, as `summary.json` reports it (`landing`).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct LandingReport {
    /// When the latch closed (none: it never did).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub captured_t_s: Option<f64>,
    /// When the captured assembly stood still.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stopped_t_s: Option<f64>,
    /// The pads' largest normal force on the UAV, and their largest friction.
    pub peak_pad_load_n: f64,
    pub peak_pad_friction_n: f64,
    /// The cradle's largest normal force on the UAV after the capture, and the pusher's
    /// largest along the track (the braking's).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub peak_cradle_load_n: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub peak_braking_load_n: Option<f64>,
    /// The largest force on the UAV, and its limit: the pads' (normal and friction) or the
    /// cradle's and the pusher's together.
    pub peak_interface_load_n: f64,
    pub max_interface_load_n: f64,
    /// The supports' least gap from the touchdown on, which support, and the least gap at
    /// the touchdown.
    pub least_gap_m: f64,
    pub least_gap_support: &'static str,
    pub gap_at_touchdown_m: f64,
    /// The cart's travel from the capture to the stop (or the run's end).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stopping_distance_m: Option<f64>,
    /// The supports' mean gap at the run's end (after a stop: the static sink with the UAV).
    pub final_mean_gap_m: f64,
    /// The track left ahead of the cart at the run's end.
    pub track_left_m: f64,
}

impl Landing {
    /// The report from the rows recorded from the touchdown at `touchdown_s` on, with the
    /// capture's and the stop's times.
    pub(crate) fn landing_report(
        &self,
        (cart, uav): (&[Observation], &[UavRow]),
        touchdown_s: f64,
        captured_s: Option<f64>,
        stopped_s: Option<f64>,
    ) -> LandingReport {
        // The contact phase's rows are the UAV's free ones (its last at the capture), the
        // captured phase's the mounted ones; each holds the mount's force on the UAV.
        let rows = || cart.iter().zip(uav).filter(move |(c, _)| c.t_s >= touchdown_s);
        let relative = |u: &UavRow| u.relative.as_deref().copied().unwrap_or_default();
        let on_pads = || rows().filter(|(_, u)| !u.attached);
        let captured = || rows().filter(|(_, u)| u.attached);
        let peak = |v: &mut dyn Iterator<Item = f64>| v.fold(0.0_f64, f64::max);
        // Kelvin-Voigt's jump at the touchdown, which its row (the approach's last) has not.
        let onset = on_pads()
            .next()
            .map(|(c, u)| self.pads.onset(&relative(u).velocity_t_m_s, &(c.state.attitude * Vector3::z())));
        let onset_n = |f: fn(&PadLoad) -> f64| onset.as_ref().map_or(0.0, f);
        let peak_pad_load_n =
            peak(&mut on_pads().map(|(_, u)| u.mount_normal_force_n)).max(onset_n(|p| p.normal_n));
        let peak_pad_friction_n =
            peak(&mut on_pads().map(|(_, u)| relative(u).pad_friction_n)).max(onset_n(|p| p.friction_n));
        let on_pads = peak(&mut on_pads().map(|(_, u)| relative(u).force_t_n.norm()))
            .max(onset_n(|p| p.on_uav_t_n.norm()));
        let cradle = captured_s.map(|_| peak(&mut captured().map(|(_, u)| u.mount_normal_force_n.abs())));
        let braking = captured_s.map(|_| peak(&mut captured().map(|(_, u)| relative(u).force_t_n.x.abs())));
        let held = peak(&mut captured().map(|(_, u)| relative(u).force_t_n.norm()));
        let (least_gap_m, support) = rows()
            .flat_map(|(c, _)| c.gaps_m.into_iter().enumerate())
            .map(|(i, g)| (g, i))
            .fold((f64::INFINITY, 0), |a, b| if b.0 < a.0 { b } else { a });
        let at_touchdown =
            rows().next().map_or(f64::NAN, |(c, _)| c.gaps_m.into_iter().fold(f64::INFINITY, f64::min));
        let x_at = |t: Option<f64>| {
            t.and_then(|t| rows().find(|(c, _)| c.t_s >= t)).map(|(c, _)| c.state.position_t_m.x)
        };
        let x_end = cart.last().map_or(f64::NAN, |c| c.state.position_t_m.x);
        let x_stop = stopped_s.and_then(|t| x_at(Some(t))).unwrap_or(x_end);
        let final_mean_gap_m =
            cart.last().map_or(f64::NAN, |c| c.gaps_m.iter().sum::<f64>() / SUPPORT_COUNT as f64);
        LandingReport {
            captured_t_s: captured_s,
            stopped_t_s: stopped_s,
            peak_pad_load_n,
            peak_pad_friction_n,
            peak_cradle_load_n: cradle,
            peak_braking_load_n: braking,
            peak_interface_load_n: on_pads.max(held),
            max_interface_load_n: self.max_interface_load_n,
            least_gap_m,
            least_gap_support: SUPPORT_NAMES[support],
            gap_at_touchdown_m: at_touchdown,
            stopping_distance_m: x_at(captured_s).map(|x0| x_stop - x0),
            final_mean_gap_m,
            track_left_m: self.cart.track_length_m - x_end,
        }
    }
}
