//! `maglaunch sweep`, `mc`, `mc plan` and `merge`: batches of runs reduced to a runs table
//! (runs.parquet, runs.csv), statistics (sweep.json / mc.json) and report.md.
//!
//! Progress goes to stderr: a bar with an ETA on a terminal, a plain line every 5 s
//! otherwise (a log file, a Slurm task). Runs that fail are rows of the table, so a batch
//! exits 0 when it produced its table, whatever its runs did.

use crate::Outcome;
use anyhow::{bail, Context};
use maglaunch::batch::blocks;
use maglaunch::batch::montecarlo::{config_of, MonteCarlo};
use maglaunch::batch::report::write_batch;
use maglaunch::batch::shards::{self, Shard};
use maglaunch::batch::sweep::{Grid, RunList, Sweep};
use maglaunch::batch::{self, Base, BatchInfo, BatchOptions, BatchSummary, Progress, Table};
use maglaunch::output::{publish_dir, write_provenance, Provenance};
use maglaunch::scenario::config::MonteCarloConfig;
use maglaunch::scenario::{Config, Scenario};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::atomic::Ordering;
use std::time::{Duration, Instant};

/// Options of every batch command.
#[derive(clap::Args)]
pub struct BatchArgs {
    /// Override a scenario field of every run (repeatable).
    #[arg(long = "set", value_name = "PATH=VALUE")]
    pub overrides: Vec<String>,
    /// Output directory (default: out/sweep-NAME, out/mc-NAME or out/design-NAME, with a
    /// digest of the changed inputs appended when --set, --grid, --config... are given).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Replace a non-empty output directory.
    #[arg(long)]
    pub force: bool,
    /// Worker threads (default: SLURM_CPUS_PER_TASK, else every core; at most 4 per core).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Rate of the rows each run's metrics are taken from.
    #[arg(long, default_value_t = 100.0)]
    pub sample_rate_hz: f64,
    /// Continue an interrupted sweep or Monte Carlo from the runs it kept (in .OUT.blocks
    /// beside its output); the result is that of an uninterrupted batch, bit for bit.
    #[arg(long)]
    pub resume: bool,
}

impl BatchArgs {
    /// The settings of a batch over `scenario`.
    pub fn common<'a>(&'a self, scenario: &'a str) -> Common<'a> {
        Common { scenario, args: self }
    }
}

/// `maglaunch sweep`'s arguments.
#[derive(clap::Args)]
pub struct SweepArgs {
    /// Preset name (see `maglaunch presets`) or path to a scenario TOML file: the base every
    /// run changes.
    pub scenario: String,
    /// A full-factorial axis PATH=LO:HI:N (repeatable; the last varies fastest).
    #[arg(long = "grid", value_name = "PATH=LO:HI:N")]
    pub grids: Vec<String>,
    /// A CSV file: a header of scenario paths, one run per line.
    #[arg(long)]
    pub list: Option<PathBuf>,
    #[command(flatten)]
    pub batch: BatchArgs,
}

/// `maglaunch mc`'s arguments.
#[derive(clap::Args)]
#[command(args_conflicts_with_subcommands = true)]
pub struct McArgs {
    #[command(subcommand)]
    pub plan: Option<McCommand>,
    /// Preset name or scenario file, with a [montecarlo] table (or give --config).
    pub scenario: Option<String>,
    /// A file with a [montecarlo] table (instead of the scenario's).
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Run only shard I of N (0-based) and write DIR/shard-IIII-of-NNNN.parquet.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<Shard>,
    #[command(flatten)]
    pub batch: BatchArgs,
}

