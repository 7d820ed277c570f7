//! A ready-to-run [`Simulation`] (an immutable template, run as often as wanted) and its
//! plan of phases: the cart alone; a takeoff (attached, then the UAV alone beside the
//! separated cart); a free flight (the UAV alone); a landing (the approach, the cart tracking
//! the UAV, the touchdown on the pads, the capture, the braking).
//!
//! Every plan runs through the one loop ([`phase::run_phase`](super::phase)); the run's status
//! is decided in one place ([`status_of`]) from the typed events, so the same event means the
//! same status and exit code for every kind. Integration time (`wall_s`) counts the steps and
//! dense-output evaluations only, not the observation of outputs.

use super::dynamics::CartDynamics;
use super::error::RunError;
use super::events::{ClimbOutFailure, Event, EventRecord, Meaning, STOPPED_SPEED_M_S};
use super::free_flight::{ClimbOut, ClimbOutReport, FreeFlight, CONTROLLED_STATE_LEN};
use super::landing::{approach_start, ApproachPhase, Landing, TouchdownReport, UAV_STATES};
use super::phase::{run_phase, Ended, PhaseRecord, Recorder, SolverSettings, Span};
use super::progress::StepProgress;
use super::rows::{Observation, RowBuffers, UavRow};
use super::sampler::RowInterpolation;
use super::takeoff::{SeparatedCart, Separation, Takeoff};
use super::touchdown::{captured_start, CapturedPhase, ContactPhase, LandingReport};
use crate::body::{BodyState, BODY_STATE_LEN};
use crate::models::motor::{Motor, ThrustProfile, ThrustSegment};
use serde::ser::SerializeStruct;
use serde::Serialize;

/// What a run integrates, from its first phase on.
#[derive(Debug, Clone, PartialEq)]
pub enum Plan {
    /// The cart alone.
    Cart(Box<CartDynamics>),
    /// A UAV on the cart: attached, separated, and the UAV alone after the cart's phase ends.
    Takeoff(Box<Takeoff>),
    /// The UAV alone from a given state.
    FreeFlight(Box<FreeFlight>),
    /// The UAV's approach to the cart, the cart tracking it; the touchdown on the pads, the
    /// capture, the braking.
    Landing(Box<Landing>),
}

/// A ready-to-run launch: built from a validated scenario, never changed by running it.
#[derive(Debug, Clone, PartialEq)]
pub struct Simulation {
    pub name: String,
    pub plan: Plan,
    /// The first phase's state: the cart's (cart, takeoff) or the UAV's (free flight).
    pub initial_state: [f64; BODY_STATE_LEN],
    pub t_end_s: f64,
    pub output_rate_hz: f64,
    /// How the rows between the steps' ends are interpolated (dense output unless a batch
    /// chooses otherwise).
    pub row_interpolation: RowInterpolation,
    pub solver: SolverSettings,
}

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RunStatus {
    Completed,
    /// A failure event: the first one of the run (after separation, the UAV may fly on).
    Failed {
        event: Event,
        t_s: f64,
    },
}

impl Serialize for RunStatus {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            RunStatus::Completed => {
                let mut st = s.serialize_struct("RunStatus", 1)?;
                st.serialize_field("status", "completed")?;
                st.end()
            }
            RunStatus::Failed { event, t_s } => {
                let mut st = s.serialize_struct("RunStatus", 3)?;
                st.serialize_field("status", "failed")?;
                st.serialize_field("event", event.name())?;
                st.serialize_field("t_s", t_s)?;
                st.end()
            }
        }
    }
}

/// The `solver` block of `summary.json` (deterministic: the wall time is in the provenance).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SolverReport {
    pub method: &'static str,
    pub rtol: f64,
    pub atol: f64,
    pub rhs_evals: usize,
    pub steps_accepted: usize,
    pub steps_rejected: usize,
    /// Each phase's work, with its rejected steps per accepted one.
    pub phases: Vec<super::PhaseWork>,
    /// Seconds spent integrating (steps and dense output); not written to summary.json.
    #[serde(skip)]
    pub wall_s: f64,
}

