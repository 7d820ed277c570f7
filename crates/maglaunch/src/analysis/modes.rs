//! Trim and modes: of the cart (the static equilibrium under its loads: gaps, pitch and roll
//! from its CoM offset) and of the UAV alone (its trimmed, wings-level steady glide), the
//! dynamics linearised there, and each mode's frequency, damping and dominant motion.
//!
//! **Trim.** Unknowns: lateral position `y`, height (`z`, down), roll, pitch, yaw, and the
//! states the models own (a thrust lag's applied thrust); fixed: `x`, zero velocities and
//! rates. Residuals: the track-frame lateral and vertical accelerations of the reference
//! point, the three angular accelerations, and the models' state derivatives. The track-wise
//! acceleration is left free: a driven cart has no static equilibrium along the track, and
//! its trim is then the quasi-steady attitude under the thrust (`--at T` picks the thrust).
//! Newton's method with a finite-difference Jacobian solved by SVD (directions with no
//! restoring force, e.g. yaw on a closed-form law, stay where they start).
//!
//! **UAV trim.** Unknowns: airspeed `V`, angle of attack `alpha` and pitch `theta` (flight
//! path `gamma = theta - alpha`), wings level, no sideslip, no rates, at the free flight's
//! start height; residuals: the body accelerations `u'`, `w'` and `q'`. The modes are named
//! the aircraft way from their eigenvectors (longitudinal: `u/V`, `w/V`, `theta`, `q/|lambda|`;
//! lateral: `v/V`, `phi`, `psi`, `p/|lambda|`, `r/|lambda|`): the faster longitudinal
//! oscillation is the short period, the slower the phugoid; the lateral oscillation the Dutch
//! roll; the fastest lateral real root the roll subsidence, the slowest the spiral.
//!
//! **Linearisation.** Minimal state `x = [r_t (3), dtheta (3), v_b (3), w_b (3), model
//! states]` with the attitude `q = q_trim (x) exp(dtheta)` (a rotation vector in body axes,
//! not the quaternion's four components, whose unit norm would add a spurious mode); at the
//! trim (`w = 0`) `dtheta' = w` to first order. `A = df/dx` by central differences of the
//! full RHS, steps 1e-7 (m, rad) and 1e-6 (m/s, rad/s).
//!
//! **Modes.** The eigenvalues of `A` (Schur); each complex pair is one oscillatory mode with
//! `f = |Im lambda| / 2 pi` and `zeta = -Re lambda / |lambda|`; a real eigenvalue is a
//! subsidence (time constant `-1 / lambda`) or, near zero, a neutral direction (the cart's
//! position along the track, free in the model). The eigenvector (inverse iteration) says
//! which motion dominates: its displacement parts as lengths, surge `x`, sway `y`, heave `z`,
//! roll `phi * half-gauge`, pitch `theta * half-wheelbase`, yaw `psi * half-wheelbase` (each
//! angle as the motion it gives at the supports).
//!
//! Units SI; frequencies in Hz. Validity: small motions about the trim; where the support
//! law is not smooth (contact, a support off the field table) the linearisation means nothing.
//!
//! **Under an autopilot** (a UAV with `[uav.autopilot]`, flying alone or, for a takeoff, the
//! UAV after its release): the trim is the steady flight the autopilot holds
//! ([`controlled_trim`]: level at its altitude target, wings level on its heading, at its
//! airspeed target), the actuators at their commands and the integrals holding them; the
//! state adds the four actuator deflections and the four integrals (20 in all), and the
//! modes are the closed loop's. Each loop is also broken at its actuator's input (elevator;
//! aileron; rudder with a yaw damper; throttle with an airspeed hold), linearised with that
//! input and the autopilot's command as output, and its gain and phase margins reported
//! (`control::margins`). Modes whose eigenvector lies mostly in the actuators or the
//! integrals are named `actuator` and `integral`. The autopilot's engagement is taken as done
//! (the trim time is at least its engagement) and its loops unsaturated (a trim that needs a
//! saturated loop is refused).
//!
//! **A takeoff without an autopilot**: the attached assembly's (the cart carrying the UAV,
//! one rigid body with the combined mass and inertia, the UAV's aerodynamics on the mount),
//! trimmed and linearised as the cart alone is: at rest (zero velocities, so the UAV's lift
//! is that of the wind alone) under the thrust and wind at `--at`.
//!
//! WARNING: the assembly's trim is static: at speed the UAV's lift unloads the supports
//! (the gaps grow as the airspeed does), which this trim does not follow; the modes at a
//! given airspeed need a run's state, not a trim.

