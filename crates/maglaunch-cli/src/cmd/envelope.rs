//! `maglaunch envelope`: the largest value of a parameter for which the run ends without a
//! failure event, by parallel multisection over full simulations; writes `envelope.json`.

use crate::Outcome;
use anyhow::{bail, Context};
use maglaunch::analysis::envelope::{find_limit, EnvelopeResult, EnvelopeSpec, TransitionKind};
use maglaunch::batch::Base;
use maglaunch::output::{publish_dir, write_json_atomically, write_provenance, Provenance};
use maglaunch::scenario::{Config, Scenario};
use std::path::PathBuf;

/// `maglaunch envelope`'s arguments (completed from the scenario's `[envelope]` block).
#[derive(clap::Args)]
pub struct Args {
    /// Preset name or scenario file.
    pub scenario: String,
    /// The parameter (a --set path); default: the scenario's [envelope] block.
    #[arg(long)]
    pub param: Option<String>,
    /// Lower end of the bracket (must pass).
    #[arg(long, allow_hyphen_values = true)]
    pub lo: Option<f64>,
    /// Upper end of the bracket (must fail).
    #[arg(long, allow_hyphen_values = true)]
    pub hi: Option<f64>,
    /// Width of the final bracket (default: 1e-3 of the initial one).
    #[arg(long)]
    pub tol: Option<f64>,
    /// Simulations per round, run in parallel.
    #[arg(long, default_value_t = 3)]
    pub points: usize,
    /// Values of the first scan over [lo, hi]: every change of outcome it finds is refined
    /// and reported (the outcome need not be monotone).
    #[arg(long, default_value_t = maglaunch::analysis::envelope::DEFAULT_SCAN_POINTS)]
    pub scan: usize,
    /// Length of each run in seconds (default: the scenario's simulation.t_end_s); the
    /// limit depends on it.
    #[arg(long = "run-length")]
    pub run_length_s: Option<f64>,
    /// Override a scenario field of every run, e.g. --set track.contact_clearance_m=0.004.
    #[arg(long = "set", value_name = "PATH=VALUE")]
    pub overrides: Vec<String>,
    /// Output directory (default: out/envelope-NAME, with a digest of the changed inputs
    /// appended when --param, --lo, --set... are given).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Replace a non-empty output directory.
    #[arg(long)]
    pub force: bool,
}

pub fn execute(a: Args) -> anyhow::Result<Outcome> {
    let base = Scenario::load(&a.scenario, &a.overrides)?;
    let Config::Launch(cfg) = &base.config else {
        bail!("`{}` is a free flight: envelope searches a launch", a.scenario)
    };
    // Claimed (one writer at a time) until the output is published.
    let out = super::out_dir(a.out.as_deref(), &format!("envelope-{}", cfg.name), &changed_inputs(&a));
    let _claim = maglaunch::output::check_target(&out, a.force)?;
    let started = std::time::Instant::now();
    let defaults = cfg.envelope.clone();
    let param = a.param.or(defaults.as_ref().map(|e| e.param.clone()));
    let Some(param) = param else {
        bail!("scenario `{}` has no [envelope] block: give --param PATH (and --lo, --hi)", cfg.name)
    };
    let same_param = defaults.as_ref().is_some_and(|e| e.param == param);
    let pick = |flag: Option<f64>, default: Option<f64>, name: &str| {
        flag.or(default.filter(|_| same_param)).with_context(|| format!("give --{name} for {param}"))
    };
    let lo = pick(a.lo, defaults.as_ref().map(|e| e.lo), "lo")?;
    let hi = pick(a.hi, defaults.as_ref().map(|e| e.hi), "hi")?;
    let spec = EnvelopeSpec {
        points_per_round: a.points,
        scan_points: a.scan,
        run_length_s: a.run_length_s,
        ..EnvelopeSpec::new(param, lo, hi, a.tol.unwrap_or(1e-3 * (hi - lo)))
    };
    let result = find_limit(&Base::new(base.clone())?, &spec)?;
    let provenance = Provenance {
        wall_s: Some(started.elapsed().as_secs_f64()),
        ..Provenance::of_scenario(format!("envelope {} --param {}", a.scenario, spec.param), &base)
    };
    let resolved = base.resolved_toml()?;
    publish_dir(&out, a.force, |d| {
        write_json_atomically(&d.join("envelope.json"), &result)?;
        write_provenance(d, &provenance, Some(&resolved))
    })?;
    let path = out.join("envelope.json");
    print(&result, defaults.filter(|_| same_param).and_then(|e| e.paper_limit.map(|p| (p, e.paper_note))));
    println!("  wrote {}", path.display());
    Ok(Outcome::Ok)
}

fn print(r: &EnvelopeResult, paper: Option<(f64, Option<String>)>) {
    println!(
        "{}: limit {:.6} (passes at {:.6}, fails at {:.6}; runs of {} s; {} runs)",
        r.param,
        r.limit,
        r.bracket[0],
        r.bracket[1],
        r.run_length_s,
        r.runs.len()
    );
    if let Some(first_fail) = r.runs.iter().find(|run| !run.passed && run.value == r.bracket[1]) {
        println!("  at the failing end: {}", first_fail.outcome);
    }
    println!(
        "  changes of outcome found by a scan every {:.6} (a narrower band can be missed; --scan N refines):",
        r.scan_spacing
    );
    for t in &r.transitions {
        let what = match t.kind {
            TransitionKind::PassToFail => "passes below, fails above",
            TransitionKind::FailToPass => "fails below, passes again above",
        };
        println!("    {:.6} .. {:.6}: {what} ({})", t.bracket[0], t.bracket[1], t.upper_outcome);
    }
    if let Some((p, note)) = paper {
        println!(
            "  paper: {p} ({:+.1} % from ours){}",
            100.0 * (r.limit - p) / p,
            note.map(|n| format!("; {n}")).unwrap_or_default()
        );
    }
}

/// The arguments that change the search (a digest of them names the default directory).
fn changed_inputs(a: &Args) -> Vec<String> {
    let mut inputs = a.overrides.clone();
    let given = [
        ("param", a.param.clone()),
        ("lo", a.lo.map(|v| v.to_string())),
        ("hi", a.hi.map(|v| v.to_string())),
        ("tol", a.tol.map(|v| v.to_string())),
        ("run_length", a.run_length_s.map(|v| v.to_string())),
    ];
    inputs.extend(given.into_iter().filter_map(|(k, v)| v.map(|v| format!("{k}={v}"))));
    if a.points != 3 {
        inputs.push(format!("points={}", a.points));
    }
    if a.scan != maglaunch::analysis::envelope::DEFAULT_SCAN_POINTS {
        inputs.push(format!("scan={}", a.scan));
    }
    inputs
}
