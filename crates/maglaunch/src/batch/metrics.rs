//! One run reduced to one row of metrics: what a launcher team compares across a sweep or a
//! Monte Carlo. A run that fails (a failure event, a numerical failure, a scenario that a
//! run's inputs make invalid) is a row too, with its status, the event or error that ended
//! it and whatever metrics its rows still give.
//!
//! Sampling: the extremes (minimum gap, maximum lateral offset and pitch, peak acceleration)
//! are taken over the run's output rows, which a batch records at its own rate (default
//! 100 Hz, plus the row of every handover event) instead of the scenario's 1 kHz; the
//! separation values are the separation event's own (located to the integrator's event
//! tolerance), and the UAV's state 2 s after separation is interpolated linearly between the
//! two rows around it. The rows are interpolated between the integrator's steps by cubic
//! Hermite ([`RowInterpolation::Hermite`](crate::launch::RowInterpolation), no evaluations)
//! rather than DOP853's dense output (three evaluations in every step that holds a row, a
//! sixth of a batch run's instructions): on the calm takeoff the metrics move by at most
//! 1.7e-9 m in gap, 1e-7 m in the UAV's height and 5e-6 relative in its load factor, the
//! separation not at all (events are located on the dense output). WARNING: an extreme between
//! two rows is missed; a batch rate of 100 Hz resolves the cart's heave (about 9 Hz) to a few
//! per cent of its amplitude, far more than the interpolant's error.

use crate::launch::metrics;
use crate::launch::{Observation, Plan, RunError, RunResult, RunStatus, Simulation, UavRow};
use crate::scenario::ScenarioError;

/// A metric's column: its name (unit in the name, for people), its declared unit (for
/// files: `"1"` dimensionless) and what it means.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Metric {
    pub name: &'static str,
    pub unit: &'static str,
    pub meaning: &'static str,
}

const fn m(name: &'static str, unit: &'static str, meaning: &'static str) -> Metric {
    Metric { name, unit, meaning }
}

/// The metric columns, in the order of [`RunMetrics::values`].
pub const METRICS: [Metric; 32] = [
    m("sep_t_s", "s", "separation time"),
    m("sep_ground_speed_m_s", "m/s", "UAV ground speed at separation"),
    m("sep_airspeed_m_s", "m/s", "UAV airspeed at separation"),
    m("stall_speed_m_s", "m/s", "UAV 1 g stall speed at the site"),
    m("sep_airspeed_over_stall", "1", "separation airspeed over stall speed"),
    m("sep_distance_m", "m", "cart travel at separation"),
    m("peak_accel_g", "g", "peak longitudinal acceleration of the UAV on the cart"),
    m("mean_accel_g", "g", "mean longitudinal acceleration of the UAV on the cart"),
    m("min_gap_m", "m", "smallest support gap"),
    m("max_lateral_offset_m", "m", "largest support offset from its rail"),
    m("max_abs_pitch_rad", "rad", "largest cart pitch magnitude"),
    m("cart_max_speed_m_s", "m/s", "cart top speed"),
    m("cart_final_x_m", "m", "cart position at its last row"),
    m("cart_final_speed_m_s", "m/s", "cart speed at its last row"),
    m("uav_height_sep2s_m", "m", "UAV height 2 s after separation"),
    m("uav_airspeed_sep2s_m_s", "m/s", "UAV airspeed 2 s after separation"),
    m("uav_max_load_factor", "1", "UAV peak normal load factor"),
    m("climb_out_complete", "1", "1: the takeoff climbed out, 0: its climb-out failed (empty: undecided)"),
    m("climb_out_time_s", "s", "time from release to the safe height"),
    m("climb_out_least_stall_margin", "1", "least airspeed over stall speed from release to the verdict"),
    m("climb_out_peak_load_factor", "1", "largest load factor from release to the verdict"),
    m(
        "touchdown_on_mount",
        "1",
        "1: a landing's UAV came down on the mount, 0: off it (empty: no touchdown)",
    ),
    m("touchdown_along_m", "m", "UAV CoM ahead of the mount point at the touchdown"),
    m("touchdown_across_m", "m", "UAV CoM right of the mount point at the touchdown"),
    m("touchdown_speed_along_m_s", "m/s", "UAV speed over the mount's along the track at the touchdown"),
    m("touchdown_speed_across_m_s", "m/s", "UAV speed over the mount's across the track at the touchdown"),
    m("touchdown_sink_m_s", "m/s", "UAV sink rate toward the mount at the touchdown"),
    m("captured", "1", "1: a landing's latch closed on the UAV, 0: it did not (empty: not a landing)"),
    m("landing_peak_load_n", "N", "largest force of the pads or the cradle on the UAV after the touchdown"),
    m("landing_least_gap_m", "m", "smallest support gap from the touchdown on"),
    m("stopping_distance_m", "m", "cart travel from the capture to the stop (or the run's end)"),
    m("end_t_s", "s", "time of the run's last row"),
];

