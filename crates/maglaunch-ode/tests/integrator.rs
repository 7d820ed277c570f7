//! Integrator tests: exact solutions, measured convergence order of each method and of its
//! dense output, event times against closed form, discontinuities, errors, and SciPy.

mod problems;

use maglaunch_ode::{solve, Direction, EventSpec, Method, OdeError, OdeSystem, Options};
use problems::*;

const METHODS: [Method; 2] = [Method::Dopri5, Method::Dop853];

/// The order-measurement problem: exp(3 sin t), large enough derivatives that the errors of
/// the step sizes used sit between 1e-4 and 1e-11, far from round-off.
const PROBLEM: ExpSin = ExpSin(3.0);

/// Options that force a fixed step `h`: a huge atol accepts every step and the cap holds it.
fn fixed_step<const N: usize>(method: Method, h: f64) -> Options<N> {
    let mut o = Options::new(method, 1.0, 1e30).max_step(h);
    o.initial_step_s = Some(h);
    o
}

#[test]
fn analytic_exp_sin_matches_closed_form_at_tight_tolerance() {
    for m in METHODS {
        let sol = solve(&ExpSin(1.0), Options::new(m, 1e-11, 1e-13), 0.0, [1.0], 10.0, &[]).unwrap();
        let err = (sol.y[0] - ExpSin(1.0).exact(10.0)).abs();
        // Global error of a well-conditioned problem stays within ~100 x the local tolerance.
        assert!(err < 1e-9, "{}: {err:e}", m.name());
    }
}

/// Fits log(err) against log(h) over halvings of h; returns the slope.
fn observed_order(errors: &[(f64, f64)]) -> f64 {
    let n = errors.len() as f64;
    let xs: Vec<f64> = errors.iter().map(|e| e.0.ln()).collect();
    let ys: Vec<f64> = errors.iter().map(|e| e.1.ln()).collect();
    let (mx, my) = (xs.iter().sum::<f64>() / n, ys.iter().sum::<f64>() / n);
    let sxy: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = xs.iter().map(|x| (x - mx).powi(2)).sum();
    sxy / sxx
}

/// Worst error against the exact solution at `times`, integrating with a fixed step `h`.
fn worst_fixed_step_error(m: Method, h: f64, t_end: f64, times: &[f64]) -> f64 {
    let sol = solve(&PROBLEM, fixed_step(m, h), 0.0, [1.0], t_end, times).unwrap();
    sol.samples.iter().map(|(t, y)| (y[0] - PROBLEM.exact(*t)).abs()).fold(0.0, f64::max)
}

/// Step sizes for each method: errors between 1e-4 and 1e-11, well above round-off (1e-13).
const ORDER_CASES: [(Method, f64, [f64; 4]); 2] =
    [(Method::Dopri5, 5.0, [0.04, 0.02, 0.01, 0.005]), (Method::Dop853, 8.0, [0.3, 0.25, 0.2, 0.15])];

#[test]
fn analytic_convergence_order_of_each_method() {
    for (m, expected, hs) in ORDER_CASES {
        // Worst error at the step nodes over [0, 6] (6 / h is whole for every h).
        let errs: Vec<(f64, f64)> = hs
            .iter()
            .map(|&h| {
                let nodes: Vec<f64> = (1..=(6.0_f64 / h).round() as usize).map(|i| i as f64 * h).collect();
                (h, worst_fixed_step_error(m, h, 6.0, &nodes))
            })
            .collect();
        let p = observed_order(&errs);
        assert!((p - expected).abs() < 0.4, "{}: observed order {p:.2}, errors {errs:?}", m.name());
    }
}

