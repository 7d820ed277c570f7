//! `maglaunch design`: the gentlest thrust and shortest track that are safe in every wind
//! case (analysis::design); prints the optimum, its active constraints and the cases, and
//! writes design.json and design.toml (the scenario at the optimum, which `run` accepts).

use crate::Outcome;
use anyhow::{bail, Context};
use maglaunch::analysis::design::{
    default_cases, design_scenario, find_design, Case, DesignResult, DesignSpec, Variable,
};
use maglaunch::batch::{Base, ParamValue};
use maglaunch::output::{publish_dir, write_atomically, write_json_atomically, write_provenance, Provenance};
use std::path::Path;

/// `maglaunch design`'s arguments.
#[derive(clap::Args)]
pub struct Args {
    /// Preset name or scenario file: the takeoff whose thrust and track are designed.
    pub scenario: String,
    /// Bounds of the motor thrust (N).
    #[arg(long, default_value = "20:80", value_name = "LO:HI")]
    pub thrust: String,
    /// Bounds of the track length (m).
    #[arg(long, default_value = "40:150", value_name = "LO:HI")]
    pub track: String,
    /// Bounds of the thrust profile's first switch time (s); not varied if absent.
    #[arg(long, value_name = "LO:HI")]
    pub switch: Option<String>,
    /// An extra case NAME:PATH=VALUE[;PATH=VALUE] (repeatable).
    #[arg(long = "case")]
    pub cases: Vec<String>,
    /// Only calm air (default: calm, 5 m/s head and tail wind, the paper's gusts).
    #[arg(long)]
    pub calm_only: bool,
    /// Least separation airspeed over stall speed.
    #[arg(long, default_value_t = 1.3)]
    pub airspeed_factor: f64,
    /// The scenario's overrides, output, threads and sample rate, as the batch commands take them.
    #[command(flatten)]
    pub batch: crate::cmd::batch::BatchArgs,
}

fn range(flag: &str, text: &str) -> anyhow::Result<(f64, f64)> {
    let (lo, hi) = text.split_once(':').with_context(|| format!("--{flag} {text}: expected LO:HI"))?;
    let (lo, hi): (f64, f64) = (lo.trim().parse()?, hi.trim().parse()?);
    if !(lo.is_finite() && hi.is_finite() && lo < hi) {
        bail!("--{flag} {text}: need finite LO < HI");
    }
    Ok((lo, hi))
}

/// `NAME:PATH=VALUE;PATH=VALUE` (values as in --set).
fn case(base: &Base, text: &str) -> anyhow::Result<Case> {
    let (name, sets) =
        text.split_once(':').with_context(|| format!("--case {text}: expected NAME:PATH=VALUE[;...]"))?;
    let mut values = Vec::new();
    for set in sets.split(';').filter(|s| !s.trim().is_empty()) {
        let (path, value) =
            set.split_once('=').with_context(|| format!("--case {text}: `{set}` is not PATH=VALUE"))?;
        let value = (base.path(path)?, ParamValue::parse(value));
        // A value of the wrong type is an error now, not an infeasible case later.
        base.with(std::slice::from_ref(&value))?;
        values.push(value);
    }
    Ok(Case { name: name.trim().to_owned(), values })
}

/// The accepted least separation airspeed over stall speed: at least stall (below it the
/// constraint admits a stalled separation, and the optimiser's simplex degenerates), at most a
/// margin no launch can reach.
const MIN_AIRSPEED_FACTOR: f64 = 1.0;
const MAX_AIRSPEED_FACTOR: f64 = 3.0;

