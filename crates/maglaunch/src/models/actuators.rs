//! The UAV's control actuators: elevator, aileron and rudder servos (deflections in rad) and
//! the motor's throttle (a fraction in [0, 1]), each a first-order lag with a rate limit and
//! a range, its output a model state of the free UAV.
//!
//! ```text
//!   u_s   = clamp(u_c, lo, hi)                        the command, inside the range
//!   dd/dt = clamp((u_s - d) / tau, -rate, +rate)      lag, then rate limit
//! ```
//!
//! `u_c` is the command (the autopilot's, [`super::autopilot`]), `d` the deflection the surface
//! has, `tau` the servo's time constant (s), `rate` its slew limit (rad/s; throttle: 1/s).
//! A deflection that starts inside `[lo, hi]` stays there: the lag only moves it toward a
//! point of the range. Sign conventions are the aerodynamic model's ([`super::uav_aero`]):
//! elevator positive trailing edge down, aileron positive for a positive rolling moment
//! through `Clda`, rudder positive for a positive yawing moment through `Cndr`.
//!
//! Validity: a hobby servo (about 0.1 s per 60 deg unloaded: 10 rad/s) or an ESC's throttle
//! response; the rate limit binds for large commands. WARNING: no dead band, hysteresis,
//! quantisation or hinge-moment load (the servo's rate does not fall with airspeed); JSBSim's
//! `actuator` component has the first two.

/// One actuator's parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Actuator {
    pub time_constant_s: f64,
    /// Slew limit, rad/s (throttle: per second).
    pub rate_limit_per_s: f64,
    pub min: f64,
    pub max: f64,
}

impl Actuator {
    /// The deflection's rate at deflection `d` for the command `command`.
    #[inline]
    pub fn rate(&self, command: f64, d: f64) -> f64 {
        let target = command.clamp(self.min, self.max);
        ((target - d) / self.time_constant_s).clamp(-self.rate_limit_per_s, self.rate_limit_per_s)
    }
}

/// The four channels, in the order of their states.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Actuators {
    pub elevator: Actuator,
    pub aileron: Actuator,
    pub rudder: Actuator,
    pub throttle: Actuator,
}

/// Elevator, aileron, rudder (rad) and throttle (0-1): the actuators' outputs or commands.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Channels {
    pub elevator_rad: f64,
    pub aileron_rad: f64,
    pub rudder_rad: f64,
    pub throttle: f64,
}

impl Channels {
    /// Number of actuator states.
    pub const LEN: usize = 4;

    pub fn from_slice(s: &[f64]) -> Self {
        Self { elevator_rad: s[0], aileron_rad: s[1], rudder_rad: s[2], throttle: s[3] }
    }

    pub fn to_array(self) -> [f64; Self::LEN] {
        [self.elevator_rad, self.aileron_rad, self.rudder_rad, self.throttle]
    }
}

impl Actuators {
    /// The four deflection rates for the commands `command` at the deflections `d`.
    pub fn rates(&self, command: &Channels, d: &Channels) -> [f64; Channels::LEN] {
        [
            self.elevator.rate(command.elevator_rad, d.elevator_rad),
            self.aileron.rate(command.aileron_rad, d.aileron_rad),
            self.rudder.rate(command.rudder_rad, d.rudder_rad),
            self.throttle.rate(command.throttle, d.throttle),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SERVO: Actuator = Actuator { time_constant_s: 0.05, rate_limit_per_s: 2.0, min: -0.3, max: 0.3 };

    #[test]
    fn analytic_the_lag_moves_at_one_over_tau_inside_the_rate_limit() {
        // (0.05 - 0) / 0.05 = 1 rad/s, below the 2 rad/s limit.
        assert!((SERVO.rate(0.05, 0.0) - 1.0).abs() < 1e-15);
        assert_eq!(SERVO.rate(0.1, 0.1), 0.0, "at the command: at rest");
    }

    #[test]
    fn analytic_a_large_command_is_rate_limited_and_stops_at_the_range() {
        assert_eq!(SERVO.rate(1.0, 0.0), 2.0, "rate limited");
        assert_eq!(SERVO.rate(-1.0, 0.0), -2.0);
        // A command beyond the range drives the deflection to the range's end, not past it.
        assert_eq!(SERVO.rate(1.0, 0.3), 0.0);
        assert!(SERVO.rate(1.0, 0.29) > 0.0 && SERVO.rate(1.0, 0.29) <= 2.0);
    }
}
