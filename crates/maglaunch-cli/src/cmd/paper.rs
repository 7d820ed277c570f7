//! `maglaunch paper`: run every paper preset and write their outputs; print the paper's claims
//! beside ours and the claims the reconstruction cannot reproduce; draw the paper's figures
//! and each run's standard figures; write `report.md` and a self-contained `report.html`.

use crate::cmd::progress;
use crate::Outcome;
use anyhow::Context;
use maglaunch::analysis::paper::{
    envelope_claims, lateral_claims, levitation_claims, longitudinal_claims, takeoff_claims, unreproducible,
    Claim, TakeoffRuns, Tally, Unreproducible,
};
use maglaunch::launch::{RunResult, Simulation};
use maglaunch::output::{write_atomically, write_json_atomically, write_provenance, write_run, Provenance};
use maglaunch::scenario::Scenario;
use maglaunch_plot::figures::{standard, Options, STANDARD};
use maglaunch_plot::paper_figures::{paper_figures, PaperInputs, MISSING};
use maglaunch_plot::report::{html, markdown, ReportInputs};
use maglaunch_plot::{render, RunTable};
use std::path::Path;

/// Loads, runs and writes one paper preset (with its resolved scenario and provenance).
fn run_preset(name: &str, out: &Path) -> anyhow::Result<(Simulation, RunResult)> {
    let loaded = Scenario::load(name, &[])?;
    let sim = loaded.build()?;
    let run = sim.run().with_context(|| format!("running {name}"))?;
    let provenance = Provenance::of_scenario(format!("paper (run {name})"), &loaded);
    write_run(&out.join(name), &run, &provenance, &loaded.resolved_toml()?, true)?;
    Ok((sim, run))
}

/// The section 5 presets, in the order the claims and figures take them.
const TAKEOFFS: [&str; 5] = [
    "paper-takeoff-calm",
    "paper-takeoff-headwind",
    "paper-takeoff-tailwind",
    "paper-gust-headwind",
    "paper-gust-tailwind",
];

/// Runs everything into a staging directory published as `out` when complete (an
/// interrupted `paper` leaves the previous `out` or none), then prints the claims.
/// `maglaunch paper`'s arguments.
#[derive(clap::Args)]
pub struct Args {
    /// Output directory (one subdirectory per preset, plus claims.json).
    #[arg(long, default_value = "out/paper")]
    pub out: std::path::PathBuf,
    /// Replace a non-empty output directory.
    #[arg(long)]
    pub force: bool,
}

pub fn execute(a: &Args) -> anyhow::Result<Outcome> {
    let (out, force) = (a.out.as_path(), a.force);
    // `publish_dir` refuses a full `out` before any of the work runs.
    let mut produced = None;
    maglaunch::output::publish_dir(out, force, |staging| {
        produced = Some(produce(staging).map_err(std::io::Error::other)?);
        Ok(())
    })?;
    let Some((claims, unrepro, figures)) = produced else { anyhow::bail!("paper produced nothing") };
    print_claims(&claims);
    print_unreproducible(&unrepro);
    println!("\nwrote {figures} paper figures, report.md, report.html and claims.json in {}", out.display());
    println!("{}", Tally::of(&claims).headline());
    Ok(Outcome::Ok)
}

/// Every run, search, figure and report of `paper`, written into `out`.
fn produce(out: &Path) -> anyhow::Result<(Vec<Claim>, Vec<Unreproducible>, usize)> {
    let started = std::time::Instant::now();
    let bar = progress::bar(7 + TAKEOFFS.len() as u64, "paper");
    bar.set_message("paper-longitudinal");
    let (lon_sim, lon) = run_preset("paper-longitudinal", out)?;
    bar.inc(1);
    bar.set_message("paper-lateral");
    let (lat_sim, lat) = run_preset("paper-lateral", out)?;
    bar.inc(1);
    let mut claims = longitudinal_claims(&lon_sim, &lon);
    claims.extend(lateral_claims(&lat));
    if let Some(field) = lat_sim.cart().and_then(|c| c.models.levitation.field()) {
        claims.extend(levitation_claims(field));
    }
    bar.set_message("stability limits");
    claims.extend(envelope_claims().context("searching the stability limits")?);
    bar.inc(1);
    let mut takeoffs = Vec::new();
    for name in TAKEOFFS {
        bar.set_message(name);
        takeoffs.push(run_preset(name, out)?);
        bar.inc(1);
    }
    let t = TakeoffRuns {
        calm: &takeoffs[0].1,
        headwind: &takeoffs[1].1,
        tailwind: &takeoffs[2].1,
        gust_headwind: &takeoffs[3].1,
        gust_tailwind: &takeoffs[4].1,
    };
    claims.extend(takeoff_claims(&t));
    let unrepro = unreproducible(Some(&lon), Some(&lat));
    bar.set_message("figures");
    let tables =
        [RunTable::from_simulation_run(&lon_sim, &lon), RunTable::from_simulation_run(&lat_sim, &lat)];
    let takeoff_tables: Vec<RunTable> =
        takeoffs.iter().map(|(sim, run)| RunTable::from_simulation_run(sim, run)).collect();
    let figures = draw_figures(out, &lon_sim, &lat_sim, &tables, &takeoff_tables)?;
    bar.inc(2);
    bar.set_message("report");
    write_reports(out, &claims, &unrepro, &figures)?;
    let provenance = Provenance { wall_s: Some(started.elapsed().as_secs_f64()), ..Provenance::new("paper") };
    write_provenance(out, &provenance, None)?;
    bar.inc(1);
    bar.finish_and_clear();
    Ok((claims, unrepro, figures.len()))
}