/// What a run produces: rows in time order, events, phases, status and solver figures.
#[derive(Debug, Clone, PartialEq)]
pub struct RunResult {
    pub name: String,
    /// The cart's rows (empty for a free flight); a prefix of the run's time grid.
    pub cart: Vec<Observation>,
    /// The UAV's rows (takeoffs and free flights, else empty), from the first row.
    pub uav: Vec<UavRow>,
    pub events: Vec<EventRecord>,
    pub phases: Vec<PhaseRecord>,
    pub status: RunStatus,
    pub solver: SolverReport,
    /// The motor thrust actually applied (for takeoffs: the profile cut or turned to braking
    /// at separation, as the scenario says).
    pub thrust_profile: ThrustProfile,
    pub separation: Option<Separation>,
    /// A takeoff's climb-out verdict and margins.
    pub climb_out: Option<ClimbOutReport>,
    /// A landing's touchdown (none if the UAV never came down to the mount's height).
    pub touchdown: Option<TouchdownReport>,
    /// What followed a landing's touchdown on the mount: capture, loads, gaps, the stop.
    pub landing: Option<LandingReport>,
}

impl RunResult {
    /// Number of output rows (the longer of the cart's and the UAV's).
    pub fn len(&self) -> usize {
        self.cart.len().max(self.uav.len())
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The run's row vectors, emptied, for the next run to record into
    /// ([`Simulation::run_in`]).
    pub fn into_row_buffers(mut self) -> RowBuffers {
        self.take_row_buffers()
    }

    /// As [`into_row_buffers`](Self::into_row_buffers), leaving this result without rows (for
    /// an owner that can only lend it, such as a `Drop`).
    pub fn take_row_buffers(&mut self) -> RowBuffers {
        RowBuffers::new(std::mem::take(&mut self.cart), std::mem::take(&mut self.uav))
    }

    /// Time of row `i`.
    pub fn t_s(&self, i: usize) -> f64 {
        self.cart.get(i).map_or_else(|| self.uav[i].obs.t_s, |o| o.t_s)
    }
}

/// A cart whose models own more states than a run supports (none today can).
fn unsupported_len(n: usize) -> RunError {
    RunError::ModelLimit { event: "state_length", t_s: 0.0, state: vec![n as f64] }
}

/// The thrust profile a motor applied over the rows `cart`: its segments, and a brake as one
/// segment of its full force from its start until the cart's speed first falls within the
/// brake's band (or the cart's last row).
fn applied_thrust(motor: &Motor, cart: &[Observation]) -> ThrustProfile {
    let mut profile = motor.profile.clone();
    if let Some(b) = motor.brake {
        let braking = cart.iter().filter(|o| o.t_s > b.from_s);
        let stopped = braking.clone().find(|o| o.velocity_t_m_s.x.abs() <= b.speed_band_m_s);
        if let Some(end) = stopped.or_else(|| braking.clone().next_back()) {
            profile.segments.push(ThrustSegment { until_s: end.t_s, thrust_n: -b.thrust_n });
        }
    }
    profile
}

/// The status of a run from its phases and events: failed at the earliest failure event that
/// stopped a phase or fails when recorded (a climb-out's verdict, a hard landing), else completed (another non-terminal event, such
/// as a penalty-model rail contact, is recorded but fails nothing).
pub fn status_of(phases: &[PhaseRecord], events: &[EventRecord]) -> RunStatus {
    let stopped = phases.iter().filter_map(|p| p.ended_by.map(|e| (e, p.end_s)));
    let recorded = events.iter().filter(|e| e.event.fails_when_recorded()).map(|e| (e.event, e.t_s));
    stopped
        .filter(|(e, _)| e.meaning() == Meaning::Failure)
        .chain(recorded)
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map_or(RunStatus::Completed, |(event, t_s)| RunStatus::Failed { event, t_s })
}

/// The climb-out verdict of a takeoff: only the first climb-out event is kept (the rule is
/// decided once); a ground contact before any is a failure at its time, and a release already
/// below the stall margin or above the load factor fails at the release.
fn climb_out_verdict(
    rec: &mut Recorder<'_>,
    separation: Option<&Separation>,
    rule: &ClimbOut,
    stall_speed_m_s: f64,
) {
    let is_climb_out = |e: &Event| matches!(e, Event::ClimbOutComplete | Event::ClimbOutFailed { .. });
    let Some(sep) = separation else {
        rec.events.retain(|e| !is_climb_out(&e.event));
        return;
    };
    let at_release = rec.uav.iter().find(|r| r.obs.t_s >= sep.t_s).and_then(|r| {
        let margin = r.obs.aero.airspeed_m_s / stall_speed_m_s;
        let reason = if margin < rule.min_stall_margin {
            Some(ClimbOutFailure::StallMargin)
        } else if r.obs.load_factor > rule.max_load_factor {
            Some(ClimbOutFailure::LoadFactor)
        } else {
            None
        };
        reason.map(|reason| EventRecord { event: Event::ClimbOutFailed { reason }, t_s: sep.t_s })
    });
    let ground = rec.events.iter().find(|e| e.event == Event::GroundContact).map(|e| EventRecord {
        event: Event::ClimbOutFailed { reason: ClimbOutFailure::GroundContact },
        t_s: e.t_s,
    });
    let first = rec
        .events
        .iter()
        .filter(|e| is_climb_out(&e.event))
        .copied()
        .chain(at_release)
        .chain(ground)
        .min_by(|a, b| a.t_s.total_cmp(&b.t_s));
    rec.events.retain(|e| !is_climb_out(&e.event));
    if let Some(verdict) = first {
        let at = rec.events.partition_point(|e| e.t_s <= verdict.t_s);
        rec.events.insert(at, verdict);
    }
}

/// The climb-out's report from the verdict `climb_out_verdict` left in the events.
fn climb_out_report(
    rec: &Recorder<'_>,
    separation: Option<&Separation>,
    rule: &ClimbOut,
    stall_speed_m_s: f64,
) -> ClimbOutReport {
    let verdict =
        rec.events.iter().find(|e| matches!(e.event, Event::ClimbOutComplete | Event::ClimbOutFailed { .. }));
    let (name, reason, t_s) = match (separation, verdict) {
        (None, _) => ("not_released", None, None),
        (Some(_), Some(v)) if v.event == Event::ClimbOutComplete => ("complete", None, Some(v.t_s)),
        (Some(_), Some(v)) => ("failed", v.event.detail().and_then(|d| climb_out_reason(&d)), Some(v.t_s)),
        (Some(_), None) => ("undecided", None, None),
    };
    let window =
        |r: &&UavRow| separation.is_some_and(|s| r.obs.t_s >= s.t_s) && t_s.is_none_or(|t| r.obs.t_s <= t);
    let rows: Vec<&UavRow> = rec.uav.iter().filter(window).collect();
    let least = rows.iter().map(|r| r.obs.aero.airspeed_m_s / stall_speed_m_s).reduce(f64::min);
    let peak = rows.iter().map(|r| r.obs.load_factor).reduce(f64::max);
    ClimbOutReport {
        verdict: name,
        reason,
        t_s,
        time_to_safe_height_s: separation.zip(t_s).filter(|_| name == "complete").map(|(s, t)| t - s.t_s),
        least_stall_margin: least.filter(|v| v.is_finite()),
        peak_load_factor: peak.filter(|v| v.is_finite()),
        safe_height_m: rule.safe_height_m,
        within_s: rule.within_s,
        min_stall_margin: rule.min_stall_margin,
        max_load_factor: rule.max_load_factor,
    }
}

/// The static name of a climb-out failure's reason.
fn climb_out_reason(detail: &str) -> Option<&'static str> {
    [
        ClimbOutFailure::StallMargin,
        ClimbOutFailure::LoadFactor,
        ClimbOutFailure::TimeLimit,
        ClimbOutFailure::GroundContact,
    ]
    .into_iter()
    .map(ClimbOutFailure::name)
    .find(|n| *n == detail)
}

