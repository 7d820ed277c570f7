//! Classic stability margins of a feedback loop broken at one point.
//!
//! ```text
//!   broken loop:  x' = A x + B u,  y = C x + D u       (u: the signal injected at the break,
//!                                                        y: what the loop feeds back there)
//!   closed:       u = y                                 (A_closed = A + B C / (1 - D))
//!   return ratio: L(jw) = -(C (jw I - A)^-1 B + D)      closed-loop poles: 1 + L = 0
//!   gain margin:  GM = 1 / |L(jw_180)| at each phase crossover (L real and negative),
//!                 in dB 20 log10 GM; the smallest above 0 dB (None: no crossover)
//!   phase margin: PM = 180 deg + arg L(jw_c) at each gain crossover (|L| = 1), wrapped to
//!                 (-180, 180] deg; the smallest
//! ```
//!
//! With the loop's own sign inside `B` and `C` (the autopilot's command fed to its actuator,
//! `u = y`), `L` is the return ratio of the usual negative-feedback convention, the Nyquist
//! critical point `-1`. Frequencies in rad/s. The crossovers are bracketed on a logarithmic
//! grid (1e-3 to 1e3 rad/s, 200 points a decade) and found by bisection to 1e-12 relative:
//! a crossover outside the grid, or two within one grid cell, is missed (WARNING).
//! Reference: Skogestad and Postlethwaite, Multivariable Feedback Control (2nd ed., Wiley
//! 2005), section 2.4.

use super::linear::SisoModel;
use nalgebra::{Complex, DMatrix};
use serde::Serialize;

/// The margins of one broken loop (see the module docs).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LoopMargins {
    /// Where the loop is broken (an actuator's input: `elevator`, `aileron`, ...).
    pub channel: &'static str,
    pub gain_margin_db: Option<f64>,
    pub phase_crossover_rad_s: Option<f64>,
    pub phase_margin_deg: Option<f64>,
    pub gain_crossover_rad_s: Option<f64>,
}

const W_LO_RAD_S: f64 = 1e-3;
const W_HI_RAD_S: f64 = 1e3;
const POINTS_PER_DECADE: usize = 200;

/// The return ratio `L(jw)` of the broken loop `m`.
pub fn return_ratio(m: &SisoModel, w_rad_s: f64) -> Complex<f64> {
    let n = m.a.nrows();
    let jw = Complex::new(0.0, w_rad_s);
    let lhs = DMatrix::from_fn(n, n, |i, j| {
        let a = Complex::new(-m.a[(i, j)], 0.0);
        if i == j {
            a + jw
        } else {
            a
        }
    });
    let b = m.b.map(|x| Complex::new(x, 0.0));
    let g = match lhs.lu().solve(&b) {
        Some(x) => m.c.map(|c| Complex::new(c, 0.0)).dot(&x),
        // On a pole of the broken loop (a pure integrator at w = 0): infinite gain.
        None => Complex::new(f64::INFINITY, 0.0),
    };
    -(g + Complex::new(m.d, 0.0))
}

