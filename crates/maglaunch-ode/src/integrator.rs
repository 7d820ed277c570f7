//! The adaptive explicit Runge-Kutta stepper with dense output, events and restarts.
//!
//! One call of [`Integrator::step`] takes one accepted step and says why it stopped
//! ([`StepOutcome`]), as diffsol's solvers do; the caller's phase machine matches on it.
//!
//! Step-size control: the RMS error norm scaled by `atol_i + rtol_i max(|y0_i|, |y1_i|)`
//! (Hairer, Norsett & Wanner I, II.4; SciPy's `rk.py`); after an accepted step PI control
//! `h * min(0.9 err^(-0.6/k) err_old^(0.2/k), 10)`, k = q + 1 (Soderlind's PI.4.2), `err` and
//! `err_old` (the last accepted step's) at least 1e-4 as in `dop853.f`; after a rejected one
//! `h * max(0.9 err^(-1/k), 0.2)`, and no growth straight after a rejection.
//!
//! Discontinuities: a step never straddles a time in `tstops_s`. A step that ends on one
//! evaluates its last stages at the left limit (`next_down(t_stop)`), so a right-hand side that
//! selects a piece by "t < t_stop" sees the piece it is integrating; at the stop the first stage
//! is recomputed (a restart) from the right limit.
//!
//! Events: after each accepted step every event function is compared with its value at the
//! step's start; a sign change in the event's direction is located by Brent's method on the
//! dense output to `event_time_tol_s`. The earliest terminal root ends the step there.
//! Two roots of one function inside one step cancel at its ends: with `graze_check` (no step
//! cap) a cubic model of each event function from its values and rates at the ends flags a
//! suspected graze, which the dense output confirms and locates ([`crate::graze`]); with a cap,
//! roots closer than the cap may be missed.
//!
//! Memory: the state, the stages and the interpolant are fixed-size arrays; the only heap
//! buffers (event values and hits) are sized once at construction, so a step allocates nothing.

use crate::dense::{axpy, DenseOutput, StepData};
use crate::graze;
use crate::roots::brent;
use crate::tableau::{ErrorWeights, Tableau, MAX_STAGES};
use crate::{OdeError, OdeSystem, Options};

const SAFETY: f64 = 0.9;
const MIN_FACTOR: f64 = 0.2;
const MAX_FACTOR: f64 = 10.0;
/// The PI step-size controller after an accepted step: `h err^(-0.6/k) err_old^(0.2/k)`,
/// k = q + 1 (Soderlind's PI.4.2, "Digital filters in adaptive time-stepping", ACM TOMS 29,
/// 2003; HNW II, IV.2). Against the elementary `err^(-1/k)` it halves the rejected steps of
/// a calm takeoff and damps the accept-reject alternation that a train of magnet joints or
/// gusts sets off (measured: rejected/accepted 0.39 -> 0.19 on `takeoff-rough-track`, 0.22 -> 0.02 on `mc-takeoff-dispersions`).
const PI_PROPORTIONAL: f64 = 0.6;
const PI_INTEGRAL: f64 = 0.2;
/// The error a step is credited with at least, for the controller (`dop853.f`'s 1e-4): a run
/// of exact steps grows each by 0.9 * 1e4^(0.4/k) (1.43 for DOP853), not without bound.
const ERR_FLOOR: f64 = 1e-4;

/// Work counters, as `summary.json` reports them.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Stats {
    pub rhs_evals: usize,
    pub steps_accepted: usize,
    pub steps_rejected: usize,
}

/// An event root found during a step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EventHit {
    pub index: usize,
    pub t_s: f64,
    pub terminal: bool,
}

/// Why [`Integrator::step`] returned.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StepOutcome {
    /// An ordinary step; any non-terminal events inside it are in [`Integrator::step_events`].
    Internal,
    /// A terminal event: the integrator now stands at the root. Step again to go on with the
    /// same system, or call [`Integrator::restart`] after changing it.
    Terminal(EventHit),
    /// The step ended exactly on a discontinuity time, where the method has restarted.
    TstopReached(f64),
    /// `t_end` reached; further calls return this again.
    Finished,
}