use crate::body::BODY_STATE_LEN;
pub use crate::control::linear::Trim;
use crate::control::linear::{
    controlled_trim, glide_trim, linearise, linearise_io, minimal_rhs, trim, SisoModel, TrimError,
};
use crate::control::margins::margins;
pub use crate::control::margins::LoopMargins;
use crate::launch::free_flight::FreeFlight;
use crate::launch::free_flight::CONTROLLED_STATE_LEN;
use crate::launch::{CartDynamics, Plan, Simulation, CART_STATE_LEN};
use nalgebra::{Complex, DMatrix, DVector, Vector3};
use serde::Serialize;

/// Why modes cannot be computed.
#[derive(Debug, thiserror::Error)]
pub enum ModesError {
    #[error(
        "`{0}` is a landing: its approach descends and its cart tracks the UAV, with no steady state to linearise about (the cart's modes: the scenario without [uav] and [landing]; the UAV's: a free flight holding altitude_m)"
    )]
    Landing(String),
    #[error(transparent)]
    NoTrim(#[from] TrimError),
    #[error(
        "the linearised dynamics have no eigenvalues (the Schur decomposition did not converge: the Jacobian has non-finite or extreme entries; check the stiffness, damping and gain values of the scenario)"
    )]
    NoEigenvalues,
}

/// One mode of the linearised cart.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Mode {
    /// `oscillatory`, `subsidence` (real, decaying), `divergence` (real, growing) or `neutral`.
    pub kind: &'static str,
    pub eigenvalue_re: f64,
    pub eigenvalue_im: f64,
    /// Damped frequency `|Im lambda| / 2 pi`.
    pub frequency_hz: f64,
    /// Undamped natural frequency `|lambda| / 2 pi`.
    pub natural_frequency_hz: f64,
    pub damping_ratio: f64,
    /// `-1 / Re lambda` for a real mode.
    pub time_constant_s: Option<f64>,
    /// The motions that make up at least 10 % of the mode's displacement, largest first.
    pub dominant: Vec<(String, f64)>,
    /// The aircraft name of a UAV mode (`short_period`, `phugoid`, `dutch_roll`,
    /// `roll_subsidence`, `spiral`, `height`, ...); `None` for the cart's.
    pub name: Option<&'static str>,
}

impl Mode {
    /// The largest motion: `heave`, `pitch`, `roll`, `sway`, `yaw` or `surge`.
    pub fn main_motion(&self) -> &str {
        self.dominant.first().map_or("", |(n, _)| n.as_str())
    }
}

/// The trim, the linear model and its modes.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModesReport {
    pub scenario: String,
    pub trim: Trim,
    pub modes: Vec<Mode>,
    /// The state matrix, row-major, minimal state order (see the module docs).
    pub state_names: Vec<String>,
    pub a_matrix: Vec<Vec<f64>>,
    /// The minimal state's rate at the trim itself (the glide's descent, a driven cart's
    /// track-wise acceleration; zero for a cart at rest): the linear model is
    /// `x' = drift + A x`.
    pub drift: Vec<f64>,
    /// The full state at the trim (the run's state layout: body, then the models' states).
    pub trim_state: Vec<f64>,
    /// Under an autopilot: each loop broken at its actuator's input, with its margins.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub loops: Vec<LoopMargins>,
}

impl ModesReport {
    /// The report of `sim`'s trim (and its full state), its linear model `a` with
    /// `drift`, its modes and, under an autopilot, its loops.
    fn new(
        sim: &Simulation,
        (trim, trim_state): (Trim, Vec<f64>),
        modes: Vec<Mode>,
        state_names: Vec<String>,
        a: &DMatrix<f64>,
        drift: Vec<f64>,
        loops: Vec<LoopMargins>,
    ) -> Self {
        let a_matrix = (0..a.nrows()).map(|i| a.row(i).iter().copied().collect()).collect();
        Self { scenario: sim.name.clone(), trim, modes, state_names, a_matrix, drift, trim_state, loops }
    }
}

