//! Linear-motor thrust: a piecewise-constant time profile along the track (the stator's axis).
//!
//! `F_T = (T(t), 0, 0)` applied at a body point (default: on the centreline at CoM height,
//! so that thrust alone puts no pitching moment about the CoM; docs/parameters.md section 1).
//! Segments `[t_{k-1}, t_k)` carry thrust `T_k`; after the last segment the thrust is zero.
//! The segment ends are discontinuities of the RHS: the run hands them to the integrator as
//! restart times, and the profile is left-continuous there as the integrator expects
//! (`t < t_k` selects segment k).
//!
//! **Braking to a stop** (a takeoff's cart after separation): from `from_s` the motor pushes
//! against the motion, `T = -F_b clamp(v_x / v_band, -1, 1)` with `v_x` the track-x speed of
//! the reference point: the full braking force `F_b` above the speed band, falling linearly to
//! zero at standstill (a speed controller holding the stopped cart; `v_band` 0.05 m/s, a time
//! constant `m v_band / F_b` of ~7 ms for the 2.8 kg cart at 20 N).
//!
//! **Scenario section** `[motor]` ([`MotorConfig`]): `thrust_profile` (N over s), the
//! application point (m, height up), an optional `thrust_lag_s` (s), the normal attraction
//! `normal_force_n` (N) and `normal_force_per_thrust` (N/N), the ripple (1) over
//! `pole_pitch_m` (m). Validated and built here ([`Section`]).
//!
//! WARNING: a real linear motor's force depends on speed, mover position and current limits;
//! this is the paper's idealised force source (+20 N / -20 N).

use super::registry::{BuildContext, Section};
use super::thrust_lag::ThrustLag;
use super::{ForceContext, ForceModel, LoadSum};
use crate::frames::PointConfig;
use crate::problems::Problems;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// `[motor]`: the linear motor's thrust and its side effects.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MotorConfig {
    /// The commanded thrust against time: constant-thrust segments from t = 0; zero thrust
    /// after the last. The thrust acts along the track (the stator's axis, track frame x
    /// whatever the cart's attitude), positive in the launch direction. Paper Sec. 4: +20 N
    /// for 1 s, then -20 N for 1 s; Paper Sec. 5: 50 N (docs/parameters.md sections 1 and 5).
    /// In a takeoff, `uav.separation.cart_thrust_after` may cut it at the separation or brake
    /// instead; a landing leaves it empty, its tracking law driving the motor.
    #[serde(default)]
    pub thrust_profile: Vec<ThrustSegmentConfig>,
    /// Where the thrust acts (default: the reference point).
    /// A point on the cart, from its reference point; the normal force acts there too.
    /// docs/parameters.md section 1 puts it at the CoM's height, so that the thrust alone puts
    /// no pitching moment about the CoM.
    #[serde(default)]
    pub application_point: PointConfig,
    /// Time constant of a first-order lag of the applied thrust behind the commanded one
    /// (`models::thrust_lag`); absent: the thrust follows the profile at once (the paper).
    /// Required with `[landing]`, whose tracking law drives the lag.
    #[serde(default)]
    pub thrust_lag_s: Option<f64>,
    /// Constant part of the motor's normal (attraction) force on the cart.
    /// The motor's normal (attraction) force on the cart, down at the application point:
    /// a constant part and a part per newton of thrust (0: none, as in the paper).
    /// Down is along the track frame's z; a negative value pushes the cart up.
    #[serde(default)]
    pub normal_force_n: f64,
    /// Part of the motor's normal (attraction) force per newton of thrust: it adds this times
    /// the magnitude of the applied thrust to `normal_force_n` (0: none, as in the paper).
    #[serde(default)]
    pub normal_force_per_thrust: f64,
    /// Thrust ripple: the applied thrust times `1 + ripple sin(2 pi x / pole_pitch)`.
    /// A relative amplitude; x is the cart reference point's position along the track
    /// (0: none, as in the paper).
    #[serde(default)]
    pub thrust_ripple: f64,
    /// Pole pitch of the linear motor: the period of the thrust ripple along the track.
    #[serde(default = "default_pole_pitch")]
    pub pole_pitch_m: f64,
}

/// One segment of `[motor] thrust_profile`: `thrust_n` until `until_s`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ThrustSegmentConfig {
    /// Time at which the segment ends; it starts where the previous one ends (the first at
    /// t = 0), so the ends must increase strictly.
    pub until_s: f64,
    /// Thrust during the segment, along the track: positive pushes in the launch direction,
    /// negative brakes a cart moving forward.
    pub thrust_n: f64,
}

fn default_pole_pitch() -> f64 {
    0.05
}

/// Most segments a profile may have (one problem for a longer list, not one per entry).
const MAX_SEGMENTS: usize = 10_000;

