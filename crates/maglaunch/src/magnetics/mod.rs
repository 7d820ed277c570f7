//! The magnetic field of the track and the superconducting support model built on it.
//!
//! Cross-section frame of a rail (2-D, the rails are infinitely long along the track's x):
//! `y` lateral (right positive, from the rail's centre line), `w` height above the top of the
//! magnets (up positive). Fields are `B = (B_y, B_w)` in tesla. Converting to the track frame
//! (z down): `B_T = (0, B_y, -B_w)`.
//!
//! - [`bars`]: the closed-form field of rectangular permanent-magnet bars (surface charges);
//! - [`field_map`]: a field map from a finite-element program (CSV grid), interpolated bicubically;
//! - [`bicubic`]: the Hermite bicubic grid both the map and the support table use;
//! - [`support_table`]: per-support averaged field quantities over (lateral offset, gap),
//!   tabulated once per geometry so the right-hand side stays cheap.

pub mod bars;
pub mod bicubic;
pub mod field_map;
pub mod support_table;

/// Field and its gradient at one point of the cross-section.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FieldSample {
    pub by_t: f64,
    pub bw_t: f64,
    pub dby_dy_t_m: f64,
    pub dby_dw_t_m: f64,
    pub dbw_dy_t_m: f64,
    pub dbw_dw_t_m: f64,
}

impl FieldSample {
    pub fn magnitude_squared_t2(&self) -> f64 {
        self.by_t * self.by_t + self.bw_t * self.bw_t
    }
}

/// Anything that gives the rail field at a point of the cross-section.
pub trait FieldSource: Send + Sync {
    /// Field at lateral `y_m` and height `w_m` above the magnets; `None` outside the source's
    /// domain (a field map's grid).
    fn sample(&self, y_m: f64, w_m: f64) -> Option<FieldSample>;

    /// The domain `(y_min, y_max, w_min, w_max)`, infinite for closed-form sources.
    fn domain_m(&self) -> (f64, f64, f64, f64) {
        (f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY)
    }
}