/// Trim, linearise and analyse the cart of `sim` at time `at_t_s` (for its thrust and wind).
pub fn modes(sim: &Simulation, at_t_s: f64) -> Result<ModesReport, ModesError> {
    if let Some(f) = controlled_uav(sim) {
        return controlled_modes(sim, f, at_t_s);
    }
    let d = match &sim.plan {
        Plan::Cart(d) => d,
        Plan::FreeFlight(f) => return uav_modes(sim, f, at_t_s),
        // Before the release: the cart carrying the UAV, one rigid assembly.
        Plan::Takeoff(t) => t.assembly(),
        Plan::Landing(_) => return Err(ModesError::Landing(sim.name.clone())),
    };
    let trim_state = trim(d, &sim.initial_state, at_t_s)?;
    let (trim_report, y0) = trim_state;
    let rhs = |y: &[f64], dy: &mut [f64]| d.rhs_slice(at_t_s, y, dy);
    let a = linearise(&rhs, &y0);
    let drift = minimal_rhs(&rhs, &y0, &vec![0.0; y0.len() - 1]);
    let modes = modes_of(&a, &|v| cart_motions(v, d))?;
    let mut names: Vec<String> =
        ["x", "y", "z", "dtheta_x", "dtheta_y", "dtheta_z", "u", "v", "w", "p", "q", "r"]
            .map(String::from)
            .to_vec();
    names.extend((CART_STATE_LEN..d.state_len()).map(|i| format!("model_state_{}", i - CART_STATE_LEN)));
    Ok(ModesReport::new(sim, (trim_report, y0.to_vec()), modes, names, &a, drift, Vec::new()))
}

/// An eigenvector of `a` for the eigenvalue `lambda`, by inverse iteration.
fn eigenvector(a: &DMatrix<f64>, lambda: Complex<f64>) -> DVector<Complex<f64>> {
    let n = a.nrows();
    let shift = lambda + Complex::new(1e-9 * lambda.norm().max(1e-6), 1e-9 * lambda.norm().max(1e-6));
    let m = DMatrix::from_fn(n, n, |i, j| {
        Complex::new(a[(i, j)], 0.0) - if i == j { shift } else { Complex::new(0.0, 0.0) }
    });
    let lu = m.lu();
    let mut v = DVector::from_fn(n, |i, _| Complex::new(1.0 + 0.1 * i as f64, 0.05 * i as f64));
    for _ in 0..4 {
        let Some(next) = lu.solve(&v) else { break };
        let norm = next.norm();
        if !(norm.is_finite() && norm > 0.0) {
            break;
        }
        v = next / Complex::new(norm, 0.0);
    }
    v
}

/// The displacement motions of an eigenvector, as lengths at the supports.
fn cart_motions(v: &DVector<Complex<f64>>, d: &CartDynamics) -> Vec<(String, f64)> {
    let arms = d.cart.supports_b_m();
    let half_wheelbase = arms.iter().map(|p| p.x.abs()).fold(0.0, f64::max);
    let half_gauge = arms.iter().map(|p| p.y.abs()).fold(0.0, f64::max);
    let parts = [
        ("surge", v[0].norm()),
        ("sway", v[1].norm()),
        ("heave", v[2].norm()),
        ("roll", v[3].norm() * half_gauge),
        ("pitch", v[4].norm() * half_wheelbase),
        ("yaw", v[5].norm() * half_wheelbase),
    ];
    shares(&parts)
}

/// Each part's share of the squared total, those of at least 10 %, largest first.
fn shares(parts: &[(&str, f64)]) -> Vec<(String, f64)> {
    let total: f64 = parts.iter().map(|(_, a)| a * a).sum::<f64>().max(f64::MIN_POSITIVE);
    let mut out: Vec<(String, f64)> =
        parts.iter().map(|(n, a)| ((*n).to_owned(), a * a / total)).filter(|(_, s)| *s >= 0.1).collect();
    out.sort_by(|a, b| b.1.total_cmp(&a.1));
    out
}

type Motions<'a> = dyn Fn(&DVector<Complex<f64>>) -> Vec<(String, f64)> + 'a;

