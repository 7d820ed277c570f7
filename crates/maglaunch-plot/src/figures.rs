//! The standard figures of one or several runs: trajectory, speeds, accelerations, attitude,
//! gaps, forces, when the cart moves sideways the lateral motion, the UAV of a takeoff, and a
//! landing's touchdown, capture and braking. Several runs overlay in
//! each panel (one series per run); with `diff`, the runs after the first are drawn as their
//! difference from the first at the first's times (against the first's x on panels whose x
//! axis is not time: the trajectory's height differences along the track). Every time axis
//! carries the runs' markers (events, thrust switches, gust windows).

use crate::{timeline, Figure, Panel, PlotError, RunTable, Series};

/// How the standard figures are drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Options {
    /// Runs after the first as differences from the first.
    pub diff: bool,
    /// Angles in degrees (attitude, angle of attack); radians otherwise.
    pub degrees: bool,
}

/// Names of the standard figures, in the order they are made.
pub const STANDARD: [&str; 9] =
    ["trajectory", "speeds", "accelerations", "attitude", "gaps", "forces", "lateral", "takeoff", "landing"];

/// One quantity of a time panel: column, legend label, scale to display units.
type Quantity = (&'static str, &'static str, f64);

/// Linear interpolation of `(x, y)` (x increasing) at `at`.
fn interpolate(x: &[f64], y: &[f64], at: f64) -> f64 {
    let i = x.partition_point(|v| *v < at).clamp(1, x.len().max(2) - 1);
    if x.len() < 2 {
        return y.first().copied().unwrap_or(f64::NAN);
    }
    let t = (at - x[i - 1]) / (x[i] - x[i - 1]);
    y[i - 1] + t.clamp(0.0, 1.0) * (y[i] - y[i - 1])
}

fn label(runs: &[RunTable], run: &RunTable, q: &str, several_quantities: bool, diff: bool) -> String {
    let name = if diff { format!("{} - {}", run.name, runs[0].name) } else { run.name.clone() };
    match (runs.len() > 1, several_quantities) {
        (true, true) => format!("{name}: {q}"),
        (true, false) => name,
        (false, _) => q.to_owned(),
    }
}

/// A panel of quantities against `x` for every run (or, with `diff`, each later run's
/// difference from the first at the first's times, against the first's `x`).
fn panel(
    runs: &[RunTable],
    title: &str,
    x: Quantity,
    y_label: &str,
    qs: &[Quantity],
    diff: bool,
) -> Result<Panel, PlotError> {
    let mut p = Panel::new(
        title,
        x.1,
        if diff { format!("difference from {}: {y_label}", runs[0].name) } else { y_label.to_owned() },
    );
    let base = &runs[0];
    let base_t = base.column("t_s")?;
    for (k, run) in runs.iter().enumerate() {
        if diff && k == 0 {
            continue;
        }
        let t = run.column("t_s")?;
        for (j, q) in qs.iter().enumerate() {
            let ys = run.scaled(q.0, q.2)?;
            let name = label(runs, run, q.1, qs.len() > 1, diff);
            let s = if diff {
                let by = base.scaled(q.0, q.2)?;
                let d: Vec<f64> =
                    base_t.iter().zip(&by).map(|(tb, b)| interpolate(t, &ys, *tb) - b).collect();
                Series::line(name, base.scaled(x.0, x.2)?, d)
            } else {
                Series::line(name, run.scaled(x.0, x.2)?, ys)
            };
            let (left, right_side) = left_counterpart(qs, j);
            let s = s.color(k * qs.len() + left);
            p.series.push(if right_side { s.dashed() } else { s });
        }
    }
    if x.0 == T.0 {
        let marks: Vec<(&[crate::Marker], usize)> =
            runs.iter().enumerate().map(|(k, r)| (r.markers.as_slice(), k * qs.len())).collect();
        p.markers = timeline::merged(&marks);
        p.keep_markers_of(&qs.iter().map(|q| q.0).collect::<Vec<_>>());
    }
    Ok(p)
}

const T: Quantity = ("t_s", "time t [s]", 1.0);

/// The four supports' gaps, in millimetres.
const SUPPORT_GAPS_MM: [Quantity; 4] = [
    ("gap_fl_m", "front-left", 1e3),
    ("gap_fr_m", "front-right", 1e3),
    ("gap_rl_m", "rear-left", 1e3),
    ("gap_rr_m", "rear-right", 1e3),
];

