//! Reading the files a user gives, with a size cap on every read: a scenario, a `--list`, a
//! `--config`, a shard, a run directory's `summary.json`, `scenario.toml` and
//! `timeseries.csv`. An endless file (`/dev/zero`, a link to it) or a huge one is refused
//! after reading one byte past its cap, never read to the end or into memory whole.
//!
//! Each kind of input has its documented [`Limit`]. `MAGLAUNCH_MAX_INPUT_MIB` raises every
//! cap to that many MiB where a real input needs more (a list of millions of runs, a long
//! 1 kHz time series); it never lowers one.

use std::io::Read;
use std::path::Path;

/// The most bytes one kind of input may have.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Limit {
    /// What the input is, as messages name it (`a scenario file`).
    pub what: &'static str,
    pub bytes: u64,
}

const MIB: u64 = 1024 * 1024;

/// A scenario, a levitation file, a field map, measurements, a `--config` table (a few KiB
/// in practice; a field map of 10^5 rows is about 4 MB).
pub const SCENARIO: Limit = Limit { what: "an input file", bytes: 32 * MIB };
/// A `--list` of runs (ten million rows of a few numbers).
pub const RUN_LIST: Limit = Limit { what: "a --list file", bytes: 512 * MIB };
/// A Monte Carlo shard's table.
pub const SHARD: Limit = Limit { what: "a shard", bytes: 2048 * MIB };
/// A run's `summary.json` or resolved `scenario.toml`.
pub const RUN_DESCRIPTION: Limit = Limit { what: "a run's summary or scenario", bytes: 32 * MIB };
/// A run's `timeseries.csv` (a 60 s run at 1 kHz with every channel is about 60 MiB).
pub const TIMESERIES: Limit = Limit { what: "a timeseries.csv", bytes: 1024 * MIB };

/// The environment variable that raises every cap (MiB).
pub const RAISE_VAR: &str = "MAGLAUNCH_MAX_INPUT_MIB";

/// Why an input could not be read: its path and the reason.
#[derive(Debug, thiserror::Error)]
#[error("{path}: {reason}")]
pub struct ReadError {
    pub path: String,
    pub reason: String,
}

impl Limit {
    /// The cap in force: this limit's, or the raised one of [`RAISE_VAR`] if larger.
    pub fn bytes_in_force(&self) -> u64 {
        let raised = std::env::var(RAISE_VAR).ok().and_then(|v| v.trim().parse::<u64>().ok());
        raised.map_or(self.bytes, |mib| self.bytes.max(mib.saturating_mul(MIB)))
    }
}

/// At most `limit` bytes of the file at `path`; a longer file is refused naming the limit.
pub fn read_bytes(path: &Path, limit: Limit) -> Result<Vec<u8>, ReadError> {
    let error = |reason: String| ReadError { path: path.display().to_string(), reason };
    let file = std::fs::File::open(path).map_err(|e| error(e.to_string()))?;
    let cap = limit.bytes_in_force();
    let mut bytes = Vec::new();
    file.take(cap.saturating_add(1)).read_to_end(&mut bytes).map_err(|e| error(e.to_string()))?;
    if bytes.len() as u64 > cap {
        return Err(error(format!(
            "larger than the {} MiB {} may be (set {RAISE_VAR} to raise the limit)",
            cap / MIB,
            limit.what
        )));
    }
    Ok(bytes)
}

/// [`read_bytes`] as UTF-8 text.
pub fn read_text(path: &Path, limit: Limit) -> Result<String, ReadError> {
    let bytes = read_bytes(path, limit)?;
    String::from_utf8(bytes).map_err(|e| ReadError {
        path: path.display().to_string(),
        reason: format!("not UTF-8 text (invalid byte at offset {})", e.utf8_error().valid_up_to()),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn analytic_an_endless_file_is_refused_at_its_cap_and_a_short_one_read_whole() {
        let tiny = Limit { what: "a test input", bytes: 1000 };
        let e = read_bytes(Path::new("/dev/zero"), tiny).unwrap_err().to_string();
        assert!(e.starts_with("/dev/zero: larger than the 0 MiB a test input may be"), "{e}");
        let dir = std::env::temp_dir().join(format!("maglaunch-input-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let (exact, over) = (dir.join("exact"), dir.join("over"));
        std::fs::write(&exact, vec![b'a'; 1000]).unwrap();
        std::fs::write(&over, vec![b'a'; 1001]).unwrap();
        assert_eq!(read_text(&exact, tiny).unwrap().len(), 1000, "a file of exactly the cap is read");
        assert!(read_text(&over, tiny).is_err(), "one byte more is refused");
        std::fs::write(&exact, [0xff, 0xfe]).unwrap();
        let e = read_text(&exact, tiny).unwrap_err().to_string();
        assert!(e.contains("not UTF-8 text (invalid byte at offset 0)"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
