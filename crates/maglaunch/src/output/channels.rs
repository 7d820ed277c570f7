//! The channel table: every time-series output of a run as (name with unit, unit, extractor).
//! The CSV and Parquet exporters, the plots and the Python package read this one list, so a
//! new output is one line here and no two writers can disagree.
//!
//! Track frame, heights and vertical components positive up (`h`). Cart channels: position,
//! velocity and acceleration of the cart's reference point (geometric centre at
//! support-bottom level); gaps and support forces in the order front-left, front-right,
//! rear-left, rear-right; `lev_force_n` the total upward support force (levitation with
//! damping, plus any penalty contact force); `fz_*` the upward force of each support, `u_*`
//! each support's lateral offset from its rail's centre line, `fy_*` its lateral force (track
//! y). UAV channels: the UAV's CoM, attitude, rates and aerodynamic state; `attached` is 1
//! while it rides the cart. A landing's: the UAV's offset (`rel_along_m`, `rel_across_m`,
//! `rel_h_m`) and velocity against the mount point, the pads' friction and the mount's force
//! along and across the track (the pads', then the pusher's and the side load); the mount's normal force is the pads'
//! before the capture, the cradle's after it.
//!
//! A channel is defined where its body has a row: cart channels for the cart, attached and
//! separated phases (a cart run, a takeoff until the cart's phase ends), UAV channels for a
//! takeoff and a free flight. A run's channels are `t_s`, then the cart's if it has cart rows,
//! then the UAV's if it has UAV rows.

use crate::launch::{Observation, RunResult, UavRow};

/// Where a channel's value comes from.
#[derive(Clone, Copy)]
pub enum Source {
    /// The row's time.
    Time,
    Cart(fn(&Observation) -> f64),
    Uav(fn(&UavRow) -> f64),
}

/// One output channel.
#[derive(Clone, Copy)]
pub struct Channel {
    /// Column name, with its unit (`cart_h_m`).
    pub name: &'static str,
    /// The unit alone (`1` for a pure number).
    pub unit: &'static str,
    pub source: Source,
}

impl std::fmt::Debug for Channel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} [{}]", self.name, self.unit)
    }
}

impl Channel {
    /// The value at row `i` of `run`; `None` where the channel's body has no row.
    #[inline]
    pub fn value(&self, run: &RunResult, i: usize) -> Option<f64> {
        match self.source {
            Source::Time => (i < run.len()).then(|| run.t_s(i)),
            Source::Cart(f) => run.cart.get(i).map(f),
            Source::Uav(f) => run.uav.get(i).map(f),
        }
    }

    /// Appends the channel's value at every row of `run` to `out`: [`value`](Self::value)
    /// row by row, NaN where the channel's body has no row, without its per-row dispatch
    /// (a body's rows are a prefix of the run's).
    pub fn extend_column(&self, run: &RunResult, out: &mut Vec<f64>) {
        let (start, n) = (out.len(), run.len());
        match self.source {
            Source::Time => out.extend((0..n).map(|i| run.t_s(i))),
            Source::Cart(f) => out.extend(run.cart.iter().map(f)),
            Source::Uav(f) => out.extend(run.uav.iter().map(f)),
        }
        out.resize(start + n, f64::NAN);
    }
}

macro_rules! channels {
    ($kind:ident: $($name:literal $unit:literal $f:expr;)*) => {
        &[$(Channel { name: $name, unit: $unit, source: Source::$kind($f) },)*]
    };
}

/// The time channel, first in every run.
pub const TIME: Channel = Channel { name: "t_s", unit: "s", source: Source::Time };