/// How a run of a batch ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Outcome {
    Completed,
    /// A failure event stopped it.
    Failed,
    /// It could not be run to its end: invalid inputs, a numerical failure, a model limit.
    Error,
}

impl Outcome {
    pub fn name(self) -> &'static str {
        match self {
            Outcome::Completed => "completed",
            Outcome::Failed => "failed",
            Outcome::Error => "error",
        }
    }
}

/// One run's row.
#[derive(Debug, Clone, PartialEq)]
pub struct RunMetrics {
    pub outcome: Outcome,
    /// The failure event (`rail_contact`, `track_end`, ...) or error kind (`invalid`,
    /// `numerical`, `outside_field_model`, `model_limit`); `None` when completed.
    pub failure: Option<&'static str>,
    /// When the failure happened (`None` for completed runs and input errors).
    pub failure_t_s: Option<f64>,
    /// The event that ended the run's last phase (`None`: it reached its end time).
    pub final_event: Option<&'static str>,
    /// The error's message, for errors.
    pub message: Option<String>,
    /// In the order of [`METRICS`]; `None` where the run has no such value.
    pub values: [Option<f64>; METRICS.len()],
}

impl RunMetrics {
    /// The metrics of a finished run of `sim`.
    pub fn of(sim: &Simulation, run: &RunResult) -> Self {
        let (outcome, failure, failure_t_s) = match run.status {
            RunStatus::Completed => (Outcome::Completed, None, None),
            RunStatus::Failed { event, t_s } => (Outcome::Failed, Some(event.failure_kind()), Some(t_s)),
        };
        let final_event = run.phases.last().and_then(|p| p.ended_by).map(|e| e.name());
        Self { outcome, failure, failure_t_s, final_event, message: None, values: values(sim, run) }
    }

    /// A run that could not be built or run to its end.
    pub fn error(kind: &'static str, t_s: Option<f64>, message: String) -> Self {
        Self {
            outcome: Outcome::Error,
            failure: Some(kind),
            failure_t_s: t_s,
            final_event: None,
            message: Some(message),
            values: [None; METRICS.len()],
        }
    }

    pub fn of_run_error(e: &RunError) -> Self {
        let (kind, t_s) = match e {
            RunError::Numerical { t_s, .. } => ("numerical", *t_s),
            RunError::OutsideFieldModel { t_s, .. } => ("outside_field_model", *t_s),
            RunError::ModelLimit { t_s, .. } => ("model_limit", *t_s),
        };
        Self::error(kind, Some(t_s), e.to_string())
    }

    pub fn of_scenario_error(e: &ScenarioError) -> Self {
        Self::error("invalid", None, e.to_string())
    }

    pub fn value(&self, name: &str) -> Option<f64> {
        METRICS.iter().position(|m| m.name == name).and_then(|i| self.values[i])
    }
}

fn finite(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}