impl Section for Motor {
    type Config = MotorConfig;
    const UNITS: &'static [(&'static str, &'static str)] = &[
        ("application_point.height_m", "m"),
        ("application_point.x_m", "m"),
        ("application_point.y_m", "m"),
        ("normal_force_n", "N"),
        ("normal_force_per_thrust", "1"),
        ("pole_pitch_m", "m"),
        ("thrust_lag_s", "s"),
        ("thrust_profile.*.thrust_n", "N"),
        ("thrust_profile.*.until_s", "s"),
        ("thrust_ripple", "1"),
    ];

    fn validate(m: &MotorConfig, c: &mut Problems) {
        let mut previous = 0.0;
        let checked = c.count("thrust_profile", m.thrust_profile.len(), MAX_SEGMENTS);
        for (i, s) in m.thrust_profile.iter().enumerate().take(checked) {
            c.check(
                &format!("thrust_profile[{i}].until_s"),
                s.until_s,
                s.until_s.is_finite() && s.until_s > previous,
                &format!("finite and > {previous} (segment ends strictly increasing from 0)"),
            );
            if s.until_s.is_finite() {
                previous = previous.max(s.until_s);
            }
            let path = format!("thrust_profile[{i}].thrust_n");
            c.within(&path, s.thrust_n, -1e6, 1e6, "finite and within +-1e6 N");
        }
        m.application_point.check("application_point", c);
        if let Some(tau) = m.thrust_lag_s {
            c.within("thrust_lag_s", tau, 1e-4, 10.0, "finite and in [1e-4, 10] s");
        }
        c.within("normal_force_n", m.normal_force_n, -1e4, 1e4, "finite and within +-1e4 N");
        let per_thrust = m.normal_force_per_thrust;
        c.within("normal_force_per_thrust", per_thrust, -10.0, 10.0, "finite and within +-10 N/N");
        c.within("thrust_ripple", m.thrust_ripple, 0.0, 1.0, "finite and in [0, 1]");
        c.within("pole_pitch_m", m.pole_pitch_m, 1e-3, 10.0, "finite and in [1e-3, 10] m");
    }

    /// The profile's motor, without a brake (a takeoff adds it at separation); the lag's
    /// state is placed by the model list.
    fn build(m: &MotorConfig, _ctx: &BuildContext) -> Result<Self, String> {
        let segments = m
            .thrust_profile
            .iter()
            .map(|s| ThrustSegment { until_s: s.until_s, thrust_n: s.thrust_n })
            .collect();
        Ok(Motor {
            profile: ThrustProfile { segments },
            point_b_m: m.application_point.body_m(),
            brake: None,
            lag: m.thrust_lag_s.map(|tau| ThrustLag { time_constant_s: tau, state_index: 0 }),
            normal_force_n: m.normal_force_n,
            normal_force_per_thrust: m.normal_force_per_thrust,
            thrust_ripple: m.thrust_ripple,
            pole_pitch_m: m.pole_pitch_m,
        })
    }
}

/// One constant-thrust segment, ending at `until_s`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThrustSegment {
    pub until_s: f64,
    pub thrust_n: f64,
}

/// Thrust against time: segments in increasing `until_s`, the first starting at t = 0.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ThrustProfile {
    pub segments: Vec<ThrustSegment>,
}

impl ThrustProfile {
    #[inline]
    pub fn thrust_n(&self, t_s: f64) -> f64 {
        self.segments.iter().find(|s| t_s < s.until_s).map_or(0.0, |s| s.thrust_n)
    }

    /// Times at which the thrust jumps.
    pub fn switch_times_s(&self) -> Vec<f64> {
        self.segments.iter().map(|s| s.until_s).collect()
    }

    /// The segments that act before `t_s`, the last one ending at `t_s` (the profile cut
    /// there).
    pub fn until(&self, t_s: f64) -> Vec<ThrustSegment> {
        let mut kept: Vec<ThrustSegment> =
            self.segments.iter().copied().filter(|s| s.until_s < t_s).collect();
        if let Some(cut) = self.segments.iter().find(|s| s.until_s >= t_s) {
            kept.push(ThrustSegment { until_s: t_s, thrust_n: cut.thrust_n });
        }
        kept
    }

    /// `(start, end, thrust)` of each segment.
    pub fn intervals(&self) -> Vec<(f64, f64, f64)> {
        let mut start = 0.0;
        self.segments
            .iter()
            .map(|s| {
                let iv = (start, s.until_s, s.thrust_n);
                start = s.until_s;
                iv
            })
            .collect()
    }
}

/// Braking to a stop from `from_s` on (replaces the profile from then).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Brake {
    pub from_s: f64,
    /// The braking force's size, N (> 0).
    pub thrust_n: f64,
    /// Below this speed the force falls linearly to zero.
    pub speed_band_m_s: f64,
}

impl Brake {
    /// The speed band of every brake (see the module header).
    pub const SPEED_BAND_M_S: f64 = 0.05;
}

#[derive(Debug, Clone, PartialEq)]
pub struct Motor {
    pub profile: ThrustProfile,
    /// Where the thrust acts, body axes relative to O.
    pub point_b_m: Vector3<f64>,
    pub brake: Option<Brake>,
    /// The applied thrust lags the command (`models::thrust_lag`, a state of its own).
    pub lag: Option<ThrustLag>,
    /// Normal attraction, down at the application point: `F_n = n0 + n1 |T|` (N).
    pub normal_force_n: f64,
    pub normal_force_per_thrust: f64,
    /// Thrust ripple `r` over the pole pitch `tau_p`: the thrust times `1 + r sin(2 pi x / tau_p)`.
    pub thrust_ripple: f64,
    pub pole_pitch_m: f64,
}

