//! The paper's figures 4 to 17 redone from our runs and models: the same quantities on the
//! same axes. Figures whose scenario this build does not simulate are listed as missing with
//! the reason, never drawn from anything else.

use crate::{timeline, Figure, Marker, Panel, PlotError, RunTable, Secondary, Series};
use maglaunch::launch::{CartDynamics, Simulation};
use maglaunch::models::levitation::LevitationLaw;

/// What the paper figures are made from.
pub struct PaperInputs<'a> {
    pub longitudinal: (&'a Simulation, &'a RunTable),
    pub lateral: (&'a Simulation, &'a RunTable),
    /// Takeoff runs: calm, headwind, tailwind, gust headwind, gust tailwind.
    pub takeoff: Option<[&'a RunTable; 5]>,
}

/// A figure the model cannot make, and why.
#[derive(Debug, Clone, PartialEq)]
pub struct Missing {
    pub name: &'static str,
    pub reason: &'static str,
}

pub const MISSING: [Missing; 1] =
    [Missing { name: "fig14", reason: "a photograph of the Bullit UAV, not a result" }];

fn col(t: &RunTable, c: &str, scale: f64) -> Result<Vec<f64>, PlotError> {
    t.scaled(c, scale)
}

fn time_panel(
    t: &RunTable,
    title: &str,
    y_label: &str,
    cols: &[(&str, &str, f64)],
) -> Result<Panel, PlotError> {
    let time = col(t, "t_s", 1.0)?;
    let mut p = Panel::new(title, "time t [s]", y_label);
    for (c, label, scale) in cols {
        p.series.push(Series::line(*label, time.clone(), col(t, c, *scale)?));
    }
    Ok(p.with_markers(&t.markers))
}

/// The markers of several runs (shared ones once).
fn markers_of(runs: &[&RunTable]) -> Vec<Marker> {
    let marks: Vec<(&[Marker], usize)> =
        runs.iter().enumerate().map(|(k, r)| (r.markers.as_slice(), k)).collect();
    timeline::merged(&marks)
}

/// The cart of a paper run (every paper figure's run has one).
fn cart_of(sim: &Simulation) -> Result<&CartDynamics, PlotError> {
    sim.cart().ok_or_else(|| PlotError::Read { dir: sim.name.clone(), message: "has no cart".into() })
}

fn law_of(sim: &Simulation) -> LevitationLaw {
    sim.cart().and_then(|c| c.models.levitation.closed_form_law()).copied().unwrap_or(LevitationLaw {
        f0_n: 28.42,
        decay_length_m: 3.131e-3,
        image_distance_m: None,
    })
}

fn fig04(inp: &PaperInputs<'_>) -> Result<Figure, PlotError> {
    let (lon, _) = inp.longitudinal;
    let zfc = LevitationLaw { image_distance_m: None, ..law_of(lon) };
    let fc = LevitationLaw { image_distance_m: Some(5.2e-3), ..zfc };
    let gaps: Vec<f64> = (0..=190).map(|i| 1.0 + 0.1 * i as f64).collect();
    let curve = |f: &dyn Fn(f64) -> f64| gaps.iter().map(|g| f(g * 1e-3)).collect::<Vec<f64>>();
    let mut p = Panel::new(
        "force of one support (four YBCO bulks) against the gap",
        "gap [mm]",
        "levitation force [N]",
    )
    .with(Series::line("ZFC: F0 exp(-g/lambda)", gaps.clone(), curve(&|g| zfc.force_n(g))))
    .with(Series::line("FC, d_FC = 3 mm (frozen image)", gaps.clone(), curve(&|g| fc.force_n(g))))
    .with(Series::line(
        "flux pinning component",
        gaps.clone(),
        curve(&|g| fc.force_n(g) - zfc.force_n(g)),
    ));
    if let Some(field) = inp.lateral.0.cart().and_then(|c| c.models.levitation.field()) {
        let meissner = curve(&|g| field.table.eval(0.0, g).map_or(f64::NAN, |f| -f.denergy_dg_n));
        let fcm = curve(&|g| field.vertical_force_n(g).unwrap_or(f64::NAN));
        p = p.with(Series::line("field model: Meissner (ZFC)", gaps.clone(), meissner)).with(Series::line(
            "field model: FC at 3 mm",
            gaps.clone(),
            fcm,
        ));
    }
    let lon_cart = cart_of(lon)?;
    let quarter_weight = lon_cart.cart.mass.mass_kg * lon_cart.models.gravity.g_m_s2 / 4.0;
    p = p.with(
        Series::markers("paper: 5.4 N at 5.2 mm; W/4 at 6.6 mm", vec![5.2, 6.6], vec![5.4, quarter_weight])
            .color(6),
    );
    Ok(Figure::new(
        "Fig. 4-5a: levitation force, ZFC and FC (d_FC = 3 mm), and the pinning component",
        vec![p],
    ))
}

