//! An LQR design of the lateral stabiliser from the cart's linearisation (`control::linear`):
//! the gains of two lateral actuator forces on the lateral-directional state.
//!
//! ```text
//!   x = [y, phi, psi, y', p, r]       u = [F_front, F_rear]  (N, track y)
//!   x' = A x + B u,   J = int x^T Q x + u^T R u dt,   u = -K x,   K = R^-1 B^T P
//!   A^T P + P A - P B R^-1 B^T P + Q = 0                           (CARE)
//! ```
//!
//! `A` is the sway-roll-yaw block (minimal states `y, dtheta_x, dtheta_z, v, p, r`) of the
//! cart's linearisation at its trim without the stabiliser; `B` the accelerations a unit
//! lateral force at each actuator point gives at the trim (through the 6x6 mass matrix). The
//! weights follow Bryson's rule: `Q = diag(1/y_max^2, 1/phi_max^2, 1/psi_max^2, 0, 0, 0)`,
//! `R = I / F_max^2`. The CARE is solved by Kleinman's Newton iteration from the PD gains of
//! the scenario (which must stabilise the block), each step a Lyapunov equation solved through
//! its Kronecker form (36 unknowns).
//!
//! Validity: small motions about the trim at rest; the longitudinal coupling (weak at a
//! symmetric trim, a few per cent under the 0.1 m CoM offset) and the actuators' lag are left
//! out of the design and kept in the simulation, whose modes (`maglaunch modes`) show the
//! closed loop as flown. WARNING: full state feedback of true states (no observer, no noise).

use crate::launch::CartDynamics;
use crate::wrench::Wrench;
use nalgebra::{Complex, DMatrix, SMatrix, SVector, Vector3};

/// The minimal-state indices of the lateral block: y, dtheta_x, dtheta_z, v, p, r.
pub const LATERAL_STATES: [usize; 6] = [1, 3, 5, 7, 9, 11];

pub use crate::models::stabiliser::Gain;

/// What the design asks for (Bryson's rule).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LqrWeights {
    pub offset_m: f64,
    pub roll_rad: f64,
    pub yaw_rad: f64,
    pub force_n: f64,
}

/// A finished design.
#[derive(Debug, Clone, PartialEq)]
pub struct LqrDesign {
    pub gain: Gain,
    /// Eigenvalues of the lateral block `A - B K`.
    pub closed_loop_poles: Vec<Complex<f64>>,
    pub iterations: usize,
}

/// The PD law as a gain on the lateral state (for actuators at body x `x_k`):
/// `F_k = -(kp (y + x_k psi) + kd (y' + x_k r))`.
pub fn pd_gain(kp_n_m: f64, kd_n_s_m: f64, points_x_m: [f64; 2]) -> Gain {
    let row = |x: f64| [kp_n_m, 0.0, kp_n_m * x, kd_n_s_m, 0.0, kd_n_s_m * x];
    Gain::from_row_slice(&[row(points_x_m[0]), row(points_x_m[1])].concat())
}

/// The lateral block of the cart's linearisation, and the input matrix of the two actuator
/// points, at the trim `y0` (full state).
pub fn lateral_model(
    d: &CartDynamics,
    a_full: &DMatrix<f64>,
    y0: &[f64],
    points_b_m: &[Vector3<f64>; 2],
) -> (SMatrix<f64, 6, 6>, SMatrix<f64, 6, 2>) {
    let a = SMatrix::<f64, 6, 6>::from_fn(|i, j| a_full[(LATERAL_STATES[i], LATERAL_STATES[j])]);
    let q = crate::frames::attitude_from_components(&y0[3..7]);
    let mut b = SMatrix::<f64, 6, 2>::zeros();
    for (k, p) in points_b_m.iter().enumerate() {
        let f_b = q.inverse() * Vector3::new(0.0, 1.0, 0.0);
        let load = Wrench { force_n: f_b, moment_n_m: p.cross(&f_b) };
        let (v_dot, w_dot) = d.cart.mass.accelerations(&Vector3::zeros(), &Vector3::zeros(), &load);
        // Minimal state rows 7 (v) and 9, 11 (p, r) of the lateral block.
        b[(3, k)] = v_dot.y;
        b[(4, k)] = w_dot.x;
        b[(5, k)] = w_dot.z;
    }
    (a, b)
}

fn max_real_part(m: &SMatrix<f64, 6, 6>) -> f64 {
    m.complex_eigenvalues().iter().map(|l| l.re).fold(f64::NEG_INFINITY, f64::max)
}

