//! The launch simulation: the phases of a run and the one loop that drives them.
//!
//! `dynamics` (the cart's equations of motion with its force models, the cart phase and the
//! attached assembly), `takeoff` (the UAV on the cart: attached and separated phases),
//! `free_flight` (the UAV alone), `events` (the typed events and what they mean), `phase`
//! (the phase trait and the run loop), `run` ([`Simulation`], its [`Plan`], [`RunResult`]),
//! `sampler` (fixed-rate output from dense output).

mod dynamics;
mod events;
pub mod free_flight;
mod phase;
mod run;
mod sampler;
pub mod takeoff;

pub use dynamics::{BuiltCartModels, CartDynamics, CartModels, ModelSections, Observation, CART_STATE_LEN};
pub use events::{Event, EventRecord, Meaning, SeparationReason};
pub use phase::{PhaseKind, PhaseRecord, RowBuffers};
pub use run::{
    latest_step_t_s, status_of, track_progress, Plan, RunError, RunResult, RunStatus, Simulation,
    SolverReport, SolverSettings, UavRow,
};
pub use sampler::RowInterpolation;