/// The state of one integration: construct, then call `step` until `Finished`.
pub struct Integrator<const N: usize> {
    tab: &'static Tableau,
    opts: Options<N>,
    t_end_s: f64,
    t_s: f64,
    y: [f64; N],
    t_old_s: f64,
    y_old: [f64; N],
    y_step_end: [f64; N],
    h_abs_s: f64,
    h_last_s: f64,
    k: [[f64; N]; MAX_STAGES],
    dense: DenseOutput<N>,
    dense_ready: bool,
    next_tstop: usize,
    step_ends_on_tstop: bool,
    g_prev: Vec<f64>,
    g_new: Vec<f64>,
    g_probe: Vec<f64>,
    /// dg/dt of each event function at the step's start and end (with `graze_check`).
    rate_prev: Vec<f64>,
    rate_new: Vec<f64>,
    hits: Vec<EventHit>,
    last_terminal: Option<EventHit>,
    stats: Stats,
    finished: bool,
    /// The error norm of the last accepted step (at least [`ERR_FLOOR`]), for PI control.
    err_old: f64,
}

impl<const N: usize> Integrator<N> {
    /// Prepares an integration of `sys` from `(t0_s, y0)` to `t_end_s > t0_s`.
    pub fn new<S: OdeSystem<N>>(
        sys: &S,
        opts: Options<N>,
        t0_s: f64,
        y0: [f64; N],
        t_end_s: f64,
    ) -> Result<Self, OdeError> {
        opts.validate()?;
        if !(t0_s.is_finite() && t_end_s.is_finite() && t_end_s > t0_s) {
            return Err(OdeError::InvalidOption {
                field: "t_end_s",
                value: format!("{t_end_s} (t0 = {t0_s})"),
                allowed: "finite and > t0",
            });
        }
        if y0.iter().any(|v| !v.is_finite()) {
            return Err(OdeError::NonFinite { t_s: t0_s, state: y0.to_vec() });
        }
        let n_events = sys.events().len();
        let next_tstop = opts.tstops_s.iter().take_while(|&&t| t <= t0_s).count();
        let mut it = Self {
            tab: opts.method.tableau(),
            opts,
            t_end_s,
            t_s: t0_s,
            y: y0,
            t_old_s: t0_s,
            y_old: y0,
            y_step_end: y0,
            h_abs_s: 0.0,
            h_last_s: 0.0,
            k: [[0.0; N]; MAX_STAGES],
            dense: DenseOutput::empty(),
            dense_ready: false,
            next_tstop,
            step_ends_on_tstop: false,
            g_prev: vec![0.0; n_events],
            g_new: vec![0.0; n_events],
            g_probe: vec![0.0; n_events],
            rate_prev: vec![0.0; n_events],
            rate_new: vec![0.0; n_events],
            hits: Vec::with_capacity(n_events),
            last_terminal: None,
            stats: Stats::default(),
            finished: false,
            err_old: ERR_FLOOR,
        };
        it.eval_first_stage(sys)?;
        it.h_abs_s = match it.opts.initial_step_s {
            Some(h) => h,
            None => it.initial_step(sys),
        };
        sys.event_values(t0_s, &y0, &mut it.g_prev);
        it.rates_at_start(sys);
        Ok(it)
    }

    pub fn t_s(&self) -> f64 {
        self.t_s
    }

    pub fn state(&self) -> &[f64; N] {
        &self.y
    }

    /// Derivative at the current point (the FSAL stage).
    pub fn derivative(&self) -> &[f64; N] {
        &self.k[0]
    }

    pub fn stats(&self) -> Stats {
        self.stats
    }

    /// Start of the last accepted step, and the state there.
    pub fn step_start(&self) -> (f64, &[f64; N]) {
        (self.t_old_s, &self.y_old)
    }

    /// Start of the last accepted step.
    pub fn t_old_s(&self) -> f64 {
        self.t_old_s
    }

    /// Events found in the last step, in time order (a terminal one last).
    pub fn step_events(&self) -> &[EventHit] {
        &self.hits
    }

