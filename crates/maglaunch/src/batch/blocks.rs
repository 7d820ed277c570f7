//! A batch run block by block, each block kept as it finishes, so that an interrupted batch
//! (Ctrl-C, SIGTERM, SIGKILL, a node lost) loses at most the blocks it was running.
//!
//! The runs `0..R` are split as shards are ([`Shard::block`]) into `ceil(R / BLOCK_RUNS)`
//! blocks; each finished block is published atomically with its digest, as a shard is, into
//! the batch's block directory (`.NAME.blocks` beside its output `NAME`), its table
//! described by the batch's origin. A resumed batch reads every block that is complete and
//! of the same origin, runs the others, and yields the table of an uninterrupted batch bit
//! for bit: a run's inputs depend only on its index, and every block's columns have the
//! kinds the whole batch gives them. The directory is removed once the output is published.

use super::origin;
use super::shards::{self, Shard};
use super::{run_all, runs_table_of_kinds, Base, BatchError, BatchOptions, ParamPath};
use super::{Progress, RunInputs, Table};
use std::path::{Path, PathBuf};
use std::sync::atomic::Ordering;

/// Runs per block: large enough that a block's threads stay busy, small enough that an
/// interrupt loses little (a few seconds of a calm takeoff batch on two cores).
pub const BLOCK_RUNS: u64 = 256;

/// The block directory of the batch whose output is `out`.
pub fn dir_of(out: &Path) -> PathBuf {
    let name = out.file_name().map_or_else(|| "out".into(), |n| n.to_string_lossy().into_owned());
    let parent = out.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    parent.join(format!(".{name}.blocks"))
}

/// What a batch in blocks is: its inputs' paths and column kinds, every run's inputs (in
/// index order), and the metadata every block's table carries (its description and origin).
pub struct Batch<'a> {
    pub base: &'a Base,
    pub paths: &'a [ParamPath],
    /// Whether each input column is numeric, decided for the whole batch
    /// ([`input_kinds`](super::input_kinds) of a sweep's runs, a Monte Carlo's
    /// [`input_kinds`](super::montecarlo::MonteCarlo::input_kinds)).
    pub kinds: Vec<super::InputKind>,
    pub inputs: &'a [RunInputs],
    pub metadata: Vec<(String, String)>,
}

/// How a batch in blocks began: afresh, or resumed from the blocks kept.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Resumed {
    /// Runs read from kept blocks.
    pub kept_runs: u64,
}

/// Runs `batch` in blocks kept in `dir`. With `resume`, blocks already there are read (each
/// must be of the same origin: another batch's blocks are refused, naming the field); without
/// it any old blocks are discarded first. Returns the whole table and how many runs were kept.
pub fn run(
    batch: &Batch<'_>,
    opts: &BatchOptions,
    progress: &Progress,
    dir: &Path,
    resume: bool,
) -> Result<(Table, Resumed), BatchError> {
    let runs = batch.inputs.len() as u64;
    let count = runs.div_ceil(BLOCK_RUNS).max(1);
    if !resume {
        remove(dir);
    }
    let mut whole: Option<Table> = None;
    let mut kept_runs = 0;
    for index in 0..count {
        let shard = Shard { index, count };
        let block = shard.block(runs);
        let path = dir.join(shard.file_name());
        let table = match resume.then(|| shards::read_complete(&path, &block)).flatten() {
            Some(kept) => {
                if let Some(why) = origin::first_difference(
                    &batch.metadata,
                    &kept.metadata,
                    "this batch",
                    &path.display().to_string(),
                ) {
                    return Err(BatchError::Resume(format!(
                        "the kept runs in {} come from another batch: {why}; run without --resume to start afresh",
                        dir.display()
                    )));
                }
                kept_runs += block.end - block.start;
                progress.done.fetch_add((block.end - block.start) as usize, Ordering::Relaxed);
                kept
            }
            None => {
                let inputs = &batch.inputs[block.start as usize..block.end as usize];
                let rows = run_all(batch.base, inputs, opts, progress)?;
                let mut table = runs_table_of_kinds(batch.paths, &batch.kinds, inputs, &rows);
                table.metadata.extend(batch.metadata.iter().cloned());
                shards::write_shard(dir, &shard, &table)?;
                table
            }
        };
        match &mut whole {
            None => whole = Some(table),
            Some(t) => t.append(&table)?,
        }
    }
    Ok((whole.unwrap_or_default(), Resumed { kept_runs }))
}

/// Removes a batch's block directory (after its output is published, or for a fresh start).
pub fn remove(dir: &Path) {
    let _ = std::fs::remove_dir_all(dir);
}
