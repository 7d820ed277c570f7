//! Why a run could not finish: typed, with the numbers in them. Below the phases, which
//! return it, and the run, which passes it on.

use maglaunch_ode::OdeError;

/// A run that could not finish.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RunError {
    /// The integrator failed at `t_s` from `state` (the last finite state).
    #[error(
        "numerical failure: {source}{}; last finite state {state:?}",
        culprit.as_ref().map_or(String::new(), |c| format!("; {c}"))
    )]
    Numerical { t_s: f64, state: Vec<f64>, source: OdeError, culprit: Option<String> },
    /// A support left the field model's table: the model has no field there.
    #[error(
        "support {support} left the field model at t = {t_s:?} s (gap {gap_m:?} m, lateral offset {offset_m:?} m; \
         the table covers gaps {g_min_m}..{g_max_m} m and offsets +-{u_max_m} m)"
    )]
    OutsideFieldModel {
        support: &'static str,
        t_s: f64,
        gap_m: f64,
        offset_m: f64,
        g_min_m: f64,
        g_max_m: f64,
        u_max_m: f64,
    },
    /// Another model limit was reached.
    #[error("the model has no answer past `{event}` at t = {t_s:?} s; state {state:?}")]
    ModelLimit { event: &'static str, t_s: f64, state: Vec<f64> },
}

impl From<OdeError> for RunError {
    fn from(source: OdeError) -> Self {
        Self::numerical(source, None)
    }
}

impl RunError {
    /// An integrator failure, with the model it is traced to where one is.
    pub(crate) fn numerical(source: OdeError, culprit: Option<String>) -> Self {
        let (t_s, state) = (source.time_s().unwrap_or(0.0), source.state().unwrap_or(&[]).to_vec());
        RunError::Numerical { t_s, state, source, culprit }
    }
}
