//! `maglaunch fit levitation`: identify the support's force law from force-gap measurements;
//! write `fit.json` and `support-model.toml` (include it with `levitation_file = "..."`).

use crate::Outcome;
use anyhow::Context;
use maglaunch::identification::{fit_levitation, measurements, Estimate, LevitationFit};
use maglaunch::output::write_atomically;
use maglaunch::scenario::ScenarioConfig;
use std::path::Path;

pub fn levitation(
    csv: &Path,
    fc_height_mm: Option<f64>,
    scenario: &str,
    out: &Path,
) -> anyhow::Result<Outcome> {
    let text = std::fs::read_to_string(csv).with_context(|| format!("reading {}", csv.display()))?;
    let origin = csv.display().to_string();
    let curves = measurements::parse(&text, &origin, fc_height_mm.map(|mm| mm * 1e-3))?;
    let mut cfg = ScenarioConfig::load(scenario, &[])?;
    cfg.levitation.model = maglaunch::scenario::config::LevitationModel::Field;
    let table =
        maglaunch::scenario::support_table_of(&cfg).context("building the field model for the gradient")?;
    let fit = fit_levitation(&curves, &table)?;
    print(&fit);
    std::fs::create_dir_all(out)?;
    let json = out.join("fit.json");
    write_atomically(&json, |w| {
        serde_json::to_writer_pretty(&mut *w, &fit)?;
        w.write_all(b"\n")
    })?;
    let model = out.join("support-model.toml");
    write_atomically(&model, |w| w.write_all(fit.support_model_toml(&origin).as_bytes()))?;
    println!("  wrote {} and {}", json.display(), model.display());
    Ok(Outcome::Ok)
}

fn est(e: &Estimate, scale: f64, unit: &str) -> String {
    format!("{:.4} +- {:.4} {unit} (95 %)", e.value * scale, e.ci95 * scale)
}

fn print(f: &LevitationFit) {
    let z = &f.zfc;
    println!("ZFC ({} points): F = F0 exp(-g / lambda)", z.points);
    println!("  F0     = {}", est(&z.f0_n, 1.0, "N"));
    println!("  lambda = {}", est(&z.decay_length_m, 1e3, "mm"));
    println!(
        "  residual sigma {:.4} N, runs-test z {:+.2}{}",
        z.residual_sigma_n,
        z.runs_z,
        if z.runs_z < -2.0 { " (structured)" } else { "" }
    );
    if let Some(t) = &z.two_term {
        println!("  two-term: A1 = {}, l1 = {}", est(&t.a1_n, 1.0, "N"), est(&t.l1_m, 1e3, "mm"));
        println!("            A2 = {}, l2 = {}", est(&t.a2_n, 1.0, "N"), est(&t.l2_m, 1e3, "mm"));
        println!("            residual sigma {:.4} N, runs-test z {:+.2}", t.residual_sigma_n, t.runs_z);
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
