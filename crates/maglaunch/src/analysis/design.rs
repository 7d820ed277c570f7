//! Launch design search: the motor thrust and track length (and, where asked, the time the
//! thrust profile's first segment ends) that give the gentlest launch that is safe in every
//! wind case the user lists.
//!
//! Problem: minimise the largest peak acceleration of the UAV on the cart over the cases,
//! subject to, in every case: the UAV separates; its airspeed at separation is at least
//! `airspeed_factor` (1.3) times its stall speed; no failure event (a rail contact, the
//! cart reaching the track's end, the UAV's ground contact); and the cart has stopped (speed
//! at most 0.1 m/s) by the end of the run. The track length does not change the peak
//! acceleration, so the objective adds `0.01 L / L_max`: of two equally gentle designs the
//! shorter track wins.
//!
//! Method: Nelder-Mead (argmin) on the variables scaled to [0, 1] within their bounds, the
//! constraints as exact penalties (100 per unit of violation, 100 for a failed case, a
//! quadratic pull back for leaving the bounds), starting from the bounds' safe corner (high
//! thrust, long track). Each evaluation runs every case in parallel through the batch path.
//! WARNING: the penalty landscape has steps (a case that fails or does not separate); the
//! simplex converges to the boundary of the feasible set from inside, to about the simplex
//! tolerance (1e-4 of each range), but a design space with separate feasible islands needs
//! a coarse sweep first (`maglaunch sweep`).

use crate::batch::{run_one, Base, BatchOptions, Outcome, ParamPath, ParamValue, RunMetrics};
use crate::scenario::{Scenario, ScenarioError};
use argmin::core::{CostFunction, Executor, State};
use argmin::solver::neldermead::NelderMead;
use rayon::prelude::*;
use serde::Serialize;

/// One design variable: a scenario path and its bounds.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Variable {
    pub path: ParamPath,
    pub lo: f64,
    pub hi: f64,
}

/// A wind case: its name and the values it sets.
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    pub name: String,
    pub values: Vec<(ParamPath, ParamValue)>,
}

/// What to search.
#[derive(Debug, Clone)]
pub struct DesignSpec {
    /// Thrust first, track length second, then any others (e.g. the switch time).
    pub variables: Vec<Variable>,
    pub cases: Vec<Case>,
    pub airspeed_factor: f64,
    pub max_iterations: u64,
}

/// The constraints of one case at one design.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CaseResult {
    pub case: String,
    pub status: &'static str,
    pub failure: Option<&'static str>,
    pub sep_t_s: Option<f64>,
    pub sep_airspeed_over_stall: Option<f64>,
    pub peak_accel_g: Option<f64>,
    pub cart_final_x_m: Option<f64>,
    pub cart_final_speed_m_s: Option<f64>,
    /// Sum of the constraint violations (0: the case is safe).
    pub violation: f64,
}

/// The optimum and how it was found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignResult {
    pub variables: Vec<Variable>,
    pub optimum: Vec<f64>,
    pub peak_accel_g: f64,
    pub feasible: bool,
    /// The constraints within 1 % of their limits at the optimum, as `case: constraint`.
    pub active: Vec<String>,
    pub cases: Vec<CaseResult>,
    pub evaluations: usize,
    pub iterations: u64,
}

#[derive(Debug, thiserror::Error)]
pub enum DesignError {
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    #[error("design search: {0}")]
    Invalid(String),
    #[error("the optimiser failed: {0}")]
    Optimiser(String),
}

const STOPPED_M_S: f64 = 0.1;

struct Problem<'a> {
    base: &'a Base,
    spec: &'a DesignSpec,
    opts: BatchOptions,
    evaluations: std::sync::atomic::AtomicUsize,
}

impl Problem<'_> {
    fn physical(&self, u: &[f64]) -> Vec<f64> {
        self.spec.variables.iter().zip(u).map(|(v, &u)| v.lo + u.clamp(0.0, 1.0) * (v.hi - v.lo)).collect()
    }

    fn cases_at(&self, x: &[f64]) -> Vec<CaseResult> {
        self.evaluations.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        self.spec
            .cases
            .par_iter()
            .map(|case| {
                let mut values = case.values.clone();
                values.extend(
                    self.spec.variables.iter().zip(x).map(|(v, &x)| (v.path.clone(), ParamValue::Number(x))),
                );
                case_result(&case.name, &run_one(self.base, &values, &self.opts), self.spec.airspeed_factor)
            })
            .collect()
    }
}

