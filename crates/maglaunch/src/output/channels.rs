//! The time-series channels: names with units, and the row of one observation.
//!
//! Track frame, heights and vertical components positive up (`h`); position, velocity and
//! acceleration are those of the cart's reference point (geometric centre at support-bottom
//! level). Gaps and support forces in the order front-left, front-right, rear-left,
//! rear-right. `lev_force_n` is the total upward support force (levitation with damping, plus
//! any penalty contact force); `fz_*` the upward force of each support, `u_*` each support's
//! lateral offset from its rail's centre line, `fy_*` its lateral force (track y).

use crate::launch::{Observation, RunResult, UavRow};

/// Column names, in file order; the first 21 are the contract, more may follow.
pub const CART_COLUMNS: [&str; 34] = [
    "t_s",
    "cart_x_m",
    "cart_y_m",
    "cart_h_m",
    "cart_vx_m_s",
    "cart_vy_m_s",
    "cart_vh_m_s",
    "cart_ax_m_s2",
    "cart_ah_m_s2",
    "cart_roll_rad",
    "cart_pitch_rad",
    "cart_yaw_rad",
    "cart_p_rad_s",
    "cart_q_rad_s",
    "cart_r_rad_s",
    "gap_fl_m",
    "gap_fr_m",
    "gap_rl_m",
    "gap_rr_m",
    "lev_force_n",
    "thrust_n",
    "cart_ay_m_s2",
    "fz_fl_n",
    "fz_fr_n",
    "fz_rl_n",
    "fz_rr_n",
    "u_fl_m",
    "u_fr_m",
    "u_rl_m",
    "u_rr_m",
    "fy_fl_n",
    "fy_fr_n",
    "fy_rl_n",
    "fy_rr_n",
];

/// One row of [`CART_COLUMNS`].
pub fn cart_row(o: &Observation) -> [f64; CART_COLUMNS.len()] {
    let p = &o.state.position_t_m;
    let v = &o.velocity_t_m_s;
    let a = &o.acceleration_t_m_s2;
    let w = &o.state.omega_b_rad_s;
    let [g0, g1, g2, g3] = o.gaps_m;
    let [f0, f1, f2, f3] = o.support_forces_n;
    let [u0, u1, u2, u3] = o.offsets_m;
    let [l0, l1, l2, l3] = o.lateral_forces_n;
    [
        o.t_s,
        p.x,
        p.y,
        -p.z,
        v.x,
        v.y,
        -v.z,
        a.x,
        -a.z,
        o.euler.roll_rad,
        o.euler.pitch_rad,
        o.euler.yaw_rad,
        w.x,
        w.y,
        w.z,
        g0,
        g1,
        g2,
        g3,
        o.levitation_force_n(),
        o.thrust_n,
        a.y,
        f0,
        f1,
        f2,
        f3,
        u0,
        u1,
        u2,
        u3,
        l0,
        l1,
        l2,
        l3,
    ]
}

/// Takeoff columns, after [`CART_COLUMNS`] (track frame, h up; the UAV's CoM).
pub const UAV_COLUMNS: [&str; 22] = [
    "attached",
    "uav_x_m",
    "uav_y_m",
    "uav_h_m",
    "uav_vx_m_s",
    "uav_vy_m_s",
    "uav_vh_m_s",
    "uav_roll_rad",
    "uav_pitch_rad",
    "uav_yaw_rad",
    "uav_p_rad_s",
    "uav_q_rad_s",
    "uav_r_rad_s",
    "uav_airspeed_m_s",
    "uav_alpha_rad",
    "uav_beta_rad",
    "uav_lift_n",
    "uav_drag_n",
    "uav_load_factor",
    "mount_normal_force_n",
    "wind_x_m_s",
    "wind_h_m_s",
];

/// One row of [`UAV_COLUMNS`].
pub fn uav_row(r: &UavRow) -> [f64; UAV_COLUMNS.len()] {
    let o = &r.obs;
    let (p, v, w) = (&o.state.position_t_m, &o.velocity_t_m_s, &o.state.omega_b_rad_s);
    [
        f64::from(u8::from(r.attached)),
        p.x,
        p.y,
        -p.z,
        v.x,
        v.y,
        -v.z,
        o.euler.roll_rad,
        o.euler.pitch_rad,
        o.euler.yaw_rad,
        w.x,
        w.y,
        w.z,
        o.aero.airspeed_m_s,
        o.aero.alpha_rad,
        o.aero.beta_rad,
        o.aero.lift_n,
        o.aero.drag_n,
        o.load_factor,
        r.mount_normal_force_n,
        o.wind_t_m_s.x,
        -o.wind_t_m_s.z,
    ]
}

/// Column names of a run: the cart's, then the UAV's for takeoffs.
pub fn columns_of(run: &RunResult) -> Vec<&'static str> {
    let mut c = CART_COLUMNS.to_vec();
    if !run.uav.is_empty() {
        c.extend(UAV_COLUMNS);
    }
    c
}

/// Row `i` of a run, in [`columns_of`] order.
pub fn row_of(run: &RunResult, i: usize) -> Vec<f64> {
    let mut r = cart_row(&run.samples[i]).to_vec();
    if let Some(u) = run.uav.get(i) {
        r.extend(uav_row(u));
    }
    r
}
