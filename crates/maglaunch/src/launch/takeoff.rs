//! The takeoff (paper section 5): the UAV rides the levitating cart, lifts off it, flies on.
//!
//! **Attached**: cart and UAV are one rigid assembly (13 states). Its mass properties combine
//! both bodies; the UAV's aerodynamics act on it at the mount ([`MountedUav`]). The mount's
//! interface force follows from the UAV's own Newton equation,
//! `F_mount = m_u a_u - F_aero - m_u g`, with `a_u` the acceleration of the UAV's CoM as part
//! of the assembly; its normal component (vertical in the track frame, pressing the UAV up
//! positive: the cradle carries the UAV's weight, a pusher its thrust) is recorded every step.
//! It falls to zero when the lift (with the vertical part of the other aerodynamic forces)
//! carries the weight: the paper's separation rule.
//!
//! **Separation** is a terminal event, the first of: the normal force falling below minus the
//! latch force (lift reaching weight), a commanded airspeed, the end of the track. Both bodies
//! continue from the same state; **separated**, the cart (its own mass again) and the free UAV
//! ([`FreeFlight`]) are integrated together (26 states), the cart's thrust continuing, cut or
//! braking to a stop as the scenario says.
//!
//! Both phases share the run loop ([`SampledStepper`]); every output row carries both bodies.

use super::dynamics::{CartDynamics, Observation, CART_STATE_LEN};
use super::free_flight::{FreeFlight, UavObservation};
use super::sampler::SampledStepper;
use crate::body::{BodyState, MassProperties, BODY_STATE_LEN};
use crate::models::motor::{ThrustProfile, ThrustSegment};
use crate::models::payload::MountedUav;
use crate::vehicle::uav::Uav;
use maglaunch_ode::{Direction, EventSpec, OdeError, OdeSystem, Options, StepOutcome};
use nalgebra::{Matrix3, UnitQuaternion, Vector3};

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

/// What ends the attached phase (the first that happens).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeparationRule {
    /// Release when the mount's normal force falls to minus the latch force.
    pub on_lift: bool,
    pub airspeed_m_s: Option<f64>,
    pub track_length_m: Option<f64>,
}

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

/// A takeoff template: immutable; `run` integrates both phases.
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
    assembly: CartDynamics,
    uav_to_cart: UnitQuaternion<f64>,
    attached_events: Vec<EventSpec>,
}

/// One output row: both bodies, the phase and the mount force.
#[derive(Debug, Clone, PartialEq)]
pub struct TakeoffSample {
    pub cart: Observation,
    pub uav: UavObservation,
    pub attached: bool,
    pub mount_normal_force_n: f64,
    /// Longitudinal acceleration of the UAV's CoM (track x), m/s^2.
    pub uav_ax_m_s2: f64,
}

/// The separation, as `summary.json` reports it.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Separation {
    pub t_s: f64,
    pub reason: &'static str,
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

#[derive(Debug, Clone, PartialEq)]
pub struct TakeoffRun {
    pub samples: Vec<TakeoffSample>,
    pub events: Vec<(String, f64)>,
    pub separation: Option<Separation>,
    pub stats: maglaunch_ode::Stats,
    /// Time spent integrating both phases.
    pub integrating: std::time::Duration,
}

/// Mass properties of cart and UAV as one body about the cart's reference point.
fn combined(
    cart: &MassProperties,
    uav: &MassProperties,
    mount: &Mount,
    uav_to_cart: &UnitQuaternion<f64>,
) -> MassProperties {
    let (mc, mu) = (cart.mass_kg, uav.mass_kg);
    let m = mc + mu;
    let com = (cart.com_b_m * mc + mount.position_b_m * mu) / m;
    let shift = |mass: f64, r: Vector3<f64>| mass * (Matrix3::identity() * r.dot(&r) - r * r.transpose());
    let r_uav = uav_to_cart.to_rotation_matrix();
    let j_uav = r_uav.matrix() * uav.inertia_com_kg_m2 * r_uav.matrix().transpose();
    let j =
        cart.inertia_com_kg_m2 + shift(mc, cart.com_b_m - com) + j_uav + shift(mu, mount.position_b_m - com);
    MassProperties::new(m, com, j).expect("positive masses give a positive-definite assembly")
}

