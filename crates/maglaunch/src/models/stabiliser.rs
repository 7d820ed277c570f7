//! Active lateral stabilisation by the linear motor: two lateral actuators (front and rear,
//! on the cart's centre line at the motor's height) push the cart sideways under a PD law on
//! their own lateral positions, which controls the cart's lateral offset and its yaw together.
//!
//! ```text
//!   y_k   = (r_T + R p_k).y                  lateral position of actuator point k (track y)
//!   F_c,k = -(k_p y_k + k_d dy_k/dt)         commanded force, clipped to +-F_max
//!   dF_k/dt = (F_c,k - F_k) / tau             the drive's bandwidth as a first-order lag
//! ```
//!
//! `F_k` (N, track y, positive to the right) acts at `p_k` (body axes, relative to O); the two
//! forces are states of their own (appended to the cart's body states, after the motor's). The
//! sum of the two is a lateral force, their difference a yaw moment `2 a F` for actuators at
//! `+-a`, so the law on `y_front` and `y_rear` is a PD on `y` and on `a psi`. `tau = 1 / (2 pi
//! f_b)` for a drive of bandwidth `f_b`.
//!
//! With `law = "lqr"` the command is instead `F_c = -K x` on the lateral state
//! `x = [y, phi, psi, y', p, r]` (track-frame lateral position and speed of O, roll, yaw, body
//! roll and yaw rates), with `K` designed at build time from the cart's own linearisation
//! (`control::lqr`), clipped the same way.
//!
//! **Scenario section** `[stabiliser]` ([`StabiliserConfig`], absent: no stabiliser, as in
//! the paper): the gains (N/m, N s/m), the force limit (N), the bandwidth (Hz), the
//! actuators' half spacing and height (m), the law and the LQR's Bryson weights (m, rad).
//! Validated and built here; the LQR gain needs the assembled cart's linearisation, so the
//! scenario's build designs it after assembly (the model is built with the PD law first).
//!
//! Validity: a linear drive within its force limit (the clip is the only nonlinearity), fed
//! with the true states (an ideal sensor: WARNING, no noise, no delay beyond the lag).

use super::registry::{BuildContext, Section};
use super::{ForceContext, ForceModel, LoadSum};
use crate::numerics;
use crate::problems::Problems;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// `[stabiliser]`: two lateral actuators at `+-half_spacing_m` along the cart's centre line
/// (at `height_m` above the support bottoms) under a PD law on their lateral positions.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct StabiliserConfig {
    /// Proportional gain, N/m of an actuator point's lateral offset.
    /// Each actuator commands `-(kp y + kd y')`, with y its own point's offset from the track's
    /// centre line (track frame y, positive right). With `law = "lqr"` the PD gains only start
    /// the design's iteration and must stabilise the cart's lateral motion.
    pub kp_n_m: f64,
    /// Derivative gain, N s/m.
    /// It multiplies the actuator point's lateral speed along the track frame's y.
    pub kd_n_s_m: f64,
    /// Force limit of each actuator, N.
    /// The command is clipped to +-this; the LQR design also weights the force by it
    /// (Bryson's rule).
    pub force_limit_n: f64,
    /// The drive's bandwidth (a first-order lag of time constant 1 / (2 pi f)), Hz.
    /// The applied force follows the clipped command through this lag.
    pub bandwidth_hz: f64,
    /// Half the distance between the two actuators, fore and aft of the cart's reference point
    /// on its centre line (x = +-this, body axes).
    #[serde(default = "default_actuator_half_spacing")]
    pub half_spacing_m: f64,
    /// Height of the two actuator points above the cart's reference point (the level of the
    /// support bottoms), positive up.
    #[serde(default = "default_actuator_height")]
    pub height_m: f64,
    /// `pd` (the gains above) or `lqr` (state feedback designed from the cart's linearisation
    /// at the start, weights by Bryson's rule; the PD gains start the design's iteration).
    #[serde(default)]
    pub law: StabiliserLaw,
    /// The LQR's acceptable lateral offset of the cart's reference point (Bryson's rule).
    /// With `lqr_roll_rad` and `lqr_yaw_rad` it gives the LQR's acceptable lateral offset, roll
    /// and yaw: each state is weighted by one over its square. Used only with `law = "lqr"`.
    #[serde(default = "default_lqr_offset")]
    pub lqr_offset_m: f64,
    /// The LQR's acceptable roll angle (Bryson's rule); used only with `law = "lqr"`.
    #[serde(default = "default_lqr_roll")]
    pub lqr_roll_rad: f64,
    /// The LQR's acceptable yaw angle (Bryson's rule); used only with `law = "lqr"`.
    #[serde(default = "default_lqr_yaw")]
    pub lqr_yaw_rad: f64,
}

