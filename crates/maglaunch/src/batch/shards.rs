//! Scale-out: a batch split into contiguous blocks of run indices (shards), each run anywhere
//! (a Slurm job array task) and published as its own Parquet file, then merged.
//!
//! Shard `i` of `n` over `R` runs holds the indices `floor(i R / n) .. floor((i + 1) R / n)`.
//! Its file `shard-IIII-of-NNNN.parquet` appears atomically (written beside, then renamed),
//! so a file that exists is complete; re-running a shard whose file holds exactly its block
//! does nothing. The merge refuses a missing or doubled index and a shard from another
//! batch (its description differs), and yields the same table as an unsharded run.

use crate::output::table::{Table, TableError, Values};
use std::ops::Range;
use std::path::{Path, PathBuf};

/// Shard `index` of `count` (0-based).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    pub index: u64,
    pub count: u64,
}

#[derive(Debug, thiserror::Error)]
pub enum ShardError {
    #[error("bad shard `{0}`: expected I/N with 0 <= I < N, e.g. 3/8")]
    Spec(String),
    #[error("{path}: {source}")]
    Table { path: String, source: TableError },
    #[error("{path}: {source}")]
    Io { path: String, source: std::io::Error },
    #[error("merge of {dir}: {reason}")]
    Merge { dir: String, reason: String },
}

impl std::str::FromStr for Shard {
    type Err = ShardError;

    fn from_str(s: &str) -> Result<Self, ShardError> {
        let bad = || ShardError::Spec(s.to_owned());
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let (index, count): (u64, u64) =
            (i.trim().parse().map_err(|_| bad())?, n.trim().parse().map_err(|_| bad())?);
        if count == 0 || index >= count || count > 1_000_000 {
            return Err(bad());
        }
        Ok(Self { index, count })
    }
}

impl Shard {
    /// The run indices of this shard out of `runs`.
    pub fn block(&self, runs: u64) -> Range<u64> {
        let at = |i: u64| (u128::from(i) * u128::from(runs) / u128::from(self.count)) as u64;
        at(self.index)..at(self.index + 1)
    }

    pub fn file_name(&self) -> String {
        format!("shard-{:04}-of-{:04}.parquet", self.index, self.count)
    }
}

fn read(path: &Path) -> Result<Table, ShardError> {
    let shown = || path.display().to_string();
    let bytes = crate::input::read_bytes(path, crate::input::SHARD)
        .map_err(|e| ShardError::Io { path: shown(), source: std::io::Error::other(e.reason) })?;
    Table::read_parquet(bytes).map_err(|source| ShardError::Table { path: shown(), source })
}

fn run_indices(t: &Table) -> &[i64] {
    match t.column("run") {
        Some(Values::Int(v)) => v,
        _ => &[],
    }
}

/// Whether `path` already holds exactly the runs `block` (a finished shard).
pub fn is_complete(path: &Path, block: &Range<u64>) -> bool {
    read(path).is_ok_and(|t| run_indices(&t).iter().map(|&i| i as u64).eq(block.clone()))
}

/// Publishes a shard's table as `dir/shard-IIII-of-NNNN.parquet`, atomically.
pub fn write_shard(dir: &Path, shard: &Shard, table: &Table) -> Result<PathBuf, ShardError> {
    let path = dir.join(shard.file_name());
    let io = |source| ShardError::Io { path: path.display().to_string(), source };
    std::fs::create_dir_all(dir).map_err(io)?;
    let bytes = table
        .to_parquet()
        .map_err(|source| ShardError::Table { path: path.display().to_string(), source })?;
    crate::output::write_atomically(&path, |w| w.write_all(&bytes)).map_err(io)?;
    Ok(path)
}

/// The shard files of `dir`, by name.
pub fn shard_files(dir: &Path) -> Result<Vec<PathBuf>, ShardError> {
    let io = |source| ShardError::Io { path: dir.display().to_string(), source };
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(io)?
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| {
            let name = p.file_name().and_then(|n| n.to_str()).unwrap_or("");
            name.starts_with("shard-") && name.ends_with(".parquet")
        })
        .collect();
    files.sort();
    Ok(files)
}