#[test]
fn analytic_dense_output_order_of_each_method() {
    // Interpolation error at step midpoints is O(h^(q+1)) for a q-th order interpolant:
    // q = 4 (DOPRI5) and 7 (DOP853). Sampled at mid-steps, the step error itself is smaller.
    for (m, expected, hs) in ORDER_CASES {
        let errs: Vec<(f64, f64)> = hs
            .iter()
            .map(|&h| {
                let mids: Vec<f64> = (0..(4.0 / h) as usize).map(|i| (i as f64 + 0.5) * h).collect();
                (h, worst_fixed_step_error(m, h, 4.0, &mids))
            })
            .collect();
        let p = observed_order(&errs);
        assert!(p > expected - 0.6, "{}: dense order {p:.2}, errors {errs:?}", m.name());
    }
}

#[test]
fn analytic_falling_ball_impact_time_to_1e12() {
    for m in METHODS {
        let (g, h0) = (9.80665, 7.0);
        let sol =
            solve(&FallingBall::new(g), Options::new(m, 1e-10, 1e-12), 0.0, [h0, 0.0], 10.0, &[]).unwrap();
        let exact = (2.0 * h0 / g).sqrt();
        assert_eq!(sol.events.len(), 1);
        // The solution is a polynomial of degree 2, integrated exactly: all error is root finding.
        assert!((sol.t_s - exact).abs() < 1e-12, "{}: {} vs {exact}", m.name(), sol.t_s);
        assert!(sol.y[0].abs() < 1e-11);
    }
}

#[test]
fn analytic_oscillator_event_directions_and_times() {
    let omega = 2.0;
    let period = std::f64::consts::TAU / omega;
    let spec = |direction| EventSpec { direction, terminal: false };
    let sys = Oscillator {
        omega,
        events: vec![spec(Direction::Rising), spec(Direction::Falling), spec(Direction::Either)],
    };
    // x = cos(2t): zeros at T/4 (falling), 3T/4 (rising), ...
    let opts = Options::new(Method::Dop853, 1e-12, 1e-14).max_step(0.1);
    let sol = solve(&sys, opts, 0.0, [1.0, 0.0], 3.0 * period, &[]).unwrap();
    let times = |i| sol.events.iter().filter(|e| e.index == i).map(|e| e.t_s).collect::<Vec<_>>();
    let (rising, falling, either) = (times(0), times(1), times(2));
    assert_eq!((rising.len(), falling.len(), either.len()), (3, 3, 6));
    for (k, t) in falling.iter().enumerate() {
        let exact = (k as f64 + 0.25) * period;
        // Root error = dense-output error / slope: ~1e-12 at this tolerance.
        assert!((t - exact).abs() < 1e-10, "falling {k}: {t} vs {exact}");
    }
    for (k, t) in rising.iter().enumerate() {
        assert!((t - (k as f64 + 0.75) * period).abs() < 1e-10, "rising {k}: {t}");
    }
}

#[test]
fn analytic_discontinuous_rhs_is_exact_with_a_tstop() {
    for m in METHODS {
        let opts = Options::new(m, 1e-10, 1e-12).tstops(vec![1.0]);
        let sol = solve(&Switch, opts, 0.0, [0.0], 2.5, &[0.5, 1.0, 2.0]).unwrap();
        // Piecewise-linear solution: a method that never straddles the jump is exact.
        assert!((sol.y[0] - (-0.5)).abs() < 1e-13, "{}: {}", m.name(), sol.y[0]);
        assert!((sol.samples[1].1[0] - 1.0).abs() < 1e-13, "{}: y(1) = {}", m.name(), sol.samples[1].1[0]);
        assert_eq!(sol.stats.steps_rejected, 0, "{}: a straddled jump would be rejected", m.name());
    }
}

#[test]
fn analytic_discontinuity_without_tstop_costs_rejections_but_stays_accurate() {
    let sol = solve(&Switch, Options::new(Method::Dop853, 1e-10, 1e-12), 0.0, [0.0], 2.5, &[]).unwrap();
    assert!(sol.stats.steps_rejected > 0);
    assert!((sol.y[0] + 0.5).abs() < 1e-8, "{}", sol.y[0]);
}

