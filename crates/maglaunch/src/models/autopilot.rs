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
//!   outer  altitude: e = h_c - h,         y' = h' - h_c'   theta_c  = u_s in [theta_min, theta_climb]
//!                    (none: theta_c = theta_climb, a pitch hold; h_c' = 0 but on an approach)
//!          heading:  phi_c = clamp(k_psi wrap(psi_c - psi), +-phi_max)   (none: phi_c = 0)
//!          airspeed: e = V_c - V                    throttle = t_0 + u_s in [0, 1]
//!                    (none: throttle = t_0)
//! ```
//!
//! An approach ([`Approach`]) flies a glide path to an aim point on the track's centre line
//! with the altitude loop and holds the centre line with the roll loop, steering the course:
//!
//! ```text
//!   glide path:  h_c(x) = h_aim + (x_aim - x) tan(gamma)                     up to x_f
//!   flare:       h_c(x) = h_aim + (h_f + c) e^(-(x - x_f) / L) - c           beyond
//!                x_f = x_aim - h_f / tan(gamma),  L = h_f / (tan(gamma) - s),  c = s L,
//!                s = w_td / V_a   (V_a the airspeed loop's target, as the ground speed)
//!   h_c' = (dh_c/dx) x'           (the path's slope times the ground speed along the track)
//!   theta_ff = asin(tan(gamma) x' / V) - asin(-(dh_c/dx) x' / V)   (added to the altitude
//!              loop's output: the bend of the flare in air-relative flight-path angle)
//!   localiser:   chi_c = -chi_inf (2/pi) atan(k y)      (y the offset right of the centre line)
//!                phi_c = clamp(k_chi wrap(chi_c - chi), +-phi_max),  chi = atan2(y', x')
//! ```
//!
//! `h_c` and its slope are continuous at the flare's start; the flare meets the aim height at
//! `x_td = x_f + L ln((h_f + c) / c)` with the slope `-s`, the sink rate `w_td` at the design
//! speed over the ground (the flare is a path over the track: in a headwind the UAV sinks
//! slower, in a tailwind faster, in proportion to its ground speed). The localiser is Beard and
//! McLain's straight-line guidance (Small Unmanned Aircraft, Princeton 2012, eq. 10.8) on the
//! course `chi`, the ground track's direction (ideal sensing: the velocity over the ground,
//! as a GNSS gives it): in a crosswind the UAV crabs into the wind and its track stays on the
//! line. (On the heading instead, the proportional law left a steady offset: 11 m in a 3 m/s
//! crosswind.)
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
use crate::numerics;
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
        self.output(self.kp * e + integral - self.kd * rate, e)
    }

    /// The law with `feedforward` added to the output before its limits (an approach's flare).
    #[inline]
    pub fn law_with_feedforward(&self, e: f64, rate: f64, integral: f64, feedforward: f64) -> PidOutput {
        self.output(self.kp * e + integral - self.kd * rate + feedforward, e)
    }

    /// The limits and the integral's rate for the unsaturated output `u` at the error `e`.
    #[inline]
    fn output(&self, u: f64, e: f64) -> PidOutput {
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
    /// Along the track (x) and right of its centre line (y), and the velocity over the ground
    /// along and across it.
    pub track_x_m: f64,
    pub lateral_m: f64,
    pub ground_speed_x_m_s: f64,
    pub ground_speed_y_m_s: f64,
}

/// Heading hold: roll commanded in proportion to the heading error.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeadingHold {
    pub heading_rad: f64,
    /// Roll per rad of heading error.
    pub kp: f64,
    pub max_roll_rad: f64,
}

/// The approach: a glide path and its flare down to an aim point, and the localiser that
/// holds the track's centre line (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Approach {
    /// Along the track, where the glide path meets the aim height.
    pub aim_x_m: f64,
    /// Height above the track the flare ends at.
    pub aim_height_m: f64,
    /// `tan(gamma)` of the (descending) glide path.
    pub glide_slope: f64,
    /// Height above the aim at which the flare starts (0: none, the glide path to the aim).
    pub flare_height_m: f64,
    /// The flare's length constant `L` and its asymptote `c` below the aim (m).
    flare_length_m: f64,
    flare_offset_m: f64,
    /// Localiser: `k` (1/m) and `chi_inf` (rad).
    pub intercept_per_m: f64,
    pub max_intercept_rad: f64,
    /// Roll per rad of course error, and its limit.
    pub course_kp: f64,
    pub max_roll_rad: f64,
}

/// Why an approach cannot be flown as given.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteeperFlareThanPath {
    /// The sink rate over the ground speed the flare ends at, and the glide path's slope.
    pub flare_slope: f64,
    pub glide_slope: f64,
}

