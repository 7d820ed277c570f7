//! Stability limits: the largest value of one scenario parameter for which a full run ends
//! without a failure, found by parallel multisection over full simulations.
//!
//! A run *fails* when a failure event stops it (`rail_contact`, `lift_off`, `derail`,
//! `track_end`, the UAV's `ground_contact`) or it cannot finish
//! (non-finite state, a support leaving the field model); otherwise it passes. The search
//! assumes one transition in the bracket (passing below the limit, failing above): each round
//! runs `points_per_round` equally spaced values inside the bracket in parallel and keeps the
//! sub-interval between the last pass and the first failure, until it is narrower than `tol`.
//! The points of a round do not depend on the number of threads, so the result is the same on
//! any machine.

use crate::launch::{RunError, RunStatus};
use crate::scenario::{Scenario, ScenarioError};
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

/// Runs the scenario with `param = value` (after `overrides`); scenario errors abort.
fn trial(
    load: &(dyn Fn(&[String]) -> Result<Scenario, ScenarioError> + Sync),
    overrides: &[String],
    param: &str,
    value: f64,
) -> Result<EnvelopeRun, EnvelopeError> {
    let mut all = overrides.to_vec();
    all.push(format!("{param}={value:e}"));
    let scenario_err = |source| EnvelopeError::Scenario { param: param.to_owned(), value, source };
    let sim = load(&all).and_then(|c| c.build()).map_err(scenario_err)?;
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
    if problems.is_empty() {
        Ok(())
    } else {
        Err(problems.join("; "))
    }
}

/// Finds the limit of `spec.param` for the scenario that `load` gives (with its overrides).
pub fn find_limit(
    load: &(dyn Fn(&[String]) -> Result<Scenario, ScenarioError> + Sync),
    overrides: &[String],
    spec: &EnvelopeSpec,
) -> Result<EnvelopeResult, EnvelopeError> {
    check_spec(spec).map_err(EnvelopeError::Invalid)?;
    let run_all = |values: Vec<f64>| -> Result<Vec<EnvelopeRun>, EnvelopeError> {
        // Every trial's result, then the first error in value order: the same message
        // whichever thread fails first.
        let results: Vec<_> =
            values.into_par_iter().map(|v| trial(load, overrides, &spec.param, v)).collect();
        results.into_iter().collect()
    };
    let ends = run_all(vec![spec.lo, spec.hi])?;
    let mut runs = ends.clone();
    if !ends[0].passed {
        return Err(EnvelopeError::LowerFails {
            param: spec.param.clone(),
            lo: spec.lo,
            outcome: ends[0].outcome.clone(),
        });
    }
    if ends[1].passed {
        return Err(EnvelopeError::UpperPasses { param: spec.param.clone(), hi: spec.hi, runs });
    }
    let (mut lo, mut hi) = (spec.lo, spec.hi);
    while hi - lo > spec.tol {
        let k = spec.points_per_round;
        let values: Vec<f64> = (1..=k).map(|i| lo + (hi - lo) * i as f64 / (k + 1) as f64).collect();
        if values.iter().all(|&v| v <= lo || v >= hi) {
            break; // lo and hi are adjacent floats: the bracket cannot shrink further.
        }
        let round = run_all(values)?;
        let first_fail = round.iter().position(|r| !r.passed);
        let new_lo = match first_fail {
            Some(0) => lo,
            Some(i) => round[i - 1].value,
            None => round[k - 1].value,
        };
        hi = first_fail.map_or(hi, |i| round[i].value);
        lo = new_lo;
        runs.extend(round);
    }
    runs.sort_by(|a, b| a.value.total_cmp(&b.value));
    Ok(EnvelopeResult { param: spec.param.clone(), limit: lo, bracket: [lo, hi], runs })
}