    /// Restarts from `(t_s, y)`, e.g. after a terminal event changed the system. The event
    /// that stopped the integration at this time is re-armed so it does not fire again at once.
    pub fn restart<S: OdeSystem<N>>(&mut self, sys: &S, t_s: f64, y: [f64; N]) -> Result<(), OdeError> {
        self.t_s = t_s;
        self.y = y;
        self.t_old_s = t_s;
        self.y_old = y;
        self.dense_ready = false;
        self.err_old = ERR_FLOOR; // the system may have changed: its old errors say nothing
        self.finished = t_s >= self.t_end_s;
        self.next_tstop = self.opts.tstops_s.iter().take_while(|&&t| t <= t_s).count();
        self.eval_first_stage(sys)?;
        if self.g_prev.len() != sys.events().len() {
            let n = sys.events().len();
            self.g_prev.resize(n, 0.0);
            self.g_new.resize(n, 0.0);
            self.g_probe.resize(n, 0.0);
            self.rate_prev.resize(n, 0.0);
            self.rate_new.resize(n, 0.0);
        }
        sys.event_values(t_s, &y, &mut self.g_prev);
        self.rates_at_start(sys);
        if let Some(hit) = self.last_terminal.filter(|h| h.t_s == t_s) {
            if let Some(spec) = sys.events().get(hit.index) {
                self.g_prev[hit.index] = spec.direction.value_after(self.g_prev[hit.index]);
            }
        }
        Ok(())
    }

    /// Interpolates the state at `t_s` inside the last accepted step (`t_old_s..=t_s()`).
    pub fn dense_state<S: OdeSystem<N>>(&mut self, sys: &S, t_s: f64, out: &mut [f64; N]) {
        self.ensure_dense(sys);
        self.dense.eval(t_s, out);
    }

    /// The state at `t_s` inside the last accepted step by cubic Hermite interpolation of the
    /// step's two ends and their derivatives: third order (an error of `h^4 |y^(4)| / 384`),
    /// for no evaluations, where [`dense_state`](Self::dense_state) costs DOP853 three. Where
    /// the step's dense output is already built (an event was located in it, or it ended on a
    /// tstop, where the derivative at its end is the restart's), that is used instead.
    pub fn hermite_state<S: OdeSystem<N>>(&mut self, sys: &S, t_s: f64, out: &mut [f64; N]) {
        if self.dense_ready {
            return self.dense_state(sys, t_s, out);
        }
        if self.t_s == self.t_old_s {
            // No step since the start or a restart: the only instant is the current one.
            *out = self.y;
            return;
        }
        let h = self.h_last_s;
        let x = (t_s - self.t_old_s) / h;
        let (f_old, f_new) = (&self.k[self.tab.stages], &self.k[0]);
        let (h00, h10) = ((1.0 + 2.0 * x) * (1.0 - x) * (1.0 - x), x * (1.0 - x) * (1.0 - x));
        let (h01, h11) = (x * x * (3.0 - 2.0 * x), x * x * (x - 1.0));
        for n in 0..N {
            out[n] = h00 * self.y_old[n] + h10 * h * f_old[n] + h01 * self.y_step_end[n] + h11 * h * f_new[n];
        }
    }

    /// Takes one accepted step.
    pub fn step<S: OdeSystem<N>>(&mut self, sys: &S) -> Result<StepOutcome, OdeError> {
        if self.finished {
            return Ok(StepOutcome::Finished);
        }
        self.hits.clear();
        self.dense_ready = false;
        self.take_accepted_step(sys)?;
        if let Some(hit) = self.locate_events(sys) {
            return Ok(StepOutcome::Terminal(hit));
        }
        if self.t_s >= self.t_end_s {
            self.finished = true;
            return Ok(StepOutcome::Finished);
        }
        if self.step_ends_on_tstop {
            let t_stop = self.opts.tstops_s[self.next_tstop];
            self.next_tstop += 1;
            // The interpolant needs this step's left-limit FSAL stage, which the restart
            // overwrites: build it first (3 extra evaluations for DOP853, once per tstop).
            self.ensure_dense(sys);
            self.eval_first_stage(sys)?;
            return Ok(StepOutcome::TstopReached(t_stop));
        }
        Ok(StepOutcome::Internal)
    }

