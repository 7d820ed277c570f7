//! The markers a run's time-axis figures carry: its events (separation, stall, failures), the
//! motor's thrust switches as actually applied, and the wind's gust windows. Built from a run
//! in memory (events, applied thrust profile, the simulation's wind) or from a run directory
//! (`summary.json`'s events and thrust segments, `scenario.toml`'s `[[wind.gusts]]`), so the
//! CLI's `plot` and `paper` mark the same things.

use crate::{Marker, MarkerKind};
use maglaunch::launch::{Event, Meaning, RunResult, Simulation};

fn event_kind(meaning: Option<Meaning>) -> MarkerKind {
    match meaning {
        Some(Meaning::Failure | Meaning::ModelLimit) => MarkerKind::Failure,
        _ => MarkerKind::Event,
    }
}

/// An event's marker: its name in words, and the detail (the separation's rule, a support).
fn event_marker(name: &str, detail: Option<&str>, t_s: f64) -> Marker {
    let words = name.replace('_', " ");
    let label = match detail {
        Some(d) => format!("{words} ({})", d.trim_start_matches("support ")),
        None => words,
    };
    Marker {
        t_s,
        end_s: None,
        label,
        kind: event_kind(Event::meaning_of_name(name)),
        color: None,
        of_cart: false,
    }
}

fn newtons(f: f64) -> String {
    let s = format!("{f:.1}");
    s.strip_suffix(".0").map_or(s.clone(), str::to_owned)
}

/// The thrust switches of `(start, end, thrust)` segments: between segments of different
/// thrust, and to zero where the last segment ends before `t_end_s`.
fn thrust_markers(segments: &[(f64, f64, f64)], t_end_s: f64) -> Vec<Marker> {
    let mut out = Vec::new();
    let mut at = |t_s: f64, from: f64, to: f64| {
        let label = format!("thrust {} -> {} N", newtons(from), newtons(to));
        out.push(Marker { t_s, end_s: None, label, kind: MarkerKind::Event, color: None, of_cart: true });
    };
    for w in segments.windows(2) {
        if w[0].2 != w[1].2 {
            at(w[1].0, w[0].2, w[1].2);
        }
    }
    if let Some(last) = segments.last() {
        if last.1 < t_end_s && last.2 != 0.0 {
            at(last.1, last.2, 0.0);
        }
    }
    out
}

/// A gust's window, labelled by its size and axis (not its sign: a head- and a tailwind gust
/// at one time share one band in an overlay; the legend says which run is which).
fn gust_marker(start_s: f64, duration_s: f64, amplitude_m_s: f64, axis: &str) -> Marker {
    Marker {
        t_s: start_s,
        end_s: Some(start_s + duration_s),
        label: format!("gust {} m/s along {axis}", newtons(amplitude_m_s.abs())),
        kind: MarkerKind::Window,
        color: None,
        of_cart: false,
    }
}

/// Markers of a run in memory; `sim` adds its wind's gusts.
pub fn of_run(run: &RunResult, sim: Option<&Simulation>) -> Vec<Marker> {
    let mut out: Vec<Marker> = run
        .events
        .iter()
        .filter(|e| !matches!(e.event, Event::ThrustChange))
        .map(|e| event_marker(e.name(), e.event.detail().as_deref(), e.t_s))
        .collect();
    let t_end = if run.is_empty() { 0.0 } else { run.t_s(run.len() - 1) };
    out.extend(thrust_markers(&run.thrust_profile.intervals(), t_end));
    if let Some(uav) = sim.and_then(Simulation::uav) {
        for g in &uav.wind.gusts {
            let d = g.direction_t;
            let axis = if d.x.abs() >= d.y.abs().max(d.z.abs()) {
                "x"
            } else if d.y.abs() >= d.z.abs() {
                "y"
            } else {
                "h"
            };
            let signed = g.amplitude_m_s * [d.x, d.y, d.z].into_iter().sum::<f64>().signum();
            out.push(gust_marker(g.start_s, g.duration_s, signed, axis));
        }
    }
    sorted(out)
}