/// Runs the UAV's phase `flight` from `(t0, body state)` with its own state length (13, or 21
/// with flight control).
fn fly(
    flight: &FreeFlight,
    (t0_s, body): (f64, &[f64; BODY_STATE_LEN]),
    span: &Span,
    record_start: bool,
    also_at_s: &[f64],
    rec: &mut Recorder<'_>,
) -> Result<f64, RunError> {
    match flight.state_len() {
        BODY_STATE_LEN => {
            let y0: [f64; BODY_STATE_LEN] = flight.initial_state(body);
            Ok(run_phase(flight, (t0_s, y0), span, record_start, also_at_s, rec)?.t_s)
        }
        CONTROLLED_STATE_LEN => {
            let y0: [f64; CONTROLLED_STATE_LEN] = flight.initial_state(body);
            Ok(run_phase(flight, (t0_s, y0), span, record_start, also_at_s, rec)?.t_s)
        }
        n => Err(unsupported_len(n)),
    }
}

impl Simulation {
    /// The cart's dynamics (alone; for takeoffs without the UAV), if the run has a cart.
    pub fn cart(&self) -> Option<&CartDynamics> {
        match &self.plan {
            Plan::Cart(c) => Some(c),
            Plan::Takeoff(t) => Some(&t.cart),
            Plan::FreeFlight(_) => None,
            Plan::Landing(l) => Some(&l.cart),
        }
    }

