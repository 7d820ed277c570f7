//! `maglaunch paper`: run every paper preset, write their outputs, print the paper's claims
//! beside ours per section, and the claims our reconstruction cannot reproduce with the reason.

use crate::Outcome;
use anyhow::Context;
use maglaunch::analysis::paper::{
    envelope_claims, lateral_claims, levitation_claims, longitudinal_claims, unreproducible, Claim,
    PENDING_SECTIONS,
};
use maglaunch::launch::{RunResult, Simulation};
use maglaunch::output::{write_atomically, write_run};
use maglaunch::scenario::load_simulation;
use std::path::Path;

/// Loads, runs and writes one paper preset.
fn run_preset(name: &str, out: &Path) -> anyhow::Result<(Simulation, RunResult)> {
    let sim = load_simulation(name, &[])?;
    let run = sim.run().with_context(|| format!("running {name}"))?;
    write_run(&out.join(name), &run).with_context(|| format!("writing outputs to {}", out.display()))?;
    Ok((sim, run))
}

pub fn execute(out: &Path) -> anyhow::Result<Outcome> {
    let (lon_sim, lon) = run_preset("paper-longitudinal", out)?;
    let (lat_sim, lat) = run_preset("paper-lateral", out)?;
    let mut claims = longitudinal_claims(&lon_sim, &lon);
    claims.extend(lateral_claims(&lat));
    if let Some(field) = lat_sim.dynamics.levitation.field() {
        claims.extend(levitation_claims(field));
    }
    claims.extend(envelope_claims().context("searching the stability limits")?);
    let unrepro = unreproducible(Some(&lon), Some(&lat));
    print_claims(&claims);
    println!();
    println!("Claims the reconstruction cannot reproduce with the paper's own force data:");
    for u in &unrepro {
        let ours = u.ours.as_deref().map(|o| format!("; ours {o}")).unwrap_or_default();
        println!("  [{}] {}: paper {}{ours}\n      why: {}", u.section, u.claim, u.paper, u.reason);
    }
    println!();
    println!("Not simulated yet:");
    for (section, what) in PENDING_SECTIONS {
        println!("  [{section}] {what}");
    }
    let json = serde_json::json!({ "claims": claims, "unreproducible": unrepro });
    let path = out.join("claims.json");
    write_atomically(&path, |w| {
        serde_json::to_writer_pretty(&mut *w, &json)?;
        w.write_all(b"\n")
    })?;
    println!("\nwrote {} and one directory per preset in {}", path.display(), out.display());
    let reproduced = claims.iter().filter(|c| c.reproduced()).count();
    println!("{reproduced} of {} claims reproduced", claims.len());
    Ok(Outcome::Ok)
}

fn print_claims(claims: &[Claim]) {
    println!("{:<5} {:<72} {:>10} {:>12} {:>9}  reproduced", "sec", "claim", "paper", "ours", "dev");
    for c in claims {
        let dev = if c.sign_only {
            "-".to_owned()
        } else if c.paper == 0.0 {
            format!("{:+.3}", c.deviation())
        } else {
            format!("{:+.2}%", 100.0 * c.deviation())
        };
        println!(
            "{:<5} {:<72} {:>10} {:>12} {:>9}  {}",
            c.section,
            format!("{} [{}]", c.claim, c.unit),
            fmt_num(c.paper),
            fmt_num(c.ours),
            dev,
            if c.reproduced() { "yes" } else { "NO" }
        );
    }
}

fn fmt_num(v: f64) -> String {
    if v != 0.0 && v.abs() < 0.1 {
        format!("{v:.5}")
    } else {
        format!("{v:.3}")
    }
}