fn modes_of(a: &DMatrix<f64>, motions: &Motions<'_>) -> Result<Vec<Mode>, ModesError> {
    let eig = a.clone().try_schur(1e-14, 10_000).ok_or(ModesError::NoEigenvalues)?.complex_eigenvalues();
    // A scale for "near zero": the largest eigenvalue's size.
    let scale = eig.iter().map(|l| l.norm()).fold(0.0, f64::max).max(1e-12);
    let mut modes = Vec::new();
    for l in eig.iter().filter(|l| l.im >= 0.0) {
        let neutral = l.norm() < 1e-7 * scale;
        let oscillatory = l.im > 1e-9 * scale;
        let v = eigenvector(a, *l);
        let kind = match (neutral, oscillatory) {
            (true, _) => "neutral",
            (false, true) => "oscillatory",
            (false, false) if l.re < 0.0 => "subsidence",
            (false, false) => "divergence",
        };
        modes.push(Mode {
            kind,
            eigenvalue_re: l.re,
            eigenvalue_im: l.im,
            frequency_hz: l.im / (2.0 * std::f64::consts::PI),
            natural_frequency_hz: l.norm() / (2.0 * std::f64::consts::PI),
            damping_ratio: if neutral { 0.0 } else { -l.re / l.norm() },
            time_constant_s: (!oscillatory && !neutral).then(|| -1.0 / l.re),
            dominant: motions(&v),
            name: None,
        });
    }
    modes.sort_by(|a, b| {
        (a.kind == "neutral")
            .cmp(&(b.kind == "neutral"))
            .then(b.frequency_hz.total_cmp(&a.frequency_hz).reverse())
    });
    Ok(modes)
}

/// A UAV eigenvector's motions as angles: speed `u/V`, `alpha ~ w/V`, `beta ~ v/V`, the
/// attitude angles, and the rates as the angle they sweep in `1/|lambda|`.
fn uav_motions(v: &DVector<Complex<f64>>, speed: f64, lambda: f64) -> Vec<(String, f64)> {
    let l = lambda.max(1e-9);
    shares(&[
        ("speed", v[6].norm() / speed),
        ("alpha", v[8].norm() / speed),
        ("pitch", (v[4].norm()).max(v[10].norm() / l)),
        ("beta", v[7].norm() / speed),
        ("roll", (v[3].norm()).max(v[9].norm() / l)),
        ("yaw", (v[5].norm()).max(v[11].norm() / l)),
        ("height", v[2].norm() / speed * l),
    ])
}

/// Names the UAV's modes the aircraft way (see the module docs); under an autopilot first
/// those of its actuators and integrals.
fn name_uav_modes(modes: &mut [Mode]) {
    for m in modes.iter_mut() {
        m.name = match m.main_motion() {
            "actuators" => Some("actuator"),
            "integrals" => Some("integral"),
            _ => None,
        };
    }
    let named = |m: &Mode| m.name.is_some();
    let longitudinal = |m: &Mode| {
        m.dominant
            .iter()
            .filter(|(n, _)| ["speed", "alpha", "pitch", "height"].contains(&n.as_str()))
            .map(|(_, s)| s)
            .sum::<f64>()
            >= 0.5
    };
    let mut osc_lon: Vec<usize> = (0..modes.len())
        .filter(|&i| !named(&modes[i]) && modes[i].kind == "oscillatory" && longitudinal(&modes[i]))
        .collect();
    osc_lon.sort_by(|&a, &b| modes[b].natural_frequency_hz.total_cmp(&modes[a].natural_frequency_hz));
    if let Some(&i) = osc_lon.first() {
        modes[i].name = Some(if osc_lon.len() > 1 { "short_period" } else { "phugoid" });
    }
    if let Some(&i) = osc_lon.get(1) {
        modes[i].name = Some("phugoid");
    }
    for m in modes.iter_mut().filter(|m| m.kind == "oscillatory" && m.name.is_none()) {
        m.name = Some(if longitudinal(m) { "longitudinal" } else { "dutch_roll" });
    }
    let mut real_lat: Vec<usize> = (0..modes.len())
        .filter(|&i| {
            !named(&modes[i])
                && matches!(modes[i].kind, "subsidence" | "divergence")
                && !longitudinal(&modes[i])
        })
        .collect();
    real_lat.sort_by(|&a, &b| modes[b].eigenvalue_re.abs().total_cmp(&modes[a].eigenvalue_re.abs()));
    if let Some(&i) = real_lat.first() {
        modes[i].name = Some("roll_subsidence");
    }
    if real_lat.len() > 1 {
        let i = real_lat[real_lat.len() - 1];
        modes[i].name = Some("spiral");
    }
    for m in modes.iter_mut().filter(|m| m.name.is_none()) {
        m.name = Some(match m.kind {
            "neutral" => "neutral",
            _ if longitudinal(m) => "height",
            _ => "lateral",
        });
    }
}