/// Solves `Ac^T P + P Ac = -C` for symmetric `P` (Kronecker form).
fn lyapunov(ac: &SMatrix<f64, 6, 6>, c: &SMatrix<f64, 6, 6>) -> Option<SMatrix<f64, 6, 6>> {
    let n = 6;
    let mut m = DMatrix::zeros(n * n, n * n);
    let at = ac.transpose();
    // vec(At P) = (I (x) At) vec(P); vec(P Ac) = (Ac^T (x) I) vec(P); column-major vec.
    for i in 0..n {
        for j in 0..n {
            for k in 0..n {
                m[(i + j * n, k + j * n)] += at[(i, k)];
                m[(i + j * n, i + k * n)] += ac[(k, j)];
            }
        }
    }
    let rhs = DMatrix::from_iterator(n * n, 1, (-c).iter().copied());
    let x = m.lu().solve(&rhs)?;
    let p = SMatrix::<f64, 6, 6>::from_iterator(x.iter().copied());
    Some((p + p.transpose()) * 0.5)
}

/// The LQR gains for `x' = A x + B u` by Kleinman's iteration from `k0` (which must make
/// `A - B k0` stable).
pub fn design(
    a: &SMatrix<f64, 6, 6>,
    b: &SMatrix<f64, 6, 2>,
    w: &LqrWeights,
    k0: &Gain,
) -> Result<LqrDesign, String> {
    let q = SMatrix::<f64, 6, 6>::from_diagonal(&SVector::<f64, 6>::from_row_slice(&[
        w.offset_m.powi(-2),
        w.roll_rad.powi(-2),
        w.yaw_rad.powi(-2),
        0.0,
        0.0,
        0.0,
    ]));
    let r = nalgebra::Matrix2::identity() * w.force_n.powi(-2);
    let r_inv = nalgebra::Matrix2::identity() * w.force_n.powi(2);
    let start = max_real_part(&(a - b * k0));
    if start >= 0.0 {
        return Err(format!(
            "the PD gains (kp_n_m, kd_n_s_m) the LQR iteration starts from do not stabilise the cart's lateral motion (largest real part {start:.3e} 1/s): raise them"
        ));
    }
    let mut k = *k0;
    for iteration in 1..=60 {
        let ac = a - b * k;
        let p = lyapunov(&ac, &(q + k.transpose() * r * k)).ok_or("a singular Lyapunov equation")?;
        let next = r_inv * b.transpose() * p;
        let change = (next - k).norm();
        k = next;
        if change <= 1e-10 * k.norm().max(1.0) {
            let poles = (a - b * k).complex_eigenvalues().iter().copied().collect();
            return Ok(LqrDesign { gain: k, closed_loop_poles: poles, iterations: iteration });
        }
    }
    Err("the LQR iteration did not converge in 60 steps".into())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn analytic_lqr_of_a_double_integrator_is_the_closed_form() {
        // x'' = u/m on the first state pair, the rest decoupled and stable: for
        // J = int x^2 / y0^2 + u^2 / F^2, the gain is k_p = F / y0, k_d = sqrt(2 m k_p).
        let m = 2.0;
        let mut a = SMatrix::<f64, 6, 6>::zeros();
        a[(0, 3)] = 1.0;
        for (i, j) in [(1, 4), (2, 5)] {
            a[(i, j)] = 1.0;
            a[(j, i)] = -100.0;
            a[(j, j)] = -5.0;
        }
        let mut b = SMatrix::<f64, 6, 2>::zeros();
        b[(3, 0)] = 1.0 / m;
        let w = LqrWeights { offset_m: 0.01, roll_rad: 1e9, yaw_rad: 1e9, force_n: 4.0 };
        let k0 = pd_gain(100.0, 20.0, [0.0, 0.0]);
        let d = design(&a, &b, &w, &k0).unwrap();
        let kp = 4.0 / 0.01;
        assert!((d.gain[(0, 0)] / kp - 1.0).abs() < 1e-8, "{}", d.gain);
        assert!((d.gain[(0, 3)] / (2.0 * m * kp).sqrt() - 1.0).abs() < 1e-8, "{}", d.gain);
        assert!(d.gain.row(1).norm() < 1e-9, "the second input does nothing: no gain");
        // A start that does not stabilise is refused.
        assert!(design(&a, &b, &w, &Gain::zeros()).is_err());
    }
}