    fn eval_first_stage<S: OdeSystem<N>>(&mut self, sys: &S) -> Result<(), OdeError> {
        let mut f = [0.0; N];
        sys.rhs(self.t_s, &self.y, &mut f);
        self.stats.rhs_evals += 1;
        if f.iter().any(|v| !v.is_finite()) {
            return Err(OdeError::NonFinite { t_s: self.t_s, state: self.y.to_vec() });
        }
        self.k[0] = f;
        Ok(())
    }

    /// Hairer's starting-step heuristic (HNW I, II.4; SciPy `select_initial_step`).
    fn initial_step<S: OdeSystem<N>>(&mut self, sys: &S) -> f64 {
        let interval = self.t_end_s - self.t_s;
        let f0 = self.k[0];
        let scale: [f64; N] = std::array::from_fn(|n| {
            self.opts.tolerances.atol[n] + self.y[n].abs() * self.opts.tolerances.rtol[n]
        });
        let d0 = rms::<N>(|n| self.y[n] / scale[n]);
        let d1 = rms::<N>(|n| f0[n] / scale[n]);
        let h0 = if d0 < 1e-5 || d1 < 1e-5 { 1e-6 } else { 0.01 * d0 / d1 }.min(interval);
        let mut y1 = self.y;
        axpy(&mut y1, h0, &f0);
        let mut f1 = [0.0; N];
        sys.rhs(self.t_s + h0, &y1, &mut f1);
        self.stats.rhs_evals += 1;
        let d2 = rms::<N>(|n| (f1[n] - f0[n]) / scale[n]) / h0;
        let order = f64::from(self.tab.error_order + 1);
        let h1 = if d1 <= 1e-15 && d2 <= 1e-15 {
            (h0 * 1e-3).max(1e-6)
        } else {
            (0.01 / d1.max(d2)).powf(1.0 / order)
        };
        let h = (100.0 * h0).min(h1).min(self.opts.max_step_s).min(interval);
        if h.is_finite() && h > 0.0 {
            h
        } else {
            1e-6_f64.min(interval)
        }
    }

    /// The end of the current integration piece (the next tstop or `t_end`), and whether a
    /// discontinuity sits there (a tstop at `t_end` counts: the last step must not see the
    /// right-hand side beyond it either).
    fn piece_end(&self) -> (f64, bool) {
        match self.opts.tstops_s.get(self.next_tstop) {
            Some(&t) if t <= self.t_end_s => (t, true),
            _ => (self.t_end_s, false),
        }
    }

    fn take_accepted_step<S: OdeSystem<N>>(&mut self, sys: &S) -> Result<(), OdeError> {
        let (t_piece, piece_is_tstop) = self.piece_end();
        let k = f64::from(self.tab.error_order + 1);
        let exponent = -1.0 / k;
        let mut rejected = false;
        let mut saw_non_finite = false;
        loop {
            if self.stats.steps_accepted + self.stats.steps_rejected >= self.opts.max_steps {
                return Err(OdeError::TooManySteps {
                    t_s: self.t_s,
                    max_steps: self.opts.max_steps,
                    state: self.y.to_vec(),
                });
            }
            let min_step = 10.0 * (self.t_s.next_up() - self.t_s);
            let mut h = self.h_abs_s.min(self.opts.max_step_s);
            if h < min_step {
                return Err(self.collapse_error(h, saw_non_finite));
            }
            let mut t_new = self.t_s + h;
            let lands_on_piece_end = t_new >= t_piece;
            if lands_on_piece_end {
                t_new = t_piece;
                h = t_new - self.t_s;
            }
            let left_limit = (lands_on_piece_end && piece_is_tstop).then(|| t_piece.next_down());
            let (y_new, err) = self.attempt(sys, h, left_limit);
            let finite = err.is_finite() && y_new.iter().all(|v| v.is_finite());
            saw_non_finite |= !finite;
            if finite && err <= 1.0 {
                // PI control: the last accepted step's error damps the growth, so a run of
                // disturbances (magnet joints, gusts) does not make every other step a reject.
                let e = err.max(ERR_FLOOR);
                let pi = SAFETY * e.powf(-PI_PROPORTIONAL / k) * self.err_old.powf(PI_INTEGRAL / k);
                self.err_old = e;
                let mut factor = pi.min(MAX_FACTOR);
                if rejected {
                    factor = factor.min(1.0);
                }
                self.accept(t_new, h, y_new);
                self.step_ends_on_tstop = lands_on_piece_end && piece_is_tstop;
                if !lands_on_piece_end || factor < 1.0 {
                    self.h_abs_s = h * factor;
                }
                return Ok(());
            }
            let factor = if finite { (SAFETY * err.powf(exponent)).max(MIN_FACTOR) } else { MIN_FACTOR };
            self.h_abs_s = h * factor;
            self.stats.steps_rejected += 1;
            rejected = true;
        }
    }