/// The root of `f` between `lo` and `hi` (a sign change), by bisection in `log w`.
fn bisect(f: &dyn Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    let f_lo = f(lo);
    for _ in 0..200 {
        let mid = (lo * hi).sqrt();
        if (f(mid) > 0.0) == (f_lo > 0.0) {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi / lo - 1.0 < 1e-12 {
            break;
        }
    }
    (lo * hi).sqrt()
}

/// The margins of the loop `m` broken at `channel`.
pub fn margins(channel: &'static str, m: &SisoModel) -> LoopMargins {
    let decades = (W_HI_RAD_S / W_LO_RAD_S).log10();
    let count = (decades * POINTS_PER_DECADE as f64) as usize;
    let grid: Vec<f64> =
        (0..=count).map(|k| W_LO_RAD_S * 10f64.powf(decades * k as f64 / count as f64)).collect();
    let l: Vec<Complex<f64>> = grid.iter().map(|&w| return_ratio(m, w)).collect();
    let mut gain = (None, None);
    let mut phase = (None, None);
    for k in 0..count {
        let (a, b) = (l[k], l[k + 1]);
        if (a.norm() - 1.0).signum() != (b.norm() - 1.0).signum() {
            let w = bisect(&|w| return_ratio(m, w).norm() - 1.0, grid[k], grid[k + 1]);
            let pm = wrap_deg(180.0 + return_ratio(m, w).arg().to_degrees());
            if phase.0.is_none_or(|p: f64| pm < p) {
                phase = (Some(pm), Some(w));
            }
        }
        // A phase crossover: the imaginary part changes sign on the negative real axis.
        if a.im.signum() != b.im.signum() && (a.re < 0.0 || b.re < 0.0) {
            let w = bisect(&|w| return_ratio(m, w).im, grid[k], grid[k + 1]);
            let at = return_ratio(m, w);
            let gm_db = -20.0 * at.norm().log10();
            if at.re < 0.0 && gm_db > 0.0 && gain.0.is_none_or(|g: f64| gm_db < g) {
                gain = (Some(gm_db), Some(w));
            }
        }
    }
    LoopMargins {
        channel,
        gain_margin_db: gain.0,
        phase_crossover_rad_s: gain.1,
        phase_margin_deg: phase.0,
        gain_crossover_rad_s: phase.1,
    }
}

/// `deg` wrapped to (-180, 180].
fn wrap_deg(deg: f64) -> f64 {
    let w = (deg + 180.0).rem_euclid(360.0) - 180.0;
    if w == -180.0 {
        180.0
    } else {
        w
    }
}

/// The closed loop's state matrix `A + B C / (1 - D)` (the loop closed with `u = y`).
pub fn closed(m: &SisoModel) -> DMatrix<f64> {
    &m.a + &m.b * m.c.transpose() / (1.0 - m.d)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DVector;

    /// `L(s) = k / (s (s + 1) (s + 2))` as a broken loop: `u = y` with `y = -k x1` and
    /// `x1' = x2, x2' = x3, x3' = -2 x2 - 3 x3 + u` (`x1 = u / (s (s+1) (s+2))`).
    fn third_order(k: f64) -> SisoModel {
        let a = DMatrix::from_row_slice(3, 3, &[0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, -2.0, -3.0]);
        SisoModel {
            a,
            b: DVector::from_column_slice(&[0.0, 0.0, 1.0]),
            c: DVector::from_column_slice(&[-k, 0.0, 0.0]),
            d: 0.0,
        }
    }

    #[test]
    fn analytic_margins_of_a_third_order_loop() {
        // Phase crossover where w (w^2 + 2) ... : arg L = -90 - atan w - atan(w/2) = -180 at
        // w = sqrt 2, |L| = k / (sqrt2 sqrt3 sqrt6) = k / 6: GM = 6 / k.
        let m = margins("test", &third_order(2.0));
        let gm = m.gain_margin_db.unwrap();
        assert!((gm - 20.0 * 3f64.log10()).abs() < 1e-9, "{gm}");
        assert!((m.phase_crossover_rad_s.unwrap() - 2f64.sqrt()).abs() < 1e-9);
        // Gain crossover: w^2 (w^2 + 1) (w^2 + 4) = k^2 = 4, and PM = 180 + arg L there.
        let wc = m.gain_crossover_rad_s.unwrap();
        let wc2 = wc * wc;
        assert!((wc2 * (wc2 + 1.0) * (wc2 + 4.0) - 4.0).abs() < 1e-9, "{wc}");
        let pm = 90.0 - wc.atan().to_degrees() - (wc / 2.0).atan().to_degrees();
        assert!((m.phase_margin_deg.unwrap() - pm).abs() < 1e-8, "{:?} vs {pm}", m.phase_margin_deg);
        // k = 6 is the stability limit: the closed loop has poles on the imaginary axis.
        let at_limit = margins("test", &third_order(6.0));
        assert!(at_limit.gain_margin_db.is_none_or(|g| g < 1e-6), "{at_limit:?}");
        let eig = closed(&third_order(6.0)).complex_eigenvalues();
        assert!(eig.iter().any(|l| l.re.abs() < 1e-9 && (l.im.abs() - 2f64.sqrt()).abs() < 1e-9), "{eig}");
    }

    #[test]
    fn analytic_a_loop_without_crossovers_has_no_margins_to_report() {
        // L = 0.1 / (s + 1): |L| < 1 everywhere, its phase never reaches -180 deg.
        let m = SisoModel {
            a: DMatrix::from_element(1, 1, -1.0),
            b: DVector::from_element(1, 1.0),
            c: DVector::from_element(1, -0.1),
            d: 0.0,
        };
        let r = margins("test", &m);
        assert_eq!((r.gain_margin_db, r.phase_margin_deg), (None, None));
        assert_eq!(wrap_deg(-180.0), 180.0);
        assert!((wrap_deg(190.0) + 170.0).abs() < 1e-12);
    }
}
