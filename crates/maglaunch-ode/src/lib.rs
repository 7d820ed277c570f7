//! `maglaunch-ode`: adaptive explicit Runge-Kutta integration with dense output and events.
//!
//! No physics lives here. A problem implements [`OdeSystem`] (a right-hand side on a
//! fixed-size state `[f64; N]`, optionally event functions); an [`Integrator`] advances it one
//! accepted step at a time and reports why it stopped ([`StepOutcome`]); [`solve`] is the
//! simple driver for tests and one-shot use.
//!
//! Methods: Dormand-Prince 5(4) with Shampine's 4th-order dense output, and Hairer's DOP853
//! (8th order, 7th-order dense output). Both control the error per component with `rtol` and
//! `atol`, cap the step, restart at known discontinuity times and locate events by Brent's
//! method on the dense output.

mod dense;
mod error;
mod graze;
mod integrator;
mod options;
mod roots;
mod solve;
mod system;
pub mod tableau;

pub use error::OdeError;
pub use integrator::{EventHit, Integrator, Stats, StepOutcome};
pub use options::{Method, Options, Tolerances};
pub use solve::{solve, Solution};
pub use system::{Direction, EventSpec, OdeSystem};