fn fig05b(inp: &PaperInputs<'_>) -> Result<Figure, PlotError> {
    let Some(field) = inp.lateral.0.cart().and_then(|c| c.models.levitation.field()) else {
        return Err(PlotError::Read { dir: "paper-lateral".into(), message: "has no field model".into() });
    };
    let us: Vec<f64> = (0..=160).map(|i| -20.0 + 0.25 * i as f64).collect();
    let mut p = Panel::new(
        "support-averaged |dB_z/dz| across the rail (effective plane 4.38 mm above the support bottom)",
        "lateral offset from the rail centre [mm]",
        "|dB_z/dz| [T/m]",
    );
    for g in [2.88, 5.2, 6.6] {
        let y = us
            .iter()
            .map(|u| field.table.eval(u * 1e-3, g * 1e-3).map_or(f64::NAN, |f| f.dbw_dg_t_m.abs()))
            .collect();
        p = p.with(Series::line(format!("gap {g} mm"), us.clone(), y));
    }
    p = p.with(Series::markers("paper: 20.6 T/m at 5.2 mm", vec![0.0], vec![20.6]).color(6));
    Ok(Figure::new("Fig. 5b: vertical field gradient above the rail", vec![p]))
}

fn fig06(t: &RunTable) -> Result<Figure, PlotError> {
    let x = col(t, "cart_x_m", 1.0)?;
    let front: Vec<f64> = col(t, "gap_fl_m", 1e3)?;
    let rear: Vec<f64> = col(t, "gap_rl_m", 1e3)?;
    let p = Panel::new(
        "centre of the cart and its supports along the track",
        "x [m]",
        "height above the magnets [mm]",
    )
    .with(Series::line("centre", x.clone(), col(t, "cart_h_m", 1e3)?))
    .with(Series::line("front supports", x.clone(), front))
    .with(Series::line("rear supports", x.clone(), rear))
    .with(Series::line("rails", vec![x[0], *x.last().unwrap_or(&0.0)], vec![0.0, 0.0]).color(6));
    Ok(Figure::new("Fig. 6: trajectory of the longitudinal motion", vec![p]))
}

fn fig11(sim: &Simulation, t: &RunTable) -> Result<Figure, PlotError> {
    let d = cart_of(sim)?;
    let time = col(t, "t_s", 1.0)?;
    let weight = d.cart.mass.mass_kg * d.models.gravity.g_m_s2;
    let lev = col(t, "lev_force_n", 1.0)?;
    let a = d.cart.supports_b_m()[0].x;
    let (fl, fr, rl, rr) =
        (col(t, "fz_fl_n", 1.0)?, col(t, "fz_fr_n", 1.0)?, col(t, "fz_rl_n", 1.0)?, col(t, "fz_rr_n", 1.0)?);
    let lev_moment: Vec<f64> = (0..time.len()).map(|i| a * (fl[i] + fr[i] - rl[i] - rr[i])).collect();
    let grav_moment = -d.cart.mass.com_b_m.x * weight;
    let forces = Panel::new("vertical forces (up positive)", "time t [s]", "force [N]")
        .with(Series::line("levitation (four supports)", time.clone(), lev))
        .with(Series::line("gravity", time.clone(), vec![-weight; time.len()]))
        .with_markers(&t.markers);
    let moments = Panel::new(
        "pitching moments about the geometric centre (nose up positive)",
        "time t [s]",
        "moment [N m]",
    )
    .with(Series::line("levitation", time.clone(), lev_moment))
    .with(Series::line("gravity", time.clone(), vec![grav_moment; time.len()]))
    .with_markers(&t.markers);
    Ok(Figure::new("Fig. 11: forces (a) and pitching moments (b) on the cart", vec![forces, moments]))
}

fn fig12(t: &RunTable) -> Result<Figure, PlotError> {
    let x = col(t, "cart_x_m", 1.0)?;
    let top = Panel::new("top view (projection of the 3-D trajectory)", "x [m]", "lateral position y [mm]")
        .with(Series::line("centre", x.clone(), col(t, "cart_y_m", 1e3)?));
    let side = Panel::new("side view", "x [m]", "height [mm]")
        .with(Series::line("centre", x.clone(), col(t, "cart_h_m", 1e3)?))
        .with(Series::line("left supports (front)", x.clone(), col(t, "gap_fl_m", 1e3)?))
        .with(Series::line("right supports (front)", x.clone(), col(t, "gap_fr_m", 1e3)?));
    Ok(Figure::new("Fig. 12: trajectory after lateral destabilisation (two projections)", vec![top, side]))
}

