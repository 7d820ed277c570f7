//! Batch work over the one run surface: many runs of one scenario with different inputs,
//! each reduced to one row of metrics, in parallel.
//!
//! - `params`: the inputs (scenario paths and values), applied to the parsed scenario;
//! - `metrics`: one run -> one row (a failed run is a row with its failure);
//! - the runs table ([`runs_table`]), an [`output::table::Table`](crate::output::table::Table) with declared units;
//! - `sweep`: full-factorial grids and lists of runs;
//! - `montecarlo`: dispersions drawn from counter-based streams keyed by (seed, run index);
//! - `stats`: percentiles, failure probabilities with Wilson intervals, rank correlations;
//! - `shards`: contiguous blocks of run indices, their files and their merge;
//! - `blocks`: a batch run block by block, each kept as it finishes, resumable;
//! - `origin`: what a Monte Carlo table was made from, so that a shard proves its batch.
//!
//! Every run is independent and its inputs depend only on its index, so a batch gives the
//! same table for any number of threads or shards. A run that panics (a defect, never an
//! input's fault) is a row with the error `panic`, so one run cannot take a batch down.

pub mod blocks;
pub mod metrics;
pub mod montecarlo;
pub mod origin;
pub mod params;
pub mod report;
pub mod shards;
pub mod stats;
pub mod sweep;

use crate::output::table::units_entry;
pub use crate::output::table::{Column, Table, TableError, Values};
use crate::scenario::units::unit_of;
pub use metrics::{Metric, Outcome, RunMetrics, METRICS};
pub use params::{Base, ParamPath, ParamValue};
pub use report::{BatchInfo, BatchKind, BatchSummary};

use crate::launch::{RowBuffers, RowInterpolation};
use rayon::prelude::*;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// One run of a batch: its index and the values of its inputs.
#[derive(Debug, Clone, PartialEq)]
pub struct RunInputs {
    pub index: u64,
    pub values: Vec<(ParamPath, ParamValue)>,
}

/// Settings shared by every run of a batch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BatchOptions {
    /// The rate of the rows a run records for its metrics (see `metrics`).
    pub sample_rate_hz: f64,
}

impl Default for BatchOptions {
    fn default() -> Self {
        Self { sample_rate_hz: 100.0 }
    }
}

/// Most worker threads per core a batch accepts: beyond a few per core, threads only cost
/// memory and switching (`--threads 100000` ran past two minutes for two runs).
pub const MAX_THREADS_PER_CORE: usize = 4;

/// The worker threads for `requested` (`None`: one per core), checked against
/// [`MAX_THREADS_PER_CORE`] times this machine's cores; `source` names where the number came
/// from in the message (`--threads`, `SLURM_CPUS_PER_TASK`).
pub fn thread_count(requested: Option<usize>, source: &str) -> Result<usize, String> {
    let cores = std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get);
    let most = MAX_THREADS_PER_CORE * cores;
    match requested {
        None => Ok(cores),
        Some(n) if (1..=most).contains(&n) => Ok(n),
        Some(n) => Err(format!(
            "{source} = {n}: must be 1 to {most} ({MAX_THREADS_PER_CORE} per core of the {cores} here)"
        )),
    }
}

/// Shared with whoever watches a batch: how many runs are done, and a request to stop.
#[derive(Debug, Default)]
pub struct Progress {
    pub done: AtomicUsize,
    pub cancel: AtomicBool,
}

/// The batch was cancelled (through [`Progress::cancel`]) before it finished.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("the batch was cancelled")]
pub struct Cancelled;

/// Runs one set of inputs to its metrics (never panics: a panic becomes an error row).
pub fn run_one(base: &Base, values: &[(ParamPath, ParamValue)], opts: &BatchOptions) -> RunMetrics {
    let attempt = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        let mut sim = match base.with(values).and_then(|s| s.build()) {
            Ok(sim) => sim,
            Err(e) => return RunMetrics::of_scenario_error(&e),
        };
        sim.output_rate_hz = opts.sample_rate_hz;
        // The rows' own spacing limits the metrics, not their interpolation (`metrics`).
        sim.row_interpolation = RowInterpolation::Hermite;
        // The previous run's row vectors (about 0.5 MB): memory already paged in.
        match sim.run_in(RowBuffers::take_pooled()) {
            Ok(run) => {
                let metrics = RunMetrics::of(&sim, &run);
                run.into_row_buffers().give_back();
                metrics
            }
            Err(e) => RunMetrics::of_run_error(&e),
        }
    }));
    attempt.unwrap_or_else(|panic| {
        let text = panic
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| panic.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown panic".into());
        RunMetrics::error("panic", None, text)
    })
}

