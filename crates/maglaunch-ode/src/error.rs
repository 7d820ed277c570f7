//! Typed integrator failures; each carries the time at which it happened and, where a state
//! exists, the last finite state, so that a caller can report where a run broke down.

use thiserror::Error;

#[derive(Debug, Clone, PartialEq, Error)]
pub enum OdeError {
    #[error("step size collapsed to {h_s:.3e} s at t = {t_s:?} s (the problem is stiff or singular there)")]
    StepTooSmall { t_s: f64, h_s: f64, state: Vec<f64> },
    #[error("non-finite state or derivative at t = {t_s:?} s")]
    NonFinite { t_s: f64, state: Vec<f64> },
    #[error("more than {max_steps} steps before t = {t_s:?} s")]
    TooManySteps { t_s: f64, max_steps: usize, state: Vec<f64> },
    #[error("invalid integrator option {field} = {value}: {allowed}")]
    InvalidOption { field: &'static str, value: String, allowed: &'static str },
}

impl OdeError {
    /// The time of failure, where there is one.
    pub fn time_s(&self) -> Option<f64> {
        match self {
            OdeError::StepTooSmall { t_s, .. }
            | OdeError::NonFinite { t_s, .. }
            | OdeError::TooManySteps { t_s, .. } => Some(*t_s),
            OdeError::InvalidOption { .. } => None,
        }
    }

    /// The last finite state before the failure, where there is one.
    pub fn state(&self) -> Option<&[f64]> {
        match self {
            OdeError::StepTooSmall { state, .. }
            | OdeError::NonFinite { state, .. }
            | OdeError::TooManySteps { state, .. } => Some(state),
            OdeError::InvalidOption { .. } => None,
        }
    }
}
