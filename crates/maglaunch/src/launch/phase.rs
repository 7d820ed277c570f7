//! Phases and the one run loop that drives them.
//!
//! A run is a sequence of phases, each an [`OdeSystem`] with its own state size and its own
//! typed events ([`Phase::event`]): the cart alone, the attached assembly and the separated
//! cart (13 body states each, and 0-4 states their models own: 13-17 in all), and the UAV
//! alone (13); the last two side by side over the same output grid. [`run_phase`] steps any of them
//! with the shared sampler, records output rows and events, and returns how the phase ended;
//! the plan ([`Simulation::run`](super::Simulation::run)) hands the state over to the next
//! phase. What differs between phases is only the system, how a state becomes a row
//! ([`Phase::record`]) and which events end it.
//!
//! At the start of every phase the event functions are checked: an event function already
//! at or past its zero (in its direction) is that event at once, so a run that starts in
//! contact, off the rails or below the ground stops at t0 whatever its kind.

use super::error::RunError;
use super::events::{Event, EventRecord, Meaning};
use super::progress::StepProgress;
use super::rows::{Observation, RowBuffers, UavRow};
use super::sampler::SampledStepper;
use maglaunch_ode::{Direction, Method, OdeSystem, Options, Stats, StepOutcome};
use serde::Serialize;
use std::time::Duration;

/// Integrator settings as the scenario gives them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolverSettings {
    pub method: Method,
    pub rtol: f64,
    pub atol: f64,
    pub max_step_s: f64,
    pub max_steps: usize,
}

/// The kinds of phase a run is made of.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PhaseKind {
    /// The cart alone on the track (no UAV).
    Cart,
    /// Cart and UAV as one rigid assembly, until separation.
    Attached,
    /// The cart after separation (the UAV flies beside it, in its own phase).
    Separated,
    /// The UAV alone: a free flight, or the UAV after separation.
    UavAlone,
    /// A landing's approach: the cart and the UAV apart, the cart's motor tracking the UAV.
    Approach,
    /// A landing's UAV on the mount's pads, before the latch closes.
    Contact,
    /// A landing's captured assembly, braked to a stop.
    Captured,
}

/// One phase of a finished run, as the summary lists it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PhaseRecord {
    pub phase: PhaseKind,
    pub start_s: f64,
    pub end_s: f64,
    /// The event that ended the phase (`None`: it reached the end time).
    #[serde(serialize_with = "event_name")]
    pub ended_by: Option<Event>,
}

/// The integration work of one phase, as `summary.json`'s solver block lists it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PhaseWork {
    pub phase: PhaseKind,
    pub rhs_evals: usize,
    pub steps_accepted: usize,
    pub steps_rejected: usize,
    /// Rejected steps per accepted one (0 for a phase that took no step).
    pub rejected_per_accepted: f64,
    /// Where more than one step in three is rejected ([`ROUGH_RATIO`]): the model across whose
    /// force most of the change over the rejected steps falls, the likely owner of an input
    /// that is not smooth at the step size (a kink in a sampled wind, a jump in a table).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rough_model: Option<&'static str>,
}

impl PhaseWork {
    fn of(phase: PhaseKind, stats: Stats, rough_model: Option<&'static str>) -> Self {
        let ratio = if stats.steps_accepted == 0 {
            0.0
        } else {
            stats.steps_rejected as f64 / stats.steps_accepted as f64
        };
        Self {
            phase,
            rhs_evals: stats.rhs_evals,
            steps_accepted: stats.steps_accepted,
            steps_rejected: stats.steps_rejected,
            rejected_per_accepted: ratio,
            rough_model,
        }
    }
}

/// Rejected steps per accepted one above which a phase's input is called rough. Smooth
/// inputs stay near 0.1 under the PI controller (calm takeoff 0.03, Dryden turbulence 0.02, a
/// rough track of smooth joints 0.19); a slope jumping every 5 ms (the old sampled wind)
/// gives 0.5, a square wave 0.34. (More rejected than accepted, the first mark, was
/// what the elementary controller gave such inputs: 1.37 on the old sampled wind.)
pub const ROUGH_RATIO: f64 = 1.0 / 3.0;

/// A step's start and end, `(t, y)` each.
type StepEnds<const N: usize> = ((f64, [f64; N]), (f64, [f64; N]));

/// Steps with rejections kept for tracing a rough input: their starts and ends.
const ROUGH_SAMPLES: usize = 64;