    /// The UAV in flight (takeoffs and free flights), if the run has one.
    pub fn uav(&self) -> Option<&FreeFlight> {
        match &self.plan {
            Plan::Cart(_) => None,
            Plan::Takeoff(t) => Some(t.alone()),
            Plan::FreeFlight(f) => Some(f),
            Plan::Landing(l) => Some(&l.uav),
        }
    }

    fn span(&self) -> Span {
        Span {
            t_end_s: self.t_end_s,
            output_rate_hz: self.output_rate_hz,
            rows: self.row_interpolation,
            solver: self.solver,
        }
    }

    /// Runs the plan from its initial state to `t_end_s` or a terminal event.
    pub fn run(&self) -> Result<RunResult, RunError> {
        self.run_in(RowBuffers::default())
    }

    /// As [`run`](Self::run), recording the rows into the vectors `rows` (a batch passes
    /// those of its previous run: the results are the same).
    pub fn run_in(&self, rows: RowBuffers) -> Result<RunResult, RunError> {
        self.run_observed(rows, None)
    }

    /// As [`run_in`](Self::run_in), noting each step's time in `progress` (a front end's
    /// progress line reads it from another thread).
    pub fn run_observed(
        &self,
        rows: RowBuffers,
        progress: Option<&StepProgress>,
    ) -> Result<RunResult, RunError> {
        let span = self.span();
        let (cart_rows, uav_rows) = match &self.plan {
            Plan::Cart(_) => (true, false),
            Plan::FreeFlight(_) => (false, true),
            Plan::Takeoff(_) | Plan::Landing(_) => (true, true),
        };
        let mut rec = Recorder::with_room(&span, 0.0, (cart_rows, uav_rows), rows, progress);
        let (mut touchdown, mut landing) = (None, None);
        let (thrust_profile, separation) = match &self.plan {
            Plan::Cart(cart) => {
                match cart.state_len() {
                    13 => self.run_cart::<13>(cart, &span, &mut rec)?,
                    14 => self.run_cart::<14>(cart, &span, &mut rec)?,
                    15 => self.run_cart::<15>(cart, &span, &mut rec)?,
                    16 => self.run_cart::<16>(cart, &span, &mut rec)?,
                    17 => self.run_cart::<17>(cart, &span, &mut rec)?,
                    n => return Err(unsupported_len(n)),
                }
                (cart.models.motor.profile.clone(), None)
            }
            Plan::FreeFlight(uav) => {
                fly(uav, (0.0, &self.initial_state), &span, true, &[], &mut rec)?;
                (ThrustProfile::default(), None)
            }
            Plan::Takeoff(tk) => match tk.assembly().state_len() {
                13 => self.run_takeoff::<13>(tk, &span, &mut rec)?,
                14 => self.run_takeoff::<14>(tk, &span, &mut rec)?,
                15 => self.run_takeoff::<15>(tk, &span, &mut rec)?,
                16 => self.run_takeoff::<16>(tk, &span, &mut rec)?,
                17 => self.run_takeoff::<17>(tk, &span, &mut rec)?,
                n => return Err(unsupported_len(n)),
            },
            Plan::Landing(l) => {
                (touchdown, landing) = match l.cart.state_len() {
                    14 => self.run_landing::<14, 36>(l, &span, &mut rec)?,
                    15 => self.run_landing::<15, 37>(l, &span, &mut rec)?,
                    16 => self.run_landing::<16, 38>(l, &span, &mut rec)?,
                    17 => self.run_landing::<17, 39>(l, &span, &mut rec)?,
                    n => return Err(unsupported_len(n)),
                };
                (applied_thrust(&l.cart.models.motor, &rec.cart), None)
            }
        };
        let climb_out = self.uav().and_then(|u| u.climb_out.zip(Some(u))).map(|(rule, uav)| {
            climb_out_verdict(&mut rec, separation.as_ref(), &rule, uav.stall_speed_m_s());
            climb_out_report(&rec, separation.as_ref(), &rule, uav.stall_speed_m_s())
        });
        let status = status_of(&rec.phases, &rec.events);
        let s = &self.solver;
        Ok(RunResult {
            name: self.name.clone(),
            cart: rec.cart,
            uav: rec.uav,
            events: rec.events,
            phases: rec.phases,
            status,
            solver: SolverReport {
                method: s.method.name(),
                rtol: s.rtol,
                atol: s.atol,
                rhs_evals: rec.stats.rhs_evals,
                steps_accepted: rec.stats.steps_accepted,
                steps_rejected: rec.stats.steps_rejected,
                phases: rec.work,
                wall_s: rec.integrating.as_secs_f64(),
            },
            thrust_profile,
            separation,
            climb_out,
            touchdown,
            landing,
        })
    }

