//! Dense output: the continuous extension of one accepted step, evaluated anywhere inside it.
//!
//! DOPRI5 uses Shampine's 4th-order polynomial `y0 + h sum_j q_j x^(j+1)`; DOP853 uses Hairer's
//! 7th-order form `y0 + x(F0 + (1-x)(F1 + x(F2 + (1-x)(F3 + ...))))`, `x = (t - t0) / h`.

use crate::tableau::{DenseWeights, Tableau, MAX_STAGES};

/// Coefficients of the interpolant over `[t0_s, t0_s + h_s]`.
#[derive(Debug, Clone)]
pub(crate) struct DenseOutput<const N: usize> {
    pub t0_s: f64,
    pub h_s: f64,
    pub y0: [f64; N],
    coef: [[f64; N]; 7],
    nested: bool,
}

/// What one accepted step leaves behind for its interpolant.
pub(crate) struct StepData<'a, const N: usize> {
    pub t0_s: f64,
    pub h_s: f64,
    pub y0: &'a [f64; N],
    pub y1: &'a [f64; N],
    pub k: &'a [[f64; N]; MAX_STAGES],
}

impl<const N: usize> DenseOutput<N> {
    pub fn empty() -> Self {
        Self { t0_s: 0.0, h_s: 0.0, y0: [0.0; N], coef: [[0.0; N]; 7], nested: false }
    }

    /// Builds the interpolant; for DOP853, `k` must already hold the three extra stages.
    pub fn build(&mut self, tab: &Tableau, step: &StepData<'_, N>) {
        self.t0_s = step.t0_s;
        self.h_s = step.h_s;
        self.y0 = *step.y0;
        match tab.dense {
            DenseWeights::Polynomial(p) => self.build_polynomial(p, step.k),
            DenseWeights::Dop853 { d } => self.build_dop853(tab.stages, d, step),
        }
    }

    fn build_polynomial(&mut self, p: &[[f64; 4]], k: &[[f64; N]; MAX_STAGES]) {
        self.nested = false;
        for j in 0..4 {
            let mut q = [0.0; N];
            for (ki, pi) in k.iter().zip(p) {
                axpy(&mut q, pi[j], ki);
            }
            self.coef[j] = q;
        }
    }

    fn build_dop853(&mut self, stages: usize, d: &[[f64; MAX_STAGES]; 4], s: &StepData<'_, N>) {
        self.nested = true;
        let h = s.h_s;
        let (f_old, f_new) = (&s.k[0], &s.k[stages]);
        for n in 0..N {
            let dy = s.y1[n] - s.y0[n];
            self.coef[0][n] = dy;
            self.coef[1][n] = h * f_old[n] - dy;
            self.coef[2][n] = 2.0 * dy - h * (f_new[n] + f_old[n]);
        }
        for (j, dj) in d.iter().enumerate() {
            let mut c = [0.0; N];
            for (ki, &w) in s.k.iter().zip(dj) {
                axpy(&mut c, h * w, ki);
            }
            self.coef[3 + j] = c;
        }
    }

    /// Writes the interpolated state at `t_s` into `out`.
    pub fn eval(&self, t_s: f64, out: &mut [f64; N]) {
        let x = (t_s - self.t0_s) / self.h_s;
        if self.nested {
            *out = [0.0; N];
            for (i, f) in self.coef.iter().rev().enumerate() {
                let w = if i % 2 == 0 { x } else { 1.0 - x };
                for (o, fi) in out.iter_mut().zip(f) {
                    *o = (*o + fi) * w;
                }
            }
            for (o, y0) in out.iter_mut().zip(&self.y0) {
                *o += y0;
            }
        } else {
            *out = self.y0;
            let mut p = x;
            for q in &self.coef[..4] {
                axpy(out, self.h_s * p, q);
                p *= x;
            }
        }
    }
}

/// `y += a x`.
#[inline]
pub(crate) fn axpy<const N: usize>(y: &mut [f64; N], a: f64, x: &[f64; N]) {
    if a != 0.0 {
        for (yi, xi) in y.iter_mut().zip(x) {
            *yi += a * xi;
        }
    }
}