fn uav_modes(sim: &Simulation, f: &FreeFlight, at_t_s: f64) -> Result<ModesReport, ModesError> {
    let (trim, y0) = glide_trim(f, &sim.initial_state, at_t_s)?;
    let speed = Vector3::new(y0[7], y0[8], y0[9]).norm();
    let rhs = |y: &[f64], dy: &mut [f64]| f.rhs_slice(at_t_s, y, dy);
    let a = linearise(&rhs, &y0);
    let drift = minimal_rhs(&rhs, &y0, &[0.0; 12]);
    let mut modes = modes_of(&a, &|v| uav_motions(v, speed, eigenvalue_size(&a, v)))?;
    name_uav_modes(&mut modes);
    let names = ["x", "y", "z", "dtheta_x", "dtheta_y", "dtheta_z", "u", "v", "w", "p", "q", "r"]
        .map(String::from)
        .to_vec();
    Ok(ModesReport::new(sim, (trim, y0.to_vec()), modes, names, &a, drift, Vec::new()))
}

/// The minimal state's names of a UAV (12), with flight control's eight after them.
fn uav_state_names(controlled: bool) -> Vec<String> {
    let mut names: Vec<String> =
        ["x", "y", "z", "dtheta_x", "dtheta_y", "dtheta_z", "u", "v", "w", "p", "q", "r"]
            .map(String::from)
            .to_vec();
    if controlled {
        names.extend(
            ["elevator", "aileron", "rudder", "throttle"]
                .iter()
                .chain(&["pitch_integral", "roll_integral", "altitude_integral", "airspeed_integral"])
                .map(|s| (*s).to_owned()),
        );
    }
    names
}

/// The autopilot's loops worth breaking: `(channel index, name)`.
fn active_loops(f: &FreeFlight) -> Vec<(usize, &'static str)> {
    let ap = f.control.expect("a controlled UAV").autopilot;
    let mut loops = vec![(0, "elevator"), (1, "aileron")];
    if ap.yaw_damper != 0.0 {
        loops.push((2, "rudder"));
    }
    if ap.airspeed.is_some() {
        loops.push((3, "throttle"));
    }
    loops
}

/// The UAV under its autopilot: the steady flight it holds, the closed loop's modes, and each
/// loop broken at its actuator (see the module docs).
fn controlled_modes(sim: &Simulation, f: &FreeFlight, at_t_s: f64) -> Result<ModesReport, ModesError> {
    let t_s = at_t_s.max(f.engage_s());
    let (trim, y0) = controlled_trim(f, &controlled_start(sim, f), t_s)?;
    let speed = trim.airspeed_m_s.unwrap_or(1.0);
    let rhs = |y: &[f64], dy: &mut [f64]| f.rhs_slice(t_s, y, dy);
    let a = linearise(&rhs, &y0);
    let drift = minimal_rhs(&rhs, &y0, &vec![0.0; y0.len() - 1]);
    let mut modes = modes_of(&a, &|v| controlled_motions(v, speed, eigenvalue_size(&a, v)))?;
    name_uav_modes(&mut modes);
    let loops =
        active_loops(f).into_iter().map(|(k, name)| margins(name, &broken_loop(f, t_s, &y0, k))).collect();
    Ok(ModesReport::new(sim, (trim, y0), modes, uav_state_names(true), &a, drift, loops))
}

/// The size of the eigenvalue the eigenvector `v` of `a` belongs to: `|A v| / |v|`.
fn eigenvalue_size(a: &DMatrix<f64>, v: &DVector<Complex<f64>>) -> f64 {
    let av = a.map(|x| Complex::new(x, 0.0)) * v;
    av.norm() / v.norm().max(f64::MIN_POSITIVE)
}

/// The UAV under an autopilot in `sim`: a free flight's, or a takeoff's after release.
pub(crate) fn controlled_uav(sim: &Simulation) -> Option<&FreeFlight> {
    match &sim.plan {
        Plan::FreeFlight(f) if f.control.is_some() => Some(f),
        Plan::Takeoff(t) if t.alone().control.is_some() => Some(t.alone()),
        _ => None,
    }
}