const SEPARATION_REASONS: [&str; 3] = ["lift", "airspeed", "track_end"];

impl Takeoff {
    pub fn new(
        cart: CartDynamics,
        uav: Uav,
        mount: Mount,
        rule: SeparationRule,
        after: AfterSeparation,
        site_altitude_m: f64,
    ) -> Self {
        let uav_to_cart = UnitQuaternion::from_euler_angles(0.0, mount.incidence_rad, 0.0);
        let mut assembly = cart.clone();
        assembly.cart.mass = combined(&cart.cart.mass, &uav.mass, &mount, &uav_to_cart);
        assembly.models.payload = Some(MountedUav {
            aero: uav.aero,
            controls: uav.controls,
            mount_b_m: mount.position_b_m,
            uav_to_cart,
            site_altitude_m,
        });
        let mut attached_events = assembly.events().to_vec();
        attached_events.push(EventSpec { direction: Direction::Falling, terminal: true });
        attached_events.extend([EventSpec { direction: Direction::Rising, terminal: true }; 2]);
        Self {
            cart,
            uav,
            mount,
            rule,
            after,
            site_altitude_m,
            catapult_peak_g: 10.0,
            assembly,
            uav_to_cart,
            attached_events,
        }
    }

    fn free_flight(&self) -> FreeFlight {
        FreeFlight::new(
            self.uav.clone(),
            self.cart.models.wind.clone(),
            self.cart.models.gravity.g_m_s2,
            self.site_altitude_m,
        )
    }

