//! First-order lag of the linear motor's thrust: a model with a state of its own.
//!
//! ```text
//!   dT_a/dt = (T_c(t, v) - T_a) / tau,     T_a(0) = 0
//! ```
//!
//! `T_c` is the thrust the motor is commanded (the profile, or the brake law after a
//! takeoff's separation, `models::motor`), `T_a` the thrust it applies, `tau` the time constant
//! (s; the current loop and the stator's inductance). Units N. The state is appended to the
//! cart's 13 body states (`launch::dynamics` gives each stateful model its offset); the motor
//! applies `T_a` instead of `T_c` when the lag is on (`motor.thrust_lag_s`).
//!
//! Validity: a linear first-order response; a real drive also saturates its rate of current
//! rise and its voltage at speed (WARNING: not modelled). With the lag, a step of the profile
//! reaches 63 % after `tau` and 99 % after `4.6 tau`, and the profile's switch times stay
//! restarts of the integrator (the derivative of `T_a` jumps there, `T_a` does not).

use super::ForceContext;

/// The lag's parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThrustLag {
    pub time_constant_s: f64,
    /// Index of the lag's state among the cart's own model states.
    pub state_index: usize,
}

impl ThrustLag {
    /// Number of states the model owns.
    pub const STATES: usize = 1;

    /// The applied thrust: the model's state in the context.
    #[inline]
    pub fn applied_n(&self, ctx: &ForceContext) -> f64 {
        ctx.model_states[self.state_index]
    }

    /// `dT_a/dt` for the commanded thrust `commanded_n`.
    #[inline]
    pub fn derivative(&self, ctx: &ForceContext, commanded_n: f64) -> f64 {
        (commanded_n - self.applied_n(ctx)) / self.time_constant_s
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::body::{BodyState, MassProperties};
    use nalgebra::{Matrix3, Vector3};

    #[test]
    fn analytic_derivative_drives_the_state_to_the_command_at_rate_one_over_tau() {
        let lag = ThrustLag { time_constant_s: 0.05, state_index: 0 };
        let mass = MassProperties::new(1.0, Vector3::zeros(), Matrix3::identity()).unwrap();
        let mut y = [0.0; 13];
        y[3] = 1.0;
        let mut ctx = ForceContext::free_body(0.0, BodyState::from_slice(&y), &mass, Vector3::zeros());
        ctx.model_states[0] = 5.0;
        assert_eq!(lag.applied_n(&ctx), 5.0);
        assert!((lag.derivative(&ctx, 20.0) - 300.0).abs() < 1e-12, "(20 - 5) / 0.05");
        assert_eq!(lag.derivative(&ctx, 5.0), 0.0, "at the command: at rest");
    }
}
