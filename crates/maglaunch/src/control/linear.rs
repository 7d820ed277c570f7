//! Trims and linearisations, below the analyses and the scenario builder that use them
//! (`analysis::modes`, the stabiliser's LQR design): the cart's static equilibrium and the
//! UAV's steady glide by Newton's method, and the Jacobian of a body's right-hand side on a
//! minimal state (see `analysis::modes` for the method and its checks).

use crate::body::BODY_STATE_LEN;
use crate::launch::free_flight::{FreeFlight, CONTROLLED_STATE_LEN};
use crate::launch::{CartDynamics, CART_STATE_LEN};
use crate::models::actuators::Channels;
use maglaunch_ode::OdeSystem;
use nalgebra::{DMatrix, DVector, UnitQuaternion, Vector3};
use serde::Serialize;

/// No (levitated) equilibrium was found.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TrimError {
    #[error("no trim found: after {iterations} Newton iterations the largest residual acceleration is {residual:e} (m/s^2 or rad/s^2)")]
    NoConvergence { iterations: usize, residual: f64 },
    /// The equilibrium has a support at or below the rails: not a levitated trim (the
    /// support law there is the model's extrapolation, and a run strikes the rails).
    #[error(
        "no levitated trim: the equilibrium found has support gaps of {} mm (fl, fr, rl, rr), not all above the rails' contact clearance of {} mm; the supports cannot hold the cart clear of the rails (check the masses, the centre of mass and the levitation)",
        gaps_m.map(|g| format!("{:.3}", g * 1e3)).join(", "),
        clearance_m * 1e3
    )]
    Grounded { gaps_m: [f64; 4], clearance_m: f64 },
    /// The autopilot's steady flight needs a command outside its loop's limits.
    #[error("no trim under the autopilot: {0} (check its targets, limits and the propulsion)")]
    Unholdable(&'static str),
}

/// The equilibrium found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Trim {
    pub at_t_s: f64,
    pub lateral_m: f64,
    /// Height of the reference point above the magnets (up).
    pub height_m: f64,
    pub roll_rad: f64,
    pub pitch_rad: f64,
    pub yaw_rad: f64,
    /// Support gaps fl, fr, rl, rr.
    pub gaps_m: [f64; 4],
    /// Largest residual acceleration left.
    pub residual: f64,
    pub iterations: usize,
    /// Acceleration along the track (the thrust's; not a residual).
    pub track_accel_m_s2: f64,
    /// The UAV's trimmed airspeed and angle of attack (its flight path is `pitch - alpha`).
    pub airspeed_m_s: Option<f64>,
    pub alpha_rad: Option<f64>,
}

impl Trim {
    /// A UAV's wings-level trim at `t_s`: `(lateral, height)` position, `(pitch, yaw)`,
    /// `(airspeed, alpha)`, and Newton's `(residual, iterations)`; no supports.
    fn of_uav(
        t_s: f64,
        (lateral_m, height_m): (f64, f64),
        (pitch_rad, yaw_rad): (f64, f64),
        (airspeed_m_s, alpha_rad): (f64, f64),
        (residual, iterations): (f64, usize),
    ) -> Self {
        Self {
            at_t_s: t_s,
            lateral_m,
            height_m,
            roll_rad: 0.0,
            pitch_rad,
            yaw_rad,
            gaps_m: [f64::NAN; 4],
            residual,
            iterations,
            track_accel_m_s2: 0.0,
            airspeed_m_s: Some(airspeed_m_s),
            alpha_rad: Some(alpha_rad),
        }
    }
}

/// The cart's trim at `t_s` from `initial` and its linearisation there: `(A, trim state)`.
pub fn cart_linearisation(
    d: &CartDynamics,
    initial: &[f64],
    t_s: f64,
) -> Result<(DMatrix<f64>, Vec<f64>), TrimError> {
    let (_, y0) = trim(d, initial, t_s)?;
    let a = linearise(&|y: &[f64], dy: &mut [f64]| d.rhs_slice(t_s, y, dy), &y0);
    Ok((a, y0))
}

