//! Reference problems with known solutions, shared by the integrator tests.
#![allow(dead_code)]

use maglaunch_ode::{Direction, EventSpec, OdeSystem};

/// y' = a y cos t, y(0) = 1: y = exp(a sin t). Smooth, non-autonomous, not polynomial;
/// `a` scales the derivatives so that truncation error dominates round-off at usable steps.
pub struct ExpSin(pub f64);
impl OdeSystem<1> for ExpSin {
    fn rhs(&self, t: f64, y: &[f64; 1], d: &mut [f64; 1]) {
        d[0] = self.0 * y[0] * t.cos();
    }
}
impl ExpSin {
    pub fn exact(&self, t: f64) -> f64 {
        (self.0 * t.sin()).exp()
    }
}

/// Harmonic oscillator x'' = -w^2 x; with events at x = 0 in a chosen direction.
pub struct Oscillator {
    pub omega: f64,
    pub events: Vec<EventSpec>,
}
impl OdeSystem<2> for Oscillator {
    fn rhs(&self, _t: f64, y: &[f64; 2], d: &mut [f64; 2]) {
        d[0] = y[1];
        d[1] = -self.omega * self.omega * y[0];
    }
    fn events(&self) -> &[EventSpec] {
        &self.events
    }
    fn event_values(&self, _t: f64, y: &[f64; 2], out: &mut [f64]) {
        out.iter_mut().for_each(|g| *g = y[0]);
    }
}

/// A ball falling from rest at `h0` under `g`: a terminal event at impact, t = sqrt(2 h0 / g).
pub struct FallingBall {
    pub g: f64,
    pub events: [EventSpec; 1],
}
impl FallingBall {
    pub fn new(g: f64) -> Self {
        Self { g, events: [EventSpec { direction: Direction::Falling, terminal: true }] }
    }
}
impl OdeSystem<2> for FallingBall {
    fn rhs(&self, _t: f64, y: &[f64; 2], d: &mut [f64; 2]) {
        d[0] = y[1];
        d[1] = -self.g;
    }
    fn events(&self) -> &[EventSpec] {
        &self.events
    }
    fn event_values(&self, _t: f64, y: &[f64; 2], out: &mut [f64]) {
        out[0] = y[0];
    }
}

/// y' = +1 for t < 1, -1 after: y = t, then 2 - t. `calls_past_jump` is not counted: the test
/// checks the left-limit rule by the exact answer.
pub struct Switch;
impl OdeSystem<1> for Switch {
    fn rhs(&self, t: f64, _y: &[f64; 1], d: &mut [f64; 1]) {
        d[0] = if t < 1.0 { 1.0 } else { -1.0 };
    }
}

/// Van der Pol, mu = 2 (the SciPy cross-check problem).
pub struct VanDerPol {
    pub mu: f64,
}
impl OdeSystem<2> for VanDerPol {
    fn rhs(&self, _t: f64, y: &[f64; 2], d: &mut [f64; 2]) {
        d[0] = y[1];
        d[1] = self.mu * (1.0 - y[0] * y[0]) * y[1] - y[0];
    }
}
