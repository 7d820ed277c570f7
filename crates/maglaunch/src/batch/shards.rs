//! Scale-out: a batch split into contiguous blocks of run indices (shards), each run anywhere
//! (a Slurm job array task) and published as its own Parquet file, then merged.
//!
//! Shard `i` of `n` over `R` runs holds the indices `floor(i R / n) .. floor((i + 1) R / n)`.
//! Its file `shard-IIII-of-NNNN.parquet` appears atomically (written beside, then renamed),
//! so a file that exists is complete; re-running a shard whose file holds exactly its block
//! does nothing. Each shard carries its batch's origin (`batch::origin`: the resolved
//! scenario, the `[montecarlo]` table, the sample rate, the program's version), and beside
//! it `shard-IIII-of-NNNN.parquet.sha256`, the SHA-256 of the file in `sha256sum`'s format
//! (written first; `sha256sum -c` checks it too). The merge refuses a shard whose digest
//! fails (a file changed after it was written; checked before the file is parsed), one
//! from another batch (naming the field its origin differs in,
//! against the plan's `plan.json` where the plan wrote one, else against the first shard),
//! and a missing or doubled index; it yields the same table as an unsharded run.

use super::origin;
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
    #[error("{path}: not a shard to merge: {reason}")]
    Corrupt { path: String, reason: String },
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

/// The digest file of the shard file at `path` (`NAME.sha256`).
fn digest_path(path: &Path) -> PathBuf {
    let mut name = path.file_name().unwrap_or_default().to_os_string();
    name.push(".sha256");
    path.with_file_name(name)
}

fn sha256_hex(bytes: &[u8]) -> String {
    use sha2::{Digest, Sha256};
    Sha256::digest(bytes).iter().map(|b| format!("{b:02x}")).collect()
}

/// Checks `bytes`, the content of the shard file at `path`, against its digest file.
fn verify_digest(path: &Path, bytes: &[u8]) -> Result<(), String> {
    let digest = digest_path(path);
    let text = crate::input::read_text(&digest, crate::input::RUN_DESCRIPTION).map_err(|e| {
        format!(
            "its digest {} cannot be read ({}): not a shard this version of `mc --shard` wrote",
            digest.display(),
            e.reason
        )
    })?;
    let recorded = text.split_whitespace().next().unwrap_or("");
    if recorded.len() != 64 || !recorded.bytes().all(|b| b.is_ascii_hexdigit()) {
        return Err(format!("its digest {} holds no SHA-256 (64 hex digits)", digest.display()));
    }
    let now = sha256_hex(bytes);
    if recorded != now {
        return Err(format!(
            "its SHA-256 is not the one recorded in {}: the file changed after it was written",
            digest.display()
        ));
    }
    Ok(())
}

/// The name of the plan's record in a shard directory (`mc plan` writes it).
pub const PLAN_FILE: &str = "plan.json";

/// A shard's table, its file's digest verified before it is parsed (the Parquet reader
/// panics on some damaged files; a damaged shard never reaches it).
fn read(path: &Path) -> Result<Table, ShardError> {
    let shown = || path.display().to_string();
    let bytes = crate::input::read_bytes(path, crate::input::SHARD)
        .map_err(|e| ShardError::Io { path: shown(), source: std::io::Error::other(e.reason) })?;
    verify_digest(path, &bytes).map_err(|reason| ShardError::Corrupt { path: shown(), reason })?;
    Table::read_parquet(bytes).map_err(|source| ShardError::Table { path: shown(), source })
}

/// The plan's origin, if the directory holds a plan's record.
fn plan_origin(dir: &Path) -> Result<Option<Vec<(String, String)>>, ShardError> {
    let path = dir.join(PLAN_FILE);
    if !path.exists() {
        return Ok(None);
    }
    let corrupt = |reason: String| ShardError::Corrupt { path: path.display().to_string(), reason };
    let text =
        crate::input::read_text(&path, crate::input::RUN_DESCRIPTION).map_err(|e| corrupt(e.reason))?;
    let plan: std::collections::BTreeMap<String, String> =
        serde_json::from_str(&text).map_err(|e| corrupt(format!("not the plan's JSON ({e})")))?;
    let required =
        [origin::SCENARIO_KEY, origin::MONTECARLO_KEY, origin::SAMPLE_RATE_KEY, origin::VERSION_KEY];
    if let Some(missing) = required.iter().find(|k| !plan.contains_key(**k)) {
        return Err(corrupt(format!("the plan's record lacks `{missing}`")));
    }
    Ok(Some(plan.into_iter().collect()))
}