impl Approach {
    /// The approach to `(aim_x_m, aim_height_m)` down a glide path of `glide_rad`, with a flare
    /// from `flare_height_m` above the aim to the sink rate `touchdown_sink_m_s` at the ground
    /// speed `design_speed_m_s`; the localiser's and course loop's settings as the fields.
    /// The flare must end shallower than the glide path.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        aim_x_m: f64,
        aim_height_m: f64,
        glide_rad: f64,
        flare_height_m: f64,
        touchdown_sink_m_s: f64,
        design_speed_m_s: f64,
        (intercept_per_m, max_intercept_rad): (f64, f64),
        (course_kp, max_roll_rad): (f64, f64),
    ) -> Result<Self, SteeperFlareThanPath> {
        let glide_slope = glide_rad.tan();
        let flare_slope = touchdown_sink_m_s / design_speed_m_s;
        let (flare_length_m, flare_offset_m) = if flare_height_m > 0.0 {
            // NaN fails too: `flare_slope < glide_slope` is false for it.
            if flare_slope.partial_cmp(&glide_slope) != Some(std::cmp::Ordering::Less) {
                return Err(SteeperFlareThanPath { flare_slope, glide_slope });
            }
            let l = flare_height_m / (glide_slope - flare_slope);
            (l, flare_slope * l)
        } else {
            (0.0, 0.0)
        };
        Ok(Self {
            aim_x_m,
            aim_height_m,
            glide_slope,
            flare_height_m,
            flare_length_m,
            flare_offset_m,
            intercept_per_m,
            max_intercept_rad,
            course_kp,
            max_roll_rad,
        })
    }

    /// Where along the track the flare starts.
    pub fn flare_x_m(&self) -> f64 {
        self.aim_x_m - self.flare_height_m / self.glide_slope
    }

    /// Where along the track the path reaches the aim height (the aim point without a flare).
    pub fn touchdown_x_m(&self) -> f64 {
        if self.flare_height_m > 0.0 {
            let (h, c) = (self.flare_height_m, self.flare_offset_m);
            self.flare_x_m() + self.flare_length_m * ((h + c) / c).ln()
        } else {
            self.aim_x_m
        }
    }

    /// The path's height above the track at `x_m` along it, and its slope `dh/dx`.
    #[inline]
    pub fn path(&self, x_m: f64) -> (f64, f64) {
        let x_f = self.flare_x_m();
        if self.flare_height_m <= 0.0 || x_m <= x_f {
            return (self.aim_height_m + (self.aim_x_m - x_m) * self.glide_slope, -self.glide_slope);
        }
        let (h, c, l) = (self.flare_height_m, self.flare_offset_m, self.flare_length_m);
        let e = crate::numerics::exp(-(x_m - x_f) / l);
        (self.aim_height_m + (h + c) * e - c, -(h + c) / l * e)
    }

    /// The pitch the path's bend asks for beyond the glide path's: the change of the
    /// air-relative flight-path angle between the glide path's climb rate and the path's,
    /// `asin(tan(gamma) v_g / V_a) - asin(-(dh/dx) v_g / V_a)` for the path's slope `slope`,
    /// the ground speed along the track `v_g` and the airspeed `V_a` (0 on the glide path).
    /// Fed forward, it spares the altitude loop a lag that otherwise sinks the UAV through the
    /// flare (`tests/approach.rs`: at the default gains 0.73 m/s at the aim height against the
    /// 0.3 m/s asked; with it, 0.30 m/s).
    #[inline]
    pub fn pitch_feedforward_rad(&self, slope: f64, ground_speed_m_s: f64, airspeed_m_s: f64) -> f64 {
        if slope == -self.glide_slope || airspeed_m_s.is_nan() || airspeed_m_s <= 0.0 {
            return 0.0;
        }
        let angle =
            |descent_slope: f64| (descent_slope * ground_speed_m_s / airspeed_m_s).clamp(-1.0, 1.0).asin();
        angle(self.glide_slope) - angle(-slope)
    }

    /// The localiser's course command for the offset `lateral_m` right of the centre line.
    #[inline]
    pub fn course_command_rad(&self, lateral_m: f64) -> f64 {
        -self.max_intercept_rad * std::f64::consts::FRAC_2_PI * (self.intercept_per_m * lateral_m).atan()
    }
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
    /// An approach: the altitude loop follows its path instead of the target height, the
    /// roll loop its localiser instead of the heading hold.
    pub approach: Option<Approach>,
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
                let out = match &self.approach {
                    Some(a) => {
                        let (h, slope) = a.path(s.track_x_m);
                        let rate = s.climb_rate_m_s - slope * s.ground_speed_x_m_s;
                        let ff = a.pitch_feedforward_rad(slope, s.ground_speed_x_m_s, s.airspeed_m_s);
                        pid.law_with_feedforward(h - s.height_m, rate, integrals[ALTITUDE], ff)
                    }
                    None => pid.law(target_m - s.height_m, s.climb_rate_m_s, integrals[ALTITUDE]),
                };
                rates[ALTITUDE] = out.integral_rate;
                (out.saturated, out.unsaturated - self.climb_pitch_rad)
            }
            None => (self.climb_pitch_rad, 1.0),
        };
        let omega = &s.omega_b_rad_s;
        let pitch = self.pitch.law(pitch_command - s.pitch_rad, omega.y, integrals[PITCH]);
        rates[PITCH] = pitch.integral_rate;
        let roll_command = match (&self.approach, &self.heading) {
            (Some(a), _) => {
                let course_rad = numerics::atan2(s.ground_speed_y_m_s, s.ground_speed_x_m_s);
                roll_toward(a.course_command_rad(s.lateral_m), course_rad, a.course_kp, a.max_roll_rad)
            }
            (None, Some(h)) => roll_toward(h.heading_rad, s.yaw_rad, h.kp, h.max_roll_rad),
            (None, None) => 0.0,
        };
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