pub fn execute(a: &Args) -> anyhow::Result<Outcome> {
    let started = std::time::Instant::now();
    let c = &a.batch.common(&a.scenario);
    if c.resume {
        anyhow::bail!(
            "--resume: design keeps no runs to resume (a sweep or a Monte Carlo does); run it again"
        );
    }
    let base = c.base()?;
    // The arguments given other than their defaults (a digest of them names the directory).
    let mut changed = c.changed_inputs();
    changed.extend((a.thrust != "20:80").then(|| format!("thrust={}", a.thrust)));
    changed.extend((a.track != "40:150").then(|| format!("track={}", a.track)));
    changed.extend(
        a.switch.iter().map(|s| format!("switch={s}")).chain(a.cases.iter().map(|s| format!("case={s}"))),
    );
    changed.extend(a.calm_only.then(|| "calm_only".to_owned()));
    changed.extend((a.airspeed_factor != 1.3).then(|| format!("airspeed_factor={}", a.airspeed_factor)));
    let out = super::out_dir(c.out.as_deref(), &format!("design-{}", base.scenario().name()), &changed);
    // Claimed (one writer at a time) until the output is published.
    let _claim = maglaunch::output::check_target(&out, c.force)?;
    let var = |path: &str, text: &str, flag: &str| -> anyhow::Result<Variable> {
        let (lo, hi) = range(flag, text)?;
        Ok(Variable { path: base.path(path)?, lo, hi })
    };
    let mut variables = vec![
        var("motor.thrust_profile.0.thrust_n", &a.thrust, "thrust")?,
        var("track.length_m", &a.track, "track")?,
    ];
    if let Some(s) = a.switch.as_deref() {
        variables.push(var("motor.thrust_profile.0.until_s", s, "switch")?);
    }
    let mut cases =
        if a.calm_only { vec![Case { name: "calm".into(), values: vec![] }] } else { default_cases(&base)? };
    for c in &a.cases {
        cases.push(case(&base, c)?);
    }
    let factor = a.airspeed_factor;
    if !(factor.is_finite() && (MIN_AIRSPEED_FACTOR..=MAX_AIRSPEED_FACTOR).contains(&factor)) {
        anyhow::bail!(
            "--airspeed-factor = {factor}: must be in [{MIN_AIRSPEED_FACTOR}, {MAX_AIRSPEED_FACTOR}] (the least separation airspeed over stall speed; 1.3 is the usual margin)"
        );
    }
    let spec = DesignSpec { variables, cases, airspeed_factor: factor, max_iterations: 200 };
    let opts = c.options()?;
    let result = c.pool()?.install(|| find_design(&base, &spec, opts))?;
    print(&result);
    let scenario = design_scenario(&base, &result)?;
    let text = scenario.resolved_toml()?;
    let provenance = Provenance {
        wall_s: Some(started.elapsed().as_secs_f64()),
        ..Provenance::of_scenario(format!("design {}", c.scenario), base.scenario())
    };
    let resolved = base.scenario().resolved_toml()?;
    publish_dir(&out, c.force, |d| {
        write_json_atomically(&d.join("design.json"), &result)?;
        write_atomically(&d.join("design.toml"), |w| w.write_all(text.as_bytes()))?;
        write_provenance(d, &provenance, Some(&resolved))
    })?;
    println!(
        "  wrote {} (run the design: maglaunch run {})",
        out.display(),
        Path::new(&out).join("design.toml").display()
    );
    Ok(if result.feasible { Outcome::Ok } else { Outcome::FailureEvent })
}

fn print(r: &DesignResult) {
    let verdict = if r.feasible { "safe in every case" } else { "NO SAFE DESIGN FOUND within the bounds" };
    println!(
        "design: peak {:.3} g, {verdict} ({} evaluations, {} iterations)",
        r.peak_accel_g, r.evaluations, r.iterations
    );
    for (v, x) in r.variables.iter().zip(&r.optimum) {
        println!("  {:<34} {x:>10.4}   (bounds {} .. {})", v.path.as_str(), v.lo, v.hi);
    }
    println!("  active constraints:");
    for a in &r.active {
        println!("    {a}");
    }
    println!(
        "  {:<18} {:>10} {:>8} {:>10} {:>9} {:>11} {:>10}",
        "case", "status", "sep s", "V/Vstall", "peak g", "cart stop m", "cart m/s"
    );
    let f = |x: Option<f64>, digits: usize| super::fixed_or(x, digits, "-");
    for c in &r.cases {
        let status = c.failure.map_or_else(|| c.status.to_owned(), |f| format!("{}: {f}", c.status));
        println!(
            "  {:<18} {status:>10} {:>8} {:>10} {:>9} {:>11} {:>10}",
            c.case,
            f(c.sep_t_s, 3),
            f(c.sep_airspeed_over_stall, 3),
            f(c.peak_accel_g, 3),
            f(c.cart_final_x_m, 2),
            f(c.cart_final_speed_m_s, 3)
        );
    }
}