/// The paper's figures in `out`, and each run's standard figures in its own directory.
fn draw_figures(
    out: &Path,
    lon: &Simulation,
    lat: &Simulation,
    tables: &[RunTable; 2],
    takeoffs: &[RunTable],
) -> anyhow::Result<Vec<(String, String)>> {
    let takeoff = match takeoffs {
        [a, b, c, d, e] => Some([a, b, c, d, e]),
        _ => None,
    };
    let inputs = PaperInputs { longitudinal: (lon, &tables[0]), lateral: (lat, &tables[1]), takeoff };
    let mut written = Vec::new();
    // Every figure as PNG (for the report and a quick look) and SVG (vector, for print).
    for (stem, fig) in paper_figures(&inputs)? {
        render(&fig, &out.join(format!("{stem}.png")))?;
        render(&fig, &out.join(format!("{stem}.svg")))?;
        written.push((stem.to_owned(), fig.title.clone()));
    }
    for t in tables.iter().chain(takeoffs) {
        for name in STANDARD {
            if let Some(fig) = standard(name, std::slice::from_ref(t), Options::default())? {
                render(&fig, &out.join(&t.name).join(format!("{name}.png")))?;
                render(&fig, &out.join(&t.name).join(format!("{name}.svg")))?;
            }
        }
    }
    Ok(written)
}

fn write_reports(
    out: &Path,
    claims: &[Claim],
    unrepro: &[Unreproducible],
    figures: &[(String, String)],
) -> anyhow::Result<()> {
    let json = serde_json::json!({ "claims": claims, "unreproducible": unrepro });
    write_json_atomically(&out.join("claims.json"), &json)?;
    let md = markdown(&ReportInputs { claims, unreproducible: unrepro, figures, missing: &MISSING });
    write_atomically(&out.join("report.md"), |w| w.write_all(md.as_bytes()))?;
    let page = html(&md, out)?;
    write_atomically(&out.join("report.html"), |w| w.write_all(page.as_bytes()))?;
    Ok(())
}

fn print_unreproducible(unrepro: &[Unreproducible]) {
    println!();
    println!("Claims the reconstruction cannot reproduce with the paper's own force data:");
    for u in unrepro {
        let ours = u.ours.as_deref().map(|o| format!("; ours {o}")).unwrap_or_default();
        println!("  [{}] {}: paper {}{ours}\n      why: {}", u.section, u.claim, u.paper, u.reason);
    }
}

fn print_claims(claims: &[Claim]) {
    println!(
        "{:<5} {:<72} {:>10} {:>12} {:>9} {:>20}  {:<9}  reproduced",
        "sec", "claim", "paper", "ours", "dev", "tolerance", "kind"
    );
    for c in claims {
        let dev = if c.sign_only {
            "-".to_owned()
        } else if c.paper == 0.0 {
            format!("{:+.3}", c.deviation())
        } else {
            format!("{:+.2}%", 100.0 * c.deviation())
        };
        let kind =
            serde_json::to_value(c.kind).ok().and_then(|v| v.as_str().map(str::to_owned)).unwrap_or_default();
        println!(
            "{:<5} {:<72} {:>10} {:>12} {:>9} {:>20}  {:<9}  {}",
            c.section,
            format!("{} [{}]", c.claim, c.unit),
            fmt_num(c.paper),
            fmt_num(c.ours),
            dev,
            c.tolerance_text(),
            kind,
            if c.reproduced() { "yes" } else { "NO" }
        );
        if let Some(note) = c.note {
            println!("      note: {note}");
        }
    }
}

fn fmt_num(v: f64) -> String {
    if v != 0.0 && v.abs() < 0.1 {
        format!("{v:.5}")
    } else {
        format!("{v:.3}")
    }
}