/// Full state from the trim unknowns `[y, z, roll, pitch, yaw, model states...]`.
fn trim_state(base: &[f64], unknowns: &[f64]) -> Vec<f64> {
    let mut y = base.to_vec();
    y[1] = unknowns[0];
    y[2] = unknowns[1];
    let q = UnitQuaternion::from_euler_angles(unknowns[2], unknowns[3], unknowns[4]);
    y[3..7].copy_from_slice(&[q.w, q.i, q.j, q.k]);
    y[7..13].fill(0.0);
    y[CART_STATE_LEN..].copy_from_slice(&unknowns[5..]);
    y
}

/// Residuals at a trim candidate: track-frame lateral and vertical accelerations, the angular
/// accelerations, the models' state derivatives.
fn trim_residual(d: &CartDynamics, t_s: f64, y: &[f64]) -> (Vec<f64>, f64) {
    let mut dy = vec![0.0; y.len()];
    d.rhs_slice(t_s, y, &mut dy);
    let q = crate::frames::attitude_from_components(&y[3..7]);
    let a_t = q * Vector3::new(dy[7], dy[8], dy[9]);
    let mut r = vec![a_t.y, a_t.z, dy[10], dy[11], dy[12]];
    r.extend_from_slice(&dy[CART_STATE_LEN..]);
    (r, a_t.x)
}

pub(crate) fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

/// Damped Newton's method on `residual(x) = 0` with a central-difference Jacobian (steps
/// `fd_step(j, x_j)`) solved by SVD (directions with no restoring force stay put); each step
/// is halved until the largest residual falls (the support law is strongly nonlinear).
/// Returns the solution, its largest residual and the iterations; `Err` above 1e-8 or NaN.
fn newton(
    residual: &dyn Fn(&[f64]) -> Vec<f64>,
    mut x: Vec<f64>,
    fd_step: &dyn Fn(usize, f64) -> f64,
    tol: f64,
) -> Result<(Vec<f64>, f64, usize), TrimError> {
    let n = x.len();
    let mut iterations = 0;
    let mut r = residual(&x);
    while max_abs(&r) > tol && iterations < 60 {
        iterations += 1;
        let mut jac = DMatrix::zeros(r.len(), n);
        for j in 0..n {
            let h = fd_step(j, x[j]);
            let (mut xp, mut xm) = (x.clone(), x.clone());
            xp[j] += h;
            xm[j] -= h;
            let (rp, rm) = (residual(&xp), residual(&xm));
            for i in 0..r.len() {
                jac[(i, j)] = (rp[i] - rm[i]) / (2.0 * h);
            }
        }
        if !jac.iter().all(|v| v.is_finite()) {
            // A model with no answer near `x` (nalgebra's SVD does not return on NaN).
            break;
        }
        let svd = jac.svd(true, true);
        let smax = svd.singular_values.max();
        let Ok(step) = svd.solve(&DVector::from_column_slice(&r), 1e-9 * smax.max(f64::MIN_POSITIVE)) else {
            break;
        };
        let (current, mut lambda) = (max_abs(&r), 1.0);
        loop {
            let cand: Vec<f64> = x.iter().zip(step.iter()).map(|(xi, s)| xi - lambda * s).collect();
            let rc = residual(&cand);
            if max_abs(&rc) < current || lambda < 1e-4 {
                x = cand;
                r = rc;
                break;
            }
            lambda *= 0.5;
        }
    }
    let res = max_abs(&r);
    // A NaN residual (a model with no answer there) is no trim either.
    if res.is_nan() || res > 1e-8 {
        return Err(TrimError::NoConvergence { iterations, residual: res });
    }
    Ok((x, res, iterations))
}

