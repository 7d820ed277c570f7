//! Stability limits: where one scenario parameter's runs turn from passing to failing, found
//! by a scan and parallel multisection over full simulations.
//!
//! A run *fails* when a failure event stops it (`rail_contact`, `lift_off`, `derail`,
//! `track_end`, the UAV's `ground_contact`) or it cannot finish
//! (non-finite state, a support leaving the field model); otherwise it passes.
//!
//! The outcome need not be monotone in the parameter (the detached cart derails at 4.38-4.42
//! mm of lateral offset but passes 2 s at 4.44-5.60 mm), so the search first *scans*
//! `scan_points` equally spaced values over `[lo, hi]` and takes every adjacent pair whose
//! outcomes differ as a *transition* (pass to fail, or fail to pass: the runs pass again
//! above). Each transition is then refined by multisection: every round runs
//! `points_per_round` equally spaced values inside its bracket in parallel and keeps the
//! sub-interval around the first change of outcome, until it is narrower than `tol`. The
//! *limit* is the lower end of the first pass-to-fail transition: every scanned value below it
//! passed. A transition narrower than the scan's spacing can be missed; the result says the
//! spacing, and a finer scan (`--scan`) finds more.
//!
//! The run length is part of the question (the same cart's limit shrinks from 5.6 to 4.35 mm
//! between 2 s and 20 s: a slow yaw instability), so the search takes it as a stated
//! parameter (`run_length_s`, the scenario's `simulation.t_end_s` when absent) and reports it.
//!
//! The points of a round do not depend on the number of threads, so the result is the same
//! on any machine. Each trial sets its value by path on the batch's typed base
//! ([`Base::with`](crate::batch::Base::with)), as a sweep does: the path is checked once, no
//! text is parsed per point.

use crate::batch::{Base, ParamPath, ParamValue};
use crate::launch::{RunError, RunStatus, Simulation};
use crate::scenario::ScenarioError;
use rayon::prelude::*;
use serde::Serialize;

/// What to search.
#[derive(Debug, Clone, PartialEq)]
pub struct EnvelopeSpec {
    /// A `--set` path, e.g. `cart.com.x_m`.
    pub param: String,
    pub lo: f64,
    pub hi: f64,
    /// Stop when the bracket is narrower than this.
    pub tol: f64,
    pub points_per_round: usize,
    /// Values of the first, scanning pass over `[lo, hi]` (both ends included).
    pub scan_points: usize,
    /// Length of each run (`simulation.t_end_s`); `None`: the scenario's.
    pub run_length_s: Option<f64>,
}

/// Scan points when none are asked for: a spacing of 1/16 of the bracket.
pub const DEFAULT_SCAN_POINTS: usize = 17;

impl EnvelopeSpec {
    /// A search with the default round size (3), scan (17 points) and the scenario's run
    /// length.
    pub fn new(param: impl Into<String>, lo: f64, hi: f64, tol: f64) -> Self {
        Self {
            param: param.into(),
            lo,
            hi,
            tol,
            points_per_round: 3,
            scan_points: DEFAULT_SCAN_POINTS,
            run_length_s: None,
        }
    }
}

/// A change of outcome between two neighbouring values, refined to `tol`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Transition {
    /// `pass_to_fail` (a limit) or `fail_to_pass` (the runs pass again above it).
    pub kind: TransitionKind,
    /// The last value with the lower side's outcome, the first with the upper side's.
    pub bracket: [f64; 2],
    /// The outcome at the bracket's upper end (the failure, for a limit).
    pub upper_outcome: String,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum TransitionKind {
    PassToFail,
    FailToPass,
}

/// One full simulation of the search.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EnvelopeRun {
    pub value: f64,
    pub passed: bool,
    /// `completed`, the failure event and its time, or the error.
    pub outcome: String,
}

/// The limit and how it was found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EnvelopeResult {
    pub param: String,
    /// The largest value that passed (the bracket's lower end).
    pub limit: f64,
    /// Last pass and first failure.
    pub bracket: [f64; 2],
    /// Every change of outcome the scan found, in order of the parameter, each refined.
    pub transitions: Vec<Transition>,
    /// Spacing of the scan: a transition narrower than this can be missed.
    pub scan_spacing: f64,
    /// The run length every run used, s.
    pub run_length_s: f64,
    pub runs: Vec<EnvelopeRun>,
}

