//! Pole placement of the autopilot's pitch loop on the linearised UAV.
//!
//! The pitch loop's proportional and rate gains `(kp, kd)` (`uav.autopilot.pitch`) are chosen
//! so that the closed loop's short-period pair sits at the damping ratio `zeta` and natural
//! frequency `wn` asked for:
//!
//! ```text
//!   lambda_sp(kp, kd) = -zeta wn + j wn sqrt(1 - zeta^2)
//! ```
//!
//! two real equations in two unknowns, solved by Newton's method with a central-difference
//! Jacobian. `lambda_sp` is an eigenvalue of the closed loop's Jacobian at the autopilot's
//! steady flight ([`super::modes`]: the 20 minimal states of the UAV with its actuators'
//! lags and its loops' integrals), tracked from the current gains' short period as the
//! nearest eigenvalue at each step. The trim does not depend on `(kp, kd)` (every error is zero
//! there; the integrals hold the deflections), so the one of the modes report is used. The integral gain `ki`
//! and the outer loops stay as the scenario gives them: they move the slower modes, which the
//! report lists after the design.
//!
//! Validity: the linearisation's (small motions about the steady flight, loops unsaturated).
//! WARNING: placing the pair says nothing of the other poles: read the whole mode list and
//! the margins (`maglaunch modes`) after a design.

use super::modes::{controlled_uav, ModesError};
use crate::control::linear::linearise;
use crate::launch::Simulation;
use nalgebra::Complex;
use serde::Serialize;

/// The designed pitch gains and where they put the short period.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PitchDesign {
    pub kp: f64,
    pub kd: f64,
    /// The short period's eigenvalue before and after the design.
    pub before: (f64, f64),
    pub after: (f64, f64),
    pub iterations: usize,
}

/// Why the design failed.
#[derive(Debug, thiserror::Error)]
pub enum DesignError {
    #[error("the pitch loop is designed for a UAV under an autopilot; `{0}` has none")]
    NoAutopilot(String),
    #[error("the target is out of range: damping ratio {zeta} (in (0, 1)) and natural frequency {wn_rad_s} rad/s (in (0, 500])")]
    Target { zeta: f64, wn_rad_s: f64 },
    #[error(transparent)]
    Modes(#[from] ModesError),
    #[error("no positive pitch gains place the short period there: after {iterations} Newton steps it is at {re:.4} {im:+.4}j (kp {kp:.4}, kd {kd:.4}); try a target nearer the current {before_re:.4} {before_im:+.4}j")]
    NoConvergence { iterations: usize, re: f64, im: f64, kp: f64, kd: f64, before_re: f64, before_im: f64 },
}

/// Places the short period of `sim`'s UAV at `zeta` and `wn_rad_s` (see the module docs).
pub fn place_short_period(sim: &Simulation, zeta: f64, wn_rad_s: f64) -> Result<PitchDesign, DesignError> {
    if !(zeta > 0.0 && zeta < 1.0 && wn_rad_s > 0.0 && wn_rad_s <= 500.0) {
        return Err(DesignError::Target { zeta, wn_rad_s });
    }
    let f = controlled_uav(sim).ok_or_else(|| DesignError::NoAutopilot(sim.name.clone()))?;
    let report = super::modes::modes(sim, 0.0)?;
    let sp = report.modes.iter().find(|m| m.name == Some("short_period")).ok_or(ModesError::NoEigenvalues)?;
    let before = Complex::new(sp.eigenvalue_re, sp.eigenvalue_im);
    let (t_s, y0) = (report.trim.at_t_s, &report.trim_state);
    let target = Complex::new(-zeta * wn_rad_s, wn_rad_s * (1.0 - zeta * zeta).sqrt());
    // The short period at gains (kp, kd): the closed loop's eigenvalue nearest `near`.
    let pole = |kp: f64, kd: f64, near: Complex<f64>| {
        let mut g = f.clone();
        let c = g.control.as_mut().expect("controlled");
        (c.autopilot.pitch.kp, c.autopilot.pitch.kd) = (kp, kd);
        let a = linearise(&|y: &[f64], dy: &mut [f64]| g.rhs_slice(t_s, y, dy), y0);
        let eig = a.complex_eigenvalues();
        eig.iter().copied().min_by(|x, y| (x - near).norm().total_cmp(&(y - near).norm())).unwrap_or(near)
    };
    let pitch = f.control.expect("controlled").autopilot.pitch;
    let (mut kp, mut kd, mut at) = (pitch.kp, pitch.kd, before);
    let mut steps = 0;
    for iterations in 0..40 {
        steps = iterations;
        let miss = at - target;
        if miss.norm() < 1e-9 * target.norm() {
            return Ok(PitchDesign {
                kp,
                kd,
                before: (before.re, before.im),
                after: (at.re, at.im),
                iterations,
            });
        }
        let (hp, hd) = (1e-5 * kp.abs().max(1e-3), 1e-5 * kd.abs().max(1e-3));
        let d_kp = (pole(kp + hp, kd, at) - pole(kp - hp, kd, at)) / (2.0 * hp);
        let d_kd = (pole(kp, kd + hd, at) - pole(kp, kd - hd, at)) / (2.0 * hd);
        // [Re; Im] = J [dkp; dkd], J = [[d_kp.re, d_kd.re], [d_kp.im, d_kd.im]].
        let det = d_kp.re * d_kd.im - d_kd.re * d_kp.im;
        if !(det.is_finite() && det != 0.0) {
            break;
        }
        let step_kp = (miss.re * d_kd.im - d_kd.re * miss.im) / det;
        let step_kd = (d_kp.re * miss.im - miss.re * d_kp.im) / det;
        // Halve a step that would leave the physical signs (a negative gain) or grow the miss;
        // none left: the target is out of the gains' reach.
        let accepted = (0..10).map(|k| 0.5f64.powi(k)).find_map(|lambda| {
            let (np, nd) = (kp - lambda * step_kp, kd - lambda * step_kd);
            let next = (np > 0.0 && nd >= 0.0).then(|| pole(np, nd, at))?;
            ((next - target).norm() < miss.norm()).then_some((np, nd, next))
        });
        let Some(next) = accepted else { break };
        (kp, kd, at) = next;
    }
    Err(DesignError::NoConvergence {
        iterations: steps,
        re: at.re,
        im: at.im,
        kp,
        kd,
        before_re: before.re,
        before_im: before.im,
    })
}