    /// A landing with `NC` cart states (`N = NC + 21 + 1`: the UAV's, the tracking integral):
    /// the approach watching for the tracking to start, then tracking, to the touchdown (one
    /// outside the mount's window is recorded as a missed capture); the UAV on the pads; after
    /// the capture the assembly (`NC` states) braked to a stop and held to the run's end.
    fn run_landing<const NC: usize, const N: usize>(
        &self,
        l: &Landing,
        span: &Span,
        rec: &mut Recorder<'_>,
    ) -> Result<(Option<TouchdownReport>, Option<LandingReport>), RunError> {
        let y0: [f64; N] = approach_start::<NC, N>(l, &self.initial_state);
        let mut end = run_phase(&ApproachPhase::<NC>::new(l, false), (0.0, y0), span, true, &[], rec)?;
        if end.ended == Ended::Stopped(Event::CartTracking) {
            end = run_phase(&ApproachPhase::<NC>::new(l, true), (end.t_s, end.y), span, false, &[], rec)?;
        }
        if end.ended != Ended::Stopped(Event::Touchdown) {
            return Ok((None, None));
        }
        let touchdown = l.touchdown_report(end.t_s, &end.y[..NC], &end.y[NC..NC + UAV_STATES]);
        if !touchdown.on_mount {
            rec.relabel_last_event(Event::Touchdown, Event::MissedCapture);
            return Ok((Some(touchdown), None));
        }
        let contact =
            run_phase(&ContactPhase::<NC>::new(l, end.t_s), (end.t_s, end.y), span, false, &[], rec)?;
        let (mut captured_s, mut stopped_s) = (None, None);
        if contact.ended == Ended::Stopped(Event::Captured) {
            captured_s = Some(contact.t_s);
            let hard = rec.events.iter().any(|e| e.event == Event::HardLanding);
            let y: [f64; NC] = captured_start::<NC, N>(l, &contact.y);
            let at_rest = BodyState::from_slice(&y).velocity_t_m_s().x.abs() <= STOPPED_SPEED_M_S;
            if at_rest {
                rec.event(Event::Stopped, contact.t_s);
            }
            let phase = CapturedPhase::new(l, contact.t_s, !hard, !at_rest);
            run_phase(&phase, (contact.t_s, y), span, false, &[], rec)?;
            stopped_s = rec.events.iter().find(|e| e.event == Event::Stopped).map(|e| e.t_s);
        }
        let report = l.landing_report((&rec.cart, &rec.uav), touchdown.t_s, captured_s, stopped_s);
        Ok((Some(touchdown), Some(report)))
    }

