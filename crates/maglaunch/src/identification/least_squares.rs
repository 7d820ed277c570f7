//! Nonlinear least squares by Levenberg-Marquardt (Marquardt 1963; More 1978, scaled by the
//! diagonal of J^T J), with a central-difference Jacobian, and the usual statistics: residual
//! variance, parameter covariance `s^2 (J^T J)^-1`, standard errors and 95 % confidence
//! intervals from Student's t.

use nalgebra::{DMatrix, DVector};

/// A converged fit.
#[derive(Debug, Clone, PartialEq)]
pub struct Fit {
    pub params: Vec<f64>,
    pub std_errors: Vec<f64>,
    /// Half-widths of the 95 % confidence intervals.
    pub ci95: Vec<f64>,
    pub residuals: Vec<f64>,
    /// Parameter covariance `s^2 (J^T J)^-1`, row-major.
    pub covariance: Vec<Vec<f64>>,
    pub rss: f64,
    pub dof: usize,
    pub iterations: usize,
}

impl Fit {
    /// Residual standard deviation.
    pub fn sigma(&self) -> f64 {
        (self.rss / self.dof.max(1) as f64).sqrt()
    }
}

/// Two-sided 97.5 % quantile of Student's t with `dof` degrees of freedom (table to 30, then
/// the Cornish-Fisher expansion around the normal quantile).
pub fn t975(dof: usize) -> f64 {
    const TABLE: [f64; 30] = [
        12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160, 2.145,
        2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048,
        2.045, 2.042,
    ];
    match dof {
        0 => f64::INFINITY,
        1..=30 => TABLE[dof - 1],
        _ => {
            let (z, n) = (1.959_964_f64, dof as f64);
            z + (z.powi(3) + z) / (4.0 * n) + (5.0 * z.powi(5) + 16.0 * z.powi(3) + 3.0 * z) / (96.0 * n * n)
        }
    }
}

fn jacobian(f: &dyn Fn(&[f64]) -> Vec<f64>, p: &[f64], r0: &[f64]) -> DMatrix<f64> {
    let mut j = DMatrix::zeros(r0.len(), p.len());
    for k in 0..p.len() {
        let h = 1e-6 * p[k].abs().max(1e-3);
        let (mut pp, mut pm) = (p.to_vec(), p.to_vec());
        pp[k] += h;
        pm[k] -= h;
        let (rp, rm) = (f(&pp), f(&pm));
        for i in 0..r0.len() {
            j[(i, k)] = (rp[i] - rm[i]) / (2.0 * h);
        }
    }
    j
}

fn rss(r: &[f64]) -> f64 {
    r.iter().map(|x| x * x).sum()
}

/// Minimises `sum r_i(p)^2` from `p0`; `None` if the residuals are not finite at the start or
/// the normal equations are singular at the solution.
pub fn levenberg_marquardt(residuals: &dyn Fn(&[f64]) -> Vec<f64>, p0: &[f64]) -> Option<Fit> {
    let mut p = p0.to_vec();
    let mut r = residuals(&p);
    if r.iter().any(|v| !v.is_finite()) || r.len() <= p.len() {
        return None;
    }
    let mut lambda = 1e-3;
    let mut iterations = 0;
    for _ in 0..200 {
        iterations += 1;
        let j = jacobian(residuals, &p, &r);
        let jtj = j.transpose() * &j;
        let g = j.transpose() * DVector::from_vec(r.clone());
        let mut improved = false;
        for _ in 0..30 {
            let mut a = jtj.clone();
            for k in 0..p.len() {
                a[(k, k)] += lambda * jtj[(k, k)].max(1e-12);
            }
            let Some(step) = a.lu().solve(&(-&g)) else { break };
            let trial: Vec<f64> = p.iter().zip(step.iter()).map(|(x, d)| x + d).collect();
            let rt = residuals(&trial);
            if rt.iter().all(|v| v.is_finite()) && rss(&rt) < rss(&r) {
                let rel = (rss(&r) - rss(&rt)) / rss(&r).max(f64::MIN_POSITIVE);
                p = trial;
                r = rt;
                lambda = (lambda / 10.0).max(1e-12);
                improved = rel > 1e-14;
                break;
            }
            lambda *= 10.0;
        }
        if !improved {
            break;
        }
    }
    let j = jacobian(residuals, &p, &r);
    let cov_unscaled = (j.transpose() * &j).try_inverse()?;
    let dof = r.len() - p.len();
    let s2 = rss(&r) / dof as f64;
    let std_errors: Vec<f64> = (0..p.len()).map(|k| (s2 * cov_unscaled[(k, k)]).sqrt()).collect();
    if std_errors.iter().any(|s| !s.is_finite()) {
        return None; // nearly singular normal equations: no usable uncertainty
    }
    let t = t975(dof);
    let covariance =
        (0..p.len()).map(|a| (0..p.len()).map(|b| s2 * cov_unscaled[(a, b)]).collect()).collect();
    Some(Fit {
        ci95: std_errors.iter().map(|s| t * s).collect(),
        std_errors,
        covariance,
        rss: rss(&r),
        residuals: r,
        params: p,
        dof,
        iterations,
    })
}

/// Wald-Wolfowitz runs test on the signs of residuals in data order: the z-score of the
/// number of runs (strongly negative: too few runs, the residuals have structure). `None`
/// where the test is undefined: no residual of one of the two signs (an exact fit, or every
/// point on one side), or too few residuals for a variance.
pub fn runs_test_z(residuals: &[f64]) -> Option<f64> {
    let signs: Vec<bool> = residuals.iter().filter(|r| **r != 0.0).map(|r| *r > 0.0).collect();
    let (n1, n2) =
        (signs.iter().filter(|s| **s).count() as f64, signs.iter().filter(|s| !**s).count() as f64);
    if n1 == 0.0 || n2 == 0.0 {
        return None;
    }
    let runs = 1.0 + signs.windows(2).filter(|w| w[0] != w[1]).count() as f64;
    let n = n1 + n2;
    let mean = 2.0 * n1 * n2 / n + 1.0;
    let var = 2.0 * n1 * n2 * (2.0 * n1 * n2 - n) / (n * n * (n - 1.0));
    let z = (runs - mean) / var.sqrt();
    z.is_finite().then_some(z)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn analytic_lm_recovers_an_exact_exponential() {
        let xs: Vec<f64> = (0..20).map(|i| i as f64 * 0.5).collect();
        let f = |p: &[f64]| {
            xs.iter().map(|x| p[0] * (-x / p[1]).exp() - 5.0 * (-x / 2.0).exp()).collect::<Vec<_>>()
        };
        let fit = levenberg_marquardt(&f, &[1.0, 1.0]).unwrap();
        assert!((fit.params[0] - 5.0).abs() < 1e-8 && (fit.params[1] - 2.0).abs() < 1e-8, "{:?}", fit.params);
    }

    #[test]
    fn analytic_t_quantiles() {
        assert!((t975(10) - 2.228).abs() < 1e-3);
        assert!((t975(1000) - 1.962).abs() < 1e-3);
    }
}