fn case_result(name: &str, m: &RunMetrics, factor: f64) -> CaseResult {
    let margin = m.value("sep_airspeed_over_stall");
    let speed = m.value("cart_final_speed_m_s");
    let mut violation = 0.0;
    if m.outcome != Outcome::Completed {
        violation += 1.0;
    }
    match margin {
        Some(r) => violation += (factor - r).max(0.0) / factor,
        None => violation += 1.0,
    }
    violation += speed.map_or(1.0, |v| (v - STOPPED_M_S).max(0.0) / 10.0);
    CaseResult {
        case: name.to_owned(),
        status: m.outcome.name(),
        failure: m.failure,
        sep_t_s: m.value("sep_t_s"),
        sep_airspeed_over_stall: margin,
        peak_accel_g: m.value("peak_accel_g"),
        cart_final_x_m: m.value("cart_final_x_m"),
        cart_final_speed_m_s: speed,
        violation,
    }
}

impl CostFunction for Problem<'_> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, u: &Vec<f64>) -> Result<f64, argmin::core::Error> {
        let outside: f64 = u.iter().map(|&u| (u.clamp(0.0, 1.0) - u).powi(2)).sum();
        let x = self.physical(u);
        let cases = self.cases_at(&x);
        let peak = worst_peak_g(&cases);
        let violation: f64 = cases.iter().map(|c| c.violation).sum();
        let track = self.spec.variables.get(1).map_or(0.0, |v| 0.01 * x[1] / v.hi);
        Ok(peak + track + 100.0 * violation + 1e3 * outside)
    }
}

/// Finds the design; `base` is the scenario the variables and cases are applied to.
pub fn find_design(base: &Base, spec: &DesignSpec, opts: BatchOptions) -> Result<DesignResult, DesignError> {
    let n = spec.variables.len();
    if n == 0 || spec.cases.is_empty() {
        return Err(DesignError::Invalid("need at least one variable and one case".into()));
    }
    for v in &spec.variables {
        if !(v.lo.is_finite() && v.hi.is_finite() && v.lo < v.hi) {
            return Err(DesignError::Invalid(format!(
                "{}: need finite bounds lo < hi, got {} and {}",
                v.path, v.lo, v.hi
            )));
        }
    }
    let problem = Problem { base, spec, opts, evaluations: Default::default() };
    // The safe corner (every variable near its upper bound) and one step down each way.
    let start: Vec<f64> = vec![0.95; n];
    let mut simplex = vec![start.clone()];
    for k in 0..n {
        let mut p = start.clone();
        p[k] = 0.6;
        simplex.push(p);
    }
    let solver = NelderMead::new(simplex)
        .with_sd_tolerance(1e-6)
        .map_err(|e| DesignError::Optimiser(e.to_string()))?;
    let result = Executor::new(problem, solver)
        .configure(|s| s.max_iters(spec.max_iterations))
        .run()
        .map_err(|e| DesignError::Optimiser(e.to_string()))?;
    let iterations = result.state().get_iter();
    let best_u = result.state().get_best_param().cloned().unwrap_or_else(|| vec![0.95; n]);
    let problem =
        result.problem.problem.as_ref().ok_or_else(|| DesignError::Optimiser("no problem".into()))?;
    let optimum = problem.physical(&best_u);
    let cases = problem.cases_at(&optimum);
    let feasible = cases.iter().all(|c| c.violation == 0.0);
    let peak = worst_peak_g(&cases);
    let evaluations = problem.evaluations.load(std::sync::atomic::Ordering::Relaxed);
    Ok(DesignResult {
        variables: spec.variables.clone(),
        active: active_constraints(&cases, &optimum, spec),
        optimum,
        peak_accel_g: peak,
        feasible,
        cases,
        evaluations,
        iterations,
    })
}

/// The largest peak acceleration over the cases (the objective).
fn worst_peak_g(cases: &[CaseResult]) -> f64 {
    cases.iter().filter_map(|c| c.peak_accel_g).fold(0.0, f64::max)
}