/// The loop of channel `k` broken at its actuator's input, linearised at the trim `y0`: input
/// the actuator's command (about the trim deflection), output the autopilot's command.
fn broken_loop(f: &FreeFlight, t_s: f64, y0: &[f64], k: usize) -> SisoModel {
    let io = |y: &[f64], u: f64, dy: &mut [f64]| {
        let commands = f.rhs_loop_broken(t_s, y, dy, k, u).expect("a controlled UAV");
        commands.to_array()[k]
    };
    linearise_io(&io, y0, y0[BODY_STATE_LEN + k])
}

/// The controlled UAV's state the trim starts from: its body state (below), the actuators at
/// their trims, the integrals at zero.
fn controlled_start(sim: &Simulation, f: &FreeFlight) -> [f64; CONTROLLED_STATE_LEN] {
    f.initial_state::<CONTROLLED_STATE_LEN>(&body_start(sim))
}

/// The UAV's body state the run starts from (a free flight's; a takeoff's UAV is trimmed at
/// its autopilot's targets, so only its heading and height matter, and those are the
/// autopilot's or the track's).
fn body_start(sim: &Simulation) -> [f64; BODY_STATE_LEN] {
    let mut body = [0.0; BODY_STATE_LEN];
    let n = sim.initial_state.len().min(BODY_STATE_LEN);
    body[..n].copy_from_slice(&sim.initial_state[..n]);
    body
}

/// A controlled UAV's eigenvector motions: the body's as [`uav_motions`], the actuators' and
/// the integrals' as the size of their parts (rad of deflection, and the integrals in their
/// loops' output units).
fn controlled_motions(v: &DVector<Complex<f64>>, speed: f64, lambda: f64) -> Vec<(String, f64)> {
    let part = |r: std::ops::Range<usize>| r.map(|i| v[i].norm_sqr()).sum::<f64>().sqrt();
    let body = uav_motions(v, speed, lambda);
    let body_size = v.rows(0, 12).norm();
    let (act, int) = (part(12..16), part(16..20));
    let total = (body_size * body_size + act * act + int * int).max(f64::MIN_POSITIVE);
    if act * act / total >= 0.5 {
        return vec![("actuators".into(), act * act / total)];
    }
    if int * int / total >= 0.5 {
        return vec![("integrals".into(), int * int / total)];
    }
    body
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::margins::{closed, return_ratio};
    use crate::scenario::Scenario;

    #[test]
    fn analytic_each_broken_loop_closes_to_the_closed_loop_and_its_gain_margin_is_the_limit() {
        let sim = Scenario::load("takeoff-autopilot-calm", &[]).unwrap().build().unwrap();
        let Plan::Takeoff(tk) = &sim.plan else { panic!("a takeoff") };
        let f = tk.alone();
        let t_s = f.engage_s();
        let (_, y0) = controlled_trim(f, &controlled_start(&sim, f), t_s).unwrap();
        let a = linearise(&|y: &[f64], dy: &mut [f64]| f.rhs_slice(t_s, y, dy), &y0);
        let mut limits_checked = 0;
        for (k, name) in active_loops(f) {
            let m = broken_loop(f, t_s, &y0, k);
            // Closing the broken loop (u = y) gives back the closed loop's Jacobian.
            let diff = (closed(&m) - &a).abs().max();
            assert!(diff < 1e-6 * a.abs().max(), "{name}: {diff}");
            // The loop's gain raised by its gain margin puts a closed-loop pole on the
            // imaginary axis at the phase crossover.
            let r = margins(name, &m);
            if let (Some(gm_db), Some(w)) = (r.gain_margin_db, r.phase_crossover_rad_s) {
                let gain = 10f64.powf(gm_db / 20.0);
                let l = return_ratio(&m, w) * gain;
                assert!((l.re + 1.0).abs() < 1e-9 && l.im.abs() < 1e-9, "{name}: {l}");
                let scaled = SisoModel { b: m.b.clone() * gain, d: m.d * gain, ..m.clone() };
                let eig = closed(&scaled).complex_eigenvalues();
                let on_axis = eig.iter().any(|p| p.re.abs() < 1e-6 * w && (p.im.abs() - w).abs() < 1e-6 * w);
                assert!(on_axis, "{name}: no pole at +-{w}j in {eig}");
                limits_checked += 1;
            }
        }
        assert!(limits_checked >= 1, "the roll loop has a finite gain margin");
    }
}
