//! Explicit Runge-Kutta pairs as data (diffsol's "tableaux are data, not code").
//!
//! Each tableau follows the SciPy / Hairer layout: `stages` stages `k_0..k_{s-1}` build the
//! step `y1 = y0 + h sum b_i k_i`; the derivative at the new point, `k_s = f(t0 + h, y1)`, is
//! first-same-as-last (FSAL) and enters the error estimate. Rows of `a` are padded with zeros
//! to [`MAX_STAGES`] so that both methods share one stage loop.
//!
//! References: Dormand & Prince, J. Comp. Appl. Math. 6 (1980) 19-26; Shampine, Math. Comp. 46
//! (1986) 135-150 (dense output); Hairer, Norsett & Wanner, *Solving ODEs I*, 2nd ed., II.5 and
//! II.10 (DOP853 and its 7th-order dense output).

mod dop853_coefficients;
mod dopri5;

/// Largest number of stages any tableau here uses, dense-output stages included.
pub const MAX_STAGES: usize = 16;

/// How the local error estimate is formed from the stage derivatives.
#[derive(Debug, Clone, Copy)]
pub enum ErrorWeights {
    /// `err = h sum e_i k_i` (Dormand-Prince 5(4)).
    Single(&'static [f64]),
    /// DOP853's blend of a 5th- and a 3rd-order estimate:
    /// `|err| = h |e5|^2 / sqrt(|e5|^2 + 0.01 |e3|^2)` (Hairer's dop853.f).
    Blended { e5: &'static [f64], e3: &'static [f64] },
}

/// The continuous extension used for dense output.
#[derive(Debug, Clone, Copy)]
pub enum DenseWeights {
    /// `y(t0 + x h) = y0 + h sum_j (sum_i k_i p_ij) x^(j+1)`, no extra stages (DOPRI5).
    Polynomial(&'static [[f64; 4]]),
    /// DOP853: three extra stages (rows `stages+1..` of `a` and `c`), then seven coefficient
    /// vectors evaluated in Hairer's nested form; `d` gives the last four.
    Dop853 { d: &'static [[f64; MAX_STAGES]; 4] },
}

/// A Runge-Kutta pair with its error estimator and dense output.
#[derive(Debug, Clone, Copy)]
pub struct Tableau {
    pub name: &'static str,
    /// Order of the propagated solution.
    pub order: u32,
    /// Order of the error estimator; the step-size exponent is `-1 / (error_order + 1)`.
    pub error_order: u32,
    /// Stages of one step, FSAL stage excluded.
    pub stages: usize,
    pub c: &'static [f64; MAX_STAGES],
    pub a: &'static [[f64; MAX_STAGES]; MAX_STAGES],
    pub b: &'static [f64],
    pub error: ErrorWeights,
    pub dense: DenseWeights,
}

impl Tableau {
    /// Number of RHS evaluations that the dense output of one step costs beyond the step.
    pub fn extra_dense_stages(&self) -> usize {
        match self.dense {
            DenseWeights::Polynomial(_) => 0,
            DenseWeights::Dop853 { .. } => 3,
        }
    }
}

/// Dormand-Prince 5(4) with Shampine's 4th-order dense output.
pub const DOPRI5: Tableau = Tableau {
    name: "dopri5",
    order: 5,
    error_order: 4,
    stages: 6,
    c: &dopri5::C,
    a: &dopri5::A,
    b: &dopri5::B,
    error: ErrorWeights::Single(&dopri5::E),
    dense: DenseWeights::Polynomial(&dopri5::P),
};

/// Hairer's DOP853: 8th-order propagation, 5th/3rd-order blended error, 7th-order dense output.
pub const DOP853: Tableau = Tableau {
    name: "dop853",
    order: 8,
    error_order: 7,
    stages: 12,
    c: &dop853_coefficients::C,
    a: &dop853_coefficients::A,
    b: &dop853_coefficients::B,
    error: ErrorWeights::Blended { e5: &dop853_coefficients::E5, e3: &dop853_coefficients::E3 },
    dense: DenseWeights::Dop853 { d: &dop853_coefficients::D },
};

#[cfg(test)]
mod tests {
    use super::*;

    /// Row sums of `a` equal `c` (the consistency condition every RK method satisfies);
    /// a mistyped coefficient breaks it.
    fn check_row_sums(t: &Tableau, rows: usize) {
        for i in 0..rows {
            let sum: f64 = t.a[i].iter().sum();
            assert!((sum - t.c[i]).abs() < 1e-14, "{} row {i}: {sum} vs {}", t.name, t.c[i]);
        }
    }

    #[test]
    fn analytic_row_sums_match_nodes() {
        check_row_sums(&DOPRI5, DOPRI5.stages);
        check_row_sums(&DOP853, MAX_STAGES);
    }

    #[test]
    fn analytic_weights_sum_to_one() {
        for t in [DOPRI5, DOP853] {
            let sum: f64 = t.b.iter().sum();
            assert!((sum - 1.0).abs() < 1e-14, "{}: {sum}", t.name);
        }
    }
}