pub(crate) fn trim(d: &CartDynamics, initial: &[f64], t_s: f64) -> Result<(Trim, Vec<f64>), TrimError> {
    let n_extra = d.state_len() - CART_STATE_LEN;
    let mut base = vec![0.0; d.state_len()];
    base[..CART_STATE_LEN].copy_from_slice(&initial[..CART_STATE_LEN]);
    let e = crate::frames::EulerAngles::from_rotation(
        crate::frames::attitude_from_components(&initial[3..7]).to_rotation_matrix().matrix(),
    );
    let mut x: Vec<f64> = vec![initial[1], initial[2], e.roll_rad, e.pitch_rad, e.yaw_rad];
    x.extend(std::iter::repeat_n(0.0, n_extra));
    let fd_step = |j: usize, xj: f64| if j < 5 { 1e-8 } else { 1e-6 * xj.abs().max(1.0) };
    let (x, residual, iterations) =
        newton(&|x: &[f64]| trim_residual(d, t_s, &trim_state(&base, x)).0, x, &fd_step, 1e-10)?;
    let y = trim_state(&base, &x);
    let (_, track_accel_m_s2) = trim_residual(d, t_s, &y);
    let gaps = d.support_positions_m(&y).map(|(g, _)| g);
    let clearance_m = d.models.contact.clearance_m;
    if gaps.iter().any(|g| g.is_nan() || *g <= clearance_m) {
        return Err(TrimError::Grounded { gaps_m: gaps, clearance_m });
    }
    Ok((
        Trim {
            at_t_s: t_s,
            lateral_m: x[0],
            height_m: -x[1],
            roll_rad: x[2],
            pitch_rad: x[3],
            yaw_rad: x[4],
            gaps_m: gaps,
            residual,
            iterations,
            track_accel_m_s2,
            airspeed_m_s: None,
            alpha_rad: None,
        },
        y,
    ))
}

/// Full state at the minimal perturbation `dx` of the trim `y0`.
fn perturbed(y0: &[f64], dx: &[f64]) -> Vec<f64> {
    let mut y = y0.to_vec();
    for k in 0..3 {
        y[k] += dx[k];
    }
    let q0 = crate::frames::attitude_from_components(&y0[3..7]);
    let q = q0 * UnitQuaternion::from_scaled_axis(Vector3::new(dx[3], dx[4], dx[5]));
    y[3..7].copy_from_slice(&[q.w, q.i, q.j, q.k]);
    for k in 6..dx.len() {
        y[k + 1] += dx[k];
    }
    y
}

/// A body's right-hand side at a full state.
pub(crate) type Rhs<'a> = dyn Fn(&[f64], &mut [f64]) + 'a;

/// Minimal-state derivative at the perturbation `dx`: `[r', dtheta' = w, v', w', models']`.
pub(crate) fn minimal_rhs(rhs: &Rhs<'_>, y0: &[f64], dx: &[f64]) -> Vec<f64> {
    let y = perturbed(y0, dx);
    let mut dy = vec![0.0; y.len()];
    rhs(&y, &mut dy);
    minimal_derivative(&y, &dy)
}

/// The full state `y`'s derivative `dy` on the minimal state.
fn minimal_derivative(y: &[f64], dy: &[f64]) -> Vec<f64> {
    let mut f = Vec::with_capacity(y.len() - 1);
    f.extend_from_slice(&dy[..3]);
    f.extend_from_slice(&y[10..13]);
    f.extend_from_slice(&dy[7..13]);
    f.extend_from_slice(&dy[CART_STATE_LEN..]);
    f
}

pub(crate) fn linearise(rhs: &Rhs<'_>, y0: &[f64]) -> DMatrix<f64> {
    linearise_io(
        &|y: &[f64], _: f64, dy: &mut [f64]| {
            rhs(y, dy);
            0.0
        },
        y0,
        0.0,
    )
    .a
}

/// The UAV's trim unknowns `[V, alpha, theta]` as a full state at the start position.
fn glide_state(start: &[f64], x: &[f64]) -> [f64; 13] {
    let mut y = [0.0; 13];
    y[..3].copy_from_slice(&start[..3]);
    let q = UnitQuaternion::from_euler_angles(0.0, x[2], 0.0);
    y[3..7].copy_from_slice(&[q.w, q.i, q.j, q.k]);
    y[7] = x[0] * x[1].cos();
    y[9] = x[0] * x[1].sin();
    y
}

fn glide_residual(f: &FreeFlight, t_s: f64, y: &[f64; 13]) -> [f64; 3] {
    let mut dy = [0.0; 13];
    f.rhs(t_s, y, &mut dy);
    [dy[7], dy[9], dy[11]]
}

