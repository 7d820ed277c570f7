//! A simple driver: integrate to the end (or to the first terminal event), sampling the dense
//! output at requested times.

use crate::{EventHit, Integrator, OdeError, OdeSystem, Options, Stats, StepOutcome};

/// What [`solve`] returns.
#[derive(Debug, Clone)]
pub struct Solution<const N: usize> {
    /// Where the integration ended: `t_end`, or the root of a terminal event.
    pub t_s: f64,
    pub y: [f64; N],
    /// Every event found, in time order.
    pub events: Vec<EventHit>,
    /// `(t, y(t))` for each requested sample time up to `t_s`.
    pub samples: Vec<(f64, [f64; N])>,
    pub stats: Stats,
}

/// Integrates `sys` from `(t0_s, y0)` to `t_end_s`, stopping at the first terminal event.
/// `sample_times_s` must be increasing; samples past a terminal event are not produced.
pub fn solve<S: OdeSystem<N>, const N: usize>(
    sys: &S,
    opts: Options<N>,
    t0_s: f64,
    y0: [f64; N],
    t_end_s: f64,
    sample_times_s: &[f64],
) -> Result<Solution<N>, OdeError> {
    let mut it = Integrator::new(sys, opts, t0_s, y0, t_end_s)?;
    let mut events = Vec::new();
    let mut samples = Vec::with_capacity(sample_times_s.len());
    let mut pending = sample_times_s.iter().copied().skip_while(|&t| t < t0_s).peekable();
    while let Some(&t) = pending.peek() {
        if t != t0_s {
            break;
        }
        samples.push((t, y0));
        pending.next();
    }
    loop {
        let outcome = it.step(sys)?;
        events.extend_from_slice(it.step_events());
        while let Some(&t) = pending.peek() {
            if t > it.t_s() {
                break;
            }
            let mut y = [0.0; N];
            it.dense_state(sys, t, &mut y);
            samples.push((t, y));
            pending.next();
        }
        match outcome {
            StepOutcome::Internal | StepOutcome::TstopReached(_) => {}
            StepOutcome::Terminal(_) | StepOutcome::Finished => break,
        }
    }
    Ok(Solution { t_s: it.t_s(), y: *it.state(), events, samples, stats: it.stats() })
}