#[derive(clap::Subcommand)]
pub enum McCommand {
    /// Write the resolved scenario and scripts that run it as N shards and merge them.
    Plan {
        /// Preset name or scenario file, with a [montecarlo] table (or give --config).
        scenario: String,
        /// A file with a [montecarlo] table (instead of the scenario's).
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

/// `maglaunch merge`'s arguments.
#[derive(clap::Args)]
pub struct MergeArgs {
    /// The directory the shards were written into (`mc --shard I/N --out DIR`).
    pub dir: PathBuf,
    /// The number of runs the shards must hold together (each exactly once).
    #[arg(long)]
    pub expect: u64,
    /// Publish into this directory instead of DIR.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Replace a non-empty output directory.
    #[arg(long)]
    pub force: bool,
}

/// `maglaunch sweep`.
pub fn execute_sweep(a: &SweepArgs) -> anyhow::Result<Outcome> {
    sweep(a.batch.common(&a.scenario), &a.grids, a.list.as_deref())
}

/// `maglaunch mc` and `maglaunch mc plan`.
pub fn execute_mc(a: &McArgs) -> anyhow::Result<Outcome> {
    match (&a.plan, &a.scenario) {
        (Some(McCommand::Plan { scenario, config, shards, slurm, cpus_per_task, batch }), _) => {
            plan(batch.common(scenario), config.as_deref(), *shards, *slurm, *cpus_per_task)
        }
        (None, Some(scenario)) => mc(a.batch.common(scenario), a.config.as_deref(), a.shard),
        (None, None) => Err(anyhow::anyhow!("give a SCENARIO (or `mc plan SCENARIO`)")),
    }
}

/// `maglaunch merge`.
pub fn execute_merge(a: &MergeArgs) -> anyhow::Result<Outcome> {
    merge(&a.dir, a.expect, a.out.as_deref(), a.force)
}

/// Settings shared by the batch commands: the scenario and the batch options (read through
/// `Deref`: `c.threads`).
pub struct Common<'a> {
    pub scenario: &'a str,
    pub args: &'a BatchArgs,
}

impl std::ops::Deref for Common<'_> {
    type Target = BatchArgs;
    fn deref(&self) -> &BatchArgs {
        self.args
    }
}

impl Common<'_> {
    /// The inputs that change every run (a digest of them names the default directory).
    pub fn changed_inputs(&self) -> Vec<String> {
        let mut inputs = self.overrides.clone();
        if self.sample_rate_hz != 100.0 {
            inputs.push(format!("sample_rate_hz={}", self.sample_rate_hz));
        }
        inputs
    }

    /// A Monte Carlo's changed inputs: those and its `--config` file (not `--shard`: the
    /// shards of one batch share its directory).
    fn mc_inputs(&self, config: Option<&Path>) -> Vec<String> {
        let mut inputs = self.changed_inputs();
        inputs.extend(config.map(|p| format!("config={}", p.display())));
        inputs
    }

    pub(crate) fn base(&self) -> anyhow::Result<Base> {
        Ok(Base::new(Scenario::load(self.scenario, &self.overrides)?)?)
    }

    pub(crate) fn options(&self) -> anyhow::Result<BatchOptions> {
        let r = self.sample_rate_hz;
        if !(r.is_finite() && (1.0..=100_000.0).contains(&r)) {
            bail!("--sample-rate-hz = {r}: must be 1 to 100000 Hz");
        }
        Ok(BatchOptions { sample_rate_hz: r })
    }

    /// Threads: `--threads`, else Slurm's `SLURM_CPUS_PER_TASK`, else every core.
    pub(crate) fn pool(&self) -> anyhow::Result<rayon::ThreadPool> {
        let from_slurm = std::env::var("SLURM_CPUS_PER_TASK").ok().and_then(|s| s.trim().parse().ok());
        let n = match (self.threads, from_slurm) {
            (Some(n), _) => batch::thread_count(Some(n), "--threads"),
            (None, Some(n)) => batch::thread_count(Some(n), "SLURM_CPUS_PER_TASK"),
            (None, None) => batch::thread_count(None, "--threads"),
        }
        .map_err(anyhow::Error::msg)?;
        Ok(rayon::ThreadPoolBuilder::new().num_threads(n).build()?)
    }
}