/// The trimmed steady glide (wings level) at the start height, by Newton's method.
pub(crate) fn glide_trim(f: &FreeFlight, start: &[f64], t_s: f64) -> Result<(Trim, [f64; 13]), TrimError> {
    let speed = Vector3::new(start[7], start[8], start[9]).norm().max(1.0);
    let e = crate::frames::EulerAngles::from_rotation(
        crate::frames::attitude_from_components(&start[3..7]).to_rotation_matrix().matrix(),
    );
    let fd_step = |_: usize, xj: f64| 1e-7 * xj.abs().max(1.0);
    let residual_of = |x: &[f64]| glide_residual(f, t_s, &glide_state(start, x)).to_vec();
    let (x, residual, iterations) = newton(&residual_of, vec![speed, 0.05, e.pitch_rad], &fd_step, 1e-11)?;
    let y = glide_state(start, &x);
    let attitude = (x[2], 0.0);
    let trim = Trim::of_uav(t_s, (y[1], -y[2]), attitude, (x[0], x[1]), (residual, iterations));
    Ok((trim, y))
}

/// The controlled UAV's trim unknowns `[V, alpha, elevator, throttle]` as its full state at
/// `height_m` (see [`controlled_trim`]), and why the autopilot cannot hold it, if it cannot
/// (a loop's output outside its limits).
fn controlled_state(f: &FreeFlight, t_s: f64, height_m: f64, x: &[f64]) -> (Vec<f64>, Option<&'static str>) {
    let c = f.control.expect("a controlled UAV");
    let ap = &c.autopilot;
    let (speed, alpha, elevator, throttle) = (x[0], x[1], x[2], x[3]);
    // Level with an altitude hold; otherwise the pitch hold's climb.
    let pitch = if ap.altitude.is_some() { alpha } else { ap.climb_pitch_rad };
    let yaw = ap.heading.map_or(0.0, |h| h.heading_rad);
    let q = UnitQuaternion::from_euler_angles(0.0, pitch, yaw);
    let air_b = Vector3::new(speed * alpha.cos(), 0.0, speed * alpha.sin());
    let v_b = air_b + q.inverse() * f.wind.velocity_t_m_s(t_s);
    let mut y = vec![0.0; CONTROLLED_STATE_LEN];
    y[2] = -height_m;
    y[3..7].copy_from_slice(&[q.w, q.i, q.j, q.k]);
    y[7..10].copy_from_slice(v_b.as_slice());
    let trim = &ap.trim;
    let d = Channels { elevator_rad: elevator, throttle, ..*trim };
    y[BODY_STATE_LEN..BODY_STATE_LEN + Channels::LEN].copy_from_slice(&d.to_array());
    // The integrals that hold the deflections with every error at zero: the pitch loop's
    // demand is its integral (through the elevator's sign), the altitude loop's pitch command
    // its integral, the airspeed loop's throttle above the trim its integral.
    let integrals = &mut y[BODY_STATE_LEN + Channels::LEN..];
    let mut outside = None;
    integrals[0] = ap.signs[0] * (elevator - trim.elevator_rad);
    if !(ap.pitch.min..=ap.pitch.max).contains(&integrals[0]) {
        outside = Some("the steady flight's elevator is outside the pitch loop's range");
    }
    if let Some((_, pid)) = &ap.altitude {
        integrals[2] = pitch;
        if !(pid.min..=pid.max).contains(&pitch) {
            outside = Some("the level-flight pitch is outside the altitude hold's pitch range");
        }
    }
    if let Some((_, pid)) = &ap.airspeed {
        integrals[3] = throttle - trim.throttle;
        if !(pid.min..=pid.max).contains(&integrals[3]) {
            outside = Some("the throttle that holds the airspeed is outside the airspeed loop's range");
        }
    }
    (y, outside)
}