    fn collapse_error(&self, h: f64, saw_non_finite: bool) -> OdeError {
        if saw_non_finite {
            OdeError::NonFinite { t_s: self.t_s, state: self.y.to_vec() }
        } else {
            OdeError::StepTooSmall { t_s: self.t_s, h_s: h, state: self.y.to_vec() }
        }
    }

    /// One trial step of size `h`: fills the stages, returns the new state and the error norm.
    fn attempt<S: OdeSystem<N>>(&mut self, sys: &S, h: f64, left_limit: Option<f64>) -> ([f64; N], f64) {
        let tab = self.tab;
        let stage_time = |c: f64| {
            let t = self.t_s + c * h;
            match left_limit {
                Some(tl) if t >= tl => tl,
                _ => t,
            }
        };
        for i in 1..tab.stages {
            let yi = self.stage_state(i, h);
            let ti = stage_time(tab.c[i]);
            sys.rhs(ti, &yi, &mut self.k[i]);
        }
        let mut y_new = self.y;
        for (ki, &bi) in self.k.iter().zip(tab.b) {
            axpy(&mut y_new, h * bi, ki);
        }
        let mut f_new = [0.0; N];
        sys.rhs(stage_time(1.0), &y_new, &mut f_new);
        self.k[tab.stages] = f_new;
        self.stats.rhs_evals += tab.stages;
        (y_new, self.error_norm(h, &y_new))
    }

    fn stage_state(&self, i: usize, h: f64) -> [f64; N] {
        let mut yi = self.y;
        for (kj, &aij) in self.k[..i].iter().zip(&self.tab.a[i][..i]) {
            axpy(&mut yi, h * aij, kj);
        }
        yi
    }

    fn error_norm(&self, h: f64, y_new: &[f64; N]) -> f64 {
        let tol = &self.opts.tolerances;
        let scale: [f64; N] =
            std::array::from_fn(|n| tol.atol[n] + tol.rtol[n] * self.y[n].abs().max(y_new[n].abs()));
        // The weighted sums stage by stage as whole vectors (`axpy` skips the zero weights):
        // each component adds its stages in the same order as a per-component sum would, so
        // the norm is the same to the bit, in a third of the instructions.
        let weighted = |e: &[f64]| -> [f64; N] {
            let mut acc = [0.0; N];
            for (k, &w) in self.k.iter().zip(e) {
                axpy(&mut acc, w, k);
            }
            std::array::from_fn(|n| acc[n] / scale[n])
        };
        match self.tab.error {
            ErrorWeights::Single(e) => {
                let err = weighted(e);
                h.abs() * rms::<N>(|n| err[n])
            }
            ErrorWeights::Blended { e5, e3 } => {
                let (err5, err3) = (weighted(e5), weighted(e3));
                let (mut s5, mut s3) = (0.0, 0.0);
                for n in 0..N {
                    s5 += err5[n].powi(2);
                    s3 += err3[n].powi(2);
                }
                if s5 == 0.0 && s3 == 0.0 {
                    return 0.0;
                }
                h.abs() * s5 / ((s5 + 0.01 * s3) * N as f64).sqrt()
            }
        }
    }

    fn accept(&mut self, t_new: f64, h: f64, y_new: [f64; N]) {
        self.t_old_s = self.t_s;
        self.y_old = self.y;
        self.h_last_s = h;
        self.t_s = t_new;
        self.y = y_new;
        self.y_step_end = y_new;
        self.stats.steps_accepted += 1;
        // Keep the step's stages for dense output; the FSAL stage becomes the next k0 once
        // the interpolant no longer needs it (see `advance_fsal`).
        self.advance_fsal();
    }

