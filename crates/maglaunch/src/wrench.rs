//! A force and a moment about the body reference point, both in body axes (N, N m).
//!
//! Every force model that applies a force at a point goes through [`Wrench::at_point`], the one
//! place where `M = r x F` is formed (JSBSim's `FGForce`).

use nalgebra::Vector3;
use std::ops::{Add, AddAssign};

#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Wrench {
    pub force_n: Vector3<f64>,
    /// Moment about the body reference point O.
    pub moment_n_m: Vector3<f64>,
}

impl Wrench {
    pub const ZERO: Wrench =
        Wrench { force_n: Vector3::new(0.0, 0.0, 0.0), moment_n_m: Vector3::new(0.0, 0.0, 0.0) };

    /// The wrench about O of force `force_b` (body axes) applied at `point_b` (body position
    /// relative to O).
    #[inline]
    pub fn at_point(force_b: Vector3<f64>, point_b: &Vector3<f64>) -> Self {
        Self { force_n: force_b, moment_n_m: point_b.cross(&force_b) }
    }

    #[inline]
    pub fn pure_moment(moment_b: Vector3<f64>) -> Self {
        Self { force_n: Vector3::zeros(), moment_n_m: moment_b }
    }

    /// |F| (N), or NaN if any force or moment component is not finite: how large a model's
    /// load is, for tracing a numerical failure to it.
    pub fn force_norm_if_finite(&self) -> f64 {
        if self.force_n.iter().chain(self.moment_n_m.iter()).all(|v| v.is_finite()) {
            self.force_n.norm()
        } else {
            f64::NAN
        }
    }
}

impl Add for Wrench {
    // Inlined: the model sums add wrenches in every RHS evaluation (a call each otherwise).
    type Output = Wrench;
    #[inline]
    fn add(self, o: Wrench) -> Wrench {
        Wrench { force_n: self.force_n + o.force_n, moment_n_m: self.moment_n_m + o.moment_n_m }
    }
}

impl AddAssign for Wrench {
    #[inline]
    fn add_assign(&mut self, o: Wrench) {
        self.force_n += o.force_n;
        self.moment_n_m += o.moment_n_m;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn analytic_force_forward_above_origin_pitches_nose_down() {
        // A forward force 0.1 m above O (z = -0.1, z is down): M_y = z F_x - x F_z = -0.1 * 1.
        let w = Wrench::at_point(Vector3::new(1.0, 0.0, 0.0), &Vector3::new(0.0, 0.0, -0.1));
        assert!((w.moment_n_m.y + 0.1).abs() < 1e-15);
    }
}
