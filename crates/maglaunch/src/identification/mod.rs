//! Identification of the levitation force from force-gap measurements (paper section 3).
//!
//! 1. The zero-field-cooled curve is fitted by `F = F0 exp(-g / lambda)` (Levenberg-Marquardt
//!    from a log-linear start). When a runs test on the residual signs shows structure
//!    (z < -2: too few sign changes for noise), the two-term form
//!    `F = A1 exp(-g / l1) + A2 exp(-g / l2)` is fitted as well and reported.
//! 2. Each field-cooled curve gives the balance height `g_b` where its force crosses zero
//!    (between the bracketing measurements), and the frozen moment
//!    `m = F_M(g_b) / |dB/dz (g_b)|` (paper section 3: 5.4 N / 20.6 T/m = 0.26 A m^2), with
//!    `F_M` the ZFC fit and the gradient from the track field model; and the frozen-image
//!    distance `z0` of `F = F0 [exp(-g/l) - exp(-(g + z0)/(2 l))]`, fitted with F0 and l held.
//! 3. The result is written as a `[levitation]` table a scenario can include
//!    (`levitation_file = "..."`).
//!
//! Confidence intervals are 95 % (Student's t) from the fit covariance; the moment's interval
//! propagates the ZFC fit's covariance to `F_M(g_b)` (delta method) and ignores the
//! uncertainty of `g_b` itself.

pub mod least_squares;
pub mod measurements;

use crate::magnetics::support_table::SupportFieldTable;
use least_squares::{levenberg_marquardt, runs_test_z, Fit};
use measurements::Curve;
use serde::Serialize;

/// A fitted parameter with its uncertainty.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Estimate {
    pub value: f64,
    pub std_error: f64,
    pub ci95: f64,
}

impl Estimate {
    fn of(fit: &Fit, k: usize, scale: f64) -> Self {
        Self { value: fit.params[k] * scale, std_error: fit.std_errors[k] * scale, ci95: fit.ci95[k] * scale }
    }

