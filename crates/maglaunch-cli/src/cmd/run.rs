//! `maglaunch run`: load -> build -> run -> export (every run kind the same way), then a
//! short summary. The output directory gets the resolved `scenario.toml` and
//! `provenance.json` beside the data, and is published as one unit.

use crate::Outcome;
use anyhow::Context;
use maglaunch::launch::metrics::{CartMetrics, UavMetrics};
use maglaunch::launch::{RowBuffers, RunResult, RunStatus, StepProgress};
use maglaunch::output::{write_run_as, Provenance, SeriesFormat};
use maglaunch::scenario::Scenario;
use std::path::PathBuf;
use std::time::{Duration, Instant};

/// `maglaunch run`'s arguments.
#[derive(clap::Args)]
pub struct Args {
    /// Preset name (see `maglaunch presets`) or path to a scenario TOML file.
    pub scenario: String,
    /// Output directory (default: out/NAME, or out/NAME-DIGEST with --set: a digest of the
    /// overrides, so that variants of one scenario do not collide).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Override a scenario field, e.g. --set cart.mass_kg=1.5 (repeatable).
    #[arg(long = "set", value_name = "PATH=VALUE")]
    pub overrides: Vec<String>,
    /// Replace a non-empty output directory.
    #[arg(long)]
    pub force: bool,
    /// Time-series format: csv, parquet (timeseries.parquet), or both.
    #[arg(long, value_enum, default_value_t = Format::Csv)]
    pub format: Format,
}

/// The time-series formats `--format` takes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    Csv,
    Parquet,
    Both,
}

impl From<Format> for SeriesFormat {
    fn from(f: Format) -> Self {
        match f {
            Format::Csv => SeriesFormat::Csv,
            Format::Parquet => SeriesFormat::Parquet,
            Format::Both => SeriesFormat::Both,
        }
    }
}

pub fn execute(a: &Args) -> anyhow::Result<Outcome> {
    let (scenario, out, overrides, force, format) =
        (a.scenario.as_str(), a.out.as_deref(), &a.overrides[..], a.force, SeriesFormat::from(a.format));
    let loaded = Scenario::load(scenario, overrides)?;
    let out = super::out_dir(out, loaded.name(), overrides);
    // Refuse before the work, not after it.
    // Claimed (one writer at a time) until the output is published.
    let _claim = maglaunch::output::check_target(&out, force)?;
    let sim = loaded.build()?;
    let steps = StepProgress::default();
    let ticker = progress_line(&sim.name, sim.t_end_s, &steps);
    let run = super::progress::with_ticks(Duration::from_millis(50), ticker, || {
        sim.run_observed(RowBuffers::default(), Some(&steps))
    })
    .with_context(|| format!("running `{}`", sim.name))?;
    let provenance = Provenance::of_scenario(format!("run {scenario}"), &loaded);
    let files = write_run_as(&out, &run, &provenance, &loaded.resolved_toml()?, force, format)?;
    print_summary(&run);
    for f in files {
        println!("  wrote {}", f.display());
    }
    Ok(outcome_of(&run))
}

/// The ticker's work: a progress line on stderr every 5 s for a run that takes longer than
/// 3 s (the simulated time reached and the wall time).
fn progress_line<'a>(name: &'a str, t_end_s: f64, steps: &'a StepProgress) -> impl FnMut() + Send + 'a {
    let started = Instant::now();
    let mut next = Duration::from_secs(3);
    move || {
        if started.elapsed() >= next {
            let t = steps.latest_step_t_s();
            eprintln!(
                "  {name}: t = {t:.3} s of {t_end_s} s simulated, {:.0} s elapsed",
                started.elapsed().as_secs_f64()
            );
            next += Duration::from_secs(5);
        }
    }
}

pub fn outcome_of(run: &RunResult) -> Outcome {
    match run.status {
        RunStatus::Completed => Outcome::Ok,
        RunStatus::Failed { .. } => Outcome::FailureEvent,
    }
}

