//! Superconducting levitation of each support, closed-form vertical law (paper section 3,
//! docs/parameters.md section 2).
//!
//! Per support (four YBCO bulks), with `g` the gap between support bottom and rail top:
//!
//! ```text
//!   zero-field cooled (Meissner only):  F(g) = F0 exp(-g / lambda)
//!   field cooled (frozen image):        F(g) = F0 [exp(-g / lambda) - exp(-(g + z0) / (2 lambda))]
//!   damping:                            F_d  = -c dg/dt
//! ```
//!
//! `F0 = 28.42 N`, `lambda = 3.131 mm` fit the paper's 5.4 N at 5.2 mm and weight/4 at the
//! 6.6 mm equilibrium. The frozen-image law (Kordyuk 1998) combines Meissner repulsion
//! (~B^2) with the pinning attraction `F_P = -m dB/dz` (~B) of a single-harmonic track field;
//! `z0` is the image distance set by the cooling height `d_FC` (`z0 = d_FC + image offset`;
//! offset 2.2 mm fits the measured FC curve at d_FC = 3 mm, 0 is an ideal hard superconductor).
//!
//! The force acts along the track frame's vertical (up), at the support-bottom point; the
//! rails are horizontal. `c` per support is `zeta sqrt(k_eq m)`: for four equal supports this
//! gives the heave mode the damping ratio `zeta`, with `k_eq` the law's stiffness at the gap
//! that carries a quarter of the cart's weight.
//!
//! Validity: gaps from about 1 to 20 mm (the measured range of Fig. 4); small tilts (the force
//! stays vertical, with no lateral component: lateral forces come with the field model).
//!
//! WARNING: the law is a two-parameter fit through two paper points, not the measured curve;
//! hysteresis of real HTS levitation (different loading and unloading branches) is absent.

use super::{ForceContext, SUPPORT_COUNT};
use crate::numerics::{exp, exp_lanes};

/// The vertical force-gap law of one support.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LevitationLaw {
    /// Meissner force at zero gap, N.
    pub f0_n: f64,
    /// Decay length of the Meissner force, m.
    pub decay_length_m: f64,
    /// Frozen-image distance; `None` for zero-field cooling.
    pub image_distance_m: Option<f64>,
}

impl LevitationLaw {
    /// Upward force at gap `g` (N): positive repels.
    #[inline]
    pub fn force_n(&self, gap_m: f64) -> f64 {
        let lam = self.decay_length_m;
        let meissner = exp(-gap_m / lam);
        let pinning = self.image_distance_m.map_or(0.0, |z0| exp(-(gap_m + z0) / (2.0 * lam)));
        self.f0_n * (meissner - pinning)
    }

    /// [`force_n`](Self::force_n) at the four supports' gaps, the same values to the bit
    /// (their exponentials computed side by side, [`exp_lanes`]).
    #[inline(always)]
    pub fn forces_n(&self, gaps_m: [f64; SUPPORT_COUNT]) -> [f64; SUPPORT_COUNT] {
        // Plain loops: `array::map` and `from_fn` cost iterator code in the library's build.
        let lam = self.decay_length_m;
        let mut arg = [0.0; SUPPORT_COUNT];
        for (a, g) in arg.iter_mut().zip(&gaps_m) {
            *a = -g / lam;
        }
        let mut force = exp_lanes(arg);
        if let Some(z0) = self.image_distance_m {
            for (a, g) in arg.iter_mut().zip(&gaps_m) {
                *a = -(g + z0) / (2.0 * lam);
            }
            for (f, p) in force.iter_mut().zip(exp_lanes(arg)) {
                *f -= p;
            }
        }
        for f in force.iter_mut() {
            *f *= self.f0_n;
        }
        force
    }

    /// Stiffness `-dF/dg`, N/m (positive where the force restores).
    pub fn stiffness_n_m(&self, gap_m: f64) -> f64 {
        let lam = self.decay_length_m;
        let meissner = exp(-gap_m / lam) / lam;
        let pinning = self.image_distance_m.map_or(0.0, |z0| exp(-(gap_m + z0) / (2.0 * lam)) / (2.0 * lam));
        self.f0_n * (meissner - pinning)
    }