    /// The UAV's own state, rigidly carried by the assembly at cart state `y`.
    pub fn uav_state(&self, y: &[f64; CART_STATE_LEN]) -> [f64; BODY_STATE_LEN] {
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

    /// Normal force of the mount on the UAV (pressing it up positive) and the UAV's
    /// longitudinal acceleration, at assembly state `y`.
    pub fn mount_force(&self, t_s: f64, y: &[f64; CART_STATE_LEN]) -> (f64, f64) {
        let mut dy = [0.0; CART_STATE_LEN];
        self.assembly.rhs(t_s, y, &mut dy);
        let s = BodyState::from_slice(y);
        let (v_dot, w_dot) = (Vector3::new(dy[7], dy[8], dy[9]), Vector3::new(dy[10], dy[11], dy[12]));
        let (w, r) = (s.omega_b_rad_s, self.mount.position_b_m);
        let a_uav_b = v_dot + w.cross(&s.velocity_b_m_s) + w_dot.cross(&r) + w.cross(&w.cross(&r));
        let aero_b = self.uav_to_cart * self.mounted_aero(t_s, y).force_b_n;
        let m_u = self.uav.mass.mass_kg;
        let weight_b = s.attitude.inverse() * Vector3::new(0.0, 0.0, m_u * self.cart.models.gravity.g_m_s2);
        let f_mount = m_u * a_uav_b - aero_b - weight_b;
        // The cradle carries the vertical load, a pusher the longitudinal one: the normal
        // force is the vertical (track frame) component, zero when lift carries the weight.
        let up_b = s.attitude.inverse() * Vector3::new(0.0, 0.0, -1.0);
        (f_mount.dot(&up_b), (s.attitude * a_uav_b).x)
    }

    /// The UAV's aerodynamic state while it rides the assembly at state `y` (UAV axes).
    fn mounted_aero(&self, t_s: f64, y: &[f64; CART_STATE_LEN]) -> crate::models::uav_aero::AeroLoads {
        let payload = self.assembly.models.payload.as_ref().expect("the assembly carries the UAV");
        let mut ctx = self.assembly.cart.context(t_s, BodyState::from_slice(y), &self.assembly.rail_y_m);
        ctx.wind_t_m_s = self.assembly.models.wind.velocity_t_m_s(t_s);
        payload.loads(&ctx)
    }

    fn attached_sample(&self, ff: &FreeFlight, t_s: f64, y: &[f64; CART_STATE_LEN]) -> TakeoffSample {
        let (normal, ax) = self.mount_force(t_s, y);
        TakeoffSample {
            cart: self.assembly.observe(t_s, y),
            uav: ff.observe(t_s, &self.uav_state(y)),
            attached: true,
            mount_normal_force_n: normal,
            uav_ax_m_s2: ax,
        }
    }

    /// Runs both phases to `t_end_s`.
    pub fn run(
        &self,
        y0: [f64; CART_STATE_LEN],
        t_end_s: f64,
        opts: Options<CART_STATE_LEN>,
        rate_hz: f64,
    ) -> Result<TakeoffRun, OdeError> {
        let ff = self.free_flight();
        let attached = Attached(self);
        let mut samples = vec![self.attached_sample(&ff, 0.0, &y0)];
        let mut events = Vec::new();
        let mut stepper = SampledStepper::new(&attached, opts.clone(), y0, t_end_s, rate_hz)?;
        let n_cart = self.assembly.events().len();
        let (t_sep, reason, y_sep) = loop {
            let outcome = stepper.step()?;
            samples.extend(stepper.states().iter().map(|(t, y)| self.attached_sample(&ff, *t, y)));
            for h in stepper.hits() {
                let name =
                    if h.index < n_cart { self.assembly.event_kind(h.index).name() } else { "separation" };
                events.push((name.to_owned(), h.t_s));
            }
            match outcome {
                StepOutcome::Terminal(h) if h.index >= n_cart => {
                    break (h.t_s, SEPARATION_REASONS[h.index - n_cart], *stepper.state())
                }
                StepOutcome::Terminal(_) | StepOutcome::Finished => {
                    return Ok(TakeoffRun {
                        samples,
                        events,
                        separation: None,
                        stats: stepper.stats(),
                        integrating: stepper.integrating(),
                    });
                }
                StepOutcome::Internal | StepOutcome::TstopReached(_) => {}
            }
        };
        let (stats, t1) = (stepper.stats(), stepper.integrating());
        let separation = self.separation_report(&samples, t_sep, reason);
        let (tail, tail_events, stats2, t2) =
            self.run_separated(&ff, t_sep, &y_sep, t_end_s, &opts, rate_hz)?;
        samples.extend(tail);
        events.extend(tail_events);
        let stats = maglaunch_ode::Stats {
            rhs_evals: stats.rhs_evals + stats2.rhs_evals,
            steps_accepted: stats.steps_accepted + stats2.steps_accepted,
            steps_rejected: stats.steps_rejected + stats2.steps_rejected,
        };
        Ok(TakeoffRun { samples, events, separation: Some(separation), stats, integrating: t1 + t2 })
    }

    fn separation_report(&self, samples: &[TakeoffSample], t_s: f64, reason: &'static str) -> Separation {
        let g = self.cart.models.gravity.g_m_s2;
        let last = samples.last().expect("at least the initial sample");
        let on_cart: Vec<f64> = samples.iter().map(|s| s.uav_ax_m_s2).collect();
        let peak = on_cart.iter().fold(0.0_f64, |m, a| m.max(a.abs())) / g;
        Separation {
            t_s,
            reason,
            ground_speed_m_s: last.uav.velocity_t_m_s.norm(),
            airspeed_m_s: last.uav.aero.airspeed_m_s,
            distance_m: last.cart.state.position_t_m.x,
            peak_accel_g: peak,
            mean_accel_g: on_cart.iter().sum::<f64>() / on_cart.len() as f64 / g,
            catapult_peak_g: self.catapult_peak_g,
            catapult_over_magnetic: self.catapult_peak_g / peak,
        }
    }

    /// The cart's motor after separation at `t_sep` with speed `v_sep`.
    fn cart_after(&self, t_sep: f64, v_sep: f64) -> CartDynamics {
        let mut cart = self.cart.clone();
        let keep = |p: &ThrustProfile| -> Vec<ThrustSegment> {
            let mut segs: Vec<ThrustSegment> =
                p.segments.iter().copied().filter(|s| s.until_s > t_sep).collect();
            segs.insert(0, ThrustSegment { until_s: t_sep, thrust_n: p.thrust_n(t_sep.next_down()) });
            segs
        };
        let profile = &self.cart.models.motor.profile;
        cart.models.motor.profile.segments = match self.after {
            AfterSeparation::Continue => profile.segments.clone(),
            AfterSeparation::Cut => {
                vec![ThrustSegment { until_s: t_sep, thrust_n: profile.thrust_n(t_sep.next_down()) }]
            }
            AfterSeparation::Brake { thrust_n } => {
                let mut s = keep(profile);
                s.truncate(1);
                let stop = t_sep + v_sep * self.cart.cart.mass.mass_kg / thrust_n.abs().max(1e-9);
                s.push(ThrustSegment { until_s: stop, thrust_n: -thrust_n.abs() });
                s
            }
        };
        cart
    }

    #[allow(clippy::type_complexity)]
    fn run_separated(
        &self,
        ff: &FreeFlight,
        t_sep: f64,
        y_sep: &[f64; CART_STATE_LEN],
        t_end_s: f64,
        opts: &Options<CART_STATE_LEN>,
        rate_hz: f64,
    ) -> Result<(Vec<TakeoffSample>, Vec<(String, f64)>, maglaunch_ode::Stats, std::time::Duration), OdeError>
    {
        let v_sep = BodyState::from_slice(y_sep).velocity_t_m_s().x;
        let sys =
            Separated { cart: self.cart_after(t_sep, v_sep), uav: ff, events: Vec::new() }.with_events();
        let uav0 = self.uav_state(y_sep);
        let mut y0 = [0.0; 2 * BODY_STATE_LEN];
        y0[..BODY_STATE_LEN].copy_from_slice(y_sep);
        y0[BODY_STATE_LEN..].copy_from_slice(&uav0);
        let mut o = Options::<{ 2 * BODY_STATE_LEN }>::new(
            opts.method,
            opts.tolerances.rtol[0],
            opts.tolerances.atol[0],
        )
        .max_step(opts.max_step_s);
        o.tstops_s =
            sys.cart.models.motor.profile.switch_times_s().into_iter().filter(|t| *t > t_sep).collect();
        let mut samples = Vec::new();
        let mut events = Vec::new();
        if t_sep >= t_end_s {
            return Ok((samples, events, Default::default(), Default::default()));
        }
        let mut stepper = SampledStepper::starting_at(&sys, o, t_sep, y0, t_end_s, rate_hz)?;
        let n_cart = sys.cart.events().len();
        loop {
            let outcome = stepper.step()?;
            samples.extend(stepper.states().iter().map(|(t, y)| sys.sample(*t, y)));
            for h in stepper.hits() {
                let name = if h.index < n_cart {
                    sys.cart.event_kind(h.index).name()
                } else {
                    ["ground_contact", "stall"][h.index - n_cart]
                };
                events.push((name.to_owned(), h.t_s));
            }
            if matches!(outcome, StepOutcome::Finished | StepOutcome::Terminal(_)) {
                break;
            }
        }
        Ok((samples, events, stepper.stats(), stepper.integrating()))
    }
}

/// The attached phase as an ODE system: the assembly plus the separation events.
struct Attached<'a>(&'a Takeoff);