#[test]
fn xval_van_der_pol_against_scipy_dop853() {
    let text = include_str!("data/scipy_dop853_vdp.csv");
    let rows: Vec<[f64; 3]> = text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with('t'))
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            [v[0], v[1], v[2]]
        })
        .collect();
    let times: Vec<f64> = rows.iter().map(|r| r[0]).collect();
    let opts = Options::new(Method::Dop853, 1e-12, 1e-12);
    let sol = solve(&VanDerPol { mu: 2.0 }, opts, 0.0, [2.0, 0.0], 20.0, &times).unwrap();
    assert_eq!(sol.samples.len(), rows.len());
    for ((t, y), r) in sol.samples.iter().zip(&rows) {
        // Both solutions carry ~1e-10 global error at this tolerance; they agree well within it.
        let d = (y[0] - r[1]).abs().max((y[1] - r[2]).abs());
        assert!(d < 1e-8, "t = {t}: ours {y:?}, scipy {:?}", &r[1..]);
    }
}

struct Blowup;
impl OdeSystem<1> for Blowup {
    fn rhs(&self, _t: f64, y: &[f64; 1], d: &mut [f64; 1]) {
        d[0] = y[0] * y[0];
    }
}

#[test]
fn analytic_finite_time_blowup_is_a_typed_error_with_time() {
    // y' = y^2, y(0) = 1: y = 1 / (1 - t) blows up at t = 1.
    let err = solve(&Blowup, Options::new(Method::Dop853, 1e-8, 1e-8), 0.0, [1.0], 2.0, &[]).unwrap_err();
    let t = err.time_s().unwrap();
    // The last accepted point may lie a hair past the pole, where y is ~1e9 but finite.
    assert!(t > 0.99 && t < 1.0 + 1e-6, "{err}");
    assert!(matches!(
        err,
        OdeError::StepTooSmall { .. } | OdeError::NonFinite { .. } | OdeError::TooManySteps { .. }
    ));
    assert!(err.state().unwrap().iter().all(|v| v.is_finite()), "the reported state is the last finite one");
}

#[test]
fn analytic_too_many_steps_is_reported() {
    let mut opts = Options::new(Method::Dopri5, 1e-10, 1e-12);
    opts.max_steps = 5;
    let err = solve(&ExpSin(1.0), opts, 0.0, [1.0], 100.0, &[]).unwrap_err();
    assert!(matches!(err, OdeError::TooManySteps { max_steps: 5, .. }), "{err}");
}

#[test]
fn analytic_invalid_options_are_rejected() {
    let err =
        solve(&ExpSin(1.0), Options::new(Method::Dopri5, -1.0, 1e-12), 0.0, [1.0], 1.0, &[]).unwrap_err();
    assert!(matches!(err, OdeError::InvalidOption { field: "rtol", .. }), "{err}");
    let err =
        solve(&ExpSin(1.0), Options::new(Method::Dopri5, 1e-6, 1e-12), 0.0, [1.0], 0.0, &[]).unwrap_err();
    assert!(matches!(err, OdeError::InvalidOption { field: "t_end_s", .. }), "{err}");
}

#[test]
fn analytic_max_step_is_respected() {
    // At rtol 1e-6 DOP853 would cross [0, 1] of this smooth problem in a handful of steps;
    // capped at 0.01 every accepted step is at most 0.01 long (to rounding of t) and the
    // whole span takes at least 100. A cap applied to the first step only, or to the
    // proposal but not to the step after a rejection, gives a longer step here.
    for method in [Method::Dop853, Method::Dopri5] {
        let sys = ExpSin(1.0);
        let free = solve(&sys, Options::new(method, 1e-6, 1e-8), 0.0, [1.0], 1.0, &[]).unwrap();
        assert!(
            free.stats.steps_accepted < 50,
            "{method:?}: the cap must bind: {}",
            free.stats.steps_accepted
        );
        let opts = Options::new(method, 1e-6, 1e-8).max_step(0.01);
        let mut it = maglaunch_ode::Integrator::new(&sys, opts, 0.0, [1.0], 1.0).unwrap();
        let mut longest: f64 = 0.0;
        loop {
            let outcome = it.step(&sys).unwrap();
            longest = longest.max(it.t_s() - it.t_old_s()); // the last step's too
            if outcome == maglaunch_ode::StepOutcome::Finished {
                break;
            }
        }
        assert!(longest <= 0.01 * (1.0 + 1e-12), "{method:?}: a step of {longest}");
        assert!(it.stats().steps_accepted >= 100, "{method:?}: {}", it.stats().steps_accepted);
    }
}