/// The model with the largest force change summed over the `steps` (start and end states).
fn rough_model<P: Phase<N> + ?Sized, const N: usize>(
    phase: &P,
    steps: &[StepEnds<N>],
) -> Option<&'static str> {
    let mut change: Vec<(&'static str, f64)> = Vec::new();
    for ((ta, ya), (tb, yb)) in steps {
        let (a, b) = (phase.model_forces_n(*ta, ya), phase.model_forces_n(*tb, yb));
        for ((name, fa), (_, fb)) in a.iter().zip(&b) {
            let d = (fb - fa).abs();
            match change.iter_mut().find(|(n, _)| n == name) {
                Some((_, total)) => *total += d,
                None => change.push((name, d)),
            }
        }
    }
    let (name, total) =
        change.into_iter().filter(|(_, d)| d.is_finite()).max_by(|a, b| a.1.total_cmp(&b.1))?;
    (total > 0.0).then_some(name)
}

fn event_name<S: serde::Serializer>(e: &Option<Event>, s: S) -> Result<S::Ok, S::Error> {
    match e {
        Some(e) => s.serialize_some(e.name()),
        None => s.serialize_none(),
    }
}

/// The output rows and events of a run so far. Cart rows and UAV rows share one time grid
/// from the first row; the cart's rows end when its phase ends (a UAV flying on after a cart
/// failure has rows of its own only).
#[derive(Debug, Default)]
pub(crate) struct Recorder<'p> {
    /// Where each step's time is reported, if the caller watches the run.
    pub progress: Option<&'p StepProgress>,
    pub cart: Vec<Observation>,
    pub uav: Vec<UavRow>,
    pub events: Vec<EventRecord>,
    pub phases: Vec<PhaseRecord>,
    pub stats: Stats,
    /// Each phase's work, in the order the phases ran, one entry per phase run (one ending
    /// at its start has an entry of no work; one taken back and run again counts twice: the
    /// work was done).
    pub work: Vec<PhaseWork>,
    pub integrating: Duration,
}

/// The lengths of a [`Recorder`]'s UAV rows, events and phases at one moment.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Mark {
    uav: usize,
    events: usize,
    phases: usize,
}

impl<'p> Recorder<'p> {
    /// A recorder with room for the rows of `span` from `t0_s` (the grid's and a few event
    /// rows), for the cart's and for the UAV's as asked, in the vectors `rows` (empty; their
    /// capacity is used): growing a vector of ~500-byte rows by doubling copied each row
    /// about twice, and fresh vectors for every run of a batch page in fresh memory each time.
    pub fn with_room(
        span: &Span,
        t0_s: f64,
        (cart, uav): (bool, bool),
        rows: RowBuffers,
        progress: Option<&'p StepProgress>,
    ) -> Self {
        // `t_end * rate` is validated against `simulation.max_rows`: the room is bounded.
        let n = ((span.t_end_s - t0_s).max(0.0) * span.output_rate_hz).ceil() as usize + 8;
        // Empty: `RowBuffers` are made only empty (`new` clears, `default`).
        let RowBuffers { cart: mut cart_rows, uav: mut uav_rows } = rows;
        cart_rows.reserve(if cart { n } else { 0 });
        uav_rows.reserve(if uav { n } else { 0 });
        Self { progress, cart: cart_rows, uav: uav_rows, ..Self::default() }
    }

    /// Where the recording stands: a phase run beside another records after it, and may
    /// be taken back to it ([`take_back`](Self::take_back)).
    pub fn mark(&self) -> Mark {
        Mark { uav: self.uav.len(), events: self.events.len(), phases: self.phases.len() }
    }

    /// The instants of the events recorded since `from` that have rows: every event found
    /// as a root (a thrust change is a planned restart of the integrator, with no row of its
    /// own).
    pub fn event_row_times_s_since(&self, from: &Mark) -> Vec<f64> {
        let since = &self.events[from.events..];
        since.iter().filter(|e| e.event != Event::ThrustChange).map(|e| e.t_s).collect()
    }

    /// Renames the last recorded `from` event, and the phase it ended, to `to` (a landing's
    /// touchdown outside the mount's window is a missed capture).
    pub fn relabel_last_event(&mut self, from: Event, to: Event) {
        if let Some(e) = self.events.iter_mut().rev().find(|e| e.event == from) {
            e.event = to;
        }
        if let Some(p) = self.phases.iter_mut().rev().find(|p| p.ended_by == Some(from)) {
            p.ended_by = Some(to);
        }
    }