fn fig13(t: &RunTable) -> Result<Figure, PlotError> {
    let time = col(t, "t_s", 1.0)?;
    let (y, h) = (col(t, "cart_y_m", 1e3)?, col(t, "cart_h_m", 1e3)?);
    let split = time.partition_point(|v| *v <= 0.18);
    let loop_panel =
        Panel::new("(d) height against lateral position", "lateral position y [mm]", "height [mm]")
            .with(
                Series::line(
                    "first 0.18 s",
                    y[..=split.min(y.len() - 1)].to_vec(),
                    h[..=split.min(h.len() - 1)].to_vec(),
                )
                .color(2),
            )
            .with(Series::line("after 0.18 s", y[split..].to_vec(), h[split..].to_vec()).color(1));
    Ok(Figure::new(
        "Fig. 13: lateral motion of the detached cart",
        vec![
            time_panel(t, "(a) lateral position", "y [mm]", &[("cart_y_m", "y", 1e3)])?,
            time_panel(
                t,
                "(b) roll angle (right side down > 0)",
                "roll [rad]",
                &[("cart_roll_rad", "roll", 1.0)],
            )?,
            time_panel(t, "(c) cart height", "height [mm]", &[("cart_h_m", "centre height", 1e3)])?,
            loop_panel,
        ],
    ))
}

/// One quantity of several runs against another, one series per run.
fn overlay(
    runs: &[&RunTable],
    title: &str,
    x: (&str, &str, f64),
    y: (&str, &str, f64),
) -> Result<Panel, PlotError> {
    let mut p = Panel::new(title, x.1, y.1);
    for (k, r) in runs.iter().enumerate() {
        p.series.push(Series::line(r.name.clone(), col(r, x.0, x.2)?, col(r, y.0, y.2)?).color(k));
    }
    if x.0 == T.0 {
        p.markers = markers_of(runs);
        p.keep_markers_of(&[y.0]);
    }
    Ok(p)
}

const T: (&str, &str, f64) = ("t_s", "time t [s]", 1.0);

/// Panel (a) of Figs. 15 and 17: the UAV's path.
fn uav_path(runs: &[&RunTable]) -> Result<Panel, PlotError> {
    overlay(runs, "(a) UAV trajectory", ("uav_x_m", "x [m]", 1.0), ("uav_h_m", "UAV height [m]", 1.0))
}

/// A four-panel takeoff figure (shorter panels, so it fits a screen).
fn takeoff_figure(title: &str, panels: Vec<Panel>) -> Figure {
    let mut f = Figure::new(title, panels);
    f.panel_height_px = 360;
    f
}

fn fig15(runs: &[&RunTable]) -> Result<Figure, PlotError> {
    Ok(takeoff_figure(
        "Fig. 15: influence of a constant 5 m/s head- or tailwind on the takeoff",
        vec![
            uav_path(runs)?,
            overlay(
                runs,
                "(b) launch cart trajectory",
                ("cart_x_m", "x [m]", 1.0),
                ("cart_h_m", "cart height [mm]", 1e3),
            )?,
            overlay(runs, "(c) UAV ground speed along the track", T, ("uav_vx_m_s", "v_x [m/s]", 1.0))?,
            overlay(runs, "(d) UAV lift force", T, ("uav_lift_n", "lift [N]", 1.0))?,
        ],
    ))
}

fn fig16(calm: &RunTable) -> Result<Figure, PlotError> {
    let t = col(calm, "t_s", 1.0)?;
    let climb = Panel::new("(a) climb rate", "time t [s]", "v_h [m/s]")
        .with(Series::line("cart", t.clone(), col(calm, "cart_vh_m_s", 1.0)?))
        .with(Series::line("UAV", t.clone(), col(calm, "uav_vh_m_s", 1.0)?))
        .with_markers(&calm.markers);
    let pitch = Panel::new("(b) pitch angle", "time t [s]", "pitch [rad]")
        .with(Series::line("cart", t.clone(), col(calm, "cart_pitch_rad", 1.0)?))
        .with(Series::line("UAV", t, col(calm, "uav_pitch_rad", 1.0)?))
        .with_markers(&calm.markers);
    Ok(Figure::new(
        "Fig. 16: climb rate (a) and pitch angle (b) of the cart and the UAV, calm air",
        vec![climb, pitch],
    ))
}