/// Where a right-hand support's quantity (`gap_fr_m`, `fy_rr_n`) has its left-hand twin among
/// `qs`: the twin's index (its colour) and `true` (drawn dashed), so that a symmetric run's
/// left and right traces, which coincide, both show: colour by position, dash by side.
fn left_counterpart(qs: &[Quantity], j: usize) -> (usize, bool) {
    let twin = |name: &str| {
        let parts: Vec<&str> = name.split('_').collect();
        let at = parts.iter().position(|p| matches!(*p, "fr" | "rr"))?;
        let mut left = parts.clone();
        let code = if parts[at] == "fr" { "fl" } else { "rl" };
        left[at] = code;
        Some(left.join("_"))
    };
    match twin(qs[j].0).and_then(|left| qs.iter().position(|q| q.0 == left)) {
        Some(i) => (i, true),
        None => (j, false),
    }
}

fn moves_sideways(runs: &[RunTable]) -> bool {
    runs.iter().any(|r| r.column("cart_y_m").is_ok_and(|y| y.iter().any(|v| v.abs() > 1e-6)))
}

/// The standard figure `name` of `runs`; `None` for the lateral figure of runs that never
/// move sideways.
pub fn standard(name: &str, runs: &[RunTable], opts: Options) -> Result<Option<Figure>, PlotError> {
    let diff = opts.diff;
    let (deg, unit) = if opts.degrees { (180.0 / std::f64::consts::PI, "deg") } else { (1.0, "rad") };
    let title = |what: &str| {
        let names: Vec<&str> = runs.iter().map(|r| r.name.as_str()).collect();
        format!("{what}: {}", names.join(" vs "))
    };
    // The cart's figures need a cart in every run (a free flight has the UAV only).
    let cart_figure = STANDARD.contains(&name) && name != "takeoff" && name != "landing";
    if cart_figure && !runs.iter().all(|r| r.has("cart_x_m")) {
        return Ok(None);
    }
    let fig = match name {
        "trajectory" => Figure::new(
            title("Trajectory (side view)"),
            vec![panel(
                runs,
                "centre and support heights along the track",
                ("cart_x_m", "distance along the track x [m]", 1.0),
                "height above the magnets [mm]",
                &[
                    ("cart_h_m", "centre", 1e3),
                    ("gap_fl_m", "front-left support", 1e3),
                    ("gap_rl_m", "rear-left support", 1e3),
                ],
                diff,
            )?],
        ),
        "speeds" => Figure::new(
            title("Speeds"),
            vec![
                panel(runs, "longitudinal", T, "v_x [m/s]", &[("cart_vx_m_s", "v_x", 1.0)], diff)?,
                panel(runs, "vertical (up)", T, "v_h [m/s]", &[("cart_vh_m_s", "v_h", 1.0)], diff)?,
                panel(runs, "lateral (right)", T, "v_y [m/s]", &[("cart_vy_m_s", "v_y", 1.0)], diff)?,
            ],
        ),
        "accelerations" => Figure::new(
            title("Accelerations"),
            vec![
                panel(runs, "longitudinal", T, "a_x [m/s^2]", &[("cart_ax_m_s2", "a_x", 1.0)], diff)?,
                panel(runs, "vertical (up)", T, "a_h [m/s^2]", &[("cart_ah_m_s2", "a_h", 1.0)], diff)?,
            ],
        ),
        "attitude" => Figure::new(
            title("Attitude"),
            vec![
                panel(
                    runs,
                    "roll (right side down > 0)",
                    T,
                    &format!("roll [{unit}]"),
                    &[("cart_roll_rad", "roll", deg)],
                    diff,
                )?,
                panel(
                    runs,
                    "pitch (nose up > 0)",
                    T,
                    &format!("pitch [{unit}]"),
                    &[("cart_pitch_rad", "pitch", deg)],
                    diff,
                )?,
                panel(
                    runs,
                    "yaw (nose right > 0)",
                    T,
                    &format!("yaw [{unit}]"),
                    &[("cart_yaw_rad", "yaw", deg)],
                    diff,
                )?,
            ],
        ),
        "gaps" => Figure::new(
            title("Support gaps"),
            vec![panel(
                runs,
                "gap between support bottom and rail top",
                T,
                "gap [mm]",
                &SUPPORT_GAPS_MM,
                diff,
            )?],
        ),
        "forces" => Figure::new(
            title("Forces"),
            vec![
                panel(
                    runs,
                    "total levitation force (up) and motor thrust",
                    T,
                    "force [N]",
                    &[("lev_force_n", "levitation", 1.0), ("thrust_n", "thrust", 1.0)],
                    diff,
                )?,
                panel(
                    runs,
                    "vertical force of each support",
                    T,
                    "force [N]",
                    &[
                        ("fz_fl_n", "front-left", 1.0),
                        ("fz_fr_n", "front-right", 1.0),
                        ("fz_rl_n", "rear-left", 1.0),
                        ("fz_rr_n", "rear-right", 1.0),
                    ],
                    diff,
                )?,
            ],
        ),
        "lateral" if moves_sideways(runs) => Figure::new(
            title("Lateral motion"),
            vec![
                panel(runs, "lateral position of the centre", T, "y [mm]", &[("cart_y_m", "y", 1e3)], diff)?,
                panel(
                    runs,
                    "height against lateral position",
                    ("cart_y_m", "lateral position y [mm]", 1e3),
                    "height [mm]",
                    &[("cart_h_m", "centre height", 1e3)],
                    diff,
                )?,
            ],
        ),
        "lateral" => return Ok(None),
        "takeoff" if runs.iter().all(|r| r.has("uav_x_m")) => Figure::new(
            title("The UAV"),
            vec![
                panel(
                    runs,
                    "UAV path",
                    ("uav_x_m", "x [m]", 1.0),
                    "height [m]",
                    &[("uav_h_m", "UAV", 1.0)],
                    diff,
                )?,
                panel(
                    runs,
                    "UAV speeds",
                    T,
                    "speed [m/s]",
                    &[("uav_airspeed_m_s", "airspeed", 1.0), ("uav_vx_m_s", "ground speed v_x", 1.0)],
                    diff,
                )?,
                panel(
                    runs,
                    "angle of attack",
                    T,
                    &format!("alpha [{unit}]"),
                    &[("uav_alpha_rad", "alpha", deg)],
                    diff,
                )?,
                panel(
                    runs,
                    "lift and mount normal force",
                    T,
                    "force [N]",
                    &[("uav_lift_n", "lift", 1.0), ("mount_normal_force_n", "mount normal force", 1.0)],
                    diff,
                )?,
            ],
        ),
        "takeoff" => return Ok(None),
        "landing" if runs.iter().all(|r| r.has("rel_along_m") && r.has("cart_x_m")) => {
            let near: Vec<RunTable> = runs.iter().map(around_touchdown).collect();
            landing_figure(&near, title("The landing, from 1.5 s before the touchdown"), diff)?
        }
        "landing" => return Ok(None),
        other => return Err(PlotError::UnknownFigure { name: other.into(), known: STANDARD.join(", ") }),
    };
    Ok(Some(fig))
}