/// The steady flight an autopilot holds, by Newton's method: wings level on its heading, at
/// its altitude target level (without one: climbing at the climb pitch, at `start`'s
/// height), at its airspeed target (without one: at the throttle trim); unknowns airspeed,
/// angle of attack, elevator and throttle; residuals the body accelerations `u'`, `w'`, `q'`
/// and the airspeed (or throttle) condition. The actuators sit at their commands and the
/// integrals hold them, so every state's rate but the position's is zero.
pub(crate) fn controlled_trim(
    f: &FreeFlight,
    start: &[f64],
    t_s: f64,
) -> Result<(Trim, Vec<f64>), TrimError> {
    let c = f.control.expect("a controlled UAV");
    let ap = &c.autopilot;
    if ap.approach.is_some() {
        return Err(TrimError::Unholdable(
            "an approach descends along its path, which is not a steady flight (linearise the UAV without [uav.autopilot.approach], holding altitude_m)",
        ));
    }
    let height_m = ap.altitude.map_or(-start[2], |(h, _)| h);
    let speed0 = ap.airspeed.map_or(Vector3::new(start[7], start[8], start[9]).norm().max(1.0), |(v, _)| v);
    let residual_of = |x: &[f64]| {
        let (y, _) = controlled_state(f, t_s, height_m, x);
        let mut dy = vec![0.0; y.len()];
        f.rhs_slice(t_s, &y, &mut dy);
        let last = match ap.airspeed {
            Some((v, _)) => x[0] - v,
            None => x[3] - ap.trim.throttle,
        };
        vec![dy[7], dy[9], dy[11], last]
    };
    let fd_step = |_: usize, xj: f64| 1e-7 * xj.abs().max(1.0);
    let x0 = vec![speed0, 0.05, ap.trim.elevator_rad, ap.trim.throttle];
    let (x, residual, iterations) = newton(&residual_of, x0, &fd_step, 1e-10)?;
    let (y, outside) = controlled_state(f, t_s, height_m, &x);
    if let Some(why) = outside {
        return Err(TrimError::Unholdable(why));
    }
    let e = crate::frames::EulerAngles::from_rotation(
        crate::frames::attitude_from_components(&y[3..7]).to_rotation_matrix().matrix(),
    );
    let attitude = (e.pitch_rad, e.yaw_rad);
    let trim = Trim::of_uav(t_s, (0.0, height_m), attitude, (x[0], x[1]), (residual, iterations));
    Ok((trim, y))
}

/// A right-hand side with one input and one output: `(y, u, dy) -> output`.
pub(crate) type RhsIo<'a> = dyn Fn(&[f64], f64, &mut [f64]) -> f64 + 'a;

/// A state-space model `x' = A x + B u`, `y = C x + D u` of one input and one output.
#[derive(Debug, Clone, PartialEq)]
pub struct SisoModel {
    pub a: DMatrix<f64>,
    pub b: DVector<f64>,
    pub c: DVector<f64>,
    pub d: f64,
}

/// The linearisation about `y0` of a system with one input `u` (about `u0`) and one output:
/// `rhs_io(y, u, dy)` writes the full state's derivative and returns the output. The state is
/// the minimal one of [`linearise`]; steps as there, and 1e-6 (of the input's unit) for `u`.
pub(crate) fn linearise_io(rhs_io: &RhsIo<'_>, y0: &[f64], u0: f64) -> SisoModel {
    let n = y0.len() - 1;
    let eval = |dx: &[f64], u: f64| {
        let y = perturbed(y0, dx);
        let mut dy = vec![0.0; y.len()];
        let out = rhs_io(&y, u, &mut dy);
        (minimal_derivative(&y, &dy), out)
    };
    let mut a = DMatrix::zeros(n, n);
    let mut c = DVector::zeros(n);
    for j in 0..n {
        let h = if j < 6 { 1e-7 } else { 1e-6 };
        let (mut dp, mut dm) = (vec![0.0; n], vec![0.0; n]);
        dp[j] = h;
        dm[j] = -h;
        let ((fp, op), (fm, om)) = (eval(&dp, u0), eval(&dm, u0));
        for i in 0..n {
            a[(i, j)] = (fp[i] - fm[i]) / (2.0 * h);
        }
        c[j] = (op - om) / (2.0 * h);
    }
    let h = 1e-6;
    let zero = vec![0.0; n];
    let ((fp, op), (fm, om)) = (eval(&zero, u0 + h), eval(&zero, u0 - h));
    let b = DVector::from_fn(n, |i, _| (fp[i] - fm[i]) / (2.0 * h));
    SisoModel { a, b, c, d: (op - om) / (2.0 * h) }
}