/// The merged table of `dir`'s shards: every index `0..expect` exactly once, in order.
pub fn merge(dir: &Path, expect: u64) -> Result<Table, ShardError> {
    let fail = |reason: String| ShardError::Merge { dir: dir.display().to_string(), reason };
    let files = shard_files(dir)?;
    let Some((first, rest)) = files.split_first() else {
        return Err(fail("no shard-*.parquet files".into()));
    };
    let mut merged = read(first)?;
    for path in rest {
        let t = read(path)?;
        if t.metadata != merged.metadata {
            return Err(fail(format!(
                "{} comes from another batch than {}",
                path.display(),
                first.display()
            )));
        }
        merged.append(&t).map_err(|source| ShardError::Table { path: path.display().to_string(), source })?;
    }
    let mut seen = vec![0u32; usize::try_from(expect).map_err(|_| fail("too many runs".into()))?];
    for &i in run_indices(&merged) {
        match usize::try_from(i).ok().and_then(|i| seen.get_mut(i)) {
            Some(n) => *n += 1,
            None => return Err(fail(format!("run {i} is outside 0..{expect}"))),
        }
    }
    let doubled: Vec<usize> = (0..seen.len()).filter(|&i| seen[i] > 1).take(10).collect();
    let missing: Vec<usize> = (0..seen.len()).filter(|&i| seen[i] == 0).take(10).collect();
    if !doubled.is_empty() {
        return Err(fail(format!("runs held twice (first ones): {doubled:?}")));
    }
    if !missing.is_empty() {
        let count = seen.iter().filter(|&&n| n == 0).count();
        return Err(fail(format!("{count} runs missing (first ones: {missing:?}); re-run their shards")));
    }
    let mut order: Vec<usize> = (0..merged.rows()).collect();
    let runs = run_indices(&merged);
    order.sort_by_key(|&k| runs[k]);
    Ok(merged.take(&order))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::table::Column;

    #[test]
    fn analytic_blocks_tile_the_runs() {
        for (runs, count) in [(10, 3), (7, 7), (3, 5), (1_000_003, 64)] {
            let mut next = 0;
            for index in 0..count {
                let b = Shard { index, count }.block(runs);
                assert_eq!(b.start, next);
                next = b.end;
            }
            assert_eq!(next, runs);
        }
        assert!(
            "3/3".parse::<Shard>().is_err()
                && "a/3".parse::<Shard>().is_err()
                && "0/0".parse::<Shard>().is_err()
        );
        assert_eq!("2/8".parse::<Shard>().unwrap(), Shard { index: 2, count: 8 });
    }

    fn table(runs: Range<i64>) -> Table {
        Table {
            columns: vec![
                Column { name: "run".into(), values: Values::Int(runs.clone().collect()) },
                Column {
                    name: "x".into(),
                    values: Values::Float(runs.map(|i| Some(i as f64 * 0.5)).collect()),
                },
            ],
            metadata: vec![("maglaunch.seed".into(), "1".into())],
        }
    }

    #[test]
    fn regress_merge_refuses_missing_doubled_and_foreign_shards() {
        let dir = std::env::temp_dir().join(format!("maglaunch-shards-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let (a, b) = (Shard { index: 0, count: 2 }, Shard { index: 1, count: 2 });
        assert_eq!((a.block(5), b.block(5)), (0..2, 2..5));
        write_shard(&dir, &b, &table(2..5)).unwrap();
        let e = merge(&dir, 5).unwrap_err().to_string();
        assert!(e.contains("2 runs missing") && e.contains("[0, 1]"), "{e}");
        write_shard(&dir, &a, &table(0..2)).unwrap();
        assert!(is_complete(&dir.join(a.file_name()), &a.block(5)));
        assert!(!is_complete(&dir.join(a.file_name()), &b.block(5)));
        assert_eq!(merge(&dir, 5).unwrap(), table(0..5));
        write_shard(&dir, &Shard { index: 1, count: 3 }, &table(2..3)).unwrap();
        assert!(merge(&dir, 5).unwrap_err().to_string().contains("held twice"));
        let mut foreign = table(2..3);
        foreign.metadata[0].1 = "2".into();
        write_shard(&dir, &Shard { index: 1, count: 3 }, &foreign).unwrap();
        assert!(merge(&dir, 5).unwrap_err().to_string().contains("another batch"));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
