//! The launch simulation: the cart's equations of motion with its force models
//! ([`CartDynamics`]), the immutable run template ([`Simulation`]) and the run loop
//! ([`Simulation::run`]) that steps the integrator, samples outputs and records events.

mod dynamics;
mod events;
pub mod free_flight;
mod run;
mod sampler;
pub mod takeoff;

pub use dynamics::{CartDynamics, CartModels, Observation, CART_STATE_LEN};
pub use events::{EventKind, EventRecord};
pub use run::{RunError, RunResult, RunStatus, Simulation, SolverReport, SolverSettings, UavRow};