impl OdeSystem<CART_STATE_LEN> for Attached<'_> {
    fn rhs(&self, t_s: f64, y: &[f64; CART_STATE_LEN], dydt: &mut [f64; CART_STATE_LEN]) {
        self.0.assembly.rhs(t_s, y, dydt);
    }

    fn events(&self) -> &[EventSpec] {
        &self.0.attached_events
    }

    fn event_values(&self, t_s: f64, y: &[f64; CART_STATE_LEN], out: &mut [f64]) {
        let tk = self.0;
        let n = tk.assembly.events().len();
        tk.assembly.event_values(t_s, y, &mut out[..n]);
        out[n] = if tk.rule.on_lift { tk.mount_force(t_s, y).0 + tk.mount.latch_force_n } else { 1.0 };
        let airspeed = || tk.mounted_aero(t_s, y).airspeed_m_s;
        out[n + 1] = tk.rule.airspeed_m_s.map_or(-1.0, |v| airspeed() - v);
        out[n + 2] = tk.rule.track_length_m.map_or(-1.0, |l| y[0] - l);
    }
}

/// The separated phase: cart alone (states 0..13) and free UAV (13..26).
struct Separated<'a> {
    cart: CartDynamics,
    uav: &'a FreeFlight,
    events: Vec<EventSpec>,
}

