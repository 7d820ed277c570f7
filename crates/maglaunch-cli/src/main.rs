//! `maglaunch`: the command-line front end. Each subcommand is one thin module that does
//! load -> validate -> build -> run -> export; the library does the work.
//!
//! Exit codes: 0 ok; 1 a run ended on a failure event (e.g. `rail_contact`); 2 bad input or
//! any other error (invalid scenario, unreadable file, numerical failure); 130 interrupted
//! (SIGINT or SIGTERM; every output directory left as it was).

mod cmd;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Simulate the takeoff and landing of fixed-wing UAVs on a magnetic-levitation launcher:
/// a cart carried by YBCO superconductors over permanent-magnet rails, pushed by a linear
/// motor (the GABRIEL launcher, Electronics 2023, 12, 2883).
#[derive(Parser)]
#[command(name = "maglaunch", version, long_about = None)]
#[command(after_help = "First steps:
  maglaunch paper                        reproduce the paper: its claims beside ours, figures, report.html
  maglaunch run paper-takeoff-calm       one takeoff: timeseries.csv, summary.json in out/paper-takeoff-calm
  maglaunch init my-cart                 a commented scenario of your own (my-cart.toml) to edit and run

`maglaunch presets` lists the built-in scenarios; `maglaunch show PRESET` prints one with every
key explained; docs/scenarios.md is the whole reference.

Exit codes: 0 ok, 1 a run hit a failure event, 2 bad input or error, 130 interrupted (outputs left as they were).")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// The commands, each with its arguments in its own module (`cmd/NAME.rs`).
#[derive(Subcommand)]
enum Command {
    /// Run a preset or scenario file; write timeseries.csv, summary.json, the resolved
    /// scenario.toml and provenance.json.
    Run(cmd::run::Args),
    /// List the built-in presets.
    Presets,
    /// Check a scenario file (or preset) and list every problem.
    Validate(cmd::validate::Args),
    /// Find the largest value of a parameter for which the run ends without a failure event.
    Envelope(cmd::envelope::Args),
    /// Run a scenario over a grid or list of inputs: runs.parquet, runs.csv, sweep.json and
    /// report.md (one row per run: its inputs, then its metrics).
    Sweep(cmd::batch::SweepArgs),
    /// Monte Carlo dispersions from the scenario's [montecarlo] table: runs table, statistics
    /// (mc.json) and report.md; with --shard I/N only that block of runs (for job arrays).
    Mc(cmd::batch::McArgs),
    /// Merge the shards of DIR into the files an unsharded `mc` writes.
    Merge(cmd::batch::MergeArgs),
    /// Search the thrust and track length (and optionally the first segment's end) that give
    /// the lowest peak acceleration while safe in every wind case; writes design.toml.
    Design(cmd::design::Args),
    /// Plot the standard figures of run directories (several overlay in one figure).
    Plot(cmd::plot::Args),
    /// The cart's trim and the modes of its linearised dynamics (frequency, damping, motion).
    Modes(cmd::modes::Args),
    /// Write a self-contained HTML replay of a run in 3-D with linked time plots.
    View(cmd::view::Args),
    /// Identify a model from measurements.
    Fit {
        #[command(subcommand)]
        what: cmd::fit::Command,
    },
    /// Run every paper preset and print the paper's claims beside ours.
    Paper(cmd::paper::Args),
    /// Print the scenario files' JSON Schema (for editors: `#:schema`), or with --markdown
    /// the scenario reference (docs/scenarios.md): every key, unit, default and range.
    Schema(cmd::reference::SchemaArgs),
    /// Print a preset or scenario file resolved (every default written out), each key
    /// commented with its meaning, unit and allowed range.
    Show(cmd::reference::ShowArgs),
    /// Write a commented starter scenario NAME.toml from a preset (and the schema beside it).
    Init(cmd::reference::InitArgs),
}

/// Outcome of a subcommand, mapped to the documented exit codes.
pub enum Outcome {
    Ok,
    FailureEvent,
}

/// What an interrupt should tell the user beyond the outputs left as they were (where a
/// batch keeps its finished runs).
static INTERRUPT_NOTE: std::sync::Mutex<Option<String>> = std::sync::Mutex::new(None);

/// Sets the note an interrupt prints.
pub(crate) fn note_on_interrupt(note: String) {
    if let Ok(mut n) = INTERRUPT_NOTE.lock() {
        *n = Some(note);
    }
}

/// Ctrl-C (SIGINT) and SIGTERM: every output directory being written is left as it was (its
/// staging directory removed), and the process exits with 130.
fn exit_cleanly_on_interrupt() {
    let installed = ctrlc::set_handler(|| {
        let removed = maglaunch::output::abandon_unfinished_writes();
        eprintln!("interrupted: {removed} unfinished output(s) removed, nothing half-written");
        if let Some(note) = INTERRUPT_NOTE.lock().ok().and_then(|n| n.clone()) {
            eprintln!("interrupted: {note}");
        }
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
        Command::Run(a) => cmd::run::execute(&a),
        Command::Presets => cmd::presets::execute(),
        Command::Validate(a) => cmd::validate::execute(&a),
        Command::Envelope(a) => cmd::envelope::execute(a),
        Command::Sweep(a) => cmd::batch::execute_sweep(&a),
        Command::Mc(a) => cmd::batch::execute_mc(&a),
        Command::Merge(a) => cmd::batch::execute_merge(&a),
        Command::Design(a) => cmd::design::execute(&a),
        Command::Plot(a) => cmd::plot::execute(&a),
        Command::Modes(a) => cmd::modes::execute(&a),
        Command::View(a) => cmd::view::execute(&a),
        Command::Fit { what } => cmd::fit::execute(&what),
        Command::Paper(a) => cmd::paper::execute(&a),
        Command::Schema(a) => cmd::reference::execute_schema(&a),
        Command::Show(a) => cmd::reference::execute_show(&a),
        Command::Init(a) => cmd::reference::execute_init(&a),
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
