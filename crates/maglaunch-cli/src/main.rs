//! `maglaunch`: the command-line front end. Each subcommand is one thin module that does
//! load -> validate -> build -> run -> export; the library does the work.
//!
//! Exit codes: 0 ok; 1 a run ended on a failure event (e.g. `rail_contact`); 2 bad input or
//! any other error (invalid scenario, unreadable file, numerical failure); 130 interrupted
//! (SIGINT or SIGTERM; every output directory left as it was).

mod cmd;

use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

/// Simulate UAV launches from a superconducting maglev launcher cart.
#[derive(Parser)]
#[command(name = "maglaunch", version, about, long_about = None)]
#[command(
    after_help = "Exit codes: 0 ok, 1 a run hit a failure event, 2 bad input or error, 130 interrupted (outputs left as they were)."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a preset or scenario file; write timeseries.csv, summary.json, the resolved
    /// scenario.toml and provenance.json.
    Run {
        /// Preset name (see `maglaunch presets`) or path to a scenario TOML file.
        scenario: String,
        /// Output directory (default: out/SCENARIO_NAME).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Override a scenario field, e.g. --set cart.mass_kg=1.5 (repeatable).
        #[arg(long = "set", value_name = "PATH=VALUE")]
        overrides: Vec<String>,
        /// Replace a non-empty output directory.
        #[arg(long)]
        force: bool,
        /// Time-series format: csv, parquet (timeseries.parquet), or both.
        #[arg(long, default_value = "csv", value_parser = ["csv", "parquet", "both"])]
        format: String,
    },
    /// List the built-in presets.
    Presets,
    /// Check a scenario file (or preset) and list every problem.
    Validate {
        scenario: String,
        #[arg(long = "set", value_name = "PATH=VALUE")]
        overrides: Vec<String>,
    },
    /// Find the largest value of a parameter for which the run ends without a failure event.
    Envelope {
        /// Preset name or scenario file.
        scenario: String,
        /// The parameter (a --set path); default: the scenario's [envelope] block.
        #[arg(long)]
        param: Option<String>,
        /// Lower end of the bracket (must pass).
        #[arg(long, allow_hyphen_values = true)]
        lo: Option<f64>,
        /// Upper end of the bracket (must fail).
        #[arg(long, allow_hyphen_values = true)]
        hi: Option<f64>,
        /// Width of the final bracket (default: 1e-3 of the initial one).
        #[arg(long)]
        tol: Option<f64>,
        /// Simulations per round, run in parallel.
        #[arg(long, default_value_t = 3)]
        points: usize,
        /// Values of the first scan over [lo, hi]: every change of outcome it finds is refined
        /// and reported (the outcome need not be monotone).
        #[arg(long, default_value_t = maglaunch::analysis::envelope::DEFAULT_SCAN_POINTS)]
        scan: usize,
        /// Length of each run in seconds (default: the scenario's simulation.t_end_s); the
        /// limit depends on it.
        #[arg(long = "run-length")]
        run_length_s: Option<f64>,
        #[arg(long = "set", value_name = "PATH=VALUE")]
        overrides: Vec<String>,
        #[arg(long, default_value = "out/envelope")]
        out: PathBuf,
        /// Replace a non-empty output directory.
        #[arg(long)]
        force: bool,
    },
    /// Run a scenario over a grid or list of inputs: runs.parquet, runs.csv, sweep.json and
    /// report.md (one row per run: its inputs, then its metrics).
    Sweep {
        scenario: String,
        /// A full-factorial axis PATH=LO:HI:N (repeatable; the last varies fastest).
        #[arg(long = "grid", value_name = "PATH=LO:HI:N")]
        grids: Vec<String>,
        /// A CSV file: a header of scenario paths, one run per line.
        #[arg(long)]
        list: Option<PathBuf>,
        #[command(flatten)]
        batch: BatchArgs,
    },
    /// Monte Carlo dispersions from the scenario's [montecarlo] table: runs table, statistics
    /// (mc.json) and report.md; with --shard I/N only that block of runs (for job arrays).
    #[command(args_conflicts_with_subcommands = true)]
    Mc {
        #[command(subcommand)]
        plan: Option<McCommand>,
        scenario: Option<String>,
        /// A file with a [montecarlo] table (instead of the scenario's).
        #[arg(long)]
        config: Option<PathBuf>,
        /// Run only shard I of N (0-based) and write DIR/shard-IIII-of-NNNN.parquet.
        #[arg(long, value_name = "I/N")]
        shard: Option<maglaunch::batch::shards::Shard>,
        #[command(flatten)]
        batch: BatchArgs,
    },
    /// Merge the shards of DIR into the files an unsharded `mc` writes.
    Merge {
        dir: PathBuf,
        /// The number of runs the shards must hold together (each exactly once).
        #[arg(long)]
        expect: u64,
        /// Publish into this directory instead of DIR.
        #[arg(long)]
        out: Option<PathBuf>,
        #[arg(long)]
        force: bool,
    },
    /// Search the thrust and track length (and optionally the first segment's end) that give
    /// the lowest peak acceleration while safe in every wind case; writes design.toml.
    Design {
        scenario: String,
        /// Bounds of the motor thrust (N).
        #[arg(long, default_value = "20:80", value_name = "LO:HI")]
        thrust: String,
        /// Bounds of the track length (m).
        #[arg(long, default_value = "40:150", value_name = "LO:HI")]
        track: String,
        /// Bounds of the thrust profile's first switch time (s); not varied if absent.
        #[arg(long, value_name = "LO:HI")]
        switch: Option<String>,
        /// An extra case NAME:PATH=VALUE[;PATH=VALUE] (repeatable).
        #[arg(long = "case")]
        cases: Vec<String>,
        /// Only calm air (default: calm, 5 m/s head and tail wind, the paper's gusts).
        #[arg(long)]
        calm_only: bool,
        /// Least separation airspeed over stall speed.
        #[arg(long, default_value_t = 1.3)]
        airspeed_factor: f64,
        #[command(flatten)]
        batch: BatchArgs,
    },
    /// Plot the standard figures of run directories (several overlay in one figure).
    Plot {
        /// Run directories (each with timeseries.csv and summary.json).
        #[arg(required = true)]
        runs: Vec<PathBuf>,
        /// One figure only: trajectory, speeds, accelerations, attitude, gaps, forces, lateral,
        /// takeoff.
        #[arg(long)]
        figure: Option<String>,
        /// Output file (.png or .svg) with --figure, else a directory (default: the first run's).
        #[arg(short = 'o', long)]
        out: Option<PathBuf>,
        /// Draw the runs after the first as their difference from the first.
        #[arg(long)]
        diff: bool,
        /// Label of a run in legends and file names (once per run, in order; default: the
        /// directory's name).
        #[arg(long = "label")]
        labels: Vec<String>,
        /// Angles (attitude, angle of attack) in degrees instead of radians.
        #[arg(long)]
        degrees: bool,
    },
    /// The cart's trim and the modes of its linearised dynamics (frequency, damping, motion).
    Modes {
        /// Preset name or scenario file.
        scenario: String,
        /// Time whose thrust and wind the trim is taken under (s).
        #[arg(long, default_value_t = 0.0)]
        at: f64,
        /// The report as JSON (trim, modes, state matrix).
        #[arg(long)]
        json: bool,
        #[arg(long = "set", value_name = "PATH=VALUE")]
        overrides: Vec<String>,
    },
    /// Write a self-contained HTML replay of a run in 3-D with linked time plots.
    View {
        /// A run directory (timeseries.csv, summary.json, scenario.toml).
        run: PathBuf,
        /// Output file (default: RUN/replay.html).
        #[arg(short = 'o', long)]
        out: Option<PathBuf>,
        /// Factor the cart's heights, lateral offsets and angles are drawn at (they are
        /// millimetres; changeable in the page).
        #[arg(long, default_value_t = 50.0)]
        exaggeration: f64,
    },
    /// Identify a model from measurements.
    Fit {
        #[command(subcommand)]
        what: FitCommand,
    },
    /// Run every paper preset and print the paper's claims beside ours.
    Paper {
        /// Output directory (one subdirectory per preset, plus claims.json).
        #[arg(long, default_value = "out/paper")]
        out: PathBuf,
        /// Replace a non-empty output directory.
        #[arg(long)]
        force: bool,
    },
}