/// Writes the plan's origin (`entries`, a Monte Carlo table's [`origin`]) as `dir/plan.json`.
pub fn write_plan(dir: &Path, entries: &[(String, String)]) -> Result<PathBuf, ShardError> {
    let path = dir.join(PLAN_FILE);
    let io = |source| ShardError::Io { path: path.display().to_string(), source };
    let map: std::collections::BTreeMap<&str, &str> =
        entries.iter().map(|(k, v)| (k.as_str(), v.as_str())).collect();
    let text = serde_json::to_string_pretty(&map).map_err(|e| io(std::io::Error::other(e)))?;
    crate::output::write_atomically(&path, |w| w.write_all(text.as_bytes())).map_err(io)?;
    Ok(path)
}

fn run_indices(t: &Table) -> &[i64] {
    match t.column("run") {
        Some(Values::Int(v)) => v,
        _ => &[],
    }
}

/// Whether `path` already holds exactly the runs `block` (a finished shard).
pub fn is_complete(path: &Path, block: &Range<u64>) -> bool {
    read_complete(path, block).is_some()
}

/// The table at `path` if it holds exactly the runs `block` and its digest holds.
pub fn read_complete(path: &Path, block: &Range<u64>) -> Option<Table> {
    read(path).ok().filter(|t| run_indices(t).iter().map(|&i| i as u64).eq(block.clone()))
}

/// Publishes a shard's table as `dir/shard-IIII-of-NNNN.parquet`, atomically.
pub fn write_shard(dir: &Path, shard: &Shard, table: &Table) -> Result<PathBuf, ShardError> {
    let path = dir.join(shard.file_name());
    let io = |source| ShardError::Io { path: path.display().to_string(), source };
    std::fs::create_dir_all(dir).map_err(io)?;
    let bytes = table
        .to_parquet()
        .map_err(|source| ShardError::Table { path: path.display().to_string(), source })?;
    // The digest first: a shard file that exists always has its digest beside it (a kill
    // between the two leaves a digest without a file: the shard is incomplete, re-run it).
    let line = format!("{}  {}\n", sha256_hex(&bytes), shard.file_name());
    crate::output::write_atomically(&digest_path(&path), |w| w.write_all(line.as_bytes())).map_err(io)?;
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
    if files.is_empty() {
        return Err(fail("no shard-*.parquet files".into()));
    }
    let tables = files.iter().map(|p| Ok((p, read(p)?))).collect::<Result<Vec<_>, ShardError>>()?;
    let (first_path, first) = &tables[0];
    let (reference, against) = match plan_origin(dir)? {
        Some(plan) => (plan, format!("the plan ({PLAN_FILE})")),
        None => (first.metadata.clone(), first_path.display().to_string()),
    };
    for (path, t) in &tables {
        let shown = path.display().to_string();
        if let Some(why) = origin::first_difference(&reference, &t.metadata, &against, &shown) {
            return Err(fail(format!("{shown} comes from another batch: {why}")));
        }
        if t.metadata != first.metadata {
            return Err(fail(format!("{shown} comes from another batch than {}", first_path.display())));
        }
    }
    let mut merged = first.clone();
    for (path, t) in &tables[1..] {
        merged.append(t).map_err(|source| ShardError::Table { path: path.display().to_string(), source })?;
    }
    // `expect` is checked against the shards' own count before anything is allocated for it.
    let described: Option<u64> = merged.meta("maglaunch.runs").and_then(|r| r.parse().ok());
    if described != Some(expect) {
        let said = described.map_or("an unknown number of".to_owned(), |n| n.to_string());
        return Err(fail(format!("the shards belong to a batch of {said} runs, not --expect {expect}")));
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
    if let Some(&run) = doubled.first() {
        let holders: Vec<String> = tables
            .iter()
            .filter(|(_, t)| run_indices(t).contains(&(run as i64)))
            .map(|(p, _)| p.display().to_string())
            .collect();
        return Err(fail(format!(
            "runs held twice (first ones: {doubled:?}); run {run} is in {}: remove the shard that does not belong",
            holders.join(" and ")
        )));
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
            metadata: vec![("maglaunch.seed".into(), "1".into()), ("maglaunch.runs".into(), "5".into())],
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
        write_shard(&dir, &Shard { index: 1, count: 3 }, &table(2..3)).unwrap();
        // --expect is checked against the shards' own count before it sizes anything.
        let e = merge(&dir, u64::MAX).unwrap_err().to_string();
        assert!(e.contains("a batch of 5 runs, not --expect 18446744073709551615"), "{e}");
        // A changed byte fails the digest before the file is parsed.
        let file = dir.join(Shard { index: 1, count: 3 }.file_name());
        let mut bytes = std::fs::read(&file).unwrap();
        bytes[4] ^= 1;
        std::fs::write(&file, bytes).unwrap();
        let e = merge(&dir, 5).unwrap_err().to_string();
        assert!(e.contains("the file changed after it was written"), "{e}");
        assert!(!is_complete(&file, &(2..3)), "a damaged shard is not complete: it is run again");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
