//! Linear-motor thrust: a piecewise-constant time profile along the track (the stator's axis).
//!
//! `F_T = (T(t), 0, 0)` applied at a body point (default: on the centreline at CoM height,
//! so that thrust alone puts no pitching moment about the CoM; parameters.md section 1).
//! Segments `[t_{k-1}, t_k)` carry thrust `T_k`; after the last segment the thrust is zero.
//! The segment ends are discontinuities of the RHS: the run hands them to the integrator as
//! restart times, and the profile is left-continuous there as the integrator expects
//! (`t < t_k` selects segment k).
//!
//! WARNING: a real linear motor's force depends on speed, mover position and current limits;
//! this is the paper's idealised force source (+20 N / -20 N).

use super::{ForceContext, ForceModel};
use crate::wrench::Wrench;
use nalgebra::Vector3;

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

#[derive(Debug, Clone, PartialEq)]
pub struct Motor {
    pub profile: ThrustProfile,
    /// Where the thrust acts, body axes relative to O.
    pub point_b_m: Vector3<f64>,
}

impl ForceModel for Motor {
    fn wrench(&self, ctx: &ForceContext) -> Wrench {
        let thrust = self.profile.thrust_n(ctx.t_s);
        if thrust == 0.0 {
            return Wrench::ZERO;
        }
        ctx.track_force_at(Vector3::new(thrust, 0.0, 0.0), &self.point_b_m)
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
    }
}