/// The rows of `run` from 1.5 s before its touchdown (its `touchdown` marker) to 2.5 s after
/// it, with the markers there; all of it without one.
fn around_touchdown(run: &RunTable) -> RunTable {
    let Ok(t) = run.column("t_s") else { return run.clone() };
    let Some(t_td) = run.markers.iter().find(|m| m.label == "touchdown").map(|m| m.t_s) else {
        return run.clone();
    };
    let (from, to) = (t_td - 1.5, t_td + 2.5);
    let keep: Vec<bool> = t.iter().map(|t| (from..=to).contains(t)).collect();
    let data = run
        .data
        .iter()
        .map(|c| c.iter().zip(&keep).filter(|(_, k)| **k).map(|(v, _)| *v).collect())
        .collect();
    let markers = run.markers.iter().filter(|m| (from..=to).contains(&m.t_s)).cloned().collect();
    RunTable { data, markers, ..run.clone() }
}

/// The landing's figure: the UAV against the mount point, the relative speeds, the loads on
/// the UAV with the motor's thrust, the cart's gaps.
fn landing_figure(runs: &[RunTable], title: String, diff: bool) -> Result<Figure, PlotError> {
    Ok(Figure::new(
        title,
        vec![
            panel(
                runs,
                "UAV CoM against the mount point",
                T,
                "offset [m]",
                &[("rel_along_m", "along", 1.0), ("rel_across_m", "across", 1.0), ("rel_h_m", "height", 1.0)],
                diff,
            )?,
            panel(
                runs,
                "UAV speed over the mount point",
                T,
                "speed [m/s]",
                &[("rel_vx_m_s", "along", 1.0), ("rel_vy_m_s", "across", 1.0), ("rel_vh_m_s", "up", 1.0)],
                diff,
            )?,
            panel(
                runs,
                "loads on the UAV (pads, then cradle) and the motor's thrust",
                T,
                "force [N]",
                &[
                    ("mount_normal_force_n", "normal", 1.0),
                    ("pad_friction_n", "pad friction", 1.0),
                    ("thrust_n", "motor thrust", 1.0),
                ],
                diff,
            )?,
            panel(runs, "support gaps", T, "gap [mm]", &SUPPORT_GAPS_MM, diff)?,
        ],
    ))
}
