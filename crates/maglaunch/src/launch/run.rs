//! The run loop: an immutable [`Simulation`] template, run as often as wanted.
//!
//! `run` steps the integrator; after each step it samples the dense output at the fixed
//! output rate and at every event instant (in time order), and stops at a terminal event.
//! Integration time (`wall_s`) counts the steps and dense-output evaluations only, not the
//! observation of outputs (one extra RHS evaluation per output row).

use super::dynamics::{CartDynamics, Observation, CART_STATE_LEN};
use super::events::{EventKind, EventRecord};
use super::free_flight::UavObservation;
use super::sampler::SampledStepper;
use super::takeoff::{Separation, Takeoff};
use crate::models::motor::ThrustProfile;
use crate::vehicle::cart::SUPPORT_NAMES;
use maglaunch_ode::{Method, OdeError, OdeSystem, Options, StepOutcome};
use serde::Serialize;
use std::time::Duration;

/// Integrator settings as the scenario gives them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolverSettings {
    pub method: Method,
    pub rtol: f64,
    pub atol: f64,
    pub max_step_s: f64,
}

/// A ready-to-run launch: built from a validated scenario, never changed by running it.
#[derive(Debug, Clone, PartialEq)]
pub struct Simulation {
    pub name: String,
    /// A UAV on the cart: the run is a takeoff (both bodies, separation).
    pub takeoff: Option<Takeoff>,
    pub dynamics: CartDynamics,
    pub initial_state: [f64; CART_STATE_LEN],
    pub t_end_s: f64,
    pub output_rate_hz: f64,
    pub solver: SolverSettings,
}

/// How a run ended.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "status", rename_all = "snake_case")]
pub enum RunStatus {
    Completed,
    /// A failure event stopped the run.
    Failed {
        event: String,
        t_s: f64,
    },
}

/// The `solver` block of `summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SolverReport {
    pub method: &'static str,
    pub rtol: f64,
    pub atol: f64,
    pub rhs_evals: usize,
    pub steps_accepted: usize,
    pub steps_rejected: usize,
    /// Seconds spent integrating (steps and dense output).
    pub wall_s: f64,
}

/// What a run produces: samples in time order, events, status and solver figures.
#[derive(Debug, Clone, PartialEq)]
pub struct RunResult {
    pub name: String,
    pub samples: Vec<Observation>,
    pub events: Vec<EventRecord>,
    pub status: RunStatus,
    pub solver: SolverReport,
    /// The motor profile the run used (metrics split the run by its segments).
    pub thrust_profile: ThrustProfile,
    /// For takeoffs: the UAV at each sample (aligned with `samples`), else empty.
    pub uav: Vec<UavRow>,
    pub separation: Option<Separation>,
}

/// The UAV's outputs at one sample of a takeoff.
#[derive(Debug, Clone, PartialEq)]
pub struct UavRow {
    pub obs: UavObservation,
    pub attached: bool,
    pub mount_normal_force_n: f64,
    /// Longitudinal acceleration of the UAV's CoM (track x).
    pub ax_m_s2: f64,
}

/// A run that could not finish.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RunError {
    /// The integrator failed at `t_s` from `state` (the last finite state).
    #[error("numerical failure at t = {t_s} s: {source}; last finite state {state:?}")]
    Numerical { t_s: f64, state: Vec<f64>, source: OdeError },
    /// A support left the field model's table: the model has no field there.
    #[error(
        "support {support} left the field model at t = {t_s} s (gap {gap_m} m, lateral offset {offset_m} m; \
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
}

impl From<OdeError> for RunError {
    fn from(source: OdeError) -> Self {
        let (t_s, state) = (source.time_s().unwrap_or(0.0), source.state().unwrap_or(&[]).to_vec());
        RunError::Numerical { t_s, state, source }
    }
}

impl Simulation {
    fn ode_options(&self) -> Options<CART_STATE_LEN> {
        let s = &self.solver;
        Options::new(s.method, s.rtol, s.atol)
            .max_step(s.max_step_s)
            .tstops(self.dynamics.models.motor.profile.switch_times_s())
    }