/// Runs `work` on the pool while a reporter shows `progress` out of `total`.
fn with_progress<T: Send>(
    pool: &rayon::ThreadPool,
    what: &str,
    total: u64,
    progress: &Progress,
    work: impl FnOnce() -> T + Send,
) -> T {
    let started = Instant::now();
    let terminal = std::io::stderr().is_terminal();
    let bar = terminal.then(|| {
        let bar = indicatif::ProgressBar::new(total);
        if let Ok(style) = indicatif::ProgressStyle::with_template(
            "{prefix} [{bar:30}] {pos}/{len} runs, {per_sec}, ETA {eta}",
        ) {
            bar.set_style(style.progress_chars("=> "));
        }
        bar.set_prefix(what.to_owned());
        bar
    });
    let mut last_line = Instant::now();
    let tick = || {
        let done = progress.done.load(Ordering::Relaxed) as u64;
        if let Some(bar) = &bar {
            bar.set_position(done);
        } else if last_line.elapsed() >= Duration::from_secs(5) {
            last_line = Instant::now();
            let rate = done as f64 / started.elapsed().as_secs_f64();
            let eta = if rate > 0.0 { format!("{:.0} s", (total - done) as f64 / rate) } else { "-".into() };
            eprintln!("{what}: {done}/{total} runs ({rate:.1} runs/s, ETA {eta})");
        }
    };
    let out = super::progress::with_ticks(Duration::from_millis(100), tick, || pool.install(work));
    if let Some(bar) = &bar {
        bar.finish_and_clear();
    }
    out
}

/// Runs `batch` in blocks kept beside `out` (resumed with `--resume`), with progress.
#[allow(clippy::too_many_arguments)]
fn run_in_blocks(
    c: &Common<'_>,
    out: &Path,
    pool: &rayon::ThreadPool,
    what: &str,
    total: u64,
    progress: &Progress,
    batch: &blocks::Batch<'_>,
    opts: &BatchOptions,
) -> anyhow::Result<Table> {
    let dir = blocks_dir(out)?;
    if !c.resume && dir.exists() {
        eprintln!(
            "note: discarding the runs an interrupted batch kept in {} (--resume continues it instead)",
            dir.display()
        );
    }
    crate::note_on_interrupt(format!(
        "the finished runs are kept in {}: the same command with --resume continues",
        dir.display()
    ));
    let (table, resumed) =
        with_progress(pool, what, total, progress, || blocks::run(batch, opts, progress, &dir, c.resume))?;
    if c.resume {
        println!("resumed: {} of {total} runs kept from the interrupted batch", resumed.kept_runs);
    }
    Ok(table)
}

/// Where the batch writing `out` keeps its blocks (beside where `out` really is).
fn blocks_dir(out: &Path) -> anyhow::Result<PathBuf> {
    Ok(blocks::dir_of(&maglaunch::output::resolve_link(out)?))
}

/// Publishes a batch's files (and the resolved scenario, provenance) as one directory; the
/// blocks it kept while it ran are removed then.
fn publish(
    out: &Path,
    force: bool,
    table: &Table,
    info: BatchInfo,
    base: &Base,
    command: String,
    started: Instant,
) -> anyhow::Result<()> {
    let summary = BatchSummary::of(info, table);
    let provenance = Provenance {
        wall_s: Some(started.elapsed().as_secs_f64()),
        ..Provenance::of_scenario(command, base.scenario())
    };
    let resolved = base.scenario().resolved_toml()?;
    publish_dir(out, force, |d| {
        write_files(d, table, &summary)?;
        write_provenance(d, &provenance, Some(&resolved))
    })?;
    blocks::remove(&blocks_dir(out)?);
    print_summary(&summary, out);
    Ok(())
}