    /// The cart alone with `N` states (its 13 body states and its models' own).
    fn run_cart<const N: usize>(
        &self,
        cart: &CartDynamics,
        span: &Span,
        rec: &mut Recorder<'_>,
    ) -> Result<(), RunError> {
        run_phase::<CartDynamics, N>(
            cart,
            (0.0, cart.initial_state(&self.initial_state)),
            span,
            true,
            &[],
            rec,
        )?;
        Ok(())
    }

    /// Attached (`N` states) until separation; then the UAV alone and the separated cart
    /// (`N` states) side by side: the UAV to the end or its terminal event, the cart to the
    /// same time or its own terminal event.
    fn run_takeoff<const N: usize>(
        &self,
        tk: &Takeoff,
        span: &Span,
        rec: &mut Recorder<'_>,
    ) -> Result<(ThrustProfile, Option<Separation>), RunError> {
        let y0: [f64; N] = tk.assembly().initial_state(&self.initial_state);
        // A dwelling lift rule hands over between watching and armed attached phases.
        let (mut start, mut armed_at_s, mut first) = ((0.0, y0), None, true);
        let (end, reason) = loop {
            let end = run_phase(&tk.attached(armed_at_s), start, span, first, &[], rec)?;
            first = false;
            armed_at_s = match end.ended {
                Ended::Stopped(Event::Separation { reason }) => break (end, reason),
                Ended::Stopped(Event::ReleaseArmed) => Some(end.t_s),
                Ended::Stopped(Event::ReleaseDisarmed) => None,
                _ => return Ok((tk.cart.models.motor.profile.clone(), None)),
            };
            start = (end.t_s, end.y);
        };
        let separation = tk.separation_report(&rec.uav, &rec.cart, end.t_s, reason, armed_at_s);
        let cart = tk.separated_cart(end.t_s);
        self.side_by_side(tk, &cart, (end.t_s, end.y), span, rec)?;
        Ok((applied_thrust(&cart.0.models.motor, &rec.cart), Some(separation)))
    }

    /// The UAV alone and the separated cart from the separation `(t, y)` (the assembly's
    /// state), on one row grid: each body also has a row at every event instant of the other.
    /// The UAV runs first (its ground contact ends the run, so the cart's phase too); the cart
    /// then runs with rows at the UAV's events; if the cart had events of its own, the UAV is
    /// run again (the same steps: rows do not change them) with rows at those too.
    ///
    /// Both phases record straight into `rec` (their rows appended to the attached phase's,
    /// not copied there afterwards); a UAV phase that is run again first takes back what it
    /// recorded, its integration work excepted.
    fn side_by_side<const N: usize>(
        &self,
        tk: &Takeoff,
        cart: &SeparatedCart,
        (t_sep_s, y_sep): (f64, [f64; N]),
        span: &Span,
        rec: &mut Recorder<'_>,
    ) -> Result<(), RunError> {
        let body0 = tk.uav_state(&y_sep);
        let uav0 = (t_sep_s, &body0);
        let flight = tk.alone().starting_at(t_sep_s);
        let before = rec.mark();
        let flight_end_s = fly(&flight, uav0, span, false, &[], rec)?;
        let after_uav = rec.mark();
        let cart_span = Span { t_end_s: flight_end_s, ..*span };
        let uav_events = rec.event_row_times_s_since(&before);
        run_phase(cart, (t_sep_s, y_sep), &cart_span, false, &uav_events, rec)?;
        let cart_events = rec.event_row_times_s_since(&after_uav);
        if cart_events.is_empty() {
            // The cart's events and phase before the UAV's (the order of a UAV run again
            // after the cart's): `in_time_order` keeps it between equal times.
            rec.move_after(&before, &after_uav);
        } else {
            rec.take_back(&before, &after_uav);
            fly(&flight, uav0, span, false, &cart_events, rec)?;
        }
        rec.in_time_order();
        Ok(())
    }
}