    /// Runs the launch from its initial state to `t_end_s` or a terminal event.
    pub fn run(&self) -> Result<RunResult, RunError> {
        if let Some(tk) = &self.takeoff {
            return self.run_takeoff(tk);
        }
        let sys = &self.dynamics;
        let y0 = self.initial_state;
        let mut samples = vec![sys.observe(0.0, &y0)];
        let mut events = Vec::new();
        if let Some(kind) = self.initial_event(&y0) {
            self.check_model_range(kind, 0.0, &y0)?;
            events.push(EventRecord::new(kind.name(), 0.0, kind.detail()));
            let status = RunStatus::Failed { event: kind.name().to_owned(), t_s: 0.0 };
            return Ok(self.result(samples, events, status, Default::default(), Duration::ZERO));
        }
        let mut stepper =
            SampledStepper::new(sys, self.ode_options(), y0, self.t_end_s, self.output_rate_hz)?;
        let status = loop {
            let outcome = stepper.step()?;
            samples.extend(stepper.states().iter().map(|(t, y)| sys.observe(*t, y)));
            for hit in stepper.hits() {
                let kind = sys.event_kind(hit.index);
                events.push(EventRecord::new(kind.name(), hit.t_s, kind.detail()));
            }
            match outcome {
                StepOutcome::Internal => {}
                StepOutcome::TstopReached(t) => events.push(EventRecord::new("thrust_change", t, None)),
                StepOutcome::Finished => break RunStatus::Completed,
                StepOutcome::Terminal(hit) => {
                    let kind = sys.event_kind(hit.index);
                    self.check_model_range(kind, hit.t_s, stepper.state())?;
                    if kind.is_failure() {
                        break RunStatus::Failed { event: kind.name().to_owned(), t_s: hit.t_s };
                    }
                }
            }
        };
        let (stats, integrating) = (stepper.stats(), stepper.integrating());
        Ok(self.result(samples, events, status, stats, integrating))
    }

    fn run_takeoff(&self, tk: &Takeoff) -> Result<RunResult, RunError> {
        let run = tk.run(self.initial_state, self.t_end_s, self.ode_options(), self.output_rate_hz)?;
        let failure = run.events.iter().find(|(name, _)| {
            matches!(name.as_str(), "rail_contact" | "lift_off" | "derail" | "ground_contact")
        });
        let status = failure.map_or(RunStatus::Completed, |(event, t_s)| RunStatus::Failed {
            event: event.clone(),
            t_s: *t_s,
        });
        let events = run.events.iter().map(|(name, t)| EventRecord::new(name, *t, None)).collect();
        let (samples, uav) = run
            .samples
            .into_iter()
            .map(|s| {
                let row = UavRow {
                    obs: s.uav,
                    attached: s.attached,
                    mount_normal_force_n: s.mount_normal_force_n,
                    ax_m_s2: s.uav_ax_m_s2,
                };
                (s.cart, row)
            })
            .unzip();
        let mut result = self.result(samples, events, status, run.stats, run.integrating);
        result.uav = uav;
        result.separation = run.separation;
        Ok(result)
    }

    /// An event function already at or past zero at t = 0 (a support at the clearance, past
    /// its lateral limit, or outside the field table) is that event at once.
    fn initial_event(&self, y0: &[f64; CART_STATE_LEN]) -> Option<EventKind> {
        let mut g = vec![0.0; self.dynamics.events().len()];
        self.dynamics.event_values(0.0, y0, &mut g);
        let i = g.iter().position(|&v| v <= 0.0)?;
        Some(self.dynamics.event_kind(i))
    }

    /// Turns a `field_range` event into the error it is.
    fn check_model_range(
        &self,
        kind: EventKind,
        t_s: f64,
        y: &[f64; CART_STATE_LEN],
    ) -> Result<(), RunError> {
        let (EventKind::FieldRange { support }, Some(field)) =
            (kind, self.dynamics.models.levitation.field())
        else {
            return Ok(());
        };
        let (gap_m, offset_m) = self.dynamics.support_positions_m(y)[support];
        let (_, u_max_m, g_min_m, g_max_m) = field.table.range_m();
        Err(RunError::OutsideFieldModel {
            support: SUPPORT_NAMES[support],
            t_s,
            gap_m,
            offset_m,
            g_min_m,
            g_max_m,
            u_max_m,
        })
    }

    fn result(
        &self,
        samples: Vec<Observation>,
        events: Vec<EventRecord>,
        status: RunStatus,
        stats: maglaunch_ode::Stats,
        integrating: Duration,
    ) -> RunResult {
        let s = &self.solver;
        RunResult {
            name: self.name.clone(),
            samples,
            events,
            status,
            solver: SolverReport {
                method: s.method.name(),
                rtol: s.rtol,
                atol: s.atol,
                rhs_evals: stats.rhs_evals,
                steps_accepted: stats.steps_accepted,
                steps_rejected: stats.steps_rejected,
                wall_s: integrating.as_secs_f64(),
            },
            thrust_profile: self.dynamics.models.motor.profile.clone(),
            uav: Vec::new(),
            separation: None,
        }
    }
}