#[test]
fn analytic_discontinuity_at_the_end_time_costs_no_rejections() {
    // A jump exactly at t_end: the last step must see the left limit, or its error estimate
    // fails and the step size collapses towards the end (a cascade of rejections).
    for m in METHODS {
        let opts = Options::new(m, 1e-10, 1e-12).tstops(vec![1.0]);
        let sol = solve(&Switch, opts, 0.0, [0.0], 1.0, &[]).unwrap();
        assert!((sol.y[0] - 1.0).abs() < 1e-13, "{}: {}", m.name(), sol.y[0]);
        assert_eq!(sol.stats.steps_rejected, 0, "{}", m.name());
    }
}

/// `y' = 3 t^2`: `y = t^3`, a cubic, which cubic Hermite interpolation reproduces exactly.
struct Cubic;
impl OdeSystem<1> for Cubic {
    fn rhs(&self, t: f64, _y: &[f64; 1], dydt: &mut [f64; 1]) {
        dydt[0] = 3.0 * t * t;
    }
}

/// The worst error of `hermite_state` against `exact` at the middle of every fixed step `h`.
fn worst_hermite_mid_step_error<S: OdeSystem<1>>(
    sys: &S,
    y0: f64,
    h: f64,
    exact: impl Fn(f64) -> f64,
) -> f64 {
    let mut it = maglaunch_ode::Integrator::new(sys, fixed_step(Method::Dop853, h), 0.0, [y0], 4.0).unwrap();
    let mut worst: f64 = 0.0;
    loop {
        let outcome = it.step(sys).unwrap();
        let t_mid = 0.5 * (it.t_old_s() + it.t_s());
        let mut y = [0.0];
        it.hermite_state(sys, t_mid, &mut y);
        // The step's own error is far below the interpolant's at these h (order 8 against 4).
        worst = worst.max((y[0] - exact(t_mid)).abs());
        if outcome == maglaunch_ode::StepOutcome::Finished {
            return worst;
        }
    }
}

#[test]
fn analytic_hermite_rows_are_exact_for_a_cubic_and_fourth_order() {
    assert!(worst_hermite_mid_step_error(&Cubic, 0.0, 0.25, |t| t * t * t) < 1e-13);
    let errs: Vec<(f64, f64)> = [0.2, 0.1, 0.05, 0.025]
        .iter()
        .map(|&h| (h, worst_hermite_mid_step_error(&PROBLEM, 1.0, h, |t| PROBLEM.exact(t))))
        .collect();
    let p = observed_order(&errs);
    assert!((p - 4.0).abs() < 0.4, "Hermite rows: observed order {p:.2}, errors {errs:?}");
}

/// A damped oscillator kicked by a train of smooth pulses (a cart over magnet joints):
/// `x'' + 2 z w x' + w^2 x = sum_k exp(-((t - k T) / s)^2)`.
struct PulseTrain;
impl OdeSystem<2> for PulseTrain {
    fn rhs(&self, t: f64, y: &[f64; 2], dydt: &mut [f64; 2]) {
        let (period, width) = (0.005, 0.0002);
        let k = (t / period).round();
        let pulse = (-((t - k * period) / width).powi(2)).exp();
        let w = 2.0 * std::f64::consts::PI * 8.0;
        dydt[0] = y[1];
        dydt[1] = pulse - 2.0 * 0.06 * w * y[1] - w * w * y[0];
    }
}

