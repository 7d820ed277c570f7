//! The mount's pads: the contact of a landing UAV with the cart before the latch closes.
//!
//! A compliant contact (Kelvin-Voigt, cut off in tension) between the UAV and the mount, with
//! regularised Coulomb friction in the mount's plane:
//!
//! ```text
//!   d  = (p_u - p_m) . n                  compression (m): the UAV's CoM below the mount point
//!   d' = (v_u - v_m) . n                  its rate (the normal's own turning neglected)
//!   N  = max(0, k d + c d')   if d > 0,   else 0
//!   v_t = (v_u - v_m) - ((v_u - v_m) . n) n
//!   F_f = -mu N v_t / sqrt(|v_t|^2 + v_s^2)
//!   F_uav = -N n + F_f,    F_cart = -F_uav (at the contact point, the UAV's CoM put onto the mount's plane)
//! ```
//!
//! `n` is the cart's body z axis (down) in the track frame, `p_m`, `v_m` the mount point's
//! position and velocity (the UAV's CoM when mounted), `p_u`, `v_u` the UAV's CoM. The pads
//! carry the UAV as a spring of stiffness `k` (N/m) and a damper `c` (N s/m); `mu` is the
//! friction coefficient in the mount's plane; below the slip speed `v_s` (m/s) the friction falls
//! linearly to zero (the regularisation keeps the force continuous for the integrator: a
//! stuck UAV creeps at `v_s F / (mu N)`).
//!
//! Frames: track T (x along, y right, z down). Units SI. Valid for small compressions (the
//! pads' travel, millimetres) and the relative attitudes of a latch window (a few degrees).
//! WARNING: the contact acts at the UAV's CoM (no moment on the UAV: its pads are not
//! resolved); the pads' stiffness is linear and without hysteresis; there is no stiction.

use nalgebra::Vector3;

/// The pads' parameters (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MountPads {
    pub stiffness_n_m: f64,
    pub damping_n_s_m: f64,
    pub friction: f64,
    pub slip_speed_m_s: f64,
}

/// The pads' load at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PadLoad {
    /// Compression `d` (m; negative: the UAV above the pads).
    pub compression_m: f64,
    /// Its rate `d'` (m/s; positive: closing).
    pub closing_m_s: f64,
    /// The normal force `N` (N, >= 0).
    pub normal_n: f64,
    /// The friction force's size `|F_f|` (N).
    pub friction_n: f64,
    /// The force on the UAV, track frame (N); the cart takes its opposite.
    pub on_uav_t_n: Vector3<f64>,
}

impl MountPads {
    /// The load with the UAV's CoM `offset_t_m` from the mount point, moving at `relative_t_m_s`
    /// over it, the mount's normal `normal_t` (the cart's body z, track frame, unit).
    pub fn load(
        &self,
        offset_t_m: &Vector3<f64>,
        relative_t_m_s: &Vector3<f64>,
        normal_t: &Vector3<f64>,
    ) -> PadLoad {
        self.load_at(offset_t_m.dot(normal_t), relative_t_m_s, normal_t)
    }

    /// The load just after the contact begins, at the UAV's relative velocity `relative_t_m_s`:
    /// the damper's `c d'` alone (Kelvin-Voigt jumps to it; with a heavy damper it is the
    /// largest force of the impact).
    pub fn onset(&self, relative_t_m_s: &Vector3<f64>, normal_t: &Vector3<f64>) -> PadLoad {
        self.load_at(f64::MIN_POSITIVE, relative_t_m_s, normal_t)
    }

    fn load_at(&self, compression_m: f64, relative_t_m_s: &Vector3<f64>, normal_t: &Vector3<f64>) -> PadLoad {
        let closing_m_s = relative_t_m_s.dot(normal_t);
        let normal_n = if compression_m > 0.0 {
            (self.stiffness_n_m * compression_m + self.damping_n_s_m * closing_m_s).max(0.0)
        } else {
            0.0
        };
        let tangential = relative_t_m_s - normal_t * closing_m_s;
        let scale =
            self.friction * normal_n / (tangential.norm_squared() + self.slip_speed_m_s.powi(2)).sqrt();
        let friction_t = -tangential * scale;
        PadLoad {
            compression_m,
            closing_m_s,
            normal_n,
            friction_n: friction_t.norm(),
            on_uav_t_n: -normal_t * normal_n + friction_t,
        }
    }

    /// The pads' natural frequency with the mass `mass_kg` on them (rad/s; the two bodies'
    /// reduced mass for the contact's own frequency).
    pub fn natural_frequency_rad_s(&self, mass_kg: f64) -> f64 {
        (self.stiffness_n_m / mass_kg).sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pads() -> MountPads {
        MountPads { stiffness_n_m: 2e4, damping_n_s_m: 100.0, friction: 0.5, slip_speed_m_s: 0.01 }
    }

    #[test]
    fn analytic_the_pads_push_only_when_compressed_and_friction_opposes_the_slip() {
        let down = Vector3::new(0.0, 0.0, 1.0);
        // 2 mm in, closing at 0.3 m/s, sliding forward at 1 m/s.
        let l = pads().load(&Vector3::new(0.05, 0.0, 0.002), &Vector3::new(1.0, 0.0, 0.3), &down);
        assert!((l.normal_n - (2e4 * 0.002 + 100.0 * 0.3)).abs() < 1e-12);
        assert!(l.on_uav_t_n.z < 0.0, "pushes the UAV up: {l:?}");
        let expected = 0.5 * l.normal_n / (1.0f64 + 1e-4).sqrt();
        assert!((l.friction_n - expected).abs() < 1e-12 && l.on_uav_t_n.x < 0.0, "{l:?}");
        // Above the pads, or opening fast enough to pull: no force.
        assert_eq!(pads().load(&Vector3::new(0.0, 0.0, -0.001), &Vector3::zeros(), &down).normal_n, 0.0);
        let pulling = pads().load(&Vector3::new(0.0, 0.0, 0.001), &Vector3::new(0.0, 0.0, -0.5), &down);
        assert_eq!((pulling.normal_n, pulling.on_uav_t_n), (0.0, Vector3::zeros()));
        // At the onset the damper alone: c d'.
        let onset = pads().onset(&Vector3::new(0.0, 0.0, 0.3), &down);
        assert!((onset.normal_n - 100.0 * 0.3).abs() < 1e-9, "{onset:?}");
    }
}