/// Runs every input set in parallel (rayon's current pool), the rows in the inputs' order.
pub fn run_all(
    base: &Base,
    inputs: &[RunInputs],
    opts: &BatchOptions,
    progress: &Progress,
) -> Result<Vec<RunMetrics>, Cancelled> {
    inputs
        .par_iter()
        .map(|run| {
            if progress.cancel.load(Ordering::Relaxed) {
                return Err(Cancelled);
            }
            let m = run_one(base, &run.values, opts);
            progress.done.fetch_add(1, Ordering::Relaxed);
            Ok(m)
        })
        .collect()
}

/// The runs table: `run`, the inputs (numbers, or text for choices), then the outcome and
/// the metrics, then the error message.
pub fn runs_table(paths: &[ParamPath], inputs: &[RunInputs], rows: &[RunMetrics]) -> Table {
    runs_table_of_kinds(paths, &input_kinds(paths, inputs), inputs, rows)
}

/// The kind of an input column: whole numbers (a seed, a count), numbers, or text (a choice
/// of names).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InputKind {
    Int,
    Float,
    Text,
}

impl InputKind {
    /// The kind a column of these values has: whole numbers if every value is a TOML integer,
    /// numbers if every one is a number, else text.
    pub fn of<'a>(mut values: impl Iterator<Item = &'a ParamValue> + Clone) -> Self {
        if values.clone().all(|v| v.as_i64().is_some()) {
            InputKind::Int
        } else if values.all(|v| v.as_f64().is_some()) {
            InputKind::Float
        } else {
            InputKind::Text
        }
    }
}

/// Each input column's kind over `inputs`: a batch run in blocks decides it over all its
/// runs, so that every block's table has the same columns.
pub fn input_kinds(paths: &[ParamPath], inputs: &[RunInputs]) -> Vec<InputKind> {
    (0..paths.len()).map(|k| InputKind::of(inputs.iter().map(|r| &r.values[k].1))).collect()
}

/// [`runs_table`] with each input column's kind given.
pub fn runs_table_of_kinds(
    paths: &[ParamPath],
    kinds: &[InputKind],
    inputs: &[RunInputs],
    rows: &[RunMetrics],
) -> Table {
    let float = |name: &str, f: &dyn Fn(&RunMetrics) -> Option<f64>| Column {
        name: name.to_owned(),
        values: Values::Float(rows.iter().map(f).collect()),
    };
    let text = |name: &str, f: &dyn Fn(&RunMetrics) -> Option<String>| Column {
        name: name.to_owned(),
        values: Values::Text(rows.iter().map(f).collect()),
    };
    let mut columns = vec![Column {
        name: "run".into(),
        values: Values::Int(inputs.iter().map(|r| r.index as i64).collect()),
    }];
    for (k, path) in paths.iter().enumerate() {
        let cells: Vec<&ParamValue> = inputs.iter().map(|r| &r.values[k].1).collect();
        let values = match kinds[k] {
            // Every cell is a whole number (the kind says so); 0 is never written.
            InputKind::Int => Values::Int(cells.iter().map(|v| v.as_i64().unwrap_or_default()).collect()),
            InputKind::Float => Values::Float(cells.iter().map(|v| v.as_f64()).collect()),
            InputKind::Text => Values::Text(cells.iter().map(|v| Some(v.to_text())).collect()),
        };
        columns.push(Column { name: path.to_string(), values });
    }
    columns.push(text("status", &|m| Some(m.outcome.name().to_owned())));
    columns.push(text("failure", &|m| m.failure.map(str::to_owned)));
    columns.push(float("failure_t_s", &|m| m.failure_t_s));
    columns.push(text("final_event", &|m| m.final_event.map(str::to_owned)));
    for (i, metric) in METRICS.iter().enumerate() {
        columns.push(float(metric.name, &|m| m.values[i]));
    }
    columns.push(text("message", &|m| m.message.clone()));
    Table { columns, metadata: vec![runs_table_units(paths)] }
}

/// The runs table's units as its `maglaunch.units` metadata, one entry per column: each
/// input's declared unit ([`crate::scenario::units`]), `failure_t_s` in s, each metric's own,
/// and `""` for a column that is not a quantity (the run's index, a seed, the texts).
fn runs_table_units(paths: &[ParamPath]) -> (String, String) {
    let not_a_quantity = |name: &str| (name.to_owned(), "");
    let inputs = paths.iter().map(|p| (p.to_string(), unit_of(p.as_str()).unwrap_or("")));
    let metrics = METRICS.iter().map(|m| (m.name.to_owned(), m.unit));
    let texts = ["status", "failure", "final_event", "message"].map(not_a_quantity);
    let units = std::iter::once(not_a_quantity("run"))
        .chain(inputs)
        .chain(texts)
        .chain(std::iter::once(("failure_t_s".to_owned(), "s")))
        .chain(metrics);
    units_entry(units)
}

