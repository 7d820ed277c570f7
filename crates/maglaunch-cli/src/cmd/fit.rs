//! `maglaunch fit levitation`: identify the support's force law from force-gap measurements;
//! write `fit.json` and `support-model.toml` (include it with `levitation_file = "..."`).

use crate::Outcome;
use anyhow::Context;
use maglaunch::identification::{fit_levitation, measurements, Estimate, LevitationFit};
use maglaunch::output::{publish_dir, write_atomically, write_json_atomically, write_provenance, Provenance};
use maglaunch::scenario::Scenario;
use maglaunch_plot::{Figure, Panel, Series};
use std::path::Path;

/// `maglaunch fit`'s models.
#[derive(clap::Subcommand)]
pub enum Command {
    /// Fit the levitation force law to force-gap measurements (CSV: gap_mm or gap_m, force_n,
    /// optional cooling = zfc or the FC height in mm).
    Levitation {
        /// The measurements' CSV file (e.g. reference/synthetic-levitation/measurements.csv).
        measurements: std::path::PathBuf,
        /// Field-cooling height of rows without a `cooling` column (mm); default ZFC.
        #[arg(long, value_name = "MM")]
        fc_height: Option<f64>,
        /// Scenario whose rail and support geometry give the field gradient.
        #[arg(long, default_value = "paper-lateral")]
        scenario: String,
        #[arg(long, default_value = "out/fit")]
        out: std::path::PathBuf,
        /// Replace a non-empty output directory.
        #[arg(long)]
        force: bool,
    },
}

pub fn execute(c: &Command) -> anyhow::Result<Outcome> {
    match c {
        Command::Levitation { measurements, fc_height, scenario, out, force } => {
            levitation(measurements, *fc_height, scenario, out, *force)
        }
    }
}

fn levitation(
    csv: &Path,
    fc_height_mm: Option<f64>,
    scenario: &str,
    out: &Path,
    force: bool,
) -> anyhow::Result<Outcome> {
    // Claimed (one writer at a time) until the output is published.
    let _claim = maglaunch::output::check_target(out, force)?;
    let started = std::time::Instant::now();
    let text = maglaunch::scenario::typing::read_limited(csv)
        .map_err(|message| anyhow::anyhow!("cannot read {}: {message}", csv.display()))?;
    let origin = csv.display().to_string();
    let curves = measurements::parse(&text, &origin, fc_height_mm.map(|mm| mm * 1e-3))?;
    let loaded = Scenario::load(scenario, &[])?;
    let Some(cfg) = loaded.launch() else {
        anyhow::bail!("`{scenario}` is a free flight: it has no supports")
    };
    // The geometry must be valid before a field table is built from it.
    loaded.validate().map_err(|problems| maglaunch::scenario::ScenarioError::Invalid {
        origin: format!("`{}`", loaded.name()),
        problems,
    })?;
    let table = maglaunch::scenario::support_table_of(cfg, &loaded.resources)
        .context("building the field model for the gradient")?;
    let fit = fit_levitation(&curves, &table)?;
    print(&fit);
    let provenance = Provenance {
        wall_s: Some(started.elapsed().as_secs_f64()),
        ..Provenance::of_scenario(format!("fit levitation {origin} --scenario {scenario}"), &loaded)
    };
    let resolved = loaded.resolved_toml()?;
    let files = publish_dir(out, force, |d| {
        write_json_atomically(&d.join("fit.json"), &fit)?;
        write_atomically(&d.join("support-model.toml"), |w| {
            w.write_all(fit.support_model_toml(&origin).as_bytes())
        })?;
        maglaunch_plot::render(&figure(&curves, &fit), &d.join("fit.png")).map_err(std::io::Error::other)?;
        // The scenario whose rail and supports gave the field gradient.
        write_provenance(d, &provenance, Some(&resolved))
    })?;
    for f in files {
        println!("  wrote {}", f.display());
    }
    Ok(Outcome::Ok)
}

/// Data and fitted curves, force against gap.
fn figure(curves: &[measurements::Curve], fit: &LevitationFit) -> Figure {
    let mm = |c: &measurements::Curve| c.gap_m.iter().map(|g| g * 1e3).collect::<Vec<f64>>();
    let (a, l) = (fit.zfc.f0_n.value, fit.zfc.decay_length_m.value);
    let mut p = Panel::new("force of one support against the gap", "gap [mm]", "levitation force [N]");
    for (k, c) in curves.iter().enumerate() {
        let label =
            c.cooling_height_m.map_or("ZFC data".to_owned(), |d| format!("FC {:.1} mm data", d * 1e3));
        p = p.with(Series::markers(label, mm(c), c.force_n.clone()).color(k));
        let gaps = mm(c);
        let model: Vec<f64> = match c.cooling_height_m {
            None => c.gap_m.iter().map(|g| a * (-g / l).exp()).collect(),
            Some(d) => {
                let z0 = fit
                    .fc
                    .iter()
                    .find(|f| f.cooling_height_m == d)
                    .map_or(f64::NAN, |f| f.image_distance_m.value);
                c.gap_m.iter().map(|g| a * ((-g / l).exp() - (-(g + z0) / (2.0 * l)).exp())).collect()
            }
        };
        p = p.with(
            Series::line(
                if c.cooling_height_m.is_none() {
                    "ZFC fit".to_owned()
                } else {
                    "frozen-image fit".to_owned()
                },
                gaps,
                model,
            )
            .color(k),
        );
    }
    Figure::new("Levitation force: measurements and fit", vec![p])
}

fn est(e: &Estimate, scale: f64, unit: &str) -> String {
    format!("{:.4} +- {:.4} {unit} (95 %)", e.value * scale, e.ci95 * scale)
}

fn print(f: &LevitationFit) {
    let z = &f.zfc;
    println!("ZFC ({} points): F = F0 exp(-g / lambda)", z.points);
    println!("  F0     = {}", est(&z.f0_n, 1.0, "N"));
    println!("  lambda = {}", est(&z.decay_length_m, 1e3, "mm"));
    println!("  residual sigma {:.4} N, runs-test z {}", z.residual_sigma_n, runs(z.runs_z));
    if let Some(t) = &z.two_term {
        println!("  two-term: A1 = {}, l1 = {}", est(&t.a1_n, 1.0, "N"), est(&t.l1_m, 1e3, "mm"));
        println!("            A2 = {}, l2 = {}", est(&t.a2_n, 1.0, "N"), est(&t.l2_m, 1e3, "mm"));
        println!("            residual sigma {:.4} N, runs-test z {}", t.residual_sigma_n, runs(t.runs_z));
    }
    for c in &f.fc {
        println!("FC at {:.2} mm ({} points):", c.cooling_height_m * 1e3, c.points);
        println!("  balance gap {:.3} mm, |dB/dz| there {:.2} T/m", c.balance_gap_m * 1e3, c.gradient_t_m);
        println!("  frozen moment m = F_M / |dB/dz| = {}", est(&c.frozen_moment_a_m2, 1.0, "A m^2"));
        println!(
            "  frozen-image distance z0 = {}, residual sigma {:.4} N",
            est(&c.image_distance_m, 1e3, "mm"),
            c.residual_sigma_n
        );
    }
}

/// A runs-test z for people: its value and whether it flags structure, or why it has none.
fn runs(z: Option<f64>) -> String {
    match z {
        Some(z) if z < -2.0 => format!("{z:+.2} (structured)"),
        Some(z) => format!("{z:+.2}"),
        None => "undefined (an exact fit, or every residual of one sign)".into(),
    }
}