/// The cart's channels, in file order (the first 20 after `t_s` are the original contract).
pub const CART_CHANNELS: &[Channel] = channels![Cart:
    "cart_x_m" "m" |o| o.state.position_t_m.x;
    "cart_y_m" "m" |o| o.state.position_t_m.y;
    "cart_h_m" "m" |o| -o.state.position_t_m.z;
    "cart_vx_m_s" "m/s" |o| o.velocity_t_m_s.x;
    "cart_vy_m_s" "m/s" |o| o.velocity_t_m_s.y;
    "cart_vh_m_s" "m/s" |o| -o.velocity_t_m_s.z;
    "cart_ax_m_s2" "m/s^2" |o| o.acceleration_t_m_s2.x;
    "cart_ah_m_s2" "m/s^2" |o| -o.acceleration_t_m_s2.z;
    "cart_roll_rad" "rad" |o| o.euler.roll_rad;
    "cart_pitch_rad" "rad" |o| o.euler.pitch_rad;
    "cart_yaw_rad" "rad" |o| o.euler.yaw_rad;
    "cart_p_rad_s" "rad/s" |o| o.state.omega_b_rad_s.x;
    "cart_q_rad_s" "rad/s" |o| o.state.omega_b_rad_s.y;
    "cart_r_rad_s" "rad/s" |o| o.state.omega_b_rad_s.z;
    "gap_fl_m" "m" |o| o.gaps_m[0];
    "gap_fr_m" "m" |o| o.gaps_m[1];
    "gap_rl_m" "m" |o| o.gaps_m[2];
    "gap_rr_m" "m" |o| o.gaps_m[3];
    "lev_force_n" "N" |o| o.levitation_force_n();
    "thrust_n" "N" |o| o.thrust_n;
    "cart_ay_m_s2" "m/s^2" |o| o.acceleration_t_m_s2.y;
    "fz_fl_n" "N" |o| o.support_forces_n[0];
    "fz_fr_n" "N" |o| o.support_forces_n[1];
    "fz_rl_n" "N" |o| o.support_forces_n[2];
    "fz_rr_n" "N" |o| o.support_forces_n[3];
    "u_fl_m" "m" |o| o.offsets_m[0];
    "u_fr_m" "m" |o| o.offsets_m[1];
    "u_rl_m" "m" |o| o.offsets_m[2];
    "u_rr_m" "m" |o| o.offsets_m[3];
    "fy_fl_n" "N" |o| o.lateral_forces_n[0];
    "fy_fr_n" "N" |o| o.lateral_forces_n[1];
    "fy_rl_n" "N" |o| o.lateral_forces_n[2];
    "fy_rr_n" "N" |o| o.lateral_forces_n[3];
];

/// The lateral stabiliser's actuator forces (track y), for carts that have one.
pub const STABILISER_CHANNELS: &[Channel] = channels![Cart:
    "stab_fy_front_n" "N" |o| o.stabiliser_n.map_or(f64::NAN, |f| f[0]);
    "stab_fy_rear_n" "N" |o| o.stabiliser_n.map_or(f64::NAN, |f| f[1]);
];

/// The UAV's channels, in file order (track frame, h up; the UAV's CoM).
pub const UAV_CHANNELS: &[Channel] = channels![Uav:
    "attached" "1" |r| f64::from(u8::from(r.attached));
    "uav_x_m" "m" |r| r.obs.state.position_t_m.x;
    "uav_y_m" "m" |r| r.obs.state.position_t_m.y;
    "uav_h_m" "m" |r| -r.obs.state.position_t_m.z;
    "uav_vx_m_s" "m/s" |r| r.obs.velocity_t_m_s.x;
    "uav_vy_m_s" "m/s" |r| r.obs.velocity_t_m_s.y;
    "uav_vh_m_s" "m/s" |r| -r.obs.velocity_t_m_s.z;
    "uav_roll_rad" "rad" |r| r.obs.euler.roll_rad;
    "uav_pitch_rad" "rad" |r| r.obs.euler.pitch_rad;
    "uav_yaw_rad" "rad" |r| r.obs.euler.yaw_rad;
    "uav_p_rad_s" "rad/s" |r| r.obs.state.omega_b_rad_s.x;
    "uav_q_rad_s" "rad/s" |r| r.obs.state.omega_b_rad_s.y;
    "uav_r_rad_s" "rad/s" |r| r.obs.state.omega_b_rad_s.z;
    "uav_airspeed_m_s" "m/s" |r| r.obs.aero.airspeed_m_s;
    "uav_alpha_rad" "rad" |r| r.obs.aero.alpha_rad;
    "uav_beta_rad" "rad" |r| r.obs.aero.beta_rad;
    "uav_lift_n" "N" |r| r.obs.aero.lift_n;
    "uav_drag_n" "N" |r| r.obs.aero.drag_n;
    "uav_load_factor" "1" |r| r.obs.load_factor;
    "mount_normal_force_n" "N" |r| r.mount_normal_force_n;
    "uav_ax_m_s2" "m/s^2" |r| r.ax_m_s2;
    "wind_x_m_s" "m/s" |r| r.obs.wind_t_m_s.x;
    "wind_h_m_s" "m/s" |r| -r.obs.wind_t_m_s.z;
];