    /// Whether `truth` lies inside the 95 % interval.
    pub fn covers(&self, truth: f64) -> bool {
        (self.value - truth).abs() <= self.ci95
    }
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ZfcFit {
    pub points: usize,
    pub f0_n: Estimate,
    pub decay_length_m: Estimate,
    pub residual_sigma_n: f64,
    /// Runs-test z of the residual signs (< -2: structured residuals); `None` (`null` in
    /// fit.json) where the test is undefined (an exact fit, or every residual of one sign).
    pub runs_z: Option<f64>,
    /// The two-term fit, when the single exponential leaves structure.
    pub two_term: Option<TwoTermFit>,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TwoTermFit {
    pub a1_n: Estimate,
    pub l1_m: Estimate,
    pub a2_n: Estimate,
    pub l2_m: Estimate,
    pub residual_sigma_n: f64,
    /// As the single fit's `runs_z`.
    pub runs_z: Option<f64>,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FcFit {
    pub cooling_height_m: f64,
    pub points: usize,
    /// Where the force crosses zero.
    pub balance_gap_m: f64,
    /// |dB/dz| of the track field at the balance gap (support-averaged).
    pub gradient_t_m: f64,
    pub frozen_moment_a_m2: Estimate,
    pub image_distance_m: Estimate,
    pub residual_sigma_n: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LevitationFit {
    pub zfc: ZfcFit,
    pub fc: Vec<FcFit>,
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FitError {
    #[error("no zero-field-cooled curve: the ZFC fit is the base of every other (give a `cooling` column with `zfc` rows)")]
    NoZfc,
    #[error("the {what} fit did not converge ({points} points)")]
    NoConvergence { what: String, points: usize },
    #[error("the field-cooled curve at {cooling_mm} mm never crosses zero force: no balance height")]
    NoBalance { cooling_mm: f64 },
    #[error("the balance height {gap_m} m is outside the field model's table")]
    OutsideField { gap_m: f64 },
}

/// Fits gaps in millimetres (well-scaled parameters), reports SI.
fn fit_exponential(c: &Curve) -> Option<Fit> {
    let g: Vec<f64> = c.gap_m.iter().map(|g| g * 1e3).collect();
    // Log-linear start from the positive forces.
    let pts: Vec<(f64, f64)> =
        g.iter().zip(&c.force_n).filter(|(_, f)| **f > 0.0).map(|(g, f)| (*g, f.ln())).collect();
    let n = pts.len() as f64;
    let (mx, my) = (pts.iter().map(|p| p.0).sum::<f64>() / n, pts.iter().map(|p| p.1).sum::<f64>() / n);
    let slope = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum::<f64>()
        / pts.iter().map(|p| (p.0 - mx).powi(2)).sum::<f64>();
    let start = [(my - slope * mx).exp(), (-1.0 / slope).clamp(0.1, 100.0)];
    let f = &c.force_n;
    levenberg_marquardt(
        &|p: &[f64]| g.iter().zip(f).map(|(g, f)| p[0] * (-g / p[1]).exp() - f).collect(),
        &start,
    )
}

fn fit_two_term(c: &Curve, single: &Fit) -> Option<Fit> {
    let g: Vec<f64> = c.gap_m.iter().map(|g| g * 1e3).collect();
    let (a, l) = (single.params[0], single.params[1]);
    let f = &c.force_n;
    let model = |p: &[f64], g: f64| p[0] * (-g / p[1]).exp() + p[2] * (-g / p[3]).exp();
    levenberg_marquardt(
        &|p: &[f64]| g.iter().zip(f).map(|(g, f)| model(p, *g) - f).collect(),
        &[0.7 * a, 0.6 * l, 0.3 * a, 2.0 * l],
    )
}

fn zfc_fit(c: &Curve) -> Result<ZfcFit, FitError> {
    let no_conv = |what: &str| FitError::NoConvergence { what: what.into(), points: c.gap_m.len() };
    let single = fit_exponential(c).ok_or_else(|| no_conv("ZFC exponential"))?;
    let runs_z = runs_test_z(&single.residuals);
    // Structure: too few runs, or every residual on one side of the curve.
    let one_sided = runs_z.is_none() && single.residuals.iter().filter(|r| **r != 0.0).count() >= 4;
    let two_term = if runs_z.is_some_and(|z| z < -2.0) || one_sided {
        fit_two_term(c, &single).map(|t| TwoTermFit {
            a1_n: Estimate::of(&t, 0, 1.0),
            l1_m: Estimate::of(&t, 1, 1e-3),
            a2_n: Estimate::of(&t, 2, 1.0),
            l2_m: Estimate::of(&t, 3, 1e-3),
            residual_sigma_n: t.sigma(),
            runs_z: runs_test_z(&t.residuals),
        })
    } else {
        None
    };
    Ok(ZfcFit {
        points: c.gap_m.len(),
        f0_n: Estimate::of(&single, 0, 1.0),
        decay_length_m: Estimate::of(&single, 1, 1e-3),
        residual_sigma_n: single.sigma(),
        runs_z,
        two_term,
    })
}

/// Zero crossing of the force, by linear interpolation between the bracketing points.
fn balance_gap_m(c: &Curve) -> Option<f64> {
    (1..c.gap_m.len()).find(|&i| c.force_n[i - 1] > 0.0 && c.force_n[i] <= 0.0).map(|i| {
        let (g0, g1, f0, f1) = (c.gap_m[i - 1], c.gap_m[i], c.force_n[i - 1], c.force_n[i]);
        g0 + (g1 - g0) * f0 / (f0 - f1)
    })
}

fn fc_fit(
    c: &Curve,
    zfc: &ZfcFit,
    zfc_cov: &[Vec<f64>],
    table: &SupportFieldTable,
) -> Result<FcFit, FitError> {
    let d_fc = c.cooling_height_m.unwrap_or(0.0);
    let g_b = balance_gap_m(c).ok_or(FitError::NoBalance { cooling_mm: d_fc * 1e3 })?;
    let gradient = table.eval(0.0, g_b).ok_or(FitError::OutsideField { gap_m: g_b })?.dbw_dg_t_m.abs();
    let (a, l_mm, g_mm) = (zfc.f0_n.value, zfc.decay_length_m.value * 1e3, g_b * 1e3);
    let e = (-g_mm / l_mm).exp();
    let f_m = a * e;
    // Delta method on F_M(g_b) = A exp(-g / l): gradient (exp(-g/l), A g / l^2 exp(-g/l)).
    let grad = [e, a * g_mm / (l_mm * l_mm) * e];
    let var: f64 = (0..2)
        .flat_map(|i| (0..2).map(move |j| (i, j)))
        .map(|(i, j)| grad[i] * zfc_cov[i][j] * grad[j])
        .sum();
    let t = least_squares::t975(zfc.points - 2);
    let m = f_m / gradient;
    let moment = Estimate { value: m, std_error: var.sqrt() / gradient, ci95: t * var.sqrt() / gradient };
    let g: Vec<f64> = c.gap_m.iter().map(|g| g * 1e3).collect();
    let law = |z0: f64, g: f64| a * ((-g / l_mm).exp() - (-(g + z0) / (2.0 * l_mm)).exp());
    let image = levenberg_marquardt(
        &|p: &[f64]| g.iter().zip(&c.force_n).map(|(g, f)| law(p[0], *g) - f).collect(),
        &[g_mm],
    )
    .ok_or(FitError::NoConvergence { what: "frozen-image".into(), points: g.len() })?;
    Ok(FcFit {
        cooling_height_m: d_fc,
        points: g.len(),
        balance_gap_m: g_b,
        gradient_t_m: gradient,
        frozen_moment_a_m2: moment,
        image_distance_m: Estimate::of(&image, 0, 1e-3),
        residual_sigma_n: image.sigma(),
    })
}

/// Fits every curve; `table` supplies the field gradient for the frozen moment.
pub fn fit_levitation(curves: &[Curve], table: &SupportFieldTable) -> Result<LevitationFit, FitError> {
    let zfc_curve = curves.iter().find(|c| c.cooling_height_m.is_none()).ok_or(FitError::NoZfc)?;
    let zfc = zfc_fit(zfc_curve)?;
    let cov_mm = fit_exponential(zfc_curve)
        .map(|f| f.covariance)
        .ok_or(FitError::NoConvergence { what: "ZFC".into(), points: zfc.points })?;
    let fc = curves
        .iter()
        .filter(|c| c.cooling_height_m.is_some())
        .map(|c| fc_fit(c, &zfc, &cov_mm, table))
        .collect::<Result<_, _>>()?;
    Ok(LevitationFit { zfc, fc })
}

impl LevitationFit {
    /// The `[levitation]` table a scenario includes with `levitation_file = "..."`.
    pub fn support_model_toml(&self, source: &str) -> String {
        let mut s = format!(
            "# Support model identified by `maglaunch fit levitation` from {source}.\n\
             # ZFC: F = f0_n exp(-g / decay_length_m), {} points, residual sigma {:.4} N.\n\
             [levitation]\nf0_n = {}\ndecay_length_m = {}\n",
            self.zfc.points, self.zfc.residual_sigma_n, self.zfc.f0_n.value, self.zfc.decay_length_m.value
        );
        if self.zfc.two_term.is_some() {
            s += "# The residuals of the single exponential are structured (see fit.json for the two-term\n# fit); the simulator's closed-form law uses the single exponential above.\n";
        }
        if let Some(fc) = self.fc.first() {
            s += &format!(
                "# FC at {:.3} mm: balance at {:.3} mm, frozen-image distance {:.3} mm.\n\
                 field_cooling_height_m = {}\nimage_offset_m = {}\n\n[levitation.field]\n\
                 frozen_moment_a_m2 = {}\nmoment_reference_cooling_height_m = {}\n",
                fc.cooling_height_m * 1e3,
                fc.balance_gap_m * 1e3,
                fc.image_distance_m.value * 1e3,
                fc.cooling_height_m,
                fc.image_distance_m.value - fc.cooling_height_m,
                fc.frozen_moment_a_m2.value,
                fc.cooling_height_m
            );
        }
        s
    }
}
