//! `maglaunch paper`: run every paper preset, write their outputs, print the claims table and
//! the claims our reconstruction cannot reproduce, with the reason for each.

use crate::Outcome;
use anyhow::Context;
use maglaunch::analysis::paper::{longitudinal_claims, unreproducible, Claim, PENDING_SECTIONS};
use maglaunch::output::{write_atomically, write_run};
use maglaunch::scenario::load_simulation;
use std::path::Path;

pub fn execute(out: &Path) -> anyhow::Result<Outcome> {
    let sim = load_simulation("paper-longitudinal", &[])?;
    let run = sim.run().context("running paper-longitudinal")?;
    write_run(&out.join(&sim.name), &run).with_context(|| format!("writing outputs to {}", out.display()))?;
    let claims = longitudinal_claims(&sim, &run);
    let unrepro = unreproducible(Some(&run));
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
    println!("\nwrote {} and {}/", path.display(), out.join(&sim.name).display());
    println!("{} of {} claims reproduced", claims.iter().filter(|c| c.reproduced()).count(), claims.len());
    Ok(Outcome::Ok)
}

fn print_claims(claims: &[Claim]) {
    println!("{:<5} {:<62} {:>10} {:>12} {:>9}  reproduced", "sec", "claim", "paper", "ours", "dev");
    for c in claims {
        let dev = if c.paper == 0.0 {
            format!("{:+.3}", c.deviation())
        } else {
            format!("{:+.2}%", 100.0 * c.deviation())
        };
        println!(
            "{:<5} {:<62} {:>10} {:>12} {:>9}  {}",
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