/// Options of every batch command.
#[derive(clap::Args)]
struct BatchArgs {
    /// Override a scenario field of every run (repeatable).
    #[arg(long = "set", value_name = "PATH=VALUE")]
    overrides: Vec<String>,
    /// Output directory (default: out/sweep-NAME, out/mc-NAME or out/design-NAME).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Replace a non-empty output directory.
    #[arg(long)]
    force: bool,
    /// Worker threads (default: SLURM_CPUS_PER_TASK, else every core).
    #[arg(long)]
    threads: Option<usize>,
    /// Rate of the rows each run's metrics are taken from.
    #[arg(long, default_value_t = 100.0)]
    sample_rate_hz: f64,
}

#[derive(Subcommand)]
enum McCommand {
    /// Write the resolved scenario and scripts that run it as N shards and merge them.
    Plan {
        scenario: String,
        #[arg(long)]
        config: Option<PathBuf>,
        /// Number of shards (job array tasks).
        #[arg(long)]
        shards: u64,
        /// Slurm scripts: a job array and an afterok merge job (else a shell script).
        #[arg(long)]
        slurm: bool,
        /// CPUs per array task.
        #[arg(long, default_value_t = 1)]
        cpus_per_task: usize,
        #[command(flatten)]
        batch: BatchArgs,
    },
}