/// Markers of a run directory: `summary` is its `summary.json`, `scenario` its resolved
/// `scenario.toml` (absent for an older run).
pub fn of_dir(summary: &serde_json::Value, scenario: Option<&toml::Table>, t_end_s: f64) -> Vec<Marker> {
    let mut out: Vec<Marker> = summary["events"]
        .as_array()
        .into_iter()
        .flatten()
        .filter_map(|e| {
            let (name, t) = (e["name"].as_str()?, e["t_s"].as_f64()?);
            (name != "thrust_change").then(|| event_marker(name, e["detail"].as_str(), t))
        })
        .collect();
    let segments: Vec<(f64, f64, f64)> = summary["metrics"]["thrust_segments"]
        .as_array()
        .into_iter()
        .flatten()
        .filter_map(|s| Some((s["start_s"].as_f64()?, s["end_s"].as_f64()?, s["thrust_n"].as_f64()?)))
        .collect();
    out.extend(thrust_markers(&segments, t_end_s));
    let gusts = scenario.and_then(|s| s.get("wind")).and_then(|w| w.get("gusts")).and_then(|g| g.as_array());
    for g in gusts.into_iter().flatten() {
        let num = |k: &str| g.get(k).and_then(|v| v.as_float().or_else(|| v.as_integer().map(|i| i as f64)));
        if let (Some(start), Some(duration), Some(amplitude)) =
            (num("start_s"), num("duration_s"), num("amplitude_m_s"))
        {
            let axis = g.get("axis").and_then(|a| a.as_str()).unwrap_or("x");
            out.push(gust_marker(start, duration, amplitude, axis));
        }
    }
    sorted(out)
}

fn sorted(mut m: Vec<Marker>) -> Vec<Marker> {
    m.sort_by(|a, b| a.t_s.total_cmp(&b.t_s));
    m
}

/// The markers of several runs on one panel, each run given with its palette colour. A
/// marker all its runs have at one time is drawn once; one whose time differs between runs
/// is drawn once per run in the run's colour (failures stay red), labelled on the first only,
/// so three separations read as three lines and one label, not three overlapping labels.
pub fn merged(runs: &[(&[Marker], usize)]) -> Vec<Marker> {
    let mut out: Vec<Marker> = Vec::new();
    let all: Vec<(&Marker, usize)> =
        runs.iter().flat_map(|(ms, c)| ms.iter().map(move |m| (m, *c))).collect();
    let mut labels: Vec<&str> = all.iter().map(|(m, _)| m.label.as_str()).collect();
    labels.sort_unstable();
    labels.dedup();
    for label in labels {
        let group: Vec<&(&Marker, usize)> = all.iter().filter(|(m, _)| m.label == label).collect();
        let t0 = group[0].0.t_s;
        if group.iter().all(|(m, _)| (m.t_s - t0).abs() < 1e-9 && m.end_s == group[0].0.end_s) {
            out.push(group[0].0.clone());
            continue;
        }
        for (k, (m, color)) in group.iter().enumerate() {
            let color = (m.kind != MarkerKind::Failure).then_some(*color);
            let label = if k == 0 { m.label.clone() } else { String::new() };
            out.push(Marker { label, color, ..(*m).clone() });
        }
    }
    sorted(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn analytic_thrust_switches_and_the_end_of_thrust_are_marked() {
        let m = thrust_markers(&[(0.0, 2.17, 50.0), (2.17, 4.98, -20.0)], 6.0);
        let labels: Vec<(&str, f64)> = m.iter().map(|m| (m.label.as_str(), m.t_s)).collect();
        assert_eq!(labels, [("thrust 50 -> -20 N", 2.17), ("thrust -20 -> 0 N", 4.98)]);
        assert!(thrust_markers(&[(0.0, 6.0, 50.0)], 6.0).is_empty(), "no switch, no marker");
    }

    #[test]
    fn analytic_failures_are_failure_markers_and_shared_markers_are_drawn_once() {
        assert_eq!(event_marker("rail_contact", Some("support fl"), 1.0).kind, MarkerKind::Failure);
        assert_eq!(event_marker("rail_contact", Some("support fl"), 1.0).label, "rail contact (fl)");
        assert_eq!(event_marker("separation", Some("lift"), 1.0).kind, MarkerKind::Event);
        let a = [event_marker("separation", None, 2.0), gust_marker(2.3, 1.0, -5.0, "x")];
        let b = [event_marker("separation", None, 2.1), gust_marker(2.3, 1.0, 5.0, "x")];
        let m = merged(&[(&a, 0), (&b, 3)]);
        let got: Vec<(&str, f64, Option<usize>)> =
            m.iter().map(|m| (m.label.as_str(), m.t_s, m.color)).collect();
        assert_eq!(
            got,
            [("separation", 2.0, Some(0)), ("", 2.1, Some(3)), ("gust 5 m/s along x", 2.3, None)]
        );
    }
}