/// The heading (or course) loop: roll in proportion to the error from the commanded
/// direction (the short way round), limited.
#[inline]
fn roll_toward(command_rad: f64, direction_rad: f64, kp: f64, max_roll_rad: f64) -> f64 {
    (kp * wrap_pi(command_rad - direction_rad)).clamp(-max_roll_rad, max_roll_rad)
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

    /// A 4 deg glide path to 0.5 m at x = 300 m, flaring from 3 m to 0.3 m/s at 18 m/s.
    fn approach() -> Approach {
        Approach::new(300.0, 0.5, 4f64.to_radians(), 3.0, 0.3, 18.0, (0.05, 0.5), (1.0, 0.35)).unwrap()
    }

    #[test]
    fn analytic_the_glide_path_and_its_flare_join_smoothly_and_end_at_the_sink_rate() {
        let a = approach();
        let (tan_g, x_f) = (4f64.to_radians().tan(), a.flare_x_m());
        assert!((x_f - (300.0 - 3.0 / tan_g)).abs() < 1e-12);
        // On the straight part: the line through the aim point.
        let (h, slope) = a.path(100.0);
        assert!((h - (0.5 + 200.0 * tan_g)).abs() < 1e-12 && slope == -tan_g);
        // At the flare's start: the same height and slope from either side.
        let (before, after) = (a.path(x_f - 1e-9), a.path(x_f + 1e-9));
        assert!(
            (before.0 - after.0).abs() < 1e-9 && (before.1 - after.1).abs() < 1e-9,
            "{before:?} {after:?}"
        );
        assert!((after.0 - 3.5).abs() < 1e-8, "the flare starts 3 m above the aim: {}", after.0);
        // It reaches the aim height beyond the aim point, at the sink rate's slope.
        let x_td = a.touchdown_x_m();
        let (h_td, slope_td) = a.path(x_td);
        assert!(x_td > 300.0 && (h_td - 0.5).abs() < 1e-12, "{x_td} {h_td}");
        assert!((slope_td + 0.3 / 18.0).abs() < 1e-12, "slope {slope_td}");
        // The slope is the height's derivative inside the flare.
        let x = 0.5 * (x_f + x_td);
        let fd = (a.path(x + 1e-4).0 - a.path(x - 1e-4).0) / 2e-4;
        assert!((fd - a.path(x).1).abs() < 1e-8);
        // Without a flare the path meets the aim height at the aim point.
        let plain =
            Approach::new(300.0, 0.5, 4f64.to_radians(), 0.0, 0.3, 18.0, (0.05, 0.5), (1.0, 0.35)).unwrap();
        assert_eq!(plain.touchdown_x_m(), 300.0);
        assert!((plain.path(300.0).0 - 0.5).abs() < 1e-12);
    }

    #[test]
    fn analytic_a_flare_steeper_than_its_glide_path_is_refused() {
        // 1.5 m/s at 18 m/s is a slope of 0.083, above tan 4 deg = 0.070.
        let e = Approach::new(300.0, 0.5, 4f64.to_radians(), 3.0, 1.5, 18.0, (0.05, 0.5), (1.0, 0.35));
        assert!(
            matches!(e, Err(SteeperFlareThanPath { flare_slope, .. }) if (flare_slope - 1.5 / 18.0).abs() < 1e-15)
        );
    }

    #[test]
    fn analytic_the_localiser_turns_back_toward_the_centre_line_and_limits_its_intercept() {
        let a = approach();
        assert!(a.course_command_rad(2.0) < 0.0, "right of the line: steer left");
        assert!(a.course_command_rad(-2.0) > 0.0);
        assert_eq!(a.course_command_rad(0.0), 0.0);
        // Small offsets: chi_inf (2 / pi) k y; far away: chi_inf.
        assert!((a.course_command_rad(0.01) + 0.5 * std::f64::consts::FRAC_2_PI * 0.05 * 0.01).abs() < 1e-9);
        assert!((a.course_command_rad(1e6) + 0.5).abs() < 1e-5);
    }

    #[test]
    fn analytic_headings_wrap_to_the_short_way_round() {
        assert!((wrap_pi(3.5 * std::f64::consts::PI) + 0.5 * std::f64::consts::PI).abs() < 1e-12);
        assert!((wrap_pi(0.1) - 0.1).abs() < 1e-15);
        assert!((wrap_pi(-0.1) + 0.1).abs() < 1e-15);
    }
}