    /// Removes the UAV rows, events and phases recorded between `from` and `to` (a UAV
    /// phase to be run again; the cart's rows, events and phases after `to` stay, and so does
    /// the work counted, which was done).
    pub fn take_back(&mut self, from: &Mark, to: &Mark) {
        debug_assert_eq!(self.uav.len(), to.uav, "no UAV rows after the phase taken back");
        self.uav.truncate(from.uav);
        self.events.drain(from.events..to.events);
        self.phases.drain(from.phases..to.phases);
    }

    /// Moves the events and phases recorded between `from` and `to` after those recorded
    /// since `to` (the rows stay: each body has its own).
    pub fn move_after(&mut self, from: &Mark, to: &Mark) {
        self.events[from.events..].rotate_left(to.events - from.events);
        self.phases[from.phases..].rotate_left(to.phases - from.phases);
    }

    /// Counts integration work done for this run (also work whose rows were not kept).
    pub fn add_work(&mut self, stats: Stats, integrating: Duration) {
        self.stats.rhs_evals += stats.rhs_evals;
        self.stats.steps_accepted += stats.steps_accepted;
        self.stats.steps_rejected += stats.steps_rejected;
        self.integrating += integrating;
    }

    /// Phases by start time (phases that start together: the cart's first) and events by
    /// time, after phases that ran side by side (the separated cart and the UAV alone).
    pub fn in_time_order(&mut self) {
        self.phases
            .sort_by(|a, b| a.start_s.total_cmp(&b.start_s).then((a.phase as u8).cmp(&(b.phase as u8))));
        self.events.sort_by(|a, b| a.t_s.total_cmp(&b.t_s));
    }

    pub fn event(&mut self, event: Event, t_s: f64) {
        self.events.push(EventRecord { event, t_s });
    }
}

/// A system the run loop can drive.
pub(crate) trait Phase<const N: usize>: OdeSystem<N> {
    fn kind(&self) -> PhaseKind;
    /// What event function `index` of [`OdeSystem::events`] stands for.
    fn event(&self, index: usize) -> Event;
    /// Appends the output row at `(t, y)`.
    fn record(&self, t_s: f64, y: &[f64; N], rec: &mut Recorder<'_>);
    /// Times at which the motor's thrust switches (integrator restarts, recorded as
    /// `thrust_change` events).
    fn tstops_s(&self) -> Vec<f64>;
    /// Other times at which an input has a jump or a kink (a gust's ends): restarts too, not
    /// recorded as events.
    fn input_switch_times_s(&self) -> Vec<f64> {
        Vec::new()
    }
    /// Events at set times (an autopilot's engagement, a time limit): restarts, and each
    /// recorded when its time is reached.
    fn timed_events_s(&self) -> Vec<(f64, Event)> {
        Vec::new()
    }
    /// A terminal event at a set time (an armed release after its dwell): the phase ends
    /// there with it, unless another terminal event ends it first.
    fn timed_stop(&self) -> Option<(f64, Event)> {
        None
    }
    /// The largest step this phase allows (below the solver's), where its own dynamics are
    /// faster than its start shows (the pads' contact starts with no force).
    fn max_step_s(&self) -> Option<f64> {
        None
    }
    /// Events of one group are decided once: after the first of them is recorded, the others
    /// are no longer watched in this phase (no row, no record). `None`: not in a group.
    fn once_group(&self, _event: Event) -> Option<u8> {
        None
    }
    /// The error a [`Meaning::ModelLimit`] event stands for, at `(t, y)`.
    fn model_limit(&self, event: Event, t_s: f64, y: &[f64; N]) -> RunError {
        RunError::ModelLimit { event: event.name(), t_s, state: y.to_vec() }
    }
    /// Each force model's force magnitude (N) at `(t, y)`, in evaluation order: what a
    /// numerical failure is traced to ([`culprit`]).
    fn model_forces_n(&self, t_s: f64, y: &[f64; N]) -> Vec<(&'static str, f64)>;
}

/// Forces above this (N) are far beyond any launcher's: the model giving one is the likely
/// cause of a numerical failure even while it is still finite.
const IMPLAUSIBLE_FORCE_N: f64 = 1e7;

/// The model a numerical failure at the last finite state `(t, y)` is traced to: the first
/// whose force there is non-finite, else the largest if it is implausibly large; `None` if
/// every force is finite and moderate (the cause is then the state or the integration).
pub(crate) fn culprit<const N: usize, P: Phase<N> + ?Sized>(
    phase: &P,
    t_s: f64,
    y: &[f64; N],
) -> Option<String> {
    let forces = phase.model_forces_n(t_s, y);
    if let Some((model, _)) = forces.iter().find(|(_, f)| !f.is_finite()) {
        return Some(format!("model `{model}` gives a non-finite force there"));
    }
    let (model, f) = forces.into_iter().max_by(|a, b| a.1.total_cmp(&b.1))?;
    (f > IMPLAUSIBLE_FORCE_N).then(|| format!("model `{model}` gives {f:.3e} N there"))
}

/// How a phase ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Ended {
    /// It reached the run's end time.
    Finished,
    /// A terminal event stopped it (a failure, or a handover such as separation).
    Stopped(Event),
}

pub(crate) struct PhaseEnd<const N: usize> {
    pub t_s: f64,
    pub y: [f64; N],
    pub ended: Ended,
}

/// Time span, output rate and solver settings shared by every phase of a run.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Span {
    pub t_end_s: f64,
    pub output_rate_hz: f64,
    pub rows: super::sampler::RowInterpolation,
    pub solver: SolverSettings,
}

