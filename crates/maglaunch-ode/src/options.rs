//! Integrator settings: method, per-component tolerances, step limits, discontinuity times.

use crate::tableau::{Tableau, DOP853, DOPRI5};
use crate::OdeError;

/// The Runge-Kutta pair to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Method {
    /// Dormand-Prince 5(4), 4th-order dense output.
    Dopri5,
    /// Hairer's DOP853, 7th-order dense output.
    #[default]
    Dop853,
}

impl Method {
    pub fn tableau(self) -> &'static Tableau {
        match self {
            Method::Dopri5 => &DOPRI5,
            Method::Dop853 => &DOP853,
        }
    }

    pub fn name(self) -> &'static str {
        self.tableau().name
    }
}

/// Error control: a step is accepted when the RMS over components of
/// `err_i / (atol_i + rtol_i max(|y0_i|, |y1_i|))` is at most 1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerances<const N: usize> {
    pub rtol: [f64; N],
    pub atol: [f64; N],
}

impl<const N: usize> Tolerances<N> {
    pub fn uniform(rtol: f64, atol: f64) -> Self {
        Self { rtol: [rtol; N], atol: [atol; N] }
    }
}

/// Everything the integrator needs besides the system and the initial state.
#[derive(Debug, Clone, PartialEq)]
pub struct Options<const N: usize> {
    pub method: Method,
    pub tolerances: Tolerances<N>,
    /// Upper bound on |h|; also bounds how far apart two roots of one event function may be
    /// and still both be seen (without a cap, [`graze_check`](Self::graze_check) sees them).
    pub max_step_s: f64,
    /// First step; chosen by Hairer's heuristic when `None`.
    pub initial_step_s: Option<f64>,
    pub max_steps: usize,
    /// Times at which the RHS is discontinuous: steps end exactly there and the method
    /// restarts (fresh first stage), so no step straddles a jump.
    pub tstops_s: Vec<f64>,
    /// Absolute time tolerance of event location.
    pub event_time_tol_s: f64,
    /// Whether each step's event functions are also checked between its ends for a graze (a
    /// zero its ends do not show: one more event evaluation per step, the dense output only
    /// where a graze is suspected). On by default; [`max_step`](Self::max_step) with a finite
    /// cap turns it off, the cap bounding how close two roots may be and still be seen.
    pub graze_check: bool,
}

impl<const N: usize> Options<N> {
    pub fn new(method: Method, rtol: f64, atol: f64) -> Self {
        Self {
            method,
            tolerances: Tolerances::uniform(rtol, atol),
            max_step_s: f64::INFINITY,
            initial_step_s: None,
            max_steps: 1_000_000,
            tstops_s: Vec::new(),
            event_time_tol_s: 1e-12,
            graze_check: true,
        }
    }

    #[must_use]
    pub fn max_step(mut self, h_s: f64) -> Self {
        self.max_step_s = h_s;
        self.graze_check = !h_s.is_finite();
        self
    }

    #[must_use]
    pub fn tstops(mut self, mut t_s: Vec<f64>) -> Self {
        t_s.sort_by(f64::total_cmp);
        t_s.dedup();
        self.tstops_s = t_s;
        self
    }

    /// Checks the options; the domain layer validates its own config first, so this is the
    /// last line of defence for direct users of the crate.
    pub fn validate(&self) -> Result<(), OdeError> {
        let bad =
            |field, value: f64, allowed| OdeError::InvalidOption { field, value: value.to_string(), allowed };
        for (&r, &a) in self.tolerances.rtol.iter().zip(&self.tolerances.atol) {
            if !(r.is_finite() && (1e-15..=1.0).contains(&r)) {
                return Err(bad("rtol", r, "1e-15 <= rtol <= 1"));
            }
            if !(a.is_finite() && a > 0.0) {
                return Err(bad("atol", a, "finite and > 0"));
            }
        }
        if self.max_step_s.is_nan() || self.max_step_s <= 0.0 {
            return Err(bad("max_step_s", self.max_step_s, "> 0"));
        }
        if let Some(h) = self.initial_step_s {
            if !(h.is_finite() && h > 0.0) {
                return Err(bad("initial_step_s", h, "finite and > 0"));
            }
        }
        if !(self.event_time_tol_s.is_finite() && self.event_time_tol_s > 0.0) {
            return Err(bad("event_time_tol_s", self.event_time_tol_s, "finite and > 0"));
        }
        if let Some(&t) = self.tstops_s.iter().find(|t| !t.is_finite()) {
            return Err(bad("tstops_s", t, "finite times"));
        }
        Ok(())
    }
}