/// The largest of `f` over `rows` (`None` for no rows).
fn max_over<T>(rows: &[T], f: impl Fn(&T) -> f64) -> Option<f64> {
    rows.iter().map(f).reduce(f64::max).and_then(finite)
}

fn values(sim: &Simulation, run: &RunResult) -> [Option<f64>; METRICS.len()] {
    let sep = run.separation.as_ref();
    let climb = run.climb_out.as_ref();
    let (touchdown, landing) = (run.touchdown.as_ref(), run.landing.as_ref());
    let stall = sim.uav().map(|u| u.stall_speed_m_s()).and_then(finite);
    let cart = &run.cart;
    // The cart's extremes by the summary's own definitions (none without cart rows).
    let over_cart = |f: fn(&[Observation]) -> f64| (!cart.is_empty()).then(|| f(cart));
    let after = |dt: f64, f: fn(&UavRow) -> f64| sep.and_then(|s| interpolate(&run.uav, s.t_s + dt, f));
    [
        sep.map(|s| s.t_s),
        sep.map(|s| s.ground_speed_m_s),
        sep.map(|s| s.airspeed_m_s),
        stall,
        sep.zip(stall).map(|(s, v)| s.airspeed_m_s / v),
        sep.map(|s| s.distance_m),
        sep.map(|s| s.peak_accel_g),
        sep.map(|s| s.mean_accel_g),
        over_cart(metrics::min_gap_m),
        max_over(cart, |o| o.offsets_m.iter().fold(0.0_f64, |m, u| m.max(u.abs()))),
        over_cart(metrics::max_abs_pitch_rad),
        over_cart(metrics::max_speed_m_s),
        cart.last().map(|o| o.state.position_t_m.x),
        metrics::final_speed_m_s(cart),
        after(2.0, |r| -r.obs.state.position_t_m.z),
        after(2.0, |r| r.obs.aero.airspeed_m_s),
        max_over(&run.uav, |r| r.obs.load_factor),
        climb.and_then(|c| match c.verdict {
            "complete" => Some(1.0),
            "failed" => Some(0.0),
            _ => None,
        }),
        climb.and_then(|c| c.time_to_safe_height_s),
        climb.and_then(|c| c.least_stall_margin),
        climb.and_then(|c| c.peak_load_factor),
        touchdown.map(|t| if t.on_mount { 1.0 } else { 0.0 }),
        touchdown.map(|t| t.along_m),
        touchdown.map(|t| t.across_m),
        touchdown.map(|t| t.relative_speed_along_m_s),
        touchdown.map(|t| t.relative_speed_across_m_s),
        touchdown.map(|t| t.relative_sink_m_s),
        matches!(sim.plan, Plan::Landing(_)).then(|| {
            if landing.is_some_and(|l| l.captured_t_s.is_some()) {
                1.0
            } else {
                0.0
            }
        }),
        landing.map(|l| l.peak_interface_load_n),
        landing.map(|l| l.least_gap_m),
        landing.and_then(|l| l.stopping_distance_m),
        (!run.is_empty()).then(|| run.t_s(run.len() - 1)),
    ]
    .map(|v| v.and_then(finite))
}