    /// Moves the FSAL derivative into slot 0, saving the step's k0 for the interpolant.
    fn advance_fsal(&mut self) {
        let s = self.tab.stages;
        self.k.swap(0, s);
        // k[s] now holds the old k0 (f at t_old); k[0] holds f at t_new. `ensure_dense`
        // swaps them back while it builds the interpolant.
    }

    fn ensure_dense<S: OdeSystem<N>>(&mut self, sys: &S) {
        if self.dense_ready {
            return;
        }
        let s = self.tab.stages;
        self.k.swap(0, s);
        let h = self.h_last_s;
        for i in (s + 1)..(s + 1 + self.tab.extra_dense_stages()) {
            let mut yi = self.y_old;
            for (kj, &aij) in self.k[..i].iter().zip(&self.tab.a[i][..i]) {
                axpy(&mut yi, h * aij, kj);
            }
            let ti = self.t_old_s + self.tab.c[i] * h;
            let mut ki = [0.0; N];
            sys.rhs(ti, &yi, &mut ki);
            self.k[i] = ki;
            self.stats.rhs_evals += 1;
        }
        let step = StepData { t0_s: self.t_old_s, h_s: h, y0: &self.y_old, y1: &self.y_step_end, k: &self.k };
        self.dense.build(self.tab, &step);
        self.k.swap(0, s);
        self.dense_ready = true;
    }

    /// Finds the events of the step just taken; truncates the step at the first terminal one.
    fn locate_events<S: OdeSystem<N>>(&mut self, sys: &S) -> Option<EventHit> {
        let specs = sys.events();
        if specs.is_empty() {
            return None;
        }
        // k[0] is f(t, y) at the step end (the FSAL stage; the left limit on a tstop).
        sys.event_values_with_derivative(self.t_s, &self.y, &self.k[0], &mut self.g_new);
        if self.opts.graze_check {
            // Backward: a step ending on a tstop has the left piece's derivative, and the
            // right piece begins at its end.
            let (t, y, f) = (self.t_s, self.y, self.k[0]);
            event_rates(sys, (t, &y, &f), -1.0, &self.g_new, &mut self.g_probe, &mut self.rate_new);
        }
        for (i, spec) in specs.iter().enumerate() {
            if spec.direction.crossed(self.g_prev[i], self.g_new[i]) {
                let t_root = self.root_of(sys, i);
                self.hits.push(EventHit { index: i, t_s: t_root, terminal: spec.terminal });
            } else if let Some(t_root) = self.graze_of(sys, i, spec.direction) {
                self.hits.push(EventHit { index: i, t_s: t_root, terminal: spec.terminal });
            }
        }
        self.hits.sort_by(|a, b| a.t_s.total_cmp(&b.t_s));
        let first_terminal = self.hits.iter().position(|h| h.terminal);
        match first_terminal {
            None => {
                std::mem::swap(&mut self.g_prev, &mut self.g_new);
                std::mem::swap(&mut self.rate_prev, &mut self.rate_new);
                None
            }
            Some(pos) => {
                self.hits.truncate(pos + 1);
                let hit = self.hits[pos];
                self.stop_at_root(sys, hit, specs);
                Some(hit)
            }
        }
    }

    fn root_of<S: OdeSystem<N>>(&mut self, sys: &S, i: usize) -> f64 {
        self.ensure_dense(sys);
        let (ga, gb) = (self.g_prev[i], self.g_new[i]);
        let (a, b) = (self.t_old_s, self.t_s);
        let xtol = self.opts.event_time_tol_s;
        let dense = &self.dense;
        let probe = &mut self.g_probe;
        let mut y = [0.0; N];
        brent(
            |t| {
                dense.eval(t, &mut y);
                sys.event_values(t, &y, probe);
                probe[i]
            },
            a,
            b,
            ga,
            gb,
            xtol,
        )
    }

