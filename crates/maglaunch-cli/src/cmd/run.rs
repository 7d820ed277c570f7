//! `maglaunch run`: load -> validate -> build -> run -> export, then a short summary.

use crate::Outcome;
use anyhow::Context;
use maglaunch::analysis::metrics::CartMetrics;
use maglaunch::launch::{RunResult, RunStatus};
use maglaunch::output::{write_free_flight, write_run};
use maglaunch::scenario::free_flight::FreeFlightConfig;
use maglaunch::scenario::{load_simulation, AnyScenario};
use std::path::Path;

pub fn execute(scenario: &str, out: &Path, overrides: &[String]) -> anyhow::Result<Outcome> {
    if let AnyScenario::FreeFlight(cfg) = AnyScenario::load(scenario, overrides)? {
        return free_flight(&cfg, out);
    }
    let sim = load_simulation(scenario, overrides)?;
    let run = sim.run().with_context(|| format!("running `{}`", sim.name))?;
    let files = write_run(out, &run).with_context(|| format!("writing outputs to {}", out.display()))?;
    print_summary(&run);
    for f in files {
        println!("  wrote {}", f.display());
    }
    Ok(outcome_of(&run))
}

/// A free flight: the UAV alone.
fn free_flight(cfg: &FreeFlightConfig, out: &Path) -> anyhow::Result<Outcome> {
    let sim = cfg.build()?;
    let run = sim.run().with_context(|| format!("running `{}`", sim.name))?;
    let files = write_free_flight(out, &sim, &run)
        .with_context(|| format!("writing outputs to {}", out.display()))?;
    let ground = run.events.iter().find(|(n, _)| *n == "ground_contact");
    match ground {
        Some((_, t)) => println!("{}: FAILED: ground_contact at t = {t:.6} s", sim.name),
        None => println!("{}: completed", sim.name),
    }
    if let (Some(first), Some(last)) = (run.samples.first(), run.samples.last()) {
        println!(
            "  height {:.2} -> {:.2} m, airspeed {:.2} -> {:.2} m/s, flight path {:.4} rad at the end",
            -first.state.position_t_m.z,
            -last.state.position_t_m.z,
            first.aero.airspeed_m_s,
            last.aero.airspeed_m_s,
            last.gamma_rad
        );
    }
    for (name, t) in &run.events {
        println!("  event {name} at {t:.6} s");
    }
    let s = run.stats;
    println!(
        "  solver: {} steps ({} rejected), {} RHS evaluations, {:.3} ms",
        s.steps_accepted,
        s.steps_rejected,
        s.rhs_evals,
        run.integrating.as_secs_f64() * 1e3
    );
    for f in files {
        println!("  wrote {}", f.display());
    }
    Ok(if ground.is_some() { Outcome::FailureEvent } else { Outcome::Ok })
}

pub fn outcome_of(run: &RunResult) -> Outcome {
    match run.status {
        RunStatus::Completed => Outcome::Ok,
        RunStatus::Failed { .. } => Outcome::FailureEvent,
    }
}

fn print_summary(run: &RunResult) {
    let m = CartMetrics::of(run);
    let status = match &run.status {
        RunStatus::Completed => "completed".to_owned(),
        RunStatus::Failed { event, t_s } => format!("FAILED: {event} at t = {t_s:.6} s"),
    };
    println!("{}: {status}", run.name);
    println!(
        "  distance {:.3} m, top speed {:.3} m/s, height {:.3}..{:.3} mm, min gap {:.3} mm, settled pitch {:.5} rad",
        m.distance_m,
        m.max_speed_m_s,
        m.min_height_m * 1e3,
        m.max_height_m * 1e3,
        m.min_gap_m * 1e3,
        m.settled_pitch_rad
    );
    for e in &run.events {
        let detail = e.detail.as_deref().map(|d| format!(" ({d})")).unwrap_or_default();
        println!("  event {} at {:.6} s{detail}", e.name, e.t_s);
    }
    let s = &run.solver;
    println!(
        "  solver {} rtol {:e}: {} steps ({} rejected), {} RHS evaluations, {:.3} ms",
        s.method,
        s.rtol,
        s.steps_accepted,
        s.steps_rejected,
        s.rhs_evals,
        s.wall_s * 1e3
    );
}
