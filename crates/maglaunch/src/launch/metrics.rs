//! Metrics of a run, computed from its output rows (so they are what the files show): the
//! cart's ([`CartMetrics`], where the run has a cart) and the UAV's ([`UavMetrics`], where it
//! has a UAV).
//!
//! - per thrust segment, the mean longitudinal acceleration over the segment's middle 90 %
//!   (the ends carry the switch transients of the suspension);
//! - `settled_pitch_rad`: mean pitch over the last quarter of the run;
//! - heights are the centre gap `cart_h_m`; `min_gap_m` the smallest gap of any support.

use super::{Event, Observation, RunResult, UavRow};
use serde::Serialize;

#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SegmentMetrics {
    pub start_s: f64,
    pub end_s: f64,
    pub thrust_n: f64,
    /// Mean track-x acceleration over the middle 90 % of the segment; `None` (`null` in
    /// summary.json) when no output row falls there (a segment shorter than the output step).
    pub mean_accel_m_s2: Option<f64>,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CartMetrics {
    pub duration_s: f64,
    pub distance_m: f64,
    pub max_speed_m_s: f64,
    pub final_speed_m_s: f64,
    pub thrust_segments: Vec<SegmentMetrics>,
    pub initial_height_m: f64,
    pub max_height_m: f64,
    pub min_height_m: f64,
    pub final_height_m: f64,
    pub min_gap_m: f64,
    pub settled_pitch_rad: f64,
    pub max_abs_pitch_rad: f64,
    pub max_abs_roll_rad: f64,
    pub max_abs_vertical_speed_m_s: f64,
    pub max_abs_lateral_m: f64,
    pub rail_contacts: usize,
    pub derailments: usize,
    /// Lateral oscillation of the cart's centre: period (from the crossings of its mean, both
    /// ways), amplitude (largest excursion from the mean) and how roll and height follow it.
    pub lateral: Option<LateralMetrics>,
    /// What the lateral stabiliser did (absent without one).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stabiliser: Option<StabiliserMetrics>,
}

/// The lateral stabiliser's effort and effect.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StabiliserMetrics {
    /// Largest force of either actuator, N.
    pub peak_force_n: f64,
    /// The last time the centre's lateral offset was outside 5 % of its largest value: after
    /// it the offset stays within that band (the run's end if it never settles).
    pub settling_time_s: f64,
    /// Largest lateral offset over the last 10 % of the run.
    pub final_lateral_m: f64,
}

fn stabiliser(s: &[Observation]) -> Option<StabiliserMetrics> {
    s.first()?.stabiliser_n?;
    let peak_force_n = max_of(s, |o| o.stabiliser_n.map_or(0.0, |f| f[0].abs().max(f[1].abs())));
    let y = |o: &Observation| o.state.position_t_m.y.abs();
    let band = 0.05 * max_of(s, y);
    let settling_time_s = s.iter().rev().find(|o| y(o) > band).map_or(0.0, |o| o.t_s);
    let t_end = s.last()?.t_s;
    let final_lateral_m = max_of(&s[s.partition_point(|o| o.t_s < 0.9 * t_end)..], y);
    Some(StabiliserMetrics { peak_force_n, settling_time_s, final_lateral_m })
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LateralMetrics {
    pub period_s: f64,
    pub amplitude_m: f64,
    /// Correlation of roll with the lateral displacement (+1 in phase, -1 antiphase; roll > 0
    /// is right side down, y > 0 right).
    pub roll_correlation: f64,
    /// Correlation of the centre height with |lateral displacement| (> 0: rises off centre).
    pub height_offcentre_correlation: f64,
    /// Mean centre height while within 0.2 mm of the rails' centre line.
    pub height_at_centre_m: f64,
}

fn max_of(samples: &[Observation], f: impl Fn(&Observation) -> f64) -> f64 {
    samples.iter().map(f).fold(f64::NEG_INFINITY, f64::max)
}

/// The cart's speed (track frame), m/s.
fn speed_m_s(o: &Observation) -> f64 {
    o.velocity_t_m_s.norm()
}

/// The smallest gap of any support over `rows`, m: the summary's and the batch's (`+inf` for
/// no rows).
pub fn min_gap_m(rows: &[Observation]) -> f64 {
    -max_of(rows, |o| -o.gaps_m.iter().copied().fold(f64::INFINITY, f64::min))
}

/// The largest pitch magnitude over `rows`, rad (`-inf` for no rows).
pub fn max_abs_pitch_rad(rows: &[Observation]) -> f64 {
    max_of(rows, |o| o.euler.pitch_rad.abs())
}

/// The largest speed over `rows`, m/s (`-inf` for no rows).
pub fn max_speed_m_s(rows: &[Observation]) -> f64 {
    max_of(rows, speed_m_s)
}

/// The speed at the last row, m/s.
pub fn final_speed_m_s(rows: &[Observation]) -> Option<f64> {
    rows.last().map(speed_m_s)
}

/// The mean of `f` over `samples`, `None` for no samples.
fn mean_of<'a>(
    samples: impl Iterator<Item = &'a Observation>,
    f: impl Fn(&Observation) -> f64,
) -> Option<f64> {
    let (sum, n) = samples.fold((0.0, 0usize), |(s, n), o| (s + f(o), n + 1));
    (n > 0).then(|| sum / n as f64)
}