/// The figures (figures/*.png), the table, statistics and report linking them, and the
/// self-contained report.html.
fn write_files(dir: &Path, table: &Table, summary: &BatchSummary) -> std::io::Result<()> {
    use maglaunch_plot::batch_figures::{histograms, margin_cdf, scatter};
    let figures_dir = dir.join("figures");
    maglaunch::output::create_output_dir(&figures_dir)?;
    let drawn = [
        ("Distributions of the key metrics", "histograms.png", histograms(table)),
        ("CDF of the separation airspeed margin", "margin_cdf.png", margin_cdf(table, 1.3)),
        ("Key metric against each input", "scatter.png", scatter(table, &summary.info.inputs)),
    ];
    let mut links = Vec::new();
    for (caption, file, figure) in drawn {
        if let Some(figure) = figure {
            maglaunch_plot::render(&figure, &figures_dir.join(file)).map_err(std::io::Error::other)?;
            links.push((caption.to_owned(), format!("figures/{file}")));
        }
    }
    write_batch(dir, table, summary, &links).map_err(std::io::Error::other)?;
    let page = maglaunch_plot::batch_report::html(table, summary);
    maglaunch::output::write_atomically(&dir.join("report.html"), |w| w.write_all(page.as_bytes()))
}

fn print_summary(s: &BatchSummary, out: &Path) {
    let st = &s.stats;
    let (p, [lo, hi]) = st.completed_rate();
    println!(
        "{} of {}: {} runs, {} completed (a takeoff's: launched and climbed out; a landing's: captured, without a failure)  p = {p:.4}  (95 % Wilson [{lo:.4}, {hi:.4}])",
        s.info.kind.name(),
        s.info.scenario,
        st.runs,
        st.completed,
    );
    if let Some((captured, runs, p, [lo, hi])) = st.capture_rate() {
        println!("  P(capture) = {captured} / {runs} = {p:.4}  (95 % Wilson [{lo:.4}, {hi:.4}])");
    }
    if st.undecided_climb_outs > 0 {
        println!(
            "  note: {} takeoffs ended before their climb-out was decided (lengthen simulation.t_end_s)",
            st.undecided_climb_outs
        );
    }
    for f in &st.failures {
        println!(
            "  {:<22} {:>6} runs  p = {:.4}  (95 % Wilson [{:.4}, {:.4}])",
            f.kind, f.count, f.probability, f.wilson95[0], f.wilson95[1]
        );
    }
    for name in ["sep_t_s", "sep_airspeed_over_stall", "peak_accel_g", "min_gap_m", "cart_max_speed_m_s"] {
        if let Some(m) = st.metrics.get(name).filter(|m| m.count > 0) {
            let p = |k: &str| m.percentiles.get(k).copied().unwrap_or(f64::NAN);
            println!(
                "  {name:<24} mean {:.5}  sd {:.5}  p5 {:.5}  p95 {:.5}",
                m.mean.unwrap_or(f64::NAN),
                m.sd.unwrap_or(0.0),
                p("p5"),
                p("p95")
            );
        }
    }
    println!("  wrote {}", out.display());
}

/// `maglaunch sweep`.
fn sweep(c: Common<'_>, grids: &[String], list: Option<&Path>) -> anyhow::Result<Outcome> {
    let started = Instant::now();
    let (grid_args, list_arg) = (grids, list);
    let base = c.base()?;
    let list = match list {
        Some(p) => {
            let text = maglaunch::input::read_text(p, maglaunch::input::RUN_LIST)
                .map_err(|e| anyhow::anyhow!("cannot read --list {e}"))?;
            Some(RunList::parse(&base, &p.display().to_string(), &text)?)
        }
        None => None,
    };
    // The scenario's own [sweep] grid unless the command line gives one.
    let default_grid = base.scenario().launch().and_then(|c| c.sweep.as_ref()).map(|s| s.grid.clone());
    let grids = match (grids, &list) {
        ([], None) => default_grid.unwrap_or_default(),
        _ => grids.to_vec(),
    };
    let grids = grids.iter().map(|g| Grid::parse(&base, g)).collect::<Result<Vec<_>, _>>()?;
    if grids.is_empty() && list.is_none() {
        bail!("give at least one --grid PATH=LO:HI:N or a --list FILE (or a [sweep] table in the scenario)");
    }
    let sweep = Sweep::new(&base, list, grids)?;
    let total = sweep.len().unwrap_or(0) as u64;
    let changed = [
        c.changed_inputs(),
        grid_args.to_vec(),
        list_arg.iter().map(|p| format!("list={}", p.display())).collect(),
    ]
    .concat();
    let out = super::out_dir(c.out.as_deref(), &format!("sweep-{}", base.scenario().name()), &changed);
    // Claimed (one writer at a time) until the output is published.
    let _claim = maglaunch::output::check_target(&out, c.force)?;
    let (opts, pool, progress) = (c.options()?, c.pool()?, Progress::default());
    let inputs = sweep.runs()?;
    let paths = sweep.paths();
    let batch = blocks::Batch {
        base: &base,
        paths: &paths,
        kinds: batch::input_kinds(&paths, &inputs),
        inputs: &inputs,
        metadata: batch::sweep_metadata(&base, &sweep, &inputs, &opts),
    };
    let table = run_in_blocks(&c, &out, &pool, "sweep", total, &progress, &batch, &opts)?;
    publish(
        &out,
        c.force,
        &table,
        batch::sweep_info(&base, &sweep),
        &base,
        format!("sweep {}", c.scenario),
        started,
    )?;
    Ok(Outcome::Ok)
}