#[test]
fn analytic_the_step_controller_does_not_alternate_through_a_pulse_train() {
    // Between pulses the steps grow, at each pulse they shrink: an elementary controller
    // (h err^(-1/8)) rejects nearly every other step there (0.40 rejected per accepted on this
    // problem); the PI controller damps that alternation (0.20). The result stays accurate: the same
    // run at a tolerance 100 times tighter agrees within the looser tolerance's scale.
    let loose =
        solve(&PulseTrain, Options::new(Method::Dop853, 1e-8, 1e-10), 0.0, [0.0, 0.0], 1.0, &[]).unwrap();
    let tight =
        solve(&PulseTrain, Options::new(Method::Dop853, 1e-10, 1e-12), 0.0, [0.0, 0.0], 1.0, &[]).unwrap();
    let ratio = loose.stats.steps_rejected as f64 / loose.stats.steps_accepted as f64;
    assert!(loose.stats.steps_accepted > 400, "{:?}", loose.stats);
    assert!(ratio < 0.25, "rejected / accepted = {ratio:.3} ({:?})", loose.stats);
    assert!(
        (loose.y[0] - tight.y[0]).abs() < 1e-8 && (loose.y[1] - tight.y[1]).abs() < 1e-7,
        "{:?} {:?}",
        loose.y,
        tight.y
    );
}

/// Uniform acceleration: `h'' = 2` from `h(0) = 24.99, h'(0) = -10`, so `h = (t - 5)^2 - 0.01`:
/// below ground only for 4.9 < t < 5.1, a graze a step of a second jumps over.
struct Grazing([EventSpec; 1]);
const GRAZING: Grazing = Grazing([EventSpec { direction: Direction::Falling, terminal: true }]);
impl OdeSystem<2> for Grazing {
    fn rhs(&self, _t: f64, y: &[f64; 2], dydt: &mut [f64; 2]) {
        dydt[0] = y[1];
        dydt[1] = 2.0;
    }
    fn events(&self) -> &[EventSpec] {
        &self.0
    }
    fn event_values(&self, _t: f64, y: &[f64; 2], out: &mut [f64]) {
        out[0] = y[0];
    }
}

#[test]
fn analytic_a_grazed_ground_contact_is_found_without_a_step_cap() {
    // The solution is a polynomial the method integrates exactly, so the steps grow to seconds
    // and the ends of the step over t = 5 are both above ground. Without a cap the graze check
    // finds the contact at t = 4.9; with a 1 s cap it is missed (both roots in one step), which
    // is what the cap's documentation says.
    let sol =
        solve(&GRAZING, Options::new(Method::Dop853, 1e-8, 1e-10), 0.0, [24.99, -10.0], 20.0, &[]).unwrap();
    assert!(sol.stats.steps_accepted < 20, "steps of seconds: {:?}", sol.stats);
    assert_eq!(sol.events.len(), 1, "{:?}", sol.events);
    assert!((sol.t_s - 4.9).abs() < 1e-9, "contact at {}", sol.t_s);
    let capped = Options::new(Method::Dop853, 1e-8, 1e-10).max_step(1.0);
    let missed = solve(&GRAZING, capped, 0.0, [24.99, -10.0], 20.0, &[]).unwrap();
    assert!(missed.events.is_empty() && missed.t_s == 20.0, "{:?} at {}", missed.events, missed.t_s);
    // The dip's other root is a rising crossing: a rising event finds it at t = 5.1, and an
    // either-way event the first, at 4.9.
    for (direction, root) in [(Direction::Rising, 5.1), (Direction::Either, 4.9)] {
        let sys = Grazing([EventSpec { direction, terminal: true }]);
        let sol =
            solve(&sys, Options::new(Method::Dop853, 1e-8, 1e-10), 0.0, [24.99, -10.0], 20.0, &[]).unwrap();
        assert!((sol.t_s - root).abs() < 1e-9, "{direction:?}: {} ({:?})", sol.t_s, sol.events);
    }
}
