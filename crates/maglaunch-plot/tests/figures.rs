//! Every figure renders to a valid image of the size its layout asks for; the HTML report is
//! self-contained.

use maglaunch::scenario::load_simulation;
use maglaunch_plot::figures::{standard, STANDARD};
use maglaunch_plot::paper_figures::{paper_figures, PaperInputs, MISSING};
use maglaunch_plot::report::{html, markdown, ReportInputs};
use maglaunch_plot::{render, Figure, RunTable};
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

fn check_png(fig: &Figure, path: &Path) {
    render(fig, path).unwrap();
    assert_eq!(png_size(path), fig.size_px(), "{}", path.display());
    assert!(std::fs::metadata(path).unwrap().len() > 10_000, "{} looks empty", path.display());
}

#[test]
fn regress_every_standard_figure_of_a_run_renders() {
    let dir = temp("standard");
    let run = load_simulation("paper-lateral", &[]).unwrap().run().unwrap();
    let t = [RunTable::from_run(&run)];
    for name in STANDARD.iter().filter(|n| **n != "takeoff") {
        let fig = standard(name, &t, false).unwrap().expect("the lateral run has every cart figure");
        check_png(&fig, &dir.join(format!("{name}.png")));
    }
    assert!(standard("takeoff", &t, false).unwrap().is_none(), "no UAV, no takeoff figure");
    let takeoff = [RunTable::from_run(&load_simulation("paper-takeoff-calm", &[]).unwrap().run().unwrap())];
    check_png(&standard("takeoff", &takeoff, false).unwrap().unwrap(), &dir.join("takeoff.png"));
    let fig = standard("speeds", &t, false).unwrap().unwrap();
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
    let overlay = standard("gaps", &runs, false).unwrap().unwrap();
    assert_eq!(overlay.panels[0].series.len(), 8, "four gaps of each run");
    check_png(&overlay, &dir.join("gaps.png"));
    let diff = standard("speeds", &runs, true).unwrap().unwrap();
    assert_eq!(diff.panels[0].series.len(), 1, "one difference series");
    check_png(&diff, &dir.join("speeds_diff.png"));
    assert!(
        standard("lateral", &runs[..1], false).unwrap().is_none(),
        "no lateral figure without lateral motion"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn regress_paper_figures_and_a_self_contained_report() {
    let dir = temp("paper");
    let lon_sim = load_simulation("paper-longitudinal", &[]).unwrap();
    let lat_sim = load_simulation("paper-lateral", &[]).unwrap();
    let (lon, lat) =
        (RunTable::from_run(&lon_sim.run().unwrap()), RunTable::from_run(&lat_sim.run().unwrap()));
    let takeoffs: [RunTable; 5] = [
        "paper-takeoff-calm",
        "paper-takeoff-headwind",
        "paper-takeoff-tailwind",
        "paper-gust-headwind",
        "paper-gust-tailwind",
    ]
    .map(|p| RunTable::from_run(&load_simulation(p, &[]).unwrap().run().unwrap()));
    let figs = paper_figures(&PaperInputs {
        longitudinal: (&lon_sim, &lon),
        lateral: (&lat_sim, &lat),
        takeoff: Some(takeoffs.each_ref()),
    })
    .unwrap();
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