impl CartMetrics {
    /// The cart's metrics; `None` for a run without a cart (a free flight).
    pub fn of(run: &RunResult) -> Option<Self> {
        let s = &run.cart;
        let (first, last) = (s.first()?, s.last()?);
        let t_end = last.t_s;
        let height = |o: &Observation| -o.state.position_t_m.z;
        Some(Self {
            duration_s: t_end,
            distance_m: last.state.position_t_m.x - first.state.position_t_m.x,
            max_speed_m_s: max_speed_m_s(s),
            final_speed_m_s: speed_m_s(last),
            thrust_segments: segments(run),
            initial_height_m: height(first),
            max_height_m: max_of(s, height),
            min_height_m: -max_of(s, |o| -height(o)),
            final_height_m: height(last),
            min_gap_m: min_gap_m(s),
            settled_pitch_rad: mean_of(s.iter().filter(|o| o.t_s >= 0.75 * t_end), |o| o.euler.pitch_rad)
                .unwrap_or(last.euler.pitch_rad),
            max_abs_pitch_rad: max_abs_pitch_rad(s),
            max_abs_roll_rad: max_of(s, |o| o.euler.roll_rad.abs()),
            max_abs_vertical_speed_m_s: max_of(s, |o| o.velocity_t_m_s.z.abs()),
            max_abs_lateral_m: max_of(s, |o| o.state.position_t_m.y.abs()),
            rail_contacts: run.events.iter().filter(|e| matches!(e.event, Event::RailContact { .. })).count(),
            derailments: run.events.iter().filter(|e| matches!(e.event, Event::Derail { .. })).count(),
            lateral: lateral(s),
            stabiliser: stabiliser(s),
        })
    }
}

/// The UAV's metrics over its whole record (on the cart and in flight).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct UavMetrics {
    pub duration_s: f64,
    pub max_height_m: f64,
    pub min_height_m: f64,
    pub min_airspeed_m_s: f64,
    pub max_airspeed_m_s: f64,
    pub max_alpha_rad: f64,
    pub max_load_factor: f64,
    pub final_flight_path_angle_rad: f64,
}

impl UavMetrics {
    /// `None` for a run without a UAV.
    pub fn of(run: &RunResult) -> Option<Self> {
        let u = &run.uav;
        let last = u.last()?;
        let max = |f: fn(&UavRow) -> f64| u.iter().map(f).fold(f64::NEG_INFINITY, f64::max);
        let height = |r: &UavRow| -r.obs.state.position_t_m.z;
        Some(Self {
            duration_s: last.obs.t_s,
            max_height_m: max(height),
            min_height_m: -max(|r| r.obs.state.position_t_m.z),
            min_airspeed_m_s: -max(|r| -r.obs.aero.airspeed_m_s),
            max_airspeed_m_s: max(|r| r.obs.aero.airspeed_m_s),
            max_alpha_rad: max(|r| r.obs.aero.alpha_rad),
            max_load_factor: max(|r| r.obs.load_factor),
            final_flight_path_angle_rad: last.obs.gamma_rad,
        })
    }
}

fn correlation(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len() as f64;
    let (ma, mb) = (a.iter().sum::<f64>() / n, b.iter().sum::<f64>() / n);
    let cov: f64 = a.iter().zip(b).map(|(x, y)| (x - ma) * (y - mb)).sum();
    let va: f64 = a.iter().map(|x| (x - ma).powi(2)).sum();
    let vb: f64 = b.iter().map(|y| (y - mb).powi(2)).sum();
    cov / (va * vb).sqrt()
}

/// Lateral metrics when the cart oscillates sideways (at least three crossings of the mean
/// lateral position, 10 um or more of excursion); `None` otherwise.
fn lateral(s: &[Observation]) -> Option<LateralMetrics> {
    let t: Vec<f64> = s.iter().map(|o| o.t_s).collect();
    let y: Vec<f64> = s.iter().map(|o| o.state.position_t_m.y).collect();
    let mean = y.iter().sum::<f64>() / y.len() as f64;
    let d: Vec<f64> = y.iter().map(|v| v - mean).collect();
    let amplitude_m = d.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let crossings: Vec<f64> = (1..d.len())
        .filter(|&i| (d[i - 1] < 0.0) != (d[i] < 0.0))
        .map(|i| t[i - 1] + (t[i] - t[i - 1]) * d[i - 1] / (d[i - 1] - d[i]))
        .collect();
    if crossings.len() < 3 || amplitude_m < 1e-5 {
        return None;
    }
    let half_period = (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
    let roll: Vec<f64> = s.iter().map(|o| o.euler.roll_rad).collect();
    let height: Vec<f64> = s.iter().map(|o| -o.state.position_t_m.z).collect();
    let abs_d: Vec<f64> = d.iter().map(|v| v.abs()).collect();
    let centre: Vec<f64> = height.iter().zip(&d).filter(|(_, v)| v.abs() < 2e-4).map(|(h, _)| *h).collect();
    Some(LateralMetrics {
        period_s: 2.0 * half_period,
        amplitude_m,
        roll_correlation: correlation(&d, &roll),
        height_offcentre_correlation: correlation(&abs_d, &height),
        height_at_centre_m: centre.iter().sum::<f64>() / centre.len().max(1) as f64,
    })
}

fn segments(run: &RunResult) -> Vec<SegmentMetrics> {
    let t_end = run.cart.last().map_or(0.0, |o| o.t_s);
    run.thrust_profile
        .intervals()
        .into_iter()
        .filter(|&(start, _, _)| start < t_end)
        .map(|(start, end, thrust_n)| {
            let end = end.min(t_end);
            let margin = 0.05 * (end - start);
            let inside = run.cart.iter().filter(|o| o.t_s > start + margin && o.t_s < end - margin);
            SegmentMetrics {
                start_s: start,
                end_s: end,
                thrust_n,
                mean_accel_m_s2: mean_of(inside, |o| o.acceleration_t_m_s2.x),
            }
        })
        .collect()
}