/// A controlled or powered UAV's actuators and thrust (as held while mounted, then as flown).
pub const CONTROL_CHANNELS: &[Channel] = channels![Uav:
    "uav_elevator_rad" "rad" |r| r.obs.controls.as_ref().map_or(f64::NAN, |c| c.channels.elevator_rad);
    "uav_aileron_rad" "rad" |r| r.obs.controls.as_ref().map_or(f64::NAN, |c| c.channels.aileron_rad);
    "uav_rudder_rad" "rad" |r| r.obs.controls.as_ref().map_or(f64::NAN, |c| c.channels.rudder_rad);
    "uav_throttle" "1" |r| r.obs.controls.as_ref().map_or(f64::NAN, |c| c.channels.throttle);
    "uav_thrust_n" "N" |r| r.obs.controls.as_ref().map_or(f64::NAN, |c| c.thrust_n);
];

/// A landing's UAV against the mount point (track frame, h up), and the pads' friction.
pub const LANDING_CHANNELS: &[Channel] = channels![Uav:
    "rel_along_m" "m" |r| r.relative.as_ref().map_or(f64::NAN, |m| m.offset_t_m.x);
    "rel_across_m" "m" |r| r.relative.as_ref().map_or(f64::NAN, |m| m.offset_t_m.y);
    "rel_h_m" "m" |r| r.relative.as_ref().map_or(f64::NAN, |m| -m.offset_t_m.z);
    "rel_vx_m_s" "m/s" |r| r.relative.as_ref().map_or(f64::NAN, |m| m.velocity_t_m_s.x);
    "rel_vy_m_s" "m/s" |r| r.relative.as_ref().map_or(f64::NAN, |m| m.velocity_t_m_s.y);
    "rel_vh_m_s" "m/s" |r| r.relative.as_ref().map_or(f64::NAN, |m| -m.velocity_t_m_s.z);
    "pad_friction_n" "N" |r| r.relative.as_ref().map_or(f64::NAN, |m| m.pad_friction_n);
    "mount_along_force_n" "N" |r| r.relative.as_ref().map_or(f64::NAN, |m| m.force_t_n.x);
    "mount_across_force_n" "N" |r| r.relative.as_ref().map_or(f64::NAN, |m| m.force_t_n.y);
];

/// The channels of `run`, in file order.
pub fn channels_of(run: &RunResult) -> Vec<&'static Channel> {
    let mut c = vec![&TIME];
    if !run.cart.is_empty() {
        c.extend(CART_CHANNELS);
    }
    if run.cart.first().is_some_and(|o| o.stabiliser_n.is_some()) {
        c.extend(STABILISER_CHANNELS);
    }
    if !run.uav.is_empty() {
        c.extend(UAV_CHANNELS);
    }
    if run.uav.first().is_some_and(|r| r.obs.controls.is_some()) {
        c.extend(CONTROL_CHANNELS);
    }
    if run.uav.first().is_some_and(|r| r.relative.is_some()) {
        c.extend(LANDING_CHANNELS);
    }
    c
}

/// Looks a channel up by name.
pub fn channel(name: &str) -> Option<&'static Channel> {
    std::iter::once(&TIME)
        .chain(CART_CHANNELS)
        .chain(STABILISER_CHANNELS)
        .chain(UAV_CHANNELS)
        .chain(CONTROL_CHANNELS)
        .chain(LANDING_CHANNELS)
        .find(|c| c.name == name)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn regress_channel_names_are_unique_and_carry_their_unit() {
        let all: Vec<&Channel> = std::iter::once(&TIME)
            .chain(CART_CHANNELS)
            .chain(STABILISER_CHANNELS)
            .chain(UAV_CHANNELS)
            .chain(CONTROL_CHANNELS)
            .chain(LANDING_CHANNELS)
            .collect();
        let mut names: Vec<&str> = all.iter().map(|c| c.name).collect();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), all.len(), "duplicate channel names");
        for c in all {
            let suffix = match c.unit {
                "m" => "_m",
                "m/s" => "_m_s",
                "m/s^2" => "_m_s2",
                "rad" => "_rad",
                "rad/s" => "_rad_s",
                "N" => "_n",
                "s" => "_s",
                _ => "",
            };
            assert!(c.name.ends_with(suffix), "{} does not end in its unit {}", c.name, c.unit);
        }
    }
}
