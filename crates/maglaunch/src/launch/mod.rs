//! The launch simulation: the phases of a run and the one loop that drives them.
//!
//! Read bottom-up (no file imports one above it, no two import each other; `tests/layers.rs`):
//! `rows` (what a run records: [`Observation`], [`UavRow`], [`RowBuffers`]), `error`
//! ([`RunError`]), `progress` ([`StepProgress`], the caller's observer), `events` (the typed
//! events and what they mean), `sampler` (fixed-rate output from dense output); `phase` (the
//! phase trait and the one run loop); `dynamics` (the cart's equations of motion with its
//! model list, the cart phase), `free_flight` (the UAV alone), `takeoff` (the UAV on the cart:
//! attached and separated phases), `landing` (the UAV's approach to the cart tracking it);
//! `run` ([`Simulation`], its [`Plan`], [`RunResult`]);
//! `metrics` (one run's metrics, for the summary and the batch alike).

pub mod assembly;
mod dynamics;
mod error;
mod events;
pub mod free_flight;
pub mod landing;
pub mod metrics;
mod phase;
mod progress;
mod rows;
mod run;
mod sampler;
pub mod takeoff;
pub mod touchdown;

pub use assembly::Assembly;
pub use dynamics::{BuiltCartModels, CartDynamics, CartModels, ModelSections, CART_STATE_LEN};
pub use error::RunError;
pub use events::{Event, EventRecord, Meaning, SeparationReason};
pub use phase::{PhaseKind, PhaseRecord, PhaseWork, SolverSettings, ROUGH_RATIO};
pub use progress::StepProgress;
pub use rows::{MountRelative, Observation, RowBuffers, UavObservation, UavRow};
pub use run::{status_of, Plan, RunResult, RunStatus, Simulation, SolverReport};
pub use sampler::RowInterpolation;