/// The Monte Carlo's table: from `--config FILE`, else the scenario's own.
fn montecarlo_config(base: &Base, config: Option<&Path>) -> anyhow::Result<MonteCarloConfig> {
    Ok(match config {
        Some(path) => {
            #[derive(serde::Deserialize)]
            #[serde(deny_unknown_fields)]
            struct File {
                montecarlo: MonteCarloConfig,
            }
            let text = maglaunch::input::read_text(path, maglaunch::input::SCENARIO)
                .map_err(|e| anyhow::anyhow!("cannot read --config {e}"))?;
            let file: File = toml::from_str(&text).map_err(|e| {
                let message = maglaunch::scenario::typing::in_user_terms(&e.to_string());
                anyhow::anyhow!("{}: a [montecarlo] table: {message}", path.display())
            })?;
            file.montecarlo
        }
        None => config_of(base).cloned().with_context(|| {
            format!(
                "scenario `{}` has no [montecarlo] table: add one, or give --config FILE",
                base.scenario().name()
            )
        })?,
    })
}

/// Refuses a `--set` into `[montecarlo]` beside `--config`, whose table replaces the
/// scenario's (the value would be lost), before the scenario is loaded.
fn refuse_lost_sets(c: &Common<'_>, config: Option<&Path>) -> anyhow::Result<()> {
    let Some(path) = config else { return Ok(()) };
    let into_table = |o: &&String| {
        let p = maglaunch::scenario::override_path(o);
        p == "montecarlo" || p.starts_with("montecarlo.")
    };
    if let Some(set) = c.overrides.iter().find(into_table) {
        bail!(
            "--set {set} with --config: the [montecarlo] table of --config replaces the scenario's, so the --set would be lost; put the value in {}",
            path.display()
        );
    }
    Ok(())
}

fn monte_carlo(base: &Base, config: Option<&Path>) -> anyhow::Result<MonteCarlo> {
    Ok(MonteCarlo::new(base, &montecarlo_config(base, config)?)?)
}

