//! Every figure renders to a valid image of the size its layout asks for; the HTML report is
//! self-contained.

use maglaunch::scenario::load_simulation;
use maglaunch_plot::figures::{standard, Options, STANDARD};
use maglaunch_plot::paper_figures::{paper_figures, PaperInputs, MISSING};
use maglaunch_plot::report::{html, markdown, ReportInputs};
use maglaunch_plot::{render, Figure, LegendPlace, MarkerKind, RunTable};
use std::path::{Path, PathBuf};

fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("maglaunch-plot-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Width and height from a PNG's IHDR chunk, after checking the signature.
fn png_size(path: &Path) -> (u32, u32) {
    let b = std::fs::read(path).unwrap();
    assert_eq!(&b[..8], b"\x89PNG\r\n\x1a\n", "{} is not a PNG", path.display());
    assert_eq!(&b[12..16], b"IHDR");
    let be = |i: usize| u32::from_be_bytes([b[i], b[i + 1], b[i + 2], b[i + 3]]);
    (be(16), be(20))
}

/// Renders `fig` and checks the image, and that no panel's legend covers what it draws.
fn check_png(fig: &Figure, path: &Path) {
    let reports = render(fig, path).unwrap();
    assert_eq!(png_size(path), fig.size_px(), "{}", path.display());
    assert!(std::fs::metadata(path).unwrap().len() > 10_000, "{} looks empty", path.display());
    assert_eq!(reports.len(), fig.panels.len());
    for (panel, r) in fig.panels.iter().zip(&reports) {
        let labelled = panel.series.iter().any(|s| !s.label.is_empty());
        assert_eq!(labelled, r.legend != LegendPlace::None, "{}: {}", path.display(), panel.title);
        assert!(r.drawn_px > 100, "{}: {}: placement saw nothing drawn", path.display(), panel.title);
        assert_eq!(
            r.covered_px,
            0,
            "{}: {}: the legend covers data at {:?}",
            path.display(),
            panel.title,
            r.legend
        );
        assert_eq!(r.label_covered_px, 0, "{}: {}: an event label covers data", path.display(), panel.title);
        assert_eq!(r.label_overlaps, 0, "{}: {}: event labels overlap", path.display(), panel.title);
    }
}

fn run_table(preset: &str, set: &[&str]) -> RunTable {
    let set: Vec<String> = set.iter().map(|s| s.to_string()).collect();
    let sim = load_simulation(preset, &set).unwrap();
    RunTable::from_simulation_run(&sim, &sim.run().unwrap())
}

#[test]
fn regress_every_standard_figure_of_a_run_renders() {
    let dir = temp("standard");
    let run = load_simulation("paper-lateral", &[]).unwrap().run().unwrap();
    let t = [RunTable::from_run(&run)];
    for name in STANDARD.iter().filter(|n| !["takeoff", "landing"].contains(*n)) {
        let fig =
            standard(name, &t, Options::default()).unwrap().expect("the lateral run has every cart figure");
        check_png(&fig, &dir.join(format!("{name}.png")));
    }
    assert!(standard("takeoff", &t, Options::default()).unwrap().is_none(), "no UAV, no takeoff figure");
    let takeoff = [RunTable::from_run(&load_simulation("paper-takeoff-calm", &[]).unwrap().run().unwrap())];
    check_png(&standard("takeoff", &takeoff, Options::default()).unwrap().unwrap(), &dir.join("takeoff.png"));
    for no_landing in [&t, &takeoff] {
        assert!(standard("landing", no_landing, Options::default()).unwrap().is_none(), "no landing figure");
    }
    // A landing's figure: its four panels from 1.5 s before the touchdown to 2.5 s after.
    let run = load_simulation("landing-calm", &[]).unwrap().run().unwrap();
    let t_td = run.touchdown.as_ref().unwrap().t_s;
    let landing = [RunTable::from_run(&run)];
    let fig = standard("landing", &landing, Options::default()).unwrap().expect("a landing figure");
    assert_eq!(fig.panels.len(), 4);
    let xs = fig.panels.iter().flat_map(|p| &p.series).flat_map(|s| s.x.iter().copied());
    let (lo, hi) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| (lo.min(x), hi.max(x)));
    assert!(
        lo >= t_td - 1.5 && lo < t_td - 1.4 && hi <= t_td + 2.5 && hi > t_td + 2.4,
        "{lo}..{hi} about {t_td}"
    );
    check_png(&fig, &dir.join("landing.png"));
    let fig = standard("speeds", &t, Options::default()).unwrap().unwrap();
    render(&fig, &dir.join("speeds.svg")).unwrap();
    assert!(std::fs::read_to_string(dir.join("speeds.svg")).unwrap().contains("<svg"));
    assert!(std::fs::read_dir(&dir).unwrap().all(|e| !e
        .unwrap()
        .file_name()
        .to_string_lossy()
        .contains(".tmp")));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn regress_overlay_and_difference_plots_render() {
    let dir = temp("overlay");
    let a = RunTable::from_run(&load_simulation("paper-longitudinal", &[]).unwrap().run().unwrap());
    let b = RunTable::from_run(
        &load_simulation("paper-longitudinal", &["cart.com.x_m=0.15".into()]).unwrap().run().unwrap(),
    );
    let runs = [a, b];
    let overlay = standard("gaps", &runs, Options::default()).unwrap().unwrap();
    assert_eq!(overlay.panels[0].series.len(), 8, "four gaps of each run");
    check_png(&overlay, &dir.join("gaps.png"));
    let diff = standard("speeds", &runs, Options { diff: true, ..Options::default() }).unwrap().unwrap();
    assert_eq!(diff.panels[0].series.len(), 1, "one difference series");
    check_png(&diff, &dir.join("speeds_diff.png"));
    assert!(
        standard("lateral", &runs[..1], Options::default()).unwrap().is_none(),
        "no lateral figure without lateral motion"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The paper's figures from every paper preset's run, as `paper` makes them.
fn paper_figure_set() -> Vec<(&'static str, Figure)> {
    let lon_sim = load_simulation("paper-longitudinal", &[]).unwrap();
    let lat_sim = load_simulation("paper-lateral", &[]).unwrap();
    let (lon, lat) = (run_table("paper-longitudinal", &[]), run_table("paper-lateral", &[]));
    let takeoffs: [RunTable; 5] = [
        "paper-takeoff-calm",
        "paper-takeoff-headwind",
        "paper-takeoff-tailwind",
        "paper-gust-headwind",
        "paper-gust-tailwind",
    ]
    .map(|p| run_table(p, &[]));
    paper_figures(&PaperInputs {
        longitudinal: (&lon_sim, &lon),
        lateral: (&lat_sim, &lat),
        takeoff: Some(takeoffs.each_ref()),
    })
    .unwrap()
}

#[test]
fn regress_paper_figures_and_a_self_contained_report() {
    let dir = temp("paper");
    let figs = paper_figure_set();
    let mut written = Vec::new();
    for (stem, fig) in &figs {
        check_png(fig, &dir.join(format!("{stem}.png")));
        written.push((stem.to_string(), fig.title.clone()));
    }
    assert!(
        figs.iter().any(|(s, _)| s.starts_with("fig07")) && figs.iter().any(|(s, _)| s.starts_with("fig13"))
    );
    let md =
        markdown(&ReportInputs { claims: &[], unreproducible: &[], figures: &written, missing: &MISSING });
    assert!(md.contains("missing fig14"), "figures the model cannot make are listed, never faked");
    let page = html(&md, &dir).unwrap();
    assert_eq!(page.matches("data:image/png;base64,").count(), figs.len());
    for external in ["http:", "https:", "src=\"//", "href=", "<script", "@import", "url("] {
        assert!(!page.contains(external), "the report must need no network: found {external}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn regress_time_axes_mark_separation_thrust_switches_and_the_gust() {
    let calm = run_table("paper-takeoff-calm", &[]);
    let speeds = standard("takeoff", std::slice::from_ref(&calm), Options::default()).unwrap().unwrap();
    let labels: Vec<&str> = speeds.panels[1].markers.iter().map(|m| m.label.as_str()).collect();
    // The UAV's speeds: its separation, not the cart's thrust switch (drawn on the cart's panels).
    assert!(labels.contains(&"separation (lift)") && !labels.contains(&"thrust 50 -> -20 N"), "{labels:?}");
    let forces = standard("forces", std::slice::from_ref(&calm), Options::default()).unwrap().unwrap();
    assert!(forces.panels[0].markers.iter().any(|m| m.label == "thrust 50 -> -20 N"));
    let sep = speeds.panels[1].markers.iter().find(|m| m.label.starts_with("separation")).unwrap();
    assert!((sep.t_s - 2.17).abs() < 0.05, "the paper's 2.2 s separation: {}", sep.t_s);
    assert!(speeds.panels[0].markers.is_empty(), "the UAV path's x axis is distance: no time markers");
    // A failure is a failure marker: the cart alone with the CoM far aft touches the rails.
    let failed = run_table("paper-longitudinal", &["cart.com.x_m=0.6"]);
    let gaps = standard("gaps", std::slice::from_ref(&failed), Options::default()).unwrap().unwrap();
    assert!(
        gaps.panels[0].markers.iter().any(|m| m.kind == MarkerKind::Failure),
        "{:?}",
        gaps.panels[0].markers
    );
    // Fig. 17 (b): the gust window, and the wind itself on a right-hand axis.
    let figs = paper_figure_set();
    let fig17 = &figs.iter().find(|(s, _)| *s == "fig17_gust").unwrap().1;
    let force = &fig17.panels[1];
    let window = force.markers.iter().find(|m| m.kind == MarkerKind::Window).expect("the gust window");
    assert_eq!((window.t_s, window.end_s), (2.3, Some(3.3)));
    let wind = force.secondary.as_ref().expect("the wind on a second axis");
    let peak = |k: usize| wind.series[k].y.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
    assert_eq!(wind.series.len(), 3);
    assert!(
        peak(0) < 1e-12 && (peak(1) - 5.0).abs() < 0.01 && (peak(2) - 5.0).abs() < 0.01,
        "{} {} {}",
        peak(0),
        peak(1),
        peak(2)
    );
}

#[test]
fn regress_a_difference_figure_shows_differences_also_along_the_track() {
    let a = run_table("paper-longitudinal", &[]);
    let b = run_table("paper-longitudinal", &["cart.com.x_m=0.15"]);
    let runs = [a.clone(), b.clone()];
    let diff = Options { diff: true, ..Options::default() };
    let overlay = standard("trajectory", &runs, Options::default()).unwrap().unwrap();
    let d = standard("trajectory", &runs, diff).unwrap().unwrap();
    assert_ne!(overlay, d, "the diff trajectory was the overlay");
    let s = &d.panels[0].series;
    assert_eq!(s.len(), 3, "one difference series per quantity of the second run");
    // At the base's times the difference is b - a (the runs share their time grid).
    let (ha, hb) = (a.column("cart_h_m").unwrap(), b.column("cart_h_m").unwrap());
    for i in [0, 500, 1500] {
        assert!((s[0].y[i] - 1e3 * (hb[i] - ha[i])).abs() < 1e-9, "row {i}");
    }
    assert!(s[0].y.iter().any(|v| v.abs() > 0.01), "the CoM change moves the cart by more than 10 um");
    let same = standard("trajectory", &[a.clone(), a], diff).unwrap().unwrap();
    assert!(
        same.panels[0].series.iter().all(|s| s.y.iter().all(|v| *v == 0.0)),
        "a run minus itself is zero"
    );
}

#[test]
fn regress_degrees_turn_attitude_axes_into_degrees() {
    let lat = run_table("paper-lateral", &[]);
    let runs = std::slice::from_ref(&lat);
    let rad = standard("attitude", runs, Options::default()).unwrap().unwrap();
    let deg = standard("attitude", runs, Options { degrees: true, ..Options::default() }).unwrap().unwrap();
    assert!(rad.panels[0].y_label.ends_with("[rad]") && deg.panels[0].y_label.ends_with("[deg]"));
    let (r, d) = (&rad.panels[0].series[0].y, &deg.panels[0].series[0].y);
    let i = r.iter().position(|v| v.abs() > 1e-4).unwrap();
    assert!((d[i] / r[i] - 180.0 / std::f64::consts::PI).abs() < 1e-9);
}

#[test]
fn regress_left_and_right_traces_differ_and_the_uav_carries_no_cart_events() {
    let calm = run_table("paper-takeoff-calm", &[]);
    let opts = Options::default();
    let gaps = standard("gaps", std::slice::from_ref(&calm), opts).unwrap().unwrap();
    let series = &gaps.panels[0].series;
    let by = |label: &str| series.iter().find(|s| s.label == label).unwrap();
    // Colour by position, dash by side: a symmetric run's coinciding traces both show.
    assert_eq!(by("front-right").color, by("front-left").color);
    assert!(by("front-right").dashed && !by("front-left").dashed);
    assert_eq!(by("rear-right").color, by("rear-left").color);
    assert_ne!(by("front-left").color, by("rear-left").color);
    // The cart's thrust switches mark the cart's panels, not the UAV's.
    let has_thrust = |p: &maglaunch_plot::Panel| p.markers.iter().any(|m| m.label.starts_with("thrust"));
    let forces = standard("forces", std::slice::from_ref(&calm), opts).unwrap().unwrap();
    assert!(has_thrust(&forces.panels[0]), "the cart's forces lost the thrust switches");
    let takeoff = standard("takeoff", std::slice::from_ref(&calm), opts).unwrap().unwrap();
    let uav_panels: Vec<_> =
        takeoff.panels.iter().filter(|p| p.series.iter().all(|s| !s.label.contains("mount"))).collect();
    assert!(!uav_panels.is_empty());
    for p in uav_panels.iter().skip(1) {
        assert!(!has_thrust(p), "{}: a thrust switch on the UAV's panel", p.title);
        assert!(p.markers.iter().any(|m| m.label.starts_with("separation")), "{}", p.title);
    }
}