/// `f` at time `t_s`, linearly between the UAV rows around it (`None` outside the rows).
fn interpolate(rows: &[UavRow], t_s: f64, f: fn(&UavRow) -> f64) -> Option<f64> {
    let i = rows.partition_point(|r| r.obs.t_s < t_s);
    let hi = rows.get(i)?;
    if hi.obs.t_s == t_s || i == 0 {
        return (hi.obs.t_s == t_s).then(|| f(hi));
    }
    let lo = &rows[i - 1];
    let w = (t_s - lo.obs.t_s) / (hi.obs.t_s - lo.obs.t_s);
    Some(f(lo) + w * (f(hi) - f(lo)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::load_simulation;

    #[test]
    fn xval_calm_takeoff_metrics_agree_with_its_summary() {
        let sim = load_simulation("paper-takeoff-calm", &["simulation.output_rate_hz=100".into()]).unwrap();
        let run = sim.run().unwrap();
        let m = RunMetrics::of(&sim, &run);
        assert_eq!(m.outcome, Outcome::Completed);
        let sep = run.separation.as_ref().unwrap();
        assert_eq!(m.value("sep_t_s"), Some(sep.t_s));
        // The paper (section 5.1): separation near 2.2 s at about 24 m/s; the margin over
        // the stall speed (10.6 m/s, uav_aero's regression) is then about 2.2.
        let margin = m.value("sep_airspeed_over_stall").unwrap();
        assert!((margin - sep.airspeed_m_s / 10.6).abs() < 0.02, "{margin}");
        let min_gap = m.value("min_gap_m").unwrap();
        let rows_min = run.cart.iter().flat_map(|o| o.gaps_m).fold(f64::INFINITY, f64::min);
        assert_eq!(min_gap, rows_min);
        // 2 s after separation the UAV flies, above the track and faster than stall.
        assert!(m.value("uav_height_sep2s_m").unwrap() > 0.0);
        assert!(m.value("uav_airspeed_sep2s_m_s").unwrap() > 10.6);
        assert_eq!(m.value("end_t_s"), Some(6.0));
    }

    #[test]
    fn xval_hermite_rows_give_the_dense_outputs_metrics() {
        let mut sim =
            load_simulation("paper-takeoff-calm", &["simulation.output_rate_hz=100".into()]).unwrap();
        let dense = RunMetrics::of(&sim, &sim.run().unwrap());
        sim.row_interpolation = crate::launch::RowInterpolation::Hermite;
        let run = sim.run().unwrap();
        let hermite = RunMetrics::of(&sim, &run);
        assert_eq!(hermite.outcome, Outcome::Completed);
        // Rows do not change the steps, and event roots are located on the dense output in
        // both: the separation is the same to the bit.
        assert_eq!(hermite.value("sep_t_s"), dense.value("sep_t_s"));
        assert_eq!(hermite.value("sep_airspeed_m_s"), dense.value("sep_airspeed_m_s"));
        // Elsewhere the two interpolants differ by the cubic's error, h^4 |y''''| / 384: at the
        // cart's ~10 ms steps and its 9 Hz heave of ~0.3 mm, about 1e-7 m. Each metric is
        // compared at that level, relative to its own size (accelerations and rates scale
        // with w^2 and w: 1e-4 relative covers them).
        for (i, metric) in METRICS.iter().enumerate() {
            let (h, d) = (hermite.values[i], dense.values[i]);
            let (Some(h), Some(d)) = (h, d) else {
                assert_eq!(h.is_some(), d.is_some(), "{}", metric.name);
                continue;
            };
            assert!((h - d).abs() <= 1e-7 + 1e-4 * d.abs(), "{}: hermite {h}, dense {d}", metric.name);
        }
        // The rows are Hermite's, not dense output's: at least one value differs.
        assert!(METRICS.iter().enumerate().any(|(i, _)| hermite.values[i] != dense.values[i]));
    }

    #[test]
    fn analytic_interpolation_is_linear_and_none_outside() {
        let sim = load_simulation("free-flight-glide", &["simulation.output_rate_hz=10".into()]).unwrap();
        let run = sim.run().unwrap();
        let h = |r: &UavRow| -r.obs.state.position_t_m.z;
        let (a, b) = (&run.uav[3], &run.uav[4]);
        let mid = interpolate(&run.uav, 0.5 * (a.obs.t_s + b.obs.t_s), h).unwrap();
        assert!((mid - 0.5 * (h(a) + h(b))).abs() < 1e-12);
        assert_eq!(interpolate(&run.uav, a.obs.t_s, h), Some(h(a)));
        assert_eq!(interpolate(&run.uav, -1.0, h), None);
        assert_eq!(interpolate(&run.uav, 1e9, h), None);
    }
}