impl Separated<'_> {
    fn with_events(mut self) -> Self {
        self.events = self.cart.events().to_vec();
        self.events.extend_from_slice(self.uav.events());
        self
    }

    fn split(y: &[f64; 2 * BODY_STATE_LEN]) -> ([f64; BODY_STATE_LEN], [f64; BODY_STATE_LEN]) {
        let (mut a, mut b) = ([0.0; BODY_STATE_LEN], [0.0; BODY_STATE_LEN]);
        a.copy_from_slice(&y[..BODY_STATE_LEN]);
        b.copy_from_slice(&y[BODY_STATE_LEN..]);
        (a, b)
    }

    fn sample(&self, t_s: f64, y: &[f64; 2 * BODY_STATE_LEN]) -> TakeoffSample {
        let (c, u) = Self::split(y);
        let uav = self.uav.observe(t_s, &u);
        let mut dy = [0.0; BODY_STATE_LEN];
        self.uav.rhs(t_s, &u, &mut dy);
        let s = BodyState::from_slice(&u);
        let a_b = Vector3::new(dy[7], dy[8], dy[9]) + s.omega_b_rad_s.cross(&s.velocity_b_m_s);
        TakeoffSample {
            cart: self.cart.observe(t_s, &c),
            uav,
            attached: false,
            mount_normal_force_n: 0.0,
            uav_ax_m_s2: (s.attitude * a_b).x,
        }
    }
}

impl OdeSystem<{ 2 * BODY_STATE_LEN }> for Separated<'_> {
    fn rhs(&self, t_s: f64, y: &[f64; 2 * BODY_STATE_LEN], dydt: &mut [f64; 2 * BODY_STATE_LEN]) {
        let (c, u) = Self::split(y);
        let (mut dc, mut du) = ([0.0; BODY_STATE_LEN], [0.0; BODY_STATE_LEN]);
        self.cart.rhs(t_s, &c, &mut dc);
        self.uav.rhs(t_s, &u, &mut du);
        dydt[..BODY_STATE_LEN].copy_from_slice(&dc);
        dydt[BODY_STATE_LEN..].copy_from_slice(&du);
    }

    fn events(&self) -> &[EventSpec] {
        &self.events
    }

    fn event_values(&self, t_s: f64, y: &[f64; 2 * BODY_STATE_LEN], out: &mut [f64]) {
        let (c, u) = Self::split(y);
        let n = self.cart.events().len();
        self.cart.event_values(t_s, &c, &mut out[..n]);
        self.uav.event_values(t_s, &u, &mut out[n..]);
    }
}