    /// The gap at which the support carries `load_n`, on the repulsive branch, by bisection
    /// over `[0, 0.1 m]`; `None` if the law cannot carry that load there.
    pub fn equilibrium_gap_m(&self, load_n: f64) -> Option<f64> {
        let (mut lo, mut hi) = (0.0_f64, 0.1_f64);
        if self.force_n(lo) < load_n || self.force_n(hi) > load_n {
            return None;
        }
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if self.force_n(mid) > load_n {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Some(0.5 * (lo + hi))
    }
}

/// Levitation of the four supports: the law plus linear damping.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Levitation {
    pub law: LevitationLaw,
    pub damping_n_s_m: f64,
}

impl Levitation {
    /// Upward force of each support, N (law plus damping).
    #[inline(always)]
    pub fn support_forces_n(&self, ctx: &ForceContext) -> [f64; SUPPORT_COUNT] {
        let mut gaps = [0.0; SUPPORT_COUNT];
        for (g, s) in gaps.iter_mut().zip(&ctx.supports) {
            *g = s.gap_m;
        }
        let mut up = self.law.forces_n(gaps);
        for (f, s) in up.iter_mut().zip(&ctx.supports) {
            *f -= self.damping_n_s_m * s.gap_rate_m_s;
        }
        up
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn zfc() -> LevitationLaw {
        LevitationLaw { f0_n: 28.42, decay_length_m: 3.131e-3, image_distance_m: None }
    }

    #[test]
    fn xval_law_passes_the_papers_two_points() {
        // Paper section 3: 5.4 N at 5.2 mm; weight/4 = 1.408 * 9.80665 / 4 = 3.452 N at 6.6 mm.
        // F0 and lambda are printed to 4 digits in docs/parameters.md: 0.2 % tolerance.
        assert!((zfc().force_n(5.2e-3) - 5.4).abs() / 5.4 < 2e-3);
        assert!((zfc().force_n(6.6e-3) - 3.452).abs() / 3.452 < 2e-3);
    }

    #[test]
    fn analytic_four_supports_at_once_are_each_support_alone() {
        for law in [zfc(), LevitationLaw { image_distance_m: Some(5.2e-3), ..zfc() }] {
            let gaps = [1e-3, 5.2e-3, 6.6e-3, 19e-3];
            let each = gaps.map(|g| law.force_n(g).to_bits());
            assert_eq!(law.forces_n(gaps).map(f64::to_bits), each, "{law:?}");
        }
    }

    #[test]
    fn analytic_stiffness_is_minus_the_slope() {
        for law in [zfc(), LevitationLaw { image_distance_m: Some(5.2e-3), ..zfc() }] {
            let (g, h) = (4e-3, 1e-7);
            let slope = (law.force_n(g + h) - law.force_n(g - h)) / (2.0 * h);
            assert!((law.stiffness_n_m(g) + slope).abs() < 1e-6 * slope.abs());
        }
        // docs/parameters.md: 1103 N/m per support at 6.6 mm (ZFC).
        assert!((zfc().stiffness_n_m(6.6e-3) - 1103.0).abs() < 2.0);
    }

    #[test]
    fn xval_field_cooled_law_balances_at_image_distance_and_halves_the_maximum() {
        let fc = LevitationLaw { image_distance_m: Some(5.2e-3), ..zfc() };
        assert!(fc.force_n(5.2e-3).abs() < 1e-12, "zero force at the 5.2 mm balance");
        // Paper Fig. 4: the FC maximum is "almost half" the ZFC one at small gaps (1 mm).
        let ratio = fc.force_n(1e-3) / zfc().force_n(1e-3);
        assert!((0.4..0.6).contains(&ratio), "{ratio}");
    }

    #[test]
    fn analytic_equilibrium_gap_inverts_the_law() {
        let g = zfc().equilibrium_gap_m(3.452).unwrap();
        assert!((zfc().force_n(g) - 3.452).abs() < 1e-9);
        assert!(zfc().equilibrium_gap_m(100.0).is_none(), "more than F0 cannot be carried");
    }
}
