//! The UAV's autopilot: the classic cascade of a small fixed-wing flight controller, inner
//! attitude loops on the control surfaces and outer loops that command them, each a PID whose
//! integral is a model state, with back-calculation anti-windup.
//!
//! ```text
//!   PID:  u = kp e + I - kd y'          e = command - measured, y' the measured rate
//!         u_s = clamp(u, lo, hi)        (lo, hi: the actuator's range, seen from the loop)
//!         dI/dt = ki e + (u_s - u) / T_t      (anti-windup; without it dI/dt = ki e)
//!
//!   inner  pitch:    e = theta_c - theta, y' = q    elevator = de_0 + sgn(Cmde) u
//!          roll:     e = phi_c - phi,     y' = p    aileron  = da_0 + sgn(Clda) u
//!          yaw damper:                              rudder   = -sgn(Cndr) k_r r
//!   outer  altitude: e = h_c - h,         y' = h'   theta_c  = u_s in [theta_min, theta_climb]
//!                    (none: theta_c = theta_climb, a pitch hold)
//!          heading:  phi_c = clamp(k_psi wrap(psi_c - psi), +-phi_max)   (none: phi_c = 0)
//!          airspeed: e = V_c - V                    throttle = t_0 + u_s in [0, 1]
//!                    (none: throttle = t_0)
//! ```
//!
//! The derivative acts on the measurement (no kick on a command step). Back-calculation
//! (Astrom and Hagglund, Advanced PID Control, ISA 2006, section 3.5) bleeds the integral
//! while the output is saturated, at the tracking time `T_t` (default `T_i = kp / ki`, their
//! rule without derivative action). The altitude loop's upper limit is the climb pitch: far
//! below the target it saturates there (mode `climb`), and it comes out of saturation to
//! capture the altitude (mode `altitude_hold`); the mode changes are the event `u - theta_climb`
//! crossing zero, so the law is continuous across them (no restart).
//!
//! Sensing is ideal: Euler angles, body rates, height above the track, climb rate and airspeed
//! of the state itself (WARNING: no sensor noise, lag or bias; no estimator). Before the
//! engagement time (release plus the inhibit delay) the commands are the trims (the surfaces
//! held as mounted) and the integrals do not run.
//!
//! Units SI: angles rad, rates rad/s, heights m, speeds m/s; gains in output units per input
//! unit (elevator rad per rad of pitch error, pitch rad per m of altitude error, throttle per
//! m/s of airspeed error).

use super::actuators::Channels;
use nalgebra::Vector3;

/// One PID loop (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pid {
    pub kp: f64,
    pub ki: f64,
    pub kd: f64,
    pub min: f64,
    pub max: f64,
    /// Back-calculation tracking time (s); `None`: no anti-windup.
    pub tracking_s: Option<f64>,
}

/// A loop's output: saturated, unsaturated, and its integral's rate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PidOutput {
    pub saturated: f64,
    pub unsaturated: f64,
    pub integral_rate: f64,
}

impl Pid {
    /// The law for the error `e`, the measured rate `rate` and the integral `integral`.
    #[inline]
    pub fn law(&self, e: f64, rate: f64, integral: f64) -> PidOutput {
        let u = self.kp * e + integral - self.kd * rate;
        let saturated = u.clamp(self.min, self.max);
        let back = self.tracking_s.map_or(0.0, |tt| (saturated - u) / tt);
        PidOutput { saturated, unsaturated: u, integral_rate: self.ki * e + back }
    }
}

/// What the autopilot senses (ideal: from the state).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Sensed {
    pub roll_rad: f64,
    pub pitch_rad: f64,
    pub yaw_rad: f64,
    /// Body rates p, q, r.
    pub omega_b_rad_s: Vector3<f64>,
    pub height_m: f64,
    pub climb_rate_m_s: f64,
    pub airspeed_m_s: f64,
}

/// Heading hold: roll commanded in proportion to the heading error.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeadingHold {
    pub heading_rad: f64,
    /// Roll per rad of heading error.
    pub kp: f64,
    pub max_roll_rad: f64,
}

/// The autopilot's loops, trims and timing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Autopilot {
    /// Delay after release before the loops engage, s.
    pub inhibit_s: f64,
    pub climb_pitch_rad: f64,
    /// Pitch loop, its output the nose-up elevator demand (rad of elevator).
    pub pitch: Pid,
    /// Roll loop, its output the right-roll aileron demand (rad).
    pub roll: Pid,
    /// Rudder rad per rad/s of yaw rate.
    pub yaw_damper: f64,
    /// Altitude hold (target height above the track, m) and its loop, output pitch command.
    pub altitude: Option<(f64, Pid)>,
    /// Airspeed hold (target m/s) and its loop, output throttle above the trim.
    pub airspeed: Option<(f64, Pid)>,
    pub heading: Option<HeadingHold>,
    /// The surfaces and throttle as mounted: the commands before engagement.
    pub trim: Channels,
    /// `sgn` of the surfaces' moment derivatives `Cmde`, `Clda`, `Cndr` (a loop's nose-up or
    /// right-roll demand times its sign is the deflection that makes that moment).
    pub signs: [f64; 3],
}

