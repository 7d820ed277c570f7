//! Stepping with fixed-rate output: the integrator takes its own steps; after each one, the
//! state is interpolated at every output instant inside the step, at every event root and
//! at every extra instant given (the events of a phase running beside this one, so that both
//! keep one row grid), in time order. Event roots always take the method's dense output (the
//! root was located on it); the other instants take the run's [`RowInterpolation`]. Used by the one run loop (`phase::run_phase`), which then turns states into rows
//! and events into records.

use maglaunch_ode::{EventHit, Integrator, OdeError, OdeSystem, Options, Stats, StepOutcome};
use std::time::{Duration, Instant};

/// How rows between the steps' ends are interpolated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum RowInterpolation {
    /// The method's own dense output (DOP853: 7th order, three extra evaluations in every
    /// step that holds a row). What `run` writes.
    #[default]
    Dense,
    /// Cubic Hermite from the step's ends and derivatives (3rd order, no evaluations): the
    /// batch's rows, whose own spacing (10 ms) limits the metrics far more (see
    /// `batch::metrics`).
    Hermite,
}

pub(crate) struct SampledStepper<'a, S, const N: usize> {
    sys: &'a S,
    it: Integrator<N>,
    rows: RowInterpolation,
    dt_s: f64,
    next_index: u64,
    /// Extra output instants after `t0`, in time order, and the first not yet sampled.
    extra_s: Vec<f64>,
    next_extra: usize,
    instants: Vec<f64>,
    states: Vec<(f64, [f64; N])>,
    hits: Vec<EventHit>,
    /// Events whose roots are ignored from now on (no row, no record).
    muted: Vec<usize>,
    integrating: Duration,
}

impl<'a, S: OdeSystem<N>, const N: usize> SampledStepper<'a, S, N> {
    /// Starts at `t0_s`; output instants stay on the run's grid `k / rate_hz`, after `t0_s`,
    /// with the instants `extra_s` after `t0_s` besides.
    pub fn starting_at(
        sys: &'a S,
        opts: Options<N>,
        (t0_s, y0): (f64, [f64; N]),
        t_end_s: f64,
        (rate_hz, rows): (f64, RowInterpolation),
        extra_s: &[f64],
    ) -> Result<Self, OdeError> {
        let started = Instant::now();
        let it = Integrator::new(sys, opts, t0_s, y0, t_end_s)?;
        let mut extra_s: Vec<f64> = extra_s.iter().copied().filter(|&t| t > t0_s).collect();
        // The state at the end time is part of the output even between two output instants.
        let dt_s = 1.0 / rate_hz;
        let last_on_grid_s = (t_end_s * rate_hz + 1e-9).floor() * dt_s;
        // Off the grid by more than rounding (of the grid's spacing, or of the end time itself
        // when the spacing is longer than the run).
        if t_end_s - last_on_grid_s > 1e-9 * dt_s.min(t_end_s.abs()) && t_end_s > t0_s {
            extra_s.push(t_end_s);
        }
        extra_s.sort_by(f64::total_cmp);
        extra_s.dedup(); // the end time may also be an instant the caller asked for
        Ok(Self {
            sys,
            it,
            rows,
            dt_s: 1.0 / rate_hz,
            next_index: (t0_s * rate_hz).floor() as u64 + 1,
            extra_s,
            next_extra: 0,
            instants: Vec::new(),
            states: Vec::new(),
            hits: Vec::new(),
            muted: Vec::new(),
            integrating: started.elapsed(),
        })
    }

    /// One accepted step; its output instants are then in [`states`](Self::states).
    pub fn step(&mut self) -> Result<StepOutcome, OdeError> {
        let started = Instant::now();
        let outcome = self.it.step(self.sys)?;
        self.hits.clear();
        self.hits.extend(self.it.step_events().iter().filter(|h| !self.muted.contains(&h.index)));
        // Buffers reused across steps: a step allocates only as the output grows.
        self.instants.clear();
        self.instants.extend(self.hits.iter().map(|h| h.t_s));
        while (self.next_index as f64) * self.dt_s <= self.it.t_s() {
            self.instants.push(self.next_index as f64 * self.dt_s);
            self.next_index += 1;
        }
        while let Some(&t) = self.extra_s.get(self.next_extra).filter(|&&t| t <= self.it.t_s()) {
            self.instants.push(t);
            self.next_extra += 1;
        }
        self.instants.sort_by(f64::total_cmp);
        self.states.clear();
        for &t in &self.instants {
            let mut y = [0.0; N];
            // A step with an event root has its dense output built already (the root was
            // located on it), and `hermite_state` uses it there.
            match self.rows {
                RowInterpolation::Hermite => self.it.hermite_state(self.sys, t, &mut y),
                RowInterpolation::Dense => self.it.dense_state(self.sys, t, &mut y),
            }
            self.states.push((t, y));
        }
        self.integrating += started.elapsed();
        Ok(outcome)
    }

    /// Ignores the roots of event `index` from the next step on.
    pub fn mute(&mut self, index: usize) {
        self.muted.push(index);
    }

    pub fn states(&self) -> &[(f64, [f64; N])] {
        &self.states
    }

    pub fn hits(&self) -> &[EventHit] {
        &self.hits
    }

    pub fn t_s(&self) -> f64 {
        self.it.t_s()
    }

    pub fn state(&self) -> &[f64; N] {
        self.it.state()
    }

    pub fn stats(&self) -> Stats {
        self.it.stats()
    }

    /// Where the last accepted step began, `(t, y)`.
    pub fn step_start(&self) -> (f64, &[f64; N]) {
        self.it.step_start()
    }

    /// Time spent integrating (steps and dense output), not observing.
    pub fn integrating(&self) -> Duration {
        self.integrating
    }
}