fn print_summary(run: &RunResult) {
    let status = match &run.status {
        RunStatus::Completed => "completed".to_owned(),
        RunStatus::Failed { event, t_s } => format!("FAILED: {} at t = {t_s:.6} s", event.name()),
    };
    println!("{}: {status}", run.name);
    if let Some(m) = CartMetrics::of(run) {
        println!(
            "  cart: distance {:.3} m, top speed {:.3} m/s, height {:.3}..{:.3} mm, min gap {:.3} mm, settled pitch {:.5} rad",
            m.distance_m,
            m.max_speed_m_s,
            m.min_height_m * 1e3,
            m.max_height_m * 1e3,
            m.min_gap_m * 1e3,
            m.settled_pitch_rad
        );
    }
    if let Some(s) = &run.separation {
        println!(
            "  separation ({}) at {:.4} s: {:.2} m/s ground speed, {:.2} m/s airspeed, {:.2} m along the track, peak {:.3} g",
            s.reason.name(),
            s.t_s,
            s.ground_speed_m_s,
            s.airspeed_m_s,
            s.distance_m,
            s.peak_accel_g
        );
        let armed = s.armed_s.map(|t| format!(" (armed at {t:.4} s)")).unwrap_or_default();
        println!("    released by: {}{armed}", s.rule);
    }
    if let Some(t) = &run.touchdown {
        let where_ = if t.on_mount { "on the mount" } else { "OFF the mount (missed)" };
        println!(
            "  touchdown at {:.4} s {where_}: {:+.3} m along, {:+.3} m across; relative speed {:+.3} m/s along, {:+.3} m/s across, sink {:.3} m/s; cart at {:.2} m/s",
            t.t_s,
            t.along_m,
            t.across_m,
            t.relative_speed_along_m_s,
            t.relative_speed_across_m_s,
            t.relative_sink_m_s,
            t.cart_speed_m_s
        );
    }
    if let Some(l) = &run.landing {
        print_landing(l);
    }
    if let Some(u) = UavMetrics::of(run) {
        println!(
            "  UAV: height {:.2}..{:.2} m, airspeed {:.2}..{:.2} m/s, max load factor {:.2}, final flight path {:.4} rad",
            u.min_height_m,
            u.max_height_m,
            u.min_airspeed_m_s,
            u.max_airspeed_m_s,
            u.max_load_factor,
            u.final_flight_path_angle_rad
        );
    }
    for p in &run.phases {
        let by = p.ended_by.map_or("the end time".to_owned(), |e| e.name().to_owned());
        println!("  phase {:?}: {:.4} .. {:.4} s, ended by {by}", p.phase, p.start_s, p.end_s);
    }
    for e in &run.events {
        let detail = e.event.detail().map(|d| format!(" ({d})")).unwrap_or_default();
        println!("  event {} at {:.6} s{detail}", e.name(), e.t_s);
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
    for w in s.phases.iter().filter(|w| w.rejected_per_accepted > maglaunch::launch::ROUGH_RATIO) {
        let model = w.rough_model.map_or(String::new(), |m| {
            format!(": most of the force change across them is model `{m}`'s, an input of which is not smooth at the step size")
        });
        println!(
            "  note: phase {:?} rejected {} steps against {} accepted (over 1 in 3){model}",
            w.phase, w.steps_rejected, w.steps_accepted
        );
    }
}

/// A landing's capture, loads, gaps and stop, as the run's lines say them.
fn print_landing(l: &maglaunch::launch::touchdown::LandingReport) {
    let at = |t: Option<f64>, what: &str| t.map_or(format!("not {what}"), |t| format!("{what} at {t:.4} s"));
    println!(
        "  landing: {}, {}; stopping distance {}; {:.1} m of track left",
        at(l.captured_t_s, "captured"),
        at(l.stopped_t_s, "stopped"),
        l.stopping_distance_m.map_or("-".to_owned(), |d| format!("{d:.2} m")),
        l.track_left_m
    );
    let cradle = |v: Option<f64>| v.map_or("-".to_owned(), |v| format!("{v:.1} N"));
    println!(
        "    loads on the UAV: pads {:.1} N (friction {:.1} N), cradle {}, braking {}; peak {:.1} N of {:.1} N allowed",
        l.peak_pad_load_n,
        l.peak_pad_friction_n,
        cradle(l.peak_cradle_load_n),
        cradle(l.peak_braking_load_n),
        l.peak_interface_load_n,
        l.max_interface_load_n
    );
    println!(
        "    least gap {:.3} mm at support {} (at the touchdown {:.3} mm)",
        l.least_gap_m * 1e3,
        l.least_gap_support,
        l.gap_at_touchdown_m * 1e3
    );
}