/// `maglaunch mc`: all runs, or one shard's block with `--shard I/N`.
fn mc(c: Common<'_>, config: Option<&Path>, shard: Option<Shard>) -> anyhow::Result<Outcome> {
    let started = Instant::now();
    refuse_lost_sets(&c, config)?;
    let base = c.base()?;
    let mc = monte_carlo(&base, config)?;
    let (opts, pool, progress) = (c.options()?, c.pool()?, Progress::default());
    let Some(shard) = shard else {
        let out =
            super::out_dir(c.out.as_deref(), &format!("mc-{}", base.scenario().name()), &c.mc_inputs(config));
        // Claimed (one writer at a time) until the output is published.
        let _claim = maglaunch::output::check_target(&out, c.force)?;
        let inputs = mc.runs_in(0..mc.runs);
        let batch = blocks::Batch {
            base: &base,
            paths: mc.paths(),
            kinds: mc.input_kinds(),
            inputs: &inputs,
            metadata: batch::montecarlo_metadata(&base, &mc, &opts),
        };
        let table = run_in_blocks(&c, &out, &pool, "mc", mc.runs, &progress, &batch, &opts)?;
        let info = batch::montecarlo_info(&base, &mc);
        publish(&out, c.force, &table, info, &base, format!("mc {}", c.scenario), started)?;
        return Ok(Outcome::Ok);
    };
    let dir = c.out.clone().context("--shard needs --out DIR (the directory every shard writes into)")?;
    let block = shard.block(mc.runs);
    let path = dir.join(shard.file_name());
    if shards::is_complete(&path, &block) {
        println!(
            "shard {}/{} (runs {}..{}) is already complete: {}",
            shard.index,
            shard.count,
            block.start,
            block.end,
            path.display()
        );
        return Ok(Outcome::Ok);
    }
    let what = format!("mc shard {}/{}", shard.index, shard.count);
    let n = block.end - block.start;
    let table = with_progress(&pool, &what, n, &progress, || {
        batch::montecarlo_table(&base, &mc, block.clone(), &opts, &progress)
    })?;
    let path = shards::write_shard(&dir, &shard, &table)?;
    println!(
        "{what}: runs {}..{} in {:.1} s, wrote {}",
        block.start,
        block.end,
        started.elapsed().as_secs_f64(),
        path.display()
    );
    Ok(Outcome::Ok)
}

/// `maglaunch merge DIR --expect N`: the shards' table and the unsharded run's files.
fn merge(dir: &Path, expect: u64, out: Option<&Path>, force: bool) -> anyhow::Result<Outcome> {
    let table = shards::merge(dir, expect)?;
    let info = BatchInfo::of(&table)
        .context("the shards do not describe their batch (not written by `mc --shard`)")?;
    let summary = BatchSummary::of(info, &table);
    match out {
        Some(out) => {
            publish_dir(out, force, |d| write_files(d, &table, &summary))?;
            print_summary(&summary, out);
        }
        None => {
            // Beside the shards, all files or none (a full disk leaves no runs.parquet
            // without its mc.json).
            maglaunch::output::publish_into(dir, |d| write_files(d, &table, &summary))?;
            print_summary(&summary, dir);
        }
    }
    Ok(Outcome::Ok)
}