#[derive(Subcommand)]
enum FitCommand {
    /// Fit the levitation force law to force-gap measurements (CSV: gap_mm or gap_m, force_n,
    /// optional cooling = zfc or the FC height in mm).
    Levitation {
        measurements: PathBuf,
        /// Field-cooling height of rows without a `cooling` column (mm); default ZFC.
        #[arg(long, value_name = "MM")]
        fc_height: Option<f64>,
        /// Scenario whose rail and support geometry give the field gradient.
        #[arg(long, default_value = "paper-lateral")]
        scenario: String,
        #[arg(long, default_value = "out/fit")]
        out: PathBuf,
        /// Replace a non-empty output directory.
        #[arg(long)]
        force: bool,
    },
}

impl BatchArgs {
    fn common<'a>(&'a self, scenario: &'a str) -> cmd::batch::Common<'a> {
        cmd::batch::Common {
            scenario,
            overrides: &self.overrides,
            out: self.out.clone(),
            force: self.force,
            threads: self.threads,
            sample_rate_hz: self.sample_rate_hz,
        }
    }
}

/// Outcome of a subcommand, mapped to the documented exit codes.
pub enum Outcome {
    Ok,
    FailureEvent,
}

/// Ctrl-C (SIGINT) and SIGTERM: every output directory being written is left as it was (its
/// staging directory removed), and the process exits with 130.
fn exit_cleanly_on_interrupt() {
    let installed = ctrlc::set_handler(|| {
        let removed = maglaunch::output::abandon_unfinished_writes();
        eprintln!("interrupted: {removed} unfinished output(s) removed, nothing half-written");
        std::process::exit(130);
    });
    if let Err(e) = installed {
        eprintln!(
            "warning: no interrupt handler ({e}): an interrupted run may leave a .NAME.partial directory"
        );
    }
}