/// The terminal event, if any, whose function is already at or past its zero at the start.
fn event_at_start<P: Phase<N>, const N: usize>(p: &P, t0_s: f64, y0: &[f64; N]) -> Option<Event> {
    let specs = p.events();
    let mut g = vec![0.0; specs.len()];
    p.event_values(t0_s, y0, &mut g);
    let past = |dir: Direction, v: f64| match dir {
        Direction::Falling => v <= 0.0,
        Direction::Rising => v >= 0.0,
        Direction::Either => v == 0.0,
    };
    let i = specs.iter().zip(&g).position(|(s, &v)| s.terminal && past(s.direction, v))?;
    Some(p.event(i))
}

/// Runs `phase` from `(t0, y0)` to the end time or its first terminal event, with rows on the
/// run's grid, at its events and at the instants `also_at_s`. The row at `t0` is recorded if
/// `record_start` (the first phase; later phases start on the row of the event that handed
/// over).
pub(crate) fn run_phase<P: Phase<N>, const N: usize>(
    phase: &P,
    (t0_s, y0): (f64, [f64; N]),
    span: &Span,
    record_start: bool,
    also_at_s: &[f64],
    rec: &mut Recorder<'_>,
) -> Result<PhaseEnd<N>, RunError> {
    if record_start {
        phase.record(t0_s, &y0, rec);
    }
    let mut record = PhaseRecord { phase: phase.kind(), start_s: t0_s, end_s: t0_s, ended_by: None };
    let ends_at_start = event_at_start(phase, t0_s, &y0);
    if ends_at_start.is_some() || t0_s >= span.t_end_s {
        // No step: an entry of no work, so that every phase run has one.
        rec.work.push(PhaseWork::of(phase.kind(), Stats::default(), None));
    }
    if let Some(event) = ends_at_start {
        return stop(phase, event, t0_s, y0, record, rec);
    }
    if t0_s >= span.t_end_s {
        rec.phases.push(record);
        return Ok(PhaseEnd { t_s: t0_s, y: y0, ended: Ended::Finished });
    }
    let s = &span.solver;
    let thrust_switches = phase.tstops_s();
    let inputs = phase.input_switch_times_s();
    let timed = phase.timed_events_s();
    let timed_stop = phase.timed_stop();
    let timed_times = timed.iter().chain(&timed_stop).map(|(t, _)| *t);
    let tstops =
        thrust_switches.iter().chain(&inputs).copied().chain(timed_times).filter(|&t| t > t0_s).collect();
    let max_step_s = phase.max_step_s().map_or(s.max_step_s, |h| h.min(s.max_step_s));
    let mut opts = Options::<N>::new(s.method, s.rtol, s.atol).max_step(max_step_s).tstops(tstops);
    opts.max_steps = s.max_steps;
    let rows = (span.output_rate_hz, span.rows);
    let mut stepper = SampledStepper::starting_at(phase, opts, (t0_s, y0), span.t_end_s, rows, also_at_s)?;
    let mut rough_steps = Vec::new();
    let mut decided_groups: Vec<u8> = Vec::new();
    let outcome = loop {
        let rejected_before = stepper.stats().steps_rejected;
        let step = stepper.step();
        if step.is_ok()
            && stepper.stats().steps_rejected > rejected_before
            && rough_steps.len() < ROUGH_SAMPLES
        {
            let (t0, y0) = stepper.step_start();
            rough_steps.push(((t0, *y0), (stepper.t_s(), *stepper.state())));
        }
        if let Some(p) = rec.progress {
            p.note(stepper.t_s());
        }
        let outcome = match step {
            Ok(o) => o,
            Err(e) => {
                add_stats(rec, phase, &stepper, &rough_steps);
                let culprit = match e.state() {
                    Some(state) if state.len() == N => {
                        let y: [f64; N] = state.try_into().expect("length checked");
                        culprit(phase, e.time_s().unwrap_or(t0_s), &y)
                    }
                    _ => None,
                };
                return Err(RunError::numerical(e, culprit));
            }
        };
        for (t, y) in stepper.states() {
            phase.record(*t, y, rec);
        }
        let mut decided = Vec::new();
        for hit in stepper.hits().iter().filter(|h| !h.terminal) {
            let event = phase.event(hit.index);
            // An extremum has its row (the stepper's), and no record.
            if event.meaning() == Meaning::Extremum
                || phase.once_group(event).is_some_and(|g| decided_groups.contains(&g))
            {
                continue;
            }
            rec.event(event, hit.t_s);
            decided.extend(phase.once_group(event));
        }
        match outcome {
            StepOutcome::Internal => {}
            StepOutcome::TstopReached(t) => {
                if thrust_switches.contains(&t) {
                    rec.event(Event::ThrustChange, t);
                }
                for (_, event) in timed.iter().filter(|(at, _)| *at == t) {
                    if !phase.once_group(*event).is_some_and(|g| decided_groups.contains(&g)) {
                        rec.event(*event, t);
                        decided.extend(phase.once_group(*event));
                    }
                }
                if let Some((_, event)) = timed_stop.filter(|(at, _)| *at == t) {
                    break Some((event, t));
                }
            }
            StepOutcome::Finished => break None,
            StepOutcome::Terminal(hit) => break Some((phase.event(hit.index), hit.t_s)),
        }
        for g in decided {
            decided_groups.push(g);
            for i in (0..phase.events().len()).filter(|&i| phase.once_group(phase.event(i)) == Some(g)) {
                stepper.mute(i);
            }
        }
    };
    add_stats(rec, phase, &stepper, &rough_steps);
    match outcome {
        None => {
            record.end_s = stepper.t_s();
            rec.phases.push(record);
            Ok(PhaseEnd { t_s: stepper.t_s(), y: *stepper.state(), ended: Ended::Finished })
        }
        Some((event, t_s)) => stop(phase, event, t_s, *stepper.state(), record, rec),
    }
}