    fn stop_at_root<S: OdeSystem<N>>(&mut self, sys: &S, hit: EventHit, specs: &[crate::EventSpec]) {
        let mut y_root = [0.0; N];
        self.dense.eval(hit.t_s, &mut y_root);
        self.t_s = hit.t_s;
        self.y = y_root;
        self.step_ends_on_tstop = false;
        self.finished = false;
        sys.rhs(self.t_s, &self.y, &mut self.k[0]);
        self.stats.rhs_evals += 1;
        sys.event_values_with_derivative(self.t_s, &self.y, &self.k[0], &mut self.g_prev);
        self.rates_at_start(sys);
        self.g_prev[hit.index] = specs[hit.index].direction.value_after(self.g_prev[hit.index]);
        self.last_terminal = Some(hit);
    }

    /// The event functions' rates at the current point, as the next step's start.
    fn rates_at_start<S: OdeSystem<N>>(&mut self, sys: &S) {
        if self.opts.graze_check && !self.g_prev.is_empty() {
            let (t, y, f) = (self.t_s, self.y, self.k[0]);
            event_rates(sys, (t, &y, &f), 1.0, &self.g_prev, &mut self.g_probe, &mut self.rate_prev);
        }
    }

    /// A graze of event `i` inside the last step (its ends show no crossing), if the cubic
    /// model of its function suspects one and the dense output confirms it: of its two roots,
    /// the one in the event's direction (`Either`: the first).
    fn graze_of<S: OdeSystem<N>>(&mut self, sys: &S, i: usize, direction: crate::Direction) -> Option<f64> {
        if !self.opts.graze_check {
            return None;
        }
        let h = self.t_s - self.t_old_s;
        let (g0, g1) = (self.g_prev[i], self.g_new[i]);
        let x = graze::suspected((g0, g1), (h * self.rate_prev[i], h * self.rate_new[i]))?;
        self.ensure_dense(sys);
        let (a, b) = (self.t_old_s, self.t_s);
        let falling = g0 > 0.0;
        let dense = &self.dense;
        let probe = &mut self.g_probe;
        let mut y = [0.0; N];
        let mut g_at = |t: f64| {
            dense.eval(t, &mut y);
            sys.event_values(t, &y, probe);
            probe[i]
        };
        let guess = a + x * h;
        let g_guess = g_at(guess);
        let crossed = |g: f64| if falling { g <= 0.0 } else { g >= 0.0 };
        let (t_ext, g_ext) =
            if crossed(g_guess) { (guess, g_guess) } else { graze::extremum(&mut g_at, (a, b), falling) };
        if !crossed(g_ext) {
            return None;
        }
        // A dip (g0 > 0) falls before the extremum and rises after it; a bump the reverse.
        let before_is_wanted = match direction {
            crate::Direction::Either => true,
            crate::Direction::Falling => falling,
            crate::Direction::Rising => !falling,
        };
        let tol = self.opts.event_time_tol_s;
        Some(if before_is_wanted {
            brent(&mut g_at, a, t_ext, g0, g_ext, tol)
        } else {
            brent(&mut g_at, t_ext, b, g_ext, g1, tol)
        })
    }
}

/// `dg/dt` of every event function at `(t, y)` with `dydt = f`, by a one-sided difference
/// along the motion, ahead (`side` 1, at a step's start) or behind (-1, at its end), so that
/// it stays on the step's side of a tstop (`g` the values there; `scratch` a buffer of their
/// length).
fn event_rates<S: OdeSystem<N>, const N: usize>(
    sys: &S,
    (t, y, f): (f64, &[f64; N], &[f64; N]),
    side: f64,
    g: &[f64],
    scratch: &mut [f64],
    rates: &mut [f64],
) {
    let dt = side * 1e-7 * (1.0 + t.abs());
    let mut y_there = *y;
    axpy(&mut y_there, dt, f);
    sys.event_values(t + dt, &y_there, scratch);
    for ((r, there), now) in rates.iter_mut().zip(scratch.iter()).zip(g) {
        *r = (there - now) / dt;
    }
}

/// Root-mean-square of `f(0..N)`.
fn rms<const N: usize>(f: impl Fn(usize) -> f64) -> f64 {
    ((0..N).map(|n| f(n).powi(2)).sum::<f64>() / N as f64).sqrt()
}