#[derive(Debug, thiserror::Error)]
pub enum EnvelopeError {
    #[error("scenario error at {param} = {value:?}: {source}")]
    Scenario { param: String, value: f64, source: ScenarioError },
    #[error("{param} = {lo} (the bracket's lower end) already fails: {outcome}")]
    LowerFails { param: String, lo: f64, outcome: String },
    #[error("{param} = {hi} (the bracket's upper end) still passes: the limit lies above it")]
    UpperPasses { param: String, hi: f64, runs: Vec<EnvelopeRun> },
    #[error("invalid search: {0}")]
    Invalid(String),
}

/// The inputs of one trial, typed once: the parameter's path and, if the search sets the
/// run length, `simulation.t_end_s` with it.
struct TrialInputs {
    param: ParamPath,
    run_length: Option<(ParamPath, f64)>,
}

impl TrialInputs {
    /// The batch's values of a trial at `value`: the run length first, the parameter last,
    /// so that a search over `simulation.t_end_s` itself sets it (as `--set` order did).
    fn values(&self, value: f64) -> Vec<(ParamPath, ParamValue)> {
        let mut values: Vec<_> =
            self.run_length.iter().map(|(p, t)| (p.clone(), ParamValue::Number(*t))).collect();
        values.push((self.param.clone(), ParamValue::Number(value)));
        values
    }

    /// The simulation of a trial at `value`; scenario errors abort the search.
    fn simulation(&self, base: &Base, value: f64) -> Result<Simulation, EnvelopeError> {
        let scenario_err = |source| EnvelopeError::Scenario { param: self.param.to_string(), value, source };
        base.with(&self.values(value)).and_then(|s| s.build()).map_err(scenario_err)
    }
}

/// Runs the base with `param = value` (through the batch's typed inputs, as a sweep does).
fn trial(base: &Base, inputs: &TrialInputs, value: f64) -> Result<EnvelopeRun, EnvelopeError> {
    let sim = inputs.simulation(base, value)?;
    let (passed, outcome) = match sim.run() {
        Ok(r) => match r.status {
            RunStatus::Completed => (true, "completed".to_owned()),
            RunStatus::Failed { event, t_s } => (false, format!("{} at {t_s:.4} s", event.name())),
        },
        Err(
            e @ (RunError::Numerical { .. }
            | RunError::OutsideFieldModel { .. }
            | RunError::ModelLimit { .. }),
        ) => (false, e.to_string()),
    };
    Ok(EnvelopeRun { value, passed, outcome })
}

/// Most points a round runs (each a full simulation, in parallel).
pub const MAX_POINTS_PER_ROUND: usize = 64;

/// Most values of the scan (each a full simulation).
pub const MAX_SCAN_POINTS: usize = 4096;

/// The finest bracket a search may ask for, relative to the initial one: about 20 rounds of
/// 3 points (each round divides the bracket by `points + 1`).
pub const MIN_RELATIVE_TOL: f64 = 1e-9;

/// Every problem of a search spec at once, each naming its setting, value and range.
fn check_spec(spec: &EnvelopeSpec) -> Result<(), String> {
    let mut problems = Vec::new();
    let width = spec.hi - spec.lo;
    if !(spec.lo.is_finite() && spec.hi.is_finite() && width > 0.0 && width.is_finite()) {
        problems.push(format!("lo = {:?}, hi = {:?}: must be finite, with lo < hi", spec.lo, spec.hi));
    } else if !(spec.tol.is_finite() && spec.tol >= MIN_RELATIVE_TOL * width && spec.tol < width) {
        problems.push(format!(
            "tol = {:?}: must be finite, at least {MIN_RELATIVE_TOL:e} of the bracket hi - lo = {width:?} \
             (i.e. >= {:e}) and smaller than it",
            spec.tol,
            MIN_RELATIVE_TOL * width
        ));
    }
    if !(1..=MAX_POINTS_PER_ROUND).contains(&spec.points_per_round) {
        problems.push(format!("points = {}: must be in 1..={MAX_POINTS_PER_ROUND}", spec.points_per_round));
    }
    if !(2..=MAX_SCAN_POINTS).contains(&spec.scan_points) {
        problems.push(format!("scan = {}: must be in 2..={MAX_SCAN_POINTS}", spec.scan_points));
    }
    if let Some(t) = spec.run_length_s {
        if !(t.is_finite() && t > 0.0) {
            problems.push(format!("run length = {t:?} s: must be finite and > 0"));
        }
    }
    if problems.is_empty() {
        Ok(())
    } else {
        Err(problems.join("; "))
    }
}