/// `maglaunch ... | head` closes the pipe before the output ends: stop quietly there, as Unix
/// tools do (the default action of SIGPIPE), instead of panicking in `println!` on EPIPE.
fn stop_quietly_on_a_closed_pipe() {
    #[cfg(unix)]
    // SAFETY: restoring a signal's default disposition at start-up, before any thread runs.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}

fn main() -> ExitCode {
    stop_quietly_on_a_closed_pipe();
    exit_cleanly_on_interrupt();
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Run { scenario, out, overrides, force, format } => {
            let format = match format.as_str() {
                "parquet" => maglaunch::output::SeriesFormat::Parquet,
                "both" => maglaunch::output::SeriesFormat::Both,
                _ => maglaunch::output::SeriesFormat::Csv,
            };
            cmd::run::execute(&scenario, out.as_deref(), &overrides, force, format)
        }
        Command::Presets => cmd::presets::execute(),
        Command::Validate { scenario, overrides } => cmd::validate::execute(&scenario, &overrides),
        Command::Paper { out, force } => cmd::paper::execute(&out, force),
        Command::Modes { scenario, at, json, overrides } => {
            cmd::modes::execute(&scenario, &overrides, at, json)
        }
        Command::View { run, out, exaggeration } => cmd::view::execute(&run, out.as_deref(), exaggeration),
        Command::Plot { runs, figure, out, diff, labels, degrees } => {
            cmd::plot::execute(&cmd::plot::PlotArgs {
                dirs: &runs,
                figure: figure.as_deref(),
                out: out.as_deref(),
                labels: &labels,
                options: maglaunch_plot::figures::Options { diff, degrees },
            })
        }
        Command::Fit { what: FitCommand::Levitation { measurements, fc_height, scenario, out, force } } => {
            cmd::fit::levitation(&measurements, fc_height, &scenario, &out, force)
        }
        Command::Sweep { scenario, grids, list, batch } => {
            cmd::batch::sweep(batch.common(&scenario), &grids, list.as_deref())
        }
        Command::Mc {
            plan: Some(McCommand::Plan { scenario, config, shards, slurm, cpus_per_task, batch }),
            ..
        } => cmd::batch::plan(batch.common(&scenario), config.as_deref(), shards, slurm, cpus_per_task),
        Command::Mc { plan: None, scenario: Some(scenario), config, shard, batch } => {
            cmd::batch::mc(batch.common(&scenario), config.as_deref(), shard)
        }
        Command::Mc { plan: None, scenario: None, .. } => {
            Err(anyhow::anyhow!("give a SCENARIO (or `mc plan SCENARIO`)"))
        }
        Command::Design { scenario, thrust, track, switch, cases, calm_only, airspeed_factor, batch } => {
            cmd::design::execute(cmd::design::Args {
                common: batch.common(&scenario),
                thrust: &thrust,
                track: &track,
                switch: switch.as_deref(),
                cases: &cases,
                calm_only,
                airspeed_factor,
            })
        }
        Command::Merge { dir, expect, out, force } => cmd::batch::merge(&dir, expect, out.as_deref(), force),
        Command::Envelope {
            scenario,
            param,
            lo,
            hi,
            tol,
            points,
            scan,
            run_length_s,
            overrides,
            out,
            force,
        } => cmd::envelope::execute(cmd::envelope::Args {
            scenario: &scenario,
            param,
            lo,
            hi,
            tol,
            points,
            scan,
            run_length_s,
            overrides: &overrides,
            out: &out,
            force,
        }),
    };
    match result {
        Ok(Outcome::Ok) => ExitCode::SUCCESS,
        Ok(Outcome::FailureEvent) => ExitCode::from(1),
        Err(e) => {
            eprintln!("error: {}", chain_message(&e));
            ExitCode::from(2)
        }
    }
}

/// An error and its causes, outermost first, each cause shown once: an error that already
/// quotes its source (`thiserror`'s `{source}`) does not print it a second time.
fn chain_message(e: &anyhow::Error) -> String {
    let mut message = String::new();
    for cause in e.chain() {
        let text = cause.to_string();
        if !message.contains(&text) {
            if !message.is_empty() {
                message.push_str(": ");
            }
            message.push_str(&text);
        }
    }
    message
}