/// `[stabiliser] law`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum StabiliserLaw {
    /// PD law on each actuator point's own lateral position and speed (`kp_n_m`, `kd_n_s_m`).
    #[default]
    Pd,
    /// State feedback on the cart's lateral offset, roll, yaw, lateral speed, and roll and yaw
    /// rates: an LQR designed when the scenario is built, from the cart's linearisation at the
    /// start without the stabiliser (`control::lqr`).
    Lqr,
}

fn default_lqr_offset() -> f64 {
    1e-3
}

fn default_lqr_roll() -> f64 {
    0.01
}

fn default_lqr_yaw() -> f64 {
    0.005
}

fn default_actuator_half_spacing() -> f64 {
    0.2
}

fn default_actuator_height() -> f64 {
    0.033
}

/// The section is optional: absent, the cart has no stabiliser.
impl Section for Option<LateralStabiliser> {
    type Config = Option<StabiliserConfig>;
    const UNITS: &'static [(&'static str, &'static str)] = &[
        ("bandwidth_hz", "Hz"),
        ("force_limit_n", "N"),
        ("half_spacing_m", "m"),
        ("height_m", "m"),
        ("kd_n_s_m", "N s/m"),
        ("kp_n_m", "N/m"),
        ("lqr_offset_m", "m"),
        ("lqr_roll_rad", "rad"),
        ("lqr_yaw_rad", "rad"),
    ];

    fn validate(s: &Option<StabiliserConfig>, c: &mut Problems) {
        let Some(s) = s else { return };
        c.within("kp_n_m", s.kp_n_m, 0.0, 1e6, "finite and in [0, 1e6] N/m");
        c.within("kd_n_s_m", s.kd_n_s_m, 0.0, 1e4, "finite and in [0, 1e4] N s/m");
        c.within("force_limit_n", s.force_limit_n, 1e-3, 1e4, "finite and in [1e-3, 1e4] N");
        c.within("bandwidth_hz", s.bandwidth_hz, 0.1, 1e4, "finite and in [0.1, 1e4] Hz");
        c.positive_up_to("half_spacing_m", s.half_spacing_m, 10.0, "m");
        c.within("height_m", s.height_m, -1.0, 1.0, "finite and within +-1 m");
        c.within("lqr_offset_m", s.lqr_offset_m, 1e-6, 0.1, "finite and in [1e-6, 0.1] m");
        c.within("lqr_roll_rad", s.lqr_roll_rad, 1e-6, 1.0, "finite and in [1e-6, 1] rad");
        c.within("lqr_yaw_rad", s.lqr_yaw_rad, 1e-6, 1.0, "finite and in [1e-6, 1] rad");
    }

    /// The PD stabiliser (an LQR law replaces the gains after assembly; its states are placed
    /// by the model list).
    fn build(s: &Option<StabiliserConfig>, _ctx: &BuildContext) -> Result<Self, String> {
        Ok(s.as_ref().map(|s| {
            let point = |x: f64| Vector3::new(x, 0.0, -s.height_m);
            LateralStabiliser {
                law: ControlLaw::Pd,
                points_b_m: [point(s.half_spacing_m), point(-s.half_spacing_m)],
                kp_n_m: s.kp_n_m,
                kd_n_s_m: s.kd_n_s_m,
                force_limit_n: s.force_limit_n,
                time_constant_s: 1.0 / (2.0 * std::f64::consts::PI * s.bandwidth_hz),
                state_index: 0,
            }
        }))
    }
}

/// State-feedback gains: row k is actuator k's (front, rear) on `[y, phi, psi, y', p, r]`.
pub type Gain = nalgebra::SMatrix<f64, 2, 6>;

/// How the command is formed.
#[derive(Debug, Clone, PartialEq)]
pub enum ControlLaw {
    /// PD on each actuator point's lateral position (`kp_n_m`, `kd_n_s_m`).
    Pd,
    /// State feedback `F = -K x` on `[y, phi, psi, y', p, r]` (an LQR design).
    Gain(Gain),
}

#[derive(Debug, Clone, PartialEq)]
pub struct LateralStabiliser {
    pub law: ControlLaw,
    /// Front and rear actuator points, body axes relative to O.
    pub points_b_m: [Vector3<f64>; 2],
    /// Proportional gain on an actuator point's lateral position, N/m.
    pub kp_n_m: f64,
    /// Derivative gain, N s/m.
    pub kd_n_s_m: f64,
    /// Force limit of each actuator, N.
    pub force_limit_n: f64,
    /// The drive's time constant, s.
    pub time_constant_s: f64,
    /// Index of the front actuator's state among the cart's model states (the rear's follows).
    pub state_index: usize,
}

impl LateralStabiliser {
    /// Number of states the model owns (the two applied forces).
    pub const STATES: usize = 2;