/// Finds the limit of `spec.param` (and every other change of outcome the scan sees) for the
/// scenario `base` (its overrides applied), each trial's value set by path as a batch sets it.
pub fn find_limit(base: &Base, spec: &EnvelopeSpec) -> Result<EnvelopeResult, EnvelopeError> {
    check_spec(spec).map_err(EnvelopeError::Invalid)?;
    let path_err = |source| EnvelopeError::Scenario { param: spec.param.clone(), value: spec.lo, source };
    let inputs = TrialInputs {
        param: base.path(&spec.param).map_err(path_err)?,
        run_length: match spec.run_length_s {
            Some(t) => Some((base.path("simulation.t_end_s").map_err(path_err)?, t)),
            None => None,
        },
    };
    let run_length_s = match spec.run_length_s {
        Some(t) => t,
        // The scenario's own (with `param = lo` applied: the parameter may be the run length).
        None => inputs.simulation(base, spec.lo)?.t_end_s,
    };
    let run_all = |values: Vec<f64>| -> Result<Vec<EnvelopeRun>, EnvelopeError> {
        // Every trial's result, then the first error in value order: the same message
        // whichever thread fails first.
        let results: Vec<_> = values.into_par_iter().map(|v| trial(base, &inputs, v)).collect();
        results.into_iter().collect()
    };
    let n = spec.scan_points;
    let width = spec.hi - spec.lo;
    let scan_values: Vec<f64> = (0..n)
        .map(|i| if i + 1 == n { spec.hi } else { spec.lo + width * i as f64 / (n - 1) as f64 })
        .collect();
    let scan = run_all(scan_values)?;
    if !scan[0].passed {
        return Err(EnvelopeError::LowerFails {
            param: spec.param.clone(),
            lo: spec.lo,
            outcome: scan[0].outcome.clone(),
        });
    }
    if scan.iter().all(|r| r.passed) {
        return Err(EnvelopeError::UpperPasses { param: spec.param.clone(), hi: spec.hi, runs: scan });
    }
    let mut runs = scan.clone();
    let mut transitions = Vec::new();
    for pair in scan.windows(2).filter(|w| w[0].passed != w[1].passed) {
        let (bracket, upper, refinement) = refine(&run_all, &pair[0], &pair[1], spec)?;
        runs.extend(refinement);
        let kind = if pair[0].passed { TransitionKind::PassToFail } else { TransitionKind::FailToPass };
        transitions.push(Transition { kind, bracket, upper_outcome: upper });
    }
    runs.sort_by(|a, b| a.value.total_cmp(&b.value));
    let first = transitions
        .iter()
        .find(|t| t.kind == TransitionKind::PassToFail)
        .map_or([spec.lo, spec.hi], |t| t.bracket);
    Ok(EnvelopeResult {
        param: spec.param.clone(),
        limit: first[0],
        bracket: first,
        transitions,
        scan_spacing: width / (n - 1) as f64,
        run_length_s,
        runs,
    })
}

type RunAll<'a> = dyn Fn(Vec<f64>) -> Result<Vec<EnvelopeRun>, EnvelopeError> + 'a;

/// Multisection of one change of outcome between `below` and `above` (neighbours of the
/// scan), to `spec.tol`: the bracket, the outcome at its upper end, and the runs it took.
fn refine(
    run_all: &RunAll<'_>,
    below: &EnvelopeRun,
    above: &EnvelopeRun,
    spec: &EnvelopeSpec,
) -> Result<([f64; 2], String, Vec<EnvelopeRun>), EnvelopeError> {
    let lower_side = below.passed;
    let (mut lo, mut hi, mut upper) = (below.value, above.value, above.outcome.clone());
    let mut runs = Vec::new();
    while hi - lo > spec.tol {
        let k = spec.points_per_round;
        let values: Vec<f64> = (1..=k).map(|i| lo + (hi - lo) * i as f64 / (k + 1) as f64).collect();
        if values.iter().all(|&v| v <= lo || v >= hi) {
            break; // lo and hi are adjacent floats: the bracket cannot shrink further.
        }
        let round = run_all(values)?;
        // The first value whose outcome differs from the lower side's.
        let change = round.iter().position(|r| r.passed != lower_side);
        let new_lo = match change {
            Some(0) => lo,
            Some(i) => round[i - 1].value,
            None => round[k - 1].value,
        };
        if let Some(i) = change {
            hi = round[i].value;
            upper.clone_from(&round[i].outcome);
        }
        lo = new_lo;
        runs.extend(round);
    }
    Ok(([lo, hi], upper, runs))
}