/// Counts the phase's work; where it rejects more than [`ROUGH_RATIO`] steps per accepted
/// one, traces the rough input to a model (see [`PhaseWork::rough_model`]).
fn add_stats<P: Phase<N>, const N: usize>(
    rec: &mut Recorder<'_>,
    phase: &P,
    stepper: &SampledStepper<'_, P, N>,
    rough_steps: &[StepEnds<N>],
) {
    let stats = stepper.stats();
    rec.add_work(stats, stepper.integrating());
    let work = PhaseWork::of(phase.kind(), stats, None);
    let rough = (work.rejected_per_accepted > ROUGH_RATIO).then(|| rough_model(phase, rough_steps)).flatten();
    rec.work.push(PhaseWork { rough_model: rough, ..work });
}

/// Ends a phase on a terminal event: recorded, and an error if the model has no answer there.
fn stop<P: Phase<N>, const N: usize>(
    phase: &P,
    event: Event,
    t_s: f64,
    y: [f64; N],
    mut record: PhaseRecord,
    rec: &mut Recorder<'_>,
) -> Result<PhaseEnd<N>, RunError> {
    rec.event(event, t_s);
    record.end_s = t_s;
    record.ended_by = Some(event);
    rec.phases.push(record);
    if event.meaning() == Meaning::ModelLimit {
        return Err(phase.model_limit(event, t_s, &y));
    }
    Ok(PhaseEnd { t_s, y, ended: Ended::Stopped(event) })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::body::BODY_STATE_LEN;
    use crate::launch::{CartDynamics, Plan};
    use crate::scenario::Scenario;

    #[test]
    fn regress_a_numerical_failure_is_traced_to_the_model_that_caused_it() {
        let sim = Scenario::load("paper-takeoff-calm", &[]).unwrap().build().unwrap();
        let Plan::Takeoff(tk) = &sim.plan else { panic!("a takeoff") };
        let cart = tk.assembly();
        let mut y = sim.initial_state;
        // At rest on its supports every force is moderate: nothing to blame.
        assert_eq!(culprit::<BODY_STATE_LEN, CartDynamics>(cart, 0.0, &y), None);
        // 1e5 m/s along the track: the cart's drag (0.5 rho CdA v^2, about 2e8 N) dwarfs
        // every other force.
        y[7] = 1e5;
        let c = culprit::<BODY_STATE_LEN, CartDynamics>(cart, 0.0, &y).unwrap();
        assert!(c.starts_with("model `cart drag` gives 2."), "{c}");
        // A non-finite body rate: the first model it reaches is named.
        y[7] = 0.0;
        y[10] = f64::NAN;
        let c = culprit::<BODY_STATE_LEN, CartDynamics>(cart, 0.0, &y).unwrap();
        assert!(c.contains("non-finite force"), "{c}");
    }

    /// An oscillator `x'' = -x + input(t)`, its input a model of its own.
    struct Forced {
        input: fn(f64) -> f64,
    }
    impl OdeSystem<2> for Forced {
        fn rhs(&self, t: f64, y: &[f64; 2], dydt: &mut [f64; 2]) {
            dydt[0] = y[1];
            dydt[1] = -y[0] + (self.input)(t);
        }
    }
    impl Phase<2> for Forced {
        fn kind(&self) -> PhaseKind {
            PhaseKind::Cart
        }
        fn event(&self, _: usize) -> Event {
            unreachable!("no events")
        }
        fn record(&self, _: f64, _: &[f64; 2], _: &mut Recorder<'_>) {}
        fn tstops_s(&self) -> Vec<f64> {
            Vec::new()
        }
        fn model_forces_n(&self, t_s: f64, y: &[f64; 2]) -> Vec<(&'static str, f64)> {
            vec![("spring", y[0].abs()), ("sampled noise", 2.0 + (self.input)(t_s))]
        }
    }

    /// Noise sampled at 200 Hz and interpolated linearly (as the old sampled turbulence was):
    /// its slope jumps every 5 ms, an input that is not smooth.
    fn sampled_noise(t: f64) -> f64 {
        // A fixed pseudo-random sample per 5 ms node (splitmix64 of its index), in [-1, 1].
        let sample = |k: u64| {
            let mut z = k.wrapping_add(0x9e37_79b9_7f4a_7c15);
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            (z ^ (z >> 31)) as f64 / u64::MAX as f64 * 2.0 - 1.0
        };
        let r = t * 200.0;
        let k = r.floor();
        let f = r - k;
        sample(k as u64) * (1.0 - f) + sample(k as u64 + 1) * f
    }

    #[test]
    fn regress_a_phase_that_rejects_many_steps_names_the_rough_model() {
        let solver = SolverSettings {
            method: Method::Dop853,
            rtol: 1e-8,
            atol: 1e-10,
            max_step_s: f64::INFINITY,
            max_steps: 100_000,
        };
        let span = Span { t_end_s: 1.0, output_rate_hz: 10.0, rows: Default::default(), solver };
        let mut rec = Recorder::default();
        run_phase(&Forced { input: sampled_noise }, (0.0, [0.0, 0.0]), &span, false, &[], &mut rec).unwrap();
        let w = &rec.work[0];
        assert!(w.rejected_per_accepted > ROUGH_RATIO, "{w:?}");
        assert_eq!(w.rough_model, Some("sampled noise"), "{w:?}");
        assert!((w.rejected_per_accepted - w.steps_rejected as f64 / w.steps_accepted as f64).abs() < 1e-15);
        // The same oscillator unforced: smooth, few rejections and no model named.
        let mut calm = Recorder::default();
        let smooth = Forced { input: |_| 0.0 };
        run_phase(&smooth, (0.0, [1.0, 0.0]), &span, false, &[], &mut calm).unwrap();
        assert!(
            calm.work[0].steps_rejected * 5 < calm.work[0].steps_accepted
                && calm.work[0].rough_model.is_none()
        );
        // A phase that starts at the end time takes no step and still has its entry.
        let mut none = Recorder::default();
        run_phase(&smooth, (1.0, [1.0, 0.0]), &span, false, &[], &mut none).unwrap();
        assert_eq!(none.work, [PhaseWork::of(PhaseKind::Cart, Stats::default(), None)]);
    }
}