impl Motor {
    /// The commanded thrust at time `t_s` with the cart moving at `vx_m_s` along the track.
    #[inline]
    pub fn thrust_n(&self, t_s: f64, vx_m_s: f64) -> f64 {
        match self.brake {
            Some(b) if t_s >= b.from_s => -b.thrust_n * (vx_m_s / b.speed_band_m_s).clamp(-1.0, 1.0),
            _ => self.profile.thrust_n(t_s),
        }
    }

    /// The thrust the motor applies in the context: the command, or the lag's state, with
    /// the ripple of the mover's position over the poles.
    #[inline]
    pub fn applied_thrust_n(&self, ctx: &ForceContext) -> f64 {
        let thrust = match &self.lag {
            Some(lag) => lag.applied_n(ctx),
            None => self.thrust_n(ctx.t_s, ctx.velocity_t_m_s.x),
        };
        if self.thrust_ripple == 0.0 {
            return thrust;
        }
        let phase = 2.0 * std::f64::consts::PI * ctx.state.position_t_m.x / self.pole_pitch_m;
        thrust * (1.0 + self.thrust_ripple * phase.sin())
    }

    /// The normal attraction at the applied thrust `thrust_n`, N (down).
    #[inline]
    fn normal_n(&self, thrust_n: f64) -> f64 {
        self.normal_force_n + self.normal_force_per_thrust * thrust_n.abs()
    }
}

impl ForceModel for Motor {
    const NAME: &'static str = "motor";

    /// The lag's state, if the motor has one.
    fn state_len(&self) -> usize {
        self.lag.map_or(0, |_| ThrustLag::STATES)
    }

    fn place_states(&mut self, first: usize) {
        if let Some(lag) = &mut self.lag {
            lag.state_index = first;
        }
    }

    #[inline]
    fn state_derivative(&self, ctx: &ForceContext, d: &mut [f64]) {
        if let Some(lag) = &self.lag {
            d[lag.state_index] = lag.derivative(ctx, self.thrust_n(ctx.t_s, ctx.velocity_t_m_s.x));
        }
    }

    /// `(T, 0, 0)` at arm `r_T = R p_B`: the moment `(0, r_z T, -r_y T)`; the normal force
    /// `(0, 0, F_n)` (track z is down) at the same arm.
    #[inline(always)]
    fn accumulate(&self, ctx: &ForceContext, sum: &mut LoadSum) {
        let thrust = self.applied_thrust_n(ctx);
        let normal = self.normal_n(thrust);
        if thrust == 0.0 && normal == 0.0 {
            return;
        }
        let arm_t = ctx.rot_b_to_t * self.point_b_m;
        sum.force_t_n.x += thrust;
        sum.moment_t_n_m.y += arm_t.z * thrust;
        sum.moment_t_n_m.z -= arm_t.y * thrust;
        if normal != 0.0 {
            sum.add_track_force(Vector3::new(0.0, 0.0, normal), &arm_t);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn analytic_profile_is_left_continuous_and_zero_after() {
        let p = ThrustProfile {
            segments: vec![
                ThrustSegment { until_s: 1.0, thrust_n: 20.0 },
                ThrustSegment { until_s: 2.0, thrust_n: -20.0 },
            ],
        };
        assert_eq!(p.thrust_n(0.0), 20.0);
        assert_eq!(p.thrust_n(1.0_f64.next_down()), 20.0);
        assert_eq!(p.thrust_n(1.0), -20.0);
        assert_eq!(p.thrust_n(2.0), 0.0);
        assert_eq!(p.intervals(), vec![(0.0, 1.0, 20.0), (1.0, 2.0, -20.0)]);
        let cut = ThrustProfile { segments: p.until(1.5) };
        assert_eq!(cut.intervals(), vec![(0.0, 1.0, 20.0), (1.0, 1.5, -20.0)]);
        assert_eq!(p.until(3.0), p.segments, "a cut after the profile keeps it whole");
    }

    #[test]
    fn analytic_brake_opposes_the_motion_and_holds_at_standstill() {
        let brake = Brake { from_s: 1.0, thrust_n: 20.0, speed_band_m_s: 0.05 };
        let m = Motor {
            profile: ThrustProfile::default(),
            point_b_m: Vector3::zeros(),
            brake: Some(brake),
            lag: None,
            normal_force_n: 0.0,
            normal_force_per_thrust: 0.0,
            thrust_ripple: 0.0,
            pole_pitch_m: 0.05,
        };
        assert_eq!(m.thrust_n(0.5, 10.0), 0.0, "not yet braking");
        assert_eq!(m.thrust_n(1.0, 10.0), -20.0);
        assert_eq!(m.thrust_n(2.0, -10.0), 20.0, "pushes back a cart rolling backwards");
        assert_eq!(m.thrust_n(2.0, 0.025), -10.0, "linear inside the band");
        assert_eq!(m.thrust_n(2.0, 0.0), 0.0);
    }
}