/// The constraints within 1 % of their limits (and variables at their bounds).
fn active_constraints(cases: &[CaseResult], x: &[f64], spec: &DesignSpec) -> Vec<String> {
    let mut active = Vec::new();
    for c in cases {
        if let Some(r) = c.sep_airspeed_over_stall.filter(|r| *r < 1.01 * spec.airspeed_factor) {
            active.push(format!(
                "{}: separation airspeed {r:.3} x stall (limit {})",
                c.case, spec.airspeed_factor
            ));
        }
        if let (Some(v), Some(track)) = (spec.variables.get(1), x.get(1)) {
            if let Some(stop) = c.cart_final_x_m.filter(|s| *s > 0.99 * track) {
                active.push(format!("{}: cart stops at {stop:.2} m of the {track:.2} m {}", c.case, v.path));
            }
        }
        if let Some(speed) = c.cart_final_speed_m_s.filter(|v| *v > 0.5 * STOPPED_M_S) {
            active.push(format!(
                "{}: the cart still moves at {speed:.3} m/s at the run's end (limit {STOPPED_M_S})",
                c.case
            ));
        }
    }
    for (v, &x) in spec.variables.iter().zip(x) {
        if x <= v.lo + 1e-3 * (v.hi - v.lo) || x >= v.hi - 1e-3 * (v.hi - v.lo) {
            active.push(format!("{} = {x:.4} at its bound [{}, {}]", v.path, v.lo, v.hi));
        }
    }
    active
}

/// The scenario at the design (for `run`): the base with the optimum's values set.
pub fn design_scenario(base: &Base, result: &DesignResult) -> Result<Scenario, ScenarioError> {
    let values: Vec<(ParamPath, ParamValue)> = result
        .variables
        .iter()
        .zip(&result.optimum)
        .map(|(v, &x)| (v.path.clone(), ParamValue::Number(x)))
        .collect();
    base.with(&values)
}

/// The default wind cases: calm, 5 m/s head and tail wind, the paper's half-sine gusts
/// (Eq. 9: 5 m/s, 1 s, from 2.3 s) head and tail.
pub fn default_cases(base: &Base) -> Result<Vec<Case>, ScenarioError> {
    let constant = base.path("wind.constant_m_s.0")?;
    let gusts = base.path("wind.gusts")?;
    let gust = |a: f64| {
        let mut g = toml::Table::new();
        g.insert("shape".into(), "half_sine".into());
        g.insert("amplitude_m_s".into(), a.into());
        g.insert("start_s".into(), 2.3.into());
        g.insert("duration_s".into(), 1.0.into());
        g.insert("axis".into(), "x".into());
        ParamValue::Other(toml::Value::Array(vec![toml::Value::Table(g)]))
    };
    let case = |name: &str, values: Vec<(ParamPath, ParamValue)>| Case { name: name.into(), values };
    Ok(vec![
        case("calm", vec![]),
        case("headwind 5 m/s", vec![(constant.clone(), ParamValue::Number(-5.0))]),
        case("tailwind 5 m/s", vec![(constant, ParamValue::Number(5.0))]),
        case("head gust 5 m/s", vec![(gusts.clone(), gust(-5.0))]),
        case("tail gust 5 m/s", vec![(gusts, gust(5.0))]),
    ])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn xval_design_thrust_matches_a_fine_sweep_in_calm_air() {
        let base = Base::new(Scenario::load("paper-takeoff-calm", &[]).unwrap()).unwrap();
        let (thrust, track) =
            (base.path("motor.thrust_profile.0.thrust_n").unwrap(), base.path("track.length_m").unwrap());
        let spec = DesignSpec {
            variables: vec![
                Variable { path: thrust.clone(), lo: 20.0, hi: 80.0 },
                Variable { path: track.clone(), lo: 40.0, hi: 120.0 },
            ],
            cases: vec![Case { name: "calm".into(), values: vec![] }],
            airspeed_factor: 1.3,
            max_iterations: 200,
        };
        let opts = BatchOptions::default();
        let design = find_design(&base, &spec, opts).unwrap();
        assert!(design.feasible, "{design:?}");
        // The fine sweep: the gentlest safe thrust on the longest track, to 0.1 N.
        let safe = |t: f64| {
            let values =
                vec![(thrust.clone(), ParamValue::Number(t)), (track.clone(), ParamValue::Number(120.0))];
            case_result("calm", &run_one(&base, &values, &opts), 1.3).violation == 0.0
        };
        let grid: Vec<f64> = (0..=600).map(|i| 20.0 + 0.1 * f64::from(i)).collect();
        let swept = grid.par_iter().copied().filter(|&t| safe(t)).reduce(|| f64::INFINITY, f64::min);
        assert!(swept.is_finite() && swept > 20.0, "some thrust is unsafe: {swept}");
        let t = design.optimum[0];
        assert!((t - swept).abs() / swept < 0.05, "design {t} N vs sweep {swept} N");
        // The track is no longer than the cart needs, and the design is what `run` accepts.
        assert!(design.optimum[1] >= design.cases[0].cart_final_x_m.unwrap());
        design_scenario(&base, &design).unwrap().build().unwrap();
    }
}