/// Why a batch did not give its table.
#[derive(Debug, thiserror::Error)]
pub enum BatchError {
    #[error(transparent)]
    Scenario(#[from] crate::scenario::ScenarioError),
    #[error(transparent)]
    Cancelled(#[from] Cancelled),
    #[error(transparent)]
    Shard(#[from] shards::ShardError),
    #[error(transparent)]
    Table(#[from] TableError),
    /// A resumed batch whose kept blocks do not belong to it.
    #[error("{0}")]
    Resume(String),
}

/// The table of a sweep's runs, described for its files.
pub fn sweep_table(
    base: &Base,
    sweep: &sweep::Sweep,
    opts: &BatchOptions,
    progress: &Progress,
) -> Result<Table, BatchError> {
    let inputs = sweep.runs()?;
    let rows = run_all(base, &inputs, opts, progress)?;
    let mut table = runs_table(&sweep.paths(), &inputs, &rows);
    table.metadata.extend(sweep_metadata(base, sweep, &inputs, opts));
    Ok(table)
}

/// The description of a sweep's table.
pub fn sweep_info(base: &Base, sweep: &sweep::Sweep) -> BatchInfo {
    BatchInfo {
        kind: BatchKind::Sweep,
        scenario: base.scenario().name().to_owned(),
        inputs: sweep.paths().iter().map(ToString::to_string).collect(),
        runs: sweep.len().unwrap_or(0) as u64,
        seed: None,
    }
}

/// The table of a Monte Carlo's runs `range` (all of them, or a shard's block).
pub fn montecarlo_table(
    base: &Base,
    mc: &montecarlo::MonteCarlo,
    range: std::ops::Range<u64>,
    opts: &BatchOptions,
    progress: &Progress,
) -> Result<Table, BatchError> {
    let inputs = mc.runs_in(range);
    let rows = run_all(base, &inputs, opts, progress)?;
    let mut table = runs_table_of_kinds(mc.paths(), &mc.input_kinds(), &inputs, &rows);
    table.metadata.extend(montecarlo_metadata(base, mc, opts));
    Ok(table)
}

/// The description of a Monte Carlo's table.
pub fn montecarlo_info(base: &Base, mc: &montecarlo::MonteCarlo) -> BatchInfo {
    BatchInfo {
        kind: BatchKind::Montecarlo,
        scenario: base.scenario().name().to_owned(),
        inputs: mc.paths().iter().map(ToString::to_string).collect(),
        runs: mc.runs,
        seed: Some(mc.seed),
    }
}

/// The metadata of a sweep's table (and of each of its blocks): its description and an origin
/// naming its inputs.
pub fn sweep_metadata(
    base: &Base,
    sweep: &sweep::Sweep,
    inputs: &[RunInputs],
    opts: &BatchOptions,
) -> Vec<(String, String)> {
    let mut m = sweep_info(base, sweep).metadata();
    m.extend(origin::of_inputs(base, inputs, opts));
    m
}

/// The metadata of a Monte Carlo's table (its shards' and blocks' too): its description and
/// its origin.
pub fn montecarlo_metadata(
    base: &Base,
    mc: &montecarlo::MonteCarlo,
    opts: &BatchOptions,
) -> Vec<(String, String)> {
    let mut m = montecarlo_info(base, mc).metadata();
    m.extend(origin::of(base, mc, opts));
    m
}

/// The problems of the batch tables a launch scenario carries (`[montecarlo]`, `[sweep]`,
/// `[envelope]`), each checked against the scenario as `mc`, `sweep` and `envelope` would
/// check it, all at once: `validate` calls a file valid only if every command that reads it
/// would take it.
pub fn table_problems(base: &Base) -> Vec<String> {
    let Some(launch) = base.scenario().launch() else { return Vec::new() };
    let mut problems = Vec::new();
    if let Some(cfg) = &launch.montecarlo {
        if let Err(e) = montecarlo::MonteCarlo::new(base, cfg) {
            problems.push(e.to_string());
        }
    }
    if let Some(cfg) = &launch.sweep {
        let grids: Vec<_> = cfg.grid.iter().map(|g| sweep::Grid::parse(base, g)).collect();
        problems.extend(grids.iter().filter_map(|g| g.as_ref().err()).map(|e| format!("[sweep] grid: {e}")));
        if grids.iter().all(Result::is_ok) {
            let grids = grids.into_iter().filter_map(Result::ok).collect();
            if let Err(e) = sweep::Sweep::new(base, None, grids) {
                problems.push(format!("[sweep] grid: {e}"));
            }
        }
    }
    if let Some(env) = &launch.envelope {
        match base.path(&env.param) {
            Err(e) => problems.push(format!("[envelope] param: {e}")),
            Ok(p) if !base.accepts(&p, &ParamValue::Number(env.lo)) => problems.push(format!(
                "[envelope] param: `{p}` does not take the number {} (an envelope varies a number)",
                env.lo
            )),
            Ok(_) => {}
        }
    }
    problems
}