/// `maglaunch mc plan`: the resolved scenario and the scripts that run it as `shards` tasks
/// and merge them (a Slurm job array with an `afterok` merge job, or a plain shell loop).
fn plan(
    c: Common<'_>,
    config: Option<&Path>,
    shards: u64,
    slurm: bool,
    cpus_per_task: usize,
) -> anyhow::Result<Outcome> {
    refuse_lost_sets(&c, config)?;
    let base = c.base()?;
    let cfg = montecarlo_config(&base, config)?;
    let mc = MonteCarlo::new(&base, &cfg)?;
    if !(1..=mc.runs.min(1_000_000)).contains(&shards) {
        bail!("--shards = {shards}: must be 1 to the number of runs ({}, at most 1000000)", mc.runs);
    }
    let dir =
        super::out_dir(c.out.as_deref(), &format!("mc-{}", base.scenario().name()), &c.mc_inputs(config));
    std::fs::create_dir_all(&dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let dir = std::fs::canonicalize(&dir).with_context(|| format!("cannot resolve {}", dir.display()))?;
    let exe = std::env::current_exe()?;
    // The scenario as resolved, with its [montecarlo] table: every shard runs the same input.
    let mut resolved = base.scenario().clone();
    match &mut resolved.config {
        Config::Launch(s) => s.montecarlo = Some(cfg),
        Config::FreeFlight(s) => s.montecarlo = Some(cfg),
    }
    // What every shard's origin must be: the merge refuses one that differs.
    let plan_record = shards::write_plan(&dir, &maglaunch::batch::origin::of(&base, &mc, &c.options()?))?;
    println!("  wrote {}", plan_record.display());
    let scenario = dir.join("scenario.toml");
    let text = resolved.resolved_toml()?;
    maglaunch::output::write_atomically(&scenario, |w| w.write_all(text.as_bytes()))
        .with_context(|| format!("cannot write {}", scenario.display()))?;
    let q = |p: &Path| format!("'{}'", p.display().to_string().replace('\'', "'\\''"));
    let shard_cmd = |i: &str| {
        format!(
            "{} mc {} --shard \"{i}/{shards}\" --out {} --sample-rate-hz {}",
            q(&exe),
            q(&scenario),
            q(&dir),
            c.sample_rate_hz
        )
    };
    let merge_cmd = format!("{} merge {} --expect {}", q(&exe), q(&dir), mc.runs);
    let files = if slurm {
        let sd = dir.join("slurm");
        std::fs::create_dir_all(&sd).with_context(|| format!("cannot create {}", sd.display()))?;
        // `#SBATCH` lines are read by sbatch, not the shell, and cannot be quoted: only the
        // job name goes there, reduced to safe characters; the log paths go on sbatch's
        // command line in submit.sh, shell-quoted like every path of these scripts.
        let name = job_name(base.scenario().name());
        let array = format!(
            "#!/bin/bash\n#SBATCH --job-name=mc-{name}\n#SBATCH --array=0-{last}\n#SBATCH --cpus-per-task={cpus_per_task}\n\
             set -euo pipefail\n\
             # Threads per task: SLURM_CPUS_PER_TASK (maglaunch reads it).\n\
             exec {cmd}\n",
            last = shards - 1,
            cmd = shard_cmd("${SLURM_ARRAY_TASK_ID}")
        );
        let merge =
            format!("#!/bin/bash\n#SBATCH --job-name=mc-{name}-merge\nset -euo pipefail\nexec {merge_cmd}\n");
        let submit = format!(
            "#!/bin/bash\n# Submits the shards as a job array and the merge after all of them succeeded.\nset -euo pipefail\ncd {d}\n\
             jid=$(sbatch --parsable --output={shard_log} shards.sbatch)\n\
             mid=$(sbatch --parsable --output={merge_log} --dependency=afterok:${{jid%%;*}} merge.sbatch)\necho \"$jid $mid\"\n",
            d = q(&sd),
            shard_log = q(&sd.join("shard-%a.log")),
            merge_log = q(&sd.join("merge.log")),
        );
        vec![
            (sd.join("shards.sbatch"), array),
            (sd.join("merge.sbatch"), merge),
            (sd.join("submit.sh"), submit),
        ]
    } else {
        let script = format!(
            "#!/bin/bash\n# The shards one after another (any may run anywhere, in any order), then the merge.\nset -euo pipefail\n\
             for i in $(seq 0 {last}); do\n  {cmd}\ndone\n{merge_cmd}\n",
            last = shards - 1,
            cmd = shard_cmd("$i")
        );
        vec![(dir.join("plan.sh"), script)]
    };
    for (path, text) in &files {
        maglaunch::output::write_atomically(path, |w| w.write_all(text.as_bytes()))
            .with_context(|| format!("cannot write {}", path.display()))?;
        set_executable(path).with_context(|| format!("cannot make {} executable", path.display()))?;
        println!("  wrote {}", path.display());
    }
    println!(
        "{} runs in {shards} shards of about {} runs; scenario {}",
        mc.runs,
        mc.runs.div_ceil(shards),
        scenario.display()
    );
    Ok(Outcome::Ok)
}

/// A Slurm job name from a scenario name: letters, digits and `._+-` kept, anything else
/// (spaces, quotes, `$`, a control character) made `_`, at most 64 characters.
fn job_name(name: &str) -> String {
    let safe = |c: char| c.is_ascii_alphanumeric() || "._+-".contains(c);
    name.chars().take(64).map(|c| if safe(c) { c } else { '_' }).collect()
}

fn set_executable(path: &Path) -> std::io::Result<()> {
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(path, std::fs::Permissions::from_mode(0o755))
}
