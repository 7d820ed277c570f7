//! Wind fields, in the track frame T (x along the track, z down): the velocity of the air
//! relative to the ground at a time and place.
//!
//! - constant wind (a headwind blows against the launch: negative `x`);
//! - the paper's half-sine gust (Eq. 9): `V = A sin(pi (t - t_s) / d)` for `t_s <= t <= t_s + d`;
//! - the discrete 1-cosine gust (MIL-F-8785C 3.7.4 / CS-25.341): `V = A/2 (1 - cos(2 pi (t - t_s) / d))`;
//! - continuous turbulence (Dryden or von Karman, MIL-F-8785C low altitude): a smooth seeded
//!   function of time, [`super::turbulence`].
//!
//! The gust and turbulence directions are along the track (x), vertical (h up) and lateral.
//! Turbulence is smooth in time; a half-sine gust has a kink at its ends (the 1-cosine gust
//! is C1 there): those instants are step stops of every phase ([`WindField::switch_times_s`]).
//! WARNING: the wind is uniform in space (the
//! same at the cart and the UAV); turbulence is a statistical model, not a measured gust.

use super::turbulence::Turbulence;
use nalgebra::Vector3;

/// A deterministic gust shape along one direction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum GustShape {
    /// The paper's Eq. 9.
    HalfSine,
    /// `A/2 (1 - cos(2 pi tau / d))`.
    OneMinusCosine,
}

/// A gust: amplitude (m/s) along `direction_t` (a unit vector in T), start and duration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gust {
    pub shape: GustShape,
    pub amplitude_m_s: f64,
    pub start_s: f64,
    pub duration_s: f64,
    pub direction_t: Vector3<f64>,
}

impl Gust {
    pub fn speed_m_s(&self, t_s: f64) -> f64 {
        let tau = t_s - self.start_s;
        if tau < 0.0 || tau > self.duration_s {
            return 0.0;
        }
        let x = tau / self.duration_s;
        match self.shape {
            GustShape::HalfSine => self.amplitude_m_s * (std::f64::consts::PI * x).sin(),
            GustShape::OneMinusCosine => 0.5 * self.amplitude_m_s * (1.0 - (std::f64::consts::TAU * x).cos()),
        }
    }
}

/// The wind of a run: a constant part, gusts and turbulence, summed.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct WindField {
    pub constant_t_m_s: Vector3<f64>,
    pub gusts: Vec<Gust>,
    pub turbulence: Option<Turbulence>,
}

impl WindField {
    pub fn calm() -> Self {
        Self::default()
    }

    /// The instants at which a gust starts or ends: its shape has a kink there (the half-sine's
    /// slope jumps, the 1-cosine's curvature), where the integrator restarts rather than steps
    /// across (and a gust shorter than a step is not stepped over unseen).
    pub fn switch_times_s(&self) -> Vec<f64> {
        self.gusts.iter().flat_map(|g| [g.start_s, g.start_s + g.duration_s]).collect()
    }

    #[inline]
    pub fn velocity_t_m_s(&self, t_s: f64) -> Vector3<f64> {
        let mut v = self.constant_t_m_s;
        for g in &self.gusts {
            v += g.direction_t * g.speed_m_s(t_s);
        }
        if let Some(turb) = &self.turbulence {
            v += turb.at(t_s);
        }
        v
    }
}

/// A gust axis name as a track-frame unit vector (`h` is up, so -z).
pub fn gust_direction_t(axis: &str) -> Option<Vector3<f64>> {
    match axis {
        "x" => Some(Vector3::x()),
        "y" => Some(Vector3::y()),
        "h" => Some(-Vector3::z()),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn analytic_paper_gust_is_eq_9() {
        let g = Gust {
            shape: GustShape::HalfSine,
            amplitude_m_s: 5.0,
            start_s: 2.3,
            duration_s: 1.0,
            direction_t: Vector3::x(),
        };
        assert_eq!(g.speed_m_s(2.2), 0.0);
        assert!((g.speed_m_s(2.8) - 5.0).abs() < 1e-12);
        assert!(g.speed_m_s(3.31).abs() < 1e-12);
        let c = Gust { shape: GustShape::OneMinusCosine, ..g };
        assert!((c.speed_m_s(2.8) - 5.0).abs() < 1e-12 && c.speed_m_s(2.3).abs() < 1e-12);
    }
}