/// Integral states, in this order.
pub const INTEGRALS: usize = 4;
const PITCH: usize = 0;
const ROLL: usize = 1;
const ALTITUDE: usize = 2;
const AIRSPEED: usize = 3;

/// The autopilot's commands and its integrals' rates at one instant, and the altitude loop's
/// distance from saturation at the climb pitch (the mode event's value; 1 without the loop).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Law {
    pub commands: Channels,
    pub integral_rates: [f64; INTEGRALS],
    pub climb_margin_rad: f64,
}

impl Autopilot {
    /// The states the autopilot owns (its integrals).
    pub const STATES: usize = INTEGRALS;

    /// The law at the sensed state with the integrals `integrals`, engaged or not.
    pub fn law(&self, s: &Sensed, integrals: &[f64], engaged: bool) -> Law {
        if !engaged {
            return Law { commands: self.trim, integral_rates: [0.0; INTEGRALS], climb_margin_rad: 1.0 };
        }
        let mut rates = [0.0; INTEGRALS];
        let (pitch_command, climb_margin_rad) = match &self.altitude {
            Some((target_m, pid)) => {
                let out = pid.law(target_m - s.height_m, s.climb_rate_m_s, integrals[ALTITUDE]);
                rates[ALTITUDE] = out.integral_rate;
                (out.saturated, out.unsaturated - self.climb_pitch_rad)
            }
            None => (self.climb_pitch_rad, 1.0),
        };
        let omega = &s.omega_b_rad_s;
        let pitch = self.pitch.law(pitch_command - s.pitch_rad, omega.y, integrals[PITCH]);
        rates[PITCH] = pitch.integral_rate;
        let roll_command = self.heading.map_or(0.0, |h| {
            let error = wrap_pi(h.heading_rad - s.yaw_rad);
            (h.kp * error).clamp(-h.max_roll_rad, h.max_roll_rad)
        });
        let roll = self.roll.law(roll_command - s.roll_rad, omega.x, integrals[ROLL]);
        rates[ROLL] = roll.integral_rate;
        let throttle = match &self.airspeed {
            Some((target, pid)) => {
                let out = pid.law(target - s.airspeed_m_s, 0.0, integrals[AIRSPEED]);
                rates[AIRSPEED] = out.integral_rate;
                self.trim.throttle + out.saturated
            }
            None => self.trim.throttle,
        };
        let [se, sa, sr] = self.signs;
        let commands = Channels {
            elevator_rad: self.trim.elevator_rad + se * pitch.saturated,
            aileron_rad: self.trim.aileron_rad + sa * roll.saturated,
            rudder_rad: self.trim.rudder_rad - sr * self.yaw_damper * omega.z,
            throttle,
        };
        Law { commands, integral_rates: rates, climb_margin_rad }
    }
}

/// `a` wrapped into `[-pi, pi)`.
fn wrap_pi(a: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    (a + PI).rem_euclid(TAU) - PI
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pid(tracking_s: Option<f64>) -> Pid {
        Pid { kp: 2.0, ki: 1.0, kd: 0.5, min: -1.0, max: 1.0, tracking_s }
    }

    #[test]
    fn analytic_the_pid_law_and_its_back_calculation() {
        // Unsaturated: u = 2 * 0.1 + 0.05 - 0.5 * 0.2 = 0.15, the integral runs at ki e.
        let o = pid(Some(0.5)).law(0.1, 0.2, 0.05);
        assert!((o.unsaturated - 0.15).abs() < 1e-15 && o.saturated == o.unsaturated);
        assert!((o.integral_rate - 0.1).abs() < 1e-15);
        // Saturated: u = 2 * 1 + 0.4 = 2.4 -> 1; the integral bleeds at (1 - 2.4) / 0.5.
        let s = pid(Some(0.5)).law(1.0, 0.0, 0.4);
        assert_eq!(s.saturated, 1.0);
        assert!((s.integral_rate - (1.0 + (1.0 - 2.4) / 0.5)).abs() < 1e-12);
        // Without anti-windup it keeps integrating.
        assert_eq!(pid(None).law(1.0, 0.0, 0.4).integral_rate, 1.0);
    }

    #[test]
    fn analytic_headings_wrap_to_the_short_way_round() {
        assert!((wrap_pi(3.5 * std::f64::consts::PI) + 0.5 * std::f64::consts::PI).abs() < 1e-12);
        assert!((wrap_pi(0.1) - 0.1).abs() < 1e-15);
        assert!((wrap_pi(-0.1) + 0.1).abs() < 1e-15);
    }
}