fn fig17(runs: &[&RunTable]) -> Result<Figure, PlotError> {
    Ok(takeoff_figure(
        "Fig. 17: influence of a 5 m/s half-sine gust at 2.3 s (Eq. 9)",
        vec![
            uav_path(runs)?,
            with_wind(
                overlay(
                    runs,
                    "(b) levitation force of the launch cart",
                    T,
                    ("lev_force_n", "force [N]", 1.0),
                )?,
                runs,
            )?,
            overlay(runs, "(c) UAV longitudinal velocity", T, ("uav_vx_m_s", "v_x [m/s]", 1.0))?,
            overlay(runs, "(d) UAV vertical velocity", T, ("uav_vh_m_s", "v_h [m/s]", 1.0))?,
        ],
    ))
}

/// `p` with the runs' wind along the track on a right-hand axis (dashed, in each run's colour).
fn with_wind(p: Panel, runs: &[&RunTable]) -> Result<Panel, PlotError> {
    let mut series = Vec::new();
    for (k, r) in runs.iter().enumerate() {
        series.push(Series::line("", col(r, "t_s", 1.0)?, col(r, "wind_x_m_s", 1.0)?).color(k).dashed());
    }
    let legend = Some("wind along x, each run's colour".to_owned());
    Ok(p.with_secondary(Secondary { y_label: "wind (+ tail) [m/s]".into(), series, legend }))
}

/// Every paper figure this build can make, with its file stem.
pub fn paper_figures(inp: &PaperInputs<'_>) -> Result<Vec<(&'static str, Figure)>, PlotError> {
    let (lon_sim, lon) = inp.longitudinal;
    let (_, lat) = inp.lateral;
    let two = |title: &str, a: Panel, b: Panel| Figure::new(title, vec![a, b]);
    Ok([
        ("fig04_levitation_force", fig04(inp)?),
        ("fig05_field_gradient", fig05b(inp)?),
        ("fig06_trajectory", fig06(lon)?),
        (
            "fig07_position_velocity",
            two(
                "Fig. 7: longitudinal position (a) and velocity (b)",
                time_panel(lon, "(a) position", "x [m]", &[("cart_x_m", "x", 1.0)])?,
                time_panel(lon, "(b) velocity", "v_x [m/s]", &[("cart_vx_m_s", "v_x", 1.0)])?,
            ),
        ),
        (
            "fig08_vertical_position_velocity",
            two(
                "Fig. 8: vertical position (a) and velocity (b)",
                time_panel(lon, "(a) height of the centre", "height [mm]", &[("cart_h_m", "h", 1e3)])?,
                time_panel(lon, "(b) vertical velocity (up)", "v_h [m/s]", &[("cart_vh_m_s", "v_h", 1.0)])?,
            ),
        ),
        (
            "fig09_pitch",
            two(
                "Fig. 9: pitch angle (a) and pitch rate (b)",
                time_panel(
                    lon,
                    "(a) pitch (nose up > 0)",
                    "pitch [rad]",
                    &[("cart_pitch_rad", "pitch", 1.0)],
                )?,
                time_panel(lon, "(b) pitch rate", "q [rad/s]", &[("cart_q_rad_s", "q", 1.0)])?,
            ),
        ),
        (
            "fig10_acceleration",
            two(
                "Fig. 10: acceleration along the track (a) and vertical (b)",
                time_panel(lon, "(a) longitudinal", "a_x [m/s^2]", &[("cart_ax_m_s2", "a_x", 1.0)])?,
                time_panel(lon, "(b) vertical (up)", "a_h [m/s^2]", &[("cart_ah_m_s2", "a_h", 1.0)])?,
            ),
        ),
        ("fig11_forces_moments", fig11(lon_sim, lon)?),
        ("fig12_trajectory_lateral", fig12(lat)?),
        ("fig13_lateral_motion", fig13(lat)?),
    ]
    .into_iter()
    .chain(takeoff_figures(inp)?)
    .collect())
}

fn takeoff_figures(inp: &PaperInputs<'_>) -> Result<Vec<(&'static str, Figure)>, PlotError> {
    let Some([calm, head, tail, gust_head, gust_tail]) = inp.takeoff else { return Ok(Vec::new()) };
    Ok(vec![
        ("fig15_takeoff_wind", fig15(&[calm, head, tail])?),
        ("fig16_climb_pitch", fig16(calm)?),
        ("fig17_gust", fig17(&[calm, gust_head, gust_tail])?),
    ])
}