    /// The forces the actuators apply (their states), N.
    #[inline]
    pub fn applied_n(&self, ctx: &ForceContext) -> [f64; 2] {
        [ctx.model_states[self.state_index], ctx.model_states[self.state_index + 1]]
    }

    /// The commanded forces of the law, clipped to the limit.
    pub fn commanded_n(&self, ctx: &ForceContext) -> [f64; 2] {
        let clip = |f: f64| f.clamp(-self.force_limit_n, self.force_limit_n);
        match &self.law {
            ControlLaw::Pd => self.points_b_m.map(|p| {
                let y = ctx.state.position_t_m.y + (ctx.rot_b_to_t * p).y;
                let vy = ctx.point_velocity_t(&p).y;
                clip(-(self.kp_n_m * y + self.kd_n_s_m * vy))
            }),
            ControlLaw::Gain(k) => {
                let r = &ctx.rot_b_to_t;
                let x = nalgebra::SVector::<f64, 6>::from_row_slice(&[
                    ctx.state.position_t_m.y,
                    numerics::atan2(r[(2, 1)], r[(2, 2)]),
                    numerics::atan2(r[(1, 0)], r[(0, 0)]),
                    ctx.velocity_t_m_s.y,
                    ctx.state.omega_b_rad_s.x,
                    ctx.state.omega_b_rad_s.z,
                ]);
                let u = -(k * x);
                [clip(u[0]), clip(u[1])]
            }
        }
    }
}

impl ForceModel for LateralStabiliser {
    const NAME: &'static str = "lateral stabiliser";

    /// The two applied forces.
    fn state_len(&self) -> usize {
        Self::STATES
    }

    fn place_states(&mut self, first: usize) {
        self.state_index = first;
    }

    /// `dF_k/dt`, indexed as the context's model states.
    #[inline]
    fn state_derivative(&self, ctx: &ForceContext, d: &mut [f64]) {
        let (applied, commanded) = (self.applied_n(ctx), self.commanded_n(ctx));
        for k in 0..2 {
            d[self.state_index + k] = (commanded[k] - applied[k]) / self.time_constant_s;
        }
    }

    #[inline]
    fn accumulate(&self, ctx: &ForceContext, sum: &mut LoadSum) {
        let forces = self.applied_n(ctx);
        for (p, f) in self.points_b_m.iter().zip(forces) {
            sum.add_track_force(Vector3::new(0.0, f, 0.0), &(ctx.rot_b_to_t * p));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::body::{BodyState, MassProperties};
    use nalgebra::Matrix3;

    fn ctx(y_m: f64, vy_m_s: f64, states: [f64; 2]) -> ForceContext {
        let mass = MassProperties::new(1.0, Vector3::zeros(), Matrix3::identity()).unwrap();
        let mut s = [0.0; 13];
        s[3] = 1.0;
        s[1] = y_m;
        s[8] = vy_m_s;
        let mut c = ForceContext::free_body(0.0, BodyState::from_slice(&s), &mass, Vector3::zeros());
        c.model_states[..2].copy_from_slice(&states);
        c
    }

    fn stabiliser() -> LateralStabiliser {
        LateralStabiliser {
            law: ControlLaw::Pd,
            points_b_m: [Vector3::new(0.2, 0.0, 0.0), Vector3::new(-0.2, 0.0, 0.0)],
            kp_n_m: 1000.0,
            kd_n_s_m: 20.0,
            force_limit_n: 3.0,
            time_constant_s: 0.01,
            state_index: 0,
        }
    }

    #[test]
    fn analytic_the_law_pushes_back_within_its_limit_and_lags() {
        let s = stabiliser();
        // 1 mm to the right, still: -1 N at each actuator; moving right at 0.1 m/s: clipped.
        assert_eq!(s.commanded_n(&ctx(1e-3, 0.0, [0.0; 2])), [-1.0, -1.0]);
        assert_eq!(s.commanded_n(&ctx(1e-3, 0.1, [0.0; 2])), [-3.0, -3.0]);
        let mut d = [0.0; 2];
        s.state_derivative(&ctx(1e-3, 0.0, [0.5, 0.5]), &mut d);
        assert!((d[0] + 150.0).abs() < 1e-9 && (d[1] + 150.0).abs() < 1e-9, "(-1 - 0.5) / 0.01");
        // Equal forces: a pure lateral force; opposite: a pure yaw moment 2 a F.
        let w = s.wrench(&ctx(0.0, 0.0, [1.0, 1.0]));
        assert!((w.force_n.y - 2.0).abs() < 1e-12 && w.moment_n_m.norm() < 1e-12);
        let w = s.wrench(&ctx(0.0, 0.0, [1.0, -1.0]));
        assert!(w.force_n.norm() < 1e-12 && (w.moment_n_m.z - 0.4).abs() < 1e-12);
    }
}
